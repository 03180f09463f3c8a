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
use boustro_sequence::{Direction, Order, Visit, entry, exit};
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
pub enum BaselineOrder {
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

/// Improve an open-path order by 2-opt moves on the Euclidean transition costs (Eq. 4).
///
/// Reversing visits `i..=j` also flips their directions, so the inner transitions keep
/// their lengths and only the two boundary transitions change. First improvement, passes
/// until none improves (at most 100); for long orders only reversals of at most 256 visits
/// are tried, which keeps a pass linear.
pub fn two_opt(segments: &boustro_decompose::Segments, start: Cell, order: &mut Order) {
    let n = order.visits.len();
    let window = if n <= 2048 { n } else { 256 };
    let cell_in = |v: &Visit| entry(&segments.as_slice()[v.segment as usize - 1], v.direction);
    let cell_out = |v: &Visit| exit(&segments.as_slice()[v.segment as usize - 1], v.direction);
    for _pass in 0..100 {
        let mut improved = false;
        for i in 0..n {
            for j in i + 1..n.min(i + window) {
                let v = &order.visits;
                let before = if i == 0 { start } else { cell_out(&v[i - 1]) };
                let old = before.euclidean(cell_in(&v[i]))
                    + if j + 1 < n {
                        cell_out(&v[j]).euclidean(cell_in(&v[j + 1]))
                    } else {
                        0.0
                    };
                // after reversal the block is entered at v[j]'s old exit and left at v[i]'s old entry
                let new = before.euclidean(cell_out(&v[j]))
                    + if j + 1 < n {
                        cell_in(&v[i]).euclidean(cell_in(&v[j + 1]))
                    } else {
                        0.0
                    };
                if new + 1e-9 < old {
                    let block = &mut order.visits[i..=j];
                    block.reverse();
                    for b in block {
                        b.direction = b.direction.flipped();
                    }
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
}
