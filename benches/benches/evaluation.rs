//! Evaluation of the C¹ motion through 1,001 poses: single poses (matrix, Study point,
//! twist), batches of 1,000,000 sorted and unsorted parameters into a preallocated buffer
//! (f64 and f32), and in the same binary the two reference points of issue 5: the arithmetic
//! floor (Horner in R^8 + eq. (7), stored) and nalgebra's ScLERP / `lerp_slerp`, on the same
//! parameters into a buffer of the same size.
//!
//! After criterion's own report, a summary times the batch paths again, interleaved, with
//! `std::time` and prints our cost as a ratio to the floor and to nalgebra (and the batch
//! split over all cores, `matrices_into_threads`, which the Python binding uses).

use criterion::{Criterion, Throughput};
use nalgebra::Matrix4;
use std::hint::black_box;
use std::time::{Duration, Instant};
use study_benches::{
    SEED, cubic_floor_coefficients, cubic_floor_loop, cubic_motion, dual_quaternions,
    floor_coefficients, floor_loop, isometries, lerp_slerp_into, motion, motion_parameters,
    sclerp_into,
};
use study_core::{MotionCurve, MotionSpline, Real, Segment, matrices_into_threads};

/// Poses of the benchmarked motion.
const POSES: usize = 1_001;
/// Parameters of a batch.
const BATCH: usize = 1_000_000;

fn single<T: Real>(c: &mut Criterion, name: &str) {
    let m = motion::<T>(POSES);
    // A few parameters spread over the motion, cycled so no single segment stays hot.
    let ts = motion_parameters(&m, 97, false);
    let mut group = c.benchmark_group(format!("single/{name}"));
    let mut k = 0;
    let mut next = move || {
        k = (k + 1) % ts.len();
        black_box(ts[k])
    };
    group.bench_function("matrix", |b| b.iter(|| m.matrix(next()).expect("in range")));
    group.bench_function("study_point", |b| {
        b.iter(|| m.study_point(next()).expect("in range"))
    });
    group.bench_function("twist", |b| b.iter(|| m.twist(next()).expect("in range")));
    group.finish();
}

fn batch<T: Real>(c: &mut Criterion, name: &str, n: usize) {
    let m = motion::<T>(POSES);
    let mut out = vec![[[T::ZERO; 4]; 4]; n];
    let mut group = c.benchmark_group(format!("batch/{name}"));
    group.sample_size(20);
    group.throughput(Throughput::Elements(n as u64));
    for sorted in [true, false] {
        let ts = motion_parameters(&m, n, sorted);
        m.matrices_into(&ts, &mut out).expect("in range"); // first touch of the buffer
        let label = if sorted {
            "matrices_into/sorted"
        } else {
            "matrices_into/unsorted"
        };
        group.bench_function(label, |b| {
            b.iter(|| {
                m.matrices_into(black_box(&ts), black_box(&mut out))
                    .expect("in range")
            })
        });
    }
    group.finish();
}

/// The data of the reference loops: the same parameters as the motion's sorted batch.
struct References {
    motion: MotionSpline<f64>,
    ts: Vec<f64>,
    coeffs: ([[f64; 8]; 5], f64, f64),
    dq: Vec<nalgebra::UnitDualQuaternion<f64>>,
    iso: Vec<nalgebra::Isometry3<f64>>,
}

impl References {
    fn new(n: usize) -> Self {
        let motion = motion::<f64>(POSES);
        let ts = motion_parameters(&motion, n, true);
        let coeffs = floor_coefficients(&motion);
        Self {
            motion,
            ts,
            coeffs,
            dq: dual_quaternions(POSES, SEED),
            iso: isometries(POSES, SEED),
        }
    }
}

fn references(c: &mut Criterion, n: usize) {
    let r = References::new(n);
    let mut out = vec![[[0.0f64; 4]; 4]; n];
    let mut out_na = vec![Matrix4::<f64>::zeros(); n];
    let mut group = c.benchmark_group("reference/f64");
    group.sample_size(20);
    group.throughput(Throughput::Elements(n as u64));
    let (coeffs, start, inv) = r.coeffs;
    floor_loop(&coeffs, start, inv, &r.ts, &mut out);
    group.bench_function("floor_horner_matrix", |b| {
        b.iter(|| {
            floor_loop(
                black_box(&coeffs),
                start,
                inv,
                black_box(&r.ts),
                black_box(&mut out),
            )
        })
    });
    sclerp_into(&r.dq, &r.ts, &mut out_na);
    group.bench_function("nalgebra_sclerp", |b| {
        b.iter(|| sclerp_into(black_box(&r.dq), black_box(&r.ts), black_box(&mut out_na)))
    });
    group.bench_function("nalgebra_lerp_slerp", |b| {
        b.iter(|| lerp_slerp_into(black_box(&r.iso), black_box(&r.ts), black_box(&mut out_na)))
    });
    group.finish();
}

/// Median of `rounds` timings of each closure, interleaved so drift hits all alike.
fn interleaved(rounds: usize, fs: &mut [&mut dyn FnMut()]) -> Vec<Duration> {
    for f in fs.iter_mut() {
        f(); // warm-up, first touch
    }
    let mut times: Vec<Vec<Duration>> = vec![Vec::with_capacity(rounds); fs.len()];
    for _ in 0..rounds {
        for (f, t) in fs.iter_mut().zip(times.iter_mut()) {
            let start = Instant::now();
            f();
            t.push(start.elapsed());
        }
    }
    times
        .into_iter()
        .map(|mut t| {
            t.sort();
            t[t.len() / 2]
        })
        .collect()
}

/// The ratios of issue 5, measured in this run.
fn summary(n: usize, rounds: usize) {
    let r = References::new(n);
    let ts_unsorted = motion_parameters(&r.motion, n, false);
    let m32 = motion::<f32>(POSES);
    let ts32 = motion_parameters(&m32, n, true);
    let ts32_unsorted = motion_parameters(&m32, n, false);
    let mut out = vec![[[0.0f64; 4]; 4]; n];
    let mut out32 = vec![[[0.0f32; 4]; 4]; n];
    let mut out_na = vec![Matrix4::<f64>::zeros(); n];
    let (coeffs, start, inv) = r.coeffs;
    // Each closure borrows its own buffer mutably, one after the other.
    let out_ptr = std::cell::RefCell::new(&mut out);
    let out_na = std::cell::RefCell::new(&mut out_na);
    let out32 = std::cell::RefCell::new(&mut out32);
    let mut ours = || {
        r.motion
            .matrices_into(black_box(&r.ts), black_box(&mut out_ptr.borrow_mut()[..]))
            .expect("in range")
    };
    let mut ours_unsorted = || {
        r.motion
            .matrices_into(
                black_box(&ts_unsorted),
                black_box(&mut out_ptr.borrow_mut()[..]),
            )
            .expect("in range")
    };
    let mut ours_threads = || {
        matrices_into_threads(
            &r.motion,
            black_box(&r.ts),
            black_box(&mut out_ptr.borrow_mut()[..]),
            0,
        )
        .expect("in range")
    };
    let mut ours32 = || {
        m32.matrices_into(black_box(&ts32), black_box(&mut out32.borrow_mut()[..]))
            .expect("in range")
    };
    let mut ours32_unsorted = || {
        m32.matrices_into(
            black_box(&ts32_unsorted),
            black_box(&mut out32.borrow_mut()[..]),
        )
        .expect("in range")
    };
    let cubic = cubic_motion::<f64>(POSES);
    let ts_cubic = motion_parameters(&cubic, n, true);
    let ts_cubic_unsorted = motion_parameters(&cubic, n, false);
    let (ccoeffs, cstart, cinv) = cubic_floor_coefficients(&cubic);
    let mut ours_cubic_unsorted = || {
        cubic
            .matrices_into(
                black_box(&ts_cubic_unsorted),
                black_box(&mut out_ptr.borrow_mut()[..]),
            )
            .expect("in range")
    };
    let mut ours_cubic = || {
        cubic
            .matrices_into(
                black_box(&ts_cubic),
                black_box(&mut out_ptr.borrow_mut()[..]),
            )
            .expect("in range")
    };
    let mut cubic_floor = || {
        cubic_floor_loop(
            black_box(&ccoeffs),
            cstart,
            cinv,
            black_box(&ts_cubic),
            &mut out_ptr.borrow_mut()[..],
        )
    };
    let mut floor = || {
        floor_loop(
            black_box(&coeffs),
            start,
            inv,
            black_box(&r.ts),
            &mut out_ptr.borrow_mut()[..],
        )
    };
    let mut sclerp = || {
        sclerp_into(
            black_box(&r.dq),
            black_box(&r.ts),
            &mut out_na.borrow_mut()[..],
        )
    };
    let mut lerp = || {
        lerp_slerp_into(
            black_box(&r.iso),
            black_box(&r.ts),
            &mut out_na.borrow_mut()[..],
        )
    };
    let t = interleaved(
        rounds,
        &mut [
            &mut ours,
            &mut ours_cubic,
            &mut cubic_floor,
            &mut ours_unsorted,
            &mut ours32,
            &mut ours32_unsorted,
            &mut floor,
            &mut sclerp,
            &mut lerp,
            &mut ours_threads,
            &mut ours_cubic_unsorted,
        ],
    );
    let ns = |d: Duration| d.as_secs_f64() * 1e9 / n as f64;
    let names = [
        "study-core matrices_into f64, sorted",
        "study-core matrices_into f64, sorted, cubic (the default)",
        "cubic floor: Horner R^8 (degree 3) + eq. (7), f64",
        "study-core matrices_into f64, unsorted",
        "study-core matrices_into f32, sorted",
        "study-core matrices_into f32, unsorted",
        "floor: Horner R^8 + eq. (7), f64",
        "nalgebra UnitDualQuaternion::sclerp + to_homogeneous",
        "nalgebra Isometry3::lerp_slerp + to_homogeneous",
        "study-core matrices_into_threads f64, sorted (all cores)",
        "study-core matrices_into f64, unsorted, cubic",
    ];
    let ours_ns = ns(t[0]);
    let (floor_ns, sclerp_ns, lerp_ns) = (ns(t[6]), ns(t[7]), ns(t[8]));
    println!();
    if n < BATCH {
        println!("(smoke test of the summary: small batch, numbers not meaningful)");
    }
    println!(
        "## Summary: {n} parameters into a preallocated 4x4 buffer, motion through {POSES} poses, \
         median of {rounds} interleaved rounds"
    );
    println!();
    println!("| path | ns/pose | M poses/s | / floor | ScLERP / this |");
    println!("| --- | ---: | ---: | ---: | ---: |");
    for (name, d) in names.iter().zip(t.iter()) {
        let x = ns(*d);
        println!(
            "| {name} | {x:.1} | {:.1} | {:.2} | {:.2} |",
            1e3 / x,
            x / floor_ns,
            sclerp_ns / x
        );
    }
    println!();
    println!(
        "Memory: {} bytes per segment in f64, {} in f32 (one segment per two poses); \
         the benchmarked f64 motion holds {} segments, {} bytes.",
        core::mem::size_of::<Segment<f64>>(),
        core::mem::size_of::<Segment<f32>>(),
        r.motion.segments().len(),
        core::mem::size_of_val(r.motion.segments()),
    );
    if n < BATCH {
        return;
    }
    let cubic_within = ns(t[1]) / ns(t[2]);
    println!(
        "study-core f64 sorted batch of the default (cubic) motion: {cubic_within:.2}x the cubic \
         floor (goal <= 1.3: {}), {:.2}x faster than nalgebra ScLERP",
        if cubic_within <= 1.3 {
            "met"
        } else {
            "NOT met"
        },
        sclerp_ns / ns(t[1])
    );
    let within = ours_ns / floor_ns;
    let faster = sclerp_ns / ours_ns;
    println!(
        "study-core f64 sorted batch: {within:.2}x the floor (goal <= 1.5: {}), \
         {faster:.2}x faster than nalgebra ScLERP (goal >= 3: {}), {:.2}x faster than lerp_slerp",
        if within <= 1.5 { "met" } else { "NOT met" },
        if faster >= 3.0 { "met" } else { "NOT met" },
        lerp_ns / ours_ns
    );
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` does not: then criterion runs
    // each benchmark once, on small batches (unoptimised builds are slow), as a smoke test.
    let bench_mode = std::env::args().any(|a| a == "--bench");
    let n = if bench_mode { BATCH } else { 10_000 };
    // STUDY_BENCH_SUMMARY_ONLY=1 skips criterion and prints only the summary.
    if std::env::var_os("STUDY_BENCH_SUMMARY_ONLY").is_none() {
        let mut c = Criterion::default().configure_from_args();
        single::<f64>(&mut c, "f64");
        single::<f32>(&mut c, "f32");
        batch::<f64>(&mut c, "f64", n);
        batch::<f32>(&mut c, "f32", n);
        references(&mut c, n);
        c.final_summary();
    }
    summary(n, if bench_mode { 21 } else { 3 });
}
