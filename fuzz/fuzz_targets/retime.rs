//! Fuzz target `retime`: see `check_retime` in crates/study-core/tests/fuzz_common/mod.rs.
#![no_main]

use libfuzzer_sys::fuzz_target;

// The decoding and the checks are shared with tests/fuzz_regressions.rs of study-core.
#[allow(dead_code)]
#[path = "../../crates/study-core/tests/fuzz_common/mod.rs"]
mod fuzz_common;

fuzz_target!(|data: &[u8]| {
    let findings = fuzz_common::check_retime(data);
    assert!(findings.is_empty(), "lie found: {findings:#?}");
});
