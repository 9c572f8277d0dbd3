//! Rules that choose the parameters `t_i` when the user gives none.

use crate::{Displacement, Error, Real, Result};

/// How to choose the parameters `t_0 < … < t_n` of the poses.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum ParameterRule<T> {
    /// `t_i = i` (the default).
    #[default]
    Uniform,
    /// Chord length in SE(3): `t_0 = 0`, `t_{i+1} - t_i = sqrt(θ_i² + (d_i / L)²)` with the
    /// rotation angle `θ_i` of `T_i⁻¹ T_{i+1}`, the distance `d_i` between the positions of
    /// the moving frame's origin, and the user's length scale `L` (how many units of length
    /// weigh as much as one radian).
    ChordLength {
        /// The length scale `L > 0`.
        length_scale: T,
    },
}

/// Fill `out` with the parameters of `poses` by `rule`.
///
/// # Errors
/// [`Error::LengthMismatch`] if `out.len() != poses.len()`;
/// [`Error::NonFiniteParameter`] for a non-positive or non-finite length scale;
/// [`Error::Conjugate`] with [`Relation::Coincident`](crate::Relation::Coincident)
/// if two consecutive poses coincide under the chord-length rule.
///
/// ```
/// use study_core::{Displacement, ParameterRule, construct::parameters::fill_parameters};
/// let poses = [
///     Displacement::identity(),
///     Displacement::from_translation([2.0, 0.0, 0.0]),
///     Displacement::from_axis_angle([0.0, 0.0, 1.0], 0.5, [2.0, 0.0, 0.0]).unwrap(),
/// ];
/// let mut t = [0.0f64; 3];
/// fill_parameters(&poses, ParameterRule::ChordLength { length_scale: 1.0 }, &mut t).unwrap();
/// assert!((t[1] - 2.0).abs() < 1e-15 && (t[2] - 2.5).abs() < 1e-15);
/// ```
pub fn fill_parameters<T: Real>(
    poses: &[Displacement<T>],
    rule: ParameterRule<T>,
    out: &mut [T],
) -> Result<()> {
    if out.len() != poses.len() {
        return Err(Error::LengthMismatch {
            expected: poses.len(),
            got: out.len(),
        });
    }
    match rule {
        ParameterRule::Uniform => {
            for (i, t) in out.iter_mut().enumerate() {
                *t = T::from_usize(i);
            }
        }
        ParameterRule::ChordLength { length_scale } => {
            if !(length_scale > T::ZERO) || !length_scale.is_finite() {
                return Err(Error::NonFiniteParameter { index: 0 });
            }
            let mut acc = T::ZERO;
            for (i, t) in out.iter_mut().enumerate() {
                if i > 0 {
                    let rel = poses[i - 1].inverse() * poses[i];
                    let theta = rel.screw().angle;
                    let (a, b) = (poses[i - 1].translation(), poses[i].translation());
                    let d = ((a[0] - b[0]) * (a[0] - b[0])
                        + (a[1] - b[1]) * (a[1] - b[1])
                        + (a[2] - b[2]) * (a[2] - b[2]))
                        .sqrt()
                        / length_scale;
                    let step = (theta * theta + d * d).sqrt();
                    if !(step > T::ZERO) {
                        return Err(Error::Conjugate {
                            first: crate::Point::Pose(i - 1),
                            second: crate::Point::Pose(i),
                            relation: crate::Relation::Coincident,
                        });
                    }
                    acc += step;
                }
                *t = acc;
            }
        }
    }
    Ok(())
}
