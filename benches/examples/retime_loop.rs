//! Retime the construction benchmark's 1,001-pose motion in a loop: a target for a profiler
//! (`perf record`), with the best time, the duration and a hash of the law (to check that an
//! optimisation leaves the law unchanged, bit for bit).
//!
//! ```text
//! cargo build --release -p study-benches --example retime_loop
//! target/release/examples/retime_loop cubic 20        # or qb; repetitions
//! target/release/examples/retime_loop qb 5 8          # 8 cells a piece (0: automatic)
//! SINGLE=1 target/release/examples/retime_loop cubic  # on one thread
//! VIEW=1 target/release/examples/retime_loop cubic    # a borrowed view (no copy of the motion)
//! POSES=101 target/release/examples/retime_loop cubic 100 1  # another length (here: in cache)
//! ```

use std::time::Instant;
use study_core::{MotionOptions, MotionSpline, RetimeLimits};

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "cubic".into());
    let reps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20);
    let cells: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(0);
    let single = std::env::var_os("SINGLE").is_some();
    let view = std::env::var_os("VIEW").is_some();
    // (POSES=n: another length, e.g. one whose working set fits a core's cache.)
    let poses = std::env::var("POSES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1001);
    let data = study_benches::poses::<f64>(poses, study_benches::SEED);
    let options = if which == "qb" {
        MotionOptions::algorithm1()
    } else {
        MotionOptions::default()
    };
    let m = MotionSpline::new(&data, None, &options).expect("builds");
    // The limits of the construction benchmark's retiming table.
    let limits = RetimeLimits {
        angular_speed: Some(1.0),
        angular_acceleration: Some(4.0),
        speed: Some(0.5),
        acceleration: Some(2.0),
        cells_per_piece: cells,
        ..RetimeLimits::default()
    };
    let hash_of = |knots: &[study_core::TimeKnot<f64>]| {
        knots.iter().fold(0, |h: u64, k| {
            h.rotate_left(5) ^ k.rate().to_bits() ^ k.time().to_bits() ^ k.acceleration().to_bits()
        })
    };
    let (mut best, mut duration, mut hash) = (f64::MAX, 0.0, 0u64);
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        let (d, h) = match (single, view) {
            (true, false) => {
                study_core::retime(m.clone(), &limits).map(|r| (r.duration(), hash_of(r.knots())))
            }
            (false, false) => m
                .retime(&limits)
                .map(|r| (r.duration(), hash_of(r.knots()))),
            (true, true) => study_core::retime(m.as_motion(), &limits)
                .map(|r| (r.duration(), hash_of(r.knots()))),
            (false, true) => study_core::retime_on_threads(m.as_motion(), &limits, 0)
                .map(|r| (r.duration(), hash_of(r.knots()))),
        }
        .expect("retimes");
        best = best.min(start.elapsed().as_secs_f64());
        (duration, hash) = (d, h);
    }
    println!(
        "{which}: best {:.3} ms, duration {duration:.6}, law hash {hash:016x}",
        best * 1e3
    );
}
