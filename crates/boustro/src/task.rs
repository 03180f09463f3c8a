//! Zones of a task: which cells to cover (a region), which never to enter (keep-out),
//! and whether transit may leave the region; planned by every planner alike.
//!
//! Keep-out cells (and, with [`Zones::stay_inside`], the cells outside the region) are
//! taken out of the map before any planner sees it, so no planner can enter them. The
//! region's cells are the *targets*: [`Planner::plan_targets`] covers them and may cross
//! the other free cells in transit. `best` does that in one tour search; the other
//! planners cover the region's connected parts one after another, nearest first
//! ([`by_parts`]), each with their own walk.

use crate::plan::{Plan, PlanError, PlanOptions, Planner, StageTimings, check_start};
use boustro_astar::AStar;
use boustro_decompose::decompose;
use boustro_grid::components::reachable;
use boustro_grid::path::{CoveragePath, LegKind, TransitionKind};
use boustro_grid::{Cell, Connectivity, Grid};
use boustro_metrics::Rules;
use boustro_sequence::Order;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::time::Instant;

/// What to cover and where the robot may go, as masks over the map's cells (row-major,
/// `grid.len()` entries each).
///
/// ```
/// use boustro::{Cell, Grid, PlanOptions, Zones, plan_with_zones};
/// let grid = Grid::from_ascii("......\n.#..#.\n......").unwrap();
/// // cover the left half, never enter column 5
/// let zones = Zones {
///     region: Some((0..grid.len()).map(|i| grid.cell(i).col < 3).collect()),
///     keepout: Some((0..grid.len()).map(|i| grid.cell(i).col == 5).collect()),
///     stay_inside: false,
/// };
/// let p = plan_with_zones(&grid, Cell::new(0, 0), "best", &PlanOptions::default(), &zones).unwrap();
/// let v = boustro::metrics::validate_with(&grid, &p.path, p.length(), &p.rules());
/// assert!(v.is_valid(), "{}", v.summary());
/// assert!(p.path.cells.iter().all(|c| c.col != 5));
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Zones {
    /// The cells to cover; `None`: every free cell reachable from the start.
    pub region: Option<Vec<bool>>,
    /// Cells never entered, not even in transit.
    pub keepout: Option<Vec<bool>>,
    /// Transit stays inside the region too.
    pub stay_inside: bool,
}

impl Zones {
    /// True when there is nothing to respect beyond the map.
    pub fn is_empty(&self) -> bool {
        self.region.is_none() && self.keepout.is_none()
    }

    /// The validator's view of these zones, with the walk's fixed end.
    pub fn rules(&self, end: Option<Cell>) -> Rules<'_> {
        Rules {
            keepout: self.keepout.as_deref(),
            region: self.region.as_deref(),
            stay_inside: self.stay_inside,
            end,
        }
    }

    /// The map as planners see it: keep-out cells (and with `stay_inside` the cells
    /// outside the region) blocked.
    pub fn passable(&self, grid: &Grid) -> Grid {
        let mut g = grid.clone();
        let rules = self.rules(None);
        for i in 0..grid.len() {
            if grid.is_free_index(i) && !rules.allows(i) {
                g.set_free(grid.cell(i), false);
            }
        }
        g
    }

    fn check(&self, grid: &Grid) -> Result<(), PlanError> {
        for (what, m) in [("region", &self.region), ("keep-out", &self.keepout)] {
            if let Some(m) = m
                && m.len() != grid.len()
            {
                return Err(PlanError::MaskSize {
                    what,
                    len: m.len(),
                    cells: grid.len(),
                });
            }
        }
        Ok(())
    }
}

/// Plan with the planner called `name` under `zones`: only the region's cells are
/// covered, keep-out cells are never entered, and with [`PlanOptions::end`] the walk
/// ends there. The plan's [`Plan::zones`] keeps the zones, so that
/// [`Plan::rules`] validates it.
///
/// See [`Zones`] for an example.
pub fn plan_with_zones(
    grid: &Grid,
    start: Cell,
    name: &str,
    opts: &PlanOptions,
    zones: &Zones,
) -> Result<Plan, PlanError> {
    plan_zones(grid, start, name, opts, zones, None)
}

/// [`plan_with_zones`] with a first-visit order to start from (used with a region).
fn plan_zones(
    grid: &Grid,
    start: Cell,
    name: &str,
    opts: &PlanOptions,
    zones: &Zones,
    hint: Option<&[Cell]>,
) -> Result<Plan, PlanError> {
    let p = crate::plan::planner_named(name)?;
    zones.check(grid)?;
    // the straight-transition baselines cross whatever lies between their segments
    let fenced = zones.keepout.is_some() || (zones.stay_inside && zones.region.is_some());
    if fenced && !p.legal_steps() {
        return Err(PlanError::CannotKeepOut {
            name: p.name().to_string(),
        });
    }
    check_start(grid, start)?;
    let rules = zones.rules(None);
    if !rules.allows(grid.index(start)) {
        return Err(
            if zones.keepout.as_ref().is_some_and(|k| k[grid.index(start)]) {
                PlanError::StartKeptOut { start }
            } else {
                PlanError::StartOutsideRegion { start }
            },
        );
    }
    let g = zones.passable(grid);
    if let Some(end) = opts.end.filter(|_| !opts.return_home) {
        check_end(grid, &g, start, end)?;
    }
    let mut plan = match &zones.region {
        None => p.plan(&g, start, opts)?,
        Some(region) => {
            let reach = reachable(&g, start);
            let targets: Vec<bool> = (0..g.len())
                .map(|i| region[i] && g.is_free_index(i))
                .collect();
            let mut plan = p.plan_targets(&g, start, &targets, hint, opts)?;
            plan.unreachable = (0..g.len())
                .filter(|&i| targets[i] && !reach[i])
                .map(|i| g.cell(i))
                .collect();
            plan
        }
    };
    plan.zones = zones.clone();
    Ok(plan)
}

/// The end must be a free cell of the map, outside the keep-out, reachable from the
/// start.
pub(crate) fn check_end(
    grid: &Grid,
    passable: &Grid,
    start: Cell,
    end: Cell,
) -> Result<(), PlanError> {
    if !grid.contains(end) {
        return Err(PlanError::EndOutside {
            end,
            rows: grid.rows(),
            cols: grid.cols(),
        });
    }
    if !grid.is_free(end) {
        return Err(PlanError::EndBlocked { end });
    }
    if !passable.is_free(end) || !reachable(passable, start)[grid.index(end)] {
        return Err(PlanError::EndUnreachable { end });
    }
    Ok(())
}

/// [`Planner::plan_targets`] for any planner: the connected parts of the cells to cover,
/// nearest first (breadth-first from where the walk is), each reached by a shortest path
/// and covered by the planner's own walk on that part alone; then the way to the end
/// (or home).
pub(crate) fn by_parts<P: Planner + ?Sized>(
    p: &P,
    grid: &Grid,
    start: Cell,
    targets: &[bool],
    opts: &PlanOptions,
) -> Result<Plan, PlanError> {
    check_start(grid, start)?;
    let t0 = Instant::now();
    let reach = reachable(grid, start);
    let part = parts(grid, |i| reach[i] && targets.get(i) == Some(&true));
    let mut done = vec![false; part.sizes.len()];
    let mut path = CoveragePath::new(start, opts.connectivity);
    let mut search = AStar::new(grid, opts.connectivity).with_heuristic(opts.heuristic);
    let mut route = Vec::new();
    let sub_opts = PlanOptions {
        return_home: false,
        end: None,
        ..opts.clone()
    };
    let mut sequence = std::time::Duration::ZERO;
    let mut time_limit_reached = false;
    loop {
        let here = path.end();
        let Some(entry) = nearest(grid, here, |i| {
            part.of[i] != NONE && !done[part.of[i] as usize]
        }) else {
            break;
        };
        let k = part.of[grid.index(entry)];
        done[k as usize] = true;
        if entry != here {
            transit(&mut search, here, entry, &mut route)?;
            path.push_leg(
                LegKind::Transition {
                    kind: TransitionKind::AStar,
                },
                &route,
            );
        }
        // the part alone, on the rectangle around it
        let (r0, c0, r1, c1) = part.bounds[k as usize];
        let mut sub = Grid::new(r1 - r0 + 1, c1 - c0 + 1);
        for r in r0..=r1 {
            for c in c0..=c1 {
                let on = part.of[grid.index(Cell::new(r, c))] == k;
                sub.set_free(Cell::new(r - r0, c - c0), on);
            }
        }
        let local = Cell::new(entry.row - r0, entry.col - c0);
        let sub_plan = p.plan(&sub, local, &sub_opts)?;
        sequence += sub_plan.timings.sequence;
        time_limit_reached |= sub_plan.timings.time_limit_reached;
        for leg in &sub_plan.path.legs {
            let cells: Vec<Cell> = sub_plan
                .path
                .leg_cells(leg)
                .iter()
                .map(|c| Cell::new(c.row + r0, c.col + c0))
                .collect();
            path.push_leg(leg.kind, &cells);
        }
    }
    if let Some(goal) = opts.goal(start) {
        let here = path.end();
        if goal != here {
            transit(&mut search, here, goal, &mut route)?;
            path.push_leg(
                LegKind::Transition {
                    kind: TransitionKind::AStar,
                },
                &route,
            );
        }
    }
    let elapsed = t0.elapsed();
    Ok(Plan {
        planner: p.name().to_string(),
        options: opts.clone(),
        path,
        segments: decompose(grid),
        order: Order::default(),
        unreachable: Vec::new(),
        unreachable_segments: Vec::new(),
        timings: StageTimings {
            decompose: std::time::Duration::ZERO,
            sequence,
            transitions: elapsed.saturating_sub(sequence),
            time_limit_reached,
        },
        zones: Zones::default(),
    })
}

fn transit(
    search: &mut AStar<'_>,
    from: Cell,
    to: Cell,
    route: &mut Vec<Cell>,
) -> Result<(), PlanError> {
    let found = search.route_into(from, to, route).ok().flatten().is_some();
    if found {
        Ok(())
    } else {
        Err(PlanError::Disconnected { from, to })
    }
}

const NONE: u32 = u32::MAX;

/// Connected parts (four-connected, which is eight-connected reachability without
/// corner cutting) of the cells `member` marks.
struct Parts {
    /// The part of each cell (`NONE` if not a member).
    of: Vec<u32>,
    sizes: Vec<usize>,
    /// `(row0, col0, row1, col1)` of each part.
    bounds: Vec<(u32, u32, u32, u32)>,
}

fn parts(grid: &Grid, member: impl Fn(usize) -> bool) -> Parts {
    let mut of = vec![NONE; grid.len()];
    let mut sizes = Vec::new();
    let mut bounds = Vec::new();
    let mut stack = Vec::new();
    for i in 0..grid.len() {
        if of[i] != NONE || !member(i) {
            continue;
        }
        let k = sizes.len() as u32;
        let c = grid.cell(i);
        let mut b = (c.row, c.col, c.row, c.col);
        let mut size = 0;
        of[i] = k;
        stack.push(i);
        while let Some(j) = stack.pop() {
            size += 1;
            let c = grid.cell(j);
            b = (
                b.0.min(c.row),
                b.1.min(c.col),
                b.2.max(c.row),
                b.3.max(c.col),
            );
            for (n, _) in grid.neighbours(c, Connectivity::Four) {
                let m = grid.index(n);
                if of[m] == NONE && member(m) {
                    of[m] = k;
                    stack.push(m);
                }
            }
        }
        sizes.push(size);
        bounds.push(b);
    }
    Parts { of, sizes, bounds }
}

/// The cell nearest to `from` in steps (breadth-first over the free cells, four
/// neighbours, ties to the first found) that `want` marks.
fn nearest(grid: &Grid, from: Cell, want: impl Fn(usize) -> bool) -> Option<Cell> {
    let mut seen = vec![false; grid.len()];
    let mut queue = VecDeque::new();
    seen[grid.index(from)] = true;
    queue.push_back(from);
    while let Some(c) = queue.pop_front() {
        if want(grid.index(c)) {
            return Some(c);
        }
        for (n, _) in grid.neighbours(c, Connectivity::Four) {
            let m = grid.index(n);
            if !seen[m] {
                seen[m] = true;
                queue.push_back(n);
            }
        }
    }
    None
}

/// A plan over what an interrupted plan left, and what changed since.
#[derive(Clone, Debug, PartialEq)]
pub struct Replan {
    /// The new plan: it covers the cells still to cover that the robot can reach.
    pub plan: Plan,
    /// Cells that were still to cover and are still open (free, not kept out).
    pub remaining: usize,
    /// Cells still to cover that the map now blocks (new obstacles) or a keep-out zone
    /// forbids, row-major.
    pub newly_blocked: Vec<Cell>,
}

/// What an interrupted plan leaves: masks row-major over the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leftover<'a> {
    /// The cells the earlier plan covers (its cover waypoints).
    pub to_cover: &'a [bool],
    /// The cells covered before the interruption.
    pub covered: &'a [bool],
    /// The earlier walk from where it stopped on (may be empty): `best` starts its
    /// search from this order too, so the rest is never much worse than replaying it.
    pub ahead: &'a [Cell],
}

/// Plan the rest of an interrupted coverage: the cells of `left.to_cover` not in
/// `left.covered`, on `grid` (the map now, maybe with new obstacles), from `start`
/// (where the robot is), under `zones` (whose region, if any, further limits what is
/// covered). Cells still to cover that are now blocked are reported in
/// [`Replan::newly_blocked`]; free ones the robot can no longer reach in
/// [`Plan::unreachable`].
///
/// ```
/// use boustro::{Cell, Grid, Leftover, PlanOptions, Zones, plan_default, replan};
/// let grid = Grid::from_ascii("....\n....\n....").unwrap();
/// let first = plan_default(&grid, Cell::new(0, 0), &PlanOptions::default()).unwrap();
/// // the robot drove half of the walk, then a box appeared where the walk ends
/// let half = first.path.cells.len() / 2;
/// let mut covered = vec![false; grid.len()];
/// for c in &first.path.cells[..half] {
///     covered[grid.index(*c)] = true;
/// }
/// let boxed = *first.path.cells.last().unwrap();
/// let mut now = grid.clone();
/// now.set_free(boxed, false);
/// let to_cover = vec![true; grid.len()];
/// let here = first.path.cells[half - 1];
/// let left = Leftover { to_cover: &to_cover, covered: &covered, ahead: &first.path.cells[half..] };
/// let r = replan(&now, &left, here, "best", &PlanOptions::default(), &Zones::default()).unwrap();
/// assert_eq!(r.plan.path.start, here);
/// let v = boustro::metrics::validate_with(&now, &r.plan.path, r.plan.length(), &r.plan.rules());
/// assert!(v.is_valid(), "{}", v.summary());
/// assert_eq!(r.newly_blocked, vec![boxed]);
/// assert_eq!(r.remaining + 1 + covered.iter().filter(|&&c| c).count(), grid.len());
/// ```
pub fn replan(
    grid: &Grid,
    left: &Leftover<'_>,
    start: Cell,
    name: &str,
    opts: &PlanOptions,
    zones: &Zones,
) -> Result<Replan, PlanError> {
    let (to_cover, covered) = (left.to_cover, left.covered);
    for (what, m) in [("to-cover", to_cover), ("covered", covered)] {
        if m.len() != grid.len() {
            return Err(PlanError::MaskSize {
                what,
                len: m.len(),
                cells: grid.len(),
            });
        }
    }
    zones.check(grid)?;
    let still = |i: usize| to_cover[i] && !covered[i] && zones.region.as_ref().is_none_or(|r| r[i]);
    // blocked now: by the map, or by a keep-out zone
    let open = |i: usize| grid.is_free_index(i) && !zones.keepout.as_ref().is_some_and(|k| k[i]);
    let newly_blocked: Vec<Cell> = (0..grid.len())
        .filter(|&i| still(i) && !open(i))
        .map(|i| grid.cell(i))
        .collect();
    let region: Vec<bool> = (0..grid.len()).map(|i| still(i) && open(i)).collect();
    let hint = Some(left.ahead);
    let remaining = region.iter().filter(|&&b| b).count();
    // transit may cross covered cells; with `stay_inside`, only the user's region's
    let inside = zones.stay_inside.then_some(zones.region.as_ref()).flatten();
    let rest = Zones {
        region: Some(region),
        keepout: zones.keepout.clone(),
        stay_inside: false,
    };
    let plan = match inside {
        None => plan_zones(grid, start, name, opts, &rest, hint)?,
        Some(r) => {
            let mut g = grid.clone();
            for i in (0..grid.len()).filter(|&i| !r[i]) {
                g.set_free(grid.cell(i), false);
            }
            let mut plan = plan_zones(&g, start, name, opts, &rest, hint)?;
            // checked on the map as it is, the cells outside the region are kept out
            let mut keepout = rest
                .keepout
                .clone()
                .unwrap_or_else(|| vec![false; grid.len()]);
            for (k, &inside) in keepout.iter_mut().zip(r) {
                *k |= !inside;
            }
            plan.zones.keepout = Some(keepout);
            plan
        }
    };
    Ok(Replan {
        plan,
        remaining,
        newly_blocked,
    })
}
