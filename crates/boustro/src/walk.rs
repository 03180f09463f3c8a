//! Turning a visiting order into a walk: sweeps joined by transitions.

use crate::plan::PlanError;
use boustro_astar::{AStar, Heuristic};
use boustro_decompose::Segments;
use boustro_grid::line::{line_walk, supercover};
use boustro_grid::path::{CoveragePath, LegKind, TransitionKind};
use boustro_grid::{Cell, Connectivity, Grid};
use boustro_sequence::{Order, entry, sweep};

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

/// Transitions made with a reusable A* searcher.
pub(crate) struct Transitions<'g> {
    grid: &'g Grid,
    conn: Connectivity,
    search: Option<AStar<'g>>,
    heuristic: Heuristic,
}

impl<'g> Transitions<'g> {
    pub(crate) fn new(grid: &'g Grid, conn: Connectivity, heuristic: Heuristic) -> Self {
        Transitions {
            grid,
            conn,
            search: None,
            heuristic,
        }
    }

    fn astar(&mut self, from: Cell, to: Cell) -> Result<Vec<Cell>, PlanError> {
        let (grid, conn, heuristic) = (self.grid, self.conn, self.heuristic);
        let search = self
            .search
            .get_or_insert_with(|| AStar::new(grid, conn).with_heuristic(heuristic));
        match search.route(from, to) {
            Ok(Some(r)) => Ok(r.cells),
            _ => Err(PlanError::Disconnected { from, to }),
        }
    }

    /// The cells and kind of a transition from `from` to `to` (both free), `None` if
    /// they are the same cell.
    pub(crate) fn make(
        &mut self,
        from: Cell,
        to: Cell,
        policy: TransitionPolicy,
    ) -> Result<Option<(TransitionKind, Vec<Cell>)>, PlanError> {
        if from == to {
            return Ok(None);
        }
        if self.grid.can_step(from, to, self.conn) {
            return Ok(Some((TransitionKind::Adjacent, vec![from, to])));
        }
        Ok(Some(match policy {
            TransitionPolicy::Paper => match line_walk(self.grid, from, to, self.conn) {
                Some(cells) => (TransitionKind::Direct, cells),
                None => (TransitionKind::AStar, self.astar(from, to)?),
            },
            TransitionPolicy::AStar => (TransitionKind::AStar, self.astar(from, to)?),
            TransitionPolicy::Straight => {
                (TransitionKind::Straight, straight_walk(from, to, self.conn))
            }
        }))
    }
}

/// The straight line from `from` to `to` walked cell by cell, obstacles or not: the
/// supercover's orthogonal chain, with a row move and a column move merged into one
/// diagonal move under eight-connectivity.
fn straight_walk(from: Cell, to: Cell, conn: Connectivity) -> Vec<Cell> {
    let mut chain: Vec<Cell> = Vec::new();
    for c in supercover(from, to) {
        if chain.last().is_none_or(|&l| l.manhattan(c) == 1) {
            chain.push(c);
        }
    }
    if conn == Connectivity::Four {
        return chain;
    }
    let mut walk = Vec::with_capacity(chain.len());
    let mut i = 0;
    while i < chain.len() {
        walk.push(chain[i]);
        i += if i + 2 < chain.len() && chain[i].chebyshev(chain[i + 2]) == 1 {
            2
        } else {
            1
        };
    }
    walk
}

/// Build the walk for a visiting order: from `start`, for each visit a transition to its
/// entry and a sweep of its segment, then (with `return_home`) a transition back.
///
/// * `grid`, `segments`: the map and its decomposition.
/// * `start`: a free cell; every visited segment must be reachable from it.
/// * `order`: the visits.
/// * `policy`: how transitions are made.
/// * `conn`, `heuristic`: connectivity and A* heuristic for the transitions.
#[allow(clippy::too_many_arguments)]
pub fn build_walk(
    grid: &Grid,
    segments: &Segments,
    start: Cell,
    order: &Order,
    policy: TransitionPolicy,
    conn: Connectivity,
    heuristic: Heuristic,
    return_home: bool,
) -> Result<CoveragePath, PlanError> {
    let mut path = CoveragePath::new(start, conn);
    let mut moves = Transitions::new(grid, conn, heuristic);
    for v in &order.visits {
        let Some(seg) = segments.get(v.segment) else {
            continue;
        };
        let to = entry(seg, v.direction);
        if let Some((kind, cells)) = moves.make(path.end(), to, policy)? {
            path.push_leg(LegKind::Transition { kind }, &cells);
        }
        path.push_leg(LegKind::Sweep { segment: seg.id }, &sweep(seg, v.direction));
    }
    if return_home {
        if let Some((kind, cells)) = moves.make(path.end(), start, policy)? {
            path.push_leg(LegKind::Transition { kind }, &cells);
        }
    }
    Ok(path)
}
