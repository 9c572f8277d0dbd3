//! The fuzz inputs that found bugs, replayed.
//!
//! Every file under `fuzz/regressions/<target>/` goes through the same decoding and checks as
//! the cargo-fuzz target `<target>` (shared source: `tests/fuzz_common/mod.rs`); a panic of the
//! library or any finding fails the test. Run the targets with `scripts/fuzz.sh`.

use crate::fuzz_common;

use fuzz_common::{
    Findings, check_pose_validation, check_retime, check_spline, check_study_mapping,
};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

fn regressions(target: &str) -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz-regressions")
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

#[test]
fn retime_corpus() {
    replay("retime", check_retime);
}

/// The checks themselves run on a few fixed inputs without findings (empty input, all
/// zeros, all ones), so a broken decoder shows here and not only under the fuzzer.
#[test]
fn checks_accept_plain_inputs() {
    for data in [&[][..], &[0u8; 64][..], &[0xffu8; 300][..], &[7u8; 500][..]] {
        for check in [
            check_pose_validation,
            check_study_mapping,
            check_spline,
            check_retime,
        ] {
            let f = check(data);
            assert!(f.is_empty(), "{f:#?}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// The bugs the fuzzers found, each as a plain test of the failing function (the same
// inputs as the files in fuzz/regressions/, written out).
// ---------------------------------------------------------------------------------------

use study_core::{
    Biquaternion, Construction, Continuity, Displacement, MotionCurve, MotionOptions, MotionSpline,
    QbOptions,
};

fn rigid_or_error(r: &study_core::Result<Displacement<f64>>) -> bool {
    match r {
        Err(_) => true,
        Ok(d) => {
            let m = d.to_matrix();
            let r = d.rotation();
            let ok = m.iter().flatten().all(|v| v.is_finite());
            let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
            ok && (det - 1.0).abs() < 1e-9
        }
    }
}

/// fuzz/regressions/pose_validation/infinite-tolerance-nan-rotation: with `tol = ∞` every
/// finite matrix passes the checks, and a block of `f64::MAX` entries overflows in the
/// projection onto SO(3): `Ok` with a NaN rotation.
#[test]
fn infinite_tolerance_never_gives_a_nan_rotation() {
    let x = f64::MAX;
    let m = [
        [x, 0.0, 0.0, 0.0],
        [0.0, x, 0.0, 0.0],
        [0.0, 0.0, x, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let r = Displacement::from_matrix_with_tolerance(&m, f64::INFINITY, 0);
    assert!(rigid_or_error(&r), "{r:?}");
    // The fuzzer's input: every entry -f64::MAX but m[3][2] = 0.99609375.
    let mut m = [[-x; 4]; 4];
    m[3][2] = 0.99609375;
    let r = Displacement::from_matrix_with_tolerance(&m, f64::INFINITY, 0);
    assert!(rigid_or_error(&r), "{r:?}");
}

/// fuzz/regressions/study_mapping/tiny-representative-normalized: the squares of coordinates
/// near 1e-158 are subnormal, so `|p|` loses digits and `normalized` is off by 1.5e-8.
#[test]
fn normalized_is_unit_for_a_tiny_representative() {
    let a = Biquaternion::from_array([8.854494587438971e-159; 8]);
    let n = a.normalized().unwrap();
    assert!((n.primal.norm() - 1.0f64).abs() < 1e-12, "{n:?}");
}

/// fuzz/regressions/study_mapping/{tiny,huge}-representative-to-displacement: "every
/// function accepts any nonzero representative", but for the identity scaled by 1e-162
/// `to_displacement` says `InvalidStudyPoint` (its norm underflows to 0) and scaled by 1e160
/// `OnExceptionalSpace` (its norm overflows).
#[test]
fn to_displacement_accepts_tiny_and_huge_representatives() {
    for s in [1e-162, 1e160, -1e-200, 1e300] {
        let a = Biquaternion::<f64>::one().scale(s);
        let d = a.to_displacement();
        assert_eq!(d, Ok(Displacement::identity()), "scale {s:e}");
    }
}

/// fuzz/regressions/spline/f32-tiny-homogeneous-point-at-pose-parameter: an f32 motion
/// through 17 nearly equal poses, with one short interval next to intervals a million times
/// longer and a lenient condition tolerance (1e-14), is built; at the parameter of pose 1
/// its homogeneous Study point is about 1e-22, whose squares are subnormal in f32, and
/// `matrix` returns `Ok` with inf and NaN entries (also `twist`, `body_twist`; `study_point`
/// is not of unit norm).
#[test]
fn f32_motion_is_finite_at_its_own_pose_parameter() {
    let mats: Vec<[[f32; 4]; 4]> = (0..17)
        .map(|i| {
            let s = f64::from(i);
            let p = -(s + 0.1 * s * s) / 4096.0;
            let angle = (1.0 + 0.25 * s) / 4096.0;
            Displacement::from_axis_angle([1.0, 1.0, 1.0], angle, [p; 3])
                .unwrap()
                .to_matrix()
                .map(|r| r.map(|v| v as f32))
        })
        .collect();
    // As the fuzzer decoded them, in f64, then rounded.
    let params: [f32; 17] = [
        -169.43359375,
        -166.60886328125,
        997880.2661367188,
        997883.1533671876,
        997886.0405976564,
        997888.9278281252,
        997890.6675976565,
        997892.362933594,
        997894.0582695316,
        997895.7536054691,
        997897.4489414067,
        997899.1442773442,
        997900.8396132818,
        997902.5349492193,
        997904.2302851569,
        997905.9256210944,
        997907.620957032,
    ]
    .map(|t: f64| t as f32);
    let options = MotionOptions {
        construction: Construction::Qb(QbOptions {
            continuity: Continuity::Gc1,
            tolerance: 1e-14,
            ..QbOptions::default()
        }),
        ..MotionOptions::algorithm1()
    };
    let Ok(motion) = MotionSpline::from_matrices(&mats, Some(&params), &options) else {
        return; // an error is an honest answer
    };
    let pose = Displacement::from_matrix(&mats[1]).unwrap();
    let m = motion.matrix(params[1]);
    let ok = m.is_ok_and(|m| {
        let want = pose.to_matrix();
        (0..3).all(|i| (0..4).all(|j| (m[i][j] - want[i][j]).abs() < 1e-3))
    });
    assert!(ok, "{m:?}, want {pose:?}");
}

/// fuzz/regressions/spline/subnormal-parameters-nan-twist: parameters spaced by about
/// 1e-308 pass `check_parameters` (finite, increasing) and the motion is built, but the
/// speeds overflow: `twist` and `body_twist` return `Ok` with NaN or infinite entries. (At a
/// spacing of 1e-300 the motion is rejected as `MotionSwings { ratio: inf }`, which names
/// the wrong cause.)
#[test]
fn subnormal_parameter_spacing_gives_no_nan_twist() {
    let poses: Vec<Displacement<f64>> = (0..3)
        .map(|i| {
            let s = f64::from(i);
            let p = [s, 0.3 * s * s, -0.2 * s];
            Displacement::from_axis_angle([0.3, 1.0, 0.2 * s], 0.4 * s + 0.1, p).unwrap()
        })
        .collect();
    let h = 1e-308;
    let Ok(motion) = MotionSpline::new(
        &poses,
        Some(&[0.0, h, 2.0 * h]),
        &MotionOptions::algorithm1(),
    ) else {
        return; // an error is an honest answer
    };
    for t in [0.5 * h, h, 1.5 * h] {
        let twists = [motion.twist(t), motion.body_twist(t)];
        for x in twists.iter().flatten() {
            assert!(
                x.to_array().iter().all(|v| v.is_finite()),
                "t = {t:e}: {x:?}"
            );
        }
    }
}

/// Fuzz target `retime`, file `audit-of-a-fast-turning-qb-cell-under-coarse-bounds`: a
/// retiming accepted a cell of Algorithm 1's fast-turning piece by the piece's tight bounds,
/// but `Retimed::certified_ratios`, the audit of the same cell, started from the piece's
/// coarse bounds only, whose parts did not settle within the budget: it reported the
/// acceleration at 223,796 times its limit (the samples and the retiming's own certificate:
/// within it). The audit now takes a quartic carrier's tight bounds from the start.
#[test]
fn the_audit_of_an_accepted_cell_is_within_the_limits() {
    let mats: Vec<[[f64; 4]; 4]> = [
        [
            [
                0.9366563090401661,
                -0.21395871770700145,
                0.2773024086668354,
                0.0,
            ],
            [
                0.2773024086668354,
                0.9366563090401661,
                -0.21395871770700145,
                0.0,
            ],
            [
                -0.21395871770700145,
                0.2773024086668354,
                0.9366563090401661,
                0.0,
            ],
            [0.0, 0.0, 0.0, 1.0],
        ],
        [
            [
                0.9869781963236767,
                -0.13938401435171396,
                0.08028783547252394,
                -483.3984375,
            ],
            [
                0.08028783547252394,
                0.8593925304002172,
                0.5049736054166084,
                -45.8984375,
            ],
            [
                -0.13938401435171396,
                -0.49195180174028513,
                0.8593925304002172,
                -536.376953125,
            ],
            [0.0, 0.0, 0.0, 1.0],
        ],
        [
            [
                0.9815019016449914,
                -0.1707184564367768,
                0.08665578860705127,
                -1054.6875,
            ],
            [
                0.08665578860705127,
                0.7997439622382497,
                0.5940541803273124,
                -179.6875,
            ],
            [
                -0.1707184564367768,
                -0.5755560819723039,
                0.7997439622382497,
                -1160.64453125,
            ],
            [0.0, 0.0, 0.0, 1.0],
        ],
    ]
    .to_vec();
    let motion = MotionSpline::from_matrices(&mats, None, &MotionOptions::algorithm1()).unwrap();
    let limits = study_core::RetimeLimits {
        acceleration: Some(1.979515625),
        cells_per_piece: 248,
        ..study_core::RetimeLimits::default()
    };
    let r = study_core::retime(motion.as_motion(), &limits).unwrap();
    for cell in 0..r.knots().len() - 1 {
        let c = r.certified_ratios(&limits, cell).unwrap();
        assert!(c.iter().all(|v| *v <= 1.0), "cell {cell}: {c:?}");
    }
}
