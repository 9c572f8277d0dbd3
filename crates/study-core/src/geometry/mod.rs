//! Curves on hyperquadrics: the quadrics (`M6`, `S^3`, `Z^3`, any symmetric form), the conic
//! through three points (Definition 1), the quartic QB-curve (Definition 2, Theorem 3), and
//! the Bernstein pieces in which segments are stored and evaluated.

pub mod bezier;
pub mod conic;
pub mod qb_curve;
pub mod quadric;
pub(crate) mod quartic;
