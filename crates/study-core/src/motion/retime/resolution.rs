//! The resolution of a retiming: the grid's cells a Bézier piece (automatic or given), and the
//! fraction of the limits the profile keeps at that resolution.

use super::*;

/// The automatic resolution ([`RetimeLimits::cells_per_piece`] 0): at least this many cells a
/// Bézier piece of the cubic construction ...
pub const AUTO_MIN_CELLS_PER_PIECE: usize = 1;
/// ... and of Algorithm 1 (a motion with any segment that is not the cubic construction's):
/// near its GC¹ joints, where the parametric speed jumps and varies fast within a piece, the
/// law exceeds the limits between coarser nodes and the repairs slow the whole motion (on long
/// motions at 2 cells a piece 6–10 % above time-optimal, at 8 within 3 %) ...
pub const AUTO_MIN_CELLS_PER_PIECE_QB: usize = 8;
/// ... and at least this many cells in all (up to [`AUTO_MAX_CELLS_PER_PIECE`] a piece).
pub const AUTO_MIN_CELLS: usize = 1024;
/// The most cells a piece the automatic resolution takes.
pub const AUTO_MAX_CELLS_PER_PIECE: usize = 32;
/// The largest `cells_per_piece`.
pub const MAX_CELLS_PER_PIECE: usize = 4096;

/// The profile is computed with this fraction of every limit (`1 - 2^-8`) ...
const PROFILE_FRACTION: f64 = 1.0 - 1.0 / 256.0;
/// ... and with this wider margin (`1 - 2^-6`) at the coarsest automatic resolution of the
/// motion's construction ([`AUTO_MIN_CELLS_PER_PIECE`] cells a piece for the cubic
/// construction, [`AUTO_MIN_CELLS_PER_PIECE_QB`] for Algorithm 1). The law's excess between
/// the nodes, and the chord's error of its certificate, grow with the square of a cell's
/// width, so the cubic's cells at 1 a piece (twice as long as at 2) need four times the margin
/// to settle in the first round; near Algorithm 1's GC¹ joints the parametric speed varies
/// fast within a piece, and at 8 cells a piece with the narrower margin half of its cells fail
/// the first round, whose repairs then slow the law about as much (the benchmark's motion:
/// 4,242 of 8,000 cells fail and the law takes 294.40 s; with this margin 13 cells and 294.51
/// s, in 40 % of the time).
const PROFILE_FRACTION_WIDE: f64 = 1.0 - 1.0 / 64.0;

/// The coarsest automatic resolution of `motion`: [`AUTO_MIN_CELLS_PER_PIECE`] where every
/// segment is the cubic construction's, else [`AUTO_MIN_CELLS_PER_PIECE_QB`] (Algorithm 1's
/// pieces, with their GC¹ joints, are among them).
fn coarsest_cells_per_piece<T: Real, M: MotionCurve<T> + ?Sized>(motion: &M) -> usize {
    let cubic = motion
        .segments()
        .iter()
        .all(|s| s.method() == crate::Method::Cubic);
    if cubic {
        AUTO_MIN_CELLS_PER_PIECE
    } else {
        AUTO_MIN_CELLS_PER_PIECE_QB
    }
}

/// The fraction of every limit the profile on `grid` is computed with.
pub(super) fn profile_fraction<T: Real, M: MotionCurve<T> + ?Sized>(grid: &Grid<'_, T, M>) -> T {
    T::from_f64(if grid.g <= coarsest_cells_per_piece(grid.motion) {
        PROFILE_FRACTION_WIDE
    } else {
        PROFILE_FRACTION
    })
}

/// The cells a Bézier piece of a retiming of `motion` under `limits` takes: `cells_per_piece`
/// if given, else `max(AUTO_MIN_CELLS_PER_PIECE, ⌈AUTO_MIN_CELLS / pieces⌉)`, at most
/// `AUTO_MAX_CELLS_PER_PIECE` (1 a piece for a motion of 1,024 pieces or more, that is 512
/// segments, 2 a piece from 512 pieces, 32 a piece for one of 32 pieces or fewer);
/// [`AUTO_MIN_CELLS_PER_PIECE_QB`] instead of [`AUTO_MIN_CELLS_PER_PIECE`] where a segment is
/// not the cubic construction's.
#[must_use]
pub fn cells_per_piece<T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    limits: &RetimeLimits<'_, T>,
) -> usize {
    if limits.cells_per_piece > 0 {
        return limits.cells_per_piece;
    }
    let pieces = (2 * motion.segments().len()).max(1);
    AUTO_MIN_CELLS
        .div_ceil(pieces)
        .clamp(coarsest_cells_per_piece(motion), AUTO_MAX_CELLS_PER_PIECE)
}

/// The number of [`TimeKnot`]s a retiming of `motion` writes: [`cells_per_piece`] for every
/// Bézier piece (two a segment), and one.
#[must_use]
pub fn time_knot_count<T: Real, M: MotionCurve<T> + ?Sized>(
    motion: &M,
    limits: &RetimeLimits<'_, T>,
) -> usize {
    2 * motion.segments().len() * cells_per_piece(motion, limits) + 1
}
