//! The batch functions (`*_into`) give bit for bit what the single-pose functions give, for
//! sorted and unsorted parameters, uniform and non-uniform knots, at the knots, the joints
//! and the ends (with their slack); and they neither panic nor extrapolate on bad input.

use study_core::{
    Error, ImageKind, Motion, MotionCurve, MotionOptions, MotionSpline, Real, Segment, Twist,
};

use crate::common;
use common::rifled_poses as poses;

/// Parameters over the range, every knot, the ends with and without slack, scrambled or not.
fn parameters<T: Real>(m: &impl MotionCurve<T>, knots: &[T], sorted: bool) -> Vec<T> {
    let (lo, hi) = m.parameter_range();
    let n = 2_000;
    let mut ts: Vec<T> = (0..n)
        .map(|k| T::from_f64(lo.to_f64() + (hi - lo).to_f64() * k as f64 / (n - 1) as f64))
        .chain(knots.iter().copied())
        .chain([lo, hi])
        .collect();
    // Just inside the slack at both ends.
    let slack = T::EPSILON * T::from_f64(4.0) * (lo.abs().max(hi.abs()) + (hi - lo));
    ts.extend([lo - slack, hi + slack]);
    ts.sort_by(|a, b| a.partial_cmp(b).unwrap());
    if !sorted {
        let len = ts.len();
        for i in 0..len {
            ts.swap(i, (i * 7919 + 13) % len);
        }
    }
    ts
}

fn same_as_single<T: Real>(m: &impl MotionCurve<T>, knots: &[T]) {
    let xs = [[T::ONE, T::ZERO, T::ZERO], [T::ZERO, T::HALF, T::TWO]];
    for sorted in [true, false] {
        let ts = parameters(m, knots, sorted);
        let n = ts.len();
        let mut mats = vec![[[T::ZERO; 4]; 4]; n];
        let mut studies = vec![[T::ZERO; 8]; n];
        let mut spatial = vec![Twist::default(); n];
        let mut body = vec![Twist::default(); n];
        let mut pts = vec![[T::ZERO; 3]; 2 * n];
        m.matrices_into(&ts, &mut mats).unwrap();
        m.study_into(&ts, &mut studies).unwrap();
        m.twists_into(&ts, false, &mut spatial).unwrap();
        m.twists_into(&ts, true, &mut body).unwrap();
        m.points_into(&ts, &xs, &mut pts).unwrap();
        for (k, &t) in ts.iter().enumerate() {
            let mat = m.matrix(t).unwrap();
            assert_eq!(mats[k], mat, "matrix at {t}");
            assert_eq!(studies[k], m.study(t).unwrap(), "study at {t}");
            assert_eq!(spatial[k], m.twist(t).unwrap(), "twist at {t}");
            assert_eq!(body[k], m.body_twist(t).unwrap(), "body twist at {t}");
            for (j, x) in xs.iter().enumerate() {
                let want: [T; 3] = core::array::from_fn(|r| {
                    mat[r][0] * x[0] + mat[r][1] * x[1] + mat[r][2] * x[2] + mat[r][3]
                });
                assert_eq!(pts[2 * k + j], want, "point {j} at {t}");
            }
        }
    }
}

fn check<T: Real>() {
    let data = poses::<T>(61);
    let uniform: Vec<T> = (0..data.len()).map(T::from_usize).collect();
    // Non-uniform knots: the guess from the parameter's place in the range misses.
    let skewed: Vec<T> = (0..data.len())
        .map(|i| {
            let s = i as f64;
            T::from_f64(s + 0.4 * (0.5 * s).sin() + 0.02 * s * s)
        })
        .collect();
    for (knots, options) in [
        (&uniform, MotionOptions::algorithm1()),
        (&skewed, MotionOptions::algorithm1()),
        (&uniform, MotionOptions::default()),
        (&skewed, MotionOptions::default()),
    ] {
        let m = MotionSpline::new(&data, Some(knots), &options).unwrap();
        same_as_single(&m, knots);
        // A borrowed motion over a part of the segments (segments 3..11 cover
        // t_6 .. t_22 of Algorithm 1, t_3 .. t_11 of the cubic).
        let part = Motion::from_segments(&m.segments()[3..11], m.image());
        let inner = match m.method() {
            study_core::Method::Qb => &knots[6..23],
            study_core::Method::Cubic => &knots[3..12],
        };
        same_as_single(&part, inner);
    }
}

#[test]
fn batch_equals_single_f64() {
    check::<f64>();
}

#[test]
fn batch_equals_single_f32() {
    check::<f32>();
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let data = poses::<f64>(21);
    let m = MotionSpline::new(&data, None, &MotionOptions::algorithm1()).unwrap();
    let mut out = [[[0.0; 4]; 4]; 4];
    for bad in [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1.0,
        20.5,
        f64::MAX,
    ] {
        let ts = [1.0, 2.0, bad, 3.0];
        assert!(matches!(
            m.matrices_into(&ts, &mut out),
            Err(Error::ParameterOutOfRange { .. })
        ));
    }
    // Overflowing `ts.len() * xs.len()` is a length mismatch.
    let xs = vec![[0.0; 3]; 3];
    let ts = [0.0; 2];
    assert!(matches!(
        m.points_into(&ts, &xs, &mut []),
        Err(Error::LengthMismatch { .. })
    ));
    // No segments: every parameter is out of range; no parameters: nothing to do.
    let empty = Motion::<f64>::from_segments(&[], ImageKind::Study);
    assert!(empty.matrices_into(&[0.0], &mut out[..1]).is_err());
    assert!(empty.matrices_into(&[], &mut []).is_ok());
    // Nonsense segments (all zero, or out of order): errors or numbers, never a panic.
    let zeros = [Segment::<f64>::placeholder(); 3];
    let z = Motion::from_segments(&zeros, ImageKind::Study);
    let ts = [0.0, -0.0, 1e-300, f64::NAN];
    let mut out4 = [[[0.0; 4]; 4]; 4];
    let _ = z.matrices_into(&ts, &mut out4);
    let mut reversed: Vec<Segment<f64>> = m.segments().to_vec();
    reversed.reverse();
    let r = Motion::from_segments(&reversed, ImageKind::Study);
    let ts: Vec<f64> = (0..200).map(|k| -5.0 + 0.17 * k as f64).collect();
    let mut out = vec![[[0.0; 4]; 4]; ts.len()];
    let mut tw = vec![Twist::default(); ts.len()];
    let mut st = vec![[0.0; 8]; ts.len()];
    for t in &ts {
        let _ = r.matrices_into(&[*t], &mut out[..1]);
    }
    let _ = r.matrices_into(&ts, &mut out);
    let _ = r.twists_into(&ts, true, &mut tw);
    let _ = r.study_into(&ts, &mut st);
}

#[test]
fn threads_give_the_one_thread_results_and_errors() {
    use study_core::{MIN_PER_THREAD, matrices_into_threads};
    let data = poses::<f64>(61);
    let m = MotionSpline::new(&data, None, &MotionOptions::algorithm1()).unwrap();
    let (lo, hi) = m.parameter_range();
    let n = 3 * MIN_PER_THREAD + 17;
    let mut ts: Vec<f64> = (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect();
    let mut one = vec![[[0.0; 4]; 4]; n];
    m.matrices_into(&ts, &mut one).unwrap();
    for threads in [0, 1, 2, 3, 5] {
        let mut many = vec![[[0.0; 4]; 4]; n];
        matrices_into_threads(&m, &ts, &mut many, threads).unwrap();
        assert_eq!(one, many, "{threads} threads");
    }
    // Out of range in the last part and in the second: the first in order is reported.
    ts[n - 5] = hi + 1.0;
    ts[MIN_PER_THREAD + 3] = lo - 2.0;
    let mut many = vec![[[0.0; 4]; 4]; n];
    let e = matrices_into_threads(&m, &ts, &mut many, 3).unwrap_err();
    assert_eq!(e, m.matrices_into(&ts, &mut one).unwrap_err());
    assert_eq!(e, Error::ParameterOutOfRange { value: lo - 2.0 });
    // A length mismatch.
    let e = matrices_into_threads(&m, &ts, &mut many[1..], 2).unwrap_err();
    assert!(matches!(e, Error::LengthMismatch { .. }));
}

#[test]
fn any_batch_function_on_threads_gives_its_one_thread_results() {
    use study_core::{MIN_PER_THREAD, batch_on_threads};
    let data = poses::<f64>(61);
    let m = MotionSpline::new(&data, None, &MotionOptions::algorithm1()).unwrap();
    let (lo, hi) = m.parameter_range();
    let n = 2 * MIN_PER_THREAD + 5;
    let mut ts: Vec<f64> = (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect();
    // Study points (one per parameter), point paths (two), body twists (one).
    let mut one = vec![[0.0; 8]; n];
    let mut many = vec![[0.0; 8]; n];
    m.study_into(&ts, &mut one).unwrap();
    batch_on_threads(&ts, &mut many, 1, 2, |t, o| m.study_into(t, o)).unwrap();
    assert_eq!(one, many);
    let xs = [[0.1, 0.0, 0.0], [0.0, 0.3, 0.2]];
    let mut one = vec![[0.0; 3]; 2 * n];
    let mut many = vec![[0.0; 3]; 2 * n];
    m.points_into(&ts, &xs, &mut one).unwrap();
    batch_on_threads(&ts, &mut many, 2, 2, |t, o| m.points_into(t, &xs, o)).unwrap();
    assert_eq!(one, many);
    let mut one = vec![Twist::default(); n];
    let mut many = vec![Twist::default(); n];
    m.twists_into(&ts, true, &mut one).unwrap();
    batch_on_threads(&ts, &mut many, 1, 2, |t, o| m.twists_into(t, true, o)).unwrap();
    assert_eq!(one, many);
    // The first error in order, and a mismatched output handed whole to the function.
    ts[n - 2] = f64::NAN;
    ts[MIN_PER_THREAD + 1] = hi + 3.0;
    let e = batch_on_threads(&ts, &mut many, 1, 2, |t, o| m.twists_into(t, true, o)).unwrap_err();
    assert_eq!(e, Error::ParameterOutOfRange { value: hi + 3.0 });
    let e =
        batch_on_threads(&ts, &mut many[1..], 1, 2, |t, o| m.twists_into(t, true, o)).unwrap_err();
    assert!(matches!(e, Error::LengthMismatch { .. }), "{e:?}");
}
