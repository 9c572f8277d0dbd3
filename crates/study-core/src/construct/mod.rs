//! The constructions: poses and parameters in, segments out.
//!
//! Each construction emits the same [`Segment`]s (Bézier pieces in Study coordinates), so the
//! evaluation ([`crate::motion`]) neither knows nor cares which one made them.
//!
//! - `qb`: the paper's motion-interpolation procedure (MIP) of section 4 with Algorithm 1
//!   ([`algorithm1`]) on Study's quadric, the sphere or the cylinder ([`image`]).

pub mod algorithm1;
pub mod image;
pub(crate) mod lift;
pub mod parameters;
pub(crate) mod qb;

use crate::construct::algorithm1::{SplineOptions, check_parameters, default_condition_tolerance};
use crate::construct::image::{
    PoseStatistics, detect_with, fit_plane_with, fit_sphere_with, study_frame_with,
};
use crate::construct::qb::{Setting, classify, run};
use crate::geometry::quadric::{Cylinder, Sphere, StudyQuadric};
use crate::{
    Continuity, Displacement, Error, FrameChange, ImageKind, Motion, Real, Result, Segment,
};

/// Which kinematic image to build the motion on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum ImageChoice {
    /// The sphere if the poses turn about a common point, the cylinder if they are planar,
    /// Study's quadric otherwise (the default).
    #[default]
    Auto,
    /// Study's quadric `M6`; fails with [`Error::Conjugate`] on spherical or planar data.
    Study,
    /// The sphere `S^3`; fails with [`Error::ImageMismatch`] unless the poses turn about a
    /// common point.
    Sphere,
    /// The cylinder `Z^3`; fails with [`Error::ImageMismatch`] unless the poses are planar.
    Cylinder,
}

/// Everything that shapes a motion besides the poses and parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionOptions<'a, T> {
    /// Continuity of the default design parameters (C¹ by default).
    pub continuity: Continuity,
    /// Per joint `i`, `[s_{i,3}, s_{i+1,1}]`; `None` for the defaults.
    pub design_parameters: Option<&'a [[T; 2]]>,
    /// The poses of the end control points `A_{0,1}` and `A_{n/2-1,3}`; `None` for the
    /// defaults (on the first and last conic at the middle of the end intervals).
    pub end_poses: Option<[Displacement<T>; 2]>,
    /// The kinematic image.
    pub image: ImageChoice,
    /// Relative tolerance of the conditions (17).
    pub tolerance: T,
    /// Relative tolerance of the recognition of spherical and planar data.
    pub image_tolerance: T,
    /// Reject a motion whose [`Quality::speed_ratio`](crate::Quality) exceeds this limit in
    /// any segment ([`Error::MotionSwings`]); `None` accepts every motion that Algorithm 1
    /// builds. Default: `Some(25)`.
    ///
    /// Algorithm 1 on Study's quadric builds a loop (a fast extra turn of the moving body)
    /// where the relative screws of consecutive poses change handedness, because the
    /// weights `<a_i, a_j>` change sign there; the conditions (17) only exclude their
    /// vanishing. This limit catches it.
    ///
    /// The check costs little on well-behaved data: a bound from each piece's Bernstein
    /// coefficients settles most segments, and only the others are sampled (16 samples per
    /// knot interval, [`Segment::quality`]); the verdict is that of the samples either way.
    pub max_speed_ratio: Option<T>,
}

impl<T: Real> Default for MotionOptions<'_, T> {
    fn default() -> Self {
        Self {
            continuity: Continuity::C1,
            design_parameters: None,
            end_poses: None,
            image: ImageChoice::Auto,
            tolerance: default_condition_tolerance(),
            image_tolerance: T::from_f64(1e-9).max(T::EPSILON * T::from_f64(1000.0)),
            max_speed_ratio: Some(T::from_f64(crate::motion::quality::DEFAULT_MAX_SPEED_RATIO)),
        }
    }
}

/// Build the motion through `poses` at `params`, handing each segment to `emit`: the core of
/// [`crate::MotionSpline::new`] and [`build_motion_into`]. Returns the kinematic image used
/// and the number of segments.
///
/// # Errors
/// Everything [`crate::construct::algorithm1::algorithm1`] reports, with [`Relation`](crate::Relation) filled in from the poses,
/// and [`Error::ImageMismatch`], [`Error::PureTranslations`] from the choice of image.
pub fn build_motion<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
    mut emit: impl FnMut(usize, Segment<T>) -> Result<()>,
) -> Result<(ImageKind, usize)> {
    if poses.len() < 3 {
        return Err(Error::TooFewPoses {
            got: poses.len(),
            need: 3,
        });
    }
    check_parameters(params, poses.len())?;
    let tol = options.image_tolerance;
    let stats = PoseStatistics::new(poses);
    let length = stats.unit_of_length();
    let frame = match options.image {
        ImageChoice::Auto => detect_with(poses, tol, &stats)?,
        ImageChoice::Study => study_frame_with(&stats),
        ImageChoice::Sphere => fit_sphere_with(poses, tol, &stats)?,
        ImageChoice::Cylinder => fit_plane_with(poses, tol, &stats)?,
    };
    let spline = SplineOptions {
        continuity: options.continuity,
        design_parameters: options.design_parameters,
        tolerance: options.tolerance,
    };
    let setting = Setting {
        frame,
        back: FrameChange::new(&frame.fixed.inverse(), &frame.moving.inverse()),
        length,
    };
    let result = match frame.kind {
        ImageKind::Sphere => {
            run::<T, Sphere, 5>(poses, params, &setting, &spline, options, &mut emit)
        }
        ImageKind::Cylinder => {
            run::<T, Cylinder, 5>(poses, params, &setting, &spline, options, &mut emit)
        }
        _ => run::<T, StudyQuadric, 8>(poses, params, &setting, &spline, options, &mut emit),
    };
    let segments = result.map_err(|e| classify(e, poses, frame.kind))?;
    Ok((frame.kind, segments))
}

/// Build the motion into the caller's storage, without allocating: `out` needs
/// [`crate::construct::algorithm1::segment_count`]`(poses.len())` segments. The motion borrows them. On an
/// error, `out` may hold the segments built before it (Algorithm 1 checks each joint as it
/// reaches it).
///
/// # Errors
/// [`Error::CapacityExceeded`] if `out` is too small, and everything [`build_motion`] reports.
///
/// ```
/// use study_core::{build_motion_into, Displacement, MotionCurve, MotionOptions, Segment};
/// let poses: [Displacement<f32>; 5] = core::array::from_fn(|i| {
///     let s = i as f32;
///     Displacement::from_axis_angle([1.0, 0.5, 0.25], 0.4 * s, [s, 0.3 * s * s, 0.1 * s]).unwrap()
/// });
/// let params = [0.0, 1.0, 2.0, 3.0, 4.0];
/// let mut storage = [Segment::<f32>::placeholder(); 2];
/// let motion = build_motion_into(&poses, &params, &MotionOptions::default(), &mut storage).unwrap();
/// let m = motion.matrix(2.0).unwrap();
/// assert!((m[0][3] - 2.0).abs() < 1e-4);
/// ```
pub fn build_motion_into<'s, T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
    out: &'s mut [Segment<T>],
) -> Result<Motion<'s, T>> {
    let capacity = out.len();
    let needed = crate::construct::algorithm1::segment_count(poses.len());
    if needed > capacity {
        return Err(Error::CapacityExceeded { needed, capacity });
    }
    let (image, count) = build_motion(poses, params, options, |i, s| {
        out[i] = s;
        Ok(())
    })?;
    Ok(Motion {
        segments: &out[..count],
        image,
    })
}
