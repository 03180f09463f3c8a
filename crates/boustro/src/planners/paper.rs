//! The paper's planner (Sections 2.1-2.5), step by step.

use super::common::Prepared;
use crate::plan::{Plan, PlanError, PlanOptions, Planner};
use crate::walk::TransitionPolicy;
use boustro_grid::{Cell, Grid};
use boustro_sequence::greedy;
use std::time::Instant;

/// The paper's method.
///
/// - Step 1: the grid is the binary map `M` (Eq. 1).
/// - Step 2: rows are decomposed into segments (Eq. 2).
/// - Steps 3-4: the greedy on the Euclidean cost matrix picks order and directions
///   (Eq. 3-6): nearest entry to the start first, then repeatedly the nearest entry to
///   the current exit; ties to the lowest id, then normal.
/// - Step 5: transitions are one step if adjacent, the straight line if free ("direct"),
///   else A* with the Euclidean heuristic (Eq. 7-8).
/// - Step 6: each segment is swept from its entry to its exit.
/// - Step 7: optionally back to the start.
///
/// Only segments reachable from the start are ordered; the others are listed in
/// [`Plan::unreachable_segments`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Paper;

impl Planner for Paper {
    fn name(&self) -> &'static str {
        "paper"
    }

    fn description(&self) -> &'static str {
        "the paper's method: row segments, greedy nearest-entry order, direct or A* transitions"
    }

    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
        let prep = Prepared::new(grid, start)?;
        let t = Instant::now();
        let order = greedy(&prep.segments, start, |s| prep.reaches(grid, s));
        let sequence_time = t.elapsed();
        prep.finish(
            grid,
            self.name(),
            order,
            sequence_time,
            TransitionPolicy::Paper,
            opts,
        )
    }
}
