//! The time-optimal profile on the grid of the path parameter (the phase plane of the module
//! documentation of [`super`]): the backward (controllable bounds) and forward passes under the
//! nodes' fractions of the limits, on the admissible region at each node ([`super::node`]).

use super::*;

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
/// first test, in [`profile()`]). For the threads' first round (feature `std`).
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
/// After the `first` round only what the changed fractions (the nodes whose `proposal` of the
/// round before is not 1) can change is computed again: a step of a pass is a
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
