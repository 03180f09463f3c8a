//! The `best` planner: complete, legal coverage walks close to the lower bound, with
//! few turns.
//!
//! Several candidate walks are built and one is kept:
//! - on maps whose legal-step graph is a tree (1-wide corridors), the exact
//!   depth-first walk that enters the deepest branch last ([`tree`]); nothing else is
//!   needed there, it is optimal;
//! - greedy cover walks ([`greedy`]: step to the unvisited neighbour with the fewest
//!   unvisited onward neighbours, avoiding local cuts of the unvisited region, then
//!   straight ahead; when stuck, the geodesically nearest unvisited cell) under three
//!   rule variants;
//! - whole-segment sweeps with geodesic (Dijkstra) transitions ([`sweep`]) along rows
//!   and along columns (on the transposed map), raw and improved;
//! - every greedy and sweep walk is improved by Or-opt on its order of first entries
//!   ([`oropt`]), then re-walked with shortest transitions;
//! - the paper's own plan, as a floor.
//!
//! Choice: only walks no longer than the paper's are eligible. With `turn_weight` 0 the
//! shortest eligible walk with fewer turns than the paper's is returned (the shortest
//! eligible walk if none has fewer); with `turn_weight` W > 0 the eligible walk with the
//! least `length + W * turns`.
//!
//! Everything is deterministic: fixed tie-breaking, no hashing, no randomness.

mod board;
mod greedy;
mod oropt;
mod sweep;
mod tree;

use crate::plan::{Plan, PlanError, PlanOptions, Planner, StageTimings, check_start};
use board::{Board, Search};
use boustro_decompose::{Segments, decompose};
use boustro_grid::components::reachable;
use boustro_grid::path::{CoveragePath, LegKind, TransitionKind};
use boustro_grid::{Cell, Grid};
use boustro_sequence::{Direction, Order, Visit};
use std::time::Instant;

/// The best planner of the project (see the module documentation).
#[derive(Clone, Copy, Debug, Default)]
pub struct Best;

impl Planner for Best {
    fn name(&self) -> &'static str {
        "best"
    }

    fn description(&self) -> &'static str {
        "best of several legal walks (exact tree walk, greedy cover walks, geodesic row/column sweeps, Or-opt), never longer than paper; honours turn_weight"
    }

    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
        check_start(grid, start)?;
        let t0 = Instant::now();
        let reach = reachable(grid, start);
        let segments = decompose(grid);
        let board = Board::new(grid, &reach, opts.connectivity);
        let decompose_time = t0.elapsed();

        let t1 = Instant::now();
        let mut candidates = candidates(grid, &board, start, opts);
        // the paper's plan, as a floor
        let paper = super::Paper.plan(grid, start, opts)?;
        let paper_len = cost(&paper.path.cells, 0.0);
        let paper_turns = boustro_metrics::turns(&paper.path.cells).0;
        candidates.push(paper.path.cells);
        let cells = choose(candidates, paper_len, paper_turns, opts.turn_weight);
        let sequence_time = t1.elapsed();

        let t2 = Instant::now();
        let path = to_path(grid, &segments, start, &cells, opts);
        let order = order_of(&path);
        let transitions = t2.elapsed();

        let unreachable = grid
            .free_cells()
            .filter(|&c| !reach[grid.index(c)])
            .collect();
        let unreachable_segments = segments
            .iter()
            .filter(|s| !reach[grid.index(s.first())])
            .map(|s| s.id)
            .collect();
        Ok(Plan {
            planner: self.name().to_string(),
            path,
            segments,
            order,
            unreachable,
            unreachable_segments,
            timings: StageTimings {
                decompose: decompose_time,
                sequence: sequence_time,
                transitions,
            },
        })
    }
}

/// Every candidate walk (as cells, with the return home if asked).
fn candidates(grid: &Grid, board: &Board, start: Cell, opts: &PlanOptions) -> Vec<Vec<Cell>> {
    let s = board.pos(start);
    let mut search = Search::new(board.free.len());
    let mut walks: Vec<Vec<Cell>> = Vec::new();
    let mut push = |b: &Board, w: Vec<usize>, search: &mut Search, flip: bool| {
        let mut w = w;
        if opts.return_home {
            let (end, home) = (*w.last().unwrap_or(&s), w[0]);
            if let Some(back) = search.route(b, end, home) {
                w.extend_from_slice(&back[1..]);
            }
        }
        walks.push(
            w.iter()
                .map(|&p| {
                    let c = b.cell(p);
                    if flip { Cell::new(c.col, c.row) } else { c }
                })
                .collect(),
        );
    };
    if let Some(w) = tree::walk(board, s) {
        push(board, w, &mut search, false);
        return walks;
    }
    // on large maps fewer variants (a time budget, the same for every map of the size)
    let large = board.count > LARGE;
    let variants = if large { 1 } else { 3 };
    for knobs in [
        greedy::Knobs {
            avoid_split: true,
            straight_first: false,
        },
        greedy::Knobs {
            avoid_split: false,
            straight_first: false,
        },
        greedy::Knobs {
            avoid_split: true,
            straight_first: true,
        },
    ]
    .into_iter()
    .take(variants)
    {
        let w = greedy::walk(board, s, knobs, &mut search);
        let w = improved(board, &w, &mut search);
        push(board, w, &mut search, false);
    }
    // segment sweeps along rows and along columns
    let t_grid = grid.transposed();
    let t_reach = reachable(&t_grid, Cell::new(start.col, start.row));
    let t_board = Board::new(&t_grid, &t_reach, opts.connectivity);
    let mut t_search = Search::new(t_board.free.len());
    for (b, flip) in [(board, false), (&t_board, true)]
        .into_iter()
        .take(if large { 1 } else { 2 })
    {
        let search = if flip { &mut t_search } else { &mut search };
        let st = b.pos(if flip {
            Cell::new(start.col, start.row)
        } else {
            start
        });
        let w = sweep::walk(b, st, search);
        let better = improved(b, &w, search);
        push(b, w, search, flip);
        push(b, better, search, flip);
    }
    walks
}

/// Reachable cells above which only one greedy variant and one sweep axis are tried.
const LARGE: usize = 200_000;

/// A walk improved by Or-opt on its order of first entries.
fn improved(board: &Board, walk: &[usize], search: &mut Search) -> Vec<usize> {
    let mut seq = first_visits(board, walk);
    oropt::improve(board, walk, &mut seq, 3, search);
    expand(board, &seq, search)
}

/// Pick the walk to return. Only walks no longer than the paper's are eligible (the
/// paper's own walk is among the candidates). With `turn_weight` 0, the shortest walk
/// with fewer turns than the paper's if there is one, else the shortest; otherwise the
/// least `length + turn_weight * turns`. Ties go to the earlier candidate.
fn choose(
    candidates: Vec<Vec<Cell>>,
    paper_len: f64,
    paper_turns: usize,
    turn_weight: f64,
) -> Vec<Cell> {
    let mut scored: Vec<(f64, usize, Vec<Cell>)> = candidates
        .into_iter()
        .map(|c| (cost(&c, 0.0), boustro_metrics::turns(&c).0, c))
        .filter(|(len, _, _)| *len <= paper_len + 1e-9)
        .collect();
    let key = |&(len, turns, _): &(f64, usize, Vec<Cell>)| -> (bool, f64) {
        if turn_weight == 0.0 {
            (turns >= paper_turns, len)
        } else {
            (false, len + turn_weight * turns as f64)
        }
    };
    let mut best = 0;
    for k in 1..scored.len() {
        if key(&scored[k]).partial_cmp(&key(&scored[best])) == Some(std::cmp::Ordering::Less) {
            best = k;
        }
    }
    scored.swap_remove(best).2
}

/// The positions of a walk in the order it first enters them.
fn first_visits(board: &Board, walk: &[usize]) -> Vec<usize> {
    let mut seen = vec![false; board.free.len()];
    walk.iter()
        .copied()
        .filter(|&p| !std::mem::replace(&mut seen[p], true))
        .collect()
}

/// The walk through a visiting order: consecutive cells joined by shortest walks.
fn expand(board: &Board, seq: &[usize], search: &mut Search) -> Vec<usize> {
    let mut walk = Vec::with_capacity(seq.len() * 5 / 4 + 8);
    if let Some(&f) = seq.first() {
        walk.push(f);
    }
    for w in seq.windows(2) {
        let (a, b) = (w[0], w[1]);
        if board
            .dir_between(a, b)
            .is_some_and(|d| d < board.ndirs && board.can(a, d))
        {
            walk.push(b);
        } else if let Some((_, r)) = search.astar(board, a, b, usize::MAX, true) {
            walk.extend_from_slice(&r[1..]);
        }
    }
    walk
}

/// `length + turn_weight * turns` of a walk.
fn cost(cells: &[Cell], turn_weight: f64) -> f64 {
    let len: f64 = cells.windows(2).map(|w| w[0].euclidean(w[1])).sum();
    if turn_weight == 0.0 {
        return len;
    }
    len + turn_weight * boustro_metrics::turns(cells).0 as f64
}

/// The walk as a [`CoveragePath`]: each maximal run of steps into new cells is a sweep
/// leg (labelled with the row segment of its first new cell), each maximal run of steps
/// over covered cells a transition leg (a shortest walk).
fn to_path(
    grid: &Grid,
    segments: &Segments,
    start: Cell,
    cells: &[Cell],
    opts: &PlanOptions,
) -> CoveragePath {
    let mut path = CoveragePath::new(start, opts.connectivity);
    let mut seen = vec![false; grid.len()];
    seen[grid.index(start)] = true;
    // new_step[k]: the step into cells[k] enters a new cell (k >= 1)
    let new_step: Vec<bool> = cells
        .iter()
        .map(|&c| !std::mem::replace(&mut seen[grid.index(c)], true))
        .collect();
    let n = cells.len();
    if n <= 1 {
        let id = segments.at(start).map_or(0, |s| s.id);
        path.push_leg(LegKind::Sweep { segment: id }, &[start]);
        return path;
    }
    let mut i = 0;
    while i + 1 < n {
        let kind = new_step[i + 1];
        let mut j = i + 1;
        while j + 1 < n && new_step[j + 1] == kind {
            j += 1;
        }
        let leg = if kind {
            LegKind::Sweep {
                segment: segments.at(cells[i + 1]).map_or(0, |s| s.id),
            }
        } else {
            LegKind::Transition {
                kind: TransitionKind::Shortest,
            }
        };
        path.push_leg(leg, &cells[i..=j]);
        i = j;
    }
    path
}

/// The visiting order of a path: one visit per sweep leg, with the row segment the
/// leg is labelled with, normal when the leg ends no further left than it starts.
fn order_of(path: &CoveragePath) -> Order {
    let visits = path
        .legs
        .iter()
        .filter_map(|leg| match leg.kind {
            LegKind::Sweep { segment } => {
                let cells = path.leg_cells(leg);
                let (a, b) = (cells[0], cells[cells.len() - 1]);
                Some(Visit {
                    segment,
                    direction: if b.col >= a.col {
                        Direction::Normal
                    } else {
                        Direction::Reverse
                    },
                })
            }
            LegKind::Transition { .. } => None,
        })
        .collect();
    Order { visits }
}
