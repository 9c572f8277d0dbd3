//! The piece lookup of the batch functions.

use crate::geometry::quartic::Quartic;
use crate::{Error, MotionCurve, Real, Result, Segment};

/// Piece lookup for the batch functions: remembers the Bézier piece of the last parameter
/// and the half-open interval of parameters it serves, so that sorted parameters cost three
/// comparisons each. A miss guesses the segment from the parameter's place in the range
/// (right at once for uniform knots, sorted or not), then tries its neighbours and the piece
/// after the last one (sorted input), then falls back to a binary search.
///
/// It selects exactly what [`MotionCurve::segment_index`] and [`Segment::piece`] select:
/// segment `i` serves `[t_{2i}, t_{2i+2})` (the first one from `t_0 - slack`, the last one up to
/// `t_n + slack` inclusive), its first piece the part below the middle knot.
pub(crate) struct Cursor<'a, T> {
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
    pub(crate) fn new<M: MotionCurve<T> + ?Sized>(m: &'a M) -> Option<Self> {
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
    pub(crate) fn piece(&mut self, t: T) -> Result<&'a Quartic<T, 8>> {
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
    pub(crate) fn eval(&mut self, t: T) -> Result<[T; 8]> {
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
