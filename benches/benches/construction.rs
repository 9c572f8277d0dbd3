//! Construction of the default (cubic) motion from 1,001 and 100,001 poses (f64 and f32): the
//! time per pose should not grow with the number of poses (one tridiagonal solve, one pass over
//! the segments); the gate's cost per construction; retiming.

use criterion::{BenchmarkId, Criterion, SamplingMode, Throughput};
use std::hint::black_box;
use std::time::Instant;
use study_benches::{SEED, poses};
use study_core::{MotionOptions, MotionSpline, Real};

fn construct<T: Real>(c: &mut Criterion, name: &str) {
    let mut group = c.benchmark_group(format!("construct/{name}"));
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    for n in [1_001usize, 100_001] {
        let data = poses::<T>(n, SEED);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &data, |b, data| {
            b.iter(|| {
                MotionSpline::new(black_box(data), None, &MotionOptions::default())
                    .expect("motion builds")
            });
        });
    }
    group.finish();
}

fn construction(c: &mut Criterion) {
    construct::<f64>(c, "f64");
    construct::<f32>(c, "f32");
    construct_without_gate::<f64>(c, "f64");
    construct_without_gate::<f32>(c, "f32");
}

/// The same constructions as `construct` without the quality gate (`max_speed_ratio: None`):
/// the gate's cost is the difference.
fn construct_without_gate<T: Real>(c: &mut Criterion, name: &str) {
    let mut group = c.benchmark_group(format!("construct_gate_off/{name}"));
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    let options = MotionOptions::default().with_max_speed_ratio(None);
    for n in [1_001usize, 100_001] {
        let data = poses::<T>(n, SEED);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &data, |b, data| {
            b.iter(|| MotionSpline::new(black_box(data), None, &options).expect("motion builds"));
        });
    }
    group.finish();
}

/// The certified gate's cost: construction per pose with the gate (default limit 25) and
/// without, for both constructions, best of `rounds` interleaved runs each.
fn gate_cost(sizes: &[usize], rounds: usize) {
    println!();
    println!("## Summary: the certified gate (best of {rounds} interleaved runs, µs/pose)");
    println!();
    println!(
        "| construction | scalar | poses | gate on | gate off | gate / construction without it |"
    );
    println!("| --- | --- | ---: | ---: | ---: | ---: |");
    let constructions = [
        ("Algorithm 1", MotionOptions::algorithm1()),
        ("cubic", MotionOptions::default()),
    ];
    fn best<T: Real>(data: &[study_core::Displacement<T>], o: &MotionOptions<'_, T>, b: &mut f64) {
        let start = Instant::now();
        black_box(MotionSpline::new(data, None, o).expect("builds"));
        *b = b.min(start.elapsed().as_secs_f64());
    }
    for &n in sizes {
        let (p64, p32) = (poses::<f64>(n, SEED), poses::<f32>(n, SEED));
        for (name, o64) in constructions {
            let o32 = match name {
                "cubic" => MotionOptions::<f32>::default(),
                _ => MotionOptions::<f32>::algorithm1(),
            };
            let mut t = [[f64::MAX; 2]; 2];
            for _ in 0..rounds {
                best(&p64, &o64, &mut t[0][0]);
                best(&p64, &o64.with_max_speed_ratio(None), &mut t[0][1]);
                best(&p32, &o32, &mut t[1][0]);
                best(&p32, &o32.with_max_speed_ratio(None), &mut t[1][1]);
            }
            for (scalar, [on, off]) in ["f64", "f32"].into_iter().zip(t) {
                let per = |s: f64| s * 1e6 / n as f64;
                println!(
                    "| {name} | {scalar} | {n} | {:.3} | {:.3} | {:.2} |",
                    per(on),
                    per(off),
                    (on - off) / off
                );
            }
        }
    }
}

/// Construction per pose at both sizes, best of a few runs each, interleaved: the scaling
/// in this run.
fn summary(sizes: &[usize], rounds: usize) {
    println!();
    if sizes[0] < 1_001 {
        println!("(smoke test of the summary: small sizes, numbers not meaningful)");
    }
    println!(
        "## Summary: construction per pose of the default (cubic) motion (best of {rounds} interleaved runs)"
    );
    println!();
    println!("| poses | f64 µs/pose | f32 µs/pose | f64 poses/s |");
    println!("| ---: | ---: | ---: | ---: |");
    let data: Vec<_> = sizes
        .iter()
        .map(|&n| (poses::<f64>(n, SEED), poses::<f32>(n, SEED)))
        .collect();
    let mut best = vec![[f64::MAX; 2]; sizes.len()];
    for _ in 0..rounds {
        for ((p64, p32), b) in data.iter().zip(best.iter_mut()) {
            let start = Instant::now();
            black_box(MotionSpline::new(p64, None, &MotionOptions::default()).expect("builds"));
            b[0] = b[0].min(start.elapsed().as_secs_f64());
            let start = Instant::now();
            black_box(MotionSpline::new(p32, None, &MotionOptions::default()).expect("builds"));
            b[1] = b[1].min(start.elapsed().as_secs_f64());
        }
    }
    let per_pose: Vec<[f64; 2]> = sizes
        .iter()
        .zip(&best)
        .map(|(&n, b)| b.map(|s| s * 1e6 / n as f64))
        .collect();
    for (n, p) in sizes.iter().zip(&per_pose) {
        println!("| {n} | {:.2} | {:.2} | {:.0} |", p[0], p[1], 1e6 / p[0]);
    }
    if let (Some(first), Some(last)) = (per_pose.first(), per_pose.last()) {
        println!();
        println!(
            "Per-pose cost at {} poses / at {} poses: {:.2} (f64), {:.2} (f32); 1.00 is linear.",
            sizes[sizes.len() - 1],
            sizes[0],
            last[0] / first[0],
            last[1] / first[1]
        );
    }
}

/// Retiming (issue 14): the time to retime a motion of `n` poses (both constructions, f64,
/// the default, automatic time-law resolution; every cell certified) against the time to
/// construct it, best of `rounds`, with the law's cell count: a borrowed view of the motion
/// ([`MotionSpline::as_motion`]) on one thread (`study_core::retime`) and on all the machine's
/// cores (`retime_on_threads`), and `MotionSpline::retime` (all cores, the result sharing the
/// motion's segments). The four are interleaved in every round, so that a slow spell of the
/// shared machine touches them alike; 40 rounds, as the second core's time varies most.
fn retime_cost(n: usize, rounds: usize) {
    let data = poses::<f64>(n, SEED);
    let limits = study_core::RetimeLimits {
        angular_speed: Some(1.0),
        angular_acceleration: Some(4.0),
        speed: Some(0.5),
        acceleration: Some(2.0),
        ..study_core::RetimeLimits::default()
    };
    println!();
    println!("## Retiming a {n}-pose motion (best of {rounds})");
    println!();
    println!(
        "| construction | construct ms | retime ms, one thread | ratio | all cores | ratio | `MotionSpline::retime` | ratio | duration | cells |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for (name, options) in [
        ("cubic", MotionOptions::default()),
        ("qb", MotionOptions::algorithm1()),
    ] {
        let (mut build, mut one, mut all, mut shared) = (f64::MAX, f64::MAX, f64::MAX, f64::MAX);
        let (mut duration, mut cells) = (0.0, 0);
        for _ in 0..rounds {
            let start = Instant::now();
            let m = black_box(MotionSpline::new(&data, None, &options).expect("builds"));
            build = build.min(start.elapsed().as_secs_f64());
            let start = Instant::now();
            let r = black_box(study_core::retime(m.as_motion(), &limits).expect("retimes"));
            one = one.min(start.elapsed().as_secs_f64());
            let start = Instant::now();
            let r2 = black_box(
                study_core::retime_on_threads(m.as_motion(), &limits, 0).expect("retimes"),
            );
            all = all.min(start.elapsed().as_secs_f64());
            let start = Instant::now();
            let r3 = black_box(m.retime(&limits).expect("retimes"));
            shared = shared.min(start.elapsed().as_secs_f64());
            assert_eq!(r.knots(), r2.knots(), "threads change nothing");
            assert_eq!(
                r.knots(),
                r3.knots(),
                "the motion itself (shared) changes nothing"
            );
            duration = r.duration();
            cells = r.knots().len() - 1;
        }
        println!(
            "| {name} | {:.3} | {:.3} | {:.1} | {:.3} | {:.1} | {:.3} | {:.1} | {duration:.3} | {cells} |",
            build * 1e3,
            one * 1e3,
            one / build,
            all * 1e3,
            all / build,
            shared * 1e3,
            shared / build
        );
    }
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` runs each benchmark once.
    let bench_mode = std::env::args().any(|a| a == "--bench");
    if std::env::var_os("STUDY_BENCH_SUMMARY_ONLY").is_none() {
        let mut c = Criterion::default().configure_from_args();
        construction(&mut c);
        c.final_summary();
    }
    if bench_mode {
        summary(&[1_001, 100_001], 5);
        gate_cost(&[1_001, 100_001], 5);
        retime_cost(1_001, 40);
    } else {
        summary(&[101, 1_001], 1);
        gate_cost(&[101], 1);
        retime_cost(101, 1);
    }
}
