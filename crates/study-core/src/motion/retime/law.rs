//! A cell's time law in Bernstein form, with the rounding allowances of its coefficients: what
//! the certificate of a cell ([`super::certify`], [`super::part`]) takes of the law. On a cell
//! the law is the quintic Hermite interpolant of its two knots ([`super::hermite`]); its
//! Bernstein coefficients (and those of `ṡ` and `s̈`) are exact functions of the knots' data
//! up to the roundings allowed for here, and its restriction to a part is de Casteljau's
//! ([`restrict`]).

use super::bounds::restrict;
use super::*;

/// The cell's quintic law in Bernstein form: its ordinates relative to `t_k` (in the cell's
/// local time `θ ∈ [0, 1]`, as [`super::Retimed::cell_bezier`] writes them) and the
/// coefficients of `ṡ` (degree 4) and `s̈` (degree 3) in `τ`, with the rounding allowances of
/// the three.
#[derive(Clone, Copy, Debug)]
pub(super) struct Law<T> {
    o: [[T; 1]; 6],
    d1: [[T; 1]; 5],
    d2: [[T; 1]; 4],
    allow: [T; 3],
}

/// The [`Law`] of the cell between `k0` and `k1`.
pub(super) fn cell_law<T: Real>(k0: &TimeKnot<T>, k1: &TimeKnot<T>) -> Law<T> {
    let h = k1.tau - k0.tau;
    let dt = k1.t - k0.t;
    let (f5, f20) = (T::from_f64(0.2), T::from_f64(0.05));
    let o = [
        T::ZERO,
        h * k0.rate * f5,
        T::TWO * h * k0.rate * f5 + h * h * k0.accel * f20,
        dt - T::TWO * h * k1.rate * f5 + h * h * k1.accel_left * f20,
        dt - h * k1.rate * f5,
        dt,
    ];
    // Each ordinate carries a few roundings of the sizes it is made of; a difference doubles
    // the allowance, the factors 5 / h and 20 / h² scale it.
    let size = o.iter().fold(T::ZERO, |m, v| m.max(v.abs())) + k0.t.abs() * T::EPSILON;
    let e = T::EPSILON * T::from_f64(64.0) * (size + h * (k0.rate + k1.rate));
    let d1: [[T; 1]; 5] = core::array::from_fn(|i| [T::from_f64(5.0) * (o[i + 1] - o[i]) / h]);
    let d2: [[T; 1]; 4] = core::array::from_fn(|i| {
        [T::from_f64(20.0) * ((o[i + 2] - o[i + 1]) - (o[i + 1] - o[i])) / (h * h)]
    });
    Law {
        o: o.map(|v| [v]),
        d1,
        d2,
        allow: [
            e,
            T::from_f64(10.0) * e / h,
            T::from_f64(80.0) * e / (h * h),
        ],
    }
}

/// The law on a part `[θ0, θ1]` in Bernstein form in the part's own local time: `s - t_k`
/// (degree 5), `ṡ` (degree 4) and `s̈` (degree 3), derivatives in `τ`.
pub(super) fn law_part<T: Real>(law: &Law<T>, th0: T, th1: T) -> ([T; 6], [T; 5], [T; 4]) {
    let mut o = law.o;
    let mut d1 = law.d1;
    let mut d2 = law.d2;
    // (The whole cell, most parts: `restrict` is the identity there, without its tests.)
    if !(th0 == T::ZERO && th1 == T::ONE) {
        restrict(&mut o, th0, th1);
        restrict(&mut d1, th0, th1);
        restrict(&mut d2, th0, th1);
    }
    (o.map(|v| v[0]), d1.map(|v| v[0]), d2.map(|v| v[0]))
}

/// The absolute rounding allowances of the law's value and of its first two derivatives.
pub(super) fn law_allowance<T: Real>(law: &Law<T>) -> [T; 3] {
    let tiny = T::EPSILON * T::from_f64(32.0);
    let m = |c: &[[T; 1]]| c.iter().fold(T::ZERO, |m, v| m.max(v[0].abs()));
    [
        law.allow[0] + tiny * m(&law.o),
        law.allow[1] + tiny * m(&law.d1),
        law.allow[2] + tiny * m(&law.d2),
    ]
}
