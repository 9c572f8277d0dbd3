//! Hamilton quaternions, scalar first: `w + x i + y j + z k` with `i j = k`.

use crate::Real;
use core::ops::{Add, Mul, Neg, Sub};

/// A Hamilton quaternion `w + x i + y j + z k`, stored scalar first as the paper writes
/// `(a0, a1, a2, a3)`.
///
/// The product is Hamilton's (`i j = k`), the convention under which eq. (8) of the paper
/// reproduces the matrix of eq. (7) (see the crate docs on conventions).
///
/// ```
/// use study_core::Quaternion;
/// let i = Quaternion::new(0.0, 1.0, 0.0, 0.0);
/// let j = Quaternion::new(0.0, 0.0, 1.0, 0.0);
/// assert_eq!(i * j, Quaternion::new(0.0, 0.0, 0.0, 1.0)); // i j = k
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Quaternion<T> {
    /// Scalar part.
    pub w: T,
    /// Coefficient of `i`.
    pub x: T,
    /// Coefficient of `j`.
    pub y: T,
    /// Coefficient of `k`.
    pub z: T,
}

impl<T: Real> Quaternion<T> {
    /// The quaternion `w + x i + y j + z k`.
    #[inline]
    #[must_use]
    pub const fn new(w: T, x: T, y: T, z: T) -> Self {
        Self { w, x, y, z }
    }

    /// The zero quaternion.
    #[inline]
    #[must_use]
    pub fn zero() -> Self {
        Self::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO)
    }

    /// The unit `1`.
    #[inline]
    #[must_use]
    pub fn one() -> Self {
        Self::new(T::ONE, T::ZERO, T::ZERO, T::ZERO)
    }

    /// A pure quaternion `x i + y j + z k` from a 3-vector.
    #[inline]
    #[must_use]
    pub fn from_vector(v: [T; 3]) -> Self {
        Self::new(T::ZERO, v[0], v[1], v[2])
    }

    /// The quaternion from `[w, x, y, z]`.
    #[inline]
    #[must_use]
    pub fn from_array(a: [T; 4]) -> Self {
        Self::new(a[0], a[1], a[2], a[3])
    }

    /// `[w, x, y, z]`.
    #[inline]
    #[must_use]
    pub fn to_array(self) -> [T; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// The vector part `[x, y, z]`.
    #[inline]
    #[must_use]
    pub fn vector(self) -> [T; 3] {
        [self.x, self.y, self.z]
    }

    /// The conjugate `w - x i - y j - z k`.
    #[inline]
    #[must_use]
    pub fn conjugate(self) -> Self {
        Self::new(self.w, -self.x, -self.y, -self.z)
    }

    /// The Euclidean inner product of the coefficient vectors.
    #[inline]
    #[must_use]
    pub fn dot(self, o: Self) -> T {
        self.w * o.w + self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// `|q|² = q q̄`.
    #[inline]
    #[must_use]
    pub fn norm_squared(self) -> T {
        self.dot(self)
    }

    /// `|q|`.
    #[inline]
    #[must_use]
    pub fn norm(self) -> T {
        self.norm_squared().sqrt()
    }

    /// Multiplication by a real number.
    #[inline]
    #[must_use]
    pub fn scale(self, s: T) -> Self {
        Self::new(self.w * s, self.x * s, self.y * s, self.z * s)
    }

    /// `true` if every coefficient is finite.
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.w.is_finite() && self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// The inverse `q̄ / |q|²`, or `None` for the zero quaternion.
    #[must_use]
    pub fn try_inverse(self) -> Option<Self> {
        let n = self.norm_squared();
        if n > T::ZERO && n.is_finite() {
            Some(self.conjugate().scale(T::ONE / n))
        } else {
            None
        }
    }
}

impl<T: Real> Mul for Quaternion<T> {
    type Output = Self;
    /// Hamilton's product.
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
            self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
        )
    }
}

impl<T: Real> Add for Quaternion<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.w + o.w, self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Real> Sub for Quaternion<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.w - o.w, self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<T: Real> Neg for Quaternion<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.w, -self.x, -self.y, -self.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hamilton_units() {
        let q = |w, x, y, z| Quaternion::<f64>::new(w, x, y, z);
        let (i, j, k) = (q(0., 1., 0., 0.), q(0., 0., 1., 0.), q(0., 0., 0., 1.));
        assert_eq!(i * j, k);
        assert_eq!(j * k, i);
        assert_eq!(k * i, j);
        assert_eq!(i * i, q(-1., 0., 0., 0.));
        assert_eq!(j * i, -k);
    }

    #[test]
    fn inverse_of_zero_is_none() {
        assert!(Quaternion::<f32>::zero().try_inverse().is_none());
        let q = Quaternion::new(1.0, 2.0, -1.0, 0.5);
        let p = q * q.try_inverse().unwrap();
        assert!((p.w - 1.0f64).abs() < 1e-15 && p.vector().iter().all(|c| c.abs() < 1e-15));
    }
}
