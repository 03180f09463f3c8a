//! A static k-d tree over segment end points with deletion, for nearest-entry queries: the
//! first index of the greedy, kept as a second exact implementation to test the bucket
//! grid ([`crate::EndpointIndex`]) against.

use crate::{Direction, Visit};
use boustro_decompose::Segment;
use boustro_grid::Cell;

#[derive(Clone, Copy, Debug)]
struct Point {
    row: u32,
    col: u32,
    segment: u32,
    reverse: bool,
}

impl Point {
    fn key(&self, at: Cell) -> (u64, u32, bool) {
        (
            at.dist2(Cell::new(self.row, self.col)),
            self.segment,
            self.reverse,
        )
    }
}

/// Nearest-entry queries over the end points of a set of segments, with deletion, on a
/// k-d tree (same answers as [`crate::EndpointIndex`], slower on large maps).
///
/// The points are laid out as an implicit k-d tree (the node of range `lo..hi` is its
/// middle element, split alternately by row and column); `live[mid]` counts the live
/// points of the node's range, so removed regions are skipped whole.
///
/// ```
/// use boustro_decompose::Segment;
/// use boustro_grid::Cell;
/// use boustro_sequence::{Direction, KdEndpointIndex, Visit};
/// let segs = [Segment { id: 1, row: 0, start: 0, end: 4 }, Segment { id: 2, row: 3, start: 1, end: 2 }];
/// let mut idx = KdEndpointIndex::new(segs.iter());
/// assert_eq!(idx.nearest(Cell::new(0, 5)), Some(Visit { segment: 1, direction: Direction::Reverse }));
/// idx.remove_segment(1);
/// assert_eq!(idx.nearest(Cell::new(0, 5)), Some(Visit { segment: 2, direction: Direction::Reverse }));
/// idx.remove_segment(2);
/// assert_eq!(idx.nearest(Cell::new(0, 5)), None);
/// ```
#[derive(Clone, Debug)]
pub struct KdEndpointIndex {
    points: Vec<Point>,
    live: Vec<u32>,
    alive: Vec<bool>,
    /// For each segment id, the positions of its end points in `points`.
    slots: Vec<[u32; 2]>,
    live_segments: usize,
}

const NONE: u32 = u32::MAX;

impl KdEndpointIndex {
    /// Index both end points of each segment (one point for a one-cell segment).
    pub fn new<'a>(segments: impl Iterator<Item = &'a Segment>) -> Self {
        let mut points = Vec::new();
        let mut max_id = 0;
        let mut live_segments = 0;
        for s in segments {
            max_id = max_id.max(s.id);
            live_segments += 1;
            points.push(Point {
                row: s.row,
                col: s.start,
                segment: s.id,
                reverse: false,
            });
            if s.end != s.start {
                points.push(Point {
                    row: s.row,
                    col: s.end,
                    segment: s.id,
                    reverse: true,
                });
            }
        }
        let n = points.len();
        build(&mut points, 0);
        let mut live = vec![0u32; n];
        count(&mut live, 0, n);
        let mut slots = vec![[NONE, NONE]; max_id as usize + 1];
        for (i, p) in points.iter().enumerate() {
            slots[p.segment as usize][usize::from(p.reverse)] = i as u32;
        }
        KdEndpointIndex {
            points,
            live,
            alive: vec![true; n],
            slots,
            live_segments,
        }
    }

    /// Segments not yet removed.
    pub fn live_segments(&self) -> usize {
        self.live_segments
    }

    /// Remove both end points of a segment (no effect if absent or already removed).
    pub fn remove_segment(&mut self, id: u32) {
        let Some(&slots) = self.slots.get(id as usize) else {
            return;
        };
        let mut removed = false;
        for pos in slots {
            if pos != NONE && self.alive[pos as usize] {
                self.alive[pos as usize] = false;
                self.decrement(pos as usize);
                removed = true;
            }
        }
        if removed {
            self.live_segments -= 1;
        }
    }

    fn decrement(&mut self, pos: usize) {
        let (mut lo, mut hi) = (0usize, self.points.len());
        loop {
            let mid = lo + (hi - lo) / 2;
            self.live[mid] -= 1;
            if pos == mid {
                return;
            }
            if pos < mid {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
    }

    /// The live end point nearest `at` as a visit (the left end means normal, the right
    /// end reverse); ties to the lowest segment id, then normal. `None` when empty.
    pub fn nearest(&self, at: Cell) -> Option<Visit> {
        let mut best: Option<(u64, u32, bool)> = None;
        self.search(0, self.points.len(), 0, at, &mut best);
        best.map(|(_, segment, reverse)| Visit {
            segment,
            direction: if reverse {
                Direction::Reverse
            } else {
                Direction::Normal
            },
        })
    }

    fn search(
        &self,
        lo: usize,
        hi: usize,
        depth: usize,
        at: Cell,
        best: &mut Option<(u64, u32, bool)>,
    ) {
        if lo >= hi {
            return;
        }
        let mid = lo + (hi - lo) / 2;
        if self.live[mid] == 0 {
            return;
        }
        let p = &self.points[mid];
        if self.alive[mid] {
            let key = p.key(at);
            if best.is_none_or(|b| key < b) {
                *best = Some(key);
            }
        }
        let (q, split) = if depth.is_multiple_of(2) {
            (at.row, p.row)
        } else {
            (at.col, p.col)
        };
        // points left of mid have coordinate <= split, right of mid >= split
        let (near, far) = if q < split {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(near.0, near.1, depth + 1, at, best);
        let plane = q.abs_diff(split) as u64;
        if best.is_none_or(|b| plane * plane <= b.0) {
            self.search(far.0, far.1, depth + 1, at, best);
        }
    }
}

fn build(points: &mut [Point], depth: usize) {
    if points.len() <= 1 {
        return;
    }
    let mid = points.len() / 2;
    if depth.is_multiple_of(2) {
        points.select_nth_unstable_by_key(mid, |p| (p.row, p.col, p.segment));
    } else {
        points.select_nth_unstable_by_key(mid, |p| (p.col, p.row, p.segment));
    }
    let (left, right) = points.split_at_mut(mid);
    build(left, depth + 1);
    build(&mut right[1..], depth + 1);
}

fn count(live: &mut [u32], lo: usize, hi: usize) -> u32 {
    if lo >= hi {
        return 0;
    }
    let mid = lo + (hi - lo) / 2;
    let n = 1 + count(live, lo, mid) + count(live, mid + 1, hi);
    live[mid] = n;
    n
}
