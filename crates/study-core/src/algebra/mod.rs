//! The algebra of displacements: quaternions and biquaternions (dual quaternions), validated
//! rigid displacements, Study's mapping and its inverse (eqs. (4), (5), (7)), the action on
//! points (eq. (8)), changes of the fixed and the moving frame (eqs. (9)–(11)), and the eq. (7)
//! kernel that every evaluation runs.

pub(crate) mod biquaternion;
pub(crate) mod displacement;
pub mod frames;
pub(crate) mod kernel;
pub(crate) mod quaternion;
pub mod study;
pub(crate) mod twist;
