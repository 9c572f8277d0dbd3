//! How good a built motion is: closeness to the exceptional 3-space `G^u` and the largest
//! speed relative to the chord, so that a bad motion is seen before it is run.
//!
//! Near-degenerate data (conditions (17) barely met) give curves that pass close to `G^u`,
//! where the translation of the motion grows without bound: the motion swings far away
//! between the poses. Both figures below detect that.

use crate::algebra::kernel::{clear_of_gu, matrix_of, translation_part};
use crate::geometry::quartic::BINOM4;
use crate::{Biquaternion, Error, Real, Result, Segment};

/// The quality of one segment (or, aggregated, of a motion).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Quality<T> {
    /// The smallest `|p(t)| / |c(t)|` (primal part over the whole Study point, both
    /// Euclidean norms) along the segment, divided by the smallest value at its three knots:
    /// about 1 for a well-behaved motion, tending to 0 as the curve approaches `G^u`.
    pub exceptional_margin: T,
    /// The largest speed along each knot interval times the interval's length, divided by
    /// the chord between its end poses; speed and chord combine the rotation (radians) and
    /// the translation of the moving origin divided by the length scale `L`. About 1 to 2
    /// for a well-behaved motion; large when the motion swings away between the poses.
    pub speed_ratio: T,
    /// The parameter at which `speed_ratio` is reached.
    pub worst_parameter: T,
}

/// The default limit of [`crate::MotionOptions::max_speed_ratio`]: 25. Well-behaved
/// segments measure 1 to 4 (a constant screw: 1.5); segments that loop measure 100 and more.
pub const DEFAULT_MAX_SPEED_RATIO: f64 = 25.0;

/// Samples per knot interval of the quality check in [`crate::build_motion`].
const QUALITY_SAMPLES: usize = 16;

/// The quality check of [`crate::MotionOptions::max_speed_ratio`] on one segment: `Err(None)` if the
/// curve meets `G^u`, `Err(Some(ratio))` if its speed ratio exceeds `limit` (or is NaN).
pub(crate) fn gate<T: Real>(
    segment: &Segment<T>,
    limit: T,
    length: T,
) -> core::result::Result<(), Option<T>> {
    // A bound settles most well-behaved segments without sampling (the same verdict).
    if segment.speed_ratio_within(limit, length) {
        return Ok(());
    }
    let q = segment.quality(QUALITY_SAMPLES, length).map_err(|_| None)?;
    if q.speed_ratio <= limit {
        Ok(())
    } else {
        Err(Some(q.speed_ratio))
    }
}

impl<T: Real> Segment<T> {
    /// The [`Quality`] of this segment from `samples + 1` evenly spaced samples per knot
    /// interval, both ends included (`samples` at least 2),
    /// with the length scale `length` (> 0) weighing translation against rotation.
    ///
    /// # Errors
    /// [`Error::CurveMeetsExceptionalSpace`] (with `segment: 0`) if a sample lies on `G^u`.
    pub fn quality(&self, samples: usize, length: T) -> Result<Quality<T>> {
        let samples = samples.max(2);
        let k = self.knots;
        let len = if length > T::ZERO { length } else { T::ONE };
        let inv_len2 = T::ONE / (len * len);
        let on_gu = Error::CurveMeetsExceptionalSpace { segment: 0 };
        // The margin to G^u is `|p| / (|p| + |d|) = 1 / (1 + sqrt(|d|² / |p|²))`, decreasing
        // in the "skew" `|d|² / |p|²`: the samples only track the largest skew.
        let mut knot_skew = T::ZERO;
        let mut skew = T::ZERO;
        let mut q = Quality {
            exceptional_margin: T::ONE,
            speed_ratio: T::ZERO,
            worst_parameter: k[0],
        };
        let floor = T::EPSILON * T::from_f64(1e3);
        let inv_n = T::ONE / T::from_usize(samples);
        // Each knot interval is one Bézier piece; in its local parameter `s ∈ [0, 1]` the
        // speed times the interval's length is the speed in `s`.
        for piece in &self.pieces {
            let (ca, cb) = (piece.weighted[0], piece.weighted[4]);
            let (ma, mb) = (
                matrix_of(&ca).map_err(|_| on_gu)?,
                matrix_of(&cb).map_err(|_| on_gu)?,
            );
            knot_skew = knot_skew.max(skew_of(&ca)).max(skew_of(&cb));
            let chord = chord(&ma, &mb, len).max(floor);
            let [p0, p1, p2, p3, p4] = power_basis(&piece.weighted);
            let four = T::from_f64(4.0);
            let three = T::from_f64(3.0);
            let (d3, d2, d1) = (
                p4.map(|v| v * four),
                p3.map(|v| v * three),
                p2.map(|v| v * T::TWO),
            );
            // The fastest sample of the interval, by its squared speed.
            let (mut fastest, mut at) = (T::ZERO, T::ZERO);
            for j in 0..=samples {
                let s = T::from_usize(j) * inv_n;
                let (mut c, mut dc) = (p4, d3);
                for i in 0..8 {
                    c[i] = (((c[i] * s + p3[i]) * s + p2[i]) * s + p1[i]) * s + p0[i];
                    dc[i] = ((dc[i] * s + d2[i]) * s + d1[i]) * s + p1[i];
                }
                let (s2, sk) = squared_speed(&c, &dc, inv_len2).ok_or(on_gu)?;
                skew = skew.max(sk);
                if s2 > fastest {
                    (fastest, at) = (s2, s);
                }
            }
            let r = fastest.sqrt() / chord;
            if r > q.speed_ratio {
                q.speed_ratio = r;
                q.worst_parameter = piece.start + (piece.end - piece.start) * at;
            }
        }
        let margin = |s: T| T::ONE / (T::ONE + s.sqrt());
        q.exceptional_margin = (margin(skew) / margin(knot_skew)).min(T::ONE);
        Ok(q)
    }
}

impl<T: Real> Segment<T> {
    /// `true` if a bound shows that every piece's speed ratio is at most `limit`, so that
    /// [`Segment::quality`] would find it so too without sampling; `false` if the bound is
    /// not that low (the check must sample) or cannot be formed.
    ///
    /// In a piece's local parameter `s` the curve is `c(s) = Σ B_i(s) b_i` (Bernstein, degree
    /// 4) and its derivative `Σ B_j(s) 4 Δb_j` (degree 3). The numerators of the body twist,
    /// `ċ c̄ = Σ_{i,j} B_j B_i 4 Δb_j b̄_i`, are polynomials of degree 7 whose Bernstein
    /// coefficients bound them (convex hull): `|vec(ṗ p̄)| ≤ W_p`, `|vec(ṗ d̄ + ḋ p̄)| ≤ W_d`.
    /// With `|p(s)| ≥ m`, where `m = min_i b_i·u > 0` for a unit `u` (all control points'
    /// primal parts lie beyond the plane `x·u = m`), the squared speed
    /// `4 (|vec(ṗ p̄)|² + |vec(ṗ d̄ + ḋ p̄)|² / L²) / |p|⁴` is at most
    /// `4 (W_p² + W_d² / L²) / m⁴`. Accepted with a margin of 5/4 for rounding, and only far
    /// from `G^u` (where no sample can fail).
    pub(crate) fn speed_ratio_within(&self, limit: T, length: T) -> bool {
        let len = if length > T::ZERO { length } else { T::ONE };
        let floor = T::EPSILON * T::from_f64(1e3);
        let sq4 = |v: [T; 4]| v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
        let sq3 = |v: [T; 3]| v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        self.pieces.iter().all(|piece| {
            let w = &piece.weighted;
            let b = piece.bezier_points().map(Biquaternion::from_array);
            // The lower bound m of |p(s)|.
            let mut u = b[0].primal;
            for bi in &b[1..] {
                u = u + bi.primal;
            }
            let nu = u.norm();
            if !(nu > T::ZERO && nu.is_finite()) {
                return false;
            }
            let u = u.scale(T::ONE / nu);
            let m = b
                .iter()
                .fold(T::from_f64(f64::INFINITY), |m, bi| m.min(bi.primal.dot(u)));
            let big = b.iter().fold(T::ZERO, |x, bi| {
                x.max(sq4(bi.primal.to_array()) + sq4(bi.dual.to_array()))
            });
            // Far from G^u (matrix_of succeeds at every s, the knots included).
            let m2 = m * m;
            if !(m > T::ZERO
                && clear_of_gu(m2, T::from_f64(4.0) * big)
                && m2 > T::MIN_POSITIVE / T::EPSILON)
            {
                return false;
            }
            // The vector parts of b_k b̄_i: antisymmetric in (i, k) and 0 for i = k (the
            // scalar parts are dropped), so ten products give all of them.
            let mut pair = [[[T::ZERO; 6]; 5]; 5];
            for i in 0..5 {
                for k in i + 1..5 {
                    let y = b[k] * b[i].conjugate();
                    let (vp, vd) = (y.primal.vector(), y.dual.vector());
                    let v = [vp[0], vp[1], vp[2], vd[0], vd[1], vd[2]];
                    pair[i][k] = v;
                    pair[k][i] = v.map(|x| -x);
                }
            }
            // The Bernstein coefficients of 4 Σ B_j B_i Δb_j b̄_i (degree 7): Δb_j b̄_i has
            // the vector parts pair[i][j + 1] - pair[i][j].
            let mut wv = [[T::ZERO; 6]; 8];
            for j in 0..4 {
                for i in 0..5 {
                    let f = T::from_f64(4.0 * BINOM4[i] * BINOM3[j] / BINOM7[i + j]);
                    for k in 0..6 {
                        wv[i + j][k] += f * (pair[i][j + 1][k] - pair[i][j][k]);
                    }
                }
            }
            let wp = wv.map(|v| [v[0], v[1], v[2]]);
            let wd = wv.map(|v| [v[3], v[4], v[5]]);
            let wp2 = wp.iter().fold(T::ZERO, |x, v| x.max(sq3(*v)));
            let wd2 = wd.iter().fold(T::ZERO, |x, v| x.max(sq3(*v)));
            let speed = T::TWO * (wp2 + wd2 / (len * len)).sqrt() / m2;
            let bound = speed / chord_at_least(&w[0], &w[4], len).max(floor);
            bound.is_finite() && bound * T::from_f64(1.25) <= limit
        })
    }
}

/// A lower bound of [`chord`] between the poses of two Study points (with `|p| > 0`): the
/// rotation angle `θ ≥ 4 sin(θ/4) = 2 |q̂_a - q̂_b|` for the unit primal parts, signs aligned,
/// and the distance of the positions of eq. (7).
fn chord_at_least<T: Real>(a: &[T; 8], b: &[T; 8], len: T) -> T {
    let pa = a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3];
    let pb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3];
    let (ia, ib) = (T::ONE / pa.sqrt(), T::ONE / pb.sqrt());
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    let ib = if dot < T::ZERO { -ib } else { ib };
    let mut dq = T::ZERO;
    for k in 0..4 {
        let d = a[k] * ia - b[k] * ib;
        dq += d * d;
    }
    let theta = T::TWO * dq.sqrt();
    let (ta, tb) = (
        translation_part(a, T::TWO / pa),
        translation_part(b, T::TWO / pb),
    );
    let d = [ta[0] - tb[0], ta[1] - tb[1], ta[2] - tb[2]];
    let dist2 = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / (len * len);
    (theta * theta + dist2).sqrt()
}

/// `C(3, j)`.
const BINOM3: [f64; 4] = [1.0, 3.0, 3.0, 1.0];
/// `C(7, k)`.
const BINOM7: [f64; 8] = [1.0, 7.0, 21.0, 35.0, 35.0, 21.0, 7.0, 1.0];

/// The power-basis coefficients `P_k` of a quartic in Bernstein form with weighted control
/// points `w_i = C(4, i) b_i`: `Σ_i w_i (1 - s)^{4-i} s^i = Σ_k P_k s^k`, so that samples cost
/// no division.
fn power_basis<T: Real>(w: &[[T; 8]; 5]) -> [[T; 8]; 5] {
    let (three, four, six) = (T::from_f64(3.0), T::from_f64(4.0), T::from_f64(6.0));
    let mut p = [[T::ZERO; 8]; 5];
    for i in 0..8 {
        let [w0, w1, w2, w3, w4] = [w[0][i], w[1][i], w[2][i], w[3][i], w[4][i]];
        p[0][i] = w0;
        p[1][i] = w1 - four * w0;
        p[2][i] = w2 - three * w1 + six * w0;
        p[3][i] = w3 - T::TWO * w2 + three * w1 - four * w0;
        p[4][i] = w4 - w3 + w2 - w1 + w0;
    }
    p
}

/// `|d|² / |p|²` of a Study point `c = (p, d)`.
fn skew_of<T: Real>(c: &[T; 8]) -> T {
    let pp = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3];
    let dd = c[4] * c[4] + c[5] * c[5] + c[6] * c[6] + c[7] * c[7];
    dd / pp
}

/// The squared speed `|ω|² + |ȯ|² / L²` (angular velocity and velocity of the moving origin,
/// `inv_len2 = 1 / L²`) of the motion `c(t)` with derivative `dc`, and the skew
/// `|d|² / |p|²`; `None` on `G^u` or if the speed overflows.
///
/// Both speeds are those of the body twist `2 ċ c̄ / |p|² = ω_b + v_b e` (the vector parts;
/// `c ↦ k(t) c` only adds a real multiple of 1 to `ċ c̄`), whose norms equal the spatial
/// angular speed and the speed of the moving origin: three quaternion products, no square
/// root and no pose.
#[inline(always)]
fn squared_speed<T: Real>(c: &[T; 8], dc: &[T; 8], inv_len2: T) -> Option<(T, T)> {
    let a = Biquaternion::from_array(*c);
    let da = Biquaternion::from_array(*dc);
    let pp = a.primal.norm_squared();
    let dd = a.dual.norm_squared();
    if !clear_of_gu(pp, dd) {
        return None;
    }
    let y = da * a.conjugate();
    let sq = |v: [T; 3]| v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let ip = T::ONE / pp;
    let s2 =
        T::from_f64(4.0) * ip * (ip * sq(y.primal.vector()) + ip * sq(y.dual.vector()) * inv_len2);
    if s2.is_finite() {
        Some((s2, dd * ip))
    } else {
        None
    }
}

/// `sqrt(θ² + (|Δp| / L)²)` between two pose matrices.
fn chord<T: Real>(a: &[[T; 4]; 4], b: &[[T; 4]; 4], len: T) -> T {
    // cos θ = (tr(Aᵀ B) - 1) / 2, sin θ from the skew part: θ = atan2(|skew|, cos).
    let mut tr = T::ZERO;
    let mut m = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j];
        }
        tr += m[i][i];
    }
    let s = [m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]];
    let sin2 = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    let theta = sin2.atan2(tr - T::ONE);
    let d = [a[0][3] - b[0][3], a[1][3] - b[1][3], a[2][3] - b[2][3]];
    let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / len;
    (theta * theta + dist * dist).sqrt()
}

/// The worst [`Quality`] over all segments of a motion (smallest margin, largest ratio).
///
/// # Errors
/// [`Error::CurveMeetsExceptionalSpace`] naming the segment.
pub fn motion_quality<T: Real>(
    segments: &[Segment<T>],
    samples: usize,
    length: T,
) -> Result<Quality<T>> {
    let mut worst = Quality {
        exceptional_margin: T::ONE,
        speed_ratio: T::ZERO,
        worst_parameter: segments.first().map_or(T::ZERO, |s| s.knots[0]),
    };
    for (i, s) in segments.iter().enumerate() {
        let q = s
            .quality(samples, length)
            .map_err(|_| Error::CurveMeetsExceptionalSpace { segment: i })?;
        worst.exceptional_margin = worst.exceptional_margin.min(q.exceptional_margin);
        if q.speed_ratio > worst.speed_ratio {
            worst.speed_ratio = q.speed_ratio;
            worst.worst_parameter = q.worst_parameter;
        }
    }
    Ok(worst)
}
#[cfg(test)]
mod tests {
    use crate::{Displacement, ImageChoice, MotionCurve, MotionOptions, MotionSpline};
    use alloc::vec::Vec;

    /// The rifled path (5 cm and 0.25 rad per step, a slowly turning axis), then every
    /// `wild`-th pose turned by a random large rotation (loops, near-`G^u` passes).
    fn poses(n: usize, seed: u64, wild: usize) -> Vec<Displacement<f64>> {
        let mut state = seed;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut pose = Displacement::identity();
        (0..n)
            .map(|i| {
                let s = i as f64;
                let current = pose;
                let step = [1.0, 0.1 * s.sin(), 0.1 * s.cos()];
                pose = pose * Displacement::from_axis_angle(step, 0.25, [0.05, 0.0, 0.0]).unwrap();
                if wild > 0 && i % wild == 0 {
                    let axis = [next(), next(), next()];
                    current
                        * Displacement::from_axis_angle(
                            axis,
                            3.0 * next(),
                            [0.1 * next(), 0.0, 0.0],
                        )
                        .unwrap()
                } else {
                    current
                }
            })
            .collect()
    }

    /// For every segment of motions through `poses(21, seed, wild)` in `T` and every limit:
    /// if the bound passes, 512 samples per interval stay within the limit. Returns how many
    /// (segment, limit) pairs were checked and how many the bound passed.
    fn bound_holds<T: crate::Real>() -> (usize, usize) {
        let options = MotionOptions {
            image: ImageChoice::Study,
            max_speed_ratio: None,
            ..MotionOptions::default()
        };
        let (mut checked, mut passed) = (0, 0);
        for seed in 0..40 {
            for wild in [0, 2, 3, 5] {
                let data: Vec<Displacement<T>> = poses(21, seed, wild)
                    .iter()
                    .map(|p| Displacement::from_matrix(&p.to_matrix().map(|r| r.map(T::from_f64))))
                    .collect::<crate::Result<_>>()
                    .unwrap();
                let Ok(m) = MotionSpline::new(&data, None, &options) else {
                    continue;
                };
                let l = m.length_scale();
                for s in m.segments() {
                    // Densely sampled: the bound must hold for the curve, not only the samples.
                    let Ok(q) = s.quality(512, l) else { continue };
                    for limit in [1.5, 2.0, 3.0, 5.0, 25.0, 100.0, 1e4] {
                        checked += 1;
                        if s.speed_ratio_within(T::from_f64(limit), l) {
                            passed += 1;
                            let r = q.speed_ratio.to_f64();
                            assert!(r <= limit, "{r} > {limit}");
                        }
                    }
                }
            }
        }
        (checked, passed)
    }

    #[test]
    fn the_bound_never_passes_a_segment_that_sampling_rejects() {
        for (checked, passed) in [bound_holds::<f64>(), bound_holds::<f32>()] {
            assert!(
                checked > 1000 && passed > 100,
                "{checked} checked, {passed} passed"
            );
        }
    }

    #[test]
    fn the_bound_settles_well_behaved_motions() {
        // What makes the default check cheap: smooth data need no samples.
        let m = MotionSpline::new(&poses(101, 0, 0), None, &MotionOptions::default()).unwrap();
        let l = m.length_scale();
        assert!(m.segments().iter().all(|s| s.speed_ratio_within(25.0, l)));
    }
}
