//! Retiming into caller storage and evaluating the retimed motion allocate nothing (a
//! counting global allocator for this test binary, as in `no_alloc.rs`).

use allocation_counter::measure;
use std::hint::black_box;
use study_core::{
    Motion, MotionCurve, MotionOptions, MotionSpline, NodeJets, Reparametrization, RetimeLimits,
    Retimed, TimeKnot, reparametrize_into, retime_into, retime_into_cached, time_knot_count,
};

use crate::common;

#[test]
fn retime_into_and_evaluation_do_not_allocate() {
    let poses = common::rifled_poses::<f64>(7);
    let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    let view = Motion::from_segments(m.segments(), m.image());
    let tool = [[0.0, 0.05, 0.1]];
    let limits = RetimeLimits {
        angular_speed: Some(1.0),
        angular_acceleration: Some(3.0),
        speed: Some(0.2),
        acceleration: Some(1.0),
        points: &tool,
        cells_per_piece: 8,
        ..RetimeLimits::default()
    };
    assert!(time_knot_count(&view, &limits) <= 256);
    let mut storage = [TimeKnot::<f64>::placeholder(); 256];
    let mut mats = [[[0.0; 4]; 4]; 16];
    let taus: [f64; 16] = core::array::from_fn(|i| i as f64 * 0.1);
    let info = measure(|| {
        let knots = retime_into(&view, &limits, &mut storage).unwrap();
        let r = Retimed::from_parts(view, knots).unwrap();
        let d = r.duration();
        for tau in taus {
            let tau = tau * d / 1.5;
            black_box(r.matrix(tau).unwrap());
            black_box(r.twist(tau).unwrap());
            black_box(r.body_twist(tau).unwrap());
            black_box(r.kinematics(tau, tool[0]).unwrap());
            black_box(r.time_law(tau).unwrap());
        }
        let scaled: [f64; 16] = core::array::from_fn(|i| taus[i] * d / 1.5);
        r.matrices_into(&scaled, &mut mats).unwrap();
        black_box(r.time_of(m.params()[2]).unwrap());
        // Errors do not allocate either.
        assert!(r.matrix(-1.0).is_err());
        let bad = RetimeLimits::<f64>::default();
        assert!(retime_into(&view, &bad, &mut []).is_err());
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    // With the nodes' jets in caller storage: no allocation, and the same law bit for bit.
    let mut cached = [TimeKnot::<f64>::placeholder(); 256];
    let mut jets = [NodeJets::<f64>::placeholder(); 256];
    let info = measure(|| {
        retime_into_cached(&view, &limits, &mut cached, &mut jets).unwrap();
        // Too little storage for the jets is an error, not a silent fallback.
        assert!(retime_into_cached(&view, &limits, &mut cached, &mut jets[..8]).is_err());
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    let n = time_knot_count(&view, &limits);
    let plain = retime_into(&view, &limits, &mut storage).unwrap();
    assert_eq!(plain, &cached[..n]);
    let mut storage = [TimeKnot::<f64>::placeholder(); 256];
    let info = measure(|| {
        let (knots, dev) = reparametrize_into(
            &view,
            Reparametrization::ArcLength([0.0; 3]),
            8,
            8,
            &mut storage,
        )
        .unwrap();
        black_box((knots.len(), dev));
    });
    assert_eq!(info.count_total, 0, "{info:?}");
}

/// The caller's storage of the nodes' jets: 328 bytes a node in f64 (two one-sided path jets
/// of 19 values each and their tags), as the documentation of `retime_into_cached` states.
#[test]
fn a_node_s_jets_take_328_bytes() {
    assert_eq!(core::mem::size_of::<study_core::NodeJets<f64>>(), 328);
}
