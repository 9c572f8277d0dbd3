//! The eq. (7) kernel: the pose, the twist and the clearance from `G^u` of a homogeneous Study
//! point, as every evaluation uses them (matrices, batches, quality checks).
//!
//! Eq. (7) applied to any point `a = p + d e` of `P^7` with `p ≠ 0` gives the pose of the
//! point of `M6` where the line through `a` and the point `(0, p)` of `G^u` meets `M6` again
//! (ERRATA section 4): its translation uses only the vector part of `d p̄`. So the kernel
//! serves curves on `M6` (Algorithm 1) and curves of the image space (the cubic construction)
//! alike.

use crate::{Biquaternion, Displacement, Error, Real, Result, Twist};

/// The pose matrix of a homogeneous Study point (eq. (7)), without the checks of
/// [`Biquaternion::to_displacement`] beyond `G^u`.
#[inline]
pub(crate) fn matrix_of<T: Real>(c: &[T; 8]) -> Result<[[T; 4]; 4]> {
    let mut m = [[T::ZERO; 4]; 4];
    matrix_into(c, &mut m)?;
    Ok(m)
}

/// [`matrix_of`] into the caller's matrix (the batch path: no temporary, no copy). On error
/// `out` is left unchanged.
#[inline(always)]
pub(crate) fn matrix_into<T: Real>(c: &[T; 8], out: &mut [[T; 4]; 4]) -> Result<()> {
    let [a0, a1, a2, a3, a4, a5, a6, a7] = *c;
    let m00 = a0 * a0 + a1 * a1 + a2 * a2 + a3 * a3;
    let dd = a4 * a4 + a5 * a5 + a6 * a6 + a7 * a7;
    // This also rejects an infinite or NaN `m00` (`∞ > ∞` and comparisons with NaN are
    // false; `m00, dd ≥ 0`), so `m00` needs no separate finiteness test.
    if !clear_of_gu(m00, dd) {
        return Err(Error::OnExceptionalSpace);
    }
    // Segment coefficients are normalised to magnitude 1; a point whose squares are not
    // normal numbers (with a margin of 1/ε) has cancelled away and has no pose.
    if !(m00 > T::MIN_POSITIVE / T::EPSILON) {
        return Err(Error::CurveVanishes);
    }
    let s = T::ONE / m00;
    let p = translation_part(c, s + s);
    let r = rotation_part(&[a0, a1, a2, a3], s);
    let (o, z) = (T::ONE, T::ZERO);
    // eq. (7) with m31 corrected, divided by m00 and rearranged to [[R, p], [0, 1]].
    *out = [
        [r[0][0], r[0][1], r[0][2], p[0]],
        [r[1][0], r[1][1], r[1][2], p[1]],
        [r[2][0], r[2][1], r[2][2], p[2]],
        [z, z, z, o],
    ];
    Ok(())
}

/// The rotation `R` of eq. (7) (with m31 corrected) from the primal part `p = (a0, a1, a2, a3)`
/// of a Study point and `s = 1 / |p|²`.
#[inline(always)]
pub(crate) fn rotation_part<T: Real>(p: &[T; 4], s: T) -> [[T; 3]; 3] {
    let [a0, a1, a2, a3] = *p;
    let t = s + s;
    [
        [
            (a0 * a0 + a1 * a1 - a2 * a2 - a3 * a3) * s,
            t * (a1 * a2 + a0 * a3),
            t * (a3 * a1 - a0 * a2),
        ],
        [
            t * (a1 * a2 - a0 * a3),
            (a0 * a0 - a1 * a1 + a2 * a2 - a3 * a3) * s,
            t * (a2 * a3 + a0 * a1),
        ],
        [
            t * (a3 * a1 + a0 * a2),
            t * (a2 * a3 - a0 * a1),
            (a0 * a0 - a1 * a1 - a2 * a2 + a3 * a3) * s,
        ],
    ]
}

/// `true` if a Study point with `|p|² = pp`, `|d|² = dd` is clearly off `G^u` (`p = 0`):
/// `|p| > 64 ε |c|`. False for NaN and infinite `pp`.
#[inline(always)]
pub(crate) fn clear_of_gu<T: Real>(pp: T, dd: T) -> bool {
    let tiny = T::EPSILON * T::from_f64(64.0);
    pp > tiny * tiny * (pp + dd)
}

/// The translation column `(m10, m20, m30) / m00` of eq. (7), given `two_over_m00 = 2/m00`.
#[inline(always)]
pub(crate) fn translation_part<T: Real>(c: &[T; 8], two_over_m00: T) -> [T; 3] {
    let [a0, a1, a2, a3, a4, a5, a6, a7] = *c;
    let t = two_over_m00;
    // Each entry as (a_i a4 - a0 a_{i+4}) + (cross term), the terms paired. (The unpaired
    // sum was miscompiled in one release build by rustc 1.95's SLP vectoriser: BENCHMARKS.md,
    // branch repro/slp-miscompile; tests/batch.rs in release catches it.)
    [
        t * ((a1 * a4 - a0 * a5) + (a2 * a7 - a3 * a6)),
        t * ((a2 * a4 - a0 * a6) + (a3 * a5 - a1 * a7)),
        t * ((a3 * a4 - a0 * a7) + (a1 * a6 - a2 * a5)),
    ]
}

/// The spatial twist of the motion `t ↦ eq. (7)(c(t))` for a curve `c` of `P^7` with
/// derivative `dc` (any scale, on `M6` or not).
///
/// On `M6` it is `vec(2 c̄' c) / |p|²` (ERRATA section 2). Off `M6` the pose is that of the
/// projection `π(c) = (p, d - μ p)`, `μ = p·d / |p|²` ([`project_onto_quadric`]); putting
/// `π(c)` and its derivative into the same formula adds `-2 μ ω` to the linear part (the terms
/// with `μ'` are real and drop out of the vector part). On `M6`, `μ = 0`.
pub(crate) fn spatial_twist<T: Real>(c: &[T; 8], dc: &[T; 8]) -> Result<Twist<T>> {
    let a = Biquaternion::from_array(*c);
    let da = Biquaternion::from_array(*dc);
    let n = a.primal.norm_squared();
    if !clear_of_gu(n, a.dual.norm_squared()) {
        return Err(Error::OnExceptionalSpace);
    }
    let x = da.conjugate() * a;
    let s = T::TWO / n;
    let mu2 = T::TWO * a.primal.dot(a.dual) / n;
    let angular = x.primal.vector().map(|v| v * s);
    let dual = x.dual.vector();
    let xi = Twist {
        angular,
        linear: [0, 1, 2].map(|k| dual[k] * s - mu2 * angular[k]),
    };
    if xi.to_array().iter().all(|v| v.is_finite()) {
        Ok(xi)
    } else {
        Err(Error::Overflow)
    }
}

/// `π(c) = c - (p·d / |p|²) (0, p)`: the point of `M6` on the line through `c = p + d e` and
/// the point `(0, p)` of `G^u` (ERRATA section 4), which has the same pose under eq. (7). The
/// identity (up to rounding) for points of `M6`; written `|p|² c - (p·d)(0, p)` divided by
/// `|p|²` so that a point of `M6` keeps its coordinates. `c` is returned unchanged when
/// `p = 0` (on `G^u`, where every evaluation reports the error).
#[inline(always)]
pub(crate) fn project_onto_quadric<T: Real>(c: &[T; 8]) -> [T; 8] {
    let pp = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3];
    let pd = c[0] * c[4] + c[1] * c[5] + c[2] * c[6] + c[3] * c[7];
    if !(pp > T::ZERO) {
        return *c;
    }
    let mu = pd / pp;
    [
        c[0],
        c[1],
        c[2],
        c[3],
        c[4] - mu * c[0],
        c[5] - mu * c[1],
        c[6] - mu * c[2],
        c[7] - mu * c[3],
    ]
}

pub(crate) fn to_body<T: Real>(pose: &Displacement<T>, xi: &Twist<T>) -> Twist<T> {
    // body ω = Rᵀ ω, body v = Rᵀ ṗ with ṗ = v + ω × p.
    let p = pose.translation();
    let w = xi.angular;
    let pdot = [
        xi.linear[0] + w[1] * p[2] - w[2] * p[1],
        xi.linear[1] + w[2] * p[0] - w[0] * p[2],
        xi.linear[2] + w[0] * p[1] - w[1] * p[0],
    ];
    let inv = Displacement::from_parts_unchecked(pose.inverse().rotation(), [T::ZERO; 3]);
    Twist {
        angular: inv.transform_vector(w),
        linear: inv.transform_vector(pdot),
    }
}
