//! Algorithm 1: the GC¹ (by default C¹) spline of quartic QB-curves on a hyperquadric.
//!
//! Given points `A_0 … A_n` on a quadric with parameters `t_0 < … < t_n` (`n` even, `n ≥ 4`),
//! Algorithm 1 of the paper builds `n/2` QB-curves (Definition 2):
//! 1. the conics `C_{2i,2i+2,2i+4}` (Definition 1) for `i = 0 … n/2 - 2`;
//! 2. on each, the inner control points `A_{i,3} = C(s_{i,3})` and `A_{i+1,1} = C(s_{i+1,1})`
//!    at the design parameters `t_{2i+1} < s_{i,3} < t_{2i+2} < s_{i+1,1} < t_{2i+3}`
//!    (ERRATA E8);
//! 3. the end control points `A_{0,1}`, `A_{n/2-1,3}`;
//! 4. segment `i`: the QB-curve of `A_{2i}, A_{i,1}, A_{2i+1}, A_{i,3}, A_{2i+2}` with the
//!    parameters `t_{2i}, t_{2i+1}, t_{2i+2}`.
//!
//! Theorem 4: the spline interpolates every `A_i` at `t_i`, is GC¹ at the joints `A_{2i+2}` and
//! C^∞ elsewhere. Each joint and segment is checked with the conditions (17) (ERRATA E5) as
//! it is built, in one pass that reads every point once.
//!
//! **Defaults and extensions** (not in the paper, all local and projectively invariant):
//! - `s_{i,3}` is the midpoint of `(t_{2i+1}, t_{2i+2})`;
//! - with [`Continuity::C1`] `s_{i+1,1}` is the C¹ partner of `s_{i,3}` ([`c1_partner`]), which
//!   makes the velocity, not only the tangent, continuous at the joint; with
//!   [`Continuity::Gc1`] it is the midpoint of `(t_{2i+2}, t_{2i+3})`;
//! - the end control points are `C_{0,2,4}((t_0 + t_1)/2)` and
//!   `C_{n-4,n-2,n}((t_{n-1} + t_n)/2)`;
//! - `n = 2` (three points): one QB-curve whose inner control points lie on the conic through
//!   the three points, at `(t_0 + t_1)/2` and `(t_1 + t_2)/2`;
//! - odd `n`: a point is inserted at `t* = (t_{n-1} + t_n)/2` on the conic through
//!   `A_{n-2}, A_{n-1}, A_n` (parameters `t_{n-2}, t_{n-1}, t_n`), making the count even; the
//!   curve still passes through every given point, and design parameters count joints of the
//!   extended sequence.

use crate::error::{Point, Relation};
use crate::geometry::quadric::norm;
use crate::{Conic, Error, QbCurve, Quadric, Real, Result};

/// Which continuity the default design parameters give at the joints `A_{2i+2}`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Continuity {
    /// Continuous velocity: `s_{i+1,1}` is the C¹ partner of `s_{i,3}` (the default).
    #[default]
    #[cfg_attr(feature = "serde", serde(rename = "C1"))]
    C1,
    /// The paper's plain GC¹ (common tangent): `s_{i+1,1}` is the midpoint of
    /// `(t_{2i+2}, t_{2i+3})`.
    #[cfg_attr(feature = "serde", serde(rename = "GC1"))]
    Gc1,
}

/// The default relative tolerance of the conditions (17): `1e-9` (f64) or `1e-5` (f32).
#[must_use]
pub fn default_condition_tolerance<T: Real>() -> T {
    T::from_f64(1e-9).max(T::EPSILON * T::from_f64(100.0))
}

/// The design choices of Algorithm 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplineOptions<'a, T> {
    /// Continuity of the defaults.
    pub continuity: Continuity,
    /// Per joint `i`, `[s_{i,3}, s_{i+1,1}]`; `None` for the defaults.
    pub design_parameters: Option<&'a [[T; 2]]>,
    /// Relative tolerance of the conditions (17).
    pub tolerance: T,
}

impl<T: Real> Default for SplineOptions<'_, T> {
    fn default() -> Self {
        Self {
            continuity: Continuity::C1,
            design_parameters: None,
            tolerance: default_condition_tolerance(),
        }
    }
}

/// The C¹ partner `s_{i+1,1}` of the design parameter `σ = s_{i,3}` at a joint with the five
/// parameters `knots = [t_{2i}, …, t_{2i+4}]` (ERRATA, "Joint analysis"):
/// `s_{i+1,1} = (T2 + y T4)/(1 + y)`, `y = X(u2) Y(v2) / X(σ)`, `X(s) = (s - T0)/(T2 - s)`,
/// `Y(s) = (s - T2)/(T4 - s)`. With it the twists on both sides of the joint are equal, for
/// any data. For `σ ∈ (t_{2i+1}, t_{2i+2})` the partner lies in `(t_{2i+2}, t_{2i+3})`.
///
/// ```
/// // Uniform parameters: the symmetric choice.
/// let s = study_core::construct::algorithm1::c1_partner([0.0, 1.0, 2.0, 3.0, 4.0], 1.5);
/// assert!((s - 2.5f64).abs() < 1e-15);
/// ```
#[must_use]
pub fn c1_partner<T: Real>(knots: [T; 5], sigma: T) -> T {
    let [t0, u2, t2, v2, t4] = knots;
    let x = |s: T| (s - t0) / (t2 - s);
    let y_of = |s: T| (s - t2) / (t4 - s);
    let y = x(u2) * y_of(v2) / x(sigma);
    (t2 + y * t4) / (T::ONE + y)
}

/// The number of QB segments Algorithm 1 builds for `count` points (`count ≥ 3`):
/// `⌈(count - 1)/2⌉`.
#[must_use]
pub const fn segment_count(count: usize) -> usize {
    count / 2
}

/// The number of joints (design-parameter pairs) for `count` points.
#[must_use]
pub const fn joint_count(count: usize) -> usize {
    segment_count(count).saturating_sub(1)
}

/// A sequence of points on a quadric, indexed `0 … len - 1`: a slice, or points computed on
/// demand (the motion computes Study points from poses without storing them).
pub trait PointSequence<T, const D: usize> {
    /// The number of points.
    fn len(&self) -> usize;
    /// `true` if there are no points.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Point `k < len()`.
    fn point(&self, k: usize) -> [T; D];
}

impl<T: Copy, const D: usize> PointSequence<T, D> for [[T; D]] {
    fn len(&self) -> usize {
        <[[T; D]]>::len(self)
    }
    fn point(&self, k: usize) -> [T; D] {
        self[k]
    }
}

/// The data of Algorithm 1 with the odd-count extension applied, read once per point: the
/// last few points are kept (Algorithm 1 reads points `2i - 1 … 2i + 4` around segment `i`,
/// some several times), and each is checked when it is first read.
struct Data<'a, T, P: ?Sized, const D: usize> {
    points: &'a P,
    knots: &'a [T],
    /// The parameter `t*` of the point inserted for an odd count, known from the start.
    inserted_knot: Option<T>,
    /// The inserted point itself, computed when the last segment needs it.
    inserted: Option<[T; D]>,
    recent: [(usize, [T; D]); RECENT],
}

/// Points kept by [`Data`].
const RECENT: usize = 8;

impl<T: Real, P: PointSequence<T, D> + ?Sized, const D: usize> Data<'_, T, P, D> {
    fn len(&self) -> usize {
        self.points.len() + usize::from(self.inserted_knot.is_some())
    }
    /// The index of the inserted point, if any.
    fn inserted_at(&self) -> Option<usize> {
        self.inserted_knot.map(|_| self.points.len() - 1)
    }
    /// The index in `points` of data point `k` (not the inserted one).
    fn source(&self, k: usize) -> usize {
        match self.inserted_at() {
            Some(at) if k > at => k - 1,
            _ => k,
        }
    }
    fn point(&mut self, k: usize) -> Result<[T; D]> {
        if self.inserted_at() == Some(k) {
            return self.inserted.ok_or(Error::InvalidData {
                reason: "the inserted point was read before it was built",
            });
        }
        let slot = k % RECENT;
        if self.recent[slot].0 == k {
            return Ok(self.recent[slot].1);
        }
        let source = self.source(k);
        let p = self.points.point(source);
        if !p.iter().all(|v| v.is_finite()) || norm(&p) == T::ZERO {
            return Err(Error::NonFinitePose { pose: source });
        }
        self.recent[slot] = (k, p);
        Ok(p)
    }
    fn knot(&self, k: usize) -> T {
        match (self.inserted_at(), self.inserted_knot) {
            (Some(at), Some(t)) if k == at => t,
            _ => self.knots[self.source(k)],
        }
    }
    /// `(t_a + t_b) / 2`.
    fn midpoint(&self, a: usize, b: usize) -> T {
        (self.knot(a) + self.knot(b)) * T::HALF
    }
    fn origin(&self, k: usize) -> Point {
        if self.inserted_at() == Some(k) {
            Point::Inserted
        } else {
            Point::Pose(self.source(k))
        }
    }
    /// The conic through the data points `idx`.
    fn conic<Q: Quadric<T, D>>(&mut self, q: &Q, idx: [usize; 3], tol: T) -> Result<Conic<T, D>> {
        let points = [
            self.point(idx[0])?,
            self.point(idx[1])?,
            self.point(idx[2])?,
        ];
        Conic::new(q, points, idx.map(|i| self.knot(i)), tol).map_err(|e| match e {
            Error::Conjugate {
                first,
                second,
                relation,
            } => Error::Conjugate {
                first: remap(first, &idx, self),
                second: remap(second, &idx, self),
                relation,
            },
            other => other,
        })
    }
}

fn remap<T: Real, P: PointSequence<T, D> + ?Sized, const D: usize>(
    p: Point,
    idx: &[usize; 3],
    d: &Data<'_, T, P, D>,
) -> Point {
    match p {
        Point::Pose(j) => d.origin(idx[j]),
        other => other,
    }
}

/// The square root of the smallest positive normal number: ~1.5e-154 (f64), ~1.1e-19 (f32).
fn min_spacing<T: Real>() -> T {
    T::MIN_POSITIVE.sqrt()
}

/// Validate count, finiteness and strict monotonicity of the parameters (neighbours at
/// least 8 ulps and `sqrt(MIN_POSITIVE)` apart).
pub(crate) fn check_parameters<T: Real>(knots: &[T], count: usize) -> Result<()> {
    if knots.len() != count {
        return Err(Error::LengthMismatch {
            expected: count,
            got: knots.len(),
        });
    }
    for (i, t) in knots.iter().enumerate() {
        if !t.is_finite() {
            return Err(Error::NonFiniteParameter { index: i });
        }
        if i > 0 && !(*t > knots[i - 1]) {
            return Err(Error::ParametersNotIncreasing { index: i });
        }
        // Neighbours must be resolvable: a spacing below 8 ulps of the parameters, or below
        // the square root of the smallest normal number, leaves no digits for the local
        // parameter and overflows derivatives.
        if i > 0 {
            let h = *t - knots[i - 1];
            let floor = (T::EPSILON * T::from_f64(8.0) * t.abs().max(knots[i - 1].abs()))
                .max(min_spacing::<T>());
            if !(h >= floor) {
                return Err(Error::ParametersNotIncreasing { index: i });
            }
        }
    }
    Ok(())
}

/// Run Algorithm 1 on `points` (on the quadric `quadric`) with parameters `knots`, handing
/// every QB-curve to `emit(segment_index, curve)` as soon as it is built: no allocation, and
/// the caller decides where segments go. Returns the number of segments.
///
/// `end_points`, if given, are `A_{0,1}` and `A_{n/2-1,3}`.
///
/// # Errors
/// [`Error::TooFewPoses`] (fewer than 3 points), [`Error::LengthMismatch`],
/// [`Error::NonFiniteParameter`], [`Error::ParametersNotIncreasing`],
/// [`Error::DesignParameterOutOfRange`], [`Error::Conjugate`] (a condition of (17), naming the
/// two points), and whatever `emit` returns.
pub fn algorithm1<T: Real, Q: Quadric<T, D>, P: PointSequence<T, D> + ?Sized, const D: usize>(
    quadric: &Q,
    points: &P,
    knots: &[T],
    options: &SplineOptions<'_, T>,
    end_points: Option<[[T; D]; 2]>,
    mut emit: impl FnMut(usize, QbCurve<T, D>) -> Result<()>,
) -> Result<usize> {
    if points.len() < 3 {
        return Err(Error::TooFewPoses {
            got: points.len(),
            need: 3,
        });
    }
    check_parameters(knots, points.len())?;
    if let Some(e) = end_points {
        for (k, p) in e.iter().enumerate() {
            if !p.iter().all(|v| v.is_finite()) || norm(p) == T::ZERO {
                return Err(Error::NonFinitePose { pose: k });
            }
        }
    }
    let tol = options.tolerance;
    let n0 = points.len() - 1;
    let mut data = Data {
        points,
        knots,
        inserted_knot: (n0 % 2 == 1).then(|| (knots[n0 - 1] + knots[n0]) * T::HALF),
        inserted: None,
        recent: [(usize::MAX, [T::ZERO; D]); RECENT],
    };
    let n = data.len() - 1;
    let segments = n / 2;
    let joints = segments - 1;
    // Design parameters, validated.
    if let Some(dp) = options.design_parameters
        && dp.len() != joints
    {
        return Err(Error::LengthMismatch {
            expected: joints,
            got: dp.len(),
        });
    }
    let design = |data: &Data<'_, T, P, D>, j: usize| -> Result<[T; 2]> {
        let k = |m: usize| data.knot(2 * j + m);
        let s = match options.design_parameters {
            Some(dp) => dp[j],
            None => {
                let s3 = (k(1) + k(2)) * T::HALF;
                let mid = (k(2) + k(3)) * T::HALF;
                let s1 = match options.continuity {
                    Continuity::C1 => {
                        let s = c1_partner([k(0), k(1), k(2), k(3), k(4)], s3);
                        // In exact arithmetic the partner lies inside (t_{2i+2}, t_{2i+3});
                        // if rounding puts it on a knot, the midpoint keeps the motion GC¹.
                        if s > k(2) && s < k(3) { s } else { mid }
                    }
                    Continuity::Gc1 => mid,
                };
                [s3, s1]
            }
        };
        if !(s[0] > k(1) && s[0] < k(2) && s[0].is_finite()) {
            return Err(Error::DesignParameterOutOfRange {
                joint: j,
                which: 3,
                value: s[0].to_f64(),
            });
        }
        if !(s[1] > k(2) && s[1] < k(3) && s[1].is_finite()) {
            return Err(Error::DesignParameterOutOfRange {
                joint: j,
                which: 1,
                value: s[1].to_f64(),
            });
        }
        Ok(s)
    };
    // Steps 1-4 in one pass, one segment at a time: the conic of joint i (step 1, checked
    // for regularity: conditions (17) (i)) gives A_{i,3} of segment i and A_{i+1,1} of
    // segment i + 1 (step 2); the end conics give A_{0,1} and A_{n/2-1,3} (step 3).
    let mut previous: Option<(Conic<T, D>, T)> = None;
    for i in 0..segments {
        let last = i + 1 == segments;
        if last && data.inserted_knot.is_some() {
            // Odd count: the point at t* on the conic through the last three given points.
            let conic = data.conic(quadric, [n - 3, n - 2, n], tol)?;
            data.inserted = Some(conic.eval(data.knot(n - 1)));
        }
        let (a1, a3) = if segments == 1 {
            let conic = data.conic(quadric, [0, 1, 2], tol)?;
            match end_points {
                Some(e) => (e[0], e[1]),
                None => (
                    conic.eval(data.midpoint(0, 1)),
                    conic.eval(data.midpoint(1, 2)),
                ),
            }
        } else {
            let next = if last {
                None
            } else {
                let conic = data.conic(quadric, [2 * i, 2 * i + 2, 2 * i + 4], tol)?;
                Some((conic, design(&data, i)?))
            };
            let a1 = match (end_points, &previous, &next) {
                (Some(e), _, _) if i == 0 => e[0],
                (_, Some((conic, s1)), _) => conic.eval(*s1),
                (_, None, Some((conic, _))) => conic.eval(data.midpoint(0, 1)),
                _ => unreachable_segment()?,
            };
            let a3 = match (end_points, &previous, &next) {
                (_, _, Some((conic, s))) => conic.eval(s[0]),
                (Some(e), _, None) => e[1],
                (None, Some((conic, _)), None) => conic.eval(data.midpoint(n - 1, n)),
                _ => unreachable_segment()?,
            };
            previous = next.map(|(conic, s)| (conic, s[1]));
            (a1, a3)
        };
        let idx = [2 * i, 2 * i + 1, 2 * i + 2];
        let pts = [
            data.point(idx[0])?,
            a1,
            data.point(idx[1])?,
            a3,
            data.point(idx[2])?,
        ];
        let curve =
            QbCurve::new(quadric, pts, idx.map(|k| data.knot(k)), tol).map_err(|e| match e {
                Error::Conjugate { first, second, .. } => {
                    let name = |p: Point| match p {
                        Point::Control { index, .. } if index % 2 == 0 => {
                            data.origin(idx[index / 2])
                        }
                        Point::Control { index, .. } => Point::Control { segment: i, index },
                        other => other,
                    };
                    let (first, second) = (name(first), name(second));
                    Error::Conjugate {
                        first,
                        second,
                        relation: Relation::Construction,
                    }
                }
                other => other,
            })?;
        emit(i, curve)?;
    }
    Ok(segments)
}

/// A case the structure of Algorithm 1 rules out (every segment but the first has a
/// previous joint, every segment but the last a next one): an error rather than a panic.
fn unreachable_segment<T>() -> Result<T> {
    Err(Error::InvalidData {
        reason: "internal: a segment of Algorithm 1 without its conic",
    })
}
