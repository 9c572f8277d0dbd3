//! Tight bounds of the path's higher derivatives on a part of a piece (the certificate's
//! own bounds of a part, [`super::certify`]): the Taylor polynomial of order [`TAYLOR`] at the
//! part's middle split off exactly, Leibniz's coarse rule of [`super::bounds`] only on the
//! remainder.
//!
//! For any polynomial `X_K`, `F / D = X_K + ρ / D` with `ρ = F - D X_K`, exactly. With `X_K`
//! the Taylor polynomial of `F / D` at the middle of the part (computed by the division of
//! series: floating point is good enough, since any `X_K` makes the identity hold), `ρ`
//! vanishes to order `K + 1` there, so the coarse rule applied to `ρ / D` only bounds what
//! `X_K` leaves, while the derivatives of `X_K` itself are bounded by its coefficients. On
//! short parts these bounds come within a few per cent of the true derivatives (the tests:
//! within 25 %, against differences of the jets); the coarse ones exceed them 5 to 500 times
//! on the fast-turning pieces of Algorithm 1.

use super::bounds::*;
use super::*;

/// The order of the Taylor polynomial `X_K` that [`taylor_path_bounds`] splits off.
const TAYLOR: usize = 10;
/// Terms of the residual `F - D X_K` (degree `8 + TAYLOR`).
const RESIDUAL: usize = 9 + TAYLOR;

/// `TAYLOR8[n][i]`: the coefficient of `v^n` in the Bernstein polynomial `B_{i,8}(1/2 + v)`
/// (exact: integers times powers of 2), so that a polynomial of degree 8 with Bernstein
/// coefficients `b` over `[0, 1]` is `Σ_n (Σ_i TAYLOR8[n][i] b_i) v^n` around `1/2`.
const TAYLOR8: [[f64; 9]; 9] = {
    let mut m = [[0.0; 9]; 9];
    let mut n = 0;
    while n < 9 {
        let mut i = 0;
        while i < 9 {
            // C(8, i) 2^-(8-n) Σ_{a+b=n} C(i, a) C(8-i, b) (-1)^b.
            let mut s = 0.0;
            let mut a = 0;
            while a <= n {
                let b = n - a;
                if a <= i && b <= 8 - i {
                    let sign = if b % 2 == 0 { 1.0 } else { -1.0 };
                    s += sign * BIN[i][a] * BIN[8 - i][b];
                }
                a += 1;
            }
            let mut scale = BIN[8][i];
            let mut k = n;
            while k < 8 {
                scale *= 0.5;
                k += 1;
            }
            m[n][i] = scale * s;
            i += 1;
        }
        n += 1;
    }
    m
};

/// `MONO[k][m] = m!/(m-k)! 2^-(m-k)` (0 for `m < k`): the largest `k`-th derivative of `v^m` on
/// `|v| ≤ 1/2`.
const MONO: [[f64; RESIDUAL]; 5] = {
    let mut t = [[0.0; RESIDUAL]; 5];
    let mut k = 0;
    while k < 5 {
        let mut m = k;
        while m < RESIDUAL {
            let mut f = 1.0;
            let mut j = 0;
            while j < k {
                f *= (m - j) as f64;
                j += 1;
            }
            let mut p = m - k;
            while p > 0 {
                f *= 0.5;
                p -= 1;
            }
            t[k][m] = f;
            m += 1;
        }
        k += 1;
    }
    t
};

/// `sup_{|v| ≤ 1/2} |p^(k)(v)|` for `k ≤ 4` of the vector polynomial `Σ_m c_m v^m` whose
/// coefficient `m` has the norm `norms[m]`: at most `Σ_m norms[m] MONO[k][m]`.
fn monomial_sups<T: Real>(norms: &[T]) -> [T; 5] {
    core::array::from_fn(|k| {
        norms
            .iter()
            .zip(MONO[k].iter())
            .fold(T::ZERO, |s, (c, f)| s + *c * T::from_f64(*f))
    })
}

/// `D`'s Taylor coefficients around `u = 1/2` (from its Bernstein coefficients `d` of degree 8)
/// and the absolute errors `dt_err` of their computation: what [`quotient_sups`] takes, the
/// same for every quotient by `D` on a part.
struct TaylorOfD<T> {
    dt: [T; 9],
    /// What a row of [`quotient_sups`]'s division and residual is multiplied by for the term
    /// `j`: `-dt[j]` for the three components, `dt_err[j] + 2 (16 ε) |dt[j]|` for the
    /// allowance.
    mul: [[T; 4]; 9],
}

impl<T: Real> TaylorOfD<T> {
    fn of(d: &[T; 9]) -> Self {
        let eps16 = T::EPSILON * T::from_f64(16.0);
        let mut dt = [T::ZERO; 9];
        let mut dt_err = [T::ZERO; 9];
        for n in 0..9 {
            for i in 0..9 {
                let m = T::from_f64(TAYLOR8[n][i]);
                dt[n] += m * d[i];
                dt_err[n] += (m * d[i]).abs();
            }
            dt_err[n] *= eps16;
        }
        let mul = core::array::from_fn(|j| {
            let m = -dt[j];
            [m, m, m, dt_err[j] + T::TWO * eps16 * dt[j].abs()]
        });
        Self { dt, mul }
    }
}

/// Bounds `[sup |(F/D)^(k)|]_{k ≤ 4}` over `u ∈ [0, 1]` (derivatives in `u`) of the quotient
/// of the vector polynomial `F` (3 components) by `D`, both of degree 8 with the Bernstein
/// coefficients `f` and those of `D` behind `taylor_d` over `[0, 1]` (each carrying the
/// absolute allowances `af`, `ad`), given `d_min ≤ D` and `delta[j] ≥ sup |D^(j)|`.
///
/// `F/D = X_K + ρ/D` exactly for any polynomial `X_K`, with `ρ = F - D X_K`. With `X_K` the
/// Taylor polynomial of order [`TAYLOR`] of `F/D` at `u = 1/2` (computed in floating point: any
/// polynomial would do, this one makes `ρ` vanish to order `K + 1` there), the bounds are
/// those of the polynomial `X_K` plus Leibniz's rule on `D (ρ/D) = ρ` with the coarse norms:
/// the coarse part only multiplies what `X_K` leaves, not the derivatives themselves.
fn quotient_sups<T: Real>(
    f: &[[T; 3]; 9],
    taylor_d: &TaylorOfD<T>,
    af: T,
    ad: T,
    d_min: T,
    delta: &[T; 5],
) -> [T; 5] {
    let eps16 = T::EPSILON * T::from_f64(16.0);
    let dt = &taylor_d.dt;
    // Taylor coefficients around 1/2, and the absolute errors of their computation (the
    // largest |m f_c| of a term is |m| times the largest |f_c|: the same numbers).
    let f_max: [T; 9] =
        core::array::from_fn(|i| f[i][0].abs().max(f[i][1].abs()).max(f[i][2].abs()));
    let mut ft = [[T::ZERO; 3]; 9];
    let mut ft_err = [T::ZERO; 9];
    for n in 0..9 {
        for i in 0..9 {
            let m = T::from_f64(TAYLOR8[n][i]);
            for c in 0..3 {
                ft[n][c] += m * f[i][c];
            }
            ft_err[n] += m.abs() * f_max[i];
        }
        ft_err[n] *= eps16;
    }
    // X_K by the division of the series (d_0 = D(1/2) > 0) and ρ = F - D X_K (monomial
    // coefficients) in one pass over the coefficients m, each one's terms in the order of j.
    // A row `a` holds the three components (`v - d x` as `v + (-d) x`: the same rounding, the
    // negation is exact) and the allowance `e + 2 (16 ε) s`, with `e` the conversions' errors
    // and `s` the size of the terms: both are sums of the same terms times `xn`, formed as one
    // sum (its own roundings, a few ε of it, are far within the margin of `2 (16 ε) s` over the
    // ≤ 10 roundings of a component that it bounds), so that each term is one product and one
    // sum a lane.
    //
    // Up to the order K the components are the division's, `a = ft_m - Σ_{j ≥ 1} dt_j x_{m-j}`
    // and `x_m = fl(a / dt_0)`; `ρ_m`'s computed value `a - dt_0 x_m` is then not formed:
    // `|a - dt_0 x_m| ≤ ε/2 |a|` by component (one rounding of the quotient), and the
    // roundings of `a` and the conversions' errors, with the term `j = 0` (`|dt_0| xn_m` in the
    // size, `dt_err_0 xn_m` in the errors), are what the allowance covers for every
    // coefficient: each component rounds at most at every one of its ≤ 10 operations.
    // (Row n at rows[n + 8], after and before zeros: the terms past the ends are products with
    // 0, which change no sum, so that the loops have fixed lengths.)
    let mut rows = [[T::ZERO; 4]; RESIDUAL + 8];
    let mut xn = [T::ZERO; TAYLOR + 1];
    let mut rho = [T::ZERO; RESIDUAL];
    let (three, two_eps16) = (T::from_f64(3.0), T::TWO * eps16);
    for m in 0..RESIDUAL {
        let mut a = [T::ZERO; 4];
        if m < 9 {
            let [f0, f1, f2] = ft[m];
            a = [
                f0,
                f1,
                f2,
                ft_err[m] + two_eps16 * (norm(ft[m]) + ft_err[m]),
            ];
        }
        for j in 1..9 {
            let (mj, r) = (&taylor_d.mul[j], &rows[m + 8 - j]);
            for l in 0..4 {
                a[l] += mj[l] * r[l];
            }
        }
        // (The 1-norm, at least the length and without a root: these terms are small.)
        let one = a[0].abs() + a[1].abs() + a[2].abs();
        rho[m] = if m <= TAYLOR {
            let x = [a[0] / dt[0], a[1] / dt[0], a[2] / dt[0]];
            xn[m] = norm(x);
            rows[m + 8] = [x[0], x[1], x[2], xn[m]];
            T::EPSILON * one + three * (a[3] + taylor_d.mul[0][3] * xn[m])
        } else {
            one + three * a[3]
        };
    }
    let xk = monomial_sups(&xn);
    let rk = monomial_sups(&rho);
    // The Bernstein coefficients' allowances: a polynomial of degree 8 whose coefficients are
    // at most `a` has a k-th derivative of at most a 8!/(8-k)! 2^k; for D X_K, Leibniz.
    let grow = T::ONE + T::from_f64(64.0) * T::EPSILON;
    let hod = |a: T, k: usize| a * T::from_f64(FALLING8[k] * (1u32 << k) as f64);
    let af = af * T::from_f64(3.0).sqrt();
    let mut r = [T::ZERO; 5];
    for k in 0..5 {
        let mut s = rk[k] + hod(af, k);
        for j in 0..=k {
            s += T::from_f64(BIN[k][j]) * hod(ad, j) * xk[k - j];
        }
        for j in 1..=k {
            s += T::from_f64(BIN[k][j]) * delta[j] * r[k - j];
        }
        r[k] = s / d_min * grow;
    }
    core::array::from_fn(|k| (xk[k] + r[k]) * grow)
}

/// The bounds of [`PathBounds`] on `[s0, s1] ⊂ [0, 1]` of the piece with numerators `polys`
/// (`t = a + span s`) for the body points `points` (with `origin`: the moving frame's origin
/// too); `None` if `|p|²` cannot be bounded away from 0 there.
///
/// On the part, with its own parameter `u` (`dt = L du`, `L = span (s1 - s0)`), the limited
/// vectors are quotients of polynomials of degree 8 by `D`: `ω = N / (D span)` and a body
/// point's `X - X_c = Y / D`, `Y = (Q - R_c D) x + 2 (T - P_c D / 2)`; [`quotient_sups`] bounds
/// their derivatives in `u`, and the `k`-th derivative in `t` is that over `L^k`.
pub(super) fn taylor_path_bounds<T: Real>(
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
    let part = Part {
        s0,
        s1,
        span,
        points,
        origin,
    };
    let c = &polys.coefficients;
    if polys.rotation {
        bounds_of::<T, 16>(polys, *c, &part)
    } else {
        // (Without Q: its columns are not restricted.)
        bounds_of::<T, LEAN>(
            polys,
            core::array::from_fn(|i| core::array::from_fn(|m| c[i][m])),
            &part,
        )
    }
}

/// What [`taylor_path_bounds`] is asked for.
struct Part<'p, T> {
    s0: T,
    s1: T,
    span: T,
    points: &'p [[T; 3]],
    origin: bool,
}

/// [`taylor_path_bounds`] with the first `W` columns of the numerators' coefficients `c`
/// (16: all; [`LEAN`]: without `Q`, where every point is the origin).
fn bounds_of<T: Real, const W: usize>(
    polys: &PiecePolys<T>,
    mut c: [[T; W]; 9],
    part: &Part<'_, T>,
) -> Option<PathBounds<T>> {
    let Part {
        s0,
        s1,
        span,
        points,
        origin,
    } = *part;
    // Restriction rounds too: a few ε of the coefficients' own size.
    let tiny = T::EPSILON * T::from_f64(32.0);
    // A cubic's numerators (degree 6) raised to degree 8, the tables' (exact but for the
    // rounding of convex combinations, within the allowances' `tiny`).
    for d in polys.degree..8 {
        let e = T::from_usize(d + 1);
        for i in (1..=d + 1).rev() {
            let f = T::from_usize(i) / e;
            for m in 0..W {
                c[i][m] = f * c[i - 1][m] + (T::ONE - f) * c[i][m];
            }
        }
    }
    if s0 > T::ZERO || s1 < T::ONE {
        restrict(&mut c, s0, s1);
    }
    let full = polys.sizes[0];
    let [eq, et] = polys.allow[0];
    let (ad, aq, at) = (
        eq + tiny * full[0],
        eq + tiny * full[1],
        et + tiny * full[2],
    );
    // N's coefficients are sums of differences of products of p's points times m ≤ 4 (the
    // antisymmetric pairs of `fill_piece_polys`): terms up to 16 times T's.
    let an = T::from_f64(16.0) * (eq + tiny * full[3]);
    let d: [T; 9] = core::array::from_fn(|i| c[i][0]);
    let d_min = d.iter().fold(T::from_f64(f64::INFINITY), |v, r| v.min(*r)) - ad;
    let d_max = d.iter().fold(T::ZERO, |v, r| v.max(r.abs())) + ad;
    if !(d_min > T::MIN_POSITIVE / T::EPSILON && d_min > tiny * d_max) {
        return None;
    }
    // sup |D^(j)| in u: the hull of its hodographs, with the allowance doubled by every
    // difference.
    let mut delta = [T::ZERO; 5];
    let mut diff = d;
    delta[0] = d_max;
    for j in 1..5 {
        let mut m = T::ZERO;
        for i in 0..9 - j {
            diff[i] = diff[i + 1] - diff[i];
            m = m.max(diff[i].abs());
        }
        delta[j] =
            (m * (T::ONE + tiny) + ad * T::from_f64((1u32 << j) as f64)) * T::from_f64(FALLING8[j]);
    }
    let l = span * (s1 - s0);
    let scale = |v: [T; 5]| -> [T; 5] {
        let mut p = T::ONE;
        core::array::from_fn(|k| {
            let out = v[k] / p;
            p *= l;
            out
        })
    };
    let taylor_d = TaylorOfD::of(&d);
    let nw: [[T; 3]; 9] = core::array::from_fn(|i| [c[i][NN], c[i][NN + 1], c[i][NN + 2]]);
    let qw = scale(quotient_sups(&nw, &taylor_d, an, ad, d_min, &delta));
    let w: [T; 4] = core::array::from_fn(|k| qw[k] / span);
    let count = usize::from(origin) + points.len();
    let mut x = [T::ZERO; 5];
    for i in 0..count {
        let p = match (origin, i) {
            (true, 0) => [T::ZERO; 3],
            (true, _) => points[i - 1],
            (false, _) => points[i],
        };
        let y: [[T; 3]; 9] = core::array::from_fn(|r| {
            let row = &c[r];
            // (Q's columns, where there are any: without them every point is the origin.)
            let q = |k: usize| if QN + k < W { row[QN + k] } else { T::ZERO };
            core::array::from_fn(|i| {
                q(3 * i) * p[0] + q(1 + 3 * i) * p[1] + q(2 + 3 * i) * p[2] + T::TWO * row[TN + i]
            })
        });
        let n1 = p[0].abs() + p[1].abs() + p[2].abs();
        let ay = n1 * aq + T::TWO * at + tiny * (n1 * full[1] + T::TWO * full[2]);
        let qx = scale(quotient_sups(&y, &taylor_d, ay, ad, d_min, &delta));
        for k in 0..5 {
            x[k] = x[k].max(qx[k]);
        }
    }
    let ok = x.iter().chain(w.iter()).all(|v| v.is_finite());
    ok.then_some(PathBounds { w, x })
}

#[cfg(test)]
mod taylor_tests {
    //! The bounds of the higher derivatives against differences of the jets.
    use super::*;

    #[test]
    /// Both kinds of bound hold (against central differences of the jets, which are within
    /// 0.1 % here); on a short part the Taylor bounds are within 25 % of the sampled
    /// derivatives and below the coarse ones, by up to 1.7 times.
    fn higher_derivative_bounds_hold_and_the_taylor_ones_are_tight_on_short_parts() {
        let (b, span, polys, x) = test_piece();
        for (s0, s1) in [(0.0, 1.0), (0.2, 0.6), (0.5, 0.5625)] {
            let new = taylor_path_bounds(&polys, s0, s1, span, &[x], true).unwrap();
            let old = leibniz_path_bounds(&polys, s0, s1, span, &[x], true).unwrap();
            // Sampled derivatives by differences of the jets.
            let nrm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let mut w = [0.0f64; 4];
            let mut xs = [0.0f64; 5];
            let m = 400;
            let h = 1e-3 * (s1 - s0);
            for i in 0..=m {
                let s = s0 + (s1 - s0) * i as f64 / m as f64;
                let s = s.clamp(s0 + h, s1 - h);
                let j = |s: f64| jet_at(&b, span, s).unwrap();
                let (jm, j0, jp) = (j(s - h), j(s), j(s + h));
                let ht = h * span;
                let d1 = |a: [f64; 3], c: [f64; 3]| [0, 1, 2].map(|k| (c[k] - a[k]) / (2.0 * ht));
                let d2 = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
                    [0, 1, 2].map(|k| (c[k] - 2.0 * b[k] + a[k]) / (ht * ht))
                };
                w[0] = w[0].max(nrm(j0.w));
                w[1] = w[1].max(nrm(j0.dw));
                w[2] = w[2].max(nrm(d1(jm.dw, jp.dw)));
                w[3] = w[3].max(nrm(d2(jm.dw, j0.dw, jp.dw)));
                for p in [x, [0.0; 3]] {
                    let (pm, p0, pp) = (jm.point(&p), j0.point(&p), jp.point(&p));
                    xs[1] = xs[1].max(nrm(p0.0));
                    xs[2] = xs[2].max(nrm(p0.1));
                    xs[3] = xs[3].max(nrm(d1(pm.1, pp.1)));
                    xs[4] = xs[4].max(nrm(d2(pm.1, p0.1, pp.1)));
                }
            }
            let short = s1 - s0 < 0.1;
            for (k, sampled) in w.iter().enumerate() {
                assert!(new.w[k] >= 0.999 * sampled && old.w[k] >= 0.999 * sampled);
                if short {
                    assert!(new.w[k] <= 1.25 * sampled, "w{k}");
                }
                if short && k > 0 {
                    assert!(new.w[k] <= old.w[k], "w{k}");
                }
            }
            for (k, sampled) in xs.iter().enumerate().skip(1) {
                assert!(new.x[k] >= 0.999 * sampled && old.x[k] >= 0.999 * sampled);
                if short {
                    assert!(new.x[k] <= 1.25 * sampled, "x{k}");
                }
                if short && k > 1 {
                    assert!(new.x[k] <= old.x[k], "x{k}");
                }
            }
        }
    }

    /// The Taylor bounds hold on random pieces and parts (against differences of the jets).
    #[test]
    fn taylor_bounds_hold_on_random_pieces() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let nrm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let mut checked = 0;
        for _ in 0..40 {
            let b: [[f64; 8]; 5] = core::array::from_fn(|i| {
                core::array::from_fn(|c| {
                    if c == 0 {
                        1.0 + 0.3 * rnd()
                    } else if c < 4 {
                        0.4 * rnd() + 0.2 * i as f64 * (c as f64 - 2.0)
                    } else {
                        rnd()
                    }
                })
            });
            let span = 0.2 + rnd().abs();
            let polys = piece_polys(&b);
            let x = [rnd(), rnd(), rnd()];
            let (a, c) = (rnd().abs(), rnd().abs());
            let (s0, s1) = (a.min(c), a.max(c).max(a.min(c) + 0.05).min(1.0));
            let Some(pb) = taylor_path_bounds(&polys, s0, s1, span, &[x], true) else {
                continue;
            };
            checked += 1;
            let h = 1e-3 * (s1 - s0);
            let ht = h * span;
            for i in 0..=200 {
                let s = (s0 + (s1 - s0) * i as f64 / 200.0).clamp(s0 + h, s1 - h);
                let j = |s: f64| jet_at(&b, span, s).unwrap();
                let (jm, j0, jp) = (j(s - h), j(s), j(s + h));
                let d1 = |a: [f64; 3], c: [f64; 3]| [0, 1, 2].map(|k| (c[k] - a[k]) / (2.0 * ht));
                let d2 = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
                    [0, 1, 2].map(|k| (c[k] - 2.0 * b[k] + a[k]) / (ht * ht))
                };
                let w = [
                    nrm(j0.w),
                    nrm(j0.dw),
                    nrm(d1(jm.dw, jp.dw)),
                    nrm(d2(jm.dw, j0.dw, jp.dw)),
                ];
                for k in 0..4 {
                    assert!(w[k] <= pb.w[k] * 1.005, "w{k} {} {}", w[k], pb.w[k]);
                }
                for p in [x, [0.0; 3]] {
                    let (pm, p0, pp) = (jm.point(&p), j0.point(&p), jp.point(&p));
                    let xs = [
                        nrm(p0.0),
                        nrm(p0.1),
                        nrm(d1(pm.1, pp.1)),
                        nrm(d2(pm.1, p0.1, pp.1)),
                    ];
                    for k in 0..4 {
                        assert!(
                            xs[k] <= pb.x[k + 1] * 1.005,
                            "x{} {} {}",
                            k + 1,
                            xs[k],
                            pb.x[k + 1]
                        );
                    }
                }
            }
        }
        assert!(checked >= 30, "{checked} of 40 pieces bounded");
    }
}
