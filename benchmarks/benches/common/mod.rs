//! The A* of the `pathfinding` crate set up on a grid the same way as ours (exact
//! `(straight, diagonal)` costs, octile heuristic, 8-connected without corner cutting),
//! and the query sample both are timed on. Shared by the `astar` bench and the
//! `astar_ratio` example (`pathfinding` is a dev-dependency, so this is not in the lib).

use boustro::grid::Length;
use boustro::{Cell, Connectivity, Grid};
use boustro_benchmarks::Query;
use std::ops::Add;

/// Our exact length, wrapped to satisfy `pathfinding`'s `Zero` bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Default)]
pub struct Cost(pub Length);

impl Add for Cost {
    type Output = Cost;
    fn add(self, o: Cost) -> Cost {
        Cost(self.0 + o.0)
    }
}

impl num_traits::Zero for Cost {
    fn zero() -> Self {
        Cost(Length::ZERO)
    }
    fn is_zero(&self) -> bool {
        self.0 == Length::ZERO
    }
}

fn octile(a: Cell, b: Cell) -> Cost {
    Cost(Length::octile(
        a.row.abs_diff(b.row) as u64,
        a.col.abs_diff(b.col) as u64,
    ))
}

/// The shortest length from `s` to `g` by `pathfinding::directed::astar::astar`.
pub fn pathfinding_length(grid: &Grid, s: Cell, g: Cell) -> Option<Length> {
    pathfinding::directed::astar::astar(
        &s,
        |&c| {
            grid.neighbours(c, Connectivity::Eight)
                .map(|(n, l)| (n, Cost(l)))
                .collect::<Vec<_>>()
        },
        |&c| octile(c, g),
        |&c| c == g,
    )
    .map(|(_, c)| c.0)
}

/// About 200 queries spread evenly over a scenario file.
pub fn sample_queries(queries: &[Query]) -> Vec<Query> {
    queries
        .iter()
        .step_by((queries.len() / 200).max(1))
        .copied()
        .collect()
}
