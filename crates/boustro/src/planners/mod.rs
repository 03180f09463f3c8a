//! The planners, one file each, and the registry that names them.
//!
//! | name | what it does |
//! |---|---|
//! | `paper` | the paper's method: row segments, greedy nearest-entry order, direct or A* transitions |
//! | `boustrophedon` | Table 4 baseline: segments in row order, alternating direction, straight transitions |
//! | `zigzag` | Table 4 baseline: segments in row order, always left to right, straight transitions |
//! | `tsp` | Table 4 baseline: row order improved by 2-opt on Euclidean costs, straight transitions |
//! | `astar-assisted` | Table 4 baseline: row order, alternating direction, A* transitions |
//! | `best` | best of several legal walks (exact tree walk, greedy cover walks, geodesic row/column sweeps, 2-opt, Or-opt, iterated local search), never longer than paper; honours `turn_weight` and `effort` |

mod baselines;
mod best;
mod common;
mod paper;

use crate::Planner;

pub use baselines::{ASTAR_ASSISTED, BOUSTROPHEDON, Baseline, TSP, ZIGZAG};
pub use best::Best;
pub use paper::Paper;

static PLANNERS: [&dyn Planner; 6] = [
    &Paper,
    &BOUSTROPHEDON,
    &ZIGZAG,
    &TSP,
    &ASTAR_ASSISTED,
    &Best,
];

/// The planner that `boustro plan`, `boustro batch` and [`crate::plan_default`] use
/// when none is named: `best`, the shortest walks (the paper's method stays available as
/// `paper`, and `cargo xtask reproduce-paper` reports it).
///
/// ```
/// assert_eq!(boustro::DEFAULT_PLANNER, "best");
/// assert!(boustro::planner(boustro::DEFAULT_PLANNER).is_some());
/// ```
pub const DEFAULT_PLANNER: &str = "best";

/// Every planner, in the order tables list them.
pub fn planners() -> &'static [&'static dyn Planner] {
    &PLANNERS
}

/// The planner with this command-line name.
///
/// ```
/// assert_eq!(boustro::planner("paper").map(|p| p.name()), Some("paper"));
/// assert!(boustro::planner("nope").is_none());
/// ```
pub fn planner(name: &str) -> Option<&'static dyn Planner> {
    PLANNERS.iter().copied().find(|p| p.name() == name)
}
