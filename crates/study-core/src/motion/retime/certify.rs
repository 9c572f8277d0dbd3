//! The certificate of one cell of the time law: upper bounds of the retimed motion's angular
//! speed and acceleration and of its body points' speeds and accelerations over the whole
//! cell, not at samples.
//!
//! # The bound on a part of a cell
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

use super::bounds::*;
use super::taylor::*;
use super::*;

/// The deepest halving of a cell (parts of `2^-16` of it).
const MAX_DEPTH: usize = 16;
/// Parts examined per cell before the certificate gives up (the cell then fails: never an
/// unchecked accept).
const CELL_BUDGET: usize = 2048;
/// Relative rounding allowance on the values at the ends of a part (the jets of eq. (7)
/// there), in units of `ε`.
const POINT_ROUNDING: f64 = 2048.0;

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
    pub(super) b: &'a [[T; 8]; 5],
    pub(super) a: T,
    pub(super) span: T,
    pub(super) segment: usize,
    /// The curve the piece lies on, whose numerators the bounds take.
    pub(super) carrier: &'a Carrier<T>,
}

/// The inverses of the limits (0 where none is given).
struct Inv<T> {
    l: [T; 4],
}

impl<T: Real> Inv<T> {
    fn new(full: &Scaled<T>, limits: &RetimeLimits<'_, T>) -> Self {
        let inv = |v: T| {
            if v.is_finite() { T::ONE / v } else { T::ZERO }
        };
        let _ = limits;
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
    hint: Option<&(T, PathJet<T>)>,
) -> Result<Pt<T>> {
    let [t, sd, sdd] = hermite(cell.k0, cell.k1, theta);
    let s = (t - cell.a) / cell.span;
    let jet = match hint {
        // A jet computed before at that very parameter (a node's, [`NodeJets`]); else (the
        // node's parameter and the law's end round differently) computed here.
        Some((hs, jet)) if *hs == s => *jet,
        _ => jet_at(cell.b, cell.span, s).ok_or(Error::CurveMeetsExceptionalSpace {
            segment: cell.segment,
        })?,
    };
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
    Ok(Pt { jet, r })
}

/// The law on a part as the scalar polynomials `P` is made of (all in the part's local time):
/// `ṡ`, `λ ṡ` (degree 9), `u`, `λ u`, `σ`, `λ σ` (degree 13), and the law's sups there.
struct PartLaw<T> {
    v: [T; 10],
    lv: [T; 10],
    u: [T; 14],
    lu: [T; 14],
    s: [T; 14],
    ls: [T; 14],
    sup_v: T,
    sup_u: T,
    sup_s: T,
    ds: T,
    s0: T,
    increasing: bool,
}

fn part_law<T: Real>(law: &Law<T>, allow: &[T; 3], th0: T, th1: T) -> PartLaw<T> {
    let (o, d1, d2) = law_part(law, th0, th1);
    let ds = o[5] - o[0];
    let lam: [T; 6] = if ds > T::ZERO {
        core::array::from_fn(|i| (o[i] - o[0]) / ds)
    } else {
        [T::ZERO; 6]
    };
    let u: [T; 9] = bmul(&d1, &d1);
    let v: [T; 10] = elevate::<T, 5, 6, 10>(&d1);
    let lv: [T; 10] = bmul(&lam, &d1);
    let lu: [T; 14] = bmul(&lam, &u);
    let ls9: [T; 9] = bmul(&lam, &d2);
    let increasing = d1.iter().all(|v| *v >= -allow[1]);
    let sup_v = d1.iter().fold(T::ZERO, |m, v| m.max(v.abs())) + allow[1];
    let sup_s = d2.iter().fold(T::ZERO, |m, v| m.max(v.abs())) + allow[2];
    PartLaw {
        v,
        lv,
        u: elevate::<T, 9, 6, 14>(&u),
        lu,
        s: elevate::<T, 4, 11, 14>(&d2),
        ls: elevate::<T, 9, 6, 14>(&ls9),
        sup_v,
        sup_u: sup_v * sup_v,
        sup_s,
        ds: ds + allow[0] + allow[0],
        s0: o[0],
        increasing,
    }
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
fn hull_bound<T: Real>(
    p0: &Pt<T>,
    p1: &Pt<T>,
    pl: &PartLaw<T>,
    inv: &Inv<T>,
    limits: &RetimeLimits<'_, T>,
    law_allow: &[T; 3],
) -> [T; 4] {
    let grow = T::ONE + T::EPSILON * T::from_f64(POINT_ROUNDING);
    let (j0, j1) = (&p0.jet, &p1.jet);
    // The law's rounding: ṡ and σ off by their allowances, u by 2 sup ṡ that of ṡ.
    let (av, as_) = (law_allow[1], law_allow[2]);
    let au = T::TWO * pl.sup_v * av;
    // (One root: the root of the larger square is the larger root.)
    let big = |x: &[T; 3], y: &[T; 3]| dot(x, x).max(dot(y, y)).sqrt();
    let mut out = [T::ZERO; 4];
    if inv.l[0] > T::ZERO {
        let h = hull_velocity(pl, &j0.w, &j1.w) * grow;
        out[0] = (h + big(&j0.w, &j1.w) * av) * inv.l[0];
    }
    if inv.l[1] > T::ZERO {
        let h = hull_acceleration(pl, (&j0.dw, &j1.dw), (&j0.w, &j1.w)) * grow;
        let e = big(&j0.dw, &j1.dw) * au + big(&j0.w, &j1.w) * as_;
        out[1] = (h + e) * inv.l[1];
    }
    if limits.has_points() && (inv.l[2] > T::ZERO || inv.l[3] > T::ZERO) {
        let mut each = |x: &[T; 3]| {
            let (b0, a0) = j0.point(x);
            let (b1, a1) = j1.point(x);
            if inv.l[2] > T::ZERO {
                let h = hull_velocity(pl, &b0, &b1) * grow;
                out[2] = out[2].max((h + big(&b0, &b1) * av) * inv.l[2]);
            }
            if inv.l[3] > T::ZERO {
                let h = hull_acceleration(pl, (&a0, &a1), (&b0, &b1)) * grow;
                let e = big(&a0, &a1) * au + big(&b0, &b1) * as_;
                out[3] = out[3].max((h + e) * inv.l[3]);
            }
        };
        if limits.points.is_empty() {
            each(&[T::ZERO; 3]);
        }
        for x in limits.points {
            each(x);
        }
    }
    out
}

/// The bounds of the four ratios on a part with law `pl`: its [`hull_bound`] `hull` plus the
/// chord's error under the path bounds `pb` (`Δs²/8` times the sups of the second derivatives
/// in `s` of the limited vectors; the same for every limited point: `pb` bounds them all).
fn chord_bound<T: Real>(
    hull: &[T; 4],
    pl: &PartLaw<T>,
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

/// What the certificate of a carrier's cells shares: the numerators of its curve
/// ([`Carrier`]) and the bounds of its path over the whole carrier.
pub(super) struct PieceCache<T> {
    polys: PiecePolys<T>,
    whole: Option<PathBounds<T>>,
    /// Whether it holds the piece of the cells certified (else filled on first use:
    /// [`certify_cell`] needs it only for a cell that does not fail at its ends).
    ready: bool,
}

impl<T: Real> PieceCache<T> {
    /// An empty cache, filled on first use.
    pub(super) fn empty() -> Self {
        Self {
            polys: PiecePolys::empty(),
            whole: None,
            ready: false,
        }
    }

    /// Mark the cache empty: the next cell is on another piece.
    pub(super) fn forget(&mut self) {
        self.ready = false;
    }

    /// The cache of the piece with Bézier points `b` (in place: it is a few kilobytes).
    pub(super) fn fill(&mut self, b: &[[T; 8]; 5], span: T, limits: &RetimeLimits<'_, T>) {
        self.ready = true;
        fill_piece_polys(b, &mut self.polys);
        let (points, origin) = limited_points(limits);
        self.whole = leibniz_path_bounds(&self.polys, T::ZERO, T::ONE, span, points, origin);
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
}

/// Certify the cell: halve its parts until every bound is within `accept` of its limit (or,
/// with `stop_at_point`, until the ends of a part exceed it), the depth or the budget ends.
/// `hints`: the path's jets at the cell's ends where known, with their local parameters (used
/// where that is the parameter the law's end gives).
pub(super) fn certify_cell<T: Real>(
    cell: &CellData<'_, T>,
    piece: &mut PieceCache<T>,
    limits: &RetimeLimits<'_, T>,
    full: &Scaled<T>,
    accept: T,
    stop_at_point: bool,
    hints: [Option<&(T, PathJet<T>)>; 2],
) -> Result<CellCertificate<T>> {
    let inv = Inv::new(full, limits);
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
    let p0 = at(cell, limits, &inv, T::ZERO, hints[0])?;
    let p1 = at(cell, limits, &inv, T::ONE, hints[1])?;
    if stop_at_point {
        // The first step of the loop below where it stops there (without the piece's cache).
        let at_ends: [T; 4] = core::array::from_fn(|i| p0.r[i].max(p1.r[i]) * grow);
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
        piece.fill(&cell.carrier.b, cell.carrier.span, limits);
    }
    let polys = &piece.polys;
    // (Options: only the discriminants are written, not the parts.)
    let mut stack: [Option<Part<T>>; MAX_DEPTH + 2] = [None; MAX_DEPTH + 2];
    // The ends of the parts waiting: they tile the rest of the cell, so part `i` of the stack
    // runs from `ends[i + 1]` to `ends[i]` (each point kept once: a point is a path jet).
    let mut ends: [Option<Pt<T>>; MAX_DEPTH + 3] = [None; MAX_DEPTH + 3];
    ends[0] = Some(p1);
    ends[1] = Some(p0);
    stack[0] = Some(Part {
        th: [T::ZERO, T::ONE],
        depth: 0,
        parent: piece.whole,
    });
    let mut top = 1;
    let mut used = 0;
    let to_local = |t: T| {
        ((t - cell.carrier.a) / cell.carrier.span)
            .max(T::ZERO)
            .min(T::ONE)
    };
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
        let pl = part_law(&law, &allow, part.th[0], part.th[1]);
        let hull = hull_bound(p0, p1, &pl, &inv, limits, &allow);
        let bound_with = |pb: &PathBounds<T>| chord_bound(&hull, &pl, pb, &inv);
        let fits = |b: &[T; 4]| pl.increasing && b.iter().all(|v| *v <= accept);
        // The parent's path bounds hold on this part's range too; the part's own are tighter,
        // and worth computing only if the hull leaves room for them.
        let mut bound = part.parent.as_ref().map(bound_with);
        let mut own = None;
        // (At a leaf they still tighten the bound reported.)
        let can_split = part.depth < MAX_DEPTH && used + top < CELL_BUDGET;
        // Halving a part quarters its chord's error: where a quarter of the error under the
        // parent's bounds would fit, the halves are tried with them before the part's own.
        let halves_fit = can_split
            && bound.as_ref().is_some_and(|b| {
                (0..4).all(|i| {
                    hull[i] + (b[i] - hull[i]) * T::from_f64(0.25) <= accept * T::from_f64(0.999)
                })
            });
        if !bound.as_ref().is_some_and(fits) && !halves_fit && (fits(&hull) || !can_split) {
            let s0 = cell.k0.t + pl.s0;
            let (points, origin) = limited_points(limits);
            own = taylor_path_bounds(
                polys,
                to_local(s0 - allow[0]),
                to_local(s0 + pl.ds),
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
            let pm = at(cell, limits, &inv, mid, None)?;
            let parent = own.or(part.parent);
            // The right half on top of the left end's slot, the left half above it.
            ends[top + 2] = ends[top + 1].take();
            ends[top + 1] = Some(pm);
            stack[top] = Some(Part {
                th: [mid, part.th[1]],
                depth: part.depth + 1,
                parent,
            });
            stack[top + 1] = Some(Part {
                th: [part.th[0], mid],
                depth: part.depth + 1,
                parent,
            });
            top += 2;
            continue;
        }
        // A leaf: its bound counts (∞ where the law is not proved increasing).
        for i in 0..4 {
            let v = if pl.increasing { b[i] } else { inf };
            best[i] = best[i].max(v);
        }
    }
    Ok(CellCertificate {
        ratio: best,
        at_point,
        seen,
    })
}
