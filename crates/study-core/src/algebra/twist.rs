//! Velocities of a motion: twists.

use crate::Real;

/// A twist `(ω, v)`: angular and linear velocity.
///
/// The *spatial* twist of a motion `T(t) = [[R, p], [0, 1]]` is given by
/// `Ṫ T⁻¹ = [[ω^, v], [0, 0]]` (`ω` in the fixed frame, `v = ṗ - ω × p`); the *body* twist by
/// `T⁻¹ Ṫ` (both in the moving frame: `Rᵀ ω`, `Rᵀ ṗ`). From a curve `c(t)` on Study's quadric
/// the spatial twist is `vec(2 c̄' c) / |c_p|²` (primal vector part `ω`, dual vector part `v`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Twist<T> {
    /// Angular velocity `ω`.
    pub angular: [T; 3],
    /// Linear velocity `v`.
    pub linear: [T; 3],
}

impl<T: Real> Twist<T> {
    /// `(ω, v)` as six numbers.
    #[must_use]
    pub fn to_array(&self) -> [T; 6] {
        let (w, v) = (self.angular, self.linear);
        [w[0], w[1], w[2], v[0], v[1], v[2]]
    }

    /// The Euclidean norm of the six numbers.
    #[must_use]
    pub fn norm(&self) -> T {
        self.to_array()
            .iter()
            .fold(T::ZERO, |s, x| s + *x * *x)
            .sqrt()
    }
}
