//! Second-order jets of eq. (7) along a piece: the pose's first and second derivatives in the
//! path parameter, which the limits are written in.

use super::*;
use crate::algebra::kernel::rotation_part;
use crate::geometry::quartic::unit_scale;

/// `(f, f', f'')` along the path.
#[derive(Clone, Copy, Debug)]
pub(super) struct Jet<T> {
    pub(super) v: T,
    pub(super) d: T,
    pub(super) e: T,
}

impl<T: Real> Jet<T> {
    #[inline(always)]
    pub(super) fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            e: self.e * o.v + T::TWO * self.d * o.d + self.v * o.e,
        }
    }
    #[inline(always)]
    pub(super) fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: self.d + o.d,
            e: self.e + o.e,
        }
    }
    #[inline(always)]
    pub(super) fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            d: self.d - o.d,
            e: self.e - o.e,
        }
    }
}

/// The path's derivatives at one point: what the limits need.
#[derive(Clone, Copy, Debug)]
pub(super) struct PathJet<T> {
    /// `ω`, `ω'`.
    pub(super) w: [T; 3],
    pub(super) dw: [T; 3],
    /// `p'`, `p''` (the path of the moving frame's origin).
    pub(super) dp: [T; 3],
    pub(super) ddp: [T; 3],
    /// The point's primal part `p` and `1 / |p|²`: its rotation `R = Q(p) / |p|²` (eq. (7)),
    /// which a body point other than the origin needs.
    pub(super) p: [T; 4],
    pub(super) iv: T,
    /// `|P|²`, the squared distance of the moving frame's origin from the fixed one: the size
    /// of the terms the velocities of body points are formed from ([`PathJet::profile_point`]).
    pub(super) reach: T,
    /// The parameter of its curve it was computed at (a node's cache of its jets and the
    /// certificate of a cell compare it: [`super::grid::NodeJets`]).
    pub(super) at: T,
}

impl<T: Real> PathJet<T> {
    /// `R x` (eq. (7), the kernel's [`rotation_part`]).
    #[inline]
    pub(super) fn rotate(&self, x: &[T; 3]) -> [T; 3] {
        rotation_part(&self.p, self.iv).map(|row| row[0] * x[0] + row[1] * x[1] + row[2] * x[2])
    }

    /// `X'`, `X''` of the body point `x`: with `y = R x`, `R' = [ω] R` and
    /// `R'' = ([ω'] + [ω]²) R`, `X' = ω × y + p'` and `X'' = ω' × y + ω × (ω × y) + p''`.
    #[inline]
    pub(super) fn point(&self, x: &[T; 3]) -> ([T; 3], [T; 3]) {
        // The origin (the default point): `p'`, `p''`.
        if x.iter().all(|v| *v == T::ZERO) {
            return (self.dp, self.ddp);
        }
        let y = self.rotate(x);
        let wy = cross(&self.w, &y);
        let (a, b) = (cross(&self.dw, &y), cross(&self.w, &wy));
        (
            [0, 1, 2].map(|i| wy[i] + self.dp[i]),
            [0, 1, 2].map(|i| (a[i] + b[i]) + self.ddp[i]),
        )
    }

    /// `X'`, `X''` of the body point `x` as the profile takes them ([`PathJet::point`]), each
    /// zero where it is below `STILL` (`2^-40`) of the size of what it is formed from, `|X|`
    /// times the rates of turn (`|X| ≤ |x| + |P|`): a point that stands still (on the axis of a
    /// motion about a fixed axis, or the centre of a motion about a fixed point) has a velocity
    /// of rounding errors only, and the profile must not take `V / |X'|` for a bound of the
    /// path's speed. (A point that does not move bounds nothing; the certificate still bounds
    /// its true quantities.)
    #[inline]
    pub(super) fn profile_point(&self, x: &[T; 3]) -> ([T; 3], [T; 3]) {
        let (mut d1, mut d2) = self.point(x);
        let still = T::from_f64(STILL * STILL);
        // (Squares: `(|x| + |P|)² ≤ 2 (|x|² + |P|²)`, `(|ω'| + |ω|²)² ≤ 2 (|ω'|² + |ω|⁴)`.)
        let size = T::TWO * (dot(x, x) + self.reach) * still;
        let ww = dot(&self.w, &self.w);
        if dot(&d1, &d1) <= size * ww {
            d1 = [T::ZERO; 3];
        }
        if dot(&d2, &d2) <= size * T::TWO * (dot(&self.dw, &self.dw) + ww * ww) {
            d2 = [T::ZERO; 3];
        }
        (d1, d2)
    }
}

/// Below this fraction of the size of its terms a body point's velocity or acceleration is
/// rounding ([`PathJet::profile_point`]).
const STILL: f64 = 1.0 / (1u64 << 40) as f64;

/// `c`, `dc/ds · is`, `d²c/ds² · is · is` of the curve of degree `m = P - 1` (a quartic or a
/// cubic) with Bézier points `b` over `s ∈ [0, 1]` (de Casteljau): with `is = 1 / span`, the
/// derivatives in the motion's parameter (`is = 1`: in `s`, exactly). The factors are applied
/// where the derivatives are made (not to a copy of them).
pub(super) fn bezier_jet<T: Real, const P: usize>(b: &[[T; 8]; P], s: T, is: T) -> [[T; 8]; 3] {
    let scaled = |[v, d, dd]: [[T; 8]; 3]| [v, d.map(|x| x * is), dd.map(|x| x * is * is)];
    let lerp = |p: &mut [[T; 8]; P], n: usize| {
        for i in 0..n {
            for c in 0..8 {
                p[i][c] = p[i][c] + s * (p[i + 1][c] - p[i][c]);
            }
        }
    };
    let m = P - 1;
    let (f1, f2) = (T::from_usize(m), T::from_usize(m * (m - 1)));
    // At an end (most nodes of a grid lie at ends of their carriers) the jet is read off the
    // end's three points: at `s = 0` the same numbers as de Casteljau's (its steps there are
    // identities), at `s = 1` without the roundings of its steps.
    let at_end = |i: [usize; 3]| -> [[T; 8]; 3] {
        let [e, n, f] = i.map(|k| &b[k]);
        [
            *e,
            core::array::from_fn(|c| f1 * (n[c] - e[c])),
            core::array::from_fn(|c| f2 * ((e[c] - n[c]) + (f[c] - n[c]))),
        ]
    };
    if s == T::ZERO {
        return scaled(at_end([0, 1, 2]));
    }
    if s == T::ONE {
        let [v, d, dd] = at_end([m, m - 1, m - 2]);
        // (The hodograph at the right end points from b_{m-1} to b_m.)
        return scaled([v, d.map(|x| -x), dd]);
    }
    let mut p = *b;
    for n in (3..P).rev() {
        lerp(&mut p, n);
    }
    // p[0..3] are the degree-2 points: c'' = m (m - 1) (p0 - 2 p1 + p2).
    let dd: [T; 8] = core::array::from_fn(|c| f2 * ((p[0][c] - p[1][c]) + (p[2][c] - p[1][c])));
    lerp(&mut p, 2);
    let d: [T; 8] = core::array::from_fn(|c| f1 * (p[1][c] - p[0][c]));
    let v: [T; 8] = core::array::from_fn(|c| p[0][c] + s * (p[1][c] - p[0][c]));
    scaled([v, d, dd])
}

/// The numerator `N = 2 (p'_0 p_v - p_0 p'_v + p_v × p'_v)` of the spatial angular velocity
/// `ω = N / |p|²` of eq. (7) in the kernel's order of the coordinates (the test below checks
/// it against `vee(R' Rᵀ)`), bilinear in `p` and `p'`.
#[inline(always)]
pub(super) fn omega_numerator<T: Real>(p: &[T], dp: &[T]) -> [T; 3] {
    let two = T::TWO;
    [
        two * ((dp[0] * p[1] - p[0] * dp[1]) + (p[2] * dp[3] - p[3] * dp[2])),
        two * ((dp[0] * p[2] - p[0] * dp[2]) + (p[3] * dp[1] - p[1] * dp[3])),
        two * ((dp[0] * p[3] - p[0] * dp[3]) + (p[1] * dp[2] - p[2] * dp[1])),
    ]
}

/// The path jet of eq. (7) along the curve with the given value and derivatives (in `t`) at
/// its parameter `at`, written into `out` (the caller's storage: not a value copied there);
/// `None` on (numerically at) `G^u`.
///
/// `ω = N / D` with `N` bilinear in `p`, `p'` ([`omega_numerator`]) and `D = |p|²`; as
/// `N(p', p') = 0`, `N' = N(p, p'')`, so `ω' = (N(p, p'') - ω D') / D` (`= vee(skew(R'' Rᵀ))`:
/// `R'' Rᵀ = [ω'] + [ω]²`).
///
/// (Not inlined: its callers then write their storage, [`super::grid::NodeJets`]'s, directly.)
#[inline(never)]
pub(super) fn path_jet_into<T: Real>(c: &[[T; 8]; 3], at: T, out: &mut Option<PathJet<T>>) {
    let a: [Jet<T>; 8] = core::array::from_fn(|i| Jet {
        v: c[0][i],
        d: c[1][i],
        e: c[2][i],
    });
    let m00 = a[0]
        .mul(a[0])
        .add(a[1].mul(a[1]))
        .add(a[2].mul(a[2]))
        .add(a[3].mul(a[3]));
    let dd = (4..8).fold(T::ZERO, |s, i| s + c[0][i] * c[0][i]);
    if !(clear_of_gu(m00.v, dd) && m00.v > T::MIN_POSITIVE / T::EPSILON) {
        *out = None;
        return;
    }
    let iv = T::ONE / m00.v;
    let s = Jet {
        v: iv,
        d: -m00.d * iv * iv,
        e: (T::TWO * m00.d * m00.d * iv - m00.e) * iv * iv,
    };
    let t = s.add(s);
    let [a0, a1, a2, a3, a4, a5, a6, a7] = a;
    let p = [
        a1.mul(a4)
            .sub(a0.mul(a5))
            .add(a2.mul(a7).sub(a3.mul(a6)))
            .mul(t),
        a2.mul(a4)
            .sub(a0.mul(a6))
            .add(a3.mul(a5).sub(a1.mul(a7)))
            .mul(t),
        a3.mul(a4)
            .sub(a0.mul(a7))
            .add(a1.mul(a6).sub(a2.mul(a5)))
            .mul(t),
    ];
    let n1 = omega_numerator(&c[0][..4], &c[1][..4]);
    let n2 = omega_numerator(&c[0][..4], &c[2][..4]);
    let w = n1.map(|v| v * iv);
    let dw: [T; 3] = core::array::from_fn(|k| (n2[k] - w[k] * m00.d) * iv);
    let jet = PathJet {
        w,
        dw,
        dp: p.map(|j| j.d),
        ddp: p.map(|j| j.e),
        p: [c[0][0], c[0][1], c[0][2], c[0][3]],
        iv,
        reach: p[0].v * p[0].v + p[1].v * p[1].v + p[2].v * p[2].v,
        at,
    };
    // (Without short cuts: the tests are independent, not a chain.)
    let mut finite = true;
    for v in [jet.w, jet.dw, jet.dp, jet.ddp] {
        finite &= v[0].is_finite() & v[1].is_finite() & v[2].is_finite();
    }
    *out = finite.then_some(jet);
}

/// The Bézier piece `q` (segment `q / 2`, its piece `q % 2`) of a motion, as Bézier points
/// over `s ∈ [0, 1]`, with its interval.
pub(super) fn piece_of<T: Real, M: MotionCurve<T> + ?Sized>(
    m: &M,
    q: usize,
) -> ([[T; 8]; 5], T, T) {
    let p = &m.segments()[q / 2].pieces[q % 2];
    (p.bezier_points(), p.start, p.end)
}

/// The polynomial curve that Bézier piece `q` of a motion lies on, on which a retiming
/// evaluates its jets and whose numerators of eq. (7) the certificate bounds
/// ([`super::bounds`]): the whole segment for the cubic construction (its two pieces are the
/// halves of one cubic, [`Segment::set_cubic`]), else the piece itself. The numerators are
/// then computed once a carrier, not once a piece.
///
/// [`Segment::set_cubic`]: crate::Segment
pub(super) struct Carrier<T> {
    /// Equal for the pieces of one carrier: the index of its first piece.
    pub(super) key: usize,
    /// Its Bézier points over `s ∈ [0, 1]` (a cubic's four, and a fifth of zeros).
    pub(super) b: [[T; 8]; 5],
    /// Whether it is a cubic (else a quartic).
    pub(super) cubic: bool,
    /// The start of its interval in the motion's parameter, and its length.
    pub(super) a: T,
    pub(super) span: T,
}

impl<T: Real> Carrier<T> {
    /// The path jet at the carrier's own parameter `s` (derivatives in `t`).
    ///
    /// (Not inlined: the certificate asks for it rarely, [`Carrier::jet_into`] is inlined.)
    #[inline(never)]
    pub(super) fn jet(&self, s: T) -> Option<PathJet<T>> {
        let mut jet = None;
        self.jet_into(s, &mut jet);
        jet
    }

    /// [`Carrier::jet`] written into `out` ([`path_jet_into`]).
    #[inline(always)]
    pub(super) fn jet_into(&self, s: T, out: &mut Option<PathJet<T>>) {
        let is = T::ONE / self.span;
        // (A cubic's points read in place, not copied.)
        let c = match self.b.first_chunk::<4>() {
            Some(cubic) if self.cubic => bezier_jet(cubic, s, is),
            _ => bezier_jet(&self.b, s, is),
        };
        path_jet_into(&c, s, out);
    }

    /// The carrier's own parameter at the motion's parameter `t`.
    pub(super) fn local(&self, t: T) -> T {
        (t - self.a) / self.span
    }
}

/// The [`Carrier::key`] of Bézier piece `q` of a motion.
pub(super) fn carrier_key<T: Real, M: MotionCurve<T> + ?Sized>(m: &M, q: usize) -> usize {
    if m.segments()[q / 2].method() == crate::Method::Cubic {
        q - q % 2
    } else {
        q
    }
}

/// The [`Carrier`] of Bézier piece `q` of a motion.
pub(super) fn carrier_of<T: Real, M: MotionCurve<T> + ?Sized>(m: &M, q: usize) -> Carrier<T> {
    let seg = &m.segments()[q / 2];
    let key = carrier_key(m, q);
    if seg.method() == crate::Method::Cubic {
        let cubic: [[T; 8]; 4] = core::array::from_fn(|i| seg.control_points[i]);
        // (Scaled as the pieces are: homogeneous points, kept away from overflow.)
        let scale = unit_scale(&cubic);
        let b = core::array::from_fn(|i| {
            if i < 4 {
                cubic[i].map(|v| v * scale)
            } else {
                [T::ZERO; 8]
            }
        });
        let [a, _, e] = seg.knots;
        Carrier {
            key,
            b,
            cubic: true,
            a,
            span: e - a,
        }
    } else {
        let (b, a, e) = piece_of(m, q);
        Carrier {
            key: q,
            b,
            cubic: false,
            a,
            span: e - a,
        }
    }
}

/// The interval of the Bézier piece `q` of a motion (without its points).
pub(super) fn piece_interval<T: Real, M: MotionCurve<T> + ?Sized>(m: &M, q: usize) -> (T, T) {
    let p = &m.segments()[q / 2].pieces[q % 2];
    (p.start, p.end)
}

/// The path jet of piece `q` at its local parameter `s` (derivatives in `t`).
pub(super) fn jet_at<T: Real>(b: &[[T; 8]; 5], span: T, s: T) -> Option<PathJet<T>> {
    let mut jet = None;
    path_jet_into(&bezier_jet(b, s, T::ONE / span), s, &mut jet);
    jet
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The jet at an end of a piece (read off its end points) is the limit of the jets inside
    /// (de Casteljau), for a quartic and a cubic, at both ends.
    #[test]
    fn the_jet_at_an_end_is_the_limit_of_the_jets_inside() {
        let quartic = super::super::bounds::PIECE;
        let cubic: [[f64; 8]; 4] = core::array::from_fn(|i| quartic[i]);
        let check = |end: [[f64; 8]; 3], near: [[f64; 8]; 3]| {
            for (a, b) in end.iter().flatten().zip(near.iter().flatten()) {
                assert!((a - b).abs() < 1e-7 * (1.0 + b.abs()), "{end:?} {near:?}");
            }
        };
        for (s, inside) in [(0.0, 1e-9), (1.0, 1.0 - 1e-9)] {
            check(
                bezier_jet(&quartic, s, 1.0),
                bezier_jet(&quartic, inside, 1.0),
            );
            check(bezier_jet(&cubic, s, 1.0), bezier_jet(&cubic, inside, 1.0));
        }
    }

    /// `ω` and `ω'` from the quaternion (`N / D`, `(N(p, p'') - ω D') / D`) are `vee(R' Rᵀ)`
    /// and the derivative of `ω`, and a body point's `X'`, `X''` (from `R x` and the cross
    /// products) those of `R x + p`: against central differences of eq. (7) itself, within
    /// `1e-7` (a flipped sign or a missing term is off by the size of the term).
    #[test]
    fn angular_velocity_and_body_points_are_those_of_the_rotation() {
        let (b, span) = (super::super::bounds::PIECE, 0.7);
        // R and p of eq. (7) at the piece's own parameter s.
        let pose = |s: f64| {
            let [c, _, _] = bezier_jet(&b, s, 1.0);
            let (p0, p1, p2, p3) = (c[0], c[1], c[2], c[3]);
            let d = p0 * p0 + p1 * p1 + p2 * p2 + p3 * p3;
            let r = [
                [
                    p0 * p0 + p1 * p1 - p2 * p2 - p3 * p3,
                    2.0 * (p1 * p2 + p0 * p3),
                    2.0 * (p3 * p1 - p0 * p2),
                ],
                [
                    2.0 * (p1 * p2 - p0 * p3),
                    p0 * p0 - p1 * p1 + p2 * p2 - p3 * p3,
                    2.0 * (p2 * p3 + p0 * p1),
                ],
                [
                    2.0 * (p3 * p1 + p0 * p2),
                    2.0 * (p2 * p3 - p0 * p1),
                    p0 * p0 - p1 * p1 - p2 * p2 + p3 * p3,
                ],
            ]
            .map(|row| row.map(|v| v / d));
            let j = jet_at(&b, span, s).unwrap();
            (r, j)
        };
        let x = [0.3, -0.8, 0.5];
        let body = |s: f64| {
            let (r, _) = pose(s);
            let [c, _, _] = bezier_jet(&b, s, 1.0);
            // The translation of eq. (7): 2 (the kernel's T) / D.
            let (p, dd) = (&c[..4], &c[4..]);
            let d = p.iter().map(|v| v * v).sum::<f64>();
            let t = [
                (p[1] * dd[0] - p[0] * dd[1]) + (p[2] * dd[3] - p[3] * dd[2]),
                (p[2] * dd[0] - p[0] * dd[2]) + (p[3] * dd[1] - p[1] * dd[3]),
                (p[3] * dd[0] - p[0] * dd[3]) + (p[1] * dd[2] - p[2] * dd[1]),
            ];
            [0, 1, 2].map(|i| (0..3).map(|l| r[i][l] * x[l]).sum::<f64>() + 2.0 * t[i] / d)
        };
        let h = 1e-4;
        for s in [0.1, 0.35, 0.8] {
            let (r, j) = pose(s);
            let (rm, jm) = pose(s - h);
            let (rp, jp) = pose(s + h);
            // [ω] = R' Rᵀ.
            let dr = |i: usize, l: usize| (rp[i][l] - rm[i][l]) / (2.0 * h * span);
            let x_rt = |i: usize, k: usize| (0..3).map(|l| dr(i, l) * r[k][l]).sum::<f64>();
            let w = [
                (x_rt(2, 1) - x_rt(1, 2)) / 2.0,
                (x_rt(0, 2) - x_rt(2, 0)) / 2.0,
                (x_rt(1, 0) - x_rt(0, 1)) / 2.0,
            ];
            let (xm, x0, xp) = (body(s - h), body(s), body(s + h));
            let (d1, d2) = j.point(&x);
            let (d1m, d1p) = (jm.point(&x).0, jp.point(&x).0);
            // The jet's own dp is the origin's velocity.
            assert_eq!(j.point(&[0.0; 3]), (j.dp, j.ddp));
            for k in 0..3 {
                let fd_w = (jp.w[k] - jm.w[k]) / (2.0 * h * span);
                let fd_x1 = (xp[k] - xm[k]) / (2.0 * h * span);
                let fd_x2 = (xp[k] - 2.0 * x0[k] + xm[k]) / (h * span).powi(2);
                let fd_x2b = (d1p[k] - d1m[k]) / (2.0 * h * span);
                let near = |a: f64, b: f64| (a - b).abs() < 1e-7 * (1.0 + b.abs());
                assert!(near(j.w[k], w[k]), "{:?} {w:?}", j.w);
                assert!(near(j.dw[k], fd_w), "{:?} {fd_w}", j.dw);
                assert!(near(d1[k], fd_x1), "{d1:?} {fd_x1}");
                assert!(near(d2[k], fd_x2b), "{d2:?} {fd_x2b}");
                assert!(
                    (d2[k] - fd_x2).abs() < 1e-4 * (1.0 + fd_x2.abs()),
                    "{d2:?} {fd_x2}"
                );
            }
        }
    }
}
