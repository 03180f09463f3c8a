//! The reachable free cells on a padded flat array, for fast neighbour arithmetic.

use boustro_grid::{Cell, Connectivity, Grid};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Step cost units: a straight step costs [`STRAIGHT`], a diagonal one [`DIAGONAL`]
/// (41 / 29 = 1.41379, within 0.03 % of `sqrt(2)`); used only to choose, never to report.
pub(crate) const STRAIGHT: u32 = 29;
pub(crate) const DIAGONAL: u32 = 41;

/// Direction offsets are in the order N, E, S, W, NE, SE, SW, NW.
/// For a diagonal `d` (4..8), `ORTHO[d - 4]` are its two orthogonal components.
pub(crate) const ORTHO: [(usize, usize); 4] = [(0, 1), (2, 1), (2, 3), (0, 3)];

/// Reachable free cells with a one-cell blocked border, indexed `(row + 1) * w + col + 1`.
#[derive(Debug)]
pub(crate) struct Board {
    /// Padded width (`cols + 2`).
    pub w: usize,
    /// Reachable free cells.
    pub free: Vec<bool>,
    /// Offsets of the eight directions.
    pub offs: [isize; 8],
    /// 4 or 8.
    pub ndirs: usize,
    /// Number of reachable free cells.
    pub count: usize,
}

impl Board {
    pub fn new(grid: &Grid, reach: &[bool], conn: Connectivity) -> Board {
        let w = grid.cols() as usize + 2;
        let h = grid.rows() as usize + 2;
        let mut free = vec![false; w * h];
        let mut count = 0;
        for (i, &r) in reach.iter().enumerate() {
            if r {
                let c = grid.cell(i);
                free[(c.row as usize + 1) * w + c.col as usize + 1] = true;
                count += 1;
            }
        }
        let wi = w as isize;
        Board {
            w,
            free,
            offs: [-wi, 1, wi, -1, -wi + 1, wi + 1, wi - 1, -wi - 1],
            ndirs: conn.degree() as usize,
            count,
        }
    }

    #[inline]
    pub fn pos(&self, c: Cell) -> usize {
        (c.row as usize + 1) * self.w + c.col as usize + 1
    }

    #[inline]
    pub fn cell(&self, p: usize) -> Cell {
        Cell::new((p / self.w - 1) as u32, (p % self.w - 1) as u32)
    }

    #[inline]
    pub fn step(&self, p: usize, d: usize) -> usize {
        (p as isize + self.offs[d]) as usize
    }

    /// True if the step from free `p` in direction `d` is legal.
    #[inline]
    pub fn can(&self, p: usize, d: usize) -> bool {
        let q = self.step(p, d);
        if !self.free[q] {
            return false;
        }
        if d < 4 {
            return true;
        }
        let (a, b) = ORTHO[d - 4];
        self.free[self.step(p, a)] && self.free[self.step(p, b)]
    }

    /// The direction of the unit step from `p` to `q`, if they are neighbours.
    pub fn dir_between(&self, p: usize, q: usize) -> Option<usize> {
        (0..8).find(|&d| self.step(p, d) == q)
    }

    /// All reachable cells in increasing position order.
    pub fn cells(&self) -> impl Iterator<Item = usize> + '_ {
        self.free
            .iter()
            .enumerate()
            .filter(|&(_, &f)| f)
            .map(|(i, _)| i)
    }
}

/// Reusable Dijkstra buffers over a [`Board`] (generation stamps instead of clearing).
#[derive(Debug)]
pub(crate) struct Search {
    dist: Vec<u32>,
    parent: Vec<u32>,
    stamp: Vec<u32>,
    generation: u32,
    heap: BinaryHeap<Reverse<(u32, u32)>>,
}

impl Search {
    pub fn new(len: usize) -> Search {
        Search {
            dist: vec![0; len],
            parent: vec![u32::MAX; len],
            stamp: vec![0; len],
            generation: 0,
            heap: BinaryHeap::new(),
        }
    }

    fn reset(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
        self.heap.clear();
    }

    /// Dijkstra from `from` until a cell with `goal(cell)` true is settled; returns the
    /// walk from `from` to it (both included). Ties: the smaller cost, then the smaller
    /// position. `None` if no such cell is reachable.
    pub fn nearest(
        &mut self,
        board: &Board,
        from: usize,
        mut goal: impl FnMut(usize) -> bool,
    ) -> Option<Vec<usize>> {
        self.reset();
        let g = self.generation;
        self.dist[from] = 0;
        self.stamp[from] = g;
        self.parent[from] = u32::MAX;
        self.heap.push(Reverse((0, from as u32)));
        while let Some(Reverse((d, p))) = self.heap.pop() {
            let p = p as usize;
            if d > self.dist[p] {
                continue;
            }
            if p != from && goal(p) {
                let mut walk = vec![p];
                let mut q = p;
                while self.parent[q] != u32::MAX {
                    q = self.parent[q] as usize;
                    walk.push(q);
                }
                walk.reverse();
                return Some(walk);
            }
            for dir in 0..board.ndirs {
                if !board.can(p, dir) {
                    continue;
                }
                let q = board.step(p, dir);
                let nd = d + if dir < 4 { STRAIGHT } else { DIAGONAL };
                if self.stamp[q] != g || nd < self.dist[q] {
                    self.stamp[q] = g;
                    self.dist[q] = nd;
                    self.parent[q] = p as u32;
                    self.heap.push(Reverse((nd, q as u32)));
                }
            }
        }
        None
    }

    /// The shortest walk from `from` to `to` (both included), `None` if unreachable.
    pub fn route(&mut self, board: &Board, from: usize, to: usize) -> Option<Vec<usize>> {
        if from == to {
            return Some(vec![from]);
        }
        self.nearest(board, from, |p| p == to)
    }
}

impl Board {
    /// Octile estimate between two positions in step-cost units (admissible).
    #[inline]
    pub fn octile(&self, a: usize, b: usize) -> u32 {
        let (ar, ac) = (a / self.w, a % self.w);
        let (br, bc) = (b / self.w, b % self.w);
        let dr = ar.abs_diff(br) as u32;
        let dc = ac.abs_diff(bc) as u32;
        let (lo, hi) = if dr < dc { (dr, dc) } else { (dc, dr) };
        if self.ndirs == 8 {
            (hi - lo) * STRAIGHT + lo * DIAGONAL
        } else {
            (hi + lo) * STRAIGHT
        }
    }
}

impl Search {
    /// A* from `from` to `to` settling at most `limit` cells: the cost in step-cost
    /// units, and the walk if `want_walk`. `None` if not found within the limit.
    pub fn astar(
        &mut self,
        board: &Board,
        from: usize,
        to: usize,
        limit: usize,
        want_walk: bool,
    ) -> Option<(u32, Vec<usize>)> {
        if from == to {
            return Some((0, vec![from]));
        }
        self.reset();
        let g = self.generation;
        self.dist[from] = 0;
        self.stamp[from] = g;
        self.parent[from] = u32::MAX;
        self.heap
            .push(Reverse((board.octile(from, to), from as u32)));
        let mut settled = 0;
        while let Some(Reverse((f, p))) = self.heap.pop() {
            let p = p as usize;
            let d = self.dist[p];
            if f > d + board.octile(p, to) {
                continue;
            }
            if p == to {
                let mut walk = Vec::new();
                if want_walk {
                    walk.push(p);
                    let mut q = p;
                    while self.parent[q] != u32::MAX {
                        q = self.parent[q] as usize;
                        walk.push(q);
                    }
                    walk.reverse();
                }
                return Some((d, walk));
            }
            settled += 1;
            if settled > limit {
                return None;
            }
            for dir in 0..board.ndirs {
                if !board.can(p, dir) {
                    continue;
                }
                let q = board.step(p, dir);
                let nd = d + if dir < 4 { STRAIGHT } else { DIAGONAL };
                if self.stamp[q] != g || nd < self.dist[q] {
                    self.stamp[q] = g;
                    self.dist[q] = nd;
                    self.parent[q] = p as u32;
                    self.heap
                        .push(Reverse((nd + board.octile(q, to), q as u32)));
                }
            }
        }
        None
    }
}
