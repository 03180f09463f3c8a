//! Turning a visiting order into a walk: sweeps joined by transitions.

use crate::plan::{PlanError, PlanOptions};
use boustro_astar::{AStar, Heuristic};
use boustro_decompose::Segments;
use boustro_grid::line::line_walk_into;
use boustro_grid::path::{CoveragePath, LegKind, TransitionKind};
use boustro_grid::{Cell, Connectivity, Grid};
use boustro_sequence::{Direction, Order, entry};

/// How a planner joins the end of one sweep to the start of the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransitionPolicy {
    /// The paper's Section 2.4: one step if adjacent, else along the straight line if it
    /// is free ("direct"), else the A* path.
    Paper,
    /// One step if adjacent, else always the A* path.
    AStar,
    /// One step if adjacent, else the straight line whatever it crosses (the baselines'
    /// "straight-line transitions"; each one through an obstacle is a collision).
    Straight,
}

/// Transitions made with a reusable A* searcher and reusable cell buffers.
pub(crate) struct Transitions<'g> {
    grid: &'g Grid,
    conn: Connectivity,
    search: Option<AStar<'g>>,
    heuristic: Heuristic,
    /// The orthogonal chain of the last line walked (reused).
    chain: Vec<Cell>,
}

impl<'g> Transitions<'g> {
    pub(crate) fn new(grid: &'g Grid, conn: Connectivity, heuristic: Heuristic) -> Self {
        Transitions {
            grid,
            conn,
            search: None,
            heuristic,
            chain: Vec::new(),
        }
    }

    fn astar(&mut self, from: Cell, to: Cell, cells: &mut Vec<Cell>) -> Result<(), PlanError> {
        let (grid, conn, heuristic) = (self.grid, self.conn, self.heuristic);
        let search = self
            .search
            .get_or_insert_with(|| AStar::new(grid, conn).with_heuristic(heuristic));
        match search.route_into(from, to, cells) {
            Ok(Some(_)) => Ok(()),
            _ => Err(PlanError::Disconnected { from, to }),
        }
    }

    /// The kind of a transition from `from` to `to` (both free), its cells written into
    /// `cells`; `None` if they are the same cell.
    pub(crate) fn make_into(
        &mut self,
        from: Cell,
        to: Cell,
        policy: TransitionPolicy,
        cells: &mut Vec<Cell>,
    ) -> Result<Option<TransitionKind>, PlanError> {
        cells.clear();
        if from == to {
            return Ok(None);
        }
        if self.grid.can_step(from, to, self.conn) {
            cells.extend_from_slice(&[from, to]);
            return Ok(Some(TransitionKind::Adjacent));
        }
        Ok(Some(match policy {
            TransitionPolicy::Paper => {
                if line_walk_into(
                    self.grid,
                    from,
                    to,
                    self.conn,
                    Some(self.grid),
                    &mut self.chain,
                    cells,
                ) {
                    TransitionKind::Direct
                } else {
                    self.astar(from, to, cells)?;
                    TransitionKind::AStar
                }
            }
            TransitionPolicy::AStar => {
                self.astar(from, to, cells)?;
                TransitionKind::AStar
            }
            TransitionPolicy::Straight => {
                let mut walk = Vec::new();
                line_walk_into(
                    self.grid,
                    from,
                    to,
                    self.conn,
                    None,
                    &mut self.chain,
                    &mut walk,
                );
                cells.extend(walk);
                TransitionKind::Straight
            }
        }))
    }
}

/// Build the walk for a visiting order: from `start`, for each visit a transition to its
/// entry and a sweep of its segment, then (with a `goal`: the start for the return
/// home, or a dock) a transition there.
///
/// * `grid`, `segments`: the map and its decomposition.
/// * `start`: a free cell; every visited segment must be reachable from it.
/// * `order`: the visits.
/// * `policy`: how transitions are made.
/// * `opts`: connectivity and A* heuristic for the transitions, and where the walk must
///   end ([`PlanOptions::goal`]: home, a dock, or anywhere).
pub fn build_walk(
    grid: &Grid,
    segments: &Segments,
    start: Cell,
    order: &Order,
    policy: TransitionPolicy,
    opts: &PlanOptions,
) -> Result<CoveragePath, PlanError> {
    let (conn, heuristic, goal) = (opts.connectivity, opts.heuristic, opts.goal(start));
    let mut path = CoveragePath::new(start, conn);
    // room for every sweep and a few steps per transition, so the walk is not regrown
    let swept: usize = order
        .visits
        .iter()
        .filter_map(|v| segments.get(v.segment))
        .map(|s| s.len() as usize)
        .sum();
    path.cells.reserve(swept + 4 * order.visits.len() + 1);
    path.legs.reserve(2 * order.visits.len() + 1);
    let mut moves = Transitions::new(grid, conn, heuristic);
    let mut cells: Vec<Cell> = Vec::new();
    for v in &order.visits {
        let Some(seg) = segments.get(v.segment) else {
            continue;
        };
        let to = entry(seg, v.direction);
        if let Some(kind) = moves.make_into(path.end(), to, policy, &mut cells)? {
            path.push_leg(LegKind::Transition { kind }, &cells);
        }
        cells.clear();
        match v.direction {
            Direction::Normal => cells.extend(seg.cells()),
            Direction::Reverse => cells.extend(seg.cells().rev()),
        }
        path.push_leg(LegKind::Sweep { segment: seg.id }, &cells);
    }
    if let Some(goal) = goal
        && goal != path.end()
        && let Some(kind) = moves.make_into(path.end(), goal, policy, &mut cells)?
    {
        path.push_leg(LegKind::Transition { kind }, &cells);
    }
    Ok(path)
}
