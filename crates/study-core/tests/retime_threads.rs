//! Retiming on several threads (`retime_on_threads`, what `MotionSpline::retime` uses with
//! the feature `std`): the same law, bit for bit, as on one thread, for both constructions
//! and any number of threads.

use study_core::{
    Displacement, MIN_CELLS_PER_THREAD, MotionOptions, MotionSpline, RetimeLimits, retime,
    retime_on_threads, time_knot_count,
};

/// A long spatial motion: the body screws along its x axis while its heading turns slowly
/// (the same body step every time: 0.2 rad about x, 0.03 rad about z, 0.035 along x).
fn long_motion(n: usize) -> Vec<Displacement<f64>> {
    let step = Displacement::from_axis_angle(
        [0.2, 0.0, 0.03],
        (0.2f64 * 0.2 + 0.03 * 0.03).sqrt(),
        [0.035, 0.0, 0.0],
    )
    .unwrap();
    let mut pose = Displacement::identity();
    (0..n)
        .map(|_| {
            let now = pose;
            pose = pose * step;
            now
        })
        .collect()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "heavy in debug builds: runs in the optimised pass of scripts/test.sh (cargo test --release)"
)]
fn threads_give_the_same_law_bit_for_bit() {
    let poses = long_motion(200);
    let limits = RetimeLimits {
        angular_speed: Some(1.0),
        angular_acceleration: Some(4.0),
        speed: Some(0.5),
        acceleration: Some(2.0),
        points: &[[0.0, 0.0, 0.0], [0.1, -0.05, 0.2]],
        ..RetimeLimits::default()
    };
    for options in [MotionOptions::default(), MotionOptions::algorithm1()] {
        let m = MotionSpline::new(&poses, None, &options).unwrap();
        // Long enough for three threads.
        assert!(time_knot_count(&m, &limits) >= 3 * MIN_CELLS_PER_THREAD);
        let one = retime(m.clone(), &limits).unwrap();
        for threads in [2, 3, 0] {
            let many = retime_on_threads(m.clone(), &limits, threads).unwrap();
            assert_eq!(one.knots(), many.knots(), "{threads} threads");
        }
        assert_eq!(m.retime(&limits).unwrap().knots(), one.knots());
    }
}

/// An error found in the rounds is the same on several threads as on one (here: ends at the
/// motion's own speed, which the limits do not allow), and the threads stop.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "heavy in debug builds: runs in the optimised pass of scripts/test.sh (cargo test --release)"
)]
fn threads_give_the_same_error() {
    let poses = long_motion(200);
    let limits = RetimeLimits {
        speed: Some(1e-3),
        start: study_core::Boundary::OwnSpeed,
        end: study_core::Boundary::OwnSpeed,
        ..RetimeLimits::default()
    };
    for options in [MotionOptions::default(), MotionOptions::algorithm1()] {
        let m = MotionSpline::new(&poses, None, &options).unwrap();
        assert!(time_knot_count(&m, &limits) >= 2 * MIN_CELLS_PER_THREAD);
        let one = retime(m.clone(), &limits).unwrap_err();
        for threads in [2, 3] {
            let many = retime_on_threads(m.clone(), &limits, threads).unwrap_err();
            assert_eq!(format!("{one}"), format!("{many}"), "{threads} threads");
        }
    }
}
