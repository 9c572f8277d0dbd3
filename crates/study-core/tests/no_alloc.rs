//! Evaluation allocates nothing.
//!
//! A counting global allocator (the `allocation-counter` crate: it wraps `System` and counts
//! the allocations of the current thread; the workspace forbids `unsafe` code, which a
//! `GlobalAlloc` implementation here would need) is installed for this test binary only. The
//! motions and buffers are built outside the measured closures; everything inside them must
//! not allocate, on success and on the error paths alike.

use allocation_counter::measure;
use std::hint::black_box;
use study_core::{
    CubicNode, MotionCurve, MotionOptions, MotionSpline, Real, Segment, Twist, build_motion_into,
};

use crate::common;
use common::rifled_poses as poses;

/// Every evaluation entry point of `m` at the parameters `ts`, into the given buffers.
fn evaluate_all<T: Real>(
    m: &impl MotionCurve<T>,
    ts: &[T],
    mats: &mut [[[T; 4]; 4]],
    studies: &mut [[T; 8]],
    twists: &mut [Twist<T>],
    pts: &mut [[T; 3]],
) {
    let xs = [[T::ONE, T::ZERO, T::ZERO], [T::ZERO, T::HALF, T::TWO]];
    for &t in ts {
        black_box(m.segment_index(t).unwrap());
        black_box(m.study(t).unwrap());
        black_box(m.study_point(t).unwrap());
        black_box(m.displacement(t).unwrap());
        black_box(m.matrix(t).unwrap());
        black_box(m.twist(t).unwrap());
        black_box(m.body_twist(t).unwrap());
        black_box(m.point(t, xs[1]).unwrap());
        let s = &m.segments()[m.segment_index(t).unwrap()];
        black_box(s.study(t));
        black_box(s.study_with_derivative(t));
        black_box(s.matrix(t).unwrap());
        black_box(s.twist(t).unwrap());
    }
    m.matrices_into(ts, mats).unwrap();
    m.study_into(ts, studies).unwrap();
    m.twists_into(ts, false, twists).unwrap();
    m.twists_into(ts, true, twists).unwrap();
    m.points_into(ts, &xs, pts).unwrap();
    // Error paths: out of range, not a number, length mismatch.
    let (lo, hi) = m.parameter_range();
    for bad in [lo - T::ONE, hi + T::ONE, T::from_f64(f64::NAN)] {
        assert!(m.matrix(bad).is_err() && m.twist(bad).is_err());
        let mut one = [[[T::ZERO; 4]; 4]];
        assert!(m.matrices_into(&[bad], &mut one).is_err());
    }
    assert!(m.matrices_into(ts, &mut mats[1..]).is_err());
    assert!(m.points_into(ts, &xs, &mut pts[1..]).is_err());
}

fn check<T: Real>() {
    for options in [MotionOptions::default(), MotionOptions::algorithm1()] {
        check_with::<T>(&options);
    }
}

/// Both constructions: the default cubic and the paper's Algorithm 1.
fn check_with<T: Real>(options: &MotionOptions<'_, T>) {
    let data = poses::<T>(41);
    let owned = MotionSpline::new(&data, None, options).unwrap();
    let params: Vec<T> = (0..data.len()).map(T::from_usize).collect();
    let mut storage = vec![Segment::<T>::placeholder(); owned.segments().len()];
    let mut scratch = vec![CubicNode::<T>::placeholder(); options.scratch_count(data.len())];
    let borrowed = build_motion_into(&data, &params, options, &mut storage, &mut scratch).unwrap();
    let (lo, hi) = owned.parameter_range();
    let n = 1_000;
    // Sorted, with every knot, then the same values in a scrambled order.
    let sorted: Vec<T> = (0..n)
        .map(|k| T::from_f64(lo.to_f64() + (hi - lo).to_f64() * k as f64 / (n - 1) as f64))
        .chain(params.iter().copied())
        .collect();
    let mut unsorted = sorted.clone();
    for i in 0..unsorted.len() {
        unsorted.swap(i, (i * 7919 + 13) % sorted.len());
    }
    let len = sorted.len();
    let mut mats = vec![[[T::ZERO; 4]; 4]; len];
    let mut studies = vec![[T::ZERO; 8]; len];
    let mut twists = vec![Twist::default(); len];
    let mut pts = vec![[T::ZERO; 3]; 2 * len];
    let info = measure(|| {
        for ts in [&sorted, &unsorted] {
            evaluate_all(&owned, ts, &mut mats, &mut studies, &mut twists, &mut pts);
            evaluate_all(
                &borrowed,
                ts,
                &mut mats,
                &mut studies,
                &mut twists,
                &mut pts,
            );
        }
    });
    assert_eq!(
        info.count_total, 0,
        "evaluation allocated {} times ({} bytes)",
        info.count_total, info.bytes_total
    );
}

#[test]
fn the_counter_sees_allocations() {
    let info = measure(|| {
        black_box(vec![0u8; 64]);
    });
    assert!(
        info.count_total >= 1,
        "the counting allocator is not installed"
    );
}

#[test]
fn evaluation_allocates_nothing_f64() {
    check::<f64>();
}

#[test]
fn evaluation_allocates_nothing_f32() {
    check::<f32>();
}
