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
//! On a grid of the path parameter ([`cells_per_piece`] cells in every Bézier piece, so that
//! every knot `t_i` is a grid node; at a joint of pieces both one-sided derivatives must
//! hold), a velocity limit bounds `u` directly (`u ≤ (V / |X'|)²`), and an acceleration limit
//! `|a u + b σ| ≤ A` admits at a given `u` the interval of `σ` where the quadratic
//! `|b|² σ² + 2 (a·b) u σ + |a|² u² - A²` is not positive; it is not empty while
//! `u |a × b| ≤ A |b|`. The set of admissible `(u, σ)` at a node is convex and contains
//! `(0, 0)`, so the admissible `u` form an interval `[0, u_max]`. `u_max` is also held to
//! where the motion need not brake harder than `σ ≥ -u / 4h` (`u` at most halves across a
//! cell): near a point where `b` is short (the body stops turning while `ω'` is large, a tool
//! point reverses) the limit alone admits a large `u` only with a braking no grid profile can
//! follow. Then two passes (the reachability analysis of TOPP-RA, Pham and Pham 2018), with
//! the cell's constant `σ = (u_{k+1} - u_k) / 2h` (`du/dt = 2σ`) admissible at **both** of
//! its nodes. Backward, from the end condition (`u = 0` at rest, `u = 1` at the motion's own
//! speed), the *controllable* bound `K_k` of every node: the largest `u_k` (up to its cap)
//! from which some admissible `σ` leads to a `u_{k+1}` in `[0, K_{k+1}]`. These `u_k` form
//! an interval `[0, K_k]` (the projection of a convex set that holds `(0, 0)`), so `K_k` is
//! the cap where the cap is controllable and else the edge of that interval: the slack of the
//! admissible `σ` (least upper bound less greatest lower bound) is concave in `u`, and regula
//! falsi from below finds its edge (what it returns is controllable). Where the cap is
//! controllable the pass also notes whether the `σ` that reaches `K_{k+1}` exactly is
//! admissible. Forward, from the start condition, the largest `u_{k+1} ≤ K_{k+1}` (a line
//! through the convex admissible set of the next node, met in closed form: every limit is a
//! quadratic inequality in `σ` along the line; taken from the backward pass's note where the
//! step starts at the cap). Such a `σ` exists at every
//! step, so the profile never has to leave the admissible region at a node: the passes of
//! the phase plane taken the other way round (forward the largest reachable `u`, then
//! backward) can end on the boundary of the admissible region where the next cell admits no
//! `σ` (a switch of the bang-bang profile that the grid cannot follow), and the repairs that
//! follow slow the whole neighbourhood down (on the benchmark's Algorithm 1 motion, 17 %
//! longer). Where rounding leaves no `σ`, the pass takes the largest `σ` of the first node,
//! and the certificate below finds any excess and repairs it.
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
//! jump in `s̈`, the overshoot of the quintic). So the law is **certified** on every cell
//! against the true limits (`retime/certify.rs`): upper bounds of every limited quantity over the
//! whole cell, from the jets of eq. (7) at the ends of parts of the cell, the law's exact
//! Bernstein coefficients, and rigorous bounds of the path's higher derivatives
//! (`retime/bounds.rs`), the parts halved where a bound is not yet below the limit. Where a cell's
//! quantities exceed `1 - 2^-12` of a velocity (or an acceleration) limit at a point, the
//! fraction of the velocity (or acceleration) limits used for the profile at its nodes (and,
//! past a 2 % excess, at their neighbours) is lowered to bring the excess below the profile's
//! own fraction, and the profile is computed again (cells whose law did not change are not
//! certified again); a cell whose certificate does not settle within its budget (2,048 parts,
//! 16 halvings, or three halvings in a row that do not halve a part's gap above its ends'
//! values: rounding allowances, not the chord's error) is lowered as well, by at least 3 %.
//! A limited body point whose velocity and acceleration at a node are below `2^-40` of the
//! size of their terms (a point that stands still) bounds nothing in the profile. The profile
//! is computed with `1 - 2^-8` of the limits to begin with (`1 - 2^-6` at the coarsest
//! automatic resolution: the cubic
//! construction's 1 cell a piece, whose cells are twice as long as at 2, and Algorithm 1's 8,
//! whose parametric speed varies fast near its GC¹ joints), so the certified law keeps a
//! margin.
//!
//! **What holds**: every accepted cell's certified upper bounds are within `1 - 2^-12` of
//! their limits, and its law is proved non-decreasing: the limits hold everywhere on the
//! retimed motion, not only at points (up to the rounding allowances of the certificate: a
//! few thousand `ε` relative on the values at points, `ROUNDING ε` of the sizes of the
//! products in every Bernstein coefficient, as in the quality gate's certificate). A
//! retiming that finds no certified law within 48 rounds is an error
//! ([`Error::RetimeInfeasible`]), never an unchecked accept.
//! [`Retimed::certified_ratios`] gives the certificate's bounds of any cell of any law (a
//! loaded one too).
//!
//! # Resolution and cost
//! [`RetimeLimits::cells_per_piece`] 0 (the default) takes at least
//! [`AUTO_MIN_CELLS_PER_PIECE`] (1) cell a piece and at least [`AUTO_MIN_CELLS`] (1,024) in
//! all, up to [`AUTO_MAX_CELLS_PER_PIECE`] (32) a piece: long motions of the cubic construction
//! (512 segments or more) get 1 cell a piece (their pieces are short against the variation of
//! their quantities; the profile then keeps the larger margin `2^-6`, and the tests' long
//! motions stay within +1.62 % of the independent time-optimal reference), short ones enough
//! cells to stay within a few per cent of time-optimal (the corpus tests: at most +0.63 % for
//! the cubic construction and +1.71 % for Algorithm 1). Algorithm 1's motions take at least
//! [`AUTO_MIN_CELLS_PER_PIECE_QB`] (8) a piece: at its GC¹ joints the parametric speed jumps,
//! and at 2 cells a piece a long motion was 6–10 % slower than time-optimal (the repairs of the
//! cells next to the joints slow the whole motion), at 8 within 3 % (the test's long motion:
//! +2.83 %). The path's second-order jets at the grid's nodes are the same in every pass and
//! every round: [`retime_into_cached`] (and [`retime`]) computes them once a node into caller
//! storage ([`NodeJets`], 328 bytes a node in f64) and the certificate of a cell takes those of
//! its ends; [`retime_into`] (no such storage) computes them at every pass, to the same law.
//! After the first round a pass of the profile computes again only the steps whose inputs a
//! repair changed.
//!
//! The path is evaluated on its *carrier* (`retime/jet.rs`): the curve its Bézier piece lies
//! on, the whole segment for the cubic construction (its two pieces are the halves of one
//! cubic: jets by de Casteljau at degree 3, numerators of eq. (7) of degree 6) and the piece
//! itself for Algorithm 1. A carrier's numerators and their coarse bounds are computed once,
//! for the first of its cells that does not fail at its ends; a quartic carrier's tight bounds
//! over the whole piece too, once, for the first of its cells whose corners the coarse ones do
//! not settle. A part of a cell is tried first with the bound of its corners
//! (`retime/part.rs`: no polynomial of the law; where the ends' lengths alone settle a
//! quantity, not even the corners), then with the hull of the law's polynomials,
//! and computes its own (tight) path bounds only where the law's hull leaves room for them.
//! Nearly every cell of the cubic construction settles at its corners as one part; Algorithm
//! 1's fast-turning pieces need several. The certificates of a
//! round do not depend on each other: with the feature `std`, [`retime_on_threads`] (which
//! [`MotionSpline::retime`](crate::MotionSpline::retime) uses) computes them on all cores,
//! keeps those of the cells that do not pass, and applies the repairs in the order of the
//! cells, so the law is the same bit for bit. Retiming the benchmark's 1,001-pose motion (a
//! borrowed view of it, [`MotionSpline::as_motion`](crate::MotionSpline::as_motion), or the
//! motion itself: a clone of a [`MotionSpline`](crate::MotionSpline) shares its segments) took
//! 5.3 to 5.7 times its construction on one thread for the cubic construction (about 0.93 ms
//! on a 2.6 GHz machine, 10.75 M instructions against the construction's 2.2 M; 3.9 to 4.2
//! times on two cores, which vary most) and about 22 times for Algorithm 1 at its 8 cells a
//! piece (about 17.8 ms, 178.5 M instructions; 15 to 17 times on two cores); BENCHMARKS.md,
//! "Session 12". Of the cubic's 10.75 M instructions the profile, its jets and the law take
//! 4.8 M (about twice the construction), the certificates 6.0 M. The certificate of a cell uses
//! about 14.5 KB of stack in f64 (a fixed stack of 18 parts, their ends kept once; read from
//! the release build's frame sizes: 9.2 KB for the cell, and below it 2.3 KB (cubic) or 3.2 KB
//! (quartic) for the carrier's numerators, or 3.4 KB for a tight bound and 1.75 KB for its
//! quotients).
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

mod binomial;
mod bounds;
mod certify;
mod grid;
mod jet;
mod law;
mod node;
mod part;
mod profile;
mod repair;
mod reparametrize;
mod resolution;
mod retimed;
mod taylor;
#[cfg(feature = "std")]
mod threads;

use certify::*;
use grid::*;
use jet::*;
use node::*;
use profile::*;
use resolution::*;

pub use grid::NodeJets;
#[cfg(feature = "alloc")]
pub use reparametrize::reparametrize;
pub use reparametrize::{Reparametrization, reparametrize_into};
pub use resolution::{
    AUTO_MAX_CELLS_PER_PIECE, AUTO_MIN_CELLS, AUTO_MIN_CELLS_PER_PIECE,
    AUTO_MIN_CELLS_PER_PIECE_QB, MAX_CELLS_PER_PIECE, cells_per_piece, time_knot_count,
};
pub use retimed::Retimed;
#[cfg(feature = "alloc")]
pub use retimed::{OwnedRetimed, RetimedSpline, retime};
#[cfg(feature = "std")]
pub use threads::{MIN_CELLS_PER_THREAD, retime_on_threads};

/// A cell is accepted while the certified upper bound of every quantity stays within this
/// fraction of its limit (`1 - 2^-12`).
const ACCEPT_FRACTION: f64 = 1.0 - 1.0 / 4096.0;
/// Rounds of certification and repair before the retiming gives up.
const MAX_ROUNDS: usize = 48;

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
    /// The body points limited (empty: the moving frame's origin): finite, and within about
    /// 5e143 (f64; f32: 2e9) of the moving frame's origin in each coordinate.
    pub points: &'a [[T; 3]],
    /// The start: at rest (default) or at the motion's own speed.
    pub start: Boundary,
    /// The end: at rest (default) or at the motion's own speed.
    pub end: Boundary,
    /// Grid cells (and time-law pieces) in every Bézier piece of the motion, at most
    /// [`MAX_CELLS_PER_PIECE`]; 0 (the default): automatic, at least
    /// [`AUTO_MIN_CELLS_PER_PIECE`] a piece ([`AUTO_MIN_CELLS_PER_PIECE_QB`] for Algorithm 1)
    /// and at least [`AUTO_MIN_CELLS`] in all, up to
    /// [`AUTO_MAX_CELLS_PER_PIECE`] a piece ([`cells_per_piece`]). More cells are closer to
    /// time-optimal and slower.
    pub cells_per_piece: usize,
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
            cells_per_piece: 0,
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
        // (Their squares and products with rates must not overflow: a point at f64::MAX
        // made every certificate run to its budget, a minute for five poses.)
        let far = (T::ONE / T::MIN_POSITIVE).sqrt() * T::from_f64(1.0 / (1u64 << 32) as f64);
        if self.points.iter().flatten().any(|v| !(v.abs() <= far)) {
            return Err(Error::InvalidLimits {
                reason: "the limited body points must be finite and within 2^-32 / sqrt(MIN_POSITIVE) of the moving frame's origin in each coordinate (about 5e143 in f64, 2e9 in f32)",
            });
        }
        if self.cells_per_piece > MAX_CELLS_PER_PIECE {
            return Err(Error::InvalidLimits {
                reason: "cells_per_piece must be at most 4096 (0: automatic)",
            });
        }
        Ok(())
    }

    fn has_points(&self) -> bool {
        self.speed.is_some() || self.acceleration.is_some()
    }

    /// Whether a limited body point other than the origin needs the rotation's numerators `Q`
    /// in the bounds of the path ([`bounds`]).
    fn needs_rotation(&self) -> bool {
        self.has_points() && !self.points.is_empty()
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
/// these data. Two knots are equal when these five numbers are (the working values of a
/// retiming that a knot also holds are not compared).
#[derive(Clone, Copy, Debug, Default)]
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
    /// The controllable bound `K_k` of the backward pass (the largest `u` from which the
    /// rest of the grid can be run within the limits).
    #[cfg_attr(feature = "serde", serde(skip))]
    ctl: T,
    /// Whether `ctl` is the same as in the round before.
    #[cfg_attr(feature = "serde", serde(skip))]
    ctl_same: bool,
    /// Whether the backward pass found, from `u = ctl` here, the cell's `σ` that reaches the
    /// next node's `ctl` admissible (then the forward pass, arriving at `ctl`, takes it).
    #[cfg_attr(feature = "serde", serde(skip))]
    reach: bool,
    /// The fractions of the velocity and acceleration limits used at the node.
    #[cfg_attr(feature = "serde", serde(skip))]
    kappa: [T; 2],
    /// The factors proposed for `kappa` by the certificates of a round.
    #[cfg_attr(feature = "serde", serde(skip))]
    proposal: [T; 2],
    /// `ṡ`, `s̈` and the cell's `Δτ` of the previous round, and whether the cell starting
    /// here passed its certificate then.
    #[cfg_attr(feature = "serde", serde(skip))]
    old: [T; 3],
    #[cfg_attr(feature = "serde", serde(skip))]
    passed: bool,
    /// The node's largest admissible `u` and the fractions it was found for (a cache across
    /// rounds: it depends on nothing else).
    #[cfg_attr(feature = "serde", serde(skip))]
    cap: [T; 3],
    /// The admissible `σ` at the cap (found with it), if it is finite.
    #[cfg_attr(feature = "serde", serde(skip))]
    cap_sigma: Option<(T, T)>,
    /// The `σ` admissible at the next node along the line from the cap (`None` inside: none),
    /// with the next node's fractions it was found for: the backward pass's first test at the
    /// cap, computed beforehand with the caps where they are computed on several threads.
    #[cfg_attr(feature = "serde", serde(skip))]
    cap_line: Option<CapLine<T>>,
}

/// [`TimeKnot`]'s note of the line from its cap: the `σ` admissible at the next node along it
/// (`None`: none) and the next node's fractions it was found for.
#[derive(Clone, Copy, Debug, Default)]
struct CapLine<T> {
    kappa: [T; 2],
    line: Option<(T, T)>,
}

impl<T: PartialEq> PartialEq for TimeKnot<T> {
    fn eq(&self, o: &Self) -> bool {
        self.tau == o.tau
            && self.t == o.t
            && self.rate == o.rate
            && self.accel == o.accel
            && self.accel_left == o.accel_left
    }
}

impl<T: Real> TimeKnot<T> {
    /// The node's cap and the admissible `σ` there, if they were found for the fractions the
    /// node has now.
    fn cached_cap(&self) -> Option<(T, Option<(T, T)>)> {
        (self.cap[1] == self.kappa[0] && self.cap[2] == self.kappa[1])
            .then_some((self.cap[0], self.cap_sigma))
    }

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

pub(super) fn dot<T: Real>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn norm<T: Real>(v: [T; 3]) -> T {
    dot(&v, &v).sqrt()
}

pub(super) fn cross<T: Real>(a: &[T; 3], b: &[T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

// ---------------------------------------------------------------------------------------
// The quintic Hermite time law.

/// `(s, ṡ, s̈)` at `θ ∈ [0, 1]` of the cell between `k0` and `k1` (exact ends: `s(0) = t_0`,
/// `s(1) = t_1`, `ṡ = 0` where the data say so).
#[inline]
fn hermite<T: Real>(k0: &TimeKnot<T>, k1: &TimeKnot<T>, theta: T) -> [T; 3] {
    // (The formulas below give exactly these there: every other term is a product with 0.)
    if theta == T::ZERO {
        return [k0.t, k0.rate, k0.accel];
    }
    if theta == T::ONE {
        return [k1.t, k1.rate, k1.accel_left];
    }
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

/// Retime `motion` under `limits` into the caller's storage (no allocation): `knots` must
/// hold at least [`time_knot_count`] knots; the time law is written into its first that many
/// and returned.
///
/// See the [module documentation](self) for the method and what it certifies.
///
/// # Errors
/// [`Error::InvalidLimits`], [`Error::CapacityExceeded`], [`Error::RetimeInfeasible`] (an end
/// at the motion's own speed the limits do not allow, limits that leave the speed unbounded,
/// or no certified law within 48 rounds of repairs),
/// [`Error::CurveMeetsExceptionalSpace`].
pub fn retime_into<'k, T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    limits: &RetimeLimits<'_, T>,
    knots: &'k mut [TimeKnot<T>],
) -> Result<&'k [TimeKnot<T>]> {
    retime_into_cached(motion, limits, knots, &mut [])
}

/// [`retime_into`] with storage for the path's jets at the grid's nodes: `jets` must hold at
/// least [`time_knot_count`] entries ([`NodeJets::placeholder`]), or none (then the jets are
/// computed at every pass, as [`retime_into`] does). The same law, bit for bit, in less time:
/// the jets are computed once a node instead of twice a round, and the certificate of a cell
/// takes those of its ends. [`retime`] uses it.
///
/// # Errors
/// As [`retime_into`]; [`Error::CapacityExceeded`] also for a `jets` neither empty nor large
/// enough.
pub fn retime_into_cached<'k, T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    limits: &RetimeLimits<'_, T>,
    knots: &'k mut [TimeKnot<T>],
    jets: &mut [NodeJets<T>],
) -> Result<&'k [TimeKnot<T>]> {
    retime_cached_with(motion, limits, knots, jets, None)
}

/// [`retime_into_cached`] with, where given, a [`repair::Batch`] for the certificates of a
/// round and its storage (one entry a cell).
fn retime_cached_with<'k, T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    limits: &RetimeLimits<'_, T>,
    knots: &'k mut [TimeKnot<T>],
    jets: &mut [NodeJets<T>],
    batch: repair::Batched<'_, '_, T, M>,
) -> Result<&'k [TimeKnot<T>]> {
    limits.validate()?;
    let pieces = 2 * motion.segments().len();
    if pieces == 0 {
        return Err(Error::TooFewPoses { got: 0, need: 2 });
    }
    let n = time_knot_count(motion, limits);
    for capacity in [knots.len(), if jets.is_empty() { n } else { jets.len() }] {
        if capacity < n {
            return Err(Error::CapacityExceeded {
                needed: n,
                capacity,
            });
        }
    }
    let jets = if jets.is_empty() {
        jets
    } else {
        &mut jets[..n]
    };
    for c in jets.iter_mut() {
        c.forget();
    }
    let knots = &mut knots[..n];
    let grid = Grid {
        motion,
        g: cells_per_piece(motion, limits),
        pieces,
        _t: PhantomData,
    };
    let fraction = profile_fraction(&grid);
    for (k, kn) in knots.iter_mut().enumerate() {
        *kn = TimeKnot {
            t: grid.t(k),
            kappa: [fraction; 2],
            ..TimeKnot::default()
        };
    }
    repair::rounds(&grid, limits, knots, jets, batch)?;
    Ok(knots)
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
        // The ends are the data (the one-sided s̈ at the right end), and the formulas tend
        // to them.
        let k1 = TimeKnot {
            accel_left: -2.0,
            ..k1
        };
        assert_eq!(hermite(&k0, &k1, 0.0), [k0.t, k0.rate, k0.accel]);
        assert_eq!(hermite(&k0, &k1, 1.0), [k1.t, k1.rate, -2.0]);
        for (th, end) in [
            (1e-9, hermite(&k0, &k1, 0.0)),
            (1.0 - 1e-9, hermite(&k0, &k1, 1.0)),
        ] {
            let near = hermite(&k0, &k1, th);
            for c in 0..3 {
                assert!((near[c] - end[c]).abs() < 1e-6, "{th} {c} {near:?} {end:?}");
            }
        }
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
