//! Hyperquadrics `Q_{d-1} ⊂ P^d` given by a symmetric bilinear form, and the three kinematic
//! images of the paper: Study's quadric `M6 ⊂ P^7`, the sphere `S^3` and the hypercylinder
//! `Z^3` (both in `P^4`, section 4).
//!
//! Definitions 1 and 2 (conics and QB-curves) use nothing but the symmetric bilinear form
//! `<·,·>` of the quadric, so they are written once over [`Quadric`].

use crate::algebra::study::bilinear;
use crate::{Biquaternion, Quaternion, Real};

/// A hyperquadric `<x, x> = 0` in `P^{D-1}` given by its symmetric bilinear form.
pub trait Quadric<T: Real, const D: usize> {
    /// The symmetric bilinear form `<x, y>`.
    fn form(&self, x: &[T; D], y: &[T; D]) -> T;
}

/// A kinematic image: a quadric whose points (off an exceptional set) are rigid motions,
/// with the linear embedding of its points into Study coordinates.
///
/// The embeddings are linear, so a curve on the image is carried to a curve of the same
/// degree in `P^7`, and every motion, whatever its image, is evaluated the same way.
pub trait KinematicImage<T: Real, const D: usize>: Quadric<T, D> {
    /// The image's name.
    const KIND: crate::ImageKind;
    /// The point of the image representing the Study point `a` of a pose that belongs to
    /// the image's subgroup (SE(3), SO(3) or SE(2)); `a` is expected normalised
    /// (`|p| = 1`).
    fn from_study(a: &Biquaternion<T>) -> [T; D];
    /// The Study coordinates of a point of the image (a linear map).
    fn to_study(x: &[T; D]) -> [T; 8];
    /// The primal (rotation) part of a point, used to align antipodal representatives.
    fn primal(x: &[T; D]) -> Quaternion<T>;
}

/// Study's quadric `M6`, eq. (6), with the form [`bilinear`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StudyQuadric;

impl<T: Real> Quadric<T, 8> for StudyQuadric {
    #[inline]
    fn form(&self, x: &[T; 8], y: &[T; 8]) -> T {
        bilinear(x, y)
    }
}

impl<T: Real> KinematicImage<T, 8> for StudyQuadric {
    const KIND: crate::ImageKind = crate::ImageKind::Study;
    fn from_study(a: &Biquaternion<T>) -> [T; 8] {
        a.to_array()
    }
    fn to_study(x: &[T; 8]) -> [T; 8] {
        *x
    }
    fn primal(x: &[T; 8]) -> Quaternion<T> {
        Quaternion::new(x[0], x[1], x[2], x[3])
    }
}

/// The sphere `S^3` of section 4 as a quadric in `P^4`: points `x = (q0, q1, q2, q3, w)`,
/// form `<x, y> = q·q' - w w'`. A rotation with Euler parameters `p` (unit) is the point
/// `(p, 1)`; `(-p, 1)` is a *different* point of the sphere for the same rotation (the
/// antipodal pair), so representatives must be aligned (`p_i · p_{i+1} ≥ 0`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sphere;

impl<T: Real> Quadric<T, 5> for Sphere {
    #[inline]
    fn form(&self, x: &[T; 5], y: &[T; 5]) -> T {
        x[0] * y[0] + x[1] * y[1] + x[2] * y[2] + x[3] * y[3] - x[4] * y[4]
    }
}

impl<T: Real> KinematicImage<T, 5> for Sphere {
    const KIND: crate::ImageKind = crate::ImageKind::Sphere;
    fn from_study(a: &Biquaternion<T>) -> [T; 5] {
        let p = a.primal;
        [p.w, p.x, p.y, p.z, p.norm()]
    }
    fn to_study(x: &[T; 5]) -> [T; 8] {
        let z = T::ZERO;
        [x[0], x[1], x[2], x[3], z, z, z, z]
    }
    fn primal(x: &[T; 5]) -> Quaternion<T> {
        Quaternion::new(x[0], x[1], x[2], x[3])
    }
}

/// The hypercylinder `Z^3` of section 4 as a quadric in `P^4`: a planar displacement in the
/// xy-plane has the Study point `(a0, 0, 0, a3, 0, a5, a6, 0)` (Example 1 (b)); its point on
/// the cylinder is `x = (a0, a3, a5, a6, w)`, form `<x, y> = a0 a0' + a3 a3' - w w'`
/// (rank 3: the translation coordinates are the cylinder's rulings).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Cylinder;

impl<T: Real> Quadric<T, 5> for Cylinder {
    #[inline]
    fn form(&self, x: &[T; 5], y: &[T; 5]) -> T {
        x[0] * y[0] + x[1] * y[1] - x[4] * y[4]
    }
}

impl<T: Real> KinematicImage<T, 5> for Cylinder {
    const KIND: crate::ImageKind = crate::ImageKind::Cylinder;
    fn from_study(a: &Biquaternion<T>) -> [T; 5] {
        let [a0, _, _, a3, _, a5, a6, _] = a.to_array();
        [a0, a3, a5, a6, (a0 * a0 + a3 * a3).sqrt()]
    }
    fn to_study(x: &[T; 5]) -> [T; 8] {
        let z = T::ZERO;
        [x[0], z, z, x[1], z, x[2], x[3], z]
    }
    fn primal(x: &[T; 5]) -> Quaternion<T> {
        Quaternion::new(x[0], T::ZERO, T::ZERO, x[1])
    }
}

/// Any hyperquadric of `P^{D-1}`, given by the symmetric matrix of its bilinear form
/// (only the upper triangle is read).
///
/// ```
/// use study_core::{Quadric, SymmetricForm};
/// // The unit circle x² + y² - w² = 0 in P^2.
/// let circle = SymmetricForm::new([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]);
/// assert_eq!(circle.form(&[1.0, 0.0, 1.0], &[1.0, 0.0, 1.0]), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymmetricForm<T, const D: usize> {
    matrix: [[T; D]; D],
}

impl<T: Real, const D: usize> SymmetricForm<T, D> {
    /// The quadric with form `<x, y> = Σ_{i,j} m_ij x_i y_j` (symmetrised from the upper
    /// triangle).
    #[must_use]
    pub fn new(mut matrix: [[T; D]; D]) -> Self {
        for i in 0..D {
            for j in 0..i {
                matrix[i][j] = matrix[j][i];
            }
        }
        Self { matrix }
    }
}

impl<T: Real, const D: usize> Quadric<T, D> for SymmetricForm<T, D> {
    fn form(&self, x: &[T; D], y: &[T; D]) -> T {
        let mut s = T::ZERO;
        for i in 0..D {
            let mut r = T::ZERO;
            for j in 0..D {
                r += self.matrix[i][j] * y[j];
            }
            s += x[i] * r;
        }
        s
    }
}

/// The Euclidean norm of a coordinate vector (the scale of relative tolerances).
#[inline]
pub(crate) fn norm<T: Real, const D: usize>(x: &[T; D]) -> T {
    let mut s = T::ZERO;
    for v in x {
        s += *v * *v;
    }
    s.sqrt()
}
