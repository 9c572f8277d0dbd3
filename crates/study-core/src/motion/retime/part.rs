//! Upper bounds of the limited quantities on one part of a cell of the time law (what the
//! certificate of a cell, [`super::certify`], is made of).
//!
//! On a part `[θ0, θ1]` of a cell the law `s(θ)` is the cell's quintic restricted there (in
//! Bernstein form: blossoming), running from `s0` to `s1`. A limited vector of the retimed
//! motion is `b(s) ṡ` (a velocity: `b = ω` or `X'`) or `a(s) ṡ² + b(s) s̈` (an acceleration:
//! `a = ω'` or `X''`), with `a`, `b` functions of the path parameter. Replace each by its
//! chord in `s` between the part's ends, `a0 + (a1 - a0) λ`, `λ = (s - s0) / (s1 - s0)`: the
//! error is at most `sup|a''| Δs² / 8` (`Δs = s1 - s0`; the interpolation error of a chord)
//! where the law increases, so that `s` stays in `[s0, s1]`. What is left,
//!
//! `P(θ) = a0 u + (a1 - a0) λ u + b0 σ + (b1 - b0) λ σ`   (`u = ṡ²`, `σ = s̈`),
//!
//! is a vector polynomial in `θ` (degree 13; for a velocity `b0 ṡ + (b1 - b0) λ ṡ`, degree 9)
//! whose Bernstein coefficients are products of the law's: its norm is at most the largest
//! norm of its coefficients (convex hull). So, with the law's own sups on the part,
//!
//! `|a u + b σ| ≤ max_i |P_i| + Δs²/8 (sup|a''| sup u + sup|b''| sup|σ|)`,
//!
//! and `|b ṡ| ≤ max_i |P_i| + Δs²/8 sup|b''| sup ṡ`. The end values `a0, a1, b0, b1` are the
//! exact second-order jets of eq. (7) ([`super::jet`]) with a relative rounding allowance; the
//! sups of the second derivatives of `a` and `b` in the path parameter (up to the fourth
//! derivative of a point's path and the third of `ω`) come from [`super::bounds`] (Bernstein
//! hulls of eq. (7)'s numerators and Leibniz's rule): coarse, but multiplied by `Δs²`. The law
//! enters exactly (its coefficients), so a switch of the profile, where the C² law changes `s̈`
//! quickly, needs no bound of the law's higher derivatives. Both the hull's excess and the
//! chord's error are `O(H²)` in the part's width: where a part's bound exceeds the accepted
//! fraction of a limit while its end values do not, it is halved (depth first, on a fixed
//! stack: no allocation), the path bounds of the parent serving until they no longer suffice.
//! The law is also proved non-decreasing on every part (the Bernstein coefficients of `ṡ` are
//! not negative, less their rounding allowance).
//!
//! # Two bounds of `P`
//! [`hull_bound`] takes the convex hull of `P`'s Bernstein coefficients (the law's polynomials
//! of degree 13, [`PartLaw`]). [`vertex_bound`] is coarser and a fraction of the cost: the
//! norm is convex, so a chord's velocity is at most `(1 - λ) |b0| + λ |b1|` times `ṡ` (a scalar
//! polynomial of degree 9), and a chord's acceleration, convex in `λ` and in `(u, σ)`, is
//! largest at a corner of the box of their ranges on the part. The certificate tries the
//! corners first, and where it asks only whether they settle the part ([`Corners`]), a
//! quantity takes the box of the ends' lengths instead where that settles it (`max |b| sup ṡ`,
//! `max |a| sup u + max |b| sup |σ|`: no corner, no polynomial of the law).

use super::bounds::*;
use super::certify::{Inv, POINT_ROUNDING};
use super::*;

/// The Bernstein coefficients of the product of two polynomials in Bernstein form over the
/// same interval (degrees `A - 1`, `B - 1`; `C = A + B - 1`): in the scaled basis
/// (`C(n, i) a_i`) a product is a convolution.
fn bmul<T: Real, const A: usize, const B: usize, const C: usize>(a: &[T; A], b: &[T; B]) -> [T; C] {
    let (m, n) = (A - 1, B - 1);
    let sa: [T; A] = core::array::from_fn(|i| a[i] * T::from_f64(BIN[m][i]));
    let sb: [T; B] = core::array::from_fn(|j| b[j] * T::from_f64(BIN[n][j]));
    let mut out = [T::ZERO; C];
    for (i, ai) in sa.iter().enumerate() {
        for (j, bj) in sb.iter().enumerate() {
            out[i + j] += *ai * *bj;
        }
    }
    for (k, o) in out.iter_mut().enumerate() {
        *o *= T::from_f64(INV_BIN[m + n][k]);
    }
    out
}

/// Degree elevation to `C - 1` (the product with 1).
fn elevate<T: Real, const A: usize, const R: usize, const C: usize>(a: &[T; A]) -> [T; C] {
    bmul::<T, A, R, C>(a, &[T::ONE; R])
}

/// The law's velocity polynomials on a part (in the part's local time): `ṡ` and `λ ṡ`
/// (degree 9), with `λ` (degree 5).
pub(super) struct PartVelocity<T> {
    lam: [T; 6],
    v: [T; 10],
    lv: [T; 10],
}

/// The coefficients of `λ = (s - s0) / Δs` (degree 5) on the part whose law's position
/// coefficients are `o` ([`law_part`](super::law::law_part); 0 where the part does not advance).
fn part_lambda<T: Real>(o: &[T; 6]) -> [T; 6] {
    let ds = o[5] - o[0];
    if ds > T::ZERO {
        core::array::from_fn(|i| (o[i] - o[0]) / ds)
    } else {
        [T::ZERO; 6]
    }
}

/// The [`PartVelocity`] of the part whose law's coefficients (position, `ṡ`) are `o`, `d1`
/// ([`law_part`](super::law::law_part)).
pub(super) fn part_velocity<T: Real>(o: &[T; 6], d1: &[T; 5]) -> PartVelocity<T> {
    let lam = part_lambda(o);
    PartVelocity {
        lam,
        v: elevate::<T, 5, 6, 10>(d1),
        lv: bmul(&lam, d1),
    }
}

/// The law on a part as the scalar polynomials `P` is made of (all in the part's local time):
/// `ṡ`, `λ ṡ` (degree 9), `u`, `λ u`, `σ`, `λ σ` (degree 13).
pub(super) struct PartLaw<T> {
    v: [T; 10],
    lv: [T; 10],
    u: [T; 14],
    lu: [T; 14],
    s: [T; 14],
    ls: [T; 14],
}

/// The [`PartLaw`] of the part with the velocity polynomials `pv` and the law's coefficients
/// `d1` (`ṡ`), `d2` (`s̈`).
pub(super) fn part_law<T: Real>(pv: PartVelocity<T>, d1: &[T; 5], d2: &[T; 4]) -> PartLaw<T> {
    let PartVelocity { lam, v, lv } = pv;
    let u: [T; 9] = bmul(d1, d1);
    let lu: [T; 14] = bmul(&lam, &u);
    let ls9: [T; 9] = bmul(&lam, d2);
    PartLaw {
        v,
        lv,
        u: elevate::<T, 9, 6, 14>(&u),
        lu,
        s: elevate::<T, 4, 11, 14>(d2),
        ls: elevate::<T, 9, 6, 14>(&ls9),
    }
}

/// The law's ranges on a part, with their rounding allowances: what [`vertex_bound`] and the
/// chord's error ([`chord_bound`]) take.
pub(super) struct PartRange<T> {
    /// `ṡ ∈ [v_lo, sup_v]`, `s̈ ∈ [s_lo, s_hi]` (`sup_s = max |s̈|`), `sup_u = sup_v²`.
    v_lo: T,
    sup_v: T,
    s_lo: T,
    s_hi: T,
    sup_u: T,
    sup_s: T,
    /// `Δs` (with its allowance) and `s0`, relative to the cell's start.
    pub(super) ds: T,
    pub(super) s0: T,
    /// `ṡ ≥ 0` on the part (its Bernstein coefficients, less their allowance).
    pub(super) increasing: bool,
}

/// The [`PartRange`] of the part with the law's coefficients `o`, `d1`, `d2`
/// ([`law_part`](super::law::law_part)) and the allowances `allow`
/// ([`law_allowance`](super::law::law_allowance)).
pub(super) fn part_range<T: Real>(
    o: &[T; 6],
    d1: &[T; 5],
    d2: &[T; 4],
    allow: &[T; 3],
) -> PartRange<T> {
    let (v_lo, v_hi) = extremes(d1);
    let (s_lo, s_hi) = extremes(d2);
    let increasing = v_lo >= -allow[1];
    let sup_v = v_hi.max(-v_lo) + allow[1];
    let (s_lo, s_hi) = (s_lo - allow[2], s_hi + allow[2]);
    PartRange {
        v_lo: (v_lo - allow[1]).max(T::ZERO),
        sup_v,
        s_lo,
        s_hi,
        sup_u: sup_v * sup_v,
        sup_s: s_hi.max(-s_lo),
        ds: o[5] - o[0] + allow[0] + allow[0],
        s0: o[0],
        increasing,
    }
}

/// The smallest and the largest of `c`, as folds of `min` and `max` from `c[0]` give them (a
/// NaN skipped, unless all are NaN): by one comparison a value where `c[0]` is not NaN (the
/// running bounds are never NaN then; a NaN value fails both comparisons), else by the folds.
#[allow(clippy::eq_op)] // (`c[0] != c[0]`: whether it is NaN.)
fn extremes<T: Real>(c: &[T]) -> (T, T) {
    if c[0] != c[0] {
        return c
            .iter()
            .fold((c[0], c[0]), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
    }
    let (mut lo, mut hi) = (c[0], c[0]);
    for v in &c[1..] {
        if *v < lo {
            lo = *v;
        }
        if *v > hi {
            hi = *v;
        }
    }
    (lo, hi)
}

/// Upper bounds of the four ratios on a part with ends `p0`, `p1` and the law's coefficients
/// of the position and of `ṡ` ([`law_part`](super::law::law_part)), less the chord's error,
/// without the law's polynomials of degree 13:
/// - a chord's velocity: `|b0 + λ Δb| ≤ (1 - λ) |b0| + λ |b1|` (a norm is convex), so
///   `|b0 + λ Δb| ṡ` is at most the largest Bernstein coefficient of the scalar polynomial
///   `(|b0| + (|b1| - |b0|) λ) ṡ` (`ṡ ≥ 0`, `λ ∈ [0, 1]` on an increasing part): one product,
///   of the chord's length bound (degree 5) and `ṡ` (degree 4);
/// - a chord's acceleration `|(a0 + λ Δa) u + (b0 + λ Δb) σ|` is convex in `λ` and in
///   `(u, σ)`, so on the box `λ ∈ [0, 1]`, `u ∈ [v_lo², sup_v²]`, `σ ∈ [s_lo, s_hi]` (which
///   holds the part's `(λ, ṡ², s̈)`) it is largest at one of the box's eight corners.
///
/// Coarser than [`hull_bound`] where the law's speed changes along the part (the box forgets
/// how `u` and `σ` move together), and a fraction of its cost: where it settles a part (a
/// part at a velocity limit, or far from the acceleration limits), the law's polynomials of
/// degree 13 are not formed.
///
/// `law`: the part's law ranges and their allowances; with `coarse`, the box of the ends'
/// lengths where that lets it stand for the corners, and `None` as soon as a quantity does
/// not settle ([`pair_ratios`]).
fn vertex_bound<T: Real>(
    ends: (&PathJet<T>, &PathJet<T>),
    law: (&PartRange<T>, &[T; 3]),
    (o, d1): (&[T; 6], &[T; 5]),
    inv: &Inv<T>,
    limits: &RetimeLimits<'_, T>,
    coarse: Option<&Coarse<T>>,
) -> Option<[T; 4]> {
    let range = law.0;
    let (u_lo, u_hi) = (range.v_lo * range.v_lo, range.sup_u);
    // (In exact arithmetic `(n0 + Δn λ) ṡ = n0 ṡ + Δn λ ṡ`, the hull's velocity polynomials
    // [`PartVelocity`] with the lengths for the vectors. The roundings of the product, a few
    // `ε` of `max(n0, n1) max |ṡ_i|` in a coefficient, are within [`pair_ratios`]'s
    // allowances: `grow`, and `max(n0, n1)` times that of `ṡ`, at least `32 ε max |ṡ_i|`.)
    let velocity = |_: &[T; 3], _: &[T; 3], [n0, n1]: [T; 2]| {
        let dn = n1 - n0;
        let length = part_lambda(o).map(|l| n0 + dn * l);
        let c: [T; 10] = bmul(&length, d1);
        c.iter().fold(T::ZERO, |m, v| m.max(*v))
    };
    let acceleration = |a: (&[T; 3], &[T; 3]), b: (&[T; 3], &[T; 3])| {
        let mut m = T::ZERO;
        for (a, b) in [(a.0, b.0), (a.1, b.1)] {
            for u in [u_lo, u_hi] {
                for s in [range.s_lo, range.s_hi] {
                    let x = a[0] * u + b[0] * s;
                    let y = a[1] * u + b[1] * s;
                    let z = a[2] * u + b[2] * s;
                    m = m.max(x * x + y * y + z * z);
                }
            }
        }
        m.sqrt()
    };
    pair_ratios(ends, law, inv, limits, coarse, velocity, acceleration)
}

/// What lets the box of a pair's lengths stand for a finer bound in [`pair_ratios`]: the
/// chord's errors under the path bounds at hand (as ratios: [`chord_bound`] of 0) and the
/// accepted fraction of the limits.
struct Coarse<T> {
    chord: [T; 4],
    accept: T,
}

/// Whether a part settles by its corners (without the law's polynomials of degree 13) under
/// given path bounds: [`vertex_bound`], with the box of the ends' lengths where that settles
/// a quantity ([`pair_ratios`]).
pub(super) struct Corners<'a, T> {
    ends: (&'a PathJet<T>, &'a PathJet<T>),
    range: &'a PartRange<T>,
    /// The part's law: its coefficients of the position and of `ṡ`
    /// ([`law_part`](super::law::law_part)), and their allowances.
    law: (&'a [T; 6], &'a [T; 5]),
    law_allow: &'a [T; 3],
    /// Whether the box may stand for the corners where it settles a quantity (a retiming asks
    /// only whether the part settles; [`super::Retimed::certified_ratios`] wants the corners'
    /// bounds).
    coarse: bool,
}

impl<'a, T: Real> Corners<'a, T> {
    /// The corners of the part with ends `ends`, law ranges `range`, law coefficients `law`
    /// (position, `ṡ`) and allowances `law_allow`; `coarse`: whether the box may stand for them.
    pub(super) fn new(
        ends: (&'a PathJet<T>, &'a PathJet<T>),
        range: &'a PartRange<T>,
        law: (&'a [T; 6], &'a [T; 5]),
        law_allow: &'a [T; 3],
        coarse: bool,
    ) -> Self {
        Self {
            ends,
            range,
            law,
            law_allow,
            coarse,
        }
    }

    /// The bounds of the four ratios under the path bounds `pb`, the chord's error included
    /// ([`chord_bound`]), if the law increases and they are all within `accept`; `None` where
    /// the part does not settle so (without the corners where the law is not proved increasing
    /// or the chord's error alone exceeds `accept`: no bound of them could settle it then).
    pub(super) fn settle(
        &self,
        pb: &PathBounds<T>,
        inv: &Inv<T>,
        limits: &RetimeLimits<'_, T>,
        accept: T,
    ) -> Option<[T; 4]> {
        let within = |b: &[T; 4]| b.iter().all(|v| *v <= accept);
        // (A bound `≥ 0` plus the chord's error rounds to at least the chord's error.)
        let chord = chord_bound(&[T::ZERO; 4], self.range, pb, inv);
        if !(self.range.increasing && within(&chord)) {
            return None;
        }
        let coarse = self.coarse.then_some(Coarse { chord, accept });
        let law = (self.range, self.law_allow);
        let corner = vertex_bound(self.ends, law, self.law, inv, limits, coarse.as_ref())?;
        // ([`chord_bound`] of the corners: the same sums.)
        let b = core::array::from_fn(|i| corner[i] + chord[i]);
        within(&b).then_some(b)
    }
}

/// The four ratios on a part with ends `(j0, j1)` over the limited pairs (the angular one and
/// every limited point's), from bounds of a chord's velocity `velocity(b0, b1, [|b0|, |b1|])`
/// and acceleration `acceleration((a0, a1), (b0, b1))` (of the law as computed, `law`: its
/// ranges and allowances): with the rounding of the points (`POINT_ROUNDING`) and the law's
/// allowances (`ṡ` and `σ` off by theirs, `u` by `2 sup ṡ` that of `ṡ`).
///
/// With `coarse`, a pair's quantity takes instead the box of the ends' lengths wherever that
/// settles it (its ratio plus `coarse`'s chord error within the accepted fraction), and the
/// closure is not called for it:
/// - a chord's velocity: `|b0 + λ Δb| ṡ ≤ max(|b0|, |b1|) sup ṡ` (a norm is convex, `λ ∈ [0, 1]`
///   and `ṡ ≥ 0` on an increasing part);
/// - a chord's acceleration: `|(a0 + λ Δa) u + (b0 + λ Δb) σ| ≤ max(|a0|, |a1|) sup u +
///   max(|b0|, |b1|) sup |σ|` (the triangle inequality, and the same convexity).
///
/// The box forgets the vectors' directions, so it is never below the corners' bound but for
/// roundings, and it takes a few operations on the lengths formed anyway: most quantities of a
/// smooth motion's cells are far from their limits. (Products and sums of numbers `≥ 0`, each
/// rounding once, relative `ε`: fewer roundings than the corners', within the same
/// allowances.)
///
/// With `coarse`, only whether every quantity settles matters ([`Corners::settle`]): `None`
/// as soon as one ratio plus its chord error exceeds the accepted fraction (then so does the
/// largest over the points, the ratio [`Corners::settle`] would test: a rounded sum does not
/// fall where a term grows). Without `coarse`, always `Some`.
fn pair_ratios<T: Real>(
    (j0, j1): (&PathJet<T>, &PathJet<T>),
    (range, law_allow): (&PartRange<T>, &[T; 3]),
    inv: &Inv<T>,
    limits: &RetimeLimits<'_, T>,
    coarse: Option<&Coarse<T>>,
    velocity: impl Fn(&[T; 3], &[T; 3], [T; 2]) -> T,
    acceleration: impl Fn((&[T; 3], &[T; 3]), (&[T; 3], &[T; 3])) -> T,
) -> Option<[T; 4]> {
    let grow = T::ONE + T::EPSILON * T::from_f64(POINT_ROUNDING);
    let (av, as_) = (law_allow[1], law_allow[2]);
    let au = T::TWO * range.sup_v * av;
    // The ends' lengths, once a pair (the root of the larger square is the larger root).
    let norms = |x: &[T; 3], y: &[T; 3]| [dot(x, x).sqrt(), dot(y, y).sqrt()];
    let big = |n: [T; 2]| n[0].max(n[1]);
    // Quantity `q`'s ratio from the box `boxed` where `coarse` lets it stand, else from
    // `fine()`, with the allowances `allow` (added in this order). (The box's own roundings, at
    // most three of relative `ε` on numbers `≥ 0`, are within these allowances: the law's sups
    // in the box already hold theirs, and each allowance is at least `32 ε` of the product it
    // follows.)
    let pick = |q: usize, boxed: T, [a0, a1]: [T; 2], fine: &dyn Fn() -> T| {
        let of = |m: T| (m * grow + a0 + a1) * inv.l[q];
        if let Some(c) = coarse {
            let r = of(boxed);
            if r + c.chord[q] <= c.accept {
                return Some(r);
            }
            let r = of(fine());
            // (A NaN goes on, as it would without the test.)
            return (!(r + c.chord[q] > c.accept)).then_some(r);
        }
        Some(of(fine()))
    };
    let vel = |q: usize, b0: &[T; 3], b1: &[T; 3], nb: [T; 2]| {
        let boxed = big(nb) * range.sup_v;
        pick(q, boxed, [big(nb) * av, T::ZERO], &|| velocity(b0, b1, nb))
    };
    let acc = |q: usize, a0: &[T; 3], a1: &[T; 3], b0: &[T; 3], b1: &[T; 3], nb: [T; 2]| {
        let na = norms(a0, a1);
        let boxed = big(na) * range.sup_u + big(nb) * range.sup_s;
        let allow = [big(na) * au, big(nb) * as_];
        pick(q, boxed, allow, &|| acceleration((a0, a1), (b0, b1)))
    };
    let mut out = [T::ZERO; 4];
    if inv.l[0] > T::ZERO || inv.l[1] > T::ZERO {
        let nw = norms(&j0.w, &j1.w);
        if inv.l[0] > T::ZERO {
            out[0] = vel(0, &j0.w, &j1.w, nw)?;
        }
        if inv.l[1] > T::ZERO {
            out[1] = acc(1, &j0.dw, &j1.dw, &j0.w, &j1.w, nw)?;
        }
    }
    if limits.has_points() && (inv.l[2] > T::ZERO || inv.l[3] > T::ZERO) {
        // (The origin where no point is given: one loop body.)
        let origin = [T::ZERO; 3];
        let origin = core::iter::once(&origin).filter(|_| limits.points.is_empty());
        for x in origin.chain(limits.points) {
            let (b0, a0) = j0.point(x);
            let (b1, a1) = j1.point(x);
            let nb = norms(&b0, &b1);
            if inv.l[2] > T::ZERO {
                out[2] = out[2].max(vel(2, &b0, &b1, nb)?);
            }
            if inv.l[3] > T::ZERO {
                out[3] = out[3].max(acc(3, &a0, &a1, &b0, &b1, nb)?);
            }
        }
    }
    Some(out)
}

/// `max_i |P_i|` of a velocity `b0 ṡ + (b1 - b0) λ ṡ`.
fn hull_velocity<T: Real>(pl: &PartLaw<T>, b0: &[T; 3], b1: &[T; 3]) -> T {
    let [x0, y0, z0] = *b0;
    let (dx, dy, dz) = (b1[0] - x0, b1[1] - y0, b1[2] - z0);
    let mut m = T::ZERO;
    for (v, lv) in pl.v.iter().zip(pl.lv.iter()) {
        let x = x0 * *v + dx * *lv;
        let y = y0 * *v + dy * *lv;
        let z = z0 * *v + dz * *lv;
        m = m.max(x * x + y * y + z * z);
    }
    m.sqrt()
}

/// `max_i |P_i|` of an acceleration `a0 u + (a1 - a0) λ u + b0 σ + (b1 - b0) λ σ`.
fn hull_acceleration<T: Real>(pl: &PartLaw<T>, a: (&[T; 3], &[T; 3]), b: (&[T; 3], &[T; 3])) -> T {
    let da = [0, 1, 2].map(|k| a.1[k] - a.0[k]);
    let db = [0, 1, 2].map(|k| b.1[k] - b.0[k]);
    let (a0, b0) = (a.0, b.0);
    let mut m = T::ZERO;
    for i in 0..14 {
        let (u, lu, s, ls) = (pl.u[i], pl.lu[i], pl.s[i], pl.ls[i]);
        let x = a0[0] * u + da[0] * lu + b0[0] * s + db[0] * ls;
        let y = a0[1] * u + da[1] * lu + b0[1] * s + db[1] * ls;
        let z = a0[2] * u + da[2] * lu + b0[2] * s + db[2] * ls;
        m = m.max(x * x + y * y + z * z);
    }
    m.sqrt()
}

/// The bounds of the four ratios on a part with ends `p0`, `p1` and law `pl`, less the chord's
/// error (which [`chord_bound`] adds for given path bounds): the hulls of the polynomials `P`
/// with their rounding allowances. A part whose hull part alone exceeds a limit cannot be
/// accepted with any path bounds: it is halved without computing its own.
pub(super) fn hull_bound<T: Real>(
    ends: (&PathJet<T>, &PathJet<T>),
    pl: &PartLaw<T>,
    range: &PartRange<T>,
    inv: &Inv<T>,
    limits: &RetimeLimits<'_, T>,
    law_allow: &[T; 3],
) -> [T; 4] {
    pair_ratios(
        ends,
        (range, law_allow),
        inv,
        limits,
        None,
        |b0, b1, _| hull_velocity(pl, b0, b1),
        |a, b| hull_acceleration(pl, a, b),
    )
    // (Without the box: always `Some`.)
    .unwrap_or([T::from_f64(f64::INFINITY); 4])
}

/// The bounds of the four ratios on a part with law `pl`: its [`hull_bound`] `hull` plus the
/// chord's error under the path bounds `pb` (`Δs²/8` times the sups of the second derivatives
/// in `s` of the limited vectors; the same for every limited point: `pb` bounds them all).
pub(super) fn chord_bound<T: Real>(
    hull: &[T; 4],
    pl: &PartRange<T>,
    pb: &PathBounds<T>,
    inv: &Inv<T>,
) -> [T; 4] {
    let c = pl.ds * pl.ds / T::from_f64(8.0);
    let (x3, x4) = (pb.x[3], pb.x[4]);
    let e = [
        c * pb.w[2] * pl.sup_v,
        c * (pb.w[3] * pl.sup_u + pb.w[2] * pl.sup_s),
        c * x3 * pl.sup_v,
        c * (x4 * pl.sup_u + x3 * pl.sup_s),
    ];
    core::array::from_fn(|i| {
        if inv.l[i] > T::ZERO {
            hull[i] + e[i] * inv.l[i]
        } else {
            hull[i]
        }
    })
}

#[cfg(test)]
mod tests {
    use super::super::law::*;
    use super::*;

    /// The chords' velocity and acceleration of a cell of the tests' piece, sampled densely,
    /// stay below both bounds of a part; on a part at constant `ṡ` the two agree.
    #[test]
    fn both_bounds_hold_the_chord_and_agree_at_constant_speed() {
        let (b, span, _, _) = test_piece();
        let limits = RetimeLimits {
            angular_speed: Some(1.0),
            angular_acceleration: Some(1.0),
            speed: Some(1.0),
            acceleration: Some(1.0),
            ..RetimeLimits::default()
        };
        let inv = Inv::new(&limits.scaled([1.0; 2]));
        let (s0, s1) = (0.2, 0.45);
        let point = |s: f64| jet_at(&b, span, s).expect("off G^u");
        let (j0, j1) = (point(s0), point(s1));
        let dt = (s1 - s0) * span;
        // (rate, accel) at both ends: speeding up, braking, constant speed.
        for (r0, a0, r1, a1) in [
            (0.8, 1.5, 1.3, 0.4),
            (1.2, -0.9, 0.7, -2.0),
            (1.0, 0.0, 1.0, 0.0),
        ] {
            let knot = |tau: f64, t: f64, rate: f64, accel: f64| TimeKnot {
                tau,
                t,
                rate,
                accel,
                accel_left: accel,
                ..TimeKnot::default()
            };
            let k0 = knot(0.0, 0.0, r0, a0);
            let k1 = knot(2.0 * dt / (r0 + r1), dt, r1, a1);
            let law = cell_law(&k0, &k1);
            let allow = law_allowance(&law);
            let (o, d1, d2) = law_part(&law, 0.0, 1.0);
            let range = part_range(&o, &d1, &d2, &allow);
            assert!(range.increasing);
            let law_range = (&range, &allow);
            let corner = vertex_bound((&j0, &j1), law_range, (&o, &d1), &inv, &limits, None)
                .expect("without the box: always");
            let pl = part_law(part_velocity(&o, &d1), &d1, &d2);
            let hull = hull_bound((&j0, &j1), &pl, &range, &inv, &limits, &allow);
            let mut most = [0.0f64; 4];
            let chord =
                |x: &[f64; 3], y: &[f64; 3], l: f64| [0, 1, 2].map(|k| x[k] + l * (y[k] - x[k]));
            for i in 0..=400 {
                let [t, v, a] = hermite(&k0, &k1, i as f64 / 400.0);
                let l = t / dt;
                let pairs = [
                    ((&j0.w, &j1.w), (&j0.dw, &j1.dw)),
                    ((&j0.dp, &j1.dp), (&j0.ddp, &j1.ddp)),
                ];
                for (q, ((b0, b1), (c0, c1))) in pairs.into_iter().enumerate() {
                    let bv = chord(b0, b1, l);
                    let av = chord(c0, c1, l);
                    let vel = norm(bv.map(|x| x * v));
                    let acc = norm([0, 1, 2].map(|k| av[k] * v * v + bv[k] * a));
                    for (got, k) in [(vel, 2 * q), (acc, 2 * q + 1)] {
                        most[k] = most[k].max(got);
                        assert!(
                            got <= corner[k] * (1.0 + 1e-12),
                            "{k}: {got} > corner {}",
                            corner[k]
                        );
                        assert!(
                            got <= hull[k] * (1.0 + 1e-12),
                            "{k}: {got} > hull {}",
                            hull[k]
                        );
                    }
                }
            }
            // Not vacuous: both near the chord's largest values (the hull far nearer where `ṡ`
            // changes much across the part, here by up to 60 %).
            for k in 0..4 {
                assert!(hull[k] < 1.1 * most[k], "{k}: {most:?} {hull:?}");
                assert!(corner[k] < 2.0 * most[k], "{k}: {most:?} {corner:?}");
            }
            if a0 == 0.0 && a1 == 0.0 {
                for k in 0..4 {
                    assert!(
                        (corner[k] - hull[k]).abs() <= 1e-9 * hull[k],
                        "{k}: {corner:?} {hull:?}"
                    );
                }
            }
        }
    }
}
