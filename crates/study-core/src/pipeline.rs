//! Construction with the quality check on a second thread (feature `std`).
//!
//! The default check of [`MotionOptions::max_speed_ratio`] samples every segment's speed and
//! costs about as much as building it. Segments do not depend on the check, so a second
//! thread can check each finished chunk of segments while the first builds the next one.
//! Nothing else changes:
//! - a motion that passes is the same, bit for bit, as the one built on one thread;
//! - if anything fails (a condition of (17), the self-check, the quality check), the motion
//!   is built again on one thread, which reports exactly the error it always reports.
//!
//! Short inputs, machines with one core, builds without a limit, and an operating system
//! that refuses a thread take the one-thread path from the start.

use crate::image::unit_of_length;
use crate::motion::{build_motion, check_quality};
use crate::spline::segment_count;
use crate::{Displacement, Error, ImageKind, MotionOptions, Real, Segment};
use alloc::vec::Vec;
use core::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

/// The fewest segments for which the second thread pays (starting one costs tens of µs).
pub(crate) const MIN_SEGMENTS: usize = 128;

/// Segments handed to the checking thread at a time.
const CHUNK: usize = 16;

/// The segments of the motion through `poses` with the quality check on a second thread, or
/// `None` where that does not apply or anything failed (the caller then builds on one
/// thread).
pub(crate) fn build_checked_in_parallel<T: Real>(
    poses: &[Displacement<T>],
    params: &[T],
    options: &MotionOptions<'_, T>,
) -> Option<(ImageKind, Vec<Segment<T>>)> {
    let limit = options.max_speed_ratio?;
    let count = segment_count(poses.len());
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    if poses.len() < 3 || count < MIN_SEGMENTS || cores < 2 {
        return None;
    }
    // The same unit of length as the one-thread check.
    let length = unit_of_length(poses);
    let unchecked = MotionOptions {
        max_speed_ratio: None,
        ..*options
    };
    let failed = &AtomicBool::new(false);
    let mut segments = Vec::with_capacity(count);
    let built = std::thread::scope(|scope| {
        // Copies of full chunks go to the checker, which hands the buffers back for reuse;
        // the builder keeps the segments themselves (and pays for their fresh memory, so
        // that the two threads have about the same work).
        let (send, receive) = mpsc::channel::<Vec<Segment<T>>>();
        let (recycle, reuse) = mpsc::channel::<Vec<Segment<T>>>();
        let checker = std::thread::Builder::new()
            .spawn_scoped(scope, move || {
                for mut chunk in receive {
                    if chunk
                        .iter()
                        .any(|s| check_quality(s, limit, length).is_err())
                    {
                        failed.store(true, Ordering::Relaxed);
                        return;
                    }
                    chunk.clear();
                    let _ = recycle.send(chunk);
                }
            })
            .ok()?;
        let mut chunk = Vec::with_capacity(CHUNK);
        let built = build_motion(poses, params, &unchecked, |_, segment| {
            if failed.load(Ordering::Relaxed) {
                return Err(Error::InvalidData {
                    reason: "stopped: a segment failed the quality check",
                });
            }
            segments.push(segment);
            chunk.push(segment);
            if chunk.len() == CHUNK {
                let next = reuse
                    .try_recv()
                    .unwrap_or_else(|_| Vec::with_capacity(CHUNK));
                // A closed channel means the checker has stopped, which it signals itself.
                let _ = send.send(core::mem::replace(&mut chunk, next));
            }
            Ok(())
        });
        if !chunk.is_empty() {
            let _ = send.send(chunk);
        }
        drop(send);
        let checked = checker.join().is_ok() && !failed.load(Ordering::Relaxed);
        match built {
            Ok((image, n)) if checked && n == count => Some(image),
            _ => None,
        }
    })?;
    Some((built, segments))
}
