//! Fuzz target `pose_validation`: see `check_pose_validation` in crates/study-core/tests/fuzz_common/mod.rs.
#![no_main]

use libfuzzer_sys::fuzz_target;

// The decoding and the checks are shared with tests/fuzz_regressions.rs of study-core.
#[allow(dead_code)]
#[path = "../../crates/study-core/tests/fuzz_common/mod.rs"]
mod fuzz_common;

/// Tags (see fuzz_common) of findings of bugs already reported but not yet fixed, skipped
/// here so that fuzzing goes on to find others; tests/fuzz_regressions.rs still fails on
/// them. Empty: every bug found so far is fixed.
const KNOWN: &[&str] = &[];

fuzz_target!(|data: &[u8]| {
    let mut findings = fuzz_common::check_pose_validation(data);
    findings.retain(|f| !KNOWN.iter().any(|k| f.starts_with(k)));
    assert!(findings.is_empty(), "lie found: {findings:#?}");
});
