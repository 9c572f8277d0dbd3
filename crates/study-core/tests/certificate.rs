//! The certified swing gate (issue 12), checked from outside: every motion the gate accepts has
//! no point above the limit, evaluated densely (4,096 points per knot interval and the local
//! maxima refined from them) with the public pose and twist of each segment, not with the
//! gate's own formulas; every motion it rejects as swinging has a witness point above the
//! limit; "undecided" happens only on a ratio near the limit. Both constructions (Algorithm 1
//! and the cubic default), smooth random motions of 25 to 2,001 poses, realistic paths (a
//! camera dolly, the UR5e sweep) and looping data (the pick-and-place cycle); f64 and f32.
//! Then proptest laws of `quality()`: its upper bound is at least every sampled value, its
//! value found at a point is a value of the motion (so at most the true maximum).

use proptest::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use study_core::{Displacement, Error, MotionCurve, MotionOptions, MotionSpline, Real, Segment};

/// Points per knot interval of the dense evaluation.
const DENSE: usize = 4096;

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

// ---------------------------------------------------------------------------------------
// The speed ratio from the public pose and twist
// ---------------------------------------------------------------------------------------

fn norm3(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// `sqrt(θ² + (|Δo| / L)²)` between two pose matrices (θ the angle of `Aᵀ B`).
fn chord(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4], len: f64) -> f64 {
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = (0..3).map(|k| a[k][i] * b[k][j]).sum();
        }
    }
    let tr = m[0][0] + m[1][1] + m[2][2];
    let s = [m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]];
    let theta = norm3(s).atan2(tr - 1.0);
    let d = [a[0][3] - b[0][3], a[1][3] - b[1][3], a[2][3] - b[2][3]];
    (theta * theta + (norm3(d) / len).powi(2)).sqrt()
}

/// One knot interval of a segment, evaluated through `Segment::matrix` and `Segment::twist`.
struct Interval<'a, T> {
    segment: &'a Segment<T>,
    start: f64,
    end: f64,
    len: f64,
    chord: f64,
}

/// The data of a motion as the definition of the speed ratio needs it: the length scale and
/// the chord rate (chord over parameter span) of every data interval `[t_j, t_{j+1}]`.
struct Data {
    len: f64,
    params: Vec<f64>,
    rates: Vec<f64>,
}

impl Data {
    fn of<T: Real>(m: &MotionSpline<T>) -> Self {
        let len = m.length_scale().to_f64();
        let params: Vec<f64> = m.params().iter().map(|t| t.to_f64()).collect();
        let mats: Vec<[[f64; 4]; 4]> = m
            .poses()
            .iter()
            .map(|p| p.to_matrix().map(|r| r.map(|v| v.to_f64())))
            .collect();
        let rates = (0..params.len() - 1)
            .map(|j| chord(&mats[j], &mats[j + 1], len) / (params[j + 1] - params[j]))
            .collect();
        Data { len, params, rates }
    }

    /// No data: the chord of `Segment::quality`, the segment on its own.
    fn plain(len: f64) -> Self {
        Data {
            len,
            params: Vec::new(),
            rates: Vec::new(),
        }
    }

    /// The largest chord rate of the data intervals that touch `[a, b]`: a knot interval's
    /// chord counts as at least that rate times its span (a pause in the data is measured
    /// against the motion around it).
    fn rate_floor(&self, a: f64, b: f64) -> f64 {
        (0..self.rates.len())
            .filter(|&j| self.params[j + 1] >= a && self.params[j] <= b)
            .map(|j| self.rates[j])
            .fold(0.0, f64::max)
    }
}

impl<'a, T: Real> Interval<'a, T> {
    fn all(segment: &'a Segment<T>, data: &Data) -> Option<[Self; 2]> {
        let len = data.len;
        let floor = T::EPSILON.to_f64() * 1e3;
        let make = |k: usize| -> Option<Self> {
            let (a, b) = segment.pieces()[k].interval();
            let (a, b) = (a.to_f64(), b.to_f64());
            let m = |t: f64| {
                segment
                    .matrix(T::from_f64(t))
                    .ok()
                    .map(|m| m.map(|r| r.map(|v| v.to_f64())))
            };
            let c = chord(&m(a)?, &m(b)?, len)
                .max(floor)
                .max(data.rate_floor(a, b) * (b - a));
            Some(Interval {
                segment,
                start: a,
                end: b,
                len,
                chord: c,
            })
        };
        Some([make(0)?, make(1)?])
    }

    /// The speed ratio at `t`: `sqrt(|ω|² + |ȯ|²/L²)` (ȯ = v + ω × o, spatial twist) times
    /// the interval's length over the chord; `∞` where the pose does not exist.
    fn ratio(&self, t: f64) -> f64 {
        let tt = T::from_f64(t);
        let (Ok(m), Ok(x)) = (self.segment.matrix(tt), self.segment.twist(tt)) else {
            return f64::INFINITY;
        };
        let o = [m[0][3].to_f64(), m[1][3].to_f64(), m[2][3].to_f64()];
        let w = x.angular.map(|v| v.to_f64());
        let v = x.linear.map(|v| v.to_f64());
        let od = [
            v[0] + w[1] * o[2] - w[2] * o[1],
            v[1] + w[2] * o[0] - w[0] * o[2],
            v[2] + w[0] * o[1] - w[1] * o[0],
        ];
        let speed = (norm3(w).powi(2) + (norm3(od) / self.len).powi(2)).sqrt();
        speed * (self.end - self.start) / self.chord
    }

    /// The largest ratio: `DENSE + 1` points, then golden-section refinement around the
    /// three largest local maxima of the samples. Returns (ratio, parameter).
    fn dense_max(&self) -> (f64, f64) {
        let h = (self.end - self.start) / DENSE as f64;
        let at = |j: usize| self.start + h * j as f64;
        let r: Vec<f64> = (0..=DENSE).map(|j| self.ratio(at(j))).collect();
        let mut peaks: Vec<usize> = (0..=DENSE)
            .filter(|&j| (j == 0 || r[j] >= r[j - 1]) && (j == DENSE || r[j] >= r[j + 1]))
            .collect();
        peaks.sort_by(|&a, &b| r[b].total_cmp(&r[a]));
        let mut best = (r[peaks[0]], at(peaks[0]));
        for &j in peaks.iter().take(3) {
            let (mut a, mut b) = (at(j.saturating_sub(1)), at((j + 1).min(DENSE)));
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..60 {
                let (x1, x2) = (b - g * (b - a), a + g * (b - a));
                if self.ratio(x1) >= self.ratio(x2) {
                    b = x2;
                } else {
                    a = x1;
                }
            }
            let m = 0.5 * (a + b);
            let v = self.ratio(m);
            if v > best.0 {
                best = (v, m);
            }
        }
        best
    }
}

/// The densely evaluated largest ratio of a segment, and where.
fn segment_max<T: Real>(s: &Segment<T>, data: &Data) -> (f64, f64) {
    match Interval::all(s, data) {
        Some([a, b]) => {
            let (x, y) = (a.dense_max(), b.dense_max());
            if x.0 >= y.0 { x } else { y }
        }
        None => (f64::INFINITY, s.knots()[0].to_f64()),
    }
}

/// The ratio at `t` of segment `s` (of the knot interval that contains `t`).
fn ratio_at<T: Real>(s: &Segment<T>, data: &Data, t: f64) -> f64 {
    let Some(iv) = Interval::all(s, data) else {
        return f64::INFINITY;
    };
    // At the middle knot the two intervals' ratios differ (length over chord): the larger.
    match t.partial_cmp(&iv[1].start) {
        Some(std::cmp::Ordering::Less) => iv[0].ratio(t),
        Some(std::cmp::Ordering::Equal) => iv[0].ratio(t).max(iv[1].ratio(t)),
        _ => iv[1].ratio(t),
    }
}

// ---------------------------------------------------------------------------------------
// Data
// ---------------------------------------------------------------------------------------

/// A small reproducible generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// A smooth random motion sampled at `n` poses: angular velocity and velocity sums of three
/// random sinusoids each, integrated in `n - 1` steps of `step` (the turn per step is about
/// `step` times the speed: 0.05 to 0.6 rad).
fn smooth_random(n: usize, seed: u64, step: f64) -> Vec<Displacement<f64>> {
    let mut rng = Rng(seed);
    let mut wave = || -> [[f64; 3]; 3] {
        core::array::from_fn(|_| [rng.next(), 2.0 * rng.next(), 3.0 * rng.next()])
    };
    let (wa, wv) = (wave(), wave());
    let eval = |c: &[[f64; 3]; 3], s: f64| -> [f64; 3] {
        core::array::from_fn(|k| {
            (0..3)
                .map(|j| c[k][j].abs() * (c[k][(j + 1) % 3] + s * (1.0 + j as f64)).sin())
                .sum()
        })
    };
    let mut pose = Displacement::identity();
    (0..n)
        .map(|i| {
            let current = pose;
            let s = i as f64 * step;
            let w = eval(&wa, s);
            let v = eval(&wv, s);
            let angle = norm3(w) * step;
            let axis = if angle > 0.0 { w } else { [1.0, 0.0, 0.0] };
            let dp = v.map(|x| x * step * 0.3);
            pose = pose * Displacement::from_axis_angle(axis, angle, dp).unwrap();
            current
        })
        .collect()
}

/// A camera dollying along a straight line while turning to look at a fixed point.
fn camera_dolly(n: usize) -> Vec<Displacement<f64>> {
    let target = [0.0, 2.0, 0.5];
    (0..n)
        .map(|i| {
            let x = -3.0 + 6.0 * i as f64 / (n - 1) as f64;
            let eye = [x, 0.0, 1.0];
            let f = [target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]];
            let nf = norm3(f);
            let z = f.map(|v| v / nf);
            let up = [0.0, 0.0, 1.0];
            let xx = [
                up[1] * z[2] - up[2] * z[1],
                up[2] * z[0] - up[0] * z[2],
                up[0] * z[1] - up[1] * z[0],
            ];
            let nx = norm3(xx);
            let xx = xx.map(|v| v / nx);
            let y = [
                z[1] * xx[2] - z[2] * xx[1],
                z[2] * xx[0] - z[0] * xx[2],
                z[0] * xx[1] - z[1] * xx[0],
            ];
            let m = [
                [xx[0], y[0], z[0], eye[0]],
                [xx[1], y[1], z[1], eye[1]],
                [xx[2], y[2], z[2], eye[2]],
                [0.0, 0.0, 0.0, 1.0],
            ];
            Displacement::from_matrix(&m).unwrap()
        })
        .collect()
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

fn to_t<T: Real>(poses: &[Displacement<f64>]) -> Vec<Displacement<T>> {
    poses
        .iter()
        .map(|p| Displacement::from_matrix(&p.to_matrix().map(|r| r.map(T::from_f64))).unwrap())
        .collect()
}

// ---------------------------------------------------------------------------------------
// The verdict against dense evaluation
// ---------------------------------------------------------------------------------------

#[derive(Default)]
struct Tally {
    accepted: AtomicUsize,
    swings: AtomicUsize,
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
            let (r, at) = segment_max(&segs[*segment], &data);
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
        let (r, at) = segment_max(s, &data);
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
    println!(
        "accepted {a}, swings {s}, undecided {u}, other {}, segments checked densely {c}",
        t.other.load(Ordering::Relaxed)
    );
    // Both verdicts occur (the pick-and-place cycle loops under Algorithm 1), undecided rarely.
    assert!(
        a >= 10 && s >= 3 && u <= 2 && c > 1500,
        "accepted {a}, swings {s}, undecided {u}, segments {c}"
    );
}

#[test]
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
