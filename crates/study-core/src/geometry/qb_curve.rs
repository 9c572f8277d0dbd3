//! Definition 2 and Theorem 3: the quartic QB-curve of five control points on a hyperquadric,
//! eqs. (15), (16).

use crate::geometry::conic::basis_bernstein;
use crate::geometry::quadric::norm;
use crate::geometry::quartic::{Quartic, lincomb, mul22};
use crate::{Error, Quadric, Real, Result, error::Point, error::Relation};

/// The quartic QB-curve `C_I` of Definition 2: control points `A_{i0} … A_{i4}` on a
/// hyperquadric and parameters `t_{i0} < t_{i2} < t_{i4}`;
/// `c_I(t) = Σ_j q_{I,j}(t) a_{ij}` with the quartic weights of eq. (16)
/// (printed correctly, ERRATA §1).
///
/// Theorem 3: (a) `<c_I(t), c_I(t)> ≡ 0`; (b) `c_I` interpolates `A_{i0}, A_{i2}, A_{i4}` at
/// `t_{i0}, t_{i2}, t_{i4}` and touches the conic `C_{i0,i1,i4}` at `A_{i0}` and
/// `C_{i0,i3,i4}` at `A_{i4}` (ERRATA E6).
///
/// ```
/// use study_core::{QbCurve, Quadric, StudyQuadric, Biquaternion, Displacement};
/// let pose = |ax: [f64; 3], ang: f64, p: [f64; 3]| {
///     Biquaternion::from_displacement(&Displacement::from_axis_angle(ax, ang, p).unwrap()).to_array()
/// };
/// let pts = [
///     pose([1.0, 0.0, 0.0], 0.1, [0.0, 0.0, 0.0]),
///     pose([0.0, 1.0, 0.0], 0.5, [1.0, 0.2, 0.3]),
///     pose([0.0, 0.0, 1.0], 0.9, [2.0, 0.5, 0.1]),
///     pose([1.0, 1.0, 0.0], 1.2, [3.0, 1.0, 0.7]),
///     pose([1.0, 0.0, 1.0], 1.6, [4.0, 0.0, 1.2]),
/// ];
/// let qb = QbCurve::new(&StudyQuadric, pts, [0.0, 1.0, 2.0], 1e-12).unwrap();
/// let c = qb.eval(0.37);
/// let scale: f64 = c.iter().map(|x| x * x).sum();
/// assert!(StudyQuadric.form(&c, &c).abs() < 1e-13 * scale);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QbCurve<T, const D: usize> {
    points: [[T; D]; 5],
    knots: [T; 3],
    pieces: [Quartic<T, D>; 2],
}

/// The index pairs of condition (17) (ii) (ERRATA E5), in the order checked.
pub(crate) const CONDITION_PAIRS: [(usize, usize); 6] =
    [(0, 4), (1, 4), (2, 3), (1, 3), (0, 3), (1, 2)];

impl<T: Real, const D: usize> QbCurve<T, D> {
    /// The QB-curve of `points` with parameters `knots = [t_{i0}, t_{i2}, t_{i4}]`
    /// (strictly increasing).
    ///
    /// `tol` is the relative tolerance for the conditions (17) (ii):
    /// `|<a_j, a_k>| > tol |a_j| |a_k|` for the pairs (1,4), (2,3), (0,4), (1,3), (0,3), (1,2).
    ///
    /// # Errors
    /// [`Error::Conjugate`] naming `Point::Control { segment: 0, index }` for the failing
    /// pair; [`Error::ParametersNotIncreasing`], [`Error::NonFiniteParameter`].
    pub fn new<Q: Quadric<T, D>>(
        quadric: &Q,
        points: [[T; D]; 5],
        knots: [T; 3],
        tol: T,
    ) -> Result<Self> {
        for (i, k) in knots.iter().enumerate() {
            if !k.is_finite() {
                return Err(Error::NonFiniteParameter { index: i });
            }
        }
        for i in 1..3 {
            if !(knots[i] > knots[i - 1]) {
                return Err(Error::ParametersNotIncreasing { index: i });
            }
        }
        let w = |j: usize, k: usize| quadric.form(&points[j], &points[k]);
        for &(j, k) in CONDITION_PAIRS.iter() {
            let v = w(j, k);
            if !(v.abs() > tol * norm(&points[j]) * norm(&points[k])) || !v.is_finite() {
                return Err(Error::Conjugate {
                    first: Point::Control {
                        segment: 0,
                        index: j,
                    },
                    second: Point::Control {
                        segment: 0,
                        index: k,
                    },
                    relation: Relation::Construction,
                });
            }
        }
        // Unit representatives: the weights are then bounded by 1 (projectively nothing
        // changes), which keeps f32 in range.
        let unit: [[T; D]; 5] = core::array::from_fn(|j| {
            let n = T::ONE / norm(&points[j]);
            points[j].map(|v| v * n)
        });
        let w = |j: usize, k: usize| quadric.form(&unit[j], &unit[k]);
        let (a01, a02, a03, a04) = (w(0, 1), w(0, 2), w(0, 3), w(0, 4));
        let (a12, a13, a14) = (w(1, 2), w(1, 3), w(1, 4));
        let (a23, a24, a34) = (w(2, 3), w(2, 4), w(3, 4));
        // eq. (16) in Bernstein form over [a, b]. The curve is stored as two pieces split at
        // the middle node t_{i2}, so that all three interpolated points are end points of a
        // piece, where the Bernstein form is exact (no cancellation of the vanishing terms).
        let piece = |a: T, b: T| {
            let f0 = basis_bernstein(knots, 0, a, b);
            let f2 = basis_bernstein(knots, 1, a, b);
            let f4 = basis_bernstein(knots, 2, a, b);
            let q0 = mul22(
                &f0,
                &lincomb([a14 * a23, a13 * a24, a12 * a34], [&f0, &f2, &f4]),
            );
            let q1 = mul22(&f0, &f2).map(|c| c * (a04 * a23));
            let q2 = mul22(&f2, &f2).map(|c| c * (a04 * a13));
            let q3 = mul22(&f2, &f4).map(|c| c * (a04 * a12));
            let q4 = mul22(
                &f4,
                &lincomb([a01 * a23, a02 * a13, a03 * a12], [&f0, &f2, &f4]),
            );
            Quartic::from_combination(a, b, &[q0, q1, q2, q3, q4], &unit)
        };
        let pieces = [piece(knots[0], knots[1]), piece(knots[1], knots[2])];
        Ok(Self {
            points,
            knots,
            pieces,
        })
    }

    /// `c_I(t)` (eq. (15)) up to a positive factor, from the stored Bernstein form.
    #[inline]
    #[must_use]
    pub fn eval(&self, t: T) -> [T; D] {
        self.piece(t).eval_projective(t)
    }

    /// `c_I(t)` and its derivative, both up to the same positive factor `w(t)` (the tangent
    /// line and the twist do not depend on it).
    #[inline]
    #[must_use]
    pub fn eval_with_derivative(&self, t: T) -> ([T; D], [T; D]) {
        self.piece(t).eval_projective_with_derivative(t)
    }

    /// The piece of the curve that covers `t`: `[t_{i0}, t_{i2})` or `[t_{i2}, t_{i4}]`.
    #[inline]
    fn piece(&self, t: T) -> &Quartic<T, D> {
        if t < self.knots[1] {
            &self.pieces[0]
        } else {
            &self.pieces[1]
        }
    }

    /// The control points `A_{i0} … A_{i4}`.
    #[must_use]
    pub fn control_points(&self) -> &[[T; D]; 5] {
        &self.points
    }

    /// `[t_{i0}, t_{i2}, t_{i4}]`.
    #[must_use]
    pub fn knots(&self) -> [T; 3] {
        self.knots
    }

    /// The curve in Bernstein form (the evaluation form): two quartic pieces over
    /// `[t_{i0}, t_{i2}]` and `[t_{i2}, t_{i4}]`, each up to its own positive factor.
    #[must_use]
    pub fn pieces(&self) -> &[Quartic<T, D>; 2] {
        &self.pieces
    }
}
