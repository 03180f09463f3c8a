//! Row-segment cell decomposition: the paper's Section 2.1 (Eq. 1-2).
//!
//! Each row is scanned from left to right; a maximal run of consecutive free cells is one
//! *cell* `C_k = {(r, c) | r = r_k, c in [c_start, c_end], M(r, c) = 0}`. This crate calls
//! them [`Segment`]s (the word "cell" is taken by grid cells) and numbers them from 1 in
//! row-major order, as the paper's figures do.
//!
//! Design choices:
//! - Segments are plain values (`id`, `row`, `start`, `end`, all inclusive) kept in one
//!   vector with a per-row offset table, so finding the segment of a grid cell is a binary
//!   search within its row, and memory is 16 bytes a segment.
//! - Columns are decomposed by transposing the grid first ([`boustro_grid::Grid::transposed`]);
//!   this crate itself knows only rows, exactly as the paper does.
//!
//! ```
//! use boustro_decompose::{decompose, Segment};
//! use boustro_grid::Grid;
//! let g = Grid::from_ascii("..#..\n.....").unwrap();
//! let s = decompose(&g);
//! assert_eq!(s.as_slice(), &[
//!     Segment { id: 1, row: 0, start: 0, end: 1 },
//!     Segment { id: 2, row: 0, start: 3, end: 4 },
//!     Segment { id: 3, row: 1, start: 0, end: 4 },
//! ]);
//! ```
#![deny(missing_docs)]
// no panics on user input: library code returns errors (see docs/testing.md)
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

use boustro_grid::{Cell, Grid};
use serde::{Deserialize, Serialize};

/// One row segment: the free cells `start..=end` of row `row` (the paper's cell `C_k`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Segment {
    /// Identifier, from 1 in row-major order.
    pub id: u32,
    /// The row, `r_k`.
    pub row: u32,
    /// First column, `c_start` (inclusive).
    pub start: u32,
    /// Last column, `c_end` (inclusive).
    pub end: u32,
}

impl Segment {
    /// Number of grid cells in the segment.
    pub fn len(&self) -> u32 {
        self.end - self.start + 1
    }

    /// Always false: a segment holds at least one cell.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The left end, `(row, start)`.
    pub fn first(&self) -> Cell {
        Cell::new(self.row, self.start)
    }

    /// The right end, `(row, end)`.
    pub fn last(&self) -> Cell {
        Cell::new(self.row, self.end)
    }

    /// True if the grid cell lies in this segment.
    pub fn contains(&self, cell: Cell) -> bool {
        cell.row == self.row && cell.col >= self.start && cell.col <= self.end
    }

    /// The cells from left to right.
    pub fn cells(&self) -> impl DoubleEndedIterator<Item = Cell> + '_ {
        (self.start..=self.end).map(move |c| Cell::new(self.row, c))
    }
}

/// All segments of a grid, with a row index for lookups.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Segments {
    segments: Vec<Segment>,
    /// `row_start[r]..row_start[r + 1]` are the positions of row `r`'s segments.
    row_start: Vec<u32>,
}

/// Decompose a grid into row segments (Eq. 2 and its five steps).
///
/// 1. Scan each row from left to right.
/// 2. A free cell after a blocked one (or at the row's start) opens a segment.
/// 3. Follow the run of free cells.
/// 4. Record the range as a segment.
/// 5. Repeat for every row.
pub fn decompose(grid: &Grid) -> Segments {
    let mut segments = Vec::new();
    let mut row_start = Vec::with_capacity(grid.rows() as usize + 1);
    for row in 0..grid.rows() {
        row_start.push(segments.len() as u32);
        let mut open: Option<u32> = None;
        for col in 0..grid.cols() {
            let free = grid.is_free(Cell::new(row, col));
            match (free, open) {
                (true, None) => open = Some(col),
                (false, Some(start)) => {
                    segments.push(Segment {
                        id: segments.len() as u32 + 1,
                        row,
                        start,
                        end: col - 1,
                    });
                    open = None;
                }
                _ => {}
            }
        }
        if let Some(start) = open {
            segments.push(Segment {
                id: segments.len() as u32 + 1,
                row,
                start,
                end: grid.cols() - 1,
            });
        }
    }
    row_start.push(segments.len() as u32);
    Segments {
        segments,
        row_start,
    }
}

impl Segments {
    /// Number of segments.
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// True if there is no segment (no free cell).
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// All segments, by id (position `id - 1`).
    pub fn as_slice(&self) -> &[Segment] {
        &self.segments
    }

    /// Iterate over the segments by id.
    pub fn iter(&self) -> std::slice::Iter<'_, Segment> {
        self.segments.iter()
    }

    /// The segment with this id (from 1).
    pub fn get(&self, id: u32) -> Option<&Segment> {
        self.segments.get((id as usize).checked_sub(1)?)
    }

    /// The segments of one row, left to right.
    pub fn in_row(&self, row: u32) -> &[Segment] {
        let r = row as usize;
        match (self.row_start.get(r), self.row_start.get(r + 1)) {
            (Some(&a), Some(&b)) => &self.segments[a as usize..b as usize],
            _ => &[],
        }
    }

    /// The segment holding a grid cell, if the cell is free.
    ///
    /// ```
    /// use boustro_decompose::decompose;
    /// use boustro_grid::{Cell, Grid};
    /// let s = decompose(&Grid::from_ascii(".#..").unwrap());
    /// assert_eq!(s.at(Cell::new(0, 3)).map(|s| s.id), Some(2));
    /// assert!(s.at(Cell::new(0, 1)).is_none());
    /// ```
    pub fn at(&self, cell: Cell) -> Option<&Segment> {
        let row = self.in_row(cell.row);
        let i = row.partition_point(|s| s.end < cell.col);
        row.get(i).filter(|s| s.contains(cell))
    }

    /// Which segments `start`'s segment reaches (by id - 1; all false if `start` is no
    /// free cell): the connected components of the segment graph, two segments in
    /// consecutive rows being joined when their column ranges overlap (they then share a
    /// vertical pair of free cells), found by one sweep over pairs of rows with
    /// union-find. With the no-corner-cutting rule, eight-connected reachability equals
    /// four-connected reachability, so this serves both connectivities; it costs
    /// O(segments) in sequential memory order, not O(cells) like a flood fill.
    ///
    /// ```
    /// use boustro_decompose::decompose;
    /// use boustro_grid::{Cell, Grid};
    /// let s = decompose(&Grid::from_ascii("..#..\n..#..\n#####\n.....").unwrap());
    /// // rows 0-1 left, rows 0-1 right, row 3
    /// assert_eq!(s.reachable_from(Cell::new(1, 0)), vec![true, false, true, false, false]);
    /// ```
    pub fn reachable_from(&self, start: Cell) -> Vec<bool> {
        let segments = self;
        let rows = self.row_start.len().saturating_sub(1) as u32;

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
}

impl<'a> IntoIterator for &'a Segments {
    type Item = &'a Segment;
    type IntoIter = std::slice::Iter<'a, Segment>;
    fn into_iter(self) -> Self::IntoIter {
        self.segments.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
            let segs = decompose(&g);
            let by_segments = segs.reachable_from(start);
            let cells = boustro_grid::components::reachable(&g, start);
            for s in segs.iter() {
                prop_assert_eq!(by_segments[s.id as usize - 1], cells[g.index(s.first())], "segment {}", s.id);
            }
        }
    }

    proptest! {
        #[test]
        fn segments_partition_the_free_cells(rows in 1u32..20, cols in 1u32..20, seed in any::<u64>()) {
            let mut g = Grid::new(rows, cols);
            let mut x = seed | 1;
            for i in 0..g.len() {
                x ^= x << 13; x ^= x >> 7; x ^= x << 17;
                g.set_free(g.cell(i), x % 3 != 0);
            }
            let s = decompose(&g);
            let total: u32 = s.iter().map(|s| s.len()).sum();
            prop_assert_eq!(total as usize, g.free_count());
            for (i, seg) in s.iter().enumerate() {
                prop_assert_eq!(seg.id as usize, i + 1);
                // maximal: blocked (or border) on both sides, free inside
                prop_assert!(seg.cells().all(|c| g.is_free(c)));
                prop_assert!(seg.start == 0 || !g.is_free(Cell::new(seg.row, seg.start - 1)));
                prop_assert!(!g.is_free(Cell::new(seg.row, seg.end + 1)));
            }
            for cell in g.free_cells() {
                let seg = s.at(cell).unwrap();
                prop_assert!(seg.contains(cell));
            }
        }
    }
}
