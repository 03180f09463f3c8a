//! What every segment-based planner does before and after choosing its order.

use crate::plan::{Plan, PlanError, PlanOptions, StageTimings, check_start};
use crate::walk::{TransitionPolicy, build_walk};
use boustro_decompose::{Segment, Segments, decompose};
use boustro_grid::components::reachable;
use boustro_grid::{Cell, Grid};
use boustro_sequence::Order;
use std::time::Instant;

/// The map prepared for ordering: segments and which of them the start reaches.
pub(crate) struct Prepared {
    pub start: Cell,
    pub segments: Segments,
    pub reachable: Vec<bool>,
    pub decompose_time: std::time::Duration,
}

impl Prepared {
    pub fn new(grid: &Grid, start: Cell) -> Result<Prepared, PlanError> {
        check_start(grid, start)?;
        let started = Instant::now();
        let reachable = reachable(grid, start);
        let segments = decompose(grid);
        Ok(Prepared {
            start,
            segments,
            reachable,
            decompose_time: started.elapsed(),
        })
    }

    /// True if the start reaches this segment (a segment lies in one component).
    pub fn reaches(&self, grid: &Grid, seg: &Segment) -> bool {
        self.reachable[grid.index(seg.first())]
    }

    /// Finish a plan: build the walk for `order` and list what is unreachable.
    pub fn finish(
        self,
        grid: &Grid,
        name: &str,
        order: Order,
        sequence_time: std::time::Duration,
        policy: TransitionPolicy,
        opts: &PlanOptions,
    ) -> Result<Plan, PlanError> {
        let start = self.start;
        let t = Instant::now();
        let path = build_walk(
            grid,
            &self.segments,
            start,
            &order,
            policy,
            opts.connectivity,
            opts.heuristic,
            opts.return_home,
        )?;
        let transitions = t.elapsed();
        let unreachable = grid
            .free_cells()
            .filter(|&c| !self.reachable[grid.index(c)])
            .collect();
        let unreachable_segments = self
            .segments
            .iter()
            .filter(|s| !self.reaches(grid, s))
            .map(|s| s.id)
            .collect();
        Ok(Plan {
            planner: name.to_string(),
            path,
            segments: self.segments,
            order,
            unreachable,
            unreachable_segments,
            timings: StageTimings {
                decompose: self.decompose_time,
                sequence: sequence_time,
                transitions,
            },
        })
    }
}
