//! Conversions to and from nalgebra's `Isometry3`, `Matrix4` and `UnitDualQuaternion`.
//!
//! nalgebra stores quaternions scalar *last* (`coords = [x, y, z, w]`); this crate stores
//! them scalar first. The conversions below go through named fields, never raw storage.
//! nalgebra's `UnitDualQuaternion` is the usual `σ = q + ½ ε τ q`; the Study point of the
//! same pose is its conjugate (see [`crate::algebra::study`]).

use crate::{Biquaternion, Displacement, Error, Quaternion, Real, Result};
use nalgebra::{
    DualQuaternion, Isometry3, Matrix4, RealField, Translation3, UnitDualQuaternion, UnitQuaternion,
};

impl<T: Real + RealField> From<Displacement<T>> for Isometry3<T> {
    fn from(d: Displacement<T>) -> Self {
        let q = d.rotation_quaternion();
        let t = d.translation();
        Isometry3::from_parts(
            Translation3::new(t[0], t[1], t[2]),
            UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
        )
    }
}

impl<T: Real + RealField> Displacement<T> {
    /// From nalgebra's `Isometry3`.
    ///
    /// # Errors
    /// [`Error::InvalidRotation`] or [`Error::NonFinitePose`] for non-finite input.
    pub fn from_isometry(iso: &Isometry3<T>) -> Result<Self> {
        let q = iso.rotation.quaternion();
        let t = &iso.translation.vector;
        Displacement::from_rotation_translation(
            Quaternion::new(q.w, q.i, q.j, q.k),
            [t[0], t[1], t[2]],
        )
    }

    /// From a nalgebra 4x4 homogeneous matrix `[[R, p], [0, 0, 0, 1]]`, validated as
    /// [`Displacement::from_matrix`].
    ///
    /// # Errors
    /// As [`Displacement::from_matrix`].
    pub fn from_matrix4(m: &Matrix4<T>) -> Result<Self> {
        let a: [[T; 4]; 4] = core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]));
        Displacement::from_matrix(&a)
    }

    /// As a nalgebra 4x4 homogeneous matrix.
    #[must_use]
    pub fn to_matrix4(&self) -> Matrix4<T> {
        let a = self.to_matrix();
        Matrix4::from_fn(|i, j| a[i][j])
    }

    /// From nalgebra's unit dual quaternion (`σ = q + ½ ε τ q`).
    ///
    /// # Errors
    /// [`Error::InvalidStudyPoint`], [`Error::OnExceptionalSpace`] for degenerate input.
    pub fn from_unit_dual_quaternion(dq: &UnitDualQuaternion<T>) -> Result<Self> {
        Biquaternion::from_unit_dual_quaternion(dq).to_displacement()
    }

    /// As nalgebra's unit dual quaternion.
    #[must_use]
    pub fn to_unit_dual_quaternion(&self) -> UnitDualQuaternion<T> {
        let iso: Isometry3<T> = (*self).into();
        UnitDualQuaternion::from_isometry(&iso)
    }
}

impl<T: Real + RealField> Biquaternion<T> {
    /// The Study point of the pose of nalgebra's unit dual quaternion `σ`: its conjugate,
    /// in the paper's coordinate order.
    #[must_use]
    pub fn from_unit_dual_quaternion(dq: &UnitDualQuaternion<T>) -> Self {
        let d = dq.dual_quaternion();
        let (r, u) = (&d.real, &d.dual);
        Biquaternion::new(
            Quaternion::new(r.w, r.i, r.j, r.k),
            Quaternion::new(u.w, u.i, u.j, u.k),
        )
        .conjugate()
    }

    /// nalgebra's unit dual quaternion of the pose of this Study point.
    ///
    /// # Errors
    /// [`Error::OnExceptionalSpace`], [`Error::InvalidStudyPoint`].
    pub fn to_unit_dual_quaternion(&self) -> Result<UnitDualQuaternion<T>> {
        let a = self.normalized()?.conjugate();
        if !a.is_finite() {
            return Err(Error::InvalidStudyPoint);
        }
        let (p, d) = (a.primal, a.dual);
        Ok(UnitDualQuaternion::new_unchecked(
            DualQuaternion::from_real_and_dual(
                nalgebra::Quaternion::new(p.w, p.x, p.y, p.z),
                nalgebra::Quaternion::new(d.w, d.x, d.y, d.z),
            ),
        ))
    }
}
