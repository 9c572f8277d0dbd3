//! The motion-interpolation procedure (MIP) of section 4: poses in, a rational spline motion
//! out, and its evaluation.
//!
//! 1. Map the poses onto the kinematic image: Study's quadric `M6` (eqs. (4), (5)) for
//!    general data, the sphere `S^3` for poses turning about one point, the cylinder `Z^3`
//!    for planar poses ([`crate::image`]).
//! 2. Build the spline curve by Algorithm 1 ([`crate::spline`]).
//! 3. The motion is `y* = c̄(t) · y · c(t)_e` (eq. (18), with the bar restored, ERRATA E2),
//!    evaluated as matrices by eq. (7).
//!
//! (RM) every segment is a rational motion (of degree 8 in the point paths); (CTI) the motion
//! of the poses `F T_i G` is `F γ(t) G`: only the projective structure of the quadric is used.

use crate::image::{
    CanonicalFrame, Canonicalizer, PoseStatistics, detect_with, fit_plane_with, fit_sphere_with,
    length_scale, study_frame_with,
};
use crate::quadric::{Cylinder, KinematicImage, Sphere, StudyQuadric};
use crate::quartic::Quartic;
use crate::spline::{SplineOptions, algorithm1, check_parameters, default_condition_tolerance};
use crate::{
    Biquaternion, Continuity, Displacement, Error, FrameChange, ImageKind, Point, QbCurve, Real,
    Relation, Result, Segment, Twist,
};
use core::cell::Cell;

/// Which kinematic image to build the motion on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum ImageChoice {
    /// The sphere if the poses turn about a common point, the cylinder if they are planar,
    /// Study's quadric otherwise (the default).
    #[default]
    Auto,
    /// Study's quadric `M6`; fails with [`Error::Conjugate`] on spherical or planar data.
    Study,
    /// The sphere `S^3`; fails with [`Error::ImageMismatch`] unless the poses turn about a
    /// common point.
    Sphere,
    /// The cylinder `Z^3`; fails with [`Error::ImageMismatch`] unless the poses are planar.
    Cylinder,
}

/// Everything that shapes a motion besides the poses and parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionOptions<'a, T> {
    /// Continuity of the default design parameters (C¹ by default).
    pub continuity: Continuity,
    /// Per joint `i`, `[s_{i,3}, s_{i+1,1}]`; `None` for the defaults.
    pub design_parameters: Option<&'a [[T; 2]]>,
    /// The poses of the end control points `A_{0,1}` and `A_{n/2-1,3}`; `None` for the
    /// defaults (on the first and last conic at the middle of the end intervals).
    pub end_poses: Option<[Displacement<T>; 2]>,
    /// The kinematic image.
    pub image: ImageChoice,
    /// Relative tolerance of the conditions (17).
    pub tolerance: T,
    /// Relative tolerance of the recognition of spherical and planar data.
    pub image_tolerance: T,
    /// Reject a motion whose [`Quality::speed_ratio`](crate::Quality) exceeds this limit in
    /// any segment ([`Error::MotionSwings`]); `None` accepts every motion that Algorithm 1
    /// builds. Default: `Some(25)`.
    ///
    /// Algorithm 1 on Study's quadric builds a loop (a fast extra turn of the moving body)
    /// where the relative screws of consecutive poses change handedness, because the
    /// weights `<a_i, a_j>` change sign there; the conditions (17) only exclude their
    /// vanishing. This limit catches it.
    ///
    /// The check costs little on well-behaved data: a bound from each piece's Bernstein
    /// coefficients settles most segments, and only the others are sampled (16 samples per
    /// knot interval, [`Segment::quality`]); the verdict is that of the samples either way.
    pub max_speed_ratio: Option<T>,
}

impl<T: Real> Default for MotionOptions<'_, T> {
    fn default() -> Self {
        Self {
            continuity: Continuity::C1,
            design_parameters: None,
            end_poses: None,
            image: ImageChoice::Auto,
            tolerance: default_condition_tolerance(),
            image_tolerance: T::from_f64(1e-9).max(T::EPSILON * T::from_f64(1000.0)),
            max_speed_ratio: Some(T::from_f64(crate::quality::DEFAULT_MAX_SPEED_RATIO)),
        }
    }
}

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

    /// The homogeneous Study point `c(t)` (any scale).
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
        Biquaternion::from_array(self.study(t)?).to_displacement()
    }

    /// The pose `γ(t)` as the usual matrix `[[R, p], [0, 0, 0, 1]]`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    fn matrix(&self, t: T) -> Result<[[T; 4]; 4]> {
        matrix_of(&self.study(t)?)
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
        Biquaternion::from_array(self.study(t)?).transform_point(x)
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

    /// Evaluate the homogeneous Study points at every `ts[k]` into `out[k]`.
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
            *o = cursor.eval(*t)?;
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

/// What the batch functions return for a motion without segments: every parameter is out of
/// range.
fn no_segments<T: Real>(ts: &[T]) -> Result<()> {
    match ts.first() {
        Some(t) => Err(Error::ParameterOutOfRange { value: t.to_f64() }),
        None => Ok(()),
    }
}

/// Piece lookup for the batch functions: remembers the Bézier piece of the last parameter
/// and the half-open interval of parameters it serves, so that sorted parameters cost three
/// comparisons each. A miss guesses the segment from the parameter's place in the range
/// (right at once for uniform knots, sorted or not), then tries its neighbours and the piece
/// after the last one (sorted input), then falls back to a binary search.
///
/// It selects exactly what [`MotionCurve::segment_index`] and [`Segment::piece`] select:
/// segment `i` serves `[t_{2i}, t_{2i+2})` (the first one from `t_0 - slack`, the last one up to
/// `t_n + slack` inclusive), its first piece the part below the middle knot.
struct Cursor<'a, T> {
    segments: &'a [Segment<T>],
    /// The current piece, of segment `seg`, `which` of its two.
    piece: &'a Quartic<T, 8>,
    seg: usize,
    which: usize,
    /// `[lo, hi)`: the parameters the current piece serves (the first piece's `lo` is the
    /// lower end of the range; the last piece's `hi` is infinite).
    lo: T,
    hi: T,
    /// The upper end of the accepted range, `t_n + slack` (inclusive).
    range_hi: T,
    /// The lower end, `t_0 - slack`.
    range_lo: T,
    /// `t_0` and `segments / (t_n - t_0)`: the guess of the segment index (0 if degenerate).
    t0: T,
    scale: T,
}

impl<'a, T: Real> Cursor<'a, T> {
    /// `None` for a motion without segments.
    fn new<M: MotionCurve<T> + ?Sized>(m: &'a M) -> Option<Self> {
        let segments = m.segments();
        let first = segments.first()?;
        let range = m.parameter_range();
        let slack = T::EPSILON
            * T::from_f64(8.0)
            * (range.0.abs().max(range.1.abs()) + (range.1 - range.0));
        let scale = T::from_usize(segments.len()) / (range.1 - range.0);
        let mut c = Self {
            segments,
            piece: &first.pieces[0],
            seg: 0,
            which: 0,
            lo: T::ZERO,
            hi: T::ZERO,
            range_hi: range.1 + slack,
            range_lo: range.0 - slack,
            t0: range.0,
            scale: if scale.is_finite() { scale } else { T::ZERO },
        };
        c.select(0, 0);
        Some(c)
    }

    /// Make piece `which` of segment `seg` current (`seg` must be a valid index; otherwise
    /// nothing changes).
    #[inline]
    fn select(&mut self, seg: usize, which: usize) {
        let Some(s) = self.segments.get(seg) else {
            return;
        };
        let inf = T::from_f64(f64::INFINITY);
        // The segment's own interval, as `segment_index` assigns parameters to segments.
        let seg_lo = match seg.checked_sub(1).and_then(|p| self.segments.get(p)) {
            Some(prev) => prev.knots[2],
            None => self.range_lo,
        };
        let seg_hi = if seg + 1 == self.segments.len() {
            inf
        } else {
            s.knots[2]
        };
        let mid = s.knots[1];
        // Selects rather than branches: `which` is random for unsorted input.
        let which = which & 1;
        let first = which == 0;
        let lo = if first || !(mid > seg_lo) {
            seg_lo
        } else {
            mid
        };
        let hi = if !first || !(mid < seg_hi) {
            seg_hi
        } else {
            mid
        };
        self.piece = &s.pieces[which];
        self.seg = seg;
        self.which = which;
        self.lo = lo;
        self.hi = hi;
    }

    /// Make the piece of segment `seg` that `Segment::piece` picks for `t` current; `true`
    /// if that segment serves `t`.
    #[inline(always)]
    fn try_segment(&mut self, seg: usize, t: T) -> bool {
        let which = match self.segments.get(seg) {
            Some(s) => usize::from(!(t < s.knots[1])),
            None => return false,
        };
        self.select(seg, which);
        t >= self.lo && t < self.hi
    }

    /// `true` if the current piece evaluates `t`.
    #[inline(always)]
    fn hit(&self, t: T) -> bool {
        t >= self.lo && t < self.hi && t <= self.range_hi
    }

    /// The piece that evaluates `t`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    #[inline(always)]
    fn piece(&mut self, t: T) -> Result<&'a Quartic<T, 8>> {
        if self.hit(t) {
            Ok(self.piece)
        } else {
            self.seek(t)
        }
    }

    /// The Study point at `t` ([`Segment::study`]): on a hit (sorted input) in f64 by the
    /// branching evaluation, whose branch is then predicted; otherwise (f32, or after a
    /// search: input in random order) by the branch-free one. Both give the same numbers;
    /// the choice is what measured faster here (benches/, x86-64 baseline codegen).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    #[inline(always)]
    fn eval(&mut self, t: T) -> Result<[T; 8]> {
        if self.hit(t) {
            Ok(if core::mem::size_of::<T>() == 8 {
                self.piece.eval_projective(t)
            } else {
                self.piece.eval_projective_unpredictable(t)
            })
        } else {
            Ok(self.seek(t)?.eval_projective_unpredictable(t))
        }
    }

    #[inline(never)]
    fn seek(&mut self, t: T) -> Result<&'a Quartic<T, 8>> {
        if !(t >= self.range_lo && t <= self.range_hi) {
            return Err(Error::ParameterOutOfRange { value: t.to_f64() });
        }
        let n = self.segments.len();
        let (seg, which, hi) = (self.seg, self.which, self.hi);
        // The segment at the parameter's place in the range (`as` saturates: no overflow),
        // then its neighbours.
        let guess = (((t - self.t0) * self.scale).to_f64() as usize).min(n.saturating_sub(1));
        if self.try_segment(guess, t) {
            return Ok(self.piece);
        }
        let near = if t < self.lo {
            guess.checked_sub(1)
        } else {
            guess.checked_add(1)
        };
        if let Some(g) = near
            && self.try_segment(g, t)
        {
            return Ok(self.piece);
        }
        // Sorted input: the piece after the last one.
        if t >= hi {
            let (seg, which) = if which == 0 { (seg, 1) } else { (seg + 1, 0) };
            if seg < n {
                self.select(seg, which);
                if t >= self.lo && t < self.hi {
                    return Ok(self.piece);
                }
            }
        }
        // Anything else: the binary search of `segment_index`, then `Segment::piece`.
        let i = self
            .segments
            .partition_point(|seg| seg.knots[2] <= t)
            .min(n.saturating_sub(1));
        let which = match self.segments.get(i) {
            Some(s) if t < s.knots[1] => 0,
            _ => 1,
        };
        self.select(i, which);
        Ok(self.piece)
    }
}

/// The pose matrix of a homogeneous Study point (eq. (7)), without the checks of
/// [`Biquaternion::to_displacement`] beyond `G^u`.
#[inline]
pub(crate) fn matrix_of<T: Real>(c: &[T; 8]) -> Result<[[T; 4]; 4]> {
    let mut m = [[T::ZERO; 4]; 4];
    matrix_into(c, &mut m)?;
    Ok(m)
}

/// [`matrix_of`] into the caller's matrix (the batch path: no temporary, no copy). On error
/// `out` is left unchanged.
#[inline(always)]
pub(crate) fn matrix_into<T: Real>(c: &[T; 8], out: &mut [[T; 4]; 4]) -> Result<()> {
    let [a0, a1, a2, a3, a4, a5, a6, a7] = *c;
    let m00 = a0 * a0 + a1 * a1 + a2 * a2 + a3 * a3;
    let dd = a4 * a4 + a5 * a5 + a6 * a6 + a7 * a7;
    // This also rejects an infinite or NaN `m00` (`∞ > ∞` and comparisons with NaN are
    // false; `m00, dd ≥ 0`), so `m00` needs no separate finiteness test.
    if !clear_of_gu(m00, dd) {
        return Err(Error::OnExceptionalSpace);
    }
    // Segment coefficients are normalised to magnitude 1; a point whose squares are not
    // normal numbers (with a margin of 1/ε) has cancelled away and has no pose.
    if !(m00 > T::MIN_POSITIVE / T::EPSILON) {
        return Err(Error::CurveVanishes);
    }
    let s = T::ONE / m00;
    let t = s + s;
    let p = translation_part(c, t);
    let (o, z) = (T::ONE, T::ZERO);
    // eq. (7) with m31 corrected, divided by m00 and rearranged to [[R, p], [0, 1]].
    *out = [
        [
            (a0 * a0 + a1 * a1 - a2 * a2 - a3 * a3) * s,
            t * (a1 * a2 + a0 * a3),
            t * (a3 * a1 - a0 * a2),
            p[0],
        ],
        [
            t * (a1 * a2 - a0 * a3),
            (a0 * a0 - a1 * a1 + a2 * a2 - a3 * a3) * s,
            t * (a2 * a3 + a0 * a1),
            p[1],
        ],
        [
            t * (a3 * a1 + a0 * a2),
            t * (a2 * a3 - a0 * a1),
            (a0 * a0 - a1 * a1 - a2 * a2 + a3 * a3) * s,
            p[2],
        ],
        [z, z, z, o],
    ];
    Ok(())
}

/// `true` if a Study point with `|p|² = pp`, `|d|² = dd` is clearly off `G^u` (`p = 0`):
/// `|p| > 64 ε |c|`. False for NaN and infinite `pp`.
#[inline(always)]
pub(crate) fn clear_of_gu<T: Real>(pp: T, dd: T) -> bool {
    let tiny = T::EPSILON * T::from_f64(64.0);
    pp > tiny * tiny * (pp + dd)
}

/// The translation column `(m10, m20, m30) / m00` of eq. (7), given `two_over_m00 = 2/m00`.
#[inline(always)]
pub(crate) fn translation_part<T: Real>(c: &[T; 8], two_over_m00: T) -> [T; 3] {
    let [a0, a1, a2, a3, a4, a5, a6, a7] = *c;
    let t = two_over_m00;
    // Each entry as (a_i a4 - a0 a_{i+4}) + (cross term), the terms paired. (The unpaired
    // sum was miscompiled in one release build by rustc 1.95's SLP vectoriser: BENCHMARKS.md,
    // branch repro/slp-miscompile; tests/batch.rs in release catches it.)
    [
        t * ((a1 * a4 - a0 * a5) + (a2 * a7 - a3 * a6)),
        t * ((a2 * a4 - a0 * a6) + (a3 * a5 - a1 * a7)),
        t * ((a3 * a4 - a0 * a7) + (a1 * a6 - a2 * a5)),
    ]
}

/// `vec(2 c̄' c) / |c_p|²`: the spatial twist of the curve `c` with derivative `dc`.
pub(crate) fn spatial_twist<T: Real>(c: &[T; 8], dc: &[T; 8]) -> Result<Twist<T>> {
    let a = Biquaternion::from_array(*c);
    let da = Biquaternion::from_array(*dc);
    let n = a.primal.norm_squared();
    if !clear_of_gu(n, a.dual.norm_squared()) {
        return Err(Error::OnExceptionalSpace);
    }
    let x = da.conjugate() * a;
    let s = T::TWO / n;
    let xi = Twist {
        angular: x.primal.vector().map(|v| v * s),
        linear: x.dual.vector().map(|v| v * s),
    };
    if xi.to_array().iter().all(|v| v.is_finite()) {
        Ok(xi)
    } else {
        Err(Error::Overflow)
    }
}

fn to_body<T: Real>(pose: &Displacement<T>, xi: &Twist<T>) -> Twist<T> {
    // body ω = Rᵀ ω, body v = Rᵀ ṗ with ṗ = v + ω × p.
    let p = pose.translation();
    let w = xi.angular;
    let pdot = [
        xi.linear[0] + w[1] * p[2] - w[2] * p[1],
        xi.linear[1] + w[2] * p[0] - w[0] * p[2],
        xi.linear[2] + w[0] * p[1] - w[1] * p[0],
    ];
    let inv = Displacement::from_parts_unchecked(pose.inverse().rotation(), [T::ZERO; 3]);
    Twist {
        angular: inv.transform_vector(w),
        linear: inv.transform_vector(pdot),
    }
}

/// A spline motion in borrowed storage: the result of [`build_motion_into`] (no allocation).
#[derive(Clone, Copy, Debug)]
pub struct Motion<'a, T> {
    segments: &'a [Segment<T>],
    image: ImageKind,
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

/// The image points of the poses, computed on demand, with antipodal representatives
/// aligned along the sequence (`p_i · p_{i+1} ≥ 0`). Algorithm 1 reads the points in
/// increasing order, once each, so only the last aligned point is kept; any other access
/// walks from it (or from the first point) to the point asked for.
struct ImagePoints<'a, T, I, const D: usize> {
    poses: &'a [Displacement<T>],
    frame: Canonicalizer<T>,
    /// The last point handed out, aligned, and its index (`usize::MAX`: none yet).
    last: Cell<(usize, [T; D])>,
    _image: core::marker::PhantomData<I>,
}

impl<'a, T: Real, I: KinematicImage<T, D>, const D: usize> ImagePoints<'a, T, I, D> {
    fn new(poses: &'a [Displacement<T>], frame: CanonicalFrame<T>) -> Self {
        Self {
            poses,
            frame: Canonicalizer::new(frame),
            last: Cell::new((usize::MAX, [T::ZERO; D])),
            _image: core::marker::PhantomData,
        }
    }

    /// The image point of pose `k` as computed, either representative.
    fn raw(&self, k: usize) -> [T; D] {
        I::from_study(&Biquaternion::from_displacement(
            &self.frame.apply(&self.poses[k]),
        ))
    }
}

impl<T: Real, I: KinematicImage<T, D>, const D: usize> crate::spline::PointSequence<T, D>
    for ImagePoints<'_, T, I, D>
{
    fn len(&self) -> usize {
        self.poses.len()
    }
    fn point(&self, k: usize) -> [T; D] {
        let (mut at, mut p) = self.last.get();
        // Restart from the first point (aligned by definition) when that is nearer.
        if at == usize::MAX || (k < at && k <= at - k) {
            (at, p) = (0, self.raw(0));
        }
        // The sign relation of neighbours is symmetric, so walking either way agrees.
        while at != k {
            at = if at < k { at + 1 } else { at - 1 };
            let q = self.raw(at);
            p = if I::primal(&q).dot(I::primal(&p)) < T::ZERO {
                antipode::<T, I, D>(&q)
            } else {
                q
            };
        }
        self.last.set((at, p));
        p
    }
}

/// The other representative of the same element of the subgroup: `-x` on Study's quadric
/// (the same projective point), the antipodal point on the sphere and the cylinder, whose
/// homogenising coordinate `w` stays positive.
fn antipode<T: Real, I: KinematicImage<T, D>, const D: usize>(x: &[T; D]) -> [T; D] {
    let mut y = x.map(|v| -v);
    if I::KIND != ImageKind::Study {
        y[D - 1] = x[D - 1];
    }
    y
}

/// Build the motion through `poses` at `params`, handing each segment to `emit`: the core of
/// [`crate::MotionSpline::new`] and [`build_motion_into`]. Returns the kinematic image used
/// and the number of segments.
///
/// # Errors
/// Everything [`crate::spline::algorithm1`] reports, with [`Relation`] filled in from the poses,
/// and [`Error::ImageMismatch`], [`Error::PureTranslations`] from the choice of image.
pub fn build_motion<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
    mut emit: impl FnMut(usize, Segment<T>) -> Result<()>,
) -> Result<(ImageKind, usize)> {
    if poses.len() < 3 {
        return Err(Error::TooFewPoses {
            got: poses.len(),
            need: 3,
        });
    }
    check_parameters(params, poses.len())?;
    let tol = options.image_tolerance;
    let stats = PoseStatistics::new(poses);
    let length = stats.unit_of_length();
    let frame = match options.image {
        ImageChoice::Auto => detect_with(poses, tol, &stats)?,
        ImageChoice::Study => study_frame_with(&stats),
        ImageChoice::Sphere => fit_sphere_with(poses, tol, &stats)?,
        ImageChoice::Cylinder => fit_plane_with(poses, tol, &stats)?,
    };
    let spline = SplineOptions {
        continuity: options.continuity,
        design_parameters: options.design_parameters,
        tolerance: options.tolerance,
    };
    let setting = Setting {
        frame,
        back: FrameChange::new(&frame.fixed.inverse(), &frame.moving.inverse()),
        length,
    };
    let result = match frame.kind {
        ImageKind::Sphere => {
            run::<T, Sphere, 5>(poses, params, &setting, &spline, options, &mut emit)
        }
        ImageKind::Cylinder => {
            run::<T, Cylinder, 5>(poses, params, &setting, &spline, options, &mut emit)
        }
        _ => run::<T, StudyQuadric, 8>(poses, params, &setting, &spline, options, &mut emit),
    };
    let segments = result.map_err(|e| classify(e, poses, frame.kind))?;
    Ok((frame.kind, segments))
}

/// Where the construction runs: the canonical frame, the way back from it, and the unit of
/// length of the quality check.
struct Setting<T> {
    frame: CanonicalFrame<T>,
    back: FrameChange<T>,
    length: T,
}

fn run<T: Real, I: KinematicImage<T, D> + Default, const D: usize>(
    poses: &[Displacement<T>],
    params: &[T],
    setting: &Setting<T>,
    spline: &SplineOptions<'_, T>,
    options: &MotionOptions<'_, T>,
    emit: &mut impl FnMut(usize, Segment<T>) -> Result<()>,
) -> Result<usize> {
    let Setting {
        frame,
        ref back,
        length,
    } = *setting;
    let points = ImagePoints::<T, I, D>::new(poses, frame);
    let ends = options.end_poses.map(|e| {
        let lift = |t: &Displacement<T>| {
            I::from_study(&Biquaternion::from_displacement(&frame.canonical(t)))
        };
        let (mut a, mut b) = (lift(&e[0]), lift(&e[1]));
        // Align with the neighbouring poses.
        use crate::spline::PointSequence;
        let (p0, pn) = (points.point(0), points.point(poses.len() - 1));
        let flip = |x: &mut [T; D], r: &[T; D]| {
            if I::primal(x).dot(I::primal(r)) < T::ZERO {
                *x = antipode::<T, I, D>(x);
            }
        };
        flip(&mut a, &p0);
        flip(&mut b, &pn);
        [a, b]
    });
    let scale = frame.scale;
    let quadric = I::default();
    let to_study = |x: &[T; D]| -> [T; 8] {
        let mut s = I::to_study(x);
        // Undo the unit of length (a dilation of the dual part), then the frame change.
        for v in s[4..].iter_mut() {
            *v *= scale;
        }
        back.apply_array(&s)
    };
    algorithm1(
        &quadric,
        &points,
        params,
        spline,
        ends,
        |i, qb: QbCurve<T, D>| {
            let knots = qb.knots();
            // Self-check: the curve must reproduce its three interpolated points. It does in
            // exact arithmetic (Theorem 3 (b)); on data too ill-conditioned for the scalar
            // type it does not, and the motion would be wrong there.
            let cp = qb.control_points();
            let [p0, p1] = qb.pieces();
            // The curve at the knots: the end points of the pieces (what `qb.eval` gives there).
            let at_knots = [&p0.weighted[0], &p1.weighted[0], &p1.weighted[4]];
            for (g, a) in at_knots.into_iter().zip([&cp[0], &cp[2], &cp[4]]) {
                if !reproduces(g, a) {
                    return Err(Error::LostPrecision { segment: i });
                }
            }
            let pieces: [Quartic<T, 8>; 2] = [p0.map(to_study), p1.map(to_study)];
            let control_points = cp.map(|x| to_study(&x));
            let segment = Segment {
                knots,
                pieces,
                control_points,
            };
            if let Some(limit) = options.max_speed_ratio {
                match check_quality(&segment, limit, length) {
                    Ok(()) => {}
                    Err(None) => return Err(Error::CurveMeetsExceptionalSpace { segment: i }),
                    Err(Some(ratio)) => {
                        return Err(Error::MotionSwings {
                            segment: i,
                            ratio: ratio.to_f64(),
                            handedness_changes: handedness_changes(&quadric, cp),
                        });
                    }
                }
            }
            emit(i, segment)
        },
    )
}

/// `true` if `g` is a finite nonzero multiple of `a` to `sqrt(ε) / 10`: the part of `ĝ`
/// orthogonal to `â` (unit vectors) is at most that long.
fn reproduces<T: Real, const D: usize>(g: &[T; D], a: &[T; D]) -> bool {
    let unit = |v: &[T; D]| -> Option<[T; D]> {
        let big = v.iter().fold(T::ZERO, |m, x| m.max(x.abs()));
        if !(big > T::ZERO && big.is_finite()) {
            return None;
        }
        let inv = T::ONE / big;
        let w = v.map(|x| x * inv);
        let inv = T::ONE / w.iter().fold(T::ZERO, |s, x| s + *x * *x).sqrt();
        Some(w.map(|x| x * inv))
    };
    let (Some(g), Some(a)) = (unit(g), unit(a)) else {
        return false;
    };
    let c = (0..D).fold(T::ZERO, |s, k| s + g[k] * a[k]);
    let off = (0..D).fold(T::ZERO, |s, k| {
        let r = g[k] - c * a[k];
        s + r * r
    });
    let tol = T::EPSILON.sqrt() * T::from_f64(0.1);
    off <= tol * tol
}

/// Samples per knot interval of the quality check in [`build_motion`].
const QUALITY_SAMPLES: usize = 16;

/// The quality check of [`MotionOptions::max_speed_ratio`] on one segment: `Err(None)` if the
/// curve meets `G^u`, `Err(Some(ratio))` if its speed ratio exceeds `limit` (or is NaN).
fn check_quality<T: Real>(
    segment: &Segment<T>,
    limit: T,
    length: T,
) -> core::result::Result<(), Option<T>> {
    // A bound settles most well-behaved segments without sampling (the same verdict).
    if segment.speed_ratio_within(limit, length) {
        return Ok(());
    }
    let q = segment.quality(QUALITY_SAMPLES, length).map_err(|_| None)?;
    if q.speed_ratio <= limit {
        Ok(())
    } else {
        Err(Some(q.speed_ratio))
    }
}

/// `true` if the weights `<a_j, a_k>` among the three interpolated points of a QB-curve
/// (representatives aligned by their primal parts) do not all have one sign: the relative
/// screws change handedness, and the QB-curve loops.
fn handedness_changes<T: Real, I: KinematicImage<T, D>, const D: usize>(
    quadric: &I,
    cp: &[[T; D]; 5],
) -> bool {
    let mut a = [cp[0], cp[2], cp[4]];
    for j in 1..3 {
        if I::primal(&a[j]).dot(I::primal(&a[0])) < T::ZERO {
            a[j] = a[j].map(|v| -v);
        }
    }
    let w = [
        quadric.form(&a[0], &a[1]),
        quadric.form(&a[0], &a[2]),
        quadric.form(&a[1], &a[2]),
    ];
    !(w.iter().all(|x| *x > T::ZERO) || w.iter().all(|x| *x < T::ZERO))
}

/// Fill in what two conjugate poses are to each other (Theorem 2 (a)).
fn classify<T: Real>(e: Error, poses: &[Displacement<T>], kind: ImageKind) -> Error {
    match e {
        Error::Conjugate {
            first: Point::Pose(i),
            second: Point::Pose(j),
            ..
        } if i < poses.len() && j < poses.len() => {
            let rel = (poses[j].inverse() * poses[i]).screw();
            let scale = length_scale(poses).max(T::EPSILON);
            let small_angle = rel.angle <= T::from_f64(1e-6);
            let small_shift = rel.translation.abs() <= T::from_f64(1e-6) * scale;
            let relation = match kind {
                ImageKind::Sphere => Relation::Coincident,
                _ if small_angle && small_shift => Relation::Coincident,
                _ if small_angle => Relation::PureTranslation,
                _ => Relation::PureRotation,
            };
            Error::Conjugate {
                first: Point::Pose(i),
                second: Point::Pose(j),
                relation,
            }
        }
        other => other,
    }
}

/// Build the motion into the caller's storage, without allocating: `out` needs
/// [`crate::spline::segment_count`]`(poses.len())` segments. The motion borrows them. On an
/// error, `out` may hold the segments built before it (Algorithm 1 checks each joint as it
/// reaches it).
///
/// # Errors
/// [`Error::CapacityExceeded`] if `out` is too small, and everything [`build_motion`] reports.
///
/// ```
/// use study_core::{build_motion_into, Displacement, MotionCurve, MotionOptions, Segment};
/// let poses: [Displacement<f32>; 5] = core::array::from_fn(|i| {
///     let s = i as f32;
///     Displacement::from_axis_angle([1.0, 0.5, 0.25], 0.4 * s, [s, 0.3 * s * s, 0.1 * s]).unwrap()
/// });
/// let params = [0.0, 1.0, 2.0, 3.0, 4.0];
/// let mut storage = [Segment::<f32>::placeholder(); 2];
/// let motion = build_motion_into(&poses, &params, &MotionOptions::default(), &mut storage).unwrap();
/// let m = motion.matrix(2.0).unwrap();
/// assert!((m[0][3] - 2.0).abs() < 1e-4);
/// ```
pub fn build_motion_into<'s, T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
    out: &'s mut [Segment<T>],
) -> Result<Motion<'s, T>> {
    let capacity = out.len();
    let needed = crate::spline::segment_count(poses.len());
    if needed > capacity {
        return Err(Error::CapacityExceeded { needed, capacity });
    }
    let (image, count) = build_motion(poses, params, options, |i, s| {
        out[i] = s;
        Ok(())
    })?;
    Ok(Motion {
        segments: &out[..count],
        image,
    })
}

impl<T: Real> Segment<T> {
    /// The pose matrix of this segment's curve at `t` (also just outside its interval:
    /// the one-sided limits at a joint are `segments[i].matrix(t)` and
    /// `segments[i + 1].matrix(t)`).
    ///
    /// # Errors
    /// [`Error::OnExceptionalSpace`].
    pub fn matrix(&self, t: T) -> Result<[[T; 4]; 4]> {
        matrix_of(&self.study(t))
    }

    /// The spatial twist of this segment's motion at `t` (one-sided at the joints).
    ///
    /// # Errors
    /// [`Error::OnExceptionalSpace`].
    pub fn twist(&self, t: T) -> Result<Twist<T>> {
        let (c, dc) = self.study_with_derivative(t);
        spatial_twist(&c, &dc)
    }

    /// An all-zero segment to fill storage for [`build_motion_into`] (not a valid segment).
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
