//! The main job: interpolate the shipped UR5e poses (a six-joint sweep) with the default
//! cubic motion (C²), rest to rest, and the paper's Algorithm 1 (C¹ and GC¹), and report what
//! was checked; then the pick-and-place cycle on which Algorithm 1 loops.
//!
//! Run with `cargo run --release -p study-core --example interpolate [-- poses.json]`.

mod common;

use std::time::Instant;
use study_core::{
    Construction, Continuity, End, Method, MotionCurve, MotionOptions, MotionSpline, QbOptions,
};

/// Largest accepted entry of `|γ(t_i) - T_i|`.
const INTERPOLATION_LIMIT: f64 = 1e-9;
/// Largest accepted relative jump of the twist at a joint (C¹ and C²), and of `1 - cos` of the
/// angle between the twists (GC¹: parallel).
const CONTINUITY_LIMIT: f64 = 1e-6;
/// The gate's default limit.
const SPEED_RATIO_LIMIT: f64 = 25.0;

fn main() {
    match run() {
        Ok(true) => println!("\nall checks passed"),
        Ok(false) => {
            println!("\nSOME CHECKS FAILED");
            std::process::exit(1);
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

/// `[ok]` or `[FAILED]`.
fn verdict(ok: bool) -> &'static str {
    if ok { "[ok]" } else { "[FAILED]" }
}

/// Build, check and report; `Ok(false)` if a check failed.
fn run() -> Result<bool, Box<dyn std::error::Error>> {
    let mut all_ok = true;
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/poses.json").to_string()
    });
    let file = common::parse::<f64>(&std::fs::read_to_string(&path)?, 1e-6)?;
    let (poses, params) = (file.poses, file.params);
    println!("{}", file.description);
    println!("{} poses, parameters {:?}", poses.len(), params);

    let qb = |continuity| {
        MotionOptions::qb(QbOptions {
            continuity,
            ..QbOptions::default()
        })
    };
    let choices = [
        ("cubic (the default), C²", MotionOptions::default()),
        (
            "cubic, rest to rest, C²",
            MotionOptions::cubic_with_ends(End::Rest),
        ),
        ("Algorithm 1 (qb), C¹", qb(Continuity::C1)),
        ("Algorithm 1 (qb), GC¹", qb(Continuity::Gc1)),
    ];
    for (name, options) in choices {
        let start = Instant::now();
        let motion = MotionSpline::new(&poses, Some(&params), &options)?;
        let built = start.elapsed();
        let kind = match motion.method() {
            Method::Cubic => "cubic",
            Method::Qb => "quartic",
        };
        println!(
            "\n{name} motion on {} ({} {kind} segments) built in {:.1} µs",
            motion.image(),
            motion.segments().len(),
            built.as_secs_f64() * 1e6
        );
        if let Construction::Cubic(c) = options.construction
            && c.start == End::Rest
        {
            let (t0, tn) = motion.parameter_range();
            println!(
                "  twist at the ends: |ξ(t_0)| = {:.1e}, |ξ(t_n)| = {:.1e}",
                motion.twist(t0)?.norm(),
                motion.twist(tn)?.norm()
            );
        }
        let q = motion.quality(64)?;
        let ok = q.speed_ratio_upper <= SPEED_RATIO_LIMIT;
        all_ok &= ok;
        println!(
            "  quality: speed at most {:.2} x the chord (certified; 1.5 for a constant screw), closest approach to G^u {:.2} (1 = none)  {}",
            q.speed_ratio_upper,
            q.exceptional_margin,
            verdict(ok)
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
        let ok = worst <= INTERPOLATION_LIMIT;
        all_ok &= ok;
        println!(
            "  interpolation error at the knots (max |ΔT|): {worst:.2e}  {}",
            verdict(ok)
        );
        let parallel_only = matches!(
            options.construction,
            Construction::Qb(QbOptions {
                continuity: Continuity::Gc1,
                ..
            })
        );
        // Continuity at the joints: left and right limits of pose and twist.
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
            // 1 - cos is zero to rounding for parallel twists; rounding may make it negative.
            let angle = (1.0 - cos).max(0.0);
            let ok = dpose <= INTERPOLATION_LIMIT
                && if parallel_only {
                    angle <= CONTINUITY_LIMIT
                } else {
                    jump <= CONTINUITY_LIMIT
                };
            all_ok &= ok;
            println!(
                "  joint at t = {t:.2}: pose jump {dpose:.1e}, twist jump {jump:.1e} (relative), 1 - cos of the twists' angle {angle:.1e}  {}",
                verdict(ok)
            );
        }
        // Evaluate densely, without allocation per pose.
        let (t0, tn) = motion.parameter_range();
        let ts: Vec<f64> = (0..100_000)
            .map(|k| t0 + (tn - t0) * k as f64 / 99_999.0)
            .collect();
        let mut out = vec![[[0.0; 4]; 4]; ts.len()];
        motion.matrices_into(&ts, &mut out)?; // first touch of the buffer's pages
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
            Ok(m) => println!(
                "  Algorithm 1 (qb): built, speed at most {:.2} x the chord (certified)",
                m.quality(64)?.speed_ratio_upper
            ),
            Err(e) => println!("  Algorithm 1 (qb): rejected, as expected: {e}"),
        }
        match MotionSpline::new(&poses, Some(&params), &MotionOptions::default()) {
            Ok(m) => {
                let ratio = m.quality(64)?.speed_ratio_upper;
                let ok = ratio <= SPEED_RATIO_LIMIT;
                all_ok &= ok;
                println!(
                    "  cubic (the default): built, speed at most {ratio:.2} x the chord (certified)  {}",
                    verdict(ok)
                );
            }
            Err(e) => {
                all_ok = false;
                println!("  cubic (the default): rejected: {e}  [FAILED]");
            }
        }
    }
    Ok(all_ok)
}
