//! Boustro: coverage path planning for mobile robots on 2-D occupancy grids.
//!
//! This facade runs the pipeline of the paper "Coverage and Transition Planning in
//! Obstacle-Rich Workspaces" and re-exports every stage, so a user can take the whole
//! planner or a single piece:
//!
//! ```text
//! map file ─► grid::Grid ─► decompose::Segments ─► sequence::Order ─► CoveragePath ─► metrics::Report
//!              (read)         (row segments)         (greedy order)     (walk + legs)     (Eq. 9-12, validator)
//!                 ▲                                        │
//!                 └────────── astar (safe transitions) ◄───┘
//! ```
//!
//! Design choices:
//! - **One planner interface.** Every planner (the paper's, the Table 4 baselines, and
//!   better ones) implements [`Planner`]: grid, start and [`PlanOptions`] in, a [`Plan`]
//!   out. A new planner is one new file in `planners/` and one line in [`planners()`].
//! - **[`CoveragePath`] is the contract.** Metrics, the validator, JSON and SVG read only
//!   the walk and its legs, so they work for every planner alike.
//! - **Nothing is silently dropped.** Free cells the start cannot reach are listed in
//!   [`Plan::unreachable`], never quietly left out of the coverage claim.
//! - **Deterministic.** No hashing, no randomness, no thread-dependent order: the same
//!   input gives the same path, bit for bit.
//! - **No printing.** Writers return strings (or PNG bytes); the CLI decides where they go.
//! - **Robot maps are a layer of their own.** [`robot`] (the `boustro-io` crate) reads ROS
//!   map_server and image maps and reduces them to the tool's size; the writers in
//!   [`output`] turn a plan on such a grid into map-frame waypoints, CSV, a
//!   `nav_msgs/Path` YAML, GeoJSON and PNG (see `docs/robot-maps.md`).
//!
//! ```
//! use boustro::{plan, default_start, PlanOptions, Grid};
//! let grid = Grid::from_ascii(".....\n.##..\n.....").unwrap();
//! let start = default_start(&grid).unwrap();
//! let p = plan(&grid, start, "paper", &PlanOptions::default()).unwrap();
//! let v = boustro::metrics::validate(&grid, &p.path, p.length());
//! assert!(v.is_valid(), "{}", v.summary());
//! ```
#![deny(missing_docs)]
// no panics on user input: library code returns errors (see docs/testing.md)
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod generate;
pub mod output;
mod plan;
pub mod planners;
mod task;
pub mod team;
mod walk;

pub use boustro_astar as astar;
pub use boustro_decompose as decompose;
pub use boustro_grid as grid;
pub use boustro_io as robot;
pub use boustro_metrics as metrics;
pub use boustro_sequence as sequence;
pub use boustro_tour as tour;

pub use boustro_grid::path::{CoveragePath, Leg, LegKind, TransitionKind};
pub use boustro_grid::{Cell, Connectivity, Grid};
pub use plan::{
    Effort, LegSummary, Plan, PlanError, PlanOptions, Planner, StageTimings, TransitionRecord,
    default_start, plan, plan_default,
};
pub use planners::{DEFAULT_PLANNER, planner, planners};
pub use task::{Leftover, Replan, Zones, plan_with_zones, replan};
pub use walk::{TransitionPolicy, build_walk};
