//! What every segment-based planner does before and after choosing its order.

use crate::plan::{Plan, PlanError, PlanOptions, StageTimings, check_start};
use crate::walk::{TransitionPolicy, build_walk};
use boustro_decompose::{Segment, Segments, decompose};
use boustro_grid::{Cell, Grid};
use boustro_sequence::Order;
use std::time::Instant;

/// The map prepared for ordering: segments and which of them the start reaches.
pub(crate) struct Prepared {
    pub start: Cell,
    pub segments: Segments,
    /// Per segment (position `id - 1`): does the start reach it?
    pub reachable: Vec<bool>,
    pub decompose_time: std::time::Duration,
}

impl Prepared {
    pub(crate) fn new(grid: &Grid, start: Cell) -> Result<Prepared, PlanError> {
        check_start(grid, start)?;
        let started = Instant::now();
        let segments = decompose(grid);
        let reachable = segments.reachable_from(start);
        Ok(Prepared {
            start,
            segments,
            reachable,
            decompose_time: started.elapsed(),
        })
    }

    /// True if the start reaches this segment (a segment lies in one component).
    pub(crate) fn reaches(&self, _grid: &Grid, seg: &Segment) -> bool {
        (seg.id as usize)
            .checked_sub(1)
            .and_then(|k| self.reachable.get(k))
            .copied()
            .unwrap_or(false)
    }

    /// Finish a plan: build the walk for `order` and list what is unreachable.
    pub(crate) fn finish(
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
        let path = build_walk(grid, &self.segments, start, &order, policy, opts)?;
        let transitions = t.elapsed();
        // segments are in row-major order and so are their cells
        let unreachable = self
            .segments
            .iter()
            .filter(|s| !self.reaches(grid, s))
            .flat_map(|s| s.cells())
            .collect();
        let unreachable_segments = self
            .segments
            .iter()
            .filter(|s| !self.reaches(grid, s))
            .map(|s| s.id)
            .collect();
        Ok(Plan {
            options: opts.clone(),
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
                time_limit_reached: false,
            },
            zones: Default::default(),
        })
    }
}
