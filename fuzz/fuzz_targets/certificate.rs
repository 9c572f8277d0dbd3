//! Fuzz target `certificate`: searches for a motion that the certified swing gate accepts
//! although a point of it exceeds the limit (or a swing whose witness does not); see
//! `check_certificate` in crates/study-core/tests/certificate_common/mod.rs.
#![no_main]

use libfuzzer_sys::fuzz_target;

// The decoding and the check are shared with tests/certificate.rs of study-core, which
// replays fuzz/regressions/certificate/.
#[allow(dead_code)]
#[path = "../../crates/study-core/tests/certificate_common/mod.rs"]
mod certificate_common;

fuzz_target!(|data: &[u8]| {
    let findings = certificate_common::check_certificate(data);
    assert!(findings.is_empty(), "lie found: {findings:#?}");
});
