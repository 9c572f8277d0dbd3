//! Rigorous (crude) upper bounds of the path's derivatives on an interval of a Bézier piece,
//! and of the time law's derivatives on a part of a cell: the constants of the remainder term
//! of the cell certificate ([`super::certify`]).
//!
//! # The path (eq. (7) as polynomials)
//! With the piece's raw curve `c = p + ε d` (a quartic in the piece's parameter), eq. (7) gives
//! the pose as `R = Q / D`, `P = 2 T / D`: `D = |p|²`, the nine entries of `Q` quadratic forms
//! in `p`, the three of `T` bilinear in `p` and `d` (the vector part of the product of `d` and
//! `p̄` that the kernel's `translation_part` forms; it is unchanged by the projection onto `M6`,
//! ERRATA section 4, so the raw curve serves). On `[s0, s1]` all are polynomials of degree 8
//! whose Bernstein coefficients are exact products of the restricted Bézier points; the `k`-th
//! derivative of each lies in the convex hull of its `k`-th hodograph's coefficients
//! (`8!/(8-k)! Δ^k`), so their largest norms bound `|D^(k)|`, `‖Q^(k)‖_F`, `|T^(k)|`, and the
//! smallest coefficient of `D` bounds `D` from below. Leibniz's rule on `D R = Q` gives
//! `R^(k) = (Q^(k) - Σ_{j≥1} C(k, j) D^(j) R^(k-j)) / D`, so
//! `r_k = (q_k + Σ C(k, j) δ_j r_{k-j}) / D_min` bounds `‖R^(k)‖_F` (`r_0 = √3`: `R` is a
//! rotation), and likewise `p_k` bounds `|P^(k)|`; a body point moves by
//! `|X^(k)| ≤ r_k |x| + p_k`, and with `[ω] = R' Rᵀ` (`‖[ω]‖_F = √2 |ω|`),
//! `|ω^(k)| ≤ Σ_j C(k, j) r_{j+1} r_{k-j} / √2`. These bounds are coarse (they multiply the
//! square of a cell's duration in the certificate); what they must be is upper bounds.
//!
//! Rounding is paid for as in the quality gate's certificate: every Bernstein coefficient
//! carries an absolute allowance of `ROUNDING ε` times the sizes of the products it is made of
//! (of the piece's own Bézier points), doubled for every difference of a hodograph.

use super::*;

/// The rounding allowance in units of `ε` times the sizes of the products a coefficient is
/// made of (as the certificate of the quality gate).
const ROUNDING: f64 = 128.0;

/// `C(4, i) C(4, j) / C(8, i + j)`: the weights of the product of two quartics.
const W44: [[f64; 5]; 5] = {
    let b4 = [1.0, 4.0, 6.0, 4.0, 1.0];
    let b8 = [1.0, 8.0, 28.0, 56.0, 70.0, 56.0, 28.0, 8.0, 1.0];
    let mut w = [[0.0; 5]; 5];
    let mut i = 0;
    while i < 5 {
        let mut j = 0;
        while j < 5 {
            w[i][j] = b4[i] * b4[j] / b8[i + j];
            j += 1;
        }
        i += 1;
    }
    w
};

/// `8! / (8 - k)!`: the factor of the `k`-th hodograph of a polynomial of degree 8.
const FALLING8: [f64; 5] = [1.0, 8.0, 56.0, 336.0, 1680.0];
/// `C(k, j)` for `k ≤ 4`.
const BINOM: [[f64; 5]; 5] = [
    [1.0, 0.0, 0.0, 0.0, 0.0],
    [1.0, 1.0, 0.0, 0.0, 0.0],
    [1.0, 2.0, 1.0, 0.0, 0.0],
    [1.0, 3.0, 3.0, 1.0, 0.0],
    [1.0, 4.0, 6.0, 4.0, 1.0],
];

/// The Bézier points of a quartic `b` (over `[0, 1]`) restricted to `[s0, s1]` (blossoming:
/// `q_k = blossom(s0^{4-k}, s1^k)`).
pub(super) fn restrict4<T: Real>(b: &[[T; 8]; 5], s0: T, s1: T) -> [[T; 8]; 5] {
    core::array::from_fn(|k| {
        let mut p = *b;
        for level in 0..4 {
            let u = if level < 4 - k { s0 } else { s1 };
            for i in 0..4 - level {
                for c in 0..8 {
                    p[i][c] = p[i][c] + u * (p[i + 1][c] - p[i][c]);
                }
            }
        }
        p[0]
    })
}

/// Upper bounds over an interval of a piece of the derivatives in the motion's parameter `t`:
/// `w[k] ≥ |ω^(k)|` (`k ≤ 3`), `r[k] ≥ ‖R^(k)‖_F`, `p[k] ≥ |P^(k)|` (`k ≤ 4`).
#[derive(Clone, Copy, Debug)]
pub(super) struct PathBounds<T> {
    pub(super) w: [T; 4],
    r: [T; 5],
    p: [T; 5],
}

impl<T: Real> PathBounds<T> {
    /// `≥ |X^(k)|` for the body point with `|x| = nx` (`1 ≤ k ≤ 4`).
    #[inline]
    pub(super) fn point(&self, nx: T, k: usize) -> T {
        self.r[k] * nx + self.p[k]
    }
}

/// The sizes of a piece's Bézier points (largest primal and dual norms), for the rounding
/// allowances of its restrictions.
pub(super) fn piece_sizes<T: Real>(b: &[[T; 8]; 5]) -> (T, T) {
    let (mut pp, mut dd) = (T::ZERO, T::ZERO);
    for bi in b {
        pp = pp.max(bi[..4].iter().fold(T::ZERO, |s, v| s + *v * *v));
        dd = dd.max(bi[4..].iter().fold(T::ZERO, |s, v| s + *v * *v));
    }
    (pp.sqrt(), dd.sqrt())
}

/// The bounds of [`PathBounds`] on `[s0, s1]` of the piece `b` (over `s ∈ [0, 1]`, `t = a +
/// span s`), with the piece's sizes `sizes` from [`piece_sizes`]; `None` if `|p|²` cannot be
/// bounded away from 0 there.
pub(super) fn path_bounds<T: Real>(
    b: &[[T; 8]; 5],
    sizes: (T, T),
    s0: T,
    s1: T,
    span: T,
) -> Option<PathBounds<T>> {
    let q = restrict4(b, s0, s1);
    // Bernstein coefficients of degree 8: [D, Q00..Q22, T0..T2].
    let mut c = [[T::ZERO; 13]; 9];
    for i in 0..5 {
        for j in 0..5 {
            let (x, y) = (&q[i], &q[j]);
            let w = T::from_f64(W44[i][j]);
            let two = T::TWO;
            let v: [T; 13] = [
                x[0] * y[0] + x[1] * y[1] + x[2] * y[2] + x[3] * y[3],
                x[0] * y[0] + x[1] * y[1] - x[2] * y[2] - x[3] * y[3],
                two * (x[1] * y[2] + x[0] * y[3]),
                two * (x[3] * y[1] - x[0] * y[2]),
                two * (x[1] * y[2] - x[0] * y[3]),
                x[0] * y[0] - x[1] * y[1] + x[2] * y[2] - x[3] * y[3],
                two * (x[2] * y[3] + x[0] * y[1]),
                two * (x[3] * y[1] + x[0] * y[2]),
                two * (x[2] * y[3] - x[0] * y[1]),
                x[0] * y[0] - x[1] * y[1] - x[2] * y[2] + x[3] * y[3],
                (x[1] * y[4] - x[0] * y[5]) + (x[2] * y[7] - x[3] * y[6]),
                (x[2] * y[4] - x[0] * y[6]) + (x[3] * y[5] - x[1] * y[7]),
                (x[3] * y[4] - x[0] * y[7]) + (x[1] * y[6] - x[2] * y[5]),
            ];
            for (o, v) in c[i + j].iter_mut().zip(v) {
                *o += w * v;
            }
        }
    }
    let eps = T::EPSILON * T::from_f64(ROUNDING);
    let (pp, dd) = sizes;
    // Absolute allowances of one coefficient of D (and each entry of Q), and of T.
    let e_q = eps * pp * pp;
    let e_t = eps * pp * (pp + dd);
    let d_min = c.iter().fold(T::from_f64(f64::INFINITY), |m, v| m.min(v[0])) - e_q;
    if !(d_min > T::MIN_POSITIVE / T::EPSILON && d_min > eps * pp * pp) {
        return None;
    }
    // Hodograph sups in the local parameter, then in t.
    let unit = T::ONE / ((s1 - s0) * span);
    let mut delta = [T::ZERO; 5];
    let mut qn = [T::ZERO; 5];
    let mut tn = [T::ZERO; 5];
    let mut diff = c;
    let mut scale = T::ONE;
    for k in 0..5 {
        if k > 0 {
            for i in 0..=8 - k {
                for m in 0..13 {
                    diff[i][m] = diff[i + 1][m] - diff[i][m];
                }
            }
            scale *= unit;
        }
        let (mut dm, mut qm, mut tm) = (T::ZERO, T::ZERO, T::ZERO);
        for row in diff.iter().take(9 - k) {
            dm = dm.max(row[0].abs());
            qm = qm.max(row[1..10].iter().fold(T::ZERO, |s, v| s + *v * *v));
            tm = tm.max(row[10..].iter().fold(T::ZERO, |s, v| s + *v * *v));
        }
        let f = T::from_f64(FALLING8[k] * (1u32 << k) as f64);
        let g = T::from_f64(FALLING8[k]);
        let three = T::from_f64(3.0);
        delta[k] = (g * dm + f * e_q) * scale;
        qn[k] = (g * qm.sqrt() + f * three * e_q) * scale;
        tn[k] = (g * tm.sqrt() + f * three.sqrt() * e_t) * scale;
    }
    // Leibniz on D R = Q and D P = 2 T.
    let mut r = [T::ZERO; 5];
    let mut p = [T::ZERO; 5];
    r[0] = T::from_f64(3.0).sqrt();
    p[0] = T::TWO * tn[0] / d_min;
    for k in 1..5 {
        let (mut sr, mut sp) = (qn[k], T::TWO * tn[k]);
        for j in 1..=k {
            let bk = T::from_f64(BINOM[k][j]);
            sr += bk * delta[j] * r[k - j];
            sp += bk * delta[j] * p[k - j];
        }
        r[k] = sr / d_min;
        p[k] = sp / d_min;
    }
    let grow = T::ONE + T::from_f64(64.0) * T::EPSILON;
    let r = r.map(|v| v * grow);
    let p = p.map(|v| v * grow);
    let mut w = [T::ZERO; 4];
    for (k, wk) in w.iter_mut().enumerate() {
        let mut s = T::ZERO;
        for j in 0..=k {
            s += T::from_f64(BINOM[k][j]) * r[j + 1] * r[k - j];
        }
        *wk = s * T::HALF.sqrt() * grow;
    }
    let ok = r.iter().chain(p.iter()).chain(w.iter()).all(|v| v.is_finite());
    ok.then_some(PathBounds { w, r, p })
}

/// The time law on a part `[θ0, θ1]` of a cell: the range of `s` (the convex hull of its
/// Bézier ordinates), upper bounds `d[k] ≥ |s^(k+1)|` (`k ≤ 3`, derivatives in `τ`), whether
/// it is provably non-decreasing there, and its duration.
#[derive(Clone, Copy, Debug)]
pub(super) struct LawBounds<T> {
    pub(super) s_lo: T,
    pub(super) s_hi: T,
    pub(super) d: [T; 4],
    pub(super) increasing: bool,
    pub(super) duration: T,
}

/// The Bézier ordinates of the cell's quintic law relative to `t_k` (in the cell's local time
/// `θ ∈ [0, 1]`), as [`super::Retimed::cell_bezier`] writes them.
pub(super) fn law_ordinates<T: Real>(k0: &TimeKnot<T>, k1: &TimeKnot<T>) -> [T; 6] {
    let h = k1.tau - k0.tau;
    let dt = k1.t - k0.t;
    let (f5, f20) = (T::from_f64(0.2), T::from_f64(0.05));
    [
        T::ZERO,
        h * k0.rate * f5,
        T::TWO * h * k0.rate * f5 + h * h * k0.accel * f20,
        dt - T::TWO * h * k1.rate * f5 + h * h * k1.accel_left * f20,
        dt - h * k1.rate * f5,
        dt,
    ]
}

/// [`LawBounds`] of the law with ordinates `o` (from [`law_ordinates`], cell duration `h`,
/// start `t0`) on `[θ0, θ1]`.
pub(super) fn law_bounds<T: Real>(o: &[T; 6], t0: T, h: T, th0: T, th1: T) -> LawBounds<T> {
    // Blossoming: q_k = blossom(θ0^{5-k}, θ1^k).
    let q: [T; 6] = core::array::from_fn(|k| {
        let mut p = *o;
        for level in 0..5 {
            let u = if level < 5 - k { th0 } else { th1 };
            for i in 0..5 - level {
                p[i] = p[i] + u * (p[i + 1] - p[i]);
            }
        }
        p[0]
    });
    let size = o.iter().fold(T::ZERO, |m, v| m.max(v.abs())) + t0.abs();
    let e = T::EPSILON * T::from_f64(64.0) * size;
    let dur = h * (th1 - th0);
    let (mut lo, mut hi) = (q[0], q[0]);
    for v in &q {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    let mut diff = q;
    let mut d = [T::ZERO; 4];
    let mut increasing = true;
    let falling = [5.0, 20.0, 60.0, 120.0];
    let mut scale = T::ONE;
    for k in 0..4 {
        for i in 0..5 - k {
            diff[i] = diff[i + 1] - diff[i];
        }
        scale = scale / dur;
        let m = diff[..5 - k].iter().fold(T::ZERO, |m, v| m.max(v.abs()));
        if k == 0 {
            increasing = diff[..5].iter().all(|v| *v >= -e);
        }
        let allowance = T::from_f64((2u32 << k) as f64) * e;
        d[k] = T::from_f64(falling[k]) * (m + allowance) * scale;
    }
    LawBounds {
        s_lo: t0 + lo - e,
        s_hi: t0 + hi + e,
        d,
        increasing,
        duration: dur,
    }
}
