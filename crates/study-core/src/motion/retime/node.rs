//! The admissible `(u, σ)` at one path point of the phase plane (the module documentation of
//! [`super`]): a grid node's one-sided jets ([`Node`]), its limited pairs as the scalars the
//! admissible `σ` depend on ([`PairScalar`], formed once a pass into [`PairScalars`]), the
//! node's cap, the interval of `σ` at a `u` and along a line of the phase plane.

use super::*;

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
pub(super) fn lower<T: Real>(m: T, x: T) -> T {
    if x < m { x } else { m }
}

/// `m.max(x)` for a running bound `m` that is never NaN, as [`lower`].
#[inline]
pub(super) fn raise<T: Real>(m: T, x: T) -> T {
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
        below_on_line(vl * vl * slack / bb, u0, slope, lo, hi);
    }
}

/// Narrow `(lo, hi)` to the `σ` along the line `(u0 + slope σ, σ)` where `u ≤ w`.
fn below_on_line<T: Real>(w: T, u0: T, slope: T, lo: &mut T, hi: &mut T) {
    let edge = (w - u0) / slope;
    if slope > T::ZERO {
        *hi = lower(*hi, edge);
    } else {
        *lo = raise(*lo, edge);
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
                if self.points.is_empty() {
                    let (d1, d2) = j.profile_point(&[T::ZERO; 3]);
                    if !f(&d2, &d1, true) {
                        return false;
                    }
                }
                for x in self.points {
                    let (d1, d2) = j.profile_point(x);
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
    pub(super) fn interval(&self, l: &Scaled<T>, u: T) -> Option<(T, T)> {
        Vectors(self, *l).interval(u)
    }

    /// The interval of `σ` for which `(u0 + slope σ, σ)` is admissible under the limits `l`
    /// (`u ≥ 0` too), `None` if empty: in closed form, as every limit is a quadratic
    /// inequality in `σ` along the line, `|a u0 + (b + slope a) σ| ≤ A` and
    /// `|b|² (u0 + slope σ) ≤ V²` (the same slack as [`Node::interval`]).
    ///
    /// The forward pass takes its `σ` from here: the law's own steps. The backward pass's
    /// tests and edge searches take the scalars' form ([`Pairs::line_interval`],
    /// [`LineScalar`]), cheaper for many lines of one node, whose expanded `|d|²` can lose
    /// digits where `b + slope a` nearly vanishes.
    pub(super) fn line_interval(&self, l: &Scaled<T>, u0: T, slope: T) -> Option<(T, T)> {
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
    pub(super) fn pairs<'s>(
        &'s self,
        l: &Scaled<T>,
        buf: &'s mut PairScalars<T>,
    ) -> NodePairs<'s, 'a, 'p, T> {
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
pub(super) struct PairScalar<T> {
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
            below_on_line(w, u0, slope, lo, hi);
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
pub(super) struct LineScalars<T> {
    p: [LineScalar<T>; PAIRS],
    n: usize,
    slope: T,
}

impl<T: Real> LineScalars<T> {
    /// Those of `pairs` along lines of slope `slope`, `None` where they are more than
    /// [`PAIRS`].
    pub(super) fn of(pairs: &impl Pairs<T>, slope: T) -> Option<Self> {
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
    pub(super) fn raw_interval(&self, u0: T) -> Option<(T, T)> {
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
    pub(super) fn formed(&self) -> bool {
        matches!(self, NodePairs::Formed(_))
    }
}

/// The limited pairs of a node as [`PairScalar`]s under its limits, and what the profile asks
/// of them.
pub(super) trait Pairs<T: Real> {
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
pub(super) fn concave_edge<T: Real>(hi: T, tol: T, slack: impl Fn(T) -> Option<T>) -> T {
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
