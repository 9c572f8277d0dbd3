//! The grid of the path parameter a retiming works on (its nodes and cells), and the cache of
//! the path's jets at its nodes ([`NodeJets`]): the same at every pass and every round of
//! repairs, so computed once a node where the caller gives storage for them.

use super::*;

/// The path's second-order jets at one node of a retiming's grid (both one-sided jets at a
/// joint of Bézier pieces), cached across the profile's passes and the rounds of repairs, and
/// given to the certificate of the cells that end there. Storage for
/// [`retime_into_cached`]: fill a slice with
/// [`NodeJets::placeholder`]; its content is working data of one retiming.
#[derive(Clone, Copy, Debug)]
pub struct NodeJets<T> {
    /// Each side's jet at its local parameter in its piece's carrier ([`PathJet::at`]),
    /// written here ([`path_jet_into`]).
    jets: [Option<PathJet<T>>; 2],
    /// Side 1 is side 0's jet (the node is not a joint of two curves): not kept twice, side 1
    /// is then left empty.
    shared: bool,
    filled: bool,
}

impl<T: Real> NodeJets<T> {
    /// An empty entry to fill storage for [`retime_into_cached`].
    #[must_use]
    pub fn placeholder() -> Self {
        Self {
            jets: [None, None],
            shared: false,
            filled: false,
        }
    }

    /// Mark the entry empty (the start of a retiming: its content belongs to another).
    pub(super) fn forget(&mut self) {
        self.filled = false;
    }

    /// Fill the entry with node `k` of `grid` (at the parameter `tk` of its knot); `false`
    /// (left empty) where the jets cannot be computed (the pass that needs them then finds the
    /// error). For the threads' first round.
    #[cfg(feature = "std")]
    pub(super) fn fill_at<M: MotionCurve<T> + ?Sized>(
        &mut self,
        grid: &Grid<'_, T, M>,
        k: usize,
        tk: T,
        memo: &mut CarrierMemo<T>,
    ) -> bool {
        grid.sides(k, tk, memo, self).is_ok()
    }

    /// The node's path data, with the limited body `points` (if `use_points`).
    pub(super) fn node<'p>(&self, points: &'p [[T; 3]], use_points: bool) -> Node<'_, 'p, T> {
        Node {
            // (A shared side is one constraint, not two: side 1 is then empty.)
            sides: self.jets.each_ref().map(Option::as_ref),
            points,
            use_points,
        }
    }

    /// The jet of side `side` (0: the piece the node starts or lies in, 1: the piece that ends
    /// at the node) with its local parameter, if computed.
    pub(super) fn side(&self, side: usize) -> Option<(T, &PathJet<T>)> {
        if self.filled {
            let i = if self.shared { 0 } else { side };
            self.jets[i].as_ref().map(|jet| (jet.at, jet))
        } else {
            None
        }
    }
}

impl<T: Real> Default for NodeJets<T> {
    fn default() -> Self {
        Self::placeholder()
    }
}

/// The grid: node `k = q G + j` lies in piece `q` at `s = j / G`.
pub(super) struct Grid<'m, T, M: ?Sized> {
    pub(super) motion: &'m M,
    pub(super) g: usize,
    pub(super) pieces: usize,
    pub(super) _t: PhantomData<T>,
}

impl<T: Real, M: MotionCurve<T> + ?Sized> Grid<'_, T, M> {
    /// The parameter of node `k`.
    pub(super) fn t(&self, k: usize) -> T {
        let (q, j) = (k / self.g, k % self.g);
        if q == self.pieces {
            return piece_interval(self.motion, q - 1).1;
        }
        let (a, b) = piece_interval(self.motion, q);
        if j == 0 {
            a
        } else {
            a + (b - a) * (T::from_usize(j) / T::from_usize(self.g))
        }
    }

    /// The parameter of node `k` of the `n` nodes, if there is one (for the threads' runs).
    #[cfg(feature = "std")]
    pub(super) fn t_of(&self, k: Option<usize>, n: usize) -> Option<T> {
        k.filter(|k| *k < n).map(|k| self.t(k))
    }

    /// The path's jets at node `k` (both sides at a joint of pieces), each with the local
    /// parameter in its piece's carrier it was computed at: that of the node's parameter
    /// `tk = t_k` (its knot's: [`Grid::t`], not computed again), as the certificate of a cell
    /// ending there computes it (so that it can take these jets).
    ///
    /// `memo` holds the carriers last used (a pass visits the nodes in order: each carrier is
    /// made once a pass).
    pub(super) fn sides(
        &self,
        k: usize,
        tk: T,
        memo: &mut CarrierMemo<T>,
        out: &mut NodeJets<T>,
    ) -> Result<()> {
        let (q, j) = (k / self.g, k % self.g);
        // (In place: a node's jets are 328 bytes in f64, written where they are kept.)
        out.filled = false;
        out.shared = false;
        out.jets = [None, None];
        let mut side = |q: usize, i: usize, out: &mut NodeJets<T>| -> Result<()> {
            let carrier = memo.carrier(self.motion, q);
            carrier.jet_into(carrier.local(tk), &mut out.jets[i]);
            match out.jets[i] {
                Some(_) => Ok(()),
                None => Err(Error::CurveMeetsExceptionalSpace { segment: q / 2 }),
            }
        };
        if q < self.pieces {
            side(q, 0, out)?;
        }
        if j == 0 && q > 0 {
            if q < self.pieces && carrier_key(self.motion, q) == carrier_key(self.motion, q - 1) {
                // The middle of a cubic segment: both pieces are halves of one curve, at one
                // parameter of it (one jet, one constraint).
                out.shared = true;
            } else {
                side(q - 1, 1, out)?;
            }
        }
        out.filled = true;
        Ok(())
    }

    /// Cell `k` of the law `knots` for its certificate (its piece's carrier from `memo`).
    pub(super) fn cell<'a>(
        &self,
        k: usize,
        knots: &'a [TimeKnot<T>],
        memo: &'a mut CarrierMemo<T>,
    ) -> CellData<'a, T> {
        let q = (k / self.g).min(self.pieces - 1);
        CellData {
            carrier: memo.carrier(self.motion, q),
            k0: &knots[k],
            k1: &knots[k + 1],
            segment: q / 2,
        }
    }

    /// The Bézier piece of cell `k`: its points and interval.
    pub(super) fn cell_piece(&self, k: usize) -> (usize, [[T; 8]; 5], T, T) {
        let q = (k / self.g).min(self.pieces - 1);
        let (b, a, e) = piece_of(self.motion, q);
        (q, b, a, e)
    }
}

/// The shorter of the cells at a node at `tk` between the nodes at `prev` and `next` (what
/// the profile's brake rule at the node takes).
pub(super) fn shorter_cell<T: Real>(prev: Option<T>, tk: T, next: Option<T>) -> T {
    match (prev, next) {
        (Some(a), Some(b)) => (tk - a).min(b - tk),
        (Some(a), None) => tk - a,
        (None, Some(b)) => b - tk,
        (None, None) => T::ZERO,
    }
}

/// The two carriers last asked for (a joint's node needs both of its pieces'), computed when
/// first asked for.
pub(super) struct CarrierMemo<T> {
    carriers: [Carrier<T>; 2],
    /// The entry to replace next.
    next: usize,
}

impl<T: Real> CarrierMemo<T> {
    pub(super) fn new() -> Self {
        let empty = || Carrier {
            key: usize::MAX,
            b: [[T::ZERO; 8]; 5],
            cubic: false,
            a: T::ZERO,
            span: T::ZERO,
        };
        Self {
            carriers: [empty(), empty()],
            next: 0,
        }
    }

    /// The [`Carrier`] of piece `q` of `motion`.
    pub(super) fn carrier<M: MotionCurve<T> + ?Sized>(
        &mut self,
        motion: &M,
        q: usize,
    ) -> &Carrier<T> {
        let key = carrier_key(motion, q);
        let i = match self.carriers.iter().position(|c| c.key == key) {
            Some(i) => i,
            None => {
                let i = self.next;
                self.next = 1 - i;
                self.carriers[i] = carrier_of(motion, q);
                i
            }
        };
        &self.carriers[i]
    }
}

/// The path data of the nodes a pass of the profile visits: from the cache of the nodes' jets
/// (filled on first use), or, without one, computed into two slots (a pass looks at a node
/// and its neighbour only).
pub(super) struct Nodes<'c, 'p, T> {
    cache: &'c mut [NodeJets<T>],
    slots: [(usize, NodeJets<T>); 2],
    points: &'p [[T; 3]],
    use_points: bool,
    memo: CarrierMemo<T>,
}

impl<'c, 'p, T: Real> Nodes<'c, 'p, T> {
    /// The nodes of `lim`'s retiming with the cache `cache` (empty: none).
    pub(super) fn new(cache: &'c mut [NodeJets<T>], lim: &RetimeLimits<'p, T>) -> Self {
        Self {
            cache,
            slots: [(usize::MAX, NodeJets::placeholder()); 2],
            points: lim.points,
            use_points: lim.has_points(),
            memo: CarrierMemo::new(),
        }
    }

    /// Node `k` of `grid` (the parameter of its knot `knots[k]`).
    pub(super) fn get<M: MotionCurve<T> + ?Sized>(
        &mut self,
        grid: &Grid<'_, T, M>,
        knots: &[TimeKnot<T>],
        k: usize,
    ) -> Result<Node<'_, 'p, T>> {
        let at = self.fill(grid, k, knots[k].t)?;
        Ok(self.node(at))
    }

    /// Nodes `k` and `k + 1` of `grid` (a cell's two ends).
    pub(super) fn pair<M: MotionCurve<T> + ?Sized>(
        &mut self,
        grid: &Grid<'_, T, M>,
        knots: &[TimeKnot<T>],
        k: usize,
    ) -> Result<[Node<'_, 'p, T>; 2]> {
        let at0 = self.fill(grid, k, knots[k].t)?;
        let at1 = self.fill(grid, k + 1, knots[k + 1].t)?;
        Ok([self.node(at0), self.node(at1)])
    }

    /// Make node `k`'s jets present: where they are (`Ok(Ok(k))` in the cache, `Ok(Err(i))`
    /// in slot `i`).
    fn fill<M: MotionCurve<T> + ?Sized>(
        &mut self,
        grid: &Grid<'_, T, M>,
        k: usize,
        tk: T,
    ) -> Result<core::result::Result<usize, usize>> {
        if k < self.cache.len() {
            let c = &mut self.cache[k];
            if !c.filled {
                grid.sides(k, tk, &mut self.memo, c)?;
            }
            return Ok(Ok(k));
        }
        if let Some(i) = self.slots.iter().position(|s| s.0 == k) {
            return Ok(Err(i));
        }
        // The slot that does not hold the neighbour just visited.
        let i = usize::from(self.slots[0].0.abs_diff(k) == 1);
        self.slots[i].0 = usize::MAX;
        grid.sides(k, tk, &mut self.memo, &mut self.slots[i].1)?;
        self.slots[i].0 = k;
        Ok(Err(i))
    }

    /// The node whose jets [`Nodes::fill`] made present at `at`.
    fn node(&self, at: core::result::Result<usize, usize>) -> Node<'_, 'p, T> {
        let entry = match at {
            Ok(k) => &self.cache[k],
            Err(i) => &self.slots[i].1,
        };
        entry.node(self.points, self.use_points)
    }
}
