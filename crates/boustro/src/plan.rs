use boustro_astar::Heuristic;
use boustro_decompose::Segments;
use boustro_grid::path::{CoveragePath, LegKind, TransitionKind};
use boustro_grid::{Cell, Connectivity, Grid};
use boustro_sequence::Order;
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// Options shared by every planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanOptions {
    /// Four- or eight-connectivity (default eight, no corner cutting).
    pub connectivity: Connectivity,
    /// Walk back to the start at the end (the paper's optional Step 7).
    pub return_home: bool,
    /// The A* heuristic for transitions (default Euclidean, Eq. 8).
    pub heuristic: Heuristic,
    /// Weight of one turn against one unit of length for planners that trade them off
    /// (`cost = length + turn_weight * turns`); 0 minimises length alone.
    pub turn_weight: f64,
    /// How much work planners that search (`best`) spend improving their walk.
    pub effort: Effort,
}

pub use boustro_tour::Effort;

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            connectivity: Connectivity::Eight,
            return_home: false,
            heuristic: Heuristic::Euclidean,
            turn_weight: 0.0,
            effort: Effort::Normal,
        }
    }
}

/// Why a plan could not be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    /// The start is outside the map.
    #[error(
        "start {start} is outside the {rows} x {cols} map (expected a row below {rows} and a column below {cols})"
    )]
    StartOutside {
        /// The start asked for.
        start: Cell,
        /// Map rows.
        rows: u32,
        /// Map columns.
        cols: u32,
    },
    /// The start is an obstacle.
    #[error("start {start} is an obstacle (expected a free cell)")]
    StartBlocked {
        /// The start asked for.
        start: Cell,
    },
    /// The map has no free cell at all.
    #[error("the map has no free cell to cover (expected at least one free cell)")]
    NoFreeCell,
    /// No planner of this name.
    #[error("unknown planner {name:?} (expected one of: {known})")]
    UnknownPlanner {
        /// The name asked for.
        name: String,
        /// The known names.
        known: String,
    },
    /// A transition found no path although both ends are reachable (a bug).
    #[error("internal error: no path from {from} to {to} inside one component")]
    Disconnected {
        /// From.
        from: Cell,
        /// To.
        to: Cell,
    },
}

/// Wall-clock time spent in each stage of a plan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTimings {
    /// Reachability and decomposition.
    pub decompose: Duration,
    /// Choosing the visiting order.
    pub sequence: Duration,
    /// Building the walk: sweeps and transitions.
    pub transitions: Duration,
}

/// A coverage plan: the walk, and everything needed to explain and judge it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The planner that made it.
    pub planner: String,
    /// The options it was made with.
    pub options: PlanOptions,
    /// The walk and its legs.
    pub path: CoveragePath,
    /// The row segments of the map (all of them, reachable or not).
    pub segments: Segments,
    /// The order the segments were swept in (only reachable ones), for the planners
    /// that sweep the paper's row segments; empty for `best`, whose walk is a sequence
    /// of cover runs and shortest-path transitions (its legs).
    pub order: Order,
    /// Free cells the start cannot reach, row-major.
    pub unreachable: Vec<Cell>,
    /// Segments the start cannot reach, by id.
    pub unreachable_segments: Vec<u32>,
    /// Time per stage.
    pub timings: StageTimings,
}

/// One transition between sweeps, as listed in JSON output.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransitionRecord {
    /// Where it leaves.
    pub from: Cell,
    /// Where it arrives.
    pub to: Cell,
    /// How it was made.
    pub kind: TransitionKind,
    /// Its walked length.
    pub length: f64,
}

impl Plan {
    /// The walked length of the path.
    pub fn length(&self) -> f64 {
        self.path
            .cells
            .windows(2)
            .map(|w| w[0].euclidean(w[1]))
            // fold from +0.0: a float `sum` of nothing is -0.0, printed "-0.000"
            .fold(0.0, |a, b| a + b)
    }

    /// The transitions of the path, in order.
    pub fn transitions(&self) -> Vec<TransitionRecord> {
        self.path
            .legs
            .iter()
            .filter_map(|leg| match leg.kind {
                LegKind::Transition { kind } => {
                    let cells = self.path.leg_cells(leg);
                    Some(TransitionRecord {
                        from: *cells.first()?,
                        to: *cells.last()?,
                        kind,
                        length: cells
                            .windows(2)
                            .map(|w| w[0].euclidean(w[1]))
                            .fold(0.0, |a, b| a + b),
                    })
                }
                LegKind::Sweep { .. } => None,
            })
            .collect()
    }
}

/// A coverage planner: grid, start and options in, a [`Plan`] out.
pub trait Planner: Sync + std::fmt::Debug {
    /// The name used on the command line (`--planner NAME`).
    fn name(&self) -> &'static str;
    /// One line saying what it does.
    fn description(&self) -> &'static str;
    /// Plan a walk from `start` covering every free cell reachable from it.
    fn plan(&self, grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError>;
}

/// Plan with the planner called `name` (see [`crate::planners()`]).
pub fn plan(grid: &Grid, start: Cell, name: &str, opts: &PlanOptions) -> Result<Plan, PlanError> {
    let p = crate::planner(name).ok_or_else(|| PlanError::UnknownPlanner {
        name: name.to_string(),
        known: crate::planners()
            .iter()
            .map(|p| p.name())
            .collect::<Vec<_>>()
            .join(", "),
    })?;
    p.plan(grid, start, opts)
}

/// Plan with the default planner, [`crate::DEFAULT_PLANNER`] (`best`).
///
/// ```
/// use boustro::{Grid, PlanOptions, default_start, plan_default};
/// let grid = Grid::from_ascii("....\n.##.\n....").unwrap();
/// let p = plan_default(&grid, default_start(&grid).unwrap(), &PlanOptions::default()).unwrap();
/// assert_eq!(p.planner, "best");
/// assert!(boustro::metrics::validate(&grid, &p.path, p.length()).is_valid());
/// ```
pub fn plan_default(grid: &Grid, start: Cell, opts: &PlanOptions) -> Result<Plan, PlanError> {
    plan(grid, start, crate::DEFAULT_PLANNER, opts)
}

/// The legs of a plan in a few numbers, for summaries: what a planner did, whatever it
/// is.
///
/// ```
/// use boustro::{Grid, PlanOptions, plan_default, LegSummary};
/// let grid = Grid::from_ascii("...\n#.#\n...").unwrap();
/// let p = plan_default(&grid, boustro::Cell::new(0, 0), &PlanOptions::default()).unwrap();
/// let legs = LegSummary::of(&p);
/// assert_eq!(legs.cover_cells + 1, grid.free_count()); // every cell but the start
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegSummary {
    /// Sweep legs (runs of steps into new cells).
    pub cover_runs: usize,
    /// Cells first entered by those runs.
    pub cover_cells: usize,
    /// Their walked length.
    pub cover_length: f64,
    /// Transition legs (runs of steps over covered cells).
    pub transitions: usize,
    /// Their walked length.
    pub transition_length: f64,
}

impl LegSummary {
    /// Count the legs of `plan`.
    pub fn of(plan: &Plan) -> LegSummary {
        let mut s = LegSummary::default();
        for leg in &plan.path.legs {
            let cells = plan.path.leg_cells(leg);
            let length: f64 = cells
                .windows(2)
                .map(|w| w[0].euclidean(w[1]))
                .fold(0.0, |a, b| a + b);
            match leg.kind {
                LegKind::Sweep { .. } => {
                    s.cover_runs += 1;
                    s.cover_cells += cells.len().saturating_sub(1);
                    s.cover_length += length;
                }
                LegKind::Transition { .. } => {
                    s.transitions += 1;
                    s.transition_length += length;
                }
            }
        }
        s
    }
}

/// Check a start cell for planning.
pub(crate) fn check_start(grid: &Grid, start: Cell) -> Result<(), PlanError> {
    if grid.free_count() == 0 {
        Err(PlanError::NoFreeCell)
    } else if !grid.contains(start) {
        Err(PlanError::StartOutside {
            start,
            rows: grid.rows(),
            cols: grid.cols(),
        })
    } else if !grid.is_free(start) {
        Err(PlanError::StartBlocked { start })
    } else {
        Ok(())
    }
}

/// The paper's start: the free cell nearest the lower-left corner (Euclidean distance
/// to the cell `(rows - 1, 0)`; ties to the lower row, then the left column).
/// `None` if the map has no free cell.
///
/// ```
/// use boustro::{default_start, Cell, Grid};
/// let g = Grid::from_ascii("...\n#..").unwrap();
/// assert_eq!(default_start(&g), Some(Cell::new(1, 1)));
/// ```
pub fn default_start(grid: &Grid) -> Option<Cell> {
    let corner = Cell::new(grid.rows().saturating_sub(1), 0);
    grid.free_cells()
        .min_by_key(|&c| (c.dist2(corner), std::cmp::Reverse(c.row), c.col))
}
