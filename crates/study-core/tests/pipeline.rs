//! `MotionSpline::new` checks the quality of long inputs on a second thread (feature `std`).
//! Whatever it does, its result must be exactly that of the one-thread construction
//! (`build_motion_into`, which never starts a thread): the same segments bit for bit, or the
//! same error.

mod common;

use common::rifled_poses;
use study_core::spline::segment_count;
use study_core::{
    Displacement, Error, MotionCurve, MotionOptions, MotionSpline, Real, Result, Segment,
    build_motion_into,
};

/// The one-thread result: the segments or the error.
fn sequential<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
) -> Result<Vec<Segment<T>>> {
    let mut storage = vec![Segment::placeholder(); segment_count(poses.len())];
    let m = build_motion_into(poses, params, options, &mut storage)?;
    Ok(m.segments().to_vec())
}

fn same_result<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
) -> Result<()> {
    let one = sequential(poses, params, options);
    let two = MotionSpline::new(poses, Some(params), options).map(|m| m.segments().to_vec());
    assert_eq!(one, two);
    one.map(|_| ())
}

fn params<T: Real>(n: usize) -> Vec<T> {
    (0..n).map(|i| T::from_f64(i as f64 * 0.5)).collect()
}

#[test]
fn long_motions_are_the_same_bit_for_bit() {
    // Long enough for the second thread (hundreds of segments), even and odd counts.
    for n in [1001, 1002, 2049] {
        let poses = rifled_poses::<f64>(n);
        same_result(&poses, &params(n), &MotionOptions::default()).unwrap();
    }
    // f32 (a shorter path: 1000 steps of 5 cm leave f32 too few digits per step).
    for n in [257, 301] {
        let poses = rifled_poses::<f32>(n);
        same_result(&poses, &params(n), &MotionOptions::default()).unwrap();
    }
}

/// The rifled path whose spin turns the other way from pose `at` on: there the relative
/// screws change handedness, and Algorithm 1 loops.
fn with_a_swing(n: usize, at: usize) -> Vec<Displacement<f64>> {
    let mut pose = Displacement::identity();
    (0..n)
        .map(|i| {
            let current = pose;
            let spin = if i < at { 0.3 } else { -0.5 };
            pose = pose
                * Displacement::from_axis_angle([1.0, 0.0, 0.0], spin, [0.05, 0.0, 0.0]).unwrap();
            current
        })
        .collect()
}

#[test]
fn a_failing_segment_anywhere_gives_the_one_thread_error() {
    let n = 1001;
    // Early, in the middle, in the last (partial) chunk, at the very end.
    for at in [7, 500, 990, 999] {
        let poses = with_a_swing(n, at);
        let e = same_result(&poses, &params(n), &MotionOptions::default()).unwrap_err();
        assert!(
            matches!(
                e,
                Error::MotionSwings { .. } | Error::CurveMeetsExceptionalSpace { .. }
            ),
            "{e:?}"
        );
    }
}

#[test]
fn construction_errors_are_the_one_thread_errors() {
    let n = 1001;
    // Two poses that coincide (condition (17)) late in the sequence.
    let mut poses = rifled_poses::<f64>(n);
    poses[802] = poses[800];
    let e = same_result(&poses, &params(n), &MotionOptions::default()).unwrap_err();
    assert!(matches!(e, Error::Conjugate { .. }), "{e:?}");
    // Both a swing (early) and a coincidence (late): the first in order wins.
    let mut poses = with_a_swing(n, 100);
    poses[802] = poses[800];
    let e = same_result(&poses, &params(n), &MotionOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::MotionSwings { .. } | Error::CurveMeetsExceptionalSpace { .. }
        ),
        "{e:?}"
    );
    // A swing after a coincidence: the coincidence.
    let mut poses = with_a_swing(n, 900);
    poses[302] = poses[300];
    let e = same_result(&poses, &params(n), &MotionOptions::default()).unwrap_err();
    assert!(matches!(e, Error::Conjugate { .. }), "{e:?}");
    // Bad parameters.
    let mut t = params::<f64>(n);
    t[600] = t[599];
    let e = same_result(&rifled_poses(n), &t, &MotionOptions::default()).unwrap_err();
    assert_eq!(e, Error::ParametersNotIncreasing { index: 600 });
}

#[test]
fn the_limit_and_its_absence_are_respected() {
    let n = 1001;
    let poses = with_a_swing(n, 500);
    let off = MotionOptions {
        max_speed_ratio: None,
        ..MotionOptions::default()
    };
    same_result(&poses, &params(n), &off).unwrap();
    let strict = MotionOptions {
        max_speed_ratio: Some(1.0),
        ..MotionOptions::default()
    };
    let e = same_result(&rifled_poses(n), &params(n), &strict).unwrap_err();
    assert!(matches!(e, Error::MotionSwings { segment: 0, .. }), "{e:?}");
}
