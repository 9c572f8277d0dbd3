//! One segment of a spline motion, as every construction emits it: Bézier pieces in Study
//! coordinates, with the construction's control points and the exact rational forms for CAGD
//! export.

use crate::algebra::kernel::{matrix_of, project_onto_quadric, spatial_twist};
use crate::geometry::bezier::{BezierCurve, binomial, multiply, split_cubic};
use crate::geometry::quartic::{Quartic, unit_scale};
use crate::{Biquaternion, Real, Result, Twist};

/// Which construction made a segment (and so what its control points are).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum Method {
    /// The C² cubic spline in the image space ([`crate::construct::cubic`]), the default:
    /// a segment is one cubic over `[t_i, t_{i+1}]`, off `M6`, made a motion by eq. (7).
    #[default]
    Cubic,
    /// The paper's Algorithm 1 ([`crate::construct::algorithm1`]): a segment is one quartic
    /// QB-curve on `M6` over `[t_{2i}, t_{2i+2}]`.
    Qb,
}

impl Method {
    /// The degree of a segment's curve in `P^7`: 3 or 4.
    #[must_use]
    pub const fn degree(self) -> usize {
        match self {
            Method::Cubic => 3,
            Method::Qb => 4,
        }
    }

    /// The name used in options and saved motions: `"cubic"` or `"qb"`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Method::Cubic => "cubic",
            Method::Qb => "qb",
        }
    }
}

/// One segment of a spline motion, carried to Study coordinates (`P^7`) whatever construction
/// and kinematic image made it.
///
/// - [`Method::Qb`]: the QB-curve `C_i` of Algorithm 1 over `[t_{2i}, t_{2i+2}]`, stored as two
///   Bézier quartics split at the interpolated middle parameter `t_{2i+1}` (so that every input
///   pose is the end point of a piece and is reproduced without cancellation); its control
///   points are the paper's `A_{i,0} … A_{i,4}`.
/// - [`Method::Cubic`]: the cubic over `[t_i, t_{i+1}]`, split at the middle of the interval
///   into two pieces stored at degree 3 (so that both constructions are evaluated by the same
///   code, the cubic with one Horner step fewer); its control points are the cubic's Bézier
///   points `b_0 … b_3`. The curve is off `M6`; eq. (7) gives the pose of its projection from
///   `G^u`.
///
/// Memory: 129 scalars, the degree of each piece and a tag: 1056 bytes in f64, 528 in f32.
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
    /// Five for [`Method::Qb`]; four (and a zero) for [`Method::Cubic`].
    pub(crate) control_points: [[T; 8]; 5],
    pub(crate) method: Method,
}

impl<T: Real> Segment<T> {
    /// The length of [`Segment::to_flat`]: 128 scalars.
    pub const FLAT_LEN: usize = 128;

    /// The segment as a flat, `const`-friendly array: the three knots, then per piece its
    /// start, end and the 40 coefficients `C(4, i) b_i` of the piece as a quartic (row by row;
    /// a cubic piece degree-elevated), then the 40 control-point coordinates, then the degree
    /// of the construction (4: [`Method::Qb`], 3: [`Method::Cubic`]). Generate it on a desktop,
    /// include it as a `static` on a microcontroller, and read it back with
    /// [`Segment::from_flat`] (exact: a cubic segment is rebuilt from its control points, as
    /// the construction builds it).
    #[must_use]
    pub fn to_flat(&self) -> [T; 128] {
        let mut out = [T::ZERO; 128];
        let mut k = 0;
        let mut push = |v: T| {
            out[k] = v;
            k += 1;
        };
        self.knots.iter().for_each(|v| push(*v));
        for (p, w) in self.pieces.iter().zip(self.saved_coefficients()) {
            push(p.start);
            push(p.end);
            w.iter().flatten().for_each(|v| push(*v));
        }
        self.control_points.iter().flatten().for_each(|v| push(*v));
        push(T::from_usize(self.method.degree()));
        out
    }

    /// The segment of a flat array from [`Segment::to_flat`], validated (finite, increasing
    /// knots, pieces covering them, a known construction).
    ///
    /// # Errors
    /// [`crate::Error::InvalidData`].
    pub fn from_flat(a: &[T; 128]) -> crate::Result<Self> {
        let knots = [a[0], a[1], a[2]];
        let piece = |o: usize| Quartic {
            start: a[o],
            end: a[o + 1],
            inv_span: T::ONE / (a[o + 1] - a[o]),
            weighted: core::array::from_fn(|i| core::array::from_fn(|j| a[o + 2 + 8 * i + j])),
            cubic: false,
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
        match a[127].to_f64() {
            3.0 => Self::cubic(
                &control_points,
                knots,
                [&pieces[0].weighted, &pieces[1].weighted],
            ),
            4.0 => Ok(Self {
                knots,
                pieces,
                control_points,
                method: Method::Qb,
            }),
            _ => Err(crate::Error::InvalidData {
                reason: "the last value of a flat segment must be its degree, 3 or 4",
            }),
        }
    }

    /// The segment of the cubic construction with the Bézier points `control_points` over
    /// `[knots[0], knots[2]]`, rebuilt exactly as the construction builds it (what
    /// [`Segment::from_flat`] and the serde form read), and checked against the saved
    /// coefficients of its pieces ([`Segment::saved_coefficients`]).
    ///
    /// # Errors
    /// [`crate::Error::InvalidData`] if `knots[1]` is not the middle of the interval, the
    /// fifth control point is not zero, or the coefficients are not the cubic's.
    pub(crate) fn cubic(
        control_points: &[[T; 8]; 5],
        knots: [T; 3],
        coefficients: [&[[T; 8]; 5]; 2],
    ) -> crate::Result<Self> {
        let mut s = Self::placeholder();
        s.set_cubic(
            &core::array::from_fn(|i| control_points[i]),
            knots[0],
            knots[2],
        );
        if s.knots != knots || control_points[4] != [T::ZERO; 8] {
            return Err(crate::Error::InvalidData {
                reason: "a cubic segment's middle knot must halve its interval, \
                         and its fifth control point be zero",
            });
        }
        let saved = s.saved_coefficients();
        if *coefficients[0] != saved[0] || *coefficients[1] != saved[1] {
            return Err(crate::Error::InvalidData {
                reason: "a cubic segment's piece coefficients differ from its control points'",
            });
        }
        Ok(s)
    }

    /// The coefficients `C(4, i) b_i` of both pieces as quartics, as [`Segment::to_flat`] and
    /// saved motions hold them: the stored ones for [`Method::Qb`]; for [`Method::Cubic`] its
    /// halves degree-elevated from the control points (computed as version 0.1.0 stored them,
    /// so that saved files do not change; evaluation uses the halves at degree 3).
    pub(crate) fn saved_coefficients(&self) -> [[[T; 8]; 5]; 2] {
        match self.method {
            Method::Qb => [self.pieces[0].weighted, self.pieces[1].weighted],
            Method::Cubic => {
                let b: [[T; 8]; 4] = core::array::from_fn(|i| self.control_points[i]);
                let scale = unit_scale(&b);
                split_cubic(&b).map(|h| Quartic::elevated_cubic_weights(&h, scale))
            }
        }
    }

    /// Set this segment to the cubic with Bézier points `b` over `[t0, t1]` (the cubic
    /// construction's segment): its halves at degree 3, split at the middle of the interval,
    /// both with one scale (the largest control coordinate of the cubic becomes 1; the
    /// halves' points are convex combinations of the cubic's, so none exceeds 1).
    pub(crate) fn set_cubic(&mut self, b: &[[T; 8]; 4], t0: T, t1: T) {
        let scale = unit_scale(b);
        let mid = t0 + (t1 - t0) * T::HALF;
        let [l, r] = split_cubic(b);
        self.knots = [t0, mid, t1];
        self.pieces[0].set_cubic(t0, mid, &l, scale);
        self.pieces[1].set_cubic(mid, t1, &r, scale);
        self.control_points[..4].copy_from_slice(b);
        self.control_points[4] = [T::ZERO; 8];
        self.method = Method::Cubic;
    }

    /// The construction that made this segment.
    #[inline]
    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    /// The start, the middle and the end of the segment: `(t_{2i}, t_{2i+1}, t_{2i+2})` for
    /// [`Method::Qb`] (the middle interpolates a pose), `(t_i, (t_i + t_{i+1}) / 2, t_{i+1})`
    /// for [`Method::Cubic`].
    #[inline]
    #[must_use]
    pub fn knots(&self) -> [T; 3] {
        self.knots
    }

    /// The construction's control points in Study coordinates (homogeneous; any scale): the
    /// paper's `A_{i,0} … A_{i,4}` of the QB-curve ([`Method::Qb`]), or the cubic's Bézier
    /// points `b_0 … b_3` over the segment ([`Method::Cubic`]).
    #[must_use]
    pub fn control_points(&self) -> &[[T; 8]] {
        match self.method {
            Method::Qb => &self.control_points,
            Method::Cubic => &self.control_points[..4],
        }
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

    /// The Bézier control points of the segment's curve `c(t)` in `P^7` over the whole
    /// segment as a quartic (for [`Method::Cubic`], the cubic degree-elevated): one exact
    /// rational curve (obtained from the first piece by blossoming).
    #[must_use]
    pub fn bezier_points(&self) -> [[T; 8]; 5] {
        self.pieces[0].bezier_points_over(self.knots[0], self.knots[2])
    }

    /// The segment's curve `c(t)` in `P^7` at its own degree (3 or 4, [`Method::degree`]),
    /// over the segment's interval. For [`Method::Qb`] it lies on `M6`; for
    /// [`Method::Cubic`] it does not, and [`Segment::curve_on_quadric`] is the motion's curve.
    #[must_use]
    pub fn bezier_curve(&self) -> BezierCurve<T, 8> {
        match self.method {
            Method::Qb => BezierCurve::new(&self.bezier_points()),
            Method::Cubic => BezierCurve::new(&self.control_points[..4]),
        }
    }

    /// The motion's curve on Study's quadric `M6` as an exact rational Bézier curve over the
    /// segment: the QB-curve itself (degree 4), or for [`Method::Cubic`] the projection from
    /// `G^u` of the cubic `c = p + d e`, `|p|² c - (p·d) (0, p)` (degree 9, ERRATA section 4).
    ///
    /// ```
    /// use study_core::{Displacement, MotionCurve, MotionOptions, MotionSpline};
    /// let poses: Vec<_> = (0..4)
    ///     .map(|i| Displacement::from_axis_angle([1.0, 0.5, 0.2], 0.4 * i as f64, [i as f64, 0.0, 0.3]).unwrap())
    ///     .collect();
    /// let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    /// let curve = m.segments()[1].curve_on_quadric();
    /// assert_eq!(curve.degree(), 9);
    /// // On the quadric at every parameter, and the same pose as the motion.
    /// let c = curve.eval(0.3);
    /// assert!(study_core::algebra::study::bilinear(&c, &c).abs() < 1e-12 * c.iter().map(|v| v * v).sum::<f64>());
    /// let pose = study_core::Biquaternion::from_array(c).to_displacement().unwrap();
    /// assert!(pose.approx_eq(&m.displacement(1.3).unwrap(), 1e-12));
    /// ```
    #[must_use]
    pub fn curve_on_quadric(&self) -> BezierCurve<T, 8> {
        let b = self.bezier_curve();
        if self.method == Method::Qb {
            return b;
        }
        let b = b.points();
        // |p|² and p·d as degree-6 Bernstein polynomials.
        let mut pp = [[T::ZERO; 1]; 7];
        let mut pd = [[T::ZERO; 1]; 7];
        for i in 0..4 {
            for j in 0..4 {
                let w = T::from_f64(binomial(3, i) * binomial(3, j) / binomial(6, i + j));
                let (mut sp, mut sd) = (T::ZERO, T::ZERO);
                for k in 0..4 {
                    sp += b[i][k] * b[j][k];
                    sd += b[i][k] * b[j][k + 4];
                }
                pp[i + j][0] += w * sp;
                pd[i + j][0] += w * sd;
            }
        }
        let primal: [[T; 8]; 4] = core::array::from_fn(|i| {
            [
                T::ZERO,
                T::ZERO,
                T::ZERO,
                T::ZERO,
                b[i][0],
                b[i][1],
                b[i][2],
                b[i][3],
            ]
        });
        let mut first = [[T::ZERO; 8]; 10];
        let mut second = [[T::ZERO; 8]; 10];
        multiply(&pp.map(|v| v[0]), b, &mut first);
        multiply(&pd.map(|v| v[0]), &primal, &mut second);
        let out: [[T; 8]; 10] =
            core::array::from_fn(|k| core::array::from_fn(|c| first[k][c] - second[k][c]));
        BezierCurve::new(&out)
    }

    /// For [`Method::Cubic`], the whole segment's cubic Bézier points (over the whole knot
    /// interval), for bounds over all of it; `None` for [`Method::Qb`].
    pub(crate) fn whole_cubic(&self) -> Option<[[T; 8]; 4]> {
        (self.method == Method::Cubic).then(|| core::array::from_fn(|i| self.control_points[i]))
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
    /// in `P^3`: homogeneous control points `(w, w x, w y, w z)` over the segment's interval.
    /// Eq. (8) is quadratic in `c`, so the degree is 8 for a QB-curve and 6 for a cubic (the
    /// action reads only what the projection onto `M6` keeps, so the cubic itself serves).
    ///
    /// ```
    /// use study_core::{Displacement, MotionSpline, MotionOptions, MotionCurve};
    /// let poses: Vec<_> = (0..5)
    ///     .map(|i| Displacement::from_axis_angle([1.0, 0.5, 0.2], 0.3 * i as f64, [i as f64, 0.1 * (i * i) as f64, 0.0]).unwrap())
    ///     .collect();
    /// let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    /// let s = &m.segments()[0];
    /// let path = s.point_path_bezier([0.5, 0.0, 0.0]);
    /// assert_eq!(path.degree(), 6);
    /// // The first control point is the point in pose 0.
    /// let b = path.points();
    /// let p = poses[0].transform_point([0.5, 0.0, 0.0]);
    /// assert!((0..3).all(|k| (b[0][k + 1] / b[0][0] - p[k]).abs() < 1e-12));
    /// ```
    #[must_use]
    pub fn point_path_bezier(&self, x: [T; 3]) -> BezierCurve<T, 4> {
        let curve = self.bezier_curve();
        let b = curve.points();
        let n = curve.degree();
        let hx = [T::ONE, x[0], x[1], x[2]];
        let quad = |a: &[T; 8]| Biquaternion::from_array(*a).act_homogeneous(hx);
        let mut out = [[T::ZERO; 4]; 9];
        for i in 0..=n {
            for j in 0..=n {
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
                let w = T::from_f64(binomial(n, i) * binomial(n, j) / binomial(2 * n, i + j));
                for k in 0..4 {
                    out[i + j][k] += w * h[k];
                }
            }
        }
        BezierCurve::new(&out[..=2 * n])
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
                cubic: false,
            }; 2],
            control_points: [[T::ZERO; 8]; 5],
            method: Method::Qb,
        }
    }
}
