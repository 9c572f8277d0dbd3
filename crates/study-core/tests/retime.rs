//! Retiming (issue 14): the retimed motion passes through the same poses in the same order,
//! never exceeds a limit on dense samples, is at rest at rest ends, scales with the limits as
//! it must, does not depend on the frames, and is within 5 % of an independently computed
//! time-optimal duration.

use crate::common;

use study_core::{
    Boundary, Displacement, Error, Method, Motion, MotionCurve, MotionOptions, MotionSpline, Real,
    RetimeLimits, TimeKnot, retime, retime_into, time_knot_count,
};

fn f<T: Real>(x: f64) -> T {
    T::from_f64(x)
}

/// A pick-and-place cycle: above the pick, down, up, across (turning the tool), down, up.
fn pick_and_place<T: Real>() -> Vec<Displacement<T>> {
    let pose = |angle: f64, p: [f64; 3]| {
        Displacement::from_axis_angle([f(0.05), f(0.03), f(1.0)], f(angle), p.map(f)).unwrap()
    };
    vec![
        pose(0.0, [0.4, -0.3, 0.30]),
        pose(0.05, [0.41, -0.3, 0.05]),
        pose(0.15, [0.4, -0.28, 0.30]),
        pose(0.8, [0.5, 0.0, 0.40]),
        pose(1.45, [0.4, 0.3, 0.32]),
        pose(1.55, [0.41, 0.31, 0.05]),
        pose(1.6, [0.4, 0.3, 0.30]),
    ]
}

/// A spatial motion with turning about changing axes.
fn tumbling<T: Real>() -> Vec<Displacement<T>> {
    (0..7)
        .map(|i| {
            let s = i as f64;
            Displacement::from_axis_angle(
                [f(0.2), f(0.3 + 0.1 * s), f(1.0)],
                f(0.4 * s),
                [f(0.3 * s), f(0.1 * s * s), f(0.05 * s)],
            )
            .unwrap()
        })
        .collect()
}

fn corpus() -> Vec<(&'static str, MotionSpline<f64>)> {
    let mut out = Vec::new();
    for (name, poses) in [
        ("pick-and-place", pick_and_place::<f64>()),
        ("tumbling", tumbling::<f64>()),
        ("rifled", common::rifled_poses::<f64>(9)),
    ] {
        out.push((
            name,
            MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap(),
        ));
        // Algorithm 1 loops on the pick-and-place data (the handedness of the relative
        // screws changes): that motion is no candidate for retiming.
        if name != "pick-and-place" {
            out.push((
                name,
                MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).unwrap(),
            ));
        }
    }
    out
}

const TOOL: [[f64; 3]; 2] = [[0.0, 0.0, 0.0], [0.0, 0.05, 0.15]];

fn robot_limits() -> RetimeLimits<'static, f64> {
    RetimeLimits {
        angular_speed: Some(1.5),
        angular_acceleration: Some(4.0),
        speed: Some(0.5),
        acceleration: Some(2.0),
        points: &TOOL,
        ..RetimeLimits::default()
    }
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The body points a retiming limits: those given, or the moving frame's origin.
fn limited_points<'a>(lim: &RetimeLimits<'a, f64>) -> &'a [[f64; 3]] {
    if lim.points.is_empty() {
        &[[0.0; 3]]
    } else {
        lim.points
    }
}

/// The limits angular speed, angular acceleration, speed, acceleration (`∞` where not given).
fn limit_values(lim: &RetimeLimits<'_, f64>) -> [f64; 4] {
    [
        lim.angular_speed,
        lim.angular_acceleration,
        lim.speed,
        lim.acceleration,
    ]
    .map(|l| l.unwrap_or(f64::INFINITY))
}

/// The largest ratio of every quantity to its limit over `per_piece` samples of every Bézier
/// piece of the motion, in the retimed time.
fn dense_ratios<M: MotionCurve<f64>, K: AsRef<[TimeKnot<f64>]>>(
    r: &study_core::Retimed<f64, M, K>,
    lim: &RetimeLimits<'_, f64>,
    per_piece: usize,
) -> [f64; 4] {
    let points = limited_points(lim);
    let [w, aw, v, a] = limit_values(lim);
    let mut worst = [0.0f64; 4];
    for seg in r.motion().segments() {
        for piece in seg.pieces() {
            let (t0, t1) = piece.interval();
            let (a0, a1) = (r.time_of(t0).unwrap(), r.time_of(t1).unwrap());
            for i in 0..=per_piece {
                let tau = a0 + (a1 - a0) * i as f64 / per_piece as f64;
                for x in points {
                    let k = r.kinematics(tau, *x).unwrap();
                    worst[0] = worst[0].max(norm(k.angular_velocity) / w);
                    worst[1] = worst[1].max(norm(k.angular_acceleration) / aw);
                    worst[2] = worst[2].max(norm(k.velocity) / v);
                    worst[3] = worst[3].max(norm(k.acceleration) / a);
                }
            }
        }
    }
    worst
}

#[test]
fn dense_samples_never_exceed_a_limit() {
    let lim = robot_limits();
    for (name, m) in corpus() {
        let r = m.retime(&lim).unwrap();
        let worst = dense_ratios(&r, &lim, 4096);
        println!(
            "{name} {:?}: duration {:.4}, largest ratios {worst:?}",
            m.method(),
            r.duration()
        );
        for w in worst {
            assert!(w <= 1.0 + 1e-9, "{name}: {worst:?}");
        }
        // Some limit binds somewhere (the law is not needlessly slow).
        assert!(
            worst.iter().cloned().fold(0.0, f64::max) > 0.99,
            "{name}: {worst:?}"
        );
    }
}

/// Four limited body points at joints are ten pairs a node, more than the profile forms as
/// scalars: its caps, lines and edges are then computed from the vectors at every step (the
/// Algorithm 1 motions' caps here). The law is the one of a single point (the same
/// constraints, four times) to rounding, and holds on dense samples.
#[test]
fn many_limited_points_give_the_law_of_one() {
    let x = [0.1, -0.05, 0.2];
    let one = [x];
    let four = [x; 4];
    for (name, m) in corpus() {
        let lim1 = RetimeLimits {
            points: &one,
            ..robot_limits()
        };
        let lim4 = RetimeLimits {
            points: &four,
            ..robot_limits()
        };
        let (r1, r4) = (m.retime(&lim1).unwrap(), m.retime(&lim4).unwrap());
        let rel = (r4.duration() / r1.duration() - 1.0).abs();
        assert!(rel < 1e-6, "{name}: {} vs {}", r4.duration(), r1.duration());
        let per_piece = if cfg!(debug_assertions) { 64 } else { 1024 };
        for w in dense_ratios(&r4, &lim4, per_piece) {
            assert!(w <= 1.0 + 1e-9, "{name}: {w}");
        }
    }
}

#[test]
fn the_same_poses_in_the_same_order() {
    let lim = robot_limits();
    for (name, m) in corpus() {
        let r = m.retime(&lim).unwrap();
        let mut last = -1.0;
        for (t, pose) in m.params().iter().zip(m.poses()) {
            let tau = r.time_of(*t).unwrap();
            assert!(tau > last, "{name}: knot times not increasing");
            last = tau;
            // The time law reaches t_i exactly at its node, so the pose is the motion's own.
            assert_eq!(r.time_law(tau).unwrap()[0], *t, "{name}");
            assert_eq!(r.matrix(tau).unwrap(), m.matrix(*t).unwrap(), "{name}");
            assert!(
                r.displacement(tau).unwrap().approx_eq(pose, 1e-12),
                "{name}"
            );
        }
        assert_eq!(last, r.duration());
        // The law is increasing between the knots (the motion never runs backwards).
        let n = 20_000;
        let mut prev = f64::NEG_INFINITY;
        for i in 0..=n {
            let [t, rate, _] = r.time_law(r.duration() * i as f64 / n as f64).unwrap();
            assert!(t >= prev && rate >= 0.0, "{name}");
            prev = t;
        }
    }
}

#[test]
fn rest_to_rest_ends_have_zero_twist() {
    let lim = robot_limits();
    for (name, m) in corpus() {
        let r = m.retime(&lim).unwrap();
        for tau in [0.0, r.duration()] {
            assert_eq!(r.twist(tau).unwrap().norm(), 0.0, "{name}");
            assert_eq!(r.body_twist(tau).unwrap().norm(), 0.0, "{name}");
            let k = r.kinematics(tau, TOOL[1]).unwrap();
            assert_eq!(norm(k.velocity), 0.0);
        }
    }
}

#[test]
fn kinematics_agree_with_twists_and_finite_differences() {
    let lim = robot_limits();
    for (name, m) in corpus() {
        let r = m.retime(&lim).unwrap();
        let d = r.duration();
        let x = TOOL[1];
        // Velocity of x from the kernel's spatial twist: v + ω × X.
        let vel = |tau: f64| {
            let xi = r.twist(tau).unwrap();
            let p = r.point(tau, x).unwrap();
            let (w, v) = (xi.angular, xi.linear);
            (
                w,
                [
                    v[0] + w[1] * p[2] - w[2] * p[1],
                    v[1] + w[2] * p[0] - w[0] * p[2],
                    v[2] + w[0] * p[1] - w[1] * p[0],
                ],
            )
        };
        let h = 1e-6 * d;
        for i in 1..200 {
            let tau = d * (i as f64 + 0.37) / 200.0;
            let k = r.kinematics(tau, x).unwrap();
            let (w, v) = vel(tau);
            for c in 0..3 {
                assert!((k.angular_velocity[c] - w[c]).abs() < 1e-9, "{name}");
                assert!((k.velocity[c] - v[c]).abs() < 1e-9, "{name}");
            }
            let ((w0, v0), (w1, v1)) = (vel(tau - h), vel(tau + h));
            for c in 0..3 {
                let dw = (w1[c] - w0[c]) / (2.0 * h);
                let dv = (v1[c] - v0[c]) / (2.0 * h);
                assert!(
                    (k.angular_acceleration[c] - dw).abs() < 1e-4 * (1.0 + dw.abs()),
                    "{name} {tau}: {} vs {dw}",
                    k.angular_acceleration[c]
                );
                assert!(
                    (k.acceleration[c] - dv).abs() < 1e-4 * (1.0 + dv.abs()),
                    "{name} {tau}: {} vs {dv}",
                    k.acceleration[c]
                );
            }
        }
    }
}

fn scaled(l: &RetimeLimits<'static, f64>, k: f64) -> RetimeLimits<'static, f64> {
    RetimeLimits {
        angular_speed: l.angular_speed.map(|v| v * k),
        angular_acceleration: l.angular_acceleration.map(|v| v * k),
        speed: l.speed.map(|v| v * k),
        acceleration: l.acceleration.map(|v| v * k),
        ..*l
    }
}

#[test]
fn scaling_the_limits_scales_the_duration() {
    let speeds = RetimeLimits {
        angular_speed: Some(1.5),
        speed: Some(0.5),
        points: &TOOL,
        ..RetimeLimits::default()
    };
    let accels = RetimeLimits {
        angular_acceleration: Some(4.0),
        acceleration: Some(2.0),
        points: &TOOL,
        ..RetimeLimits::default()
    };
    for (name, m) in corpus() {
        for (lim, power) in [(speeds, 1.0), (accels, 0.5)] {
            let base = m.retime(&lim).unwrap().duration();
            // A power of two scales every number exactly.
            let four = m.retime(&scaled(&lim, 4.0)).unwrap().duration();
            let want = base / 4f64.powf(power);
            assert!(
                (four - want).abs() <= 1e-12 * want,
                "{name}: {four} vs {want}"
            );
            let three = m.retime(&scaled(&lim, 3.0)).unwrap().duration();
            let want = base / 3f64.powf(power);
            assert!(
                (three - want).abs() <= 1e-6 * want,
                "{name}: {three} vs {want}"
            );
        }
    }
}

#[test]
fn a_change_of_frames_gives_the_same_time_law() {
    let fixed = Displacement::from_axis_angle([0.3, -1.0, 0.4], 0.9, [1.0, -2.0, 0.5]).unwrap();
    let moving = Displacement::from_axis_angle([1.0, 0.2, 0.1], -0.6, [0.1, 0.05, -0.2]).unwrap();
    let inv = moving.inverse();
    let moved: Vec<[f64; 3]> = TOOL.iter().map(|x| inv.transform_point(*x)).collect();
    let lim = robot_limits();
    let lim2 = RetimeLimits {
        points: &moved,
        ..lim
    };
    for (options, name) in [
        (MotionOptions::default(), "cubic"),
        (MotionOptions::algorithm1(), "qb"),
    ] {
        for poses in [pick_and_place::<f64>(), tumbling::<f64>()] {
            if name == "qb"
                && poses.len() == pick_and_place::<f64>().len()
                && poses[0] == pick_and_place::<f64>()[0]
            {
                continue; // Algorithm 1 loops on these data (see `corpus`).
            }
            let other: Vec<_> = poses.iter().map(|p| fixed * *p * moving).collect();
            let a = MotionSpline::new(&poses, None, &options).unwrap();
            let b = MotionSpline::new(&other, None, &options).unwrap();
            let (ra, rb) = (a.retime(&lim).unwrap(), b.retime(&lim2).unwrap());
            // Equal up to the rounding of the two constructions (and of the decisions it can
            // tip at the certificate's threshold).
            let rel = (ra.duration() - rb.duration()).abs() / ra.duration();
            assert!(rel < 1e-8, "{name}: {} vs {}", ra.duration(), rb.duration());
            for (x, y) in ra.knots().iter().zip(rb.knots()) {
                assert_eq!(x.parameter(), y.parameter());
                assert!((x.time() - y.time()).abs() < 1e-8 * ra.duration(), "{name}");
                assert!(
                    (x.rate() - y.rate()).abs() < 1e-7 * (1.0 + x.rate()),
                    "{name}"
                );
            }
        }
    }
}

/// `(a, b, velocity limit, acceleration limit)`: the constraint `|b| ṡ ≤ V`, `|a u + b σ| ≤ A`.
type Pair = ([f64; 3], [f64; 3], f64, f64);

/// An independent fine-grid time-optimal duration: poses sampled at `n + 1` parameters of
/// every knot interval, derivatives by finite differences of the pose matrices, the largest
/// admissible `u = ṡ²` by bisection on the feasibility of all acceleration limits, forward and
/// backward passes, and the time `Σ 2 h / (ṡ_k + ṡ_{k+1})`.
fn reference_duration(m: &MotionSpline<f64>, lim: &RetimeLimits<'_, f64>, n: usize) -> f64 {
    let params = m.params();
    let mut ts: Vec<f64> = Vec::new();
    let eps = 1e-5;
    let mats = |t: f64| m.matrix(t).unwrap();
    // (a, b) pairs with their limits (velocity, acceleration) at every node; at a knot, the
    // pairs of both knot intervals (the derivatives may jump there).
    let mut data: Vec<Vec<Pair>> = Vec::new();
    for (i, w) in params.windows(2).enumerate() {
        for j in 0..=n {
            let t = if j == n {
                w[1]
            } else {
                w[0] + (w[1] - w[0]) * j as f64 / n as f64
            };
            // Differences inside the knot interval: central, shifted inward at its ends.
            let c = t.clamp(w[0] + eps, w[1] - eps);
            let (m0, m1, m2) = (mats(c - eps), mats(c), mats(c + eps));
            let d1 = |r: usize, k: usize| (m2[r][k] - m0[r][k]) / (2.0 * eps);
            let d2 = |r: usize, k: usize| (m2[r][k] - 2.0 * m1[r][k] + m0[r][k]) / (eps * eps);
            // At an end, the values at t from the Taylor expansion about c.
            let dt = t - c;
            let dr1 = |r: usize, k: usize| d1(r, k) + d2(r, k) * dt;
            let m = mats(t);
            // ω from R' Rᵀ, ω' from R'' Rᵀ (skew parts).
            let skew = |g: &dyn Fn(usize, usize) -> f64| {
                let x = |i: usize, j: usize| (0..3).map(|k| g(i, k) * m[j][k]).sum::<f64>();
                [
                    (x(2, 1) - x(1, 2)) / 2.0,
                    (x(0, 2) - x(2, 0)) / 2.0,
                    (x(1, 0) - x(0, 1)) / 2.0,
                ]
            };
            let w = skew(&dr1);
            let dw = skew(&d2);
            let mut row = vec![(
                dw,
                w,
                lim.angular_speed.unwrap_or(f64::INFINITY),
                lim.angular_acceleration.unwrap_or(f64::INFINITY),
            )];
            if lim.speed.is_some() || lim.acceleration.is_some() {
                let pts: &[[f64; 3]] = if lim.points.is_empty() {
                    &[[0.0; 3]]
                } else {
                    lim.points
                };
                for x in pts {
                    let v = [0, 1, 2]
                        .map(|r| (0..3).map(|k| dr1(r, k) * x[k]).sum::<f64>() + dr1(r, 3));
                    let a =
                        [0, 1, 2].map(|r| (0..3).map(|k| d2(r, k) * x[k]).sum::<f64>() + d2(r, 3));
                    row.push((
                        a,
                        v,
                        lim.speed.unwrap_or(f64::INFINITY),
                        lim.acceleration.unwrap_or(f64::INFINITY),
                    ));
                }
            }
            if j == 0 && i > 0 {
                data.last_mut().unwrap().extend(row);
            } else {
                ts.push(t);
                data.push(row);
            }
        }
    }
    // σ bounds at u: the roots of |b|² σ² + 2 (a·b) u σ + |a|² u² - A² = 0.
    let bounds = |row: &Vec<Pair>, u: f64| -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (a, b, vl, al) in row {
            let bb = b.iter().map(|x| x * x).sum::<f64>();
            if bb.sqrt() * u.sqrt() > *vl {
                return None;
            }
            if al.is_finite() {
                let ab = (0..3).map(|k| a[k] * b[k]).sum::<f64>();
                let aa = a.iter().map(|x| x * x).sum::<f64>();
                let (qa, qb, qc) = (bb, 2.0 * ab * u, aa * u * u - al * al);
                let disc = qb * qb - 4.0 * qa * qc;
                if disc < 0.0 {
                    return None;
                }
                lo = lo.max((-qb - disc.sqrt()) / (2.0 * qa));
                hi = hi.min((-qb + disc.sqrt()) / (2.0 * qa));
            }
        }
        (lo <= hi).then_some((lo, hi))
    };
    let umax: Vec<f64> = data
        .iter()
        .map(|row| {
            let (mut lo, mut hi) = (0.0, 1.0);
            while bounds(row, hi).is_some() {
                hi *= 2.0;
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if bounds(row, mid).is_some() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            lo
        })
        .collect();
    let k = ts.len();
    let mut u = vec![0.0; k];
    for i in 1..k {
        let s = bounds(&data[i - 1], u[i - 1]).map_or(0.0, |b| b.1);
        u[i] = umax[i].min((u[i - 1] + 2.0 * (ts[i] - ts[i - 1]) * s).max(0.0));
    }
    u[k - 1] = 0.0;
    for i in (0..k - 1).rev() {
        let s = bounds(&data[i + 1], u[i + 1]).map_or(0.0, |b| b.0);
        u[i] = u[i].min((u[i + 1] - 2.0 * (ts[i + 1] - ts[i]) * s).max(0.0));
    }
    (0..k - 1)
        .map(|i| 2.0 * (ts[i + 1] - ts[i]) / (u[i].sqrt() + u[i + 1].sqrt()))
        .sum()
}

#[test]
fn within_five_percent_of_an_independent_time_optimal_reference() {
    let lim = robot_limits();
    for (name, m) in corpus() {
        let r = m.retime(&lim).unwrap();
        let reference = reference_duration(&m, &lim, 2000);
        let rel = r.duration() / reference - 1.0;
        println!(
            "{name} {:?}: duration {:.5}, reference {reference:.5} ({:+.2} %)",
            m.method(),
            r.duration(),
            100.0 * rel
        );
        assert!(rel.abs() < 0.05, "{name}: {} vs {reference}", r.duration());
    }
}

/// Long motions (512 segments or more) take the coarsest automatic resolution, one cell a piece
/// for the cubic construction and Algorithm 1's `AUTO_MIN_CELLS_PER_PIECE_QB`, with the larger
/// margin of the profile there: they still never exceed a limit on dense samples and stay
/// within 5 % of the independent reference (at 2 cells a piece the long Algorithm 1 motion
/// here was 9.7 % slower than the reference).
#[test]
fn long_motions_at_the_coarsest_resolution() {
    let lim = robot_limits();
    let wandering: Vec<Displacement<f64>> = (0..530)
        .map(|i| {
            let s = i as f64;
            Displacement::from_axis_angle(
                [(0.03 * s).sin(), (0.021 * s).cos(), 1.0],
                0.9 * (0.013 * s).sin(),
                [0.5 * (0.011 * s).sin(), 0.4 * (0.017 * s).cos(), 0.002 * s],
            )
            .unwrap()
        })
        .collect();
    for (name, poses, options) in [
        (
            "rifled",
            common::rifled_poses::<f64>(520),
            MotionOptions::default(),
        ),
        ("wandering", wandering, MotionOptions::default()),
        // (Algorithm 1's segments span two knot intervals.)
        (
            "rifled, Algorithm 1",
            common::rifled_poses::<f64>(1031),
            MotionOptions::algorithm1(),
        ),
    ] {
        let m = MotionSpline::new(&poses, None, &options).unwrap();
        let segments = m.segments().len();
        assert!(segments >= 512, "{name}: {segments}");
        let per_piece = if m.method() == Method::Cubic {
            1
        } else {
            study_core::motion::retime::AUTO_MIN_CELLS_PER_PIECE_QB
        };
        assert_eq!(
            time_knot_count(&m, &lim),
            2 * segments * per_piece + 1,
            "{name}"
        );
        let r = m.retime(&lim).unwrap();
        let worst = dense_ratios(&r, &lim, 64);
        assert!(worst.iter().all(|w| *w <= 1.0 + 1e-9), "{name}: {worst:?}");
        // Some limit binds: the law is not merely slow.
        assert!(worst.iter().any(|w| *w > 0.97), "{name}: {worst:?}");
        let reference = reference_duration(&m, &lim, if cfg!(debug_assertions) { 8 } else { 32 });
        let rel = r.duration() / reference - 1.0;
        println!(
            "{name} ({segments} segments): duration {:.5}, reference {reference:.5} ({:+.2} %)",
            r.duration(),
            100.0 * rel
        );
        assert!(rel.abs() < 0.05, "{name}: {} vs {reference}", r.duration());
    }
}

#[test]
fn ends_at_the_motions_own_speed() {
    let poses = pick_and_place::<f64>();
    let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    // Limits the motion's own speed (one pose a unit of time) meets at its ends.
    let lim = RetimeLimits {
        start: Boundary::OwnSpeed,
        end: Boundary::OwnSpeed,
        ..scaled(&robot_limits(), 4.0)
    };
    let r = m.retime(&lim).unwrap();
    let d = r.duration();
    for (tau, t) in [(0.0, m.params()[0]), (d, *m.params().last().unwrap())] {
        let [tt, rate, _] = r.time_law(tau).unwrap();
        assert_eq!(tt, t);
        assert_eq!(rate, 1.0);
        let (a, b) = (r.twist(tau).unwrap(), m.twist(t).unwrap());
        assert_eq!(a, b);
    }
    let worst = dense_ratios(&r, &lim, 4096);
    assert!(worst.iter().all(|w| *w <= 1.0 + 1e-9), "{worst:?}");
    // Too slow for the motion's own speed at its ends: an error, not a violation.
    let tight = RetimeLimits {
        speed: Some(0.01),
        ..lim
    };
    assert!(matches!(
        m.retime(&tight),
        Err(Error::RetimeInfeasible { .. })
    ));
}

#[test]
fn bad_limits_are_errors() {
    let poses = pick_and_place::<f64>();
    let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    let none = RetimeLimits::<f64>::default();
    assert!(matches!(m.retime(&none), Err(Error::InvalidLimits { .. })));
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let l = RetimeLimits {
            speed: Some(bad),
            ..robot_limits()
        };
        assert!(
            matches!(m.retime(&l), Err(Error::InvalidLimits { .. })),
            "{bad}"
        );
    }
    for bad in [f64::NAN, f64::MAX, -1e300, 1e145] {
        let far_point = [[0.5, bad, 0.0]];
        let l = RetimeLimits {
            points: &far_point,
            ..robot_limits()
        };
        assert!(
            matches!(m.retime(&l), Err(Error::InvalidLimits { .. })),
            "{bad}"
        );
    }
    let far_enough = [[0.5, 1e6, 0.0]];
    let l = RetimeLimits {
        points: &far_enough,
        ..robot_limits()
    };
    assert!(m.retime(&l).is_ok());
    // 0 cells a piece: automatic; more than 4096: refused.
    let l = RetimeLimits {
        cells_per_piece: 4097,
        ..robot_limits()
    };
    assert!(matches!(m.retime(&l), Err(Error::InvalidLimits { .. })));
    // Angular limits only on a pure translation: nothing bounds the speed.
    let slide: Vec<Displacement<f64>> = (0..4)
        .map(|i| Displacement::from_axis_angle([0.0, 0.0, 1.0], 0.0, [i as f64, 0.0, 0.0]).unwrap())
        .collect();
    let s = MotionSpline::new(&slide, None, &MotionOptions::default()).unwrap();
    let l = RetimeLimits {
        angular_speed: Some(1.0),
        angular_acceleration: Some(1.0),
        ..RetimeLimits::default()
    };
    assert!(matches!(s.retime(&l), Err(Error::RetimeInfeasible { .. })));
    // The same with a speed limit is fine.
    let l = RetimeLimits {
        speed: Some(1.0),
        ..l
    };
    let r = s.retime(&l).unwrap();
    // Rest to rest at speed 1 with unlimited acceleration: a little over the distance 3.
    assert!(
        r.duration() >= 3.0 && r.duration() < 3.2,
        "{}",
        r.duration()
    );
}

/// Limits on a body point that stands still (on the axis of a motion about a fixed axis, or
/// the moving frame's origin at the centre of a motion about a fixed point) bind nothing: its
/// computed velocity is rounding, which the profile must not take for a speed (it did: a
/// path speed of 10^7 and 48 rounds of repairs, 22 s for five poses, found by the fuzz
/// target `retime`, then a misleading error). With a limit that binds the motion retimes.
#[test]
fn limits_on_a_point_that_stands_still_bind_nothing() {
    let unbounded = |r: Result<_, Error>| matches!(r, Err(Error::RetimeInfeasible { reason, .. }) if reason.contains("unbounded"));
    // About the fixed axis (1, 1, 1) through the origin; the point (2, 2, 2) is on it.
    let about_axis: Vec<Displacement<f64>> = [0.0, 0.3, 0.7, 1.2, 1.5]
        .iter()
        .map(|a| Displacement::from_axis_angle([1.0, 1.0, 1.0], *a, [0.0; 3]).unwrap())
        .collect();
    let on_axis = [[2.0, 2.0, 2.0]];
    // About the fixed point c, the moving frame's origin, about changing axes.
    let c = [0.3, -0.2, 0.5];
    let about_point: Vec<Displacement<f64>> = (0..6)
        .map(|i| {
            let s = f64::from(i);
            Displacement::from_axis_angle([0.2, 0.3 + 0.1 * s, 1.0], 0.4 * s, c).unwrap()
        })
        .collect();
    for options in [MotionOptions::default(), MotionOptions::algorithm1()] {
        let axis = MotionSpline::new(&about_axis, None, &options).unwrap();
        let point = MotionSpline::new(&about_point, None, &options)
            .unwrap_or_else(|e| panic!("{options:?}: {e}"));
        let tool = RetimeLimits {
            speed: Some(0.5),
            acceleration: Some(2.0),
            points: &on_axis,
            ..RetimeLimits::default()
        };
        assert!(unbounded(axis.retime(&tool).map(|_| ())), "{options:?}");
        let origin = RetimeLimits {
            speed: Some(0.5),
            acceleration: Some(2.0),
            ..RetimeLimits::default()
        };
        assert!(unbounded(point.retime(&origin).map(|_| ())), "{options:?}");
        // With an angular limit the motion about the point retimes, within every limit.
        let turning = RetimeLimits {
            angular_speed: Some(1.0),
            ..origin
        };
        let r = point.retime(&turning).unwrap();
        let worst = dense_ratios(&r, &turning, 256);
        assert!(worst.iter().all(|w| *w <= 1.0 + 1e-9), "{worst:?}");
        // The turn of 2 rad at 1 rad/s at most, from rest to rest.
        assert!(r.duration() > 2.0, "{}", r.duration());
    }
}

#[test]
fn caller_storage_gives_the_same_law() {
    let poses = tumbling::<f64>();
    let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    let lim = robot_limits();
    let view = Motion::from_segments(m.segments(), m.image());
    let n = time_knot_count(&view, &lim);
    let mut storage = [TimeKnot::placeholder(); 512];
    assert!(n <= storage.len());
    let small = &mut storage[..n - 1];
    assert!(matches!(
        retime_into(&view, &lim, small),
        Err(Error::CapacityExceeded { .. })
    ));
    let knots = retime_into(&view, &lim, &mut storage).unwrap();
    assert_eq!(knots.len(), n);
    let owned = retime(m.clone(), &lim).unwrap();
    assert_eq!(knots, owned.knots());
    let borrowed = study_core::Retimed::from_parts(view, knots).unwrap();
    let tau = 0.3 * owned.duration();
    assert_eq!(borrowed.matrix(tau).unwrap(), owned.matrix(tau).unwrap());
    let mut out = [[[0.0; 4]; 4]; 3];
    borrowed
        .matrices_into(&[0.0, tau, owned.duration()], &mut out)
        .unwrap();
    assert_eq!(out[1], owned.matrix(tau).unwrap());
    let xs = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.2]];
    let mut pts = [[0.0; 3]; 6];
    borrowed
        .points_into(&[0.0, tau, owned.duration()], &xs, &mut pts)
        .unwrap();
    assert_eq!(pts[3], owned.point(tau, xs[1]).unwrap());
    assert!(borrowed.points_into(&[0.0], &xs, &mut pts).is_err());
    let c = borrowed.study(tau).unwrap();
    let q = study_core::Biquaternion::from_array(c)
        .to_displacement()
        .unwrap();
    assert!(q.approx_eq(&owned.displacement(tau).unwrap(), 1e-12));
    // A law that does not fit the motion is refused.
    assert!(study_core::Retimed::from_parts(view, &knots[..n - 1]).is_err());
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "heavy in debug builds: runs in the optimised pass of scripts/test.sh (cargo test --release)"
)]
fn f32_retiming_respects_the_limits() {
    let poses = pick_and_place::<f32>();
    let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    let tool = [[0.0f32, 0.05, 0.15]];
    let lim = RetimeLimits {
        angular_speed: Some(1.5f32),
        angular_acceleration: Some(4.0),
        speed: Some(0.5),
        acceleration: Some(2.0),
        points: &tool,
        ..RetimeLimits::default()
    };
    let r = m.retime(&lim).unwrap();
    let r64 = MotionSpline::new(&pick_and_place::<f64>(), None, &MotionOptions::default())
        .unwrap()
        .retime(&RetimeLimits {
            points: &[[0.0, 0.05, 0.15]],
            ..robot_limits()
        })
        .unwrap();
    // The repairs of the f32 law tip differently at the certificate's threshold.
    let rel = (r.duration() as f64 / r64.duration() - 1.0).abs();
    assert!(rel < 1e-2, "{} vs {}", r.duration(), r64.duration());
    let d = r.duration();
    for i in 0..=4000 {
        let k = r.kinematics(d * i as f32 / 4000.0, tool[0]).unwrap();
        let n = |v: [f32; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!(n(k.angular_velocity) <= 1.5 * (1.0 + 1e-4));
        assert!(n(k.angular_acceleration) <= 4.0 * (1.0 + 1e-4));
        assert!(n(k.velocity) <= 0.5 * (1.0 + 1e-4));
        assert!(n(k.acceleration) <= 2.0 * (1.0 + 1e-4));
    }
}

/// The realistic corpus (`tests/data/corpus`, the files with their poses inline and at most
/// 120 of them; 30 in debug builds), both constructions (Algorithm 1 where it builds; on these
/// data it builds none, its gate rejects them): limits at half of the
/// motion's own largest angular speed and origin speed, accelerations that reach them in a
/// knot interval; the retimed motion passes the poses in order, stays within every limit on
/// dense samples (4,096 a piece in release builds, 256 in debug builds) and is within 5 % of
/// the independent reference.
#[test]
fn the_realistic_corpus() {
    let per_piece = if cfg!(debug_assertions) { 256 } else { 4096 };
    // The corpus is not packaged with the crate (Cargo.toml's `include`): skip without it.
    let Ok(entries) = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/corpus"))
    else {
        println!("tests/data/corpus not found: skipped");
        return;
    };
    let mut dir: Vec<_> = entries.map(|e| e.unwrap().path()).collect();
    dir.sort();
    let mut count = 0;
    for path in dir {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let Some(poses) = v["poses"].as_array() else {
            continue;
        };
        // Debug builds take the smaller motions only (the release run takes them all).
        if poses.len() > if cfg!(debug_assertions) { 30 } else { 120 } {
            continue;
        }
        let poses: Vec<Displacement<f64>> = poses
            .iter()
            .map(|m| {
                let m: [[f64; 4]; 4] = serde_json::from_value(m.clone()).unwrap();
                Displacement::from_matrix(&m).unwrap()
            })
            .collect();
        let times: Vec<f64> = serde_json::from_value(v["times"].clone()).unwrap();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        for options in [MotionOptions::default(), MotionOptions::algorithm1()] {
            let Ok(m) = MotionSpline::new(&poses, Some(&times), &options) else {
                continue;
            };
            let (t0, tn) = m.parameter_range();
            let (mut w, mut v) = (0.0f64, 0.0f64);
            for i in 0..=2000 {
                let xi = m.twist(t0 + (tn - t0) * i as f64 / 2000.0).unwrap();
                let p = m
                    .point(t0 + (tn - t0) * i as f64 / 2000.0, [0.0; 3])
                    .unwrap();
                let (a, l) = (xi.angular, xi.linear);
                w = w.max(norm(a));
                v = v.max(norm([
                    l[0] + a[1] * p[2] - a[2] * p[1],
                    l[1] + a[2] * p[0] - a[0] * p[2],
                    l[2] + a[0] * p[1] - a[1] * p[0],
                ]));
            }
            let step = (tn - t0) / (times.len() - 1) as f64;
            let lim = RetimeLimits {
                angular_speed: (w > 1e-9).then_some(0.5 * w),
                angular_acceleration: (w > 1e-9).then_some(2.0 * w / step),
                speed: (v > 1e-9).then_some(0.5 * v),
                acceleration: (v > 1e-9).then_some(2.0 * v / step),
                ..RetimeLimits::default()
            };
            let r = m
                .retime(&lim)
                .unwrap_or_else(|e| panic!("{name} {:?}: {e}", m.method()));
            let mut last = -1.0;
            for (t, pose) in m.params().iter().zip(m.poses()) {
                let tau = r.time_of(*t).unwrap();
                assert!(tau > last, "{name}");
                last = tau;
                assert!(r.displacement(tau).unwrap().approx_eq(pose, 1e-9), "{name}");
            }
            assert_eq!(r.twist(0.0).unwrap().norm(), 0.0);
            assert_eq!(r.twist(r.duration()).unwrap().norm(), 0.0);
            let worst = dense_ratios(&r, &lim, per_piece);
            assert!(worst.iter().all(|x| *x <= 1.0 + 1e-9), "{name}: {worst:?}");
            let reference = reference_duration(&m, &lim, 400);
            let rel = r.duration() / reference - 1.0;
            println!(
                "{name} {:?}: {} poses, duration {:.4} (reference {reference:.4}, {:+.2} %), largest ratios {worst:.4?}",
                m.method(),
                poses.len(),
                r.duration(),
                100.0 * rel
            );
            assert!(
                rel.abs() < 0.05,
                "{name} {:?}: {} vs {reference}",
                m.method(),
                r.duration()
            );
            count += 1;
        }
    }
    assert!(
        count >= if cfg!(debug_assertions) { 8 } else { 20 },
        "{count} motions"
    );
}

#[test]
fn arc_length_and_angle_reparametrizations_have_constant_speed() {
    use study_core::Reparametrization;
    for (name, m) in corpus() {
        for kind in [
            Reparametrization::ArcLength([0.0, 0.05, 0.15]),
            Reparametrization::Angle,
        ] {
            if name == "pick-and-place" && kind == Reparametrization::Angle {
                // Its turning almost stops (a few hundredths of a radian between the first
                // poses): the angle is a poor clock there. Checked: the law is refused or slow.
                let (t0, tn) = m.parameter_range();
                let slowest = (0..=1000)
                    .map(|i| norm(m.twist(t0 + (tn - t0) * i as f64 / 1000.0).unwrap().angular))
                    .fold(f64::INFINITY, f64::min);
                assert!(slowest < 0.02, "{slowest}");
                continue;
            }
            let (r, dev) = m
                .reparametrize(kind, 1e-6)
                .unwrap_or_else(|e| panic!("{name} {kind:?}: {e}"));
            assert!(dev <= 1e-6);
            // Dense check of the speed (independent: the kernel's twists).
            let d = r.duration();
            let mut worst = 0.0f64;
            for i in 0..=20_000 {
                let tau = d * i as f64 / 20_000.0;
                let xi = r.twist(tau).unwrap();
                let s = match kind {
                    Reparametrization::ArcLength(x) => {
                        let p = r.point(tau, x).unwrap();
                        let (w, v) = (xi.angular, xi.linear);
                        norm([
                            v[0] + w[1] * p[2] - w[2] * p[1],
                            v[1] + w[2] * p[0] - w[0] * p[2],
                            v[2] + w[0] * p[1] - w[1] * p[0],
                        ])
                    }
                    Reparametrization::Angle => norm(xi.angular),
                };
                worst = worst.max((s - 1.0).abs());
            }
            assert!(worst < 2e-6, "{name} {kind:?}: {worst}");
            // The same poses in order.
            let mut last = -1.0;
            for (t, pose) in m.params().iter().zip(m.poses()) {
                let tau = r.time_of(*t).unwrap();
                assert!(tau > last);
                last = tau;
                assert!(r.displacement(tau).unwrap().approx_eq(pose, 1e-12));
            }
        }
    }
    // A pure translation has no constant angular speed.
    let slide: Vec<Displacement<f64>> = (0..4)
        .map(|i| Displacement::from_axis_angle([0.0, 0.0, 1.0], 0.0, [i as f64, 0.0, 0.0]).unwrap())
        .collect();
    let s = MotionSpline::new(&slide, None, &MotionOptions::default()).unwrap();
    assert!(matches!(
        s.reparametrize(Reparametrization::Angle, 1e-6),
        Err(Error::RetimeInfeasible { .. })
    ));
    let (r, _) = s
        .reparametrize(Reparametrization::ArcLength([0.0; 3]), 1e-9)
        .unwrap();
    // Arc length of the straight slide: its length.
    assert!((r.duration() - 3.0).abs() < 1e-9, "{}", r.duration());
}

/// Random motions (both constructions) and random limits: every retiming either keeps every
/// limit on dense samples or fails with a retiming error; none panics.
#[test]
fn random_motions_and_limits() {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut ok, mut refused) = (0, 0);
    let cases = if cfg!(debug_assertions) { 12 } else { 400 };
    for case in 0..cases {
        let n = 3 + (next() * 6.0) as usize;
        let mut pose = Displacement::identity();
        let poses: Vec<Displacement<f64>> = (0..n)
            .map(|_| {
                let current = pose;
                let step = Displacement::from_axis_angle(
                    [next() - 0.5, next() - 0.5, next() + 0.2],
                    2.5 * next(),
                    [next() - 0.5, next() - 0.5, 0.3 * (next() - 0.5)],
                )
                .unwrap();
                pose = pose * step;
                current
            })
            .collect();
        let options = if case % 3 == 0 {
            MotionOptions::algorithm1()
        } else {
            MotionOptions::default()
        };
        let Ok(m) = MotionSpline::new(&poses, None, &options) else {
            continue;
        };
        let pick = |p: f64, v: f64| (p < 0.75).then_some(v);
        let points = [[next() - 0.5, next() - 0.5, next() - 0.5]];
        let lim = RetimeLimits {
            angular_speed: pick(next(), 0.2 + 2.0 * next()),
            angular_acceleration: pick(next(), 0.2 + 5.0 * next()),
            speed: pick(next(), 0.1 + next()),
            acceleration: pick(next(), 0.1 + 3.0 * next()),
            points: if next() < 0.5 { &points } else { &[] },
            cells_per_piece: 1 + (next() * 30.0) as usize,
            ..RetimeLimits::default()
        };
        match m.retime(&lim) {
            Ok(r) => {
                let worst = dense_ratios(&r, &lim, 512);
                if !worst.iter().all(|w| *w <= 1.0 + 1e-9) {
                    let ks = r.knots();
                    let aw = lim.angular_acceleration.unwrap_or(f64::INFINITY);
                    let mut best = (0.0, 0.0);
                    for i in 0..=200_000 {
                        let tau = r.duration() * i as f64 / 200_000.0;
                        let k = r.kinematics(tau, [0.0; 3]).unwrap();
                        let v = norm(k.angular_acceleration) / aw;
                        if v > best.0 {
                            best = (v, tau);
                        }
                    }
                    let j = ks.partition_point(|k| k.time() <= best.1) - 1;
                    println!(
                        "case {case}: lim {lim:?} n {} cells {} worst {best:?} cell {j} theta {} knots {:?} {:?}",
                        n,
                        ks.len(),
                        (best.1 - ks[j].time()) / (ks[j + 1].time() - ks[j].time()),
                        ks[j],
                        ks[j + 1]
                    );
                }
                assert!(
                    worst.iter().all(|w| *w <= 1.0 + 1e-9),
                    "case {case}: {worst:?}"
                );
                assert_eq!(r.twist(0.0).unwrap().norm(), 0.0);
                ok += 1;
            }
            Err(Error::InvalidLimits { .. } | Error::RetimeInfeasible { .. }) => refused += 1,
            Err(e) => panic!("case {case}: {e}"),
        }
    }
    println!("{ok} retimed, {refused} refused");
    assert!(ok >= cases / 3, "{ok} retimed, {refused} refused");
}

/// The exact rational form of a cell (degree 20 in the cell's time) is the motion's curve at
/// `s(τ)`: the same point of `P^7` as the motion's Bézier piece at `t = s(τ)`, and so the same
/// pose.
#[test]
fn cells_have_an_exact_rational_form() {
    for (name, m) in corpus() {
        let r = m.retime(&robot_limits()).unwrap();
        let ks = r.knots();
        for cell in (0..ks.len() - 1).step_by(37) {
            let b = r.cell_bezier(cell).unwrap();
            for th in [0.0, 0.13, 0.5, 0.77, 1.0] {
                // de Casteljau on the 21 points (independent of the library's evaluation).
                let mut p = b;
                for level in 0..20 {
                    for i in 0..20 - level {
                        for c in 0..8 {
                            p[i][c] += th * (p[i + 1][c] - p[i][c]);
                        }
                    }
                }
                let tau = ks[cell].time() + th * (ks[cell + 1].time() - ks[cell].time());
                let [t, _, _] = r.time_law(tau).unwrap();
                // The piece the cell belongs to.
                let q = cell / study_core::motion::retime::cells_per_piece(&m, &robot_limits());
                let piece = &m.segments()[q / 2].pieces()[q % 2];
                let want = piece.eval(t);
                let size = want.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for c in 0..8 {
                    assert!(
                        (p[0][c] - want[c]).abs() < 1e-11 * size,
                        "{name} cell {cell} θ {th}: {:?} vs {want:?}",
                        p[0]
                    );
                }
            }
        }
        assert!(r.cell_bezier(ks.len() - 1).is_err());
    }
}

#[cfg(feature = "serde")]
#[test]
fn a_retimed_motion_saves_and_loads() {
    let m = MotionSpline::new(&tumbling::<f64>(), None, &MotionOptions::default()).unwrap();
    let r = m.retime(&robot_limits()).unwrap();
    let text = serde_json::to_string(&r).unwrap();
    let back: study_core::RetimedSpline<f64> = serde_json::from_str(&text).unwrap();
    assert_eq!(back.duration(), r.duration());
    // The loaded law's certificate is the saved one's.
    for cell in [0, r.knots().len() / 2, r.knots().len() - 2] {
        let (a, b) = (
            r.certified_ratios(&robot_limits(), cell).unwrap(),
            back.certified_ratios(&robot_limits(), cell).unwrap(),
        );
        assert_eq!(a, b);
        assert!(a.iter().all(|v| *v <= 1.0), "{a:?}");
    }
    for i in 0..=100 {
        let tau = r.duration() * i as f64 / 100.0;
        assert_eq!(back.matrix(tau).unwrap(), r.matrix(tau).unwrap());
        assert_eq!(back.time_law(tau).unwrap(), r.time_law(tau).unwrap());
    }
    // A time law that does not fit its motion is refused.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["knots"].as_array_mut().unwrap().pop();
    assert!(serde_json::from_value::<study_core::RetimedSpline<f64>>(v).is_err());
}

/// The largest ratios of the four kinds of quantity to their limits on `per_cell + 1` points
/// of cell `cell`.
fn cell_samples<M: MotionCurve<f64>, K: AsRef<[TimeKnot<f64>]>>(
    r: &study_core::Retimed<f64, M, K>,
    lim: &RetimeLimits<'_, f64>,
    cell: usize,
    per_cell: usize,
) -> [f64; 4] {
    let points = limited_points(lim);
    let l = limit_values(lim);
    let ks = r.knots();
    let (a, b) = (ks[cell].time(), ks[cell + 1].time());
    let mut worst = [0.0f64; 4];
    for i in 0..=per_cell {
        // Inside the cell (its ends belong to two cells; evaluation takes the later one).
        let th = (i as f64 / per_cell as f64).clamp(1e-12, 1.0 - 1e-12);
        let tau = a + (b - a) * th;
        for x in points {
            let k = r.kinematics(tau, *x).unwrap();
            let q = [
                norm(k.angular_velocity),
                norm(k.angular_acceleration),
                norm(k.velocity),
                norm(k.acceleration),
            ];
            for j in 0..4 {
                worst[j] = worst[j].max(q[j] / l[j]);
            }
        }
    }
    worst
}

#[test]
fn certified_bounds_are_above_dense_samples_on_every_cell() {
    let lim = robot_limits();
    for (name, m) in corpus() {
        let r = m.retime(&lim).unwrap();
        let cells = r.knots().len() - 1;
        let mut slack = [f64::INFINITY; 4];
        for cell in 0..cells {
            let bound = r.certified_ratios(&lim, cell).unwrap();
            let seen = cell_samples(&r, &lim, cell, 256);
            for j in 0..4 {
                assert!(
                    bound[j] >= seen[j],
                    "{name} cell {cell}: bound {bound:?} below samples {seen:?}"
                );
                assert!(bound[j] <= 1.0, "{name} cell {cell}: {bound:?}");
                slack[j] = slack[j].min(bound[j] - seen[j]);
            }
        }
        println!(
            "{name} {:?}: {cells} cells, least slack {slack:?}",
            m.method()
        );
    }
}

fn cases(default: u32) -> proptest::test_runner::Config {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    proptest::test_runner::Config {
        max_global_rejects: n.max(1024),
        ..proptest::test_runner::Config::with_cases(n)
    }
}

proptest::proptest! {
    #![proptest_config(cases(64))]

    /// Random motions (both constructions, turns of up to 2 rad between poses), random limits
    /// and coarse resolutions: on every cell of every accepted retiming the certified bound of
    /// every quantity is at least its largest value on 65 points of the cell, and within the
    /// limit.
    #[test]
    fn certified_bounds_are_above_samples_on_random_motions(
        steps in proptest::collection::vec(
            (-0.5f64..0.5, -0.5f64..0.5, 0.2f64..1.2, 0.0f64..2.0, -0.5f64..0.5, -0.5f64..0.5, -0.15f64..0.15),
            2..6,
        ),
        lim in (0.2f64..2.2, 0.2f64..5.2, 0.1f64..1.1, 0.1f64..3.1),
        mask in 1u8..16,
        point in (-0.5f64..0.5, -0.5f64..0.5, -0.5f64..0.5),
        with_point in proptest::bool::ANY,
        qb in proptest::bool::ANY,
        cells in 1usize..6,
    ) {
        let mut pose = Displacement::identity();
        let mut poses = vec![pose];
        for (ax, ay, az, angle, px, py, pz) in steps {
            let step = Displacement::from_axis_angle([ax, ay, az], angle, [px, py, pz]).unwrap();
            pose = pose * step;
            poses.push(pose);
        }
        let options = if qb { MotionOptions::algorithm1() } else { MotionOptions::default() };
        let Ok(m) = MotionSpline::new(&poses, None, &options) else {
            return Ok(());
        };
        let points = [[point.0, point.1, point.2]];
        let pick = |bit: u8, v: f64| (mask & bit != 0).then_some(v);
        let lim = RetimeLimits {
            angular_speed: pick(1, lim.0),
            angular_acceleration: pick(2, lim.1),
            speed: pick(4, lim.2),
            acceleration: pick(8, lim.3),
            points: if with_point { &points } else { &[] },
            cells_per_piece: cells,
            ..RetimeLimits::default()
        };
        let r = match m.retime(&lim) {
            Ok(r) => r,
            Err(Error::RetimeInfeasible { .. }) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        for cell in 0..r.knots().len() - 1 {
            let bound = r.certified_ratios(&lim, cell).unwrap();
            let seen = cell_samples(&r, &lim, cell, 64);
            for j in 0..4 {
                proptest::prop_assert!(
                    bound[j] >= seen[j],
                    "cell {cell}: bound {bound:?} below samples {seen:?}"
                );
                proptest::prop_assert!(bound[j] <= 1.0, "cell {cell}: {bound:?}");
            }
        }
    }
}
