//! Rational Bézier curves of low degree in homogeneous coordinates: the exact forms in which
//! segments and point paths are exported, and the Bernstein arithmetic that makes them.

use crate::Real;

/// The largest degree of an exported curve: 9 (the cubic construction's curve on `M6`).
pub const MAX_DEGREE: usize = 9;

/// A rational Bézier curve of degree at most [`MAX_DEGREE`] in homogeneous coordinates of
/// `P^{D-1}`: `x(s) = Σ_k C(n, k) (1 - s)^{n-k} s^k b_k`, `s ∈ [0, 1]` over the segment's
/// parameter interval. The control points are homogeneous (the last coordinates divided by
/// the first give the Euclidean point, for point paths `(w, w x, w y, w z)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BezierCurve<T, const D: usize> {
    points: [[T; D]; MAX_DEGREE + 1],
    degree: usize,
}

impl<T: Real, const D: usize> BezierCurve<T, D> {
    /// The curve of the control points `b` (`b.len() - 1` is the degree, at most
    /// [`MAX_DEGREE`]; longer slices are cut).
    pub(crate) fn new(b: &[[T; D]]) -> Self {
        let n = b.len().clamp(1, MAX_DEGREE + 1);
        let mut points = [[T::ZERO; D]; MAX_DEGREE + 1];
        points[..n].copy_from_slice(&b[..n]);
        Self {
            points,
            degree: n - 1,
        }
    }

    /// The degree `n`.
    #[must_use]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The `n + 1` homogeneous control points `b_0 … b_n`.
    #[must_use]
    pub fn points(&self) -> &[[T; D]] {
        &self.points[..=self.degree]
    }

    /// The homogeneous point at the local parameter `s ∈ [0, 1]` (de Casteljau).
    #[must_use]
    pub fn eval(&self, s: T) -> [T; D] {
        let mut p = self.points;
        for level in 0..self.degree {
            for i in 0..self.degree - level {
                for c in 0..D {
                    p[i][c] = p[i][c] + s * (p[i + 1][c] - p[i][c]);
                }
            }
        }
        p[0]
    }
}

/// `C(n, k)` for `n ≤ 2 MAX_DEGREE`.
pub(crate) fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let k = k.min(n - k);
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The Bernstein coefficients of the product of a scalar polynomial `a` (degree
/// `a.len() - 1`) and a vector polynomial `b` (degree `b.len() - 1`), both in Bernstein form
/// over the same interval: `c_k = Σ_{i+j=k} C(m, i) C(n, j) / C(m + n, k) a_i b_j`. Written to
/// `out[..m + n + 1]`.
pub(crate) fn multiply<T: Real, const D: usize>(a: &[T], b: &[[T; D]], out: &mut [[T; D]]) {
    let (m, n) = (a.len() - 1, b.len() - 1);
    for o in out[..=m + n].iter_mut() {
        *o = [T::ZERO; D];
    }
    for (i, ai) in a.iter().enumerate() {
        for (j, bj) in b.iter().enumerate() {
            let w = T::from_f64(binomial(m, i) * binomial(n, j) / binomial(m + n, i + j)) * *ai;
            for c in 0..D {
                out[i + j][c] += w * bj[c];
            }
        }
    }
}

/// The cubic with the Bézier points `b` as a quartic (degree elevation, exact); the
/// constructions use [`Quartic::set_elevated_cubic`](crate::geometry::quartic::Quartic::set_elevated_cubic), which this pins.
#[cfg(test)]
pub(crate) fn elevate_cubic<T: Real, const D: usize>(b: &[[T; D]; 4]) -> [[T; D]; 5] {
    let q = T::from_f64(0.25);
    let mix = |x: &[T; D], y: &[T; D], wx: T, wy: T| -> [T; D] {
        core::array::from_fn(|c| wx * x[c] + wy * y[c])
    };
    [
        b[0],
        mix(&b[0], &b[1], q, T::ONE - q),
        mix(&b[1], &b[2], T::HALF, T::HALF),
        mix(&b[2], &b[3], T::ONE - q, q),
        b[3],
    ]
}

/// The two halves of the cubic with the Bézier points `b`, split at `s = ½` (de Casteljau).
pub(crate) fn split_cubic<T: Real, const D: usize>(b: &[[T; D]; 4]) -> [[[T; D]; 4]; 2] {
    let mid =
        |x: &[T; D], y: &[T; D]| -> [T; D] { core::array::from_fn(|c| (x[c] + y[c]) * T::HALF) };
    let (b01, b12, b23) = (mid(&b[0], &b[1]), mid(&b[1], &b[2]), mid(&b[2], &b[3]));
    let (b012, b123) = (mid(&b01, &b12), mid(&b12, &b23));
    let m = mid(&b012, &b123);
    [[b[0], b01, b012, m], [m, b123, b23, b[3]]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic_at(b: &[[f64; 2]; 4], s: f64) -> [f64; 2] {
        let u = 1.0 - s;
        core::array::from_fn(|c| {
            u * u * u * b[0][c]
                + 3.0 * u * u * s * b[1][c]
                + 3.0 * u * s * s * b[2][c]
                + s * s * s * b[3][c]
        })
    }

    #[test]
    fn elevation_and_splitting_keep_the_curve() {
        let b = [[0.0, 1.0], [2.0, -1.0], [3.0, 4.0], [-1.0, 0.5]];
        let e = BezierCurve::new(&elevate_cubic(&b));
        let [l, r] = split_cubic(&b);
        for k in 0..=20 {
            let s = k as f64 / 20.0;
            let want = cubic_at(&b, s);
            let got = e.eval(s);
            let half = if s <= 0.5 {
                cubic_at(&l, 2.0 * s)
            } else {
                cubic_at(&r, 2.0 * s - 1.0)
            };
            for c in 0..2 {
                assert!((got[c] - want[c]).abs() < 1e-14);
                assert!((half[c] - want[c]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn products_of_bernstein_forms_multiply_values() {
        let a = [1.0, -2.0, 0.5];
        let b = [[1.0], [3.0], [-1.0], [2.0]];
        let mut out = [[0.0; 1]; 6];
        multiply(&a, &b, &mut out);
        let prod = BezierCurve::new(&out);
        let av = BezierCurve::new(&a.map(|v| [v]));
        let bv = BezierCurve::new(&b);
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            assert!((prod.eval(s)[0] - av.eval(s)[0] * bv.eval(s)[0]).abs() < 1e-13);
        }
        assert_eq!(binomial(9, 4), 126.0);
    }
}
