//! The constructions: poses and parameters in, segments out.
//!
//! Each construction emits the same [`Segment`]s (Bézier pieces in Study coordinates), so the
//! evaluation ([`crate::motion`]) neither knows nor cares which one made them.
//!
//! - [`cubic`] (the default): a C² cubic spline of the aligned Study points in the image space,
//!   made a motion by eq. (7) (the projection onto `M6` from `G^u`). No conditions (17); any
//!   number of poses from 2.
//! - `qb`: the paper's motion-interpolation procedure (MIP) of section 4 with Algorithm 1
//!   ([`algorithm1`]) on Study's quadric, the sphere or the cylinder ([`image`]).
//!
//! Both are rational and exactly invariant under changes of the fixed and the moving frame
//! (CTI); both pass every segment through the quality gate ([`crate::motion::quality`]).

pub mod algorithm1;
pub mod cubic;
pub mod image;
pub(crate) mod lift;
pub mod parameters;
pub(crate) mod qb;
pub(crate) mod sink;

use crate::construct::algorithm1::{SplineOptions, check_parameters, default_condition_tolerance};
use crate::construct::cubic::{CubicNode, CubicOptions};
use crate::construct::image::{
    PoseStatistics, detect_with, fit_plane_with, fit_sphere_with, study_frame_with,
};
use crate::construct::qb::{Setting, classify, run};
use crate::construct::sink::{Emit, SegmentSink};
use crate::geometry::quadric::{Cylinder, Sphere, StudyQuadric};
use crate::motion::segment::Method;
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

/// The options of the paper's construction (Algorithm 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QbOptions<'a, T> {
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
}

impl<T: Real> Default for QbOptions<'_, T> {
    fn default() -> Self {
        Self {
            continuity: Continuity::C1,
            design_parameters: None,
            end_poses: None,
            image: ImageChoice::Auto,
            tolerance: default_condition_tolerance(),
            image_tolerance: T::from_f64(1e-9).max(T::EPSILON * T::from_f64(1000.0)),
        }
    }
}

/// Which construction builds the motion, with the options that belong to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Construction<'a, T> {
    /// The C² cubic spline in the image space (the default), [`cubic`].
    Cubic(CubicOptions<T>),
    /// The paper's Algorithm 1, [`algorithm1`].
    Qb(QbOptions<'a, T>),
}

impl<T> Construction<'_, T> {
    /// Which construction this is.
    #[must_use]
    pub fn method(&self) -> Method {
        match self {
            Construction::Cubic(_) => Method::Cubic,
            Construction::Qb(_) => Method::Qb,
        }
    }
}

/// Everything that shapes a motion besides the poses and parameters: the construction and
/// the quality gate that every construction's segments pass.
///
/// ```
/// use study_core::{Continuity, End, MotionOptions, QbOptions};
/// let smooth = MotionOptions::<f64>::default(); // cubic, not-a-knot ends, gate at 25
/// let rest_to_rest = MotionOptions::<f64>::cubic_with_ends(End::Rest);
/// let paper = MotionOptions::<f64>::qb(QbOptions { continuity: Continuity::Gc1, ..QbOptions::default() });
/// assert_eq!(paper.segment_count(7), 3);
/// assert_eq!(rest_to_rest.segment_count(7), 6);
/// # let _ = smooth;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionOptions<'a, T> {
    /// The construction and its options.
    pub construction: Construction<'a, T>,
    /// Reject a motion whose [`Quality::speed_ratio`](crate::Quality) exceeds this limit in
    /// any segment ([`Error::MotionSwings`]); `None` accepts every motion the construction
    /// builds. Default: `Some(25)`.
    ///
    /// Algorithm 1 on Study's quadric builds a loop (a fast extra turn of the moving body)
    /// where the relative screws of consecutive poses change handedness, because the
    /// weights `<a_i, a_j>` change sign there; the conditions (17) only exclude their
    /// vanishing. The cubic construction does not loop, but its curve comes near `G^u` where
    /// consecutive poses are nearly a half turn apart. This limit catches both.
    pub max_speed_ratio: Option<T>,
}

impl<T: Real> Default for MotionOptions<'_, T> {
    /// The cubic construction with not-a-knot ends and the default gate.
    fn default() -> Self {
        Self::cubic(CubicOptions::default())
    }
}

impl<'a, T: Real> MotionOptions<'a, T> {
    /// The cubic construction with these options and the default gate.
    #[must_use]
    pub fn cubic(options: CubicOptions<T>) -> Self {
        Self {
            construction: Construction::Cubic(options),
            max_speed_ratio: Some(T::from_f64(crate::motion::quality::DEFAULT_MAX_SPEED_RATIO)),
        }
    }

    /// The cubic construction with the same condition at both ends.
    #[must_use]
    pub fn cubic_with_ends(end: cubic::End<T>) -> Self {
        Self::cubic(CubicOptions::with_ends(end))
    }

    /// The paper's construction with these options and the default gate.
    #[must_use]
    pub fn qb(options: QbOptions<'a, T>) -> Self {
        Self {
            construction: Construction::Qb(options),
            max_speed_ratio: Some(T::from_f64(crate::motion::quality::DEFAULT_MAX_SPEED_RATIO)),
        }
    }

    /// The paper's construction with its defaults (C¹ design parameters, image chosen
    /// automatically) and the default gate.
    #[must_use]
    pub fn algorithm1() -> Self {
        Self::qb(QbOptions::default())
    }

    /// The same options with another limit of the quality gate (`None`: no gate).
    #[must_use]
    pub fn with_max_speed_ratio(self, limit: Option<T>) -> Self {
        Self {
            max_speed_ratio: limit,
            ..self
        }
    }

    /// Which construction these options choose.
    #[must_use]
    pub fn method(&self) -> Method {
        self.construction.method()
    }

    /// The number of segments of the motion through `count` poses (storage for
    /// [`build_motion_into`]).
    #[must_use]
    pub fn segment_count(&self, count: usize) -> usize {
        match self.construction {
            Construction::Cubic(_) => cubic::segment_count(count),
            Construction::Qb(_) => algorithm1::segment_count(count),
        }
    }

    /// The number of [`CubicNode`]s of working storage [`build_motion_into`] needs for
    /// `count` poses: one per pose for the cubic construction, none for Algorithm 1.
    #[must_use]
    pub fn scratch_count(&self, count: usize) -> usize {
        match self.construction {
            Construction::Cubic(_) => count,
            Construction::Qb(_) => 0,
        }
    }
}

/// Build the motion through `poses` at `params`, handing each segment to `emit`: the core of
/// [`crate::MotionSpline::new`] and [`build_motion_into`]. `scratch` is the working storage of
/// the cubic construction ([`MotionOptions::scratch_count`]). Returns the kinematic image used
/// and the number of segments.
///
/// # Errors
/// For the cubic construction, see [`cubic`]; for Algorithm 1, everything
/// [`crate::construct::algorithm1::algorithm1`] reports, with [`Relation`](crate::Relation)
/// filled in from the poses, and [`Error::ImageMismatch`], [`Error::PureTranslations`] from the
/// choice of image.
pub fn build_motion<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
    scratch: &mut [CubicNode<T>],
    emit: impl FnMut(usize, Segment<T>) -> Result<()>,
) -> Result<(ImageKind, usize)> {
    build_motion_to(poses, params, options, scratch, &mut Emit(emit))
}

/// [`build_motion`] into a [`SegmentSink`]: the segments written in place.
pub(crate) fn build_motion_to<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
    scratch: &mut [CubicNode<T>],
    sink: &mut (impl SegmentSink<T> + ?Sized),
) -> Result<(ImageKind, usize)> {
    match &options.construction {
        Construction::Cubic(cubic) => {
            let count = cubic::build(poses, params, cubic, options.max_speed_ratio, scratch, sink)?;
            Ok((ImageKind::Study, count))
        }
        Construction::Qb(qb) => build_qb(poses, params, qb, options.max_speed_ratio, sink),
    }
}

/// Algorithm 1 on the image the options choose.
fn build_qb<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &QbOptions<'_, T>,
    limit: Option<T>,
    sink: &mut (impl SegmentSink<T> + ?Sized),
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
        limit,
    };
    let result = match frame.kind {
        ImageKind::Sphere => run::<T, Sphere, 5>(poses, params, &setting, &spline, options, sink),
        ImageKind::Cylinder => {
            run::<T, Cylinder, 5>(poses, params, &setting, &spline, options, sink)
        }
        _ => run::<T, StudyQuadric, 8>(poses, params, &setting, &spline, options, sink),
    };
    let segments = result.map_err(|e| classify(e, poses, frame.kind))?;
    Ok((frame.kind, segments))
}

/// Build the motion into the caller's storage, without allocating: `out` needs
/// [`MotionOptions::segment_count`] segments and `scratch`
/// [`MotionOptions::scratch_count`] nodes (none for Algorithm 1). The motion borrows `out`.
/// On an error, `out` may hold the segments built before it.
///
/// # Errors
/// [`Error::CapacityExceeded`] if `out` or `scratch` is too small, and everything
/// [`build_motion`] reports.
///
/// ```
/// use study_core::{build_motion_into, CubicNode, Displacement, MotionCurve, MotionOptions, Segment};
/// let poses: [Displacement<f32>; 5] = core::array::from_fn(|i| {
///     let s = i as f32;
///     Displacement::from_axis_angle([1.0, 0.5, 0.25], 0.4 * s, [s, 0.3 * s * s, 0.1 * s]).unwrap()
/// });
/// let params = [0.0, 1.0, 2.0, 3.0, 4.0];
/// let mut storage = [Segment::<f32>::placeholder(); 4];
/// let mut scratch = [CubicNode::<f32>::placeholder(); 5];
/// let options = MotionOptions::default();
/// let motion = build_motion_into(&poses, &params, &options, &mut storage, &mut scratch).unwrap();
/// let m = motion.matrix(2.0).unwrap();
/// assert!((m[0][3] - 2.0).abs() < 1e-4);
/// ```
pub fn build_motion_into<'s, T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
    out: &'s mut [Segment<T>],
    scratch: &mut [CubicNode<T>],
) -> Result<Motion<'s, T>> {
    let capacity = out.len();
    let needed = options.segment_count(poses.len());
    if needed > capacity {
        return Err(Error::CapacityExceeded { needed, capacity });
    }
    let (image, count) = build_motion_to(poses, params, options, scratch, &mut out[..needed])?;
    Ok(Motion {
        segments: &out[..count],
        image,
    })
}
