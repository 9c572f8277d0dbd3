//! Shared helpers for the criterion benchmarks (see `benches/`): reproducible pose data,
//! parameters, and the two reference points of issue 5 (the arithmetic floor and nalgebra's
//! ScLERP), written so that the benchmark binary and the summary time exactly the same code.
//!
//! The poses are a smooth-ish random walk: each pose is the previous one composed with a
//! small screw (a spin of 0.15–0.3 rad about the direction of travel, a few centimetres along
//! it, a slowly turning heading), from a fixed seed, so every run sees the same data.

use nalgebra::{Isometry3, Matrix4, Translation3, UnitDualQuaternion, UnitQuaternion};
use study_core::{Displacement, MotionCurve, MotionOptions, MotionSpline, Quaternion, Real};

/// The seed of every data set in the benchmarks.
pub const SEED: u64 = 0x5EED_2026_0005;

/// A small, fast, reproducible generator (SplitMix64).
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// Hamilton product of `[w, x, y, z]` quaternions.
fn qmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// `q v q̄` for a unit quaternion `q`.
fn qrot(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let r = qmul(
        qmul(q, [0.0, v[0], v[1], v[2]]),
        [q[0], -q[1], -q[2], -q[3]],
    );
    [r[1], r[2], r[3]]
}

/// `n` poses as `(unit rotation quaternion [w, x, y, z], translation)` in f64: the random
/// walk described in the crate docs.
///
/// The body travels along its own x axis (2–5 cm a step) and spins about it (0.15–0.3 rad a
/// step) while its heading turns slowly at random (up to about 0.03 rad a step), steered back
/// when it leaves a ball of radius 1: a bounded "rifled" path whose step screws all have
/// positive pitch. That keeps the data clear of conditions (17) (no two nearby poses related
/// by a pure rotation) in f32 as well, at any number of poses.
#[must_use]
pub fn pose_walk(n: usize, seed: u64) -> Vec<([f64; 4], [f64; 3])> {
    let mut rng = SplitMix64::new(seed);
    let mut q = [1.0, 0.0, 0.0, 0.0];
    let mut p = [0.0; 3];
    // Low-pass filtered noise: spin rate, speed, and the two turning rates (body frame).
    let (mut spin, mut speed, mut turn) = (0.2, 0.035, [0.0, 0.0]);
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push((q, p));
        spin = (0.9 * spin + 0.1 * rng.uniform(0.1, 0.35)).clamp(0.15, 0.3);
        speed = (0.9 * speed + 0.1 * rng.uniform(0.01, 0.06)).clamp(0.02, 0.05);
        for t in &mut turn {
            *t = 0.9 * *t + 0.1 * rng.uniform(-0.03, 0.03);
        }
        // Steer the heading towards the origin when outside the unit ball.
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let mut steer = [0.0, 0.0];
        if r > 1.0 {
            let conj = [q[0], -q[1], -q[2], -q[3]];
            let g = qrot(conj, [-p[0] / r, -p[1] / r, -p[2] / r]); // to the origin, body frame
            let k = 0.08 * (r - 1.0).min(1.0);
            steer = [-k * g[2], k * g[1]]; // rotation about x × g turns x towards g
        }
        let w = [spin, turn[0] + steer[0], turn[1] + steer[1]];
        let angle = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        let (s, c) = (0.5 * angle).sin_cos();
        let step = [c, w[0] / angle * s, w[1] / angle * s, w[2] / angle * s];
        // T_{k+1} = T_k S: the step in the body frame, travel along the body x axis.
        let dp = qrot(q, [speed, 0.0, 0.0]);
        p = [p[0] + dp[0], p[1] + dp[1], p[2] + dp[2]];
        q = qmul(q, step);
        let nq = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        q = q.map(|x| x / nq);
    }
    out
}

/// The poses of [`pose_walk`] as [`Displacement`]s in `T` (f32 poses are rounded from the
/// f64 walk, so both precisions see the same motion).
#[must_use]
pub fn poses<T: Real>(n: usize, seed: u64) -> Vec<Displacement<T>> {
    pose_walk(n, seed)
        .into_iter()
        .map(|(q, p)| {
            let q = Quaternion::new(
                T::from_f64(q[0]),
                T::from_f64(q[1]),
                T::from_f64(q[2]),
                T::from_f64(q[3]),
            );
            Displacement::from_rotation_translation(q, p.map(T::from_f64))
                .expect("the walk has unit quaternions and finite translations")
        })
        .collect()
}

/// The poses of [`pose_walk`] as nalgebra unit dual quaternions (f64).
#[must_use]
pub fn dual_quaternions(n: usize, seed: u64) -> Vec<UnitDualQuaternion<f64>> {
    isometries(n, seed)
        .iter()
        .map(UnitDualQuaternion::from_isometry)
        .collect()
}

/// The poses of [`pose_walk`] as nalgebra isometries (f64).
#[must_use]
pub fn isometries(n: usize, seed: u64) -> Vec<Isometry3<f64>> {
    pose_walk(n, seed)
        .into_iter()
        .map(|(q, p)| {
            let r =
                UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
            Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), r)
        })
        .collect()
}

/// The default (cubic) motion through `n` poses of the walk at the parameters `0, 1, …, n - 1`.
///
/// # Panics
/// If the motion cannot be built (it can for the shipped seed).
#[must_use]
pub fn cubic_motion<T: Real>(n: usize) -> MotionSpline<T> {
    let poses = poses::<T>(n, SEED);
    MotionSpline::new(&poses, None, &MotionOptions::default()).expect("motion builds")
}

/// The floor of the cubic construction: a cubic in `R^8` by Horner in a local parameter, then
/// eq. (7), stored. `coeffs[k]` is the coefficient of `u^k`, `u = (t - start) * inv_span`.
pub fn cubic_floor_loop(
    coeffs: &[[f64; 8]; 4],
    start: f64,
    inv_span: f64,
    ts: &[f64],
    out: &mut [[[f64; 4]; 4]],
) {
    for (t, o) in ts.iter().zip(out.iter_mut()) {
        let u = (*t - start) * inv_span;
        let mut a = coeffs[3];
        for k in (0..3).rev() {
            for i in 0..8 {
                a[i] = a[i] * u + coeffs[k][i];
            }
        }
        *o = study_to_matrix(&a);
    }
}

/// Power-basis coefficients of the first cubic of a cubic motion (real data for
/// [`cubic_floor_loop`]), over the motion's range like [`floor_coefficients`].
#[must_use]
pub fn cubic_floor_coefficients(m: &MotionSpline<f64>) -> ([[f64; 8]; 4], f64, f64) {
    let b = m.segments()[0].control_points();
    let mut c = [[0.0; 8]; 4];
    for i in 0..8 {
        let (b0, b1, b2, b3) = (b[0][i], b[1][i], b[2][i], b[3][i]);
        c[0][i] = b0;
        c[1][i] = 3.0 * (b1 - b0);
        c[2][i] = 3.0 * (b2 - 2.0 * b1 + b0);
        c[3][i] = b3 - 3.0 * b2 + 3.0 * b1 - b0;
    }
    let (lo, hi) = m.parameter_range();
    (c, lo, 1.0 / (hi - lo))
}

/// The C¹ motion of the paper's Algorithm 1 through `n` poses of the walk at the parameters
/// `0, 1, …, n - 1`.
///
/// # Panics
/// If the motion cannot be built (it can for the shipped seed).
#[must_use]
pub fn motion<T: Real>(n: usize) -> MotionSpline<T> {
    let poses = poses::<T>(n, SEED);
    MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).expect("motion builds")
}

/// `count` parameters in `[lo, hi]`: evenly spaced (`sorted`) or the same values in a
/// reproducible random order.
#[must_use]
pub fn parameters<T: Real>(lo: T, hi: T, count: usize, sorted: bool) -> Vec<T> {
    let (a, b) = (lo.to_f64(), hi.to_f64());
    let mut ts: Vec<T> = (0..count)
        .map(|k| T::from_f64(a + (b - a) * k as f64 / (count.max(2) - 1) as f64))
        .collect();
    if !sorted {
        // Fisher–Yates with the benchmark generator.
        let mut rng = SplitMix64::new(SEED ^ 0xA5A5);
        for i in (1..ts.len()).rev() {
            let j = (rng.next_u64() % (i as u64 + 1)) as usize;
            ts.swap(i, j);
        }
    }
    ts
}

/// The parameters of a motion over its whole range.
#[must_use]
pub fn motion_parameters<T: Real>(m: &impl MotionCurve<T>, count: usize, sorted: bool) -> Vec<T> {
    let (lo, hi) = m.parameter_range();
    parameters(lo, hi, count, sorted)
}

/// The arithmetic floor of issue 5: a degree-4 polynomial in `R^8`, evaluated by Horner in
/// a local parameter, then the 8 Study coordinates to a 4x4 matrix (eq. (7), one division),
/// stored to `out`. No segment lookup, no branch, no check: what the evaluation cannot beat.
///
/// `coeffs[k]` is the coefficient of `u^k`, `u = (t - start) * inv_span`.
pub fn floor_loop(
    coeffs: &[[f64; 8]; 5],
    start: f64,
    inv_span: f64,
    ts: &[f64],
    out: &mut [[[f64; 4]; 4]],
) {
    for (t, o) in ts.iter().zip(out.iter_mut()) {
        let u = (*t - start) * inv_span;
        let mut a = coeffs[4];
        for k in (0..4).rev() {
            for i in 0..8 {
                a[i] = a[i] * u + coeffs[k][i];
            }
        }
        *o = study_to_matrix(&a);
    }
}

/// Eq. (7) without checks: the plain conversion of the floor loop.
#[inline(always)]
#[must_use]
pub fn study_to_matrix(c: &[f64; 8]) -> [[f64; 4]; 4] {
    let [a0, a1, a2, a3, a4, a5, a6, a7] = *c;
    let s = 1.0 / (a0 * a0 + a1 * a1 + a2 * a2 + a3 * a3);
    let t = s + s;
    [
        [
            (a0 * a0 + a1 * a1 - a2 * a2 - a3 * a3) * s,
            t * (a1 * a2 + a0 * a3),
            t * (a3 * a1 - a0 * a2),
            t * (a2 * a7 - a3 * a6 - a0 * a5 + a1 * a4),
        ],
        [
            t * (a1 * a2 - a0 * a3),
            (a0 * a0 - a1 * a1 + a2 * a2 - a3 * a3) * s,
            t * (a2 * a3 + a0 * a1),
            t * (a3 * a5 - a1 * a7 - a0 * a6 + a2 * a4),
        ],
        [
            t * (a3 * a1 + a0 * a2),
            t * (a2 * a3 - a0 * a1),
            (a0 * a0 - a1 * a1 - a2 * a2 + a3 * a3) * s,
            t * (a1 * a6 - a2 * a5 - a0 * a7 + a3 * a4),
        ],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// Power-basis coefficients (in the segment's local parameter) of the first piece of the
/// motion: real data for the floor loop.
#[must_use]
pub fn floor_coefficients(m: &MotionSpline<f64>) -> ([[f64; 8]; 5], f64, f64) {
    let piece = &m.segments()[0].pieces()[0];
    let bz = piece.bezier_points();
    // Σ C(4,i) (1-u)^{4-i} u^i b_i in powers of u.
    let mut c = [[0.0; 8]; 5];
    for i in 0..8 {
        let (b0, b1, b2, b3, b4) = (bz[0][i], bz[1][i], bz[2][i], bz[3][i], bz[4][i]);
        c[0][i] = b0;
        c[1][i] = 4.0 * (b1 - b0);
        c[2][i] = 6.0 * (b2 - 2.0 * b1 + b0);
        c[3][i] = 4.0 * (b3 - 3.0 * b2 + 3.0 * b1 - b0);
        c[4][i] = b4 - 4.0 * b3 + 6.0 * b2 - 4.0 * b1 + b0;
    }
    // The floor is timed over the same parameter values as the motion, mapped onto [0, 1].
    let (lo, hi) = m.parameter_range();
    (c, lo, 1.0 / (hi - lo))
}

/// Piecewise ScLERP through the dual quaternions `dq` at knots `0, 1, …`: nalgebra's
/// `UnitDualQuaternion::sclerp` plus `to_homogeneous`, stored to `out`.
pub fn sclerp_into(dq: &[UnitDualQuaternion<f64>], ts: &[f64], out: &mut [Matrix4<f64>]) {
    let last = dq.len().saturating_sub(2);
    for (t, o) in ts.iter().zip(out.iter_mut()) {
        let i = (t.max(0.0) as usize).min(last);
        let s = *t - i as f64;
        *o = dq[i].sclerp(&dq[i + 1], s).to_homogeneous();
    }
}

/// Piecewise `Isometry3::lerp_slerp` through `iso` at knots `0, 1, …`, plus
/// `to_homogeneous`, stored to `out`.
pub fn lerp_slerp_into(iso: &[Isometry3<f64>], ts: &[f64], out: &mut [Matrix4<f64>]) {
    let last = iso.len().saturating_sub(2);
    for (t, o) in ts.iter().zip(out.iter_mut()) {
        let i = (t.max(0.0) as usize).min(last);
        let s = *t - i as f64;
        *o = iso[i].lerp_slerp(&iso[i + 1], s).to_homogeneous();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_walk_stays_bounded() {
        let far = pose_walk(100_001, SEED)
            .iter()
            .map(|(_, p)| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
            .fold(0.0, f64::max);
        assert!(far < 6.0, "{far}");
    }

    #[test]
    fn the_benchmarked_motions_build() {
        for n in [1_001, 100_001] {
            assert_eq!(motion::<f64>(n).segments().len(), (n - 1) / 2);
            assert_eq!(motion::<f32>(n).segments().len(), (n - 1) / 2);
        }
    }

    #[test]
    fn the_floor_evaluates_the_first_piece() {
        let m = motion::<f64>(1_001);
        let (c, start, inv) = floor_coefficients(&m);
        let piece = &m.segments()[0].pieces()[0];
        let (a, b) = piece.interval();
        // The floor's local parameter over the motion's range covers the piece's [0, 1].
        let ts = [start, start + 0.5 / inv, start + 1.0 / inv];
        let mut out = [[[0.0; 4]; 4]; 3];
        floor_loop(&c, start, inv, &ts, &mut out);
        for (k, u) in [0.0, 0.5, 1.0].iter().enumerate() {
            let want = m.segments()[0].matrix(a + (b - a) * u).unwrap();
            for i in 0..3 {
                for j in 0..4 {
                    assert!((out[k][i][j] - want[i][j]).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn sclerp_passes_through_the_poses() {
        let dq = dual_quaternions(11, SEED);
        let iso = isometries(11, SEED);
        let mut a = [Matrix4::zeros(); 2];
        let mut b = [Matrix4::zeros(); 2];
        sclerp_into(&dq, &[3.0, 10.0], &mut a);
        lerp_slerp_into(&iso, &[3.0, 10.0], &mut b);
        for (k, i) in [3usize, 10].iter().enumerate() {
            let want = iso[*i].to_homogeneous();
            assert!((a[k] - want).norm() < 1e-12 && (b[k] - want).norm() < 1e-12);
        }
    }
}
