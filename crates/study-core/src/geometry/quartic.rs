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
//! Evaluation of a quartic uses the Horner form of the Bernstein basis (Volk–Schumaker): for
//! `s ≤ ½`, `c(t) / (1 - s)^4 = Σ_i C(4, i) b_i r^i` with `r = s / (1 - s) ∈ [0, 1]`, and the
//! mirrored form for `s > ½`. That is one division and 32 fused multiply-adds for a point of
//! `P^7`, as cheap as the power basis, with the conditioning of the Bernstein basis. The
//! dropped factor is a positive scalar: it changes neither the pose nor the twist (both are
//! invariant under `c ↦ k(t) c`), so [`Quartic::eval_projective`] returns the point up to that
//! factor. A cubic (the cubic construction's pieces) is stored at degree 3 and summed in the
//! Bernstein basis directly: 32 multiplications and 24 additions for a point of `P^7`, no
//! division and no branch, exact at both ends.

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
    // Plain comparisons (a NaN compares false and is passed over, as by `max`), as selects
    // of values (not conditional stores), compile to packed maxima.
    let larger = |m: T, a: T| if a > m { a } else { m };
    let mut lanes = [T::ZERO; D];
    for p in points {
        for (m, v) in lanes.iter_mut().zip(p) {
            *m = larger(*m, v.abs());
        }
    }
    // The lanes' largest by halving (packed too; no NaN is left in them).
    let mut n = D;
    while n > 1 {
        let h = n.div_ceil(2);
        for c in 0..n - h {
            lanes[c] = larger(lanes[c], lanes[c + h]);
        }
        n = h;
    }
    let big = lanes.first().copied().unwrap_or(T::ZERO);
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

/// A polynomial curve `[t_start, t_end] → R^D` of degree 4, or 3, in Bernstein form.
///
/// A cubic (the pieces of the cubic construction) is stored and evaluated at its own degree,
/// with the same end points as its degree elevation. Everything public treats it as the
/// quartic it also is ([`Quartic::bezier_points`] gives the five points of the elevated
/// curve).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quartic<T, const D: usize> {
    pub(crate) start: T,
    pub(crate) end: T,
    pub(crate) inv_span: T,
    /// `C(4, i) b_i`; for a cubic (`cubic`), `C(3, i) c_i` of its Bézier points `c_i` in the
    /// first four rows and zeros in the fifth.
    pub(crate) weighted: [[T; D]; 5],
    /// The curve is a cubic, stored at degree 3.
    pub(crate) cubic: bool,
}

/// `Σ_k rows[k] r^(N-1-k)` by Horner (`rows[0]` is the leading coefficient).
#[inline(always)]
fn horner<T: Real, const D: usize, const N: usize>(rows: [&[T; D]; N], r: T) -> [T; D] {
    let mut acc = *rows[0];
    for c in &rows[1..] {
        for i in 0..D {
            acc[i] = acc[i] * r + c[i];
        }
    }
    acc
}

/// Horner with the derivative: `(Σ_k rows[k] r^(N-1-k), d/dr of it)`.
#[inline(always)]
fn horner_with_derivative<T: Real, const D: usize, const N: usize>(
    rows: [&[T; D]; N],
    r: T,
) -> ([T; D], [T; D]) {
    let mut acc = *rows[0];
    let mut d = [T::ZERO; D];
    for c in &rows[1..] {
        for i in 0..D {
            d[i] = d[i] * r + acc[i];
            acc[i] = acc[i] * r + c[i];
        }
    }
    (acc, d)
}

/// `Σ_k v_k basis_k`: the first four weighted coefficients of a cubic against four basis
/// values.
#[inline(always)]
fn combine4<T: Real, const D: usize>(v: &[[T; D]; 5], basis: &[T; 4]) -> [T; D] {
    core::array::from_fn(|i| {
        v[0][i] * basis[0] + v[1][i] * basis[1] + v[2][i] * basis[2] + v[3][i] * basis[3]
    })
}

/// `s^k (1 - s)^(3-k)`, `k = 0 … 3`: with the weighted coefficients `v_k = C(3, k) c_k`, the
/// cubic's Bernstein sum directly (no division, no branch; exact at `s = 0` and `s = 1`).
#[inline(always)]
fn cubic_basis<T: Real>(s: T) -> [T; 4] {
    let u = T::ONE - s;
    let (s2, u2) = (s * s, u * u);
    [u2 * u, u2 * s, u * s2, s2 * s]
}

/// The derivatives in `s` of [`cubic_basis`].
#[inline(always)]
fn cubic_basis_slope<T: Real>(s: T) -> [T; 4] {
    let u = T::ONE - s;
    let (s2, u2, two_su) = (s * s, u * u, T::TWO * s * u);
    let three = T::from_f64(3.0);
    [-three * u2, u2 - two_su, two_su - s2, three * s2]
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
            cubic: false,
        }
    }

    /// Set this curve to the cubic with Bézier points `scale · b_k` over `[t_start, t_end]`,
    /// stored at degree 3, in place.
    #[inline]
    pub(crate) fn set_cubic(&mut self, t_start: T, t_end: T, b: &[[T; D]; 4], scale: T) {
        let three = scale * T::from_f64(3.0);
        self.start = t_start;
        self.end = t_end;
        self.inv_span = T::ONE / (t_end - t_start);
        self.cubic = true;
        let w = &mut self.weighted;
        for c in 0..D {
            w[0][c] = b[0][c] * scale;
            w[1][c] = b[1][c] * three;
            w[2][c] = b[2][c] * three;
            w[3][c] = b[3][c] * scale;
            w[4][c] = T::ZERO;
        }
    }

    /// The weighted coefficients `C(4, i) e_i` of the cubic with Bézier points `scale · b_k`
    /// degree-elevated to `e_0 … e_4`, computed as version 0.1.0 stored its cubic pieces (what
    /// saved motions hold).
    pub(crate) fn elevated_cubic_weights(b: &[[T; D]; 4], scale: T) -> [[T; D]; 5] {
        let (q, r) = (T::from_f64(0.25), T::from_f64(0.75));
        let (w1, w2) = (
            scale * T::from_f64(BINOM4[1]),
            scale * T::from_f64(BINOM4[2]),
        );
        let mut w = [[T::ZERO; D]; 5];
        for c in 0..D {
            w[0][c] = b[0][c] * scale;
            w[1][c] = (q * b[0][c] + r * b[1][c]) * w1;
            w[2][c] = (T::HALF * b[1][c] + T::HALF * b[2][c]) * w2;
            w[3][c] = (r * b[2][c] + q * b[3][c]) * w1;
            w[4][c] = b[3][c] * scale;
        }
        w
    }

    /// The curve's point at its start and at its end, up to the curve's common factor
    /// (`scale · b_0` and `scale · b_n`).
    #[inline]
    pub(crate) fn end_points(&self) -> (&[T; D], &[T; D]) {
        let last = if self.cubic { 3 } else { 4 };
        (&self.weighted[0], &self.weighted[last])
    }

    /// The weighted coefficients `C(4, i) b_i` of the curve as a quartic (for a cubic, its
    /// degree elevation `C(3, i - 1) c_{i-1} + C(3, i) c_i`).
    #[must_use]
    pub(crate) fn quartic_weighted(&self) -> [[T; D]; 5] {
        if !self.cubic {
            return self.weighted;
        }
        let v = &self.weighted;
        core::array::from_fn(|k| match k {
            0 => v[0],
            4 => v[3],
            _ => core::array::from_fn(|c| v[k - 1][c] + v[k][c]),
        })
    }

    /// The same curve under a linear map of `R^D → R^E` applied to every control point.
    pub(crate) fn map<const E: usize>(&self, f: impl Fn(&[T; D]) -> [T; E]) -> Quartic<T, E> {
        Quartic {
            start: self.start,
            end: self.end,
            inv_span: self.inv_span,
            weighted: core::array::from_fn(|k| f(&self.weighted[k])),
            cubic: self.cubic,
        }
    }

    /// `c(t) / w(t)` for a positive scalar `w(t)` (`(1 - s)^4` or `s^4`; 1 for a cubic): the
    /// point of `P^{D-1}` at `t`, the cheap way.
    #[inline(always)]
    #[must_use]
    pub fn eval_projective(&self, t: T) -> [T; D] {
        let s = (t - self.start) * self.inv_span;
        if self.cubic {
            return combine4(&self.weighted, &cubic_basis(s));
        }
        let [b0, b1, b2, b3, b4] = &self.weighted;
        if s <= T::HALF {
            horner([b4, b3, b2, b1, b0], s / (T::ONE - s))
        } else {
            horner([b0, b1, b2, b3, b4], (T::ONE - s) / s)
        }
    }

    /// [`Quartic::eval_projective`] with the same operations and results, but without a
    /// data-dependent branch on `s`: for parameters in random order, where the branch on
    /// `s ≤ ½` would be mispredicted half of the time. (With sorted parameters the branch is
    /// predicted and the branching form is faster. The branch on the degree is the same for
    /// every piece of a motion.)
    #[inline(always)]
    #[must_use]
    pub(crate) fn eval_projective_unpredictable(&self, t: T) -> [T; D] {
        let s = (t - self.start) * self.inv_span;
        if self.cubic {
            return combine4(&self.weighted, &cubic_basis(s));
        }
        let u = T::ONE - s;
        // `s ≤ ½` exactly when `s ≤ 1 - s` in floating point, so this is s/(1 - s) or
        // (1 - s)/s as the case may be (NaN for NaN or infinite s, as either quotient is).
        let low = s <= T::HALF;
        let r = s.min(u) / s.max(u);
        let [b0, b1, b2, b3, b4] = &self.weighted;
        horner(
            select_unpredictable(low, [b4, b3, b2, b1, b0], [b0, b1, b2, b3, b4]),
            r,
        )
    }

    /// `c(t)` itself (the Bernstein sum with its factor).
    #[must_use]
    pub fn eval(&self, t: T) -> [T; D] {
        let mut p = self.eval_projective(t);
        if self.cubic {
            return p;
        }
        let s = (t - self.start) * self.inv_span;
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
        if self.cubic {
            let mut d = combine4(&self.weighted, &cubic_basis_slope(s));
            for v in d.iter_mut() {
                *v *= self.inv_span;
            }
            return (combine4(&self.weighted, &cubic_basis(s)), d);
        }
        let [b0, b1, b2, b3, b4] = &self.weighted;
        let (r, drdt, low) = if s <= T::HALF {
            let q = T::ONE / (T::ONE - s);
            (s * q, q * q * self.inv_span, true)
        } else {
            let q = T::ONE / s;
            ((T::ONE - s) * q, -q * q * self.inv_span, false)
        };
        let (acc, mut d) = if low {
            horner_with_derivative([b4, b3, b2, b1, b0], r)
        } else {
            horner_with_derivative([b0, b1, b2, b3, b4], r)
        };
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
        let weighted = self.quartic_weighted();
        core::array::from_fn(|k| {
            let w = T::ONE / T::from_f64(BINOM4[k]);
            weighted[k].map(|v| v * w)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::bezier::elevate_cubic;

    /// Bézier points of a cubic in `R^3`, and a scale.
    const B: [[f64; 3]; 4] = [
        [0.1, -2.0, 3.5],
        [1.0 / 3.0, 0.7, -0.2],
        [2.2, 1e-3, 9.0],
        [-1.0, 0.25, 4.0 / 7.0],
    ];
    const SCALE: f64 = 1.0 / 9.0;

    fn cubic_and_its_elevation() -> (Quartic<f64, 3>, Quartic<f64, 3>) {
        let (b, scale) = (B, SCALE);
        let elevated = Quartic::from_scaled_bezier(0.5, 1.25, elevate_cubic(&b), scale);
        let mut cubic = Quartic {
            start: 0.0,
            end: 0.0,
            inv_span: 0.0,
            weighted: [[f64::NAN; 3]; 5],
            cubic: false,
        };
        cubic.set_cubic(0.5, 1.25, &b, scale);
        (cubic, elevated)
    }

    /// A cubic stored at degree 3 is the curve of its degree elevation: the same end points
    /// bit for bit, the same points, derivatives (against a difference quotient too) and
    /// Bézier points to rounding, and the same answers from both evaluations.
    #[test]
    fn a_cubic_at_degree_three_is_its_elevation() {
        let (cubic, elevated) = cubic_and_its_elevation();
        assert!(cubic.cubic && !elevated.cubic);
        assert_eq!(cubic.end_points(), elevated.end_points());
        assert_eq!(cubic.eval_projective(0.5), elevated.eval_projective(0.5));
        assert_eq!(cubic.eval_projective(1.25), elevated.eval_projective(1.25));
        let close = |a: &[f64; 3], b: &[f64; 3], what: &str| {
            for (x, y) in a.iter().zip(b) {
                assert!(
                    (x - y).abs() <= 1e-14 * y.abs().max(1.0),
                    "{what}: {a:?} against {b:?}"
                );
            }
        };
        for k in 0..=64 {
            let t = 0.5 + 0.75 * f64::from(k) / 64.0;
            close(&cubic.eval(t), &elevated.eval(t), "eval");
            assert_eq!(
                cubic.eval_projective(t),
                cubic.eval_projective_unpredictable(t)
            );
            // The cubic's projective point is c itself, the quartic's c / w^4 with
            // w(t) = 1 - s or s.
            let s = (t - 0.5) / 0.75;
            let w = if s <= 0.5 { 1.0 - s } else { s };
            let w4 = w * w * w * w;
            let (c, dc) = cubic.eval_projective_with_derivative(t);
            let (q, dq) = elevated.eval_projective_with_derivative(t);
            assert_eq!(c, cubic.eval(t));
            close(&c.map(|v| v / w4), &q, "point");
            // g_4 = c / w^4: g_4' = (c' w - 4 c w') / w^5.
            let dw = if s <= 0.5 { -1.0 / 0.75 } else { 1.0 / 0.75 };
            let d4: [f64; 3] = core::array::from_fn(|i| (dc[i] * w - 4.0 * c[i] * dw) / (w4 * w));
            close(&d4, &dq, "derivative");
            let h = 1e-6;
            let (a, b) = (cubic.eval(t - h), cubic.eval(t + h));
            for i in 0..3 {
                assert!(((b[i] - a[i]) / (2.0 * h) - dc[i]).abs() < 1e-7 * dc[i].abs().max(1.0));
            }
        }
        let (pb, qb) = (cubic.bezier_points(), elevated.bezier_points());
        for (a, b) in pb.iter().zip(&qb) {
            close(a, b, "Bézier points");
        }
        assert_eq!(cubic.quartic_weighted()[0], elevated.weighted[0]);
        assert_eq!(cubic.quartic_weighted()[4], elevated.weighted[4]);
    }

    /// The saved elevation gives the very numbers of elevating and then weighting.
    #[test]
    fn saved_elevation_is_elevate_then_weight() {
        let (b, scale) = (B, SCALE);
        let want = Quartic::from_scaled_bezier(0.5, 1.25, elevate_cubic(&b), scale);
        assert_eq!(Quartic::elevated_cubic_weights(&b, scale), want.weighted);
    }
}
