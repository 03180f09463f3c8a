//! The `best` planner: complete, legal coverage walks close to the lower bound, with
//! few turns.
//!
//! A cover walk is fixed by the order in which it first enters the cells (between two
//! first entries it walks a shortest path), so planning is an open travelling-salesman
//! problem over cells under the geodesic metric. The planner:
//! - on maps whose legal-step graph is a tree (1-wide corridors) returns the exact
//!   depth-first walk that enters the deepest branch last ([`tree`]), which is optimal;
//! - otherwise builds several walks: greedy cover walks ([`greedy`]: the unvisited
//!   neighbour with the fewest unvisited onward neighbours, avoiding local cuts of the
//!   unvisited region; when stuck, the geodesically nearest unvisited cell) and
//!   whole-segment sweeps with geodesic transitions ([`sweep`]) along rows and, on the
//!   transposed map, along columns;
//! - improves their first-visit orders by 2-opt and Or-opt with neighbour lists and exact
//!   distances, then by iterated local search from a fixed seed ([`tsp`]), under
//!   `length + c * turns` for three turn costs `c` (a tie-break, half a step and about
//!   two steps), giving walks from shortest to fewest turns;
//! - keeps the paper's own plan as a floor: nothing longer than it is returned.
//!
//! Choice: with `turn_weight` 0, the shortest eligible walk with fewer turns than the
//! paper's if it is at most 5 % longer than the shortest eligible walk, else the
//! shortest eligible walk; with `turn_weight` W > 0, the
//! eligible walk with the least `length + W * turns`. The candidates do not depend on W,
//! so a larger W never returns more turns.
//!
//! Everything is deterministic: fixed tie-breaking, a fixed seed, hashing only for
//! look-ups (never iterated).

mod board;
mod greedy;
mod sweep;
mod tree;
mod tsp;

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
///
/// Constructions (greedy cover walks, row sweeps, and column sweeps on the transposed
/// map) are each improved by a local descent on their first-visit order; the best of
/// them under `length + turn * turns` then gets iterated local search. This runs once
/// per turn cost (about 0, 0.5 and 2 length units per turn); [`choose`] decides between
/// the results with the user's `turn_weight`.
fn candidates(grid: &Grid, board: &Board, start: Cell, opts: &PlanOptions) -> Vec<Vec<Cell>> {
    let s = board.pos(start);
    let mut search = Search::new(board.free.len());
    let mut walks: Vec<Vec<Cell>> = Vec::new();
    if let Some(w) = tree::walk(board, s) {
        walks.push(finish(board, w, s, opts, &mut search, false));
        return walks;
    }
    // on large maps fewer variants (a budget by size, the same for every map of the size)
    let large = board.count > LARGE;
    let knobs = [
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
    ];
    let mut rows: Vec<Vec<usize>> = knobs
        .iter()
        .take(if large { 1 } else { 3 })
        .map(|&k| greedy::walk(board, s, k, &mut search))
        .collect();
    rows.push(sweep::walk(board, s, &mut search));
    let t_grid = grid.transposed();
    let t_start = Cell::new(start.col, start.row);
    let t_reach = reachable(&t_grid, t_start);
    let t_board = Board::new(&t_grid, &t_reach, opts.connectivity);
    let mut t_search = Search::new(t_board.free.len());
    let cols: Vec<Vec<usize>> = if large {
        Vec::new()
    } else {
        vec![sweep::walk(&t_board, t_board.pos(t_start), &mut t_search)]
    };

    // (turn cost, start moves at turns too, kicks per cell, descend every construction)
    // The same candidates whatever `turn_weight` is, so that a larger weight can only
    // pick a walk with as few turns or fewer: length first (a turn is a tie-break worth
    // 1/29 of a step), a low-turn variant, and a very low-turn one.
    let variants: [(u32, bool, f64, bool); 3] = [
        (1, false, 0.3, true),
        (DEFAULT_TURN, true, 0.25, false),
        (4 * DEFAULT_TURN, true, 0.1, false),
    ];
    let radius = if large {
        2 * board::STRAIGHT
    } else {
        3 * board::STRAIGHT
    };
    let base = tsp::Params {
        radius,
        ..tsp::Params::default()
    };
    let mut m_rows = tsp::Metric::new(board, &base);
    let mut m_cols = if cols.is_empty() {
        None
    } else {
        Some(tsp::Metric::new(&t_board, &base))
    };
    // budget by size, the same for every map of the size: medium maps get two variants,
    // a twentieth of the kicks and a descent of the best construction only, large maps
    // only the length variant without kicks
    let medium = board.count > MEDIUM;
    let variants = if large {
        &variants[..1]
    } else if medium {
        &variants[..2]
    } else {
        &variants[..]
    };
    for &(turn, turn_links, per_cell, descend_all) in variants {
        let (per_cell, descend_all) = if large {
            (0.0, false)
        } else if medium {
            (per_cell / 20.0, false)
        } else {
            (per_cell, descend_all)
        };
        let params = tsp::Params {
            turn,
            turn_links,
            ..base
        };
        // (objective, transposed, order)
        let mut pool: Vec<(i64, bool, Vec<u32>)> = Vec::new();

        for (flip, walks_of) in [(false, &rows), (true, &cols)] {
            let m = if flip {
                match m_cols.as_mut() {
                    Some(m) => m,
                    None => continue,
                }
            } else {
                &mut m_rows
            };
            let b = if flip { &t_board } else { board };
            for w in walks_of.iter() {
                let mut ids: Vec<u32> = first_visits(b, w).iter().map(|&p| m.id_of(p)).collect();
                if descend_all {
                    tsp::improve(m, &mut ids, false, &params, 0);
                }
                pool.push((tsp::objective(m, &ids, turn), flip, ids));
            }
        }
        // the best by objective (ties to the earlier construction)
        let Some(k) = (0..pool.len()).min_by_key(|&k| (pool[k].0, k)) else {
            continue;
        };
        let (_, flip, mut ids) = pool.swap_remove(k);
        let (b, m, search) = if flip {
            match m_cols.as_mut() {
                Some(m) => (&t_board, m, &mut t_search),
                None => continue,
            }
        } else {
            (board, &mut m_rows, &mut search)
        };
        let kicks = kicks_for(b.count, per_cell);
        tsp::improve(m, &mut ids, false, &params, kicks);
        let seq: Vec<usize> = ids.iter().map(|&i| m.pos_of(i)).collect();
        let w = expand(b, &seq, search);
        walks.push(finish(
            b,
            w,
            b.pos(if flip { t_start } else { start }),
            opts,
            search,
            flip,
        ));
    }
    // the constructions themselves, unimproved, as low-turn fallbacks
    for w in rows.iter().skip(rows.len() - 1) {
        walks.push(finish(board, w.clone(), s, opts, &mut search, false));
    }
    for w in &cols {
        walks.push(finish(
            &t_board,
            w.clone(),
            t_board.pos(t_start),
            opts,
            &mut t_search,
            true,
        ));
    }
    walks
}

/// Turn cost (in step-cost units, 29 per straight step) of the low-turn variant.
const DEFAULT_TURN: u32 = 15;

/// Rounds of iterated local search for a map of `count` reachable cells.
fn kicks_for(count: usize, per_cell: f64) -> usize {
    if let Some(k) = std::env::var("BEST_KICKS")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        return k;
    }
    ((count as f64 * per_cell) as usize).min(50_000)
}

/// A walk as cells (transposed back if `flip`), with the return home if asked.
fn finish(
    b: &Board,
    mut w: Vec<usize>,
    home: usize,
    opts: &PlanOptions,
    search: &mut Search,
    flip: bool,
) -> Vec<Cell> {
    if opts.return_home {
        let end = *w.last().unwrap_or(&home);
        if let Some(back) = search.route(b, end, home) {
            w.extend_from_slice(&back[1..]);
        }
    }
    w.iter()
        .map(|&p| {
            let c = b.cell(p);
            if flip { Cell::new(c.col, c.row) } else { c }
        })
        .collect()
}

/// Reachable cells above which only one greedy variant and one sweep axis are tried.
const LARGE: usize = 200_000;

/// With `turn_weight` 0, how much longer than the shortest candidate (relatively) a
/// walk with fewer turns than the paper's may be and still be preferred.
const TURN_SLACK: f64 = 0.05;

/// Reachable cells above which the search is cut down (see `candidates`).
const MEDIUM: usize = 20_000;

/// Pick the walk to return. Only walks no longer than the paper's are eligible (the
/// paper's own walk is among the candidates). With `turn_weight` 0, the shortest walk
/// with fewer turns than the paper's if it is at most [`TURN_SLACK`] longer than the
/// shortest, else the shortest; otherwise the least `length + turn_weight * turns`.
/// Ties go to the earlier candidate.
fn choose(
    candidates: Vec<Vec<Cell>>,
    paper_len: f64,
    paper_turns: usize,
    turn_weight: f64,
) -> Vec<Cell> {
    let mut scored: Vec<(f64, usize, Vec<Cell>)> = candidates
        .into_iter()
        .map(|c| (cost(&c, 0.0), boustro_metrics::turns(&c).0, c))
        .inspect(|(l, t, c)| {
            if std::env::var_os("BEST_DEBUG").is_some() {
                let n = {
                    let mut v = c.clone();
                    v.sort();
                    v.dedup();
                    v.len()
                };
                eprintln!("  candidate len/LB {:.4} turns {t}", l / (n as f64 - 1.0));
            }
        })
        .filter(|(len, _, _)| *len <= paper_len + 1e-9)
        .collect();
    let shortest = scored.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
    let key = |&(len, turns, _): &(f64, usize, Vec<Cell>)| -> (bool, f64) {
        if turn_weight == 0.0 {
            // fewer turns than the paper's, for at most TURN_SLACK more length
            let trade = turns < paper_turns && len <= shortest * (1.0 + TURN_SLACK) + 1e-9;
            (!trade, len)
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
