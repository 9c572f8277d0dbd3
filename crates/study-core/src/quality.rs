//! How good a built motion is: closeness to the exceptional 3-space `G^u` and the largest
//! speed relative to the chord, so that a bad motion is seen before it is run.
//!
//! Near-degenerate data (conditions (17) barely met) give curves that pass close to `G^u`,
//! where the translation of the motion grows without bound: the motion swings far away
//! between the poses. Both figures below detect that.

use crate::motion::{matrix_of, spatial_twist, translation_part};
use crate::{Error, Real, Result, Segment};

/// The quality of one segment (or, aggregated, of a motion).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Quality<T> {
    /// The smallest `|p(t)| / |c(t)|` (primal part over the whole Study point, both
    /// Euclidean norms) along the segment, divided by the smallest value at its three knots:
    /// about 1 for a well-behaved motion, tending to 0 as the curve approaches `G^u`.
    pub exceptional_margin: T,
    /// The largest speed along each knot interval times the interval's length, divided by
    /// the chord between its end poses; speed and chord combine the rotation (radians) and
    /// the translation of the moving origin divided by the length scale `L`. About 1 to 2
    /// for a well-behaved motion; large when the motion swings away between the poses.
    pub speed_ratio: T,
    /// The parameter at which `speed_ratio` is reached.
    pub worst_parameter: T,
}

/// The default limit of [`crate::MotionOptions::max_speed_ratio`]: 25. Well-behaved
/// segments measure 1 to 4 (a constant screw: 1.5); segments that loop measure 100 and more.
pub const DEFAULT_MAX_SPEED_RATIO: f64 = 25.0;

impl<T: Real> Segment<T> {
    /// The [`Quality`] of this segment from `samples` samples per knot interval (at least 2),
    /// with the length scale `length` (> 0) weighing translation against rotation.
    ///
    /// # Errors
    /// [`Error::CurveMeetsExceptionalSpace`] (with `segment: 0`) if a sample lies on `G^u`.
    pub fn quality(&self, samples: usize, length: T) -> Result<Quality<T>> {
        let samples = samples.max(2);
        let k = self.knots;
        let ratio = |c: &[T; 8]| {
            let p = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]).sqrt();
            let d = (c[4] * c[4] + c[5] * c[5] + c[6] * c[6] + c[7] * c[7]).sqrt();
            p / (p + d)
        };
        let knot_margin = ratio(&self.study(k[0]))
            .min(ratio(&self.study(k[1])))
            .min(ratio(&self.study(k[2])));
        let len = if length > T::ZERO { length } else { T::ONE };
        let mut q = Quality {
            exceptional_margin: T::ONE,
            speed_ratio: T::ZERO,
            worst_parameter: k[0],
        };
        for (a, b) in [(k[0], k[1]), (k[1], k[2])] {
            let (ma, mb) = (
                matrix_of(&self.study(a))
                    .map_err(|_| Error::CurveMeetsExceptionalSpace { segment: 0 })?,
                matrix_of(&self.study(b))
                    .map_err(|_| Error::CurveMeetsExceptionalSpace { segment: 0 })?,
            );
            let chord = chord(&ma, &mb, len);
            let floor = T::EPSILON * T::from_f64(1e3);
            for j in 0..=samples {
                let t = a + (b - a) * T::from_usize(j) / T::from_usize(samples);
                let (c, dc) = self.study_with_derivative(t);
                let m = ratio(&c) / knot_margin;
                if m < q.exceptional_margin {
                    q.exceptional_margin = m;
                }
                let xi = spatial_twist(&c, &dc)
                    .map_err(|_| Error::CurveMeetsExceptionalSpace { segment: 0 })?;
                // Velocity of the moving origin: ṗ = v + ω × p, with p from eq. (7).
                let (w, v) = (xi.angular, xi.linear);
                let p = translation_part(
                    &c,
                    T::TWO / (c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]),
                );
                let pd = [
                    v[0] + w[1] * p[2] - w[2] * p[1],
                    v[1] + w[2] * p[0] - w[0] * p[2],
                    v[2] + w[0] * p[1] - w[1] * p[0],
                ];
                let speed = (w[0] * w[0]
                    + w[1] * w[1]
                    + w[2] * w[2]
                    + (pd[0] * pd[0] + pd[1] * pd[1] + pd[2] * pd[2]) / (len * len))
                    .sqrt();
                let r = speed * (b - a) / chord.max(floor);
                if r > q.speed_ratio {
                    q.speed_ratio = r;
                    q.worst_parameter = t;
                }
            }
        }
        Ok(q)
    }
}

/// `sqrt(θ² + (|Δp| / L)²)` between two pose matrices.
fn chord<T: Real>(a: &[[T; 4]; 4], b: &[[T; 4]; 4], len: T) -> T {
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
    let sin2 = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    let theta = sin2.atan2(tr - T::ONE);
    let d = [a[0][3] - b[0][3], a[1][3] - b[1][3], a[2][3] - b[2][3]];
    let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / len;
    (theta * theta + dist * dist).sqrt()
}

/// The worst [`Quality`] over all segments of a motion (smallest margin, largest ratio).
///
/// # Errors
/// [`Error::CurveMeetsExceptionalSpace`] naming the segment.
pub fn motion_quality<T: Real>(
    segments: &[Segment<T>],
    samples: usize,
    length: T,
) -> Result<Quality<T>> {
    let mut worst = Quality {
        exceptional_margin: T::ONE,
        speed_ratio: T::ZERO,
        worst_parameter: segments.first().map_or(T::ZERO, |s| s.knots[0]),
    };
    for (i, s) in segments.iter().enumerate() {
        let q = s
            .quality(samples, length)
            .map_err(|_| Error::CurveMeetsExceptionalSpace { segment: i })?;
        worst.exceptional_margin = worst.exceptional_margin.min(q.exceptional_margin);
        if q.speed_ratio > worst.speed_ratio {
            worst.speed_ratio = q.speed_ratio;
            worst.worst_parameter = q.worst_parameter;
        }
    }
    Ok(worst)
}
