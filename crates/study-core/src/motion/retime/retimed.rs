//! The retimed motion: a motion run on its time law, evaluated without allocating, saved and
//! loaded with the motion it runs.

use super::*;

/// A retimed motion: the motion `M` (a [`MotionCurve`]) run on the time law in `K` (the
/// [`TimeKnot`]s from [`retime_into`] or [`retime`]): the pose at time `τ` is the motion's
/// pose at `t = s(τ)`, its twist the motion's twist times `ṡ(τ)`. Evaluation does not
/// allocate.
#[derive(Clone, Debug, PartialEq)]
pub struct Retimed<T, M, K> {
    pub(super) motion: M,
    pub(super) knots: K,
    pub(super) cells_per_piece: usize,
    pub(super) _scalar: PhantomData<T>,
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
    pub(super) fn locate(&self, tau: T) -> Result<(usize, [T; 3])> {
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

    /// Certified upper bounds, over the whole of cell `cell` (between the time law's knots
    /// `cell` and `cell + 1`), of the ratios to their `limits` of the angular speed, the angular
    /// acceleration, and the speed and acceleration of the limited body points (0 for a limit
    /// not given; `∞` where none could be proved): the certificate [`retime_into`] accepts
    /// every cell by (see the [module documentation](super)), refined until every bound is
    /// within `1 - 2^-12` of its limit or its budget ends. Any law can be audited so, a loaded
    /// one too.
    ///
    /// # Errors
    /// [`Error::ParameterOutOfRange`] for a cell that does not exist, [`Error::InvalidLimits`],
    /// [`Error::CurveMeetsExceptionalSpace`].
    pub fn certified_ratios(&self, limits: &RetimeLimits<'_, T>, cell: usize) -> Result<[T; 4]> {
        limits.validate()?;
        let ks = self.knots.as_ref();
        if cell + 1 >= ks.len() {
            return Err(Error::ParameterOutOfRange { value: cell as f64 });
        }
        let q = (cell / self.cells_per_piece).min(2 * self.motion.segments().len() - 1);
        let carrier = carrier_of(&self.motion, q);
        let data = CellData {
            carrier: &carrier,
            k0: &ks[cell],
            k1: &ks[cell + 1],
            segment: q / 2,
        };
        let inv = Inv::new(&limits.scaled([T::ONE; 2]));
        let accept = T::from_f64(ACCEPT_FRACTION);
        let mut piece = PieceCache::empty();
        Ok(certify_cell(&data, &mut piece, limits, &inv, accept, false, [None; 2])?.ratio)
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
pub(super) struct RetimedForm<T, M> {
    pub(super) motion: M,
    pub(super) knots: alloc::vec::Vec<TimeKnot<T>>,
}

/// [`RetimedForm`] borrowed, for saving.
#[cfg(all(feature = "serde", feature = "alloc"))]
#[derive(serde::Serialize)]
#[serde(bound(
    serialize = "T: Real + serde::Serialize + serde::de::DeserializeOwned, M: serde::Serialize"
))]
pub(super) struct RetimedFormRef<'a, T, M> {
    pub(super) motion: &'a M,
    pub(super) knots: &'a [TimeKnot<T>],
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

pub(super) fn scale_twist<T: Real>(x: Twist<T>, k: T) -> Twist<T> {
    Twist {
        angular: x.angular.map(|v| v * k),
        linear: x.linear.map(|v| v * k),
    }
}

/// `n` placeholder knots, or [`Error::CapacityExceeded`] (capacity 0) if they cannot be
/// allocated.
#[cfg(feature = "alloc")]
pub(super) fn knot_storage<T: Real>(n: usize) -> Result<alloc::vec::Vec<TimeKnot<T>>> {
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
/// allow, with a C² piecewise-quintic time law (see the [module documentation](crate::motion::retime)).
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
    retime_with(motion, limits, None)
}

/// [`retime`] with, where given, a [`Batch`](super::repair::Batch) for the certificates of a
/// round (storage for it is allocated here) and a [`Prepare`](super::repair::Prepare) for the
/// first round's nodes.
#[cfg(feature = "alloc")]
pub(super) fn retime_with<T: Real, M: MotionCurve<T>>(
    motion: M,
    limits: &RetimeLimits<'_, T>,
    batch: Option<(
        super::repair::Batch<'_, T, M>,
        super::repair::Prepare<'_, T, M>,
    )>,
) -> Result<OwnedRetimed<T, M>> {
    limits.validate()?;
    let g = cells_per_piece(&motion, limits);
    let n = time_knot_count(&motion, limits);
    let mut knots = knot_storage(n)?;
    // The nodes' jets, if they can be allocated (else computed at every pass: the same law).
    let mut jets = alloc::vec::Vec::new();
    if jets.try_reserve_exact(n).is_ok() {
        jets.resize_with(n, NodeJets::placeholder);
    }
    // The certificates of the cells that do not pass in a round (a few, as a rule).
    let mut failed: alloc::vec::Vec<(usize, super::certify::CellCertificate<T>)> =
        alloc::vec::Vec::new();
    let batch = batch.map(|(b, p)| (b, p, &mut failed as &mut dyn super::repair::Failed<T>));
    retime_cached_with(&motion, limits, &mut knots, &mut jets, batch)?;
    Ok(Retimed {
        motion,
        knots,
        cells_per_piece: g,
        _scalar: PhantomData,
    })
}
