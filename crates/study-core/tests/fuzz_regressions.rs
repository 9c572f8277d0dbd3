//! The fuzz inputs that found bugs, replayed.
//!
//! Every file under `fuzz/regressions/<target>/` goes through the same decoding and checks as
//! the cargo-fuzz target `<target>` (shared source: `tests/fuzz_common/mod.rs`); a panic of the
//! library or any finding fails the test. Run the targets with `scripts/fuzz.sh`.

mod fuzz_common;

use fuzz_common::{Findings, check_pose_validation, check_spline, check_study_mapping};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

fn regressions(target: &str) -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.retain(|p| p.is_file() && p.file_name().is_some_and(|n| n != ".gitkeep"));
    files.sort();
    files
}

fn replay(target: &str, check: fn(&[u8]) -> Findings) {
    let mut failures = Vec::new();
    for path in regressions(target) {
        let data = std::fs::read(&path).unwrap();
        match catch_unwind(AssertUnwindSafe(|| check(&data))) {
            Ok(f) if f.is_empty() => {}
            Ok(f) => failures.push(format!("{}: {f:#?}", path.display())),
            Err(_) => failures.push(format!("{}: panicked", path.display())),
        }
    }
    assert!(failures.is_empty(), "{target}:\n{}", failures.join("\n"));
}

#[test]
fn pose_validation_corpus() {
    replay("pose_validation", check_pose_validation);
}

#[test]
fn study_mapping_corpus() {
    replay("study_mapping", check_study_mapping);
}

#[test]
fn spline_corpus() {
    replay("spline", check_spline);
}

/// The checks themselves run on a few fixed inputs without findings (empty input, all
/// zeros, all ones), so a broken decoder shows here and not only under the fuzzer.
#[test]
fn checks_accept_plain_inputs() {
    for data in [&[][..], &[0u8; 64][..], &[0xffu8; 300][..], &[7u8; 500][..]] {
        for check in [check_pose_validation, check_study_mapping, check_spline] {
            let f = check(data);
            assert!(f.is_empty(), "{f:#?}");
        }
    }
}
