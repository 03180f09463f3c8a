//! The reachable free cells on a padded flat array, for fast neighbour arithmetic.

use boustro_grid::{Cell, Connectivity, Grid};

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
    /// The cells to cover: the reachable free cells, or those of them a caller marked
    /// (the others are crossed in transit only).
    pub target: Vec<bool>,
    /// Number of cells to cover.
    pub targets: usize,
    /// Bit `d` set if the step from the position in direction `d` is legal (one byte
    /// read instead of up to three in the searches' inner loops).
    pub moves: Vec<u8>,
}

impl Board {
    #[cfg(test)]
    pub fn new(grid: &Grid, reach: &[bool], conn: Connectivity) -> Board {
        Board::with_targets(grid, reach, None, conn)
    }

    /// A board whose cells to cover are those of `reach` that `targets` marks (all of
    /// them with `None`); both row-major over the grid.
    pub fn with_targets(
        grid: &Grid,
        reach: &[bool],
        targets: Option<&[bool]>,
        conn: Connectivity,
    ) -> Board {
        let w = grid.cols() as usize + 2;
        let h = grid.rows() as usize + 2;
        let mut free = vec![false; w * h];
        let mut count = 0;
        let cols = grid.cols() as usize;
        if cols > 0 {
            for (row, line) in reach.chunks_exact(cols).enumerate() {
                let out = &mut free[(row + 1) * w + 1..(row + 1) * w + 1 + cols];
                for (o, &r) in out.iter_mut().zip(line) {
                    *o = r;
                    count += usize::from(r);
                }
            }
        }
        let (target, targets) = match targets {
            None => (free.clone(), count),
            Some(t) => {
                let mut target = vec![false; w * h];
                let mut n = 0;
                if cols > 0 {
                    for (row, line) in t.chunks_exact(cols).enumerate() {
                        let at = (row + 1) * w + 1;
                        for (k, &m) in line.iter().enumerate() {
                            if m && free[at + k] {
                                target[at + k] = true;
                                n += 1;
                            }
                        }
                    }
                }
                (target, n)
            }
        };
        let wi = w as isize;
        let mut board = Board {
            w,
            free,
            offs: [-wi, 1, wi, -1, -wi + 1, wi + 1, wi - 1, -wi - 1],
            ndirs: conn.degree() as usize,
            count,
            target,
            targets,
            moves: Vec::new(),
        };
        let mut moves = vec![0u8; board.free.len()];
        let f = &board.free;
        // interior positions only: the border is blocked
        for p in w..board.free.len().saturating_sub(w) {
            if !f[p] {
                continue;
            }
            let (n, e, s, wst) = (f[p - w], f[p + 1], f[p + w], f[p - 1]);
            let mut m = u8::from(n) | u8::from(e) << 1 | u8::from(s) << 2 | u8::from(wst) << 3;
            if board.ndirs == 8 {
                m |= u8::from(n && e && f[p - w + 1]) << 4
                    | u8::from(s && e && f[p + w + 1]) << 5
                    | u8::from(s && wst && f[p + w - 1]) << 6
                    | u8::from(n && wst && f[p - w - 1]) << 7;
            }
            moves[p] = m;
        }
        debug_assert!((0..f.len()).all(|p| {
            (0..board.ndirs).all(|d| !f[p] || (moves[p] >> d & 1 != 0) == board.legal(p, d))
        }));
        board.moves = moves;
        board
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

    /// True if the step from `p` in direction `d` is legal (`d` below `ndirs`, `p` free).
    #[inline]
    pub fn can(&self, p: usize, d: usize) -> bool {
        self.moves[p] >> d & 1 != 0
    }

    /// [`Board::can`] from the cells themselves (for a free `p`).
    fn legal(&self, p: usize, d: usize) -> bool {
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

    /// The cells one legal step from `p`, in direction order (N, E, S, W, then the
    /// diagonals).
    #[inline]
    pub fn neighbours(&self, p: usize) -> impl Iterator<Item = usize> + '_ {
        let mut moves = self.moves[p];
        std::iter::from_fn(move || {
            (moves != 0).then(|| {
                let d = moves.trailing_zeros() as usize;
                moves &= moves - 1;
                self.step(p, d)
            })
        })
    }

    /// The direction of the unit step from `p` to `q`, if they are neighbours.
    pub fn dir_between(&self, p: usize, q: usize) -> Option<usize> {
        (0..8).find(|&d| self.step(p, d) == q)
    }

    /// True when some reachable cells are crossed in transit only.
    pub fn partial(&self) -> bool {
        self.targets != self.count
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
    queue: Buckets,
}

/// A monotone bucket queue (Dial's): keys popped never decrease and every key pushed
/// is below the last key popped plus [`SPAN`], so the buckets can be a ring. Within a
/// key, the last pushed comes out first (deterministic, no comparison of positions).
#[derive(Debug)]
struct Buckets {
    ring: Vec<Vec<u32>>,
    /// The key of the bucket under the cursor.
    key: u32,
    len: usize,
}

/// `(row, column)` offsets of the directions, in the board's direction order.
const EIGHT: [(i32, i32); 8] = boustro_grid::Connectivity::EIGHT_OFFSETS;

/// Ring size: more than the largest key increase of a push (an A* `f` grows by at most
/// twice a diagonal step under the octile estimate).
const SPAN: usize = 128;

impl Buckets {
    fn new() -> Buckets {
        Buckets {
            ring: (0..SPAN).map(|_| Vec::new()).collect(),
            key: 0,
            len: 0,
        }
    }

    /// Empty the queue and put the cursor at `key`.
    fn reset(&mut self, key: u32) {
        if self.len > 0 {
            self.ring.iter_mut().for_each(Vec::clear);
            self.len = 0;
        }
        self.key = key;
    }

    #[inline]
    fn push(&mut self, key: u32, v: u32) {
        debug_assert!(key >= self.key && ((key - self.key) as usize) < SPAN);
        self.ring[key as usize % SPAN].push(v);
        self.len += 1;
    }

    #[inline]
    fn pop(&mut self) -> Option<(u32, u32)> {
        if self.len == 0 {
            return None;
        }
        loop {
            if let Some(v) = self.ring[self.key as usize % SPAN].pop() {
                self.len -= 1;
                return Some((self.key, v));
            }
            self.key += 1;
        }
    }
}

impl Search {
    pub fn new(len: usize) -> Search {
        Search {
            dist: vec![0; len],
            parent: vec![u32::MAX; len],
            stamp: vec![0; len],
            generation: 0,
            queue: Buckets::new(),
        }
    }

    fn reset(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
    }

    /// Dijkstra from `from` until a cell with `goal(cell)` true is settled, settling at
    /// most `limit` cells; returns the walk from `from` to it (both included). Ties between cells at the same cost go
    /// to the one reached last (the bucket queue's order). `None` if no such cell is
    /// reachable within the limit.
    pub fn nearest(
        &mut self,
        board: &Board,
        from: usize,
        limit: usize,
        mut goal: impl FnMut(usize) -> bool,
    ) -> Option<Vec<usize>> {
        let mut settled = 0usize;
        self.reset();
        let g = self.generation;
        self.dist[from] = 0;
        self.stamp[from] = g;
        self.parent[from] = u32::MAX;
        self.queue.reset(0);
        self.queue.push(0, from as u32);
        while let Some((d, p)) = self.queue.pop() {
            let p = p as usize;
            if d > self.dist[p] {
                continue;
            }
            settled += 1;
            if settled > limit {
                return None;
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
            let mut moves = board.moves[p];
            while moves != 0 {
                let dir = moves.trailing_zeros() as usize;
                moves &= moves - 1;
                let q = board.step(p, dir);
                let nd = d + if dir < 4 { STRAIGHT } else { DIAGONAL };
                if self.stamp[q] != g || nd < self.dist[q] {
                    self.stamp[q] = g;
                    self.dist[q] = nd;
                    self.parent[q] = p as u32;
                    self.queue.push(nd, q as u32);
                }
            }
        }
        None
    }

    /// The shortest walk from `from` to `to` (both included), `None` if unreachable.
    pub fn route(&mut self, board: &Board, from: usize, to: usize) -> Option<Vec<usize>> {
        self.astar(board, from, to, usize::MAX, true)
            .map(|(_, w)| w)
    }
}

impl Board {
    /// Whether legal steps lead from `from` to `to` at the cost of [`Board::octile`]:
    /// steps that each bring the walk nearer in both rows and columns (or in the one that
    /// differs), found by sweeping the bounding rectangle row by row (row by column on
    /// the wider axis) with the reachable offsets as a bit set. Rectangles of more than
    /// `cells` cells, or wider than 64 on the minor axis, are not looked at (`false`).
    /// A search from `from` settles only cells of that rectangle when this is `true`,
    /// so then its answer is this cost.
    pub fn octile_path(&self, from: usize, to: usize, cells: usize) -> bool {
        let w = self.w as isize;
        let (fr, fc) = ((from / self.w) as isize, (from % self.w) as isize);
        let (tr, tc) = ((to / self.w) as isize, (to % self.w) as isize);
        let (dr, dc) = (tr - fr, tc - fc);
        let (rows, cols) = (dr.unsigned_abs(), dc.unsigned_abs());
        if (rows + 1).saturating_mul(cols + 1) > cells {
            return false;
        }
        let (sr, sc) = (dr.signum(), dc.signum());
        // the step along each axis toward `to`, as a direction and an offset
        let row_dir = if sr < 0 { 0 } else { 2 };
        let col_dir = if sc < 0 { 3 } else { 1 };
        if self.ndirs == 4 {
            return self.manhattan_path(from, (rows, sr * w, row_dir), (cols, sc, col_dir));
        }
        // the major axis is the longer one: every step advances it, a diagonal one the
        // minor axis too
        let diag_dir = match (sr, sc) {
            (-1, 1) => 4,
            (1, 1) => 5,
            (1, -1) => 6,
            _ => 7,
        };
        let ((major, major_off, major_dir), (minor, minor_off)) = if rows >= cols {
            ((rows, sr * w, row_dir), (cols, sc))
        } else {
            ((cols, sc, col_dir), (rows, sr * w))
        };
        if minor >= 64 {
            return false;
        }
        // bit m: the cell `m` minor steps over on the current major line is reachable
        let mut reach = 1u64;
        let before_last = !(1u64 << minor);
        for t in 0..major {
            let line = from as isize + t as isize * major_off;
            let mut next = self.steps_from(reach, line, minor_off, major_dir)
                | self.steps_from(reach & before_last, line, minor_off, diag_dir) << 1;
            // offsets from which the minor axis can still be closed in the steps left
            let left = major - t - 1;
            if minor > left {
                next &= !0u64 << (minor - left);
            }
            if next == 0 {
                return false;
            }
            reach = next;
        }
        reach >> minor & 1 != 0
    }

    /// [`Board::octile_path`] for four-connected boards: a staircase of steps along the
    /// rows `(count, offset, direction)` and columns toward the goal.
    fn manhattan_path(
        &self,
        from: usize,
        (rows, row_off, row_dir): (usize, isize, usize),
        (cols, col_off, col_dir): (usize, isize, usize),
    ) -> bool {
        if cols >= 64 {
            return false;
        }
        let mut reach = 1u64;
        for t in 0..=rows {
            let line = from as isize + t as isize * row_off;
            // along the row: each reachable cell passes it on to the next while it can
            for m in 0..cols {
                if reach >> m & 1 != 0
                    && self.moves[(line + m as isize * col_off) as usize] >> col_dir & 1 != 0
                {
                    reach |= 1 << (m + 1);
                }
            }
            if t == rows {
                break;
            }
            // down to the next row
            let next = self.steps_from(reach, line, col_off, row_dir);
            if next == 0 {
                return false;
            }
            reach = next;
        }
        reach >> cols & 1 != 0
    }

    /// The bits `m` of `reach` whose cell, `m` times `off` from position `line`, has a
    /// legal step in direction `dir`.
    fn steps_from(&self, reach: u64, line: isize, off: isize, dir: usize) -> u64 {
        let mut out = 0u64;
        let mut bits = reach;
        while bits != 0 {
            let m = bits.trailing_zeros();
            bits &= bits - 1;
            let moves = self.moves[(line + m as isize * off) as usize];
            out |= u64::from(moves >> dir & 1) << m;
        }
        out
    }

    /// Octile estimate between two positions in step-cost units (admissible).
    #[inline]
    pub fn octile(&self, a: usize, b: usize) -> u32 {
        let (ar, ac) = (a / self.w, a % self.w);
        let (br, bc) = (b / self.w, b % self.w);
        self.octile_of(ar.abs_diff(br) as u32, ac.abs_diff(bc) as u32)
    }

    /// [`Board::octile`] from the row and column differences.
    #[inline]
    pub fn octile_of(&self, dr: u32, dc: u32) -> u32 {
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
        // rows and columns from the popped cell's, so that the estimate takes no division
        let w = board.w;
        let (tr, tc) = ((to / w) as i32, (to % w) as i32);
        let estimate = |r: i32, c: i32| board.octile_of(r.abs_diff(tr), c.abs_diff(tc));
        let h = board.octile(from, to);
        self.queue.reset(h);
        self.queue.push(h, from as u32);
        let mut settled = 0;
        while let Some((f, p)) = self.queue.pop() {
            let p = p as usize;
            let d = self.dist[p];
            let (pr, pc) = ((p / w) as i32, (p % w) as i32);
            if f > d + estimate(pr, pc) {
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
            let mut moves = board.moves[p];
            while moves != 0 {
                let dir = moves.trailing_zeros() as usize;
                moves &= moves - 1;
                let q = board.step(p, dir);
                let nd = d + if dir < 4 { STRAIGHT } else { DIAGONAL };
                if self.stamp[q] != g || nd < self.dist[q] {
                    self.stamp[q] = g;
                    self.dist[q] = nd;
                    self.parent[q] = p as u32;
                    let (dr, dc) = EIGHT[dir];
                    self.queue.push(nd + estimate(pr + dr, pc + dc), q as u32);
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use boustro_grid::components::reachable;

    /// `octile_path` says yes exactly when the search finds the lower bound, on random
    /// maps of both connectivities, for every pair of cells up to 6 rows and columns
    /// apart; and never looks at rectangles over its cell limit.
    #[test]
    fn octile_path_is_true_exactly_when_the_shortest_walk_costs_the_lower_bound() {
        for (conn, density) in [
            (Connectivity::Eight, 0.2),
            (Connectivity::Eight, 0.35),
            (Connectivity::Four, 0.2),
        ] {
            let grid = boustro::generate::random(20, 24, density, 5);
            let start = boustro::generate::start_in_largest_component(&grid).unwrap();
            let reach = reachable(&grid, start);
            let board = Board::new(&grid, &reach, conn);
            let mut search = Search::new(board.free.len());
            let cells: Vec<usize> = (0..board.free.len()).filter(|&p| board.free[p]).collect();
            let (mut yes, mut no) = (0, 0);
            for &a in &cells {
                for &b in &cells {
                    let (da, db) = (board.cell(a), board.cell(b));
                    if da.row.abs_diff(db.row) > 6 || da.col.abs_diff(db.col) > 6 {
                        continue;
                    }
                    let d = search.astar(&board, a, b, usize::MAX, false).unwrap().0;
                    let lower = d == board.octile(a, b);
                    assert_eq!(board.octile_path(a, b, 49), lower, "{conn:?} {da:?} {db:?}");
                    if lower {
                        yes += 1;
                    } else {
                        no += 1;
                    }
                    let rect = (da.row.abs_diff(db.row) + 1) * (da.col.abs_diff(db.col) + 1);
                    if rect > 4 {
                        assert!(!board.octile_path(a, b, 4));
                    }
                }
            }
            // both answers occur often
            assert!(yes > 1000 && no > 1000, "{conn:?} {yes} {no}");
        }
    }
}
