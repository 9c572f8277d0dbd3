//! Rational motion design with Study's kinematic mapping.
//!
//! This crate implements A. Gfrerrer, *Study's kinematic mapping – a tool for motion design*:
//! rigid-body displacements become points of Study's quadric `M6 ⊂ P^7`, and a motion through
//! given poses becomes a rational curve on that quadric, built from conics (Definition 1)
//! and quartic QB-curves (Definition 2) by Algorithm 1. The printed paper has misprints; the
//! corrections used here (eq. (7) `m31`, the bar in (9), (12), (18), the condition list
//! (17)) are cited where they apply.
//!
//! # Conventions
//! - **Poses** are the usual robotics matrices `T = [[R, p], [0, 0, 0, 1]]` acting on column
//!   vectors (`X ↦ R X + p`), rows first: `m[row][column]`. The paper writes the same map
//!   with the homogeneous coordinate first, eq. (1); [`Displacement::to_paper_matrix`]
//!   converts.
//! - **Study coordinates** are in the paper's order `a = (a0, …, a7)`, scalar first, read as
//!   the biquaternion `a = p + d e` with Hamilton quaternions `p = (a0, a1, a2, a3)`,
//!   `d = (a4, a5, a6, a7)` ([`Biquaternion`]). The bilinear form of the quadric is
//!   `<x, y> = ½ Σ_{i<4} (x_i y_{i+4} + x_{i+4} y_i)` ([`algebra::study::bilinear`]).
//! - `p` is the **conjugate** of the usual rotation quaternion `q` (`R v = q v q̄`), and `a`
//!   is the conjugate of the usual unit dual quaternion `q + ½ ε τ q` (nalgebra's
//!   `UnitDualQuaternion`). The action on points is eq. (8), `y* = ā y a_e`.
//! - **Composition reverses**: the pose `T_b T_a` ("first `a`, then `b`") has the Study point
//!   `a · b`. A change of fixed frame `F` and moving frame `G`, `T ↦ F T G`, acts as
//!   `a ↦ 𝔖(G) · a · 𝔖(F)` ([`FrameChange`], eqs. (9)–(11)).
//! - Study points are projective: every function accepts any nonzero representative.
//!
//! # Example: interpolate poses
//! ```
//! use study_core::{Displacement, MotionCurve, MotionOptions, MotionSpline};
//!
//! // Five poses of a tool: turning about a tilted axis while moving along a curve.
//! let poses: Vec<Displacement<f64>> = (0..5)
//!     .map(|i| {
//!         let s = i as f64;
//!         Displacement::from_axis_angle([0.2, 0.3, 1.0], 0.4 * s, [s, 0.5 * s * s, 0.1 * s]).unwrap()
//!     })
//!     .collect();
//! let motion = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
//!
//! // The motion passes through every pose at its parameter t_i = i ...
//! for (i, pose) in poses.iter().enumerate() {
//!     assert!(motion.displacement(i as f64).unwrap().approx_eq(pose, 1e-12));
//! }
//! // ... and can be evaluated anywhere in [t_0, t_n], without allocating.
//! let ts = [0.25, 1.5, 3.75];
//! let mut out = [[[0.0; 4]; 4]; 3];
//! motion.matrices_into(&ts, &mut out).unwrap();
//! let twist = motion.twist(1.5).unwrap(); // spatial (ω, v) from the exact derivative
//! assert!(twist.angular[2] > 0.0);
//! ```
//!
//! # Features
//! - `std` (default): float functions from `std`; implies `alloc`.
//! - `alloc`: [`MotionSpline`], which owns its segments.
//! - `serde`: `Serialize`/`Deserialize` for the value types (no_std compatible); with
//!   `alloc`, a [`MotionSpline`] saves with everything it was built from and is rebuilt and
//!   checked on loading ([`features::serde_forms`]).
//! - `libm`: float functions from the `libm` crate, for bare metal (`--no-default-features
//!   --features libm`). Without `alloc`, build motions into your own storage with
//!   [`build_motion_into`].
#![cfg_attr(not(feature = "std"), no_std)]
#![cfg_attr(docsrs, feature(doc_cfg))]

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod algebra;
pub mod construct;
mod error;
pub mod features;
pub mod geometry;
pub mod motion;
mod scalar;

pub use algebra::biquaternion::Biquaternion;
pub use algebra::displacement::{Displacement, Screw, default_rigidity_tolerance};
pub use algebra::frames::FrameChange;
pub use algebra::quaternion::Quaternion;
pub use algebra::twist::Twist;
pub use construct::algorithm1::{Continuity, SplineOptions};
pub use construct::cubic::{CubicNode, CubicOptions, End};
pub use construct::parameters::ParameterRule;
pub use construct::{
    Construction, ImageChoice, MotionOptions, QbOptions, build_motion, build_motion_into,
};
pub use error::{Error, ImageKind, Point, Relation, Result};
#[cfg(feature = "std")]
pub use features::batch_threads::{MIN_PER_THREAD, batch_on_threads, matrices_into_threads};
pub use geometry::bezier::BezierCurve;
pub use geometry::conic::Conic;
pub use geometry::qb_curve::QbCurve;
pub use geometry::quadric::{
    Cylinder, KinematicImage, Quadric, Sphere, StudyQuadric, SymmetricForm,
};
pub use geometry::quartic::Quartic;
pub use motion::curve::{Motion, MotionCurve};
#[cfg(feature = "alloc")]
pub use motion::motion_spline::{MotionSpline, OwnedConstruction};
pub use motion::quality::Quality;
pub use motion::retime::{
    Boundary, Kinematics, NodeJets, Reparametrization, RetimeLimits, Retimed, TimeKnot,
    cells_per_piece, reparametrize_into, retime_into, retime_into_cached, time_knot_count,
};
#[cfg(feature = "std")]
pub use motion::retime::{MIN_CELLS_PER_THREAD, retime_on_threads};
#[cfg(feature = "alloc")]
pub use motion::retime::{OwnedRetimed, RetimedSpline, reparametrize, retime};
pub use motion::segment::{Method, Segment};
pub use scalar::Real;

/// The Rust examples of the user guide, `docs/guide.md`, compiled and run as doc-tests
/// (`cargo test -p study-core --features serde --doc`), so that the guide cannot go stale.
#[cfg(all(doctest, feature = "serde", feature = "std"))]
#[doc = include_str!("../docs/guide.md")]
pub struct UserGuide;
