//! Quartic polynomial curves in `R^D` in Bernstein form: the representation in which segments
//! are stored and evaluated.
//!
//! A segment over `[t_0, t_4]` is stored by its Bézier control points `b_0 … b_4`,
//! `c(t) = Σ_i C(4, i) (1 - s)^{4-i} s^i b_i`, `s = (t - t_0)/(t_4 - t_0)`. They are computed
//! by exact Bernstein arithmetic on the factored form (14)–(16), so `c(t_0) = b_0` and
//! `c(t_4) = b_4` are free of cancellation (the monomial basis in global `t` loses up to four
//! digits on unlucky data, and even a centred power basis loses about as many digits at the
//! segment ends as the curve's coefficients exceed its values there).
//!
//! Evaluation uses the Horner form of the Bernstein basis (Volk–Schumaker): for `s ≤ ½`,
//! `c(t) / (1 - s)^4 = Σ_i C(4, i) b_i r^i` with `r = s / (1 - s) ∈ [0, 1]`, and the mirrored
//! form for `s > ½`. That is one division and 32 fused multiply-adds for a point of `P^7`, as
//! cheap as the power basis, with the conditioning of the Bernstein basis. The dropped
//! factor is a positive scalar: it changes neither the pose nor the twist (both are invariant
//! under `c ↦ k(t) c`), so [`Quartic::eval_projective`] returns the point up to that factor.

use crate::Real;
use core::hint::select_unpredictable;

/// `C(4, k)`.
pub(crate) const BINOM4: [f64; 5] = [1.0, 4.0, 6.0, 4.0, 1.0];

/// The factor that brings the largest magnitude among `points` to 1 (1 if they are all zero
/// or one is not finite): the free scale of a projective curve, chosen so that evaluation
/// neither overflows nor underflows. Found per coordinate first: independent chains that
/// vectorise (one chain of NaN-aware `max` over all coordinates was a fifth of the cubic
/// construction).
pub(crate) fn unit_scale<T: Real, const D: usize>(points: &[[T; D]]) -> T {
    // Plain comparisons (a NaN compares false and is passed over, as by `max`) compile to
    // packed maxima.
    let mut lanes = [T::ZERO; D];
    for p in points {
        for (m, v) in lanes.iter_mut().zip(p) {
            let a = v.abs();
            if a > *m {
                *m = a;
            }
        }
    }
    let big = lanes
        .iter()
        .fold(T::ZERO, |m, &v| if v > m { v } else { m });
    if big > T::ZERO && big.is_finite() {
        T::ONE / big
    } else {
        T::ONE
    }
}

/// A polynomial of degree ≤ 2 in Bernstein form over the segment.
pub(crate) type Bern2<T> = [T; 3];
/// A polynomial of degree ≤ 4 in Bernstein form over the segment.
pub(crate) type Bern4<T> = [T; 5];

/// The Bernstein form of `k (t - r1)(t - r2)` over `[t_0, t_4]`, in units of the span
/// (`t - r ↦ (t - r)/(t_4 - t_0)`); `lin = [(t_0 - r)/Δ, (t_4 - r)/Δ]` per root.
pub(crate) fn quadratic<T: Real>(k: T, r1: [T; 2], r2: [T; 2]) -> Bern2<T> {
    [
        k * r1[0] * r2[0],
        k * (r1[0] * r2[1] + r1[1] * r2[0]) * T::HALF,
        k * r1[1] * r2[1],
    ]
}

/// The product of two quadratics in Bernstein form (a quartic).
pub(crate) fn mul22<T: Real>(a: &Bern2<T>, b: &Bern2<T>) -> Bern4<T> {
    // c_k = Σ_{i+j=k} C(2,i) C(2,j) / C(4,k) a_i b_j
    let s = T::from_f64(1.0 / 6.0);
    let f23 = T::from_f64(2.0 / 3.0);
    [
        a[0] * b[0],
        (a[0] * b[1] + a[1] * b[0]) * T::HALF,
        (a[0] * b[2] + a[2] * b[0]) * s + (a[1] * b[1]) * f23,
        (a[1] * b[2] + a[2] * b[1]) * T::HALF,
        a[2] * b[2],
    ]
}

/// `Σ s_i a_i` for quadratics.
pub(crate) fn lincomb<T: Real>(s: [T; 3], a: [&Bern2<T>; 3]) -> Bern2<T> {
    core::array::from_fn(|k| s[0] * a[0][k] + s[1] * a[1][k] + s[2] * a[2][k])
}

/// A quartic curve `[t_start, t_end] → R^D` in Bernstein form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quartic<T, const D: usize> {
    pub(crate) start: T,
    pub(crate) end: T,
    pub(crate) inv_span: T,
    /// `C(4, i) b_i`.
    pub(crate) weighted: [[T; D]; 5],
}

impl<T: Real, const D: usize> Quartic<T, D> {
    /// The curve `Σ_j polys[j] points[j]` (quartics in Bernstein form) over
    /// `[t_start, t_end]`, rescaled so that the largest control coordinate has magnitude 1
    /// (a projective curve: the scale is free).
    pub(crate) fn from_combination<const N: usize>(
        t_start: T,
        t_end: T,
        polys: &[Bern4<T>; N],
        points: &[[T; D]; N],
    ) -> Self {
        let mut b = [[T::ZERO; D]; 5];
        for (poly, point) in polys.iter().zip(points.iter()) {
            for (k, c) in b.iter_mut().enumerate() {
                for (ci, pi) in c.iter_mut().zip(point.iter()) {
                    *ci += poly[k] * *pi;
                }
            }
        }
        Self::from_bezier(t_start, t_end, b)
    }

    /// The curve with the Bézier control points `b_0 … b_4` over `[t_start, t_end]`,
    /// rescaled so that the largest control coordinate has magnitude 1 (a projective curve:
    /// the scale is free).
    pub(crate) fn from_bezier(t_start: T, t_end: T, b: [[T; D]; 5]) -> Self {
        let s = unit_scale(&b);
        Self::from_scaled_bezier(t_start, t_end, b, s)
    }

    /// The curve with the Bézier control points `scale · b_k` over `[t_start, t_end]`.
    pub(crate) fn from_scaled_bezier(t_start: T, t_end: T, b: [[T; D]; 5], scale: T) -> Self {
        let weighted = core::array::from_fn(|k| {
            let w = scale * T::from_f64(BINOM4[k]);
            b[k].map(|v| v * w)
        });
        Self {
            start: t_start,
            end: t_end,
            inv_span: T::ONE / (t_end - t_start),
            weighted,
        }
    }

    /// Set this quartic to the cubic with Bézier points `b` over `[t_start, t_end]`,
    /// degree-elevated and scaled by `scale`, in place (the same numbers as
    /// [`Quartic::from_scaled_bezier`] of [`elevate_cubic`](crate::geometry::bezier::elevate_cubic)`(b)`).
    #[inline]
    pub(crate) fn set_elevated_cubic(&mut self, t_start: T, t_end: T, b: &[[T; D]; 4], scale: T) {
        let (q, r) = (T::from_f64(0.25), T::from_f64(0.75));
        let (w1, w2) = (
            scale * T::from_f64(BINOM4[1]),
            scale * T::from_f64(BINOM4[2]),
        );
        self.start = t_start;
        self.end = t_end;
        self.inv_span = T::ONE / (t_end - t_start);
        let w = &mut self.weighted;
        for c in 0..D {
            w[0][c] = b[0][c] * scale;
            w[1][c] = (q * b[0][c] + r * b[1][c]) * w1;
            w[2][c] = (T::HALF * b[1][c] + T::HALF * b[2][c]) * w2;
            w[3][c] = (r * b[2][c] + q * b[3][c]) * w1;
            w[4][c] = b[3][c] * scale;
        }
    }

    /// The same curve under a linear map of `R^D → R^E` applied to every control point.
    pub(crate) fn map<const E: usize>(&self, f: impl Fn(&[T; D]) -> [T; E]) -> Quartic<T, E> {
        Quartic {
            start: self.start,
            end: self.end,
            inv_span: self.inv_span,
            weighted: core::array::from_fn(|k| f(&self.weighted[k])),
        }
    }

    /// `c(t) / w(t)` for a positive scalar `w(t)` (`(1 - s)^4` or `s^4`): the point of
    /// `P^{D-1}` at `t`, the cheap way.
    #[inline(always)]
    #[must_use]
    pub fn eval_projective(&self, t: T) -> [T; D] {
        let s = (t - self.start) * self.inv_span;
        let b = &self.weighted;
        if s <= T::HALF {
            let r = s / (T::ONE - s);
            let mut acc = b[4];
            for k in (0..4).rev() {
                for i in 0..D {
                    acc[i] = acc[i] * r + b[k][i];
                }
            }
            acc
        } else {
            let r = (T::ONE - s) / s;
            let mut acc = b[0];
            for k in 1..5 {
                for i in 0..D {
                    acc[i] = acc[i] * r + b[k][i];
                }
            }
            acc
        }
    }

    /// [`Quartic::eval_projective`] with the same operations and results, but without a
    /// data-dependent branch: for parameters in random order, where the branch on `s ≤ ½`
    /// would be mispredicted half of the time. (With sorted parameters the branch is
    /// predicted and the branching form is faster.)
    #[inline(always)]
    #[must_use]
    pub(crate) fn eval_projective_unpredictable(&self, t: T) -> [T; D] {
        let s = (t - self.start) * self.inv_span;
        let u = T::ONE - s;
        // `s ≤ ½` exactly when `s ≤ 1 - s` in floating point, so this is s/(1 - s) or
        // (1 - s)/s as the case may be (NaN for NaN or infinite s, as either quotient is).
        let low = s <= T::HALF;
        let r = s.min(u) / s.max(u);
        let [b0, b1, b2, b3, b4] = &self.weighted;
        let (c0, c1, c2, c3, c4) =
            select_unpredictable(low, (b4, b3, b2, b1, b0), (b0, b1, b2, b3, b4));
        let mut acc = *c0;
        for c in [c1, c2, c3, c4] {
            for i in 0..D {
                acc[i] = acc[i] * r + c[i];
            }
        }
        acc
    }

    /// `c(t)` itself (the Bernstein sum with its factor).
    #[must_use]
    pub fn eval(&self, t: T) -> [T; D] {
        let s = (t - self.start) * self.inv_span;
        let mut p = self.eval_projective(t);
        let w = if s <= T::HALF { T::ONE - s } else { s };
        let w2 = w * w;
        for v in p.iter_mut() {
            *v *= w2 * w2;
        }
        p
    }

    /// `(g(t), g'(t))` for `g = c / w` with the positive scalar `w` of
    /// [`Quartic::eval_projective`]: enough for poses and twists, which do not see `w`.
    #[inline(always)]
    #[must_use]
    pub fn eval_projective_with_derivative(&self, t: T) -> ([T; D], [T; D]) {
        let s = (t - self.start) * self.inv_span;
        let b = &self.weighted;
        let (r, drdt, order) = if s <= T::HALF {
            let q = T::ONE / (T::ONE - s);
            (s * q, q * q * self.inv_span, false)
        } else {
            let q = T::ONE / s;
            ((T::ONE - s) * q, -q * q * self.inv_span, true)
        };
        let at = |k: usize| if order { &b[4 - k] } else { &b[k] };
        let mut acc = *at(4);
        let mut d = [T::ZERO; D];
        for k in (0..4).rev() {
            let bk = at(k);
            for i in 0..D {
                d[i] = d[i] * r + acc[i];
                acc[i] = acc[i] * r + bk[i];
            }
        }
        for v in d.iter_mut() {
            *v *= drdt;
        }
        (acc, d)
    }

    /// The parameter interval `[t_start, t_end]`.
    #[must_use]
    pub fn interval(&self) -> (T, T) {
        (self.start, self.end)
    }

    /// The Bézier control points of the same polynomial over another interval `[a, b]`
    /// (by blossoming: `B_k = blossom(a^{4-k}, b^k)`); exact in exact arithmetic, and well
    /// conditioned while `[a, b]` is not much longer than the curve's own interval.
    #[must_use]
    pub fn bezier_points_over(&self, a: T, b: T) -> [[T; D]; 5] {
        let base = self.bezier_points();
        let (sa, sb) = (
            (a - self.start) * self.inv_span,
            (b - self.start) * self.inv_span,
        );
        core::array::from_fn(|k| {
            let mut p = base;
            for level in 0..4 {
                let u = if level < 4 - k { sa } else { sb };
                for i in 0..4 - level {
                    for c in 0..D {
                        p[i][c] = p[i][c] + u * (p[i + 1][c] - p[i][c]);
                    }
                }
            }
            p[0]
        })
    }

    /// The Bézier (Bernstein) control points `b_0 … b_4` of the curve over its interval:
    /// `c(t) = Σ_i C(4, i) (1 - s)^{4-i} s^i b_i`, `s = (t - t_start)/(t_end - t_start)`.
    ///
    /// For a curve in `P^{D-1}` these are homogeneous control points of the rational curve:
    /// the exact rational form for CAGD export.
    #[must_use]
    pub fn bezier_points(&self) -> [[T; D]; 5] {
        core::array::from_fn(|k| {
            let w = T::ONE / T::from_f64(BINOM4[k]);
            self.weighted[k].map(|v| v * w)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::bezier::elevate_cubic;

    /// The in-place elevation gives the very numbers of elevating and then weighting.
    #[test]
    fn in_place_elevation_is_bit_identical() {
        let b: [[f64; 3]; 4] = [
            [0.1, -2.0, 3.5],
            [1.0 / 3.0, 0.7, -0.2],
            [2.2, 1e-3, 9.0],
            [-1.0, 0.25, 4.0 / 7.0],
        ];
        let scale = 1.0 / 9.0;
        let want = Quartic::from_scaled_bezier(0.5, 1.25, elevate_cubic(&b), scale);
        let mut got = Quartic {
            start: 0.0,
            end: 0.0,
            inv_span: 0.0,
            weighted: [[0.0; 3]; 5],
        };
        got.set_elevated_cubic(0.5, 1.25, &b, scale);
        assert_eq!(got, want);
    }
}
