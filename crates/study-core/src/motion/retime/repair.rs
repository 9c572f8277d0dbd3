//! The rounds of a retiming: the profile, the certificate of every cell whose law changed,
//! and the repair of the cells that fail (lower fractions of the limits at their nodes).
//!
//! The certificates of a round are independent of each other (each is a function of its
//! cell's law and the path), so they may be computed in any order, on several threads
//! ([`super::threads`]); the repairs are then applied in the order of the cells, so that the
//! law is the same, bit for bit, however the certificates were computed.

use super::*;

/// The certificates of the cells of one round that need one, of which only those that do not
/// pass ([`passes`]) are kept, in the order of the cells ([`Failed`]): how a retiming on
/// several threads computes them ([`rounds`]).
pub(super) type Batch<'b, T, M> =
    &'b dyn Fn(&Grid<'_, T, M>, &[TimeKnot<T>], &[NodeJets<T>], &mut dyn Failed<T>) -> Result<()>;

/// Storage for the certificates of a round's cells that did not pass (a [`Batch`]'s result):
/// a few, as a rule, so that the storage of one a cell is neither needed nor touched.
pub(super) trait Failed<T> {
    /// Forget the round before.
    fn clear(&mut self);
    /// Keep the certificate `cert` of cell `k` (in increasing `k`).
    // (Only a retiming on threads, feature `std`, keeps any.)
    #[cfg_attr(not(feature = "std"), allow(dead_code))]
    fn push(&mut self, k: usize, cert: CellCertificate<T>);
    /// The certificates kept, in the order they were pushed.
    fn cells(&self) -> &[(usize, CellCertificate<T>)];
}

#[cfg(feature = "alloc")]
impl<T> Failed<T> for alloc::vec::Vec<(usize, CellCertificate<T>)> {
    fn clear(&mut self) {
        alloc::vec::Vec::clear(self);
    }
    fn push(&mut self, k: usize, cert: CellCertificate<T>) {
        alloc::vec::Vec::push(self, (k, cert));
    }
    fn cells(&self) -> &[(usize, CellCertificate<T>)] {
        self
    }
}

/// Work of the first round done beforehand, e.g. on several threads: the nodes' jets (into
/// the cache) and caps (into the knots), which the profile then finds computed.
pub(super) type Prepare<'b, T, M> =
    &'b dyn Fn(&Grid<'_, T, M>, &mut [TimeKnot<T>], &mut [NodeJets<T>]);

/// A [`Batch`] with its storage and a [`Prepare`], or none: everything in order on the calling
/// thread.
pub(super) type Batched<'b, 'c, T, M> =
    Option<(Batch<'b, T, M>, Prepare<'b, T, M>, &'c mut dyn Failed<T>)>;

/// Whether cell `k` must be certified: it did not pass, or its law changed since it did.
pub(super) fn pending<T: Real>(knots: &[TimeKnot<T>], k: usize) -> bool {
    !(knots[k].passed
        && same_law(&knots[k])
        && same_law(&knots[k + 1])
        && knots[k].old[2] == knots[k + 1].tau - knots[k].tau)
}

/// Whether a node's `ṡ` and `s̈` are those of the round before.
fn same_law<T: Real>(k: &TimeKnot<T>) -> bool {
    k.old[0] == k.rate && k.old[1] == k.accel
}

/// The certificates of a run of cells in order, sharing the cache of their pieces.
pub(super) struct Certifier<T> {
    piece: PieceCache<T>,
    piece_q: usize,
    memo: CarrierMemo<T>,
    /// The inverses of the limits (full, not the profile's fractions).
    inv: Inv<T>,
}

impl<T: Real> Certifier<T> {
    pub(super) fn new(limits: &RetimeLimits<'_, T>) -> Self {
        Self {
            piece: PieceCache::empty(),
            piece_q: usize::MAX,
            memo: CarrierMemo::new(),
            inv: Inv::new(&limits.scaled([T::ONE; 2])),
        }
    }

    /// The certificate of cell `k` of the law `knots` (stopping at a violation at a point).
    pub(super) fn certify<M: MotionCurve<T> + ?Sized>(
        &mut self,
        grid: &Grid<'_, T, M>,
        knots: &[TimeKnot<T>],
        jets: &[NodeJets<T>],
        limits: &RetimeLimits<'_, T>,
        k: usize,
    ) -> Result<CellCertificate<T>> {
        let accept = T::from_f64(ACCEPT_FRACTION);
        let cell = grid.cell(k, knots, &mut self.memo);
        if self.piece_q != cell.carrier.key {
            self.piece.forget();
            self.piece_q = cell.carrier.key;
        }
        let end_side = usize::from((k + 1).is_multiple_of(grid.g));
        let hints = [
            jets.get(k).and_then(|c| c.side(0)),
            jets.get(k + 1).and_then(|c| c.side(end_side)),
        ];
        certify_cell(
            &cell,
            &mut self.piece,
            limits,
            &self.inv,
            accept,
            true,
            hints,
        )
    }
}

/// The rounds of a retiming into `knots` (their `t` and fractions set), with the cache of the
/// nodes' jets `jets` (or none) and, where given, a [`Batch`] and its storage `certs` (one a
/// cell) for the certificates of a round.
pub(super) fn rounds<T: Real, M: MotionCurve<T> + ?Sized>(
    grid: &Grid<'_, T, M>,
    limits: &RetimeLimits<'_, T>,
    knots: &mut [TimeKnot<T>],
    jets: &mut [NodeJets<T>],
    batch: Batched<'_, '_, T, M>,
) -> Result<()> {
    let n = knots.len();
    let fraction = profile_fraction(grid);
    let mut worst = (T::ZERO, 0usize);
    let mut batch = batch;
    if let Some((_, prepare, _)) = batch.as_ref() {
        prepare(grid, knots, jets);
    }
    for round in 0..MAX_ROUNDS {
        for k in 0..n {
            let dtau = if k + 1 < n {
                knots[k + 1].tau - knots[k].tau
            } else {
                T::ZERO
            };
            knots[k].old = [knots[k].rate, knots[k].accel, dtau];
        }
        profile(grid, limits, knots, jets, round == 0)?;
        // Certify every cell; where a cell fails, lower the velocity or the acceleration limits
        // (whichever it exceeds) used for the profile at its nodes.
        let mut failed = false;
        worst = (T::ZERO, 0);
        for kn in knots.iter_mut() {
            kn.proposal = [T::ONE; 2];
        }
        if let Some((run, _, store)) = batch.as_mut() {
            store.clear();
            run(grid, knots, jets, &mut **store)?;
            // The cells certified are the pending ones; those without a certificate kept
            // passed (what `repair` would note from theirs: nothing else).
            let mut kept = store.cells().iter().peekable();
            for k in 0..n - 1 {
                if !pending(knots, k) {
                    continue;
                }
                match kept.next_if(|(at, _)| *at == k) {
                    Some((_, cert)) => repair(knots, k, cert, fraction, &mut failed, &mut worst),
                    None => knots[k].passed = true,
                }
            }
        } else {
            let mut certifier = Certifier::new(limits);
            for k in 0..n - 1 {
                if pending(knots, k) {
                    let cert = certifier.certify(grid, knots, jets, limits, k)?;
                    repair(knots, k, &cert, fraction, &mut failed, &mut worst);
                }
            }
        }
        for kn in knots.iter_mut() {
            kn.kappa = [kn.kappa[0] * kn.proposal[0], kn.kappa[1] * kn.proposal[1]];
        }
        if !failed {
            return Ok(());
        }
    }
    Err(Error::RetimeInfeasible {
        reason: "no C2 time law certified within the limits was found (the limits are exceeded, or not provably met, in this cell after every repair)",
        parameter: knots[worst.1].t.to_f64(),
    })
}

/// Take cell `k`'s certificate `cert` into the round: mark whether it passed, and where it
/// failed, propose lower fractions of the limits for its nodes (and neighbours), to bring the
/// excess below the profile's own fraction `fraction`.
fn repair<T: Real>(
    knots: &mut [TimeKnot<T>],
    k: usize,
    cert: &CellCertificate<T>,
    fraction: T,
    failed: &mut bool,
    worst: &mut (T, usize),
) {
    let accept = T::from_f64(ACCEPT_FRACTION);
    let r = excess(cert);
    // A cell that failed before and whose law the repair did not change (the nodes'
    // speeds were held by something else than the fraction lowered: a brake cap, a
    // neighbour) is repaired more widely: both fractions, the neighbours too.
    let stuck = !knots[k].passed && same_law(&knots[k]) && same_law(&knots[k + 1]);
    knots[k].passed = within(r);
    for (which, r) in r.into_iter().enumerate() {
        if r > worst.0 {
            *worst = (r, k);
        }
        if !(r > accept) {
            continue;
        }
        *failed = true;
        // Velocities scale with the velocity fraction, accelerations (to first order)
        // with the acceleration fraction: lower it by a little more than the excess,
        // and the neighbours' too where the excess is large (a switch of the profile
        // the C² law cannot follow).
        // (To the profile's own fraction of the limit, so that the next certificate
        // has room and settles at a shallow depth.)
        let f = if r.is_finite() { fraction / r } else { T::HALF };
        let f = (f * f.sqrt()).min(T::from_f64(0.999)).max(T::HALF);
        let mut propose = |i: usize, v: T| {
            if let Some(kn) = knots.get_mut(i) {
                kn.proposal[which] = kn.proposal[which].min(v);
            }
        };
        propose(k, f);
        propose(k + 1, f);
        if r > T::from_f64(1.02) {
            let g = f.sqrt();
            if k > 0 {
                propose(k - 1, g);
            }
            propose(k + 2, g);
        }
        if stuck {
            for i in k.saturating_sub(1)..k + 3 {
                if let Some(kn) = knots.get_mut(i) {
                    kn.proposal = [kn.proposal[0].min(f), kn.proposal[1].min(f)];
                }
            }
        }
    }
}

/// What a cell's certificate `cert` says it takes of the velocity and of the acceleration
/// limits, as ratios (it passes where both are [`within`] the accepted fraction): a violation
/// at a point by its size; a bound that did not settle within the budget by what was seen,
/// with room for the next certificate.
fn excess<T: Real>(cert: &CellCertificate<T>) -> [T; 2] {
    let accept = T::from_f64(ACCEPT_FRACTION);
    let c = if cert.at_point {
        cert.ratio
    } else {
        // (A slower law has smaller derivatives, and so smaller remainders.)
        let room = T::ONE - T::from_f64(1.0 / 1024.0);
        let least = accept * T::from_f64(1.02);
        core::array::from_fn(|i| {
            if cert.ratio[i] > accept {
                (cert.seen[i] / room).max(least)
            } else {
                cert.ratio[i]
            }
        })
    };
    [c[0].max(c[2]), c[1].max(c[3])]
}

/// Whether the ratios `r` of [`excess`] are within the accepted fraction.
fn within<T: Real>(r: [T; 2]) -> bool {
    let accept = T::from_f64(ACCEPT_FRACTION);
    r[0] <= accept && r[1] <= accept
}

/// Whether the cell with certificate `cert` passes (what [`repair()`] notes for it).
#[cfg(feature = "std")]
pub(super) fn passes<T: Real>(cert: &CellCertificate<T>) -> bool {
    within(excess(cert))
}
