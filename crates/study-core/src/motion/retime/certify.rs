//! The certificate of one cell of the time law: upper bounds of the retimed motion's angular
//! speed and acceleration and of its body points' speeds and accelerations over the whole
//! cell, not at samples.
//!
//! The cell is cut into parts where needed ([`super::part`] bounds each part): where a part's
//! bound exceeds the accepted fraction of a limit while its end values do not, it is halved
//! (depth first, on a fixed stack: no allocation), the path bounds of the parent serving until
//! they no longer suffice; a part computes its own (tight) path bounds ([`super::taylor`])
//! only where the law's hull leaves room for them. Most cells of a smooth motion settle as one
//! part, by its corners ([`Corners`]: most of their quantities by the ends' lengths alone).

use super::bounds::*;
use super::law::*;
use super::part::*;
use super::taylor::*;
use super::*;

/// The deepest halving of a cell (parts of `2^-16` of it).
const MAX_DEPTH: usize = 16;
/// Parts examined per cell before the certificate gives up (the cell then fails: never an
/// unchecked accept).
const CELL_BUDGET: usize = 2048;
/// Relative rounding allowance on the values at the ends of a part (the jets of eq. (7)
/// there), in units of `ε`.
pub(super) const POINT_ROUNDING: f64 = 2048.0;

/// What the certificate found on one cell: upper bounds of the ratios to their limits of the
/// angular speed, angular acceleration, speed and acceleration (of the limited points) over
/// the cell (`∞` where none could be proved), whether the ends of some part already exceed
/// the accepted fraction (a violation at a point, not a weakness of the bound), and the
/// largest ratios at the ends of the parts examined (lower bounds of the largest).
#[derive(Clone, Copy, Debug)]
pub(super) struct CellCertificate<T> {
    pub(super) ratio: [T; 4],
    pub(super) at_point: bool,
    pub(super) seen: [T; 4],
}

/// The cell between two knots of one piece, ready for point values.
pub(super) struct CellData<'a, T> {
    pub(super) k0: &'a TimeKnot<T>,
    pub(super) k1: &'a TimeKnot<T>,
    pub(super) segment: usize,
    /// The curve the cell's piece lies on: its jets, and the numerators the bounds take.
    pub(super) carrier: &'a Carrier<T>,
}

/// The inverses of the limits (0 where none is given).
pub(super) struct Inv<T> {
    pub(super) l: [T; 4],
}

impl<T: Real> Inv<T> {
    /// The inverses of the full limits `full`.
    pub(super) fn new(full: &Scaled<T>) -> Self {
        let inv = |v: T| {
            if v.is_finite() { T::ONE / v } else { T::ZERO }
        };
        Self {
            l: [inv(full.w), inv(full.aw), inv(full.v), inv(full.a)],
        }
    }
}

/// A point of the cell: the path's jet there and the ratios of the four kinds of quantity.
#[derive(Clone, Copy)]
struct Pt<T> {
    jet: PathJet<T>,
    r: [T; 4],
}

/// The point at `θ` of the cell.
fn at<T: Real>(
    cell: &CellData<'_, T>,
    limits: &RetimeLimits<'_, T>,
    inv: &Inv<T>,
    theta: T,
    hint: Option<(T, &PathJet<T>)>,
) -> Result<Pt<T>> {
    let mut slot = None;
    let (law, jet) = jet_of(cell, theta, hint, &mut slot)?;
    Ok(Pt {
        jet: *jet,
        r: ratios(jet, law, limits, inv),
    })
}

/// The law `(t, ṡ, s̈)` at `θ` of the cell and the path's jet there: `hint` where it was
/// computed at that very parameter (a node's, [`NodeJets`]), else (the node's parameter and
/// the law's end round differently) computed into `slot`.
fn jet_of<'h, T: Real>(
    cell: &CellData<'_, T>,
    theta: T,
    hint: Option<(T, &'h PathJet<T>)>,
    slot: &'h mut Option<PathJet<T>>,
) -> Result<([T; 3], &'h PathJet<T>)> {
    let law = hermite(cell.k0, cell.k1, theta);
    let s = cell.carrier.local(law[0]);
    if let Some((_, jet)) = hint.filter(|(hs, _)| *hs == s) {
        return Ok((law, jet));
    }
    let jet = cell
        .carrier
        .jet(s)
        .ok_or(Error::CurveMeetsExceptionalSpace {
            segment: cell.segment,
        })?;
    Ok((law, slot.insert(jet)))
}

/// The ratios to their limits of the four kinds of quantity where the path's jet is `jet` and
/// the law `law` (`t, ṡ, s̈`).
fn ratios<T: Real>(
    jet: &PathJet<T>,
    law: [T; 3],
    limits: &RetimeLimits<'_, T>,
    inv: &Inv<T>,
) -> [T; 4] {
    let [_, sd, sdd] = law;
    let u = sd * sd;
    let mut r = [T::ZERO; 4];
    r[0] = norm(jet.w) * sd * inv.l[0];
    r[1] = norm([0, 1, 2].map(|k| jet.dw[k] * u + jet.w[k] * sdd)) * inv.l[1];
    if limits.has_points() {
        let mut each = |x: &[T; 3]| {
            let (d1, d2) = jet.point(x);
            r[2] = r[2].max(norm(d1) * sd * inv.l[2]);
            r[3] = r[3].max(norm([0, 1, 2].map(|k| d2[k] * u + d1[k] * sdd)) * inv.l[3]);
        };
        if limits.points.is_empty() {
            each(&[T::ZERO; 3]);
        }
        for x in limits.points {
            each(x);
        }
    }
    r
}

/// What the certificate of a carrier's cells shares: the numerators of its curve
/// ([`Carrier`]) and the bounds of its path over the whole carrier.
pub(super) struct PieceCache<T> {
    polys: PiecePolys<T>,
    whole: Option<PathBounds<T>>,
    /// The tight bounds over the whole carrier ([`taylor_path_bounds`], with `whole` where
    /// that is smaller), once a cell of the carrier needs more than `whole`: `None` until then.
    tight: Option<Option<PathBounds<T>>>,
    /// Whether it holds the piece of the cells certified (else filled on first use:
    /// [`certify_cell`] needs it only for a cell that does not fail at its ends).
    ready: bool,
    /// The law (`t`, `ṡ`, `s̈`) and the ratios at the end of the carrier's cell certified
    /// last: the next cell's start ratios where its law there is the same (the same node: `t`
    /// grows along the nodes; the same `s̈` from both sides). On one carrier both cells take
    /// the same jet there (the node's, a piece's joint inside a carrier having one side, or
    /// computed at the same local parameter), so that [`ratios`] would give the same numbers.
    end: Option<([T; 3], [T; 4])>,
}

impl<T: Real> PieceCache<T> {
    /// An empty cache, filled on first use.
    pub(super) fn empty() -> Self {
        Self {
            polys: PiecePolys::empty(),
            whole: None,
            tight: None,
            ready: false,
            end: None,
        }
    }

    /// Mark the cache empty: the next cell is on another piece.
    pub(super) fn forget(&mut self) {
        self.ready = false;
        self.end = None;
    }

    /// The cache of the carrier `carrier` (in place: about 1.4 KB in f64).
    pub(super) fn fill(&mut self, carrier: &Carrier<T>, limits: &RetimeLimits<'_, T>) {
        self.ready = true;
        let (b, span) = (&carrier.b, carrier.span);
        let rotation = limits.needs_rotation();
        if carrier.cubic {
            let cubic: [[T; 8]; 4] = core::array::from_fn(|i| b[i]);
            fill_piece_polys(&cubic, rotation, &mut self.polys);
        } else {
            fill_piece_polys(b, rotation, &mut self.polys);
        }
        let (points, origin) = limited_points(limits);
        self.whole = leibniz_path_bounds(&self.polys, T::ZERO, T::ONE, span, points, origin);
        self.tight = None;
    }

    /// The tight bounds ([`PieceCache::tight`]) of the carrier `carrier` (the one filled),
    /// computed on first use.
    fn tight(
        &mut self,
        carrier: &Carrier<T>,
        limits: &RetimeLimits<'_, T>,
    ) -> Option<PathBounds<T>> {
        if let Some(tight) = self.tight {
            return tight;
        }
        let (points, origin) = limited_points(limits);
        let own = taylor_path_bounds(&self.polys, T::ZERO, T::ONE, carrier.span, points, origin);
        let tight = match (own, self.whole) {
            (Some(a), Some(b)) => Some(PathBounds {
                w: core::array::from_fn(|k| a.w[k].min(b.w[k])),
                x: core::array::from_fn(|k| a.x[k].min(b.x[k])),
            }),
            (a, b) => a.or(b),
        };
        self.tight = Some(tight);
        tight
    }
}

/// The body points whose path the bounds need, and whether the origin is one (the default).
fn limited_points<'p, T: Real>(limits: &RetimeLimits<'p, T>) -> (&'p [[T; 3]], bool) {
    if limits.has_points() {
        (limits.points, limits.points.is_empty())
    } else {
        (&[], false)
    }
}

/// One part waiting on the stack.
#[derive(Clone, Copy)]
struct Part<T> {
    th: [T; 2],
    depth: usize,
    parent: Option<PathBounds<T>>,
    /// The parent's gap (its largest bound over the accepted fraction less the largest
    /// value at its ends), and the halvings in a row that did not halve it: a gap that
    /// halving does not shrink is not the chord's error but rounding allowances (a limit far
    /// below what the certificate can resolve), and the part is given up after
    /// [`MAX_STALLS`] of them instead of being halved to the budget.
    gap: T,
    stalls: u8,
}

/// Halvings in a row that do not halve a part's gap before it is given up ([`Part::gap`]).
const MAX_STALLS: u8 = 3;

/// Certify the cell: halve its parts until every bound is within `accept` of its limit (or,
/// with `stop_at_point`, until the ends of a part exceed it), the depth or the budget ends.
/// `hints`: the path's jets at the cell's ends where known, with their local parameters (used
/// where that is the parameter the law's end gives).
pub(super) fn certify_cell<T: Real>(
    cell: &CellData<'_, T>,
    piece: &mut PieceCache<T>,
    limits: &RetimeLimits<'_, T>,
    inv: &Inv<T>,
    accept: T,
    stop_at_point: bool,
    hints: [Option<(T, &PathJet<T>)>; 2],
) -> Result<CellCertificate<T>> {
    let inf = T::from_f64(f64::INFINITY);
    let h = cell.k1.tau - cell.k0.tau;
    if !(h > T::ZERO && h.is_finite()) {
        return Ok(CellCertificate {
            ratio: [inf; 4],
            at_point: true,
            seen: [inf; 4],
        });
    }
    let law = cell_law(cell.k0, cell.k1);
    let allow = law_allowance(&law);
    let grow = T::ONE + T::EPSILON * T::from_f64(POINT_ROUNDING);
    let mut best = [T::ZERO; 4];
    let mut seen = [T::ZERO; 4];
    let mut at_point = false;
    // The ends' jets where they are (a node's, mostly: not copied unless the cell is cut).
    let (mut slot0, mut slot1) = (None, None);
    let (law0, j0) = jet_of(cell, T::ZERO, hints[0], &mut slot0)?;
    let (law1, j1) = jet_of(cell, T::ONE, hints[1], &mut slot1)?;
    let r0 = match piece.end {
        Some((law, r)) if law == law0 => r,
        _ => ratios(j0, law0, limits, inv),
    };
    let r1 = ratios(j1, law1, limits, inv);
    piece.end = Some((law1, r1));
    if stop_at_point {
        // The first step of the loop below where it stops there (without the piece's cache).
        let at_ends: [T; 4] = core::array::from_fn(|i| r0[i].max(r1[i]) * grow);
        if at_ends.iter().any(|e| !(*e <= accept)) {
            let first = core::array::from_fn(|i| T::ZERO.max(at_ends[i]));
            return Ok(CellCertificate {
                ratio: first,
                at_point: true,
                seen: first,
            });
        }
    }
    if !piece.ready {
        piece.fill(cell.carrier, limits);
    }
    // The whole cell as one part, settled by its corners (most cells of a smooth motion):
    // the first step of the loop below, without its stack; with the carrier's coarse bounds,
    // then (computed once a carrier) its tight ones.
    let mut parent = piece.whole;
    if stop_at_point {
        let (o, d1, d2) = law_part(&law, T::ZERO, T::ONE);
        let range = part_range(&o, &d1, &d2, &allow);
        // (Only whether it settles matters here: the box may stand for the corners.)
        let corners = Corners::new((j0, j1), &range, (&o, &d1), &allow, true);
        let settles = |pb: &PathBounds<T>| {
            corners
                .settle(pb, inv, limits, accept)
                .map(|b| CellCertificate {
                    ratio: b.map(|v| v.max(T::ZERO)),
                    at_point: false,
                    seen: core::array::from_fn(|i| r0[i].max(r1[i]) * grow),
                })
        };
        if let Some(c) = piece.whole.as_ref().and_then(settles) {
            return Ok(c);
        }
        // (A cubic carrier's coarse bounds are near its tight ones: degree 6, a smooth segment.)
        if range.increasing && !cell.carrier.cubic {
            parent = piece.tight(cell.carrier, limits);
            if let Some(c) = parent.as_ref().and_then(settles) {
                return Ok(c);
            }
        }
    } else if !cell.carrier.cubic {
        // (An audit, [`Retimed::certified_ratios`]: a quartic carrier's tight bounds from the
        // start, which a retiming takes where the coarse ones do not settle the cell; under
        // the coarse ones alone the parts of a fast-turning piece may not settle within the
        // budget, and the bound reported would be theirs.)
        parent = piece.tight(cell.carrier, limits);
    }
    let polys = &piece.polys;
    // (Options: only the discriminants are written, not the parts.)
    let mut stack: [Option<Part<T>>; MAX_DEPTH + 2] = [None; MAX_DEPTH + 2];
    // The ends of the parts waiting: they tile the rest of the cell, so part `i` of the stack
    // runs from `ends[i + 1]` to `ends[i]` (each point kept once: a point is a path jet).
    let mut ends: [Option<Pt<T>>; MAX_DEPTH + 3] = [None; MAX_DEPTH + 3];
    ends[0] = Some(Pt { jet: *j1, r: r1 });
    ends[1] = Some(Pt { jet: *j0, r: r0 });
    stack[0] = Some(Part {
        th: [T::ZERO, T::ONE],
        depth: 0,
        parent,
        gap: inf,
        stalls: 0,
    });
    let mut top = 1;
    let mut used = 0;
    let to_local = |t: T| cell.carrier.local(t).max(T::ZERO).min(T::ONE);
    while top > 0 {
        top -= 1;
        let (Some(part), Some(p0), Some(p1)) = (stack[top].take(), &ends[top + 1], &ends[top])
        else {
            break;
        };
        used += 1;
        let at_ends: [T; 4] = core::array::from_fn(|i| p0.r[i].max(p1.r[i]) * grow);
        seen = core::array::from_fn(|i| seen[i].max(at_ends[i]));
        if at_ends.iter().any(|e| !(*e <= accept)) {
            at_point = true;
            if stop_at_point {
                // A violation at a point: its size is what the repair needs.
                best = core::array::from_fn(|i| best[i].max(at_ends[i]));
                break;
            }
        }
        let (o, d1, d2) = law_part(&law, part.th[0], part.th[1]);
        let range = part_range(&o, &d1, &d2, &allow);
        let fits = |b: &[T; 4]| range.increasing && b.iter().all(|v| *v <= accept);
        // The corners first: where they settle the part under the parent's path bounds, the
        // law's polynomials are not needed.
        // (A retiming asks only whether they settle: there the box may stand for them.)
        let corners = Corners::new((&p0.jet, &p1.jet), &range, (&o, &d1), &allow, stop_at_point);
        // (The whole cell's corners were tried under the same bounds above.)
        let tried = stop_at_point && part.depth == 0;
        if let (false, Some(pb)) = (tried, part.parent.as_ref())
            && let Some(b) = corners.settle(pb, inv, limits, accept)
        {
            for i in 0..4 {
                best[i] = best[i].max(b[i]);
            }
            continue;
        }
        let pl = part_law(part_velocity(&o, &d1), &d1, &d2);
        let hull = hull_bound((&p0.jet, &p1.jet), &pl, &range, inv, limits, &allow);
        let bound_with = |pb: &PathBounds<T>| chord_bound(&hull, &range, pb, inv);
        // The parent's path bounds hold on this part's range too; the part's own are tighter,
        // and worth computing only if the hull leaves room for them.
        let mut bound = part.parent.as_ref().map(bound_with);
        let mut own = None;
        // (At a leaf they still tighten the bound reported.)
        let can_split =
            part.depth < MAX_DEPTH && used + top < CELL_BUDGET && part.stalls < MAX_STALLS;
        // Halving a part quarters its chord's error: where a quarter of the error under the
        // parent's bounds would fit, the halves are tried with them before the part's own.
        let halves_fit = can_split
            && bound.as_ref().is_some_and(|b| {
                (0..4).all(|i| {
                    hull[i] + (b[i] - hull[i]) * T::from_f64(0.25) <= accept * T::from_f64(0.999)
                })
            });
        if !bound.as_ref().is_some_and(fits) && !halves_fit && (fits(&hull) || !can_split) {
            let s0 = cell.k0.t + range.s0;
            let (points, origin) = limited_points(limits);
            own = taylor_path_bounds(
                polys,
                to_local(s0 - allow[0]),
                to_local(s0 + range.ds),
                cell.carrier.span,
                points,
                origin,
            );
            if let Some(pb) = &own {
                let b = bound_with(pb);
                bound = Some(match bound {
                    Some(old) => core::array::from_fn(|i| old[i].min(b[i])),
                    None => b,
                });
            }
        }
        let b = bound.unwrap_or([inf; 4]);
        let split = !fits(&b) && can_split;
        if split {
            let mid = (part.th[0] + part.th[1]) * T::HALF;
            let pm = at(cell, limits, inv, mid, None)?;
            let parent = own.or(part.parent);
            // (Over the quantities that do not fit; NaN is no gap: the part goes on.)
            let gap = (0..4)
                .filter(|i| !(b[*i] <= accept))
                .fold(T::ZERO, |g, i| g.max(b[i] - at_ends[i]));
            let stalls = if gap > part.gap * T::HALF {
                part.stalls + 1
            } else {
                0
            };
            // The right half on top of the left end's slot, the left half above it.
            ends[top + 2] = ends[top + 1].take();
            ends[top + 1] = Some(pm);
            stack[top] = Some(Part {
                th: [mid, part.th[1]],
                depth: part.depth + 1,
                parent,
                gap,
                stalls,
            });
            stack[top + 1] = Some(Part {
                th: [part.th[0], mid],
                depth: part.depth + 1,
                parent,
                gap,
                stalls,
            });
            top += 2;
            continue;
        }
        // A leaf: its bound counts (∞ where the law is not proved increasing).
        for i in 0..4 {
            let v = if range.increasing { b[i] } else { inf };
            best[i] = best[i].max(v);
        }
    }
    Ok(CellCertificate {
        ratio: best,
        at_point,
        seen,
    })
}
