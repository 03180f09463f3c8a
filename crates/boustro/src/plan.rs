use boustro_astar::Heuristic;
use boustro_decompose::Segments;
use boustro_grid::path::{CoveragePath, LegKind, TransitionKind};
use boustro_grid::{Cell, Connectivity, Grid};
use boustro_sequence::Order;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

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
    /// A cell the walk must end in (a dock), reachable from the start. `best` plans the
    /// way there with the rest of its tour; the other planners add a shortest path to it
    /// at the end. Ignored with `return_home`.
    #[serde(default)]
    pub end: Option<Cell>,
    /// A time limit on `best`'s search, in seconds from the start of the plan (for a
    /// team, [`crate::team::plan_team`], from the start of the team plan: no planning
    /// round begins after it, and each robot's plan gets the time left): where it is
    /// reached the search stops and the shortest walk found by then is returned
    /// ([`StageTimings::time_limit_reached`] says so). Opt-in, and it gives up determinism: a cut search depends on the
    /// machine's speed and load. `None` (the default): the budget is by work alone.
    /// The greedy walks, the paper's plan and the output are always made, so a plan may
    /// take longer than the limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_seconds: Option<f64>,
}

impl PlanOptions {
    /// The instant at which a search begun at `start` stops, from
    /// [`PlanOptions::max_seconds`]: `None` without a limit, or for one infinite or too
    /// long to count; an error for a negative one or NaN.
    ///
    /// ```
    /// use boustro::PlanOptions;
    /// use std::time::{Duration, Instant};
    /// let now = Instant::now();
    /// let o = PlanOptions { max_seconds: Some(2.5), ..PlanOptions::default() };
    /// assert_eq!(o.deadline(now), Ok(Some(now + Duration::from_millis(2500))));
    /// assert_eq!(PlanOptions::default().deadline(now), Ok(None));
    /// let bad = PlanOptions { max_seconds: Some(-1.0), ..o };
    /// assert!(bad.deadline(now).is_err());
    /// // a limit too long to count is none
    /// let never = PlanOptions { max_seconds: Some(1e300), ..o };
    /// assert_eq!(never.deadline(now), Ok(None));
    /// ```
    pub fn deadline(&self, start: Instant) -> Result<Option<Instant>, PlanError> {
        let Some(seconds) = self.max_seconds else {
            return Ok(None);
        };
        if seconds.is_nan() || seconds < 0.0 {
            return Err(PlanError::BadTimeLimit {
                seconds: seconds.to_string(),
            });
        }
        // (a limit too long to count or to add to the clock is no limit)
        Ok(Duration::try_from_secs_f64(seconds)
            .ok()
            .and_then(|limit| start.checked_add(limit)))
    }

    /// Where the walk must end, if anywhere: the start with `return_home`, else `end`.
    ///
    /// ```
    /// use boustro::{Cell, PlanOptions};
    /// let o = PlanOptions { end: Some(Cell::new(2, 3)), ..PlanOptions::default() };
    /// assert_eq!(o.goal(Cell::new(0, 0)), Some(Cell::new(2, 3)));
    /// let home = PlanOptions { return_home: true, ..o };
    /// assert_eq!(home.goal(Cell::new(0, 0)), Some(Cell::new(0, 0)));
    /// ```
    pub fn goal(&self, start: Cell) -> Option<Cell> {
        if self.return_home {
            Some(start)
        } else {
            self.end
        }
    }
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
            end: None,
            max_seconds: None,
        }
    }
}

/// Why a plan could not be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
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
    /// The end is outside the map.
    #[error(
        "end {end} is outside the {rows} x {cols} map (expected a row below {rows} and a column below {cols})"
    )]
    EndOutside {
        /// The end asked for.
        end: Cell,
        /// Map rows.
        rows: u32,
        /// Map columns.
        cols: u32,
    },
    /// The end is an obstacle.
    #[error("end {end} is an obstacle (expected a free cell)")]
    EndBlocked {
        /// The end asked for.
        end: Cell,
    },
    /// The end cannot be reached from the start (or is kept out).
    #[error(
        "end {end} cannot be reached from the start (expected a free cell the start reaches, outside the keep-out)"
    )]
    EndUnreachable {
        /// The end asked for.
        end: Cell,
    },
    /// The start is a keep-out cell.
    #[error("start {start} is in the keep-out zone (expected a cell outside it)")]
    StartKeptOut {
        /// The start asked for.
        start: Cell,
    },
    /// With `stay_inside`, the start is outside the region.
    #[error(
        "start {start} is outside the region, and transit must stay inside it (expected a start in the region)"
    )]
    StartOutsideRegion {
        /// The start asked for.
        start: Cell,
    },
    /// The planner's transitions cross obstacles, so it cannot keep out of a zone.
    #[error(
        "planner {name} walks straight through obstacles between segments, so it cannot keep out of a keep-out zone or stay inside a region (expected best, paper or astar-assisted)"
    )]
    CannotKeepOut {
        /// The planner.
        name: String,
    },
    /// A zone mask does not have one entry per cell of the map.
    #[error("the {what} mask has {len} cells but the map has {cells} (expected one per cell)")]
    MaskSize {
        /// Which mask.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The map's cells.
        cells: usize,
    },
    /// [`PlanOptions::max_seconds`] is negative or not a number.
    #[error("time limit {seconds}: expected a number of seconds of at least 0 (for example 2.5)")]
    BadTimeLimit {
        /// The limit asked for, as written.
        seconds: String,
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
    /// Whether [`PlanOptions::max_seconds`] stopped the search before its budget was
    /// spent (the walk then depends on the machine's speed).
    #[serde(default)]
    pub time_limit_reached: bool,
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
    /// of cover runs and shortest-path transitions (its legs), and for a plan with a
    /// region, whose parts are swept one by one on grids of their own.
    pub order: Order,
    /// Free cells the start cannot reach, row-major.
    pub unreachable: Vec<Cell>,
    /// Segments the start cannot reach, by id.
    pub unreachable_segments: Vec<u32>,
    /// Time per stage.
    pub timings: StageTimings,
    /// The zones it was planned under (none for a plain plan).
    #[serde(default)]
    pub zones: crate::task::Zones,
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
    /// The validator's rules for this plan: its zones and its fixed end.
    pub fn rules(&self) -> boustro_metrics::Rules<'_> {
        self.zones
            .rules(self.options.end.filter(|_| !self.options.return_home))
    }

    /// For each cell of the walk: is it a *cover* waypoint (the first visit of a cell
    /// to cover) rather than transit? The start counts as cover when it is a cell to
    /// cover.
    ///
    /// ```
    /// use boustro::{Cell, Grid, PlanOptions, plan_default};
    /// let grid = Grid::from_ascii("...\n#.#\n...").unwrap();
    /// let p = plan_default(&grid, Cell::new(0, 0), &PlanOptions::default()).unwrap();
    /// let cover = p.cover_flags(&grid);
    /// // every free cell is covered exactly once
    /// assert_eq!(cover.iter().filter(|&&c| c).count(), grid.free_count());
    /// ```
    pub fn cover_flags(&self, grid: &Grid) -> Vec<bool> {
        let rules = self.rules();
        let mut seen = vec![false; grid.len()];
        self.path
            .cells
            .iter()
            .map(|&c| {
                grid.contains(c) && {
                    let i = grid.index(c);
                    rules.covers(i) && !std::mem::replace(&mut seen[i], true)
                }
            })
            .collect()
    }

    /// The walked length of the cover steps (steps into cover waypoints) and of the
    /// transit steps, in that order.
    pub fn cover_and_transit_lengths(&self, grid: &Grid) -> (f64, f64) {
        let cover = self.cover_flags(grid);
        let (mut c, mut t) = (0.0, 0.0);
        for (k, w) in self.path.cells.windows(2).enumerate() {
            let d = w[0].euclidean(w[1]);
            if cover[k + 1] { c += d } else { t += d }
        }
        (c, t)
    }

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

    /// True if its walks take legal steps only (the Table 4 baselines with straight
    /// transitions cross obstacles by design, so they cannot honour a keep-out zone).
    fn legal_steps(&self) -> bool {
        true
    }

    /// Plan a walk from `start` covering the cells `targets` marks (row-major) that the
    /// start reaches, crossing the other free cells in transit only; `hint`, an order
    /// of first visits a planner may start from (the rest of an interrupted plan). By
    /// default the targets' connected parts are covered one after another, nearest
    /// first, each by [`Planner::plan`] on that part alone, and the hint is not used.
    fn plan_targets(
        &self,
        grid: &Grid,
        start: Cell,
        targets: &[bool],
        hint: Option<&[Cell]>,
        opts: &PlanOptions,
    ) -> Result<Plan, PlanError> {
        let _ = hint;
        crate::task::by_parts(self, grid, start, targets, opts)
    }
}

/// The planner called `name`, or the error listing the known names.
pub(crate) fn planner_named(name: &str) -> Result<&'static dyn Planner, PlanError> {
    crate::planner(name).ok_or_else(|| PlanError::UnknownPlanner {
        name: name.to_string(),
        known: crate::planners()
            .iter()
            .map(|p| p.name())
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// Plan with the planner called `name` (see [`crate::planners()`]).
pub fn plan(grid: &Grid, start: Cell, name: &str, opts: &PlanOptions) -> Result<Plan, PlanError> {
    let p = planner_named(name)?;
    check_start(grid, start)?;
    if let Some(end) = opts.end.filter(|_| !opts.return_home) {
        crate::task::check_end(grid, grid, start, end)?;
    }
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
    boustro_grid::components::corner_start(grid)
}
