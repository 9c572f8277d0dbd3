//! Choosing the kinematic image: the generators of Example 1 and Theorem 2 (b).
//!
//! Poses that all turn about one common point (spherical motion, `α · SO(3) · β`) have Study
//! points in one generator of `M6`, and so do planar poses (`α · SE(2) · β`); on such data
//! every `<a_i, a_j>` vanishes and Algorithm 1 on `M6` has no result (section 4). They are
//! recognised here, brought to a canonical frame in which they are pure rotations (sphere
//! `S^3`) or planar motions in the xy-plane (cylinder `Z^3`), and mapped back afterwards.

use crate::algebra::displacement::rotation_from_unit_quaternion;
use crate::{Displacement, Error, ImageKind, Quaternion, Real, Result};

/// A canonical frame for data that lie in one generator: `P_i = fixed · T_i · moving` is a
/// rotation about the origin (sphere) or a planar motion of the xy-plane (cylinder).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanonicalFrame<T> {
    /// Which image the data fit.
    pub kind: ImageKind,
    /// `F` in `P_i = F T_i G`.
    pub fixed: Displacement<T>,
    /// `G` in `P_i = F T_i G`.
    pub moving: Displacement<T>,
    /// The largest residual of the fit, relative to the data's length scale (or absolute
    /// for directions).
    pub residual: T,
    /// The pose with the largest residual.
    pub worst_pose: usize,
    /// The unit of length of the canonical frame: canonical translations are divided by
    /// it, so that the construction runs on data of size about 1 (Algorithm 1 is invariant
    /// under similarities, ERRATA E4; the Study point of the scaled pose is `(p, d / scale)`).
    pub scale: T,
}

impl<T: Real> CanonicalFrame<T> {
    /// The canonical pose `F T G` with its translation divided by [`CanonicalFrame::scale`],
    /// projected exactly onto the subgroup (SO(3) or planar SE(2)).
    #[must_use]
    pub fn canonical(&self, t: &Displacement<T>) -> Displacement<T> {
        Canonicalizer::new(*self).apply(t)
    }
}

/// [`CanonicalFrame::canonical`] for many poses: what does not depend on the pose is found
/// once (the reciprocal of the scale; whether the moving frame is unchanged and the fixed
/// frame only translated, as for general data, so that the 3x3 products can be skipped with
/// the same values).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Canonicalizer<T> {
    frame: CanonicalFrame<T>,
    inv_scale: T,
    moving_is_identity: bool,
    fixed_is_translation: bool,
}

impl<T: Real> Canonicalizer<T> {
    pub(crate) fn new(frame: CanonicalFrame<T>) -> Self {
        let id = Displacement::<T>::identity();
        Self {
            frame,
            inv_scale: T::ONE / frame.scale,
            moving_is_identity: frame.moving == id,
            fixed_is_translation: frame.fixed.rotation() == id.rotation(),
        }
    }

    pub(crate) fn apply(&self, t: &Displacement<T>) -> Displacement<T> {
        let f = &self.frame;
        let tg = if self.moving_is_identity {
            *t
        } else {
            *t * f.moving
        };
        let p = if self.fixed_is_translation {
            let (p, q) = (tg.translation(), f.fixed.translation());
            Displacement::from_parts_unchecked(
                tg.rotation(),
                [p[0] + q[0], p[1] + q[1], p[2] + q[2]],
            )
        } else {
            f.fixed * tg
        };
        let inv = self.inv_scale;
        let p = Displacement::from_parts_unchecked(p.rotation(), p.translation().map(|v| v * inv));
        match f.kind {
            ImageKind::Sphere => Displacement::from_parts_unchecked(p.rotation(), [T::ZERO; 3]),
            ImageKind::Cylinder => {
                let r = p.rotation();
                let phi = r[1][0].atan2(r[0][0]);
                let (s, c) = ((phi * T::HALF).sin(), (phi * T::HALF).cos());
                let tr = p.translation();
                Displacement::from_parts_unchecked(
                    rotation_from_unit_quaternion(Quaternion::new(c, T::ZERO, T::ZERO, s)),
                    [tr[0], tr[1], T::ZERO],
                )
            }
            _ => p,
        }
    }
}

/// The length scale of a set of poses: the largest distance of a position from their mean
/// (0 if all positions coincide, also where only the rounding of their mean sets them apart).
#[must_use]
pub fn length_scale<T: Real>(poses: &[Displacement<T>]) -> T {
    largest_distance(poses, &mean_translation(poses))
}

/// The largest distance of a position from `centre`, 0 where it is within rounding (`2^10 ε`)
/// of the largest position's length: positions that coincide away from the origin are apart
/// from their computed mean by its rounding, and a length scale of that size would weigh
/// the rounding of the motion's translation as a speed (a rotation in place about a point
/// other than the origin failed the swing gate as undecided, at a speed ratio of 10^14).
fn largest_distance<T: Real>(poses: &[Displacement<T>], centre: &[T; 3]) -> T {
    let (far, reach) = poses.iter().fold((T::ZERO, T::ZERO), |(m, r), p| {
        let t = p.translation();
        (m.max(dist(&t, centre)), r.max(dist(&t, &[T::ZERO; 3])))
    });
    if far <= T::from_f64(1024.0) * T::EPSILON * reach {
        T::ZERO
    } else {
        far
    }
}

fn mean_translation<T: Real>(poses: &[Displacement<T>]) -> [T; 3] {
    let mut m = [T::ZERO; 3];
    for p in poses {
        let t = p.translation();
        for k in 0..3 {
            m[k] += t[k];
        }
    }
    let inv = T::ONE / T::from_usize(poses.len().max(1));
    m.map(|v| v * inv)
}

fn dist<T: Real>(a: &[T; 3], b: &[T; 3]) -> T {
    ((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]))
        .sqrt()
}

type M3<T> = [[T; 3]; 3];

/// What the fits need of the poses, computed once (two passes).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PoseStatistics<T> {
    /// The mean position `p̄`.
    mean_p: [T; 3],
    /// The [`length_scale`].
    length_scale: T,
    /// The mean rotation matrix `R̄`.
    mean_r: M3<T>,
    /// The spread `A = Σ (R_i - R̄)ᵀ (R_i - R̄)`.
    spread: M3<T>,
}

impl<T: Real> PoseStatistics<T> {
    pub(crate) fn new(poses: &[Displacement<T>]) -> Self {
        let mean_p = mean_translation(poses);
        let (spread, mean_r) = rotation_spread(poses);
        Self {
            mean_p,
            length_scale: largest_distance(poses, &mean_p),
            mean_r,
            spread,
        }
    }
    /// `|R_i - R̄|_F ≤ tol` for all i, in the sum.
    fn same_orientation(&self, tol: T) -> bool {
        let a = &self.spread;
        a[0][0] + a[1][1] + a[2][2] <= tol * tol
    }
    /// The [`length_scale`], or 1 if the positions coincide.
    pub(crate) fn unit_of_length(&self) -> T {
        unit(self.length_scale)
    }
}

/// `A = Σ (R_i - R̄)ᵀ (R_i - R̄)` and `R̄`.
fn rotation_spread<T: Real>(poses: &[Displacement<T>]) -> (M3<T>, M3<T>) {
    let inv = T::ONE / T::from_usize(poses.len().max(1));
    let mut mean = [[T::ZERO; 3]; 3];
    for p in poses {
        let r = p.rotation();
        for i in 0..3 {
            for j in 0..3 {
                mean[i][j] += r[i][j] * inv;
            }
        }
    }
    let mut a = [[T::ZERO; 3]; 3];
    for p in poses {
        let r = p.rotation();
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    a[i][j] += (r[k][i] - mean[k][i]) * (r[k][j] - mean[k][j]);
                }
            }
        }
    }
    (a, mean)
}

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: eigenvalues in
/// increasing order and the eigenvectors as the columns of the returned matrix.
pub(crate) fn symmetric_eigen<T: Real>(mut a: M3<T>) -> ([T; 3], M3<T>) {
    let (o, z) = (T::ONE, T::ZERO);
    let mut v = [[o, z, z], [z, o, z], [z, z, o]];
    for _sweep in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let diag = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if !(off > T::EPSILON * T::EPSILON * diag) {
            break;
        }
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            if a[p][q] == z {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (T::TWO * a[p][q]);
            let sign = if theta >= z { o } else { -o };
            let t = sign / (theta.abs() + (theta * theta + o).sqrt());
            let c = o / (t * t + o).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut idx = [0usize, 1, 2];
    let d = [a[0][0], a[1][1], a[2][2]];
    idx.sort_unstable_by(|&i, &j| {
        d[i].partial_cmp(&d[j])
            .unwrap_or(core::cmp::Ordering::Equal)
    });
    let mut vs = [[z; 3]; 3];
    for (c, &i) in idx.iter().enumerate() {
        for r in 0..3 {
            vs[r][c] = v[r][i];
        }
    }
    ([d[idx[0]], d[idx[1]], d[idx[2]]], vs)
}

fn mat_vec<T: Real>(m: &M3<T>, x: &[T; 3]) -> [T; 3] {
    [
        m[0][0] * x[0] + m[0][1] * x[1] + m[0][2] * x[2],
        m[1][0] * x[0] + m[1][1] * x[1] + m[1][2] * x[2],
        m[2][0] * x[0] + m[2][1] * x[1] + m[2][2] * x[2],
    ]
}

/// `true` if all poses have (nearly) the same orientation: `|R_i - R̄|_F ≤ tol` for all i.
#[must_use]
pub fn all_same_orientation<T: Real>(poses: &[Displacement<T>], tol: T) -> bool {
    PoseStatistics::new(poses).same_orientation(tol)
}

/// Fit a spherical motion: a body point `X` and a space point `Y` with `T_i X = Y` for every
/// pose. Accepted if every `|T_i X - Y| ≤ tol · L` (`L` the [`length_scale`]).
///
/// # Errors
/// [`Error::PureTranslations`] if all orientations coincide; [`Error::ImageMismatch`] naming
/// the worst pose if the poses do not turn about a common point.
pub fn fit_sphere<T: Real>(poses: &[Displacement<T>], tol: T) -> Result<CanonicalFrame<T>> {
    fit_sphere_with(poses, tol, &PoseStatistics::new(poses))
}

/// [`fit_sphere`] with the statistics of `poses`.
pub(crate) fn fit_sphere_with<T: Real>(
    poses: &[Displacement<T>],
    tol: T,
    stats: &PoseStatistics<T>,
) -> Result<CanonicalFrame<T>> {
    if stats.same_orientation(tol) {
        return Err(Error::PureTranslations);
    }
    let (a, mean_r, mean_p) = (stats.spread, stats.mean_r, stats.mean_p);
    // b = -Σ (R_i - R̄)ᵀ (p_i - p̄)
    let mut b = [T::ZERO; 3];
    for p in poses {
        let (r, t) = (p.rotation(), p.translation());
        for j in 0..3 {
            for k in 0..3 {
                b[j] -= (r[k][j] - mean_r[k][j]) * (t[k] - mean_p[k]);
            }
        }
    }
    // Minimal-norm least-squares solution through the eigen-decomposition.
    let (lam, v) = symmetric_eigen(a);
    let big = lam[2];
    let mut x = [T::ZERO; 3];
    for c in 0..3 {
        if lam[c] > big * T::from_f64(1e-10) {
            let col = [v[0][c], v[1][c], v[2][c]];
            let coef = (col[0] * b[0] + col[1] * b[1] + col[2] * b[2]) / lam[c];
            for k in 0..3 {
                x[k] += coef * col[k];
            }
        }
    }
    let mut y = [T::ZERO; 3];
    let inv = T::ONE / T::from_usize(poses.len());
    for p in poses {
        let q = p.transform_point(x);
        for k in 0..3 {
            y[k] += q[k] * inv;
        }
    }
    let scale = stats.length_scale;
    let floor = T::EPSILON * T::from_f64(1e3) * (T::ONE + dist(&mean_p, &[T::ZERO; 3]));
    let (mut worst, mut worst_pose) = (T::ZERO, 0);
    for (i, p) in poses.iter().enumerate() {
        let r = dist(&p.transform_point(x), &y);
        if r > worst {
            worst = r;
            worst_pose = i;
        }
    }
    if !(worst <= tol * scale + floor) {
        return Err(Error::ImageMismatch {
            image: ImageKind::Sphere,
            pose: worst_pose,
        });
    }
    Ok(CanonicalFrame {
        scale: T::ONE,
        kind: ImageKind::Sphere,
        fixed: Displacement::from_translation(y.map(|v| -v)),
        moving: Displacement::from_translation(x),
        residual: if scale > T::ZERO {
            worst / scale
        } else {
            worst
        },
        worst_pose,
    })
}

/// A rotation taking `e_z` to the unit vector `n`.
fn rotation_to<T: Real>(n: [T; 3]) -> Displacement<T> {
    // q = (1 + n_z, -n_y, n_x, 0) normalised rotates e_z to n, unless n = -e_z.
    let q = if n[2] > -T::HALF {
        Quaternion::new(T::ONE + n[2], -n[1], n[0], T::ZERO)
    } else {
        // Through -e_z: first a half-turn about x, then rotate -e_z to n.
        let h = Quaternion::new(T::ZERO, T::ONE, T::ZERO, T::ZERO);
        let m = [-n[0], -n[1], -n[2]];
        let r = Quaternion::new(T::ONE + m[2], -m[1], m[0], T::ZERO);
        let r = r.scale(T::ONE / r.norm());
        // rotate e_z -> -e_z by h, then -e_z -> n by (r applied to -e_z gives -m = n)
        r * h
    };
    let q = q.scale(T::ONE / q.norm());
    Displacement::from_parts_unchecked(rotation_from_unit_quaternion(q), [T::ZERO; 3])
}

/// Fit a planar motion: a body direction `n_b` and a space direction `n_s` with
/// `R_i n_b = n_s`, and a height `h` with `n_s · p_i = h`, for every pose. Accepted if the
/// direction residuals are `≤ tol` and the height residuals `≤ tol · L`.
///
/// # Errors
/// [`Error::PureTranslations`], or [`Error::ImageMismatch`] naming the worst pose.
pub fn fit_plane<T: Real>(poses: &[Displacement<T>], tol: T) -> Result<CanonicalFrame<T>> {
    fit_plane_with(poses, tol, &PoseStatistics::new(poses))
}

/// [`fit_plane`] with the statistics of `poses`.
pub(crate) fn fit_plane_with<T: Real>(
    poses: &[Displacement<T>],
    tol: T,
    stats: &PoseStatistics<T>,
) -> Result<CanonicalFrame<T>> {
    if stats.same_orientation(tol) {
        return Err(Error::PureTranslations);
    }
    let (_, v) = symmetric_eigen(stats.spread);
    let mut nb = [v[0][0], v[1][0], v[2][0]];
    // Deterministic sign: largest component positive.
    let mut k = 0;
    for i in 1..3 {
        if nb[i].abs() > nb[k].abs() {
            k = i;
        }
    }
    if nb[k] < T::ZERO {
        nb = nb.map(|x| -x);
    }
    let ns = mat_vec(&poses[0].rotation(), &nb);
    let mut h = T::ZERO;
    for p in poses {
        let t = p.translation();
        h += (ns[0] * t[0] + ns[1] * t[1] + ns[2] * t[2]) / T::from_usize(poses.len());
    }
    let scale = stats.length_scale;
    let floor = T::EPSILON * T::from_f64(1e3) * (T::ONE + h.abs());
    let (mut worst, mut worst_pose) = (T::ZERO, 0);
    for (i, p) in poses.iter().enumerate() {
        let d = dist(&mat_vec(&p.rotation(), &nb), &ns);
        let t = p.translation();
        let dh = (ns[0] * t[0] + ns[1] * t[1] + ns[2] * t[2] - h).abs();
        let bad_dir = d / tol;
        let bad_h = dh / (tol * scale + floor);
        let bad = bad_dir.max(bad_h);
        if bad > worst {
            worst = bad;
            worst_pose = i;
        }
    }
    if !(worst <= T::ONE) {
        return Err(Error::ImageMismatch {
            image: ImageKind::Cylinder,
            pose: worst_pose,
        });
    }
    let qb = rotation_to(nb);
    let qs = poses[0] * qb; // qs e_z = R_0 n_b = n_s (rotation part of pose 0 times qb)
    let qs = Displacement::from_parts_unchecked(qs.rotation(), [T::ZERO; 3]);
    // F = (Q_sᵀ, -Q_sᵀ h n_s): P_i = F T_i G, G = (Q_b, 0).
    let fixed = qs.inverse() * Displacement::from_translation(ns.map(|x| -x * h));
    Ok(CanonicalFrame {
        scale: stats.unit_of_length(),
        kind: ImageKind::Cylinder,
        fixed,
        moving: qb,
        residual: worst * tol,
        worst_pose,
    })
}

/// The frame for general data on Study's quadric: the fixed frame moved to the mean
/// position and lengths divided by the [`length_scale`], so that conditioning and
/// tolerances do not depend on where the data lie or on their unit of length.
#[must_use]
pub fn study_frame<T: Real>(poses: &[Displacement<T>]) -> CanonicalFrame<T> {
    study_frame_with(&PoseStatistics::new(poses))
}

/// [`study_frame`] from the statistics of the poses.
pub(crate) fn study_frame_with<T: Real>(stats: &PoseStatistics<T>) -> CanonicalFrame<T> {
    study_frame_at(stats.mean_p, stats.unit_of_length())
}

/// The canonical frame of general data with the mean position `mean` and the unit of length
/// `scale`: the mean moved to the origin, translations divided by `scale`.
fn study_frame_at<T: Real>(mean: [T; 3], scale: T) -> CanonicalFrame<T> {
    CanonicalFrame {
        kind: ImageKind::Study,
        fixed: Displacement::from_translation(mean.map(|v| -v)),
        moving: Displacement::identity(),
        residual: T::ZERO,
        worst_pose: 0,
        scale,
    }
}

/// [`study_frame`] from the positions alone (what the cubic construction needs: no rotation
/// statistics).
pub(crate) fn study_frame_of_positions<T: Real>(poses: &[Displacement<T>]) -> CanonicalFrame<T> {
    let mean = mean_translation(poses);
    study_frame_at(mean, unit(largest_distance(poses, &mean)))
}

/// A length scale as a unit of length: itself, or 1 if it is zero (all positions coincide) or
/// not finite.
fn unit<T: Real>(l: T) -> T {
    if l > T::ZERO && l.is_finite() {
        l
    } else {
        T::ONE
    }
}

/// The [`length_scale`], or 1 if the positions coincide.
#[cfg(feature = "alloc")]
pub(crate) fn unit_of_length<T: Real>(poses: &[Displacement<T>]) -> T {
    PoseStatistics::new(poses).unit_of_length()
}

/// Choose the image automatically: the sphere if the poses turn about a common point, else
/// the cylinder if they are planar, else Study's quadric.
///
/// # Errors
/// [`Error::PureTranslations`] if all orientations coincide.
pub fn detect<T: Real>(poses: &[Displacement<T>], tol: T) -> Result<CanonicalFrame<T>> {
    detect_with(poses, tol, &PoseStatistics::new(poses))
}

/// [`detect`] with the statistics of `poses`.
pub(crate) fn detect_with<T: Real>(
    poses: &[Displacement<T>],
    tol: T,
    stats: &PoseStatistics<T>,
) -> Result<CanonicalFrame<T>> {
    match fit_sphere_with(poses, tol, stats) {
        Ok(f) => return Ok(f),
        Err(Error::PureTranslations) => return Err(Error::PureTranslations),
        Err(_) => {}
    }
    match fit_plane_with(poses, tol, stats) {
        Ok(f) => Ok(f),
        Err(_) => Ok(study_frame_with(stats)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_diagonalises() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, -0.2], [0.5, -0.2, 1.0]];
        let (l, v) = symmetric_eigen(a);
        for c in 0..3 {
            let x = [v[0][c], v[1][c], v[2][c]];
            let ax = mat_vec(&a, &x);
            for k in 0..3 {
                assert!((ax[k] - l[c] * x[k]).abs() < 1e-12);
            }
        }
        assert!(l[0] <= l[1] && l[1] <= l[2]);
    }

    #[test]
    fn rotation_to_maps_ez() {
        for n in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [0.6, 0.0, 0.8],
            [0.0, 0.6, -0.8],
            [1.0, 0.0, 0.0],
        ] {
            let r = rotation_to(n);
            let m = r.transform_vector([0.0, 0.0, 1.0]);
            for k in 0..3 {
                assert!((m[k] - n[k]).abs() < 1e-12, "{n:?} -> {m:?}");
            }
        }
    }
}
