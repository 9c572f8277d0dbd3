//! The cross-language test vectors in `tests/vectors/reference.json` (from an independent
//! implementation of the paper with the corrections of ERRATA.md).

use serde_json::Value;
use study_core::{
    Biquaternion, Continuity, Displacement, ImageChoice, ImageKind, MotionCurve, MotionOptions,
    MotionSpline, QbOptions,
};

fn vectors() -> Value {
    let text = include_str!("vectors/reference.json");
    serde_json::from_str(text).expect("reference.json parses")
}

/// The poses and parameters of a spline case.
fn poses_and_params(case: &Value) -> (Vec<Displacement<f64>>, Vec<f64>) {
    let poses = case["poses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| Displacement::from_matrix(&matrix(p)).unwrap())
        .collect();
    let params = case["params"].as_array().unwrap().iter().map(f).collect();
    (poses, params)
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

fn matrix(v: &Value) -> [[f64; 4]; 4] {
    core::array::from_fn(|i| core::array::from_fn(|j| f(&v[i][j])))
}

fn array<const N: usize>(v: &Value) -> [f64; N] {
    core::array::from_fn(|i| f(&v[i]))
}

/// `min over ±` of the distance between two projective points after normalising both.
fn projective_distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let na = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let nb = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    let plus = (0..N)
        .map(|k| (a[k] / na - b[k] / nb).abs())
        .fold(0.0, f64::max);
    let minus = (0..N)
        .map(|k| (a[k] / na + b[k] / nb).abs())
        .fold(0.0, f64::max);
    plus.min(minus)
}

#[test]
fn study_points_of_special_and_random_poses() {
    let v = vectors();
    let cases = v["mapping"].as_array().unwrap();
    assert!(cases.len() >= 10);
    for (i, case) in cases.iter().enumerate() {
        let t = Displacement::from_matrix(&matrix(&case["pose"])).unwrap();
        let a = Biquaternion::from_displacement(&t).to_array();
        let want: [f64; 8] = array(&case["study"]);
        // The vectors are normalised with the pivot component positive: so are ours.
        let err = (0..8).map(|k| (a[k] - want[k]).abs()).fold(0.0, f64::max);
        let scale = 1.0 + want.iter().map(|x| x.abs()).fold(0.0, f64::max);
        assert!(err <= 1e-13 * scale, "mapping case {i}: {a:?} vs {want:?}");
        // And back (eq. (7)).
        let back = Biquaternion::from_array(want).to_matrix().unwrap();
        let m = matrix(&case["pose"]);
        for r in 0..4 {
            for c in 0..4 {
                assert!(
                    (back[r][c] - m[r][c]).abs() <= 1e-13 * scale,
                    "inverse case {i}"
                );
            }
        }
    }
}

#[test]
fn splines_match_matrices_twists_and_control_points() {
    let v = vectors();
    for case in v["splines"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (poses, params) = poses_and_params(case);
        let image = match case["image"].as_str().unwrap() {
            "study" => (ImageChoice::Study, ImageKind::Study),
            "sphere" => (ImageChoice::Sphere, ImageKind::Sphere),
            "cylinder" => (ImageChoice::Cylinder, ImageKind::Cylinder),
            other => panic!("unknown image {other}"),
        };
        let continuity = match case["continuity"].as_str().unwrap() {
            "C1" => Continuity::C1,
            _ => Continuity::Gc1,
        };
        // The vectors reproduce the paper's construction whatever its quality; the seven-pose
        // splines loop (speed ratio about 170-270, the relative screws change handedness),
        // which the default quality check rejects: see `seven_pose_reference_motion_loops`.
        let qb = QbOptions {
            continuity,
            ..QbOptions::default()
        };
        let options = MotionOptions::qb(qb).with_max_speed_ratio(None);
        // The defaults choose the same image automatically...
        let auto = MotionSpline::new(&poses, Some(&params), &options).unwrap();
        assert_eq!(auto.image(), image.1, "{name}: automatic image");
        // ... and the requested one gives the same motion.
        let options = MotionOptions::qb(QbOptions {
            image: image.0,
            ..qb
        })
        .with_max_speed_ratio(None);
        let m = MotionSpline::new(&poses, Some(&params), &options).unwrap();
        let scale = 1.0
            + poses
                .iter()
                .map(|p| p.translation().iter().map(|x| x.abs()).fold(0.0, f64::max))
                .fold(0.0, f64::max);
        let ts: Vec<f64> = case["t"].as_array().unwrap().iter().map(f).collect();
        let (mut worst_m, mut worst_w) = (0.0f64, 0.0f64);
        for (k, t) in ts.iter().enumerate() {
            let got = m.matrix(*t).unwrap();
            let want = matrix(&case["matrices"][k]);
            for r in 0..4 {
                for c in 0..4 {
                    worst_m = worst_m.max((got[r][c] - want[r][c]).abs() / scale);
                }
            }
            let tw = m.twist(*t).unwrap().to_array();
            let want: [f64; 6] = array(&case["twists"][k]);
            let tscale = 1.0 + want.iter().map(|x| x.abs()).fold(0.0, f64::max);
            for c in 0..6 {
                worst_w = worst_w.max((tw[c] - want[c]).abs() / tscale);
            }
        }
        assert!(worst_m <= 1e-10, "{name}: matrices differ by {worst_m:e}");
        assert!(worst_w <= 1e-9, "{name}: twists differ by {worst_w:e}");
        let segs = case["segment_control_points"].as_array().unwrap();
        assert_eq!(segs.len(), m.segments().len(), "{name}: segment count");
        for (i, (seg, want)) in m.segments().iter().zip(segs).enumerate() {
            for j in 0..5 {
                let w: [f64; 8] = array(&want[j]);
                let d = projective_distance(&seg.control_points()[j], &w);
                assert!(
                    d <= 1e-10,
                    "{name}: control point A_({i},{j}) differs by {d:e}: {:?} vs {w:?}",
                    seg.control_points()[j]
                );
            }
        }
    }
}

#[test]
fn seven_pose_reference_motion_loops_and_the_default_check_says_so() {
    let v = vectors();
    let case = &v["splines"][1];
    let (poses, params) = poses_and_params(case);
    match MotionSpline::new(&poses, Some(&params), &MotionOptions::algorithm1()) {
        Err(study_core::Error::MotionSwings {
            handedness_changes: true,
            ratio,
            ..
        }) => assert!(ratio > 100.0),
        other => panic!("expected MotionSwings, got {other:?}"),
    }
    // The five-pose, sphere and cylinder vectors pass the default check.
    for k in [0usize, 3, 4] {
        let case = &v["splines"][k];
        let (poses, params) = poses_and_params(case);
        assert!(
            MotionSpline::new(&poses, Some(&params), &MotionOptions::algorithm1()).is_ok(),
            "case {k}"
        );
    }
}
