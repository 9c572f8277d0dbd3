//! The speed ratio of a built motion from its public pose and twist (not from the gate's
//! formulas), the data the certificate tests use, and the decoding and check of the
//! cargo-fuzz target `certificate`.
//!
//! One file, two users: `tests/certificate.rs` (`mod certificate_common;`) and
//! `fuzz/fuzz_targets/certificate.rs` (by `#[path]`), so that the fuzzer's findings replay as
//! ordinary tests (the files in `fuzz/regressions/certificate/`).
#![allow(dead_code)]

use study_core::{Displacement, Error, MotionCurve, MotionOptions, MotionSpline, Real, Segment};

/// Points per knot interval of the dense evaluation of the tests.
pub const DENSE: usize = 4096;

// ---------------------------------------------------------------------------------------
// The speed ratio from the public pose and twist
// ---------------------------------------------------------------------------------------

pub fn norm3(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// `sqrt(θ² + (|Δo| / L)²)` between two pose matrices (θ the angle of `Aᵀ B`).
pub fn chord(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4], len: f64) -> f64 {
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
pub struct Interval<'a, T> {
    segment: &'a Segment<T>,
    /// The knot interval `[start, end]`.
    pub start: f64,
    pub end: f64,
    len: f64,
    chord: f64,
}

/// The data of a motion as the definition of the speed ratio needs it: the length scale and
/// the chord rate (chord over parameter span) of every data interval `[t_j, t_{j+1}]`.
pub struct Data {
    len: f64,
    params: Vec<f64>,
    rates: Vec<f64>,
}

impl Data {
    pub fn of<T: Real>(m: &MotionSpline<T>) -> Self {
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
    pub fn plain(len: f64) -> Self {
        Data {
            len,
            params: Vec::new(),
            rates: Vec::new(),
        }
    }

    /// The largest chord rate of the data intervals that touch `[a, b]`: a knot interval's
    /// chord counts as at least that rate times its span (a pause in the data is measured
    /// against the motion around it).
    pub fn rate_floor(&self, a: f64, b: f64) -> f64 {
        (0..self.rates.len())
            .filter(|&j| self.params[j + 1] >= a && self.params[j] <= b)
            .map(|j| self.rates[j])
            .fold(0.0, f64::max)
    }
}

impl<'a, T: Real> Interval<'a, T> {
    pub fn all(segment: &'a Segment<T>, data: &Data) -> Option<[Self; 2]> {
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
    pub fn ratio(&self, t: f64) -> f64 {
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

    /// The largest ratio: `dense + 1` points, then golden-section refinement around the
    /// three largest local maxima of the samples. Returns (ratio, parameter).
    pub fn dense_max(&self, dense: usize) -> (f64, f64) {
        let h = (self.end - self.start) / dense as f64;
        let at = |j: usize| self.start + h * j as f64;
        let r: Vec<f64> = (0..=dense).map(|j| self.ratio(at(j))).collect();
        let mut peaks: Vec<usize> = (0..=dense)
            .filter(|&j| (j == 0 || r[j] >= r[j - 1]) && (j == dense || r[j] >= r[j + 1]))
            .collect();
        peaks.sort_by(|&a, &b| r[b].total_cmp(&r[a]));
        let mut best = (r[peaks[0]], at(peaks[0]));
        for &j in peaks.iter().take(3) {
            let (mut a, mut b) = (at(j.saturating_sub(1)), at((j + 1).min(dense)));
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
pub fn segment_max<T: Real>(s: &Segment<T>, data: &Data, dense: usize) -> (f64, f64) {
    match Interval::all(s, data) {
        Some([a, b]) => {
            let (x, y) = (a.dense_max(dense), b.dense_max(dense));
            if x.0 >= y.0 { x } else { y }
        }
        None => (f64::INFINITY, s.knots()[0].to_f64()),
    }
}

/// The ratio at `t` of segment `s` (of the knot interval that contains `t`).
pub fn ratio_at<T: Real>(s: &Segment<T>, data: &Data, t: f64) -> f64 {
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
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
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
pub fn smooth_random(n: usize, seed: u64, step: f64) -> Vec<Displacement<f64>> {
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
pub fn camera_dolly(n: usize) -> Vec<Displacement<f64>> {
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

pub fn to_t<T: Real>(poses: &[Displacement<f64>]) -> Vec<Displacement<T>> {
    poses
        .iter()
        .map(|p| Displacement::from_matrix(&p.to_matrix().map(|r| r.map(T::from_f64))).unwrap())
        .collect()
}

// ---------------------------------------------------------------------------------------
// The fuzz target `certificate`
// ---------------------------------------------------------------------------------------

/// A reader of fuzz bytes; past the end it yields zeros, so every input decodes.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    /// Read `data` from its start.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }

    /// The next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos = self.pos.saturating_add(1);
        b
    }

    /// A value in `[-1, 1]`, multiples of `1/32767`.
    pub fn unit(&mut self) -> f64 {
        f64::from(i16::from_le_bytes([self.u8(), self.u8()])) / 32767.0
    }
}

/// What the certificate check found: empty when all is well.
pub type Findings = Vec<String>;

/// Points per knot interval of the fuzz target's dense evaluation (then refined).
const FUZZ_DENSE: usize = 256;

/// The poses of a fuzz input: `n` poses, each the previous one times a step screw whose angle,
/// axis and translation change smoothly (a sum of two sinusoids with fuzzed coefficients) or
/// jump (a fuzzed large turn, nearly a half turn, a pause that repeats the pose).
fn fuzz_poses(b: &mut Bytes<'_>, n: usize) -> Vec<Displacement<f64>> {
    let angle_scale = [0.05, 0.2, 0.5, 1.0, 2.0, 3.0][usize::from(b.u8() % 6)];
    let shift_scale = [0.0, 0.01, 0.1, 1.0][usize::from(b.u8() % 4)];
    let c: [f64; 12] = core::array::from_fn(|_| b.unit());
    let mut pose = Displacement::identity();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        out.push(pose);
        let s = i as f64;
        let kind = b.u8();
        let (axis, angle, shift) = match kind % 16 {
            // A jump: any axis, a large angle.
            0 => (
                [b.unit(), b.unit(), b.unit()],
                3.2 * b.unit(),
                [b.unit(), b.unit(), b.unit()],
            ),
            // Nearly a half turn.
            1 => (
                [b.unit(), b.unit(), 1.0],
                core::f64::consts::PI * (1.0 - 1e-3 * b.unit().abs()),
                [0.0; 3],
            ),
            // A pause.
            2 => ([1.0, 0.0, 0.0], 0.0, [0.0; 3]),
            _ => (
                [
                    1.0 + c[0] * (c[1] * s).sin(),
                    c[2] + c[3] * (c[4] * s).cos(),
                    c[5] * (0.5 * s).sin(),
                ],
                angle_scale * (0.6 + 0.4 * (c[6] * s + c[7]).sin()),
                [1.0 + c[8] * (c[9] * s).sin(), c[10] * s.cos(), c[11]],
            ),
        };
        let shift = shift.map(|v| v * shift_scale);
        if let Ok(step) = Displacement::from_axis_angle(axis, angle, shift) {
            pose = pose * step;
        }
    }
    out
}

/// The cargo-fuzz target `certificate`: a motion from the bytes (3 to 40 poses, uniform or
/// uneven parameters, either construction, a limit from 1.5 to 1000, f64 or f32), built with
/// the gate. Findings: an accepted motion with a point above the limit (256 points per knot
/// interval and the refined maxima; relative tolerance 1e-6 in f64, 1e-3 in f32), or a swing
/// whose witness is not above it.
pub fn check_certificate(data: &[u8]) -> Findings {
    let mut b = Bytes::new(data);
    let n = 3 + usize::from(b.u8() % 38);
    let qb = b.u8().is_multiple_of(2);
    let single = b.u8().is_multiple_of(4);
    let limit = [1.5, 2.0, 3.0, 5.0, 10.0, 25.0, 100.0, 1000.0][usize::from(b.u8() % 8)];
    let uneven = b.u8().is_multiple_of(3);
    let poses = fuzz_poses(&mut b, n);
    let params: Option<Vec<f64>> = uneven.then(|| {
        let mut t = 0.0;
        (0..n)
            .map(|_| {
                let v = t;
                t += 0.05 + 4.0 * b.unit().abs();
                v
            })
            .collect()
    });
    if single {
        let poses: Vec<Displacement<f32>> = poses
            .iter()
            .filter_map(|p| {
                Displacement::from_matrix(&p.to_matrix().map(|r| r.map(|v| v as f32))).ok()
            })
            .collect();
        let params: Option<Vec<f32>> = params.map(|t| t.iter().map(|&v| v as f32).collect());
        if poses.len() != n {
            return Findings::new();
        }
        check_motion(&poses, params.as_deref(), qb, limit, 1e-3)
    } else {
        check_motion(&poses, params.as_deref(), qb, limit, 1e-6)
    }
}

fn check_motion<T: Real>(
    poses: &[Displacement<T>],
    params: Option<&[T]>,
    qb: bool,
    limit: f64,
    rel: f64,
) -> Findings {
    let mut out = Findings::new();
    let base = if qb {
        MotionOptions::<T>::algorithm1()
    } else {
        MotionOptions::<T>::default()
    };
    let name = if qb { "algorithm1" } else { "cubic" };
    let gated = MotionSpline::new(
        poses,
        params,
        &base.with_max_speed_ratio(Some(T::from_f64(limit))),
    );
    let Ok(free) = MotionSpline::new(poses, params, &base.with_max_speed_ratio(None)) else {
        return out;
    };
    let data = Data::of(&free);
    let segs = free.segments();
    let passed = match &gated {
        Ok(_) => segs.len(),
        Err(Error::MotionSwings {
            segment,
            ratio,
            parameter,
            ..
        }) => {
            let r = ratio_at(&segs[*segment], &data, *parameter);
            if !(*ratio > limit && r > limit * (1.0 - rel)) {
                out.push(format!(
                    "{name}, limit {limit}: the witness of segment {segment} at t = {parameter} ({ratio}) evaluates to {r}"
                ));
            }
            *segment
        }
        Err(
            Error::SpeedRatioUndecided { segment, .. }
            | Error::CurveMeetsExceptionalSpace { segment },
        ) => *segment,
        Err(_) => 0,
    };
    for (i, s) in segs[..passed.min(segs.len())].iter().enumerate() {
        let (r, at) = segment_max(s, &data, FUZZ_DENSE);
        if r > limit * (1.0 + rel) {
            out.push(format!(
                "{name}, limit {limit}: segment {i} passed the gate but reaches {r} at t = {at}"
            ));
        }
    }
    out
}
