//! Steps that every construction shares: lifting the poses to image points with aligned
//! representatives, and the self-check that a built piece reproduces its poses.

use crate::construct::image::{CanonicalFrame, Canonicalizer};
use crate::geometry::quadric::KinematicImage;
use crate::{Biquaternion, Displacement, ImageKind, Real};
use core::cell::Cell;

/// The image points of the poses, computed on demand, with antipodal representatives
/// aligned along the sequence (`p_i · p_{i+1} ≥ 0`). Algorithm 1 reads the points in
/// increasing order, once each, so only the last aligned point is kept; any other access
/// walks from it (or from the first point) to the point asked for.
pub(crate) struct ImagePoints<'a, T, I, const D: usize> {
    poses: &'a [Displacement<T>],
    frame: Canonicalizer<T>,
    /// The last point handed out, aligned, and its index (`usize::MAX`: none yet).
    last: Cell<(usize, [T; D])>,
    _image: core::marker::PhantomData<I>,
}

impl<'a, T: Real, I: KinematicImage<T, D>, const D: usize> ImagePoints<'a, T, I, D> {
    pub(crate) fn new(poses: &'a [Displacement<T>], frame: CanonicalFrame<T>) -> Self {
        Self {
            poses,
            frame: Canonicalizer::new(frame),
            last: Cell::new((usize::MAX, [T::ZERO; D])),
            _image: core::marker::PhantomData,
        }
    }

    /// The image point of pose `k` as computed, either representative.
    fn raw(&self, k: usize) -> [T; D] {
        I::from_study(&Biquaternion::from_displacement(
            &self.frame.apply(&self.poses[k]),
        ))
    }
}

impl<T: Real, I: KinematicImage<T, D>, const D: usize>
    crate::construct::algorithm1::PointSequence<T, D> for ImagePoints<'_, T, I, D>
{
    fn len(&self) -> usize {
        self.poses.len()
    }
    fn point(&self, k: usize) -> [T; D] {
        let (mut at, mut p) = self.last.get();
        // Restart from the first point (aligned by definition) when that is nearer.
        if at == usize::MAX || (k < at && k <= at - k) {
            (at, p) = (0, self.raw(0));
        }
        // The sign relation of neighbours is symmetric, so walking either way agrees.
        while at != k {
            at = if at < k { at + 1 } else { at - 1 };
            let q = self.raw(at);
            p = if I::primal(&q).dot(I::primal(&p)) < T::ZERO {
                antipode::<T, I, D>(&q)
            } else {
                q
            };
        }
        self.last.set((at, p));
        p
    }
}

/// The other representative of the same element of the subgroup: `-x` on Study's quadric
/// (the same projective point), the antipodal point on the sphere and the cylinder, whose
/// homogenising coordinate `w` stays positive.
pub(crate) fn antipode<T: Real, I: KinematicImage<T, D>, const D: usize>(x: &[T; D]) -> [T; D] {
    let mut y = x.map(|v| -v);
    if I::KIND != ImageKind::Study {
        y[D - 1] = x[D - 1];
    }
    y
}

/// `true` if `g` is a finite nonzero multiple of `a` to `sqrt(ε) / 10`: the part of `ĝ`
/// orthogonal to `â` (unit vectors) is at most that long.
pub(crate) fn reproduces<T: Real, const D: usize>(g: &[T; D], a: &[T; D]) -> bool {
    let unit = |v: &[T; D]| -> Option<[T; D]> {
        let big = v.iter().fold(T::ZERO, |m, x| m.max(x.abs()));
        if !(big > T::ZERO && big.is_finite()) {
            return None;
        }
        let inv = T::ONE / big;
        let w = v.map(|x| x * inv);
        let inv = T::ONE / w.iter().fold(T::ZERO, |s, x| s + *x * *x).sqrt();
        Some(w.map(|x| x * inv))
    };
    let (Some(g), Some(a)) = (unit(g), unit(a)) else {
        return false;
    };
    let c = (0..D).fold(T::ZERO, |s, k| s + g[k] * a[k]);
    let off = (0..D).fold(T::ZERO, |s, k| {
        let r = g[k] - c * a[k];
        s + r * r
    });
    let tol = T::EPSILON.sqrt() * T::from_f64(0.1);
    off <= tol * tol
}
