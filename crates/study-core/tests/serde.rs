//! Saved motions (feature `serde`): round trips are exact; tampered, truncated or foreign
//! files are errors, never a different motion.
#![cfg(feature = "serde")]

use study_core::{
    Construction, Continuity, CubicOptions, Displacement, End, Method, MotionCurve, MotionOptions,
    MotionSpline, QbOptions, Segment, Twist,
};

fn motion() -> MotionSpline<f64> {
    let poses: Vec<Displacement<f64>> = (0..7)
        .map(|i| {
            let s = i as f64;
            Displacement::from_axis_angle([0.2, 0.3, 1.0], 0.4 * s, [s, 0.5 * s * s, 0.1 * s])
                .unwrap()
        })
        .collect();
    let params = [0.0, 0.7, 1.9, 2.5, 3.9, 4.4, 6.0];
    MotionSpline::new(
        &poses,
        Some(&params),
        &MotionOptions {
            construction: Construction::Qb(QbOptions {
                continuity: Continuity::C1,
                ..QbOptions::default()
            }),
            ..MotionOptions::algorithm1()
        },
    )
    .unwrap()
}

#[test]
fn json_round_trip_is_bit_for_bit() {
    let m = motion();
    let text = serde_json::to_string(&m).unwrap();
    let back: MotionSpline<f64> = serde_json::from_str(&text).unwrap();
    assert_eq!(back, m);
    for k in 0..=600 {
        let t = 6.0 * k as f64 / 600.0;
        assert_eq!(back.matrix(t).unwrap(), m.matrix(t).unwrap());
        assert_eq!(back.twist(t).unwrap(), m.twist(t).unwrap());
    }
    // The schema's header.
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], "study-motion");
    assert_eq!(v["version"], 2);
    assert_eq!(v["method"], "qb");
    assert_eq!(v["image"], "study");
    assert_eq!(v["continuity"], "C1");
    assert!(v.get("cubic").is_none());
}

#[test]
fn cubic_motions_save_their_construction() {
    let poses: Vec<Displacement<f64>> = (0..6)
        .map(|i| {
            let s = f64::from(i);
            Displacement::from_axis_angle([0.3, 1.0, 0.2], 0.5 * s, [s, 0.2 * s * s, 0.0]).unwrap()
        })
        .collect();
    let options = MotionOptions::cubic(CubicOptions {
        start: End::Natural,
        end: End::Twist(Twist {
            angular: [0.1, 0.0, 0.2],
            linear: [1.0, 0.0, 0.0],
        }),
        ..CubicOptions::default()
    });
    let m = MotionSpline::new(&poses, None, &options).unwrap();
    let text = serde_json::to_string(&m).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["method"], "cubic");
    assert_eq!(v["cubic"]["start"], "natural");
    assert!(v.get("continuity").is_none() && v.get("design_parameters").is_none());
    assert_eq!(v["segments"][0]["method"], "cubic");
    let back: MotionSpline<f64> = serde_json::from_str(&text).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.method(), Method::Cubic);
    // Options of the other construction in a cubic file are an error.
    let mut bad = v.clone();
    bad["continuity"] = serde_json::json!("C1");
    assert!(serde_json::from_value::<MotionSpline<f64>>(bad).is_err());
    let mut bad = v;
    bad["cubic"]["start"] = serde_json::json!("rest");
    let e = serde_json::from_value::<MotionSpline<f64>>(bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("tampered"), "{e}");
}

/// A file written by schema version 1 (the paper's construction, no `method`) loads as the
/// motion built now, and is written again as version 2.
#[test]
fn version_1_files_still_load() {
    let text = include_str!("vectors/motion_c1_v1.json");
    assert!(!text.contains("\"method\""));
    let loaded: MotionSpline<f64> = serde_json::from_str(text).unwrap();
    assert_eq!(loaded.method(), Method::Qb);
    let current: MotionSpline<f64> =
        serde_json::from_str(include_str!("vectors/motion_c1.json")).unwrap();
    assert_eq!(loaded, current);
}

#[test]
fn tampered_truncated_and_foreign_files_are_rejected() {
    let text = serde_json::to_string(&motion()).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // A changed coefficient.
    let c = v["segments"][1]["pieces"][0]["coefficients"][2][5]
        .as_f64()
        .unwrap();
    v["segments"][1]["pieces"][0]["coefficients"][2][5] = serde_json::json!(c * (1.0 + 1e-12));
    let e = serde_json::from_value::<MotionSpline<f64>>(v)
        .unwrap_err()
        .to_string();
    assert!(e.contains("tampered"), "{e}");
    // A changed pose: no longer rigid.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["poses"][3][0][0] = serde_json::json!(1.5);
    let e = serde_json::from_value::<MotionSpline<f64>>(v)
        .unwrap_err()
        .to_string();
    assert!(e.contains("pose 3"), "{e}");
    // A wrong version and a foreign format.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["version"] = serde_json::json!(3);
    assert!(
        serde_json::from_value::<MotionSpline<f64>>(v)
            .unwrap_err()
            .to_string()
            .contains("version")
    );
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["format"] = serde_json::json!("something-else");
    assert!(serde_json::from_value::<MotionSpline<f64>>(v).is_err());
    // Truncated at every tenth of its length.
    for k in 1..10 {
        let cut = &text[..text.len() * k / 10];
        assert!(serde_json::from_str::<MotionSpline<f64>>(cut).is_err());
    }
    // A missing segment.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["segments"].as_array_mut().unwrap().pop();
    assert!(serde_json::from_value::<MotionSpline<f64>>(v).is_err());
}

#[test]
fn value_types_round_trip_and_validate() {
    let d = Displacement::from_axis_angle([1.0, 2.0, 3.0], 0.7, [1.0, -2.0, 0.5]).unwrap();
    let back: Displacement<f64> =
        serde_json::from_str(&serde_json::to_string(&d).unwrap()).unwrap();
    assert_eq!(back, d);
    let mirrored = "[[-1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
    assert!(
        serde_json::from_str::<Displacement<f64>>(mirrored)
            .unwrap_err()
            .to_string()
            .contains("determinant")
    );
    let s = motion().segments()[0];
    let back: Segment<f64> = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
    // f32 motions save too.
    let poses: Vec<Displacement<f32>> = (0..5)
        .map(|i| {
            Displacement::from_axis_angle([0.2, 0.3, 1.0], 0.4 * i as f32, [i as f32, 0.5, 0.1])
                .unwrap()
        })
        .collect();
    let m = MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).unwrap();
    let back: MotionSpline<f32> =
        serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
    assert_eq!(back, m);
}

/// The shared vector `tests/vectors/motion_c1.json` (written by the example `save_motion`, and
/// byte for byte by Python's `MotionSpline.to_json(indent=2)`, see
/// python/tests/test_interchange.py) loads as the motion built here from the same poses, and
/// evaluates identically.
#[test]
fn shared_motion_file_loads_as_a_fresh_build() {
    let text = include_str!("vectors/motion_c1.json");
    let loaded: MotionSpline<f64> = serde_json::from_str(text).unwrap();
    let data: serde_json::Value = serde_json::from_str(include_str!("data/poses.json")).unwrap();
    let matrices: Vec<[[f64; 4]; 4]> = serde_json::from_value(data["poses"].clone()).unwrap();
    let params: Vec<f64> = serde_json::from_value(data["params"].clone()).unwrap();
    let fresh = MotionSpline::from_matrices(&matrices, Some(&params), &MotionOptions::algorithm1())
        .unwrap();
    assert_eq!(loaded, fresh);
    let (a, b) = fresh.parameter_range();
    for k in 0..=1000 {
        let t = a + (b - a) * k as f64 / 1000.0;
        assert_eq!(loaded.matrix(t).unwrap(), fresh.matrix(t).unwrap());
        assert_eq!(loaded.twist(t).unwrap(), fresh.twist(t).unwrap());
    }
    // Written again, it is the same text.
    assert_eq!(serde_json::to_string_pretty(&loaded).unwrap() + "\n", text);
    // The vector with every option (sphere, GC1, design parameters, end poses).
    let text = include_str!("vectors/motion_sphere_gc1.json");
    let m: MotionSpline<f64> = serde_json::from_str(text).unwrap();
    assert_eq!(m.image(), study_core::ImageKind::Sphere);
    let Construction::Qb(o) = m.options().construction else {
        panic!("the saved motion is the paper's construction");
    };
    assert_eq!(o.continuity, Continuity::Gc1);
    assert!(o.design_parameters.is_some() && o.end_poses.is_some());
}
