//! The `best` planner: the coverage-tour engine of [`boustro_tour`] with the paper's plan
//! as its floor and reference.
//!
//! The engine builds and improves several cover walks (see its crate documentation);
//! this adapter adds the paper's walk to the candidates, so nothing longer than it is
//! returned and, with `turn_weight` 0, a walk with fewer turns than it is preferred when
//! at most 5 % longer than the shortest, and turns the chosen walk into a [`Plan`].

use crate::plan::{Plan, PlanError, PlanOptions, Planner, StageTimings, check_start};
use boustro_decompose::Segments;
use boustro_grid::components::reachable;
use boustro_grid::path::{CoveragePath, LegKind, TransitionKind};
use boustro_grid::{Cell, Grid};
use boustro_sequence::Order;
use boustro_tour::{Coverage, Reference, TourOptions, candidates_within, choose, score};
use std::time::Instant;

/// The best planner of the project (see the module documentation).
#[derive(Clone, Copy, Debug, Default)]
pub struct Best;

impl Planner for Best {
    fn name(&self) -> &'static str {
        "best"
    }

    fn description(&self) -> &'static str {
        "best of several legal walks (exact tree walk, greedy cover walks, geodesic row/column sweeps, 2-opt, Or-opt, iterated local search), never longer than paper; honours turn_weight, effort and max_seconds"
    }

    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
        self.plan_in(grid, start, None, None, opts)
    }

    /// One tour search over the cells to cover, crossing the others in transit.
    fn plan_targets(
        &self,
        grid: &Grid,
        start: Cell,
        targets: &[bool],
        hint: Option<&[Cell]>,
        opts: &PlanOptions,
    ) -> Result<Plan, PlanError> {
        if targets.len() != grid.len() {
            return Err(PlanError::MaskSize {
                what: "targets",
                len: targets.len(),
                cells: grid.len(),
            });
        }
        self.plan_in(grid, start, Some(targets), hint, opts)
    }
}

impl Best {
    fn plan_in(
        &self,
        grid: &Grid,
        start: Cell,
        targets: Option<&[bool]>,
        hint: Option<&[Cell]>,
        opts: &PlanOptions,
    ) -> Result<Plan, PlanError> {
        check_start(grid, start)?;
        let deadline = opts.deadline(Instant::now())?;
        // the paper's plan first: the floor, and its segments and unreachable cells are
        // ours too
        let t0 = Instant::now();
        let paper = match targets {
            None => super::Paper.plan(grid, start, opts)?,
            Some(t) => super::Paper.plan_targets(grid, start, t, None, opts)?,
        };
        let Plan {
            path: paper_path,
            segments,
            unreachable,
            unreachable_segments,
            ..
        } = paper;
        let paper_time = t0.elapsed();
        let reach: Vec<bool> = if targets.is_some() {
            reachable(grid, start)
        } else {
            let mut reach: Vec<bool> = (0..grid.len()).map(|i| grid.is_free_index(i)).collect();
            for &c in &unreachable {
                reach[grid.index(c)] = false;
            }
            reach
        };
        let decompose_time = t0.elapsed() - paper_time;

        let t1 = Instant::now();
        let reference = reference_of(&paper_path.cells);
        let tour = tour_options(opts, deadline);
        let cover = Coverage {
            reach: &reach,
            targets,
            hint,
        };
        let (mut walks, time_limit_reached) =
            candidates_within(grid, &cover, start, &tour, Some(reference));
        // choose reads only the length and turns; the paper's walk itself joins the
        // candidates (moved, so the reference no longer borrows it)
        let reference = Reference {
            walk: &[],
            ..reference
        };
        walks.push(paper_path.cells);
        let cells = choose(walks, Some(reference), opts.turn_weight);
        let sequence_time = t1.elapsed() + paper_time;

        let t2 = Instant::now();
        let path = to_path(grid, &segments, start, &cells, opts, targets);
        // no sweep order: the walk is a sequence of cover runs and shortest-path
        // transitions, which its legs record
        let order = Order::default();
        let transitions = t2.elapsed();

        Ok(Plan {
            options: opts.clone(),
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
                time_limit_reached,
            },
            zones: Default::default(),
        })
    }
}

/// The engine's options from the plan's, with the instant its search stops.
fn tour_options(opts: &PlanOptions, deadline: Option<Instant>) -> TourOptions {
    TourOptions {
        connectivity: opts.connectivity,
        return_home: opts.return_home,
        effort: opts.effort,
        turn_weight: opts.turn_weight,
        end: opts.end,
        deadline,
    }
}

/// The paper's walk as the engine's reference.
fn reference_of(cells: &[Cell]) -> Reference<'_> {
    let (length, turns) = score(cells);
    Reference {
        length,
        turns,
        walk: cells,
    }
}

/// The walk as a [`CoveragePath`]: each maximal run of steps into new cells to cover is
/// a sweep leg (labelled with the row segment of its first new cell), each maximal run
/// of other steps a transition leg (a shortest walk).
fn to_path(
    grid: &Grid,
    segments: &Segments,
    start: Cell,
    cells: &[Cell],
    opts: &PlanOptions,
    targets: Option<&[bool]>,
) -> CoveragePath {
    let mut path = CoveragePath::new(start, opts.connectivity);
    let mut seen = vec![false; grid.len()];
    seen[grid.index(start)] = true;
    // new_step[k]: the step into cells[k] enters a new cell to cover (k >= 1)
    let new_step: Vec<bool> = cells
        .iter()
        .map(|&c| {
            let i = grid.index(c);
            !std::mem::replace(&mut seen[i], true) && targets.is_none_or(|t| t[i])
        })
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
