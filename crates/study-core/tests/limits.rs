//! Numerical limits, measured (issue: hardening). Each test prints what it measured
//! (`cargo test -p study-core --test integration limits:: -- --nocapture`) and asserts the
//! documented bound.

use study_core::{Displacement, MotionCurve, MotionOptions, MotionSpline, Real};

fn sweep<T: Real>(n: usize, scale: f64, angle: f64) -> Vec<Displacement<T>> {
    (0..n)
        .map(|i| {
            let s = i as f64;
            let f = |x: f64| T::from_f64(x);
            Displacement::from_axis_angle(
                [f(0.2), f(0.3), f(1.0)],
                f(angle * s),
                [
                    f(scale * (1.0 + 0.5 * s)),
                    f(scale * 0.3 * s * s),
                    f(scale * 0.1 * s),
                ],
            )
            .unwrap()
        })
        .collect()
}

/// Largest interpolation error at the knots, relative to `1 + max |p|`.
fn interpolation_error<T: Real>(m: &MotionSpline<T>, poses: &[Displacement<T>]) -> f64 {
    let scale = 1.0
        + poses
            .iter()
            .flat_map(|p| p.translation())
            .map(|x| x.to_f64().abs())
            .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for (t, p) in m.params().iter().zip(poses) {
        let (a, b) = (m.matrix(*t).unwrap(), p.to_matrix());
        for r in 0..3 {
            for c in 0..4 {
                worst = worst.max((a[r][c] - b[r][c]).to_f64().abs() / scale);
            }
        }
    }
    worst
}

#[test]
fn translations_up_to_1e6_with_small_rotations() {
    for scale in [1.0, 1e3, 1e6] {
        let poses = sweep::<f64>(9, scale, 0.05);
        let m = MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).unwrap();
        let e = interpolation_error(&m, &poses);
        println!(
            "translation scale {scale:e}, rotation steps 0.05 rad: relative interpolation error {e:.2e}"
        );
        assert!(e <= 1e-12);
    }
}

#[test]
fn rotations_within_1e_9_of_a_half_turn() {
    for delta in [1e-3, 1e-6, 1e-9] {
        let angle = std::f64::consts::PI - delta;
        let poses: Vec<Displacement<f64>> = (0..7)
            .map(|i| {
                let s = i as f64;
                // Every pose is a near half-turn about a slowly tilting axis.
                Displacement::from_axis_angle([0.1 * s, 1.0, 0.3], angle, [s, 0.2 * s * s, 0.5])
                    .unwrap()
            })
            .collect();
        let m = MotionSpline::new(
            &poses,
            None,
            &MotionOptions {
                max_speed_ratio: None,
                ..MotionOptions::algorithm1()
            },
        )
        .unwrap();
        let e = interpolation_error(&m, &poses);
        println!("rotations pi - {delta:e}: relative interpolation error {e:.2e}");
        assert!(e <= 1e-12);
    }
}

#[test]
fn parameters_spanning_1e_minus_6_to_1e6() {
    let poses = sweep::<f64>(9, 1.0, 0.3);
    for span in [1e-6, 1.0, 1e6] {
        for offset in [0.0, 1e6] {
            let params: Vec<f64> = (0..9)
                .map(|i| offset + span * (i as f64 + 0.1 * (i * i) as f64))
                .collect();
            let m = MotionSpline::new(&poses, Some(&params), &MotionOptions::algorithm1()).unwrap();
            let e = interpolation_error(&m, &poses);
            // Twist scales as 1/span: compare relative to its size.
            let s = m.segments();
            let t = s[0].knots()[2];
            let (l, r) = (s[0].twist(t).unwrap(), s[1].twist(t).unwrap());
            let jump = (0..6)
                .map(|k| (l.to_array()[k] - r.to_array()[k]).abs())
                .fold(0.0, f64::max)
                / l.norm();
            println!(
                "parameter span {span:e}, offset {offset:e}: interpolation {e:.2e}, relative twist jump at a joint {jump:.2e}"
            );
            // An offset of 1e6 with a span of 1e-6 leaves 1e-12 / 1e-16 = 4 digits of the
            // parameter itself: the bound is relative to the parameter's resolution.
            let resolution = f64::EPSILON * (offset.abs() + span * 10.0) / span;
            assert!(e <= 1e-12 + 1e2 * resolution, "interpolation {e:e}");
            assert!(jump <= 1e-9 + 1e3 * resolution, "twist jump {jump:e}");
        }
    }
}

#[test]
fn f32_against_f64_on_the_shipped_poses() {
    let text = include_str!("data/poses.json");
    let data: serde_json::Value = serde_json::from_str(text).unwrap();
    let mats: Vec<[[f64; 4]; 4]> = data["poses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| core::array::from_fn(|i| core::array::from_fn(|j| p[i][j].as_f64().unwrap())))
        .collect();
    let params: Vec<f64> = data["params"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let p64: Vec<Displacement<f64>> = mats
        .iter()
        .enumerate()
        .map(|(i, m)| Displacement::from_matrix_with_tolerance(m, 1e-6, i).unwrap())
        .collect();
    let p32: Vec<Displacement<f32>> = mats
        .iter()
        .enumerate()
        .map(|(i, m)| {
            Displacement::from_matrix_with_tolerance(&m.map(|r| r.map(|x| x as f32)), 1e-5, i)
                .unwrap()
        })
        .collect();
    let t32: Vec<f32> = params.iter().map(|x| *x as f32).collect();
    let m64 = MotionSpline::new(&p64, Some(&params), &MotionOptions::algorithm1()).unwrap();
    let m32 = MotionSpline::new(&p32, Some(&t32), &MotionOptions::algorithm1()).unwrap();
    let (mut worst, mut knots) = (0.0f64, 0.0f64);
    for k in 0..=1000 {
        let t = params[0] + (params[8] - params[0]) * k as f64 / 1000.0;
        let (a, b) = (m64.matrix(t).unwrap(), m32.matrix(t as f32).unwrap());
        for r in 0..3 {
            for c in 0..4 {
                worst = worst.max((a[r][c] - b[r][c] as f64).abs());
            }
        }
    }
    for (t, m) in t32.iter().zip(&mats) {
        let b = m32.matrix(*t).unwrap();
        for r in 0..3 {
            for c in 0..4 {
                knots = knots.max((m[r][c] - b[r][c] as f64).abs());
            }
        }
    }
    println!(
        "UR5e sweep in f32: largest deviation from the f64 motion {worst:.2e} (metres / rotation entries), at the knots {knots:.2e}"
    );
    assert!(worst <= 2e-5 && knots <= 2e-6);
}
