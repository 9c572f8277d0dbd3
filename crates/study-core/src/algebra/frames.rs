//! Coordinate transformations as automorphisms of Study's quadric, eqs. (9)–(11), Theorem 1.
//!
//! Changing the fixed frame by `F` and the moving frame by `G` turns every pose `T` into
//! `T' = F T G`. On Study points this is the collineation `τ: x ↦ b · x · c` of eq. (11)
//! with `b = 𝔖(G)` and `c = 𝔖(F)` (the mapping reverses products, see [`crate::algebra::study`]).
//! (The paper prints `x* = b x c` with `b` the conjugate of ours; both describe the same
//! family, ERRATA E3.) Theorem 1: `τ` maps `M6` to itself, fixes `G^u` and acts on it as a
//! direct similarity: `<τx, τy> = |b_p|² |c_p|² <x, y>`.

use crate::algebra::study::bilinear;
use crate::{Biquaternion, Displacement, Quaternion, Real};

/// The collineation `x ↦ left · x · right` of eq. (11) induced by a change of the fixed and
/// the moving frame.
///
/// ```
/// use study_core::{Biquaternion, Displacement, FrameChange};
/// let t = Displacement::from_axis_angle([1.0, 0.0, 0.0], 0.3, [1.0, 2.0, 3.0]).unwrap();
/// let f = Displacement::from_axis_angle([0.0, 1.0, 0.0], 1.1, [0.0, 0.0, 5.0]).unwrap();
/// let g = Displacement::from_axis_angle([0.0, 0.0, 1.0], -0.4, [1.0, 0.0, 0.0]).unwrap();
/// let tau = FrameChange::new(&f, &g);
/// let moved = tau.apply(&Biquaternion::from_displacement(&t)).to_displacement().unwrap();
/// assert!(moved.approx_eq(&(f * t * g), 1e-13));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameChange<T> {
    /// The left factor `b = 𝔖(G)` (moving frame).
    pub left: Biquaternion<T>,
    /// The right factor `c = 𝔖(F)` (fixed frame).
    pub right: Biquaternion<T>,
}

impl<T: Real> FrameChange<T> {
    /// The change `T ↦ F T G`: new fixed frame `F`, new moving frame `G`.
    #[must_use]
    pub fn new(fixed: &Displacement<T>, moving: &Displacement<T>) -> Self {
        Self {
            left: Biquaternion::from_displacement(moving),
            right: Biquaternion::from_displacement(fixed),
        }
    }

    /// The identity collineation.
    #[must_use]
    pub fn identity() -> Self {
        Self {
            left: Biquaternion::one(),
            right: Biquaternion::one(),
        }
    }

    /// `τ(x) = left · x · right`, eq. (11).
    #[inline]
    #[must_use]
    pub fn apply(&self, x: &Biquaternion<T>) -> Biquaternion<T> {
        // A factor 1 (an unchanged frame, as the moving frame of general data) is skipped:
        // the product would give the same values.
        let one = Biquaternion::one();
        let y = if self.left == one { *x } else { self.left * *x };
        if self.right == one {
            y
        } else if self.right.primal == one.primal && self.right.dual.w == T::ZERO {
            times_translation(&y, &self.right.dual)
        } else {
            y * self.right
        }
    }

    /// `τ` on raw coordinates.
    #[inline]
    #[must_use]
    pub fn apply_array(&self, x: &[T; 8]) -> [T; 8] {
        self.apply(&Biquaternion::from_array(*x)).to_array()
    }

    /// The 8x8 matrix of the collineation (`τ(x) = M x`, row-major).
    #[must_use]
    pub fn matrix(&self) -> [[T; 8]; 8] {
        let mut m = [[T::ZERO; 8]; 8];
        for j in 0..8 {
            let mut e = [T::ZERO; 8];
            e[j] = T::ONE;
            let col = self.apply_array(&e);
            for i in 0..8 {
                m[i][j] = col[i];
            }
        }
        m
    }

    /// The factor `|b_p|² |c_p|²` by which `τ` scales the bilinear form (Theorem 1):
    /// `<τx, τy> = factor · <x, y>`.
    #[must_use]
    pub fn form_factor(&self) -> T {
        self.left.primal.norm_squared() * self.right.primal.norm_squared()
    }

    /// The inverse change (`T ↦ F⁻¹ T G⁻¹`), if both factors are invertible.
    #[must_use]
    pub fn try_inverse(&self) -> Option<Self> {
        Some(Self {
            left: self.left.try_inverse()?,
            right: self.right.try_inverse()?,
        })
    }
}

/// `y · (1 + e v)` for a pure quaternion `v` (the Study point of a translation): the primal
/// part stays, the dual part gains `p v`. The same values as the full product, whose other
/// terms are products with 0 and 1, without computing them.
#[inline]
fn times_translation<T: Real>(y: &Biquaternion<T>, v: &Quaternion<T>) -> Biquaternion<T> {
    let (p, d) = (y.primal, y.dual);
    let pv = Quaternion::new(
        -(p.x * v.x) - p.y * v.y - p.z * v.z,
        p.w * v.x + p.y * v.z - p.z * v.y,
        p.w * v.y - p.x * v.z + p.z * v.x,
        p.w * v.z + p.x * v.y - p.y * v.x,
    );
    Biquaternion::new(p, pv + d)
}

/// The Study point of `F T G` from the Study point `a` of `T`: `𝔖(G) · a · 𝔖(F)`.
#[must_use]
pub fn change_frames<T: Real>(
    a: &Biquaternion<T>,
    fixed: &Displacement<T>,
    moving: &Displacement<T>,
) -> Biquaternion<T> {
    FrameChange::new(fixed, moving).apply(a)
}

/// `<τx, τy> - factor <x, y>`, relative: a measure of how well `τ` is an automorphism of the
/// quadric (used by the tests of Theorem 1).
#[must_use]
pub fn automorphism_defect<T: Real>(tau: &FrameChange<T>, x: &[T; 8], y: &[T; 8]) -> T {
    let lhs = bilinear(&tau.apply_array(x), &tau.apply_array(y));
    let rhs = tau.form_factor() * bilinear(x, y);
    let nx = Biquaternion::from_array(*x).euclidean_norm();
    let ny = Biquaternion::from_array(*y).euclidean_norm();
    let s = tau.left.euclidean_norm() * tau.right.euclidean_norm();
    let scale = s * s * nx * ny;
    if scale > T::ZERO {
        (lhs - rhs).abs() / scale
    } else {
        T::ZERO
    }
}
