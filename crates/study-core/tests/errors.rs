//! Every bad input gets its own error, never a panic (motion design and mapping).

use study_core::{
    Biquaternion, Construction, Continuity, Displacement, Error, ImageChoice, MotionCurve,
    MotionOptions, MotionSpline, Point, QbOptions, Relation, Segment, build_motion_into,
};

fn poses(n: usize) -> Vec<Displacement<f64>> {
    (0..n)
        .map(|i| {
            let s = i as f64;
            Displacement::from_axis_angle(
                [0.3, 1.0, 0.2 * s],
                0.4 * s + 0.1,
                [s, 0.3 * s * s, -0.2 * s],
            )
            .unwrap()
        })
        .collect()
}

fn build(p: &[Displacement<f64>], t: Option<&[f64]>) -> Result<MotionSpline<f64>, Error> {
    MotionSpline::new(p, t, &MotionOptions::algorithm1())
}

#[test]
fn too_few_poses() {
    for n in 0..3 {
        assert_eq!(
            build(&poses(n), None).unwrap_err(),
            Error::TooFewPoses { got: n, need: 3 }
        );
    }
    assert!(build(&poses(3), None).is_ok());
    assert!(build(&poses(4), None).is_ok());
}

#[test]
fn parameters_must_be_finite_strictly_increasing_and_one_per_pose() {
    let p = poses(5);
    assert_eq!(
        build(&p, Some(&[0.0, 1.0, 2.0])).unwrap_err(),
        Error::LengthMismatch {
            expected: 5,
            got: 3
        }
    );
    assert_eq!(
        build(&p, Some(&[0.0, 1.0, f64::NAN, 3.0, 4.0])).unwrap_err(),
        Error::NonFiniteParameter { index: 2 }
    );
    assert_eq!(
        build(&p, Some(&[0.0, 1.0, 2.0, 3.0, f64::INFINITY])).unwrap_err(),
        Error::NonFiniteParameter { index: 4 }
    );
    assert_eq!(
        build(&p, Some(&[0.0, 1.0, 1.0, 3.0, 4.0])).unwrap_err(),
        Error::ParametersNotIncreasing { index: 2 }
    );
    assert_eq!(
        build(&p, Some(&[0.0, 1.0, 2.0, 3.0, 2.5])).unwrap_err(),
        Error::ParametersNotIncreasing { index: 4 }
    );
}

#[test]
fn design_parameters_must_lie_in_their_open_intervals() {
    let p = poses(7);
    let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let with = |d: &[[f64; 2]]| {
        MotionSpline::new(
            &p,
            Some(&t),
            &MotionOptions {
                construction: Construction::Qb(QbOptions {
                    design_parameters: Some(d),
                    ..QbOptions::default()
                }),
                ..MotionOptions::algorithm1()
            },
        )
    };
    assert!(with(&[[1.5, 2.5], [3.5, 4.5]]).is_ok());
    assert_eq!(
        with(&[[1.5, 2.5]]).unwrap_err(),
        Error::LengthMismatch {
            expected: 2,
            got: 1
        }
    );
    // s_{0,3} must lie in (t1, t2) = (1, 2), s_{1,1} in (t2, t3) = (2, 3).
    assert_eq!(
        with(&[[1.0, 2.5], [3.5, 4.5]]).unwrap_err(),
        Error::DesignParameterOutOfRange {
            joint: 0,
            which: 3,
            value: 1.0
        }
    );
    assert_eq!(
        with(&[[1.5, 3.5], [3.5, 4.5]]).unwrap_err(),
        Error::DesignParameterOutOfRange {
            joint: 0,
            which: 1,
            value: 3.5
        }
    );
    assert!(matches!(
        with(&[[1.5, 2.5], [3.5, f64::NAN]]).unwrap_err(),
        Error::DesignParameterOutOfRange {
            joint: 1,
            which: 1,
            ..
        }
    ));
    let e = with(&[[1.5, 2.5], [4.2, 4.5]]).unwrap_err();
    assert!(
        e.to_string().contains("s_(1,3)") && e.to_string().contains("t[3]"),
        "{e}"
    );
}

#[test]
fn condition_17_names_the_poses_and_why() {
    let mut p = poses(5);
    // Pose 2 differs from pose 0 by a pure rotation about an axis through (1, 2, 3).
    let c = [1.0, 2.0, 3.0];
    let rot = Displacement::from_translation(c)
        * Displacement::from_axis_angle([0.2, 0.1, 1.0], 0.8, [0.0; 3]).unwrap()
        * Displacement::from_translation(c.map(|v: f64| -v));
    p[2] = p[0] * rot;
    let e = build(&p, None).unwrap_err();
    assert_eq!(
        e,
        Error::Conjugate {
            first: Point::Pose(0),
            second: Point::Pose(2),
            relation: Relation::PureRotation
        }
    );
    assert!(
        e.to_string().contains("pose 0")
            && e.to_string().contains("pose 2")
            && e.to_string().contains("pure rotation"),
        "{e}"
    );
    // A pure translation between poses 2 and 4.
    let mut p = poses(5);
    p[4] = Displacement::from_translation([0.5, -1.0, 2.0]) * p[2];
    assert_eq!(
        build(&p, None).unwrap_err(),
        Error::Conjugate {
            first: Point::Pose(2),
            second: Point::Pose(4),
            relation: Relation::PureTranslation
        }
    );
    // Coincident poses 0 and 2.
    let mut p = poses(5);
    p[2] = p[0];
    assert_eq!(
        build(&p, None).unwrap_err(),
        Error::Conjugate {
            first: Point::Pose(0),
            second: Point::Pose(2),
            relation: Relation::Coincident
        }
    );
}

#[test]
fn identical_consecutive_poses_still_interpolate_or_fail_cleanly() {
    let mut p = poses(5);
    p[1] = p[0];
    match build(&p, None) {
        Ok(m) => {
            for (i, q) in p.iter().enumerate() {
                assert!(m.displacement(i as f64).unwrap().approx_eq(q, 1e-9));
            }
        }
        // The chord of the interval is zero, so any motion of the body in between is an
        // infinite speed ratio: the quality check reports it.
        Err(e) => assert!(
            matches!(e, Error::Conjugate { .. } | Error::MotionSwings { .. }),
            "{e:?}"
        ),
    }
}

#[test]
fn evaluation_outside_the_range_is_an_error_not_an_extrapolation() {
    let m = build(&poses(5), None).unwrap();
    for t in [-0.1, 4.1, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(
            matches!(m.matrix(t), Err(Error::ParameterOutOfRange { .. })),
            "t = {t}"
        );
        assert!(matches!(m.twist(t), Err(Error::ParameterOutOfRange { .. })));
        assert!(matches!(
            m.point(t, [1.0, 0.0, 0.0]),
            Err(Error::ParameterOutOfRange { .. })
        ));
    }
    assert!(m.matrix(0.0).is_ok() && m.matrix(4.0).is_ok());
    let mut out = [[[0.0; 4]; 4]; 2];
    assert_eq!(
        m.matrices_into(&[0.0], &mut out).unwrap_err(),
        Error::LengthMismatch {
            expected: 1,
            got: 2
        }
    );
    assert!(matches!(
        m.matrices_into(&[0.5, 7.0], &mut out),
        Err(Error::ParameterOutOfRange { .. })
    ));
    let mut pts = [[0.0; 3]; 3];
    assert!(matches!(
        m.points_into(&[0.5], &[[0.0; 3]; 2], &mut pts),
        Err(Error::LengthMismatch { .. })
    ));
}

#[test]
fn bad_matrices_name_their_index() {
    let mut m: Vec<[[f64; 4]; 4]> = poses(5).iter().map(|p| p.to_matrix()).collect();
    m[3][0][0] = -m[3][0][0];
    m[3][1][0] = -m[3][1][0];
    m[3][2][0] = -m[3][2][0];
    assert_eq!(
        MotionSpline::from_matrices(&m, None, &MotionOptions::algorithm1()).unwrap_err(),
        Error::Mirrored { pose: 3 }
    );
    let mut m: Vec<[[f64; 4]; 4]> = poses(5).iter().map(|p| p.to_matrix()).collect();
    m[1][2][3] = f64::NAN;
    assert_eq!(
        MotionSpline::from_matrices(&m, None, &MotionOptions::algorithm1()).unwrap_err(),
        Error::NonFinitePose { pose: 1 }
    );
}

#[test]
fn study_points_of_the_exceptional_space_have_no_pose() {
    let g = Biquaternion::from_array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0]);
    assert_eq!(g.to_displacement().unwrap_err(), Error::OnExceptionalSpace);
    assert_eq!(
        Biquaternion::from_array([0.0f64; 8])
            .to_displacement()
            .unwrap_err(),
        Error::InvalidStudyPoint
    );
    assert_eq!(
        Biquaternion::from_array([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
            .to_matrix()
            .unwrap_err(),
        Error::InvalidStudyPoint
    );
    let off = Biquaternion::from_array([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    assert!(matches!(
        off.check_on_quadric(1e-12),
        Err(Error::NotOnQuadric { .. })
    ));
}

#[test]
fn storage_too_small_for_the_no_alloc_path() {
    let p = poses(7);
    let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let mut small = [Segment::<f64>::placeholder(); 2];
    assert_eq!(
        build_motion_into(&p, &t, &MotionOptions::algorithm1(), &mut small, &mut []).unwrap_err(),
        Error::CapacityExceeded {
            needed: 3,
            capacity: 2
        }
    );
    let mut enough = [Segment::<f64>::placeholder(); 4];
    let m = build_motion_into(&p, &t, &MotionOptions::algorithm1(), &mut enough, &mut []).unwrap();
    assert_eq!(m.segments().len(), 3);
    let owned = MotionSpline::new(&p, Some(&t), &MotionOptions::algorithm1()).unwrap();
    for k in 0..=60 {
        let t = 0.1 * k as f64;
        assert_eq!(m.matrix(t).unwrap(), owned.matrix(t).unwrap());
    }
}

#[test]
fn gc1_and_c1_differ_only_at_the_joints_design() {
    let p = poses(7);
    let a = MotionSpline::new(
        &p,
        None,
        &MotionOptions {
            construction: Construction::Qb(QbOptions {
                continuity: Continuity::C1,
                ..QbOptions::default()
            }),
            ..MotionOptions::algorithm1()
        },
    )
    .unwrap();
    let b = MotionSpline::new(
        &p,
        None,
        &MotionOptions {
            construction: Construction::Qb(QbOptions {
                continuity: Continuity::Gc1,
                ..QbOptions::default()
            }),
            ..MotionOptions::algorithm1()
        },
    )
    .unwrap();
    // Both interpolate.
    for (i, q) in p.iter().enumerate() {
        assert!(a.displacement(i as f64).unwrap().approx_eq(q, 1e-10));
        assert!(b.displacement(i as f64).unwrap().approx_eq(q, 1e-10));
    }
    // The GC¹ motion's twist jumps at a joint (non-uniform speed), the C¹ one's does not.
    let jump = |m: &MotionSpline<f64>| {
        let s = m.segments();
        let (l, r) = (
            s[0].twist(2.0).unwrap().to_array(),
            s[1].twist(2.0).unwrap().to_array(),
        );
        (0..6).map(|k| (l[k] - r[k]).abs()).fold(0.0, f64::max)
    };
    assert!(jump(&a) < 1e-10);
    // With uniform parameters the midpoint choice is already symmetric: GC¹ = C¹ here,
    // so use non-uniform parameters for the contrast.
    let t = [0.0, 0.5, 2.0, 2.4, 4.0, 4.3, 6.0];
    let a = MotionSpline::new(
        &p,
        Some(&t),
        &MotionOptions {
            construction: Construction::Qb(QbOptions {
                continuity: Continuity::C1,
                ..QbOptions::default()
            }),
            ..MotionOptions::algorithm1()
        },
    )
    .unwrap();
    let b = MotionSpline::new(
        &p,
        Some(&t),
        &MotionOptions {
            construction: Construction::Qb(QbOptions {
                continuity: Continuity::Gc1,
                ..QbOptions::default()
            }),
            ..MotionOptions::algorithm1()
        },
    )
    .unwrap();
    assert!(jump(&a) < 1e-9);
    assert!(jump(&b) > 1e-3, "GC1 twist jump {}", jump(&b));
    let _ = ImageChoice::Auto;
}

#[test]
fn study_point_functions_accept_any_scale() {
    let t = Displacement::<f64>::from_axis_angle([1.0, 2.0, -1.0], 0.8, [3.0, -1.0, 2.0]).unwrap();
    let a = Biquaternion::from_displacement(&t);
    let off = Biquaternion::<f64>::from_array([1.0, 0.5, 0.0, 0.0, 0.3, 0.0, 1.0, 0.0]);
    let want = off.quadric_residual();
    assert!(want.abs() > 0.01);
    for s in [1e-300, 1e-162, 1e-5, 1.0, 3.0, 1e160, 1e300] {
        assert!(
            a.scale(s).to_displacement().unwrap().approx_eq(&t, 1e-14),
            "scale {s:e}"
        );
        assert!(a.scale(s).quadric_residual().abs() < 1e-16, "scale {s:e}");
        assert!(
            (off.scale(s).quadric_residual() - want).abs() < 1e-15,
            "scale {s:e}"
        );
        let n = a.scale(-s).normalized().unwrap();
        assert!((n.primal.norm() - 1.0).abs() < 1e-15);
        assert!(study_core::algebra::study::is_conjugate(
            &a.scale(s),
            &a,
            1e-12
        ));
    }
}
