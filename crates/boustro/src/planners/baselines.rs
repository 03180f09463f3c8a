//! The method families of the paper's Table 4, as planners, so that the table can be
//! measured instead of described.
//!
//! All four cover the same row segments as the paper planner; they differ in order,
//! directions and transitions:
//! - [`Boustrophedon`]: segments in row order, alternating direction, straight transitions.
//! - [`Zigzag`]: segments in row order, always left to right, straight transitions.
//! - [`Tsp`]: the boustrophedon order improved by 2-opt on the Euclidean costs of Eq. 4,
//!   straight transitions.
//! - [`AStarAssisted`]: the boustrophedon order with A* transitions.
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

fn run(
    grid: &Grid,
    start: Cell,
    opts: &PlanOptions,
    name: &str,
    policy: TransitionPolicy,
    order_of: impl Fn(&Prepared) -> Order,
) -> Result<Plan, PlanError> {
    let prep = Prepared::new(grid, start)?;
    let t = Instant::now();
    let order = order_of(&prep);
    prep.finish(grid, name, order, t.elapsed(), policy, opts)
}

/// Boustrophedon: row order, alternating direction, straight transitions.
#[derive(Clone, Copy, Debug, Default)]
pub struct Boustrophedon;

impl Planner for Boustrophedon {
    fn name(&self) -> &'static str {
        "boustrophedon"
    }
    fn description(&self) -> &'static str {
        "Table 4 baseline: segments in row order, alternating direction, straight transitions"
    }
    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
        run(
            grid,
            start,
            opts,
            self.name(),
            TransitionPolicy::Straight,
            |p| row_order(p, grid, true),
        )
    }
}

/// Zigzag: row order, always the same sweep direction, straight transitions.
#[derive(Clone, Copy, Debug, Default)]
pub struct Zigzag;

impl Planner for Zigzag {
    fn name(&self) -> &'static str {
        "zigzag"
    }
    fn description(&self) -> &'static str {
        "Table 4 baseline: segments in row order, always left to right, straight transitions"
    }
    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
        run(
            grid,
            start,
            opts,
            self.name(),
            TransitionPolicy::Straight,
            |p| row_order(p, grid, false),
        )
    }
}

/// TSP-based: the boustrophedon order improved by 2-opt, straight transitions.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tsp;

impl Planner for Tsp {
    fn name(&self) -> &'static str {
        "tsp"
    }
    fn description(&self) -> &'static str {
        "Table 4 baseline: row order improved by 2-opt on Euclidean costs, straight transitions"
    }
    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
        run(
            grid,
            start,
            opts,
            self.name(),
            TransitionPolicy::Straight,
            |p| {
                let mut order = row_order(p, grid, true);
                two_opt(&p.segments, start, &mut order);
                order
            },
        )
    }
}

/// A*-assisted: row order, alternating direction, A* transitions.
#[derive(Clone, Copy, Debug, Default)]
pub struct AStarAssisted;

impl Planner for AStarAssisted {
    fn name(&self) -> &'static str {
        "astar-assisted"
    }
    fn description(&self) -> &'static str {
        "Table 4 baseline: row order, alternating direction, A* transitions"
    }
    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
        run(
            grid,
            start,
            opts,
            self.name(),
            TransitionPolicy::AStar,
            |p| row_order(p, grid, true),
        )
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
