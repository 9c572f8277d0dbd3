//! Rigorous upper bounds of the path's derivatives on an interval of a Bézier piece: the
//! constants of the remainder term of the cell certificate ([`super::certify`]; the time law's
//! side of it is [`super::law`]).
//!
//! # The path (eq. (7) as polynomials)
//! With the carrier's raw curve `c = p + ε d` (a quartic in its parameter, or a cubic: the
//! cubic construction's segment), eq. (7) gives
//! the pose as `R = Q / D`, `P = 2 T / D`: `D = |p|²`, the nine entries of `Q` quadratic forms
//! in `p`, the three of `T` bilinear in `p` and `d` (the vector part of the product of `d` and
//! `p̄` that the kernel's `translation_part` forms; it is unchanged by the projection onto `M6`,
//! ERRATA section 4, so the raw curve serves). On `[s0, s1]` all are polynomials of degree
//! `n = 8` (a cubic's: 6) whose Bernstein coefficients are exact products of the restricted
//! Bézier points; the `k`-th derivative of each lies in the convex hull of its `k`-th
//! hodograph's coefficients (`n!/(n-k)! Δ^k`), so their largest norms bound `|D^(k)|`,
//! `‖Q^(k)‖_F`, `|T^(k)|`, and the smallest coefficient of `D` bounds `D` from below.
//! Leibniz's rule on `D R = Q` gives `R^(k) = (Q^(k) - Σ_{j≥1} C(k, j) D^(j) R^(k-j)) / D`, so
//! `r_k = (q_k + Σ C(k, j) δ_j r_{k-j}) / D_min` bounds `‖R^(k)‖_F` (`r_0 = √3`: `R` is a
//! rotation), and likewise `p_k` bounds `|P^(k)|`; a body point moves by
//! `|X^(k)| ≤ r_k |x| + p_k`, and with `[ω] = R' Rᵀ` (`‖[ω]‖_F = √2 |ω|`),
//! `|ω^(k)| ≤ Σ_j C(k, j) r_{j+1} r_{k-j} / √2` (`leibniz_path_bounds`). These bounds are
//! coarse: the triangle inequality at every step of Leibniz's rule loses the cancellations of
//! a quotient whose denominator varies, and on the fast-turning pieces of Algorithm 1 they
//! exceed the true third and fourth derivatives 5 to 500 times. They are cheap, and serve for
//! a whole carrier (where the cubic construction's cells settle with them).
//!
//! # Tight bounds on a part
//! [`super::taylor`] splits off the Taylor polynomial of the part's middle and applies the
//! coarse rule to the remainder only (a cubic's numerators raised to degree 8 first).
//!
//! Rounding is paid for as in the quality gate's certificate: every Bernstein coefficient
//! carries an absolute allowance of `ROUNDING ε` times the sizes of the products it is made of
//! (of the piece's own Bézier points), doubled for every difference of a hodograph.

pub(super) use super::binomial::{BIN, INV_BIN};
use super::*;

/// The rounding allowance in units of `ε` times the sizes of the products a coefficient is
/// made of (as the certificate of the quality gate).
const ROUNDING: f64 = 128.0;

/// `C(a, i) C(b, j) / C(a + b, i + j)` (`a = A - 1`, `b = B - 1`): the weights of the product
/// of polynomials of degrees `a` and `b` in Bernstein form.
const fn product_weights<const A: usize, const B: usize>() -> [[f64; B]; A] {
    let mut w = [[0.0; B]; A];
    let mut i = 0;
    while i < A {
        let mut j = 0;
        while j < B {
            w[i][j] = BIN[A - 1][i] * BIN[B - 1][j] / BIN[A + B - 2][i + j];
            j += 1;
        }
        i += 1;
    }
    w
}

/// The weights of the products of two quartics, a quartic and a cubic, two cubics, a cubic and
/// a quadratic.
const W44: [[f64; 5]; 5] = product_weights::<5, 5>();
const W43: [[f64; 4]; 5] = product_weights::<5, 4>();
const W33: [[f64; 4]; 4] = product_weights::<4, 4>();
const W32: [[f64; 3]; 4] = product_weights::<4, 3>();

/// The body points whose bounds [`leibniz_path_bounds`] computes together (more are taken in turns,
/// each restricting the coefficients again).
const POINT_CHUNK: usize = 4;

/// `8! / (8 - k)!`: the factor of the `k`-th hodograph of a polynomial of degree 8.
pub(super) const FALLING8: [f64; 5] = [1.0, 8.0, 56.0, 336.0, 1680.0];
/// `6! / (6 - k)!`: the same for degree 6 (the numerators of a cubic).
const FALLING6: [f64; 5] = [1.0, 6.0, 30.0, 120.0, 360.0];
/// The Bernstein coefficients `c[..=n]` (degree `n`, over `[0, 1]`, `M` components)
/// restricted to `[u0, u1]` in place: de Casteljau at `u1` (the left part), then at `u0 / u1`
/// (the right part of that).
#[inline(always)]
pub(super) fn restrict<T: Real, const M: usize>(c: &mut [[T; M]], u0: T, u1: T) {
    let n = c.len() - 1;
    // Left part at u1: l_k = the first point of level k (nothing to do at u1 = 1, nor for the
    // right part at u0 = 0: the identities, without their roundings).
    for level in (1..=n).filter(|_| u1 != T::ONE) {
        for i in (level..=n).rev() {
            for m in 0..M {
                c[i][m] = c[i - 1][m] + u1 * (c[i][m] - c[i - 1][m]);
            }
        }
    }
    let v = if u1 > T::ZERO { u0 / u1 } else { T::ZERO };
    // Right part at v: r_k = the last point of level n - k.
    for level in (1..=n).filter(|_| v != T::ZERO) {
        for i in 0..=n - level {
            for m in 0..M {
                c[i][m] = c[i][m] + v * (c[i + 1][m] - c[i][m]);
            }
        }
    }
}

/// Where the numerators of eq. (7) lie in a row of [`PiecePolys::coefficients`]: `D` at `0`,
/// `T` at `TN..TN + 3`, `N` at `NN..NN + 3`, the nine entries of `Q` at `QN..QN + 9` (last: without
/// `rotation` only the first [`LEAN`] components are computed).
pub(super) const TN: usize = 1;
pub(super) const NN: usize = 4;
pub(super) const QN: usize = 7;
pub(super) const LEAN: usize = 7;

/// The largest Euclidean norms of the coefficients of the numerators of eq. (7), `[D, Q, T,
/// N]` (`Q` only with `rotation`, else 0).
#[inline(always)]
fn max_norms<T: Real>(c: &[[T; 16]], rotation: bool) -> [T; 4] {
    let mut out = [T::ZERO; 4];
    for row in c {
        let sq = |a: usize, b: usize| {
            let mut s = T::ZERO;
            for v in &row[a..b] {
                s += *v * *v;
            }
            s
        };
        out[0] = out[0].max(sq(0, 1));
        if rotation {
            out[1] = out[1].max(sq(QN, QN + 9));
        }
        out[2] = out[2].max(sq(TN, TN + 3));
        out[3] = out[3].max(sq(NN, NN + 3));
    }
    out.map(|v| v.sqrt())
}

/// `top.max(v)` for a `top` that is not NaN (a NaN `v` is ignored): one comparison.
#[inline(always)]
fn larger<T: Real>(top: T, v: T) -> T {
    if v > top { v } else { top }
}

/// The numerators of eq. (7) on one piece (a row: `D`, `T`, `N`, `Q`: [`TN`]), and their
/// derivatives in the piece's parameter: `coefficients` holds the `n + 1` Bernstein
/// coefficients (`n` = [`Self::degree`]; the `k`-th derivative's, `n!/(n-k)! Δ^k`, are
/// formed where read: [`next_order`]), `allow[k]` the absolute rounding allowances of one of
/// the `k`-th derivative's (for `D` and the entries of `Q`, and for those of `T`), `sizes[k]`
/// their largest norms.
pub(super) struct PiecePolys<T> {
    /// The numerators' degree: 8 for a quartic piece, 6 for a cubic.
    pub(super) degree: usize,
    /// Whether `Q` is computed (else its entries are 0): what a body point other than the
    /// origin needs. The bounds of `ω` then also take the smaller of two.
    pub(super) rotation: bool,
    /// (Order 0 only: the others are read only for body points other than the origin or on
    /// a part of the piece, and [`next_order`] forms them there; the common case, the whole
    /// carrier for the origin, needs only their `sizes`.)
    pub(super) coefficients: [[T; 16]; 9],
    pub(super) allow: [[T; 2]; 5],
    /// The largest norms of each order's coefficients (`D`, `Q`, `T`, `N`).
    pub(super) sizes: [[T; 4]; 5],
}

/// [`PiecePolys`] of the piece with Bézier points `b`.
#[cfg(test)]
pub(super) fn piece_polys<T: Real>(b: &[[T; 8]; 5]) -> PiecePolys<T> {
    let mut out = PiecePolys::empty();
    fill_piece_polys(b, true, &mut out);
    out
}

impl<T: Real> PiecePolys<T> {
    /// Whether the numerators serve the body points `points` (`Q` is there, or they are all
    /// the origin).
    pub(super) fn covers(&self, points: &[[T; 3]]) -> bool {
        self.rotation || points.iter().all(|p| p.iter().all(|v| *v == T::ZERO))
    }

    /// Zeros, to be filled by [`fill_piece_polys`].
    pub(super) fn empty() -> Self {
        Self {
            degree: 8,
            rotation: true,
            coefficients: [[T::ZERO; 16]; 9],
            allow: [[T::ZERO; 2]; 5],
            sizes: [[T::ZERO; 4]; 5],
        }
    }
}

/// [`PiecePolys`] of the curve with the `P` Bézier points `b` (a quartic, `P = 5`: numerators
/// of degree 8; a cubic, `P = 4`: of degree 6), written into `out` (in place: they are over a
/// kilobyte); `Q` only with `rotation` (the other numerators are the same either way).
pub(super) fn fill_piece_polys<T: Real, const P: usize>(
    b: &[[T; 8]; P],
    rotation: bool,
    out: &mut PiecePolys<T>,
) {
    // (Compiled for each case: the loops over the rows and columns then have fixed lengths.)
    if rotation {
        fill_piece_polys_as::<T, P, true>(b, out);
    } else {
        fill_piece_polys_as::<T, P, false>(b, out);
    }
}

/// [`fill_piece_polys`] with `ROTATION` known at compile time.
fn fill_piece_polys_as<T: Real, const P: usize, const ROTATION: bool>(
    b: &[[T; 8]; P],
    out: &mut PiecePolys<T>,
) {
    let rotation = ROTATION;
    // (P is 4 or 5: the weights' tables are chosen at compile time.)
    let (m, n) = (P - 1, 2 * (P - 1));
    let wpp = |i: usize, j: usize| if P == 5 { W44[i][j] } else { W33[i][j] };
    let wph = |i: usize, j: usize| if P == 5 { W43[i][j] } else { W32[i][j] };
    out.degree = n;
    out.rotation = rotation;
    let width = if rotation { 16 } else { LEAN };
    let c = &mut out.coefficients;
    // D, T and N are written below, Q's entries summed (without rotation its columns are never
    // read); the rows past the degree are zero (the Taylor bounds raise the degree over them).
    for row in c[n + 1..].iter_mut() {
        row[..width].fill(T::ZERO);
    }
    if rotation {
        for row in c[..=n].iter_mut() {
            row[QN..].fill(T::ZERO);
        }
    }
    let two = T::TWO;
    // N (degree n - 1: p times its hodograph), elevated to degree n. N is bilinear and
    // antisymmetric in its two quaternions (exactly, in floating point too), so with the
    // hodograph's points h_j = m (b_{j+1} - b_j), N(b_i, h_j) = m (N(b_i, b_{j+1}) - N(b_i, b_j)):
    // the products of the pairs i < k once each.
    let dm = T::from_usize(m);
    let mut pair = [[[T::ZERO; 3]; 5]; 5];
    for i in 0..P {
        for k in i + 1..P {
            let v = omega_numerator(&b[i][..4], &b[k][..4]);
            pair[i][k] = v;
            pair[k][i] = v.map(|x| -x);
        }
    }
    let mut nw = [[T::ZERO; 3]; 8];
    for i in 0..P {
        for j in 0..m {
            let w = T::from_f64(wph(i, j));
            for k in 0..3 {
                nw[i + j][k] += w * (dm * (pair[i][j + 1][k] - pair[i][j][k]));
            }
        }
    }
    for (i, ci) in c.iter_mut().enumerate().take(n + 1) {
        let f = T::from_f64(i as f64 / n as f64);
        for k in 0..3 {
            let lo = if i > 0 { nw[i - 1][k] } else { T::ZERO };
            let hi = if i < n { nw[i][k] } else { T::ZERO };
            ci[NN + k] = f * lo + (T::ONE - f) * hi;
        }
    }
    // D and T with each component's coefficients contiguous, and the second point's components
    // too (`ys[col][j]`): the loops over `j` vectorise. Each row's sum is taken in the order of
    // `i`, and T's rows are shifted (below) as they are written.
    let ys: [[T; P]; 8] = core::array::from_fn(|col| core::array::from_fn(|j| b[j][col]));
    let mut dt = [[T::ZERO; 9]; 4];
    for (i, x) in b.iter().enumerate() {
        for j in 0..P {
            let y = |col: usize| ys[col][j];
            let w = T::from_f64(wpp(i, j));
            let v = [
                x[0] * y(0) + x[1] * y(1) + x[2] * y(2) + x[3] * y(3),
                (x[1] * y(4) - x[0] * y(5)) + (x[2] * y(7) - x[3] * y(6)),
                (x[2] * y(4) - x[0] * y(6)) + (x[3] * y(5) - x[1] * y(7)),
                (x[3] * y(4) - x[0] * y(7)) + (x[1] * y(6) - x[2] * y(5)),
            ];
            for (acc, v) in dt.iter_mut().zip(v) {
                acc[i + j] += w * v;
            }
        }
    }
    if rotation {
        for i in 0..P {
            for j in 0..P {
                let (x, y) = (&b[i], &b[j]);
                let w = T::from_f64(wpp(i, j));
                let q: [T; 9] = [
                    x[0] * y[0] + x[1] * y[1] - x[2] * y[2] - x[3] * y[3],
                    two * (x[1] * y[2] + x[0] * y[3]),
                    two * (x[3] * y[1] - x[0] * y[2]),
                    two * (x[1] * y[2] - x[0] * y[3]),
                    x[0] * y[0] - x[1] * y[1] + x[2] * y[2] - x[3] * y[3],
                    two * (x[2] * y[3] + x[0] * y[1]),
                    two * (x[3] * y[1] + x[0] * y[2]),
                    two * (x[2] * y[3] - x[0] * y[1]),
                    x[0] * y[0] - x[1] * y[1] - x[2] * y[2] + x[3] * y[3],
                ];
                for (o, v) in c[i + j][QN..QN + 9].iter_mut().zip(q) {
                    *o += w * v;
                }
            }
        }
    }
    // Only the derivatives of P = 2 T / D matter: P - P_c for a constant P_c, that is T less
    // P_c D / 2, has the same ones, and without P_c's size (the distance of the fixed frame)
    // in the bounds of Leibniz's rule. P_c / 2 = T / D of the middle coefficients.
    let mid = n / 2;
    let d_mid = dt[0][mid];
    let half_pc: [T; 3] = if d_mid > T::ZERO {
        core::array::from_fn(|k| dt[1 + k][mid] / d_mid)
    } else {
        [T::ZERO; 3]
    };
    for (r, row) in c.iter_mut().enumerate().take(n + 1) {
        row[0] = dt[0][r];
        for k in 0..3 {
            row[TN + k] = dt[1 + k][r] - half_pc[k] * dt[0][r];
        }
    }
    if rotation {
        // Likewise R - R_c (R_c = Q / D of the middle coefficients), so that a body point's
        // numerator D (X - X_c) = (Q - R_c D) x + 2 (T - P_c D / 2) is as small as its motion.
        let r_c: [T; 9] = if d_mid > T::ZERO {
            core::array::from_fn(|k| c[mid][QN + k] / d_mid)
        } else {
            [T::ZERO; 9]
        };
        for ci in c.iter_mut().take(n + 1) {
            for k in 0..9 {
                ci[QN + k] -= r_c[k] * ci[0];
            }
        }
    }
    let (pp, dd) = piece_sizes(&ys);
    let eps = T::EPSILON * T::from_f64(ROUNDING);
    let shift = half_pc.iter().fold(T::ZERO, |m, v| m + v.abs());
    // (The shifted entries of Q: their own rounding and that of R_c D, |R_c| ≤ 1 an entry.)
    let (e_q, e_t) = (
        eps * pp * pp * T::TWO,
        eps * pp * (pp + dd) + T::TWO * shift * eps * pp * pp,
    );
    for k in 0..5 {
        let g = T::from_f64(falling(n)[k] * (1u32 << k) as f64);
        out.allow[k] = [g * e_q, g * e_t];
    }
    // The sizes of each order: the coefficients by column (two lanes for the rows), where
    // their differences vectorise. (Each order with `k` a constant: fixed lengths.)
    let mut cols = [[T::ZERO; 10]; 16];
    for (r, row) in out.coefficients[..=n].iter().enumerate() {
        for (col, v) in cols[..width].iter_mut().zip(row) {
            col[r] = *v;
        }
    }
    fill_order::<T, ROTATION>(&mut cols, n, 0, out);
    fill_order::<T, ROTATION>(&mut cols, n, 1, out);
    fill_order::<T, ROTATION>(&mut cols, n, 2, out);
    fill_order::<T, ROTATION>(&mut cols, n, 3, out);
    fill_order::<T, ROTATION>(&mut cols, n, 4, out);
}

/// The sizes of order `k` of [`fill_piece_polys`] (degree `n`): of the coefficients `cols` by
/// column (`cols[col][r]`: column `col` of row `r`; of order `k - 1` unscaled, differenced
/// here in place for `k > 0`), scaled by `n!/(n-k)!`. The rows side by side (the loops over
/// them vectorise), each value as [`next_order`] forms it, each row's sums as
/// [`max_norms`]'s, so the sizes are the same, bit for bit.
#[inline(always)]
fn fill_order<T: Real, const ROTATION: bool>(
    cols: &mut [[T; 10]; 16],
    n: usize,
    k: usize,
    out: &mut PiecePolys<T>,
) {
    let width = if ROTATION { 16 } else { LEAN };
    let rows = n + 1 - k;
    // (Whole vectors of two lanes: a row past the last is never read.)
    let lanes = rows.div_ceil(2) * 2;
    if k > 0 {
        for col in cols[..width].iter_mut() {
            for i in 0..lanes {
                col[i] = col[i + 1] - col[i];
            }
        }
    }
    let f = T::from_f64(falling(n)[k]);
    // (`max_norms`'s sums less their leading `0 +`: exact, the squares are not -0.)
    let mut sq = [[T::ZERO; 10]; 4];
    for i in 0..lanes {
        let v = |m: usize| cols[m][i] * f;
        let sum = |a: usize, b: usize| (a + 1..b).fold(v(a) * v(a), |s, m| s + v(m) * v(m));
        sq[0][i] = v(0) * v(0);
        if ROTATION {
            sq[1][i] = sum(QN, QN + 9);
        }
        sq[2][i] = sum(TN, TN + 3);
        sq[3][i] = sum(NN, NN + 3);
    }
    out.sizes[k] = sq.map(|s| {
        s[..rows]
            .iter()
            .fold(T::ZERO, |top, v| larger(top, *v))
            .sqrt()
    });
}

/// `n! / (n - k)!` for the numerators' degree `n` (6 or 8).
fn falling(n: usize) -> [f64; 5] {
    if n == 8 { FALLING8 } else { FALLING6 }
}

/// Upper bounds over an interval of a piece of the derivatives in the motion's parameter `t`:
/// `w[k] ≥ |ω^(k)|` (`k ≤ 3`) and `x[k] ≥ |X^(k)|` for every limited body point (`k ≤ 4`).
/// Both are frame-invariant (norms of vectors that rotate with the fixed frame), so a change
/// of frames changes the certificate's decisions only through rounding.
#[derive(Clone, Copy, Debug)]
pub(super) struct PathBounds<T> {
    pub(super) w: [T; 4],
    pub(super) x: [T; 5],
}

/// The sizes of a piece's `P` Bézier points given by component (`ys[col][j]`: component
/// `col` of point `j`): their largest primal and dual norms, for the rounding allowances.
fn piece_sizes<T: Real, const P: usize>(ys: &[[T; P]; 8]) -> (T, T) {
    let sq = |a: usize| -> [T; P] {
        core::array::from_fn(|j| {
            (a + 1..a + 4).fold(ys[a][j] * ys[a][j], |s, c| s + ys[c][j] * ys[c][j])
        })
    };
    let top = |s: [T; P]| s.iter().fold(T::ZERO, |top, v| larger(top, *v)).sqrt();
    (top(sq(0)), top(sq(4)))
}

/// The coefficients of order `k` of `polys` on `[s0, s1]` (`restricted`: restricted, else the
/// piece's own) into `buf`, for `k = 0, 1, ..., 4` in turn: `diff` holds order `k - 1`'s
/// differences of `coefficients`, unscaled, and is updated to order `k` (set for `k = 0`). The
/// same operations as [`fill_order`]'s: the coefficients that [`PiecePolys::sizes`] are of.
fn next_order<'a, T: Real>(
    polys: &PiecePolys<T>,
    k: usize,
    (s0, s1, restricted): (T, T, bool),
    diff: &mut [[T; 16]; 9],
    buf: &'a mut [[T; 16]; 9],
) -> &'a [[T; 16]] {
    let n = polys.degree - k;
    if k == 0 {
        *diff = polys.coefficients;
    } else {
        for i in 0..=n {
            for m in 0..16 {
                diff[i][m] = diff[i + 1][m] - diff[i][m];
            }
        }
    }
    // (k = 0: f = 1, exact.)
    let f = T::from_f64(falling(polys.degree)[k]);
    for (row, d) in buf[..=n].iter_mut().zip(diff.iter()) {
        for (v, d) in row.iter_mut().zip(d) {
            *v = *d * f;
        }
    }
    if restricted {
        restrict(&mut buf[..=n], s0, s1);
    }
    &buf[..=n]
}

/// The smallest coefficient of `D` in the rows `c` (a NaN skipped, as `min` does).
fn smallest_d<T: Real>(c: &[[T; 16]]) -> T {
    c.iter().fold(
        T::from_f64(f64::INFINITY),
        |v, r| if r[0] < v { r[0] } else { v },
    )
}

/// The bounds of [`PathBounds`] on `[s0, s1] ⊂ [0, 1]` of the piece with numerators `polys`
/// (`t = a + span s`) for the body points `points` (with `origin`: the moving frame's origin
/// too); `None` if `|p|²` cannot be bounded away from 0 there.
pub(super) fn leibniz_path_bounds<T: Real>(
    polys: &PiecePolys<T>,
    s0: T,
    s1: T,
    span: T,
    points: &[[T; 3]],
    origin: bool,
) -> Option<PathBounds<T>> {
    if !polys.covers(points) {
        return None;
    }
    let unit = T::ONE / span;
    // Restriction rounds too: a few ε of the coefficients' own size.
    let tiny = T::EPSILON * T::from_f64(32.0);
    let three = T::from_f64(3.0);
    let grow = T::ONE + T::from_f64(64.0) * T::EPSILON;
    let on = (s0, s1, s0 > T::ZERO || s1 < T::ONE);
    // Where read, each order's coefficients are formed (and restricted) into one buffer in
    // turn (not all five at once: a smaller stack), from the differences of the order before.
    let buffers = || ([[T::ZERO; 16]; 9], [[T::ZERO; 16]; 9]);
    // The largest norms of each order's coefficients on [s0, s1], and D's smallest one.
    let mut own = [[T::ZERO; 4]; 5];
    let (m, d_low) = if on.2 {
        let mut d_low = T::ZERO;
        let (mut diff, mut buf) = buffers();
        for (k, mk) in own.iter_mut().enumerate() {
            let c = next_order(polys, k, on, &mut diff, &mut buf);
            *mk = max_norms(c, polys.rotation);
            if k == 0 {
                d_low = smallest_d(c);
            }
        }
        (&own, d_low)
    } else {
        (
            &polys.sizes,
            smallest_d(&polys.coefficients[..=polys.degree]),
        )
    };
    // Each order's bounds in t (`scale = span^-k`) with their allowances: of D, Q, N, and of a
    // body point's numerator Y (below: in `|x|` and alone).
    let mut delta = [T::ZERO; 5];
    let mut qn = [T::ZERO; 5];
    let mut nn = [T::ZERO; 5];
    let mut allow_y = [[T::ZERO; 2]; 5];
    let mut scales = [T::ZERO; 5];
    let mut d_min = T::ZERO;
    let mut scale = T::ONE;
    for k in 0..5 {
        let full = polys.sizes[k];
        let [eq, et] = polys.allow[k];
        let (ad, aq, at) = (
            eq + tiny * full[0],
            eq + tiny * full[1],
            et + tiny * full[2],
        );
        delta[k] = (m[k][0] + ad) * scale;
        qn[k] = (m[k][1] + three * aq) * scale;
        // N's coefficients are sums of differences of products of p's points times m ≤ 4
        // (the antisymmetric pairs of `fill_piece_polys`): terms up to 16 times T's.
        nn[k] = (m[k][3] + T::from_f64(16.0) * three.sqrt() * (eq + tiny * full[3])) * scale;
        allow_y[k] = [three * aq, T::TWO * three.sqrt() * at];
        scales[k] = scale;
        if k == 0 {
            d_min = d_low - ad;
            if !(d_min > T::MIN_POSITIVE / T::EPSILON && d_min > tiny * delta[0]) {
                return None;
            }
        }
        scale *= unit;
    }
    // Leibniz on D (X - X_c) = Y = (Q - R_c D) x + 2 (T - P_c D / 2) for a body point with
    // `|x| = nx` whose Y's coefficients have the largest norms `top` (of each order).
    let point_bound = |top: [T; 5], nx: T| -> [T; 5] {
        let mut xs = [T::ZERO; 5];
        for k in 0..5 {
            let mut s = (top[k] + allow_y[k][0] * nx + allow_y[k][1]) * scales[k];
            for j in 1..=k {
                s += T::from_f64(BIN[k][j]) * delta[j] * xs[k - j];
            }
            xs[k] = s / d_min * grow;
        }
        xs
    };
    // The origin's `Y` is `2 T`: its largest norm is twice `T`'s, exactly (a factor 2 rounds
    // nothing), and it needs no pass over the coefficients.
    let origin_top = m.map(|mk| T::TWO * mk[2]);
    let mut x = [T::ZERO; 5];
    let mut take = |xs: [T; 5]| {
        for (v, xk) in x.iter_mut().zip(xs) {
            *v = v.max(xk);
        }
    };
    if origin {
        take(point_bound(origin_top, T::ZERO));
    }
    // The other body points, `POINT_CHUNK` at a time: their `top` needs all five orders'
    // coefficients, each order formed (and restricted) again for a chunk (where restricted:
    // the norms above took a pass of their own).
    for chunk in points.chunks(POINT_CHUNK) {
        let mut tops = [origin_top; POINT_CHUNK];
        let (mut diff, mut buf) = buffers();
        for k in 0..5 {
            let c = next_order(polys, k, on, &mut diff, &mut buf);
            for (top, p) in tops.iter_mut().zip(chunk) {
                if p.iter().all(|v| *v == T::ZERO) {
                    continue;
                }
                let mut t = T::ZERO;
                for row in c {
                    // (Without Q every point is the origin: `covers`.)
                    let q = |k: usize| if polys.rotation { row[QN + k] } else { T::ZERO };
                    let y: [T; 3] = core::array::from_fn(|i| {
                        q(3 * i) * p[0]
                            + q(1 + 3 * i) * p[1]
                            + q(2 + 3 * i) * p[2]
                            + T::TWO * row[TN + i]
                    });
                    t = t.max(dot(&y, &y));
                }
                top[k] = t.sqrt();
            }
        }
        for (top, p) in tops.iter().zip(chunk) {
            take(point_bound(*top, dot(p, p).sqrt()));
        }
    }
    // Leibniz on D ω = N (N in t: one more 1 / span).
    let mut wn = [T::ZERO; 4];
    for k in 0..4 {
        let mut sn = nn[k] * unit;
        for j in 1..=k {
            sn += T::from_f64(BIN[k][j]) * delta[j] * wn[k - j];
        }
        wn[k] = sn / d_min;
    }
    let mut w = wn.map(|v| v * grow);
    if polys.rotation {
        // Leibniz on D (R - R_c) = Q - R_c D: the derivatives of R; then ω from
        // [ω] = R' Rᵀ (‖R‖_F = √3), the smaller of the two.
        let mut r = [T::ZERO; 5];
        r[0] = qn[0] / d_min;
        for k in 1..5 {
            let mut sr = qn[k];
            for j in 1..=k {
                sr += T::from_f64(BIN[k][j]) * delta[j] * r[k - j];
            }
            r[k] = sr / d_min * grow;
        }
        let r0 = three.sqrt();
        for k in 0..4 {
            let mut s = T::ZERO;
            for j in 0..=k {
                let rk = if k == j { r0 } else { r[k - j] };
                s += T::from_f64(BIN[k][j]) * r[j + 1] * rk;
            }
            w[k] = (s * T::HALF.sqrt()).min(wn[k]) * grow;
        }
    }
    let ok = x.iter().chain(w.iter()).all(|v| v.is_finite());
    ok.then_some(PathBounds { w, x })
}

#[cfg(test)]
/// A general quartic piece (its primal part not of unit length), for the tests.
pub(super) const PIECE: [[f64; 8]; 5] = [
    [1.0, 0.1, -0.2, 0.05, 0.0, 0.3, -0.1, 0.2],
    [0.9, 0.3, -0.1, 0.2, 0.1, 0.2, 0.4, -0.1],
    [0.7, 0.5, 0.1, 0.3, -0.2, 0.1, 0.5, 0.3],
    [0.5, 0.6, 0.3, 0.2, 0.3, -0.4, 0.2, 0.1],
    [0.3, 0.7, 0.4, 0.1, 0.2, 0.1, -0.3, 0.4],
];

/// The tests' piece, its span, its numerators and a body point.
#[cfg(test)]
pub(super) fn test_piece() -> ([[f64; 8]; 5], f64, PiecePolys<f64>, [f64; 3]) {
    (PIECE, 0.7, piece_polys(&PIECE), [0.3, -0.2, 0.5])
}

#[cfg(test)]
#[path = "bounds_tests.rs"]
mod tests;
