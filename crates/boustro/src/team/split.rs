//! The split of a map into one connected area per robot, balanced by estimated cost.
//!
//! Two steps, both deterministic and bounded by work:
//! - **Growth** ([`grow`]): every area starts at its seed (its robot's start, or a cell
//!   the robot walks to first) and grows by breadth-first layers; the area with the
//!   smallest estimated cost (its offset plus cells times its cost per cell, ties to the
//!   lower robot) takes the next cell from its frontier. Every added cell touches the
//!   area, so areas stay connected, and every free cell reachable from a seed ends in
//!   exactly one area. [`split_with`] grows a few times, the areas that came out
//!   costliest growing slower the next time, and keeps the best.
//! - **Balancing** ([`balance`]): an area walled in early by its neighbours stays small;
//!   so cells move across borders from a costlier area to a cheaper neighbour while the
//!   move lowers the costlier of the two, farthest cells from the giving seed first. A
//!   cell moves only if the giver stays connected: its neighbours in the giving area must
//!   be joined around it (a local test that is sufficient, see [`removable`]), or, where
//!   that test is not enough, a flood fill decides, and a cell the giver's seed reaches
//!   only through it moves with everything beyond it. Seeds never move.
//!
//! The costs come from the caller ([`Costs`]): 1 a cell for every robot at first, then
//! each robot's way to its area and planned length per cell of it ([`super::plan_team`]
//! re-balances with the planned walks).

use boustro_grid::{Cell, Grid};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};

/// The area of no robot: a blocked cell, or a free cell no start reaches.
pub const NO_ROBOT: u32 = u32::MAX;

/// The cost of one cell at unit cost, in the fixed point of the split's weights.
pub(crate) const UNIT: u64 = 1024;

/// The areas of a team: which robot covers each cell.
///
/// ```
/// use boustro::{Cell, Grid, team::{split_areas, NO_ROBOT}};
/// let grid = Grid::from_ascii("......\n......").unwrap();
/// let split = split_areas(&grid, &[Cell::new(0, 0), Cell::new(1, 5)]).unwrap();
/// assert_eq!(split.sizes, vec![6, 6]);
/// assert_eq!(split.area_of[0], 0);
/// assert!(split.mask(1)[grid.index(Cell::new(1, 5))]);
/// assert!(split.area_of.iter().all(|&a| a != NO_ROBOT));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Split {
    /// For each cell (row-major), the robot whose area holds it, or [`NO_ROBOT`].
    pub area_of: Vec<u32>,
    /// The number of cells in each robot's area.
    pub sizes: Vec<usize>,
}

impl Split {
    /// Robot `robot`'s area as a mask over the cells (row-major).
    pub fn mask(&self, robot: usize) -> Vec<bool> {
        self.area_of.iter().map(|&a| a as usize == robot).collect()
    }

    /// True if robot `robot`'s area is one four-connected piece (the legal steps of an
    /// eight-connected robot without corner cutting join the same cells), or empty.
    ///
    /// ```
    /// use boustro::{Cell, Grid, team::split_areas};
    /// let grid = Grid::from_ascii("....").unwrap();
    /// let split = split_areas(&grid, &[Cell::new(0, 0), Cell::new(0, 3)]).unwrap();
    /// assert!(split.is_connected(&grid, 0) && split.is_connected(&grid, 1));
    /// ```
    pub fn is_connected(&self, grid: &Grid, robot: usize) -> bool {
        let r = robot as u32;
        let Some(first) = self.area_of.iter().position(|&a| a == r) else {
            return true;
        };
        let mut seen = vec![false; grid.len()];
        seen[first] = true;
        let mut stack = vec![first];
        let mut n = 0;
        while let Some(i) = stack.pop() {
            n += 1;
            for j in orthogonal(grid, i) {
                if self.area_of[j] == r && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        n == self.sizes.get(robot).copied().unwrap_or(0)
    }
}

/// Split the free cells of `grid` reachable from `starts` into one connected area per
/// start, each holding its start, balanced by the number of cells (growth, then
/// balancing at unit cost; see the module documentation). Cells no start reaches belong
/// to no robot. `None` if a start is not a free cell or two starts are the same.
///
/// See [`Split`] for an example.
pub fn split_areas(grid: &Grid, starts: &[Cell]) -> Option<Split> {
    let mut seen = std::collections::BTreeSet::new();
    if starts
        .iter()
        .any(|&s| !grid.contains(s) || !grid.is_free(s) || !seen.insert(s))
    {
        return None;
    }
    Some(split_with(grid, starts, &Costs::unit(starts.len())).0)
}

/// The estimated cost of each area: `offset + cells x per_cell`, in fixed point
/// ([`UNIT`] is one cell length): the offset is the robot's way to its area (0 when it
/// starts inside), the cost per cell its walk's length per cell.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Costs {
    /// Cost of one cell of each area.
    pub(crate) per_cell: Vec<u64>,
    /// Cost of each area before its first cell.
    pub(crate) offset: Vec<u64>,
}

impl Costs {
    /// One unit a cell, no offsets.
    pub(crate) fn unit(k: usize) -> Costs {
        Costs {
            per_cell: vec![UNIT; k],
            offset: vec![0; k],
        }
    }

    /// The cost of area `r` with `cells` cells.
    fn of(&self, r: usize, cells: usize) -> u64 {
        self.offset[r] + cells as u64 * self.per_cell[r]
    }
}

/// Growth rounds of [`split_with`].
pub(crate) const GROWTH_ROUNDS: usize = 12;

/// The split for the estimated `costs`: [`grow`] up to [`GROWTH_ROUNDS`] times, each
/// time with the growth rates of the areas that came out costliest lowered (an area
/// walled in by its neighbours grows faster the next time, and reaches the doors
/// first), each followed by [`balance`]; the split whose costliest area is cheapest
/// (ties to the earlier round). Also returns the cells' depths.
pub(crate) fn split_with(grid: &Grid, starts: &[Cell], costs: &Costs) -> (Split, Vec<u32>) {
    let k = starts.len();
    let mut rates: Vec<f64> = costs.per_cell.iter().map(|&w| w as f64).collect();
    let mut best: Option<(u64, Split, Vec<u32>)> = None;
    for round in 0..GROWTH_ROUNDS {
        let growth = Costs {
            per_cell: rates.iter().map(|&r| (r.round() as u64).max(1)).collect(),
            offset: costs.offset.clone(),
        };
        let (grown, mut depth) = grow(grid, starts, &growth);
        let cost: Vec<f64> = (0..k).map(|r| costs.of(r, grown.sizes[r]) as f64).collect();
        let mut split = grown;
        balance(
            grid,
            &mut split,
            &mut depth,
            starts,
            costs,
            Budget::short(grid),
            None,
        );
        let worst = (0..k)
            .map(|r| costs.of(r, split.sizes[r]))
            .max()
            .unwrap_or(0);
        if best.as_ref().is_none_or(|b| worst < b.0) {
            best = Some((worst, split, depth));
        }
        // done when the costliest area is within a percent (and a cell) of the mean
        let mean = cost.iter().sum::<f64>() / k.max(1) as f64;
        let heaviest = costs.per_cell.iter().copied().max().unwrap_or(UNIT) as f64;
        if k < 2 || (worst as f64) <= 1.01 * mean + heaviest || round + 1 == GROWTH_ROUNDS {
            break;
        }
        // the grown areas' costs against their mean: the costlier grow slower next time
        for (r, rate) in rates.iter_mut().enumerate() {
            *rate *= (cost[r] / mean.max(1.0)).sqrt().clamp(0.5, 2.0);
        }
    }
    let (mut split, mut depth) = match best {
        Some((_, split, depth)) => (split, depth),
        None => grow(grid, starts, costs),
    };
    balance(
        grid,
        &mut split,
        &mut depth,
        starts,
        costs,
        Budget::full(grid),
        None,
    );
    (split, depth)
}

/// The work [`balance`] may do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Budget {
    /// Passes, each one scan of the map.
    pub(crate) passes: usize,
    /// Cells the flood fills of the exact connectivity test may fill, in all.
    pub(crate) flood: usize,
    /// Cells that may move, in all.
    pub(crate) moves: usize,
}

impl Budget {
    /// The full budget: enough passes to carry a deficit across the map a border layer
    /// at a time, and [`FLOOD_WORK`] fills of the whole map.
    pub(crate) fn full(grid: &Grid) -> Budget {
        Budget {
            passes: 200 + 2 * (grid.rows().max(grid.cols()) as usize),
            flood: FLOOD_WORK * grid.len(),
            moves: usize::MAX,
        }
    }

    /// A short balancing, to compare growths by.
    fn short(grid: &Grid) -> Budget {
        Budget {
            passes: 48,
            flood: 4 * grid.len(),
            moves: usize::MAX,
        }
    }
}

/// The four-connected free neighbours of cell `i`.
fn orthogonal(grid: &Grid, i: usize) -> impl Iterator<Item = usize> + '_ {
    let cols = grid.cols() as usize;
    let rows = grid.rows() as usize;
    let (r, c) = (i / cols.max(1), i % cols.max(1));
    [
        (r > 0).then(|| i - cols),
        (r + 1 < rows).then(|| i + cols),
        (c > 0).then(|| i - 1),
        (c + 1 < cols).then(|| i + 1),
    ]
    .into_iter()
    .flatten()
    .filter(|&j| grid.is_free_index(j))
}

/// Balanced growth from distinct free `starts` (see the module documentation), with
/// each area's estimated cost in `costs` (fixed point, [`UNIT`] = 1). Also returns each
/// cell's breadth-first depth from the start of its area.
pub(crate) fn grow(grid: &Grid, starts: &[Cell], costs: &Costs) -> (Split, Vec<u32>) {
    let k = starts.len();
    let mut area_of = vec![NO_ROBOT; grid.len()];
    let mut depth = vec![0u32; grid.len()];
    let mut sizes = vec![0usize; k];
    let mut frontier: Vec<VecDeque<usize>> = vec![VecDeque::new(); k];
    let mut heap = BinaryHeap::new();
    for (r, &s) in starts.iter().enumerate() {
        let i = grid.index(s);
        area_of[i] = r as u32;
        sizes[r] = 1;
    }
    for (r, &s) in starts.iter().enumerate() {
        let i = grid.index(s);
        frontier[r].extend(orthogonal(grid, i).filter(|&j| area_of[j] == NO_ROBOT));
        heap.push(Reverse((costs.of(r, 1), r)));
    }
    while let Some(Reverse((_, r))) = heap.pop() {
        // the nearest unclaimed cell of the frontier; an empty frontier closes the area
        while let Some(i) = frontier[r].pop_front() {
            if area_of[i] != NO_ROBOT {
                continue;
            }
            area_of[i] = r as u32;
            sizes[r] += 1;
            let d = orthogonal(grid, i)
                .filter(|&j| area_of[j] == r as u32)
                .map(|j| depth[j])
                .min()
                .unwrap_or(0)
                + 1;
            depth[i] = d;
            for j in orthogonal(grid, i) {
                if area_of[j] == NO_ROBOT {
                    frontier[r].push_back(j);
                }
            }
            heap.push(Reverse((costs.of(r, sizes[r]), r)));
            break;
        }
    }
    (Split { area_of, sizes }, depth)
}

/// True if removing cell `i` from area `r` keeps the area connected, judged from its
/// eight neighbours: the area's cells among its four orthogonal neighbours must all lie
/// in one run of area cells around the ring of eight (consecutive ring cells are
/// four-adjacent, so a path through `i` can go round it instead). Sufficient, not
/// necessary: a cell joined round a larger loop is kept.
fn removable(grid: &Grid, area_of: &[u32], i: usize, r: u32) -> bool {
    let cols = grid.cols() as i64;
    let rows = grid.rows() as i64;
    let (row, col) = ((i as i64) / cols, (i as i64) % cols);
    // the ring N, NE, E, SE, S, SW, W, NW; even positions are orthogonal
    const RING: [(i64, i64); 8] = [
        (-1, 0),
        (-1, 1),
        (0, 1),
        (1, 1),
        (1, 0),
        (1, -1),
        (0, -1),
        (-1, -1),
    ];
    let inside = |k: usize| {
        let (dr, dc) = RING[k];
        let (nr, nc) = (row + dr, col + dc);
        nr >= 0 && nc >= 0 && nr < rows && nc < cols && area_of[(nr * cols + nc) as usize] == r
    };
    let ring: [bool; 8] = std::array::from_fn(inside);
    // runs of area cells round the ring that hold an orthogonal neighbour
    let Some(gap) = ring.iter().position(|&x| !x) else {
        return true; // surrounded by its own area
    };
    let mut runs_with_orthogonal = 0;
    let mut in_run = false;
    let mut run_has_orthogonal = false;
    for step in 1..=8 {
        let k = (gap + step) % 8;
        if ring[k] {
            if !in_run {
                in_run = true;
                run_has_orthogonal = false;
            }
            run_has_orthogonal |= k % 2 == 0;
        } else if in_run {
            in_run = false;
            runs_with_orthogonal += usize::from(run_has_orthogonal);
        }
    }
    // (the ring ends at `gap`, a non-area cell, so every run was closed)
    runs_with_orthogonal <= 1 && ring.iter().step_by(2).any(|&x| x)
}

/// Move border cells from costlier areas to cheaper neighbours (see the module
/// documentation) within `budget`; with `giver`, only out of that
/// robot's area. `depth` is kept as the
/// breadth-first depth of each cell from its area's start (approximately, after moves).
/// Returns how many cells moved.
pub(crate) fn balance(
    grid: &Grid,
    split: &mut Split,
    depth: &mut [u32],
    starts: &[Cell],
    costs: &Costs,
    budget: Budget,
    giver: Option<usize>,
) -> usize {
    if starts.len() < 2 {
        return 0;
    }
    let mut b = Balancer::new(grid, split, starts, costs, budget);
    // the cells on a border between two areas, kept up to date around the cells moved
    let mut border: Vec<usize> = (0..grid.len())
        .filter(|&i| on_border(grid, &split.area_of, i))
        .collect();
    let mut touched: Vec<usize> = Vec::new();
    for _ in 0..budget.passes {
        touched.clear();
        let candidates = b.candidates(split, depth, &border, giver);
        if candidates.is_empty() {
            break;
        }
        let mut moved = b.move_singles(split, depth, &candidates, &mut touched);
        if moved == 0 {
            moved = b.move_pieces(split, depth, &candidates, &mut touched);
        }
        b.moved_total += moved;
        if moved == 0 {
            break;
        }
        border = b.next_border(&split.area_of, &border, &touched);
    }
    b.moved_total
}

/// A cell that may move: (gap between the two areas, depth in the giver, cell, to).
type Candidate = (Reverse<u64>, Reverse<u32>, usize, u32);

/// The state of one [`balance`]: the areas' costs as cells move and the work left.
struct Balancer<'a> {
    grid: &'a Grid,
    starts: &'a [Cell],
    /// Cost of one cell of each area.
    weights: &'a [u64],
    is_start: Vec<bool>,
    /// Each area's cost now.
    cost: Vec<u64>,
    /// Cells that may move, in all.
    moves: usize,
    /// Flood fills of the exact test left, in cells of the areas filled.
    work_left: usize,
    flood: Flood,
    moved_total: usize,
    /// Marks of the cells looked at for the next border.
    seen: Vec<u32>,
    stamp: u32,
}

impl<'a> Balancer<'a> {
    fn new(
        grid: &'a Grid,
        split: &Split,
        starts: &'a [Cell],
        costs: &'a Costs,
        budget: Budget,
    ) -> Self {
        let mut is_start = vec![false; grid.len()];
        for &s in starts {
            is_start[grid.index(s)] = true;
        }
        let cost = (0..starts.len())
            .map(|r| costs.of(r, split.sizes[r]))
            .collect();
        Balancer {
            grid,
            starts,
            weights: &costs.per_cell,
            is_start,
            cost,
            moves: budget.moves,
            work_left: budget.flood,
            flood: Flood::new(grid.len()),
            moved_total: 0,
            seen: vec![0u32; grid.len()],
            stamp: 0,
        }
    }

    /// Moving `m` cells from `from` to `to` leaves `to` no costlier than `from`.
    fn worth(&self, from: usize, to: usize, m: u64) -> bool {
        self.cost[from] >= self.cost[to] + m * (self.weights[from] + self.weights[to])
    }

    /// The border cells worth moving to their cheapest neighbouring area (with `giver`,
    /// only out of that robot's area), the largest gap first, then the deepest.
    fn candidates(
        &self,
        split: &Split,
        depth: &[u32],
        border: &[usize],
        giver: Option<usize>,
    ) -> Vec<Candidate> {
        let mut candidates = Vec::new();
        for &i in border {
            let from = split.area_of[i];
            if from == NO_ROBOT || self.is_start[i] || giver.is_some_and(|g| g as u32 != from) {
                continue;
            }
            let to = orthogonal(self.grid, i)
                .map(|j| split.area_of[j])
                .filter(|&a| a != from && a != NO_ROBOT)
                .min_by_key(|&a| (self.cost[a as usize], a));
            let Some(to) = to else { continue };
            if self.worth(from as usize, to as usize, 1) {
                let gap = self.cost[from as usize] - self.cost[to as usize];
                candidates.push((Reverse(gap), Reverse(depth[i]), i, to));
            }
        }
        candidates.sort_unstable();
        candidates
    }

    /// Move `cells` from area `f` to area `t`, and their costs with them.
    fn take(&mut self, split: &mut Split, depth: &mut [u32], cells: &[usize], f: usize, t: usize) {
        let m = cells.len() as u64;
        move_cells(self.grid, split, depth, cells, f, t);
        self.cost[f] -= m * self.weights[f];
        self.cost[t] += m * self.weights[t];
    }

    /// Move each candidate still worth it whose area stays connected without it (by the
    /// local test). The cells moved.
    fn move_singles(
        &mut self,
        split: &mut Split,
        depth: &mut [u32],
        candidates: &[Candidate],
        touched: &mut Vec<usize>,
    ) -> usize {
        let grid = self.grid;
        let mut moved = 0;
        for &(_, _, i, to) in candidates {
            let from = split.area_of[i];
            let (f, t) = (from as usize, to as usize);
            if from == NO_ROBOT
                || self.moved_total + moved >= self.moves
                || !self.worth(f, t, 1)
                || !orthogonal(grid, i).any(|j| split.area_of[j] == to)
                || !removable(grid, &split.area_of, i, from)
            {
                continue;
            }
            self.take(split, depth, &[i], f, t);
            touched.push(i);
            moved += 1;
        }
        moved
    }

    /// Stuck where the local test is not enough: judge connectivity by flood fills; a
    /// cell its area's start reaches only through it moves with all it holds up (which
    /// then hangs on the taker through it). The cells moved.
    fn move_pieces(
        &mut self,
        split: &mut Split,
        depth: &mut [u32],
        candidates: &[Candidate],
        touched: &mut Vec<usize>,
    ) -> usize {
        let grid = self.grid;
        let mut moved = 0;
        let mut relaxed: Option<(u64, Vec<usize>, usize, usize)> = None;
        for &(_, _, i, to) in candidates {
            let from = split.area_of[i];
            let (f, t) = (from as usize, to as usize);
            if from == NO_ROBOT
                || !self.worth(f, t, 1)
                || !orthogonal(grid, i).any(|j| split.area_of[j] == to)
            {
                continue;
            }
            if self.work_left < split.sizes[f] {
                break;
            }
            self.work_left -= split.sizes[f];
            let piece = self
                .flood
                .cut_off(grid, &split.area_of, grid.index(self.starts[f]), i);
            let m = piece.len() as u64;
            if self.moved_total + moved + piece.len() > self.moves {
                continue;
            }
            if self.worth(f, t, m) {
                self.take(split, depth, &piece, f, t);
                moved += piece.len();
                touched.extend_from_slice(&piece);
                continue;
            }
            // too large to leave the taker no costlier; still worth it if the pair's
            // larger cost goes down (so the costs sorted from the largest only ever
            // go down, and balancing ends)
            let after =
                (self.cost[f] - m * self.weights[f]).max(self.cost[t] + m * self.weights[t]);
            if after < self.cost[f] && relaxed.as_ref().is_none_or(|b| after < b.0) {
                relaxed = Some((after, piece, f, t));
            }
        }
        if moved == 0
            && let Some((_, piece, f, t)) = relaxed
        {
            self.take(split, depth, &piece, f, t);
            moved += piece.len();
            touched.extend_from_slice(&piece);
        }
        moved
    }

    /// The border after the moves: the old one and the moved cells' neighbourhoods.
    fn next_border(&mut self, area_of: &[u32], border: &[usize], touched: &[usize]) -> Vec<usize> {
        let grid = self.grid;
        self.stamp += 1;
        let around: Vec<usize> = touched
            .iter()
            .flat_map(|&i| std::iter::once(i).chain(orthogonal(grid, i)))
            .collect();
        let mut next = Vec::with_capacity(border.len() + around.len());
        for &i in border.iter().chain(&around) {
            if self.seen[i] != self.stamp {
                self.seen[i] = self.stamp;
                if on_border(grid, area_of, i) {
                    next.push(i);
                }
            }
        }
        next
    }
}

/// Cell `i` is in an area and next to another area.
fn on_border(grid: &Grid, area_of: &[u32], i: usize) -> bool {
    let a = area_of[i];
    a != NO_ROBOT && orthogonal(grid, i).any(|j| area_of[j] != a && area_of[j] != NO_ROBOT)
}

/// The flood fills [`balance`] may make, as cells filled per cell of the map.
const FLOOD_WORK: usize = 64;

/// Move `cells` (connected to area `to`, in the order a flood from `to` meets them) from
/// area `from` to area `to`, with their depths.
fn move_cells(
    grid: &Grid,
    split: &mut Split,
    depth: &mut [u32],
    cells: &[usize],
    from: usize,
    to: usize,
) {
    for &i in cells {
        split.area_of[i] = to as u32;
    }
    split.sizes[from] -= cells.len();
    split.sizes[to] += cells.len();
    for &i in cells {
        depth[i] = orthogonal(grid, i)
            .filter(|&j| split.area_of[j] == to as u32)
            .map(|j| depth[j])
            .min()
            .unwrap_or(0)
            + 1;
    }
}

/// Flood fills over one area, with a mark per cell reused between fills.
struct Flood {
    mark: Vec<u32>,
    stamp: u32,
    stack: Vec<usize>,
}

impl Flood {
    fn new(cells: usize) -> Self {
        Flood {
            mark: vec![0; cells],
            stamp: 0,
            stack: Vec::new(),
        }
    }

    /// Cell `cut` and the cells of its area that the area's start reaches only through
    /// it, `cut` first and then in breadth-first order from it.
    fn cut_off(&mut self, grid: &Grid, area_of: &[u32], start: usize, cut: usize) -> Vec<usize> {
        if self.stamp == u32::MAX {
            self.mark.fill(0);
            self.stamp = 0;
        }
        self.stamp += 1;
        let (r, s) = (area_of[cut], self.stamp);
        self.mark[start] = s;
        self.mark[cut] = s;
        self.stack.clear();
        self.stack.push(start);
        while let Some(i) = self.stack.pop() {
            for j in orthogonal(grid, i) {
                if area_of[j] == r && self.mark[j] != s {
                    self.mark[j] = s;
                    self.stack.push(j);
                }
            }
        }
        let mut piece = vec![cut];
        let mut k = 0;
        while k < piece.len() {
            let i = piece[k];
            k += 1;
            for j in orthogonal(grid, i) {
                if area_of[j] == r && self.mark[j] != s {
                    self.mark[j] = s;
                    piece.push(j);
                }
            }
        }
        piece
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// An open room (`Grid::new` is all blocked).
    fn open(rows: u32, cols: u32) -> Grid {
        let mut g = Grid::new(rows, cols);
        for i in 0..g.len() {
            g.set_free(g.cell(i), true);
        }
        g
    }

    fn check(grid: &Grid, starts: &[Cell], split: &Split) {
        // every reachable cell in exactly one area, nothing else in any
        let mut reach = vec![false; grid.len()];
        for &s in starts {
            for (i, f) in boustro_grid::components::reachable(grid, s)
                .into_iter()
                .enumerate()
            {
                reach[i] |= f;
            }
        }
        for (i, &r) in reach.iter().enumerate() {
            assert_eq!(
                split.area_of[i] != NO_ROBOT,
                r,
                "cell {} (reachable {r})",
                grid.cell(i)
            );
        }
        for (r, &s) in starts.iter().enumerate() {
            assert_eq!(split.area_of[grid.index(s)], r as u32, "robot {r} start");
            assert!(split.is_connected(grid, r), "robot {r} area not connected");
            let n = split.area_of.iter().filter(|&&a| a == r as u32).count();
            assert_eq!(n, split.sizes[r]);
        }
    }

    #[test]
    fn an_open_room_splits_evenly() {
        let grid = open(20, 30);
        let starts = [
            Cell::new(0, 0),
            Cell::new(19, 29),
            Cell::new(0, 29),
            Cell::new(19, 0),
        ];
        let split = split_areas(&grid, &starts).unwrap();
        check(&grid, &starts, &split);
        assert!(split.sizes.iter().all(|&s| s == 150), "{:?}", split.sizes);
    }

    #[test]
    fn a_robot_walled_in_gets_its_share_by_balancing() {
        // robot 1 starts in a pocket behind robot 0: growth alone leaves it the pocket
        let grid = Grid::from_ascii(
            "..........\n\
             ..........\n\
             ..........\n\
             ..........\n\
             #####.####\n\
             ....#.....",
        )
        .unwrap();
        let starts = [Cell::new(3, 4), Cell::new(5, 5)];
        let (grown, _) = grow(&grid, &starts, &Costs::unit(2));
        check(&grid, &starts, &grown);
        let split = split_areas(&grid, &starts).unwrap();
        check(&grid, &starts, &split);
        // 40 + 1 + 5 (and 4 unreachable on the bottom left): 46 cells, 23 each
        assert!(
            split.sizes[0].abs_diff(split.sizes[1]) <= 2,
            "{:?} from {:?}",
            split.sizes,
            grown.sizes
        );
    }

    #[test]
    fn weights_shift_the_balance() {
        let grid = open(10, 10);
        let starts = [Cell::new(0, 0), Cell::new(9, 9)];
        let (mut split, mut depth) = grow(&grid, &starts, &Costs::unit(2));
        // robot 0's cells cost three times as much: it should end with about a quarter
        let costs = Costs {
            per_cell: vec![3 * UNIT, UNIT],
            offset: vec![0, 0],
        };
        balance(
            &grid,
            &mut split,
            &mut depth,
            &starts,
            &costs,
            Budget::full(&grid),
            None,
        );
        check(&grid, &starts, &split);
        assert!((23..=27).contains(&split.sizes[0]), "{:?}", split.sizes);
    }

    #[test]
    fn the_local_test_keeps_corridors_whole() {
        // a one-wide corridor: only its end may go
        let grid = Grid::from_ascii(".....").unwrap();
        let area_of = vec![0, 0, 0, 0, 0];
        assert!(removable(&grid, &area_of, 4, 0));
        assert!(!removable(&grid, &area_of, 2, 0));
        // a corner joined round the diagonal
        let grid = open(2, 2);
        let area_of = vec![0, 0, 0, 0];
        assert!(removable(&grid, &area_of, 0, 0));
        let area_of = vec![0, 0, 1, 0];
        // cell 1 (0,1) joins (0,0) and (1,1) only through itself
        assert!(!removable(&grid, &area_of, 1, 0));
    }

    #[test]
    fn bad_starts_are_refused() {
        let grid = Grid::from_ascii("..#").unwrap();
        assert!(split_areas(&grid, &[Cell::new(0, 2)]).is_none());
        assert!(split_areas(&grid, &[Cell::new(0, 5)]).is_none());
        assert!(split_areas(&grid, &[Cell::new(0, 0), Cell::new(0, 0)]).is_none());
    }

    fn grid_and_starts() -> impl Strategy<Value = (Grid, Vec<Cell>)> {
        (4u32..24, 4u32..24, 0.0f64..0.35, any::<u64>(), 1usize..7).prop_map(
            |(rows, cols, density, seed, k)| {
                let grid = crate::generate::random(rows, cols, density, seed);
                // k distinct free cells spread by a stride through the free cells
                let free: Vec<Cell> = grid.free_cells().collect();
                let k = k.min(free.len());
                let starts = (0..k).map(|j| free[j * free.len() / k.max(1)]).collect();
                (grid, starts)
            },
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn every_reachable_cell_in_exactly_one_connected_area((grid, starts) in grid_and_starts()) {
            prop_assume!(!starts.is_empty());
            let split = split_areas(&grid, &starts).unwrap();
            check(&grid, &starts, &split);
        }

        #[test]
        fn robots_in_one_open_room_get_balanced_areas(
            rows in 6u32..30, cols in 6u32..30, k in 2usize..6, seed in any::<u64>()
        ) {
            let grid = open(rows, cols);
            let mut rng = seed | 1;
            let mut starts: Vec<Cell> = Vec::new();
            while starts.len() < k {
                rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
                let c = Cell::new((rng % rows as u64) as u32, ((rng >> 20) % cols as u64) as u32);
                if !starts.contains(&c) { starts.push(c); }
            }
            let split = split_areas(&grid, &starts).unwrap();
            check(&grid, &starts, &split);
            let (lo, hi) = (split.sizes.iter().min().unwrap(), split.sizes.iter().max().unwrap());
            // within a few cells, or a tenth, of each other in one open room
            prop_assert!(hi - lo <= 2 + hi / 10, "{:?} from {:?}", split.sizes, starts);
        }
    }
}
