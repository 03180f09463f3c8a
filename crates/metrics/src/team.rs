//! Judging the walks of several robots that share one map: the team rules of the
//! validator, vertex conflicts, and the lower bound on the makespan.
//!
//! A team of robots covers the map together: robot `i` *covers* the cells of its area
//! (a mask), and may cross any other free cell in transit. [`validate_team`] checks, from
//! the walks and the areas alone (no planner code), that every walk is legal
//! ([`crate::validate_with`] under the robot's area), that the union of the covered cells
//! is every free cell reachable from some start, and that no cell is covered by two
//! robots. Robots moving at unit speed (one step per time step, parked at their last
//! cell once done) may stand on one cell at the same step: such *vertex conflicts* are
//! counted and reported, not avoided (timing the robots apart is the fleet manager's
//! job, or a later planner's). [`team_lower_bound`] bounds the makespan of any team walk.

use crate::{Rules, Validation, reachable_from, validate_with};
use boustro_grid::path::CoveragePath;
use boustro_grid::{Cell, Connectivity, Grid, Length};
use serde::{Deserialize, Serialize};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// One robot's walk as the team validator reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotWalk<'a> {
    /// The walk (its start, connectivity and cells).
    pub path: &'a CoveragePath,
    /// The length its planner reported.
    pub reported_length: f64,
    /// The cells it is to cover (row-major, one entry per cell of the grid); its other
    /// visits are transit.
    pub area: &'a [bool],
}

/// What the whole team must respect beyond the map.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TeamRules<'a> {
    /// Cells no robot ever enters, not even in transit (row-major).
    pub keepout: Option<&'a [bool]>,
    /// Every robot ends where it started.
    pub return_home: bool,
}

/// What [`validate_team`] found.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TeamValidation {
    /// Each robot's walk under its area ([`crate::validate_with`]): legal steps, the
    /// start, the keep-out, the area's reachable cells visited, the reported length.
    pub robots: Vec<Validation>,
    /// Cells to cover: free cells outside the keep-out reachable from some start.
    pub reachable: usize,
    /// Of them, the cells some robot covers (visits, inside its area).
    pub covered: usize,
    /// Cells to cover no robot covers (at most the first 100).
    pub missed: Vec<Cell>,
    /// How many cells to cover no robot covers.
    pub missed_count: usize,
    /// Cells covered by two robots or more (at most the first 100).
    pub covered_twice: Vec<Cell>,
    /// How many cells two robots or more cover.
    pub covered_twice_count: usize,
    /// Vertex conflicts at unit speed: for every time step `k` (robot `i` at
    /// `cells[min(k, last)]`, parked at its end once done), the pairs of robots on one
    /// cell. Reported, not an error.
    pub vertex_conflicts: usize,
    /// The first conflict: its step and cell.
    pub first_conflict: Option<(usize, Cell)>,
    /// The longest walked length of a robot.
    pub makespan: f64,
    /// The walked lengths summed over the robots.
    pub total_length: f64,
}

impl TeamValidation {
    /// True when every walk is valid under its area, every cell to cover is covered and
    /// none twice. Vertex conflicts do not make a team walk invalid.
    pub fn is_valid(&self) -> bool {
        self.robots.iter().all(Validation::is_valid)
            && self.missed_count == 0
            && self.covered_twice_count == 0
    }

    /// One line: `valid: ...` or `invalid: ...` with the problems found, and the vertex
    /// conflicts.
    pub fn summary(&self) -> String {
        let conflicts = match self.first_conflict {
            Some((k, c)) => format!(
                "{} vertex conflicts at unit speed (first: step {k} at {c}; counted, not avoided)",
                self.vertex_conflicts
            ),
            None => "no vertex conflicts at unit speed".to_string(),
        };
        if self.is_valid() {
            return format!(
                "valid: {} robots cover {} of {} reachable cells, none twice; {conflicts}",
                self.robots.len(),
                self.covered,
                self.reachable
            );
        }
        let mut parts = Vec::new();
        for (i, v) in self.robots.iter().enumerate() {
            if !v.is_valid() {
                parts.push(format!("robot {i}: {}", v.summary()));
            }
        }
        if self.missed_count > 0 {
            parts.push(format!(
                "{} reachable cells covered by no robot (first: {})",
                self.missed_count,
                self.missed
                    .first()
                    .map_or_else(|| "?".to_string(), |c| c.to_string())
            ));
        }
        if self.covered_twice_count > 0 {
            parts.push(format!(
                "{} cells covered by two robots (first: {})",
                self.covered_twice_count,
                self.covered_twice
                    .first()
                    .map_or_else(|| "?".to_string(), |c| c.to_string())
            ));
        }
        format!("invalid: {}; {conflicts}", parts.join("; "))
    }
}

/// Check the walks of a team independently of the planner that made them.
///
/// Each walk is checked by [`crate::validate_with`] with its area as the region (and the
/// keep-out; with `return_home` it must end at its start); then the union of the
/// covered cells (a robot covers the cells of its area it visits) must be every free
/// cell outside the keep-out reachable from some start, and no cell may be covered by
/// two robots: crossing another robot's area in transit is allowed. Vertex conflicts
/// are counted (see [`TeamValidation::vertex_conflicts`]).
///
/// ```
/// use boustro_grid::{path::{CoveragePath, LegKind}, Cell, Connectivity, Grid};
/// use boustro_metrics::{RobotWalk, TeamRules, validate_team};
/// let grid = Grid::from_ascii("....").unwrap();
/// let walk = |cells: &[u32]| {
///     let mut p = CoveragePath::new(Cell::new(0, cells[0]), Connectivity::Eight);
///     let cells: Vec<Cell> = cells.iter().map(|&c| Cell::new(0, c)).collect();
///     p.push_leg(LegKind::Sweep { segment: 1 }, &cells);
///     p
/// };
/// let (a, b) = (walk(&[0, 1]), walk(&[3, 2]));
/// let (left, right) = ([true, true, false, false], [false, false, true, true]);
/// let robots = [
///     RobotWalk { path: &a, reported_length: 1.0, area: &left },
///     RobotWalk { path: &b, reported_length: 1.0, area: &right },
/// ];
/// let v = validate_team(&grid, &robots, &TeamRules::default());
/// assert!(v.is_valid(), "{}", v.summary());
/// assert_eq!((v.covered, v.makespan, v.vertex_conflicts), (4, 1.0, 0));
/// // both robots claiming cell 1: covered twice
/// let both = [true, true, true, false];
/// let robots = [robots[0], RobotWalk { path: &walk(&[3, 2, 1]), reported_length: 2.0, area: &both }];
/// let v = validate_team(&grid, &robots, &TeamRules::default());
/// assert_eq!(v.covered_twice, vec![Cell::new(0, 1)]);
/// assert!(!v.is_valid());
/// ```
pub fn validate_team(
    grid: &Grid,
    robots: &[RobotWalk<'_>],
    rules: &TeamRules<'_>,
) -> TeamValidation {
    let mut v = TeamValidation::default();
    for r in robots {
        let robot_rules = Rules {
            keepout: rules.keepout,
            region: Some(r.area),
            stay_inside: false,
            end: rules.return_home.then_some(r.path.start),
        };
        let rv = validate_with(grid, r.path, r.reported_length, &robot_rules);
        v.makespan = v.makespan.max(rv.walked_length);
        v.total_length += rv.walked_length;
        v.robots.push(rv);
    }
    // the cells to cover: reachable from some start through allowed cells
    let allowed = Rules {
        keepout: rules.keepout,
        ..Rules::default()
    };
    let mut reach = vec![false; grid.len()];
    for r in robots {
        let s = r.path.start;
        if grid.contains(s) && !reach[grid.index(s)] {
            for (i, f) in reachable_from(grid, s, &allowed).into_iter().enumerate() {
                reach[i] |= f;
            }
        }
    }
    // how many robots cover each cell
    let mut covers = vec![0u32; grid.len()];
    let mut seen = vec![usize::MAX; grid.len()];
    for (k, r) in robots.iter().enumerate() {
        for &c in &r.path.cells {
            if !grid.contains(c) {
                continue;
            }
            let i = grid.index(c);
            if seen[i] != k && r.area.get(i) == Some(&true) {
                seen[i] = k;
                covers[i] += 1;
            }
        }
    }
    for i in 0..grid.len() {
        let cell = grid.cell(i);
        if covers[i] >= 2 {
            v.covered_twice_count += 1;
            if v.covered_twice.len() < 100 {
                v.covered_twice.push(cell);
            }
        }
        if reach[i] {
            v.reachable += 1;
            if covers[i] > 0 {
                v.covered += 1;
            } else {
                v.missed_count += 1;
                if v.missed.len() < 100 {
                    v.missed.push(cell);
                }
            }
        }
    }
    let (count, first) = vertex_conflicts(grid, robots);
    v.vertex_conflicts = count;
    v.first_conflict = first;
    v
}

/// Pairs of robots on one cell at one time step (unit speed, parked at the end), and
/// the first such step and cell. Cells outside the grid are not counted.
fn vertex_conflicts(grid: &Grid, robots: &[RobotWalk<'_>]) -> (usize, Option<(usize, Cell)>) {
    let steps = robots.iter().map(|r| r.path.cells.len()).max().unwrap_or(0);
    // (step + 1) when last occupied, and by how many robots then
    let mut stamp = vec![0usize; grid.len()];
    let mut here = vec![0usize; grid.len()];
    let mut count = 0;
    let mut first = None;
    for k in 0..steps {
        for r in robots {
            let Some(&c) = r.path.cells.get(k).or(r.path.cells.last()) else {
                continue;
            };
            if !grid.contains(c) {
                continue;
            }
            let i = grid.index(c);
            if stamp[i] == k + 1 {
                count += here[i];
                here[i] += 1;
                first = first.or(Some((k, c)));
            } else {
                stamp[i] = k + 1;
                here[i] = 1;
            }
        }
    }
    (count, first)
}

/// A lower bound on the makespan of a team, and its two terms (lengths in cell units).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TeamBound {
    /// The bound: the larger of the two terms.
    pub value: f64,
    /// The cells term: the largest over connected parts holding a start of
    /// `ceil((N - D) / K)` for open walks (`ceil(N / K)` when every robot returns home
    /// and `N > D`), with `N` the part's cells to cover, `K` its robots and `D` its
    /// distinct starts.
    pub cells_term: f64,
    /// The distance term: the largest over cells to cover of the shortest legal walk
    /// from the nearest start (twice that when every robot returns home).
    pub distance_term: f64,
    /// A cell that attains the distance term.
    pub farthest: Option<Cell>,
    /// Cells to cover: free cells outside the keep-out reachable from some start.
    pub cells: usize,
}

/// A lower bound on the makespan (the longest walk) of any team of robots starting at
/// `starts` that covers every free cell reachable from them, moving by legal steps under
/// `conn` (straight steps 1, diagonal steps `sqrt(2)`, no corner cutting) outside the
/// keep-out.
///
/// Why it is a bound: in one connected part with `N` cells, `K` robots and `D` distinct
/// starts, a walk of `L` steps enters at most `L` cells besides its start, so the walks
/// together enter at most `sum L_i + D` cells and `max L_i >= (N - D) / K`, rounded up as
/// steps are whole; a step is at least 1 long. A closed walk through `n >= 2` cells takes
/// at least `n` steps, so with the return home `max L_i >= ceil(N / K)`. And the cell
/// farthest from every start is reached by some robot, whose walk is at least as long as
/// the shortest path to it from its own start (there and back with the return home).
///
/// ```
/// use boustro_grid::{Cell, Connectivity, Grid};
/// use boustro_metrics::{TeamRules, team_lower_bound};
/// let grid = Grid::from_ascii("..........").unwrap(); // a corridor of 10 cells
/// // two robots at the ends: 8 cells left to enter, 4 each; the middle is 4 away
/// let b = team_lower_bound(&grid, &[Cell::new(0, 0), Cell::new(0, 9)], Connectivity::Eight, &TeamRules::default());
/// assert_eq!((b.cells_term, b.distance_term, b.value), (4.0, 4.0, 4.0));
/// // both at one end: the other end is 8 steps away
/// let b = team_lower_bound(&grid, &[Cell::new(0, 0), Cell::new(0, 1)], Connectivity::Eight, &TeamRules::default());
/// assert_eq!((b.value, b.farthest), (8.0, Some(Cell::new(0, 9))));
/// ```
pub fn team_lower_bound(
    grid: &Grid,
    starts: &[Cell],
    conn: Connectivity,
    rules: &TeamRules<'_>,
) -> TeamBound {
    let allowed = Rules {
        keepout: rules.keepout,
        ..Rules::default()
    };
    let ok = |c: Cell| grid.contains(c) && grid.is_free(c) && allowed.allows(grid.index(c));
    // the connected parts holding a start: cells, robots and distinct starts
    let mut part = vec![u32::MAX; grid.len()];
    let mut parts: Vec<(usize, usize, usize)> = Vec::new();
    for &s in starts {
        if !ok(s) {
            continue;
        }
        let i = grid.index(s);
        if part[i] == u32::MAX {
            let reach = reachable_from(grid, s, &allowed);
            let id = parts.len() as u32;
            let mut n = 0;
            for (j, f) in reach.into_iter().enumerate() {
                if f {
                    part[j] = id;
                    n += 1;
                }
            }
            parts.push((n, 0, 0));
        }
        parts[part[i] as usize].1 += 1;
    }
    let mut distinct: Vec<Cell> = starts.iter().copied().filter(|&s| ok(s)).collect();
    distinct.sort();
    distinct.dedup();
    for s in &distinct {
        parts[part[grid.index(*s)] as usize].2 += 1;
    }
    let mut cells_term = 0u64;
    for &(n, k, d) in &parts {
        let (n, k, d) = (n as u64, k as u64, d as u64);
        let t = if rules.return_home {
            if n > d { n.div_ceil(k) } else { 0 }
        } else {
            (n - d).div_ceil(k)
        };
        cells_term = cells_term.max(t);
    }
    // multi-source Dijkstra with exact lengths
    let mut dist = vec![None::<Length>; grid.len()];
    let mut heap = BinaryHeap::new();
    for &s in &distinct {
        dist[grid.index(s)] = Some(Length::ZERO);
        heap.push(Reverse((Length::ZERO, grid.index(s))));
    }
    let mut farthest: Option<(Length, usize)> = None;
    while let Some(Reverse((d, i))) = heap.pop() {
        if dist[i] != Some(d) {
            continue;
        }
        if farthest.is_none_or(|(fd, _)| d > fd) {
            farthest = Some((d, i));
        }
        for (n, step) in grid.neighbours(grid.cell(i), conn) {
            let j = grid.index(n);
            if !allowed.allows(j) {
                continue;
            }
            let nd = d + step;
            if dist[j].is_none_or(|old| nd < old) {
                dist[j] = Some(nd);
                heap.push(Reverse((nd, j)));
            }
        }
    }
    let far = farthest.map_or(0.0, |(d, _)| d.to_f64());
    let distance_term = if rules.return_home { 2.0 * far } else { far };
    let cells_term = cells_term as f64;
    TeamBound {
        value: cells_term.max(distance_term),
        cells_term,
        distance_term,
        farthest: farthest.map(|(_, i)| grid.cell(i)),
        cells: parts.iter().map(|p| p.0).sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use boustro_grid::path::LegKind;

    fn walk(cells: &[(u32, u32)]) -> CoveragePath {
        let cells: Vec<Cell> = cells.iter().map(|&(r, c)| Cell::new(r, c)).collect();
        let mut p = CoveragePath::new(cells[0], Connectivity::Eight);
        p.push_leg(LegKind::Sweep { segment: 1 }, &cells);
        p
    }

    fn len(p: &CoveragePath) -> f64 {
        p.cells.windows(2).map(|w| w[0].euclidean(w[1])).sum()
    }

    #[test]
    fn transit_across_another_area_is_allowed_and_conflicts_are_counted() {
        // two rows; robot 0 covers the top row, robot 1 the bottom row but starts on
        // the top row (crossing robot 0's area in transit)
        let g = Grid::from_ascii("...\n...").unwrap();
        let top = [true, true, true, false, false, false];
        let bottom = [false, false, false, true, true, true];
        let a = walk(&[(0, 0), (0, 1), (0, 2)]);
        let b = walk(&[(0, 1), (1, 1), (1, 0), (1, 1), (1, 2)]);
        // robot 1 starts in robot 0's area: its start cell is not its to cover
        let robots = [
            RobotWalk {
                path: &a,
                reported_length: len(&a),
                area: &top,
            },
            RobotWalk {
                path: &b,
                reported_length: len(&b),
                area: &bottom,
            },
        ];
        let v = validate_team(&g, &robots, &TeamRules::default());
        assert!(v.is_valid(), "{}", v.summary());
        assert_eq!((v.reachable, v.covered), (6, 6));
        // never on one cell at one step (robot 0 parks at (0, 2), where robot 1 never goes)
        assert_eq!(v.vertex_conflicts, 0);
        assert!(
            v.summary().contains("no vertex conflicts"),
            "{}",
            v.summary()
        );
        // a robot that parks where the other passes later: one conflict per step there
        let c = walk(&[(0, 2), (0, 1)]);
        let d = walk(&[(1, 2), (1, 1), (0, 1), (0, 0), (1, 0)]);
        let robots = [
            RobotWalk {
                path: &c,
                reported_length: 1.0,
                area: &[false, true, true, false, false, false],
            },
            RobotWalk {
                path: &d,
                reported_length: len(&d),
                area: &[true, false, false, true, true, true],
            },
        ];
        let v = validate_team(&g, &robots, &TeamRules::default());
        assert!(v.is_valid(), "{}", v.summary());
        assert_eq!(v.vertex_conflicts, 1);
        assert_eq!(v.first_conflict, Some((2, Cell::new(0, 1))));
    }

    #[test]
    fn missed_and_double_cover_and_bad_walks_are_caught() {
        let g = Grid::from_ascii("....\n#..#").unwrap();
        let all = [true, true, true, true, false, true, true, false];
        let a = walk(&[(0, 0), (0, 1), (0, 2), (0, 3)]);
        let one = [RobotWalk {
            path: &a,
            reported_length: 3.0,
            area: &all,
        }];
        let v = validate_team(&g, &one, &TeamRules::default());
        // the bottom cells are in the area and never visited: the robot's walk misses
        // them, and so does the team
        assert_eq!(v.missed_count, 2);
        assert!(!v.robots[0].is_valid());
        assert!(v.summary().contains("robot 0"), "{}", v.summary());
        assert!(
            v.summary().contains("covered by no robot"),
            "{}",
            v.summary()
        );
        // a keep-out cell entered
        let keep = [false, false, false, true, false, false, false, false];
        let v = validate_team(
            &g,
            &one,
            &TeamRules {
                keepout: Some(&keep),
                return_home: false,
            },
        );
        assert_eq!(v.robots[0].forbidden_entries.len(), 1);
        // the return home is required of every robot
        let v = validate_team(
            &g,
            &one,
            &TeamRules {
                keepout: None,
                return_home: true,
            },
        );
        assert!(v.robots[0].wrong_end);
    }

    #[test]
    fn the_bound_counts_each_part_and_the_return_home() {
        // two parts: 6 cells with two robots, 3 cells with one
        let g = Grid::from_ascii("......#...").unwrap();
        let starts = [Cell::new(0, 0), Cell::new(0, 5), Cell::new(0, 7)];
        let b = team_lower_bound(&g, &starts, Connectivity::Eight, &TeamRules::default());
        // left part: ceil((6 - 2) / 2) = 2; right part: ceil((3 - 1) / 1) = 2
        assert_eq!(b.cells_term, 2.0);
        // cell (0, 9) is 2 from (0, 7); (0, 2) and (0, 3) are 2 and 2 from the left starts
        assert_eq!(b.distance_term, 2.0);
        assert_eq!(b.cells, 9);
        let home = TeamRules {
            keepout: None,
            return_home: true,
        };
        let b = team_lower_bound(&g, &starts, Connectivity::Eight, &home);
        // closed walks: ceil(6 / 2) = 3, ceil(3 / 1) = 3; distance 2 x 2
        assert_eq!((b.cells_term, b.distance_term, b.value), (3.0, 4.0, 4.0));
        // diagonals count sqrt(2), and the keep-out is not crossed
        let open = Grid::from_ascii("...\n...\n...").unwrap();
        let b = team_lower_bound(
            &open,
            &[Cell::new(0, 0)],
            Connectivity::Eight,
            &TeamRules::default(),
        );
        assert!((b.distance_term - 2.0 * 2f64.sqrt()).abs() < 1e-12);
        let keep = [false, true, false, false, true, false, false, false, false];
        let b = team_lower_bound(
            &open,
            &[Cell::new(0, 0)],
            Connectivity::Four,
            &TeamRules {
                keepout: Some(&keep),
                return_home: false,
            },
        );
        // around the kept-out column: (0,2) is 6 steps away
        assert_eq!((b.distance_term, b.farthest), (6.0, Some(Cell::new(0, 2))));
        assert_eq!(b.cells, 7);
    }
}
