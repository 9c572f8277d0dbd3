//! Construction of the C¹ motion from 1,001 and 100,001 poses (f64 and f32): the time per
//! pose should not grow with the number of poses (Algorithm 1 is one pass).

use criterion::{
    BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group, criterion_main,
};
use std::hint::black_box;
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
}

criterion_group!(benches, construction);
criterion_main!(benches);
