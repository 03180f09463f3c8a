//! Several robots on one map: the reachable cells split into one connected area per
//! robot, each area covered by its robot's own walk, the longest walk (the makespan)
//! as short as the split can make it, then the total length.
//!
//! How ([`plan_team`]):
//! 1. **Split** ([`split_areas`]): areas grow from the starts by breadth-first layers,
//!    the cheapest area taking the next cell (over a few growths, the areas that came out
//!    costliest growing slower), and are balanced across their borders; every area is
//!    connected and holds its robot's start. When the starts are bunched together (a
//!    depot: robots in one room would share its one door), the areas grow instead from
//!    cells spread over the map, one per robot, whose way there counts in its cost; the
//!    robot walks to its area in transit ([`TeamPlan::seeds`]).
//! 2. **Balance with quick plans**: every area planned at `fast` effort (greedy walks,
//!    about linear time), each robot's way to its area and length per cell of it become
//!    its estimated cost, cells move across borders from costlier to cheaper areas, a
//!    few rounds, each kept only if the longest walk gets shorter.
//! 3. **Plan** every area at the effort asked for with the planner (`best` by default)
//!    through [`crate::plan_with_zones`], on the rectangle around the area: the area is
//!    the region to cover, any other free cell there may be crossed in transit, keep-out
//!    cells never. Areas are planned in parallel (rayon), collected in robot order.
//! 4. **Shrink the longest walk**: cells move out of the area of the longest walk to its
//!    neighbours by the planned costs, and the changed areas are planned again, while
//!    that shortens the makespan (or, as long, the total; a round that does not is tried
//!    again with half the moves) and the areas planned again hold less than a quarter of
//!    the map (or 20 000 cells).
//!
//! Budgets are counts of rounds, passes and cells, never the clock, so the same input
//! gives the same plan on any machine and any number of threads; unless
//! [`PlanOptions::max_seconds`] is given (opt-in): then it counts from the start of the
//! team plan, no round begins after it and each area's plan gets the time left.
//!
//! Robots are planned apart: two may stand on one cell at one step. The validator
//! ([`crate::metrics::validate_team`]) counts these vertex conflicts; avoiding them
//! (waiting, re-timing) is not done here. Each robot's cells are its own to cover, so
//! no cell is covered twice, and a robot crossing another's area is in transit there.
//!
//! ```
//! use boustro::{Cell, Grid, team::{plan_team, TeamOptions}};
//! let grid = Grid::from_ascii("........\n..##....\n........\n....##..").unwrap();
//! let team = plan_team(&grid, &[Cell::new(0, 0), Cell::new(3, 7)], &TeamOptions::default()).unwrap();
//! let v = team.validate(&grid);
//! assert!(v.is_valid(), "{}", v.summary());
//! assert!(team.makespan() >= team.bound.value);
//! assert_eq!(team.robots[1].path.start, Cell::new(3, 7));
//! ```

mod split;

pub use split::{NO_ROBOT, Split, split_areas};

use crate::plan::{Effort, Plan, PlanError, PlanOptions, check_start, planner_named};
use crate::task::{Zones, plan_with_zones};
use boustro_decompose::Segments;
use boustro_grid::components::{Components, start_in_largest_area};
use boustro_grid::{Cell, Connectivity, Grid, Length};
use boustro_metrics::{
    RobotWalk, TeamBound, TeamRules, TeamValidation, team_lower_bound, validate_team,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

/// Rounds of quick plans (`fast` effort) that balance the split before it is planned at
/// the effort asked for.
const QUICK_ROUNDS: u32 = 4;

/// The cells the rounds that shrink the longest walk may plan again, at least (a quarter
/// of the map's when more).
const REPLAN_CELLS: usize = 20_000;

/// What a team plan is asked to do.
///
/// ```
/// use boustro::{Effort, team::TeamOptions};
/// let o = TeamOptions::default();
/// assert_eq!((o.planner.as_str(), o.plan.effort), ("best", Effort::Normal));
/// assert_eq!(o.rounds(), 6);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TeamOptions {
    /// Each robot's planning options (connectivity, effort, turn weight; with
    /// `return_home` every robot returns to its start). `end` is not available for a
    /// team.
    pub plan: PlanOptions,
    /// The planner of each area (see [`crate::planners()`]); `best` by default.
    pub planner: String,
    /// Cells no robot enters, not even in transit (row-major, one per cell).
    #[serde(default)]
    pub keepout: Option<Vec<bool>>,
    /// Planning rounds (the first plan and the re-balancing rounds after it); `None`:
    /// by the effort, see [`TeamOptions::rounds`].
    #[serde(default)]
    pub max_rounds: Option<u32>,
}

impl Default for TeamOptions {
    fn default() -> Self {
        TeamOptions {
            plan: PlanOptions::default(),
            planner: crate::DEFAULT_PLANNER.to_string(),
            keepout: None,
            max_rounds: None,
        }
    }
}

impl TeamOptions {
    /// The planning rounds at the effort asked for, at most: [`TeamOptions::max_rounds`],
    /// or by the effort: 4 at `fast`, 6 at `normal`, 12 at `thorough`. At `normal` and
    /// `thorough` up to four rounds of `fast` plans balance the split first, and each
    /// round after the first plans again only the areas that changed around the longest
    /// walk (with half the moves after a round that did not shorten the plan), while
    /// those planned again hold less than a quarter of the map (or 20 000 cells) in all.
    pub fn rounds(&self) -> u32 {
        self.max_rounds.unwrap_or(match self.plan.effort {
            Effort::Fast => 4,
            Effort::Normal => 6,
            Effort::Thorough => 12,
        })
    }

    /// The validator's team rules for these options.
    pub fn rules(&self) -> TeamRules<'_> {
        TeamRules {
            keepout: self.keepout.as_deref(),
            return_home: self.plan.return_home,
        }
    }
}

/// Why a team plan could not be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TeamError {
    /// No robot at all.
    #[error("no robots (expected at least one)")]
    NoRobots,
    /// More robots than cells to start from.
    #[error(
        "{robots} robots but the largest free area has {cells} cells (expected at most one robot a cell)"
    )]
    TooManyRobots {
        /// Robots asked for.
        robots: usize,
        /// Cells of the largest free area.
        cells: usize,
    },
    /// Two robots start on one cell.
    #[error(
        "robots {first} and {second} both start at {start} (expected a cell of its own for each robot)"
    )]
    DuplicateStart {
        /// The cell.
        start: Cell,
        /// The first robot there.
        first: usize,
        /// The second.
        second: usize,
    },
    /// A robot's start is outside the map, an obstacle, or kept out.
    #[error("robot {robot}: {source}")]
    Start {
        /// The robot (from 0).
        robot: usize,
        /// What is wrong with its start.
        source: PlanError,
    },
    /// An option no team plan takes.
    #[error("{what} is not available for a team of robots (expected {expected})")]
    Unsupported {
        /// The option.
        what: &'static str,
        /// What to do instead.
        expected: &'static str,
    },
    /// The options are wrong whatever the robots (an unknown planner, a mask of the
    /// wrong size, a map without free cells).
    #[error(transparent)]
    Options(PlanError),
    /// Planning one robot's area failed.
    #[error("robot {robot}: {source}")]
    Plan {
        /// The robot (from 0).
        robot: usize,
        /// Why.
        source: PlanError,
    },
}

/// Wall-clock time of the stages of a team plan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TeamTimings {
    /// Splitting (growth and balancing, every round).
    pub split: Duration,
    /// Planning the areas (every round).
    pub plan: Duration,
    /// Whether [`PlanOptions::max_seconds`] cut the team plan short: a round not begun
    /// or a robot's search stopped (the plan then depends on the machine's speed).
    #[serde(default)]
    pub time_limit_reached: bool,
}

/// A plan for a team: one walk per robot, the areas, the bound.
///
/// ```
/// use boustro::{Cell, Grid, team::{plan_team, TeamOptions}};
/// let grid = Grid::from_ascii("......\n.#..#.\n......").unwrap();
/// let team = plan_team(&grid, &[Cell::new(0, 0), Cell::new(2, 5)], &TeamOptions::default()).unwrap();
/// assert_eq!(team.starts(), vec![Cell::new(0, 0), Cell::new(2, 5)]);
/// // the areas split the 16 free cells; the longest walk is at least the bound
/// assert_eq!(team.split.sizes.iter().sum::<usize>(), 16);
/// assert!(team.area(1)[grid.index(Cell::new(2, 5))]);
/// assert!(team.makespan() >= team.bound.value && team.total_length() >= 14.0);
/// assert!(team.validate(&grid).is_valid());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TeamPlan {
    /// Robot `i`'s plan, from `starts[i]`: its walk, and as its zones the keep-out and
    /// its area as the region (no region when its area is the whole connected part of the
    /// map it is in, as for a single robot), so that [`Plan::rules`] and
    /// [`Plan::cover_flags`] tell its cover from its transit.
    pub robots: Vec<Plan>,
    /// The areas.
    pub split: Split,
    /// The cell each area grew from and holds: the robot's start, or, when the starts are
    /// bunched together (robots leaving one depot), cells spread over the map, each robot
    /// walking in transit to its area first.
    pub seeds: Vec<Cell>,
    /// Free cells outside the keep-out that no start reaches, row-major.
    pub unreachable: Vec<Cell>,
    /// The lower bound on the makespan ([`crate::metrics::team_lower_bound`]).
    pub bound: TeamBound,
    /// The options it was made with.
    pub options: TeamOptions,
    /// The planning rounds made (1: the split planned once).
    pub rounds: u32,
    /// Time per stage.
    pub timings: TeamTimings,
}

impl TeamPlan {
    /// The robots' starts.
    pub fn starts(&self) -> Vec<Cell> {
        self.robots.iter().map(|p| p.path.start).collect()
    }

    /// The longest walked length of a robot.
    pub fn makespan(&self) -> f64 {
        self.robots.iter().map(Plan::length).fold(0.0, f64::max)
    }

    /// The walked lengths summed over the robots.
    pub fn total_length(&self) -> f64 {
        self.robots.iter().map(Plan::length).fold(0.0, |a, b| a + b)
    }

    /// Robot `robot`'s area as a mask over the cells.
    pub fn area(&self, robot: usize) -> Vec<bool> {
        self.split.mask(robot)
    }

    /// Check the team's walks with the independent validator
    /// ([`crate::metrics::validate_team`]).
    pub fn validate(&self, grid: &Grid) -> TeamValidation {
        let masks: Vec<Vec<bool>> = (0..self.robots.len()).map(|i| self.area(i)).collect();
        let walks: Vec<RobotWalk<'_>> = self
            .robots
            .iter()
            .zip(&masks)
            .map(|(p, m)| RobotWalk {
                path: &p.path,
                reported_length: p.length(),
                area: m,
            })
            .collect();
        validate_team(grid, &walks, &self.options.rules())
    }
}

/// `k` starts spread over the largest free area of `grid` (ties to the area labelled
/// first): the first is the area's cell nearest the lower-left corner (the paper's start
/// rule), each next the cell farthest from the starts so far by shortest legal walks
/// under `conn` (farthest-point sampling, which keeps the farthest cell from its
/// nearest start within twice the best possible; ties to the first cell row-major).
///
/// ```
/// use boustro::{Cell, Connectivity, Grid, team::spread_starts};
/// let grid = Grid::from_ascii(".....\n.....\n.....").unwrap();
/// let s = spread_starts(&grid, 2, Connectivity::Eight).unwrap();
/// assert_eq!(s, vec![Cell::new(2, 0), Cell::new(0, 4)]);
/// assert!(spread_starts(&grid, 16, Connectivity::Eight).is_err());
/// ```
pub fn spread_starts(grid: &Grid, k: usize, conn: Connectivity) -> Result<Vec<Cell>, TeamError> {
    if k == 0 {
        return Err(TeamError::NoRobots);
    }
    let first = start_in_largest_area(grid).ok_or(TeamError::Options(PlanError::NoFreeCell))?;
    let reach = boustro_grid::components::reachable(grid, first);
    let cells = reach.iter().filter(|&&r| r).count();
    if k > cells {
        return Err(TeamError::TooManyRobots { robots: k, cells });
    }
    let starts = farthest_points(grid, first, k, conn);
    Ok(starts)
}

/// Plan a team of robots starting at `starts` (robot `i` at `starts[i]`): the free
/// cells reachable from the starts (outside the keep-out) are split into one connected
/// area per robot and each is covered by its robot's walk; see the module documentation.
/// Robots in different connected parts of the map each cover their part with the
/// robots there; free cells no start reaches are listed in [`TeamPlan::unreachable`].
///
/// Errors: no starts, two robots on one cell, a start outside the map, blocked or kept
/// out, an unknown planner, `end` in the options, a keep-out mask of the wrong size.
///
/// See the module documentation for an example.
pub fn plan_team(grid: &Grid, starts: &[Cell], opts: &TeamOptions) -> Result<TeamPlan, TeamError> {
    check(grid, starts, opts)?;
    let deadline = opts
        .plan
        .deadline(Instant::now())
        .map_err(TeamError::Options)?;
    let k = starts.len();
    let (mut run, split, depth) = TeamRun::new(grid, starts, opts, deadline);
    // first balanced with quick plans (greedy walks, about linear time), then planned
    // at the effort asked for, the longest walk's area shrunk round by round
    let (split, depth) = if opts.plan.effort != Effort::Fast && k > 1 {
        let (s, d, quick) = run.balanced(split, depth, Effort::Fast, QUICK_ROUNDS, false)?;
        if run.timings.time_limit_reached || run.deadline.is_some_and(|d| Instant::now() >= d) {
            run.timings.time_limit_reached = true;
            // out of time already: the quick plans are the answer
            return Ok(run.finish(s, quick));
        }
        (s, d)
    } else {
        (split, depth)
    };
    let targeted = opts.plan.effort != Effort::Fast;
    let (split, _, plans) =
        run.balanced(split, depth, opts.plan.effort, opts.rounds(), targeted)?;
    Ok(run.finish(split, plans))
}

/// A split, the depths of its cells and the plans of its areas.
type Planned = (Split, Vec<u32>, Vec<Plan>);

/// What planning a team keeps from step to step: the map as the robots may pass it and
/// its connected parts, the map's segments, the seeds and budget of the split, and the
/// rounds and time spent so far.
struct TeamRun<'a> {
    grid: &'a Grid,
    starts: &'a [Cell],
    opts: &'a TeamOptions,
    /// The map with the keep-out blocked.
    passable: Grid,
    comps: Components,
    segments: Segments,
    seeds: Vec<Cell>,
    budget: split::Budget,
    /// The cells a targeted balancing may plan again in all: a quarter of the map or
    /// [`REPLAN_CELLS`], whichever is more.
    replan_budget: usize,
    rounds: u32,
    timings: TeamTimings,
    /// When [`PlanOptions::max_seconds`] from the start of the team plan runs out: the
    /// rounds stop there and each area's plan gets what is left.
    deadline: Option<Instant>,
}

impl<'a> TeamRun<'a> {
    /// The run's context, with the first split (from the chosen seeds) and its depths.
    fn new(
        grid: &'a Grid,
        starts: &'a [Cell],
        opts: &'a TeamOptions,
        deadline: Option<Instant>,
    ) -> (Self, Split, Vec<u32>) {
        let zones = Zones {
            keepout: opts.keepout.clone(),
            ..Zones::default()
        };
        let passable = zones.passable(grid);
        let comps = Components::new(&passable);
        let mut timings = TeamTimings::default();
        let segments = boustro_decompose::decompose(grid);

        let t = Instant::now();
        let (seeds, split, depth) = choose_seeds(&passable, starts, opts.plan.connectivity);
        let budget = split::Budget::full(&passable);
        timings.split += t.elapsed();

        let cells_total: usize = (0..grid.len())
            .filter(|&i| passable.is_free_index(i))
            .count();
        let replan_budget = (cells_total / 4).max(REPLAN_CELLS);
        let run = TeamRun {
            grid,
            starts,
            opts,
            passable,
            comps,
            segments,
            seeds,
            budget,
            replan_budget,
            rounds: 0,
            timings,
            deadline,
        };
        (run, split, depth)
    }

    /// The size of the connected part of the passable map that holds `s`.
    fn part_size(&self, s: Cell) -> usize {
        let label = self.comps.label(&self.passable, s) as usize;
        self.comps
            .sizes()
            .get(label.wrapping_sub(1))
            .copied()
            .unwrap_or(0)
    }

    /// Plan every area at `effort` (reusing the plans of areas that did not change).
    fn plan_areas(
        &self,
        split: &Split,
        old: Option<(&Split, &[Plan])>,
        effort: Effort,
    ) -> Result<Vec<Plan>, TeamError> {
        let at = TeamOptions {
            plan: PlanOptions {
                effort,
                ..self.opts.plan.clone()
            },
            ..self.opts.clone()
        };
        (0..self.starts.len())
            .into_par_iter()
            .map(|i| {
                let same = old.is_some_and(|(s, _)| same_area(s, split, i));
                if let Some((_, plans)) = old.filter(|_| same) {
                    return Ok(plans[i].clone());
                }
                let start = self.starts[i];
                let whole = split.sizes[i] == self.part_size(start);
                // each plan gets the time left of the team's limit when it begins (more
                // robots than threads begin one after another)
                let timed;
                let at = match self.deadline {
                    None => &at,
                    Some(d) => {
                        let left = d.saturating_duration_since(Instant::now()).as_secs_f64();
                        timed = TeamOptions {
                            plan: PlanOptions {
                                max_seconds: Some(left),
                                ..at.plan.clone()
                            },
                            ..at.clone()
                        };
                        &timed
                    }
                };
                let mut plan = plan_area(self.grid, split, i, start, whole, at, &self.segments)
                    .map_err(|source| TeamError::Plan { robot: i, source })?;
                // (the options as given, not the time that was left)
                plan.options.max_seconds = self.opts.plan.max_seconds;
                Ok(plan)
            })
            .collect()
    }

    /// Plan the split at `effort`, then re-balance with the planned lengths and plan the
    /// changed areas again, up to `max` plans in all, keeping a round only if it is
    /// better; `targeted`: cells move only out of the longest walk's area, a round that
    /// does not pay is tried again with half the moves, and rounds go on while the areas
    /// planned again hold less than a quarter of the map or [`REPLAN_CELLS`] (so a round
    /// costs a few areas' plans, not all of them).
    fn balanced(
        &mut self,
        split: Split,
        depth: Vec<u32>,
        effort: Effort,
        max: u32,
        targeted: bool,
    ) -> Result<Planned, TeamError> {
        let k = self.starts.len();
        let t = Instant::now();
        let mut best = (split, depth, Vec::new());
        best.2 = self.plan_areas(&best.0, None, effort)?;
        self.timings.plan += t.elapsed();
        self.rounds += 1;
        let mut replanned = 0;
        // cells that may move in a round: all that balance the costs, then half as many
        // after a round that did not pay
        let mut moves = usize::MAX;
        for _ in 1..max {
            if k < 2 || (targeted && replanned >= self.replan_budget) {
                break;
            }
            if self.deadline.is_some_and(|d| Instant::now() >= d) {
                self.timings.time_limit_reached = true;
                break;
            }
            let (s, d, moved) = self.rebalance(&best, moves, targeted);
            if moved == 0 {
                break;
            }
            let changed: usize = (0..k)
                .filter(|&i| !same_area(&best.0, &s, i))
                .map(|i| s.sizes[i])
                .sum();
            replanned += changed;
            let t = Instant::now();
            let plans = self.plan_areas(&s, Some((&best.0, &best.2)), effort)?;
            self.timings.plan += t.elapsed();
            self.rounds += 1;
            let (new, old) = (score(&plans), score(&best.2));
            let better = new.0 < old.0 - 1e-9 || (new.0 <= old.0 + 1e-9 && new.1 < old.1 - 1e-9);
            if better {
                best = (s, d, plans);
                moves = usize::MAX;
            } else if targeted && moved >= 2 {
                moves = moved / 2;
            } else {
                break;
            }
        }
        Ok(best)
    }

    /// One balancing of `best`'s split, moving at most `moves` cells (with `targeted`,
    /// only out of the longest walk's area): each robot's way to its area and planned
    /// length per cell of it are its estimated costs. The new split, its depths and the
    /// cells moved.
    fn rebalance(
        &mut self,
        best: &Planned,
        moves: usize,
        targeted: bool,
    ) -> (Split, Vec<u32>, usize) {
        let (split, depth, plans) = best;
        let costs = planned_costs(self.grid, plans, split);
        let longest = (0..self.starts.len()).max_by(|&a, &b| {
            plans[a]
                .length()
                .total_cmp(&plans[b].length())
                .then(b.cmp(&a))
        });
        let giver = if targeted { longest } else { None };
        let t = Instant::now();
        let (mut s, mut d) = (split.clone(), depth.clone());
        let limited = split::Budget {
            moves,
            ..self.budget
        };
        let moved = split::balance(
            &self.passable,
            &mut s,
            &mut d,
            &self.seeds,
            &costs,
            limited,
            giver,
        );
        self.timings.split += t.elapsed();
        (s, d, moved)
    }

    /// The team plan of the final split and its plans.
    fn finish(self, split: Split, plans: Vec<Plan>) -> TeamPlan {
        let (grid, opts) = (self.grid, self.opts);
        let unreachable = (0..grid.len())
            .filter(|&i| self.passable.is_free_index(i) && split.area_of[i] == NO_ROBOT)
            .map(|i| grid.cell(i))
            .collect();
        let bound = team_lower_bound(grid, self.starts, opts.plan.connectivity, &opts.rules());
        let mut timings = self.timings;
        timings.time_limit_reached |= plans.iter().any(|p| p.timings.time_limit_reached);
        TeamPlan {
            seeds: self.seeds,
            robots: plans,
            split,
            unreachable,
            bound,
            options: opts.clone(),
            rounds: self.rounds,
            timings,
        }
    }
}

/// A team's score: its longest walk, then the sum of its walks.
fn score(plans: &[Plan]) -> (f64, f64) {
    let lengths: Vec<f64> = plans.iter().map(Plan::length).collect();
    (
        lengths.iter().copied().fold(0.0, f64::max),
        lengths.iter().sum::<f64>(),
    )
}

/// Each robot's estimated costs from its plan: its way to its area (the walk before its
/// first cover waypoint) as the offset, the rest of its length per cell of its area.
fn planned_costs(grid: &Grid, plans: &[Plan], split: &Split) -> split::Costs {
    let fixed = |x: f64| (x * split::UNIT as f64).round() as u64;
    let mut costs = split::Costs::unit(plans.len());
    for (i, p) in plans.iter().enumerate() {
        let cover = p.cover_flags(grid);
        let first = cover.iter().position(|&c| c).unwrap_or(0);
        let way: f64 = p.path.cells[..=first.min(p.path.cells.len().saturating_sub(1))]
            .windows(2)
            .map(|w| w[0].euclidean(w[1]))
            .fold(0.0, |a, b| a + b);
        let rest = (p.length() - way).max(0.0);
        costs.offset[i] = fixed(way);
        costs.per_cell[i] = fixed(rest / split.sizes[i].max(1) as f64).max(1);
    }
    costs
}

/// The cells the areas grow from, with the split grown from them: the starts, unless
/// the starts are bunched together in one connected part of the map so that growing
/// from them walls most robots in (a depot: the areas of robots in one room share its
/// one door, and the costliest area is a tenth above the mean). Then also `k` cells spread over that part (the first robot's start first,
/// each next the farthest from those so far), each robot given the nearest one left
/// (pairs by increasing distance) and its way there as the offset of its cost; those are
/// taken when their split's costliest area is at least a tenth cheaper.
fn choose_seeds(
    passable: &Grid,
    starts: &[Cell],
    conn: Connectivity,
) -> (Vec<Cell>, Split, Vec<u32>) {
    let k = starts.len();
    let (split_a, depth_a) = split::split_with(passable, starts, &split::Costs::unit(k));
    let worst = |s: &Split, c: &split::Costs| {
        (0..k)
            .map(|r| c.offset[r] + s.sizes[r] as u64 * c.per_cell[r])
            .max()
            .unwrap_or(0)
    };
    let worst_a = worst(&split_a, &split::Costs::unit(k));
    let mean_a = split_a.sizes.iter().sum::<usize>() as u64 * split::UNIT / k.max(1) as u64;
    let reach = boustro_grid::components::reachable(passable, starts[0]);
    let one_part = starts.iter().all(|&s| reach[passable.index(s)]);
    // starts that grow balanced areas are kept as they are
    if k < 2 || !one_part || 10 * worst_a <= 11 * mean_a {
        return (starts.to_vec(), split_a, depth_a);
    }
    let spread = farthest_points(passable, starts[0], k, conn);
    if spread.len() < k {
        return (starts.to_vec(), split_a, depth_a);
    }
    // every robot's distance to every spread cell
    let mut pairs: Vec<(Length, usize, usize)> = Vec::with_capacity(k * k);
    for (r, &s) in starts.iter().enumerate() {
        let dist = distances(passable, &[s], conn);
        for (j, &c) in spread.iter().enumerate() {
            let d = dist[passable.index(c)].unwrap_or(Length::new(u64::MAX / 4, 0));
            pairs.push((d, r, j));
        }
    }
    pairs.sort();
    let mut seed_of: Vec<Option<(usize, Length)>> = vec![None; k];
    let mut taken = vec![false; k];
    for (d, r, j) in pairs {
        if seed_of[r].is_none() && !taken[j] {
            seed_of[r] = Some((j, d));
            taken[j] = true;
        }
    }
    let mut seeds = Vec::with_capacity(k);
    let mut costs = split::Costs::unit(k);
    for (r, s) in seed_of.iter().enumerate() {
        let Some((j, d)) = *s else {
            return (starts.to_vec(), split_a, depth_a);
        };
        seeds.push(spread[j]);
        costs.offset[r] = (d.to_f64() * split::UNIT as f64).round() as u64;
    }
    let (split_b, depth_b) = split::split_with(passable, &seeds, &costs);
    if 10 * (worst(&split_b, &costs) as u128) < 9 * (worst_a as u128) {
        (seeds, split_b, depth_b)
    } else {
        (starts.to_vec(), split_a, depth_a)
    }
}

/// Shortest legal walk lengths from the nearest of `from` to every cell (`None`: not
/// reached).
fn distances(grid: &Grid, from: &[Cell], conn: Connectivity) -> Vec<Option<Length>> {
    let mut dist: Vec<Option<Length>> = vec![None; grid.len()];
    let mut heap = BinaryHeap::new();
    for &s in from {
        dist[grid.index(s)] = Some(Length::ZERO);
        heap.push(Reverse((Length::ZERO, grid.index(s))));
    }
    relax(grid, conn, &mut dist, &mut heap);
    dist
}

/// Dijkstra from what `heap` holds, lowering `dist` where shorter.
fn relax(
    grid: &Grid,
    conn: Connectivity,
    dist: &mut [Option<Length>],
    heap: &mut BinaryHeap<Reverse<(Length, usize)>>,
) {
    while let Some(Reverse((d, i))) = heap.pop() {
        if dist[i] != Some(d) {
            continue;
        }
        for (n, step) in grid.neighbours(grid.cell(i), conn) {
            let j = grid.index(n);
            let nd = d + step;
            if dist[j].is_none_or(|old| nd < old) {
                dist[j] = Some(nd);
                heap.push(Reverse((nd, j)));
            }
        }
    }
}

/// Up to `k` cells of the part of the map `first` is in: `first`, then each time the
/// cell farthest from those so far (ties to the first row-major).
fn farthest_points(grid: &Grid, first: Cell, k: usize, conn: Connectivity) -> Vec<Cell> {
    let reach = boustro_grid::components::reachable(grid, first);
    let mut dist: Vec<Option<Length>> = vec![None; grid.len()];
    let mut points = vec![first];
    let mut heap = BinaryHeap::new();
    while points.len() < k {
        let Some(&s) = points.last() else { break };
        // distances from the newest point, where nearer than the older ones
        dist[grid.index(s)] = Some(Length::ZERO);
        heap.push(Reverse((Length::ZERO, grid.index(s))));
        relax(grid, conn, &mut dist, &mut heap);
        let far = (0..grid.len())
            .filter(|&i| reach[i])
            .filter_map(|i| dist[i].map(|d| (d, Reverse(i))))
            .max();
        match far {
            Some((d, Reverse(i))) if d > Length::ZERO => points.push(grid.cell(i)),
            _ => break,
        }
    }
    points
}

/// Robot `robot`'s plan: [`plan_with_zones`] with its area as the region and the
/// keep-out, on the rectangle around its area (transit may cross any free cell in it;
/// the area is connected, so all of it is reached inside); the whole map when the area is
/// the whole connected part of the map (then without a region, as a single robot's
/// plan). The plan comes back in the map's cells, with the map's segments.
fn plan_area(
    grid: &Grid,
    split: &Split,
    robot: usize,
    start: Cell,
    whole: bool,
    opts: &TeamOptions,
    segments: &Segments,
) -> Result<Plan, PlanError> {
    let mask = split.mask(robot);
    if whole {
        let z = Zones {
            keepout: opts.keepout.clone(),
            ..Zones::default()
        };
        return plan_with_zones(grid, start, &opts.planner, &opts.plan, &z);
    }
    let (mut r0, mut c0, mut r1, mut c1) = (start.row, start.col, start.row, start.col);
    // a robot that starts outside its area: a way there lies inside the rectangle too
    let way = if mask[grid.index(start)] {
        Vec::new()
    } else {
        way_to(grid, opts.keepout.as_deref(), start, &mask)
    };
    let cells = mask
        .iter()
        .enumerate()
        .filter(|(_, m)| **m)
        .map(|(i, _)| grid.cell(i))
        .chain(way);
    for c in cells {
        (r0, c0, r1, c1) = (r0.min(c.row), c0.min(c.col), r1.max(c.row), c1.max(c.col));
    }
    let mut sub = Grid::new(r1 - r0 + 1, c1 - c0 + 1);
    let mut region = vec![false; sub.len()];
    let mut keepout = opts.keepout.as_ref().map(|_| vec![false; sub.len()]);
    for r in r0..=r1 {
        for c in c0..=c1 {
            let i = grid.index(Cell::new(r, c));
            let local = Cell::new(r - r0, c - c0);
            let j = sub.index(local);
            sub.set_free(local, grid.is_free_index(i));
            region[j] = mask[i];
            if let (Some(k), Some(full)) = (keepout.as_mut(), opts.keepout.as_ref()) {
                k[j] = full[i];
            }
        }
    }
    let z = Zones {
        region: Some(region),
        keepout,
        stay_inside: false,
    };
    let local_start = Cell::new(start.row - r0, start.col - c0);
    let opts_here = PlanOptions {
        end: None,
        ..opts.plan.clone()
    };
    let p = plan_with_zones(&sub, local_start, &opts.planner, &opts_here, &z)?;
    let back = |c: Cell| Cell::new(c.row + r0, c.col + c0);
    let mut path = p.path.clone();
    path.start = back(path.start);
    for c in &mut path.cells {
        *c = back(*c);
    }
    // the sweep order in the map's segments (the segment holding each sweep's first
    // cell: the rectangle may cut a row segment of the map)
    let visits = p
        .order
        .visits
        .iter()
        .filter_map(|v| {
            let seg = p
                .segments
                .as_slice()
                .get((v.segment as usize).checked_sub(1)?)?;
            let id = segments.at(back(Cell::new(seg.row, seg.start)))?.id;
            Some(boustro_sequence::Visit {
                segment: id,
                direction: v.direction,
            })
        })
        .collect();
    Ok(Plan {
        planner: p.planner,
        options: p.options,
        path,
        segments: segments.clone(),
        order: boustro_sequence::Order { visits },
        unreachable: p.unreachable.iter().map(|&c| back(c)).collect(),
        unreachable_segments: Vec::new(),
        timings: p.timings,
        zones: Zones {
            region: Some(mask),
            keepout: opts.keepout.clone(),
            stay_inside: false,
        },
    })
}

/// A shortest four-connected way from `start` to the nearest cell `target` marks, over
/// free cells outside the keep-out (empty if there is none).
fn way_to(grid: &Grid, keepout: Option<&[bool]>, start: Cell, target: &[bool]) -> Vec<Cell> {
    let ok = |i: usize| grid.is_free_index(i) && keepout.is_none_or(|k| !k[i]);
    let mut parent = vec![usize::MAX; grid.len()];
    let s = grid.index(start);
    parent[s] = s;
    let mut queue = std::collections::VecDeque::from([s]);
    while let Some(i) = queue.pop_front() {
        if target[i] {
            let mut way = vec![grid.cell(i)];
            let mut j = i;
            while parent[j] != j {
                j = parent[j];
                way.push(grid.cell(j));
            }
            return way;
        }
        for (n, _) in grid.neighbours(grid.cell(i), Connectivity::Four) {
            let j = grid.index(n);
            if parent[j] == usize::MAX && ok(j) {
                parent[j] = i;
                queue.push_back(j);
            }
        }
    }
    Vec::new()
}

/// True if robot `i` has the same area in both splits.
fn same_area(a: &Split, b: &Split, i: usize) -> bool {
    let r = i as u32;
    a.sizes[i] == b.sizes[i]
        && a.area_of
            .iter()
            .zip(&b.area_of)
            .all(|(&x, &y)| (x == r) == (y == r))
}

/// Check the starts and options before any planning.
fn check(grid: &Grid, starts: &[Cell], opts: &TeamOptions) -> Result<(), TeamError> {
    if starts.is_empty() {
        return Err(TeamError::NoRobots);
    }
    if opts.plan.end.is_some() && !opts.plan.return_home {
        return Err(TeamError::Unsupported {
            what: "a fixed end",
            expected: "no end, or every robot back at its start with return_home",
        });
    }
    planner_named(&opts.planner).map_err(TeamError::Options)?;
    if let Some(k) = &opts.keepout
        && k.len() != grid.len()
    {
        return Err(TeamError::Options(PlanError::MaskSize {
            what: "keep-out",
            len: k.len(),
            cells: grid.len(),
        }));
    }
    if grid.free_count() == 0 {
        return Err(TeamError::Options(PlanError::NoFreeCell));
    }
    let mut seen = std::collections::BTreeMap::new();
    for (robot, &s) in starts.iter().enumerate() {
        check_start(grid, s).map_err(|source| TeamError::Start { robot, source })?;
        if opts.rules().keepout.is_some_and(|k| k[grid.index(s)]) {
            return Err(TeamError::Start {
                robot,
                source: PlanError::StartKeptOut { start: s },
            });
        }
        if let Some(&first) = seen.get(&s) {
            return Err(TeamError::DuplicateStart {
                start: s,
                first,
                second: robot,
            });
        }
        seen.insert(s, robot);
    }
    Ok(())
}
