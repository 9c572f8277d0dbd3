//! One piece of a spline motion: a quartic QB-curve in Study coordinates, with its exact
//! rational forms for CAGD export.

use crate::algebra::kernel::{matrix_of, project_onto_quadric, spatial_twist};
use crate::geometry::quartic::{BINOM4, Quartic};
use crate::{Biquaternion, Real, Result, Twist};

/// One segment of a spline motion: the QB-curve `C_i` over `[t_{2i}, t_{2i+2}]`, carried to
/// Study coordinates (`P^7`) whatever kinematic image it was built on.
///
/// It is stored as two Bézier quartics split at the interpolated middle parameter
/// `t_{2i+1}` (so that every input pose is the end point of a piece and is reproduced without
/// cancellation), plus the paper's five control points. Memory: 129 scalars, 1032 bytes in
/// f64, 516 in f32.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "crate::features::serde_forms::SegmentForm<T>",
        into = "crate::features::serde_forms::SegmentForm<T>",
        bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned"
    )
)]
pub struct Segment<T> {
    pub(crate) knots: [T; 3],
    pub(crate) pieces: [Quartic<T, 8>; 2],
    pub(crate) control_points: [[T; 8]; 5],
}

/// `C(8, k)`.
const BINOM8: [f64; 9] = [1.0, 8.0, 28.0, 56.0, 70.0, 56.0, 28.0, 8.0, 1.0];

impl<T: Real> Segment<T> {
    /// The length of [`Segment::to_flat`]: 127 scalars.
    pub const FLAT_LEN: usize = 127;

    /// The segment as a flat, `const`-friendly array: the three knots, then per piece its
    /// start, end and the 40 coefficients `C(4, i) b_i` (row by row), then the 40 control-point
    /// coordinates. Generate it on a desktop, include it as a `static` on a microcontroller,
    /// and read it back with [`Segment::from_flat`] (exact).
    #[must_use]
    pub fn to_flat(&self) -> [T; 127] {
        let mut out = [T::ZERO; 127];
        let mut k = 0;
        let mut push = |v: T| {
            out[k] = v;
            k += 1;
        };
        self.knots.iter().for_each(|v| push(*v));
        for p in &self.pieces {
            push(p.start);
            push(p.end);
            p.weighted.iter().flatten().for_each(|v| push(*v));
        }
        self.control_points.iter().flatten().for_each(|v| push(*v));
        out
    }

    /// The segment of a flat array from [`Segment::to_flat`], validated (finite, increasing
    /// knots, pieces covering them).
    ///
    /// # Errors
    /// [`crate::Error::InvalidData`].
    pub fn from_flat(a: &[T; 127]) -> crate::Result<Self> {
        let knots = [a[0], a[1], a[2]];
        let piece = |o: usize| Quartic {
            start: a[o],
            end: a[o + 1],
            inv_span: T::ONE / (a[o + 1] - a[o]),
            weighted: core::array::from_fn(|i| core::array::from_fn(|j| a[o + 2 + 8 * i + j])),
        };
        let pieces = [piece(3), piece(45)];
        let control_points = core::array::from_fn(|i| core::array::from_fn(|j| a[87 + 8 * i + j]));
        if !(a.iter().all(|v| v.is_finite()) && knots[0] < knots[1] && knots[1] < knots[2]) {
            return Err(crate::Error::InvalidData {
                reason: "segment values must be finite with increasing knots",
            });
        }
        if pieces[0].start != knots[0]
            || pieces[0].end != knots[1]
            || pieces[1].start != knots[1]
            || pieces[1].end != knots[2]
        {
            return Err(crate::Error::InvalidData {
                reason: "segment pieces must cover its knots",
            });
        }
        Ok(Self {
            knots,
            pieces,
            control_points,
        })
    }

    /// `(t_{2i}, t_{2i+1}, t_{2i+2})`: start, interpolated middle, end.
    #[inline]
    #[must_use]
    pub fn knots(&self) -> [T; 3] {
        self.knots
    }

    /// The paper's control points `A_{i,0} … A_{i,4}` of the QB-curve, in Study coordinates
    /// (homogeneous; any scale).
    #[must_use]
    pub fn control_points(&self) -> &[[T; 8]; 5] {
        &self.control_points
    }

    /// The two Bézier pieces of the evaluation form, over `[t_{2i}, t_{2i+1}]` and
    /// `[t_{2i+1}, t_{2i+2}]`.
    #[must_use]
    pub fn pieces(&self) -> &[Quartic<T, 8>; 2] {
        &self.pieces
    }

    /// The piece covering `t` (`t < t_{2i+1}`: the first).
    #[inline]
    #[must_use]
    pub fn piece(&self, t: T) -> &Quartic<T, 8> {
        if t < self.knots[1] {
            &self.pieces[0]
        } else {
            &self.pieces[1]
        }
    }

    /// The homogeneous Study point of the motion at `t`, on `M6` (up to a positive factor, see
    /// [`Quartic`]): the piece's point projected from `G^u` (the identity for pieces on `M6`).
    #[inline]
    #[must_use]
    pub fn study(&self, t: T) -> [T; 8] {
        project_onto_quadric(&self.piece(t).eval_projective(t))
    }

    /// The piece's homogeneous point at `t` and its derivative, up to one positive factor (for
    /// a construction in the image space, not projected: poses and twists come from it through
    /// the eq. (7) kernel all the same).
    #[inline]
    #[must_use]
    pub fn study_with_derivative(&self, t: T) -> ([T; 8], [T; 8]) {
        self.piece(t).eval_projective_with_derivative(t)
    }

    /// The Bézier control points of the quartic `c(t)` in `P^7` over the whole segment
    /// `[t_{2i}, t_{2i+2}]`: the segment as one exact rational curve, ready for export
    /// (obtained from the first piece by blossoming).
    #[must_use]
    pub fn bezier_points(&self) -> [[T; 8]; 5] {
        self.pieces[0].bezier_points_over(self.knots[0], self.knots[2])
    }

    /// The two pieces' Bézier control points (the accurate exact form: each piece is the
    /// quartic of the segment restricted to half of it).
    #[must_use]
    pub fn bezier_pieces(&self) -> [[[T; 8]; 5]; 2] {
        [
            self.pieces[0].bezier_points(),
            self.pieces[1].bezier_points(),
        ]
    }

    /// The path of the body point `x` during this segment as an exact rational Bézier curve
    /// of degree 8 in `P^3`: homogeneous control points `(w, w x, w y, w z)` over the
    /// segment's interval (eq. (8) is quadratic in `c`, and `c` is quartic).
    ///
    /// ```
    /// use study_core::{Displacement, MotionSpline, MotionOptions, MotionCurve};
    /// let poses: Vec<_> = (0..5)
    ///     .map(|i| Displacement::from_axis_angle([1.0, 0.5, 0.2], 0.3 * i as f64, [i as f64, 0.1 * (i * i) as f64, 0.0]).unwrap())
    ///     .collect();
    /// let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    /// let s = &m.segments()[0];
    /// let b = s.point_path_bezier([0.5, 0.0, 0.0]);
    /// // The first control point is the point in pose 0.
    /// let p = poses[0].transform_point([0.5, 0.0, 0.0]);
    /// assert!((0..3).all(|k| (b[0][k + 1] / b[0][0] - p[k]).abs() < 1e-12));
    /// ```
    #[must_use]
    pub fn point_path_bezier(&self, x: [T; 3]) -> [[T; 4]; 9] {
        let b = self.bezier_points();
        let hx = [T::ONE, x[0], x[1], x[2]];
        let quad = |a: &[T; 8]| Biquaternion::from_array(*a).act_homogeneous(hx);
        let mut out = [[T::ZERO; 4]; 9];
        for i in 0..5 {
            for j in 0..5 {
                // Polarised quadratic form: h(b_i, b_j) = (Q(b_i + b_j) - Q(b_i) - Q(b_j)) / 2.
                let h = if i == j {
                    quad(&b[i])
                } else {
                    let mut s = [T::ZERO; 8];
                    for k in 0..8 {
                        s[k] = b[i][k] + b[j][k];
                    }
                    let (qs, qi, qj) = (quad(&s), quad(&b[i]), quad(&b[j]));
                    [0, 1, 2, 3].map(|k| (qs[k] - qi[k] - qj[k]) * T::HALF)
                };
                let w = T::from_f64(BINOM4[i] * BINOM4[j] / BINOM8[i + j]);
                for k in 0..4 {
                    out[i + j][k] += w * h[k];
                }
            }
        }
        out
    }
}
impl<T: Real> Segment<T> {
    /// The pose matrix of this segment's curve at `t` (also just outside its interval:
    /// the one-sided limits at a joint are `segments[i].matrix(t)` and
    /// `segments[i + 1].matrix(t)`).
    ///
    /// # Errors
    /// [`Error::OnExceptionalSpace`](crate::Error::OnExceptionalSpace).
    pub fn matrix(&self, t: T) -> Result<[[T; 4]; 4]> {
        matrix_of(&self.piece(t).eval_projective(t))
    }

    /// The spatial twist of this segment's motion at `t` (one-sided at the joints).
    ///
    /// # Errors
    /// [`Error::OnExceptionalSpace`](crate::Error::OnExceptionalSpace).
    pub fn twist(&self, t: T) -> Result<Twist<T>> {
        let (c, dc) = self.study_with_derivative(t);
        spatial_twist(&c, &dc)
    }

    /// An all-zero segment to fill storage for [`build_motion_into`](crate::build_motion_into) (not a valid segment).
    #[must_use]
    pub fn placeholder() -> Self {
        Self {
            knots: [T::ZERO; 3],
            pieces: [Quartic {
                start: T::ZERO,
                end: T::ZERO,
                inv_span: T::ZERO,
                weighted: [[T::ZERO; 8]; 5],
            }; 2],
            control_points: [[T::ZERO; 8]; 5],
        }
    }
}
