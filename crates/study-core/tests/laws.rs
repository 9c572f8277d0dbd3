//! Property laws of the algebra (issue: foundation) and of the motion design (Algorithm 1),
//! each named for what it states, for f64 and f32 from one macro.
//!
//! Case counts are modest by default; `PROPTEST_CASES=2000 cargo test --release` runs the
//! nightly-style long version.

use proptest::prelude::*;
use study_core::{
    Biquaternion, Construction, Continuity, Displacement, Error, FrameChange, ImageChoice,
    ImageKind, MotionCurve, MotionOptions, MotionSpline, QbCurve, QbOptions, Quadric, Real,
    StudyQuadric, algebra::study,
};

fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    // Some laws reject degenerate draws; at large case counts the default budget of
    // rejections (1024) would end the run, not a failure.
    ProptestConfig {
        max_global_rejects: n.max(1024),
        ..ProptestConfig::with_cases(n)
    }
}

/// A rigid motion: rotation by `angle ∈ [0, π]` about a random axis, translation up to
/// `reach` in each coordinate.
fn pose(reach: f64) -> impl Strategy<Value = ([f64; 3], f64, [f64; 3])> {
    (
        prop::array::uniform3(-1.0f64..1.0)
            .prop_filter("axis", |a| a.iter().map(|x| x * x).sum::<f64>() > 1e-2),
        0.0f64..=std::f64::consts::PI,
        prop::array::uniform3(-reach..reach),
    )
}

fn make<T: Real>(p: &([f64; 3], f64, [f64; 3])) -> Displacement<T> {
    let c = |v: [f64; 3]| v.map(T::from_f64);
    Displacement::from_axis_angle(c(p.0), T::from_f64(p.1), c(p.2)).unwrap()
}

fn max_abs_diff<T: Real, const R: usize, const C: usize>(a: &[[T; C]; R], b: &[[T; C]; R]) -> f64 {
    let mut m = 0.0f64;
    for i in 0..R {
        for j in 0..C {
            m = m.max((a[i][j] - b[i][j]).to_f64().abs());
        }
    }
    m
}

/// A random sequence of `n` poses that move like a real object: each step a screw of bounded
/// angle and translation.
fn pose_sequence(
    n: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = Vec<([f64; 3], f64, [f64; 3])>> {
    prop::collection::vec(
        (
            prop::array::uniform3(-1.0f64..1.0)
                .prop_filter("axis", |a| a.iter().map(|x| x * x).sum::<f64>() > 1e-2),
            0.15f64..1.2,
            prop::array::uniform3(-1.0f64..1.0),
        ),
        n,
    )
}

fn sequence<T: Real>(steps: &[([f64; 3], f64, [f64; 3])]) -> Vec<Displacement<T>> {
    let mut acc = Displacement::<T>::identity();
    steps
        .iter()
        .map(|s| {
            acc = acc * make::<T>(s);
            acc
        })
        .collect()
}

fn increasing(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.3f64..2.0, n).prop_map(|d| {
        let mut t = vec![0.0];
        for x in d.iter().skip(1) {
            let last = *t.last().unwrap();
            t.push(last + x);
        }
        t
    })
}

/// Projective distance of the line span(a, b) to the vector c: the norm of the part of c
/// orthogonal to span(a, b), relative to |c|.
fn off_line(a: &[f64; 8], b: &[f64; 8], c: &[f64; 8]) -> f64 {
    let dot = |x: &[f64; 8], y: &[f64; 8]| (0..8).map(|k| x[k] * y[k]).sum::<f64>();
    // Gram-Schmidt on a, b.
    let na = dot(a, a).sqrt();
    let e1: Vec<f64> = a.iter().map(|x| x / na).collect();
    let e1: [f64; 8] = e1.try_into().unwrap();
    let pb = dot(b, &e1);
    let mut e2 = [0.0; 8];
    for k in 0..8 {
        e2[k] = b[k] - pb * e1[k];
    }
    let n2 = dot(&e2, &e2).sqrt();
    for v in e2.iter_mut() {
        *v /= n2;
    }
    let (c1, c2) = (dot(c, &e1), dot(c, &e2));
    let mut r = 0.0;
    for k in 0..8 {
        let d = c[k] - c1 * e1[k] - c2 * e2[k];
        r += d * d;
    }
    r.sqrt() / dot(c, c).sqrt()
}

macro_rules! algebra_laws {
    ($name:ident, $t:ty, $eps:expr) => {
        mod $name {
            use super::*;
            type T = $t;
            const EPS: f64 = $eps;

            proptest! {
                #![proptest_config(cases(128))]

                #[test]
                fn matrix_to_study_point_to_matrix_is_identity(p in pose(1e3)) {
                    let t = make::<T>(&p);
                    let back = Biquaternion::from_displacement(&t).to_displacement().unwrap();
                    let scale = 1.0 + t.translation().iter().map(|x| x.to_f64().abs()).fold(0.0, f64::max);
                    prop_assert!(max_abs_diff(&back.to_matrix(), &t.to_matrix()) <= EPS * 8.0 * scale);
                }

                #[test]
                fn every_image_satisfies_the_quadric_equation_6(p in pose(1e3)) {
                    let a = Biquaternion::from_displacement(&make::<T>(&p));
                    prop_assert!(a.quadric_residual().to_f64().abs() <= EPS * 4.0);
                    prop_assert!(!a.is_on_exceptional_space());
                }

                #[test]
                fn points_of_the_quadric_give_rigid_matrices_eq_2(
                    p in prop::array::uniform4(-2.0f64..2.0), d in prop::array::uniform4(-50.0f64..50.0), s in 0.1f64..10.0
                ) {
                    let np = p.iter().map(|x| x * x).sum::<f64>();
                    prop_assume!(np > 1e-2);
                    // Project d so that p·d = 0 (a point of M6), any scale.
                    let pd = (0..4).map(|k| p[k] * d[k]).sum::<f64>() / np;
                    let a: [T; 8] = core::array::from_fn(|k| T::from_f64(s * if k < 4 { p[k] } else { d[k - 4] - pd * p[k - 4] }));
                    let h = Biquaternion::from_array(a).paper_matrix();
                    let m00 = h[0][0].to_f64();
                    let m: [[f64; 3]; 3] = core::array::from_fn(|i| core::array::from_fn(|j| h[i + 1][j + 1].to_f64()));
                    for i in 0..3 {
                        for j in 0..3 {
                            let mmt: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
                            let e = if i == j { m00 * m00 } else { 0.0 };
                            prop_assert!((mmt - e).abs() <= EPS * 16.0 * m00 * m00, "M Mt != m00^2 E");
                        }
                    }
                    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
                    prop_assert!((det - m00 * m00 * m00).abs() <= EPS * 32.0 * m00 * m00 * m00, "det M != m00^3");
                }

                #[test]
                fn action_8_equals_matrix_7(p in pose(10.0), x in prop::array::uniform3(-5.0f64..5.0), s in -3.0f64..3.0) {
                    prop_assume!(s.abs() > 0.1);
                    let a = Biquaternion::from_displacement(&make::<T>(&p)).scale(T::from_f64(s));
                    let hx = [T::ONE, T::from_f64(x[0]), T::from_f64(x[1]), T::from_f64(x[2])];
                    let y = a.act_homogeneous(hx);
                    let h = a.paper_matrix();
                    for i in 0..4 {
                        let hi: T = (0..4).fold(T::ZERO, |acc, j| acc + h[i][j] * hx[j]);
                        prop_assert!((y[i] - hi).to_f64().abs() <= EPS * 64.0 * s * s * 20.0, "row {i}");
                    }
                }

                #[test]
                fn composition_maps_to_the_reversed_product(p in pose(100.0), q in pose(100.0)) {
                    let (ta, tb) = (make::<T>(&p), make::<T>(&q));
                    let (a, b) = (Biquaternion::from_displacement(&ta), Biquaternion::from_displacement(&tb));
                    // First a, then b: T_b T_a has the Study point a · b.
                    let ab = (a * b).to_displacement().unwrap();
                    let scale = 1.0 + 200.0;
                    prop_assert!(max_abs_diff(&ab.to_matrix(), &(tb * ta).to_matrix()) <= EPS * 64.0 * scale);
                }

                #[test]
                fn relative_rotations_and_translations_are_conjugate_theorem_2a(
                    p in pose(100.0), axis in prop::array::uniform3(-1.0f64..1.0), angle in 0.1f64..3.0,
                    centre in prop::array::uniform3(-10.0f64..10.0), shift in prop::array::uniform3(-10.0f64..10.0)
                ) {
                    prop_assume!(axis.iter().map(|x| x * x).sum::<f64>() > 1e-2);
                    let t0 = make::<T>(&p);
                    let c = centre.map(T::from_f64);
                    let rot = Displacement::from_translation(c)
                        * Displacement::from_axis_angle(axis.map(T::from_f64), T::from_f64(angle), [T::ZERO; 3]).unwrap()
                        * Displacement::from_translation(c.map(|v| -v));
                    let tr = Displacement::from_translation(shift.map(T::from_f64));
                    let a0 = Biquaternion::from_displacement(&t0);
                    let tol = T::from_f64(EPS * 64.0);
                    prop_assert!(study::is_conjugate(&a0, &Biquaternion::from_displacement(&(t0 * rot)), tol));
                    prop_assert!(study::is_conjugate(&a0, &Biquaternion::from_displacement(&(t0 * tr)), tol));
                }

                #[test]
                fn bilinear_form_is_a_quarter_of_d_sin_half_theta(p in pose(100.0), q in pose(100.0)) {
                    let (t0, t1) = (make::<T>(&p), make::<T>(&q));
                    let (a0, a1) = (Biquaternion::from_displacement(&t0), Biquaternion::from_displacement(&t1));
                    let screw = (t1.inverse() * t0).screw();
                    let want = (screw.translation.to_f64() * (screw.angle.to_f64() / 2.0).sin()).abs() / 4.0;
                    let got = study::bilinear(&a0.to_array(), &a1.to_array()).to_f64().abs();
                    prop_assert!((got - want).abs() <= EPS * 64.0 * (1.0 + 200.0 * 200.0), "{got} vs {want}");
                    // Conjugate iff d sin(θ/2) = 0: a general screw is not conjugate.
                    if want > 1e-2 {
                        prop_assert!(!study::is_conjugate(&a0, &a1, T::from_f64(1e-6)));
                    }
                }

                #[test]
                fn frame_changes_preserve_the_quadric_and_commute_with_the_mapping(
                    p in pose(100.0), f in pose(100.0), g in pose(100.0)
                ) {
                    let (t, ff, gg) = (make::<T>(&p), make::<T>(&f), make::<T>(&g));
                    let tau = FrameChange::new(&ff, &gg);
                    let a = Biquaternion::from_displacement(&t);
                    let moved = tau.apply(&a);
                    prop_assert!(moved.quadric_residual().to_f64().abs() <= EPS * 64.0);
                    let want = ff * t * gg;
                    let scale = 1.0 + 300.0;
                    prop_assert!(max_abs_diff(&moved.to_displacement().unwrap().to_matrix(), &want.to_matrix()) <= EPS * 256.0 * scale);
                    // Theorem 1: <τx, τy> = factor <x, y> for arbitrary x, y.
                    let x = a.to_array();
                    let y = Biquaternion::from_displacement(&gg).to_array();
                    prop_assert!(study_core::algebra::frames::automorphism_defect(&tau, &x, &y).to_f64() <= EPS * 64.0);
                    // and τ fixes G^u.
                    let gu: [T; 8] = core::array::from_fn(|k| if k < 4 { T::ZERO } else { T::from_f64((k as f64) - 5.5) });
                    let img = tau.apply_array(&gu);
                    prop_assert!(img[..4].iter().all(|v| v.to_f64().abs() <= EPS * 1e3 * 1e2));
                }

                #[test]
                fn pivoting_keeps_full_accuracy_near_a_half_turn(
                    axis in prop::array::uniform3(-1.0f64..1.0), delta in 1e-12f64..1e-9, p in prop::array::uniform3(-5.0f64..5.0)
                ) {
                    prop_assume!(axis.iter().map(|x| x * x).sum::<f64>() > 1e-2);
                    let t = Displacement::<T>::from_axis_angle(axis.map(T::from_f64), T::from_f64(std::f64::consts::PI - delta), p.map(T::from_f64)).unwrap();
                    let back = Biquaternion::from_displacement(&t).to_displacement().unwrap();
                    prop_assert!(max_abs_diff(&back.to_matrix(), &t.to_matrix()) <= EPS * 16.0 * 6.0);
                }
            }
        }
    };
}

algebra_laws!(algebra_f64, f64, f64::EPSILON);
algebra_laws!(algebra_f32, f32, f32::EPSILON as f64);

/// The misprinted m31 of eq. (7) (`2 (a2 a3 - a0 a1)`, a copy of m32) gives a matrix that is
/// not a rotation; the corrected entry `2 (a3 a1 + a0 a2)` does, and equals the action (8).
#[test]
fn printed_m31_of_eq_7_is_wrong_and_corrected_entry_is_used() {
    let t = Displacement::from_axis_angle([0.3, -0.5, 0.8], 1.1, [0.0; 3]).unwrap();
    let a = Biquaternion::from_displacement(&t).to_array();
    let h = Biquaternion::from_array(a).paper_matrix();
    let printed = 2.0 * (a[2] * a[3] - a[0] * a[1]);
    let corrected = 2.0 * (a[3] * a[1] + a[0] * a[2]);
    assert!((h[3][1] - corrected).abs() < 1e-15);
    assert!(
        (printed - corrected).abs() > 0.1,
        "the test data must tell the two apart"
    );
    // With the printed entry the third row is not orthogonal to the first.
    let mut bad = h;
    bad[3][1] = printed;
    let dot = |r: &[f64; 4], s: &[f64; 4]| r[1] * s[1] + r[2] * s[2] + r[3] * s[3];
    assert!(dot(&bad[3], &bad[1]).abs() > 0.05);
    assert!(dot(&h[3], &h[1]).abs() < 1e-15);
    // And the corrected matrix is exactly what eq. (8) does to the basis points.
    let y = Biquaternion::from_array(a).act_homogeneous([0.0, 1.0, 0.0, 0.0]);
    assert!((y[3] - h[3][1]).abs() < 1e-15);
}

macro_rules! spline_laws {
    ($name:ident, $t:ty, $interp:expr, $quadric:expr, $twist:expr, $cti:expr) => {
        mod $name {
            use super::*;
            type T = $t;

            fn build(poses: &[Displacement<T>], params: &[T], continuity: Continuity) -> Result<MotionSpline<T>, Error> {
                // The laws are about the construction itself, loops included.
                let options = MotionOptions { construction: Construction::Qb(QbOptions { continuity, image: ImageChoice::Study, ..QbOptions::default() }), max_speed_ratio: None };
                MotionSpline::new(poses, Some(params), &options)
            }

            fn data_scale(poses: &[Displacement<T>]) -> f64 {
                1.0 + poses.iter().flat_map(|p| p.translation()).map(|x| x.to_f64().abs()).fold(0.0, f64::max)
            }

            proptest! {
                #![proptest_config(cases(48))]

                #[test]
                fn the_motion_passes_through_every_pose(steps in pose_sequence(3..=11), ts in increasing(11)) {
                    let poses = sequence::<T>(&steps);
                    let params: Vec<T> = ts[..poses.len()].iter().map(|x| T::from_f64(*x)).collect();
                    let m = build(&poses, &params, Continuity::C1);
                    prop_assume!(m.is_ok());
                    let m = m.unwrap();
                    let scale = data_scale(&poses);
                    for (t, p) in params.iter().zip(&poses) {
                        let err = max_abs_diff(&m.matrix(*t).unwrap(), &p.to_matrix());
                        prop_assert!(err <= $interp * scale, "error {err:e} at t = {t}");
                    }
                }

                #[test]
                fn the_curve_lies_on_the_quadric(steps in pose_sequence(5..=9), ts in increasing(9), u in 0.0f64..1.0) {
                    let poses = sequence::<T>(&steps);
                    let params: Vec<T> = ts[..poses.len()].iter().map(|x| T::from_f64(*x)).collect();
                    let m = build(&poses, &params, Continuity::C1);
                    prop_assume!(m.is_ok());
                    let m = m.unwrap();
                    let (t0, tn) = m.parameter_range();
                    let t = t0 + (tn - t0) * T::from_f64(u);
                    let c = m.study(t).unwrap();
                    let n2: f64 = c.iter().map(|x| x.to_f64() * x.to_f64()).sum();
                    let r = study::bilinear(&c, &c).to_f64().abs() / n2;
                    prop_assert!(r <= $quadric, "residual {r:e}");
                }

                #[test]
                fn default_design_parameters_give_equal_twists_at_every_joint(steps in pose_sequence(5..=11), ts in increasing(11)) {
                    let poses = sequence::<T>(&steps);
                    let params: Vec<T> = ts[..poses.len()].iter().map(|x| T::from_f64(*x)).collect();
                    let m = build(&poses, &params, Continuity::C1);
                    prop_assume!(m.is_ok());
                    let m = m.unwrap();
                    // The same data in f64 measure how ill-conditioned the joints are: the
                    // bound is the scalar's own bound, or the f64 jump scaled from f64's
                    // epsilon to this scalar's, whichever is larger.
                    let p64 = sequence::<f64>(&steps);
                    let m64 = MotionSpline::new(&p64, Some(&ts[..p64.len()]), &MotionOptions { construction: Construction::Qb(QbOptions { image: ImageChoice::Study, ..QbOptions::default() }), max_speed_ratio: None });
                    let jump = |s: &[study_core::Segment<T>], i: usize| {
                        let t = s[i].knots()[2];
                        let (l, r) = (s[i].twist(t).unwrap().to_array(), s[i + 1].twist(t).unwrap().to_array());
                        let n = l.iter().map(|x| x.to_f64().abs()).fold(0.0, f64::max).max(1e-300);
                        (0..6).map(|k| (l[k] - r[k]).to_f64().abs()).fold(0.0, f64::max) / n
                    };
                    let s = m.segments();
                    for i in 0..s.len() - 1 {
                        let d = jump(s, i);
                        // (For f64 itself the bound stays the plain one: the law is not
                        // measured against itself.)
                        let conditioning = match &m64 {
                            Ok(m64) if m64.segments().len() == s.len() && T::EPSILON.to_f64() > f64::EPSILON => {
                                let s64 = m64.segments();
                                let t = s64[i].knots()[2];
                                let (l, r) = (s64[i].twist(t).unwrap().to_array(), s64[i + 1].twist(t).unwrap().to_array());
                                let n = l.iter().map(|x| x.abs()).fold(0.0, f64::max).max(1e-300);
                                (0..6).map(|k| (l[k] - r[k]).abs()).fold(0.0, f64::max) / n / f64::EPSILON
                            }
                            _ => 0.0,
                        };
                        let bound = ($twist as f64).max(10.0 * conditioning * T::EPSILON.to_f64());
                        prop_assert!(d <= bound, "joint {i}: twist jump {:e} (bound {:e})", d, bound);
                    }
                }

                #[test]
                fn every_joint_is_gc1_tangent_lines_agree(steps in pose_sequence(5..=11), ts in increasing(11), gc1 in any::<bool>()) {
                    let poses = sequence::<T>(&steps);
                    let params: Vec<T> = ts[..poses.len()].iter().map(|x| T::from_f64(*x)).collect();
                    let m = build(&poses, &params, if gc1 { Continuity::Gc1 } else { Continuity::C1 });
                    prop_assume!(m.is_ok());
                    let m = m.unwrap();
                    let s = m.segments();
                    for i in 0..s.len() - 1 {
                        let t = s[i].knots()[2];
                        let (c, dl) = s[i].study_with_derivative(t);
                        let (_, dr) = s[i + 1].study_with_derivative(t);
                        let f = |a: [T; 8]| a.map(|x| x.to_f64());
                        prop_assert!(off_line(&f(c), &f(dl), &f(dr)) <= $twist, "joint {i}");
                        // Twists are parallel (GC¹ of the motion).
                        let (l, r) = (s[i].twist(t).unwrap(), s[i + 1].twist(t).unwrap());
                        let cos = (0..6).map(|k| (l.to_array()[k] * r.to_array()[k]).to_f64()).sum::<f64>() / (l.norm() * r.norm()).to_f64();
                        prop_assert!(1.0 - cos <= $twist);
                    }
                }

                #[test]
                fn changes_of_fixed_and_moving_frame_commute_with_the_construction_cti(
                    steps in pose_sequence(5..=9), ts in increasing(9), f in pose(3.0), g in pose(3.0), u in 0.0f64..1.0
                ) {
                    let poses = sequence::<T>(&steps);
                    let params: Vec<T> = ts[..poses.len()].iter().map(|x| T::from_f64(*x)).collect();
                    let (ff, gg) = (make::<T>(&f), make::<T>(&g));
                    let moved: Vec<_> = poses.iter().map(|p| ff * *p * gg).collect();
                    let (m, m2) = (build(&poses, &params, Continuity::C1), build(&moved, &params, Continuity::C1));
                    prop_assume!(m.is_ok() && m2.is_ok());
                    let (m, m2) = (m.unwrap(), m2.unwrap());
                    let (t0, tn) = m.parameter_range();
                    let t = t0 + (tn - t0) * T::from_f64(u);
                    let want = ff * m.displacement(t).unwrap() * gg;
                    let got = m2.displacement(t).unwrap();
                    let scale = data_scale(&poses) + 6.0;
                    prop_assert!(max_abs_diff(&got.to_matrix(), &want.to_matrix()) <= $cti * scale);
                }

                #[test]
                fn changing_one_segments_design_parameter_changes_no_other_segment(
                    steps in pose_sequence(7..=9).prop_filter("even n", |s| s.len() % 2 == 1), ts in increasing(9), w in 0.05f64..0.95
                ) {
                    let poses = sequence::<T>(&steps);
                    let params: Vec<T> = ts[..poses.len()].iter().map(|x| T::from_f64(*x)).collect();
                    let joints = poses.len() / 2 - 1;
                    let mid = |a: T, b: T| (a + b) * T::HALF;
                    let k = |i: usize| params[i.min(params.len() - 1)];
                    let base: Vec<[T; 2]> = (0..joints).map(|j| [mid(k(2 * j + 1), k(2 * j + 2)), mid(k(2 * j + 2), k(2 * j + 3))]).collect();
                    let mut changed = base.clone();
                    changed[0][0] = k(1) + (k(2) - k(1)) * T::from_f64(w); // s_{0,3}: segment 0 only
                    let (oa, ob) = (
                        MotionOptions { construction: Construction::Qb(QbOptions { design_parameters: Some(&base[..]), image: ImageChoice::Study, ..QbOptions::default() }), max_speed_ratio: None },
                        MotionOptions { construction: Construction::Qb(QbOptions { design_parameters: Some(&changed[..]), image: ImageChoice::Study, ..QbOptions::default() }), max_speed_ratio: None },
                    );
                    let (a, b) = (MotionSpline::new(&poses, Some(&params), &oa), MotionSpline::new(&poses, Some(&params), &ob));
                    prop_assume!(a.is_ok() && b.is_ok());
                    let (a, b) = (a.unwrap(), b.unwrap());
                    for i in 1..a.segments().len() {
                        let (s, r) = (&a.segments()[i], &b.segments()[i]);
                        let t = mid(s.knots()[0], s.knots()[2]);
                        prop_assert!(max_abs_diff(&s.matrix(t).unwrap(), &r.matrix(t).unwrap()) == 0.0, "segment {i} changed");
                    }
                }
            }
        }
    };
}

spline_laws!(spline_f64, f64, 1e-10, 1e-12, 1e-9, 1e-9);
spline_laws!(spline_f32, f32, 2e-3, 1e-4, 2e-2, 2e-2);

/// The construction is projective: the sign and scale of the Study representatives do not
/// matter.
#[test]
fn sign_and_scale_of_representatives_do_not_matter() {
    let poses: Vec<Displacement<f64>> = (0..7)
        .map(|i| {
            let s = i as f64;
            Displacement::from_axis_angle(
                [0.4, 1.0, 0.2 * s],
                0.5 * s,
                [s, (0.7 * s).cos(), 0.3 * s],
            )
            .unwrap()
        })
        .collect();
    let params: Vec<f64> = (0..7).map(|i| i as f64 * 1.3).collect();
    let pts: Vec<[f64; 8]> = poses
        .iter()
        .map(|p| Biquaternion::from_displacement(p).to_array())
        .collect();
    let scaled: Vec<[f64; 8]> = pts
        .iter()
        .enumerate()
        .map(|(i, a)| {
            a.map(|x| {
                x * if i % 2 == 0 {
                    -3.7
                } else {
                    0.011 * (i as f64 + 1.0)
                }
            })
        })
        .collect();
    let collect = |p: &[[f64; 8]]| {
        let mut out = Vec::new();
        study_core::construct::algorithm1::algorithm1(
            &StudyQuadric,
            p,
            &params,
            &Default::default(),
            None,
            |_, c: QbCurve<f64, 8>| {
                out.push(c);
                Ok(())
            },
        )
        .unwrap();
        out
    };
    let (a, b) = (collect(&pts), collect(&scaled));
    for (x, y) in a.iter().zip(&b) {
        for k in 0..=20 {
            let t = x.knots()[0] + (x.knots()[2] - x.knots()[0]) * k as f64 / 20.0;
            let (mx, my) = (
                Biquaternion::from_array(x.eval(t)).to_matrix().unwrap(),
                Biquaternion::from_array(y.eval(t)).to_matrix().unwrap(),
            );
            assert!(max_abs_diff(&mx, &my) < 1e-12);
        }
    }
}

/// Five Study points of a general screw sequence: control points for the QB-curve tests.
fn five_control_points() -> [[f64; 8]; 5] {
    let pose = |ax: [f64; 3], ang: f64, p: [f64; 3]| {
        Biquaternion::from_displacement(&Displacement::from_axis_angle(ax, ang, p).unwrap())
            .to_array()
    };
    [
        pose([1.0, 0.0, 0.2], 0.1, [0.0, 0.0, 0.0]),
        pose([0.0, 1.0, 0.3], 0.5, [1.0, 0.2, 0.3]),
        pose([0.2, 0.0, 1.0], 0.9, [2.0, 0.5, 0.1]),
        pose([1.0, 1.0, 0.0], 1.2, [3.0, 1.0, 0.7]),
        pose([1.0, 0.0, 1.0], 1.6, [4.0, 0.0, 1.2]),
    ]
}

/// Theorem 3 (b): a QB-curve touches the conic C_{i0,i1,i4} at A_{i0} and C_{i0,i3,i4} at
/// A_{i4}, and interpolates A_{i0}, A_{i2}, A_{i4}.
#[test]
fn qb_curve_touches_its_end_conics_theorem_3b() {
    let pts = five_control_points();
    let knots = [0.0, 0.8, 2.0];
    let qb = QbCurve::new(&StudyQuadric, pts, knots, 1e-12).unwrap();
    for (j, t) in [(0usize, knots[0]), (2, knots[1]), (4, knots[2])] {
        let c = qb.eval(t);
        // c(t_j) is a multiple of a_j: c lies on the line through 0 and a_j.
        let ratio = c[0] / pts[j][0];
        assert!((0..8).all(|k| (c[k] - ratio * pts[j][k]).abs()
            <= 1e-12 * c.iter().map(|x| x.abs()).fold(0.0, f64::max)));
    }
    let conic = |i: usize, k: usize| {
        study_core::Conic::new(
            &StudyQuadric,
            [pts[0], pts[i], pts[k]],
            [0.0, 1.0, 2.0],
            1e-12,
        )
        .unwrap()
    };
    let derivative = |f: &dyn Fn(f64) -> [f64; 8], t: f64| {
        let h = 1e-6;
        let (a, b) = (f(t + h), f(t - h));
        core::array::from_fn::<f64, 8, _>(|k| (a[k] - b[k]) / (2.0 * h))
    };
    let c014 = conic(1, 4);
    let c034 = conic(3, 4);
    let (c0, dc0) = qb.eval_with_derivative(knots[0]);
    let k0 = derivative(&|t| c014.eval(t), 0.0);
    assert!(off_line(&c0, &k0, &dc0) < 1e-7, "tangent at A0");
    let (c4, dc4) = qb.eval_with_derivative(knots[2]);
    let k4 = derivative(&|t| c034.eval(t), 2.0);
    assert!(off_line(&c4, &k4, &dc4) < 1e-7, "tangent at A4");
    // The control point A1 itself is not on the tangent line (the test can fail).
    assert!(off_line(&c0, &k0, &pts[2]) > 1e-3);
    // Theorem 3 (a): on the quadric.
    for k in 0..=10 {
        let c = qb.eval(0.2 * k as f64);
        assert!(StudyQuadric.form(&c, &c).abs() <= 1e-13 * c.iter().map(|x| x * x).sum::<f64>());
    }
}

/// Spherical and planar data: Study's quadric alone fails with the named error; the sphere
/// and the cylinder interpolate, stay in their subgroup, and are frame invariant.
mod degenerate_images {
    use super::*;

    fn spherical(n: usize) -> Vec<Displacement<f64>> {
        let centre = [1.0, -2.0, 0.5];
        (0..n)
            .map(|i| {
                let s = i as f64;
                let r = Displacement::from_axis_angle(
                    [0.3 + 0.1 * s, 1.0, -0.2 * s],
                    0.4 + 0.3 * s,
                    [0.0; 3],
                )
                .unwrap();
                Displacement::from_translation(centre)
                    * r
                    * Displacement::from_translation(centre.map(|v| -v))
            })
            .collect()
    }

    fn planar(n: usize) -> Vec<Displacement<f64>> {
        // Planar motion in a tilted plane.
        let tilt = Displacement::from_axis_angle([1.0, 1.0, 0.0], 0.7, [0.5, 0.0, 2.0]).unwrap();
        (0..n)
            .map(|i| {
                let s = i as f64;
                let p = Displacement::from_axis_angle(
                    [0.0, 0.0, 1.0],
                    0.35 * s + 0.1 * s * s,
                    [s, (0.8 * s).sin(), 0.0],
                )
                .unwrap();
                tilt * p * tilt.inverse()
            })
            .collect()
    }

    fn check(poses: &[Displacement<f64>], image: ImageKind) {
        let params: Vec<f64> = (0..poses.len())
            .map(|i| i as f64 * 0.9 + 0.1 * (i * i) as f64)
            .collect();
        let err = MotionSpline::new(
            poses,
            Some(&params),
            &MotionOptions {
                construction: Construction::Qb(QbOptions {
                    image: ImageChoice::Study,
                    ..QbOptions::default()
                }),
                ..MotionOptions::algorithm1()
            },
        );
        assert!(
            matches!(
                err,
                Err(Error::Conjugate {
                    relation: study_core::Relation::PureRotation,
                    ..
                })
            ),
            "Study's quadric must fail on {image:?} data, got {err:?}"
        );
        let m = MotionSpline::new(poses, Some(&params), &MotionOptions::algorithm1()).unwrap();
        assert_eq!(m.image(), image);
        for (t, p) in params.iter().zip(poses) {
            assert!(m.displacement(*t).unwrap().approx_eq(p, 1e-10));
        }
        let s = m.segments();
        for i in 0..s.len() - 1 {
            let t = s[i].knots()[2];
            let (l, r) = (
                s[i].twist(t).unwrap().to_array(),
                s[i + 1].twist(t).unwrap().to_array(),
            );
            let n = l.iter().map(|x| x.abs()).fold(0.0, f64::max);
            assert!(
                (0..6).all(|k| (l[k] - r[k]).abs() <= 1e-9 * n),
                "C1 at joint {i}"
            );
        }
        // Stays in the subgroup: compare with the first pose's invariants.
        let f = Displacement::from_axis_angle([0.2, -1.0, 0.4], 2.0, [3.0, 1.0, -1.0]).unwrap();
        let g = Displacement::from_axis_angle([1.0, 0.1, 0.4], -1.2, [0.0, 2.0, 1.0]).unwrap();
        let moved: Vec<_> = poses.iter().map(|p| f * *p * g).collect();
        let m2 = MotionSpline::new(&moved, Some(&params), &MotionOptions::algorithm1()).unwrap();
        assert_eq!(m2.image(), image);
        let (t0, tn) = m.parameter_range();
        for k in 0..=40 {
            let t = t0 + (tn - t0) * k as f64 / 40.0;
            let want = f * m.displacement(t).unwrap() * g;
            assert!(
                m2.displacement(t).unwrap().approx_eq(&want, 1e-9),
                "CTI at t = {t}"
            );
            let c = m.study(t).unwrap();
            assert!(study::bilinear(&c, &c).abs() <= 1e-12 * c.iter().map(|x| x * x).sum::<f64>());
        }
    }

    #[test]
    fn spherical_data_are_interpolated_on_the_sphere() {
        let poses = spherical(9);
        check(&poses, ImageKind::Sphere);
        // Every pose of the motion keeps the centre fixed.
        let m = MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).unwrap();
        for k in 0..=32 {
            let x = m.point(8.0 * k as f64 / 32.0, [1.0, -2.0, 0.5]).unwrap();
            assert!(
                (x[0] - 1.0).abs() < 1e-12
                    && (x[1] + 2.0).abs() < 1e-12
                    && (x[2] - 0.5).abs() < 1e-12
            );
        }
    }

    #[test]
    fn planar_data_are_interpolated_on_the_cylinder() {
        let poses = planar(9);
        check(&poses, ImageKind::Cylinder);
        let m = MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).unwrap();
        // Every body point stays in its plane: the height along the tilted normal is constant.
        let tilt = Displacement::from_axis_angle([1.0, 1.0, 0.0], 0.7, [0.5, 0.0, 2.0]).unwrap();
        let n = tilt.transform_vector([0.0, 0.0, 1.0]);
        let x = [0.3, 0.7, -0.4];
        let h0 = {
            let p = poses[0].transform_point(x);
            (0..3).map(|k| p[k] * n[k]).sum::<f64>()
        };
        for k in 0..=32 {
            let p = m.point(8.0 * k as f64 / 32.0, x).unwrap();
            let h = (0..3).map(|k| p[k] * n[k]).sum::<f64>();
            assert!((h - h0).abs() < 1e-12);
        }
    }

    #[test]
    fn pure_translations_are_rejected() {
        let poses: Vec<_> = (0..5)
            .map(|i| Displacement::from_translation([i as f64, (i * i) as f64, 0.0]))
            .collect();
        assert_eq!(
            MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).unwrap_err(),
            Error::PureTranslations
        );
        let e = MotionSpline::new(
            &poses,
            None,
            &MotionOptions {
                construction: Construction::Qb(QbOptions {
                    image: ImageChoice::Study,
                    ..QbOptions::default()
                }),
                ..MotionOptions::algorithm1()
            },
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::Conjugate {
                    relation: study_core::Relation::PureTranslation,
                    ..
                }
            ),
            "{e:?}"
        );
    }

    #[test]
    fn requested_image_must_fit() {
        let poses = planar(7);
        let e = MotionSpline::new(
            &poses,
            None,
            &MotionOptions {
                construction: Construction::Qb(QbOptions {
                    image: ImageChoice::Sphere,
                    ..QbOptions::default()
                }),
                ..MotionOptions::algorithm1()
            },
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::ImageMismatch {
                    image: ImageKind::Sphere,
                    ..
                }
            ),
            "{e:?}"
        );
        let general: Vec<_> = (0..5)
            .map(|i| {
                Displacement::from_axis_angle(
                    [1.0, i as f64, 0.3],
                    0.5 * i as f64,
                    [i as f64, 0.0, 0.2 * i as f64],
                )
                .unwrap()
            })
            .collect();
        let e = MotionSpline::new(
            &general,
            None,
            &MotionOptions {
                construction: Construction::Qb(QbOptions {
                    image: ImageChoice::Cylinder,
                    ..QbOptions::default()
                }),
                ..MotionOptions::algorithm1()
            },
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::ImageMismatch {
                    image: ImageKind::Cylinder,
                    ..
                }
            ),
            "{e:?}"
        );
    }
}

/// ERRATA E2/E3: without the bar, `c · y · c_e` (eqs. (12), (18)) and `b · y · b_e` (eq. (9))
/// are not point maps (the primal part of the image of a point is not real); with the bar
/// they are, and they equal matrix (7).
#[test]
fn printed_eq_12_without_the_bar_is_not_a_point_map() {
    let t = Displacement::from_axis_angle([1.0, -2.0, 0.5], 0.9, [1.0, 2.0, -3.0]).unwrap();
    let c = Biquaternion::from_displacement(&t);
    let y = Biquaternion::from_homogeneous_point([1.0, 0.5, -0.25, 2.0]);
    let printed = c * y * c.e_conjugate();
    let corrected = c.conjugate() * y * c.e_conjugate();
    assert!(
        printed.primal.vector().iter().any(|v| v.abs() > 1e-3),
        "printed form maps a point to a non-point"
    );
    assert!(corrected.primal.vector().iter().all(|v| v.abs() < 1e-15));
    assert!(corrected.dual.w.abs() < 1e-15);
    let x = corrected.dual.vector();
    let want = t.transform_point([0.5, -0.25, 2.0]);
    assert!((0..3).all(|k| (x[k] / corrected.primal.w - want[k]).abs() < 1e-14));
}

/// ERRATA E5: each of the six pairs of (17)(ii) is needed; a conjugate pair outside the list
/// (`<a_0, a_2>`) does no harm.
#[test]
fn reconstructed_condition_list_17_is_checked_pair_by_pair() {
    let base = five_control_points();
    let knots = [0.0, 1.0, 2.0];
    assert!(QbCurve::new(&StudyQuadric, base, knots, 1e-12).is_ok());
    // Make point k a pure rotation of point j (so <a_j, a_k> = 0): about an axis through the
    // position of pose j.
    let conjugate_to = |j: usize| {
        let d = Biquaternion::from_array(base[j]).to_displacement().unwrap();
        let p = d.translation();
        let rot = Displacement::from_translation(p)
            * Displacement::from_axis_angle([0.3, 0.2, 1.0], 0.7, [0.0; 3]).unwrap()
            * Displacement::from_translation(p.map(|v| -v));
        Biquaternion::from_displacement(&(rot * d)).to_array()
    };
    for (j, k) in [(1usize, 4usize), (2, 3), (0, 4), (1, 3), (0, 3), (1, 2)] {
        let mut pts = base;
        pts[k] = conjugate_to(j);
        assert!(study::bilinear(&pts[j], &pts[k]).abs() < 1e-12);
        let e = QbCurve::new(&StudyQuadric, pts, knots, 1e-9).unwrap_err();
        assert!(
            matches!(e, Error::Conjugate { .. }),
            "pair ({j},{k}) must be rejected"
        );
    }
    // <a0, a2> = 0 is allowed: the curve still interpolates A0, A2, A4.
    let mut pts = base;
    pts[2] = conjugate_to(0);
    let qb = QbCurve::new(&StudyQuadric, pts, knots, 1e-9).unwrap();
    for (j, t) in [(0usize, 0.0), (2, 1.0), (4, 2.0)] {
        let got = Biquaternion::from_array(qb.eval(t))
            .to_displacement()
            .unwrap();
        let want = Biquaternion::from_array(pts[j]).to_displacement().unwrap();
        assert!(got.approx_eq(&want, 1e-10), "A{j}");
    }
}

/// Example 1: SO(3) is the generator x4 = x5 = x6 = x7 = 0, SE(2) (rotations about axes
/// parallel to z, translations in the xy-plane) the generator x1 = x2 = x4 = x7 = 0; the
/// points of a generator are pairwise conjugate (Theorem 2 (b)), so Algorithm 1 on M6 has no
/// result there, and after any change of frames the data are still recognised.
#[test]
fn example_1_generators_and_their_recognition() {
    let rot = |ax: [f64; 3], ang: f64| Displacement::from_axis_angle(ax, ang, [0.0; 3]).unwrap();
    let so3: Vec<_> = (0..6)
        .map(|i| rot([1.0, 0.2 * i as f64, -0.3], 0.5 + 0.4 * i as f64))
        .collect();
    let se2: Vec<_> = (0..6)
        .map(|i| {
            Displacement::from_axis_angle(
                [0.0, 0.0, 1.0],
                0.3 + 0.5 * i as f64,
                [i as f64, (i * i) as f64 * 0.2, 0.0],
            )
            .unwrap()
        })
        .collect();
    for p in &so3 {
        let a = Biquaternion::from_displacement(p).to_array();
        assert!(a[4..].iter().all(|x| x.abs() < 1e-15), "SO(3): {a:?}");
    }
    for p in &se2 {
        let a = Biquaternion::from_displacement(p).to_array();
        assert!(
            [a[1], a[2], a[4], a[7]].iter().all(|x| x.abs() < 1e-15),
            "SE(2): {a:?}"
        );
    }
    for set in [&so3, &se2] {
        for p in set.iter() {
            for q in set.iter() {
                let (a, b) = (
                    Biquaternion::from_displacement(p).to_array(),
                    Biquaternion::from_displacement(q).to_array(),
                );
                assert!(study::bilinear(&a, &b).abs() < 1e-14);
            }
        }
    }
    // α Γ β: the same sets after frame changes are recognised as sphere and cylinder.
    let f = Displacement::from_axis_angle([0.3, -1.0, 0.2], 1.3, [2.0, -1.0, 4.0]).unwrap();
    let g = Displacement::from_axis_angle([1.0, 0.5, 0.0], -0.7, [0.5, 0.5, -1.0]).unwrap();
    let moved = |s: &[Displacement<f64>]| s.iter().map(|p| f * *p * g).collect::<Vec<_>>();
    assert_eq!(
        study_core::construct::image::detect(&moved(&so3), 1e-9)
            .unwrap()
            .kind,
        ImageKind::Sphere
    );
    assert_eq!(
        study_core::construct::image::detect(&moved(&se2), 1e-9)
            .unwrap()
            .kind,
        ImageKind::Cylinder
    );
    let general: Vec<_> = (0..6)
        .map(|i| {
            Displacement::from_axis_angle(
                [1.0, 0.2 * i as f64, -0.3],
                0.5 + 0.4 * i as f64,
                [i as f64, 0.3, 0.1 * (i * i) as f64],
            )
            .unwrap()
        })
        .collect();
    assert_eq!(
        study_core::construct::image::detect(&general, 1e-9)
            .unwrap()
            .kind,
        ImageKind::Study
    );
}

/// The motion-design laws on the sphere S^3 and the cylinder Z^3, for random spherical and
/// planar data seen through random frames (`F · P_i · G`).
mod degenerate_laws {
    use super::*;

    fn check(
        poses: &[Displacement<f64>],
        params: &[f64],
        image: ImageKind,
        f: &Displacement<f64>,
        g: &Displacement<f64>,
    ) -> Result<(), TestCaseError> {
        // Well-behaved motions only (the default quality check): a motion that loops is as
        // sensitive to the round-off of the frame fit as it is fast.
        let options = MotionOptions::algorithm1();
        let m = MotionSpline::new(poses, Some(params), &options);
        prop_assume!(m.is_ok());
        let m = m.unwrap();
        prop_assert_eq!(m.image(), image);
        let scale = 1.0
            + poses
                .iter()
                .flat_map(|p| p.translation())
                .map(f64::abs)
                .fold(0.0, f64::max);
        for (t, p) in params.iter().zip(poses) {
            prop_assert!(max_abs_diff(&m.matrix(*t).unwrap(), &p.to_matrix()) <= 1e-10 * scale);
        }
        let s = m.segments();
        for i in 0..s.len() - 1 {
            let t = s[i].knots()[2];
            let (l, r) = (
                s[i].twist(t).unwrap().to_array(),
                s[i + 1].twist(t).unwrap().to_array(),
            );
            let n = l.iter().map(|x| x.abs()).fold(0.0, f64::max);
            prop_assert!(
                (0..6).all(|k| (l[k] - r[k]).abs() <= 1e-9 * n),
                "C1 at joint {}",
                i
            );
        }
        let moved: Vec<_> = poses.iter().map(|p| *f * *p * *g).collect();
        let m2 = MotionSpline::new(
            &moved,
            Some(params),
            &MotionOptions {
                max_speed_ratio: None,
                ..options
            },
        )
        .unwrap();
        prop_assert_eq!(m2.image(), image);
        let (t0, tn) = m.parameter_range();
        for k in 0..=16 {
            let t = t0 + (tn - t0) * k as f64 / 16.0;
            let want = *f * m.displacement(t).unwrap() * *g;
            let d = max_abs_diff(&m2.displacement(t).unwrap().to_matrix(), &want.to_matrix());
            prop_assert!(
                d <= 1e-9 * (scale + 20.0),
                "CTI off by {:e} at t = {} (scale {})",
                d,
                t,
                scale
            );
            let c = m.study(t).unwrap();
            prop_assert!(
                study::bilinear(&c, &c).abs() <= 1e-12 * c.iter().map(|x| x * x).sum::<f64>()
            );
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(cases(32))]

        #[test]
        fn spherical_data_obey_the_laws_on_the_sphere(
            steps in pose_sequence(3..=9), ts in increasing(9), centre in prop::array::uniform3(-3.0f64..3.0), f in pose(3.0), g in pose(3.0)
        ) {
            let c = Displacement::from_translation(centre);
            let poses: Vec<_> = sequence::<f64>(&steps).iter().map(|p| c * Displacement::from_rotation_translation(p.rotation_quaternion(), [0.0; 3]).unwrap() * c.inverse()).collect();
            check(&poses, &ts[..poses.len()], ImageKind::Sphere, &make(&f), &make(&g))?;
        }

        #[test]
        fn planar_data_obey_the_laws_on_the_cylinder(
            angles in prop::collection::vec(0.3f64..0.8, 3..=9), shifts in prop::collection::vec(prop::array::uniform2(0.2f64..0.6), 9), tilt in pose(2.0), f in pose(3.0), g in pose(3.0)
        ) {
            let tilt = make::<f64>(&tilt);
            let (mut phi, mut x, mut y) = (0.0, 0.0, 0.0);
            let poses: Vec<_> = angles.iter().zip(&shifts).map(|(a, s)| {
                phi += a;
                x += s[0];
                y += s[1];
                tilt * Displacement::from_axis_angle([0.0, 0.0, 1.0], phi, [x, y, 0.0]).unwrap() * tilt.inverse()
            }).collect();
            let ts: Vec<f64> = (0..poses.len()).map(|i| i as f64).collect();
            check(&poses, &ts, ImageKind::Cylinder, &make(&f), &make(&g))?;
        }
    }
}
