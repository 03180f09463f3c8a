//! The method families of the paper's Table 4, as planners, so that the table can be
//! measured instead of described.
//!
//! All four cover the same row segments as the paper planner; they differ in order,
//! directions and transitions:
//! - [`BOUSTROPHEDON`]: segments in row order, alternating direction, straight transitions.
//! - [`ZIGZAG`]: segments in row order, always left to right, straight transitions.
//! - [`TSP`]: the boustrophedon order improved by 2-opt on the Euclidean costs of Eq. 4,
//!   straight transitions.
//! - [`ASTAR_ASSISTED`]: the boustrophedon order with A* transitions.
//!
//! "Straight transitions" walk the straight line whatever it crosses, as the paper's
//! description of those methods says; every one that crosses an obstacle is counted as a
//! collision by the metrics.

use super::common::Prepared;
use crate::plan::{Plan, PlanError, PlanOptions, Planner};
use crate::walk::TransitionPolicy;
use boustro_grid::{Cell, Grid};
use boustro_sequence::{Direction, Order, Visit, two_opt};
use std::time::Instant;

fn row_order(prep: &Prepared, grid: &Grid, alternate: bool) -> Order {
    let visits = prep
        .segments
        .iter()
        .filter(|s| prep.reaches(grid, s))
        .enumerate()
        .map(|(k, s)| Visit {
            segment: s.id,
            direction: if alternate && k % 2 == 1 {
                Direction::Reverse
            } else {
                Direction::Normal
            },
        })
        .collect();
    Order { visits }
}

/// The order a baseline sweeps its segments in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BaselineOrder {
    /// Row order, directions alternating (boustrophedon).
    RowsAlternating,
    /// Row order, always left to right (zigzag).
    RowsLeftToRight,
    /// The alternating row order improved by 2-opt (`two_opt`).
    TwoOpt,
}

/// A Table 4 baseline: an order of the segments and a way to join them.
#[derive(Clone, Copy, Debug)]
pub struct Baseline {
    name: &'static str,
    description: &'static str,
    order: BaselineOrder,
    policy: TransitionPolicy,
}

/// Boustrophedon: row order, alternating direction, straight transitions.
pub const BOUSTROPHEDON: Baseline = Baseline {
    name: "boustrophedon",
    description: "Table 4 baseline: segments in row order, alternating direction, straight transitions",
    order: BaselineOrder::RowsAlternating,
    policy: TransitionPolicy::Straight,
};

/// Zigzag: row order, always the same sweep direction, straight transitions.
pub const ZIGZAG: Baseline = Baseline {
    name: "zigzag",
    description: "Table 4 baseline: segments in row order, always left to right, straight transitions",
    order: BaselineOrder::RowsLeftToRight,
    policy: TransitionPolicy::Straight,
};

/// TSP-based: the boustrophedon order improved by 2-opt, straight transitions.
pub const TSP: Baseline = Baseline {
    name: "tsp",
    description: "Table 4 baseline: row order improved by 2-opt on Euclidean costs, straight transitions",
    order: BaselineOrder::TwoOpt,
    policy: TransitionPolicy::Straight,
};

/// A*-assisted: row order, alternating direction, A* transitions.
pub const ASTAR_ASSISTED: Baseline = Baseline {
    name: "astar-assisted",
    description: "Table 4 baseline: row order, alternating direction, A* transitions",
    order: BaselineOrder::RowsAlternating,
    policy: TransitionPolicy::AStar,
};

impl Planner for Baseline {
    fn name(&self) -> &'static str {
        self.name
    }
    fn description(&self) -> &'static str {
        self.description
    }
    fn legal_steps(&self) -> bool {
        self.policy != TransitionPolicy::Straight
    }
    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
        let prep = Prepared::new(grid, start)?;
        let t = Instant::now();
        let order = match self.order {
            BaselineOrder::RowsAlternating => row_order(&prep, grid, true),
            BaselineOrder::RowsLeftToRight => row_order(&prep, grid, false),
            BaselineOrder::TwoOpt => {
                let mut order = row_order(&prep, grid, true);
                two_opt(&prep.segments, start, &mut order);
                order
            }
        };
        prep.finish(grid, self.name, order, t.elapsed(), self.policy, opts)
    }
}
