//! How good a built motion is: closeness to the exceptional 3-space `G^u` and the largest
//! speed relative to the chord, so that a bad motion is seen before it is run.
//!
//! Near-degenerate data (conditions (17) barely met) give curves that pass close to `G^u`,
//! where the translation of the motion grows without bound, and Algorithm 1 loops where the
//! relative screws change handedness (ERRATA section 4): the motion swings far away between
//! the poses. Both figures below detect that.
//!
//! The verdict of the gate (the check of [`crate::MotionOptions::max_speed_ratio`]) is a
//! certificate, not a sample: a piece is accepted only where Bernstein bounds of its speed,
//! refined by subdivision, prove that no point of it exceeds the limit
//! (`motion/certificate.rs`); it is rejected with a point above the limit, or, if the
//! subdivision's depth or budget ends first, as undecided. The speed is that of the pose of
//! eq. (7), so curves off `M6` (a construction in the image space) are judged by the motion
//! they give, the projection onto `M6` from `G^u`.

use crate::motion::certificate::{
    LengthScale, Piece, Verdict, accepts, chord, margin_of_skew, quick_accept, quick_bound_squared,
};
use crate::{Displacement, Error, Real, Result, Segment};
use core::cell::OnceCell;

/// The quality of one segment (or, aggregated, of a motion).
///
/// The speed ratio of a knot interval `[t_a, t_b]` is `max_t σ(t) (t_b - t_a) / chord`, where
/// `σ = sqrt(|ω|² + |ȯ|² / L²)` combines the angular speed (rad per unit of `t`) and the speed
/// of the moving origin over the length scale `L`, and `chord = sqrt(θ² + (|Δo| / L)²)`
/// combines the rotation angle and the distance between the interval's end poses (at least
/// `10³ ε`). In a motion ([`crate::MotionSpline::quality`] and the gate) the chord counts as
/// at least the largest chord rate (chord over parameter span) of the data's knot intervals
/// that touch the interval, times its span: a pause in the data (two poses that nearly
/// coincide) is measured against the motion around it, not against its own vanishing chord. The margin to `G^u` at `t` is `|p| / (|p| + |d|)` of the piece's point
/// `c = p + d e`, relative to its smallest value at the segment's knots.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Quality<T> {
    /// The smallest margin to `G^u` found at a point of the segment (an upper bound of the
    /// true smallest margin): about 1 for a well-behaved motion, tending to 0 as the curve
    /// approaches `G^u`.
    pub exceptional_margin: T,
    /// The largest speed ratio found at a point (a lower bound of the true largest), reached
    /// at `worst_parameter`. About 1 to 2 for a well-behaved motion; large when the motion
    /// swings away between the poses.
    pub speed_ratio: T,
    /// The parameter at which `speed_ratio` is reached.
    pub worst_parameter: T,
    /// A certified upper bound of the speed ratio: no point of the segment exceeds it. Within
    /// 1% of `speed_ratio` unless the refinement's budget ran out (then larger, `∞` if the
    /// curve could not be bounded away from `G^u`).
    pub speed_ratio_upper: T,
    /// A certified lower bound of the margin to `G^u`: no point of the segment comes closer.
    pub exceptional_margin_lower: T,
}

/// The default limit of [`crate::MotionOptions::max_speed_ratio`]: 25. Well-behaved
/// segments measure 1 to 4 (a constant screw: 1.5); segments that loop measure 100 and more.
pub const DEFAULT_MAX_SPEED_RATIO: f64 = 25.0;

/// The swing gate of [`crate::MotionOptions::max_speed_ratio`] on segment number `index`, for
/// every construction: `Ok` only if the certificate proves that the speed ratio (see
/// [`Quality`]) is at most `limit` everywhere on the segment, with the length scale `length`
/// (> 0; otherwise 1).
///
/// # Errors
/// - [`Error::MotionSwings`] with a witness: a parameter at which the speed ratio exceeds
///   `limit` (`handedness_changes: false`; the construction fills it in if it knows better);
/// - [`Error::CurveMeetsExceptionalSpace`] if a point examined lies on `G^u`;
/// - [`Error::SpeedRatioUndecided`] if neither could be shown within the subdivision's depth
///   and budget (a speed ratio within rounding of the limit, or `limit` NaN).
///
/// `rate_floors`: the data around the segment that floor its pieces' chords
/// ([`RateFloors`]), read only where a piece's own chord does not settle it.
pub(crate) fn gate<T: Real>(
    segment: &Segment<T>,
    index: usize,
    limit: T,
    length: T,
    rate_floors: RateFloors<'_, T>,
) -> Result<()> {
    let len = if length > T::ZERO && length.is_finite() {
        length
    } else {
        T::ONE
    };
    let on_gu = Error::CurveMeetsExceptionalSpace { segment: index };
    // The data's rate floors only where a piece's own chord does not settle it.
    let lower = OnceCell::new();
    if let Some(whole) = segment.whole_cubic()
        && quick_accept_whole(
            &whole,
            segment.knots,
            limit,
            &LengthScale::new(len),
            &rate_floors,
        )
    {
        return Ok(());
    }
    for k in 0..2 {
        let floors = || lower.get_or_init(|| rate_floors.lower())[k];
        if quick_accept(&segment.pieces[k], limit, len, floors) {
            continue;
        }
        let mut piece = Piece::new(segment, k, len).ok_or(on_gu)?;
        let verdict = piece.certify(
            limit,
            || lower.get_or_init(|| rate_floors.lower())[k],
            || rate_floors.exact()[k],
        );
        match verdict {
            Verdict::Accept => {}
            Verdict::Swings { ratio, at } => {
                return Err(Error::MotionSwings {
                    segment: index,
                    ratio: ratio.to_f64(),
                    handedness_changes: false,
                    parameter: at.to_f64(),
                });
            }
            Verdict::MeetsGu { .. } => return Err(on_gu),
            Verdict::Undecided { bound, at } => {
                return Err(Error::SpeedRatioUndecided {
                    segment: index,
                    parameter: at.to_f64(),
                    bound: bound.to_f64(),
                });
            }
        }
    }
    Ok(())
}

impl<T: Real> Segment<T> {
    /// The [`Quality`] of this segment, with the length scale `length` (> 0) weighing
    /// translation against rotation: values found at points (`samples + 1` evenly spaced per
    /// knot interval, both ends included, `samples` at least 2, then the midpoints of the
    /// refinement) and certified bounds, refined by subdivision until the upper bound of the
    /// speed ratio is within 1% of the value found (and the margin likewise) or a budget of
    /// 4,096 subintervals per knot interval ends. More samples only start the refinement from
    /// better values; the certified bounds hold whatever `samples` is.
    ///
    /// # Errors
    /// [`Error::CurveMeetsExceptionalSpace`] (with `segment: 0`) if a point examined lies on
    /// `G^u`.
    pub fn quality(&self, samples: usize, length: T) -> Result<Quality<T>> {
        self.quality_with_floors(samples, length, [T::ZERO; 2])
    }

    /// [`Segment::quality`] with the pieces' chords floored by the rate floors
    /// ([`RateFloors::exact`]).
    pub(crate) fn quality_with_floors(
        &self,
        samples: usize,
        length: T,
        rate_floors: [T; 2],
    ) -> Result<Quality<T>> {
        let len = if length > T::ZERO && length.is_finite() {
            length
        } else {
            T::ONE
        };
        let on_gu = Error::CurveMeetsExceptionalSpace { segment: 0 };
        let mut q = Quality {
            exceptional_margin: T::ONE,
            speed_ratio: T::ZERO,
            worst_parameter: self.knots[0],
            speed_ratio_upper: T::ZERO,
            exceptional_margin_lower: T::ONE,
        };
        // The margin is decreasing in the skew |d|² / |p|²: track the largest skew.
        let (mut knot_skew, mut skew, mut skew_upper) = (T::ZERO, T::ZERO, T::ZERO);
        for k in 0..2 {
            let piece = Piece::new(self, k, len)
                .ok_or(on_gu)?
                .with_rate_floor(rate_floors[k]);
            for s in [T::ZERO, T::ONE] {
                knot_skew = knot_skew.max(piece.at(s).ok_or(on_gu)?.1);
            }
            let r = piece.report(samples).ok_or(on_gu)?;
            if r.ratio > q.speed_ratio {
                q.speed_ratio = r.ratio;
                q.worst_parameter = r.at;
            }
            q.speed_ratio_upper = q.speed_ratio_upper.max(r.ratio_upper);
            skew = skew.max(r.skew);
            skew_upper = skew_upper.max(r.skew_upper);
        }
        let base = margin_of_skew(knot_skew);
        q.exceptional_margin = (margin_of_skew(skew) / base).min(T::ONE);
        q.exceptional_margin_lower = (margin_of_skew(skew_upper) / base).min(T::ONE);
        Ok(q)
    }
}

/// The gate's common case for a cubic segment with Bézier points `b` over its whole knot
/// interval (`knots` its knots): `true` if one quick bound settles both halves. A cubic
/// segment is one polynomial over its knot interval, so on smooth data one bound suffices. It
/// proves each half's ratio too: both halves touch the segment's own data interval, so each
/// half's chord counts as at least half the segment's chord, and the smaller of the two
/// halves' floors is a floor of both. `false` settles nothing.
#[inline]
pub(crate) fn quick_accept_whole<T: Real>(
    b: &[[T; 8]; 4],
    knots: [T; 3],
    limit: T,
    scale: &LengthScale<T>,
    floors: &RateFloors<'_, T>,
) -> bool {
    settles_whole(quick_bound_squared(b, scale), knots, limit, floors)
}

/// [`quick_accept_whole`] from the quick bound `quick` (squared speed, squared chord) already
/// formed, e.g. for four segments at once
/// ([`quick_bound_squared_packed`](crate::motion::certificate::quick_bound_squared_packed)).
#[inline]
pub(crate) fn settles_whole<T: Real>(
    quick: Option<(T, T)>,
    knots: [T; 3],
    limit: T,
    floors: &RateFloors<'_, T>,
) -> bool {
    let floor = || {
        let f = floors.lower();
        f[0].min(f[1])
    };
    limit > T::ZERO
        && quick.is_some_and(|(speed2, chord2)| {
            accepts(speed2, chord2, limit, knots[2] - knots[0], floor)
        })
}

/// The data around a segment that floor its pieces' chords (see [`Quality`]): the poses at
/// their parameters, the length scale and the segment's knots.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RateFloors<'a, T> {
    poses: &'a [Displacement<T>],
    params: &'a [T],
    len: T,
    knots: [T; 3],
}

/// The [`RateFloors`] of a segment with `knots` in the motion through `poses` at `params`.
pub(crate) fn rate_floors<'a, T: Real>(
    knots: [T; 3],
    poses: &'a [Displacement<T>],
    params: &'a [T],
    length: T,
) -> RateFloors<'a, T> {
    let len = if length > T::ZERO && length.is_finite() {
        length
    } else {
        T::ONE
    };
    RateFloors {
        poses,
        params,
        len,
        knots,
    }
}

impl<T: Real> RateFloors<'_, T> {
    /// Per piece, the largest `chord(j) / (t_{j+1} - t_j)` of the data intervals
    /// `[t_j, t_{j+1}]` that touch the piece's knot interval, with `chord` the exact chord
    /// (`exact`) or a lower bound of it without an arctangent. Each interval is measured once.
    fn rates(&self, exact: bool) -> [T; 2] {
        let n = self.params.len().min(self.poses.len());
        let mut rate = [T::ZERO; 2];
        if n < 2 {
            return rate;
        }
        let k = self.knots;
        // Intervals j with t_{j+1} >= k0 and t_j <= k2, from the first one on.
        let first = first_at_least(&self.params[..n], k[0]).saturating_sub(1);
        for j in first..n - 1 {
            let (a, b) = (self.params[j], self.params[j + 1]);
            if a > k[2] {
                break;
            }
            if !(b >= k[0]) {
                continue;
            }
            let h = b - a;
            let (pa, pb) = (&self.poses[j], &self.poses[j + 1]);
            // The squared rate.
            let c2 = if exact {
                let c = chord(&pa.to_matrix(), &pb.to_matrix(), self.len);
                c * c
            } else {
                chord_squared_lower(pa, pb, self.len)
            };
            if !(h > T::ZERO && c2.is_finite()) {
                continue;
            }
            let r2 = c2 / (h * h);
            if a <= k[1] {
                rate[0] = rate[0].max(r2);
            }
            if b >= k[1] {
                rate[1] = rate[1].max(r2);
            }
        }
        rate.map(T::sqrt)
    }

    /// The exact rate floors of the two pieces.
    pub(crate) fn exact(&self) -> [T; 2] {
        self.rates(true)
    }

    /// Lower bounds of them, cheaper (the gate's first look).
    pub(crate) fn lower(&self) -> [T; 2] {
        self.rates(false)
    }
}

/// The first index `j` with `params[j] >= x` in increasing `params` (`params.len()` if none):
/// a guess by linear interpolation, then a galloping search from it, so that evenly spaced
/// parameters (and nearly so) cost a few comparisons instead of a binary search over the
/// whole motion for every segment.
fn first_at_least<T: Real>(params: &[T], x: T) -> usize {
    let n = params.len();
    if n == 0 || !(params[0] < x) {
        return 0;
    }
    if !(params[n - 1] >= x) {
        return n;
    }
    // params[0] < x <= params[n - 1]: the answer lies in 1..n.
    let f = (x - params[0]) / (params[n - 1] - params[0]);
    let guess = (f.to_f64() * (n - 1) as f64) as usize;
    let guess = guess.clamp(1, n - 1);
    // Gallop to a bracket (lo, hi] with params[lo] < x <= params[hi].
    let (mut lo, mut hi);
    if params[guess] >= x {
        hi = guess;
        let mut step = 1;
        loop {
            let l = hi.saturating_sub(step);
            if params[l] < x {
                lo = l;
                break;
            }
            hi = l;
            step *= 2;
        }
    } else {
        lo = guess;
        let mut step = 1;
        loop {
            let h = (lo + step).min(n - 1);
            if params[h] >= x {
                hi = h;
                break;
            }
            lo = h;
            step *= 2;
        }
    }
    // Binary search inside the bracket.
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if params[mid] >= x {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// A lower bound of the **square** of [`chord`] between two poses, without an arctangent
/// and mostly without a square root: the angle `θ` of `Aᵀ B` is at least `sin θ` for
/// `θ ≤ π/2` and at least `π - (π/2) sin θ` beyond (`asin x ≤ (π/2) x`), less an allowance
/// `a` for rounding (`(c - a)² ≥ c² - a (1 + c²)`).
fn chord_squared_lower<T: Real>(a: &Displacement<T>, b: &Displacement<T>, len: T) -> T {
    let (ra, rb) = (a.rotation(), b.rotation());
    let m = |i: usize, j: usize| ra[0][i] * rb[0][j] + ra[1][i] * rb[1][j] + ra[2][i] * rb[2][j];
    let tr = m(0, 0) + m(1, 1) + m(2, 2);
    let s = [m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)];
    // |s| = 2 sin θ, tr - 1 = 2 cos θ.
    let sin2 = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) * T::from_f64(0.25);
    let theta2 = if tr >= T::ONE {
        sin2
    } else {
        let t = T::PI - T::PI * T::HALF * sin2.sqrt();
        t * t
    };
    let (ta, tb) = (a.translation(), b.translation());
    let d = [ta[0] - tb[0], ta[1] - tb[1], ta[2] - tb[2]];
    let c2 = theta2 + (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / (len * len);
    let size = ta.iter().chain(tb.iter()).fold(T::ZERO, |x, v| x + v.abs()) / len;
    let allowance = T::from_f64(16.0) * T::EPSILON * (T::ONE + size);
    (c2 - allowance * (T::ONE + c2)).max(T::ZERO)
}

/// The worst [`Quality`] over all segments of the motion through `poses` at `params`
/// (smallest margins, largest ratios), each piece measured as in the gate.
///
/// # Errors
/// [`Error::CurveMeetsExceptionalSpace`] naming the segment.
pub fn motion_quality<T: Real>(
    segments: &[Segment<T>],
    poses: &[Displacement<T>],
    params: &[T],
    samples: usize,
    length: T,
) -> Result<Quality<T>> {
    let mut worst = Quality {
        exceptional_margin: T::ONE,
        speed_ratio: T::ZERO,
        worst_parameter: segments.first().map_or(T::ZERO, |s| s.knots[0]),
        speed_ratio_upper: T::ZERO,
        exceptional_margin_lower: T::ONE,
    };
    for (i, s) in segments.iter().enumerate() {
        let floors = rate_floors(s.knots, poses, params, length).exact();
        let q = s
            .quality_with_floors(samples, length, floors)
            .map_err(|_| Error::CurveMeetsExceptionalSpace { segment: i })?;
        worst.exceptional_margin = worst.exceptional_margin.min(q.exceptional_margin);
        worst.exceptional_margin_lower = worst
            .exceptional_margin_lower
            .min(q.exceptional_margin_lower);
        worst.speed_ratio_upper = worst.speed_ratio_upper.max(q.speed_ratio_upper);
        if q.speed_ratio > worst.speed_ratio {
            worst.speed_ratio = q.speed_ratio;
            worst.worst_parameter = q.worst_parameter;
        }
    }
    Ok(worst)
}
#[cfg(test)]
mod tests {
    use crate::motion::certificate::{Piece, Verdict};
    use crate::{Displacement, ImageChoice, MotionCurve, MotionOptions, MotionSpline, QbOptions};
    use alloc::vec::Vec;

    /// The rifled path (5 cm and 0.25 rad per step, a slowly turning axis), then every
    /// `wild`-th pose turned by a random large rotation (loops, near-`G^u` passes).
    fn poses(n: usize, seed: u64, wild: usize) -> Vec<Displacement<f64>> {
        let mut state = seed;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut pose = Displacement::identity();
        (0..n)
            .map(|i| {
                let s = i as f64;
                let current = pose;
                let step = [1.0, 0.1 * s.sin(), 0.1 * s.cos()];
                pose = pose * Displacement::from_axis_angle(step, 0.25, [0.05, 0.0, 0.0]).unwrap();
                if wild > 0 && i % wild == 0 {
                    let axis = [next(), next(), next()];
                    current
                        * Displacement::from_axis_angle(
                            axis,
                            3.0 * next(),
                            [0.1 * next(), 0.0, 0.0],
                        )
                        .unwrap()
                } else {
                    current
                }
            })
            .collect()
    }

    /// For every piece of motions (both constructions, no gate) through `poses(21, seed,
    /// wild)` in `T`: the certified upper bound is at least 256 samples per interval, and
    /// the gate's verdict at several limits agrees with them (accept: no sample above; swings:
    /// the witness is above). Returns (pieces, verdicts checked, accepted).
    fn certificate_holds<T: crate::Real>() -> (usize, usize, usize) {
        let (mut pieces, mut checked, mut accepted) = (0, 0, 0);
        let options = [
            MotionOptions::qb(QbOptions {
                image: ImageChoice::Study,
                ..QbOptions::default()
            }),
            MotionOptions::default(),
        ];
        for seed in 0..4 {
            for wild in [0, 2, 3, 5] {
                for o in options {
                    let data: Vec<Displacement<T>> = poses(21, seed, wild)
                        .iter()
                        .map(|p| {
                            Displacement::from_matrix(&p.to_matrix().map(|r| r.map(T::from_f64)))
                        })
                        .collect::<crate::Result<_>>()
                        .unwrap();
                    let Ok(m) = MotionSpline::new(&data, None, &o.with_max_speed_ratio(None))
                    else {
                        continue;
                    };
                    let l = m.length_scale();
                    for s in m.segments() {
                        let Ok(q) = s.quality(16, l) else { continue };
                        for k in 0..2 {
                            let mut piece = Piece::new(s, k, l).unwrap();
                            pieces += 1;
                            let mut dense = T::ZERO;
                            for j in 0..=256 {
                                if let Some((r, _)) =
                                    piece.at(T::from_usize(j) / T::from_f64(256.0))
                                {
                                    dense = dense.max(r);
                                }
                            }
                            assert!(dense <= q.speed_ratio_upper, "{dense} > {q:?}");
                            for limit in [1.5, 2.0, 3.0, 5.0, 25.0, 100.0, 1e4] {
                                let limit = T::from_f64(limit);
                                checked += 1;
                                match piece.certify(limit, || T::ZERO, || T::ZERO) {
                                    Verdict::Accept => {
                                        accepted += 1;
                                        assert!(dense <= limit, "{dense} > {limit}");
                                    }
                                    Verdict::Swings { ratio, .. } => assert!(ratio > limit),
                                    _ => {}
                                }
                            }
                        }
                    }
                }
            }
        }
        (pieces, checked, accepted)
    }

    #[test]
    #[cfg_attr(
        debug_assertions,
        ignore = "heavy in debug builds: runs in the optimised pass of scripts/test.sh (cargo test --release)"
    )]
    fn the_certificate_bounds_every_sample() {
        for (pieces, checked, accepted) in [certificate_holds::<f64>(), certificate_holds::<f32>()]
        {
            assert!(
                pieces > 150 && accepted > checked / 4,
                "{pieces} pieces, {checked} checked, {accepted} accepted"
            );
        }
    }

    #[test]
    fn the_galloping_search_finds_what_a_binary_search_finds() {
        let mut state = 7u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [0usize, 1, 2, 3, 10, 257] {
            let mut t = 0.0;
            let params: Vec<f64> = (0..n)
                .map(|_| {
                    // Mostly even steps, some very uneven.
                    t += if next() < 0.2 { 50.0 * next() } else { 1.0 };
                    t
                })
                .collect();
            let span = params.last().copied().unwrap_or(1.0) + 2.0;
            let mut probes: Vec<f64> = (0..200).map(|_| span * next() - 1.0).collect();
            probes.extend(params.iter().copied());
            for x in probes {
                let want = params.partition_point(|p| *p < x);
                assert_eq!(super::first_at_least(&params, x), want, "{x} in {params:?}");
            }
        }
    }

    #[test]
    fn the_bound_settles_well_behaved_motions_at_depth_zero() {
        // What makes the default gate cheap: smooth data need neither samples nor
        // subdivision.
        for o in [MotionOptions::algorithm1(), MotionOptions::default()] {
            let m = MotionSpline::new(&poses(101, 0, 0), None, &o).unwrap();
            let l = m.length_scale();
            for s in m.segments() {
                for k in 0..2 {
                    assert!(Piece::new(s, k, l).unwrap().settles_at_depth_zero(25.0));
                }
            }
        }
    }
}
