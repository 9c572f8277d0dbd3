//! Built motions: [`Segment`](crate::Segment)s, their evaluation through one kernel
//! ([`MotionCurve`](crate::MotionCurve)), the owning [`MotionSpline`](crate::MotionSpline)
//! and the [`quality`] of a motion.

pub(crate) mod certificate;
pub(crate) mod cursor;
pub(crate) mod curve;
#[cfg(feature = "alloc")]
pub(crate) mod motion_spline;
pub mod quality;
pub mod retime;
pub(crate) mod segment;
