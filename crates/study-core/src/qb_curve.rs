//! Definition 2 and Theorem 3: the quartic QB-curve of five control points on a hyperquadric,
//! eqs. (15), (16).

use crate::conic::basis_local;
use crate::quadric::norm;
use crate::quartic::{Quartic, lincomb, mul2};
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
    curve: Quartic<T, D>,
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
        // Local parameter u in [-1, 1]; the nodes t0, t2, t4 become -1, u2, 1.
        let mid = (knots[0] + knots[2]) * T::HALF;
        let inv = T::TWO / (knots[2] - knots[0]);
        let u = [-T::ONE, (knots[1] - mid) * inv, T::ONE];
        let f0 = basis_local(u, 0);
        let f2 = basis_local(u, 1);
        let f4 = basis_local(u, 2);
        let (a01, a02, a03, a04) = (w(0, 1), w(0, 2), w(0, 3), w(0, 4));
        let (a12, a13, a14) = (w(1, 2), w(1, 3), w(1, 4));
        let (a23, a24, a34) = (w(2, 3), w(2, 4), w(3, 4));
        // eq. (16)
        let q0 = mul2(
            &f0,
            &lincomb([a14 * a23, a13 * a24, a12 * a34], [&f0, &f2, &f4]),
        );
        let q1 = mul2(&f0, &f2).map(|c| c * (a04 * a23));
        let q2 = mul2(&f2, &f2).map(|c| c * (a04 * a13));
        let q3 = mul2(&f2, &f4).map(|c| c * (a04 * a12));
        let q4 = mul2(
            &f4,
            &lincomb([a01 * a23, a02 * a13, a03 * a12], [&f0, &f2, &f4]),
        );
        let curve = Quartic::from_combination(knots[0], knots[2], &[q0, q1, q2, q3, q4], &points);
        Ok(Self {
            points,
            knots,
            curve,
        })
    }

    /// `c_I(t)` (eq. (15)), from the stored power form.
    #[inline]
    #[must_use]
    pub fn eval(&self, t: T) -> [T; D] {
        self.curve.eval(t)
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

    /// The curve in the centred power basis (the evaluation form).
    #[must_use]
    pub fn quartic(&self) -> &Quartic<T, D> {
        &self.curve
    }
}
