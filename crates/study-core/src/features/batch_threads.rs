//! Batch evaluation split over the machine's cores (feature `std`): [`matrices_into_threads`],
//! and [`batch_on_threads`] for any of the batch functions.
//!
//! Evaluating a million poses into a fresh array is bound as much by the operating system
//! handing out the array's pages as by the arithmetic; both split over threads. The batch is
//! cut into chunks that the threads take in turn from a shared queue, so that a thread slowed
//! down by other work on its core does less of it instead of holding up the end. Each chunk
//! is [`MotionCurve::matrices_into`] on its part of `ts` and `out`: the results are the same
//! bit for bit, and so is the error (that of the first failing parameter in order).

use crate::{Error, MotionCurve, Real, Result};
use std::sync::Mutex;

/// The fewest parameters for a second thread: below that, starting it costs more than it
/// saves.
pub const MIN_PER_THREAD: usize = 32_768;

/// Parameters per chunk of work (2 MiB of f64 output).
const CHUNK: usize = 16_384;

/// [`MotionCurve::matrices_into`] on up to `threads` threads (`0`: as many as the machine
/// has cores; never more than one per [`MIN_PER_THREAD`] parameters). Short batches, and a
/// system that refuses a thread, run on the calling thread alone.
///
/// # Errors
/// As [`MotionCurve::matrices_into`]: [`Error::LengthMismatch`], or the error of the first
/// parameter that fails (then `out` is partly written).
///
/// ```
/// use study_core::{Displacement, MotionCurve, MotionOptions, MotionSpline, matrices_into_threads};
/// let poses: Vec<_> = (0..9)
///     .map(|i| Displacement::from_axis_angle([1.0, 0.2, 0.1], 0.3 * i as f64, [i as f64, 0.0, 0.1]).unwrap())
///     .collect();
/// let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
/// let ts: Vec<f64> = (0..100_000).map(|k| 8.0 * k as f64 / 99_999.0).collect();
/// let mut out = vec![[[0.0; 4]; 4]; ts.len()];
/// matrices_into_threads(&m, &ts, &mut out, 0).unwrap();
/// assert_eq!(out[12_345], m.matrix(ts[12_345]).unwrap());
/// ```
pub fn matrices_into_threads<T: Real, M: MotionCurve<T> + Sync + ?Sized>(
    motion: &M,
    ts: &[T],
    out: &mut [[[T; 4]; 4]],
    threads: usize,
) -> Result<()> {
    if ts.len() != out.len() {
        return motion.matrices_into(ts, out);
    }
    batch_on_threads(ts, out, 1, threads, |t, o| motion.matrices_into(t, o))
}

/// Any batch evaluation on up to `threads` threads (`0`: as many as the machine has cores;
/// never more than one per [`MIN_PER_THREAD`] parameters): `eval(ts_part, out_part)` on
/// contiguous parts, `out` holding `stride` results per parameter (`out.len()` must be
/// `ts.len() * stride`, else `eval` gets the whole batch, which reports the mismatch). The
/// error is that of the earliest failing part, which for the batch functions of
/// [`MotionCurve`] is the error of the first failing parameter.
///
/// ```
/// use study_core::{batch_on_threads, Displacement, MotionCurve, MotionOptions, MotionSpline};
/// let poses: Vec<_> = (0..9)
///     .map(|i| Displacement::from_axis_angle([1.0, 0.2, 0.1], 0.3 * i as f64, [i as f64, 0.0, 0.1]).unwrap())
///     .collect();
/// let m = MotionSpline::new(&poses, None, &MotionOptions::default()).unwrap();
/// let ts: Vec<f64> = (0..100_000).map(|k| 8.0 * k as f64 / 99_999.0).collect();
/// // The paths of two body points: two results per parameter.
/// let xs = [[0.0, 0.0, 0.1], [0.2, 0.0, 0.0]];
/// let mut out = vec![[0.0; 3]; 2 * ts.len()];
/// batch_on_threads(&ts, &mut out, 2, 0, |t, o| m.points_into(t, &xs, o)).unwrap();
/// assert_eq!(out[2 * 777 + 1], m.point(ts[777], xs[1]).unwrap());
/// ```
///
/// # Errors
/// Whatever `eval` returns for the earliest failing part.
pub fn batch_on_threads<T: Sync, O: Send>(
    ts: &[T],
    out: &mut [O],
    stride: usize,
    threads: usize,
    eval: impl Fn(&[T], &mut [O]) -> Result<()> + Sync,
) -> Result<()> {
    let most = ts.len() / MIN_PER_THREAD;
    if most < 2 || threads == 1 || stride == 0 || ts.len().checked_mul(stride) != Some(out.len()) {
        return eval(ts, out);
    }
    // Asked only for long batches: the count of cores can cost a few system calls.
    let wanted = match threads {
        0 => std::thread::available_parallelism().map_or(1, usize::from),
        n => n,
    };
    let workers = wanted.min(most);
    if workers < 2 {
        return eval(ts, out);
    }
    let queue = Mutex::new(
        ts.chunks(CHUNK)
            .zip(out.chunks_mut(CHUNK * stride))
            .enumerate(),
    );
    // Take chunks until none is left; the first failing chunk (by index) and its error.
    let work = || -> core::result::Result<(), (usize, Error)> {
        let mut first: core::result::Result<(), (usize, Error)> = Ok(());
        loop {
            let Some((k, (t, o))) = queue.lock().ok().and_then(|mut q| q.next()) else {
                return first;
            };
            // A thread takes chunks in increasing order: its first error is its earliest.
            if let Err(e) = eval(t, o)
                && first.is_ok()
            {
                first = Err((k, e));
            }
        }
    };
    let results = std::thread::scope(|scope| {
        // Helpers the system refuses are simply missing: the queue is served by the rest.
        let helpers: alloc::vec::Vec<_> = (1..workers)
            .filter_map(|_| std::thread::Builder::new().spawn_scoped(scope, work).ok())
            .collect();
        let mut results = alloc::vec![work()];
        for h in helpers {
            results.push(h.join().unwrap_or(Err((
                usize::MAX,
                Error::InvalidData {
                    reason: "a batch thread panicked",
                },
            ))));
        }
        results
    });
    match results
        .into_iter()
        .filter_map(|r| r.err())
        .min_by_key(|(k, _)| *k)
    {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}
