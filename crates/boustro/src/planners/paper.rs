//! The paper's planner (Sections 2.1-2.5), step by step.

use super::common::Prepared;
use crate::plan::{Plan, PlanError, PlanOptions, Planner};
use crate::walk::TransitionPolicy;
use boustro_grid::{Cell, Grid};
use boustro_sequence::greedy;
use std::time::Instant;

/// The paper's method.
///
/// 1. The grid is the binary map `M` (Step 1).
/// 2. Rows are decomposed into segments (Step 2, Eq. 2).
/// 3-4. The greedy on the Euclidean cost matrix picks order and directions (Steps 3-4,
///    Eq. 3-6): nearest entry to the start first, then repeatedly the nearest entry to the
///    current exit; ties to the lowest id, then normal.
/// 5. Transitions: one step if adjacent, the straight line if free ("direct"), else A*
///    with the Euclidean heuristic (Step 5, Eq. 7-8).
/// 6. Each segment is swept from its entry to its exit (Step 6).
/// 7. Optionally back to the start (Step 7).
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
            start,
            self.name(),
            order,
            sequence_time,
            TransitionPolicy::Paper,
            opts,
        )
    }
}
