//! Conversions to and from nalgebra (scalar-last quaternions, the usual dual quaternion).

use nalgebra::{Isometry3, Point3, Translation3, UnitDualQuaternion, UnitQuaternion, Vector3};
use study_core::{Biquaternion, Displacement};

fn sample() -> Vec<Displacement<f64>> {
    (0..12)
        .map(|i| {
            let s = i as f64;
            Displacement::from_axis_angle([s.sin(), 1.0, 0.3 * s], 0.27 * s, [s, -2.0 * s, 0.5])
                .unwrap()
        })
        .collect()
}

#[test]
fn isometry_round_trip_and_same_action() {
    for d in sample() {
        let iso: Isometry3<f64> = d.into();
        let x = [0.3, -1.2, 2.0];
        let a = d.transform_point(x);
        let b = iso.transform_point(&Point3::new(x[0], x[1], x[2]));
        assert!(
            (a[0] - b.x).abs() < 1e-13 && (a[1] - b.y).abs() < 1e-13 && (a[2] - b.z).abs() < 1e-13
        );
        assert!(
            Displacement::from_isometry(&iso)
                .unwrap()
                .approx_eq(&d, 1e-14)
        );
        let m = d.to_matrix4();
        assert!(Displacement::from_matrix4(&m).unwrap().approx_eq(&d, 1e-15));
        assert!((m - iso.to_homogeneous()).abs().max() < 1e-14);
    }
}

#[test]
fn study_point_is_the_conjugate_of_nalgebras_unit_dual_quaternion() {
    for d in sample() {
        let dq = d.to_unit_dual_quaternion();
        let a = Biquaternion::from_unit_dual_quaternion(&dq);
        let b = Biquaternion::from_displacement(&d);
        // Same projective point (up to sign).
        let (x, y) = (a.to_array(), b.to_array());
        let s = if (0..8).map(|k| x[k] * y[k]).sum::<f64>() < 0.0 {
            -1.0
        } else {
            1.0
        };
        assert!(
            (0..8).all(|k| (x[k] - s * y[k]).abs() < 1e-13),
            "{x:?} vs {y:?}"
        );
        let back = Displacement::from_unit_dual_quaternion(&dq).unwrap();
        assert!(back.approx_eq(&d, 1e-13));
        let dq2 = b.to_unit_dual_quaternion().unwrap();
        let p = dq2.transform_point(&Point3::new(1.0, 2.0, 3.0));
        let q = d.transform_point([1.0, 2.0, 3.0]);
        assert!(
            (p.x - q[0]).abs() < 1e-12 && (p.y - q[1]).abs() < 1e-12 && (p.z - q[2]).abs() < 1e-12
        );
    }
}

#[test]
fn nalgebra_quaternion_storage_is_scalar_last_and_we_convert_by_name() {
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.0);
    let iso = Isometry3::from_parts(Translation3::new(1.0, 0.0, 0.0), q);
    let d = Displacement::from_isometry(&iso).unwrap();
    let r = d.rotation_quaternion();
    assert!((r.w - 0.5f64.cos()).abs() < 1e-15 && (r.z - 0.5f64.sin()).abs() < 1e-15);
    assert!((q.coords[3] - r.w).abs() < 1e-15, "nalgebra keeps w last");
    let _ = UnitDualQuaternion::<f64>::identity();
}
