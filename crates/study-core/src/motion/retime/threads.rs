//! The certificates of a round, and the nodes' jets, caps and caps' lines before the first, on
//! several threads (feature `std`): [`retime_on_threads`]. A round with fewer pending cells
//! than [`MIN_CELLS_PER_THREAD`] stays on the calling thread.
//!
//! The cells are cut into runs of whole pieces that the threads take in turn from a shared
//! queue (so that a thread slowed down by other work does less of it); each run keeps its own
//! cache of its pieces. The repairs are applied afterwards in the order of the cells
//! ([`super::repair`]), so the law is the same, bit for bit, as [`retime`]'s on one thread,
//! and so is an error (that of the first failing cell).

use super::repair::{Certifier, Failed, passes, pending};
use super::retimed::retime_with;
use super::*;
use std::sync::Mutex;

/// The fewest cells for a second thread: below that, starting it costs more than it saves.
pub const MIN_CELLS_PER_THREAD: usize = 256;

/// Cells per run of work (rounded up to whole pieces).
const RUN: usize = 32;

/// The certificates of the pending cells of the law `knots`, on up to `threads` threads: those
/// that do not pass into `failed`, in the order of the cells.
fn certify_on_threads<T: Real, M: MotionCurve<T> + Sync + ?Sized>(
    grid: &Grid<'_, T, M>,
    limits: &RetimeLimits<'_, T>,
    knots: &[TimeKnot<T>],
    jets: &[NodeJets<T>],
    failed: &mut dyn Failed<T>,
    threads: usize,
) -> Result<()> {
    let cells = knots.len().saturating_sub(1);
    let run = RUN.div_ceil(grid.g) * grid.g;
    // (A round of a few repairs is not worth a thread.)
    let pending_cells = (0..cells).filter(|k| pending(knots, *k)).count();
    let threads = threads.min((pending_cells / MIN_CELLS_PER_THREAD).max(1));
    let queue = Mutex::new((0..cells).step_by(run));
    let kept: Mutex<Vec<(usize, CellCertificate<T>)>> = Mutex::new(Vec::new());
    let first_error: Mutex<Option<(usize, Error)>> = Mutex::new(None);
    let work = || {
        let mut certifier = Certifier::new(limits);
        loop {
            let next = queue.lock().map(|mut q| q.next());
            let Ok(Some(start)) = next else { break };
            for k in start..(start + run).min(cells) {
                if !pending(knots, k) {
                    continue;
                }
                match certifier.certify(grid, knots, jets, limits, k) {
                    Ok(c) if passes(&c) => {}
                    Ok(c) => {
                        if let Ok(mut v) = kept.lock() {
                            v.push((k, c));
                        }
                    }
                    Err(e) => {
                        if let Ok(mut f) = first_error.lock()
                            && f.as_ref().is_none_or(|(at, _)| *at > k)
                        {
                            *f = Some((k, e));
                        }
                        break;
                    }
                }
            }
        }
    };
    std::thread::scope(|s| {
        for _ in 1..threads {
            // A system that refuses a thread leaves the work to the others.
            let _ = std::thread::Builder::new().spawn_scoped(s, work);
        }
        work();
    });
    match first_error.into_inner() {
        Ok(None) => {}
        Ok(Some((_, e))) => return Err(e),
        Err(_) => {
            return Err(Error::RetimeInfeasible {
                reason: "a thread of the retiming failed",
                parameter: f64::NAN,
            });
        }
    }
    let mut kept = kept.into_inner().unwrap_or_default();
    kept.sort_unstable_by_key(|(k, _)| *k);
    for (k, c) in kept {
        failed.push(k, c);
    }
    Ok(())
}

/// The first round's work that does not depend on the order of the nodes, on up to `threads`
/// threads: the nodes' jets (into `jets`, if given), their caps under the first fractions
/// (into the knots' cache of them) and, within a run, each cap's line to the next node (the
/// backward pass's first test there), computed as the profile would compute them.
fn prepare_on_threads<T: Real, M: MotionCurve<T> + Sync + ?Sized>(
    grid: &Grid<'_, T, M>,
    limits: &RetimeLimits<'_, T>,
    knots: &mut [TimeKnot<T>],
    jets: &mut [NodeJets<T>],
    threads: usize,
) {
    let n = knots.len();
    if jets.len() != n {
        return;
    }
    let run = RUN.div_ceil(grid.g) * grid.g;
    let queue = Mutex::new(knots.chunks_mut(run).zip(jets.chunks_mut(run)).enumerate());
    let work = || {
        let mut memo = CarrierMemo::new();
        let mut buf = PairScalars::new();
        loop {
            let next = queue.lock().map(|mut q| q.next());
            let Ok(Some((i, (kn, js)))) = next else { break };
            let mut before = false;
            for j in 0..kn.len() {
                let k = i * run + j;
                let filled = js[j].fill_at(grid, k, kn[j].t, &mut memo);
                if filled {
                    let node = js[j].node(limits.points, limits.has_points());
                    // (The neighbours' parameters from their knots, or the grid past the run.)
                    let prev = match j {
                        0 => grid.t_of(k.checked_sub(1), n),
                        _ => Some(kn[j - 1].t),
                    };
                    let next = match kn.get(j + 1) {
                        Some(x) => Some(x.t),
                        None => grid.t_of(Some(k + 1), n),
                    };
                    let cell = shorter_cell(prev, kn[j].t, next);
                    let pairs = node_cap(&node, limits, &mut kn[j], cell, &mut buf);
                    if before {
                        // (The node before in the run: its line to this one.)
                        let (head, tail) = kn.split_at_mut(j);
                        note_cap_line(&pairs, &mut head[j - 1], &tail[0]);
                    }
                }
                before = filled;
            }
        }
    };
    std::thread::scope(|s| {
        for _ in 1..threads {
            let _ = std::thread::Builder::new().spawn_scoped(s, work);
        }
        work();
    });
}

/// [`retime`] with the certificates of every round computed on up to `threads` threads (`0`:
/// as many as the machine has cores; never more than one per [`MIN_CELLS_PER_THREAD`] cells):
/// the same law, bit for bit. [`MotionSpline::retime`](crate::MotionSpline::retime) uses it.
///
/// # Errors
/// As [`retime_into`].
pub fn retime_on_threads<T: Real, M: MotionCurve<T> + Sync>(
    motion: M,
    limits: &RetimeLimits<'_, T>,
    threads: usize,
) -> Result<OwnedRetimed<T, M>> {
    let n = time_knot_count(&motion, limits);
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let threads = if threads == 0 { cores } else { threads }.min((n / MIN_CELLS_PER_THREAD).max(1));
    if threads <= 1 {
        return retime(motion, limits);
    }
    let batch = |grid: &Grid<'_, T, M>,
                 knots: &[TimeKnot<T>],
                 jets: &[NodeJets<T>],
                 failed: &mut dyn Failed<T>| {
        certify_on_threads(grid, limits, knots, jets, failed, threads)
    };
    let prepare = |grid: &Grid<'_, T, M>, knots: &mut [TimeKnot<T>], jets: &mut [NodeJets<T>]| {
        prepare_on_threads(grid, limits, knots, jets, threads);
    };
    retime_with(motion, limits, Some((&batch, &prepare)))
}
