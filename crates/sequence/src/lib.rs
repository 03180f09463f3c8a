//! Visiting orders of row segments: the paper's Sections 2.2-2.3 (Eq. 3-6).
//!
//! Each segment can be swept in two [`Direction`]s: *normal* enters at its left end and
//! exits at its right end, *reverse* the other way round. The [`CostMatrix`] holds the
//! Euclidean distances of Eq. 3-5 from the start to every entry and from every exit to
//! every entry, four direction combinations per pair. [`greedy`] is the paper's greedy
//! (nearest entry first, then repeatedly the unvisited segment and direction with the
//! least transition cost from the current exit).
//!
//! Design choices:
//! - **The matrix is computed on demand.** Eq. 3 is O(1) per entry, so [`CostMatrix`]
//!   stores nothing but the segments and the start; [`CostMatrix::to_dense`] builds the
//!   full `N x N x 4` table for small maps (tests, figures). The greedy never needs the
//!   table.
//! - **The greedy is not quadratic.** The "nearest unvisited entry" query runs on
//!   an endpoint index (`buckets.rs`), a bucket grid over all segment end points searched in growing
//!   rings (exact for Euclidean distance: it stops when the next ring cannot hold a
//!   nearer point), with superblock live counts to skip emptied regions; deleting a
//!   visited segment is O(1). The greedy's next entry is nearly always a few cells away,
//!   so a query looks at a few buckets, and the whole greedy is close to linear instead
//!   of O(N^2). A k-d tree with deletion (kept in the tests) gives the same answers.
//! - **Deterministic ties.** Among entries at the same distance the lowest segment id
//!   wins, then normal before reverse. Distances are compared exactly as squared
//!   integers, so ties are real ties, not rounding accidents.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod buckets;
#[cfg(test)]
mod kdtree;

use boustro_decompose::{Segment, Segments};
use boustro_grid::Cell;
use serde::{Deserialize, Serialize};

use buckets::EndpointIndex;
#[cfg(test)]
use kdtree::KdEndpointIndex;

/// The direction a segment is swept in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Enter at the left end (`start` column), exit at the right end.
    Normal,
    /// Enter at the right end (`end` column), exit at the left end.
    Reverse,
}

impl Direction {
    /// Both directions, normal first.
    pub const BOTH: [Direction; 2] = [Direction::Normal, Direction::Reverse];

    /// The other direction.
    pub fn flipped(self) -> Direction {
        match self {
            Direction::Normal => Direction::Reverse,
            Direction::Reverse => Direction::Normal,
        }
    }

    /// `"normal"` or `"reverse"`.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Normal => "normal",
            Direction::Reverse => "reverse",
        }
    }
}

/// Where a segment swept in `dir` is entered.
///
/// ```
/// use boustro_decompose::Segment;
/// use boustro_grid::Cell;
/// use boustro_sequence::{entry, exit, Direction};
/// let s = Segment { id: 1, row: 2, start: 3, end: 7 };
/// assert_eq!(entry(&s, Direction::Normal), Cell::new(2, 3));
/// assert_eq!(exit(&s, Direction::Normal), Cell::new(2, 7));
/// assert_eq!(entry(&s, Direction::Reverse), Cell::new(2, 7));
/// ```
pub fn entry(segment: &Segment, dir: Direction) -> Cell {
    match dir {
        Direction::Normal => segment.first(),
        Direction::Reverse => segment.last(),
    }
}

/// Where a segment swept in `dir` is left.
pub fn exit(segment: &Segment, dir: Direction) -> Cell {
    entry(segment, dir.flipped())
}

/// The cells of a sweep of `segment` in `dir`, entry first (Step 6 of the paper).
pub fn sweep(segment: &Segment, dir: Direction) -> Vec<Cell> {
    let mut cells: Vec<Cell> = segment.cells().collect();
    if dir == Direction::Reverse {
        cells.reverse();
    }
    cells
}

/// One step of a visiting order: sweep segment `segment` in `direction`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Visit {
    /// Segment id (from 1).
    pub segment: u32,
    /// Sweep direction.
    pub direction: Direction,
}

/// A visiting order: every segment to cover, once, with its direction.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Order {
    /// The visits, first to last.
    pub visits: Vec<Visit>,
}

/// The transition costs of Eq. 3-5, computed on demand.
///
/// ```
/// use boustro_decompose::decompose;
/// use boustro_grid::{Cell, Grid};
/// use boustro_sequence::{CostMatrix, Direction::*};
/// let segs = decompose(&Grid::from_ascii("...\n#..").unwrap());
/// let m = CostMatrix::new(&segs, Cell::new(1, 1));
/// // from the start (1,1) to the normal entry of segment 1, (0,0): sqrt(2)
/// assert!((m.from_start(1, Normal) - 2f64.sqrt()).abs() < 1e-12);
/// // exit of 1 in normal direction is (0,2); entry of 2 reversed is (1,2): 1 step
/// assert_eq!(m.between(1, Normal, 2, Reverse), 1.0);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct CostMatrix<'a> {
    segments: &'a Segments,
    start: Cell,
}

/// The full matrix for small maps: `from_start[j][dj]`, `between[i][j][di][dj]`
/// (indices are `id - 1`; direction index 0 normal, 1 reverse).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DenseCostMatrix {
    /// Start to the entry of segment `j` in direction `dj`.
    pub from_start: Vec<[f64; 2]>,
    /// Exit of `i` in direction `di` to the entry of `j` in direction `dj`.
    pub between: Vec<Vec<[[f64; 2]; 2]>>,
}

impl<'a> CostMatrix<'a> {
    /// The matrix for these segments and this start.
    pub fn new(segments: &'a Segments, start: Cell) -> Self {
        CostMatrix { segments, start }
    }

    /// The segment with this id; an id out of range (a caller's bug, never user data:
    /// ids come from the decomposition) reads as an empty segment at the origin.
    fn seg(&self, id: u32) -> Segment {
        self.segments.get(id).copied().unwrap_or(Segment {
            id,
            row: 0,
            start: 0,
            end: 0,
        })
    }

    /// Distance from the start to the entry of segment `j` swept in `dj` (Eq. 3 with the
    /// start as the exit point). An id that is not a segment reads as an empty segment
    /// at the origin.
    pub fn from_start(&self, j: u32, dj: Direction) -> f64 {
        self.start.euclidean(entry(&self.seg(j), dj))
    }

    /// `d_comb(i, j)` of Eq. 5: from the exit of `i` swept in `di` to the entry of `j`
    /// swept in `dj` (ids as in [`CostMatrix::from_start`]).
    pub fn between(&self, i: u32, di: Direction, j: u32, dj: Direction) -> f64 {
        exit(&self.seg(i), di).euclidean(entry(&self.seg(j), dj))
    }

    /// Eq. 6: the cheapest of the four combinations and the directions achieving it
    /// (ties to normal first).
    pub fn best_between(&self, i: u32, j: u32) -> (f64, Direction, Direction) {
        let mut best = (f64::INFINITY, Direction::Normal, Direction::Normal);
        for di in Direction::BOTH {
            for dj in Direction::BOTH {
                let d = self.between(i, di, j, dj);
                if d < best.0 {
                    best = (d, di, dj);
                }
            }
        }
        best
    }

    /// Eq. 4: the total transition cost of an order, from the start through every visit.
    pub fn total_cost(&self, order: &Order) -> f64 {
        let mut total = 0.0;
        let mut at = self.start;
        for v in &order.visits {
            let s = self.seg(v.segment);
            total += at.euclidean(entry(&s, v.direction));
            at = exit(&s, v.direction);
        }
        total
    }

    /// The full table. Memory is `32 N^2` bytes: meant for maps of at most a few
    /// thousand segments.
    pub fn to_dense(&self) -> DenseCostMatrix {
        let n = self.segments.len() as u32;
        let dirs = |f: &dyn Fn(Direction) -> f64| [f(Direction::Normal), f(Direction::Reverse)];
        DenseCostMatrix {
            from_start: (1..=n).map(|j| dirs(&|d| self.from_start(j, d))).collect(),
            between: (1..=n)
                .map(|i| {
                    (1..=n)
                        .map(|j| {
                            [
                                dirs(&|dj| self.between(i, Direction::Normal, j, dj)),
                                dirs(&|dj| self.between(i, Direction::Reverse, j, dj)),
                            ]
                        })
                        .collect()
                })
                .collect(),
        }
    }
}

/// The paper's greedy (Sections 2.2-2.3): first the segment and direction whose entry is
/// nearest `start`, then repeatedly the unvisited segment and direction whose entry is
/// nearest the current exit (Euclidean, Eq. 3 and 6), until every segment in `include`
/// is visited.
///
/// * `segments`: the decomposition.
/// * `start`: where the robot stands.
/// * `include`: which segments to visit, by id (for example the reachable ones).
///
/// Ties: the lowest segment id, then normal before reverse.
///
/// ```
/// use boustro_decompose::decompose;
/// use boustro_grid::{Cell, Grid};
/// use boustro_sequence::{greedy, Direction::*, Visit};
/// let segs = decompose(&Grid::from_ascii("....\n....\n....").unwrap());
/// let order = greedy(&segs, Cell::new(2, 0), |_| true);
/// assert_eq!(order.visits, vec![
///     Visit { segment: 3, direction: Normal },
///     Visit { segment: 2, direction: Reverse },
///     Visit { segment: 1, direction: Normal },
/// ]);
/// ```
pub fn greedy(segments: &Segments, start: Cell, include: impl Fn(&Segment) -> bool) -> Order {
    let mut index = EndpointIndex::new(segments.iter().filter(|s| include(s)));
    let mut visits = Vec::with_capacity(index.live_segments());
    let mut at = start;
    while let Some(v) = index.nearest(at) {
        index.remove_segment(v.segment);
        let seg = &segments.as_slice()[v.segment as usize - 1];
        at = exit(seg, v.direction);
        visits.push(v);
    }
    Order { visits }
}

/// The same greedy computed the obvious way, by scanning every unvisited segment at every
/// step (`O(N^2)`). Kept as the reference the fast version is tested against.
#[cfg(test)]
fn greedy_quadratic(segments: &Segments, start: Cell, include: impl Fn(&Segment) -> bool) -> Order {
    let mut left: Vec<&Segment> = segments.iter().filter(|s| include(s)).collect();
    let mut visits = Vec::with_capacity(left.len());
    let mut at = start;
    while !left.is_empty() {
        let mut best: Option<(u64, u32, Direction, usize)> = None;
        for (k, s) in left.iter().enumerate() {
            for d in Direction::BOTH {
                let key = (at.dist2(entry(s, d)), s.id, d, k);
                if best.is_none_or(|b| (key.0, key.1, key.2) < (b.0, b.1, b.2)) {
                    best = Some(key);
                }
            }
        }
        if let Some((_, id, direction, k)) = best {
            let s = left.swap_remove(k);
            at = exit(s, direction);
            visits.push(Visit {
                segment: id,
                direction,
            });
        }
    }
    Order { visits }
}

/// Improve an open-path order by 2-opt moves on the Euclidean transition costs (Eq. 4).
///
/// Reversing visits `i..=j` also flips their directions, so the inner transitions keep
/// their lengths and only the two boundary transitions change. First improvement, passes
/// until none improves (at most 100); for long orders only reversals of at most 256 visits
/// are tried, which keeps a pass linear.
///
/// ```
/// use boustro_decompose::decompose;
/// use boustro_grid::{Cell, Grid};
/// use boustro_sequence::{CostMatrix, Direction::Normal, Order, Visit, two_opt};
/// let segs = decompose(&Grid::from_ascii("...\n###\n...\n###\n...").unwrap());
/// let start = Cell::new(4, 0);
/// // bottom, top, middle: the middle belongs in between
/// let v = |segment| Visit { segment, direction: Normal };
/// let mut order = Order { visits: vec![v(3), v(1), v(2)] };
/// let cost = CostMatrix::new(&segs, start);
/// let before = cost.total_cost(&order);
/// two_opt(&segs, start, &mut order);
/// assert!(cost.total_cost(&order) < before);
/// ```
pub fn two_opt(segments: &Segments, start: Cell, order: &mut Order) {
    let n = order.visits.len();
    let window = if n <= 2048 { n } else { 256 };
    let cell_in = |v: &Visit| entry(&segments.as_slice()[v.segment as usize - 1], v.direction);
    let cell_out = |v: &Visit| exit(&segments.as_slice()[v.segment as usize - 1], v.direction);
    for _pass in 0..100 {
        let mut improved = false;
        for i in 0..n {
            for j in i + 1..n.min(i + window) {
                let v = &order.visits;
                let before = if i == 0 { start } else { cell_out(&v[i - 1]) };
                let old = before.euclidean(cell_in(&v[i]))
                    + if j + 1 < n {
                        cell_out(&v[j]).euclidean(cell_in(&v[j + 1]))
                    } else {
                        0.0
                    };
                // after reversal the block is entered at v[j]'s old exit and left at v[i]'s old entry
                let new = before.euclidean(cell_out(&v[j]))
                    + if j + 1 < n {
                        cell_in(&v[i]).euclidean(cell_in(&v[j + 1]))
                    } else {
                        0.0
                    };
                if new + 1e-9 < old {
                    let block = &mut order.visits[i..=j];
                    block.reverse();
                    for b in block {
                        b.direction = b.direction.flipped();
                    }
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use boustro_decompose::decompose;
    use boustro_grid::Grid;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn fast_greedy_equals_quadratic(rows in 1u32..30, cols in 1u32..30, seed in any::<u64>(), sr in any::<u32>(), sc in any::<u32>()) {
            let mut g = Grid::new(rows, cols);
            let mut x = seed | 1;
            for i in 0..g.len() {
                x ^= x << 13; x ^= x >> 7; x ^= x << 17;
                g.set_free(g.cell(i), x % 4 != 0);
            }
            let segs = decompose(&g);
            let start = Cell::new(sr % rows, sc % cols);
            let keep = |s: &Segment| !s.id.is_multiple_of(5);
            let a = greedy(&segs, start, keep);
            let b = greedy_quadratic(&segs, start, keep);
            prop_assert_eq!(&a, &b);
            prop_assert_eq!(a.visits.len(), segs.iter().filter(|s| keep(s)).count());
        }
    }

    proptest! {
        #[test]
        fn bucket_index_equals_kd_tree(rows in 1u32..60, cols in 1u32..200, seed in any::<u64>(),
                                       queries in proptest::collection::vec((0u32..260, 0u32..260, any::<u32>()), 1..120)) {
            let mut g = Grid::new(rows, cols);
            let mut x = seed | 1;
            for i in 0..g.len() {
                x ^= x << 13; x ^= x >> 7; x ^= x << 17;
                g.set_free(g.cell(i), x % 3 != 0);
            }
            let segs = decompose(&g);
            let keep = |s: &Segment| !s.id.is_multiple_of(4);
            let mut fast = EndpointIndex::new(segs.iter().filter(|s| keep(s)));
            let mut kd = KdEndpointIndex::new(segs.iter().filter(|s| keep(s)));
            for (r, c, del) in queries {
                // queries anywhere, also outside the map
                let at = Cell::new(r, c);
                let (a, b) = (fast.nearest(at), kd.nearest(at));
                prop_assert_eq!(a, b, "at {}", at);
                // remove the answer or some other segment
                let id = match a {
                    Some(v) if del % 3 != 0 => v.segment,
                    _ => del % (segs.len() as u32 + 2),
                };
                fast.remove_segment(id);
                kd.remove_segment(id);
                prop_assert_eq!(fast.live_segments(), kd.live_segments());
            }
        }
    }

    #[test]
    fn bucket_index_long_jumps() {
        // two clusters far apart on a large map: the search must reach the far one
        // through the superblocks
        let segs = [
            Segment {
                id: 1,
                row: 0,
                start: 0,
                end: 1,
            },
            Segment {
                id: 2,
                row: 5000,
                start: 7000,
                end: 7000,
            },
            Segment {
                id: 3,
                row: 4000,
                start: 9000,
                end: 9001,
            },
        ];
        let mut fast = EndpointIndex::new(segs.iter());
        let mut kd = KdEndpointIndex::new(segs.iter());
        for (at, remove) in [
            (Cell::new(0, 2), 1),
            (Cell::new(0, 2), 3),
            (Cell::new(9999, 0), 2),
        ] {
            assert_eq!(fast.nearest(at), kd.nearest(at));
            fast.remove_segment(remove);
            kd.remove_segment(remove);
        }
        assert_eq!(fast.nearest(Cell::new(1, 1)), None);
    }

    #[test]
    fn dense_matrix_matches_on_demand_and_eq6() {
        let segs = decompose(&Grid::from_ascii("..#..\n.....\n#...#").unwrap());
        let m = CostMatrix::new(&segs, Cell::new(2, 1));
        let d = m.to_dense();
        assert_eq!(d.from_start.len(), 4);
        for i in 1..=4u32 {
            for j in 1..=4u32 {
                let (best, di, dj) = m.best_between(i, j);
                let cell = d.between[i as usize - 1][j as usize - 1];
                let min = cell.iter().flatten().cloned().fold(f64::INFINITY, f64::min);
                assert_eq!(best, min);
                assert_eq!(m.between(i, di, j, dj), best);
            }
        }
        // the greedy order's Eq. 4 cost is the sum of its steps
        let order = greedy(&segs, Cell::new(2, 1), |_| true);
        assert_eq!(
            order.visits[0],
            Visit {
                segment: 4,
                direction: Direction::Normal
            }
        );
        let total = m.total_cost(&order);
        assert!(total > 0.0);
    }
}
