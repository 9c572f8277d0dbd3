//! The paper's construction (`qb`): the poses on a kinematic image (Study's quadric `M6`, or
//! the sphere `S^3` / the cylinder `Z^3` for spherical / planar data), Algorithm 1 on it
//! ([`crate::construct::algorithm1`]), and the segments carried back to Study coordinates.
//!
//! (RM) every segment is a rational motion (of degree 8 in the point paths); (CTI) the motion
//! of the poses `F T_i G` is `F γ(t) G`: only the projective structure of the quadric is used.

use crate::construct::algorithm1::{SplineOptions, algorithm1};
use crate::construct::image::{CanonicalFrame, length_scale};
use crate::construct::lift::{ImagePoints, antipode, reproduces};
use crate::construct::sink::SegmentSink;
use crate::geometry::quadric::KinematicImage;
use crate::geometry::quartic::Quartic;
use crate::motion::quality::{gate, rate_floors};
use crate::{
    Biquaternion, Displacement, Error, FrameChange, ImageKind, Point, QbCurve, QbOptions, Real,
    Relation, Result, Segment,
};

/// Where the construction runs: the canonical frame, the way back from it, and the unit of
/// length of the quality check.
pub(crate) struct Setting<T> {
    pub(crate) frame: CanonicalFrame<T>,
    pub(crate) back: FrameChange<T>,
    pub(crate) length: T,
    /// The limit of the quality gate.
    pub(crate) limit: Option<T>,
}

pub(crate) fn run<T: Real, I: KinematicImage<T, D> + Default, const D: usize>(
    poses: &[Displacement<T>],
    params: &[T],
    setting: &Setting<T>,
    spline: &SplineOptions<'_, T>,
    options: &QbOptions<'_, T>,
    sink: &mut (impl SegmentSink<T> + ?Sized),
) -> Result<usize> {
    let Setting {
        frame,
        ref back,
        length,
        ..
    } = *setting;
    let points = ImagePoints::<T, I, D>::new(poses, frame);
    let ends = options.end_poses.map(|e| {
        let lift = |t: &Displacement<T>| {
            I::from_study(&Biquaternion::from_displacement(&frame.canonical(t)))
        };
        let (mut a, mut b) = (lift(&e[0]), lift(&e[1]));
        // Align with the neighbouring poses.
        use crate::construct::algorithm1::PointSequence;
        let (p0, pn) = (points.point(0), points.point(poses.len() - 1));
        let flip = |x: &mut [T; D], r: &[T; D]| {
            if I::primal(x).dot(I::primal(r)) < T::ZERO {
                *x = antipode::<T, I, D>(x);
            }
        };
        flip(&mut a, &p0);
        flip(&mut b, &pn);
        [a, b]
    });
    let scale = frame.scale;
    let quadric = I::default();
    let to_study = |x: &[T; D]| -> [T; 8] {
        let mut s = I::to_study(x);
        // Undo the unit of length (a dilation of the dual part), then the frame change.
        for v in s[4..].iter_mut() {
            *v *= scale;
        }
        back.apply_array(&s)
    };
    algorithm1(
        &quadric,
        &points,
        params,
        spline,
        ends,
        |i, qb: QbCurve<T, D>| {
            let knots = qb.knots();
            // Self-check: the curve must reproduce its three interpolated points. It does in
            // exact arithmetic (Theorem 3 (b)); on data too ill-conditioned for the scalar
            // type it does not, and the motion would be wrong there.
            let cp = qb.control_points();
            let [p0, p1] = qb.pieces();
            // The curve at the knots: the end points of the pieces (what `qb.eval` gives there).
            let at_knots = [&p0.weighted[0], &p1.weighted[0], &p1.weighted[4]];
            for (g, a) in at_knots.into_iter().zip([&cp[0], &cp[2], &cp[4]]) {
                if !reproduces(g, a) {
                    return Err(Error::LostPrecision { segment: i });
                }
            }
            let pieces: [Quartic<T, 8>; 2] = [p0.map(to_study), p1.map(to_study)];
            let control_points = cp.map(|x| to_study(&x));
            let segment = Segment {
                knots,
                pieces,
                control_points,
                method: crate::motion::segment::Method::Qb,
            };
            if let Some(limit) = setting.limit
                && let Err(mut e) = gate(
                    &segment,
                    i,
                    limit,
                    length,
                    rate_floors(segment.knots, poses, params, length),
                )
            {
                // The gate does not know the construction: the usual cause of a QB-curve's
                // loop is filled in here.
                if let Error::MotionSwings {
                    handedness_changes: h,
                    ..
                } = &mut e
                {
                    *h = handedness_changes(&quadric, cp);
                }
                return Err(e);
            }
            sink.put(i, |s| *s = segment, |_| Ok(()))
        },
    )
}

/// `true` if the weights `<a_j, a_k>` among the three interpolated points of a QB-curve
/// (representatives aligned by their primal parts) do not all have one sign: the relative
/// screws change handedness, and the QB-curve loops.
fn handedness_changes<T: Real, I: KinematicImage<T, D>, const D: usize>(
    quadric: &I,
    cp: &[[T; D]; 5],
) -> bool {
    let mut a = [cp[0], cp[2], cp[4]];
    for j in 1..3 {
        if I::primal(&a[j]).dot(I::primal(&a[0])) < T::ZERO {
            a[j] = a[j].map(|v| -v);
        }
    }
    let w = [
        quadric.form(&a[0], &a[1]),
        quadric.form(&a[0], &a[2]),
        quadric.form(&a[1], &a[2]),
    ];
    !(w.iter().all(|x| *x > T::ZERO) || w.iter().all(|x| *x < T::ZERO))
}

/// Fill in what two conjugate poses are to each other (Theorem 2 (a)).
pub(crate) fn classify<T: Real>(e: Error, poses: &[Displacement<T>], kind: ImageKind) -> Error {
    match e {
        Error::Conjugate {
            first: Point::Pose(i),
            second: Point::Pose(j),
            ..
        } if i < poses.len() && j < poses.len() => {
            let rel = (poses[j].inverse() * poses[i]).screw();
            let scale = length_scale(poses).max(T::EPSILON);
            let small_angle = rel.angle <= T::from_f64(1e-6);
            let small_shift = rel.translation.abs() <= T::from_f64(1e-6) * scale;
            let relation = match kind {
                ImageKind::Sphere => Relation::Coincident,
                _ if small_angle && small_shift => Relation::Coincident,
                _ if small_angle => Relation::PureTranslation,
                _ => Relation::PureRotation,
            };
            Error::Conjugate {
                first: Point::Pose(i),
                second: Point::Pose(j),
                relation,
            }
        }
        other => other,
    }
}
