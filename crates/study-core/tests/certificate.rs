//! The certified swing gate (issue 12), checked from outside: every motion the gate accepts has
//! no point above the limit, evaluated densely (4,096 points per knot interval and the local
//! maxima refined from them) with the public pose and twist of each segment, not with the
//! gate's own formulas; every motion it rejects as swinging has a witness point above the
//! limit; "undecided" happens only on a ratio near the limit. Both constructions (Algorithm 1
//! and the cubic default), smooth random motions of 25 to 2,001 poses, realistic paths (a
//! camera dolly, the UR5e sweep) and looping data (the pick-and-place cycle); f64 and f32.
//! Then proptest laws of `quality()`: its upper bound is at least every sampled value, its
//! value found at a point is a value of the motion (so at most the true maximum).

use crate::certificate_common;

use certificate_common::*;
use proptest::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use study_core::{Displacement, Error, MotionCurve, MotionOptions, MotionSpline, Real};

fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        max_global_rejects: n.max(1024),
        ..ProptestConfig::with_cases(n)
    }
}

/// The poses and parameters of a data file of `tests/data`.
fn data_file(name: &str) -> (Vec<Displacement<f64>>, Vec<f64>) {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let poses = v["poses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            let m: [[f64; 4]; 4] = serde_json::from_value(m.clone()).unwrap();
            Displacement::from_matrix(&m).unwrap()
        })
        .collect();
    let params = serde_json::from_value(v["params"].clone()).unwrap();
    (poses, params)
}

// ---------------------------------------------------------------------------------------
// The verdict against dense evaluation
// ---------------------------------------------------------------------------------------

#[derive(Default)]
struct Tally {
    accepted: AtomicUsize,
    swings: AtomicUsize,
    /// Swings that 17 evenly spaced samples per knot interval (the old sampled check) miss.
    missed_by_samples: AtomicUsize,
    undecided: AtomicUsize,
    other: AtomicUsize,
    segments_checked: AtomicUsize,
}

/// Build the motion through `poses` with the gate at `limit` and check the verdict: every
/// segment the gate passed (all of an accepted motion; those before the rejected one) has no
/// dense point above the limit; a swing's witness is above it; undecided only near it.
fn check_verdict<T: Real>(
    poses: &[Displacement<T>],
    params: Option<&[T]>,
    base: MotionOptions<'_, T>,
    limit: f64,
    what: &str,
    tally: &Tally,
) {
    let rel = if T::EPSILON.to_f64() > 1e-10 {
        1e-3
    } else {
        1e-7
    };
    let gated = MotionSpline::new(
        poses,
        params,
        &base.with_max_speed_ratio(Some(T::from_f64(limit))),
    );
    let Ok(free) = MotionSpline::new(poses, params, &base.with_max_speed_ratio(None)) else {
        tally.other.fetch_add(1, Ordering::Relaxed);
        return;
    };
    let data = Data::of(&free);
    let segs = free.segments();
    let passed = match &gated {
        Ok(m) => {
            assert_eq!(m.segments(), segs, "{what}: the gate changed the motion");
            tally.accepted.fetch_add(1, Ordering::Relaxed);
            segs.len()
        }
        Err(Error::MotionSwings {
            segment,
            ratio,
            parameter,
            ..
        }) => {
            tally.swings.fetch_add(1, Ordering::Relaxed);
            let r = ratio_at(&segs[*segment], &data, *parameter);
            let sampled = Interval::all(&segs[*segment], &data).map_or(f64::INFINITY, |iv| {
                iv.iter()
                    .flat_map(|i| {
                        (0..=16)
                            .map(move |j| i.ratio(i.start + (i.end - i.start) * j as f64 / 16.0))
                    })
                    .fold(0.0, f64::max)
            });
            if sampled <= limit {
                tally.missed_by_samples.fetch_add(1, Ordering::Relaxed);
            }
            assert!(
                *ratio > limit && r > limit * (1.0 - rel),
                "{what}: witness at t = {parameter} of segment {segment}: {ratio} (dense formula {r}), limit {limit}"
            );
            *segment
        }
        Err(Error::SpeedRatioUndecided {
            segment,
            bound,
            parameter,
        }) => {
            tally.undecided.fetch_add(1, Ordering::Relaxed);
            let (r, at) = segment_max(&segs[*segment], &data, DENSE);
            assert!(
                r > 0.9 * limit && *bound >= limit,
                "{what}: undecided at t = {parameter} (bound {bound}) far from the limit {limit}: the largest ratio is {r} at {at}"
            );
            *segment
        }
        Err(Error::CurveMeetsExceptionalSpace { segment }) => {
            tally.other.fetch_add(1, Ordering::Relaxed);
            *segment
        }
        Err(e) => panic!("{what}: the gate alone fails with {e:?}"),
    };
    for (i, s) in segs[..passed].iter().enumerate() {
        let (r, at) = segment_max(s, &data, DENSE);
        assert!(
            r <= limit * (1.0 + rel),
            "{what}: accepted segment {i} reaches {r} at t = {at}, limit {limit}"
        );
    }
    tally.segments_checked.fetch_add(passed, Ordering::Relaxed);
}

/// Run `jobs` on both cores.
fn on_threads(jobs: Vec<Box<dyn Fn() + Send + Sync>>) {
    let next = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = jobs.get(i) else { break };
                    job();
                }
            });
        }
    });
}

fn constructions<'a, T: Real>() -> [(&'static str, MotionOptions<'a, T>); 2] {
    [
        ("algorithm1", MotionOptions::algorithm1()),
        ("cubic", MotionOptions::default()),
    ]
}

/// A named data set: poses and optional parameters.
type DataSet = (String, Vec<Displacement<f64>>, Option<Vec<f64>>);

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "heavy in debug builds: runs in the optimised pass of scripts/test.sh (cargo test --release)"
)]
fn accepted_motions_stay_within_the_limit_and_rejected_ones_have_a_witness_f64() {
    let tally = std::sync::Arc::new(Tally::default());
    let mut jobs: Vec<Box<dyn Fn() + Send + Sync>> = Vec::new();
    let sets: Vec<DataSet> = {
        let mut v = Vec::new();
        for (seed, (n, step)) in [
            (25, 0.3),
            (31, 0.5),
            (41, 0.15),
            (61, 0.6),
            (101, 0.25),
            (201, 0.1),
        ]
        .into_iter()
        .enumerate()
        {
            v.push((
                format!("smooth random {n} step {step}"),
                smooth_random(n, seed as u64 + 1, step),
                None,
            ));
        }
        v.push((
            "smooth random 2001".into(),
            smooth_random(2001, 77, 0.05),
            None,
        ));
        v.push(("camera dolly 20".into(), camera_dolly(20), None));
        let (p, t) = data_file("pick_and_place.json");
        v.push(("pick and place".into(), p, Some(t)));
        let (p, t) = data_file("poses.json");
        v.push(("UR5e sweep".into(), p, Some(t)));
        v
    };
    for (name, poses, params) in sets {
        let poses = std::sync::Arc::new(poses);
        let params = std::sync::Arc::new(params);
        for (cname, _) in constructions::<f64>() {
            for limit in [3.0, 25.0] {
                // The 2,001 poses once per construction, at the default limit.
                if poses.len() > 1000 && limit != 25.0 {
                    continue;
                }
                let (poses, params, tally) = (poses.clone(), params.clone(), tally.clone());
                let what = format!("{name}, {cname}, limit {limit}");
                jobs.push(Box::new(move || {
                    let options = constructions::<f64>()
                        .into_iter()
                        .find(|c| c.0 == cname)
                        .unwrap()
                        .1;
                    check_verdict(&poses, params.as_deref(), options, limit, &what, &tally);
                }));
            }
        }
    }
    on_threads(jobs);
    let t = &*tally;
    let (a, s, u, c) = (
        t.accepted.load(Ordering::Relaxed),
        t.swings.load(Ordering::Relaxed),
        t.undecided.load(Ordering::Relaxed),
        t.segments_checked.load(Ordering::Relaxed),
    );
    let missed = t.missed_by_samples.load(Ordering::Relaxed);
    println!(
        "accepted {a}, swings {s} ({missed} of them missed by 17 samples per interval), undecided {u}, other {}, segments checked densely {c}",
        t.other.load(Ordering::Relaxed)
    );
    // Both verdicts occur (the pick-and-place cycle loops under Algorithm 1), undecided rarely,
    // and the data include spins between samples that a sampled check would have accepted.
    assert!(missed >= 1, "no swing between samples in the data");
    assert!(
        a >= 10 && s >= 3 && u <= 2 && c > 1500,
        "accepted {a}, swings {s}, undecided {u}, segments {c}"
    );
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "heavy in debug builds: runs in the optimised pass of scripts/test.sh (cargo test --release)"
)]
fn accepted_motions_stay_within_the_limit_and_rejected_ones_have_a_witness_f32() {
    let tally = Tally::default();
    for (seed, (n, step)) in [(25, 0.3), (31, 0.5), (61, 0.2)].into_iter().enumerate() {
        let poses = to_t::<f32>(&smooth_random(n, seed as u64 + 11, step));
        for (cname, options) in constructions::<f32>() {
            for limit in [3.0, 25.0] {
                let what = format!("f32 smooth random {n}, {cname}, limit {limit}");
                check_verdict(&poses, None, options, limit, &what, &tally);
            }
        }
    }
    let (p, t) = data_file("pick_and_place.json");
    let (p, t) = (
        to_t::<f32>(&p),
        t.iter().map(|&v| v as f32).collect::<Vec<_>>(),
    );
    check_verdict(
        &p,
        Some(&t),
        MotionOptions::algorithm1(),
        25.0,
        "f32 pick and place",
        &tally,
    );
    let a = tally.accepted.load(Ordering::Relaxed);
    let s = tally.swings.load(Ordering::Relaxed);
    assert!(a >= 3 && s >= 1, "accepted {a}, swings {s}");
}

/// The example: Algorithm 1 on the pick-and-place cycle loops, and the gate says where.
#[test]
fn the_pick_and_place_loop_is_rejected_at_a_point_above_the_limit() {
    let (p, t) = data_file("pick_and_place.json");
    match MotionSpline::new(&p, Some(&t), &MotionOptions::algorithm1()) {
        Err(Error::MotionSwings {
            segment,
            ratio,
            parameter,
            handedness_changes,
        }) => {
            assert!(ratio > 25.0 && handedness_changes, "{ratio}");
            let free = MotionSpline::new(
                &p,
                Some(&t),
                &MotionOptions::algorithm1().with_max_speed_ratio(None),
            )
            .unwrap();
            let s = &free.segments()[segment];
            let k = s.knots();
            assert!(
                k[0] <= parameter && parameter <= k[2],
                "{parameter} outside {k:?}"
            );
            assert!(ratio_at(s, &Data::of(&free), parameter) > 25.0);
        }
        other => panic!("expected MotionSwings, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------
// Laws of quality()
// ---------------------------------------------------------------------------------------

/// For the motion through `poses`: at every sampled parameter the ratio is at most the
/// certified upper bound, the value found at `worst_parameter` is the motion's own value
/// there, and the margin's lower bound is at most its value found.
fn quality_laws<T: Real>(
    poses: &[Displacement<T>],
    probes: &[f64],
    samples: usize,
) -> Result<(), TestCaseError> {
    let rel = if T::EPSILON.to_f64() > 1e-10 {
        2e-3
    } else {
        1e-8
    };
    for (_, options) in constructions::<T>() {
        let Ok(m) = MotionSpline::new(poses, None, &options.with_max_speed_ratio(None)) else {
            continue;
        };
        // Segment::quality measures the segment on its own: no rate floor.
        let data = Data::plain(m.length_scale().to_f64());
        for s in m.segments() {
            let Ok(q) = s.quality(samples, m.length_scale()) else {
                continue;
            };
            let (up, low) = (q.speed_ratio_upper.to_f64(), q.speed_ratio.to_f64());
            prop_assert!(low <= up, "{q:?}");
            prop_assert!(q.exceptional_margin_lower <= q.exceptional_margin);
            let k = s.knots().map(|v| v.to_f64());
            for &f in probes {
                let t = k[0] + f * (k[2] - k[0]);
                let r = ratio_at(s, &data, t);
                if r.is_finite() {
                    prop_assert!(
                        r <= up * (1.0 + rel) + rel,
                        "ratio {r} at {t} above the bound {up}"
                    );
                }
            }
            let at = ratio_at(s, &data, q.worst_parameter.to_f64());
            prop_assert!(
                (at - low).abs() <= rel * (1.0 + low) * 10.0,
                "the value found {low} is not the motion's {at} at {:?}",
                q.worst_parameter
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases(12))]

    #[test]
    fn quality_bounds_enclose_the_samples_f64(
        seed in any::<u64>(),
        n in 5usize..12,
        step in 0.05f64..0.9,
        samples in 2usize..40,
        probes in proptest::collection::vec(0.0f64..=1.0, 64),
    ) {
        quality_laws(&smooth_random(n, seed, step), &probes, samples)?;
    }

    #[test]
    fn quality_bounds_enclose_the_samples_f32(
        seed in any::<u64>(),
        n in 5usize..12,
        step in 0.05f64..0.9,
        samples in 2usize..40,
        probes in proptest::collection::vec(0.0f64..=1.0, 64),
    ) {
        quality_laws(&to_t::<f32>(&smooth_random(n, seed, step)), &probes, samples)?;
    }
}

// ---------------------------------------------------------------------------------------
// The fuzz target's findings, replayed
// ---------------------------------------------------------------------------------------

/// Every file of `fuzz/regressions/certificate/` through the fuzz target's check (and a few
/// fixed inputs, so that a broken decoder shows here and not only under the fuzzer).
#[test]
fn certificate_fuzz_regressions() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz-regressions/certificate");
    let mut inputs: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.file_name().is_some_and(|n| n != ".gitkeep"))
                .map(|p| (p.display().to_string(), std::fs::read(&p).unwrap()))
                .collect()
        })
        .unwrap_or_default();
    inputs.sort();
    for (name, data) in [
        ("empty", vec![]),
        ("zeros", vec![0u8; 200]),
        ("ones", vec![0xffu8; 300]),
        ("sevens", vec![7u8; 500]),
    ] {
        inputs.push((name.to_string(), data));
    }
    let failures: Vec<String> = inputs
        .iter()
        .flat_map(|(name, data)| {
            check_certificate(data)
                .into_iter()
                .map(move |f| format!("{name}: {f}"))
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}
