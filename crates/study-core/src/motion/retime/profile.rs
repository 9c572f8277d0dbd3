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

/// The single-limit bounds of `u` of one (velocity, acceleration) pair `(b, a)`.
pub(super) fn pair_cap<T: Real>(a: &[T; 3], b: &[T; 3], vlim: T, alim: T) -> T {
    let inf = T::from_f64(f64::INFINITY);
    let nb = dot(b, b).sqrt();
    let mut cap = inf;
    if vlim.is_finite() && nb > T::ZERO {
        let r = vlim / nb;
        cap = cap.min(r * r);
    }
    if alim.is_finite() {
        let n = dot(&cross(a, b), &cross(a, b)).sqrt();
        if nb == T::ZERO {
            let na = dot(a, a).sqrt();
            if na > T::ZERO {
                cap = cap.min(alim / na);
            }
        } else if n > T::ZERO {
            cap = cap.min(alim * nb / n);
        }
    }
    cap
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
            *hi = hi.min(edge);
        } else {
            *lo = lo.max(edge);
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

impl<T: Real> Node<'_, '_, T> {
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
        let inf = T::from_f64(f64::INFINITY);
        let (mut lo, mut hi) = (-inf, inf);
        let ok = self.for_each_pair(|a, b, point| {
            let (vl, al) = if point { (l.v, l.a) } else { (l.w, l.aw) };
            PairScalar::of(a, b, vl, al).narrow(u, &mut lo, &mut hi)
        });
        (ok && lo <= hi).then_some((lo, hi))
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
                    lo = lo.max(mid - half);
                    hi = hi.min(mid + half);
                }
            }
            lo <= hi
        });
        (ok && lo <= hi).then_some((lo, hi))
    }

    /// The largest admissible `u` (`∞` if nothing bounds it) at which the motion need not
    /// brake harder than `σ ≥ -brake u` (with `brake = 1 / 4h` for the cells `h` at the node:
    /// `u` may fall by at most half across a cell). Without that rule a limit `|a u + b σ| ≤ A`
    /// with a short `b` (near a point where the body stops turning while `ω'` is large, or a
    /// tool point reverses) admits a large `u` only with a braking `σ ≈ -(a·b) u / |b|²` that no
    /// profile on the grid can follow; with it the profile slows down to where it can.
    ///
    /// With the cap, the admissible `σ` there (where it is finite).
    fn cap(&self, l: &Scaled<T>, brake: T) -> (T, Option<(T, T)>) {
        let inf = T::from_f64(f64::INFINITY);
        let ok = |u: T| self.interval(l, u).filter(|(_, hi)| *hi >= -u * brake);
        let mut cap = inf;
        self.for_each_pair(|a, b, point| {
            let (vl, al) = if point { (l.v, l.a) } else { (l.w, l.aw) };
            cap = cap.min(pair_cap(a, b, vl, al));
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
        // (From below, to a relative 2^-40: what it returns is admissible; the pairs as
        // scalars, where they fit, for the many steps.)
        let tol = T::from_f64(1.0 / (1u64 << 40) as f64);
        let lo = match self.scalars(l) {
            // The slack of the σ admitted (concave in u: the admissible set is convex).
            Some(p) => concave_edge(hi, tol, |u| {
                p.raw_interval(u).map(|(lo, h)| h - lo.max(-u * brake))
            }),
            // (Only whether u is admissible: the search bisects.)
            None => concave_edge(hi, tol, |u| ok(u).map(|_| T::ZERO)),
        };
        (lo, self.interval(l, lo))
    }
}

/// The most limited pairs a node's [`PairScalars`] hold (two sides, the angular pair and
/// three body points each); a node with more is examined with the vectors.
const PAIRS: usize = 8;

/// The numbers the admissible `σ` of one limited pair `(a, b)` depend on (`|a|²`, `|b|²`,
/// `a·b`, `|a × b|²`), with the pair's velocity limit squared and acceleration limit: what the
/// bisection of a controllable bound asks many times of the same two nodes.
#[derive(Clone, Copy, Default)]
struct PairScalar<T> {
    aa: T,
    bb: T,
    ab: T,
    axb2: T,
    vl: T,
    al: T,
}

impl<T: Real> PairScalar<T> {
    /// The pair `(a, b)` (`|a u + b σ| ≤ al`, `|b| ṡ ≤ vl`).
    fn of(a: &[T; 3], b: &[T; 3], vl: T, al: T) -> Self {
        let axb = cross(a, b);
        Self {
            aa: dot(a, a),
            bb: dot(b, b),
            ab: dot(a, b),
            axb2: dot(&axb, &axb),
            vl,
            al,
        }
    }

    /// Narrow `(lo, hi)` to the `σ` this pair admits at `u` (the quadratic
    /// `|b|² σ² + 2 (a·b) u σ + |a|² u² - A²` not positive; its discriminant by Lagrange's
    /// identity); `false` if none is left, or `u` exceeds the velocity limit (a slack of `4 ε`).
    fn narrow(&self, u: T, lo: &mut T, hi: &mut T) -> bool {
        let slack = T::ONE + T::from_f64(4.0) * T::EPSILON;
        if self.bb * u > self.vl * self.vl * slack {
            return false;
        }
        if !self.al.is_finite() {
            return *lo <= *hi;
        }
        if self.bb == T::ZERO {
            return self.aa.sqrt() * u <= self.al && *lo <= *hi;
        }
        let disc = self.bb * self.al * self.al - u * u * self.axb2;
        if !(disc >= T::ZERO) {
            return false;
        }
        let mid = -self.ab * u / self.bb;
        let half = disc.sqrt() / self.bb;
        *lo = lo.max(mid - half);
        *hi = hi.min(mid + half);
        *lo <= *hi
    }
}

/// The [`PairScalar`]s of a node under given limits.
struct PairScalars<T> {
    p: [PairScalar<T>; PAIRS],
    n: usize,
}

impl<T: Real> Node<'_, '_, T> {
    /// The node's pairs as scalars under the limits `l` (`None`: more than [`PAIRS`]).
    fn scalars(&self, l: &Scaled<T>) -> Option<PairScalars<T>> {
        let mut out = PairScalars {
            p: [PairScalar::default(); PAIRS],
            n: 0,
        };
        let fits = self.for_each_pair(|a, b, point| {
            if out.n == PAIRS {
                return false;
            }
            let (vl, al) = if point { (l.v, l.a) } else { (l.w, l.aw) };
            out.p[out.n] = PairScalar::of(a, b, vl, al);
            out.n += 1;
            true
        });
        fits.then_some(out)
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

impl<T: Real> PairScalars<T> {
    /// The bounds of the `σ` admissible at `u` ([`Node::interval`] from the scalars), possibly
    /// crossed (then none is), `None` where some limit admits no `σ` at all (or `u` exceeds a
    /// velocity limit).
    fn raw_interval(&self, u: T) -> Option<(T, T)> {
        let inf = T::from_f64(f64::INFINITY);
        let (mut lo, mut hi) = (-inf, inf);
        for q in &self.p[..self.n] {
            let (mut l, mut h) = (-inf, inf);
            if !q.narrow(u, &mut l, &mut h) {
                return None;
            }
            lo = lo.max(l);
            hi = hi.min(h);
        }
        Some((lo, hi))
    }

    /// The bounds of the `σ` for which `(u0 + slope σ, σ)` is admissible ([`Node::line_interval`]
    /// from the scalars, with `|d|²` expanded: along the line the acceleration is
    /// `a u0 + (b + slope a) σ`, so `|d|² = |b|² + slope (2 a·b + slope |a|²)`,
    /// `|c × d|² = u0² |a × b|²` and `c·d = u0 (a·b + slope |a|²)`), possibly crossed, `None`
    /// where some limit admits no `σ` at all.
    fn raw_line_interval(&self, u0: T, slope: T) -> Option<(T, T)> {
        let (mut lo, mut hi) = line_start(u0, slope);
        for q in &self.p[..self.n] {
            velocity_edge(q.vl, q.bb, u0, slope, &mut lo, &mut hi);
            if q.al.is_finite() {
                let dd = q.bb + slope * (T::TWO * q.ab + slope * q.aa);
                if !(dd > T::ZERO) {
                    if q.aa.sqrt() * u0 > q.al {
                        return None;
                    }
                } else {
                    let disc = dd * q.al * q.al - u0 * u0 * q.axb2;
                    if !(disc >= T::ZERO) {
                        return None;
                    }
                    let mid = -u0 * (q.ab + slope * q.aa) / dd;
                    let half = disc.sqrt() / dd;
                    lo = lo.max(mid - half);
                    hi = hi.min(mid + half);
                }
            }
        }
        Some((lo, hi))
    }
}

/// The cap of the node `node` under its knot's fractions, the brake rule taking the shorter
/// of its cells `cell` ([`shorter_cell`]): computed, and kept in the knot
/// ([`TimeKnot::cached_cap`]).
pub(super) fn node_cap<T: Real>(
    node: &Node<'_, '_, T>,
    limits: &RetimeLimits<'_, T>,
    knot: &mut TimeKnot<T>,
    cell: T,
) -> (T, Option<(T, T)>) {
    let brake = T::ONE / (T::from_f64(4.0) * cell);
    let (c, sigma) = node.cap(&limits.scaled(knot.kappa), brake);
    knot.cap = [c, knot.kappa[0], knot.kappa[1]];
    knot.cap_sigma = sigma;
    knot.cap_line = None;
    (c, sigma)
}

/// Note in `knot` the `σ` admissible at the next node `next` (whose knot is `knot1`) along the
/// line from `knot`'s cap, as the backward pass would compute it (for its first test, in
/// [`profile`]). For the threads' first round (feature `std`).
#[cfg(feature = "std")]
pub(super) fn note_cap_line<T: Real>(
    next: &Node<'_, '_, T>,
    limits: &RetimeLimits<'_, T>,
    knot: &mut TimeKnot<T>,
    knot1: &TimeKnot<T>,
) {
    let cap = knot.cap[0];
    if cap.is_finite() {
        let two_h = T::TWO * (knot1.t - knot.t);
        let line = next.line_interval(&limits.scaled(knot1.kappa), cap, two_h);
        knot.cap_line = Some(CapLine {
            kappa: knot1.kappa,
            line,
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
/// After the `first` round only what the changed fractions (the nodes whose `proposal` of the
/// round before is not 1) can change is computed again: a step of a pass is a function of its
/// two nodes' fractions, of the value it starts from and (forward) of the node's controllable
/// bound, so a step whose inputs are all as in the round before is skipped (its old value
/// stands). The profile is the same, bit for bit, as one computed afresh.
pub(super) fn profile<T: Real, M: MotionCurve<T> + ?Sized>(
    grid: &Grid<'_, T, M>,
    limits: &RetimeLimits<'_, T>,
    knots: &mut [TimeKnot<T>],
    jets: &mut [NodeJets<T>],
    first: bool,
) -> Result<()> {
    let n = knots.len();
    let changed = |k: &TimeKnot<T>| first || k.proposal != [T::ONE; 2];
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
    // allows it, else found by bisection (a lower bound: always controllable).
    let mut nodes = Nodes::new(jets, limits);
    let end = own(limits.end);
    // Whether the step's start is as in the round before.
    let mut same_next = false;
    for k in (0..n).rev() {
        if same_next && !changed(&knots[k]) && !changed(&knots[k + 1]) {
            knots[k].ctl_same = true;
            continue;
        }
        let l = limits.scaled(knots[k].kappa);
        let (cap, cap_sigma) = match knots[k].cached_cap() {
            Some(c) => c,
            None => {
                let cell = shorter_cell(
                    k.checked_sub(1).map(|p| knots[p].t),
                    knots[k].t,
                    knots.get(k + 1).map(|x| x.t),
                );
                node_cap(&nodes.get(grid, knots, k)?, limits, &mut knots[k], cell)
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
            let l1 = limits.scaled(knots[k + 1].kappa);
            let k1 = knots[k + 1].ctl;
            let two_h = T::TWO * (knots[k + 1].t - knots[k].t);
            // (At the cap: the σ that reaches K_{k+1} too, for the forward pass; the line's
            // interval at the next node noted beforehand where it was.)
            let at_cap = if cap.is_finite() {
                let line = match knots[k].cap_line {
                    Some(CapLine { kappa, line }) if kappa == knots[k + 1].kappa => line,
                    _ => nodes.pair(grid, knots, k)?[1].line_interval(&l1, cap, two_h),
                };
                Some(match (cap_sigma, line) {
                    (Some((lo, hi)), Some((a, b))) => {
                        let (lo, hi, to) = (lo.max(a), hi.min(b), (k1 - cap) / two_h);
                        reach = lo <= to && to <= hi;
                        lo <= hi.min(to)
                    }
                    _ => false,
                })
            } else {
                None
            };
            if at_cap.is_none_or(|c| c) {
                cap
            } else {
                let [node, next] = nodes.pair(grid, knots, k)?;
                let within = |w0: Option<(T, T)>, w1: Option<(T, T)>, u: T| match (w0, w1) {
                    (Some((lo, hi)), Some((a, b))) => lo.max(a) <= hi.min(b).min((k1 - u) / two_h),
                    _ => false,
                };
                let controllable =
                    |u: T| within(node.interval(&l, u), next.line_interval(&l1, u, two_h), u);
                // (The same two nodes many times: their pairs as scalars where they fit.)
                match node.scalars(&l).zip(next.scalars(&l1)) {
                    Some((p, q)) => concave_edge(cap, control_tol, |u| {
                        match (p.raw_interval(u), q.raw_line_interval(u, two_h)) {
                            (Some((lo, hi)), Some((a, b))) => {
                                Some(hi.min(b).min((k1 - u) / two_h) - lo.max(a))
                            }
                            _ => None,
                        }
                    }),
                    // (Only whether u is controllable: the search bisects.)
                    None => concave_edge(cap, control_tol, |u| controllable(u).then_some(T::ZERO)),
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
        let (lp, l) = (
            limits.scaled(knots[k - 1].kappa),
            limits.scaled(knots[k].kappa),
        );
        let u0 = knots[k - 1].u;
        let ctl = knots[k].ctl;
        let two_h = T::TWO * (knots[k].t - knots[k - 1].t);
        if knots[k - 1].reach && u0 == knots[k - 1].ctl {
            // The backward pass found the σ that reaches K_k from here admissible: the step
            // below would take it (the same arithmetic).
            let u = (u0 + two_h * ((ctl - u0) / two_h)).max(T::ZERO).min(ctl);
            same_prev = !first && knots[k].u == u;
            knots[k].u = u;
            continue;
        }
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
    if let Some(k) = knots.iter().position(|k| !k.u.is_finite()) {
        return Err(Error::RetimeInfeasible {
            reason: "the limits leave the speed unbounded here (the limited quantities do not change along this part of the motion): add a limit that binds, e.g. a speed limit of a body point",
            parameter: knots[k].t.to_f64(),
        });
    }
    // Times and Hermite data.
    knots[0].tau = T::ZERO;
    for k in 0..n {
        knots[k].rate = knots[k].u.sqrt();
    }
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
            // Only whether u is feasible (the nodes' pairs as vectors).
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
