//! The greedy cover walk: step to an unvisited neighbour chosen by a Warnsdorff-like
//! rule (not splitting the unvisited region around it first, if asked, then the fewest
//! unvisited onward neighbours, then straight ahead, or with `straight_first` straight
//! ahead before the onward count), and when none is left walk the shortest way to the
//! nearest unvisited cell (beyond 1024 settled cells: the nearest as the crow flies).

use super::board::{Board, DIAGONAL, STRAIGHT, Search};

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
    // free and not yet visited (a visited cell is one of the board's that is not open)
    let mut open = board.free.clone();
    let mut left = board.count;
    let mut path = Vec::with_capacity(board.count * 5 / 4 + 8);
    let mut left_over = Blocks::new(board);
    let mut cur = start;
    open[cur] = false;
    left_over.visit(board, cur);
    left -= 1;
    path.push(cur);
    let mut heading: Option<usize> = None;
    while left > 0 {
        // candidates: orthogonal first; diagonals only if no orthogonal one
        let mut best: Option<(u32, usize)> = None;
        for d in 0..4 {
            let q = board.step(cur, d);
            if !open[q] {
                continue;
            }
            let onward = (0..4).filter(|&e| open[board.step(q, e)]).count() as u32;
            let split = if knobs.avoid_split {
                u32::from(splits(board, &open, q, cur))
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
                if !board.can(cur, d) || !open[board.step(cur, d)] {
                    continue;
                }
                let q = board.step(cur, d);
                let onward = (0..4).filter(|&e| open[board.step(q, e)]).count() as u32;
                let turn = u32::from(heading.is_some_and(|h| h != d));
                let key = (onward << 4) | turn;
                if best.is_none_or(|(k, _)| key < k) {
                    best = Some((key, d));
                }
            }
        }
        if let Some((_, d)) = best {
            cur = board.step(cur, d);
            open[cur] = false;
            left_over.visit(board, cur);
            left -= 1;
            path.push(cur);
            heading = Some(d);
            continue;
        }
        // nothing unvisited next to us: the nearest unvisited cell (two steps away, or
        // found by a search), or when it is far (the search settled NEAR cells), the
        // unvisited cell nearest as the crow flies (on the block index) by a shortest walk
        let route = match two_steps(board, cur, &open) {
            Some(route) => route.to_vec(),
            None => match search.nearest(board, cur, NEAR, |p| open[p]) {
                Some(route) => route,
                None => match left_over.nearest(board, cur, &open) {
                    Some(t) => match search.route(board, cur, t) {
                        Some(route) => route,
                        None => break,
                    },
                    None => break,
                },
            },
        };
        for w in route.windows(2) {
            heading = board.dir_between(w[0], w[1]);
            path.push(w[1]);
        }
        cur = *route.last().unwrap_or(&cur);
        open[cur] = false;
        left_over.visit(board, cur);
        left -= 1;
    }
    path
}

/// The nearest open cell two legal steps from `cur` and the walk to it (ties to the
/// lower position, then the lower middle cell), when no open cell is one step away. Any
/// cell three or more steps away is farther (three steps cost at least 87 units, two at
/// most 82), so this is the nearest open cell whenever it finds one.
fn two_steps(board: &Board, cur: usize, open: &[bool]) -> Option<[usize; 3]> {
    let cost = |d: usize| if d < 4 { STRAIGHT } else { DIAGONAL };
    let mut best: Option<(u32, usize, usize)> = None;
    let mut first = board.moves[cur];
    while first != 0 {
        let d1 = first.trailing_zeros() as usize;
        first &= first - 1;
        let mid = board.step(cur, d1);
        let mut second = board.moves[mid];
        while second != 0 {
            let d2 = second.trailing_zeros() as usize;
            second &= second - 1;
            let q = board.step(mid, d2);
            if open[q] {
                let c = cost(d1) + cost(d2);
                if best.is_none_or(|b| (c, q, mid) < b) {
                    best = Some((c, q, mid));
                }
            }
        }
    }
    best.map(|(_, q, mid)| [cur, mid, q])
}

/// Settled cells after which the search for the nearest unvisited cell gives up in
/// favour of the block index (most searches settle fewer than 64).
const NEAR: usize = 1024;

/// Side of the blocks of [`Blocks`].
const SIDE: usize = 16;

/// Unvisited cells counted per block of `SIDE x SIDE` positions, to find an unvisited
/// cell far away without searching the visited ones in between.
struct Blocks {
    /// Blocks per row.
    bw: usize,
    bh: usize,
    left: Vec<u32>,
}

impl Blocks {
    fn new(board: &Board) -> Blocks {
        let bw = board.w.div_ceil(SIDE);
        let bh = (board.free.len() / board.w).div_ceil(SIDE);
        let mut left = vec![0u32; bw * bh];
        for p in board.cells() {
            left[Self::block(board, bw, p)] += 1;
        }
        Blocks { bw, bh, left }
    }

    fn block(board: &Board, bw: usize, p: usize) -> usize {
        (p / board.w / SIDE) * bw + p % board.w / SIDE
    }

    fn visit(&mut self, board: &Board, p: usize) {
        let b = Self::block(board, self.bw, p);
        self.left[b] -= 1;
    }

    /// The unvisited cell nearest to `from` by octile distance among the blocks of the
    /// nearest ring of blocks holding one and of the ring after it (ties to the lower
    /// position); `None` if every cell is visited.
    fn nearest(&self, board: &Board, from: usize, open: &[bool]) -> Option<usize> {
        let (br, bc) = (from / board.w / SIDE, from % board.w / SIDE);
        let mut best: Option<(u32, usize)> = None;
        let mut found_at: Option<usize> = None;
        for r in 0..self.bw.max(self.bh) {
            if found_at.is_some_and(|f| r > f + 1) {
                break;
            }
            let (r0, r1) = (br.saturating_sub(r), (br + r).min(self.bh - 1));
            let (c0, c1) = (bc.saturating_sub(r), (bc + r).min(self.bw - 1));
            for row in r0..=r1 {
                for col in c0..=c1 {
                    // only the ring's border
                    if row.abs_diff(br) != r && col.abs_diff(bc) != r {
                        continue;
                    }
                    if self.left[row * self.bw + col] == 0 {
                        continue;
                    }
                    found_at.get_or_insert(r);
                    for y in row * SIDE..((row + 1) * SIDE).min(board.free.len() / board.w) {
                        for x in col * SIDE..((col + 1) * SIDE).min(board.w) {
                            let p = y * board.w + x;
                            if open[p] {
                                let d = board.octile(from, p);
                                if best.is_none_or(|b| (d, p) < b) {
                                    best = Some((d, p));
                                }
                            }
                        }
                    }
                }
            }
        }
        best.map(|(_, p)| p)
    }
}

/// True if visiting `q` (coming from `from`) leaves its unvisited neighbours in two or
/// more separate groups around it: a local cut of the unvisited region.
fn splits(board: &Board, open_cells: &[bool], q: usize, from: usize) -> bool {
    let mut open = [false; 8];
    for (k, &d) in RING.iter().enumerate() {
        let n = board.step(q, d);
        open[k] = n != from && open_cells[n];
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

#[cfg(test)]
mod tests {
    use super::*;
    use boustro_grid::components::reachable;
    use boustro_grid::{Cell, Connectivity, Grid};

    /// The two-step shortcut finds a cell exactly as near as the full search does.
    #[test]
    fn two_steps_is_the_nearest_open_cell() {
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut rnd = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut checked = 0;
        for _ in 0..200 {
            let mut g = Grid::new(9, 9);
            for r in 0..9 {
                for c in 0..9 {
                    g.set_free(Cell::new(r, c), rnd() % 4 != 0);
                }
            }
            let Some(start) = g.free_cells().next() else {
                continue;
            };
            let reach = reachable(&g, start);
            for conn in [Connectivity::Eight, Connectivity::Four] {
                let b = Board::new(&g, &reach, conn);
                let mut search = Search::new(b.free.len());
                // open: a random half of the cells, none next to the walker
                let cur = b.pos(start);
                let mut open: Vec<bool> = b.free.iter().map(|&f| f && rnd() % 2 == 0).collect();
                open[cur] = false;
                for d in 0..b.ndirs {
                    open[b.step(cur, d)] = false;
                }
                let cost = |w: &[usize]| -> u32 {
                    w.windows(2)
                        .map(|s| {
                            if b.dir_between(s[0], s[1]).unwrap() < 4 {
                                STRAIGHT
                            } else {
                                DIAGONAL
                            }
                        })
                        .sum()
                };
                let exact = search.nearest(&b, cur, usize::MAX, |p| open[p]);
                match two_steps(&b, cur, &open) {
                    Some(w) => {
                        assert!(open[w[2]] && b.can(w[0], b.dir_between(w[0], w[1]).unwrap()));
                        assert_eq!(Some(cost(&w)), exact.as_deref().map(cost));
                        checked += 1;
                    }
                    // nothing two steps away: the nearest is farther or there is none
                    None => assert!(exact.is_none_or(|e| cost(&e) > 2 * DIAGONAL)),
                }
            }
        }
        assert!(checked > 50, "{checked}");
    }
}
