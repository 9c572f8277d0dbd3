//! The default construction (`cubic`): a C² cubic interpolating spline of the Study points in
//! the image space `P^7`, made a motion by eq. (7).
//!
//! The paper's footnote 7 observes that interpolating the image points by a standard spline is
//! easy and that the hard part is to keep the curve on `M6`. Eq. (7) removes that part: applied
//! to any point `a = p + d e` with `p ≠ 0` it gives the pose of the point of `M6` on the line
//! through `a` and the point `(0, p)` of `G^u`, `π(a) = a - (p·d / |p|²)(0, p)` (ERRATA section
//! 4). That projection commutes with every change of the fixed and the moving frame
//! (`a ↦ 𝔖(G) a 𝔖(F)`, eq. (11)) and with a change of the unit of length, so
//!
//! 1. lift every pose to its Study point with `|p| = 1` (eqs. (4), (5)), signs aligned so that
//!    consecutive primal parts have a positive dot product (a frame-invariant choice: unit
//!    quaternion factors keep dot products);
//! 2. interpolate the eight coordinates by a C² cubic spline over the parameters `t_i` (one
//!    tridiagonal solve, O(N));
//! 3. map the curve to poses by eq. (7);
//!
//! gives a motion that is rational (point paths of degree 6, the curve on `M6` of degree 9),
//! C², through every pose, and exactly invariant under changes of both frames (CTI). It needs no
//! conditions (17): pure rotations, pure translations, spherical and planar data all work, and
//! spherical and planar data stay spherical and planar (they span linear subspaces of the image
//! space). Its only degenerate case would be a primal part near zero: aligned consecutive
//! primal parts are at most a right angle apart (their chord stays `1/√2` from 0), so only an
//! overshoot of the spline could get there, and the quality gate would report it, as it reports
//! a motion much faster than its data (parameters spaced very unevenly for the poses).
//!
//! The construction runs in the canonical frame of the data (their mean position at the origin,
//! their unit of length 1) and carries the control points back, which keeps rounding
//! independent of where the data lie.

use crate::construct::algorithm1::check_parameters;
use crate::construct::image::{Canonicalizer, study_frame_of_positions};
use crate::construct::sink::SegmentSink;
use crate::motion::certificate::{LengthScale, quick_bound_squared, quick_bound_squared_packed};
use crate::motion::quality::{gate, rate_floors, settles_whole};
use crate::{Biquaternion, Displacement, Error, FrameChange, Real, Result, Segment, Twist};

/// How one end of a cubic motion is held.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum End<T> {
    /// The first (last) two intervals are one cubic: the third derivative is continuous at
    /// `t_1` (`t_{n-1}`). With three poses and this condition at both ends the curve is the
    /// parabola through them; with two poses, the straight segment. The default (as scipy's
    /// `CubicSpline`).
    #[default]
    NotAKnot,
    /// Zero second derivative of the image curve at the end.
    Natural,
    /// At rest: zero twist at the end (rest-to-rest motions).
    Rest,
    /// This spatial twist at the end, in the user's frame (see [`crate::MotionCurve::twist`]).
    Twist(Twist<T>),
    /// A closed motion: the last pose must equal the first, and the motion is C² across
    /// `t_0 ≡ t_n`. Only at both ends together.
    Periodic,
}

/// The options of the cubic construction.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CubicOptions<T> {
    /// The condition at `t_0`.
    pub start: End<T>,
    /// The condition at `t_n`.
    pub end: End<T>,
    /// For [`End::Periodic`]: how far apart the Study points (`|p| = 1`, data scaled to unit
    /// size) of the first and the last pose may be. Default `1e-9` (f64), `1e-5` (f32).
    pub closure_tolerance: T,
}

impl<T: Real> Default for CubicOptions<T> {
    fn default() -> Self {
        Self::with_ends(End::NotAKnot)
    }
}

impl<T: Real> CubicOptions<T> {
    /// The same condition at both ends.
    #[must_use]
    pub fn with_ends(end: End<T>) -> Self {
        Self {
            start: end,
            end,
            closure_tolerance: T::from_f64(1e-9).max(T::EPSILON * T::from_f64(100.0)),
        }
    }

    /// `true` for a closed motion.
    #[must_use]
    pub fn is_periodic(&self) -> bool {
        self.start == End::Periodic
    }
}

/// Working storage of the cubic construction, one per pose (the no-alloc path takes a slice
/// of them; [`crate::MotionSpline`] allocates its own).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicNode<T> {
    /// The aligned image point (canonical frame).
    point: [T; 8],
    /// The right-hand side, then the slope `y'(t_i)`.
    slope: [T; 8],
    /// The elimination factor of the tridiagonal solve.
    factor: T,
    /// The second solution of the periodic (Sherman–Morrison) solve.
    aux: T,
}

impl<T: Real> CubicNode<T> {
    /// An all-zero node to fill storage.
    #[must_use]
    pub fn placeholder() -> Self {
        Self {
            point: [T::ZERO; 8],
            slope: [T::ZERO; 8],
            factor: T::ZERO,
            aux: T::ZERO,
        }
    }
}

/// The number of segments of a cubic motion through `count` poses: one per interval.
#[must_use]
pub const fn segment_count(count: usize) -> usize {
    count.saturating_sub(1)
}

/// The linear map of Study coordinates into the canonical frame (`y = L(a)`: the frame change,
/// then the dual part divided by the unit of length) and back.
struct Canonical<T> {
    forward: FrameChange<T>,
    back: FrameChange<T>,
    scale: T,
}

impl<T: Real> Canonical<T> {
    fn to_canonical(&self, a: &[T; 8]) -> [T; 8] {
        let mut y = self.forward.apply_array(a);
        let inv = T::ONE / self.scale;
        for v in y[4..].iter_mut() {
            *v *= inv;
        }
        y
    }
    fn to_study(&self, y: &[T; 8]) -> [T; 8] {
        let mut s = *y;
        for v in s[4..].iter_mut() {
            *v *= self.scale;
        }
        self.back.apply_array(&s)
    }
}

/// Build the cubic motion through `poses` at `params` into the caller's `nodes` (one per pose),
/// handing each segment to `emit`. Returns the number of segments.
///
/// # Errors
/// [`Error::TooFewPoses`] (fewer than 2; 4 for a periodic motion),
/// [`Error::CapacityExceeded`] (too few nodes), the parameter errors,
/// [`Error::InvalidOptions`] (periodic at one end only; a non-finite end twist),
/// [`Error::NotClosed`], and the quality gate's [`Error::MotionSwings`] and
/// [`Error::CurveMeetsExceptionalSpace`] (with `limit`).
pub(crate) fn build<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &CubicOptions<T>,
    limit: Option<T>,
    nodes: &mut [CubicNode<T>],
    sink: &mut (impl SegmentSink<T> + ?Sized),
) -> Result<usize> {
    let periodic = options.is_periodic();
    if periodic != (options.end == End::Periodic) {
        return Err(Error::InvalidOptions {
            reason: "a periodic end condition must be given at both ends",
        });
    }
    for end in [options.start, options.end] {
        if let End::Twist(xi) = end
            && !xi.to_array().iter().all(|v| v.is_finite())
        {
            return Err(Error::InvalidOptions {
                reason: "end twists must be finite",
            });
        }
    }
    let need = if periodic { 4 } else { 2 };
    if poses.len() < need {
        return Err(Error::TooFewPoses {
            got: poses.len(),
            need,
        });
    }
    check_parameters(params, poses.len())?;
    if nodes.len() < poses.len() {
        return Err(Error::CapacityExceeded {
            needed: poses.len(),
            capacity: nodes.len(),
        });
    }
    let nodes = &mut nodes[..poses.len()];
    let frame = study_frame_of_positions(poses);
    let length = frame.scale;
    let canonical = Canonical {
        forward: FrameChange::new(&frame.fixed, &frame.moving),
        back: FrameChange::new(&frame.fixed.inverse(), &frame.moving.inverse()),
        scale: frame.scale,
    };
    lift(poses, &Canonicalizer::new(frame), nodes);
    let n = poses.len() - 1;
    // The sign of the loop of a closed motion: the aligned last point is ±(the first).
    let mut sign = T::ONE;
    if periodic {
        let (first, last) = (nodes[0].point, nodes[n].point);
        let dot = (0..4).fold(T::ZERO, |s, k| s + first[k] * last[k]);
        sign = if dot < T::ZERO { -T::ONE } else { T::ONE };
        let distance = (0..8)
            .fold(T::ZERO, |s, k| {
                let d = last[k] - sign * first[k];
                s + d * d
            })
            .sqrt();
        if !(distance <= options.closure_tolerance) {
            return Err(Error::NotClosed {
                distance: distance.to_f64(),
            });
        }
        nodes[n].point = first.map(|v| sign * v);
    }
    let end_slope = |end: End<T>, i: usize| -> [T; 8] {
        match end {
            End::Twist(xi) => slope_of_twist(&poses[i], &xi, &canonical, &nodes[i].point),
            _ => [T::ZERO; 8],
        }
    };
    let (v0, vn) = (end_slope(options.start, 0), end_slope(options.end, n));
    if periodic {
        solve_periodic(params, nodes, sign);
    } else {
        solve_open(params, nodes, options, v0, vn);
    }
    // Back to Study coordinates, points and slopes alike (the map is linear): then every
    // segment's control points are formed there.
    for node in nodes.iter_mut() {
        node.point = canonical.to_study(&node.point);
        node.slope = canonical.to_study(&node.slope);
    }
    // The gate's quick bound of four segments at once (the same numbers as one by one).
    emit_segments::<T, 4>(poses, params, &nodes[..], limit, length, sink)?;
    Ok(n)
}

/// Step 3 for all segments, `L` at a time: their Bézier points, the gate's quick bound of
/// the `L` segments side by side, then each segment filled in place and, where the quick
/// bound does not settle it, gated in full.
fn emit_segments<T: Real, const L: usize>(
    poses: &[Displacement<T>],
    params: &[T],
    nodes: &[CubicNode<T>],
    limit: Option<T>,
    length: T,
    sink: &mut (impl SegmentSink<T> + ?Sized),
) -> Result<()> {
    let n = nodes.len() - 1;
    let scale = LengthScale::new(length);
    let mut i = 0;
    while i < n {
        let count = (n - i).min(L);
        let mut b = [[[T::ZERO; 8]; 4]; L];
        for (c, bc) in b.iter_mut().enumerate().take(count) {
            *bc = hermite_bezier(
                &nodes[i + c],
                &nodes[i + c + 1],
                params[i + c],
                params[i + c + 1],
            );
        }
        let quick = match limit {
            Some(_) if count == L => quick_bound_squared_packed(&b, &scale),
            Some(_) => core::array::from_fn(|c| {
                (c < count)
                    .then(|| quick_bound_squared(&b[c], &scale))
                    .flatten()
            }),
            None => [None; L],
        };
        for c in 0..count {
            let j = i + c;
            let (t0, t1) = (params[j], params[j + 1]);
            sink.put(
                j,
                |s| fill_segment(s, &b[c], t0, t1),
                |s| match limit {
                    Some(limit) => {
                        let floors = rate_floors(s.knots, poses, params, length);
                        if settles_whole(quick[c], s.knots, limit, &floors) {
                            Ok(())
                        } else {
                            gate(s, j, limit, length, floors)
                        }
                    }
                    None => Ok(()),
                },
            )?;
        }
        i += count;
    }
    Ok(())
}

/// Step 1: the image points of the poses in the canonical frame, `|p| = 1`, consecutive primal
/// parts with positive dot products.
fn lift<T: Real>(poses: &[Displacement<T>], frame: &Canonicalizer<T>, nodes: &mut [CubicNode<T>]) {
    let mut previous: Option<[T; 8]> = None;
    for (pose, node) in poses.iter().zip(nodes.iter_mut()) {
        let mut y = Biquaternion::from_displacement(&frame.apply(pose)).to_array();
        if let Some(q) = previous
            && (0..4).fold(T::ZERO, |s, k| s + q[k] * y[k]) < T::ZERO
        {
            y = y.map(|v| -v);
        }
        node.point = y;
        previous = Some(y);
    }
}

/// The derivative of the canonical image point at a pose for the spatial twist `xi` (user
/// frame): for a unit Study point `a` on `M6` the spatial twist is `2 ā' a` (a pure vector
/// biquaternion `Ξ`, [`crate::MotionCurve::twist`]), so `a' = -½ a Ξ`; the canonical map is
/// linear, and the sign follows the aligned representative `y`.
fn slope_of_twist<T: Real>(
    pose: &Displacement<T>,
    xi: &Twist<T>,
    canonical: &Canonical<T>,
    y: &[T; 8],
) -> [T; 8] {
    let a = Biquaternion::from_displacement(pose);
    let w = xi.angular;
    let v = xi.linear;
    let big_xi = Biquaternion::from_array([T::ZERO, w[0], w[1], w[2], T::ZERO, v[0], v[1], v[2]]);
    let da = (a * big_xi).scale(-T::HALF).to_array();
    let ya = canonical.to_canonical(&a.to_array());
    let dot = (0..4).fold(T::ZERO, |s, k| s + ya[k] * y[k]);
    let dy = canonical.to_canonical(&da);
    if dot < T::ZERO { dy.map(|x| -x) } else { dy }
}

/// `h_i = t_{i+1} - t_i` and `δ_i = (y_{i+1} - y_i) / h_i`, coordinate `c`.
fn chord<T: Real>(params: &[T], nodes: &[CubicNode<T>], i: usize) -> (T, [T; 8]) {
    let h = params[i + 1] - params[i];
    let inv = T::ONE / h;
    let (a, b) = (&nodes[i].point, &nodes[i + 1].point);
    (h, core::array::from_fn(|c| (b[c] - a[c]) * inv))
}

/// One row `a k_{i-1} + b k_i + c k_{i+1} = r` of the slope equations.
struct Row<T> {
    a: T,
    b: T,
    c: T,
    r: [T; 8],
}

/// The interior row `i` (C² at `t_i`):
/// `h_i k_{i-1} + 2 (h_{i-1} + h_i) k_i + h_{i-1} k_{i+1} = 3 (h_i δ_{i-1} + h_{i-1} δ_i)`.
fn interior<T: Real>(h0: T, d0: &[T; 8], h1: T, d1: &[T; 8]) -> Row<T> {
    let three = T::from_f64(3.0);
    Row {
        a: h1,
        b: T::TWO * (h0 + h1),
        c: h0,
        r: core::array::from_fn(|k| three * (h1 * d0[k] + h0 * d1[k])),
    }
}

/// The slopes of an open spline (steps 2), written to `nodes[i].slope`: the tridiagonal system
/// of the interior rows and the two end conditions, by elimination without pivoting (the
/// interior rows are diagonally dominant; a not-a-knot row is eliminated into its neighbour).
fn solve_open<T: Real>(
    params: &[T],
    nodes: &mut [CubicNode<T>],
    options: &CubicOptions<T>,
    v0: [T; 8],
    vn: [T; 8],
) {
    let n = nodes.len() - 1;
    let three = T::from_f64(3.0);
    let not_a_knot = |e: End<T>| e == End::NotAKnot && n >= 2;
    if n == 2 && not_a_knot(options.start) && not_a_knot(options.end) {
        // The parabola through the three points (both not-a-knot conditions coincide).
        let ((h0, d0), (h1, d1)) = (chord(params, nodes, 0), chord(params, nodes, 1));
        let inv = T::ONE / (h0 + h1);
        for c in 0..8 {
            let mid = (h1 * d0[c] + h0 * d1[c]) * inv;
            let curv = T::TWO * (d1[c] - d0[c]) * inv;
            nodes[0].slope[c] = mid - h0 * curv;
            nodes[1].slope[c] = mid;
            nodes[2].slope[c] = mid + h1 * curv;
        }
        return;
    }
    let row = |nodes: &[CubicNode<T>], i: usize| -> Row<T> {
        if i == 0 {
            let (h0, d0) = chord(params, nodes, 0);
            match options.start {
                End::NotAKnot if n >= 2 => {
                    let (h1, d1) = chord(params, nodes, 1);
                    let s = h0 + h1;
                    Row {
                        a: T::ZERO,
                        b: h1,
                        c: s,
                        r: core::array::from_fn(|k| {
                            ((h0 + T::TWO * s) * h1 * d0[k] + h0 * h0 * d1[k]) / s
                        }),
                    }
                }
                End::NotAKnot | End::Natural => Row {
                    a: T::ZERO,
                    b: T::TWO,
                    c: T::ONE,
                    r: d0.map(|v| three * v),
                },
                _ => Row {
                    a: T::ZERO,
                    b: T::ONE,
                    c: T::ZERO,
                    r: v0,
                },
            }
        } else if i == n {
            let (h1, d1) = chord(params, nodes, n - 1);
            match options.end {
                End::NotAKnot if n >= 2 => {
                    let (h0, d0) = chord(params, nodes, n - 2);
                    let s = h0 + h1;
                    Row {
                        a: s,
                        b: h0,
                        c: T::ZERO,
                        r: core::array::from_fn(|k| {
                            (h1 * h1 * d0[k] + (T::TWO * s + h1) * h0 * d1[k]) / s
                        }),
                    }
                }
                End::NotAKnot | End::Natural => Row {
                    a: T::ONE,
                    b: T::TWO,
                    c: T::ZERO,
                    r: d1.map(|v| three * v),
                },
                _ => Row {
                    a: T::ZERO,
                    b: T::ONE,
                    c: T::ZERO,
                    r: vn,
                },
            }
        } else {
            let (h0, d0) = chord(params, nodes, i - 1);
            let (h1, d1) = chord(params, nodes, i);
            interior(h0, &d0, h1, &d1)
        }
    };
    // Forward elimination: factor_i = c_i / m_i, slope_i = (r_i - a_i slope_{i-1}) / m_i with
    // the pivot m_i = b_i - a_i factor_{i-1}.
    for i in 0..=n {
        let Row { a, b, c, r } = row(nodes, i);
        let (f_prev, s_prev) = if i == 0 {
            (T::ZERO, [T::ZERO; 8])
        } else {
            (nodes[i - 1].factor, nodes[i - 1].slope)
        };
        let inv = T::ONE / (b - a * f_prev);
        nodes[i].factor = c * inv;
        nodes[i].slope = core::array::from_fn(|k| (r[k] - a * s_prev[k]) * inv);
    }
    // Back substitution.
    for i in (0..n).rev() {
        let (f, next) = (nodes[i].factor, nodes[i + 1].slope);
        for k in 0..8 {
            nodes[i].slope[k] -= f * next[k];
        }
    }
}

/// The slopes of a closed spline (`y_n = sign · y_0`, `k_n = sign · k_0`): the cyclic
/// tridiagonal system of the interior rows at `t_0 … t_{n-1}`, by Sherman–Morrison (two
/// tridiagonal solves).
fn solve_periodic<T: Real>(params: &[T], nodes: &mut [CubicNode<T>], sign: T) {
    let m = nodes.len() - 1; // unknowns k_0 … k_{m-1}
    let (h_last, d_last) = chord(params, nodes, m - 1);
    let row = |nodes: &[CubicNode<T>], i: usize| -> Row<T> {
        let (h1, d1) = chord(params, nodes, i);
        if i == 0 {
            // The left neighbour of t_0 is t_{m-1} on the loop: h_{-1} = h_{m-1},
            // δ_{-1} = sign · δ_{m-1}, k_{-1} = sign · k_{m-1} (the corner entry).
            let d0 = d_last.map(|v| sign * v);
            interior(h_last, &d0, h1, &d1)
        } else {
            let (h0, d0) = chord(params, nodes, i - 1);
            interior(h0, &d0, h1, &d1)
        }
    };
    let first = row(nodes, 0);
    let last = row(nodes, m - 1);
    // Corners: A[0][m-1] = α (k_{-1} = sign k_{m-1}), A[m-1][0] = β (k_m = sign k_0).
    let alpha = sign * first.a;
    let beta = sign * last.c;
    let gamma = -first.b;
    // A' = A - u vᵀ with u = (γ, 0, …, 0, β), v = (1, 0, …, 0, α/γ): A' is tridiagonal with
    // b_0' = b_0 - γ and b_{m-1}' = b_{m-1} - αβ/γ. Solve A' x = r and A' z = u.
    for i in 0..m {
        let Row { a, b, c, r } = row(nodes, i);
        let (a, c) = (
            if i == 0 { T::ZERO } else { a },
            if i + 1 == m { T::ZERO } else { c },
        );
        let b = if i == 0 {
            b - gamma
        } else if i + 1 == m {
            b - alpha * beta / gamma
        } else {
            b
        };
        let u = if i == 0 {
            gamma
        } else if i + 1 == m {
            beta
        } else {
            T::ZERO
        };
        let (f_prev, s_prev, z_prev) = if i == 0 {
            (T::ZERO, [T::ZERO; 8], T::ZERO)
        } else {
            (nodes[i - 1].factor, nodes[i - 1].slope, nodes[i - 1].aux)
        };
        let inv = T::ONE / (b - a * f_prev);
        nodes[i].factor = c * inv;
        nodes[i].slope = core::array::from_fn(|k| (r[k] - a * s_prev[k]) * inv);
        nodes[i].aux = (u - a * z_prev) * inv;
    }
    for i in (0..m - 1).rev() {
        let (f, next, znext) = (nodes[i].factor, nodes[i + 1].slope, nodes[i + 1].aux);
        for k in 0..8 {
            nodes[i].slope[k] -= f * next[k];
        }
        nodes[i].aux -= f * znext;
    }
    // k = x - z (v·x) / (1 + v·z).
    let ratio = alpha / gamma;
    let vz = nodes[0].aux + ratio * nodes[m - 1].aux;
    let inv = T::ONE / (T::ONE + vz);
    let vx: [T; 8] =
        core::array::from_fn(|k| (nodes[0].slope[k] + ratio * nodes[m - 1].slope[k]) * inv);
    for node in nodes[..m].iter_mut() {
        let z = node.aux;
        for k in 0..8 {
            node.slope[k] -= z * vx[k];
        }
    }
    nodes[m].slope = nodes[0].slope.map(|v| sign * v);
}

/// Step 3: the segment over `[t_i, t_{i+1}]` of two nodes (in Study coordinates): the cubic
/// Hermite piece as Bézier points `y_i, y_i + h k_i / 3, y_{i+1} - h k_{i+1} / 3, y_{i+1}`
/// ([`hermite_bezier`]), stored by [`Segment::set_cubic`] (two halves at degree 3).
fn fill_segment<T: Real>(out: &mut Segment<T>, b: &[[T; 8]; 4], t0: T, t1: T) {
    out.set_cubic(b, t0, t1);
}

/// The cubic Hermite piece over `[t0, t1]` of two nodes as Bézier points
/// `y_0, y_0 + h k_0 / 3, y_1 - h k_1 / 3, y_1`.
fn hermite_bezier<T: Real>(left: &CubicNode<T>, right: &CubicNode<T>, t0: T, t1: T) -> [[T; 8]; 4] {
    let third = (t1 - t0) / T::from_f64(3.0);
    let (y0, k0, y1, k1) = (&left.point, &left.slope, &right.point, &right.slope);
    [
        *y0,
        core::array::from_fn(|c| y0[c] + third * k0[c]),
        core::array::from_fn(|c| y1[c] - third * k1[c]),
        *y1,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_nodes(ys: &[f64]) -> Vec<CubicNode<f64>> {
        ys.iter()
            .map(|&y| CubicNode {
                point: [1.0, y, y * y, 0.0, 0.0, 0.0, 0.0, 0.0],
                ..CubicNode::placeholder()
            })
            .collect()
    }

    /// A cubic polynomial is reproduced by the not-a-knot spline (its third derivative is
    /// continuous everywhere), a quadratic by the parabola of three points.
    #[test]
    fn not_a_knot_reproduces_cubics() {
        let ts = [0.0, 0.7, 1.5, 2.0, 3.1, 4.0];
        let f = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t - 0.25 * t * t * t;
        let df = |t: f64| -2.0 + t - 0.75 * t * t;
        let mut nodes: Vec<CubicNode<f64>> = ts
            .iter()
            .map(|&t| CubicNode {
                point: [f(t); 8],
                ..CubicNode::placeholder()
            })
            .collect();
        solve_open(
            &ts,
            &mut nodes,
            &CubicOptions::default(),
            [0.0; 8],
            [0.0; 8],
        );
        for (t, node) in ts.iter().zip(&nodes) {
            assert!(
                (node.slope[3] - df(*t)).abs() < 1e-12,
                "{} vs {}",
                node.slope[3],
                df(*t)
            );
        }
        let ts3 = [0.0, 0.4, 1.0];
        let mut three = line_nodes(&ts3);
        solve_open(
            &ts3,
            &mut three,
            &CubicOptions::default(),
            [0.0; 8],
            [0.0; 8],
        );
        for (t, node) in ts3.iter().zip(&three) {
            assert!((node.slope[2] - 2.0 * t).abs() < 1e-13);
            assert!((node.slope[1] - 1.0).abs() < 1e-13);
        }
    }

    /// The periodic spline of samples of a periodic function has its derivative's samples
    /// (closely), and the anti-periodic sign is carried.
    #[test]
    fn periodic_slopes_follow_the_loop() {
        let n = 40;
        let ts: Vec<f64> = (0..=n)
            .map(|i| i as f64 / n as f64 * core::f64::consts::TAU)
            .collect();
        for sign in [1.0, -1.0] {
            let f = |t: f64| if sign > 0.0 { t.sin() } else { (t / 2.0).sin() };
            let df = |t: f64| {
                if sign > 0.0 {
                    t.cos()
                } else {
                    0.5 * (t / 2.0).cos()
                }
            };
            let mut nodes: Vec<CubicNode<f64>> = ts
                .iter()
                .map(|&t| CubicNode {
                    point: [f(t); 8],
                    ..CubicNode::placeholder()
                })
                .collect();
            nodes[n].point = nodes[0].point.map(|v| sign * v);
            solve_periodic(&ts, &mut nodes, sign);
            for (t, node) in ts.iter().zip(&nodes) {
                assert!((node.slope[0] - df(*t)).abs() < 1e-4, "{sign}: {t}");
            }
            assert_eq!(nodes[n].slope[0], sign * nodes[0].slope[0]);
        }
    }
}
