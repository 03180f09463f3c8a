//! The greedy cover walk: step to an unvisited neighbour chosen by a Warnsdorff-like
//! rule (fewest unvisited onward neighbours first, then not splitting the unvisited
//! region, then straight ahead), and when none is left walk the shortest way to the
//! nearest unvisited cell.

use super::board::{Board, Search};

/// Tunable knobs of the greedy walk.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Knobs {
    /// Prefer candidates that do not split the unvisited cells around them.
    pub avoid_split: bool,
    /// Rank of the "go straight" preference: before (true) or after (false) the onward
    /// count.
    pub straight_first: bool,
}

/// Ring of the eight neighbours in circular order N, NE, E, SE, S, SW, W, NW (as
/// direction indices), and whether each is orthogonal.
const RING: [usize; 8] = [0, 4, 1, 5, 2, 6, 3, 7];

/// The greedy walk from `start` over every free cell of the board, as positions.
pub(crate) fn walk(board: &Board, start: usize, knobs: Knobs, search: &mut Search) -> Vec<usize> {
    let mut visited = vec![false; board.free.len()];
    let mut left = board.count;
    let mut path = Vec::with_capacity(board.count * 5 / 4 + 8);
    let mut cur = start;
    visited[cur] = true;
    left -= 1;
    path.push(cur);
    let mut heading: Option<usize> = None;
    let open = |visited: &[bool], q: usize| board.free[q] && !visited[q];
    while left > 0 {
        // candidates: orthogonal first; diagonals only if no orthogonal one
        let mut best: Option<(u32, usize)> = None;
        for d in 0..4 {
            let q = board.step(cur, d);
            if !open(&visited, q) {
                continue;
            }
            let onward = (0..4).filter(|&e| open(&visited, board.step(q, e))).count() as u32;
            let split = if knobs.avoid_split {
                u32::from(splits(board, &visited, q, cur))
            } else {
                0
            };
            let turn = u32::from(heading.is_some_and(|h| h != d));
            let key = if knobs.straight_first {
                (split << 8) | (turn << 4) | onward
            } else {
                (split << 8) | (onward << 4) | turn
            };
            if best.is_none_or(|(k, _)| key < k) {
                best = Some((key, d));
            }
        }
        if best.is_none() && board.ndirs == 8 {
            for d in 4..8 {
                if !board.can(cur, d) || visited[board.step(cur, d)] {
                    continue;
                }
                let q = board.step(cur, d);
                let onward = (0..4).filter(|&e| open(&visited, board.step(q, e))).count() as u32;
                let turn = u32::from(heading.is_some_and(|h| h != d));
                let key = (onward << 4) | turn;
                if best.is_none_or(|(k, _)| key < k) {
                    best = Some((key, d));
                }
            }
        }
        if let Some((_, d)) = best {
            cur = board.step(cur, d);
            visited[cur] = true;
            left -= 1;
            path.push(cur);
            heading = Some(d);
            continue;
        }
        // nothing unvisited next to us: the nearest unvisited cell
        let Some(route) = search.nearest(board, cur, |p| !visited[p]) else {
            break;
        };
        for w in route.windows(2) {
            heading = board.dir_between(w[0], w[1]);
            path.push(w[1]);
        }
        cur = *route.last().unwrap_or(&cur);
        visited[cur] = true;
        left -= 1;
    }
    path
}

/// True if visiting `q` (coming from `from`) leaves its unvisited neighbours in two or
/// more separate groups around it: a local cut of the unvisited region.
fn splits(board: &Board, visited: &[bool], q: usize, from: usize) -> bool {
    let mut open = [false; 8];
    for (k, &d) in RING.iter().enumerate() {
        let n = board.step(q, d);
        open[k] = n != from && board.free[n] && !visited[n];
    }
    // count circular runs of open cells that contain an orthogonal neighbour
    let mut runs = 0;
    let start = (0..8).find(|&k| !open[k]);
    let Some(s) = start else {
        return false;
    };
    let mut in_run = false;
    let mut has_orth = false;
    for i in 1..=8 {
        let k = (s + i) % 8;
        if open[k] {
            in_run = true;
            has_orth |= k % 2 == 0;
        } else if in_run {
            runs += u32::from(has_orth);
            in_run = false;
            has_orth = false;
        }
    }
    runs >= 2
}
