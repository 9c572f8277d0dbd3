//! Rigid displacements (direct Euclidean motions, SE(3)) in the robotics convention.

use crate::{Error, Quaternion, Real, Result};
use core::ops::Mul;

/// The default tolerance of [`Displacement::from_matrix`]: `1e-6` (f64), about `7.6e-6`
/// (f32). Entries of `Rᵀ R - E` and of the last row's deviation from `(0, 0, 0, 1)` must not
/// exceed it.
#[must_use]
pub fn default_rigidity_tolerance<T: Real>() -> T {
    T::from_f64(1e-6).max(T::EPSILON * T::from_f64(64.0))
}

/// A direct rigid displacement `X ↦ R X + p` (`R ∈ SO(3)`), the usual robotics pose
/// `T = [[R, p], [0, 0, 0, 1]]` acting on column vectors.
///
/// The paper writes the same map with the homogeneous coordinate first, eq. (1); see
/// [`Displacement::to_paper_matrix`]. A `Displacement` is always rigid: constructors validate
/// their input and project a nearly-orthonormal rotation block onto SO(3) (through its
/// quaternion, computed with Shepperd's pivoting).
///
/// ```
/// use study_core::Displacement;
/// let t = Displacement::from_matrix(&[
///     [0.0, -1.0, 0.0, 1.0],
///     [1.0, 0.0, 0.0, 2.0],
///     [0.0, 0.0, 1.0, 3.0],
///     [0.0, 0.0, 0.0, 1.0],
/// ]).unwrap();
/// assert_eq!(t.transform_point([1.0, 0.0, 0.0]), [1.0, 3.0, 3.0]);
/// let mirrored = [[-1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
/// assert!(Displacement::from_matrix(&mirrored).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "crate::features::serde_forms::PoseForm<T>",
        into = "crate::features::serde_forms::PoseForm<T>",
        bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned"
    )
)]
pub struct Displacement<T> {
    rotation: [[T; 3]; 3],
    translation: [T; 3],
}

/// The screw of a displacement: rotation angle `θ ∈ [0, π]` about an axis of direction
/// `axis`, and translation `d` along it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Screw<T> {
    /// Rotation angle in `[0, π]`.
    pub angle: T,
    /// Translation along the axis (signed with respect to `axis`).
    pub translation: T,
    /// Unit direction of the axis; for a pure translation, the direction of the translation;
    /// for the identity, `(0, 0, 1)`.
    pub axis: [T; 3],
}

impl<T: Real> Default for Displacement<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> Displacement<T> {
    /// The identity.
    #[must_use]
    pub fn identity() -> Self {
        let (o, z) = (T::ONE, T::ZERO);
        Self {
            rotation: [[o, z, z], [z, o, z], [z, z, o]],
            translation: [z; 3],
        }
    }

    /// The pure translation by `p`.
    #[must_use]
    pub fn from_translation(p: [T; 3]) -> Self {
        Self {
            translation: p,
            ..Self::identity()
        }
    }

    /// From the usual 4x4 matrix `[[R, p], [0, 0, 0, 1]]` (row-major: `m[row][column]`),
    /// validated with [`default_rigidity_tolerance`].
    ///
    /// # Errors
    /// [`Error::NonFinitePose`], [`Error::NotAffine`], [`Error::NotOrthonormal`],
    /// [`Error::Mirrored`], each with `pose: 0`.
    pub fn from_matrix(m: &[[T; 4]; 4]) -> Result<Self> {
        Self::from_matrix_with_tolerance(m, default_rigidity_tolerance(), 0)
    }

    /// As [`Displacement::from_matrix`] with an explicit tolerance; `pose` is the index the
    /// errors report.
    ///
    /// # Errors
    /// As [`Displacement::from_matrix`], and [`Error::InvalidTolerance`] unless
    /// `0 <= tol < 1/2`.
    pub fn from_matrix_with_tolerance(m: &[[T; 4]; 4], tol: T, pose: usize) -> Result<Self> {
        // A tolerance of 1/2 or more would let the zero matrix pass as orthonormal.
        if !(tol >= T::ZERO && tol < T::HALF) {
            return Err(Error::InvalidTolerance {
                value: tol.to_f64(),
            });
        }
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err(Error::NonFinitePose { pose });
        }
        let last = [m[3][0], m[3][1], m[3][2], m[3][3] - T::ONE];
        let dev = last.iter().fold(T::ZERO, |a, v| a.max(v.abs()));
        if !(dev <= tol) {
            return Err(Error::NotAffine {
                pose,
                deviation: dev.to_f64(),
            });
        }
        let r = [
            [m[0][0], m[0][1], m[0][2]],
            [m[1][0], m[1][1], m[1][2]],
            [m[2][0], m[2][1], m[2][2]],
        ];
        let mut dev = T::ZERO;
        for i in 0..3 {
            for j in 0..3 {
                let rtr = r[0][i] * r[0][j] + r[1][i] * r[1][j] + r[2][i] * r[2][j];
                let e = if i == j { T::ONE } else { T::ZERO };
                dev = dev.max((rtr - e).abs());
            }
        }
        if !(dev <= tol) {
            return Err(Error::NotOrthonormal {
                pose,
                deviation: dev.to_f64(),
            });
        }
        if det3(&r) < T::ZERO {
            return Err(Error::Mirrored { pose });
        }
        // Orthonormal input (to round-off) is kept bit for bit, so that saving and loading a
        // pose is exact; anything else is projected onto SO(3).
        let rotation = if dev <= T::EPSILON * T::from_f64(64.0) {
            r
        } else {
            let q = quaternion_from_rotation(&r);
            let n = q.norm();
            if !(n > T::ZERO && n.is_finite()) {
                return Err(Error::NotOrthonormal {
                    pose,
                    deviation: dev.to_f64(),
                });
            }
            rotation_from_unit_quaternion(q.scale(T::ONE / n))
        };
        Ok(Self {
            rotation,
            translation: [m[0][3], m[1][3], m[2][3]],
        })
    }

    /// From a rotation quaternion `q` (usual convention, `R v = q v q̄`; normalised here) and
    /// a translation.
    ///
    /// # Errors
    /// [`Error::InvalidRotation`] if `q` is zero or not finite, [`Error::NonFinitePose`] if
    /// the translation is not finite.
    pub fn from_rotation_translation(q: Quaternion<T>, p: [T; 3]) -> Result<Self> {
        let n = q.norm();
        if !(n > T::ZERO) || !n.is_finite() {
            return Err(Error::InvalidRotation);
        }
        if !p.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinitePose { pose: 0 });
        }
        Ok(Self {
            rotation: rotation_from_unit_quaternion(q.scale(T::ONE / n)),
            translation: p,
        })
    }

    /// The rotation by `angle` (radians, right-handed) about the axis through the origin
    /// with direction `axis` (normalised here), followed by the translation `p`.
    ///
    /// # Errors
    /// [`Error::InvalidRotation`] if the axis is zero or anything is not finite.
    pub fn from_axis_angle(axis: [T; 3], angle: T, p: [T; 3]) -> Result<Self> {
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if !(n > T::ZERO) || !n.is_finite() || !angle.is_finite() {
            return Err(Error::InvalidRotation);
        }
        let (s, c) = ((angle * T::HALF).sin() / n, (angle * T::HALF).cos());
        Self::from_rotation_translation(
            Quaternion::new(c, axis[0] * s, axis[1] * s, axis[2] * s),
            p,
        )
    }

    /// The rotation block `R` (row-major).
    #[inline]
    #[must_use]
    pub fn rotation(&self) -> [[T; 3]; 3] {
        self.rotation
    }

    /// The translation `p`.
    #[inline]
    #[must_use]
    pub fn translation(&self) -> [T; 3] {
        self.translation
    }

    /// The unit rotation quaternion in the usual convention (`R v = q v q̄`), `w ≥ 0`.
    ///
    /// The paper's Euler parameters `(a0, a1, a2, a3)` are its conjugate (see
    /// [`crate::algebra::study`]).
    #[must_use]
    pub fn rotation_quaternion(&self) -> Quaternion<T> {
        let q = quaternion_from_rotation(&self.rotation);
        let q = q.scale(T::ONE / q.norm());
        if q.w < T::ZERO { -q } else { q }
    }

    /// The usual matrix `[[R, p], [0, 0, 0, 1]]`.
    #[must_use]
    pub fn to_matrix(&self) -> [[T; 4]; 4] {
        let (r, p) = (&self.rotation, &self.translation);
        let (o, z) = (T::ONE, T::ZERO);
        [
            [r[0][0], r[0][1], r[0][2], p[0]],
            [r[1][0], r[1][1], r[1][2], p[1]],
            [r[2][0], r[2][1], r[2][2], p[2]],
            [z, z, z, o],
        ]
    }

    /// The paper's matrix of eq. (1), homogeneous coordinate first:
    /// `[[1, 0, 0, 0], [p, R]]` (here with `m00 = 1`).
    ///
    /// ```
    /// use study_core::Displacement;
    /// let t = Displacement::from_translation([1.0, 2.0, 3.0]);
    /// assert_eq!(t.to_paper_matrix()[1][0], 1.0); // m10 = p_x
    /// ```
    #[must_use]
    pub fn to_paper_matrix(&self) -> [[T; 4]; 4] {
        let (r, p) = (&self.rotation, &self.translation);
        let (o, z) = (T::ONE, T::ZERO);
        [
            [o, z, z, z],
            [p[0], r[0][0], r[0][1], r[0][2]],
            [p[1], r[1][0], r[1][1], r[1][2]],
            [p[2], r[2][0], r[2][1], r[2][2]],
        ]
    }

    /// `X ↦ R X + p`.
    #[inline]
    #[must_use]
    pub fn transform_point(&self, x: [T; 3]) -> [T; 3] {
        let v = self.transform_vector(x);
        [
            v[0] + self.translation[0],
            v[1] + self.translation[1],
            v[2] + self.translation[2],
        ]
    }

    /// `v ↦ R v`.
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: [T; 3]) -> [T; 3] {
        let r = &self.rotation;
        [
            r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
            r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
            r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
        ]
    }

    /// The inverse displacement `X ↦ Rᵀ (X - p)`.
    #[must_use]
    pub fn inverse(&self) -> Self {
        let r = &self.rotation;
        let rt = [
            [r[0][0], r[1][0], r[2][0]],
            [r[0][1], r[1][1], r[2][1]],
            [r[0][2], r[1][2], r[2][2]],
        ];
        let inv = Self {
            rotation: rt,
            translation: [T::ZERO; 3],
        };
        let p = inv.transform_vector(self.translation);
        Self {
            rotation: rt,
            translation: [-p[0], -p[1], -p[2]],
        }
    }

    /// The screw parameters (angle, translation along the axis, axis direction).
    ///
    /// ```
    /// use study_core::Displacement;
    /// let t = Displacement::from_axis_angle([0.0, 0.0, 2.0], 1.0, [1.0, 0.0, 0.5]).unwrap();
    /// let s = t.screw();
    /// assert!((s.angle - 1.0f64).abs() < 1e-15 && (s.translation - 0.5).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn screw(&self) -> Screw<T> {
        let q = self.rotation_quaternion();
        let v = q.vector();
        let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let angle = T::TWO * s.atan2(q.w);
        let p = self.translation;
        let tiny = T::EPSILON * T::from_f64(16.0);
        if s > tiny {
            let axis = [v[0] / s, v[1] / s, v[2] / s];
            Screw {
                angle,
                translation: axis[0] * p[0] + axis[1] * p[1] + axis[2] * p[2],
                axis,
            }
        } else {
            let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            let axis = if n > T::ZERO {
                [p[0] / n, p[1] / n, p[2] / n]
            } else {
                [T::ZERO, T::ZERO, T::ONE]
            };
            Screw {
                angle,
                translation: n,
                axis,
            }
        }
    }

    /// `true` if rotation and translation agree with `other` within `tol` (max norm of the
    /// matrix difference).
    #[must_use]
    pub fn approx_eq(&self, other: &Self, tol: T) -> bool {
        let (a, b) = (self.to_matrix(), other.to_matrix());
        (0..3).all(|i| (0..4).all(|j| (a[i][j] - b[i][j]).abs() <= tol))
    }

    pub(crate) fn from_parts_unchecked(rotation: [[T; 3]; 3], translation: [T; 3]) -> Self {
        Self {
            rotation,
            translation,
        }
    }
}

impl<T: Real> Mul for Displacement<T> {
    type Output = Self;
    /// `(self * other)(X) = self(other(X))`: the matrix product, `other` applied first.
    fn mul(self, other: Self) -> Self {
        let (a, b) = (&self.rotation, &other.rotation);
        let mut r = [[T::ZERO; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
            }
        }
        Self {
            rotation: r,
            translation: self.transform_point(other.translation),
        }
    }
}

fn det3<T: Real>(r: &[[T; 3]; 3]) -> T {
    r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0])
}

/// The (non-normalised) usual rotation quaternion of a rotation matrix, by Shepperd's
/// method: of the four rows of `4 q qᵀ` the one with the largest diagonal entry is used.
pub(crate) fn quaternion_from_rotation<T: Real>(r: &[[T; 3]; 3]) -> Quaternion<T> {
    let tr = r[0][0] + r[1][1] + r[2][2];
    let o = T::ONE;
    let d = [tr, r[0][0], r[1][1], r[2][2]];
    let mut k = 0;
    for i in 1..4 {
        if d[i] > d[k] {
            k = i;
        }
    }
    match k {
        0 => Quaternion::new(
            o + tr,
            r[2][1] - r[1][2],
            r[0][2] - r[2][0],
            r[1][0] - r[0][1],
        ),
        1 => Quaternion::new(
            r[2][1] - r[1][2],
            o + r[0][0] - r[1][1] - r[2][2],
            r[0][1] + r[1][0],
            r[0][2] + r[2][0],
        ),
        2 => Quaternion::new(
            r[0][2] - r[2][0],
            r[0][1] + r[1][0],
            o - r[0][0] + r[1][1] - r[2][2],
            r[1][2] + r[2][1],
        ),
        _ => Quaternion::new(
            r[1][0] - r[0][1],
            r[0][2] + r[2][0],
            r[1][2] + r[2][1],
            o - r[0][0] - r[1][1] + r[2][2],
        ),
    }
}

/// The rotation matrix `v ↦ q v q̄` of a unit quaternion.
pub(crate) fn rotation_from_unit_quaternion<T: Real>(q: Quaternion<T>) -> [[T; 3]; 3] {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    let (o, t) = (T::ONE, T::TWO);
    [
        [
            o - t * (y * y + z * z),
            t * (x * y - w * z),
            t * (x * z + w * y),
        ],
        [
            t * (x * y + w * z),
            o - t * (x * x + z * z),
            t * (y * z - w * x),
        ],
        [
            t * (x * z - w * y),
            t * (y * z + w * x),
            o - t * (x * x + y * y),
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(r: [[f64; 3]; 3], p: [f64; 3]) -> [[f64; 4]; 4] {
        [
            [r[0][0], r[0][1], r[0][2], p[0]],
            [r[1][0], r[1][1], r[1][2], p[1]],
            [r[2][0], r[2][1], r[2][2], p[2]],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }

    #[test]
    fn each_invalid_matrix_has_its_own_error() {
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut nan = m(id, [0.0; 3]);
        nan[1][3] = f64::NAN;
        assert_eq!(
            Displacement::from_matrix(&nan),
            Err(Error::NonFinitePose { pose: 0 })
        );
        let scaled = m(
            [[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]],
            [0.0; 3],
        );
        assert!(matches!(
            Displacement::from_matrix(&scaled),
            Err(Error::NotOrthonormal { .. })
        ));
        let sheared = m(
            [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            [0.0; 3],
        );
        assert!(matches!(
            Displacement::from_matrix(&sheared),
            Err(Error::NotOrthonormal { .. })
        ));
        let mirror = m(
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
            [0.0; 3],
        );
        assert_eq!(
            Displacement::from_matrix(&mirror),
            Err(Error::Mirrored { pose: 0 })
        );
        let mut row = m(id, [0.0; 3]);
        row[3][0] = 0.5;
        assert!(matches!(
            Displacement::from_matrix(&row),
            Err(Error::NotAffine { .. })
        ));
        assert!(matches!(
            Displacement::from_matrix(&[[0.0; 4]; 4]),
            Err(Error::NotAffine { .. })
        ));
    }

    #[test]
    fn compose_and_inverse() {
        let a = Displacement::from_axis_angle([1.0, 2.0, 3.0], 2.0, [1.0, -1.0, 0.5]).unwrap();
        let b = Displacement::from_axis_angle([0.0, 1.0, 0.0], -1.0, [0.0, 3.0, 0.0]).unwrap();
        let x = [0.3, -0.2, 1.0];
        let ab = (a * b).transform_point(x);
        let ab2 = a.transform_point(b.transform_point(x));
        assert!((0..3).all(|k| (ab[k] - ab2[k]).abs() < 1e-14));
        assert!((a * a.inverse()).approx_eq(&Displacement::identity(), 1e-14));
    }
}
