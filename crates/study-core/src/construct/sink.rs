//! Where a construction puts its segments: written in place, once.
//!
//! A [`Segment`] is about 1 KB in f64 (BENCHMARKS.md, "Memory"); a construction that builds it
//! on the stack and hands it on by value pays a copy at every hand-over, which at a thousand
//! poses costs as much as the arithmetic. A sink gives the construction the storage of segment
//! `i` to fill: the `Vec` of [`crate::MotionSpline`], the caller's slice of
//! [`crate::build_motion_into`], or a closure that takes segments by value
//! ([`crate::build_motion`]).

use crate::{Error, Real, Result, Segment};

/// Storage for the segments of a construction, filled in order `0, 1, …`.
pub trait SegmentSink<T> {
    /// Let `fill` write segment `i` in place (it sets every field); then `check` reads it
    /// (the quality gate). An error of `check` is returned, and the segment may stay stored.
    ///
    /// # Errors
    /// [`Error::CapacityExceeded`] if there is no room for segment `i`, and what `check` or
    /// the sink itself reports.
    fn put(
        &mut self,
        i: usize,
        fill: impl FnOnce(&mut Segment<T>),
        check: impl FnOnce(&Segment<T>) -> Result<()>,
    ) -> Result<()>;
}

#[cfg(feature = "alloc")]
impl<T: Real> SegmentSink<T> for alloc::vec::Vec<Segment<T>> {
    #[inline]
    fn put(
        &mut self,
        _i: usize,
        fill: impl FnOnce(&mut Segment<T>),
        check: impl FnOnce(&Segment<T>) -> Result<()>,
    ) -> Result<()> {
        self.push(Segment::placeholder());
        let last = self.len() - 1;
        fill(&mut self[last]);
        check(&self[last])
    }
}

impl<T: Real> SegmentSink<T> for [Segment<T>] {
    #[inline]
    fn put(
        &mut self,
        i: usize,
        fill: impl FnOnce(&mut Segment<T>),
        check: impl FnOnce(&Segment<T>) -> Result<()>,
    ) -> Result<()> {
        let capacity = self.len();
        let slot = self.get_mut(i).ok_or(Error::CapacityExceeded {
            needed: i + 1,
            capacity,
        })?;
        fill(slot);
        check(slot)
    }
}

/// A sink that hands each checked segment by value to a closure `(index, segment)`.
pub struct Emit<F>(pub F);

impl<T: Real, F: FnMut(usize, Segment<T>) -> Result<()>> SegmentSink<T> for Emit<F> {
    #[inline]
    fn put(
        &mut self,
        i: usize,
        fill: impl FnOnce(&mut Segment<T>),
        check: impl FnOnce(&Segment<T>) -> Result<()>,
    ) -> Result<()> {
        let mut s = Segment::placeholder();
        fill(&mut s);
        check(&s)?;
        (self.0)(i, s)
    }
}
