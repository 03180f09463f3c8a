//! Exact coverage of tree-shaped maps (1-wide corridors, mazes): a depth-first walk
//! that enters the branch holding the cell farthest from the start last, and stops
//! there. Its length, `2 (n - 1) - eccentricity(start)`, is optimal on a tree.

use crate::board::Board;

/// The optimal walk if the legal-step graph of the board is a tree, else `None`.
pub(crate) fn walk(board: &Board, start: usize) -> Option<Vec<usize>> {
    // the walk is exact for covering every cell, not some
    if board.partial() {
        return None;
    }
    // a connected graph is a tree iff it has n - 1 edges
    let mut edges = 0usize;
    for p in board.cells() {
        for d in 0..board.ndirs {
            if board.can(p, d) {
                edges += 1;
            }
        }
    }
    if edges / 2 + 1 != board.count {
        return None;
    }
    // BFS order from the start: parents and depths
    let len = board.free.len();
    let mut parent = vec![u32::MAX; len];
    let mut order = Vec::with_capacity(board.count);
    let mut seen = vec![false; len];
    seen[start] = true;
    order.push(start);
    let mut i = 0;
    while i < order.len() {
        let p = order[i];
        i += 1;
        for d in 0..board.ndirs {
            if board.can(p, d) {
                let q = board.step(p, d);
                if !seen[q] {
                    seen[q] = true;
                    parent[q] = p as u32;
                    order.push(q);
                }
            }
        }
    }
    // height of every subtree (in steps), children processed before parents
    let mut height = vec![0u32; len];
    for &p in order.iter().rev() {
        if parent[p] != u32::MAX {
            let up = parent[p] as usize;
            height[up] = height[up].max(height[p] + 1);
        }
    }
    // iterative DFS with children in increasing height (ties by direction order)
    let mut walk = Vec::with_capacity(2 * board.count);
    let mut stack: Vec<(usize, Vec<usize>)> = Vec::new();
    let children = |p: usize| -> Vec<usize> {
        let mut ch: Vec<usize> = (0..board.ndirs)
            .filter(|&d| board.can(p, d))
            .map(|d| board.step(p, d))
            .filter(|&q| parent[q] as usize == p)
            .collect();
        // pop from the back: the deepest is pushed first so it is taken last
        ch.sort_by_key(|&q| std::cmp::Reverse(height[q]));
        ch
    };
    walk.push(start);
    let mut covered = 1;
    stack.push((start, children(start)));
    while let Some((p, ch)) = stack.last_mut() {
        let p = *p;
        if let Some(q) = ch.pop() {
            walk.push(q);
            covered += 1;
            if covered == board.count {
                break;
            }
            let c = children(q);
            stack.push((q, c));
        } else {
            stack.pop();
            if let Some((up, _)) = stack.last() {
                walk.push(*up);
            }
            let _ = p;
        }
    }
    Some(walk)
}
