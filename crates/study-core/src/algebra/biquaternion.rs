//! Biquaternions (dual quaternions) `a = p + d e`, `e² = 0`, in the paper's coordinates
//! `(a0, …, a7)`.

use crate::{Quaternion, Real};
use core::ops::{Add, Mul, Neg, Sub};

/// A biquaternion `a = p + d e` with Hamilton quaternions `p = (a0, a1, a2, a3)` (primal part)
/// and `d = (a4, a5, a6, a7)` (dual part), `e² = 0`, `e` commuting with everything
/// (section 1 of the paper).
///
/// Every Study point is a biquaternion; see [`crate::algebra::study`] for the mapping.
///
/// ```
/// use study_core::Biquaternion;
/// let a = Biquaternion::from_array([1.0, 2.0, 0.0, -1.0, 0.5, 0.0, 3.0, 1.0]);
/// let b = Biquaternion::from_array([0.0, 1.0, 1.0, 0.0, 2.0, -1.0, 0.0, 0.0]);
/// // The conjugate reverses products.
/// assert_eq!((a * b).conjugate(), b.conjugate() * a.conjugate());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Biquaternion<T> {
    /// The primal part `p = (a0, a1, a2, a3)`.
    pub primal: Quaternion<T>,
    /// The dual part `d = (a4, a5, a6, a7)`.
    pub dual: Quaternion<T>,
}

impl<T: Real> Biquaternion<T> {
    /// `p + d e`.
    #[inline]
    #[must_use]
    pub const fn new(primal: Quaternion<T>, dual: Quaternion<T>) -> Self {
        Self { primal, dual }
    }

    /// The biquaternion with coordinates `(a0, …, a7)` (paper's order).
    #[inline]
    #[must_use]
    pub fn from_array(a: [T; 8]) -> Self {
        Self::new(
            Quaternion::new(a[0], a[1], a[2], a[3]),
            Quaternion::new(a[4], a[5], a[6], a[7]),
        )
    }

    /// The coordinates `(a0, …, a7)`.
    #[inline]
    #[must_use]
    pub fn to_array(self) -> [T; 8] {
        let (p, d) = (self.primal, self.dual);
        [p.w, p.x, p.y, p.z, d.w, d.x, d.y, d.z]
    }

    /// The unit `1`: the Study point of the identity.
    #[inline]
    #[must_use]
    pub fn one() -> Self {
        Self::new(Quaternion::one(), Quaternion::zero())
    }

    /// The conjugate `ā = p̄ + d̄ e = (a0, -a1, -a2, -a3, a4, -a5, -a6, -a7)`.
    #[inline]
    #[must_use]
    pub fn conjugate(self) -> Self {
        Self::new(self.primal.conjugate(), self.dual.conjugate())
    }

    /// The e-conjugate `a_e = p - d e`.
    #[inline]
    #[must_use]
    pub fn e_conjugate(self) -> Self {
        Self::new(self.primal, -self.dual)
    }

    /// Multiplication by a real number.
    #[inline]
    #[must_use]
    pub fn scale(self, s: T) -> Self {
        Self::new(self.primal.scale(s), self.dual.scale(s))
    }

    /// The norm `a ā = n0 + n1 e`, a dual number returned as `(n0, n1)` with `n0 = |p|²`
    /// and `n1 = 2 p·d`. On Study's quadric `n1 = 0` (eq. (6)).
    #[inline]
    #[must_use]
    pub fn norm(self) -> (T, T) {
        (
            self.primal.norm_squared(),
            T::TWO * self.primal.dot(self.dual),
        )
    }

    /// The inverse `a⁻¹ = ā (a ā)⁻¹`; `None` when `p = 0` (the point is on `G^u`) or the
    /// result would not be finite.
    ///
    /// ```
    /// use study_core::Biquaternion;
    /// let a = Biquaternion::from_array([1.0, 2.0, 0.0, -1.0, 0.5, 0.0, 3.0, 1.0]);
    /// let one = a * a.try_inverse().unwrap();
    /// assert!((one.to_array()[0] - 1.0f64).abs() < 1e-15);
    /// assert!(one.to_array()[1..].iter().all(|c| c.abs() < 1e-15));
    /// ```
    #[must_use]
    pub fn try_inverse(self) -> Option<Self> {
        let (n0, n1) = self.norm();
        if !(n0 > T::ZERO) || !n0.is_finite() {
            return None;
        }
        // (n0 + n1 e)^-1 = 1/n0 - n1/n0² e, a real dual number: it commutes.
        let inv0 = T::ONE / n0;
        let inv1 = -n1 * inv0 * inv0;
        let c = self.conjugate();
        let r = Self::new(
            c.primal.scale(inv0),
            c.dual.scale(inv0) + c.primal.scale(inv1),
        );
        if r.is_finite() { Some(r) } else { None }
    }

    /// `true` if every coordinate is finite.
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.primal.is_finite() && self.dual.is_finite()
    }

    /// The Euclidean norm of the coordinate vector `(a0, …, a7)`.
    #[inline]
    #[must_use]
    pub fn euclidean_norm(self) -> T {
        (self.primal.norm_squared() + self.dual.norm_squared()).sqrt()
    }

    /// The point biquaternion `y = (x0, 0, 0, 0, 0, x1, x2, x3)` of section 1 for the
    /// homogeneous point `x = (x0, x1, x2, x3)`.
    #[inline]
    #[must_use]
    pub fn from_homogeneous_point(x: [T; 4]) -> Self {
        Self::new(
            Quaternion::new(x[0], T::ZERO, T::ZERO, T::ZERO),
            Quaternion::new(T::ZERO, x[1], x[2], x[3]),
        )
    }

    /// The action on points, eq. (8): `y* = ā · y · a_e`, on homogeneous coordinates
    /// `x = (x0, x1, x2, x3)` (homogeneous coordinate first, as in eq. (1)).
    ///
    /// For a point of Study's quadric this is the displacement `H(a)` of eq. (7), scale
    /// included: `x0* = |p|² x0`. Off the quadric the result is not a point biquaternion;
    /// only the components that eq. (8) reads are returned.
    #[inline]
    #[must_use]
    pub fn act_homogeneous(self, x: [T; 4]) -> [T; 4] {
        let y = Self::from_homogeneous_point(x);
        let r = self.conjugate() * y * self.e_conjugate();
        [r.primal.w, r.dual.x, r.dual.y, r.dual.z]
    }

    /// The action (8) on a Euclidean point: `X* = α(X)`.
    ///
    /// # Errors
    /// [`Error::OnExceptionalSpace`](crate::Error::OnExceptionalSpace) if `p = 0`.
    ///
    /// ```
    /// use study_core::{Biquaternion, Displacement};
    /// let t = Displacement::<f64>::from_axis_angle([0.0, 0.0, 1.0], 0.5, [1.0, 2.0, 3.0]).unwrap();
    /// let a = Biquaternion::from_displacement(&t);
    /// let x = a.transform_point([1.0, 0.0, 0.0]).unwrap();
    /// let y = t.transform_point([1.0, 0.0, 0.0]);
    /// assert!((0..3).all(|k| (x[k] - y[k]).abs() < 1e-14));
    /// ```
    pub fn transform_point(self, x: [T; 3]) -> crate::Result<[T; 3]> {
        let h = self.act_homogeneous([T::ONE, x[0], x[1], x[2]]);
        if !(h[0] > T::ZERO) || !h[0].is_finite() {
            return Err(crate::Error::OnExceptionalSpace);
        }
        let inv = T::ONE / h[0];
        Ok([h[1] * inv, h[2] * inv, h[3] * inv])
    }
}

impl<T: Real> Mul for Biquaternion<T> {
    type Output = Self;
    /// `(p1 + d1 e)(p2 + d2 e) = p1 p2 + (p1 d2 + d1 p2) e`.
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.primal * o.primal,
            self.primal * o.dual + self.dual * o.primal,
        )
    }
}

impl<T: Real> Add for Biquaternion<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.primal + o.primal, self.dual + o.dual)
    }
}

impl<T: Real> Sub for Biquaternion<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.primal - o.primal, self.dual - o.dual)
    }
}

impl<T: Real> Neg for Biquaternion<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.primal, -self.dual)
    }
}

impl<T: Real> From<[T; 8]> for Biquaternion<T> {
    fn from(a: [T; 8]) -> Self {
        Self::from_array(a)
    }
}

impl<T: Real> From<Biquaternion<T>> for [T; 8] {
    fn from(a: Biquaternion<T>) -> Self {
        a.to_array()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn e_squares_to_zero_and_commutes() {
        let e = Biquaternion::<f64>::new(Quaternion::zero(), Quaternion::one());
        assert_eq!(e * e, Biquaternion::default());
        let a = Biquaternion::from_array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        assert_eq!(a * e, e * a);
    }

    #[test]
    fn inverse_fails_on_exceptional_space() {
        let g = Biquaternion::<f64>::from_array([0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
        assert!(g.try_inverse().is_none());
        assert!(g.transform_point([1.0, 2.0, 3.0]).is_err());
    }
}
