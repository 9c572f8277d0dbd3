//! Quartic polynomial curves in `R^D` in a local, centred power basis: the representation in
//! which segments are stored and evaluated.
//!
//! A segment over `[t_0, t_4]` is stored as `c(t) = Σ_k p_k u^k` with the local parameter
//! `u = (t - m) / h ∈ [-1, 1]`, `m = (t_0 + t_4)/2`, `h = (t_4 - t_0)/2`. The coefficients are
//! computed by exact polynomial arithmetic on the factored form (14)–(16) in `u`, where all
//! nodes lie in `[-1, 1]`, so no digits are lost to a large global parameter (the monomial
//! basis in global `t` loses up to four digits on unlucky data). Evaluation is Horner's rule:
//! 32 fused multiply-adds for a point in `P^7`.

use crate::Real;

/// A polynomial of degree ≤ 4 in `u`, coefficients `[c0, c1, c2, c3, c4]`.
pub(crate) type Poly4<T> = [T; 5];

/// `(u - r1)(u - r2)` times `k`, as a quartic coefficient array.
pub(crate) fn quadratic<T: Real>(k: T, r1: T, r2: T) -> Poly4<T> {
    [k * r1 * r2, -k * (r1 + r2), k, T::ZERO, T::ZERO]
}

/// The product of two polynomials of degree ≤ 2 (a quartic).
pub(crate) fn mul2<T: Real>(a: &Poly4<T>, b: &Poly4<T>) -> Poly4<T> {
    let mut r = [T::ZERO; 5];
    for i in 0..3 {
        for j in 0..3 {
            r[i + j] += a[i] * b[j];
        }
    }
    r
}

/// `Σ s_i a_i` for quartics.
pub(crate) fn lincomb<T: Real, const N: usize>(s: [T; N], a: [&Poly4<T>; N]) -> Poly4<T> {
    let mut r = [T::ZERO; 5];
    for (si, ai) in s.iter().zip(a.iter()) {
        for k in 0..5 {
            r[k] += *si * ai[k];
        }
    }
    r
}

/// A quartic curve `[t_start, t_end] → R^D` stored in the centred power basis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quartic<T, const D: usize> {
    /// `m = (t_start + t_end) / 2`.
    pub(crate) mid: T,
    /// `1 / h` with `h = (t_end - t_start) / 2`.
    pub(crate) inv_half: T,
    /// `p_k`, the coefficient vectors of `u^k`.
    pub(crate) coeffs: [[T; D]; 5],
}

impl<T: Real, const D: usize> Quartic<T, D> {
    /// The curve `Σ_k Σ_j polys[j][k] points[j] u^k` over `[t_start, t_end]`, rescaled so
    /// that the largest coefficient has magnitude 1 (a projective curve: the scale is free).
    pub(crate) fn from_combination<const N: usize>(
        t_start: T,
        t_end: T,
        polys: &[Poly4<T>; N],
        points: &[[T; D]; N],
    ) -> Self {
        let mut coeffs = [[T::ZERO; D]; 5];
        for (poly, point) in polys.iter().zip(points.iter()) {
            for (k, c) in coeffs.iter_mut().enumerate() {
                for (ci, pi) in c.iter_mut().zip(point.iter()) {
                    *ci += poly[k] * *pi;
                }
            }
        }
        let mut big = T::ZERO;
        for v in coeffs.iter().flatten() {
            big = big.max(v.abs());
        }
        if big > T::ZERO && big.is_finite() {
            let s = T::ONE / big;
            for v in coeffs.iter_mut().flatten() {
                *v *= s;
            }
        }
        Self {
            mid: (t_start + t_end) * T::HALF,
            inv_half: T::TWO / (t_end - t_start),
            coeffs,
        }
    }

    /// The same curve under a linear map of `R^D → R^E` applied to every coefficient.
    pub(crate) fn map<const E: usize>(&self, f: impl Fn(&[T; D]) -> [T; E]) -> Quartic<T, E> {
        Quartic {
            mid: self.mid,
            inv_half: self.inv_half,
            coeffs: [
                f(&self.coeffs[0]),
                f(&self.coeffs[1]),
                f(&self.coeffs[2]),
                f(&self.coeffs[3]),
                f(&self.coeffs[4]),
            ],
        }
    }

    /// The local parameter `u` of `t`.
    #[inline]
    #[must_use]
    pub fn local(&self, t: T) -> T {
        (t - self.mid) * self.inv_half
    }

    /// `c(t)` by Horner's rule.
    #[inline]
    #[must_use]
    pub fn eval(&self, t: T) -> [T; D] {
        let u = self.local(t);
        let c = &self.coeffs;
        let mut r = c[4];
        for k in (0..4).rev() {
            for i in 0..D {
                r[i] = r[i] * u + c[k][i];
            }
        }
        r
    }

    /// `c(t)` and `dc/dt`.
    #[inline]
    #[must_use]
    pub fn eval_with_derivative(&self, t: T) -> ([T; D], [T; D]) {
        let u = self.local(t);
        let c = &self.coeffs;
        let mut r = c[4];
        let mut d = [T::ZERO; D];
        for k in (0..4).rev() {
            for i in 0..D {
                d[i] = d[i] * u + r[i];
                r[i] = r[i] * u + c[k][i];
            }
        }
        for v in d.iter_mut() {
            *v *= self.inv_half;
        }
        (r, d)
    }

    /// The parameter interval `[t_start, t_end]`.
    #[must_use]
    pub fn interval(&self) -> (T, T) {
        let h = T::ONE / self.inv_half;
        (self.mid - h, self.mid + h)
    }

    /// The coefficients `p_k` of `u^k`, `u = (t - m)/h`.
    #[must_use]
    pub fn power_coefficients(&self) -> &[[T; D]; 5] {
        &self.coeffs
    }

    /// The Bézier (Bernstein) control points `b_0 … b_4` of the curve over its interval:
    /// `c(t) = Σ_i C(4, i) (1 - s)^{4-i} s^i b_i`, `s = (t - t_start)/(t_end - t_start)`.
    ///
    /// For a curve in `P^D` these are homogeneous control points of the rational curve: the
    /// exact rational form for CAGD export.
    #[must_use]
    pub fn bezier_points(&self) -> [[T; D]; 5] {
        // u = 2s - 1: power coefficients in s first.
        let binom = [
            [1.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0, 0.0, 0.0],
            [1.0, 2.0, 1.0, 0.0, 0.0],
            [1.0, 3.0, 3.0, 1.0, 0.0],
            [1.0, 4.0, 6.0, 4.0, 1.0],
        ];
        let mut ps = [[T::ZERO; D]; 5];
        for (k, ck) in self.coeffs.iter().enumerate() {
            // (2s - 1)^k = Σ_j C(k, j) 2^j s^j (-1)^{k-j}
            for j in 0..=k {
                let sign = if (k - j) % 2 == 0 { 1.0 } else { -1.0 };
                let f = T::from_f64(binom[k][j] * [1.0, 2.0, 4.0, 8.0, 16.0][j] * sign);
                for i in 0..D {
                    ps[j][i] += f * ck[i];
                }
            }
        }
        // power basis in s -> Bernstein: b_i = Σ_{j<=i} C(i, j)/C(4, j) P_j
        let mut b = [[T::ZERO; D]; 5];
        for (i, bi) in b.iter_mut().enumerate() {
            for j in 0..=i {
                let f = T::from_f64(binom[i][j] / binom[4][j]);
                for k in 0..D {
                    bi[k] += f * ps[j][k];
                }
            }
        }
        b
    }
}
