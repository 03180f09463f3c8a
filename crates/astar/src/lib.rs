//! A* shortest paths on occupancy grids: the paper's Section 2.4 (Eq. 7-8).
//!
//! `f(n) = g(n) + h(n)`: `g` is the exact length walked from the start, `h` the heuristic
//! estimate to the goal, Euclidean by default (Eq. 8), octile or Manhattan selectable.
//!
//! Design choices (all for speed on large maps without giving up exactness):
//! - **Flat arrays indexed by cell**, no hashing: `g`, parent and two generation stamps per
//!   cell, allocated once per [`AStar`] and reused between queries. A generation counter
//!   replaces clearing: a cell's `g` is valid only if its stamp equals the current query's.
//! - **Exact costs.** `g` is a pair of whole numbers (straight, diagonal) compared exactly
//!   ([`Length`]), so the returned length is exact and equal-cost paths are detected as
//!   equal. The open list is ordered by `f` as a float (the heuristic is irrational
//!   anyway); ties go to the larger `g`, then to the smaller cell index, which makes the
//!   returned path deterministic.
//! - **No corner cutting**: neighbours come from the grid's rule (a diagonal step needs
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

use boustro_grid::{Cell, Connectivity, Grid, Length};
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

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

#[derive(Clone, Copy, Debug, PartialEq)]
struct Open {
    f: f64,
    g: f64,
    index: u32,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap is a max-heap: the "greatest" is the smallest f, then largest g,
        // then smallest index.
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.index.cmp(&self.index))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A reusable A* searcher over one grid.
///
/// Allocates its per-cell arrays once; each query costs only the cells it touches.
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
#[derive(Debug)]
pub struct AStar<'g> {
    grid: &'g Grid,
    conn: Connectivity,
    heuristic: Heuristic,
    g: Vec<(u32, u32)>,
    parent: Vec<u32>,
    seen: Vec<u32>,
    closed: Vec<u32>,
    generation: u32,
    heap: BinaryHeap<Open>,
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
            g: vec![(0, 0); n],
            parent: vec![u32::MAX; n],
            seen: vec![0; n],
            closed: vec![0; n],
            generation: 0,
            heap: BinaryHeap::new(),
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
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.seen.fill(0);
            self.closed.fill(0);
            self.generation = 1;
        }
        self.heap.clear();
        self.expanded = 0;
    }

    /// Run the search; returns the goal index if reached.
    fn search(&mut self, from: Cell, to: Cell) -> Result<bool, RouteError> {
        check_free(self.grid, from)?;
        check_free(self.grid, to)?;
        self.next_generation();
        let grid = self.grid;
        let cols = grid.cols() as i64;
        let rows = grid.rows() as i64;
        let stamp = self.generation;
        let start = grid.index(from);
        let goal = grid.index(to) as u32;
        self.g[start] = (0, 0);
        self.seen[start] = stamp;
        self.parent[start] = u32::MAX;
        self.heap.push(Open {
            f: self.heuristic.f_value((0, 0), from, to),
            g: 0.0,
            index: start as u32,
        });
        let offsets = self.conn.offsets();
        while let Some(Open { index, .. }) = self.heap.pop() {
            let i = index as usize;
            if self.closed[i] == stamp {
                continue;
            }
            self.closed[i] = stamp;
            self.expanded += 1;
            if index == goal {
                return Ok(true);
            }
            let (r, c) = (i as i64 / cols, i as i64 % cols);
            let (gs, gd) = self.g[i];
            for &(dr, dc) in offsets {
                let (nr, nc) = (r + dr as i64, c + dc as i64);
                if nr < 0 || nc < 0 || nr >= rows || nc >= cols {
                    continue;
                }
                let j = (nr * cols + nc) as usize;
                if !grid.is_free_index(j) || self.closed[j] == stamp {
                    continue;
                }
                let diagonal = dr != 0 && dc != 0;
                if diagonal
                    && (!grid.is_free_index((r * cols + nc) as usize)
                        || !grid.is_free_index((nr * cols + c) as usize))
                {
                    continue;
                }
                let ng = if diagonal { (gs, gd + 1) } else { (gs + 1, gd) };
                if self.seen[j] == stamp {
                    let old = self.g[j];
                    if Length::new(ng.0 as u64, ng.1 as u64)
                        >= Length::new(old.0 as u64, old.1 as u64)
                    {
                        continue;
                    }
                }
                self.seen[j] = stamp;
                self.g[j] = ng;
                self.parent[j] = index;
                let cell = Cell::new(nr as u32, nc as u32);
                self.heap.push(Open {
                    f: self.heuristic.f_value(ng, cell, to),
                    g: ng.0 as f64 + ng.1 as f64 * std::f64::consts::SQRT_2,
                    index: j as u32,
                });
            }
        }
        Ok(false)
    }

    /// The shortest path from `from` to `to`: `Ok(None)` if there is none, an error if an
    /// end point is outside the grid or blocked.
    pub fn route(&mut self, from: Cell, to: Cell) -> Result<Option<Route>, RouteError> {
        if !self.search(from, to)? {
            return Ok(None);
        }
        let goal = self.grid.index(to);
        let (s, d) = self.g[goal];
        let mut cells = Vec::with_capacity((s + d) as usize + 1);
        let mut i = goal as u32;
        while i != u32::MAX {
            cells.push(self.grid.cell(i as usize));
            i = self.parent[i as usize];
        }
        cells.reverse();
        Ok(Some(Route {
            cells,
            length: Length::new(s as u64, d as u64),
        }))
    }

    /// Only the length of the shortest path (no path reconstruction).
    pub fn length(&mut self, from: Cell, to: Cell) -> Result<Option<Length>, RouteError> {
        if !self.search(from, to)? {
            return Ok(None);
        }
        let (s, d) = self.g[self.grid.index(to)];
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
                if let (Some(l), false) = (b, done[i]) {
                    if pick.is_none_or(|(_, pl)| *l < pl) {
                        pick = Some((i, *l));
                    }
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
                for h in [Heuristic::Euclidean, Heuristic::Octile, Heuristic::Zero] {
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
