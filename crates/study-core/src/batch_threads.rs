//! Batch evaluation split over the machine's cores (feature `std`).
//!
//! Evaluating a million poses into a fresh array is bound as much by the operating system
//! handing out the array's pages as by the arithmetic; both split cleanly over threads, each
//! filling its own contiguous part of the output. The results are those of
//! [`MotionCurve::matrices_into`] bit for bit (each part runs it), and so is the error: the
//! one of the first failing parameter in order.

use crate::{MotionCurve, Real, Result};

/// The fewest parameters a thread is given: below that, starting it costs more than it saves.
pub const MIN_PER_THREAD: usize = 32_768;

/// [`MotionCurve::matrices_into`] on up to `threads` threads (`0`: as many as the machine
/// has cores), each evaluating a contiguous part of `ts` into the same part of `out`.
/// Short batches, and a system that refuses a thread, run on the calling thread.
///
/// # Errors
/// As [`MotionCurve::matrices_into`]: [`crate::Error::LengthMismatch`], or the error of the
/// first parameter that fails (then `out` is partly written).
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
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let wanted = if threads == 0 { cores } else { threads };
    let parts = wanted.min(ts.len() / MIN_PER_THREAD).max(1);
    if parts == 1 {
        return motion.matrices_into(ts, out);
    }
    let size = ts.len().div_ceil(parts);
    std::thread::scope(|scope| {
        let mut jobs = ts.chunks(size).zip(out.chunks_mut(size));
        let first = jobs.next();
        // The other parts, each on a thread of its own if the system gives one (its work is
        // sent once it runs), else kept to be evaluated here.
        let parts: alloc::vec::Vec<_> = jobs
            .map(|job| {
                let (send, receive) = std::sync::mpsc::channel::<(&[T], &mut [[[T; 4]; 4]])>();
                let worker = std::thread::Builder::new().spawn_scoped(scope, move || {
                    receive
                        .recv()
                        .map_or(Ok(()), |(t, o)| motion.matrices_into(t, o))
                });
                match worker {
                    Ok(handle) => match send.send(job) {
                        Ok(()) => Part::Thread(handle),
                        Err(back) => Part::Here(back.0),
                    },
                    Err(_) => Part::Here(job),
                }
            })
            .collect();
        let mut result = first.map_or(Ok(()), |(t, o)| motion.matrices_into(t, o));
        for part in parts {
            let r = match part {
                Part::Here((t, o)) => motion.matrices_into(t, o),
                Part::Thread(handle) => handle.join().unwrap_or(Err(crate::Error::InvalidData {
                    reason: "a batch thread panicked",
                })),
            };
            // The first error in the order of the parameters.
            if result.is_ok() {
                result = r;
            }
        }
        result
    })
}

/// A part of the batch: on its own thread, or still to be evaluated on this one.
enum Part<'scope, R, J> {
    Thread(std::thread::ScopedJoinHandle<'scope, R>),
    Here(J),
}
