//! The certificate behind the swing gate and the quality report: upper bounds of a piece's
//! speed and of its skew `|d|² / |p|²` from Bernstein coefficients, refined by subdividing the
//! piece until they settle a question (branch and bound on a fixed-depth stack: no allocation).
//!
//! # The bound on one subinterval
//! Take a piece's Bézier points restricted to `[s0, s1] ⊂ [0, 1]` (blossoming, §"Quartic" in
//! [`crate::geometry::quartic`]), `q_0 … q_4`, in the local parameter `u ∈ [0, 1]`,
//! `w = s1 - s0`. With `c = p + d e`, the body twist of the motion through eq. (7) is that of
//! the projection `π(c) = (p, d - μ p)`, `μ = p·d / |p|²` (ERRATA section 4; the identity on
//! `M6`):
//!
//! `ω = 2 vec(ṗ p̄) / |p|²`, `v = 2 [vec(ṗ d̄ + ḋ p̄) - 2 μ vec(ṗ p̄)] / |p|²`
//!
//! (put `π(c)` and its derivative into the on-`M6` formula `2 ċ c̄ / |p|²`; the terms with `μ'`
//! are real and drop out of the vector part). The numerators `N_p = vec(ṗ p̄)` and
//! `N_d = vec(ṗ d̄ + ḋ p̄)` are polynomials of degree 7 in `u` and `h = p·d` one of degree 8;
//! their Bernstein coefficients are exact products of the `q_i` (ten biquaternion products, by
//! antisymmetry of `vec(q_k q̄_i)`). A polynomial lies in the convex hull of its Bernstein
//! coefficients, so with any constant `μ0`:
//!
//! - `|p(u)|² ≥ g_lo = m²`, where `m = min_i p_i·n > 0` for the unit `n` along `Σ p_i` (all
//!   primal parts, hence the whole curve's, beyond a plane that misses 0);
//! - `|μ(u) - μ0| ≤ Δ = max_k |(p·(d - μ0 p))_k| / g_lo` (the coefficients of `h - μ0 |p|²`);
//! - `|(N_p, (N_d - 2 μ N_p) / L)| ≤ max_k |V_k| + 2 Δ max_k |N_p,k| / L`, with the
//!   degree-7 coefficients `V_k = (N_p,k, (N_d,k - 2 μ0 N_p,k) / L)`;
//!
//! and the speed `sqrt(|ω|² + |v|² / L²)` in `s` is at most
//! `2 (max_k |V_k| + 2 Δ max_k |N_p,k| / L) / (g_lo w)`. `μ0` is `μ` of the middle control
//! point; on `M6`, `h ≡ 0` and `Δ` vanishes. Under subdivision the coefficients converge to the
//! values (`O(w²)`), `m → |p|` and `Δ → 0` (`O(w)`), so the bound tends to the speed itself:
//! every question that is not exactly on the limit is settled at some depth.
//!
//! The gate tries a cheaper, coarser bound first ([`quick_bound_squared`]: norms of the
//! hodograph after moving the fixed frame to the piece's start), which settles the pieces of
//! the cubic construction on smooth data; Algorithm 1's pieces, whose `|p|` varies with the
//! QB weights, go to the bound above at once.
//!
//! Rounding is paid for explicitly: every coefficient carries an absolute allowance of
//! `ROUNDING ε` times the products of the control points' sizes it is made of (primal and
//! dual parts separately, so that a change of the unit of length changes nothing); the
//! allowance of the derivative grows like `1/w` (the differences of nearby control points),
//! which is what ends the refinement in `f32` first.

use crate::algebra::kernel::{clear_of_gu, matrix_of, translation_part};
use crate::geometry::quartic::{BINOM4, Quartic};
use crate::{Biquaternion, Real, Segment};
use core::cell::Cell;

mod bounds;
mod packed;

use bounds::*;
pub(crate) use bounds::{LengthScale, accepts, chord, quick_accept, quick_bound_squared};
pub(crate) use packed::quick_bound_squared_packed;

/// The deepest subdivision: subintervals of `2^-depth` of a knot interval (`f64`: 2^-36,
/// `f32`: 2^-18, where the derivative's rounding allowance already exceeds most speeds).
pub(crate) fn max_depth<T: Real>() -> u32 {
    if T::EPSILON.to_f64() > 1e-10 { 18 } else { 36 }
}
/// Room for the depth-first stack: at most `max_depth + 1` subintervals wait at once.
const STACK: usize = 37;

/// Subintervals examined per piece before the gate gives up (undecided, never accepted).
pub(crate) const GATE_BUDGET: usize = 2048;
/// Subintervals examined per piece by the quality report.
pub(crate) const REPORT_BUDGET: usize = 4096;
/// The report refines until its upper bounds are within this relative distance of the values
/// found at points (1%), or the budget ends.
pub(crate) const REPORT_TOLERANCE: f64 = 0.01;
/// Samples per knot interval of the gate's first search for a witness (only on pieces whose
/// depth-0 bound exceeds the limit).
const WITNESS_SAMPLES: usize = 16;

/// One knot interval (a Bézier piece) prepared for bounds and point values.
pub(crate) struct Piece<T> {
    /// Bézier points over `s ∈ [0, 1]`.
    pub(crate) b: [[T; 8]; 5],
    start: T,
    span: T,
    inv_len: T,
    inv_len2: T,
    /// The chord between the end poses, floored at [`chord_floor`]; computed when a point
    /// value needs it (the gate's cheap case does not).
    chord: Cell<Option<T>>,
    /// The square of a lower bound of it (floored the same way).
    chord_lo2: T,
    /// The chord's floor from the data around the piece (see [`Piece::with_rate_floor`]).
    floor: T,
}

/// What the gate found on one piece.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Verdict<T> {
    /// Proved: the speed ratio is at most the limit everywhere on the piece.
    Accept,
    /// A point (parameter `at`) whose speed ratio `ratio` exceeds the limit.
    Swings { ratio: T, at: T },
    /// A point on (numerically at) `G^u`.
    MeetsGu { at: T },
    /// Neither proved nor refuted within the depth and budget: `bound` is the upper bound of
    /// the speed ratio left on the subinterval around `at`.
    Undecided { bound: T, at: T },
}

/// The report on one piece: values at points (lower bounds of the maxima) and certified upper
/// bounds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Report<T> {
    /// The largest speed ratio found at a point, and its parameter.
    pub(crate) ratio: T,
    pub(crate) at: T,
    /// The certified upper bound of the speed ratio (`∞` if the budget ran out near `G^u`).
    pub(crate) ratio_upper: T,
    /// The largest skew found at a point, and its certified upper bound.
    pub(crate) skew: T,
    pub(crate) skew_upper: T,
}

/// The margin to `G^u` of a skew: `|p| / (|p| + |d|)`.
pub(crate) fn margin_of_skew<T: Real>(skew: T) -> T {
    T::ONE / (T::ONE + skew.sqrt())
}

impl<T: Real> Piece<T> {
    /// The piece `k` of `segment` with the length scale `len`; `None` if an end lies on
    /// `G^u`.
    pub(crate) fn new(segment: &Segment<T>, k: usize, len: T) -> Option<Self> {
        let q = &segment.pieces[k];
        let (first, last) = q.end_points();
        // The conditions under which eq. (7) has a pose at both ends (those of `matrix_of`).
        for c in [first, last] {
            let pp = dot4(&c[..4], &c[..4]);
            if !(clear_of_gu(pp, dot4(&c[4..], &c[4..])) && pp > T::MIN_POSITIVE / T::EPSILON) {
                return None;
            }
        }
        Some(Self {
            b: q.bezier_points(),
            start: q.start,
            span: q.end - q.start,
            inv_len: T::ONE / len,
            inv_len2: T::ONE / (len * len),
            chord: Cell::new(None),
            floor: T::ZERO,
            chord_lo2: chord_squared_at_least(first, last, len)
                .max(chord_floor::<T>() * chord_floor::<T>()),
        })
    }

    /// The same piece measured against at least the chord rate `rate` (chord per unit of the
    /// parameter) of the neighbouring knot intervals: its chord counts as at least
    /// `rate × span` (see [`crate::Quality`]). The chord is computed here only when the floor
    /// can matter.
    pub(crate) fn with_rate_floor(mut self, rate: T) -> Self {
        self.raise_floor(rate);
        self
    }

    /// The floor of [`Piece::with_rate_floor`] with `rate` exact.
    fn raise_floor(&mut self, rate: T) {
        let floor = rate * self.span;
        if floor > self.floor {
            // The exact chord is left for when a point value needs it.
            self.floor = floor;
            self.chord_lo2 = self.chord_lo2.max(floor * floor);
        }
    }

    /// The lower bound of the chord.
    fn chord_lo(&self) -> T {
        self.chord_lo2.sqrt()
    }

    /// The chord between the end poses (floored).
    pub(crate) fn chord(&self) -> T {
        if let Some(c) = self.chord.get() {
            return c;
        }
        let len = T::ONE / self.inv_len;
        let c = match (matrix_of(&self.b[0]), matrix_of(&self.b[4])) {
            (Ok(a), Ok(b)) => chord(&a, &b, len).max(chord_floor::<T>()).max(self.floor),
            // Excluded by `new`; no point value is then taken as a witness.
            _ => T::from_f64(f64::INFINITY),
        };
        self.chord.set(Some(c));
        c
    }

    /// The global parameter of the local `s`.
    pub(crate) fn parameter(&self, s: T) -> T {
        self.start + self.span * s
    }

    /// The speed ratio and skew at `s`; `None` on `G^u`.
    pub(crate) fn at(&self, s: T) -> Option<(T, T)> {
        let (c, dc) = eval(&self.b, s);
        let (s2, skew) = squared_speed(&c, &dc, self.inv_len2)?;
        Some((s2.sqrt() / self.chord(), skew))
    }

    fn bounds(&self, s0: T, s1: T, want_skew: bool) -> Option<Bounds<T>> {
        let q = if s0 == T::ZERO && s1 == T::ONE {
            self.b
        } else {
            restrict(&self.b, s0, s1)
        };
        bound(&q, s1 - s0, self.inv_len, want_skew)
    }

    /// `true` if the bound over the whole piece proves the limit (the gate's cheap case).
    #[cfg(test)]
    pub(crate) fn settles_at_depth_zero(&self, limit: T) -> bool {
        self.bounds(T::ZERO, T::ONE, false)
            .is_some_and(|b| b.speed <= limit * self.chord_lo())
    }

    /// The gate on this piece: accept only what the bound proves (see [`Verdict`]).
    ///
    /// The piece's chord counts as at least its data's rate floor times its span (see
    /// [`Piece::with_rate_floor`]): `lower_rate` gives a lower bound of the rate floor, asked
    /// for only if the piece's own chord does not settle it, and `exact_rate` the floor itself,
    /// asked for only if the depth-0 bounds do not settle it either (each at most once).
    pub(crate) fn certify(
        &mut self,
        limit: T,
        lower_rate: impl FnOnce() -> T,
        exact_rate: impl FnOnce() -> T,
    ) -> Verdict<T> {
        // The common case first, without setting up the refinement.
        let scale = LengthScale {
            inv_len: self.inv_len,
            inv_len2: self.inv_len2,
        };
        let quick = quick_bound_squared(&self.b, &scale).map(|q| q.0);
        let settles = |chord_lo2: T| {
            quick.is_some_and(|s2| limit > T::ZERO && s2 <= limit * limit * chord_lo2)
        };
        if settles(self.chord_lo2) {
            return Verdict::Accept;
        }
        let floor = lower_rate() * self.span;
        self.chord_lo2 = self.chord_lo2.max(floor * floor);
        if settles(self.chord_lo2) {
            return Verdict::Accept;
        }
        self.refine(limit, quick.map(T::sqrt), exact_rate)
    }

    /// [`Piece::certify`] past the cheap bound: the full bound, subdivision and the witness
    /// search.
    #[inline(never)]
    fn refine(&mut self, limit: T, quick: Option<T>, exact_rate: impl FnOnce() -> T) -> Verdict<T> {
        let mut exact_rate = Some(exact_rate);
        let mut threshold = limit * self.chord_lo();
        let mut stack = [(T::ZERO, T::ONE, 0u32); STACK];
        let mut top = 1;
        let mut budget = GATE_BUDGET;
        let mut searched = false;
        let depth_limit = max_depth::<T>();
        while top > 0 {
            top -= 1;
            let (s0, s1, depth) = stack[top];
            // At depth 0 the cheap bound was tried by `certify`.
            let quick = if depth == 0 { quick } else { None };
            let b = self.bounds(s0, s1, false);
            if let Some(b) = b
                && b.speed <= threshold
            {
                continue;
            }
            // Not settled with the cheap floor: the exact one, once.
            if let Some(f) = exact_rate.take() {
                self.raise_floor(f());
                threshold = limit * self.chord_lo();
                let settled = |x: Option<T>| x.is_some_and(|v| v <= threshold);
                if settled(quick) || settled(b.map(|b| b.speed)) {
                    continue;
                }
            }
            let mid = (s0 + s1) * T::HALF;
            let undecided = Verdict::Undecided {
                bound: b.map_or(T::from_f64(f64::INFINITY), |b| b.speed / self.chord_lo()),
                at: self.parameter(mid),
            };
            // Look for a witness: first a few samples of the whole piece, then the midpoint
            // of every subinterval the bound does not settle.
            let check = |s: T| match self.at(s) {
                None => Some(Verdict::MeetsGu {
                    at: self.parameter(s),
                }),
                Some((r, _)) if r > limit => Some(Verdict::Swings {
                    ratio: r,
                    at: self.parameter(s),
                }),
                _ => None,
            };
            if !searched {
                searched = true;
                let inv = T::ONE / T::from_usize(WITNESS_SAMPLES);
                for j in 0..=WITNESS_SAMPLES {
                    if let Some(v) = check(T::from_usize(j) * inv) {
                        return v;
                    }
                }
            } else if let Some(v) = check(mid) {
                return v;
            }
            if depth >= depth_limit || budget < 2 || top + 2 > STACK {
                return undecided;
            }
            budget -= 2;
            stack[top] = (mid, s1, depth + 1);
            stack[top + 1] = (s0, mid, depth + 1);
            top += 2;
        }
        Verdict::Accept
    }

    /// The report on this piece from `samples + 1` evenly spaced samples, refined by branch
    /// and bound until the upper bounds are within [`REPORT_TOLERANCE`] of the values found
    /// (or the budget ends: then the upper bounds are those left). `None` if a point examined
    /// lies on `G^u`.
    pub(crate) fn report(&self, samples: usize) -> Option<Report<T>> {
        let samples = samples.max(2);
        let inv = T::ONE / T::from_usize(samples);
        let mut rep = Report {
            ratio: T::ZERO,
            at: self.start,
            ratio_upper: T::ZERO,
            skew: T::ZERO,
            skew_upper: T::ZERO,
        };
        let found = |s: T, rep: &mut Report<T>| -> Option<()> {
            let (r, skew) = self.at(s)?;
            if r > rep.ratio {
                rep.ratio = r;
                rep.at = self.parameter(s);
            }
            rep.skew = rep.skew.max(skew);
            Some(())
        };
        for j in 0..=samples {
            found(T::from_usize(j) * inv, &mut rep)?;
        }
        let tol = T::from_f64(REPORT_TOLERANCE);
        let inf = T::from_f64(f64::INFINITY);
        let mut stack = [(T::ZERO, T::ONE, 0u32); STACK];
        let mut top = 1;
        let mut budget = REPORT_BUDGET;
        let depth_limit = max_depth::<T>();
        while top > 0 {
            top -= 1;
            let (s0, s1, depth) = stack[top];
            let (ru, su) = match self.bounds(s0, s1, true) {
                Some(b) => (b.speed / self.chord_lo(), b.skew),
                None => (inf, inf),
            };
            let ratio_settled = ru <= rep.ratio * (T::ONE + tol) + T::EPSILON;
            let skew_settled = margin_of_skew(su) >= margin_of_skew(rep.skew) * (T::ONE - tol);
            let exhausted = depth >= depth_limit || budget < 2 || top + 2 > STACK;
            if (ratio_settled && skew_settled) || exhausted {
                rep.ratio_upper = rep.ratio_upper.max(ru);
                rep.skew_upper = rep.skew_upper.max(su);
                continue;
            }
            let mid = (s0 + s1) * T::HALF;
            found(mid, &mut rep)?;
            budget -= 2;
            stack[top] = (mid, s1, depth + 1);
            stack[top + 1] = (s0, mid, depth + 1);
            top += 2;
        }
        // A bound is never below a value it bounds (rounding aside).
        rep.ratio_upper = rep.ratio_upper.max(rep.ratio);
        rep.skew_upper = rep.skew_upper.max(rep.skew);
        Some(rep)
    }
}
