//! The gate's quick bound ([`quick_bound_squared`](super::bounds::quick_bound_squared)) of four cubic segments at once.
//!
//! The cubic construction bounds every segment the same way, so four segments are bounded side
//! by side: every quantity of the scalar bound becomes an array of four lanes, and each step
//! is a loop over the lanes, which the compiler turns into packed arithmetic. Each lane
//! computes the very numbers of [`quick_bound_squared`](super::bounds::quick_bound_squared) in the same order (a test compares them
//! bit for bit), so the certificate is the scalar one; only the conditions under which the
//! scalar bound gives up are applied at the end, lane by lane, instead of on the way.

use super::bounds::{LengthScale, ROUNDING};
use crate::Real;

/// Four lanes of one quantity.
type Lanes<T, const L: usize> = [T; L];

/// `x` lane by lane.
#[inline(always)]
fn lanes<T: Real, const L: usize>(mut f: impl FnMut(usize) -> T) -> Lanes<T, L> {
    let mut out = [T::ZERO; L];
    for (l, o) in out.iter_mut().enumerate() {
        *o = f(l);
    }
    out
}

/// [`quick_bound_squared`](super::bounds::quick_bound_squared) of the four cubics with Bézier
/// points `b[l]` (`l` the lane), in the same order of operations.
pub(crate) fn quick_bound_squared_packed<T: Real, const L: usize>(
    b: &[[[T; 8]; 4]; L],
    scale: &LengthScale<T>,
) -> [Option<(T, T)>; L] {
    let (inv_len, inv_len2) = (scale.inv_len, scale.inv_len2);
    let eps = T::EPSILON * T::from_f64(ROUNDING);
    let (e1, e2) = (T::ONE + eps, eps + eps * eps);
    // x[j][k][l]: coordinate k of point j of lane l.
    let mut x = [[[T::ZERO; L]; 8]; 4];
    for (l, bl) in b.iter().enumerate() {
        for j in 0..4 {
            for k in 0..8 {
                x[j][k][l] = bl[j][k];
            }
        }
    }
    let dot4 = |a: &[Lanes<T, L>], c: &[Lanes<T, L>], l: usize| {
        a[0][l] * c[0][l] + a[1][l] * c[1][l] + a[2][l] * c[2][l] + a[3][l] * c[3][l]
    };
    // The primal parts: sizes and the supporting plane.
    let (mut pmax2, mut dorig2) = ([T::ZERO; L], [T::ZERO; L]);
    let mut n = [[T::ZERO; L]; 4];
    for xj in &x {
        let pp = lanes::<T, L>(|l| dot4(&xj[..4], &xj[..4], l));
        let dd = lanes::<T, L>(|l| dot4(&xj[4..], &xj[4..], l));
        pmax2 = lanes::<T, L>(|l| pmax2[l].max(pp[l]));
        dorig2 = lanes::<T, L>(|l| dorig2[l].max(dd[l]));
        for k in 0..4 {
            n[k] = lanes::<T, L>(|l| n[k][l] + xj[k][l]);
        }
    }
    let mut mdot = [T::from_f64(f64::INFINITY); L];
    for xj in &x {
        let pn = lanes::<T, L>(|l| dot4(&xj[..4], &n, l));
        mdot = lanes::<T, L>(|l| mdot[l].min(pn[l]));
    }
    let nn2 = lanes::<T, L>(|l| dot4(&n, &n, l));
    let m2 = lanes::<T, L>(|l| mdot[l] * mdot[l] / nn2[l] - T::TWO * eps * pmax2[l]);
    let tiny = T::EPSILON * T::from_f64(64.0);
    let usable = lanes::<T, L>(|l| {
        let ok = mdot[l] > T::ZERO
            && m2[l] > T::ZERO
            && pmax2[l] <= T::TWO * m2[l]
            && m2[l] > tiny * tiny * (pmax2[l] + dorig2[l])
            && m2[l] > T::MIN_POSITIVE / T::EPSILON;
        if ok { T::ONE } else { T::ZERO }
    });
    let p0 = x[0];
    let pa = lanes::<T, L>(|l| dot4(&p0[..4], &p0[..4], l));
    let ia = lanes::<T, L>(|l| T::ONE / pa[l].sqrt());
    let ip0 = lanes::<T, L>(|l| ia[l] * ia[l]);
    let (a, d) = (&p0[..4], &p0[4..]);
    let f = [
        lanes::<T, L>(|l| {
            -((a[0][l] * d[1][l] - a[1][l] * d[0][l]) + (a[3][l] * d[2][l] - a[2][l] * d[3][l]))
                * ip0[l]
        }),
        lanes::<T, L>(|l| {
            -((a[0][l] * d[2][l] - a[2][l] * d[0][l]) + (a[1][l] * d[3][l] - a[3][l] * d[1][l]))
                * ip0[l]
        }),
        lanes::<T, L>(|l| {
            -((a[0][l] * d[3][l] - a[3][l] * d[0][l]) + (a[2][l] * d[1][l] - a[1][l] * d[2][l]))
                * ip0[l]
        }),
    ];
    // The translated points d_i + p_i f, then the hodograph's sizes.
    let mut q = x;
    let mut dmax2 = [T::ZERO; L];
    for qj in q.iter_mut() {
        let a = [qj[0], qj[1], qj[2], qj[3]];
        qj[4] = lanes::<T, L>(|l| {
            qj[4][l] + (-a[1][l] * f[0][l] - a[2][l] * f[1][l] - a[3][l] * f[2][l])
        });
        qj[5] = lanes::<T, L>(|l| {
            qj[5][l] + (a[0][l] * f[0][l] + a[2][l] * f[2][l] - a[3][l] * f[1][l])
        });
        qj[6] = lanes::<T, L>(|l| {
            qj[6][l] + (a[0][l] * f[1][l] - a[1][l] * f[2][l] + a[3][l] * f[0][l])
        });
        qj[7] = lanes::<T, L>(|l| {
            qj[7][l] + (a[0][l] * f[2][l] + a[1][l] * f[1][l] - a[2][l] * f[0][l])
        });
        let dd = lanes::<T, L>(|l| dot4(&qj[4..], &qj[4..], l));
        dmax2 = lanes::<T, L>(|l| dmax2[l].max(dd[l]));
    }
    let (mut hp2, mut hd2) = ([T::ZERO; L], [T::ZERO; L]);
    for j in 0..3 {
        let h: [Lanes<T, L>; 8] =
            core::array::from_fn(|k| lanes::<T, L>(|l| q[j + 1][k][l] - q[j][k][l]));
        let (hp, hd) = (
            lanes::<T, L>(|l| dot4(&h[..4], &h[..4], l)),
            lanes::<T, L>(|l| dot4(&h[4..], &h[4..], l)),
        );
        hp2 = lanes::<T, L>(|l| hp2[l].max(hp[l]));
        hd2 = lanes::<T, L>(|l| hd2[l].max(hd[l]));
    }
    let sq3 =
        |v: &[Lanes<T, L>; 3], l: usize| v[0][l] * v[0][l] + v[1][l] * v[1][l] + v[2][l] * v[2][l];
    let slack_d2 = lanes::<T, L>(|l| T::TWO * (dorig2[l] + pmax2[l] * sq3(&f, l)));
    let degree2 = T::from_f64(9.0);
    let hp_sq = lanes::<T, L>(|l| degree2 * (e1 * hp2[l] + e2 * pmax2[l]));
    let hd_sq = lanes::<T, L>(|l| degree2 * (e1 * hd2[l] + e2 * slack_d2[l]));
    let dm_sq = lanes::<T, L>(|l| e1 * dmax2[l] + e2 * slack_d2[l]);
    let k = lanes::<T, L>(|l| T::ONE + T::TWO * pmax2[l] / m2[l]);
    let wn2 = lanes::<T, L>(|l| hp_sq[l] * pmax2[l]);
    let vn2 = lanes::<T, L>(|l| {
        T::TWO * (hp_sq[l] * dm_sq[l] * k[l] * k[l] + hd_sq[l] * pmax2[l]) * inv_len2
    });
    let grow = T::ONE + T::from_f64(128.0) * T::EPSILON;
    let speed2 = lanes::<T, L>(|l| T::from_f64(4.0) * (wn2[l] + vn2[l]) / (m2[l] * m2[l]) * grow);
    // The chord, as in the scalar bound.
    let p4 = q[3];
    let pb = lanes::<T, L>(|l| dot4(&p4[..4], &p4[..4], l));
    let ib = lanes::<T, L>(|l| T::ONE / pb[l].sqrt());
    let ib = lanes::<T, L>(|l| {
        if dot4(&p0[..4], &p4[..4], l) < T::ZERO {
            -ib[l]
        } else {
            ib[l]
        }
    });
    let mut dq = [T::ZERO; L];
    for kk in 0..4 {
        let dk = lanes::<T, L>(|l| p0[kk][l] * ia[l] - p4[kk][l] * ib[l]);
        dq = lanes::<T, L>(|l| dq[l] + dk[l] * dk[l]);
    }
    // translation_part(p4, 2 / pb), term by term.
    let t = lanes::<T, L>(|l| T::TWO / pb[l]);
    let c = &p4;
    let tb = [
        lanes::<T, L>(|l| {
            t[l] * ((c[1][l] * c[4][l] - c[0][l] * c[5][l])
                + (c[2][l] * c[7][l] - c[3][l] * c[6][l]))
        }),
        lanes::<T, L>(|l| {
            t[l] * ((c[2][l] * c[4][l] - c[0][l] * c[6][l])
                + (c[3][l] * c[5][l] - c[1][l] * c[7][l]))
        }),
        lanes::<T, L>(|l| {
            t[l] * ((c[3][l] * c[4][l] - c[0][l] * c[7][l])
                + (c[1][l] * c[6][l] - c[2][l] * c[5][l]))
        }),
    ];
    let c2 = lanes::<T, L>(|l| T::from_f64(4.0) * dq[l] + sq3(&tb, l) * inv_len2);
    let abs_sum = |v: &[Lanes<T, L>], l: usize| v.iter().fold(T::ZERO, |s, v| s + v[l].abs());
    let shift = lanes::<T, L>(|l| {
        abs_sum(&x[0][4..], l) * ia[l] + abs_sum(&x[3][4..], l) * ib[l].abs() + abs_sum(&f, l)
    });
    let size = lanes::<T, L>(|l| (abs_sum(&tb, l) + T::from_f64(4.0) * shift[l]) * inv_len);
    let allowance = lanes::<T, L>(|l| T::from_f64(16.0) * T::EPSILON * (T::ONE + size[l]));
    let chord2 = lanes::<T, L>(|l| c2[l] - allowance[l] * (T::ONE + c2[l]));
    core::array::from_fn(|l| {
        (usable[l] == T::ONE && speed2[l].is_finite() && chord2[l].is_finite())
            .then_some((speed2[l], chord2[l]))
    })
}

#[cfg(test)]
mod tests {
    use super::super::bounds::quick_bound_squared;
    use super::*;

    /// A small deterministic generator of test numbers.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    /// Compares the lanes with the scalar bound; returns how many lanes gave a bound.
    fn check<T: Real + core::fmt::Debug, const L: usize>(
        rng: &mut Lcg,
        spread: f64,
        far: f64,
    ) -> usize {
        let scale = LengthScale::new(T::from_f64(0.7));
        let b: [[[T; 8]; 4]; L] = core::array::from_fn(|_| {
            let base: [f64; 8] =
                core::array::from_fn(|k| if k < 4 { rng.next() } else { far * rng.next() });
            core::array::from_fn(|_| {
                core::array::from_fn(|k| T::from_f64(base[k] + spread * rng.next()))
            })
        });
        let packed = quick_bound_squared_packed(&b, &scale);
        for (l, bl) in b.iter().enumerate() {
            let scalar = quick_bound_squared(bl, &scale);
            let same = match (scalar, packed[l]) {
                (None, None) => true,
                (Some((s, c)), Some((ps, pc))) => {
                    s.to_f64().to_bits() == ps.to_f64().to_bits()
                        && c.to_f64().to_bits() == pc.to_f64().to_bits()
                }
                _ => false,
            };
            assert!(same, "lane {l}: {scalar:?} vs {:?}", packed[l]);
        }
        packed.iter().filter(|p| p.is_some()).count()
    }

    /// Every lane gives the scalar bound's numbers bit for bit, and gives up where it does
    /// (small and large spreads, near and far from the origin, f64 and f32).
    #[test]
    fn lanes_are_the_scalar_bound() {
        let mut rng = Lcg(7);
        let (mut bounded, mut lanes) = (0, 0);
        for _ in 0..500 {
            for (spread, far) in [(0.01, 1.0), (0.2, 0.1), (1.5, 3.0), (0.05, 1e3)] {
                bounded += check::<f64, 2>(&mut rng, spread, far);
                bounded += check::<f64, 4>(&mut rng, spread, far);
                bounded += check::<f32, 4>(&mut rng, spread, far);
                lanes += 10;
            }
        }
        // Both outcomes were compared.
        assert!(
            bounded > lanes / 10 && bounded < lanes,
            "{bounded} of {lanes}"
        );
    }
}
