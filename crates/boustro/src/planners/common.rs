//! What every segment-based planner does before and after choosing its order.

use crate::plan::{Plan, PlanError, PlanOptions, StageTimings, check_start};
use crate::walk::{TransitionPolicy, build_walk};
use boustro_decompose::{Segment, Segments, decompose};
use boustro_grid::{Cell, Grid};
use boustro_sequence::Order;
use std::time::Instant;

/// The map prepared for ordering: segments and which of them the start reaches.
pub(crate) struct Prepared {
    pub start: Cell,
    pub segments: Segments,
    /// Per segment (position `id - 1`): does the start reach it?
    pub reachable: Vec<bool>,
    pub decompose_time: std::time::Duration,
}

/// Which segments the start's segment reaches: the connected components of the segment
/// graph, two segments in consecutive rows being joined when their column ranges overlap
/// (they then share a vertical pair of free cells), found by one sweep over pairs of
/// rows with union-find. With the no-corner-cutting rule, eight-connected reachability
/// equals four-connected reachability, so this serves both connectivities; it costs
/// O(segments) in sequential memory order, not O(cells) like a flood fill of the grid.
fn reachable_segments(segments: &Segments, rows: u32, start: Cell) -> Vec<bool> {
    let all = segments.as_slice();
    let mut parent: Vec<u32> = (0..all.len() as u32).collect();
    fn root(parent: &mut [u32], mut k: u32) -> u32 {
        while parent[k as usize] != k {
            let up = parent[parent[k as usize] as usize];
            parent[k as usize] = up;
            k = up;
        }
        k
    }
    for row in 1..rows {
        let (above, below) = (segments.in_row(row - 1), segments.in_row(row));
        let (mut i, mut j) = (0, 0);
        while i < above.len() && j < below.len() {
            let (a, b) = (&above[i], &below[j]);
            if a.start <= b.end && b.start <= a.end {
                let (ra, rb) = (root(&mut parent, a.id - 1), root(&mut parent, b.id - 1));
                if ra != rb {
                    // the smaller index becomes the root: deterministic, and stays shallow
                    // enough with path halving
                    let (lo, hi) = (ra.min(rb), ra.max(rb));
                    parent[hi as usize] = lo;
                }
            }
            if a.end < b.end {
                i += 1;
            } else {
                j += 1;
            }
        }
    }
    let Some(first) = segments.at(start) else {
        return vec![false; all.len()];
    };
    let target = root(&mut parent, first.id - 1);
    (0..all.len() as u32)
        .map(|k| root(&mut parent, k) == target)
        .collect()
}

impl Prepared {
    pub fn new(grid: &Grid, start: Cell) -> Result<Prepared, PlanError> {
        check_start(grid, start)?;
        let started = Instant::now();
        let segments = decompose(grid);
        let reachable = reachable_segments(&segments, grid.rows(), start);
        Ok(Prepared {
            start,
            segments,
            reachable,
            decompose_time: started.elapsed(),
        })
    }

    /// True if the start reaches this segment (a segment lies in one component).
    pub fn reaches(&self, _grid: &Grid, seg: &Segment) -> bool {
        (seg.id as usize)
            .checked_sub(1)
            .and_then(|k| self.reachable.get(k))
            .copied()
            .unwrap_or(false)
    }

    /// Finish a plan: build the walk for `order` and list what is unreachable.
    pub fn finish(
        self,
        grid: &Grid,
        name: &str,
        order: Order,
        sequence_time: std::time::Duration,
        policy: TransitionPolicy,
        opts: &PlanOptions,
    ) -> Result<Plan, PlanError> {
        let start = self.start;
        let t = Instant::now();
        let path = build_walk(
            grid,
            &self.segments,
            start,
            &order,
            policy,
            opts.connectivity,
            opts.heuristic,
            opts.goal(start),
        )?;
        let transitions = t.elapsed();
        // segments are in row-major order and so are their cells
        let unreachable = self
            .segments
            .iter()
            .filter(|s| !self.reaches(grid, s))
            .flat_map(|s| s.cells())
            .collect();
        let unreachable_segments = self
            .segments
            .iter()
            .filter(|s| !self.reaches(grid, s))
            .map(|s| s.id)
            .collect();
        Ok(Plan {
            options: opts.clone(),
            planner: name.to_string(),
            path,
            segments: self.segments,
            order,
            unreachable,
            unreachable_segments,
            timings: StageTimings {
                decompose: self.decompose_time,
                sequence: sequence_time,
                transitions,
            },
            zones: Default::default(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use boustro_grid::components::reachable;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn segment_reachability_equals_flood_fill(rows in 1u32..30, cols in 1u32..30, seed in any::<u64>(), pick in any::<u32>()) {
            let mut g = Grid::new(rows, cols);
            let mut x = seed | 1;
            for i in 0..g.len() {
                x ^= x << 13; x ^= x >> 7; x ^= x << 17;
                g.set_free(g.cell(i), x % 5 >= 2);
            }
            let free: Vec<Cell> = g.free_cells().collect();
            prop_assume!(!free.is_empty());
            let start = free[pick as usize % free.len()];
            let prep = Prepared::new(&g, start).unwrap();
            let cells = reachable(&g, start);
            for s in prep.segments.iter() {
                prop_assert_eq!(prep.reaches(&g, s), cells[g.index(s.first())], "segment {}", s.id);
            }
        }
    }
}
