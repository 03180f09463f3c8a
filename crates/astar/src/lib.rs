//! A* shortest paths on occupancy grids: the paper's Section 2.4 (Eq. 7-8).
//!
//! `f(n) = g(n) + h(n)`: `g` is the exact length walked from the start, `h` the heuristic
//! estimate to the goal, Euclidean by default (Eq. 8), octile or Manhattan selectable.
//!
//! Design choices (all for speed on large maps without giving up exactness):
//! - **Flat arrays indexed by cell**, no hashing: per cell a 4-byte state word (the
//!   open/closed mark, the parent as one of eight moves, the cell's move mask) and an
//!   8-byte exact `g`, allocated once per [`AStar`] and reused between queries. A
//!   generation counter replaces clearing: a mark is valid only for the current query.
//! - **Move masks**: the legal moves of a cell (no corner cutting included) are one byte,
//!   computed the first time the cell is expanded and kept, so the inner loop makes no
//!   bounds tests and reads no grid bits.
//! - **Exact costs.** `g` is a pair of whole numbers (straight, diagonal) compared exactly
//!   ([`Length`]), so the returned length is exact and equal-cost paths are detected as
//!   equal. The open list is ordered by `f` as a float (the heuristic is irrational
//!   anyway); ties go to the larger `g` (as an `f32`), then to the smaller cell index,
//!   which makes the returned path deterministic.
//! - **A bucket queue on `f`** in front of a small 4-ary heap of packed 128-bit keys: most
//!   pushes are a vector append, and pops come out in exactly the order one big heap
//!   would give.
//! - **No corner cutting**: neighbours follow the grid's rule (a diagonal step needs
//!   both orthogonal cells free), which is the rule of the Moving AI benchmark answers.
//!
//! Admissibility: Euclidean and octile never overestimate, with either connectivity, so
//! the path is shortest. Manhattan overestimates diagonal moves, so with
//! eight-connectivity it is faster but may return a longer path (the paper mentions it
//! as a "simpler" alternative; it is exact only with four-connectivity).
//!
//! ```
//! use boustro_astar::{astar, Heuristic};
//! use boustro_grid::{Cell, Connectivity, Grid};
//! let g = Grid::from_ascii("....\n.##.\n....").unwrap();
//! let r = astar(&g, Cell::new(1, 0), Cell::new(1, 3), Connectivity::Eight, Heuristic::Euclidean)
//!     .unwrap()
//!     .expect("a path exists");
//! assert_eq!(r.cells.first(), Some(&Cell::new(1, 0)));
//! assert_eq!(r.cells.last(), Some(&Cell::new(1, 3)));
//! // no corner cutting around the wall: up, three steps along the top, down
//! assert_eq!(r.length.to_f64(), 5.0);
//! ```
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

use boustro_grid::{Cell, Connectivity, Grid, Length};
use serde::{Deserialize, Serialize};

/// The heuristic `h(n)` of Eq. 7.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Heuristic {
    /// Straight-line distance between cell centres (Eq. 8), the paper's choice.
    #[default]
    Euclidean,
    /// Octile distance: the exact distance on an empty eight-connected grid.
    Octile,
    /// Manhattan distance (exact only for four-connectivity).
    Manhattan,
    /// No heuristic: Dijkstra's algorithm.
    Zero,
}

impl Heuristic {
    /// The estimate from `a` to `b`.
    ///
    /// ```
    /// use boustro_astar::Heuristic;
    /// use boustro_grid::Cell;
    /// let (a, b) = (Cell::new(0, 0), Cell::new(3, 4));
    /// assert_eq!(Heuristic::Euclidean.estimate(a, b), 5.0);
    /// assert_eq!(Heuristic::Manhattan.estimate(a, b), 7.0);
    /// assert!((Heuristic::Octile.estimate(a, b) - (1.0 + 3.0 * 2f64.sqrt())).abs() < 1e-12);
    /// ```
    pub fn estimate(self, a: Cell, b: Cell) -> f64 {
        let dr = a.row.abs_diff(b.row) as f64;
        let dc = a.col.abs_diff(b.col) as f64;
        match self {
            Heuristic::Euclidean => (dr * dr + dc * dc).sqrt(),
            Heuristic::Octile => {
                let (lo, hi) = if dr < dc { (dr, dc) } else { (dc, dr) };
                hi - lo + lo * std::f64::consts::SQRT_2
            }
            Heuristic::Manhattan => dr + dc,
            Heuristic::Zero => 0.0,
        }
    }

    /// `f = g + h` as a float, for a `g` of `(straight, diagonal)` steps at `cell`.
    ///
    /// For the octile, Manhattan and zero heuristics `h` is itself a whole number of
    /// straight and diagonal steps, so `f` is formed from the summed integer pair: equal
    /// values of `f` (the plateaus of open areas) give bit-identical floats, and the
    /// open list's tie-break on `g` takes effect. Since `sqrt(2)` is irrational, different
    /// pairs never collide.
    #[inline]
    fn f_value(self, g: (u32, u32), cell: Cell, goal: Cell) -> f64 {
        let dr = cell.row.abs_diff(goal.row) as u64;
        let dc = cell.col.abs_diff(goal.col) as u64;
        let (hs, hd) = match self {
            Heuristic::Euclidean => {
                let h = ((dr * dr + dc * dc) as f64).sqrt();
                return g.0 as f64 + g.1 as f64 * std::f64::consts::SQRT_2 + h;
            }
            Heuristic::Octile => (dr.max(dc) - dr.min(dc), dr.min(dc)),
            Heuristic::Manhattan => (dr + dc, 0),
            Heuristic::Zero => (0, 0),
        };
        (g.0 as u64 + hs) as f64 + (g.1 as u64 + hd) as f64 * std::f64::consts::SQRT_2
    }

    /// Parse `euclidean`, `octile`, `manhattan` or `zero` (also `dijkstra`).
    pub fn parse(text: &str) -> Option<Heuristic> {
        match text.to_ascii_lowercase().as_str() {
            "euclidean" => Some(Heuristic::Euclidean),
            "octile" => Some(Heuristic::Octile),
            "manhattan" => Some(Heuristic::Manhattan),
            "zero" | "dijkstra" => Some(Heuristic::Zero),
            _ => None,
        }
    }
}

/// A shortest path: the cells from start to goal inclusive and its exact length.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Route {
    /// The cells, start first, goal last; consecutive cells are one legal step apart.
    pub cells: Vec<Cell>,
    /// The exact length.
    pub length: Length,
}

/// A query that cannot be answered because an end point is unusable.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RouteError {
    /// The cell is outside the grid.
    #[error("cell {cell} is outside the {rows} x {cols} map")]
    OutOfBounds {
        /// The cell.
        cell: Cell,
        /// Rows of the map.
        rows: u32,
        /// Columns of the map.
        cols: u32,
    },
    /// The cell is an obstacle.
    #[error("cell {cell} is an obstacle")]
    Blocked {
        /// The cell.
        cell: Cell,
    },
}

/// Check that `cell` is a free cell of `grid`.
pub fn check_free(grid: &Grid, cell: Cell) -> Result<(), RouteError> {
    if !grid.contains(cell) {
        Err(RouteError::OutOfBounds {
            cell,
            rows: grid.rows(),
            cols: grid.cols(),
        })
    } else if !grid.is_free(cell) {
        Err(RouteError::Blocked { cell })
    } else {
        Ok(())
    }
}

/// The eight moves in the order of [`Connectivity::offsets`]: bit `k` of a cell's move
/// mask allows move `k`. Bits 0-3 are the orthogonal moves, 4-7 the diagonals.
const MOVES: [(i32, i32); 8] = Connectivity::EIGHT_OFFSETS;

/// For each diagonal move (bits 4-7), the two orthogonal moves it needs (no corner
/// cutting): north-east needs north and east, and so on.
const DIAGONAL_NEEDS: [u8; 4] = [0b0011, 0b0110, 0b1100, 0b1001];

/// Stored move masks are XORed with this impossible mask (a diagonal without its two
/// orthogonal moves), so that a zeroed buffer means "not computed yet".
const MASK_UNSET: u8 = 0b0001_0000;

/// The legal moves from the free cell at `(r, c)`: a bit per move of [`MOVES`], set when
/// the target is inside the grid and free and, for a diagonal, both orthogonal cells are
/// free too.
fn move_mask(grid: &Grid, r: i64, c: i64, conn: Connectivity) -> u8 {
    let mut mask = 0u8;
    for (k, &(dr, dc)) in MOVES[..4].iter().enumerate() {
        if grid.is_free_at(r + dr as i64, c + dc as i64) {
            mask |= 1 << k;
        }
    }
    if conn == Connectivity::Eight {
        for (k, &(dr, dc)) in MOVES[4..].iter().enumerate() {
            let needs = DIAGONAL_NEEDS[k];
            if mask & needs == needs && grid.is_free_at(r + dr as i64, c + dc as i64) {
                mask |= 1 << (k + 4);
            }
        }
    }
    mask
}

/// `a < b` for exact lengths `straight + diagonal * sqrt(2)` given as pairs.
///
/// Below `1e7` units the `f64` values decide exactly: equal pairs give identical floats,
/// and two different pairs differ by at least `0.35 / 1e7`, far more than the rounding
/// error of about `4e-16` times the value. Longer lengths are compared in integers.
#[inline]
fn shorter(a: (u32, u32), b: (u32, u32)) -> bool {
    let fb = b.0 as f64 + b.1 as f64 * std::f64::consts::SQRT_2;
    if fb < 1e7 {
        a.0 as f64 + a.1 as f64 * std::f64::consts::SQRT_2 < fb
    } else {
        shorter_exact(a, b)
    }
}

/// `a < b` in integers.
fn shorter_exact(a: (u32, u32), b: (u32, u32)) -> bool {
    let da = a.0 as i64 - b.0 as i64;
    let db = a.1 as i64 - b.1 as i64;
    if da <= 0 && db <= 0 {
        da != 0 || db != 0
    } else if da >= 0 && db >= 0 {
        false
    } else {
        // opposite signs: compare da^2 with 2 db^2 (in i128: counts may use all 32 bits)
        let (a2, b2) = ((da as i128) * (da as i128), 2 * (db as i128) * (db as i128));
        if da < 0 { a2 > b2 } else { a2 < b2 }
    }
}

/// Buckets per unit of `f` in the open list's bucket ring.
const BUCKETS_PER_UNIT: f64 = 32.0;
/// Buckets in the ring (a power of two); the ring spans `RING / BUCKETS_PER_UNIT` units
/// of `f` above the current bucket, more than the `2 sqrt(2)` by which `f` can grow in
/// one expansion under a consistent heuristic.
const RING: usize = 256;
const _: () = assert!(
    RING >= 64 && RING.is_multiple_of(64),
    "the ring's occupancy is whole words"
);

/// The open list: a bucket queue on `f` in front of a small exact heap.
///
/// Entries are packed 128-bit keys: `f` (an `f64 >= 0`, whose bits order like its
/// value) in the high 64 bits, then `g` as an `f32` with its bits inverted (larger `g`
/// first), then the cell index (smaller first), so one integer comparison orders two
/// entries exactly as the search needs.
///
/// Entries whose `f` falls in the current bucket (or below it, which an inconsistent
/// heuristic can cause) go into `heap`, a 4-ary min-heap of keys; later buckets are
/// unsorted vectors in a ring, and entries beyond the ring wait in `far`. The heap holds
/// every entry of bucket `cur` or lower and the ring only later buckets, so the heap's
/// minimum is always the global minimum: pops come out in exactly the order of one big
/// heap, but the heap stays small (one bucket) and most pushes are a vector append.
#[derive(Debug)]
struct OpenList {
    heap: Vec<u128>,
    ring: Vec<Vec<u128>>,
    occupied: [u64; RING / 64],
    in_ring: usize,
    far: Vec<(u64, u128)>,
    cur: u64,
}

impl Default for OpenList {
    fn default() -> Self {
        OpenList {
            heap: Vec::new(),
            ring: (0..RING).map(|_| Vec::new()).collect(),
            occupied: [0; RING / 64],
            in_ring: 0,
            far: Vec::new(),
            cur: 0,
        }
    }
}

impl OpenList {
    #[inline]
    fn key(f: f64, g: f64, index: u32) -> u128 {
        let g_bits = !(g as f32).to_bits();
        ((f.to_bits() as u128) << 64) | ((g_bits as u128) << 32) | index as u128
    }

    #[inline]
    fn bucket(key: u128) -> u64 {
        (f64::from_bits((key >> 64) as u64) * BUCKETS_PER_UNIT) as u64
    }

    /// Empty the list; its first bucket is the one of `key`, which is pushed.
    fn reset(&mut self, key: u128) {
        self.heap.clear();
        if self.in_ring > 0 {
            for (w, word) in self.occupied.iter_mut().enumerate() {
                while *word != 0 {
                    let b = word.trailing_zeros() as usize;
                    *word &= *word - 1;
                    self.ring[w * 64 + b].clear();
                }
            }
            self.in_ring = 0;
        }
        self.far.clear();
        self.cur = Self::bucket(key);
        self.heap.push(key);
    }

    #[cfg(test)]
    fn push(&mut self, key: u128) {
        self.push_in(Self::bucket(key), key);
    }

    /// Push `key` whose `f` is `f`.
    #[inline]
    fn push_f(&mut self, f: f64, key: u128) {
        self.push_in((f * BUCKETS_PER_UNIT) as u64, key);
    }

    #[inline]
    fn push_in(&mut self, b: u64, key: u128) {
        if b <= self.cur {
            heap_push(&mut self.heap, key);
        } else if b - self.cur < RING as u64 {
            let slot = (b % RING as u64) as usize;
            self.ring[slot].push(key);
            self.occupied[slot / 64] |= 1 << (slot % 64);
            self.in_ring += 1;
        } else {
            self.far.push((b, key));
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<u32> {
        if self.heap.is_empty() && !self.refill() {
            return None;
        }
        heap_pop(&mut self.heap).map(|k| k as u32)
    }

    /// Move the next non-empty bucket into the (empty) heap; false if nothing is left.
    ///
    /// The next bucket is the nearer of the next occupied ring slot and the lowest bucket
    /// waiting in `far` (which the ring may have caught up with while `cur` advanced).
    #[cold]
    fn refill(&mut self) -> bool {
        let far_low = self.far.iter().map(|&(b, _)| b).min();
        if self.in_ring > 0 {
            let slot = self.next_occupied();
            let ahead = (slot + RING - (self.cur % RING as u64) as usize) % RING;
            let next = self.cur + ahead as u64;
            if far_low.is_none_or(|low| next < low) {
                self.cur = next;
                self.occupied[slot / 64] &= !(1 << (slot % 64));
                std::mem::swap(&mut self.heap, &mut self.ring[slot]);
                self.in_ring -= self.heap.len();
                heapify(&mut self.heap);
                return true;
            }
        }
        let Some(low) = far_low else {
            return false;
        };
        // advance to the far bucket: ring entries stay in the window, since it only moves
        // forward and they are all at or after `low`; those of bucket `low` itself join
        // the heap
        self.cur = low;
        let slot = (low % RING as u64) as usize;
        if self.occupied[slot / 64] & (1 << (slot % 64)) != 0 {
            self.occupied[slot / 64] &= !(1 << (slot % 64));
            std::mem::swap(&mut self.heap, &mut self.ring[slot]);
            self.in_ring -= self.heap.len();
            heapify(&mut self.heap);
        }
        let far = std::mem::take(&mut self.far);
        for (b, key) in far {
            self.push_in(b, key);
        }
        if self.heap.is_empty() {
            return self.refill();
        }
        true
    }

    /// The first occupied ring slot after the current bucket, going round.
    fn next_occupied(&self) -> usize {
        let from = (self.cur as usize + 1) % RING;
        let words = RING / 64;
        let (w0, b0) = (from / 64, from % 64);
        let first = self.occupied[w0] & (!0u64 << b0);
        if first != 0 {
            return w0 * 64 + first.trailing_zeros() as usize;
        }
        for step in 1..=words {
            let w = (w0 + step) % words;
            let word = if w == w0 {
                self.occupied[w] & !(!0u64 << b0)
            } else {
                self.occupied[w]
            };
            if word != 0 {
                return w * 64 + word.trailing_zeros() as usize;
            }
        }
        unreachable_slot()
    }
}

/// `next_occupied` is only called with entries in the ring.
#[cold]
fn unreachable_slot() -> usize {
    0
}

/// Push onto a 4-ary min-heap.
#[inline]
fn heap_push(keys: &mut Vec<u128>, key: u128) {
    let mut i = keys.len();
    keys.push(key);
    while i > 0 {
        let p = (i - 1) / 4;
        let parent = keys[p];
        if parent <= key {
            break;
        }
        keys[i] = parent;
        i = p;
    }
    keys[i] = key;
}

/// Move `key` down from the hole at `i` of a 4-ary min-heap of `keys[..len]`.
#[inline]
fn sift_down(keys: &mut [u128], mut i: usize, key: u128) {
    let len = keys.len();
    loop {
        let first = 4 * i + 1;
        if first >= len {
            break;
        }
        let end = (first + 4).min(len);
        let mut m = first;
        let mut mk = keys[first];
        for (c, &k) in keys.iter().enumerate().take(end).skip(first + 1) {
            let less = k < mk;
            mk = if less { k } else { mk };
            m = if less { c } else { m };
        }
        if mk >= key {
            break;
        }
        keys[i] = mk;
        i = m;
    }
    keys[i] = key;
}

/// Pop the minimum of a 4-ary min-heap.
#[inline]
fn heap_pop(keys: &mut Vec<u128>) -> Option<u128> {
    let last = keys.pop()?;
    if keys.is_empty() {
        return Some(last);
    }
    let top = keys[0];
    sift_down(keys, 0, last);
    Some(top)
}

/// Arrange `keys` as a 4-ary min-heap.
fn heapify(keys: &mut [u128]) {
    if keys.len() < 2 {
        return;
    }
    for i in (0..=(keys.len() - 2) / 4).rev() {
        let key = keys[i];
        sift_down(keys, i, key);
    }
}

/// Bits of a cell's state word: the move mask (bits 0-7, XORed with [`MASK_UNSET`], kept
/// across queries), the move that reached the cell (bits 8-10, the parent direction),
/// and from bit 11 the query state, `2 * generation` when open in the current query and
/// `2 * generation + 1` when closed (anything else: untouched in this query).
const MASK_BITS: u32 = 0xFF;
const DIR_SHIFT: u32 = 8;
const STATE_SHIFT: u32 = 11;
/// Generations before the state bits are reset (20 bits of generation).
const GENERATIONS: u32 = 1 << (32 - STATE_SHIFT - 1);

/// A reusable A* searcher over one grid.
///
/// Allocates its per-cell arrays once (zeroed, so untouched parts of a large map cost no
/// memory); each query costs only the cells it touches.
///
/// ```
/// use boustro_astar::AStar;
/// use boustro_grid::{Cell, Connectivity, Grid};
/// let g = Grid::from_ascii("...\n.#.\n...").unwrap();
/// let mut search = AStar::new(&g, Connectivity::Four);
/// assert_eq!(search.length(Cell::new(0, 0), Cell::new(2, 2)).unwrap().unwrap().to_f64(), 4.0);
/// assert_eq!(search.length(Cell::new(0, 1), Cell::new(2, 1)).unwrap().unwrap().to_f64(), 4.0);
/// assert!(search.length(Cell::new(0, 0), Cell::new(1, 1)).is_err()); // obstacle
/// ```
///
/// Implementation (all for speed without giving up exactness or determinism):
/// - per cell a 4-byte state word (open/closed mark by generation instead of clearing,
///   the parent as one of eight moves, and the cell's move mask: a byte of legal moves
///   with the no-corner-cutting rule, computed the first time the cell is expanded and
///   kept for later queries, so the inner loop has no bounds tests and reads no grid
///   bits) and an 8-byte exact `g`; closed neighbours cost one 4-byte read;
/// - a bucket queue on `f` in front of a small 4-ary heap of packed integer keys as the
///   open list, popping in exactly the order of one big heap.
#[derive(Debug)]
pub struct AStar<'g> {
    grid: &'g Grid,
    conn: Connectivity,
    heuristic: Heuristic,
    state: Vec<u32>,
    g: Vec<[u32; 2]>,
    generation: u32,
    open: OpenList,
    expanded: usize,
}

impl<'g> AStar<'g> {
    /// A searcher for `grid` with the given connectivity and the Euclidean heuristic.
    pub fn new(grid: &'g Grid, conn: Connectivity) -> Self {
        let n = grid.len();
        AStar {
            grid,
            conn,
            heuristic: Heuristic::Euclidean,
            state: vec![0; n],
            g: vec![[0; 2]; n],
            generation: 0,
            open: OpenList::default(),
            expanded: 0,
        }
    }

    /// Use another heuristic.
    pub fn with_heuristic(mut self, heuristic: Heuristic) -> Self {
        self.heuristic = heuristic;
        self
    }

    /// The grid searched.
    pub fn grid(&self) -> &'g Grid {
        self.grid
    }

    /// Cells expanded by the last query (for benchmarks and tests).
    pub fn expanded(&self) -> usize {
        self.expanded
    }

    fn next_generation(&mut self) {
        self.generation += 1;
        if self.generation >= GENERATIONS {
            for word in &mut self.state {
                *word &= MASK_BITS;
            }
            self.generation = 1;
        }
        self.expanded = 0;
    }

    /// The index offset of each move of [`MOVES`].
    fn offsets(&self) -> [isize; 8] {
        let cols = self.grid.cols() as isize;
        MOVES.map(|(dr, dc)| dr as isize * cols + dc as isize)
    }

    /// Run the search; returns true if the goal was reached.
    fn search(&mut self, from: Cell, to: Cell) -> Result<bool, RouteError> {
        check_free(self.grid, from)?;
        check_free(self.grid, to)?;
        self.next_generation();
        let grid = self.grid;
        let conn = self.conn;
        let heuristic = self.heuristic;
        let cols = grid.cols() as usize;
        let open_state = self.generation * 2;
        let closed_state = open_state + 1;
        let start = grid.index(from);
        let goal = grid.index(to) as u32;
        let offsets = self.offsets();
        let state = &mut self.state[..];
        let gs_of = &mut self.g[..];
        let open = &mut self.open;
        state[start] = (state[start] & MASK_BITS) | (open_state << STATE_SHIFT);
        gs_of[start] = [0, 0];
        open.reset(OpenList::key(
            heuristic.f_value((0, 0), from, to),
            0.0,
            start as u32,
        ));
        let mut expanded = 0;
        let mut found = false;
        while let Some(index) = open.pop() {
            let i = index as usize;
            let word = state[i];
            if word >> STATE_SHIFT == closed_state {
                continue;
            }
            expanded += 1;
            if index == goal {
                state[i] = word | (1 << STATE_SHIFT);
                found = true;
                break;
            }
            let (r, c) = (i / cols, i % cols);
            let mask = match word & MASK_BITS {
                0 => {
                    let m = move_mask(grid, r as i64, c as i64, conn);
                    state[i] = word | (1 << STATE_SHIFT) | (m ^ MASK_UNSET) as u32;
                    m
                }
                stored => {
                    state[i] = word | (1 << STATE_SHIFT);
                    stored as u8 ^ MASK_UNSET
                }
            };
            let [gs, gd] = gs_of[i];
            let mut bits = mask;
            while bits != 0 {
                let k = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let j = i.wrapping_add_signed(offsets[k]);
                let next = state[j];
                let next_state = next >> STATE_SHIFT;
                if next_state == closed_state {
                    continue;
                }
                let ng = if k >= 4 { (gs, gd + 1) } else { (gs + 1, gd) };
                if next_state == open_state {
                    let [os, od] = gs_of[j];
                    if !shorter(ng, (os, od)) {
                        continue;
                    }
                }
                state[j] =
                    (next & MASK_BITS) | ((k as u32) << DIR_SHIFT) | (open_state << STATE_SHIFT);
                gs_of[j] = [ng.0, ng.1];
                let (dr, dc) = MOVES[k];
                let cell = Cell::new((r as i64 + dr as i64) as u32, (c as i64 + dc as i64) as u32);
                let g = ng.0 as f64 + ng.1 as f64 * std::f64::consts::SQRT_2;
                let f = heuristic.f_value(ng, cell, to);
                open.push_f(f, OpenList::key(f, g, j as u32));
            }
        }
        self.expanded = expanded;
        Ok(found)
    }

    /// The shortest path from `from` to `to`: `Ok(None)` if there is none, an error if an
    /// end point is outside the grid or blocked.
    pub fn route(&mut self, from: Cell, to: Cell) -> Result<Option<Route>, RouteError> {
        let mut cells = Vec::new();
        Ok(self
            .route_into(from, to, &mut cells)?
            .map(|length| Route { cells, length }))
    }

    /// Like [`AStar::route`], but the cells go into `cells` (cleared first, left empty if
    /// there is no path), so that many queries can reuse one allocation; returns the
    /// length.
    ///
    /// ```
    /// use boustro_astar::AStar;
    /// use boustro_grid::{Cell, Connectivity, Grid};
    /// let g = Grid::from_ascii("...\n.#.\n...").unwrap();
    /// let mut search = AStar::new(&g, Connectivity::Eight);
    /// let mut cells = Vec::new();
    /// let len = search.route_into(Cell::new(0, 1), Cell::new(2, 1), &mut cells).unwrap();
    /// assert_eq!(len.map(|l| l.to_f64()), Some(4.0));
    /// assert_eq!(cells.len(), 5);
    /// ```
    pub fn route_into(
        &mut self,
        from: Cell,
        to: Cell,
        cells: &mut Vec<Cell>,
    ) -> Result<Option<Length>, RouteError> {
        cells.clear();
        if !self.search(from, to)? {
            return Ok(None);
        }
        let (start, goal) = (self.grid.index(from), self.grid.index(to));
        let [s, d] = self.g[goal];
        let offsets = self.offsets();
        cells.reserve((s + d) as usize + 1);
        let mut i = goal;
        cells.push(to);
        while i != start {
            let k = (self.state[i] >> DIR_SHIFT) & 7;
            i = i.wrapping_add_signed(-offsets[k as usize]);
            cells.push(self.grid.cell(i));
        }
        cells.reverse();
        Ok(Some(Length::new(s as u64, d as u64)))
    }

    /// Only the length of the shortest path (no path reconstruction).
    pub fn length(&mut self, from: Cell, to: Cell) -> Result<Option<Length>, RouteError> {
        if !self.search(from, to)? {
            return Ok(None);
        }
        let [s, d] = self.g[self.grid.index(to)];
        Ok(Some(Length::new(s as u64, d as u64)))
    }
}

/// One A* query with fresh buffers; see [`AStar`] to reuse them across many queries.
///
/// * `grid`: the map; `from`, `to`: free cells of it.
/// * `conn`: four- or eight-connectivity (no corner cutting).
/// * `heuristic`: the `h(n)` of Eq. 7.
pub fn astar(
    grid: &Grid,
    from: Cell,
    to: Cell,
    conn: Connectivity,
    heuristic: Heuristic,
) -> Result<Option<Route>, RouteError> {
    AStar::new(grid, conn)
        .with_heuristic(heuristic)
        .route(from, to)
}

/// Breadth-first distances (in steps) from `from` to every cell under `conn`;
/// `u32::MAX` where unreachable. With four-connectivity these are exact path lengths.
///
/// ```
/// use boustro_astar::bfs_steps;
/// use boustro_grid::{Cell, Connectivity, Grid};
/// let g = Grid::from_ascii("..\n#.").unwrap();
/// let d = bfs_steps(&g, Cell::new(0, 0), Connectivity::Four);
/// assert_eq!(d, vec![0, 1, u32::MAX, 2]);
/// ```
pub fn bfs_steps(grid: &Grid, from: Cell, conn: Connectivity) -> Vec<u32> {
    let mut dist = vec![u32::MAX; grid.len()];
    if !grid.is_free(from) {
        return dist;
    }
    let mut queue = std::collections::VecDeque::new();
    dist[grid.index(from)] = 0;
    queue.push_back(from);
    while let Some(c) = queue.pop_front() {
        let d = dist[grid.index(c)];
        for (n, _) in grid.neighbours(c, conn) {
            let j = grid.index(n);
            if dist[j] == u32::MAX {
                dist[j] = d + 1;
                queue.push_back(n);
            }
        }
    }
    dist
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Plain Dijkstra with exact lengths, as an oracle.
    fn dijkstra(grid: &Grid, from: Cell, to: Cell, conn: Connectivity) -> Option<Length> {
        let mut best: Vec<Option<Length>> = vec![None; grid.len()];
        let mut done = vec![false; grid.len()];
        best[grid.index(from)] = Some(Length::ZERO);
        loop {
            let mut pick: Option<(usize, Length)> = None;
            for (i, b) in best.iter().enumerate() {
                if let (Some(l), false) = (b, done[i])
                    && pick.is_none_or(|(_, pl)| *l < pl)
                {
                    pick = Some((i, *l));
                }
            }
            let (i, l) = pick?;
            if i == grid.index(to) {
                return Some(l);
            }
            done[i] = true;
            for (n, step) in grid.neighbours(grid.cell(i), conn) {
                let j = grid.index(n);
                let nl = l + step;
                if best[j].is_none_or(|b| nl < b) {
                    best[j] = Some(nl);
                }
            }
        }
    }

    fn grid_from(rows: u32, cols: u32, seed: u64, density: u64) -> Grid {
        let mut g = Grid::new(rows, cols);
        let mut x = seed | 1;
        for i in 0..g.len() {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            g.set_free(g.cell(i), x % 100 >= density);
        }
        g
    }

    proptest! {
        #[test]
        fn astar_equals_dijkstra(rows in 1u32..14, cols in 1u32..14, seed in any::<u64>(), density in 0u64..50,
                                 a in any::<u32>(), b in any::<u32>()) {
            let g = grid_from(rows, cols, seed, density);
            let free: Vec<Cell> = g.free_cells().collect();
            prop_assume!(!free.is_empty());
            let (s, t) = (free[a as usize % free.len()], free[b as usize % free.len()]);
            for conn in [Connectivity::Four, Connectivity::Eight] {
                let mut search = AStar::new(&g, conn);
                for h in [Heuristic::Euclidean, Heuristic::Octile, Heuristic::Zero, Heuristic::Manhattan] {
                    if h == Heuristic::Manhattan && conn == Connectivity::Eight {
                        continue; // not admissible there; see manhattan_eight_is_legal
                    }
                    search = search.with_heuristic(h);
                    let got = search.route(s, t).unwrap();
                    let want = dijkstra(&g, s, t, conn);
                    prop_assert_eq!(got.as_ref().map(|r| r.length), want);
                    if let Some(r) = got {
                        prop_assert_eq!(r.cells[0], s);
                        prop_assert_eq!(*r.cells.last().unwrap(), t);
                        let mut len = Length::ZERO;
                        for w in r.cells.windows(2) {
                            prop_assert!(g.can_step(w[0], w[1], conn));
                            len += if w[0].row != w[1].row && w[0].col != w[1].col { Length::DIAGONAL } else { Length::STRAIGHT };
                        }
                        prop_assert_eq!(len, r.length);
                    }
                }
            }
        }
    }

    proptest! {
        #[test]
        fn open_list_pops_in_key_order(fs in proptest::collection::vec((0u32..4000, 0u32..64, 0u32..50), 1..300)) {
            // f spread far beyond the ring (the far list), equal f with different g, and
            // pushes below the current bucket after pops
            let mut open = OpenList::default();
            let key = |&(f, g, i): &(u32, u32, u32)| OpenList::key(f as f64 / 7.0, g as f64, i);
            let keys: Vec<u128> = fs.iter().map(key).collect();
            open.reset(keys[0]);
            let (first, rest) = keys.split_at(1.min(keys.len()));
            let mut want: Vec<u128> = first.to_vec();
            for (n, &k) in rest.iter().enumerate() {
                open.push(k);
                want.push(k);
                if n % 3 == 0 {
                    want.sort_unstable();
                    let top = want.remove(0);
                    prop_assert_eq!(open.pop(), Some(top as u32));
                }
            }
            want.sort_unstable();
            for k in want {
                prop_assert_eq!(open.pop(), Some(k as u32));
            }
            prop_assert_eq!(open.pop(), None);
        }

        #[test]
        fn manhattan_eight_is_legal(rows in 1u32..14, cols in 1u32..14, seed in any::<u64>(), a in any::<u32>(), b in any::<u32>()) {
            let g = grid_from(rows, cols, seed, 30);
            let free: Vec<Cell> = g.free_cells().collect();
            prop_assume!(!free.is_empty());
            let (s, t) = (free[a as usize % free.len()], free[b as usize % free.len()]);
            let mut search = AStar::new(&g, Connectivity::Eight).with_heuristic(Heuristic::Manhattan);
            let got = search.route(s, t).unwrap();
            let want = dijkstra(&g, s, t, Connectivity::Eight);
            prop_assert_eq!(got.is_some(), want.is_some());
            if let (Some(r), Some(w)) = (got, want) {
                prop_assert!(r.length >= w);
                for p in r.cells.windows(2) {
                    prop_assert!(g.can_step(p[0], p[1], Connectivity::Eight));
                }
            }
        }
    }

    #[test]
    fn generation_wrap_keeps_answers() {
        let g = grid_from(20, 20, 7, 25);
        let free: Vec<Cell> = g.free_cells().collect();
        let mut fresh = AStar::new(&g, Connectivity::Eight);
        let mut reused = AStar::new(&g, Connectivity::Eight);
        reused.generation = GENERATIONS - 3;
        for k in 0..10 {
            let (s, t) = (free[k * 7 % free.len()], free[k * 13 % free.len()]);
            assert_eq!(reused.route(s, t).unwrap(), fresh.route(s, t).unwrap());
        }
        assert!(reused.generation < 10);
    }

    #[test]
    fn shorter_is_exact() {
        for (a, b) in [
            ((3, 0), (0, 2)),
            ((0, 2), (3, 0)),
            ((1, 1), (1, 1)),
            ((41, 0), (0, 29)),
            ((0, 29), (41, 0)),
        ] {
            let want = Length::new(a.0 as u64, a.1 as u64) < Length::new(b.0 as u64, b.1 as u64);
            assert_eq!(shorter(a, b), want, "{a:?} < {b:?}");
            assert_eq!(shorter_exact(a, b), want, "{a:?} < {b:?}");
        }
        // beyond 1e7 the integer comparison decides
        assert!(shorter((20_000_000, 0), (0, 14_142_136)));
        assert!(!shorter((0, 14_142_136), (20_000_000, 0)));
    }

    #[test]
    fn errors_for_bad_end_points() {
        let g = Grid::from_ascii(".#").unwrap();
        let e = astar(
            &g,
            Cell::new(0, 0),
            Cell::new(0, 5),
            Connectivity::Eight,
            Heuristic::Euclidean,
        );
        assert!(matches!(e, Err(RouteError::OutOfBounds { .. })));
        let e = astar(
            &g,
            Cell::new(0, 1),
            Cell::new(0, 0),
            Connectivity::Eight,
            Heuristic::Euclidean,
        );
        assert_eq!(
            e,
            Err(RouteError::Blocked {
                cell: Cell::new(0, 1)
            })
        );
    }

    #[test]
    fn no_path_is_none_and_buffers_are_reused() {
        let g = Grid::from_ascii(".#.\n.#.").unwrap();
        let mut s = AStar::new(&g, Connectivity::Eight);
        assert_eq!(s.route(Cell::new(0, 0), Cell::new(0, 2)).unwrap(), None);
        assert_eq!(
            s.length(Cell::new(0, 0), Cell::new(1, 0)).unwrap(),
            Some(Length::STRAIGHT)
        );
        assert_eq!(
            s.length(Cell::new(0, 0), Cell::new(0, 0)).unwrap(),
            Some(Length::ZERO)
        );
    }
}
