//! [`MotionCurve`]: the evaluation of a spline motion, whichever construction made its
//! segments, and [`Motion`], a motion in borrowed storage.
//!
//! The motion is `y* = c̄(t) · y · c(t)_e` (eq. (18), with the bar restored, ERRATA E2),
//! evaluated as matrices by eq. (7) ([`crate::algebra::kernel`]).

use crate::algebra::kernel::{
    matrix_into, matrix_of, project_onto_quadric, spatial_twist, to_body,
};
use crate::motion::cursor::Cursor;
use crate::{Biquaternion, Displacement, Error, ImageKind, Real, Result, Segment, Twist};

/// Evaluation of a spline motion: implemented by the owning [`crate::MotionSpline`] and by
/// the borrowed [`Motion`]. Nothing here allocates.
pub trait MotionCurve<T: Real> {
    /// The segments, in order of their parameter intervals.
    fn segments(&self) -> &[Segment<T>];

    /// The kinematic image the motion was built on.
    fn image(&self) -> ImageKind;

    /// `(t_0, t_n)`.
    fn parameter_range(&self) -> (T, T) {
        let s = self.segments();
        match (s.first(), s.last()) {
            (Some(a), Some(b)) => (a.knots[0], b.knots[2]),
            _ => (T::ZERO, T::ZERO),
        }
    }

    /// The index of the segment whose interval contains `t`: segment `i` covers
    /// `[t_{2i}, t_{2i+2})`, the last one also its end (at a joint the right-hand segment
    /// is used, which matters for twists of a GC¹ motion).
    ///
    /// Parameters outside `[t_0, t_n]` are an error (no extrapolation), except for a slack
    /// of a few ulps at the ends.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    fn segment_index(&self, t: T) -> Result<usize> {
        let s = self.segments();
        let (t0, tn) = self.parameter_range();
        let slack = T::EPSILON * T::from_f64(8.0) * (t0.abs().max(tn.abs()) + (tn - t0));
        if !(t >= t0 - slack && t <= tn + slack) || s.is_empty() {
            return Err(Error::ParameterOutOfRange { value: t.to_f64() });
        }
        // The segment at t's place in the range (right at once for uniform knots) if it
        // serves t, else the binary search; both select the same segment.
        let n = s.len();
        let guess = (((t - t0) * (T::from_usize(n) / (tn - t0))).to_f64() as usize).min(n - 1);
        let serves =
            |i: usize| (i == 0 || s[i - 1].knots[2] <= t) && (i + 1 == n || t < s[i].knots[2]);
        if serves(guess) {
            return Ok(guess);
        }
        let i = s.partition_point(|seg| seg.knots[2] <= t);
        Ok(i.min(n - 1))
    }

    /// The homogeneous Study point `c(t)` of the motion, on `M6` (any scale).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    fn study(&self, t: T) -> Result<[T; 8]> {
        let i = self.segment_index(t)?;
        Ok(self.segments()[i].study(t))
    }

    /// The Study point `c(t)` normalised (`|p| = 1`, pivot positive).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    fn study_point(&self, t: T) -> Result<Biquaternion<T>> {
        Biquaternion::from_array(self.study(t)?).normalized()
    }

    /// The pose `γ(t)`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    fn displacement(&self, t: T) -> Result<Displacement<T>> {
        Biquaternion::from_array(curve_point(self, t)?).to_displacement()
    }

    /// The pose `γ(t)` as the usual matrix `[[R, p], [0, 0, 0, 1]]`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    fn matrix(&self, t: T) -> Result<[[T; 4]; 4]> {
        matrix_of(&curve_point(self, t)?)
    }

    /// The spatial twist at `t` from the exact derivative of `c`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    fn twist(&self, t: T) -> Result<Twist<T>> {
        let i = self.segment_index(t)?;
        let (c, dc) = self.segments()[i].study_with_derivative(t);
        spatial_twist(&c, &dc)
    }

    /// The body twist at `t` (velocities in the moving frame).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    fn body_twist(&self, t: T) -> Result<Twist<T>> {
        let i = self.segment_index(t)?;
        let (c, dc) = self.segments()[i].study_with_derivative(t);
        let xi = spatial_twist(&c, &dc)?;
        let pose = Biquaternion::from_array(c).to_displacement()?;
        Ok(to_body(&pose, &xi))
    }

    /// The position at `t` of the body point `x`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    fn point(&self, t: T, x: [T; 3]) -> Result<[T; 3]> {
        // Through the pose matrix, as `points_into` does: the same numbers.
        let m = matrix_of(&curve_point(self, t)?)?;
        Ok([
            m[0][0] * x[0] + m[0][1] * x[1] + m[0][2] * x[2] + m[0][3],
            m[1][0] * x[0] + m[1][1] * x[1] + m[1][2] * x[2] + m[1][3],
            m[2][0] * x[0] + m[2][1] * x[1] + m[2][2] * x[2] + m[2][3],
        ])
    }

    /// Evaluate the poses at every `ts[k]` into `out[k]` (sorted or not; sorted input skips
    /// the segment search).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`], and the first error of [`MotionCurve::matrix`]; `out` is
    /// then partly written.
    fn matrices_into(&self, ts: &[T], out: &mut [[[T; 4]; 4]]) -> Result<()> {
        if ts.len() != out.len() {
            return Err(Error::LengthMismatch {
                expected: ts.len(),
                got: out.len(),
            });
        }
        let Some(mut cursor) = Cursor::new(self) else {
            return no_segments(ts);
        };
        for (t, o) in ts.iter().zip(out.iter_mut()) {
            matrix_into(&cursor.eval(*t)?, o)?;
        }
        Ok(())
    }

    /// Evaluate the homogeneous Study points (on `M6`) at every `ts[k]` into `out[k]`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`], [`Error::ParameterOutOfRange`].
    fn study_into(&self, ts: &[T], out: &mut [[T; 8]]) -> Result<()> {
        if ts.len() != out.len() {
            return Err(Error::LengthMismatch {
                expected: ts.len(),
                got: out.len(),
            });
        }
        let Some(mut cursor) = Cursor::new(self) else {
            return no_segments(ts);
        };
        for (t, o) in ts.iter().zip(out.iter_mut()) {
            *o = project_onto_quadric(&cursor.eval(*t)?);
        }
        Ok(())
    }

    /// Evaluate the twists (`body = false`: spatial) at every `ts[k]` into `out[k]`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`], [`Error::ParameterOutOfRange`],
    /// [`Error::OnExceptionalSpace`].
    fn twists_into(&self, ts: &[T], body: bool, out: &mut [Twist<T>]) -> Result<()> {
        if ts.len() != out.len() {
            return Err(Error::LengthMismatch {
                expected: ts.len(),
                got: out.len(),
            });
        }
        let Some(mut cursor) = Cursor::new(self) else {
            return no_segments(ts);
        };
        for (t, o) in ts.iter().zip(out.iter_mut()) {
            let t = *t;
            let (c, dc) = cursor.piece(t)?.eval_projective_with_derivative(t);
            let xi = spatial_twist(&c, &dc)?;
            *o = if body {
                to_body(&Biquaternion::from_array(c).to_displacement()?, &xi)
            } else {
                xi
            };
        }
        Ok(())
    }

    /// The paths of the body points `xs` at the parameters `ts`: `out[k * xs.len() + j]` is
    /// point `j` at `ts[k]`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`], [`Error::ParameterOutOfRange`],
    /// [`Error::OnExceptionalSpace`].
    fn points_into(&self, ts: &[T], xs: &[[T; 3]], out: &mut [[T; 3]]) -> Result<()> {
        let expected = ts.len().saturating_mul(xs.len());
        if ts.len().checked_mul(xs.len()) != Some(out.len()) {
            return Err(Error::LengthMismatch {
                expected,
                got: out.len(),
            });
        }
        if xs.is_empty() {
            return Ok(());
        }
        let Some(mut cursor) = Cursor::new(self) else {
            return no_segments(ts);
        };
        let mut m = [[T::ZERO; 4]; 4];
        for (t, row) in ts.iter().zip(out.chunks_exact_mut(xs.len())) {
            matrix_into(&cursor.eval(*t)?, &mut m)?;
            for (x, o) in xs.iter().zip(row.iter_mut()) {
                *o = [
                    m[0][0] * x[0] + m[0][1] * x[1] + m[0][2] * x[2] + m[0][3],
                    m[1][0] * x[0] + m[1][1] * x[1] + m[1][2] * x[2] + m[1][3],
                    m[2][0] * x[0] + m[2][1] * x[1] + m[2][2] * x[2] + m[2][3],
                ];
            }
        }
        Ok(())
    }
}

/// The point of the segments' curve at `t`, not projected onto `M6`: what the eq. (7) kernel
/// reads (it gives the projection's pose), as the batch functions do.
fn curve_point<T: Real, M: MotionCurve<T> + ?Sized>(m: &M, t: T) -> Result<[T; 8]> {
    let i = m.segment_index(t)?;
    let s = &m.segments()[i];
    Ok(s.piece(t).eval_projective(t))
}

/// What the batch functions return for a motion without segments: every parameter is out of
/// range.
fn no_segments<T: Real>(ts: &[T]) -> Result<()> {
    match ts.first() {
        Some(t) => Err(Error::ParameterOutOfRange { value: t.to_f64() }),
        None => Ok(()),
    }
}

/// A spline motion in borrowed storage: the result of [`build_motion_into`](crate::build_motion_into) (no allocation).
#[derive(Clone, Copy, Debug)]
pub struct Motion<'a, T> {
    pub(crate) segments: &'a [Segment<T>],
    pub(crate) image: ImageKind,
}

impl<'a, T: Real> Motion<'a, T> {
    /// A view of already built segments.
    #[must_use]
    pub fn from_segments(segments: &'a [Segment<T>], image: ImageKind) -> Self {
        Self { segments, image }
    }
}

impl<T: Real> MotionCurve<T> for Motion<'_, T> {
    fn segments(&self) -> &[Segment<T>] {
        self.segments
    }
    fn image(&self) -> ImageKind {
        self.image
    }
}
