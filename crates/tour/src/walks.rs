//! Between walks and orders: a walk's first-visit order as cell ids, an order's walk
//! through shortest paths, and the finishing touches (the way home or to the end, the
//! transposed map's cells back in place).

use crate::board::{Board, Search};
use crate::{TourOptions, tsp};
use boustro_grid::Cell;

/// The walk through an order of cell ids, as [`finish`] gives it.
pub(crate) fn walk_of(
    b: &Board,
    m: &tsp::Metric<'_>,
    ids: &[u32],
    home: usize,
    opts: &TourOptions,
    search: &mut Search,
    flip: bool,
) -> Vec<Cell> {
    let seq: Vec<usize> = ids.iter().map(|&i| m.pos_of(i)).collect();
    let w = expand(b, &seq, search);
    finish(b, w, home, opts, search, flip)
}

/// A walk as cells (transposed back if `flip`), with the return home if asked.
pub(crate) fn finish(
    b: &Board,
    mut w: Vec<usize>,
    home: usize,
    opts: &TourOptions,
    search: &mut Search,
    flip: bool,
) -> Vec<Cell> {
    let goal = if opts.return_home {
        Some(home)
    } else {
        opts.end
            .map(|e| b.pos(if flip { Cell::new(e.col, e.row) } else { e }))
    };
    if let Some(goal) = goal {
        let last = *w.last().unwrap_or(&home);
        if last != goal
            && let Some(back) = search.route(b, last, goal)
        {
            w.extend_from_slice(&back[1..]);
        }
    }
    w.iter()
        .map(|&p| {
            let c = b.cell(p);
            if flip { Cell::new(c.col, c.row) } else { c }
        })
        .collect()
}

/// The first-visit order of a walk's cells to cover (its start first) as cell ids of
/// `m`; with the return home a closed tour (the start again at the end), so that the
/// local search sees the way back, and with an end that end last (and nowhere else),
/// where the local search keeps it.
pub(crate) fn order_of(
    board: &Board,
    m: &tsp::Metric<'_>,
    walk: &[usize],
    opts: &TourOptions,
    flip: bool,
) -> Vec<u32> {
    let mut ids: Vec<u32> = first_visits(board, walk)
        .iter()
        .map(|&p| m.id_of(p))
        .collect();
    if opts.return_home {
        if let Some(&home) = ids.first() {
            ids.push(home);
        }
    } else if let Some(e) = opts.end {
        let e = m.id_of(board.pos(if flip { Cell::new(e.col, e.row) } else { e }));
        if let Some(k) = ids.iter().skip(1).position(|&i| i == e) {
            ids.remove(k + 1);
        }
        ids.push(e);
    }
    ids
}

/// The start, the hint's cells to cover, then every cell to cover (the first visits of
/// this sequence are the hint's order with the cells it misses at the end).
pub(crate) fn hint_walk(board: &Board, hint: &[Cell], s: usize) -> Vec<usize> {
    let rows = board.free.len() / board.w;
    let mut w = vec![s];
    w.extend(
        hint.iter()
            .filter(|c| (c.row as usize) + 2 < rows && (c.col as usize) + 2 < board.w)
            .map(|&c| board.pos(c))
            .filter(|&p| board.target[p]),
    );
    w.extend(board.cells().filter(|&p| board.target[p]));
    w
}

/// The start of a walk, then the cells to cover in the order it first enters them.
pub(crate) fn first_visits(board: &Board, walk: &[usize]) -> Vec<usize> {
    let mut seen = vec![false; board.free.len()];
    walk.iter()
        .enumerate()
        .filter(|&(k, &p)| (k == 0 || board.target[p]) && !std::mem::replace(&mut seen[p], true))
        .map(|(_, &p)| p)
        .collect()
}

/// A row-major `rows x cols` mask, transposed (row-major `cols x rows`).
pub(crate) fn transposed(mask: &[bool], rows: usize, cols: usize) -> Vec<bool> {
    let mut t = vec![false; mask.len()];
    for r in 0..rows {
        for c in 0..cols {
            t[c * rows + r] = mask[r * cols + c];
        }
    }
    t
}

/// The walk through a visiting order: consecutive cells joined by shortest walks.
pub(crate) fn expand(board: &Board, seq: &[usize], search: &mut Search) -> Vec<usize> {
    let mut walk = Vec::with_capacity(seq.len() * 5 / 4 + 8);
    if let Some(&f) = seq.first() {
        walk.push(f);
    }
    for w in seq.windows(2) {
        let (a, b) = (w[0], w[1]);
        if board
            .dir_between(a, b)
            .is_some_and(|d| d < board.ndirs && board.can(a, d))
        {
            walk.push(b);
        } else if let Some((_, r)) = search.astar(board, a, b, usize::MAX, true) {
            walk.extend_from_slice(&r[1..]);
        }
    }
    walk
}
