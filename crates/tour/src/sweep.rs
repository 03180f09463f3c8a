//! Segment sweeps with geodesic transitions: the paper's idea (sweep whole row segments
//! end to end) with the nearest entry measured along legal walks (Dijkstra) instead of
//! straight lines, so a transition never crosses a wall to reach a segment that is near
//! only as the crow flies.

use crate::board::{Board, Search};

/// The walk: from `start`, repeatedly the nearest (geodesic) end of an unswept row
/// segment, then the whole segment to its other end.
pub(crate) fn walk(board: &Board, start: usize, search: &mut Search) -> Vec<usize> {
    let len = board.free.len();
    // segment of each cell: its two ends
    let mut other_end = vec![u32::MAX; len];
    let mut seg_of = vec![u32::MAX; len];
    let mut nseg = 0u32;
    let mut p = 0;
    while p < len {
        if board.free[p] {
            let a = p;
            while p + 1 < len && board.free[p + 1] {
                p += 1;
            }
            other_end[a] = p as u32;
            other_end[p] = a as u32;
            seg_of[a..=p].fill(nseg);
            nseg += 1;
        }
        p += 1;
    }
    let mut swept = vec![false; nseg as usize];
    let mut left = nseg as usize;
    let mut walk = Vec::with_capacity(board.count * 5 / 4 + 8);
    walk.push(start);
    let mut cur = start;
    let is_end = |q: usize, swept: &[bool]| other_end[q] != u32::MAX && !swept[seg_of[q] as usize];
    while left > 0 {
        let entry = if is_end(cur, &swept) {
            cur
        } else {
            let Some(route) = search.nearest(board, cur, usize::MAX, |q| is_end(q, &swept)) else {
                break;
            };
            walk.extend_from_slice(&route[1..]);
            *route.last().unwrap_or(&cur)
        };
        let exit = other_end[entry] as usize;
        if exit > entry {
            walk.extend(entry + 1..=exit);
        } else {
            walk.extend((exit..entry).rev());
        }
        swept[seg_of[entry] as usize] = true;
        left -= 1;
        cur = exit;
    }
    walk
}
