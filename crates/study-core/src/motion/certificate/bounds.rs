//! The bounds of the certificate on one subinterval of a piece (see the module documentation
//! of [`super`]): the full Bernstein bound of the projected body twist, the gate's quick bound,
//! point values, and the chord the speed is measured against.

use super::*;

/// `C(3, j)`.
pub(super) const BINOM3: [f64; 4] = [1.0, 3.0, 3.0, 1.0];
/// `C(7, k)`.
pub(super) const BINOM7: [f64; 8] = [1.0, 7.0, 21.0, 35.0, 35.0, 21.0, 7.0, 1.0];
/// `C(8, k)`.
pub(super) const BINOM8: [f64; 9] = [1.0, 8.0, 28.0, 56.0, 70.0, 56.0, 28.0, 8.0, 1.0];

/// The rounding allowance, in units of `ε` times the size of the products a coefficient is
/// made of (a few tens of roundings per coefficient, doubled).
pub(super) const ROUNDING: f64 = 128.0;

/// The inverse and squared inverse of the length scale `L` of the speed
/// `sqrt(|ω|² + |v|² / L²)`, formed once for a motion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LengthScale<T> {
    pub(crate) inv_len: T,
    pub(crate) inv_len2: T,
}

impl<T: Real> LengthScale<T> {
    /// `length` if it is positive and finite, otherwise 1.
    pub(crate) fn new(length: T) -> Self {
        let len = if length > T::ZERO && length.is_finite() {
            length
        } else {
            T::ONE
        };
        Self {
            inv_len: T::ONE / len,
            inv_len2: T::ONE / (len * len),
        }
    }
}

/// Upper bounds over one subinterval.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds<T> {
    /// Of the speed `sqrt(|ω|² + |v|²/L²)` in the piece's parameter `s ∈ [0, 1]`.
    pub(crate) speed: T,
    /// Of the skew `|d|² / |p|²` of the piece's point (zero unless asked for).
    pub(crate) skew: T,
}

/// The Bézier points of the piece `b` (over `s ∈ [0, 1]`) restricted to `[s0, s1]`, by
/// blossoming: `q_k = blossom(s0^{4-k}, s1^k)`.
pub(crate) fn restrict<T: Real>(b: &[[T; 8]; 5], s0: T, s1: T) -> [[T; 8]; 5] {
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

/// The point `c(s)` and derivative `dc/ds` of the quartic with Bézier points `b` (de Casteljau).
pub(crate) fn eval<T: Real>(b: &[[T; 8]; 5], s: T) -> ([T; 8], [T; 8]) {
    let mut p = *b;
    for level in 0..3 {
        for i in 0..4 - level {
            for c in 0..8 {
                p[i][c] = p[i][c] + s * (p[i + 1][c] - p[i][c]);
            }
        }
    }
    let four = T::from_f64(4.0);
    let mut c = [T::ZERO; 8];
    let mut dc = [T::ZERO; 8];
    for k in 0..8 {
        c[k] = p[0][k] + s * (p[1][k] - p[0][k]);
        dc[k] = four * (p[1][k] - p[0][k]);
    }
    (c, dc)
}

pub(super) fn sq3<T: Real>(v: [T; 3]) -> T {
    v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
}

pub(super) fn dot4<T: Real>(a: &[T], b: &[T]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// `vec(a b̄)` for quaternions `a`, `b` (Hamilton product with the conjugate).
#[inline(always)]
pub(super) fn vec_mul_conj<T: Real>(a: &[T], b: &[T]) -> [T; 3] {
    [
        (a[1] * b[0] - a[0] * b[1]) + (a[3] * b[2] - a[2] * b[3]),
        (a[2] * b[0] - a[0] * b[2]) + (a[1] * b[3] - a[3] * b[1]),
        (a[3] * b[0] - a[0] * b[3]) + (a[2] * b[1] - a[1] * b[2]),
    ]
}

/// The weights of the products `P_ik = vec(q_k q̄_i)`, `i < k`, in the coefficients
/// `i + k - 1` and `i + k` of `N` (degree 7): with the hodograph weights `w_ij`
/// (`4 C(4, i) C(3, j) / C(7, i + j)`), `N_m = Σ_{i+j=m} w_ij (P_{i,j+1} - P_ij)`, and by antisymmetry
/// `P_ik` enters `N_{i+k-1}` with `w_{i,k-1} - w_{k,i-1}` and `N_{i+k}` with
/// `w_{k,i} - w_{i,k}` (terms with `j` outside `0..4` absent).
pub(super) fn pair_weights<T: Real>() -> ([[T; 5]; 5], [[T; 5]; 5]) {
    let w = |i: usize, j: usize| {
        if j < 4 {
            4.0 * BINOM4[i] * BINOM3[j] / BINOM7[i + j]
        } else {
            0.0
        }
    };
    let lo = core::array::from_fn(|i| {
        core::array::from_fn(|k| {
            if i < k {
                T::from_f64(w(i, k - 1) - if i >= 1 { w(k, i - 1) } else { 0.0 })
            } else {
                T::ZERO
            }
        })
    });
    let hi = core::array::from_fn(|i| {
        core::array::from_fn(|k| {
            if i < k {
                T::from_f64(w(k, i) - w(i, k))
            } else {
                T::ZERO
            }
        })
    });
    (lo, hi)
}

/// The Bernstein weights `C(4, i) C(4, j) / C(8, i + j)` of products of two quartics.
pub(super) fn product_weights<T: Real>() -> [[T; 5]; 5] {
    core::array::from_fn(|i| {
        core::array::from_fn(|j| T::from_f64(BINOM4[i] * BINOM4[j] / BINOM8[i + j]))
    })
}

/// The bounds over the subinterval with Bézier points `q` and width `w` (in `s`); `None` if
/// `|p|` cannot be bounded away from 0 there (then the curve may come close to `G^u`).
pub(crate) fn bound<T: Real>(
    q: &[[T; 8]; 5],
    w: T,
    inv_len: T,
    want_skew: bool,
) -> Option<Bounds<T>> {
    let eps = T::EPSILON * T::from_f64(ROUNDING);
    // Sizes of the primal and dual parts, and the supporting plane of the primal parts.
    let (mut pp2, mut dd2) = (T::ZERO, T::ZERO);
    let mut n = [T::ZERO; 4];
    for qi in q {
        pp2 = pp2.max(dot4(&qi[..4], &qi[..4]));
        dd2 = dd2.max(dot4(&qi[4..], &qi[4..]));
        for k in 0..4 {
            n[k] += qi[k];
        }
    }
    let (pp, dd) = (pp2.sqrt(), dd2.sqrt());
    let nn = dot4(&n, &n).sqrt();
    if !(pp2.is_finite() && dd2.is_finite() && nn > T::ZERO && nn.is_finite()) {
        return None;
    }
    let m = q.iter().fold(T::from_f64(f64::INFINITY), |m, qi| {
        m.min(dot4(&qi[..4], &n))
    }) / nn;
    // |p(u)|² ≥ m² on the convex hull; less the rounding of m.
    let g_lo = if m > T::ZERO { m * m } else { T::ZERO } - eps * pp2;
    let tiny = T::EPSILON * T::from_f64(64.0);
    if !(g_lo > tiny * tiny * (pp2 + dd2) && g_lo > T::MIN_POSITIVE / T::EPSILON) {
        return None;
    }
    // μ0 from the middle control point, and Δ ≥ |μ - μ0| from the Bernstein coefficients
    // of p·(d - μ0 p) = h - μ0 g (degree 8).
    let mu0 = dot4(&q[2][..4], &q[2][4..]) / dot4(&q[2][..4], &q[2][..4]);
    let mu0 = if mu0.is_finite() { mu0 } else { T::ZERO };
    let dhat: [[T; 4]; 5] =
        core::array::from_fn(|i| core::array::from_fn(|k| q[i][4 + k] - mu0 * q[i][k]));
    let pw = product_weights::<T>();
    let mut hh = [T::ZERO; 9];
    for i in 0..5 {
        for j in 0..5 {
            hh[i + j] += pw[i][j] * dot4(&q[i][..4], &dhat[j]);
        }
    }
    let dev = hh.iter().fold(T::ZERO, |m, v| m.max(v.abs()));
    let delta = (dev + eps * (pp * dd + mu0.abs() * pp2)) / g_lo;
    // N = vec(ċ c̄) in u (degree 7): 4 Σ B_j^3 B_i^4 (q_{j+1} - q_j) q̄_i. With the vector
    // parts P_ik of q_k q̄_i (antisymmetric in (i, k), 0 for i = k) each of the ten products
    // enters two coefficients (`pair_weights`).
    let (lo, hi) = pair_weights::<T>();
    let mut nv = [[T::ZERO; 6]; 8];
    for i in 0..5 {
        for k in i + 1..5 {
            let (a, b) = (&q[k], &q[i]);
            let vp = vec_mul_conj(&a[..4], &b[..4]);
            let x = vec_mul_conj(&a[..4], &b[4..]);
            let y = vec_mul_conj(&a[4..], &b[..4]);
            let v = [vp[0], vp[1], vp[2], x[0] + y[0], x[1] + y[1], x[2] + y[2]];
            let (wl, wh) = (lo[i][k], hi[i][k]);
            for c in 0..6 {
                nv[i + k - 1][c] += wl * v[c];
                nv[i + k][c] += wh * v[c];
            }
        }
    }
    let (mut v2, mut wp2) = (T::ZERO, T::ZERO);
    let mu2 = mu0 + mu0;
    for c in &nv {
        let np = [c[0], c[1], c[2]];
        let nd = [
            (c[3] - mu2 * c[0]) * inv_len,
            (c[4] - mu2 * c[1]) * inv_len,
            (c[5] - mu2 * c[2]) * inv_len,
        ];
        let a = sq3(np);
        wp2 = wp2.max(a);
        v2 = v2.max(a + sq3(nd));
    }
    let err = eps * (pp2 + (pp * dd + mu2.abs() * pp2) * inv_len);
    let wp = wp2.sqrt() + eps * pp2;
    let grow = T::ONE + T::from_f64(16.0) * T::EPSILON;
    let speed = T::TWO * (v2.sqrt() + err + T::TWO * delta * wp * inv_len) / (g_lo * w) * grow;
    let skew = if want_skew {
        // |d|² in Bernstein form of degree 8.
        let mut e = [T::ZERO; 9];
        for i in 0..5 {
            for j in 0..5 {
                e[i + j] += pw[i][j] * dot4(&q[i][4..], &q[j][4..]);
            }
        }
        let emax = e.iter().fold(T::ZERO, |m, v| m.max(*v));
        (emax + eps * dd2) / g_lo * grow
    } else {
        T::ZERO
    };
    if speed.is_finite() && skew.is_finite() {
        Some(Bounds { speed, skew })
    } else {
        None
    }
}

/// A cheaper, coarser bound of the **squared** speed over the whole piece with Bézier points
/// `b` (in `s`), for the gate's first look; `None` if it cannot be formed, or where `|p|`
/// varies much along the piece (the weights of a QB-curve make the norms below count the
/// radial part of `ṗ` too: [`bound`] is the one for those).
///
/// First the fixed frame is moved so that the moving origin at `s = 0` lies at its origin,
/// `c ↦ c (1 + f e)` with `f = -vec(p̄_0 d_0) / |p_0|²` (a translation: the body twist and `μ`
/// do not change, eqs. (9)–(11)), which keeps the dual parts as small as the piece's own
/// displacement. Then with the hodograph `ċ = Σ B_j^3 4 (b_{j+1} - b_j)` and the norms of
/// quaternion products: `|vec(ṗ p̄)| ≤ H_p P`, `|vec(ṗ d̄ + ḋ p̄)| ≤ H_p D + H_d P`, and
/// `|μ| ≤ P D / m²`, where `H_p, H_d` bound the hodograph's parts, `P, D` the points' parts
/// (convex hulls) and `m ≤ |p|` is the supporting plane of [`bound`]:
/// `speed² ≤ 4 ((H_p P)² + 2 ((H_p D (1 + 2 P² / m²))² + (H_d P)²) / L²) / m⁴`. Written
/// with squares only (the rounding allowances through `(x + y)² ≤ (1 + ε) x² + (1 + 1/ε) y²`),
/// so that it costs no square root.
///
/// It also gives a lower bound of the squared chord between the piece's end poses (that of
/// [`chord_squared_at_least`], from the translated points, where the first position is 0),
/// so that the gate's common case reads the points once.
///
/// Any degree `N - 1` (`N` Bézier points): the quartic pieces of every construction (`N = 5`)
/// and the cubic of a whole cubic segment (`N = 4`, no elevation needed); the hodograph's
/// factor is the degree.
pub(crate) fn quick_bound_squared<T: Real, const N: usize>(
    b: &[[T; 8]; N],
    scale: &LengthScale<T>,
) -> Option<(T, T)> {
    let (inv_len, inv_len2) = (scale.inv_len, scale.inv_len2);
    let eps = T::EPSILON * T::from_f64(ROUNDING);
    let (e1, e2) = (T::ONE + eps, eps + eps * eps);
    let last = N - 1;
    // The primal parts (a translation leaves them alone): sizes and the supporting plane.
    let (mut pmax2, mut dorig2) = (T::ZERO, T::ZERO);
    let mut n = [T::ZERO; 4];
    for bi in b {
        pmax2 = pmax2.max(dot4(&bi[..4], &bi[..4]));
        dorig2 = dorig2.max(dot4(&bi[4..], &bi[4..]));
        for k in 0..4 {
            n[k] += bi[k];
        }
    }
    let mdot = b.iter().fold(T::from_f64(f64::INFINITY), |m, bi| {
        m.min(dot4(&bi[..4], &n))
    });
    let nn2 = dot4(&n, &n);
    // m = mdot / |n|, less its rounding eps |p|: m² ≥ mdot² / |n|² - 2 eps P².
    let m2 = mdot * mdot / nn2 - T::TWO * eps * pmax2;
    let tiny = T::EPSILON * T::from_f64(64.0);
    if !(mdot > T::ZERO
        && m2 > T::ZERO
        && pmax2 <= T::TWO * m2
        && m2 > tiny * tiny * (pmax2 + dorig2)
        && m2 > T::MIN_POSITIVE / T::EPSILON)
    {
        return None;
    }
    let p0 = &b[0];
    let pa = dot4(&p0[..4], &p0[..4]);
    // Any f is a translation (the bound below allows for the rounding of applying it), so
    // `1/|p_0|²` need not be exact: it is `ia²`, with `ia = 1/|p_0|` of the chord.
    let ia = T::ONE / pa.sqrt();
    let ip0 = ia * ia;
    // f = -vec(p̄_0 d_0) / |p_0|² (Hamilton product with the conjugate of p_0 first).
    let (a, d) = (&p0[..4], &p0[4..]);
    let f = [
        -((a[0] * d[1] - a[1] * d[0]) + (a[3] * d[2] - a[2] * d[3])) * ip0,
        -((a[0] * d[2] - a[2] * d[0]) + (a[1] * d[3] - a[3] * d[1])) * ip0,
        -((a[0] * d[3] - a[3] * d[0]) + (a[2] * d[1] - a[1] * d[2])) * ip0,
    ];
    // The translated points d_i + p_i f (f a pure quaternion), then the hodograph's sizes.
    let mut q = *b;
    let mut dmax2 = T::ZERO;
    for qi in q.iter_mut() {
        let a = [qi[0], qi[1], qi[2], qi[3]];
        qi[4] += -a[1] * f[0] - a[2] * f[1] - a[3] * f[2];
        qi[5] += a[0] * f[0] + a[2] * f[2] - a[3] * f[1];
        qi[6] += a[0] * f[1] - a[1] * f[2] + a[3] * f[0];
        qi[7] += a[0] * f[2] + a[1] * f[1] - a[2] * f[0];
        dmax2 = dmax2.max(dot4(&qi[4..], &qi[4..]));
    }
    let (mut hp2, mut hd2) = (T::ZERO, T::ZERO);
    for j in 0..last {
        let h: [T; 8] = core::array::from_fn(|k| q[j + 1][k] - q[j][k]);
        hp2 = hp2.max(dot4(&h[..4], &h[..4]));
        hd2 = hd2.max(dot4(&h[4..], &h[4..]));
    }
    // Rounding of the translation and of the differences: eps (|d| + |p| |f|) on dual
    // parts, eps |p| on primal ones, squared.
    let slack_d2 = T::TWO * (dorig2 + pmax2 * sq3(f));
    let degree2 = T::from_f64((last * last) as f64);
    let hp_sq = degree2 * (e1 * hp2 + e2 * pmax2);
    let hd_sq = degree2 * (e1 * hd2 + e2 * slack_d2);
    let dm_sq = e1 * dmax2 + e2 * slack_d2;
    let k = T::ONE + T::TWO * pmax2 / m2;
    let wn2 = hp_sq * pmax2;
    let vn2 = T::TWO * (hp_sq * dm_sq * k * k + hd_sq * pmax2) * inv_len2;
    let grow = T::ONE + T::from_f64(128.0) * T::EPSILON;
    let speed2 = T::from_f64(4.0) * (wn2 + vn2) / (m2 * m2) * grow;
    // The chord: the rotation as in `chord_squared_at_least`, the translation of the last
    // point (the first is at the origin now: vec(μ_0 p_0 p̄_0) = 0, its rounding is in the
    // allowance).
    let p4 = &q[last];
    let pb = dot4(&p4[..4], &p4[..4]);
    let ib = T::ONE / pb.sqrt();
    let ib = if dot4(&p0[..4], &p4[..4]) < T::ZERO {
        -ib
    } else {
        ib
    };
    let mut dq = T::ZERO;
    for k in 0..4 {
        let d = p0[k] * ia - p4[k] * ib;
        dq += d * d;
    }
    let tb = translation_part(p4, T::TWO / pb);
    let c2 = T::from_f64(4.0) * dq + sq3(tb) * inv_len2;
    // Rounding: of the position (as in `chord_squared_at_least`) and of the translated
    // points (eps (|d| + |p| |f|) on their dual parts, over |p|), at both ends.
    let abs = |v: &[T]| v.iter().fold(T::ZERO, |x, v| x + v.abs());
    let shift = abs(&b[0][4..]) * ia + abs(&b[last][4..]) * ib.abs() + abs(&f);
    let size = (abs(&tb) + T::from_f64(4.0) * shift) * inv_len;
    let allowance = T::from_f64(16.0) * T::EPSILON * (T::ONE + size);
    let chord2 = c2 - allowance * (T::ONE + c2);
    (speed2.is_finite() && chord2.is_finite()).then_some((speed2, chord2))
}

/// The gate's common case on piece `q` (length scale `len`): `true` if the quick bound proves
/// the speed ratio at most `limit`, with the piece's own chord or, asked for only if that
/// does not suffice, a lower bound `lower_rate` of its data's rate floor (see
/// [`Piece::with_rate_floor`]). `false` settles nothing: then [`Piece::certify`] decides.
#[inline]
pub(crate) fn quick_accept<T: Real>(
    q: &Quartic<T, 8>,
    limit: T,
    len: T,
    lower_rate: impl FnOnce() -> T,
) -> bool {
    // Both bounds accept only with `|p(s)|² ≥ m² > (64 ε)² (P² + D²)` and `m² > MIN / ε`
    // everywhere on the piece, the ends included: the conditions of `matrix_of`, so both
    // ends have a pose.
    if !(limit > T::ZERO) {
        return false;
    }
    let b = q.bezier_points();
    let span = q.end - q.start;
    match quick_bound_squared(&b, &LengthScale::new(len)) {
        Some((speed2, chord2)) => accepts(speed2, chord2, limit, span, lower_rate),
        None => {
            // |p| varies along the piece (a QB-curve): the full bound at depth 0.
            let chord2 = chord_squared_at_least(&b[0], &b[4], len);
            let Some(full) = bound(&b, T::ONE, T::ONE / len, false) else {
                return false;
            };
            accepts(full.speed * full.speed, chord2, limit, span, lower_rate)
        }
    }
}

/// `true` if a squared speed bound `speed2` (in the piece's parameter `s ∈ [0, 1]`) is at
/// most `limit²` times the squared chord: the piece's own (`chord2`, a lower bound, at least
/// the floor of [`chord_floor`]) or, asked for only if that does not suffice, the data's rate
/// floor `lower_rate()` times the piece's `span`.
#[inline]
pub(crate) fn accepts<T: Real>(
    speed2: T,
    chord2: T,
    limit: T,
    span: T,
    lower_rate: impl FnOnce() -> T,
) -> bool {
    let allowed = limit * limit;
    let floor2 = chord_floor::<T>() * chord_floor::<T>();
    let chord2 = chord2.max(floor2);
    if speed2 <= allowed * chord2 {
        return true;
    }
    let f = lower_rate() * span;
    speed2 <= allowed * chord2.max(f * f)
}

/// The squared speed `|ω|² + |v|² / L²` (`inv_len2 = 1 / L²`) of the motion through the curve
/// point `c` with derivative `dc`, from the body twist of its projection onto `M6` (see the
/// module documentation), and the skew `|d|² / |p|²`; `None` on `G^u` or on overflow.
///
/// Three quaternion products, no square root and no pose.
#[inline]
pub(crate) fn squared_speed<T: Real>(c: &[T; 8], dc: &[T; 8], inv_len2: T) -> Option<(T, T)> {
    let a = Biquaternion::from_array(*c);
    let da = Biquaternion::from_array(*dc);
    let pp = a.primal.norm_squared();
    let dd = a.dual.norm_squared();
    if !clear_of_gu(pp, dd) {
        return None;
    }
    let y = da * a.conjugate();
    let ip = T::ONE / pp;
    let mu2 = T::TWO * a.primal.dot(a.dual) * ip;
    let (np, nd) = (y.primal.vector(), y.dual.vector());
    let v = [0, 1, 2].map(|k| nd[k] - mu2 * np[k]);
    let s2 = T::from_f64(4.0) * ip * ip * (sq3(np) + sq3(v) * inv_len2);
    if s2.is_finite() {
        Some((s2, dd * ip))
    } else {
        None
    }
}

/// A lower bound of the **square** of [`chord`] between the poses of two Study points (with
/// `|p| > 0`): the rotation angle `θ ≥ 4 sin(θ/4) = 2 |q̂_a - q̂_b|` for the unit primal parts,
/// signs aligned, and the distance of the positions of eq. (7), less an allowance `a` for
/// rounding (`(c - a)² ≥ c² - a (1 + c²)`).
pub(crate) fn chord_squared_at_least<T: Real>(a: &[T; 8], b: &[T; 8], len: T) -> T {
    let pa = dot4(&a[..4], &a[..4]);
    let pb = dot4(&b[..4], &b[..4]);
    let (ia, ib) = (T::ONE / pa.sqrt(), T::ONE / pb.sqrt());
    let dot = dot4(&a[..4], &b[..4]);
    let ib = if dot < T::ZERO { -ib } else { ib };
    let mut dq = T::ZERO;
    for k in 0..4 {
        let d = a[k] * ia - b[k] * ib;
        dq += d * d;
    }
    let (ta, tb) = (
        translation_part(a, T::TWO / pa),
        translation_part(b, T::TWO / pb),
    );
    let d = [ta[0] - tb[0], ta[1] - tb[1], ta[2] - tb[2]];
    let c2 = T::from_f64(4.0) * dq + sq3(d) / (len * len);
    let size = ta.iter().chain(tb.iter()).fold(T::ZERO, |x, v| x + v.abs()) / len;
    let allowance = T::from_f64(16.0) * T::EPSILON * (T::ONE + size);
    c2 - allowance * (T::ONE + c2)
}

/// `sqrt(θ² + (|Δp| / L)²)` between two pose matrices.
pub(crate) fn chord<T: Real>(a: &[[T; 4]; 4], b: &[[T; 4]; 4], len: T) -> T {
    // cos θ = (tr(Aᵀ B) - 1) / 2, sin θ from the skew part: θ = atan2(|skew|, cos).
    let mut tr = T::ZERO;
    let mut m = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j];
        }
        tr += m[i][i];
    }
    let s = [m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]];
    let sin2 = sq3(s).sqrt();
    let theta = sin2.atan2(tr - T::ONE);
    let d = [a[0][3] - b[0][3], a[1][3] - b[1][3], a[2][3] - b[2][3]];
    let dist = sq3(d).sqrt() / len;
    (theta * theta + dist * dist).sqrt()
}

/// The smallest chord of the definition of the speed ratio, `10³ ε`: poses closer than that
/// count as that far apart.
pub(crate) fn chord_floor<T: Real>() -> T {
    T::EPSILON * T::from_f64(1e3)
}
