//! Boustrophedon cells swept in S-shape: row segments merged with the segment below them
//! while each is the other's only overlapping neighbour and their ends are within a
//! column of each other (a room, a corridor, the open space between two obstacles), each cell swept row by row in alternating directions,
//! the cells taken in order of the geodesically nearest unswept corner.
//!
//! Where the paper sweeps one row segment at a time and so crosses a room once per row,
//! this sweeps a room once, entering at one of its four corners.

use super::board::{Board, Search};

/// A row segment of the board: its first and last positions.
#[derive(Clone, Copy, Debug)]
struct Run {
    a: usize,
    b: usize,
}

/// The cells of the board: each a list of row runs from top to bottom.
fn cells(board: &Board) -> Vec<Vec<Run>> {
    let w = board.w;
    let rows = board.free.len() / w;
    // runs per row
    let mut runs: Vec<Vec<Run>> = vec![Vec::new(); rows];
    for (r, out) in runs.iter_mut().enumerate() {
        let mut p = r * w;
        while p < (r + 1) * w {
            if board.free[p] {
                let a = p;
                while board.free[p + 1] {
                    p += 1;
                }
                out.push(Run { a, b: p });
            }
            p += 1;
        }
    }
    // the runs of the row below overlapping each run (column ranges intersect)
    let overlaps = |x: Run, y: Run| x.a % w <= y.b % w && y.a % w <= x.b % w;
    // cell of each run, by (row, index)
    let mut cell_of: Vec<Vec<usize>> = runs.iter().map(|v| vec![usize::MAX; v.len()]).collect();
    let mut out: Vec<Vec<Run>> = Vec::new();
    for r in 0..rows {
        for i in 0..runs[r].len() {
            let x = runs[r][i];
            // the only run above overlapping x, if that run has x as its only one below
            let mut up = None;
            if r > 0 {
                let above: Vec<usize> = (0..runs[r - 1].len())
                    .filter(|&j| overlaps(runs[r - 1][j], x))
                    .collect();
                if let [j] = above[..] {
                    let y = runs[r - 1][j];
                    let below = runs[r].iter().filter(|&&z| overlaps(y, z)).count();
                    // and the rows' ends within a column of each other, so that the S
                    // turns from one row into the next in a step
                    let aligned =
                        (x.a % w).abs_diff(y.a % w) <= 1 && (x.b % w).abs_diff(y.b % w) <= 1;
                    if below == 1 && aligned {
                        up = Some(cell_of[r - 1][j]);
                    }
                }
            }
            let c = match up {
                Some(c) => c,
                None => {
                    out.push(Vec::new());
                    out.len() - 1
                }
            };
            out[c].push(x);
            cell_of[r][i] = c;
        }
    }
    out
}

/// The first-visit order of the walk from `start`: repeatedly the nearest (geodesic)
/// corner of an unswept cell, then the whole cell in S-shape from that corner.
pub(crate) fn order(board: &Board, start: usize, search: &mut Search) -> Vec<usize> {
    let cells = cells(board);
    // corner positions -> cell
    let mut corner = vec![u32::MAX; board.free.len()];
    for (k, c) in cells.iter().enumerate() {
        if let (Some(top), Some(bottom)) = (c.first(), c.last()) {
            for p in [top.a, top.b, bottom.a, bottom.b] {
                corner[p] = k as u32;
            }
        }
    }
    let mut swept = vec![false; cells.len()];
    let mut seen = vec![false; board.free.len()];
    let mut seq = Vec::with_capacity(board.count);
    seq.push(start);
    seen[start] = true;
    let mut cur = start;
    let open = |q: usize, swept: &[bool]| corner[q] != u32::MAX && !swept[corner[q] as usize];
    loop {
        let entry = if open(cur, &swept) {
            cur
        } else {
            match search.nearest(board, cur, usize::MAX, |q| open(q, &swept)) {
                Some(route) => *route.last().unwrap_or(&cur),
                None => break,
            }
        };
        let k = corner[entry] as usize;
        swept[k] = true;
        let c = &cells[k];
        let top = c[0];
        // downwards from a top corner (a one-row cell: from either end)
        let down = entry == top.a || entry == top.b;
        let rows: Vec<Run> = if down {
            c.clone()
        } else {
            c.iter().rev().copied().collect()
        };
        let mut rightwards = entry == rows[0].a;
        for run in &rows {
            let cells_of_run: Box<dyn Iterator<Item = usize>> = if rightwards {
                Box::new(run.a..=run.b)
            } else {
                Box::new((run.a..=run.b).rev())
            };
            for p in cells_of_run {
                if !std::mem::replace(&mut seen[p], true) {
                    seq.push(p);
                }
            }
            cur = if rightwards { run.b } else { run.a };
            rightwards = !rightwards;
        }
    }
    seq
}
