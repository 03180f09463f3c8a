//! Improving a cover walk as an open travelling-salesman path over cells.
//!
//! A cover walk is determined by the order in which it first enters the cells: between
//! two consecutive first entries it walks a shortest path. Its length is the sum of the
//! geodesic distances of consecutive cells in that order. Or-opt moves a chain of up to
//! `max_chain` consecutive cells (either way round) to between two other consecutive
//! cells next to it, when that shortens the order. Only chains next to a wasteful link
//! (anything but one straight step) are tried, from a FIFO work list, and insertion
//! places are the neighbours of the chain's ends, so a pass is linear in the number of
//! cells. Distances between cells further apart than one step come from an A* search
//! bounded to a few hundred cells.

use super::board::{Board, DIAGONAL, STRAIGHT, Search};
use std::collections::VecDeque;

const NONE: u32 = u32::MAX;

/// Cells settled at most by one distance query.
const SEARCH_LIMIT: usize = 64;

/// Pairs farther apart than this (octile, in step-cost units) are not searched.
const SEARCH_RADIUS: u32 = 6 * STRAIGHT;

/// The order as a doubly linked list over board positions.
struct Tour {
    next: Vec<u32>,
    prev: Vec<u32>,
    /// `d(p, next[p])` in step-cost units.
    dn: Vec<u32>,
}

/// The cost of one legal step from `a` to the neighbouring cell `b`, if legal.
#[inline]
fn step_cost(board: &Board, a: usize, b: usize) -> Option<u32> {
    if !board.free[b] {
        return None;
    }
    let w = board.w;
    let (dr, dc) = ((a / w).abs_diff(b / w), (a % w).abs_diff(b % w));
    match dr + dc {
        1 => Some(STRAIGHT),
        2 if dr == 1 && board.ndirs == 8 => {
            let (o1, o2) = ((a / w) * w + b % w, (b / w) * w + a % w);
            (board.free[o1] && board.free[o2]).then_some(DIAGONAL)
        }
        _ => None,
    }
}

/// Geodesic distance in step-cost units for cells at most two steps apart (through
/// one middle cell); `None` for anything farther, which callers treat as "do not
/// move". Exact whenever it answers.
fn dist(board: &Board, a: usize, b: usize) -> Option<u32> {
    if a == b {
        return Some(0);
    }
    let w = board.w;
    let (dr, dc) = ((a / w).abs_diff(b / w), (a % w).abs_diff(b % w));
    if dr.max(dc) == 1 {
        if let Some(c) = step_cost(board, a, b) {
            return Some(c);
        }
    } else if dr.max(dc) > 2 {
        return None;
    }
    let mut best: Option<u32> = None;
    for d in 0..board.ndirs {
        let m = board.step(a, d);
        let w2 = (m / w).abs_diff(b / w).max((m % w).abs_diff(b % w));
        if w2 != 1 {
            continue;
        }
        if let (Some(x), Some(y)) = (step_cost(board, a, m), step_cost(board, m, b)) {
            if best.is_none_or(|v| x + y < v) {
                best = Some(x + y);
            }
        }
    }
    best
}

/// [`dist`], falling back to an A* search bounded to a few dozen cells.
fn dist_far(board: &Board, search: &mut Search, a: usize, b: usize) -> Option<u32> {
    if let Some(d) = dist(board, a, b) {
        return Some(d);
    }
    if board.octile(a, b) > SEARCH_RADIUS {
        return None;
    }
    search
        .astar(board, a, b, SEARCH_LIMIT, false)
        .map(|(d, _)| d)
}

/// Improve the visiting order `seq` (first entries, `seq[0]` the fixed start) in place.
///
/// `walk` is the walk `seq` came from: the distance of consecutive first entries is
/// taken as the length of the walk between them (exact for walks made of shortest
/// transitions, an upper bound otherwise).
pub(crate) fn improve(
    board: &Board,
    walk: &[usize],
    seq: &mut Vec<usize>,
    max_chain: usize,
    search: &mut Search,
) {
    let n = seq.len();
    if n < 3 {
        return;
    }
    let len = board.free.len();
    let mut t = Tour {
        next: vec![NONE; len],
        prev: vec![NONE; len],
        dn: vec![0; len],
    };
    for k in 0..n {
        if k + 1 < n {
            t.next[seq[k]] = seq[k + 1] as u32;
            t.prev[seq[k + 1]] = seq[k] as u32;
        }
    }
    {
        let mut seen = vec![false; len];
        let mut last: Option<usize> = None;
        let mut acc = 0u32;
        for (k, &p) in walk.iter().enumerate() {
            if k > 0 {
                acc += step_cost(board, walk[k - 1], p).unwrap_or(2 * STRAIGHT);
            }
            if !std::mem::replace(&mut seen[p], true) {
                if let Some(l) = last {
                    t.dn[l] = acc;
                }
                last = Some(p);
                acc = 0;
            }
        }
    }
    let start = seq[0];
    let mut queue: VecDeque<u32> = VecDeque::new();
    let mut queued = vec![false; len];
    for &p in seq.iter() {
        if t.next[p] != NONE && t.dn[p] > STRAIGHT {
            queue.push_back(p as u32);
            queued[p] = true;
        }
    }
    let mut budget = 40 * n + 1000;
    let mut in_chain = vec![false; len];
    while let Some(p) = queue.pop_front() {
        let p = p as usize;
        queued[p] = false;
        if budget == 0 {
            break;
        }
        budget -= 1;
        if t.next[p] == NONE || t.dn[p] <= STRAIGHT {
            continue;
        }
        // chains just before the link (ending at p) and just after it (starting at next[p])
        let q = t.next[p] as usize;
        let mut moved = false;
        for side in 0..2 {
            for k in 1..=max_chain {
                // collect the chain
                let mut chain = Vec::with_capacity(k);
                let mut c = if side == 0 { p } else { q };
                for _ in 0..k {
                    if c == start {
                        break;
                    }
                    chain.push(c);
                    let nx = if side == 0 { t.prev[c] } else { t.next[c] };
                    if nx == NONE {
                        break;
                    }
                    c = nx as usize;
                }
                if chain.len() < k {
                    break;
                }
                if side == 0 {
                    chain.reverse();
                }
                if let Some(touched) = try_move(board, search, &mut t, &chain, &mut in_chain) {
                    for x in touched {
                        if x != NONE && !queued[x as usize] {
                            queued[x as usize] = true;
                            queue.push_back(x);
                        }
                    }
                    moved = true;
                    break;
                }
            }
            if moved {
                break;
            }
        }
    }
    // read the order back
    seq.clear();
    let mut c = start as u32;
    while c != NONE {
        seq.push(c as usize);
        c = t.next[c as usize];
    }
}

/// Try to move `chain` (consecutive in the tour, in tour order) to a better place next
/// to one of its ends. On success the tour is updated and the positions whose links
/// changed are returned.
fn try_move(
    board: &Board,
    search: &mut Search,
    t: &mut Tour,
    chain: &[usize],
    in_chain: &mut [bool],
) -> Option<Vec<u32>> {
    let (s1, sk) = (chain[0], chain[chain.len() - 1]);
    let p = t.prev[s1];
    if p == NONE {
        return None; // the start cannot move
    }
    let p = p as usize;
    let q = t.next[sk];
    // gain of taking the chain out
    let closing = if q == NONE {
        0
    } else {
        dist_far(board, search, p, q as usize)?
    };
    let out = t.dn[p] + if q == NONE { 0 } else { t.dn[sk] };
    if out <= closing {
        return None;
    }
    let gain = out - closing;
    for &c in chain {
        in_chain[c] = true;
    }
    // best insertion: between x and y = next[x], x, y not in the chain, (x, y) != (p, q)
    let gain = gain as i64;
    let mut best: Option<(i64, usize, bool)> = None; // (cost, x, reversed)
    for (end, other) in [(s1, sk), (sk, s1)] {
        for d in 0..board.ndirs {
            if !board.free[board.step(end, d)] {
                continue;
            }
            let c = board.step(end, d);
            if in_chain[c] {
                continue;
            }
            // c before `end`: x = c; the chain runs end .. other, then y
            // c after `end`: y = c, x = prev[c]; the chain runs other .. end, then y
            for c_is_x in [true, false] {
                let x = if c_is_x {
                    c
                } else {
                    match t.prev[c] {
                        NONE => continue,
                        v => v as usize,
                    }
                };
                if in_chain[x] || x == p {
                    continue;
                }
                let y = t.next[x];
                if y != NONE && in_chain[y as usize] {
                    continue;
                }
                let (first, last) = if c_is_x { (end, other) } else { (other, end) };
                let Some(a) = dist(board, x, first) else {
                    continue;
                };
                let (b, old) = if y == NONE {
                    (0, 0)
                } else {
                    match dist(board, last, y as usize) {
                        Some(b) => (b, t.dn[x]),
                        None => continue,
                    }
                };
                let cost = a as i64 + b as i64 - old as i64;
                let reversed = first != s1;
                if cost < gain && best.is_none_or(|(bc, _, _)| cost < bc) {
                    best = Some((cost, x, reversed));
                }
            }
        }
    }
    for &c in chain {
        in_chain[c] = false;
    }
    let (_, x, reversed) = best?;
    // unlink
    t.next[p] = q;
    if q != NONE {
        t.prev[q as usize] = p as u32;
        t.dn[p] = closing;
    } else {
        t.dn[p] = 0;
    }
    // reverse the chain's internal links if needed
    let order: Vec<usize> = if reversed {
        chain.iter().rev().copied().collect()
    } else {
        chain.to_vec()
    };
    if reversed {
        // internal distances are symmetric: recompute from the old links
        let mut d: Vec<u32> = chain.windows(2).map(|w| t.dn[w[0]]).collect();
        d.reverse();
        for (i, w) in order.windows(2).enumerate() {
            t.next[w[0]] = w[1] as u32;
            t.prev[w[1]] = w[0] as u32;
            t.dn[w[0]] = d[i];
        }
    }
    let (f, l) = (order[0], order[order.len() - 1]);
    let y = t.next[x];
    t.next[x] = f as u32;
    t.prev[f] = x as u32;
    t.dn[x] = dist(board, x, f).unwrap_or(u32::MAX / 4);
    t.next[l] = y;
    if y != NONE {
        t.prev[y as usize] = l as u32;
        t.dn[l] = dist(board, l, y as usize).unwrap_or(u32::MAX / 4);
    } else {
        t.dn[l] = 0;
    }
    Some(vec![p as u32, x as u32, l as u32, f as u32, q, y])
}
