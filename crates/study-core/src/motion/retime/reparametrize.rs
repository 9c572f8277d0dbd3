//! Reparametrization to constant speed (arc length of a body point, or angle).

#[cfg(feature = "alloc")]
use super::retimed::knot_storage;
use super::*;

/// What [`reparametrize_into`] makes constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reparametrization<T> {
    /// The speed of the body point (moving-frame coordinates; the origin: `[0; 3]`): the new
    /// time is its arc length (speed 1).
    ArcLength([T; 3]),
    /// The angular speed: the new time is the angle turned (angular speed 1).
    Angle,
}

/// `(|q'|, q'·q'' )` of the quantity made constant, at a path jet.
pub(super) fn speed_and_change<T: Real>(j: &PathJet<T>, kind: &Reparametrization<T>) -> (T, T) {
    let (v, a) = match kind {
        Reparametrization::ArcLength(x) => j.point(x),
        Reparametrization::Angle => (j.w, j.dw),
    };
    (dot(&v, &v).sqrt(), dot(&v, &a))
}

/// Reparametrize `motion` to constant speed into the caller's storage (no allocation), with
/// `cells_per_piece` cells per Bézier piece: at every node `t_k` the law has
/// `ṡ = 1 / |q'|` and `s̈ = -(q'·q'') / |q'|⁴` (so that `|q'(s)| ṡ ≡ 1` to second order), and
/// the time of a cell is its arc length `∫ |q'| dt` (five-point Gauss–Legendre); between nodes
/// the quintic Hermite law of [`retime_into`]. Returns the knots and the largest deviation
/// `| |q'(s(τ))| ṡ(τ) - 1 |` found on `samples_per_cell + 1` points of every cell.
///
/// # Errors
/// [`Error::InvalidLimits`] (a bad resolution), [`Error::CapacityExceeded`],
/// [`Error::RetimeInfeasible`] (the point, or the body's turning, stops somewhere: no
/// constant-speed law exists), [`Error::CurveMeetsExceptionalSpace`].
pub fn reparametrize_into<'k, T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    kind: Reparametrization<T>,
    cells_per_piece: usize,
    samples_per_cell: usize,
    knots: &'k mut [TimeKnot<T>],
) -> Result<(&'k [TimeKnot<T>], T)> {
    if cells_per_piece == 0 || cells_per_piece > MAX_CELLS_PER_PIECE || samples_per_cell < 2 {
        return Err(Error::InvalidLimits {
            reason: "cells_per_piece must be between 1 and 4096 and samples_per_cell at least 2",
        });
    }
    if let Reparametrization::ArcLength(x) = kind
        && x.iter().any(|v| !v.is_finite())
    {
        return Err(Error::InvalidLimits {
            reason: "the body point must be finite",
        });
    }
    let pieces = 2 * motion.segments().len();
    if pieces == 0 {
        return Err(Error::TooFewPoses { got: 0, need: 2 });
    }
    let n = pieces * cells_per_piece + 1;
    if knots.len() < n {
        return Err(Error::CapacityExceeded {
            needed: n,
            capacity: knots.len(),
        });
    }
    let knots = &mut knots[..n];
    let grid = Grid {
        motion,
        g: cells_per_piece,
        pieces,
        _t: PhantomData,
    };
    // Gauss–Legendre nodes and weights on [0, 1].
    let gl = [
        (0.046_910_077_030_668, 0.118_463_442_528_095),
        (0.230_765_344_947_158, 0.239_314_335_249_683),
        (0.5, 0.284_444_444_444_444),
        (0.769_234_655_052_842, 0.239_314_335_249_683),
        (0.953_089_922_969_332, 0.118_463_442_528_095),
    ];
    let mut tau = T::ZERO;
    for k in 0..n {
        let t = grid.t(k);
        // The node's data from the piece it starts (the last node: the piece it ends).
        let piece = grid.cell_piece(k.min(n - 2));
        let (q, b, a, e) = &piece;
        let j = jet_at(b, *e - *a, (t - *a) / (*e - *a))
            .ok_or(Error::CurveMeetsExceptionalSpace { segment: q / 2 })?;
        let (sp, ch) = speed_and_change(&j, &kind);
        if !(sp > T::ZERO) || !sp.is_finite() {
            return Err(Error::RetimeInfeasible {
                reason: "the quantity to make constant vanishes here (the point or the turning stops): no constant-speed law",
                parameter: t.to_f64(),
            });
        }
        let rate = T::ONE / sp;
        let accel = -ch * rate * rate * rate * rate;
        // At a joint of pieces, the cell before sees the previous piece's derivatives (the
        // speed is continuous for C¹ motions; its derivative need not be).
        let accel_left = if k % cells_per_piece == 0 && k > 0 && k + 1 < n {
            let (ql, bl, al, el) = grid.cell_piece(k - 1);
            let jl = jet_at(&bl, el - al, T::ONE)
                .ok_or(Error::CurveMeetsExceptionalSpace { segment: ql / 2 })?;
            let (spl, chl) = speed_and_change(&jl, &kind);
            let rl = T::ONE / spl;
            -chl * rl * rl * rl * rl
        } else {
            accel
        };
        knots[k] = TimeKnot {
            tau,
            t,
            rate,
            accel,
            accel_left,
            ..TimeKnot::default()
        };
        if k + 1 < n {
            let t1 = grid.t(k + 1);
            let mut len = T::ZERO;
            for (x, w) in gl {
                let tt = t + (t1 - t) * T::from_f64(x);
                let jj = jet_at(b, *e - *a, (tt - *a) / (*e - *a))
                    .ok_or(Error::CurveMeetsExceptionalSpace { segment: q / 2 })?;
                len += T::from_f64(w) * speed_and_change(&jj, &kind).0;
            }
            tau += len * (t1 - t);
            if !(tau > knots[k].tau) {
                return Err(Error::RetimeInfeasible {
                    reason: "the quantity to make constant vanishes on this cell: no constant-speed law",
                    parameter: t.to_f64(),
                });
            }
        }
    }
    // The deviation from constant speed on every cell.
    let mut worst = T::ZERO;
    for k in 0..n - 1 {
        let piece = grid.cell_piece(k);
        let (q, b, a, e) = &piece;
        for i in 0..=samples_per_cell {
            let [t, sd, _] = hermite(
                &knots[k],
                &knots[k + 1],
                T::from_usize(i) / T::from_usize(samples_per_cell),
            );
            let jj = jet_at(b, *e - *a, (t - *a) / (*e - *a))
                .ok_or(Error::CurveMeetsExceptionalSpace { segment: q / 2 })?;
            let dev = (speed_and_change(&jj, &kind).0 * sd - T::ONE).abs();
            worst = if dev.is_finite() {
                worst.max(dev)
            } else {
                T::from_f64(f64::INFINITY)
            };
        }
    }
    Ok((knots, worst))
}

/// [`reparametrize_into`] with the resolution doubled (from 4 cells a piece) until the
/// deviation from constant speed found is at most `tolerance` (feature `alloc`).
///
/// # Errors
/// As [`reparametrize_into`], and [`Error::RetimeInfeasible`] if [`MAX_CELLS_PER_PIECE`]
/// cells a piece do not reach `tolerance`; [`Error::InvalidTolerance`] for a tolerance that
/// is not positive and finite.
#[cfg(feature = "alloc")]
pub fn reparametrize<T: Real, M: MotionCurve<T>>(
    motion: M,
    kind: Reparametrization<T>,
    tolerance: T,
) -> Result<(OwnedRetimed<T, M>, T)> {
    if !(tolerance > T::ZERO && tolerance.is_finite()) {
        return Err(Error::InvalidTolerance {
            value: tolerance.to_f64(),
        });
    }
    let pieces = 2 * motion.segments().len();
    let mut g = 4;
    loop {
        let mut knots = knot_storage(pieces * g + 1)?;
        let (_, dev) = reparametrize_into(&motion, kind, g, 8, &mut knots)?;
        if dev <= tolerance {
            return Ok((
                Retimed {
                    motion,
                    knots,
                    cells_per_piece: g,
                    _scalar: PhantomData,
                },
                dev,
            ));
        }
        if g >= MAX_CELLS_PER_PIECE {
            return Err(Error::RetimeInfeasible {
                reason: "the tolerance of the constant-speed law is not reached with 4096 cells a piece",
                parameter: motion.parameter_range().0.to_f64(),
            });
        }
        g *= 2;
    }
}

#[cfg(feature = "alloc")]
impl<T: Real> crate::MotionSpline<T> {
    /// This motion retimed under `limits` ([`retime`]; the result shares this motion's
    /// segments: a clone of a [`MotionSpline`](crate::MotionSpline) is a reference to them).
    /// With the feature `std`, the certificates of long motions are computed on all the
    /// machine's cores ([`retime_on_threads`]): the same law, bit
    /// for bit.
    ///
    /// # Errors
    /// As [`retime_into`].
    pub fn retime(&self, limits: &RetimeLimits<'_, T>) -> Result<RetimedSpline<T>> {
        #[cfg(feature = "std")]
        {
            super::retime_on_threads(self.clone(), limits, 0)
        }
        #[cfg(not(feature = "std"))]
        {
            retime(self.clone(), limits)
        }
    }

    /// This motion at constant speed ([`reparametrize()`]): the retimed motion and the
    /// deviation from constant speed found.
    ///
    /// # Errors
    /// As [`reparametrize()`].
    pub fn reparametrize(
        &self,
        kind: Reparametrization<T>,
        tolerance: T,
    ) -> Result<(RetimedSpline<T>, T)> {
        reparametrize(self.clone(), kind, tolerance)
    }
}
