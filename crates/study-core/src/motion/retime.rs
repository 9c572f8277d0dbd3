//! Retiming: the same motion, run as fast as speed and acceleration limits allow, and still
//! rational.
//!
//! A motion `γ(t)` through poses fixes the path, not the speed along it. A *time law*
//! `t = s(τ)` with `ṡ = ds/dτ ≥ 0` runs the same path in the new time `τ`; when `s` is a
//! polynomial on each piece the retimed motion `γ(s(τ))` is again an exact rational motion
//! (the segment's quartic composed with a polynomial).
//!
//! # The quantities limited
//! With `'` the derivative in the motion's parameter `t` and `ω(t)` the angular velocity of
//! the body (the same length in the fixed and the moving frame), a body point `x` moving on
//! `X(t) = R(t) x + p(t)`, and `u = ṡ²`, `σ = s̈`, the chain rule gives in `τ`
//!
//! - angular speed `|ω| ṡ`, angular acceleration `|ω' u + ω σ|` (`ω̇` of the retimed motion:
//!   `d/dτ (ω(s) ṡ)`),
//! - speed of `x`: `|X'| ṡ`, acceleration of `x`: `|X'' u + X' σ|`.
//!
//! The derivatives come from `c`, `c'`, `c''` of the segment's Bézier piece through eq. (7)
//! differentiated exactly (second-order jets of the kernel's formulas): `ω = vee(R' Rᵀ)`,
//! `ω' = vee(skew(R'' Rᵀ))` (`R'' Rᵀ = [ω'] + [ω]²`, and `[ω]²` is symmetric).
//!
//! # The time-optimal profile (phase plane)
//! On a grid of the path parameter (`cells_per_piece` cells in every Bézier piece, so that
//! every knot `t_i` is a grid node; at a joint of pieces both one-sided derivatives must
//! hold), a velocity limit bounds `u` directly (`u ≤ (V / |X'|)²`), and an acceleration limit
//! `|a u + b σ| ≤ A` admits at a given `u` the interval of `σ` where the quadratic
//! `|b|² σ² + 2 (a·b) u σ + |a|² u² - A²` is not positive; it is not empty while
//! `u |a × b| ≤ A |b|`. The set of admissible `(u, σ)` at a node is convex and contains
//! `(0, 0)`, so the admissible `u` form an interval `[0, u_max]`. `u_max` is also held to
//! where the motion need not brake harder than `σ ≥ -u / 4h` (`u` at most halves across a
//! cell): near a point where `b` is short (the body stops turning while `ω'` is large, a tool
//! point reverses) the limit alone admits a large `u` only with a braking no grid profile can
//! follow. Then the classic passes, from the end conditions (`u = 0` at rest, `u = 1` at the
//! motion's own speed), with the cell's constant `σ = (u_{k+1} - u_k) / 2h` (`du/dt = 2σ`)
//! admissible at **both** of its nodes: forward the largest `u_{k+1}`, backward the largest
//! `u_k` up to the forward value (a line through the convex admissible set of the other node:
//! probes and bisection).
//!
//! # The polynomial time law
//! Between grid nodes the profile has constant `σ`, i.e. `s` is quadratic in `τ`, and the time
//! of a cell is exactly `Δτ = 2 h / (ṡ_k + ṡ_{k+1})`. The time law is the quintic Hermite
//! interpolant of `(τ_k, t_k, ṡ_k, s̈_k)` on every cell, with `s̈_k` the harmonic mean of the
//! two cells' `σ` at the node (0 where their signs differ; admissible at the node, as every
//! value between two admissible ones): C² in `τ`, exact (quadratic) where `σ` does not change,
//! and `s(τ_k) = t_k` exactly, so the retimed motion passes through every pose at the time of
//! its knot. Where `σ` jumps (the switches of the bang-bang profile), a C² law must take the
//! jump over some time: there it leaves the admissible region (by up to about 38 % of the
//! jump in `s̈`, the overshoot of the quintic). So the law is **verified** on every cell
//! against the true limits (`samples_per_cell + 1` points, then a golden-section search for the
//! largest ratio of a quantity to its limit around every sampled local maximum within 3 % of a
//! limit, and around every pair of samples whose second differences leave room for a rise
//! above the accepted fraction between them), and where a cell
//! exceeds `1 - 2^-12` of a velocity (or an acceleration) limit, the fraction of the velocity
//! (or acceleration) limits used for the profile at its nodes (and, past a 2 % excess, at their
//! neighbours) is lowered by a little more than the excess, and the profile is computed again
//! (cells whose law did not change are not verified again). The profile is computed with
//! `1 - 2^-8` of the limits to begin with, so the verified law keeps a margin.
//!
//! **What holds**: every cell's quantities are within `1 - 2^-12` of their limits at every
//! point examined (`samples_per_cell + 1` per cell, default 17, and 16 more around each
//! sampled hump near a limit), and the law is increasing there. It is a verification on
//! points, not a certificate by bounds: a limit can be exceeded between the points examined
//! where a quantity has a feature narrower than the samples. The tests find nothing above
//! `1 + 10⁻⁹` of a limit on 4,096 points a piece (the corpus and the test motions), nor on 512
//! points a piece for the 291 random motions of `tests/retime.rs` that build (turns of up to
//! 2.5 rad between poses, random limits and resolutions) and 1,110 of another seed tried once;
//! with 8 samples a cell, one of the 291 exceeded an angular-acceleration limit by `2.8·10⁻⁴`
//! (a narrow hump between samples), hence the default of 16.
//!
//! # Cost
//! Every round evaluates the path's second-order jets at every node twice and verifies the
//! changed cells (the first round: all of them); retiming a 1,001-pose motion at the default
//! resolution takes 0.7–1 s, over a thousand times its construction (BENCHMARKS.md,
//! "Retiming"). Fewer `cells_per_piece` or `samples_per_cell` are faster; fewer cells are
//! further from time-optimal, fewer samples less safe.
//!
//! # Constant speed
//! [`reparametrize_into`] builds the same kind of law with exact node data instead of a
//! profile: `ṡ = 1 / |q'|`, `s̈ = -(q'·q'') / |q'|⁴` for the velocity `q'` of a body point
//! (arc length) or the angular velocity (angle), and the cell times by quadrature; the
//! deviation from speed 1 is measured on every cell and reported.

use crate::algebra::kernel::clear_of_gu;
use crate::geometry::bezier::multiply;
use crate::geometry::quartic::BINOM4;
use crate::{Displacement, Error, MotionCurve, Real, Result, Twist};
use core::marker::PhantomData;

/// The profile is computed with this fraction of every limit (`1 - 2^-8`).
const PROFILE_FRACTION: f64 = 1.0 - 1.0 / 256.0;
/// A cell is accepted while every quantity examined stays within this fraction of its limit
/// (`1 - 2^-12`).
const ACCEPT_FRACTION: f64 = 1.0 - 1.0 / 4096.0;
/// Cells whose sampled largest ratio exceeds this are searched for their largest ratio.
const SEARCH_FROM: f64 = 0.97;
/// Golden-section steps of that search.
const SEARCH_STEPS: usize = 14;
/// Rounds of verification and repair before the retiming gives up.
const MAX_ROUNDS: usize = 48;
/// The largest `cells_per_piece`.
pub const MAX_CELLS_PER_PIECE: usize = 4096;
/// The largest `samples_per_cell`.
pub const MAX_SAMPLES_PER_CELL: usize = 64;

/// What the retimed motion does at an end of its time range.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Boundary {
    /// At rest: `ṡ = 0`, so the twist is zero.
    #[default]
    Rest,
    /// At the motion's own speed: `ṡ = 1`, the twist of the original motion (an error if it
    /// exceeds the limits there).
    OwnSpeed,
}

/// The limits of a retiming ([`retime`], [`retime_into`]) and the resolution of its time law.
///
/// Every limit is optional; at least one must be given, and every given limit must be positive
/// and finite. The point limits apply to each of `points` (body points, coordinates in the
/// moving frame), or to the moving frame's origin when `points` is empty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RetimeLimits<'a, T> {
    /// The largest angular speed `|ω|` of the body (rad per unit of time).
    pub angular_speed: Option<T>,
    /// The largest angular acceleration `|ω̇|` of the body.
    pub angular_acceleration: Option<T>,
    /// The largest speed of each body point in `points`.
    pub speed: Option<T>,
    /// The largest acceleration of each body point in `points`.
    pub acceleration: Option<T>,
    /// The body points limited (empty: the moving frame's origin).
    pub points: &'a [[T; 3]],
    /// The start: at rest (default) or at the motion's own speed.
    pub start: Boundary,
    /// The end: at rest (default) or at the motion's own speed.
    pub end: Boundary,
    /// Grid cells (and time-law pieces) in every Bézier piece of the motion (default 32,
    /// at most [`MAX_CELLS_PER_PIECE`]): more is closer to time-optimal and slower.
    pub cells_per_piece: usize,
    /// Points examined per cell by the verification (default 16, from 2 to
    /// [`MAX_SAMPLES_PER_CELL`]).
    pub samples_per_cell: usize,
}

impl<T: Real> Default for RetimeLimits<'_, T> {
    fn default() -> Self {
        Self {
            angular_speed: None,
            angular_acceleration: None,
            speed: None,
            acceleration: None,
            points: &[],
            start: Boundary::Rest,
            end: Boundary::Rest,
            cells_per_piece: 32,
            samples_per_cell: 16,
        }
    }
}

impl<T: Real> RetimeLimits<'_, T> {
    fn validate(&self) -> Result<()> {
        let given = [
            self.angular_speed,
            self.angular_acceleration,
            self.speed,
            self.acceleration,
        ];
        if given.iter().all(Option::is_none) {
            return Err(Error::InvalidLimits {
                reason: "no limit given: give at least one of angular_speed, angular_acceleration, speed, acceleration",
            });
        }
        if given
            .iter()
            .flatten()
            .any(|v| !(v.is_finite() && *v > T::ZERO))
        {
            return Err(Error::InvalidLimits {
                reason: "every limit must be positive and finite",
            });
        }
        if self.points.iter().flatten().any(|v| !v.is_finite()) {
            return Err(Error::InvalidLimits {
                reason: "the limited body points must be finite",
            });
        }
        if self.cells_per_piece == 0 || self.cells_per_piece > MAX_CELLS_PER_PIECE {
            return Err(Error::InvalidLimits {
                reason: "cells_per_piece must be between 1 and 4096",
            });
        }
        if self.samples_per_cell < 2 || self.samples_per_cell > MAX_SAMPLES_PER_CELL {
            return Err(Error::InvalidLimits {
                reason: "samples_per_cell must be between 2 and 64",
            });
        }
        Ok(())
    }

    fn has_points(&self) -> bool {
        self.speed.is_some() || self.acceleration.is_some()
    }

    /// The limits with the fractions `k = [velocity, acceleration]` of them.
    fn scaled(&self, k: [T; 2]) -> Scaled<T> {
        let inf = T::from_f64(f64::INFINITY);
        Scaled {
            w: self.angular_speed.map_or(inf, |v| v * k[0]),
            aw: self.angular_acceleration.map_or(inf, |v| v * k[1]),
            v: self.speed.map_or(inf, |v| v * k[0]),
            a: self.acceleration.map_or(inf, |v| v * k[1]),
        }
    }
}

/// The limits at a node, scaled (`∞` where not given).
#[derive(Clone, Copy, Debug)]
struct Scaled<T> {
    w: T,
    aw: T,
    v: T,
    a: T,
}

/// One node of the time law: the time `τ_k`, the motion's parameter `t_k = s(τ_k)`, and
/// `ṡ_k`, `s̈_k`. Between nodes `k` and `k + 1` the law is the quintic Hermite interpolant of
/// these data.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned")
)]
pub struct TimeKnot<T> {
    tau: T,
    t: T,
    rate: T,
    accel: T,
    /// `s̈` as the cell ending here sees it: equal to `accel` (C²) except where the motion's
    /// own second derivatives jump (a joint of a C¹ motion, in [`reparametrize_into`]).
    accel_left: T,
    /// Working values of the retiming (not saved): `u = ṡ²` and the fraction of the limits
    /// used at the node.
    #[cfg_attr(feature = "serde", serde(skip))]
    u: T,
    /// The fractions of the velocity and acceleration limits used at the node.
    #[cfg_attr(feature = "serde", serde(skip))]
    kappa: [T; 2],
    /// The factors proposed for `kappa` by the verification of a round.
    #[cfg_attr(feature = "serde", serde(skip))]
    proposal: [T; 2],
    /// `ṡ`, `s̈` and the cell's `Δτ` of the previous round, and whether the cell starting
    /// here passed its verification then.
    #[cfg_attr(feature = "serde", serde(skip))]
    old: [T; 3],
    #[cfg_attr(feature = "serde", serde(skip))]
    passed: bool,
}

impl<T: Real> TimeKnot<T> {
    /// A zero knot to fill storage for [`retime_into`].
    #[must_use]
    pub fn placeholder() -> Self {
        Self::default()
    }
    /// The time `τ_k`.
    #[must_use]
    pub fn time(&self) -> T {
        self.tau
    }
    /// The motion's parameter `t_k = s(τ_k)`.
    #[must_use]
    pub fn parameter(&self) -> T {
        self.t
    }
    /// `ṡ(τ_k)`.
    #[must_use]
    pub fn rate(&self) -> T {
        self.rate
    }
    /// `s̈(τ_k)`.
    #[must_use]
    pub fn acceleration(&self) -> T {
        self.accel
    }
}

/// The number of [`TimeKnot`]s a retiming of `motion` writes: `cells_per_piece` for every
/// Bézier piece (two a segment), and one.
#[must_use]
pub fn time_knot_count<T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    limits: &RetimeLimits<'_, T>,
) -> usize {
    2 * motion.segments().len() * limits.cells_per_piece.max(1) + 1
}

/// The velocities and accelerations of a retimed motion at one time (in the fixed frame).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kinematics<T> {
    /// Angular velocity `ω`.
    pub angular_velocity: [T; 3],
    /// Angular acceleration `ω̇`.
    pub angular_acceleration: [T; 3],
    /// Velocity of the body point asked for.
    pub velocity: [T; 3],
    /// Acceleration of the body point asked for.
    pub acceleration: [T; 3],
}

// ---------------------------------------------------------------------------------------
// Second-order jets of eq. (7).

/// `(f, f', f'')` along the path.
#[derive(Clone, Copy, Debug)]
struct Jet<T> {
    v: T,
    d: T,
    e: T,
}

impl<T: Real> Jet<T> {
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            e: self.e * o.v + T::TWO * self.d * o.d + self.v * o.e,
        }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: self.d + o.d,
            e: self.e + o.e,
        }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            d: self.d - o.d,
            e: self.e - o.e,
        }
    }
}

/// The path's derivatives at one point: what the limits need.
#[derive(Clone, Copy, Debug)]
struct PathJet<T> {
    /// `ω`, `ω'`.
    w: [T; 3],
    dw: [T; 3],
    /// `R'`, `R''`, `p'`, `p''`.
    dr: [[T; 3]; 3],
    ddr: [[T; 3]; 3],
    dp: [T; 3],
    ddp: [T; 3],
}

impl<T: Real> PathJet<T> {
    /// `X'`, `X''` of the body point `x`.
    #[inline]
    fn point(&self, x: &[T; 3]) -> ([T; 3], [T; 3]) {
        let f = |m: &[[T; 3]; 3], o: &[T; 3]| {
            [0, 1, 2].map(|i| m[i][0] * x[0] + m[i][1] * x[1] + m[i][2] * x[2] + o[i])
        };
        (f(&self.dr, &self.dp), f(&self.ddr, &self.ddp))
    }
}

/// `c`, `dc/ds`, `d²c/ds²` of the quartic with Bézier points `b` over `s ∈ [0, 1]`.
fn bezier_jet<T: Real>(b: &[[T; 8]; 5], s: T) -> [[T; 8]; 3] {
    let lerp = |p: &mut [[T; 8]; 5], n: usize| {
        for i in 0..n {
            for c in 0..8 {
                p[i][c] = p[i][c] + s * (p[i + 1][c] - p[i][c]);
            }
        }
    };
    let mut p = *b;
    lerp(&mut p, 4);
    lerp(&mut p, 3);
    // p[0..3] are the degree-2 points: c'' = 12 (p0 - 2 p1 + p2).
    let twelve = T::from_f64(12.0);
    let dd: [T; 8] = core::array::from_fn(|c| twelve * ((p[0][c] - p[1][c]) + (p[2][c] - p[1][c])));
    lerp(&mut p, 2);
    let four = T::from_f64(4.0);
    let d: [T; 8] = core::array::from_fn(|c| four * (p[1][c] - p[0][c]));
    let v: [T; 8] = core::array::from_fn(|c| p[0][c] + s * (p[1][c] - p[0][c]));
    [v, d, dd]
}

/// The path jet of eq. (7) along the curve with the given value and derivatives (in `t`);
/// `None` on (numerically at) `G^u`.
fn path_jet<T: Real>(c: &[[T; 8]; 3]) -> Option<PathJet<T>> {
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
        return None;
    }
    let iv = T::ONE / m00.v;
    let s = Jet {
        v: iv,
        d: -m00.d * iv * iv,
        e: (T::TWO * m00.d * m00.d * iv - m00.e) * iv * iv,
    };
    let t = s.add(s);
    let [a0, a1, a2, a3, a4, a5, a6, a7] = a;
    let sq = |x: Jet<T>| x.mul(x);
    let r = [
        [
            sq(a0).add(sq(a1)).sub(sq(a2)).sub(sq(a3)).mul(s),
            a1.mul(a2).add(a0.mul(a3)).mul(t),
            a3.mul(a1).sub(a0.mul(a2)).mul(t),
        ],
        [
            a1.mul(a2).sub(a0.mul(a3)).mul(t),
            sq(a0).sub(sq(a1)).add(sq(a2)).sub(sq(a3)).mul(s),
            a2.mul(a3).add(a0.mul(a1)).mul(t),
        ],
        [
            a3.mul(a1).add(a0.mul(a2)).mul(t),
            a2.mul(a3).sub(a0.mul(a1)).mul(t),
            sq(a0).sub(sq(a1)).sub(sq(a2)).add(sq(a3)).mul(s),
        ],
    ];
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
    let rv = r.map(|row| row.map(|j| j.v));
    let dr = r.map(|row| row.map(|j| j.d));
    let ddr = r.map(|row| row.map(|j| j.e));
    // vee of the skew part of M Rᵀ.
    let vee = |m: &[[T; 3]; 3]| {
        let x = |i: usize, j: usize| m[i][0] * rv[j][0] + m[i][1] * rv[j][1] + m[i][2] * rv[j][2];
        [
            (x(2, 1) - x(1, 2)) * T::HALF,
            (x(0, 2) - x(2, 0)) * T::HALF,
            (x(1, 0) - x(0, 1)) * T::HALF,
        ]
    };
    let jet = PathJet {
        w: vee(&dr),
        dw: vee(&ddr),
        dr,
        ddr,
        dp: p.map(|j| j.d),
        ddp: p.map(|j| j.e),
    };
    let finite = jet
        .dr
        .iter()
        .chain(jet.ddr.iter())
        .flatten()
        .chain(jet.dp.iter())
        .chain(jet.ddp.iter())
        .all(|v| v.is_finite());
    finite.then_some(jet)
}

/// The Bézier piece `q` (segment `q / 2`, its piece `q % 2`) of a motion, as Bézier points
/// over `s ∈ [0, 1]`, with its interval.
fn piece_of<T: Real, M: MotionCurve<T> + ?Sized>(m: &M, q: usize) -> ([[T; 8]; 5], T, T) {
    let p = &m.segments()[q / 2].pieces[q % 2];
    (p.bezier_points(), p.start, p.end)
}

/// The path jet of piece `q` at its local parameter `s` (derivatives in `t`).
fn jet_at<T: Real>(b: &[[T; 8]; 5], span: T, s: T) -> Option<PathJet<T>> {
    let [v, d, dd] = bezier_jet(b, s);
    let is = T::ONE / span;
    let d = d.map(|x| x * is);
    let dd = dd.map(|x| x * is * is);
    path_jet(&[v, d, dd])
}

// ---------------------------------------------------------------------------------------
// The admissible region at one path point.

fn dot<T: Real>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross<T: Real>(a: &[T; 3], b: &[T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `σ` with `|a u + b σ| ≤ lim`: `Some((lo, hi))` (possibly infinite), `None` if empty.
fn accel_interval<T: Real>(a: &[T; 3], b: &[T; 3], lim: T, u: T) -> Option<(T, T)> {
    let inf = T::from_f64(f64::INFINITY);
    if !lim.is_finite() {
        return Some((-inf, inf));
    }
    let bb = dot(b, b);
    if bb == T::ZERO {
        return (dot(a, a).sqrt() * u <= lim).then_some((-inf, inf));
    }
    let axb = cross(a, b);
    // disc / |b|²... written as |b|² A² - u² |a × b|² (Lagrange's identity).
    let disc = bb * lim * lim - u * u * dot(&axb, &axb);
    if !(disc >= T::ZERO) {
        return None;
    }
    let mid = -dot(a, b) * u / bb;
    let half = disc.sqrt() / bb;
    Some((mid - half, mid + half))
}

/// The single-limit bounds of `u` of one (velocity, acceleration) pair `(b, a)`.
fn pair_cap<T: Real>(a: &[T; 3], b: &[T; 3], vlim: T, alim: T) -> T {
    let inf = T::from_f64(f64::INFINITY);
    let nb = dot(b, b).sqrt();
    let mut cap = inf;
    if vlim.is_finite() && nb > T::ZERO {
        let r = vlim / nb;
        cap = cap.min(r * r);
    }
    if alim.is_finite() {
        let n = dot(&cross(a, b), &cross(a, b)).sqrt();
        if nb == T::ZERO {
            let na = dot(a, a).sqrt();
            if na > T::ZERO {
                cap = cap.min(alim / na);
            }
        } else if n > T::ZERO {
            cap = cap.min(alim * nb / n);
        }
    }
    cap
}

/// The path data at a grid node or a sample: up to two one-sided jets (at a joint of pieces
/// both sides must hold).
struct Node<'p, T> {
    sides: [Option<PathJet<T>>; 2],
    points: &'p [[T; 3]],
    use_points: bool,
}

const ORIGIN: [[f64; 3]; 1] = [[0.0; 3]];

impl<T: Real> Node<'_, T> {
    fn for_each_pair(&self, mut f: impl FnMut(&[T; 3], &[T; 3], bool) -> bool) -> bool {
        for j in self.sides.iter().flatten() {
            if !f(&j.dw, &j.w, false) {
                return false;
            }
            if self.use_points {
                if self.points.is_empty() {
                    let o = ORIGIN[0].map(T::from_f64);
                    let (d1, d2) = j.point(&o);
                    if !f(&d2, &d1, true) {
                        return false;
                    }
                }
                for x in self.points {
                    let (d1, d2) = j.point(x);
                    if !f(&d2, &d1, true) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// The interval of admissible `σ` at `u` under the limits `l`, `None` if empty (or if `u`
    /// exceeds a velocity limit).
    fn interval(&self, l: &Scaled<T>, u: T) -> Option<(T, T)> {
        let inf = T::from_f64(f64::INFINITY);
        let (mut lo, mut hi) = (-inf, inf);
        let slack = T::ONE + T::from_f64(4.0) * T::EPSILON;
        let ok = self.for_each_pair(|a, b, point| {
            let (vl, lim) = if point { (l.v, l.a) } else { (l.w, l.aw) };
            if dot(b, b) * u > vl * vl * slack {
                return false;
            }
            match accel_interval(a, b, lim, u) {
                Some((x, y)) => {
                    lo = lo.max(x);
                    hi = hi.min(y);
                    lo <= hi
                }
                None => false,
            }
        });
        (ok && lo <= hi).then_some((lo, hi))
    }

    /// The largest admissible `u` (`∞` if nothing bounds it) at which the motion need not
    /// brake harder than `σ ≥ -brake u` (with `brake = 1 / 4h` for the cells `h` at the node:
    /// `u` may fall by at most half across a cell). Without that rule a limit `|a u + b σ| ≤ A`
    /// with a short `b` (near a point where the body stops turning while `ω'` is large, or a
    /// tool point reverses) admits a large `u` only with a braking `σ ≈ -(a·b) u / |b|²` that no
    /// profile on the grid can follow; with it the profile slows down to where it can.
    fn cap(&self, l: &Scaled<T>, brake: T) -> T {
        let inf = T::from_f64(f64::INFINITY);
        let ok = |u: T| self.interval(l, u).is_some_and(|(_, hi)| hi >= -u * brake);
        let mut cap = inf;
        self.for_each_pair(|a, b, point| {
            let (vl, al) = if point { (l.v, l.a) } else { (l.w, l.aw) };
            cap = cap.min(pair_cap(a, b, vl, al));
            true
        });
        let mut hi = cap;
        if !hi.is_finite() {
            // Nothing bounds u alone; limits together still may (a joint's two sides).
            let mut u = T::ONE;
            let big = T::from_f64(if T::EPSILON.to_f64() > 1e-10 {
                1e15
            } else {
                1e60
            });
            while ok(u) {
                u *= T::from_f64(16.0);
                if u > big {
                    return inf;
                }
            }
            hi = u;
        }
        if ok(hi) {
            return hi;
        }
        let mut lo = T::ZERO;
        for _ in 0..80 {
            let mid = (lo + hi) * T::HALF;
            if !(mid > lo && mid < hi) {
                break;
            }
            if ok(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// The largest ratios of a velocity and of an acceleration of the retimed motion to
    /// their limits at `(ṡ, σ)`.
    fn ratio(&self, l: &Scaled<T>, rate: T, sigma: T) -> [T; 2] {
        let u = rate * rate;
        let mut r = [T::ZERO; 2];
        let norm = |v: [T; 3]| dot(&v, &v).sqrt();
        self.for_each_pair(|a, b, point| {
            let (vl, al) = if point { (l.v, l.a) } else { (l.w, l.aw) };
            let v = norm(*b) * rate;
            let acc = norm([0, 1, 2].map(|k| a[k] * u + b[k] * sigma));
            r[0] = r[0].max(v / vl);
            r[1] = r[1].max(acc / al);
            true
        });
        r
    }
}

// ---------------------------------------------------------------------------------------
// The quintic Hermite time law.

/// `(s, ṡ, s̈)` at `θ ∈ [0, 1]` of the cell between `k0` and `k1` (exact ends: `s(0) = t_0`,
/// `s(1) = t_1`, `ṡ = 0` where the data say so).
#[inline]
fn hermite<T: Real>(k0: &TimeKnot<T>, k1: &TimeKnot<T>, theta: T) -> [T; 3] {
    let h = k1.tau - k0.tau;
    let x = theta;
    let y = T::ONE - x;
    let c = |v: f64| T::from_f64(v);
    let (x2, y2) = (x * x, y * y);
    let (x3, y3) = (x2 * x, y2 * y);
    // Values (factored: they vanish exactly at the ends where they should).
    let h5 = x3 * (c(10.0) + x * (c(-15.0) + c(6.0) * x));
    let h0 = T::ONE - h5;
    let h1 = x * y3 * (T::ONE + c(3.0) * x);
    let h4 = -(x3 * y * (c(4.0) - c(3.0) * x));
    let h2 = T::HALF * x2 * y3;
    let h3 = T::HALF * x3 * y2;
    // First derivatives in θ.
    let d5 = c(30.0) * x2 * y2;
    let d1 = y2 * (T::ONE + c(2.0) * x - c(15.0) * x2);
    let d4 = x2 * (c(-12.0) + x * (c(28.0) - c(15.0) * x));
    let d2 = x * y2 * (T::ONE - c(2.5) * x);
    let d3 = x2 * y * (c(1.5) - c(2.5) * x);
    // Second derivatives in θ.
    let e5 = c(60.0) * x * y * (T::ONE - c(2.0) * x);
    let e1 = x * (c(-36.0) + x * (c(96.0) - c(60.0) * x));
    let e4 = x * (c(-24.0) + x * (c(84.0) - c(60.0) * x));
    let e2 = T::ONE + x * (c(-9.0) + x * (c(18.0) - c(10.0) * x));
    let e3 = x * (c(3.0) + x * (c(-12.0) + c(10.0) * x));
    let dt = k1.t - k0.t;
    let s = h0 * k0.t
        + h5 * k1.t
        + h * (h1 * k0.rate + h4 * k1.rate)
        + h * h * (h2 * k0.accel + h3 * k1.accel_left);
    let sd = d5 * dt / h + d1 * k0.rate + d4 * k1.rate + h * (d2 * k0.accel + d3 * k1.accel_left);
    let sdd =
        e5 * dt / (h * h) + (e1 * k0.rate + e4 * k1.rate) / h + e2 * k0.accel + e3 * k1.accel_left;
    [s, sd, sdd]
}

// ---------------------------------------------------------------------------------------
// The retiming.

/// The grid: node `k = q G + j` lies in piece `q` at `s = j / G`.
struct Grid<'m, T, M: ?Sized> {
    motion: &'m M,
    g: usize,
    pieces: usize,
    _t: PhantomData<T>,
}

impl<T: Real, M: MotionCurve<T> + ?Sized> Grid<'_, T, M> {
    /// The parameter of node `k`.
    fn t(&self, k: usize) -> T {
        let (q, j) = (k / self.g, k % self.g);
        if q == self.pieces {
            let (_, _, end) = piece_of(self.motion, q - 1);
            return end;
        }
        let (_, a, b) = piece_of(self.motion, q);
        if j == 0 {
            a
        } else {
            a + (b - a) * (T::from_usize(j) / T::from_usize(self.g))
        }
    }

    /// The node's path data (both sides at a joint of pieces).
    fn node<'p>(&self, k: usize, lim: &RetimeLimits<'p, T>) -> Result<Node<'p, T>> {
        let (q, j) = (k / self.g, k % self.g);
        let side = |q: usize, s: T| -> Result<PathJet<T>> {
            let (b, a, e) = piece_of(self.motion, q);
            jet_at(&b, e - a, s).ok_or(Error::CurveMeetsExceptionalSpace { segment: q / 2 })
        };
        let mut sides = [None, None];
        if q < self.pieces {
            sides[0] = Some(side(q, T::from_usize(j) / T::from_usize(self.g))?);
        }
        if j == 0 && q > 0 {
            sides[1] = Some(side(q - 1, T::ONE)?);
        }
        Ok(Node {
            sides,
            points: lim.points,
            use_points: lim.has_points(),
        })
    }

    /// The Bézier piece of cell `k`: its points and interval.
    fn cell_piece(&self, k: usize) -> (usize, [[T; 8]; 5], T, T) {
        let q = (k / self.g).min(self.pieces - 1);
        let (b, a, e) = piece_of(self.motion, q);
        (q, b, a, e)
    }
}

/// The data of the point `t` of a cell of piece `q` (Bézier points `b` over `[a, e]`): one
/// side, the cell's piece.
fn inside<'p, T: Real>(
    piece: &(usize, [[T; 8]; 5], T, T),
    t: T,
    lim: &RetimeLimits<'p, T>,
) -> Result<Node<'p, T>> {
    let (q, b, a, e) = piece;
    let j = jet_at(b, *e - *a, (t - *a) / (*e - *a))
        .ok_or(Error::CurveMeetsExceptionalSpace { segment: q / 2 })?;
    Ok(Node {
        sides: [Some(j), None],
        points: lim.points,
        use_points: lim.has_points(),
    })
}

/// Retime `motion` under `limits` into the caller's storage (no allocation): `knots` must
/// hold at least [`time_knot_count`] knots; the time law is written into its first that many
/// and returned.
///
/// See the [module documentation](self) for the method and what it verifies.
///
/// # Errors
/// [`Error::InvalidLimits`], [`Error::CapacityExceeded`], [`Error::RetimeInfeasible`] (an end
/// at the motion's own speed the limits do not allow, limits that leave the speed unbounded,
/// or no verified law within 48 rounds of repairs),
/// [`Error::CurveMeetsExceptionalSpace`].
pub fn retime_into<'k, T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    limits: &RetimeLimits<'_, T>,
    knots: &'k mut [TimeKnot<T>],
) -> Result<&'k [TimeKnot<T>]> {
    limits.validate()?;
    let pieces = 2 * motion.segments().len();
    if pieces == 0 {
        return Err(Error::TooFewPoses { got: 0, need: 2 });
    }
    let n = time_knot_count(motion, limits);
    if knots.len() < n {
        return Err(Error::CapacityExceeded {
            needed: n,
            capacity: knots.len(),
        });
    }
    let knots = &mut knots[..n];
    let grid = Grid {
        motion,
        g: limits.cells_per_piece,
        pieces,
        _t: PhantomData,
    };
    for (k, kn) in knots.iter_mut().enumerate() {
        *kn = TimeKnot {
            t: grid.t(k),
            kappa: [T::from_f64(PROFILE_FRACTION); 2],
            ..TimeKnot::default()
        };
    }
    let full = limits.scaled([T::ONE; 2]);
    let accept = T::from_f64(ACCEPT_FRACTION);
    let mut worst = (T::ZERO, 0usize);
    for _ in 0..MAX_ROUNDS {
        for k in 0..n {
            let dtau = if k + 1 < n {
                knots[k + 1].tau - knots[k].tau
            } else {
                T::ZERO
            };
            knots[k].old = [knots[k].rate, knots[k].accel, dtau];
        }
        profile(&grid, limits, knots)?;
        // Verify every cell; where a cell fails, lower the velocity or the acceleration limits
        // (whichever it exceeds) used for the profile at its nodes.
        let mut failed = false;
        worst = (T::ZERO, 0);
        for kn in knots.iter_mut() {
            kn.proposal = [T::ONE; 2];
        }
        for k in 0..n - 1 {
            // A cell that passed and whose law did not change passes again.
            let same =
                |i: usize| knots[i].old[0] == knots[i].rate && knots[i].old[1] == knots[i].accel;
            if knots[k].passed
                && same(k)
                && same(k + 1)
                && knots[k].old[2] == knots[k + 1].tau - knots[k].tau
            {
                continue;
            }
            let r = verify_cell(&grid, limits, &full, knots, k)?;
            knots[k].passed = r[0] <= accept && r[1] <= accept;
            for (which, r) in r.into_iter().enumerate() {
                if r > worst.0 {
                    worst = (r, k);
                }
                if !(r > accept) {
                    continue;
                }
                failed = true;
                // Velocities scale with the velocity fraction, accelerations (to first order)
                // with the acceleration fraction: lower it by a little more than the excess,
                // and the neighbours' too where the excess is large (a switch of the profile
                // the C² law cannot follow).
                let f = if r.is_finite() { accept / r } else { T::HALF };
                let f = (f * f.sqrt()).min(T::from_f64(0.999)).max(T::HALF);
                let mut propose = |i: usize, v: T| {
                    if let Some(kn) = knots.get_mut(i) {
                        kn.proposal[which] = kn.proposal[which].min(v);
                    }
                };
                propose(k, f);
                propose(k + 1, f);
                if r > T::from_f64(1.02) {
                    let g = f.sqrt();
                    if k > 0 {
                        propose(k - 1, g);
                    }
                    propose(k + 2, g);
                }
            }
        }
        for kn in knots.iter_mut() {
            kn.kappa = [kn.kappa[0] * kn.proposal[0], kn.kappa[1] * kn.proposal[1]];
        }
        if !failed {
            return Ok(knots);
        }
    }
    Err(Error::RetimeInfeasible {
        reason: "no C2 time law within the limits was found (the limits are exceeded in this cell after every repair)",
        parameter: knots[worst.1].t.to_f64(),
    })
}

/// `s̈` at a node between cells with the accelerations `a` and `b`: their harmonic mean
/// where they have the same sign (at most twice the smaller one, as in monotone Hermite
/// interpolation: a cell's law then stays close to its own `σ`), 0 where they differ. Both
/// are admissible at the node, and so is any value between them (the admissible `σ` form an
/// interval), which this is.
fn node_acceleration<T: Real>(a: T, b: T) -> T {
    if a > T::ZERO && b > T::ZERO || a < T::ZERO && b < T::ZERO {
        T::TWO * a * b / (a + b)
    } else {
        T::ZERO
    }
}

/// The largest (`largest`) or smallest `σ` in `[lo, hi]` where `ok` holds, for an `ok` that
/// holds on an interval (a line through a convex admissible set): the end itself, or probes
/// from that end, then bisection; `None` if no probe is admissible.
fn extreme<T: Real>(lo: T, hi: T, largest: bool, ok: impl Fn(T) -> bool) -> Option<T> {
    if !(lo <= hi) {
        return None;
    }
    let (start, other) = if largest { (hi, lo) } else { (lo, hi) };
    if ok(start) {
        return Some(start);
    }
    const PROBES: usize = 16;
    let mut bad = start;
    for i in 1..=PROBES {
        let x = start + (other - start) * (T::from_usize(i) / T::from_usize(PROBES));
        if ok(x) {
            let mut good = x;
            for _ in 0..64 {
                let mid = (good + bad) * T::HALF;
                if mid == good || mid == bad {
                    break;
                }
                if ok(mid) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
            return Some(good);
        }
        bad = x;
    }
    None
}

/// The time-optimal profile under the nodes' fractions of the limits, then the Hermite data.
fn profile<T: Real, M: MotionCurve<T> + ?Sized>(
    grid: &Grid<'_, T, M>,
    limits: &RetimeLimits<'_, T>,
    knots: &mut [TimeKnot<T>],
) -> Result<()> {
    let n = knots.len();
    let own = |b: Boundary| match b {
        Boundary::Rest => T::ZERO,
        Boundary::OwnSpeed => T::ONE,
    };
    // Forward: from node k - 1 at u_{k-1}, the largest u_k whose cell acceleration
    // σ = (u_k - u_{k-1}) / 2h is admissible at both nodes.
    let mut prev: Option<Node<'_, T>> = None;
    for k in 0..n {
        let l = limits.scaled(knots[k].kappa);
        let node = grid.node(k, limits)?;
        // The shorter of the cells at the node.
        let h = match (k.checked_sub(1), k + 1 < n) {
            (Some(p), true) => (knots[k].t - knots[p].t).min(knots[k + 1].t - knots[k].t),
            (Some(p), false) => knots[k].t - knots[p].t,
            (None, _) => knots[1].t - knots[0].t,
        };
        let cap = node.cap(&l, T::ONE / (T::from_f64(4.0) * h));
        let u = match &prev {
            None => {
                let u0 = own(limits.start);
                if u0 > cap {
                    return Err(Error::RetimeInfeasible {
                        reason: "the motion's own speed at the start exceeds the limits",
                        parameter: knots[0].t.to_f64(),
                    });
                }
                u0
            }
            Some(p) => {
                let u0 = knots[k - 1].u;
                let two_h = T::TWO * (knots[k].t - knots[k - 1].t);
                let lp = limits.scaled(knots[k - 1].kappa);
                let (lo0, hi0) = p.interval(&lp, u0).unwrap_or((T::ZERO, T::ZERO));
                let s_lo = lo0.max(-u0 / two_h);
                let s_hi = hi0.min((cap - u0) / two_h);
                if !(s_hi.is_finite() && s_lo.is_finite()) {
                    cap
                } else {
                    let admissible = |sg: T| {
                        let u = u0 + two_h * sg;
                        u >= T::ZERO
                            && node
                                .interval(&l, u)
                                .is_some_and(|(a, b)| a <= sg && sg <= b)
                    };
                    match extreme(s_lo, s_hi, true, admissible) {
                        Some(sg) => (u0 + two_h * sg).max(T::ZERO).min(cap),
                        None => (u0 + two_h * hi0).max(T::ZERO).min(cap),
                    }
                }
            }
        };
        knots[k].u = u;
        prev = Some(node);
    }
    // Backward: from node k + 1 at u_{k+1}, the largest u_k (at most the forward value) whose
    // cell acceleration is admissible at both nodes.
    let end = own(limits.end);
    if knots[n - 1].u < end {
        return Err(Error::RetimeInfeasible {
            reason: "the motion's own speed at the end cannot be reached within the limits",
            parameter: knots[n - 1].t.to_f64(),
        });
    }
    knots[n - 1].u = end;
    let mut next = grid.node(n - 1, limits)?;
    for k in (0..n - 1).rev() {
        let node = grid.node(k, limits)?;
        let (l, l1) = (
            limits.scaled(knots[k].kappa),
            limits.scaled(knots[k + 1].kappa),
        );
        let u1 = knots[k + 1].u;
        let uf = knots[k].u;
        let two_h = T::TWO * (knots[k + 1].t - knots[k].t);
        let (lo1, hi1) = next.interval(&l1, u1).unwrap_or((T::ZERO, T::ZERO));
        let s_lo = lo1.max((u1 - uf) / two_h);
        let s_hi = hi1.min(u1 / two_h);
        let explicit = uf.min((u1 - two_h * lo1).max(T::ZERO));
        knots[k].u = if s_lo.is_finite() && s_hi.is_finite() {
            let admissible = |sg: T| {
                let u = u1 - two_h * sg;
                u >= T::ZERO
                    && node
                        .interval(&l, u)
                        .is_some_and(|(a, b)| a <= sg && sg <= b)
            };
            match extreme(s_lo, s_hi, false, admissible) {
                Some(sg) => (u1 - two_h * sg).max(T::ZERO).min(uf),
                None => explicit,
            }
        } else {
            explicit
        };
        next = node;
    }
    if limits.start == Boundary::OwnSpeed && knots[0].u < T::ONE {
        return Err(Error::RetimeInfeasible {
            reason: "the motion cannot start at its own speed: it could not slow down in time for the limits ahead",
            parameter: knots[0].t.to_f64(),
        });
    }
    if let Some(k) = knots.iter().position(|k| !k.u.is_finite()) {
        return Err(Error::RetimeInfeasible {
            reason: "the limits leave the speed unbounded here (the limited quantities do not change along this part of the motion): add a limit that binds, e.g. a speed limit of a body point",
            parameter: knots[k].t.to_f64(),
        });
    }
    // Times and Hermite data.
    knots[0].tau = T::ZERO;
    for k in 0..n {
        knots[k].rate = knots[k].u.sqrt();
    }
    let mut sigma_prev = T::ZERO;
    for k in 0..n - 1 {
        let h = knots[k + 1].t - knots[k].t;
        let vs = knots[k].rate + knots[k + 1].rate;
        if !(vs > T::ZERO) {
            return Err(Error::RetimeInfeasible {
                reason: "the limits stop the motion here (no admissible speed)",
                parameter: knots[k].t.to_f64(),
            });
        }
        let dtau = T::TWO * h / vs;
        knots[k + 1].tau = knots[k].tau + dtau;
        let sigma = (knots[k + 1].u - knots[k].u) / (T::TWO * h);
        knots[k].accel = if k == 0 {
            sigma
        } else {
            node_acceleration(sigma_prev, sigma)
        };
        sigma_prev = sigma;
    }
    knots[n - 1].accel = sigma_prev;
    for kn in knots.iter_mut() {
        kn.accel_left = kn.accel;
    }
    if !knots[n - 1].tau.is_finite() {
        return Err(Error::Overflow);
    }
    Ok(())
}

/// The largest ratios of a velocity and of an acceleration to their limits on cell `k` among
/// the points examined (`∞` where the law is not increasing).
fn verify_cell<T: Real, M: MotionCurve<T> + ?Sized>(
    grid: &Grid<'_, T, M>,
    limits: &RetimeLimits<'_, T>,
    full: &Scaled<T>,
    knots: &[TimeKnot<T>],
    k: usize,
) -> Result<[T; 2]> {
    let (k0, k1) = (&knots[k], &knots[k + 1]);
    let m = limits.samples_per_cell;
    let inf = T::from_f64(f64::INFINITY);
    let mut top = [T::ZERO; 2];
    let piece = grid.cell_piece(k);
    let mut at = |theta: T| -> Result<T> {
        let [t, sd, sdd] = hermite(k0, k1, theta);
        let r = if !(sd >= T::ZERO && t >= k0.t && t <= k1.t) {
            [inf, inf]
        } else {
            inside(&piece, t, limits)?.ratio(full, sd, sdd)
        };
        top = [top[0].max(r[0]), top[1].max(r[1])];
        Ok(r[0].max(r[1]))
    };
    // Samples; a golden-section search around every local maximum among them that comes
    // within `SEARCH_FROM` of a limit (the ratio may have several humps in a cell).
    let step = T::ONE / T::from_usize(m);
    let search = |i: usize, at: &mut dyn FnMut(T) -> Result<T>| -> Result<()> {
        let mut a = (T::from_usize(i) * step - step).max(T::ZERO);
        let mut b = (T::from_usize(i) * step + step).min(T::ONE);
        let g = T::from_f64(0.618_033_988_749_894_9);
        let mut x1 = b - g * (b - a);
        let mut x2 = a + g * (b - a);
        let (mut f1, mut f2) = (at(x1)?, at(x2)?);
        for _ in 0..SEARCH_STEPS {
            if f1 > f2 {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - g * (b - a);
                f1 = at(x1)?;
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + g * (b - a);
                f2 = at(x2)?;
            }
        }
        Ok(())
    };
    // The samples, then a search on every interval between samples where a quadratic through
    // the neighbouring samples could rise above the accepted fraction (its rise above the
    // chord is at most an eighth of the second difference; counted four times over), and
    // around every local maximum that comes within `SEARCH_FROM` of a limit.
    let mut f = [T::ZERO; MAX_SAMPLES_PER_CELL + 1];
    for i in 0..=m {
        f[i] = at(T::from_usize(i) * step)?;
        if !f[i].is_finite() {
            return Ok(top);
        }
    }
    let from = T::from_f64(SEARCH_FROM);
    let accept = T::from_f64(ACCEPT_FRACTION);
    let second = |i: usize| {
        if i == 0 || i >= m {
            T::ZERO
        } else {
            (f[i - 1] - T::TWO * f[i] + f[i + 1]).abs()
        }
    };
    let mut searched = [false; MAX_SAMPLES_PER_CELL + 1];
    for i in 0..=m {
        let local_max = (i == 0 || f[i] >= f[i - 1]) && (i == m || f[i] >= f[i + 1]);
        let rise = if i < m {
            f[i].max(f[i + 1]) + T::HALF * second(i).max(second(i + 1))
        } else {
            T::ZERO
        };
        // Around sample i (a hump), or on the interval after it (a rise between samples).
        if local_max && f[i] > from && !searched[i] {
            searched[i] = true;
            search(i, &mut at)?;
        }
        if i < m && rise > accept && !(searched[i] && searched[i + 1]) {
            let j = if f[i] >= f[i + 1] { i } else { i + 1 };
            if !searched[j] {
                searched[j] = true;
                search(j, &mut at)?;
            }
        }
    }
    Ok(top)
}

// ---------------------------------------------------------------------------------------
// The retimed motion.

/// A retimed motion: the motion `M` (a [`MotionCurve`]) run on the time law in `K` (the
/// [`TimeKnot`]s from [`retime_into`] or [`retime`]): the pose at time `τ` is the motion's
/// pose at `t = s(τ)`, its twist the motion's twist times `ṡ(τ)`. Evaluation does not
/// allocate.
#[derive(Clone, Debug, PartialEq)]
pub struct Retimed<T, M, K> {
    motion: M,
    knots: K,
    cells_per_piece: usize,
    _scalar: PhantomData<T>,
}

/// A retimed motion owning its time law (feature `alloc`).
#[cfg(feature = "alloc")]
pub type OwnedRetimed<T, M> = Retimed<T, M, alloc::vec::Vec<TimeKnot<T>>>;

/// A retimed [`crate::MotionSpline`] owning its time law (feature `alloc`).
#[cfg(feature = "alloc")]
pub type RetimedSpline<T> = Retimed<T, crate::MotionSpline<T>, alloc::vec::Vec<TimeKnot<T>>>;

impl<T: Real, M: MotionCurve<T>, K: AsRef<[TimeKnot<T>]>> Retimed<T, M, K> {
    /// The motion with a time law from [`retime_into`] on the same motion, checked for its
    /// shape (the count of knots, increasing times and parameters in the motion's range).
    ///
    /// # Errors
    /// [`Error::InvalidData`].
    pub fn from_parts(motion: M, knots: K) -> Result<Self> {
        let pieces = 2 * motion.segments().len();
        let ks = knots.as_ref();
        let bad = |reason| Err(Error::InvalidData { reason });
        if pieces == 0 || ks.len() < 2 || (ks.len() - 1) % pieces != 0 {
            return bad(
                "a time law needs cells_per_piece knots for every piece of the motion, and one",
            );
        }
        let g = (ks.len() - 1) / pieces;
        let (t0, tn) = motion.parameter_range();
        let ok = ks
            .windows(2)
            .all(|w| w[0].tau < w[1].tau && w[0].t < w[1].t)
            && ks.iter().all(|k| {
                k.tau.is_finite()
                    && k.rate >= T::ZERO
                    && k.rate.is_finite()
                    && k.accel.is_finite()
                    && k.accel_left.is_finite()
            })
            && ks[0].t == t0
            && ks[ks.len() - 1].t == tn;
        if !ok {
            return bad(
                "time knots must be finite, increasing, and span the motion's parameter range",
            );
        }
        Ok(Self {
            motion,
            knots,
            cells_per_piece: g,
            _scalar: PhantomData,
        })
    }

    /// The motion that is retimed.
    pub fn motion(&self) -> &M {
        &self.motion
    }

    /// The time law's knots.
    pub fn knots(&self) -> &[TimeKnot<T>] {
        self.knots.as_ref()
    }

    /// The duration `τ_n` (the time range is `[0, τ_n]`).
    pub fn duration(&self) -> T {
        let k = self.knots.as_ref();
        k[k.len() - 1].tau
    }

    /// The time at which the motion reaches its parameter `t` (its knot `t_i`: the time of the
    /// node with that parameter, exact), by bisection between nodes otherwise.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn time_of(&self, t: T) -> Result<T> {
        let ks = self.knots.as_ref();
        if !(t >= ks[0].t && t <= ks[ks.len() - 1].t) {
            return Err(Error::ParameterOutOfRange { value: t.to_f64() });
        }
        let j = ks.partition_point(|k| k.t < t);
        if ks[j].t == t {
            return Ok(ks[j].tau);
        }
        let j = j - 1;
        let (k0, k1) = (&ks[j], &ks[j + 1]);
        let (mut lo, mut hi) = (T::ZERO, T::ONE);
        for _ in 0..100 {
            let mid = (lo + hi) * T::HALF;
            if !(mid > lo && mid < hi) {
                break;
            }
            if hermite(k0, k1, mid)[0] < t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(k0.tau + (k1.tau - k0.tau) * lo)
    }

    /// The cell of `τ` and `(t, ṡ, s̈)` there.
    fn locate(&self, tau: T) -> Result<(usize, [T; 3])> {
        let ks = self.knots.as_ref();
        let end = ks[ks.len() - 1].tau;
        let slack = T::EPSILON * T::from_f64(8.0) * end;
        if !(tau >= -slack && tau <= end + slack) {
            return Err(Error::ParameterOutOfRange {
                value: tau.to_f64(),
            });
        }
        let j = ks.partition_point(|k| k.tau <= tau).clamp(1, ks.len() - 1) - 1;
        let (k0, k1) = (&ks[j], &ks[j + 1]);
        let theta = ((tau - k0.tau) / (k1.tau - k0.tau))
            .max(T::ZERO)
            .min(T::ONE);
        Ok((j, hermite(k0, k1, theta)))
    }

    /// The time law at `τ`: `(t, ṡ, s̈)` with `t = s(τ)`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn time_law(&self, tau: T) -> Result<[T; 3]> {
        Ok(self.locate(tau)?.1)
    }

    /// The pose at time `τ`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    pub fn displacement(&self, tau: T) -> Result<Displacement<T>> {
        self.motion.displacement(self.locate(tau)?.1[0])
    }

    /// The pose at time `τ` as the matrix `[[R, p], [0, 0, 0, 1]]`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    pub fn matrix(&self, tau: T) -> Result<[[T; 4]; 4]> {
        self.motion.matrix(self.locate(tau)?.1[0])
    }

    /// The position at time `τ` of the body point `x`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    pub fn point(&self, tau: T, x: [T; 3]) -> Result<[T; 3]> {
        self.motion.point(self.locate(tau)?.1[0], x)
    }

    /// The spatial twist at time `τ`: the motion's twist at `s(τ)` times `ṡ(τ)` (zero at an
    /// end at rest).
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    pub fn twist(&self, tau: T) -> Result<Twist<T>> {
        let [t, sd, _] = self.locate(tau)?.1;
        Ok(scale_twist(self.motion.twist(t)?, sd))
    }

    /// The body twist at time `τ`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    pub fn body_twist(&self, tau: T) -> Result<Twist<T>> {
        let [t, sd, _] = self.locate(tau)?.1;
        Ok(scale_twist(self.motion.body_twist(t)?, sd))
    }

    /// Angular velocity and acceleration of the body and velocity and acceleration of the
    /// body point `x` at time `τ` (all in the fixed frame), from the exact second derivatives
    /// of eq. (7) along the motion's piece and the time law.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`], [`Error::OnExceptionalSpace`].
    pub fn kinematics(&self, tau: T, x: [T; 3]) -> Result<Kinematics<T>> {
        let (j, [t, sd, sdd]) = self.locate(tau)?;
        let q = (j / self.cells_per_piece).min(2 * self.motion.segments().len() - 1);
        let (b, a, e) = piece_of(&self.motion, q);
        let jet = jet_at(&b, e - a, (t - a) / (e - a)).ok_or(Error::OnExceptionalSpace)?;
        let (d1, d2) = jet.point(&x);
        let u = sd * sd;
        Ok(Kinematics {
            angular_velocity: jet.w.map(|v| v * sd),
            angular_acceleration: [0, 1, 2].map(|k| jet.dw[k] * u + jet.w[k] * sdd),
            velocity: d1.map(|v| v * sd),
            acceleration: [0, 1, 2].map(|k| d2[k] * u + d1[k] * sdd),
        })
    }

    /// The exact rational form of the retimed motion on cell `cell` (between the time law's
    /// knots `cell` and `cell + 1`): the homogeneous Bézier control points, in the cell's
    /// local time `θ = (τ - τ_k) / (τ_{k+1} - τ_k) ∈ [0, 1]`, of `c(s(τ))`, the Bézier piece of
    /// the motion (a quartic in `t`, [`crate::Quartic::eval`]) composed with the quintic time
    /// law: a polynomial curve of degree 20 in `P^7`, whose pose through eq. (7) is the
    /// retimed pose (on `M6` for Algorithm 1; for the cubic construction off `M6`, like the
    /// segments themselves). Computed in Bernstein form: the law's Bézier ordinates
    /// `t_k, t_k + h ṡ_k / 5, t_k + 2 h ṡ_k / 5 + h² s̈_k / 20, …` mapped to the piece's
    /// parameter `u`, then `Σ_i C(4, i) (1 - u)^{4-i} u^i b_i` by Bernstein products.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for a cell that does not exist.
    pub fn cell_bezier(&self, cell: usize) -> Result<[[T; 8]; 21]> {
        let ks = self.knots.as_ref();
        if cell + 1 >= ks.len() {
            return Err(Error::ParameterOutOfRange { value: cell as f64 });
        }
        let (k0, k1) = (&ks[cell], &ks[cell + 1]);
        let q = (cell / self.cells_per_piece).min(2 * self.motion.segments().len() - 1);
        let (b, a, e) = piece_of(&self.motion, q);
        let h = k1.tau - k0.tau;
        let (f5, f20) = (T::from_f64(0.2), T::from_f64(0.05));
        let p0 = k0.t;
        let p1 = k0.t + h * k0.rate * f5;
        let p2 = k0.t + T::TWO * h * k0.rate * f5 + h * h * k0.accel * f20;
        let p5 = k1.t;
        let p4 = k1.t - h * k1.rate * f5;
        let p3 = k1.t - T::TWO * h * k1.rate * f5 + h * h * k1.accel_left * f20;
        let inv = T::ONE / (e - a);
        let u: [[T; 1]; 6] = [p0, p1, p2, p3, p4, p5].map(|p| [(p - a) * inv]);
        let w: [[T; 1]; 6] = u.map(|x| [T::ONE - x[0]]);
        // Powers of u and 1 - u (degree 5 j), as Bernstein coefficients of degree 20 after
        // the products below.
        let mut upow = [[[T::ZERO; 1]; 21]; 5];
        let mut wpow = [[[T::ZERO; 1]; 21]; 5];
        upow[0][0] = [T::ONE];
        wpow[0][0] = [T::ONE];
        for j in 1..5 {
            let (mut nu, mut nw) = ([[T::ZERO; 1]; 21], [[T::ZERO; 1]; 21]);
            let prev_u: [T; 21] = core::array::from_fn(|i| upow[j - 1][i][0]);
            let prev_w: [T; 21] = core::array::from_fn(|i| wpow[j - 1][i][0]);
            multiply(&prev_u[..=5 * (j - 1)], &u, &mut nu);
            multiply(&prev_w[..=5 * (j - 1)], &w, &mut nw);
            upow[j] = nu;
            wpow[j] = nw;
        }
        let mut out = [[T::ZERO; 8]; 21];
        let mut term = [[T::ZERO; 1]; 21];
        for i in 0..5 {
            // C(4, i) (1 - u)^{4-i} u^i: degree 20.
            let wi: [T; 21] = core::array::from_fn(|r| wpow[4 - i][r][0]);
            multiply(&wi[..=5 * (4 - i)], &upow[i][..=5 * i], &mut term);
            let c = T::from_f64(BINOM4[i]);
            for (o, t) in out.iter_mut().zip(term.iter()) {
                for (od, bd) in o.iter_mut().zip(b[i].iter()) {
                    *od += c * t[0] * *bd;
                }
            }
        }
        Ok(out)
    }

    /// The poses at the times `taus` into `out`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] and the first error of [`Retimed::matrix`].
    pub fn matrices_into(&self, taus: &[T], out: &mut [[[T; 4]; 4]]) -> Result<()> {
        if taus.len() != out.len() {
            return Err(Error::LengthMismatch {
                expected: taus.len(),
                got: out.len(),
            });
        }
        for (tau, o) in taus.iter().zip(out.iter_mut()) {
            *o = self.matrix(*tau)?;
        }
        Ok(())
    }

    /// The homogeneous Study point (on `M6`) at time `τ`.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`].
    pub fn study(&self, tau: T) -> Result<[T; 8]> {
        self.motion.study(self.locate(tau)?.1[0])
    }

    /// The paths of the body points `xs` at the times `taus`: `out[k * xs.len() + j]` is
    /// point `j` at `taus[k]`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] and the first error of [`Retimed::point`].
    pub fn points_into(&self, taus: &[T], xs: &[[T; 3]], out: &mut [[T; 3]]) -> Result<()> {
        if taus.len().checked_mul(xs.len()) != Some(out.len()) {
            return Err(Error::LengthMismatch {
                expected: taus.len().saturating_mul(xs.len()),
                got: out.len(),
            });
        }
        if xs.is_empty() {
            return Ok(());
        }
        for (tau, row) in taus.iter().zip(out.chunks_exact_mut(xs.len())) {
            let t = self.locate(*tau)?.1[0];
            for (x, o) in xs.iter().zip(row.iter_mut()) {
                *o = self.motion.point(t, *x)?;
            }
        }
        Ok(())
    }

    /// The twists (`body = false`: spatial) at the times `taus` into `out`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] and the first error of [`Retimed::twist`].
    pub fn twists_into(&self, taus: &[T], body: bool, out: &mut [Twist<T>]) -> Result<()> {
        if taus.len() != out.len() {
            return Err(Error::LengthMismatch {
                expected: taus.len(),
                got: out.len(),
            });
        }
        for (tau, o) in taus.iter().zip(out.iter_mut()) {
            *o = if body {
                self.body_twist(*tau)?
            } else {
                self.twist(*tau)?
            };
        }
        Ok(())
    }
}

/// The saved form of a retimed motion (features `serde` and `alloc`): the motion (in its own
/// saved form, which is rebuilt and checked on loading) and the time law's knots (`τ`, `t`,
/// `ṡ`, `s̈` and the one-sided `s̈` of each); loading checks their shape with
/// [`Retimed::from_parts`] (not the limits: those are not saved).
#[cfg(all(feature = "serde", feature = "alloc"))]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(bound(
    serialize = "T: Real + serde::Serialize + serde::de::DeserializeOwned, M: serde::Serialize",
    deserialize = "T: Real + serde::Serialize + serde::de::DeserializeOwned, M: serde::de::DeserializeOwned"
))]
struct RetimedForm<T, M> {
    motion: M,
    knots: alloc::vec::Vec<TimeKnot<T>>,
}

/// [`RetimedForm`] borrowed, for saving.
#[cfg(all(feature = "serde", feature = "alloc"))]
#[derive(serde::Serialize)]
#[serde(bound(
    serialize = "T: Real + serde::Serialize + serde::de::DeserializeOwned, M: serde::Serialize"
))]
struct RetimedFormRef<'a, T, M> {
    motion: &'a M,
    knots: &'a [TimeKnot<T>],
}

#[cfg(all(feature = "serde", feature = "alloc"))]
impl<T, M> serde::Serialize for Retimed<T, M, alloc::vec::Vec<TimeKnot<T>>>
where
    T: Real + serde::Serialize + serde::de::DeserializeOwned,
    M: MotionCurve<T> + serde::Serialize,
{
    fn serialize<S: serde::Serializer>(&self, s: S) -> core::result::Result<S::Ok, S::Error> {
        RetimedFormRef {
            motion: &self.motion,
            knots: &self.knots,
        }
        .serialize(s)
    }
}

#[cfg(all(feature = "serde", feature = "alloc"))]
impl<'de, T, M> serde::Deserialize<'de> for Retimed<T, M, alloc::vec::Vec<TimeKnot<T>>>
where
    T: Real + serde::Serialize + serde::de::DeserializeOwned,
    M: MotionCurve<T> + serde::de::DeserializeOwned,
{
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> core::result::Result<Self, D::Error> {
        let f = RetimedForm::<T, M>::deserialize(d)?;
        Retimed::from_parts(f.motion, f.knots).map_err(serde::de::Error::custom)
    }
}

fn scale_twist<T: Real>(x: Twist<T>, k: T) -> Twist<T> {
    Twist {
        angular: x.angular.map(|v| v * k),
        linear: x.linear.map(|v| v * k),
    }
}

/// `n` placeholder knots, or [`Error::CapacityExceeded`] (capacity 0) if they cannot be
/// allocated.
#[cfg(feature = "alloc")]
fn knot_storage<T: Real>(n: usize) -> Result<alloc::vec::Vec<TimeKnot<T>>> {
    let mut v = alloc::vec::Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| Error::CapacityExceeded {
            needed: n,
            capacity: 0,
        })?;
    v.resize(n, TimeKnot::placeholder());
    Ok(v)
}

/// Retime `motion` under `limits` (feature `alloc`): the motion, run as fast as the limits
/// allow, with a C² piecewise-quintic time law (see the [module documentation](self)).
///
/// ```
/// use study_core::{Displacement, MotionOptions, MotionSpline, RetimeLimits};
/// let poses: Vec<_> = (0..5)
///     .map(|i| Displacement::from_axis_angle([0.0, 0.0, 1.0], 0.3 * i as f64, [0.2 * i as f64, 0.0, 0.0]).unwrap())
///     .collect();
/// let motion = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
/// let limits = RetimeLimits {
///     angular_speed: Some(1.0),
///     speed: Some(0.5),
///     acceleration: Some(2.0),
///     ..RetimeLimits::default()
/// };
/// let fast = motion.retime(&limits).unwrap();
/// assert!(fast.duration() > 0.0);
/// // The same pose at the time of each knot; at rest at both ends.
/// let tau = fast.time_of(2.0).unwrap();
/// assert!(fast.displacement(tau).unwrap().approx_eq(&poses[2], 1e-12));
/// assert_eq!(fast.twist(0.0).unwrap().norm(), 0.0);
/// ```
///
/// # Errors
/// As [`retime_into`].
#[cfg(feature = "alloc")]
pub fn retime<T: Real, M: MotionCurve<T>>(
    motion: M,
    limits: &RetimeLimits<'_, T>,
) -> Result<OwnedRetimed<T, M>> {
    limits.validate()?;
    let mut knots = knot_storage(time_knot_count(&motion, limits))?;
    retime_into(&motion, limits, &mut knots)?;
    Ok(Retimed {
        motion,
        knots,
        cells_per_piece: limits.cells_per_piece,
        _scalar: PhantomData,
    })
}

// ---------------------------------------------------------------------------------------
// Reparametrization to constant speed.

/// What [`reparametrize_into`] makes constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reparametrization<T> {
    /// The speed of the body point (moving-frame coordinates; the origin: `[0; 3]`): the new
    /// time is its arc length (speed 1).
    ArcLength([T; 3]),
    /// The angular speed: the new time is the angle turned (angular speed 1).
    Angle,
}

/// `(|q'|, q'·q'' )` of the quantity made constant, at a path jet.
fn speed_and_change<T: Real>(j: &PathJet<T>, kind: &Reparametrization<T>) -> (T, T) {
    let (v, a) = match kind {
        Reparametrization::ArcLength(x) => j.point(x),
        Reparametrization::Angle => (j.w, j.dw),
    };
    (dot(&v, &v).sqrt(), dot(&v, &a))
}

/// Reparametrize `motion` to constant speed into the caller's storage (no allocation), with
/// `cells_per_piece` cells per Bézier piece: at every node `t_k` the law has
/// `ṡ = 1 / |q'|` and `s̈ = -(q'·q'') / |q'|⁴` (so that `|q'(s)| ṡ ≡ 1` to second order), and
/// the time of a cell is its arc length `∫ |q'| dt` (five-point Gauss–Legendre); between nodes
/// the quintic Hermite law of [`retime_into`]. Returns the knots and the largest deviation
/// `| |q'(s(τ))| ṡ(τ) - 1 |` found on `samples_per_cell + 1` points of every cell.
///
/// # Errors
/// [`Error::InvalidLimits`] (a bad resolution), [`Error::CapacityExceeded`],
/// [`Error::RetimeInfeasible`] (the point, or the body's turning, stops somewhere: no
/// constant-speed law exists), [`Error::CurveMeetsExceptionalSpace`].
pub fn reparametrize_into<'k, T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    kind: Reparametrization<T>,
    cells_per_piece: usize,
    samples_per_cell: usize,
    knots: &'k mut [TimeKnot<T>],
) -> Result<(&'k [TimeKnot<T>], T)> {
    if cells_per_piece == 0 || cells_per_piece > MAX_CELLS_PER_PIECE || samples_per_cell < 2 {
        return Err(Error::InvalidLimits {
            reason: "cells_per_piece must be between 1 and 4096 and samples_per_cell at least 2",
        });
    }
    if let Reparametrization::ArcLength(x) = kind
        && x.iter().any(|v| !v.is_finite())
    {
        return Err(Error::InvalidLimits {
            reason: "the body point must be finite",
        });
    }
    let pieces = 2 * motion.segments().len();
    if pieces == 0 {
        return Err(Error::TooFewPoses { got: 0, need: 2 });
    }
    let n = pieces * cells_per_piece + 1;
    if knots.len() < n {
        return Err(Error::CapacityExceeded {
            needed: n,
            capacity: knots.len(),
        });
    }
    let knots = &mut knots[..n];
    let grid = Grid {
        motion,
        g: cells_per_piece,
        pieces,
        _t: PhantomData,
    };
    // Gauss–Legendre nodes and weights on [0, 1].
    let gl = [
        (0.046_910_077_030_668, 0.118_463_442_528_095),
        (0.230_765_344_947_158, 0.239_314_335_249_683),
        (0.5, 0.284_444_444_444_444),
        (0.769_234_655_052_842, 0.239_314_335_249_683),
        (0.953_089_922_969_332, 0.118_463_442_528_095),
    ];
    let mut tau = T::ZERO;
    for k in 0..n {
        let t = grid.t(k);
        // The node's data from the piece it starts (the last node: the piece it ends).
        let piece = grid.cell_piece(k.min(n - 2));
        let (q, b, a, e) = &piece;
        let j = jet_at(b, *e - *a, (t - *a) / (*e - *a))
            .ok_or(Error::CurveMeetsExceptionalSpace { segment: q / 2 })?;
        let (sp, ch) = speed_and_change(&j, &kind);
        if !(sp > T::ZERO) || !sp.is_finite() {
            return Err(Error::RetimeInfeasible {
                reason: "the quantity to make constant vanishes here (the point or the turning stops): no constant-speed law",
                parameter: t.to_f64(),
            });
        }
        let rate = T::ONE / sp;
        let accel = -ch * rate * rate * rate * rate;
        // At a joint of pieces, the cell before sees the previous piece's derivatives (the
        // speed is continuous for C¹ motions; its derivative need not be).
        let accel_left = if k % cells_per_piece == 0 && k > 0 && k + 1 < n {
            let (ql, bl, al, el) = grid.cell_piece(k - 1);
            let jl = jet_at(&bl, el - al, T::ONE)
                .ok_or(Error::CurveMeetsExceptionalSpace { segment: ql / 2 })?;
            let (spl, chl) = speed_and_change(&jl, &kind);
            let rl = T::ONE / spl;
            -chl * rl * rl * rl * rl
        } else {
            accel
        };
        knots[k] = TimeKnot {
            tau,
            t,
            rate,
            accel,
            accel_left,
            ..TimeKnot::default()
        };
        if k + 1 < n {
            let t1 = grid.t(k + 1);
            let mut len = T::ZERO;
            for (x, w) in gl {
                let tt = t + (t1 - t) * T::from_f64(x);
                let jj = jet_at(b, *e - *a, (tt - *a) / (*e - *a))
                    .ok_or(Error::CurveMeetsExceptionalSpace { segment: q / 2 })?;
                len += T::from_f64(w) * speed_and_change(&jj, &kind).0;
            }
            tau += len * (t1 - t);
            if !(tau > knots[k].tau) {
                return Err(Error::RetimeInfeasible {
                    reason: "the quantity to make constant vanishes on this cell: no constant-speed law",
                    parameter: t.to_f64(),
                });
            }
        }
    }
    // The deviation from constant speed on every cell.
    let mut worst = T::ZERO;
    for k in 0..n - 1 {
        let piece = grid.cell_piece(k);
        let (q, b, a, e) = &piece;
        for i in 0..=samples_per_cell {
            let [t, sd, _] = hermite(
                &knots[k],
                &knots[k + 1],
                T::from_usize(i) / T::from_usize(samples_per_cell),
            );
            let jj = jet_at(b, *e - *a, (t - *a) / (*e - *a))
                .ok_or(Error::CurveMeetsExceptionalSpace { segment: q / 2 })?;
            let dev = (speed_and_change(&jj, &kind).0 * sd - T::ONE).abs();
            worst = if dev.is_finite() {
                worst.max(dev)
            } else {
                T::from_f64(f64::INFINITY)
            };
        }
    }
    Ok((knots, worst))
}

/// [`reparametrize_into`] with the resolution doubled (from 4 cells a piece) until the
/// deviation from constant speed found is at most `tolerance` (feature `alloc`).
///
/// # Errors
/// As [`reparametrize_into`], and [`Error::RetimeInfeasible`] if [`MAX_CELLS_PER_PIECE`]
/// cells a piece do not reach `tolerance`; [`Error::InvalidTolerance`] for a tolerance that
/// is not positive and finite.
#[cfg(feature = "alloc")]
pub fn reparametrize<T: Real, M: MotionCurve<T>>(
    motion: M,
    kind: Reparametrization<T>,
    tolerance: T,
) -> Result<(OwnedRetimed<T, M>, T)> {
    if !(tolerance > T::ZERO && tolerance.is_finite()) {
        return Err(Error::InvalidTolerance {
            value: tolerance.to_f64(),
        });
    }
    let pieces = 2 * motion.segments().len();
    let mut g = 4;
    loop {
        let mut knots = knot_storage(pieces * g + 1)?;
        let (_, dev) = reparametrize_into(&motion, kind, g, 8, &mut knots)?;
        if dev <= tolerance {
            return Ok((
                Retimed {
                    motion,
                    knots,
                    cells_per_piece: g,
                    _scalar: PhantomData,
                },
                dev,
            ));
        }
        if g >= MAX_CELLS_PER_PIECE {
            return Err(Error::RetimeInfeasible {
                reason: "the tolerance of the constant-speed law is not reached with 4096 cells a piece",
                parameter: motion.parameter_range().0.to_f64(),
            });
        }
        g *= 2;
    }
}

#[cfg(feature = "alloc")]
impl<T: Real> crate::MotionSpline<T> {
    /// This motion retimed under `limits` ([`retime`]; the motion is copied into the result).
    ///
    /// # Errors
    /// As [`retime_into`].
    pub fn retime(&self, limits: &RetimeLimits<'_, T>) -> Result<RetimedSpline<T>> {
        retime(self.clone(), limits)
    }

    /// This motion at constant speed ([`reparametrize`]): the retimed motion and the
    /// deviation from constant speed found.
    ///
    /// # Errors
    /// As [`reparametrize`].
    pub fn reparametrize(
        &self,
        kind: Reparametrization<T>,
        tolerance: T,
    ) -> Result<(RetimedSpline<T>, T)> {
        reparametrize(self.clone(), kind, tolerance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_quadratics_and_ends() {
        // s = 1 + 2 τ + 1.5 τ² on [0, 0.5].
        let f = |tau: f64| [1.0 + 2.0 * tau + 1.5 * tau * tau, 2.0 + 3.0 * tau, 3.0];
        let knot = |tau: f64| {
            let [t, rate, accel] = f(tau);
            TimeKnot {
                tau,
                t,
                rate,
                accel,
                accel_left: accel,
                ..TimeKnot::default()
            }
        };
        let (k0, k1) = (knot(0.0), knot(0.5));
        for i in 0..=10 {
            let th = i as f64 / 10.0;
            let got = hermite(&k0, &k1, th);
            let want = f(0.5 * th);
            for c in 0..3 {
                assert!((got[c] - want[c]).abs() < 1e-13, "{i} {c} {got:?} {want:?}");
            }
        }
        assert_eq!(hermite(&k0, &k1, 1.0)[0], k1.t);
        assert_eq!(hermite(&k0, &k1, 0.0)[0], k0.t);
    }

    #[test]
    fn accel_interval_is_the_ball() {
        let a = [1.0, 0.5, -0.2];
        let b = [0.3, -1.0, 0.4];
        let (lo, hi) = accel_interval(&a, &b, 2.0, 0.7).unwrap();
        let norm = |s: f64| {
            let v = [0, 1, 2].map(|k| a[k] * 0.7 + b[k] * s);
            (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
        };
        assert!((norm(lo) - 2.0).abs() < 1e-12 && (norm(hi) - 2.0).abs() < 1e-12);
        assert!(norm((lo + hi) / 2.0) < 2.0);
        let cap = pair_cap(&a, &b, f64::INFINITY, 2.0);
        assert!(accel_interval(&a, &b, 2.0, cap * (1.0 - 1e-9)).is_some());
        assert!(accel_interval(&a, &b, 2.0, cap * (1.0 + 1e-9)).is_none());
    }
}
