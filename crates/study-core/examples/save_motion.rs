//! Save motions in the `study-motion` JSON form (docs/motion-format.md) as shared test
//! vectors: `cargo run -p study-core --features serde --example save_motion [-- OUT_DIR]`
//! writes them to `tests/vectors/` (or `OUT_DIR`).
//!
//! - `motion_c1.json`: the C¹ motion through the shipped UR5e poses (`tests/data/poses.json`)
//!   with the default options;
//! - `motion_sphere_gc1.json`: seven rotations about one point (built on the sphere S³), GC¹,
//!   with user design parameters and end poses and no quality limit: every option of the
//!   paper's construction;
//! - `motion_cubic.json`: the cubic motion through the UR5e poses, starting at rest and ending
//!   with a given twist: every option of the cubic construction.
//!
//! (`motion_c1_v1.json` is the first file as schema version 1 wrote it, kept to show that old
//! files still load.)
//!
//! The files are pretty-printed with two spaces and end with a newline. The test
//! `saved_motions_are_up_to_date` checks that the committed files are what this writes; the
//! Python tests check that `MotionSpline.to_json(indent=2)` of the same motion built in Python
//! is the same text, byte for byte, and that loading the files evaluates identically.

use study_core::{
    Construction, Continuity, CubicOptions, Displacement, End, MotionCurve, MotionOptions,
    MotionSpline, ParameterRule, QbOptions, Twist,
};

type Result<T> = core::result::Result<T, Box<dyn std::error::Error>>;

/// Pose matrices and their parameters.
type PoseData = (Vec<[[f64; 4]; 4]>, Vec<f64>);

/// The UR5e poses (as matrices) and time stamps of `tests/data/poses.json`.
fn ur5e_poses(json: &str) -> Result<PoseData> {
    let data: serde_json::Value = serde_json::from_str(json)?;
    let matrices = serde_json::from_value(data["poses"].clone())?;
    let params = serde_json::from_value(data["params"].clone())?;
    Ok((matrices, params))
}

/// Seven rotations about the point `(0.3, -0.2, 0.5)`: spherical data.
fn spherical_poses() -> Result<Vec<Displacement<f64>>> {
    let c = [0.3, -0.2, 0.5];
    (0..7)
        .map(|i| {
            let s = f64::from(i);
            let r = Displacement::from_axis_angle([1.0, 0.4 * s, 0.3], 0.3 * s, [0.0; 3])?;
            let rc = r.transform_point(c);
            // X -> R (X - c) + c
            let m = r.to_matrix();
            let mut out = m;
            for k in 0..3 {
                out[k][3] = c[k] - rc[k];
            }
            Ok(Displacement::from_matrix(&out)?)
        })
        .collect()
}

/// The file names and texts of the saved motions.
pub fn generate(poses_json: &str) -> Result<Vec<(&'static str, String)>> {
    let text = |m: &MotionSpline<f64>| -> Result<String> {
        let mut s = serde_json::to_string_pretty(m)?;
        s.push('\n');
        Ok(s)
    };

    let (poses, params) = ur5e_poses(poses_json)?;
    let c1 = MotionSpline::from_matrices(&poses, Some(&params), &MotionOptions::algorithm1())?;

    let sphere = spherical_poses()?;
    let t = [0.0, 0.8, 1.5, 2.4, 3.1, 4.0, 5.2];
    let plain = MotionSpline::new(&sphere, Some(&t), &MotionOptions::algorithm1())?;
    let ends = [plain.displacement(0.3)?, plain.displacement(4.9)?];
    let design = [[1.2, 1.9], [2.8, 3.5]];
    let options = MotionOptions {
        construction: Construction::Qb(QbOptions {
            continuity: Continuity::Gc1,
            design_parameters: Some(&design),
            end_poses: Some(ends),
            ..QbOptions::default()
        }),
        max_speed_ratio: None,
    };
    let gc1 = MotionSpline::with_rule(&sphere, Some(&t), ParameterRule::Uniform, &options)?;

    let cubic = MotionOptions::cubic(CubicOptions {
        start: End::Rest,
        end: End::Twist(Twist {
            angular: [0.0, 0.0, 0.1],
            linear: [0.05, 0.0, 0.0],
        }),
        ..CubicOptions::default()
    });
    let cubic = MotionSpline::from_matrices(&poses, Some(&params), &cubic)?;

    Ok(vec![
        ("motion_c1.json", text(&c1)?),
        ("motion_sphere_gc1.json", text(&gc1)?),
        ("motion_cubic.json", text(&cubic)?),
    ])
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vectors").to_string());
    let json = include_str!("../tests/data/poses.json");
    match generate(json) {
        Ok(files) => {
            for (name, text) in files {
                let path = std::path::Path::new(&dir).join(name);
                std::fs::write(&path, text).expect("write the output file");
                println!("wrote {}", path.display());
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

#[test]
fn saved_motions_are_up_to_date() {
    let files = generate(include_str!("../tests/data/poses.json")).unwrap();
    let committed = [
        include_str!("../tests/vectors/motion_c1.json"),
        include_str!("../tests/vectors/motion_sphere_gc1.json"),
        include_str!("../tests/vectors/motion_cubic.json"),
    ];
    assert_eq!(files.len(), committed.len());
    for ((name, text), c) in files.iter().zip(committed) {
        assert_eq!(
            text, c,
            "{name}: run `cargo run -p study-core --features serde --example save_motion`"
        );
    }
}

#[test]
fn saved_motions_read_back_bit_for_bit() {
    let files = generate(include_str!("../tests/data/poses.json")).unwrap();
    for (name, text) in files {
        let m: MotionSpline<f64> = serde_json::from_str(&text).unwrap();
        let again = serde_json::to_string_pretty(&m).unwrap() + "\n";
        assert_eq!(again, text, "{name}");
    }
    let files = generate(include_str!("../tests/data/poses.json")).unwrap();
    let sphere: MotionSpline<f64> = serde_json::from_str(&files[1].1).unwrap();
    assert_eq!(sphere.image(), study_core::ImageKind::Sphere);
}
