//! The certificate of one cell of the time law: upper bounds of the retimed motion's angular
//! speed and acceleration and of its body points' speeds and accelerations over the whole
//! cell, not at samples.
//!
//! # The bound on a part of a cell
//! On a part `[τ0, τ1]` (duration `H`) of a cell let `f(τ)` be one of the limited vectors of
//! the retimed motion: `A(s) ṡ` (a velocity: `A = ω` or `X'`) or `A'(s) ṡ² + A(s) s̈` (an
//! acceleration), `s = s(τ)` the cell's quintic law. Its squared norm `G = |f|²` is smooth,
//! and a function lies below its chord plus `H²/8 · sup |G''|` (the interpolation error of
//! the chord), so
//!
//! `sup |f|² ≤ max(G(τ0), G(τ1)) + H²/8 · (2 sup|f'|² + 2 sup|f| sup|f''|)`.
//!
//! The end values are the exact second-order jets of eq. (7) ([`super::jet`]) and the time law
//! there, with a relative rounding allowance. The sups come from the chain rule,
//! `f' = A' ṡ² + A s̈`, `f'' = A'' ṡ³ + 3 A' ṡ s̈ + A s⃛`,
//! `f''' = A''' ṡ⁴ + 6 A'' ṡ² s̈ + 3 A' s̈² + 4 A' ṡ s⃛ + A s⁗`, with bounds of the path's
//! derivatives up to the fourth over the range of `s` on the part ([`super::bounds`]: Bernstein
//! hulls of eq. (7)'s numerators and Leibniz's rule) and of the law's derivatives (Bernstein
//! hulls of the quintic's hodographs). The remainder is `O(H²)` with coarse constants: where a
//! part's bound exceeds the accepted fraction of a limit while its end values do not, it is
//! halved (depth first, on a fixed stack: no allocation), the path bounds of the parent serving
//! until they no longer suffice. The law is also proved non-decreasing on every part (the
//! Bernstein coefficients of `ṡ` are not negative), so `s` stays in the cell's range of `t`.

use super::bounds::*;
use super::*;

/// The deepest halving of a cell (parts of `2^-16` of it).
const MAX_DEPTH: usize = 16;
/// Parts examined per cell before the certificate gives up (the cell then fails: never an
/// unchecked accept).
const CELL_BUDGET: usize = 2048;
/// Relative rounding allowance on the squared ratios at the ends of a part (the jets of eq.
/// (7) and the law evaluated there), in units of `ε`.
const POINT_ROUNDING: f64 = 4096.0;

/// What the certificate found on one cell: upper bounds of the ratios to their limits of the
/// angular speed, angular acceleration, speed and acceleration (of the limited points) over
/// the cell (`∞` where none could be proved), and whether the ends of some part already exceed
/// the accepted fraction (a violation at a point, not a weakness of the bound).
#[derive(Clone, Copy, Debug)]
pub(super) struct CellCertificate<T> {
    pub(super) ratio: [T; 4],
    pub(super) at_point: bool,
    /// The largest ratios at the ends of the parts examined (lower bounds of the largest).
    pub(super) seen: [T; 4],
}

/// The cell between two knots of one piece, ready for point values.
pub(super) struct CellData<'a, T> {
    pub(super) k0: &'a TimeKnot<T>,
    pub(super) k1: &'a TimeKnot<T>,
    pub(super) b: [[T; 8]; 5],
    pub(super) a: T,
    pub(super) span: T,
    pub(super) segment: usize,
}

/// The inverse squares of the limits (0 where none is given) and the largest `|x|` of the
/// limited points.
struct Inv<T> {
    l2: [T; 4],
    nx: T,
}

impl<T: Real> Inv<T> {
    fn new(full: &Scaled<T>, limits: &RetimeLimits<'_, T>) -> Self {
        let inv = |v: T| {
            if v.is_finite() {
                T::ONE / (v * v)
            } else {
                T::ZERO
            }
        };
        let nx = limits
            .points
            .iter()
            .fold(T::ZERO, |m, x| m.max(dot(x, x).sqrt()));
        Self {
            l2: [inv(full.w), inv(full.aw), inv(full.v), inv(full.a)],
            nx,
        }
    }
}

/// The squared ratios at `θ` of the cell (`None` on `G^u`), the point's law `(t, ṡ, s̈)` first.
fn at<T: Real>(
    cell: &CellData<'_, T>,
    limits: &RetimeLimits<'_, T>,
    inv: &Inv<T>,
    theta: T,
) -> Result<[T; 4]> {
    let [t, sd, sdd] = hermite(cell.k0, cell.k1, theta);
    let jet = jet_at(&cell.b, cell.span, (t - cell.a) / cell.span)
        .ok_or(Error::CurveMeetsExceptionalSpace {
            segment: cell.segment,
        })?;
    let u = sd * sd;
    let sq = |v: [T; 3]| dot(&v, &v);
    let mut r = [T::ZERO; 4];
    r[0] = sq(jet.w) * u * inv.l2[0];
    r[1] = sq([0, 1, 2].map(|k| jet.dw[k] * u + jet.w[k] * sdd)) * inv.l2[1];
    if limits.has_points() {
        let mut each = |x: &[T; 3]| {
            let (d1, d2) = jet.point(x);
            r[2] = r[2].max(sq(d1) * u * inv.l2[2]);
            r[3] = r[3].max(sq([0, 1, 2].map(|k| d2[k] * u + d1[k] * sdd)) * inv.l2[3]);
        };
        if limits.points.is_empty() {
            each(&[T::ZERO; 3]);
        }
        for x in limits.points {
            each(x);
        }
    }
    Ok(r)
}

/// The remainders `H²/8 · sup|G''|` of the four squared ratios on a part with law bounds `lb`
/// and path bounds `pb`.
fn remainders<T: Real>(lb: &LawBounds<T>, pb: &PathBounds<T>, inv: &Inv<T>, points: bool) -> [T; 4] {
    let [s1, s2, s3, s4] = lb.d;
    let three = T::from_f64(3.0);
    let (four, six) = (T::from_f64(4.0), T::from_f64(6.0));
    // sups of |f|, |f'|, |f''|, |f'''| for A with derivative bounds a[0..4].
    let chain = |a: [T; 4]| {
        let m0 = a[0] * s1;
        let m1 = a[1] * s1 * s1 + a[0] * s2;
        let m2 = a[2] * s1 * s1 * s1 + three * a[1] * s1 * s2 + a[0] * s3;
        let m3 = a[3] * s1 * s1 * s1 * s1
            + six * a[2] * s1 * s1 * s2
            + three * a[1] * s2 * s2
            + four * a[1] * s1 * s3
            + a[0] * s4;
        [m0, m1, m2, m3]
    };
    let h2 = lb.duration * lb.duration / T::from_f64(8.0);
    let g2 = |m: [T; 4], shift: usize| {
        T::TWO * (m[shift + 1] * m[shift + 1] + m[shift] * m[shift + 2])
    };
    let mut out = [T::ZERO; 4];
    let w = chain(pb.w);
    if inv.l2[0] > T::ZERO {
        out[0] = h2 * g2(w, 0) * inv.l2[0];
    }
    if inv.l2[1] > T::ZERO {
        out[1] = h2 * g2(w, 1) * inv.l2[1];
    }
    if points {
        let x = chain(core::array::from_fn(|k| pb.point(inv.nx, k + 1)));
        if inv.l2[2] > T::ZERO {
            out[2] = h2 * g2(x, 0) * inv.l2[2];
        }
        if inv.l2[3] > T::ZERO {
            out[3] = h2 * g2(x, 1) * inv.l2[3];
        }
    }
    out
}

/// One part waiting on the stack.
#[derive(Clone, Copy)]
struct Part<T> {
    th: [T; 2],
    ends: [[T; 4]; 2],
    depth: usize,
    parent: Option<PathBounds<T>>,
}

/// Certify the cell: halve its parts until every bound is within `accept` of its limit (or,
/// with `stop_at_point`, until the ends of a part exceed it), the depth or the budget ends.
pub(super) fn certify_cell<T: Real>(
    cell: &CellData<'_, T>,
    limits: &RetimeLimits<'_, T>,
    full: &Scaled<T>,
    accept: T,
    stop_at_point: bool,
) -> Result<CellCertificate<T>> {
    let inv = Inv::new(full, limits);
    let points = limits.has_points();
    let inf = T::from_f64(f64::INFINITY);
    let law = cell_law(cell.k0, cell.k1);
    let h = cell.k1.tau - cell.k0.tau;
    let polys = piece_polys(&cell.b);
    let rho = T::ONE + T::EPSILON * T::from_f64(POINT_ROUNDING);
    let acc2 = accept * accept;
    let mut best = [T::ZERO; 4];
    let mut at_point = false;
    let mut seen = [T::ZERO; 4];
    if !(h > T::ZERO && h.is_finite()) {
        return Ok(CellCertificate {
            ratio: [inf; 4],
            at_point: true,
            seen: [inf; 4],
        });
    }
    let mut stack = [Part {
        th: [T::ZERO; 2],
        ends: [[T::ZERO; 4]; 2],
        depth: 0,
        parent: None,
    }; MAX_DEPTH + 2];
    stack[0] = Part {
        th: [T::ZERO, T::ONE],
        ends: [at(cell, limits, &inv, T::ZERO)?, at(cell, limits, &inv, T::ONE)?],
        depth: 0,
        parent: None,
    };
    let mut top = 1;
    let mut used = 0;
    let to_local = |t: T| (t - cell.a) / cell.span;
    while top > 0 {
        top -= 1;
        let part = stack[top];
        used += 1;
        let ends: [T; 4] = core::array::from_fn(|i| part.ends[0][i].max(part.ends[1][i]) * rho);
        seen = core::array::from_fn(|i| seen[i].max(ends[i]));
        if ends.iter().any(|e| !(*e <= acc2)) {
            at_point = true;
        }
        let lb = law_bounds(&law, part.th[0], part.th[1]);
        let bound_with = |pb: &PathBounds<T>| -> [T; 4] {
            let rem = remainders(&lb, pb, &inv, points);
            core::array::from_fn(|i| ends[i] + rem[i])
        };
        let fits = |b: &[T; 4]| lb.increasing && b.iter().all(|v| *v <= acc2);
        // The parent's path bounds hold on this part's range too; the part's own are tighter.
        let mut bound = part.parent.as_ref().map(bound_with);
        let mut own = None;
        if !bound.as_ref().is_some_and(fits) {
            // The law stays in the cell where it increases (else the part fails anyway).
            let (lo, hi) = (to_local(lb.s_lo), to_local(lb.s_hi));
            own = path_bounds(
                &polys,
                lo.max(T::ZERO).min(T::ONE),
                hi.max(T::ZERO).min(T::ONE),
                cell.span,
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
        let split = !fits(&b)
            && !(stop_at_point && at_point)
            && part.depth < MAX_DEPTH
            && used + top < CELL_BUDGET;
        if split {
            let mid = (part.th[0] + part.th[1]) * T::HALF;
            let em = at(cell, limits, &inv, mid)?;
            let parent = own.or(part.parent);
            stack[top] = Part {
                th: [mid, part.th[1]],
                ends: [em, part.ends[1]],
                depth: part.depth + 1,
                parent,
            };
            stack[top + 1] = Part {
                th: [part.th[0], mid],
                ends: [part.ends[0], em],
                depth: part.depth + 1,
                parent,
            };
            top += 2;
            continue;
        }
        if stop_at_point && at_point {
            // A violation at a point: its size is what the repair needs.
            best = core::array::from_fn(|i| best[i].max(ends[i]));
            break;
        }
        // A leaf: its bound counts (∞ where the law is not proved increasing).
        for i in 0..4 {
            let v = if lb.increasing { b[i] } else { inf };
            best[i] = best[i].max(v);
        }
        #[cfg(feature = "std")]
        if std::env::var_os("RETIME_DEBUG").is_some() && !fits(&b) {
            std::println!("  leaf th {:?} depth {} b {:?} ends {:?} inc {} law {:?}", part.th.map(|v| v.to_f64()), part.depth, b.map(|v| v.to_f64()), ends.map(|v| v.to_f64()), lb.increasing, lb.d.map(|v| v.to_f64()));
        }
    }
    #[cfg(feature = "std")]
    if std::env::var_os("RETIME_DEBUG").is_some() && !best.iter().all(|v| *v <= acc2) {
        std::println!("  used {used} at_point {at_point}");
    }
    Ok(CellCertificate {
        ratio: best.map(|v| v.sqrt()),
        at_point,
        seen: seen.map(|v| v.sqrt()),
    })
}
