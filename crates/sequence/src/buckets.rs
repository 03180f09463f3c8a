//! A bucket grid over segment end points with deletion, searched in growing rings: the
//! nearest-entry index of the greedy.

use crate::{Direction, Visit};
use boustro_decompose::Segment;
use boustro_grid::Cell;

/// Superblocks are `SUPER x SUPER` buckets; their live counts let long searches skip
/// empty regions.
const SUPER: u32 = 8;
/// Rings of buckets searched before the search moves up to superblocks.
const NEAR_RINGS: u32 = 4;

/// Nearest-entry queries over the end points of a set of segments, with deletion.
///
/// The map is cut into square buckets of `side x side` cells (`side` a power of two
/// chosen for a handful of points a bucket); each bucket keeps its live points in one
/// stretch of a flat array, and deleting swaps the point with the bucket's last live
/// one. A query scans the rings of buckets around the query point, nearest ring first,
/// and stops as soon as the next ring cannot hold a point as near as the best found: for
/// the greedy, whose next entry is almost always a few cells away, that is one or two
/// rings. Past a few rings the search continues over superblocks of `8 x 8` buckets,
/// skipping those without live points and the buckets and superblocks farther than the
/// best point found, so a long jump across an emptied region costs its area in
/// superblocks, not in buckets.
///
/// The answer is exact and deterministic: the live end point with the least squared
/// distance (an integer), ties to the lowest segment id, then the left end (normal).
#[derive(Clone, Debug)]
pub struct EndpointIndex {
    /// log2 of the bucket side in cells.
    shift: u32,
    /// Buckets per row and per column of the bucket grid.
    bucket_cols: u32,
    bucket_rows: u32,
    /// Superblocks per row and column.
    super_cols: u32,
    super_rows: u32,
    /// Points bucket by bucket, as their row and column offsets from the bucket's first
    /// cell (`row_off << 16 | col_off`: four bytes a point to scan).
    coords: Vec<u32>,
    /// Beside each point, `segment << 1 | reverse` (read only for near candidates).
    ids: Vec<u32>,
    /// Bucket `b`'s live points are at `span[b][0]..span[b][0] + span[b][1]` (first
    /// position and live count side by side: one cache line for both).
    span: Vec<[u32; 2]>,
    /// Live points per superblock.
    super_live: Vec<u32>,
    /// For each segment id, the positions of its end points in `points` (`NONE` if absent
    /// or removed).
    slots: Vec<[u32; 2]>,
    /// For each segment id, the buckets of its end points.
    buckets_of: Vec<[u32; 2]>,
    live_segments: usize,
    live_points: usize,
}

const NONE: u32 = u32::MAX;

impl EndpointIndex {
    /// Index both end points of each segment (one point for a one-cell segment).
    pub fn new<'a>(segments: impl Iterator<Item = &'a Segment>) -> Self {
        let mut raw: Vec<[u32; 3]> = Vec::new();
        let (mut max_row, mut max_col, mut max_id) = (0u32, 0u32, 0u32);
        let mut live_segments = 0;
        for s in segments {
            max_row = max_row.max(s.row);
            max_col = max_col.max(s.end);
            max_id = max_id.max(s.id);
            live_segments += 1;
            raw.push([s.row, s.start, s.id << 1]);
            if s.end != s.start {
                raw.push([s.row, s.end, (s.id << 1) | 1]);
            }
        }
        // a bucket side for about four points a bucket (at least 2, at most 1024 cells)
        let area = (max_row as u64 + 1) * (max_col as u64 + 1);
        let per_point = area / (raw.len() as u64).max(1);
        let mut shift = 1;
        while shift < 10 && (1u64 << (2 * shift)) < 4 * per_point {
            shift += 1;
        }
        let bucket_rows = (max_row >> shift) + 1;
        let bucket_cols = (max_col >> shift) + 1;
        let super_rows = bucket_rows.div_ceil(SUPER);
        let super_cols = bucket_cols.div_ceil(SUPER);
        let buckets = bucket_rows as usize * bucket_cols as usize;
        let mut len = vec![0u32; buckets];
        let bucket_of = |p: &[u32; 3]| {
            (p[0] >> shift) as usize * bucket_cols as usize + (p[1] >> shift) as usize
        };
        for p in &raw {
            len[bucket_of(p)] += 1;
        }
        let mut start = Vec::with_capacity(buckets);
        let mut at = 0u32;
        for &l in &len {
            start.push(at);
            at += l;
        }
        // counting sort into buckets, keeping the input order within a bucket
        let mut fill = start.clone();
        let mut coords = vec![0u32; raw.len()];
        let mut ids = vec![0u32; raw.len()];
        let mut slots = vec![[NONE, NONE]; max_id as usize + 1];
        let mut buckets_of = vec![[NONE, NONE]; max_id as usize + 1];
        let mut super_live = vec![0u32; super_rows as usize * super_cols as usize];
        let mask = (1u32 << shift) - 1;
        for p in raw {
            let b = bucket_of(&p);
            let pos = fill[b];
            fill[b] += 1;
            coords[pos as usize] = ((p[0] & mask) << 16) | (p[1] & mask);
            ids[pos as usize] = p[2];
            let (seg, end) = ((p[2] >> 1) as usize, (p[2] & 1) as usize);
            slots[seg][end] = pos;
            buckets_of[seg][end] = b as u32;
            let (br, bc) = (p[0] >> shift, p[1] >> shift);
            super_live[(br / SUPER) as usize * super_cols as usize + (bc / SUPER) as usize] += 1;
        }
        let live_points = coords.len();
        EndpointIndex {
            shift,
            bucket_cols,
            bucket_rows,
            super_cols,
            super_rows,
            coords,
            ids,
            span: start.iter().zip(&len).map(|(&s, &l)| [s, l]).collect(),
            super_live,
            slots,
            buckets_of,
            live_segments,
            live_points,
        }
    }

    /// Segments not yet removed.
    pub fn live_segments(&self) -> usize {
        self.live_segments
    }

    /// Remove both end points of a segment (no effect if absent or already removed).
    pub fn remove_segment(&mut self, id: u32) {
        if id as usize >= self.slots.len() {
            return;
        }
        let mut removed = false;
        for end in 0..2 {
            // the positions may move while the first end is removed: read them afresh
            let pos = self.slots[id as usize][end];
            if pos != NONE {
                let b = self.buckets_of[id as usize][end];
                self.remove_point(pos as usize, b as usize);
                self.slots[id as usize][end] = NONE;
                removed = true;
            }
        }
        if removed {
            self.live_segments -= 1;
        }
    }

    /// Remove the point at `pos`, in bucket `b`, by moving the bucket's last live point
    /// into its place.
    fn remove_point(&mut self, pos: usize, b: usize) {
        let [first, live] = self.span[b];
        let last = (first + live - 1) as usize;
        if pos != last {
            let moved = self.ids[last];
            self.coords.swap(pos, last);
            self.ids.swap(pos, last);
            self.slots[(moved >> 1) as usize][(moved & 1) as usize] = pos as u32;
        }
        self.span[b][1] -= 1;
        let (br, bc) = (b as u32 / self.bucket_cols, b as u32 % self.bucket_cols);
        self.super_live
            [(br / SUPER) as usize * self.super_cols as usize + (bc / SUPER) as usize] -= 1;
        self.live_points -= 1;
    }

    /// The live end point nearest `at` as a visit (the left end means normal, the right
    /// end reverse); ties to the lowest segment id, then normal. `None` when empty.
    pub fn nearest(&self, at: Cell) -> Option<Visit> {
        if self.live_points == 0 {
            return None;
        }
        let mut best: (u64, u32) = (u64::MAX, u32::MAX);
        let (qr, qc) = (at.row as i64, at.col as i64);
        let side = 1i64 << self.shift;
        // the query's bucket, clamped into the grid (a query may lie outside the points'
        // bounding box)
        let br = (qr >> self.shift).min(self.bucket_rows as i64 - 1);
        let bc = (qc >> self.shift).min(self.bucket_cols as i64 - 1);
        let mut done = false;
        for ring in 0..NEAR_RINGS as i64 {
            if best.0 != u64::MAX && ring_bound(qr, qc, br, bc, side, ring) > best.0 {
                done = true;
                break;
            }
            if !self.bucket_ring(br, bc, ring, qr, qc, &mut best) {
                done = true; // the ring lies wholly outside the grid: nothing further
                break;
            }
        }
        if !done {
            let super_side = side * SUPER as i64;
            let (sr, sc) = (br / SUPER as i64, bc / SUPER as i64);
            let mut ring = 0i64;
            loop {
                if best.0 != u64::MAX && ring_bound(qr, qc, sr, sc, super_side, ring) > best.0 {
                    break;
                }
                if !self.super_ring(sr, sc, ring, qr, qc, &mut best) {
                    break;
                }
                ring += 1;
            }
        }
        (best.0 != u64::MAX).then_some(Visit {
            segment: best.1 >> 1,
            direction: if best.1 & 1 == 1 {
                Direction::Reverse
            } else {
                Direction::Normal
            },
        })
    }

    /// Offer the live points of bucket `b` to `best`.
    #[inline]
    fn scan_bucket(&self, b: usize, qr: i64, qc: i64, best: &mut (u64, u32)) {
        let [first, live] = self.span[b];
        let (from, to) = (first as usize, (first + live) as usize);
        let (br, bc) = (b / self.bucket_cols as usize, b % self.bucket_cols as usize);
        let base_r = ((br as i64) << self.shift) - qr;
        let base_c = ((bc as i64) << self.shift) - qc;
        for (k, &xy) in self.coords[from..to].iter().enumerate() {
            let dr = base_r + (xy >> 16) as i64;
            let dc = base_c + (xy & 0xFFFF) as i64;
            let d2 = (dr * dr + dc * dc) as u64;
            if d2 <= best.0 {
                let key = (d2, self.ids[from + k]);
                if key < *best {
                    *best = key;
                }
            }
        }
    }

    /// Scan the buckets at Chebyshev distance `ring` from bucket `(br, bc)`; false if
    /// none of them lies inside the grid.
    fn bucket_ring(
        &self,
        br: i64,
        bc: i64,
        ring: i64,
        qr: i64,
        qc: i64,
        best: &mut (u64, u32),
    ) -> bool {
        let (rows, cols) = (self.bucket_rows as i64, self.bucket_cols as i64);
        let mut any = false;
        for_ring(br, bc, ring, rows, cols, |r, c| {
            any = true;
            self.scan_bucket(r as usize * cols as usize + c as usize, qr, qc, best);
        });
        any
    }

    /// Scan the superblocks at Chebyshev distance `ring` from superblock `(sr, sc)`,
    /// skipping those without live points and, within the others, the buckets that
    /// cannot hold a point nearer than `best`; false if none of them lies inside the grid.
    fn super_ring(
        &self,
        sr: i64,
        sc: i64,
        ring: i64,
        qr: i64,
        qc: i64,
        best: &mut (u64, u32),
    ) -> bool {
        let (rows, cols) = (self.super_rows as i64, self.super_cols as i64);
        let (brows, bcols) = (self.bucket_rows as i64, self.bucket_cols as i64);
        let s = SUPER as i64;
        let side = 1i64 << self.shift;
        let mut any = false;
        for_ring(sr, sc, ring, rows, cols, |r, c| {
            any = true;
            if self.super_live[r as usize * cols as usize + c as usize] == 0
                || rect_dist2(qr, qc, r * s * side, c * s * side, s * side) > best.0
            {
                return;
            }
            for br in r * s..((r + 1) * s).min(brows) {
                for bc in c * s..((c + 1) * s).min(bcols) {
                    let b = br as usize * bcols as usize + bc as usize;
                    if self.span[b][1] != 0
                        && rect_dist2(qr, qc, br * side, bc * side, side) <= best.0
                    {
                        self.scan_bucket(b, qr, qc, best);
                    }
                }
            }
        });
        any
    }
}

/// The squared distance from `(qr, qc)` to the nearest cell of the `side x side` square
/// whose first cell is `(r0, c0)`.
#[inline]
fn rect_dist2(qr: i64, qc: i64, r0: i64, c0: i64, side: i64) -> u64 {
    let dr = (r0 - qr).max(qr - (r0 + side - 1)).max(0);
    let dc = (c0 - qc).max(qc - (c0 + side - 1)).max(0);
    (dr * dr + dc * dc) as u64
}

/// Call `visit(r, c)` for each block of a `rows x cols` block grid at Chebyshev distance
/// exactly `ring` from block `(br, bc)` (which may lie outside the grid).
#[inline]
fn for_ring(br: i64, bc: i64, ring: i64, rows: i64, cols: i64, mut visit: impl FnMut(i64, i64)) {
    let (r0, r1) = (br - ring, br + ring);
    let (c0, c1) = (bc - ring, bc + ring);
    let (cl, ch) = (c0.max(0), c1.min(cols - 1));
    if ring == 0 {
        if (0..rows).contains(&br) && (0..cols).contains(&bc) {
            visit(br, bc);
        }
        return;
    }
    // top and bottom rows of the ring, whole width
    for r in [r0, r1] {
        if (0..rows).contains(&r) {
            for c in cl..=ch {
                visit(r, c);
            }
        }
    }
    // left and right columns, without the corners
    for c in [c0, c1] {
        if (0..cols).contains(&c) {
            for r in (r0 + 1).max(0)..=(r1 - 1).min(rows - 1) {
                visit(r, c);
            }
        }
    }
}

/// A lower bound on the squared distance from `(qr, qc)` to any cell in blocks at
/// Chebyshev distance `ring` or more from block `(br, bc)` (blocks of `side` cells):
/// such a cell lies outside the square of blocks nearer than `ring`.
#[inline]
fn ring_bound(qr: i64, qc: i64, br: i64, bc: i64, side: i64, ring: i64) -> u64 {
    if ring == 0 {
        return 0;
    }
    // rows (br - ring + 1) * side ..= (br + ring) * side - 1 are inside the square
    let lo_r = (br - ring + 1) * side;
    let hi_r = (br + ring) * side - 1;
    let lo_c = (bc - ring + 1) * side;
    let hi_c = (bc + ring) * side - 1;
    let margin = (qr - lo_r + 1)
        .min(hi_r - qr + 1)
        .min(qc - lo_c + 1)
        .min(hi_c - qc + 1)
        .max(0);
    (margin * margin) as u64
}

#[cfg(test)]
mod example {
    use super::*;
    use crate::Direction;
    use boustro_decompose::Segment;

    #[test]
    fn nearest_live_end_point_then_removal() {
        let segs = [
            Segment {
                id: 1,
                row: 0,
                start: 0,
                end: 4,
            },
            Segment {
                id: 2,
                row: 3,
                start: 1,
                end: 2,
            },
        ];
        let mut idx = EndpointIndex::new(segs.iter());
        let v = |segment| Visit {
            segment,
            direction: Direction::Reverse,
        };
        assert_eq!(idx.nearest(Cell::new(0, 5)), Some(v(1)));
        idx.remove_segment(1);
        assert_eq!(idx.nearest(Cell::new(0, 5)), Some(v(2)));
        idx.remove_segment(2);
        assert_eq!(idx.nearest(Cell::new(0, 5)), None);
    }
}
