//! The cubic construction (the default): interpolation, C² in the image space and of the
//! motion, end conditions, exact frame invariance, spherical and planar data, the exact
//! rational forms, and its laws on random data in f64 and f32 (proptest).
//!
//! Case counts are modest by default;
//! `PROPTEST_CASES=2000 cargo test --release --test integration cubic::` runs the long version.

use proptest::prelude::*;
use study_core::algebra::study::bilinear;
use study_core::{
    Biquaternion, CubicNode, CubicOptions, Displacement, End, Error, Method, MotionCurve,
    MotionOptions, MotionSpline, Real, Segment, Twist, build_motion_into,
};

fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    ProptestConfig::with_cases(n)
}

fn pose<T: Real>(axis: [f64; 3], angle: f64, p: [f64; 3]) -> Displacement<T> {
    Displacement::from_axis_angle(
        axis.map(T::from_f64),
        T::from_f64(angle),
        p.map(T::from_f64),
    )
    .unwrap()
}

/// A tool moving along a curve while turning about a slowly changing axis.
fn tool_path(n: usize) -> Vec<Displacement<f64>> {
    (0..n)
        .map(|i| {
            let s = i as f64;
            pose(
                [0.3 * (0.4 * s).cos(), 1.0, 0.2 * s],
                0.35 * s,
                [s, (0.5 * s).sin(), 0.1 * s * s],
            )
        })
        .collect()
}

fn uniform(n: usize) -> Vec<f64> {
    (0..n).map(|i| i as f64).collect()
}

fn build(poses: &[Displacement<f64>], t: &[f64], o: CubicOptions<f64>) -> MotionSpline<f64> {
    MotionSpline::new(poses, Some(t), &MotionOptions::cubic(o)).unwrap()
}

fn max_diff<const R: usize, const C: usize>(a: &[[f64; C]; R], b: &[[f64; C]; R]) -> f64 {
    (0..R)
        .flat_map(|i| (0..C).map(move |j| (i, j)))
        .fold(0.0f64, |m, (i, j)| m.max((a[i][j] - b[i][j]).abs()))
}

/// The first and second derivative of a segment's cubic (its Bézier control points, which all
/// segments share the scale of) at the local parameter 0 or 1, in the global parameter.
fn derivatives(s: &Segment<f64>, at_end: bool) -> ([f64; 8], [f64; 8]) {
    let b = s.control_points();
    let [t0, _, t1] = s.knots();
    let h = t1 - t0;
    let (d1, d2) = if at_end {
        (
            core::array::from_fn(|c| 3.0 * (b[3][c] - b[2][c]) / h),
            core::array::from_fn(|c| 6.0 * (b[3][c] - 2.0 * b[2][c] + b[1][c]) / (h * h)),
        )
    } else {
        (
            core::array::from_fn(|c| 3.0 * (b[1][c] - b[0][c]) / h),
            core::array::from_fn(|c| 6.0 * (b[2][c] - 2.0 * b[1][c] + b[0][c]) / (h * h)),
        )
    };
    (d1, d2)
}

fn norm8(v: &[f64; 8]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The largest jump of the image curve's first and second derivative at the joints, relative
/// to their size.
fn c2_jump(m: &MotionSpline<f64>) -> f64 {
    m.segments()
        .windows(2)
        .map(|w| {
            let (l1, l2) = derivatives(&w[0], true);
            let (r1, r2) = derivatives(&w[1], false);
            let d1: [f64; 8] = core::array::from_fn(|c| l1[c] - r1[c]);
            let d2: [f64; 8] = core::array::from_fn(|c| l2[c] - r2[c]);
            (norm8(&d1) / (1.0 + norm8(&l1))).max(norm8(&d2) / (1.0 + norm8(&l2)))
        })
        .fold(0.0, f64::max)
}

/// The spatial acceleration at a joint from each side (central differences of the twist of
/// each segment's own curve, which extends past its end), relative jump.
fn acceleration_jump(m: &MotionSpline<f64>) -> f64 {
    let h = 1e-4;
    m.segments()
        .windows(2)
        .map(|w| {
            let t = w[0].knots()[2];
            let acc = |s: &Segment<f64>| -> [f64; 6] {
                let (a, b) = (s.twist(t + h).unwrap(), s.twist(t - h).unwrap());
                core::array::from_fn(|k| (a.to_array()[k] - b.to_array()[k]) / (2.0 * h))
            };
            let (l, r) = (acc(&w[0]), acc(&w[1]));
            let size = l.iter().map(|x| x * x).sum::<f64>().sqrt();
            let jump = (0..6).map(|k| (l[k] - r[k]).powi(2)).sum::<f64>().sqrt();
            jump / (1.0 + size)
        })
        .fold(0.0, f64::max)
}

#[test]
fn interpolates_with_c2_and_continuous_acceleration() {
    let poses = tool_path(9);
    let t = [0.0, 0.7, 1.5, 2.0, 3.1, 4.0, 4.6, 5.9, 7.0];
    for ends in [End::NotAKnot, End::Natural, End::Rest] {
        let m = build(&poses, &t, CubicOptions::with_ends(ends));
        assert_eq!(m.method(), Method::Cubic);
        assert_eq!(m.segments().len(), 8);
        for (p, ti) in poses.iter().zip(t) {
            assert!(max_diff(&m.matrix(ti).unwrap(), &p.to_matrix()) < 1e-13);
        }
        assert!(c2_jump(&m) < 1e-12, "{ends:?}: {}", c2_jump(&m));
        assert!(
            acceleration_jump(&m) < 1e-6,
            "{ends:?}: {}",
            acceleration_jump(&m)
        );
        // The twist is continuous at the joints.
        for w in m.segments().windows(2) {
            let tj = w[0].knots()[2];
            let (a, b) = (w[0].twist(tj).unwrap(), w[1].twist(tj).unwrap());
            let d = (0..6).fold(0.0f64, |x, k| {
                x.max((a.to_array()[k] - b.to_array()[k]).abs())
            });
            assert!(d < 1e-12, "{ends:?}: twist jump {d}");
        }
    }
}

/// What the acceleration test measures: a C¹ motion (the paper's construction) fails it.
#[test]
fn the_acceleration_test_sees_a_c1_motion() {
    let poses = tool_path(9);
    let m = MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).unwrap();
    assert!(acceleration_jump(&m) > 1e-3, "{}", acceleration_jump(&m));
}

#[test]
fn not_a_knot_makes_the_end_intervals_one_cubic() {
    let poses = tool_path(6);
    let m = build(&poses, &uniform(6), CubicOptions::default());
    let s = m.segments();
    // Third derivative continuous at t_1 and t_{n-1}: the two cubics are one polynomial, so
    // the first segment's blossom extended over the second reproduces it.
    for (a, b) in [(&s[0], &s[1]), (&s[3], &s[4])] {
        let (pa, pb) = (a.control_points(), b.control_points());
        let d3a: [f64; 8] =
            core::array::from_fn(|c| pa[3][c] - 3.0 * pa[2][c] + 3.0 * pa[1][c] - pa[0][c]);
        let d3b: [f64; 8] =
            core::array::from_fn(|c| pb[3][c] - 3.0 * pb[2][c] + 3.0 * pb[1][c] - pb[0][c]);
        let d: [f64; 8] = core::array::from_fn(|c| d3a[c] - d3b[c]);
        assert!(norm8(&d) < 1e-12 * (1.0 + norm8(&d3a)), "{}", norm8(&d));
    }
    // With natural ends the third derivative jumps there.
    let m = build(&poses, &uniform(6), CubicOptions::with_ends(End::Natural));
    let s = m.segments();
    let (pa, pb) = (s[0].control_points(), s[1].control_points());
    let d3: [f64; 8] = core::array::from_fn(|c| {
        (pa[3][c] - 3.0 * pa[2][c] + 3.0 * pa[1][c] - pa[0][c])
            - (pb[3][c] - 3.0 * pb[2][c] + 3.0 * pb[1][c] - pb[0][c])
    });
    assert!(norm8(&d3) > 1e-6);
}

#[test]
fn rest_ends_have_zero_twist_and_given_twists_are_met() {
    let poses = tool_path(7);
    let t = uniform(7);
    let m = build(&poses, &t, CubicOptions::with_ends(End::Rest));
    for ti in [0.0, 6.0] {
        let xi = m.twist(ti).unwrap().to_array();
        assert!(xi.iter().all(|v| v.abs() < 1e-14), "{xi:?}");
        let xb = m.body_twist(ti).unwrap().to_array();
        assert!(xb.iter().all(|v| v.abs() < 1e-14), "{xb:?}");
    }
    let start = Twist {
        angular: [0.1, -0.3, 0.2],
        linear: [0.5, 0.0, -0.25],
    };
    let end = Twist {
        angular: [0.0, 0.0, 1.0],
        linear: [0.0, 2.0, 0.0],
    };
    let m = build(
        &poses,
        &t,
        CubicOptions {
            start: End::Twist(start),
            end: End::Twist(end),
            ..CubicOptions::default()
        },
    );
    for (ti, want) in [(0.0, start), (6.0, end)] {
        let got = m.twist(ti).unwrap().to_array();
        let want = want.to_array();
        assert!(
            (0..6).all(|k| (got[k] - want[k]).abs() < 1e-12),
            "{got:?} vs {want:?}"
        );
    }
    // Mixed: at rest at the start, natural at the end.
    let m = build(
        &poses,
        &t,
        CubicOptions {
            start: End::Rest,
            end: End::Natural,
            ..CubicOptions::default()
        },
    );
    assert!(m.twist(0.0).unwrap().norm() < 1e-14);
    assert!(m.twist(6.0).unwrap().norm() > 1e-3);
}

#[test]
fn periodic_motions_are_c2_across_the_seam() {
    // A closed loop: a body going around a circle while turning twice about a tilted axis,
    // which makes the aligned last Study point the antipode of the first (a sign on the loop).
    for turns in [1.0, 2.0] {
        let n = 12;
        let mut poses: Vec<Displacement<f64>> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                pose(
                    [0.2, 0.1, 1.0],
                    turns * a,
                    [2.0 * a.cos(), 2.0 * a.sin(), 0.3 * (2.0 * a).sin()],
                )
            })
            .collect();
        poses.push(poses[0]);
        let t: Vec<f64> = (0..=n)
            .map(|i| 0.5 * i as f64 + 0.01 * (i * i) as f64)
            .collect();
        let m = build(&poses, &t, CubicOptions::with_ends(End::Periodic));
        assert!(c2_jump(&m) < 1e-12);
        let (t0, tn) = m.parameter_range();
        let (a, b) = (
            m.twist(t0).unwrap().to_array(),
            m.twist(tn).unwrap().to_array(),
        );
        assert!(
            (0..6).all(|k| (a[k] - b[k]).abs() < 1e-12),
            "{a:?} vs {b:?}"
        );
        // The image curve closes with the loop's sign: derivatives agree up to it.
        let s = m.segments();
        let (f1, f2) = derivatives(&s[0], false);
        let (l1, l2) = derivatives(&s[s.len() - 1], true);
        let sign = if (0..4)
            .map(|k| s[0].control_points()[0][k] * s[s.len() - 1].control_points()[3][k])
            .sum::<f64>()
            < 0.0
        {
            -1.0
        } else {
            1.0
        };
        let d: [f64; 8] =
            core::array::from_fn(|c| (f1[c] * sign - l1[c]).abs() + (f2[c] * sign - l2[c]).abs());
        assert!(
            norm8(&d) < 1e-11 * (1.0 + norm8(&f2)),
            "{turns}: {}",
            norm8(&d)
        );
        // The acceleration, by differences across the seam.
        let h = 1e-4;
        let acc0: Vec<f64> = (0..6)
            .map(|k| {
                (m.twist(t0 + h).unwrap().to_array()[k] - m.twist(t0).unwrap().to_array()[k]) / h
            })
            .collect();
        let accn: Vec<f64> = (0..6)
            .map(|k| {
                (m.twist(tn).unwrap().to_array()[k] - m.twist(tn - h).unwrap().to_array()[k]) / h
            })
            .collect();
        assert!((0..6).all(|k| (acc0[k] - accn[k]).abs() < 1e-2 * (1.0 + acc0[k].abs())));
    }
    // Not closed: an error that says so; periodic at one end only: an error.
    let poses = tool_path(6);
    let e = MotionSpline::new(&poses, None, &MotionOptions::cubic_with_ends(End::Periodic))
        .unwrap_err();
    assert!(matches!(e, Error::NotClosed { .. }), "{e}");
    let e = MotionSpline::new(
        &poses,
        None,
        &MotionOptions::cubic(CubicOptions {
            start: End::Periodic,
            end: End::Rest,
            ..CubicOptions::default()
        }),
    )
    .unwrap_err();
    assert!(matches!(e, Error::InvalidOptions { .. }), "{e}");
}

#[test]
fn two_and_three_poses() {
    let poses = tool_path(3);
    // Two poses: the straight segment of the image space (constant direction of the chord).
    let m = build(&poses[..2], &[0.0, 1.0], CubicOptions::default());
    assert_eq!(m.segments().len(), 1);
    let b = m.segments()[0].control_points();
    for c in 0..8 {
        assert!((3.0 * b[1][c] - 2.0 * b[0][c] - b[3][c]).abs() < 1e-14);
        assert!((3.0 * b[2][c] - b[0][c] - 2.0 * b[3][c]).abs() < 1e-14);
    }
    // Two poses at rest: a cubic with zero end twists.
    let m = build(&poses[..2], &[0.0, 1.0], CubicOptions::with_ends(End::Rest));
    assert!(m.twist(0.0).unwrap().norm() < 1e-14 && m.twist(1.0).unwrap().norm() < 1e-14);
    // Three poses, not-a-knot: the parabola (no third derivative anywhere).
    let m = build(&poses, &[0.0, 0.4, 1.0], CubicOptions::default());
    for s in m.segments() {
        let p = s.control_points();
        let d3: [f64; 8] =
            core::array::from_fn(|c| p[3][c] - 3.0 * p[2][c] + 3.0 * p[1][c] - p[0][c]);
        assert!(norm8(&d3) < 1e-14, "{}", norm8(&d3));
    }
    assert!(matches!(
        MotionSpline::new(&poses[..1], None, &MotionOptions::default()),
        Err(Error::TooFewPoses { got: 1, need: 2 })
    ));
}

#[test]
fn no_conditions_17_pure_rotations_and_translations_work() {
    // Pure rotations about one point (spherical data): the motion keeps the point fixed.
    let centre = [0.3, -0.2, 0.5];
    let about = |axis: [f64; 3], angle: f64| {
        let r = pose::<f64>(axis, angle, [0.0; 3]);
        let rc = r.transform_point(centre);
        let mut m = r.to_matrix();
        for k in 0..3 {
            m[k][3] = centre[k] - rc[k];
        }
        Displacement::from_matrix(&m).unwrap()
    };
    let wrist: Vec<_> = (0..7)
        .map(|i| about([1.0, 0.3 * i as f64, 0.2], 0.3 * i as f64))
        .collect();
    let m = MotionSpline::new(&wrist, None, &MotionOptions::default()).unwrap();
    for k in 0..=120 {
        let x = m.point(6.0 * k as f64 / 120.0, centre).unwrap();
        assert!((0..3).all(|c| (x[c] - centre[c]).abs() < 1e-14), "{x:?}");
    }
    // Planar data (a vehicle in the xy-plane): the motion stays planar.
    let vehicle: Vec<_> = (0..8)
        .map(|i| {
            let s = i as f64;
            pose::<f64>(
                [0.0, 0.0, 1.0],
                0.4 * s - 0.05 * s * s,
                [s, 0.3 * s * s, 0.0],
            )
        })
        .collect();
    let m = MotionSpline::new(&vehicle, None, &MotionOptions::default()).unwrap();
    for k in 0..=140 {
        let a = m.matrix(7.0 * k as f64 / 140.0).unwrap();
        assert!(a[2][3].abs() < 1e-14 && (a[2][2] - 1.0).abs() < 1e-14);
        assert!(a[0][2].abs() < 1e-14 && a[1][2].abs() < 1e-14);
    }
    // Pure translations, and poses that differ by pure rotations or translations: the paper's
    // conditions (17) reject these, the cubic does not need them.
    let slide: Vec<_> = (0..5)
        .map(|i| pose::<f64>([0.0, 0.0, 1.0], 0.0, [i as f64, 0.0, 0.0]))
        .collect();
    let m = MotionSpline::new(&slide, None, &MotionOptions::default()).unwrap();
    let r = m.matrix(2.5).unwrap();
    assert!((r[0][0] - 1.0).abs() < 1e-15 && (r[0][3] - 2.5).abs() < 1e-14);
    let mixed = [
        pose::<f64>([0.0, 0.0, 1.0], 0.0, [0.0; 3]),
        pose::<f64>([0.0, 0.0, 1.0], 0.8, [0.0; 3]),
        pose::<f64>([0.0, 0.0, 1.0], 0.8, [1.0, 0.0, 0.0]),
        pose::<f64>([1.0, 0.0, 0.0], 0.5, [1.0, 0.0, 0.0]),
    ];
    assert!(MotionSpline::new(&mixed, None, &MotionOptions::algorithm1()).is_err());
    let m = MotionSpline::new(&mixed, None, &MotionOptions::default()).unwrap();
    for (i, p) in mixed.iter().enumerate() {
        assert!(m.displacement(i as f64).unwrap().approx_eq(p, 1e-14));
    }
}

#[test]
fn half_turns_build_and_uneven_parameters_are_reported_by_the_gate() {
    // Consecutive poses nearly a half turn apart about perpendicular axes (the paper's
    // construction needs its conditions (17) here; the aligned primal parts are nearly
    // orthogonal): a well-behaved motion, clear of G^u.
    let pi = std::f64::consts::PI;
    let poses = [
        pose::<f64>([1.0, 0.0, 0.0], 0.0, [0.0; 3]),
        pose::<f64>([1.0, 0.0, 0.0], 0.95 * pi, [1.0, 0.0, 0.0]),
        pose::<f64>([0.0, 1.0, 0.0], 0.95 * pi, [2.0, 0.0, 0.0]),
        pose::<f64>([0.0, 0.0, 1.0], 0.9 * pi, [3.0, 0.0, 0.0]),
        pose::<f64>([1.0, 1.0, 0.0], 0.5, [3.0, 1.0, 0.0]),
    ];
    let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    let q = m.quality(64).unwrap();
    assert!(q.speed_ratio < 3.0 && q.exceptional_margin > 0.5, "{q:?}");
    // Parameters much closer than the poses' spacing: the motion races through the short
    // interval's neighbours; the gate names the segment and says what to do.
    let e = MotionSpline::new(
        &poses,
        Some(&[0.0, 1.0, 1.05, 3.0, 4.0]),
        &MotionOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::MotionSwings {
                segment: 0,
                handedness_changes: false,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("chord-length parameters"), "{e}");
}

#[test]
fn frame_invariance_is_exact() {
    let poses = tool_path(8);
    let f = pose::<f64>([0.3, -1.0, 0.4], 2.1, [10.0, -4.0, 7.5]);
    let g = pose::<f64>([1.0, 1.0, -0.2], -0.9, [0.3, 0.1, -0.7]);
    let moved: Vec<_> = poses.iter().map(|p| f * *p * g).collect();
    for o in [
        CubicOptions::default(),
        CubicOptions::with_ends(End::Natural),
        CubicOptions::with_ends(End::Rest),
    ] {
        let (a, b) = (build(&poses, &uniform(8), o), build(&moved, &uniform(8), o));
        for k in 0..=700 {
            let t = 7.0 * k as f64 / 700.0;
            let want = (f * a.displacement(t).unwrap() * g).to_matrix();
            assert!(max_diff(&b.matrix(t).unwrap(), &want) < 1e-12, "{t}");
        }
    }
}

#[test]
fn exact_rational_forms() {
    let poses = tool_path(6);
    let m = build(&poses, &uniform(6), CubicOptions::default());
    let x = [0.2, -0.5, 1.0];
    for s in m.segments() {
        let [t0, _, t1] = s.knots();
        let curve = s.curve_on_quadric();
        let path = s.point_path_bezier(x);
        assert_eq!((curve.degree(), path.degree()), (9, 6));
        for k in 0..=32 {
            let u = k as f64 / 32.0;
            let t = t0 + (t1 - t0) * u;
            // The degree-9 curve lies on M6 and has the motion's pose.
            let c = curve.eval(u);
            let n2: f64 = c.iter().map(|v| v * v).sum();
            assert!(bilinear(&c, &c).abs() < 1e-13 * n2);
            let pose = Biquaternion::from_array(c).to_displacement().unwrap();
            assert!(max_diff(&pose.to_matrix(), &m.matrix(t).unwrap()) < 1e-12);
            // The degree-6 point path.
            let h = path.eval(u);
            let want = m.point(t, x).unwrap();
            assert!((0..3).all(|c| (h[c + 1] / h[0] - want[c]).abs() < 1e-12));
            // The motion's Study points are on M6.
            let a = m.study(t).unwrap();
            let n2: f64 = a.iter().map(|v| v * v).sum();
            assert!(bilinear(&a, &a).abs() < 1e-14 * n2);
        }
    }
}

#[test]
fn builds_into_caller_storage_without_allocating() {
    let poses = tool_path(9);
    let t = uniform(9);
    let options = MotionOptions::default();
    let mut out = [Segment::placeholder(); 8];
    let mut scratch = [CubicNode::placeholder(); 9];
    let motion = build_motion_into(&poses, &t, &options, &mut out, &mut scratch).unwrap();
    let owned = MotionSpline::new(&poses, Some(&t), &options).unwrap();
    assert_eq!(motion.segments(), owned.segments());
    let mut small = [CubicNode::placeholder(); 8];
    let mut out = [Segment::placeholder(); 8];
    assert!(matches!(
        build_motion_into(&poses, &t, &options, &mut out, &mut small),
        Err(Error::CapacityExceeded {
            needed: 9,
            capacity: 8
        })
    ));
}

/// A random sequence of poses that move like a real object.
fn steps() -> impl Strategy<Value = Vec<([f64; 3], f64, [f64; 3])>> {
    prop::collection::vec(
        (
            prop::array::uniform3(-1.0f64..1.0)
                .prop_filter("axis", |a| a.iter().map(|x| x * x).sum::<f64>() > 1e-2),
            0.05f64..1.2,
            prop::array::uniform3(-1.0f64..1.0),
        ),
        2..12,
    )
}

fn walk<T: Real>(steps: &[([f64; 3], f64, [f64; 3])]) -> Vec<Displacement<T>> {
    let mut acc = Displacement::<T>::identity();
    steps
        .iter()
        .map(|s| {
            acc = acc * pose::<T>(s.0, s.1, s.2);
            acc
        })
        .collect()
}

fn end_condition() -> impl Strategy<Value = u8> {
    0u8..3
}

fn end_of<T>(k: u8) -> End<T> {
    match k {
        0 => End::NotAKnot,
        1 => End::Natural,
        _ => End::Rest,
    }
}

macro_rules! cubic_laws {
    ($name:ident, $t:ty, $interp:expr, $cti:expr) => {
        mod $name {
            use super::*;
            proptest! {
                #![proptest_config(cases(48))]

                /// Interpolation, CTI and the quadric, for any end conditions.
                #[test]
                fn interpolates_is_frame_invariant_and_on_the_quadric(
                    steps in steps(),
                    start in end_condition(),
                    end in end_condition(),
                    f in (prop::array::uniform3(-1.0f64..1.0), -3.0f64..3.0, prop::array::uniform3(-5.0f64..5.0)),
                    g in (prop::array::uniform3(-1.0f64..1.0), -3.0f64..3.0, prop::array::uniform3(-5.0f64..5.0)),
                ) {
                    prop_assume!(f.0.iter().map(|x| x * x).sum::<f64>() > 1e-2);
                    prop_assume!(g.0.iter().map(|x| x * x).sum::<f64>() > 1e-2);
                    let poses = walk::<$t>(&steps);
                    let o = MotionOptions::<$t>::cubic(CubicOptions { start: end_of(start), end: end_of(end), ..CubicOptions::default() })
                        .with_max_speed_ratio(None);
                    let m = MotionSpline::new(&poses, None, &o);
                    // Steps near a half turn may bring the curve to G^u: not this law's concern.
                    prop_assume!(m.is_ok());
                    let m = m.unwrap();
                    for (i, p) in poses.iter().enumerate() {
                        let got = m.displacement(<$t>::from(i as u16)).unwrap();
                        prop_assert!(got.approx_eq(p, $interp), "pose {}", i);
                    }
                    let (ff, gg) = (pose::<$t>(f.0, f.1, f.2), pose::<$t>(g.0, g.1, g.2));
                    let moved: Vec<_> = poses.iter().map(|p| ff * *p * gg).collect();
                    let mm = MotionSpline::new(&moved, None, &o).unwrap();
                    let (t0, tn) = m.parameter_range();
                    let scale = poses.iter().map(|p| p.translation().iter().map(|v| v.to_f64().abs()).fold(0.0, f64::max)).fold(1.0, f64::max);
                    for k in 0..=40 {
                        let t = t0 + (tn - t0) * <$t>::from(k as u16) / <$t>::from(40u16);
                        let (Ok(a), Ok(b)) = (m.displacement(t), mm.displacement(t)) else { continue };
                        let want = (ff * a * gg).to_matrix();
                        let got = b.to_matrix();
                        let err = (0..3).flat_map(|r| (0..4).map(move |c| (r, c)))
                            .fold(0.0f64, |x, (r, c)| x.max((want[r][c] - got[r][c]).to_f64().abs()));
                        prop_assert!(err <= $cti * (scale + 10.0), "CTI {} at {}", err, t.to_f64());
                        let c = m.study(t).unwrap();
                        let n2: f64 = c.iter().map(|v| v.to_f64() * v.to_f64()).sum();
                        prop_assert!(bilinear(&c, &c).to_f64().abs() <= $interp * n2);
                    }
                }
            }
        }
    };
}

cubic_laws!(f64_laws, f64, 1e-10, 1e-9);
cubic_laws!(f32_laws, f32, 2e-3, 2e-2);

/// A rotation in place about a point other than the origin (the moving frame's origin stays
/// at `c`): the positions coincide, and their length scale is 0 (the unit 1), not the
/// rounding of their mean (about `1e-17` for this `c`), which weighed the rounding of the
/// translation as a speed and failed the swing gate as undecided (speed ratio 10^14).
#[test]
fn a_rotation_in_place_away_from_the_origin_passes_the_swing_gate() {
    for c in [[0.3, -0.2, 0.5], [0.3, 0.2, 0.5], [3.0, -2.0, 5.0]] {
        let poses: Vec<Displacement<f64>> = (0..6)
            .map(|i| pose([0.2, 0.3, 1.0], 0.4 * f64::from(i), c))
            .collect();
        assert_eq!(study_core::construct::image::length_scale(&poses), 0.0);
        for options in [MotionOptions::default(), MotionOptions::algorithm1()] {
            let m = MotionSpline::new(&poses, None, &options)
                .unwrap_or_else(|e| panic!("{c:?} {options:?}: {e}"));
            let q = m.quality(16).unwrap();
            assert!(q.speed_ratio_upper < 2.0, "{c:?}: {q:?}");
        }
    }
}
