//! The main job: interpolate the shipped UR5e poses (a six-joint sweep) with a C¹ rational
//! motion and report what was checked.
//!
//! Run with `cargo run --release -p study-core --example interpolate [-- poses.json]`.

mod common;

use std::time::Instant;
use study_core::{Construction, Continuity, MotionCurve, MotionOptions, MotionSpline, QbOptions};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/poses.json").to_string()
    });
    let file = common::parse::<f64>(&std::fs::read_to_string(&path)?, 1e-6)?;
    let (poses, params) = (file.poses, file.params);
    println!("{}", file.description);
    println!("{} poses, parameters {:?}", poses.len(), params);

    for continuity in [Continuity::C1, Continuity::Gc1] {
        let options = MotionOptions {
            construction: Construction::Qb(QbOptions {
                continuity,
                ..QbOptions::default()
            }),
            ..MotionOptions::algorithm1()
        };
        let start = Instant::now();
        let motion = MotionSpline::new(&poses, Some(&params), &options)?;
        let built = start.elapsed();
        println!(
            "\n{continuity:?} motion on {} ({} quartic segments) built in {:.1} µs",
            motion.image(),
            motion.segments().len(),
            built.as_secs_f64() * 1e6
        );
        let q = motion.quality(64)?;
        println!(
            "  quality: speed at most {:.2} x the chord (1.5 for a constant screw), closest approach to G^u {:.2} (1 = none)",
            q.speed_ratio, q.exceptional_margin
        );
        // Interpolation: the pose at t_i is pose i.
        let mut worst = 0.0f64;
        for (t, pose) in params.iter().zip(&poses) {
            let (a, b) = (motion.matrix(*t)?, pose.to_matrix());
            for r in 0..3 {
                for c in 0..4 {
                    worst = worst.max((a[r][c] - b[r][c]).abs());
                }
            }
        }
        println!("  interpolation error at the knots (max |ΔT|): {worst:.2e}");
        // Continuity at the joints t_{2i+2}: left and right limits of pose and twist.
        let segs = motion.segments();
        for i in 0..segs.len() - 1 {
            let t = segs[i].knots()[2];
            let (l, r) = (segs[i].twist(t)?, segs[i + 1].twist(t)?);
            let (ml, mr) = (segs[i].matrix(t)?, segs[i + 1].matrix(t)?);
            let dpose = (0..3)
                .flat_map(|r| (0..4).map(move |c| (r, c)))
                .map(|(r, c)| (ml[r][c] - mr[r][c]).abs())
                .fold(0.0, f64::max);
            let (lv, rv) = (l.to_array(), r.to_array());
            let jump = (0..6).map(|k| (lv[k] - rv[k]).powi(2)).sum::<f64>().sqrt()
                / l.norm().max(r.norm());
            let cos = (0..6).map(|k| lv[k] * rv[k]).sum::<f64>() / (l.norm() * r.norm());
            println!(
                "  joint at t = {t:.2}: pose jump {dpose:.1e}, twist jump {jump:.1e} (relative), twists parallel: 1 - cos = {:.1e}",
                1.0 - cos
            );
        }
        // Evaluate densely, without allocation per pose.
        let (t0, tn) = motion.parameter_range();
        let ts: Vec<f64> = (0..100_000)
            .map(|k| t0 + (tn - t0) * k as f64 / 99_999.0)
            .collect();
        let mut out = vec![[[0.0; 4]; 4]; ts.len()];
        let start = Instant::now();
        motion.matrices_into(&ts, &mut out)?;
        let dt = start.elapsed().as_secs_f64();
        println!(
            "  evaluated {} poses in {:.2} ms ({:.1} ns per pose)",
            ts.len(),
            dt * 1e3,
            dt * 1e9 / ts.len() as f64
        );
        let mid = motion.matrix(0.5 * (t0 + tn))?;
        println!(
            "  flange position at t = {:.2} s: ({:.4}, {:.4}, {:.4}) m",
            0.5 * (t0 + tn),
            mid[0][3],
            mid[1][3],
            mid[2][3]
        );
    }
    // Data on which the paper's construction loops: reported, not returned.
    let other = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/pick_and_place.json"
    );
    if path.ends_with("poses.json") && std::path::Path::new(other).exists() {
        let file = common::parse::<f64>(&std::fs::read_to_string(other)?, 1e-6)?;
        let (poses, params) = (file.poses, file.params);
        println!("\nThe pick-and-place cycle (tests/data/pick_and_place.json):");
        match MotionSpline::new(&poses, Some(&params), &MotionOptions::algorithm1()) {
            Ok(m) => println!("  built, quality {:?}", m.quality(64)?),
            Err(e) => println!("  rejected: {e}"),
        }
    }
    Ok(())
}
