//! The time-optimal profile on the grid of the path parameter (the phase plane of the module
//! documentation of [`super`]): the admissible `(u, σ)` at one path point, the grid's nodes,
//! and the backward (controllable bounds) and forward passes under the nodes' fractions of the
//! limits.

use super::*;
// ---------------------------------------------------------------------------------------
// The admissible region at one path point.

/// `σ` with `|a u + b σ| ≤ lim`: `Some((lo, hi))` (possibly infinite), `None` if empty (one
/// pair's step of [`Node::interval`], for the tests).
#[cfg(test)]
pub(super) fn accel_interval<T: Real>(a: &[T; 3], b: &[T; 3], lim: T, u: T) -> Option<(T, T)> {
    let inf = T::from_f64(f64::INFINITY);
    let (mut lo, mut hi) = (-inf, inf);
    PairScalar::of(a, b, inf, lim)
        .narrow(u, &mut lo, &mut hi)
        .then_some((lo, hi))
}

/// The single-limit bounds of `u` of one (velocity, acceleration) pair `(b, a)` (one pair's
/// step of a node's cap, for the tests).
#[cfg(test)]
pub(super) fn pair_cap<T: Real>(a: &[T; 3], b: &[T; 3], vlim: T, alim: T) -> T {
    PairScalar::of(a, b, vlim, alim).cap()
}

/// `m.min(x)` for a running bound `m` that is never NaN: the same value (`x` where it is
/// below `m`, else `m`; a NaN `x` leaves `m`), as one comparison (`min` also tests `m`).
#[inline]
fn lower<T: Real>(m: T, x: T) -> T {
    if x < m { x } else { m }
}

/// `m.max(x)` for a running bound `m` that is never NaN, as [`lower`].
#[inline]
fn raise<T: Real>(m: T, x: T) -> T {
    if x > m { x } else { m }
}

/// The `σ` along the line `(u0 + slope σ, σ)` with `u ≥ 0`.
fn line_start<T: Real>(u0: T, slope: T) -> (T, T) {
    let inf = T::from_f64(f64::INFINITY);
    if slope > T::ZERO {
        (-u0 / slope, inf)
    } else {
        (-inf, -u0 / slope)
    }
}

/// Narrow `(lo, hi)` to the `σ` along the line `(u0 + slope σ, σ)` where a velocity of squared
/// length `bb u` stays within `vl` (`bb (u0 + slope σ) ≤ V²`, with a slack of `4 ε`).
fn velocity_edge<T: Real>(vl: T, bb: T, u0: T, slope: T, lo: &mut T, hi: &mut T) {
    if vl.is_finite() && bb > T::ZERO {
        let slack = T::ONE + T::from_f64(4.0) * T::EPSILON;
        let edge = (vl * vl * slack / bb - u0) / slope;
        if slope > T::ZERO {
            *hi = lower(*hi, edge);
        } else {
            *lo = raise(*lo, edge);
        }
    }
}

/// The path data at a grid node or a sample: up to two one-sided jets (at a joint of pieces
/// both sides must hold).
pub(super) struct Node<'a, 'p, T> {
    pub(super) sides: [Option<&'a PathJet<T>>; 2],
    pub(super) points: &'p [[T; 3]],
    pub(super) use_points: bool,
}

impl<'a, 'p, T: Real> Node<'a, 'p, T> {
    fn for_each_pair(&self, mut f: impl FnMut(&[T; 3], &[T; 3], bool) -> bool) -> bool {
        for j in self.sides.iter().flatten() {
            if !f(&j.dw, &j.w, false) {
                return false;
            }
            if self.use_points {
                // The moving frame's origin (the default point) moves with p.
                if self.points.is_empty() && !f(&j.ddp, &j.dp, true) {
                    return false;
                }
                for x in self.points {
                    let (d1, d2) = j.point(x);
                    if !f(&d2, &d1, true) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// The interval of admissible `σ` at `u` under the limits `l`, `None` if empty (or if `u`
    /// exceeds a velocity limit).
    fn interval(&self, l: &Scaled<T>, u: T) -> Option<(T, T)> {
        Vectors(self, *l).interval(u)
    }

    /// The interval of `σ` for which `(u0 + slope σ, σ)` is admissible under the limits `l`
    /// (`u ≥ 0` too), `None` if empty: in closed form, as every limit is a quadratic
    /// inequality in `σ` along the line, `|a u0 + (b + slope a) σ| ≤ A` and
    /// `|b|² (u0 + slope σ) ≤ V²` (the same slack as [`Node::interval`]).
    fn line_interval(&self, l: &Scaled<T>, u0: T, slope: T) -> Option<(T, T)> {
        let (mut lo, mut hi) = line_start(u0, slope);
        let ok = self.for_each_pair(|a, b, point| {
            let (vl, lim) = if point { (l.v, l.a) } else { (l.w, l.aw) };
            velocity_edge(vl, dot(b, b), u0, slope, &mut lo, &mut hi);
            if lim.is_finite() {
                let c = a.map(|v| v * u0);
                let d: [T; 3] = core::array::from_fn(|i| b[i] + slope * a[i]);
                let dd = dot(&d, &d);
                if dd == T::ZERO {
                    if dot(&c, &c).sqrt() > lim {
                        return false;
                    }
                } else {
                    let cxd = cross(&c, &d);
                    let disc = dd * lim * lim - dot(&cxd, &cxd);
                    if !(disc >= T::ZERO) {
                        return false;
                    }
                    let mid = -dot(&c, &d) / dd;
                    let half = disc.sqrt() / dd;
                    lo = raise(lo, mid - half);
                    hi = lower(hi, mid + half);
                }
            }
            lo <= hi
        });
        (ok && lo <= hi).then_some((lo, hi))
    }

    /// The node's pairs under the limits `l` as scalars: formed once into `buf` where they
    /// fit, else from the vectors at every use.
    fn pairs<'s>(&'s self, l: &Scaled<T>, buf: &'s mut PairScalars<T>) -> NodePairs<'s, 'a, 'p, T> {
        if buf.form(self, l) {
            NodePairs::Formed(buf)
        } else {
            NodePairs::Vectors(Vectors(self, *l))
        }
    }
}

/// The most limited pairs a node's [`PairScalars`] hold (two sides, the angular pair and
/// three body points each); a node with more is examined with the vectors.
const PAIRS: usize = 8;

/// The numbers the admissible `σ` of one limited pair `(a, b)` depend on (`|a|²`, `|b|²`,
/// `a·b`, `|a × b|²`), with the pair's velocity and acceleration limits: what the cap, the
/// test there and the edge searches ask of a node.
#[derive(Clone, Copy, Default)]
struct PairScalar<T> {
    aa: T,
    bb: T,
    ab: T,
    axb2: T,
    vl: T,
    al: T,
    /// `V² (1 + 4 ε)` (as `(V V) (1 + 4 ε)`) and `|b|² A²` (as `(|b|² A) A`), the parts of
    /// [`PairScalar::narrow`] that do not depend on `u` (an edge search asks it at many).
    vl2: T,
    bb_al2: T,
}

impl<T: Real> PairScalar<T> {
    /// The pair `(a, b)` (`|a u + b σ| ≤ al`, `|b| ṡ ≤ vl`).
    fn of(a: &[T; 3], b: &[T; 3], vl: T, al: T) -> Self {
        let axb = cross(a, b);
        let slack = T::ONE + T::from_f64(4.0) * T::EPSILON;
        let bb = dot(b, b);
        Self {
            aa: dot(a, a),
            bb,
            ab: dot(a, b),
            axb2: dot(&axb, &axb),
            vl,
            al,
            vl2: vl * vl * slack,
            bb_al2: bb * al * al,
        }
    }

    /// The pair's own bound of `u` (`∞` if it has none): `(V / |b|)²`, and where its
    /// acceleration admits some `σ`, `u |a × b| ≤ A |b|` (`|a| u ≤ A` where `b = 0`).
    fn cap(&self) -> T {
        let inf = T::from_f64(f64::INFINITY);
        let nb = self.bb.sqrt();
        let mut cap = inf;
        if self.vl.is_finite() && nb > T::ZERO {
            let r = self.vl / nb;
            cap = lower(cap, r * r);
        }
        if self.al.is_finite() {
            let n = self.axb2.sqrt();
            if nb == T::ZERO {
                let na = self.aa.sqrt();
                if na > T::ZERO {
                    cap = lower(cap, self.al / na);
                }
            } else if n > T::ZERO {
                cap = lower(cap, self.al * nb / n);
            }
        }
        cap
    }

    /// The parts of the pair's limits along lines of slope `slope` that do not depend on
    /// where the line starts.
    fn line(&self, slope: T) -> LineScalar<T> {
        let v_edge = (self.vl.is_finite() && self.bb > T::ZERO).then(|| self.vl2 / self.bb);
        let limited = self.al.is_finite();
        let dd = self.bb + slope * (T::TWO * self.ab + slope * self.aa);
        LineScalar {
            v_edge,
            limited,
            dd,
            cd: self.ab + slope * self.aa,
            dd_al2: dd * self.al * self.al,
            axb2: self.axb2,
            na: self.aa.sqrt(),
            al: self.al,
        }
    }

    /// Narrow `(lo, hi)` to the `σ` this pair admits at `u` (the quadratic
    /// `|b|² σ² + 2 (a·b) u σ + |a|² u² - A²` not positive; its discriminant by Lagrange's
    /// identity); `false` if none is left, or `u` exceeds the velocity limit (a slack of `4 ε`).
    fn narrow(&self, u: T, lo: &mut T, hi: &mut T) -> bool {
        if self.bb * u > self.vl2 {
            return false;
        }
        if !self.al.is_finite() {
            return *lo <= *hi;
        }
        if self.bb == T::ZERO {
            return self.aa.sqrt() * u <= self.al && *lo <= *hi;
        }
        let disc = self.bb_al2 - u * u * self.axb2;
        if !(disc >= T::ZERO) {
            return false;
        }
        let mid = -self.ab * u / self.bb;
        let half = disc.sqrt() / self.bb;
        *lo = raise(*lo, mid - half);
        *hi = lower(*hi, mid + half);
        *lo <= *hi
    }
}

/// The parts of one pair's limits along the lines `(u0 + slope σ, σ)` of one slope that do
/// not depend on `u0` ([`Pairs::raw_line_interval`]: [`Node::line_interval`] from the scalars,
/// with `|d|²` expanded: along the line the acceleration is `a u0 + (b + slope a) σ`, so
/// `|d|² = |b|² + slope (2 a·b + slope |a|²)`, `|c × d|² = u0² |a × b|²` and
/// `c·d = u0 (a·b + slope |a|²)`). Formed once for an edge search, whose lines all have the
/// slope `2h`; each value is the same expression, rounded the same way, as where it is
/// computed for one line, so the intervals are the same, bit for bit.
#[derive(Clone, Copy, Default)]
struct LineScalar<T> {
    /// `V² (1 + 4 ε) / |b|²`, where the pair has a velocity limit and `b ≠ 0`
    /// ([`velocity_edge`]'s).
    v_edge: Option<T>,
    /// Whether the pair has an acceleration limit.
    limited: bool,
    /// `|d|²`, `a·b + slope |a|²`, `|d|² A²` (as `(|d|² A) A`), `|a × b|²`, `|a|` and `A`.
    dd: T,
    cd: T,
    dd_al2: T,
    axb2: T,
    na: T,
    al: T,
}

impl<T: Real> LineScalar<T> {
    /// Narrow `(lo, hi)` to the `σ` this pair admits along the line from `u0` (of the slope
    /// it was formed for); `false` where it admits none at all.
    fn narrow(&self, u0: T, slope: T, lo: &mut T, hi: &mut T) -> bool {
        if let Some(w) = self.v_edge {
            let edge = (w - u0) / slope;
            if slope > T::ZERO {
                *hi = lower(*hi, edge);
            } else {
                *lo = raise(*lo, edge);
            }
        }
        if self.limited {
            if !(self.dd > T::ZERO) {
                return !(self.na * u0 > self.al);
            }
            let disc = self.dd_al2 - u0 * u0 * self.axb2;
            if !(disc >= T::ZERO) {
                return false;
            }
            let mid = -u0 * self.cd / self.dd;
            let half = disc.sqrt() / self.dd;
            *lo = raise(*lo, mid - half);
            *hi = lower(*hi, mid + half);
        }
        true
    }
}

/// The [`LineScalar`]s of a node's pairs for lines of one slope (an edge search's).
struct LineScalars<T> {
    p: [LineScalar<T>; PAIRS],
    n: usize,
    slope: T,
}

impl<T: Real> LineScalars<T> {
    /// Those of `pairs` along lines of slope `slope`, `None` where they are more than
    /// [`PAIRS`].
    fn of(pairs: &impl Pairs<T>, slope: T) -> Option<Self> {
        let mut s = Self {
            p: [LineScalar::default(); PAIRS],
            n: 0,
            slope,
        };
        pairs
            .each(|q| {
                if s.n == PAIRS {
                    return false;
                }
                s.p[s.n] = q.line(slope);
                s.n += 1;
                true
            })
            .then_some(s)
    }

    /// [`Pairs::raw_line_interval`] from `u0` (at the slope formed for).
    fn raw_interval(&self, u0: T) -> Option<(T, T)> {
        let (mut lo, mut hi) = line_start(u0, self.slope);
        let ok = self.p[..self.n]
            .iter()
            .all(|q| q.narrow(u0, self.slope, &mut lo, &mut hi));
        ok.then_some((lo, hi))
    }
}

/// Storage for the [`PairScalar`]s of a node under its limits, formed once for its cap, the
/// test there, the line into it from the node before and the edge searches.
pub(super) struct PairScalars<T> {
    p: [PairScalar<T>; PAIRS],
    n: usize,
}

impl<T: Real> PairScalars<T> {
    /// Empty storage.
    pub(super) fn new() -> Self {
        Self {
            p: [PairScalar::default(); PAIRS],
            n: 0,
        }
    }

    /// Form the pairs of `node` under the limits `l`; `false` (some left out) where they are
    /// more than [`PAIRS`].
    fn form(&mut self, node: &Node<'_, '_, T>, l: &Scaled<T>) -> bool {
        self.n = 0;
        Vectors(node, *l).each(|q| {
            if self.n == PAIRS {
                return false;
            }
            self.p[self.n] = *q;
            self.n += 1;
            true
        })
    }
}

/// The [`PairScalar`]s of a node under its limits, formed from its vectors at every use (a node
/// with more pairs than [`PairScalars`] hold).
pub(super) struct Vectors<'n, 'a, 'p, T>(&'n Node<'a, 'p, T>, Scaled<T>);

/// A node's pairs under its limits ([`Node::pairs`]).
pub(super) enum NodePairs<'n, 'a, 'p, T> {
    Formed(&'n PairScalars<T>),
    Vectors(Vectors<'n, 'a, 'p, T>),
}

impl<T> NodePairs<'_, '_, '_, T> {
    /// Whether the pairs are formed (they fit in [`PairScalars`]).
    fn formed(&self) -> bool {
        matches!(self, NodePairs::Formed(_))
    }
}

/// The limited pairs of a node as [`PairScalar`]s under its limits, and what the profile asks
/// of them.
trait Pairs<T: Real> {
    /// `f` on each pair in turn while it returns `true`; whether it did for all.
    fn each(&self, f: impl FnMut(&PairScalar<T>) -> bool) -> bool;

    /// The bounds of the `σ` admissible at `u`, possibly crossed (then none is), `None` where
    /// some limit admits no `σ` at all (or `u` exceeds a velocity limit).
    fn raw_interval(&self, u: T) -> Option<(T, T)> {
        let inf = T::from_f64(f64::INFINITY);
        let (mut lo, mut hi) = (-inf, inf);
        let ok = self.each(|q| {
            let (mut l, mut h) = (-inf, inf);
            let ok = q.narrow(u, &mut l, &mut h);
            lo = raise(lo, l);
            hi = lower(hi, h);
            ok
        });
        ok.then_some((lo, hi))
    }

    /// The interval of the `σ` admissible at `u`, `None` if empty (or if `u` exceeds a
    /// velocity limit).
    fn interval(&self, u: T) -> Option<(T, T)> {
        self.raw_interval(u).filter(|(lo, hi)| lo <= hi)
    }

    /// The bounds of the `σ` for which `(u0 + slope σ, σ)` is admissible ([`Node::line_interval`]
    /// from the scalars: [`LineScalar`]), possibly crossed, `None` where some limit admits no
    /// `σ` at all.
    fn raw_line_interval(&self, u0: T, slope: T) -> Option<(T, T)> {
        let (mut lo, mut hi) = line_start(u0, slope);
        let ok = self.each(|q| q.line(slope).narrow(u0, slope, &mut lo, &mut hi));
        ok.then_some((lo, hi))
    }

    /// The interval of the `σ` for which `(u0 + slope σ, σ)` is admissible, `None` if empty
    /// (the backward pass's test at a cap: [`Pairs::raw_line_interval`]).
    fn line_interval(&self, u0: T, slope: T) -> Option<(T, T)> {
        self.raw_line_interval(u0, slope)
            .filter(|(lo, hi)| lo <= hi)
    }

    /// The largest admissible `u` (`∞` if nothing bounds it) at which the motion need not
    /// brake harder than `σ ≥ -brake u` (with `brake = 1 / 4h` for the cells `h` at the node:
    /// `u` may fall by at most half across a cell). Without that rule a limit `|a u + b σ| ≤ A`
    /// with a short `b` (near a point where the body stops turning while `ω'` is large, or a
    /// tool point reverses) admits a large `u` only with a braking `σ ≈ -(a·b) u / |b|²` that no
    /// profile on the grid can follow; with it the profile slows down to where it can.
    ///
    /// With the cap, the admissible `σ` there (where it is finite).
    fn cap(&self, brake: T) -> (T, Option<(T, T)>) {
        let inf = T::from_f64(f64::INFINITY);
        let ok = |u: T| self.interval(u).filter(|(_, hi)| *hi >= -u * brake);
        let mut cap = inf;
        self.each(|q| {
            cap = lower(cap, q.cap());
            true
        });
        let mut hi = cap;
        if !hi.is_finite() {
            // Nothing bounds u alone; limits together still may (a joint's two sides).
            let mut u = T::ONE;
            let big = T::from_f64(if T::EPSILON.to_f64() > 1e-10 {
                1e15
            } else {
                1e60
            });
            while ok(u).is_some() {
                u *= T::from_f64(16.0);
                if u > big {
                    return (inf, None);
                }
            }
            hi = u;
        }
        if let Some(sigma) = ok(hi) {
            return (hi, Some(sigma));
        }
        // From below, to a relative 2^-40 (what it returns is admissible), on the slack of the
        // σ admitted (concave in u: the admissible set is convex).
        let tol = T::from_f64(1.0 / (1u64 << 40) as f64);
        let lo = concave_edge(hi, tol, |u| {
            self.raw_interval(u)
                .map(|(lo, h)| h - raise(lo, -u * brake))
        });
        (lo, self.interval(lo))
    }
}

impl<T: Real> Pairs<T> for PairScalars<T> {
    fn each(&self, f: impl FnMut(&PairScalar<T>) -> bool) -> bool {
        self.p[..self.n].iter().all(f)
    }
}

impl<T: Real> Pairs<T> for Vectors<'_, '_, '_, T> {
    fn each(&self, mut f: impl FnMut(&PairScalar<T>) -> bool) -> bool {
        let l = &self.1;
        self.0.for_each_pair(|a, b, point| {
            let (vl, al) = if point { (l.v, l.a) } else { (l.w, l.aw) };
            f(&PairScalar::of(a, b, vl, al))
        })
    }
}

impl<T: Real> Pairs<T> for NodePairs<'_, '_, '_, T> {
    fn each(&self, f: impl FnMut(&PairScalar<T>) -> bool) -> bool {
        match self {
            NodePairs::Formed(p) => p.each(f),
            NodePairs::Vectors(v) => v.each(f),
        }
    }
}

/// The largest `u` in `[0, hi]` found where `slack(u) ≥ 0`, for a `slack` concave in `u` with
/// `slack(0) ≥ 0` and `slack(hi) < 0` or undefined (`None`: some limit admits no `σ` at all
/// there), to a relative `tol` of `hi`: regula falsi with the Illinois rule (the end kept twice
/// has its slack halved), a bisection where the slack is undefined or 0 at the feasible end
/// (a slack that is only `Some(0)` or `None`, feasible or not, is searched by bisection). For
/// a concave slack the chord from a feasible to an infeasible point meets 0 at a feasible
/// point, so what it returns is always feasible (a lower bound of the edge) and it takes about
/// half the steps of a bisection (the tests: 15 where it takes 32).
fn concave_edge<T: Real>(hi: T, tol: T, slack: impl Fn(T) -> Option<T>) -> T {
    let (mut a, mut b) = (T::ZERO, hi);
    let (mut fa, mut fb) = (slack(a).unwrap_or(T::ZERO).max(T::ZERO), slack(b));
    let mut kept = 0i8;
    let width = tol * hi;
    for _ in 0..60 {
        if !(b - a > width) {
            break;
        }
        let mid = (a + b) * T::HALF;
        let x = match fb {
            // (A slack of 0 at the feasible end, e.g. where the next node must be reached at
            // rest, gives the chord nothing to go by: bisect.)
            Some(f) if fa > T::ZERO && fa - f > T::ZERO => {
                let x = a + fa * ((b - a) / (fa - f));
                // (Not too near an end: the chord's steps can crawl.)
                let margin = (b - a) * T::from_f64(1.0 / 64.0);
                x.max(a + margin).min(b - margin)
            }
            _ => mid,
        };
        match slack(x) {
            Some(f) if f >= T::ZERO => {
                a = x;
                fa = f;
                if kept == 1 {
                    fb = fb.map(|v| v * T::HALF);
                }
                kept = 1;
            }
            f => {
                b = x;
                fb = f;
                if kept == -1 {
                    fa *= T::HALF;
                }
                kept = -1;
            }
        }
    }
    a
}

/// The controllable bound of a node `p` below its cap `cap` with the next node `q` (whose
/// controllable bound is `k1`, a cell `two_h / 2` away), to a relative `tol`: the largest `u`
/// for which some `σ` is admissible at `p` at `u` and at `q` at `u + two_h σ`, with that below
/// `k1`, by [`concave_edge`] on the slack of those `σ`.
fn controllable_edge<T: Real>(
    p: &impl Pairs<T>,
    q: &impl Pairs<T>,
    cap: T,
    k1: T,
    two_h: T,
    tol: T,
) -> T {
    // (The parts of q's limits along the lines that do not depend on u, once.)
    let line = LineScalars::of(q, two_h);
    concave_edge(cap, tol, |u| {
        let along = match &line {
            Some(l) => l.raw_interval(u),
            None => q.raw_line_interval(u, two_h),
        };
        match (p.raw_interval(u), along) {
            (Some((lo, hi)), Some((a, b))) => {
                Some(lower(lower(hi, b), (k1 - u) / two_h) - raise(lo, a))
            }
            _ => None,
        }
    })
}

/// The cap of the node `node` under its knot's fractions, the brake rule taking the shorter
/// of its cells `cell` ([`shorter_cell`]): computed, and kept in the knot
/// ([`TimeKnot::cached_cap`]). Returns the node's pairs under those fractions (formed into
/// `buf` where they fit), for the line into the node from the node before.
pub(super) fn node_cap<'s, 'a, 'p, T: Real>(
    node: &'s Node<'a, 'p, T>,
    limits: &RetimeLimits<'_, T>,
    knot: &mut TimeKnot<T>,
    cell: T,
    buf: &'s mut PairScalars<T>,
) -> NodePairs<'s, 'a, 'p, T> {
    let brake = T::ONE / (T::from_f64(4.0) * cell);
    let pairs = node.pairs(&limits.scaled(knot.kappa), buf);
    let (c, sigma) = pairs.cap(brake);
    knot.cap = [c, knot.kappa[0], knot.kappa[1]];
    knot.cap_sigma = sigma;
    knot.cap_line = None;
    pairs
}

/// Note in `knot` the `σ` admissible at the next node (whose knot is `knot1` and whose pairs
/// are `next`) along the line from `knot`'s cap, as the backward pass would compute it (for its
/// first test, in [`profile`]). For the threads' first round (feature `std`).
#[cfg(feature = "std")]
pub(super) fn note_cap_line<T: Real>(
    next: &NodePairs<'_, '_, '_, T>,
    knot: &mut TimeKnot<T>,
    knot1: &TimeKnot<T>,
) {
    let cap = knot.cap[0];
    if cap.is_finite() {
        let two_h = T::TWO * (knot1.t - knot.t);
        knot.cap_line = Some(CapLine {
            kappa: knot1.kappa,
            line: next.line_interval(cap, two_h),
        });
    }
}

/// `s̈` at a node between cells with the accelerations `a` and `b`: their harmonic mean
/// where they have the same sign (at most twice the smaller one, as in monotone Hermite
/// interpolation: a cell's law then stays close to its own `σ`), 0 where they differ. Both
/// are admissible at the node, and so is any value between them (the admissible `σ` form an
/// interval), which this is.
pub(super) fn node_acceleration<T: Real>(a: T, b: T) -> T {
    if a > T::ZERO && b > T::ZERO || a < T::ZERO && b < T::ZERO {
        T::TWO * a * b / (a + b)
    } else {
        T::ZERO
    }
}

/// The time-optimal profile under the nodes' fractions of the limits, then the Hermite data.
///
/// After the `first` round only what the changed fractions (the nodes whose knot notes that
/// the round before `changed` them) can change is computed again: a step of a pass is a
/// function of its two nodes' fractions, of the value it starts from and (forward) of the
/// node's controllable bound, so a step whose inputs are all as in the round before is skipped
/// (its old value stands). The profile is the same, bit for bit, as one computed afresh.
pub(super) fn profile<T: Real, M: MotionCurve<T> + ?Sized>(
    grid: &Grid<'_, T, M>,
    limits: &RetimeLimits<'_, T>,
    knots: &mut [TimeKnot<T>],
    jets: &mut [NodeJets<T>],
    first: bool,
) -> Result<()> {
    let n = knots.len();
    let changed = |k: &TimeKnot<T>| first || k.changed;
    // The relative precision of a controllable bound not at the node's cap (`2^-30`).
    let control_tol = T::from_f64(1.0 / (1u64 << 30) as f64);
    let own = |b: Boundary| match b {
        Boundary::Rest => T::ZERO,
        Boundary::OwnSpeed => T::ONE,
    };
    // Backward: the controllable bound K_k of every node, the largest u_k from which the rest
    // of the grid can be run within the limits (the reachability analysis of TOPP-RA): the
    // largest u ≤ cap_k for which some σ is admissible at node k at u, at node k + 1 at
    // u + 2hσ, with 0 ≤ u + 2hσ ≤ K_{k+1}. The u that allow this form an interval [0, K_k]
    // (the projection of a convex set that holds (0, 0)); K_k is the cap where the cap
    // allows it, else found by regula falsi (a lower bound: always controllable).
    let mut nodes = Nodes::new(jets, limits);
    let end = own(limits.end);
    // The pairs of the nodes k and k + 1, formed where they fit: those of node i in buf[i % 2]
    // if formed[i % 2] is i (in this pass: for its cap, the line into it or an edge search).
    let mut buf = [PairScalars::new(), PairScalars::new()];
    let mut formed = [None; 2];
    // Whether the step's start is as in the round before.
    let mut same_next = false;
    for k in (0..n).rev() {
        if same_next && !changed(&knots[k]) && !changed(&knots[k + 1]) {
            knots[k].ctl_same = true;
            continue;
        }
        let [b0, b1] = &mut buf;
        let (here, there) = if k % 2 == 0 { (b0, b1) } else { (b1, b0) };
        let (cap, cap_sigma) = match knots[k].cached_cap() {
            Some(c) => c,
            None => {
                let cell = shorter_cell(
                    k.checked_sub(1).map(|p| knots[p].t),
                    knots[k].t,
                    knots.get(k + 1).map(|x| x.t),
                );
                let node = nodes.get(grid, knots, k)?;
                let pairs = node_cap(&node, limits, &mut knots[k], cell, here);
                formed[k % 2] = pairs.formed().then_some(k);
                (knots[k].cap[0], knots[k].cap_sigma)
            }
        };
        let mut reach = false;
        let ctl = if k + 1 == n {
            if end > cap {
                return Err(Error::RetimeInfeasible {
                    reason: "the motion's own speed at the end exceeds the limits",
                    parameter: knots[k].t.to_f64(),
                });
            }
            end
        } else {
            let k1 = knots[k + 1].ctl;
            let two_h = T::TWO * (knots[k + 1].t - knots[k].t);
            // (At the cap: the σ that reaches K_{k+1} too, for the forward pass; the line's
            // interval at the next node noted beforehand where it was.)
            let at_cap = if cap.is_finite() {
                let line = match knots[k].cap_line {
                    Some(CapLine { kappa, line }) if kappa == knots[k + 1].kappa => line,
                    _ if formed[(k + 1) % 2] == Some(k + 1) => there.line_interval(cap, two_h),
                    _ => {
                        let next = nodes.get(grid, knots, k + 1)?;
                        let q = next.pairs(&limits.scaled(knots[k + 1].kappa), there);
                        formed[(k + 1) % 2] = q.formed().then_some(k + 1);
                        q.line_interval(cap, two_h)
                    }
                };
                Some(match (cap_sigma, line) {
                    // (The cap's σ are an interval's bounds, never NaN: raise and lower are
                    // max and min there.)
                    (Some((lo, hi)), Some((a, b))) => {
                        let (lo, hi, to) = (raise(lo, a), lower(hi, b), (k1 - cap) / two_h);
                        reach = lo <= to && to <= hi;
                        lo <= lower(hi, to)
                    }
                    _ => false,
                })
            } else {
                None
            };
            if at_cap.is_none_or(|c| c) {
                cap
            } else {
                // (The same two nodes many times: their pairs as scalars, where they fit.)
                if formed[k % 2] == Some(k) && formed[(k + 1) % 2] == Some(k + 1) {
                    controllable_edge(&*here, &*there, cap, k1, two_h, control_tol)
                } else {
                    let (l, l1) = (
                        limits.scaled(knots[k].kappa),
                        limits.scaled(knots[k + 1].kappa),
                    );
                    let [node, next] = nodes.pair(grid, knots, k)?;
                    let (p, q) = (node.pairs(&l, here), next.pairs(&l1, there));
                    formed[k % 2] = p.formed().then_some(k);
                    formed[(k + 1) % 2] = q.formed().then_some(k + 1);
                    controllable_edge(&p, &q, cap, k1, two_h, control_tol)
                }
            }
        };
        same_next = !first && knots[k].ctl == ctl;
        knots[k].ctl_same = same_next;
        knots[k].ctl = ctl;
        knots[k].reach = reach && ctl == cap;
    }
    // Forward: from node k - 1 at u_{k-1}, the largest u_k ≤ K_k whose cell acceleration
    // σ = (u_k - u_{k-1}) / 2h is admissible at both nodes (closed form: a line through the
    // convex admissible set of node k). Such a σ exists wherever u_{k-1} ≤ K_{k-1}: where
    // rounding (or a bisection's last step) leaves none, the largest σ of node k - 1 is taken
    // and the certificate finds the excess.
    let start = own(limits.start);
    if start > knots[0].ctl {
        return Err(Error::RetimeInfeasible {
            reason: if start > knots[0].cap[0] {
                "the motion's own speed at the start exceeds the limits"
            } else {
                "the motion cannot start at its own speed: it could not slow down in time for the limits ahead"
            },
            parameter: knots[0].t.to_f64(),
        });
    }
    knots[0].u = start;
    let mut same_prev = !first;
    for k in 1..n {
        if same_prev && knots[k].ctl_same && !changed(&knots[k]) && !changed(&knots[k - 1]) {
            continue;
        }
        let u0 = knots[k - 1].u;
        let ctl = knots[k].ctl;
        let two_h = T::TWO * (knots[k].t - knots[k - 1].t);
        if knots[k - 1].reach && u0 == knots[k - 1].ctl {
            // The backward pass found the σ that reaches K_k from here admissible: the step
            // below would take it (the same arithmetic, but for the rounding of the line's
            // interval, which the backward pass takes from the pairs' scalars).
            let u = (u0 + two_h * ((ctl - u0) / two_h)).max(T::ZERO).min(ctl);
            same_prev = !first && knots[k].u == u;
            knots[k].u = u;
            continue;
        }
        let (lp, l) = (
            limits.scaled(knots[k - 1].kappa),
            limits.scaled(knots[k].kappa),
        );
        let [prev, node] = nodes.pair(grid, knots, k - 1)?;
        let (lo0, hi0) = prev.interval(&lp, u0).unwrap_or((T::ZERO, T::ZERO));
        let s_hi = hi0.min((ctl - u0) / two_h);
        let explicit = (u0 + two_h * hi0).max(T::ZERO).min(ctl);
        let u = if lo0.is_finite() && s_hi.is_finite() {
            match node.line_interval(&l, u0, two_h) {
                Some((a, b)) if lo0.max(a) <= s_hi.min(b) => {
                    (u0 + two_h * s_hi.min(b)).max(T::ZERO).min(ctl)
                }
                _ => explicit,
            }
        } else {
            ctl
        };
        same_prev = !first && knots[k].u == u;
        knots[k].u = u;
    }
    if limits.end == Boundary::OwnSpeed && knots[n - 1].u < T::ONE {
        return Err(Error::RetimeInfeasible {
            reason: "the motion's own speed at the end cannot be reached within the limits",
            parameter: knots[n - 1].t.to_f64(),
        });
    }
    // Times and Hermite data (the first node whose u is not finite an error, before any
    // other of these).
    for kn in knots.iter_mut() {
        if !kn.u.is_finite() {
            return Err(Error::RetimeInfeasible {
                reason: "the limits leave the speed unbounded here (the limited quantities do not change along this part of the motion): add a limit that binds, e.g. a speed limit of a body point",
                parameter: kn.t.to_f64(),
            });
        }
        kn.rate = kn.u.sqrt();
    }
    knots[0].tau = T::ZERO;
    let mut sigma_prev = T::ZERO;
    for k in 0..n - 1 {
        let h = knots[k + 1].t - knots[k].t;
        let vs = knots[k].rate + knots[k + 1].rate;
        if !(vs > T::ZERO) {
            return Err(Error::RetimeInfeasible {
                reason: "the limits stop the motion here (no admissible speed)",
                parameter: knots[k].t.to_f64(),
            });
        }
        let dtau = T::TWO * h / vs;
        knots[k + 1].tau = knots[k].tau + dtau;
        let sigma = (knots[k + 1].u - knots[k].u) / (T::TWO * h);
        knots[k].accel = if k == 0 {
            sigma
        } else {
            node_acceleration(sigma_prev, sigma)
        };
        sigma_prev = sigma;
    }
    knots[n - 1].accel = sigma_prev;
    for kn in knots.iter_mut() {
        kn.accel_left = kn.accel;
    }
    if !knots[n - 1].tau.is_finite() {
        return Err(Error::Overflow);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The edge of a concave slack is found from below, to its tolerance and in a few steps:
    /// a smooth slack, one that is 0 wherever feasible (a node that must be reached at rest),
    /// one undefined past the edge (a limit with no `σ` at all), and one that only tells
    /// feasible from not.
    #[test]
    fn concave_edge_finds_the_edge_from_below() {
        let tol = 1.0 / (1u64 << 30) as f64;
        type Slack<'a> = &'a dyn Fn(f64) -> Option<f64>;
        let cases: [(Slack, f64, usize); 4] = [
            (&|u: f64| Some(1.0 - u * u), 1.0, 16),
            (
                &|u: f64| Some(if u <= 0.3 { 0.0 } else { 0.3 - u }),
                0.3,
                40,
            ),
            (&|u: f64| (u <= 0.7).then(|| (0.7 - u).sqrt()), 0.7, 40),
            // Only whether u is feasible.
            (&|u: f64| (u <= 0.55).then_some(0.0), 0.55, 40),
        ];
        for (slack, edge, most) in cases {
            let steps = core::cell::Cell::new(0);
            let got = concave_edge(4.0, tol, |u| {
                steps.set(steps.get() + 1);
                slack(u)
            });
            assert!(slack(got).is_some_and(|s| s >= 0.0), "{got} not feasible");
            assert!(got <= edge && edge - got <= 4.0 * tol, "{got} {edge}");
            assert!(steps.get() <= most, "{} steps", steps.get());
        }
    }
}
