//! Judging a coverage path: the paper's metrics (Eq. 9-12), honest metrics beside them,
//! and an independent validator.
//!
//! This crate depends only on the grid: it reads a [`CoveragePath`] (a walk plus legs)
//! from any planner, ours or a peer's, and recomputes everything it reports itself.
//!
//! Design choices:
//! - **[`validate`] trusts nothing from the planner.** It recomputes the reachable free
//!   cells with its own flood fill, checks every step (a neighbour, inside the map, free,
//!   no corner cutting on diagonals), checks that every reachable free cell is visited and
//!   that the reported length equals the walked length. Violations are collected, not
//!   just detected, so peers' jumps and corner cuts can be counted and reported.
//! - **The paper's formulas exactly as printed.** [`Report`] computes Eq. 9-12 from the
//!   map's free-cell count and the walk even where the formulas are odd (Eq. 9 and Eq. 12
//!   are the same ratio, one in percent; neither is a coverage measure). Honest metrics
//!   sit beside them: coverage of the *reachable* free cells, revisits, turns, and the
//!   length over the lower bound `reachable - 1` (every free cell entered once).
//! - **Lower bounds to judge a walk by.** `reachable - 1` (`reachable` for a walk that
//!   ends where it began, as with a return home); [`revisit_lower_bound`] adds
//!   the revisits cut cells force (exact on trees, linear time); [`held_karp_bound`] is
//!   the 1-tree bound on the shortest cover walk (it sees every kind of waste; quadratic
//!   memory, for maps of up to [`HELD_KARP_MAX_CELLS`] cells).
//! - **Teams of robots by the same rules.** [`validate_team`] checks each robot's walk
//!   under its area, that together they cover every reachable cell and none twice, and
//!   counts vertex conflicts; [`team_lower_bound`] bounds the makespan.
//! - **Lengths are walked lengths.** A legal step counts 1 or `sqrt(2)`; a jump (a peer's
//!   move to a non-neighbour) counts its straight-line length and is reported.
//!
//! ```
//! use boustro_grid::{path::{CoveragePath, LegKind}, Cell, Connectivity, Grid};
//! use boustro_metrics::{validate, Report};
//! let grid = Grid::from_ascii("...\n#..").unwrap();
//! let mut path = CoveragePath::new(Cell::new(0, 0), Connectivity::Eight);
//! path.push_leg(LegKind::Sweep { segment: 1 }, &[Cell::new(0, 0), Cell::new(0, 1), Cell::new(0, 2)]);
//! path.push_leg(LegKind::Sweep { segment: 2 }, &[Cell::new(0, 2), Cell::new(1, 2), Cell::new(1, 1)]);
//! let v = validate(&grid, &path, path.length().to_f64());
//! assert!(v.is_valid(), "{}", v.summary());
//! let r = Report::new(&grid, &path);
//! assert_eq!(r.total_path, 4.0);
//! assert_eq!(r.coverage_pct, 100.0);
//! assert_eq!(r.length_over_lower_bound, 1.0);
//! ```
#![deny(missing_docs)]
// no panics on user input: library code returns errors (see docs/testing.md)
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod bound;
mod held_karp;
mod team;

pub use bound::revisit_lower_bound;
use boustro_grid::path::{CoveragePath, LegKind, TransitionKind};
use boustro_grid::{Cell, Connectivity, Grid};
pub use held_karp::{HELD_KARP_MAX_CELLS, held_karp_bound};
use serde::{Deserialize, Serialize};
pub use team::{RobotWalk, TeamBound, TeamRules, TeamValidation, team_lower_bound, validate_team};

/// One illegal step of a walk.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct BadStep {
    /// Index of the step (from cell `index` to cell `index + 1`).
    pub index: usize,
    /// From.
    pub from: Cell,
    /// To.
    pub to: Cell,
}

/// What [`validate`] found.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Validation {
    /// The walk does not begin at the path's start cell.
    pub wrong_start: bool,
    /// The start cell is outside the map or an obstacle.
    pub start_blocked: bool,
    /// Moves to a cell that is not a neighbour (including standing still, and diagonal
    /// moves under four-connectivity).
    pub jumps: Vec<BadStep>,
    /// Moves onto a blocked cell or outside the map.
    pub obstacle_entries: Vec<BadStep>,
    /// Diagonal moves past a blocked orthogonal cell.
    pub corner_cuts: Vec<BadStep>,
    /// Moves onto a keep-out cell ([`Rules::keepout`]), or with
    /// [`Rules::stay_inside`] onto a cell outside the region.
    pub forbidden_entries: Vec<BadStep>,
    /// The walk does not end where [`Rules::end`] says.
    pub wrong_end: bool,
    /// Reachable free cells never visited (at most the first 100 are listed).
    pub missed: Vec<Cell>,
    /// How many reachable free cells were never visited.
    pub missed_count: usize,
    /// Cells to cover: free cells reachable from the start (by the allowed cells), in
    /// the region if there is one.
    pub reachable: usize,
    /// Distinct cells to cover visited.
    pub covered: usize,
    /// Length walked, by straight-line length of every move.
    pub walked_length: f64,
    /// The length the planner reported.
    pub reported_length: f64,
}

impl Validation {
    /// True when the walk is legal, starts at the start, covers every reachable free cell
    /// and its reported length is the walked length.
    pub fn is_valid(&self) -> bool {
        !self.wrong_start
            && !self.start_blocked
            && self.jumps.is_empty()
            && self.obstacle_entries.is_empty()
            && self.corner_cuts.is_empty()
            && self.forbidden_entries.is_empty()
            && !self.wrong_end
            && self.missed_count == 0
            && self.length_matches()
    }

    /// True when the reported length equals the walked length (relative 1e-9).
    pub fn length_matches(&self) -> bool {
        (self.walked_length - self.reported_length).abs() <= 1e-9 * self.walked_length.max(1.0)
    }

    /// One line describing the problems found, or `valid`.
    pub fn summary(&self) -> String {
        if self.is_valid() {
            return format!(
                "valid: {} of {} reachable cells covered",
                self.covered, self.reachable
            );
        }
        let mut parts = Vec::new();
        if self.start_blocked {
            parts.push("the start is not a free cell of the map".to_string());
        }
        if self.wrong_start {
            parts.push("walk does not begin at the start".to_string());
        }
        let first = |v: &[BadStep]| {
            v.first()
                .map(|s| format!(" (first: step {} {} -> {})", s.index, s.from, s.to))
                .unwrap_or_default()
        };
        if !self.jumps.is_empty() {
            parts.push(format!("{} jumps{}", self.jumps.len(), first(&self.jumps)));
        }
        if !self.obstacle_entries.is_empty() {
            parts.push(format!(
                "{} obstacle entries{}",
                self.obstacle_entries.len(),
                first(&self.obstacle_entries)
            ));
        }
        if !self.corner_cuts.is_empty() {
            parts.push(format!(
                "{} corner cuts{}",
                self.corner_cuts.len(),
                first(&self.corner_cuts)
            ));
        }
        if !self.forbidden_entries.is_empty() {
            parts.push(format!(
                "{} entries into keep-out cells (or cells outside the region, staying inside){}",
                self.forbidden_entries.len(),
                first(&self.forbidden_entries)
            ));
        }
        if self.wrong_end {
            parts.push("walk does not end at the end cell".to_string());
        }
        if self.missed_count > 0 {
            parts.push(format!(
                "{} reachable cells missed (first: {})",
                self.missed_count,
                self.missed
                    .first()
                    .map_or_else(|| "?".to_string(), |c| c.to_string())
            ));
        }
        if !self.length_matches() {
            parts.push(format!(
                "reported length {} but walked {}",
                self.reported_length, self.walked_length
            ));
        }
        format!("invalid: {}", parts.join("; "))
    }
}

/// What else a walk must respect, beyond the map: the zones of a task. Masks are
/// row-major over the grid (`grid.len()` entries; a shorter mask counts as unmarked
/// beyond its end).
///
/// ```
/// use boustro_grid::{path::{CoveragePath, LegKind}, Cell, Connectivity, Grid};
/// use boustro_metrics::{validate_with, Rules};
/// let grid = Grid::from_ascii("...").unwrap();
/// let mut path = CoveragePath::new(Cell::new(0, 0), Connectivity::Four);
/// path.push_leg(LegKind::Sweep { segment: 1 }, &[Cell::new(0, 0), Cell::new(0, 1)]);
/// // cover the first two cells only: valid
/// let region = [true, true, false];
/// let rules = Rules { region: Some(&region), ..Rules::default() };
/// assert!(validate_with(&grid, &path, 1.0, &rules).is_valid());
/// // the second cell is kept out: entering it is an error
/// let keepout = [false, true, false];
/// let rules = Rules { keepout: Some(&keepout), ..Rules::default() };
/// let v = validate_with(&grid, &path, 1.0, &rules);
/// assert_eq!(v.forbidden_entries.len(), 1);
/// assert!(!v.is_valid());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rules<'a> {
    /// Cells never to be entered, not even in transit.
    pub keepout: Option<&'a [bool]>,
    /// Cells to cover; the others may be crossed in transit only. `None`: every free
    /// cell.
    pub region: Option<&'a [bool]>,
    /// Transit stays in the region too: a cell outside it counts as kept out.
    pub stay_inside: bool,
    /// The cell the walk must end in.
    pub end: Option<Cell>,
}

impl Rules<'_> {
    /// True if a walk may enter the cell at `index` (a free cell of the map).
    pub fn allows(&self, index: usize) -> bool {
        let marked = |m: Option<&[bool]>| m.is_some_and(|m| m.get(index) == Some(&true));
        let outside = self.stay_inside && self.region.is_some() && !marked(self.region);
        !(marked(self.keepout) || outside)
    }

    /// True if the cell at `index` is one to cover (when reachable).
    pub fn covers(&self, index: usize) -> bool {
        self.region.is_none_or(|m| m.get(index) == Some(&true))
    }
}

/// The free cells reachable from `start` by legal steps, by a flood fill of its own
/// (four-connected; with no corner cutting eight-connected reachability is the same).
fn reachable_from(grid: &Grid, start: Cell, rules: &Rules<'_>) -> Vec<bool> {
    let mut seen = vec![false; grid.len()];
    if !grid.is_free(start) || !rules.allows(grid.index(start)) {
        return seen;
    }
    let mut stack = vec![start];
    seen[grid.index(start)] = true;
    while let Some(c) = stack.pop() {
        let (r, k) = (c.row as i64, c.col as i64);
        for (dr, dk) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
            if grid.is_free_at(r + dr, k + dk) {
                let n = Cell::new((r + dr) as u32, (k + dk) as u32);
                let i = grid.index(n);
                if !seen[i] && rules.allows(i) {
                    seen[i] = true;
                    stack.push(n);
                }
            }
        }
    }
    seen
}

/// The straight-line length of a move between two cells.
fn move_length(a: Cell, b: Cell) -> f64 {
    a.euclidean(b)
}

/// Check a planner's walk independently of the planner.
///
/// * `grid`: the map the walk claims to cover.
/// * `path`: the walk (its `start`, `connectivity` and `cells`; legs are not used).
/// * `reported_length`: the length the planner reported, to compare with the walk.
pub fn validate(grid: &Grid, path: &CoveragePath, reported_length: f64) -> Validation {
    validate_with(grid, path, reported_length, &Rules::default())
}

/// [`validate`] under the rules of a task: keep-out cells are never entered (nor,
/// with `stay_inside`, cells outside the region), only the region's cells reachable
/// from the start through allowed cells must be visited, and the walk ends at `end`.
pub fn validate_with(
    grid: &Grid,
    path: &CoveragePath,
    reported_length: f64,
    rules: &Rules<'_>,
) -> Validation {
    let cells = &path.cells;
    let mut v = Validation {
        wrong_start: cells.first() != Some(&path.start),
        start_blocked: !grid.is_free(path.start),
        wrong_end: rules.end.is_some() && cells.last() != rules.end.as_ref(),
        reported_length,
        ..Validation::default()
    };
    if grid.contains(path.start) && !rules.allows(grid.index(path.start)) {
        v.forbidden_entries.push(BadStep {
            index: 0,
            from: path.start,
            to: path.start,
        });
    }
    for (index, w) in cells.windows(2).enumerate() {
        let (from, to) = (w[0], w[1]);
        let step = BadStep { index, from, to };
        v.walked_length += move_length(from, to);
        if !grid.is_free(to) {
            v.obstacle_entries.push(step);
        } else if !rules.allows(grid.index(to)) {
            v.forbidden_entries.push(step);
        }
        let dr = from.row.abs_diff(to.row);
        let dc = from.col.abs_diff(to.col);
        match (dr, dc) {
            (0, 1) | (1, 0) => {}
            (1, 1) if path.connectivity == Connectivity::Eight => {
                if !grid.is_free(Cell::new(from.row, to.col))
                    || !grid.is_free(Cell::new(to.row, from.col))
                {
                    v.corner_cuts.push(step);
                }
            }
            _ => v.jumps.push(step),
        }
    }
    let reach = reachable_from(grid, path.start, rules);
    v.reachable = (0..grid.len())
        .filter(|&i| reach[i] && rules.covers(i))
        .count();
    let mut visited = vec![false; grid.len()];
    for &c in cells {
        if grid.contains(c) {
            visited[grid.index(c)] = true;
        }
    }
    for i in 0..grid.len() {
        if reach[i] && rules.covers(i) {
            if visited[i] {
                v.covered += 1;
            } else {
                v.missed_count += 1;
                if v.missed.len() < 100 {
                    v.missed.push(grid.cell(i));
                }
            }
        }
    }
    v
}

/// The paper's metrics (Eq. 9-12) and honest ones, for one path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    // ---- the paper's quantities ----
    /// Number of cells (segments) swept: the sweep legs of the path.
    pub cells: usize,
    /// Total path length in grid units (Table 2).
    pub total_path: f64,
    /// Transitions planned by A* (Table 2).
    pub astar_transitions: usize,
    /// Eq. 9: free grids / total path x 100 (as printed; not a coverage measure).
    pub coverage_density_pct: f64,
    /// Eq. 10: A* transitions / (cells - 1) x 100.
    pub astar_transition_rate_pct: f64,
    /// Eq. 11: total intra-cell (sweep) distance / cells.
    pub average_cell_length: f64,
    /// Eq. 12: free grids / total path.
    pub path_efficiency: f64,
    // ---- honest metrics ----
    /// Free cells of the map.
    pub free_cells: usize,
    /// Free cells reachable from the start.
    pub reachable_cells: usize,
    /// Distinct reachable cells the walk visits.
    pub covered_cells: usize,
    /// `covered_cells / reachable_cells x 100`.
    pub coverage_pct: f64,
    /// Steps that enter a cell visited before.
    pub revisits: usize,
    /// Changes of heading between consecutive moves.
    pub turns: usize,
    /// Sum of the absolute heading changes, in degrees.
    pub turn_degrees: f64,
    /// Moves in the walk.
    pub steps: usize,
    /// `reachable_cells - 1`: no walk covering every reachable cell is shorter; for a
    /// walk that ends where it began (a return home), `reachable_cells` when there are
    /// two or more: a closed walk through `n` cells takes at least `n` steps.
    pub lower_bound: f64,
    /// `total_path / lower_bound` (1 when the lower bound is 0).
    pub length_over_lower_bound: f64,
    /// Transitions by kind: adjacent, direct, A*, straight, shortest.
    pub transitions: TransitionCounts,
    /// Sweep and transition legs containing an obstacle entry, a corner cut or a jump
    /// (Table 4's collision count: a straight transition across obstacles is one).
    pub collisions: usize,
}

/// How many transitions of each kind a path has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TransitionCounts {
    /// One-step transitions.
    pub adjacent: usize,
    /// Along a free straight line.
    pub direct: usize,
    /// Planned by A*.
    pub astar: usize,
    /// Straight lines regardless of obstacles (baselines).
    pub straight: usize,
    /// Shortest paths by other searches.
    pub shortest: usize,
}

impl Report {
    /// Measure `path` on `grid`.
    pub fn new(grid: &Grid, path: &CoveragePath) -> Report {
        Report::with_rules(grid, path, &Rules::default())
    }

    /// Measure `path` on `grid` under the rules of a task: coverage and the lower bound
    /// count the cells to cover (the region's cells reachable through allowed cells).
    pub fn with_rules(grid: &Grid, path: &CoveragePath, rules: &Rules<'_>) -> Report {
        let cells = &path.cells;
        // fold from +0.0: a float `sum` of nothing is -0.0 (printed "-0.000")
        let total_path: f64 = cells
            .windows(2)
            .map(|w| move_length(w[0], w[1]))
            .fold(0.0, |a, b| a + b);
        let mut t = TransitionCounts::default();
        let mut sweeps = 0usize;
        let mut intra = 0.0;
        let mut collisions = 0usize;
        for leg in &path.legs {
            // a leg outside the walk (a malformed path) measures as empty
            let lc = path.leg_cells(leg);
            match leg.kind {
                LegKind::Sweep { .. } => {
                    sweeps += 1;
                    intra += lc.windows(2).map(|w| move_length(w[0], w[1])).sum::<f64>();
                }
                LegKind::Transition { kind } => match kind {
                    TransitionKind::Adjacent => t.adjacent += 1,
                    TransitionKind::Direct => t.direct += 1,
                    TransitionKind::AStar => t.astar += 1,
                    TransitionKind::Straight => t.straight += 1,
                    TransitionKind::Shortest => t.shortest += 1,
                },
            }
            let unsafe_leg = lc
                .windows(2)
                .any(|w| !step_is_legal(grid, w[0], w[1], path.connectivity));
            if unsafe_leg {
                collisions += 1;
            }
        }
        let mut reach = reachable_from(grid, path.start, rules);
        for (i, r) in reach.iter_mut().enumerate() {
            *r = *r && rules.covers(i);
        }
        let reachable_cells = reach.iter().filter(|&&r| r).count();
        // a start outside the cells to cover is one more step to walk
        let outside =
            grid.contains(path.start) && reachable_cells > 0 && !reach[grid.index(path.start)];
        let mut visited = vec![false; grid.len()];
        let mut revisits = 0;
        for (k, &c) in cells.iter().enumerate() {
            if grid.contains(c) {
                let i = grid.index(c);
                if visited[i] && k > 0 {
                    revisits += 1;
                }
                visited[i] = true;
            }
        }
        let covered_cells = (0..grid.len()).filter(|&i| reach[i] && visited[i]).count();
        let (turns, turn_degrees) = turns(cells);
        let free = grid.free_count() as f64;
        let closed = cells.len() > 1 && cells.first() == cells.last();
        let lower_bound = if outside {
            (reachable_cells + usize::from(closed)) as f64
        } else if closed && reachable_cells > 1 {
            reachable_cells as f64
        } else {
            reachable_cells.saturating_sub(1) as f64
        };
        let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
        Report {
            cells: sweeps,
            total_path,
            astar_transitions: t.astar,
            coverage_density_pct: ratio(free, total_path) * 100.0,
            astar_transition_rate_pct: ratio(t.astar as f64, sweeps.saturating_sub(1) as f64)
                * 100.0,
            average_cell_length: ratio(intra, sweeps as f64),
            path_efficiency: ratio(free, total_path),
            free_cells: grid.free_count(),
            reachable_cells,
            covered_cells,
            coverage_pct: if reachable_cells > 0 {
                covered_cells as f64 / reachable_cells as f64 * 100.0
            } else {
                100.0
            },
            revisits,
            turns,
            turn_degrees,
            steps: cells.len().saturating_sub(1),
            lower_bound,
            length_over_lower_bound: if lower_bound > 0.0 {
                total_path / lower_bound
            } else {
                1.0
            },
            transitions: t,
            collisions,
        }
    }
}

fn step_is_legal(grid: &Grid, a: Cell, b: Cell, conn: Connectivity) -> bool {
    if !grid.is_free(a) || !grid.is_free(b) {
        return false;
    }
    match (a.row.abs_diff(b.row), a.col.abs_diff(b.col)) {
        (0, 1) | (1, 0) => true,
        (1, 1) => {
            conn == Connectivity::Eight
                && grid.is_free(Cell::new(a.row, b.col))
                && grid.is_free(Cell::new(b.row, a.col))
        }
        _ => false,
    }
}

/// Changes of heading along a walk and the total absolute heading change in degrees.
/// Moves of zero length are skipped.
///
/// ```
/// use boustro_grid::Cell;
/// use boustro_metrics::turns;
/// let walk = [Cell::new(0, 0), Cell::new(0, 1), Cell::new(0, 2), Cell::new(1, 2), Cell::new(1, 1)];
/// assert_eq!(turns(&walk), (2, 180.0));
/// ```
pub fn turns(cells: &[Cell]) -> (usize, f64) {
    let mut count = 0;
    let mut degrees = 0.0;
    let mut last: Option<f64> = None;
    for w in cells.windows(2) {
        if w[0] == w[1] {
            continue;
        }
        let dy = w[0].row as f64 - w[1].row as f64;
        let dx = w[1].col as f64 - w[0].col as f64;
        let yaw = dy.atan2(dx);
        if let Some(prev) = last {
            let mut d = (yaw - prev).abs() % (2.0 * std::f64::consts::PI);
            if d > std::f64::consts::PI {
                d = 2.0 * std::f64::consts::PI - d;
            }
            if d > 1e-9 {
                count += 1;
                degrees += d.to_degrees();
            }
        }
        last = Some(yaw);
    }
    (count, (degrees * 1e6).round() / 1e6)
}

#[cfg(test)]
mod tests {

    #[test]
    fn the_rules_of_a_task_are_checked() {
        // a row of five cells; cover the middle three, keep the last out
        let grid = Grid::from_ascii(".....").unwrap();
        let c = |k: u32| Cell::new(0, k);
        let walk = |ks: &[u32]| {
            let mut p = CoveragePath::new(c(ks[0]), Connectivity::Four);
            p.push_leg(
                LegKind::Sweep { segment: 1 },
                &ks.iter().map(|&k| c(k)).collect::<Vec<_>>(),
            );
            p
        };
        let region = [false, true, true, true, false];
        let keepout = [false, false, false, false, true];
        let rules = Rules {
            region: Some(&region),
            keepout: Some(&keepout),
            stay_inside: false,
            end: Some(c(3)),
        };
        // from outside the region, across it, ending at the end: valid
        let p = walk(&[0, 1, 2, 3]);
        let v = validate_with(&grid, &p, 3.0, &rules);
        assert!(v.is_valid(), "{}", v.summary());
        assert_eq!((v.reachable, v.covered), (3, 3));
        let r = Report::with_rules(&grid, &p, &rules);
        assert_eq!(
            (r.reachable_cells, r.lower_bound, r.coverage_pct),
            (3, 3.0, 100.0)
        );
        // into the keep-out cell: one forbidden entry, and the wrong end
        let p = walk(&[0, 1, 2, 3, 4]);
        let v = validate_with(&grid, &p, 4.0, &rules);
        assert_eq!(v.forbidden_entries.len(), 1);
        assert!(v.wrong_end && !v.is_valid());
        assert!(v.summary().contains("keep-out"), "{}", v.summary());
        // a region cell missed
        let p = walk(&[0, 1, 2]);
        let v = validate_with(&grid, &p, 2.0, &Rules { end: None, ..rules });
        assert_eq!(v.missed, vec![c(3)]);
        // staying inside: the start outside the region is itself an entry, and the
        // cells behind the keep-out are out of reach
        let inside = Rules {
            stay_inside: true,
            end: None,
            ..rules
        };
        let v = validate_with(&grid, &walk(&[1, 2, 3]), 2.0, &inside);
        assert!(v.is_valid(), "{}", v.summary());
        let v = validate_with(&grid, &walk(&[0, 1, 2, 3]), 3.0, &inside);
        assert_eq!(v.forbidden_entries.len(), 1);
        // without rules, the plain validator
        let v = validate_with(&grid, &walk(&[0, 1, 2, 3, 4]), 4.0, &Rules::default());
        assert_eq!(v, validate(&grid, &walk(&[0, 1, 2, 3, 4]), 4.0));
        assert!(v.is_valid());
    }
    use super::*;

    fn path(start: Cell, cells: &[(u32, u32)], conn: Connectivity) -> CoveragePath {
        CoveragePath {
            start,
            connectivity: conn,
            cells: cells.iter().map(|&(r, c)| Cell::new(r, c)).collect(),
            legs: Vec::new(),
        }
    }

    #[test]
    fn validator_catches_each_kind_of_violation() {
        let g = Grid::from_ascii("..#\n...\n...").unwrap();
        // corner cut: (0,1) -> (1,2) passes the blocked (0,2)
        let p = path(
            Cell::new(0, 0),
            &[(0, 0), (0, 1), (1, 2)],
            Connectivity::Eight,
        );
        let v = validate(&g, &p, 1.0 + 2f64.sqrt());
        assert_eq!(v.corner_cuts.len(), 1);
        assert!(v.length_matches());
        assert!(!v.is_valid());
        // obstacle entry and a jump
        let p = path(
            Cell::new(0, 0),
            &[(0, 0), (0, 2), (2, 2)],
            Connectivity::Eight,
        );
        let v = validate(&g, &p, 4.0);
        assert_eq!(v.obstacle_entries.len(), 1);
        assert_eq!(v.jumps.len(), 2);
        // diagonal under four-connectivity is a jump
        let p = path(Cell::new(1, 0), &[(1, 0), (2, 1)], Connectivity::Four);
        let v = validate(&g, &p, 2f64.sqrt());
        assert_eq!(v.jumps.len(), 1);
        // wrong start, wrong length, missed cells
        let p = path(Cell::new(0, 0), &[(1, 0), (1, 1)], Connectivity::Eight);
        let v = validate(&g, &p, 5.0);
        assert!(v.wrong_start && !v.length_matches());
        assert_eq!(v.missed_count, 8 - 2);
        assert!(v.summary().starts_with("invalid:"));
    }

    #[test]
    fn a_walk_standing_on_an_obstacle_is_invalid() {
        let g = Grid::from_ascii(".#").unwrap();
        let p = path(Cell::new(0, 1), &[(0, 1)], Connectivity::Eight);
        let v = validate(&g, &p, 0.0);
        assert!(v.start_blocked && !v.is_valid(), "{}", v.summary());
    }

    #[test]
    fn unreachable_cells_are_not_required() {
        let g = Grid::from_ascii("..#.\n..#.").unwrap();
        let p = path(
            Cell::new(0, 0),
            &[(0, 0), (0, 1), (1, 1), (1, 0)],
            Connectivity::Four,
        );
        let v = validate(&g, &p, 3.0);
        assert!(v.is_valid(), "{}", v.summary());
        assert_eq!(v.reachable, 4);
        let r = Report::new(&g, &p);
        assert_eq!(r.free_cells, 6);
        assert_eq!(r.reachable_cells, 4);
        assert_eq!(r.lower_bound, 3.0);
        assert_eq!(r.turns, 2);
        // Eq. 9/12 use all free grids of the map, as printed
        assert!((r.path_efficiency - 2.0).abs() < 1e-12);
        // back at the start: a closed walk through 4 cells takes at least 4 steps
        let home = path(
            Cell::new(0, 0),
            &[(0, 0), (0, 1), (1, 1), (1, 0), (0, 0)],
            Connectivity::Four,
        );
        let r = Report::new(&g, &home);
        assert_eq!(r.lower_bound, 4.0);
        assert_eq!(r.length_over_lower_bound, 1.0);
    }

    #[test]
    fn malformed_paths_are_measured_not_panicked_on() {
        // a path as it might arrive from JSON: legs outside the walk, or no cells at all
        let g = Grid::from_ascii("...\n...").unwrap();
        let mut p = path(Cell::new(0, 0), &[(0, 0), (0, 1)], Connectivity::Eight);
        p.legs.push(boustro_grid::path::Leg {
            kind: LegKind::Sweep { segment: 1 },
            first: 1,
            last: 40,
        });
        p.legs.push(boustro_grid::path::Leg {
            kind: LegKind::Transition {
                kind: TransitionKind::AStar,
            },
            first: 9,
            last: 2,
        });
        let r = Report::new(&g, &p);
        assert_eq!((r.cells, r.astar_transitions, r.steps), (1, 1, 1));
        assert_eq!(r.average_cell_length, 0.0);
        let v = validate(&g, &p, 1.0);
        assert_eq!(v.missed_count, 4);
        assert!(v.summary().contains("4 reachable cells missed"));
        let empty = path(Cell::new(0, 0), &[], Connectivity::Four);
        let v = validate(&g, &empty, 0.0);
        assert!(v.wrong_start && !v.is_valid());
        assert_eq!(Report::new(&g, &empty).steps, 0);
        // a hand-made verdict whose list is shorter than its count
        let odd = Validation {
            missed_count: 3,
            ..Validation::default()
        };
        assert!(odd.summary().contains("first: ?"));
    }

    #[test]
    fn revisits_and_collisions() {
        let g = Grid::from_ascii("...\n.#.").unwrap();
        let mut p = CoveragePath::new(Cell::new(0, 0), Connectivity::Eight);
        p.push_leg(
            LegKind::Sweep { segment: 1 },
            &[Cell::new(0, 0), Cell::new(0, 1), Cell::new(0, 2)],
        );
        p.push_leg(
            LegKind::Transition {
                kind: TransitionKind::Straight,
            },
            &[
                Cell::new(0, 2),
                Cell::new(1, 2),
                Cell::new(1, 1),
                Cell::new(1, 0),
            ],
        );
        let r = Report::new(&g, &p);
        assert_eq!(r.collisions, 1);
        assert_eq!(r.transitions.straight, 1);
        assert_eq!(r.cells, 1);
        let mut back = p.clone();
        back.push_leg(
            LegKind::Transition {
                kind: TransitionKind::Adjacent,
            },
            &[Cell::new(1, 0), Cell::new(0, 0)],
        );
        assert_eq!(Report::new(&g, &back).revisits, 1);
    }
}
