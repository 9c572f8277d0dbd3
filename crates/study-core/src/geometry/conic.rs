//! Definition 1: the conic through three points of a hyperquadric, eqs. (13), (14).

use crate::geometry::quadric::norm;
use crate::geometry::quartic::{Bern2, quadratic};
use crate::{Error, Quadric, Real, Result, error::Point, error::Relation};

/// The rational quadratic parametrisation (13) of the conic `C_{i0,i1,i2}` through three
/// points `A_{i0}, A_{i1}, A_{i2}` of a hyperquadric with pairwise distinct parameters:
/// `c(t) = a_{12} f_0(t) a_0 + a_{02} f_1(t) a_1 + a_{01} f_2(t) a_2` with `a_{jk} = <a_j, a_k>`
/// and `f_j(t) = (t_j - t_k)(t_j - t_l)(t - t_k)(t - t_l)` (eq. (14)).
///
/// `c(t_j)` is a multiple of `a_j` and `<c(t), c(t)> ≡ 0`.
///
/// ```
/// use study_core::{Conic, Quadric, SymmetricForm};
/// let circle = SymmetricForm::<f64, 3>::new([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]);
/// let pts = [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [-1.0, 0.0, 1.0]];
/// let conic = Conic::new(&circle, pts, [0.0, 1.0, 2.0], 1e-12).unwrap();
/// let c = conic.eval(0.3);
/// assert!(circle.form(&c, &c).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conic<T, const D: usize> {
    points: [[T; D]; 3],
    knots: [T; 3],
    /// `a_{12}, a_{02}, a_{01}`.
    weights: [T; 3],
}

impl<T: Real, const D: usize> Conic<T, D> {
    /// The conic through `points` with the parameters `knots` (pairwise distinct).
    ///
    /// `tol` is the relative tolerance of the regularity condition `a_{jk} ≠ 0` (the plane of
    /// the three points meets the quadric in a regular conic): `|<a_j, a_k>| > tol |a_j| |a_k|`.
    ///
    /// # Errors
    /// [`Error::Conjugate`] (with `Point::Pose(0..3)` naming the local points) if a pair is
    /// conjugate; [`Error::ParametersNotIncreasing`] if two knots coincide or any is not finite.
    pub fn new<Q: Quadric<T, D>>(
        quadric: &Q,
        points: [[T; D]; 3],
        knots: [T; 3],
        tol: T,
    ) -> Result<Self> {
        for (i, k) in knots.iter().enumerate() {
            if !k.is_finite() {
                return Err(Error::NonFiniteParameter { index: i });
            }
        }
        if knots[0] == knots[1] || knots[0] == knots[2] || knots[1] == knots[2] {
            return Err(Error::ParametersNotIncreasing { index: 1 });
        }
        let pair = |j: usize, k: usize| -> Result<T> {
            let w = quadric.form(&points[j], &points[k]);
            if w.abs() > tol * norm(&points[j]) * norm(&points[k]) && w.is_finite() {
                Ok(w)
            } else {
                Err(Error::Conjugate {
                    first: Point::Pose(j),
                    second: Point::Pose(k),
                    relation: Relation::Construction,
                })
            }
        };
        let weights = [pair(1, 2)?, pair(0, 2)?, pair(0, 1)?];
        Ok(Self {
            points,
            knots,
            weights,
        })
    }

    /// `f_j(t)` of eq. (14).
    #[inline]
    fn f(&self, j: usize, t: T) -> T {
        let (k, l) = match j {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let tk = self.knots;
        // In units of the span, so that f32 does not overflow for long parameter ranges.
        let span = tk[0].max(tk[1]).max(tk[2]) - tk[0].min(tk[1]).min(tk[2]);
        let inv = T::ONE / span;
        ((tk[j] - tk[k]) * inv)
            * ((tk[j] - tk[l]) * inv)
            * ((t - tk[k]) * inv)
            * ((t - tk[l]) * inv)
    }

    /// The point `c(t)` of eq. (13) (a homogeneous coordinate vector).
    #[must_use]
    pub fn eval(&self, t: T) -> [T; D] {
        let s = [
            self.weights[0] * self.f(0, t),
            self.weights[1] * self.f(1, t),
            self.weights[2] * self.f(2, t),
        ];
        let mut r = [T::ZERO; D];
        for (sj, pj) in s.iter().zip(self.points.iter()) {
            for (ri, pi) in r.iter_mut().zip(pj.iter()) {
                *ri += *sj * *pi;
            }
        }
        r
    }

    /// The three points.
    #[must_use]
    pub fn points(&self) -> &[[T; D]; 3] {
        &self.points
    }

    /// The three parameters.
    #[must_use]
    pub fn knots(&self) -> [T; 3] {
        self.knots
    }
}

/// `f_j` of eq. (14) in Bernstein form over the interval `[a, b]`, in units of
/// `Δ = t_{i4} - t_{i0}` (the common factor `Δ^4` is dropped); `knots` are the nodes
/// `t_{i0}, t_{i2}, t_{i4}`.
pub(crate) fn basis_bernstein<T: Real>(knots: [T; 3], j: usize, a: T, b: T) -> Bern2<T> {
    let (k, l) = match j {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let inv = T::ONE / (knots[2] - knots[0]);
    let lin = |r: T| [(a - r) * inv, (b - r) * inv];
    let lead = (knots[j] - knots[k]) * inv * ((knots[j] - knots[l]) * inv);
    quadratic(lead, lin(knots[k]), lin(knots[l]))
}
