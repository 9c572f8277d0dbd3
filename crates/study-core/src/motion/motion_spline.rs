//! [`MotionSpline`]: the owning, `Vec`-backed spline motion (feature `alloc`).

use crate::construct::build_motion_to;
use crate::construct::parameters::fill_parameters;
use crate::{
    Construction, Continuity, CubicNode, CubicOptions, Displacement, ImageChoice, ImageKind,
    Method, Motion, MotionCurve, MotionOptions, ParameterRule, QbOptions, Quality, Real, Result,
    Segment,
};
use alloc::sync::Arc;
use alloc::vec::Vec;

/// The spline motion through given poses, owning its segments: by default the C² cubic
/// spline in the image space ([`crate::construct::cubic`]), or the paper's Algorithm 1
/// ([`MotionOptions::algorithm1`]).
///
/// ```
/// use study_core::{Displacement, MotionCurve, MotionOptions, MotionSpline};
/// let poses: Vec<Displacement<f64>> = (0..7)
///     .map(|i| {
///         let s = i as f64;
///         Displacement::from_axis_angle([1.0, 0.3 * s, 0.2], 0.35 * s, [s, (0.5 * s).sin(), 0.2 * s * s]).unwrap()
///     })
///     .collect();
/// let motion = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
/// assert_eq!(motion.segments().len(), 6); // one cubic per interval
/// // It interpolates: the pose at t_i is pose i.
/// for (i, p) in poses.iter().enumerate() {
///     assert!(motion.displacement(i as f64).unwrap().approx_eq(p, 1e-12));
/// }
/// // Twists are continuous at the joints (C²: accelerations too).
/// let (s1, s2) = (&motion.segments()[1], &motion.segments()[2]);
/// let (l, r) = (s1.twist(2.0).unwrap(), s2.twist(2.0).unwrap());
/// assert!((0..6).all(|k| (l.to_array()[k] - r.to_array()[k]).abs() < 1e-12));
/// // The paper's Algorithm 1: one quartic QB-curve per two intervals.
/// let paper = MotionSpline::new(&poses, None, &MotionOptions::algorithm1()).unwrap();
/// assert_eq!(paper.segments().len(), 3);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "crate::features::serde_forms::MotionForm<T>",
        into = "crate::features::serde_forms::MotionForm<T>",
        bound = "T: Real + serde::Serialize + serde::de::DeserializeOwned"
    )
)]
pub struct MotionSpline<T> {
    /// (Shared: a clone, e.g. the one a retimed motion keeps, is a reference, not a copy of
    /// the segments. A motion is not changed after it is built.)
    segments: Arc<Vec<Segment<T>>>,
    params: Arc<Vec<T>>,
    image: ImageKind,
    pub(crate) spec: Arc<Spec<T>>,
}

/// What a motion was built from (kept so that it can be saved and rebuilt exactly).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Spec<T> {
    pub(crate) poses: Vec<Displacement<T>>,
    pub(crate) construction: OwnedConstruction<T>,
    pub(crate) max_speed_ratio: Option<T>,
}

/// A [`Construction`] that owns its options (the design parameters of Algorithm 1 in a `Vec`):
/// what a [`MotionSpline`] keeps, and what a binding that reads options from elsewhere can
/// hold before it borrows them ([`OwnedConstruction::borrow`]).
#[derive(Clone, Debug, PartialEq)]
pub enum OwnedConstruction<T> {
    /// The cubic construction's options.
    Cubic(CubicOptions<T>),
    /// The fields of [`QbOptions`], the design parameters owned.
    #[allow(missing_docs)]
    Qb {
        continuity: Continuity,
        design_parameters: Option<Vec<[T; 2]>>,
        end_poses: Option<[Displacement<T>; 2]>,
        image: ImageChoice,
        tolerance: T,
        image_tolerance: T,
    },
}

impl<T: Real> OwnedConstruction<T> {
    /// The options of `c`, owned.
    #[must_use]
    pub fn new(c: &Construction<'_, T>) -> Self {
        match *c {
            Construction::Cubic(o) => Self::Cubic(o),
            Construction::Qb(o) => Self::Qb {
                continuity: o.continuity,
                design_parameters: o.design_parameters.map(<[[T; 2]]>::to_vec),
                end_poses: o.end_poses,
                image: o.image,
                tolerance: o.tolerance,
                image_tolerance: o.image_tolerance,
            },
        }
    }

    /// The same options as a [`Construction`] that borrows them.
    #[must_use]
    pub fn borrow(&self) -> Construction<'_, T> {
        match self {
            Self::Cubic(o) => Construction::Cubic(*o),
            Self::Qb {
                continuity,
                design_parameters,
                end_poses,
                image,
                tolerance,
                image_tolerance,
            } => Construction::Qb(QbOptions {
                continuity: *continuity,
                design_parameters: design_parameters.as_deref(),
                end_poses: *end_poses,
                image: *image,
                tolerance: *tolerance,
                image_tolerance: *image_tolerance,
            }),
        }
    }
}

impl<T: Real> MotionSpline<T> {
    /// The motion through `poses` at `params` (or at the parameters of
    /// [`ParameterRule::Uniform`] when `None`).
    ///
    /// # Errors
    /// See [`crate::construct::build_motion`].
    pub fn new(
        poses: &[Displacement<T>],
        params: Option<&[T]>,
        options: &MotionOptions<'_, T>,
    ) -> Result<Self> {
        Self::with_rule(poses, params, ParameterRule::Uniform, options)
    }

    /// As [`MotionSpline::new`], with the rule that chooses parameters when `params` is
    /// `None`.
    ///
    /// # Errors
    /// See [`crate::construct::build_motion`] and [`crate::construct::parameters::fill_parameters`].
    pub fn with_rule(
        poses: &[Displacement<T>],
        params: Option<&[T]>,
        rule: ParameterRule<T>,
        options: &MotionOptions<'_, T>,
    ) -> Result<Self> {
        Self::from_vecs(poses.to_vec(), params.map(<[T]>::to_vec), rule, options)
    }

    /// As [`MotionSpline::with_rule`], taking the poses and parameters over (the motion keeps
    /// them) instead of copying them: for callers that have just made them, such as the
    /// Python binding.
    ///
    /// # Errors
    /// See [`MotionSpline::with_rule`].
    pub fn from_vecs(
        poses: Vec<Displacement<T>>,
        params: Option<Vec<T>>,
        rule: ParameterRule<T>,
        options: &MotionOptions<'_, T>,
    ) -> Result<Self> {
        let params: Vec<T> = match params {
            Some(p) => p,
            None => {
                let mut p = alloc::vec![T::ZERO; poses.len()];
                fill_parameters(&poses, rule, &mut p)?;
                p
            }
        };
        let mut segments = Vec::with_capacity(options.segment_count(poses.len()));
        let mut scratch = alloc::vec![CubicNode::placeholder(); options.scratch_count(poses.len())];
        let (image, _) = build_motion_to(&poses, &params, options, &mut scratch, &mut segments)?;
        Ok(Self {
            segments: Arc::new(segments),
            params: Arc::new(params),
            image,
            spec: Arc::new(Spec {
                poses,
                construction: OwnedConstruction::new(&options.construction),
                max_speed_ratio: options.max_speed_ratio,
            }),
        })
    }

    /// The motion through poses given as usual 4x4 matrices `[[R, p], [0, 0, 0, 1]]`,
    /// validated with [`crate::default_rigidity_tolerance`]; errors name the pose index.
    ///
    /// # Errors
    /// As [`Displacement::from_matrix`] and [`MotionSpline::new`].
    pub fn from_matrices(
        matrices: &[[[T; 4]; 4]],
        params: Option<&[T]>,
        options: &MotionOptions<'_, T>,
    ) -> Result<Self> {
        let tol = crate::default_rigidity_tolerance();
        let poses = matrices
            .iter()
            .enumerate()
            .map(|(i, m)| Displacement::from_matrix_with_tolerance(m, tol, i))
            .collect::<Result<Vec<_>>>()?;
        Self::new(&poses, params, options)
    }

    /// The construction that built the motion.
    #[must_use]
    pub fn method(&self) -> Method {
        self.spec.construction.borrow().method()
    }

    /// The parameters `t_i` of the poses (as given or as chosen by the rule).
    #[must_use]
    pub fn params(&self) -> &[T] {
        &self.params
    }

    /// The poses the motion interpolates.
    #[must_use]
    pub fn poses(&self) -> &[Displacement<T>] {
        &self.spec.poses
    }

    /// The options the motion was built with.
    #[must_use]
    pub fn options(&self) -> MotionOptions<'_, T> {
        MotionOptions {
            construction: self.spec.construction.borrow(),
            max_speed_ratio: self.spec.max_speed_ratio,
        }
    }

    /// Rebuild the motion from its poses, parameters and options (what loading a saved
    /// motion does).
    ///
    /// # Errors
    /// As [`MotionSpline::new`].
    pub fn rebuild(&self) -> Result<Self> {
        Self::new(&self.spec.poses, Some(&self.params), &self.options())
    }

    /// The length scale of the poses (largest distance of a position from their mean; 1 if
    /// they all coincide), which weighs translation against rotation in [`Quality`].
    #[must_use]
    pub fn length_scale(&self) -> T {
        crate::construct::image::unit_of_length(&self.spec.poses)
    }

    /// The motion's [`Quality`] from `samples` samples per knot interval: how close it comes
    /// to `G^u` and its largest speed relative to the chord.
    ///
    /// # Errors
    /// [`crate::Error::CurveMeetsExceptionalSpace`].
    pub fn quality(&self, samples: usize) -> Result<Quality<T>> {
        crate::motion::quality::motion_quality(
            &self.segments,
            &self.spec.poses,
            &self.params,
            samples,
            self.length_scale(),
        )
    }

    /// A borrowed view of the motion's segments: a [`MotionCurve`] that is not a copy of them,
    /// for what takes a motion by value (e.g. [`retime`](crate::retime) or
    /// [`retime_on_threads`](crate::retime_on_threads), whose result then borrows this motion
    /// instead of owning a copy).
    ///
    /// ```
    /// use study_core::{Displacement, MotionCurve, MotionOptions, MotionSpline, RetimeLimits};
    ///
    /// let poses: Vec<Displacement<f64>> = (0..4)
    ///     .map(|i| {
    ///         let s = i as f64;
    ///         Displacement::from_axis_angle([0.0, 0.0, 1.0], 0.3 * s, [0.1 * s, 0.0, 0.0])
    ///     })
    ///     .collect::<Result<_, _>>()
    ///     .unwrap();
    /// let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
    /// let limits = RetimeLimits {
    ///     angular_speed: Some(1.0),
    ///     speed: Some(0.5),
    ///     ..RetimeLimits::default()
    /// };
    /// // The result borrows `m`: no copy of its segments.
    /// let retimed = study_core::retime(m.as_motion(), &limits).unwrap();
    /// assert_eq!(retimed.motion().segments().len(), m.segments().len());
    /// ```
    #[must_use]
    pub fn as_motion(&self) -> Motion<'_, T> {
        Motion::from_segments(&self.segments, self.image)
    }
}

impl<T: Real> MotionCurve<T> for MotionSpline<T> {
    fn segments(&self) -> &[Segment<T>] {
        &self.segments
    }
    fn image(&self) -> ImageKind {
        self.image
    }
}
