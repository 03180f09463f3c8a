//! The path contract shared by every planner and everything downstream.
//!
//! A [`CoveragePath`] is the walk (a list of cells, each consecutive pair one step) plus
//! the [`Leg`]s that explain it: which part sweeps which segment and which part is a
//! transition of which kind. Metrics, validation, SVG/JSON writers and collision counts
//! read only this type, so they work for any planner, ours or a peer's.

use crate::{Cell, Connectivity, Length};
use serde::{Deserialize, Serialize};

/// How a transition between two sweeps was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum TransitionKind {
    /// The next entry is one legal step from the exit.
    Adjacent,
    /// The straight line between them is free and walked along.
    Direct,
    /// A shortest safe path found by A* (the paper's Section 2.4).
    #[serde(rename = "astar")]
    AStar,
    /// A straight line walked regardless of obstacles (only the Table 4 baselines that the
    /// paper describes as "straight-line transitions" make these; each blocked cell it
    /// enters is a collision).
    Straight,
    /// A shortest path by another search (breadth-first or Dijkstra).
    Shortest,
}

impl TransitionKind {
    /// The name used in JSON and tables.
    pub fn name(self) -> &'static str {
        match self {
            TransitionKind::Adjacent => "adjacent",
            TransitionKind::Direct => "direct",
            TransitionKind::AStar => "astar",
            TransitionKind::Straight => "straight",
            TransitionKind::Shortest => "shortest",
        }
    }
}

/// What a leg of the walk does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LegKind {
    /// Sweeps (covers) the segment or cell with this id.
    Sweep {
        /// Segment id (from 1).
        segment: u32,
    },
    /// Moves between sweeps.
    Transition {
        /// How.
        kind: TransitionKind,
    },
}

/// A stretch of the walk: cells `first..=last` of [`CoveragePath::cells`].
///
/// Legs follow one another: each leg starts at the cell where the previous one ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Leg {
    /// What the leg does.
    pub kind: LegKind,
    /// Index of its first cell in the walk.
    pub first: usize,
    /// Index of its last cell in the walk.
    pub last: usize,
}

impl Leg {
    /// Number of steps in the leg (0 for a malformed leg that ends before it starts).
    pub fn steps(&self) -> usize {
        self.last.saturating_sub(self.first)
    }
}

/// A coverage walk with the legs that explain it.
///
/// ```
/// use boustro_grid::{path::{CoveragePath, LegKind}, Cell, Connectivity};
/// let mut p = CoveragePath::new(Cell::new(0, 0), Connectivity::Eight);
/// p.push_leg(LegKind::Sweep { segment: 1 }, &[Cell::new(0, 0), Cell::new(0, 1), Cell::new(0, 2)]);
/// assert_eq!(p.cells.len(), 3);
/// assert_eq!(p.length().to_f64(), 2.0);
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CoveragePath {
    /// Where the robot starts.
    pub start: Cell,
    /// The connectivity the walk is meant for.
    pub connectivity: Connectivity,
    /// The walk, starting at `start`.
    pub cells: Vec<Cell>,
    /// The legs, in order, covering the walk.
    pub legs: Vec<Leg>,
}

impl CoveragePath {
    /// An empty walk standing at `start`.
    pub fn new(start: Cell, connectivity: Connectivity) -> Self {
        CoveragePath {
            start,
            connectivity,
            cells: vec![start],
            legs: Vec::new(),
        }
    }

    /// Where the walk ends now.
    pub fn end(&self) -> Cell {
        self.cells.last().copied().unwrap_or(self.start)
    }

    /// Append a leg. `cells` must start where the walk ends now (that first cell is not
    /// repeated) and may be just that one cell, for a leg of no steps.
    pub fn push_leg(&mut self, kind: LegKind, cells: &[Cell]) {
        // a deserialised walk may have no cells at all: it stands at its start
        if self.cells.is_empty() {
            self.cells.push(self.start);
        }
        let first = self.cells.len().saturating_sub(1);
        let skip = usize::from(cells.first() == Some(&self.end()));
        self.cells
            .extend_from_slice(&cells[skip.min(cells.len())..]);
        self.legs.push(Leg {
            kind,
            first,
            last: self.cells.len().saturating_sub(1),
        });
    }

    /// The cells of a leg; empty for a leg outside the walk (a malformed path read from
    /// JSON or made by a buggy planner), never a panic.
    ///
    /// ```
    /// use boustro_grid::{path::{CoveragePath, Leg, LegKind}, Cell, Connectivity};
    /// let mut p = CoveragePath::new(Cell::new(0, 0), Connectivity::Eight);
    /// p.push_leg(LegKind::Sweep { segment: 1 }, &[Cell::new(0, 0), Cell::new(0, 1)]);
    /// assert_eq!(p.leg_cells(&p.legs[0]).len(), 2);
    /// let bad = Leg { kind: LegKind::Sweep { segment: 2 }, first: 5, last: 9 };
    /// assert!(p.leg_cells(&bad).is_empty());
    /// ```
    pub fn leg_cells(&self, leg: &Leg) -> &[Cell] {
        self.cells.get(leg.first..=leg.last).unwrap_or_default()
    }

    /// The exact length of the walk, counting each step as straight (1) or diagonal
    /// (`sqrt(2)`) by its cells. Steps longer than one cell (jumps, in peers' walks) are
    /// not counted here; see the metrics crate, which measures and reports them.
    pub fn length(&self) -> Length {
        walk_length(&self.cells)
    }
}

/// The exact length of a walk of unit steps: straight steps count 1, diagonal ones
/// `sqrt(2)`. Pairs that are not neighbours count as their octile distance.
pub fn walk_length(cells: &[Cell]) -> Length {
    let mut len = Length::ZERO;
    for w in cells.windows(2) {
        len += Length::octile(
            w[0].row.abs_diff(w[1].row) as u64,
            w[0].col.abs_diff(w[1].col) as u64,
        );
    }
    len
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_walk_without_cells_takes_legs_without_panicking() {
        // `CoveragePath` is Deserialize: its cells can arrive empty
        let mut p = CoveragePath {
            start: Cell::new(0, 0),
            connectivity: Connectivity::Four,
            cells: Vec::new(),
            legs: Vec::new(),
        };
        p.push_leg(
            LegKind::Sweep { segment: 1 },
            &[Cell::new(0, 0), Cell::new(0, 1)],
        );
        assert_eq!(p.cells, [Cell::new(0, 0), Cell::new(0, 1)]);
        let bad = Leg {
            kind: LegKind::Sweep { segment: 1 },
            first: 3,
            last: 1,
        };
        assert_eq!(bad.steps(), 0);
        assert!(p.leg_cells(&bad).is_empty());
    }
}
