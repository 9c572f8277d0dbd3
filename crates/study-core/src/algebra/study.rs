//! Study's kinematic mapping, eqs. (3)–(7): displacements as points of Study's quadric `M6`.
//!
//! A displacement `α` with the paper's matrix (1) maps to the point `A = 𝔖(α)` of `P^7` with
//! homogeneous coordinates `a = (a0, …, a7)`:
//! - eq. (4): `(a0 : a1 : a2 : a3)` is any nonzero row of the symmetric array whose rows are
//!   printed in (4); it equals `4 p pᵀ` for the Euler parameters `p`. We take the row with
//!   the largest diagonal entry (Shepperd's pivoting), which keeps full accuracy near a
//!   half-turn, where row 0 alone loses digits.
//! - eq. (5): `(a4, a5, a6, a7) = -½ p τ` (Hamilton product), `τ = (0, m10, m20, m30)/m00`.
//! - eq. (6): the image satisfies `a0 a4 + a1 a5 + a2 a6 + a3 a7 = 0` (Study's quadric).
//! - eq. (7): the inverse, quadratic in `a`; its printed entry `m31` is wrong (it repeats
//!   `m32`); the correct entry is `m31 = 2 (a3 a1 + a0 a2)` (ERRATA E1).
//!
//! In the usual robotics terms, `p` is the *conjugate* of the rotation quaternion `q`
//! (`R v = q v q̄`), and `a` is the conjugate of the usual unit dual quaternion
//! `σ = q + ½ e τ q`. Therefore the mapping reverses composition: "first `α` (point `a`),
//! then `β` (point `b`)", that is `T_β T_α`, has the Study point `a · b`.

use crate::{Biquaternion, Displacement, Error, Quaternion, Real, Result};

/// The default relative tolerance of [`is_conjugate`]: `1e-9`.
pub const DEFAULT_CONJUGACY_TOLERANCE: f64 = 1e-9;

/// The symmetric bilinear form of Study's quadric (6):
/// `<x, y> = ½ (x0 y4 + x1 y5 + x2 y6 + x3 y7 + x4 y0 + x5 y1 + x6 y2 + x7 y3)`,
/// so that `<x, x>` is the left side of eq. (6).
///
/// ```
/// use study_core::{Biquaternion, Displacement, algebra::study};
/// let t = Displacement::<f64>::from_axis_angle([1.0, 1.0, 0.0], 2.0, [3.0, -1.0, 2.0]).unwrap();
/// let a = Biquaternion::from_displacement(&t).to_array();
/// assert!(study::bilinear(&a, &a).abs() < 1e-15); // eq. (6)
/// ```
#[inline]
#[must_use]
pub fn bilinear<T: Real>(x: &[T; 8], y: &[T; 8]) -> T {
    T::HALF
        * (x[0] * y[4]
            + x[1] * y[5]
            + x[2] * y[6]
            + x[3] * y[7]
            + x[4] * y[0]
            + x[5] * y[1]
            + x[6] * y[2]
            + x[7] * y[3])
}

/// Theorem 2 (a): `true` if `A` and `B` are conjugate with respect to `M6`
/// (`<a, b> = 0`, the line `AB` lies on the quadric), within the relative tolerance
/// `|<a, b>| <= tol · |a| · |b|` (Euclidean norms of the coordinate vectors).
///
/// For two displacements this holds iff `α_b⁻¹ ∘ α_a` is a rotation or a translation; for
/// unit primal parts `|<a, b>| = |d sin(θ/2)| / 4` with the angle `θ` and the translation `d`
/// along the axis of the relative screw.
///
/// ```
/// use study_core::{Biquaternion, Displacement, algebra::study};
/// let a = Biquaternion::from_displacement(&Displacement::identity());
/// let rot = Displacement::from_axis_angle([0.0, 0.0, 1.0], 1.0, [0.0; 3]).unwrap();
/// let screw = Displacement::from_axis_angle([0.0, 0.0, 1.0], 1.0, [0.0, 0.0, 1.0]).unwrap();
/// assert!(study::is_conjugate(&a, &Biquaternion::from_displacement(&rot), 1e-9));
/// assert!(!study::is_conjugate(&a, &Biquaternion::from_displacement(&screw), 1e-9));
/// ```
#[must_use]
pub fn is_conjugate<T: Real>(a: &Biquaternion<T>, b: &Biquaternion<T>, tol: T) -> bool {
    // Unit-scale representatives first: any scale, from subnormal to huge, is accepted.
    let (Some(a), Some(b)) = (a.rescaled(), b.rescaled()) else {
        return false;
    };
    let f = bilinear(&a.to_array(), &b.to_array());
    f.abs() <= tol * a.euclidean_norm() * b.euclidean_norm()
}

impl<T: Real> Biquaternion<T> {
    /// Study's mapping, eqs. (4) and (5): the Study point of a displacement, normalised to
    /// `|(a0, a1, a2, a3)| = 1` with its largest-magnitude primal component positive.
    ///
    /// ```
    /// use study_core::{Biquaternion, Displacement};
    /// // A half-turn about z followed by the translation (1, 0, 0).
    /// let t = Displacement::from_axis_angle([0.0, 0.0, 1.0], std::f64::consts::PI, [1.0, 0.0, 0.0]).unwrap();
    /// let a = Biquaternion::from_displacement(&t).to_array();
    /// // Euler parameters (cos θ/2, -sin θ/2 n) = (0, 0, 0, -1) up to sign; pivot positive:
    /// assert!((a[3] - 1.0).abs() < 1e-15 && a[0].abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn from_displacement(t: &Displacement<T>) -> Self {
        let r = t.rotation();
        // Paper entries m_ij (i, j = 1..3) = R[i-1][j-1], m00 = 1.
        let m = |i: usize, j: usize| r[i - 1][j - 1];
        let o = T::ONE;
        let diag = [
            o + m(1, 1) + m(2, 2) + m(3, 3),
            o + m(1, 1) - m(2, 2) - m(3, 3),
            o - m(1, 1) + m(2, 2) - m(3, 3),
            o - m(1, 1) - m(2, 2) + m(3, 3),
        ];
        let mut k = 0;
        for i in 1..4 {
            if diag[i] > diag[k] {
                k = i;
            }
        }
        // eq. (4), the row with the largest diagonal entry.
        let row = match k {
            0 => [
                diag[0],
                m(2, 3) - m(3, 2),
                m(3, 1) - m(1, 3),
                m(1, 2) - m(2, 1),
            ],
            1 => [
                m(2, 3) - m(3, 2),
                diag[1],
                m(1, 2) + m(2, 1),
                m(3, 1) + m(1, 3),
            ],
            2 => [
                m(3, 1) - m(1, 3),
                m(1, 2) + m(2, 1),
                diag[2],
                m(2, 3) + m(3, 2),
            ],
            _ => [
                m(1, 2) - m(2, 1),
                m(3, 1) + m(1, 3),
                m(2, 3) + m(3, 2),
                diag[3],
            ],
        };
        let p = Quaternion::from_array(row);
        let p = p.scale(T::ONE / p.norm());
        // eq. (5): d = -½ p τ.
        let tau = Quaternion::from_vector(t.translation());
        let d = (p * tau).scale(-T::HALF);
        Self::new(p, d)
    }

    /// The paper's matrix (7), homogeneous coordinate first, of the point `a` (not
    /// normalised: `m00 = |p|²`), with the corrected entry `m31 = 2 (a3 a1 + a0 a2)`.
    ///
    /// For points off the quadric the result is the displacement of the projection
    /// `(p, d - (p·d / |p|²) p)` onto `M6`.
    #[must_use]
    pub fn paper_matrix(&self) -> [[T; 4]; 4] {
        let [a0, a1, a2, a3, a4, a5, a6, a7] = self.to_array();
        let t = T::TWO;
        let z = T::ZERO;
        let (s0, s1, s2, s3) = (a0 * a0, a1 * a1, a2 * a2, a3 * a3);
        [
            [s0 + s1 + s2 + s3, z, z, z],
            [
                t * (a2 * a7 - a3 * a6 - a0 * a5 + a1 * a4),
                s0 + s1 - s2 - s3,
                t * (a1 * a2 + a0 * a3),
                t * (a3 * a1 - a0 * a2),
            ],
            [
                t * (a3 * a5 - a1 * a7 - a0 * a6 + a2 * a4),
                t * (a1 * a2 - a0 * a3),
                s0 - s1 + s2 - s3,
                t * (a2 * a3 + a0 * a1),
            ],
            [
                t * (a1 * a6 - a2 * a5 - a0 * a7 + a3 * a4),
                t * (a3 * a1 + a0 * a2), // m31, corrected (ERRATA E1)
                t * (a2 * a3 - a0 * a1),
                s0 - s1 - s2 + s3,
            ],
        ]
    }

    /// The representative divided by its largest coordinate magnitude (so that squares
    /// neither overflow nor underflow), or `None` for zero or non-finite coordinates.
    #[must_use]
    pub fn rescaled(&self) -> Option<Self> {
        if !self.is_finite() {
            return None;
        }
        let big = self.to_array().iter().fold(T::ZERO, |m, v| m.max(v.abs()));
        if big > T::ZERO {
            Some(self.scale(T::ONE / big))
        } else {
            None
        }
    }

    /// `true` if the point lies on the exceptional 3-space `G^u`
    /// (`|(a0, a1, a2, a3)| <= 64 ε |a|`), where eq. (7) has no solution.
    #[must_use]
    pub fn is_on_exceptional_space(&self) -> bool {
        match self.rescaled() {
            Some(a) => !(a.primal.norm() > T::EPSILON * T::from_f64(64.0) * a.euclidean_norm()),
            None => true,
        }
    }

    /// The inverse of Study's mapping, eq. (7): the displacement of any representative `a`
    /// (any nonzero scale, either sign).
    ///
    /// # Errors
    /// [`Error::InvalidStudyPoint`] for NaN, infinite or zero coordinates;
    /// [`Error::OnExceptionalSpace`] for a point of `G^u`.
    ///
    /// ```
    /// use study_core::{Biquaternion, Displacement};
    /// let t = Displacement::from_axis_angle([1.0, 2.0, 2.0], 0.7, [0.5, 0.0, -4.0]).unwrap();
    /// let a = Biquaternion::from_displacement(&t).scale(-3.0); // any representative
    /// assert!(a.to_displacement().unwrap().approx_eq(&t, 1e-14));
    /// ```
    pub fn to_displacement(&self) -> Result<Displacement<T>> {
        let a = self.rescaled().ok_or(Error::InvalidStudyPoint)?;
        if a.is_on_exceptional_space() {
            return Err(Error::OnExceptionalSpace);
        }
        // Unit primal part, then eq. (7) normalised (the formula the motions evaluate).
        let m = crate::algebra::kernel::matrix_of(&a.scale(T::ONE / a.primal.norm()).to_array())?;
        Ok(Displacement::from_parts_unchecked(
            [
                [m[0][0], m[0][1], m[0][2]],
                [m[1][0], m[1][1], m[1][2]],
                [m[2][0], m[2][1], m[2][2]],
            ],
            [m[0][3], m[1][3], m[2][3]],
        ))
    }

    /// The usual matrix `[[R, p], [0, 0, 0, 1]]` of the point (eq. (7), rearranged).
    ///
    /// # Errors
    /// As [`Biquaternion::to_displacement`].
    pub fn to_matrix(&self) -> Result<[[T; 4]; 4]> {
        Ok(self.to_displacement()?.to_matrix())
    }

    /// `<a, a>` of eq. (6) divided by `|a|²`: zero on Study's quadric.
    #[must_use]
    pub fn quadric_residual(&self) -> T {
        let Some(r) = self.rescaled() else {
            return T::ZERO;
        };
        let a = r.to_array();
        let n = r.primal.norm_squared() + r.dual.norm_squared();
        if n > T::ZERO {
            bilinear(&a, &a) / n
        } else {
            T::ZERO
        }
    }

    /// Check that the point lies on Study's quadric (6) and off `G^u`, within the relative
    /// tolerance `tol` of [`Biquaternion::quadric_residual`].
    ///
    /// # Errors
    /// [`Error::InvalidStudyPoint`], [`Error::OnExceptionalSpace`], [`Error::NotOnQuadric`].
    pub fn check_on_quadric(&self, tol: T) -> Result<()> {
        if self.rescaled().is_none() {
            return Err(Error::InvalidStudyPoint);
        }
        if self.is_on_exceptional_space() {
            return Err(Error::OnExceptionalSpace);
        }
        let r = self.quadric_residual();
        if r.abs() <= tol {
            Ok(())
        } else {
            Err(Error::NotOnQuadric {
                residual: r.to_f64(),
            })
        }
    }

    /// The representative with `|(a0, a1, a2, a3)| = 1` whose largest-magnitude primal
    /// component is positive (the form the test vectors use).
    ///
    /// # Errors
    /// [`Error::InvalidStudyPoint`], [`Error::OnExceptionalSpace`].
    pub fn normalized(&self) -> Result<Self> {
        let a = self.rescaled().ok_or(Error::InvalidStudyPoint)?;
        if a.is_on_exceptional_space() {
            return Err(Error::OnExceptionalSpace);
        }
        let p = a.primal.to_array();
        let mut k = 0;
        for i in 1..4 {
            if p[i].abs() > p[k].abs() {
                k = i;
            }
        }
        let s = T::ONE / a.primal.norm();
        Ok(a.scale(if p[k] < T::ZERO { -s } else { s }))
    }

    /// The Study point of "first `self`, then `other`" (`T_other T_self`): the product
    /// `self · other` (the mapping is an anti-homomorphism).
    #[inline]
    #[must_use]
    pub fn then(self, other: Self) -> Self {
        self * other
    }
}
