//! The greedy cover walk: step to an unvisited neighbour chosen by a Warnsdorff-like
//! rule (not splitting the unvisited region around it first, if asked, then the fewest
//! unvisited onward neighbours, then straight ahead, or with `straight_first` straight
//! ahead before the onward count), and when none is left walk the shortest way to the
//! nearest unvisited cell (beyond 1024 settled cells: the nearest as the crow flies).
//!
//! With `rooms`, the walk first splits the map into rooms at its one-wide doors
//! ([`Rooms`]) and orders them as a short open path between rooms (`rooms::room_order`:
//! nearest neighbour, 2-opt, Or-opt); it then finishes the room it is in before it
//! steps out (a step out ranks below every other preference, and below a diagonal step
//! or a search for the room's nearest unvisited cell within 1024 settled cells), and
//! from a finished room walks straight to the next room of the order that has
//! unvisited cells, visiting the cells it passes on the way. On maps of rooms joined by one-wide
//! doors the plain rule leaves rooms half done and comes back to them; this walk,
//! after the local descent, is shorter there than the others (docs/planners.md).

use crate::board::{Board, DIAGONAL, STRAIGHT, Search};

mod rooms;

pub(crate) use rooms::Rooms;

/// Tunable knobs of the greedy walk.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Knobs {
    /// Prefer candidates that do not split the unvisited cells around them.
    pub avoid_split: bool,
    /// Rank of the "go straight" preference: before (true) or after (false) the onward
    /// count.
    pub straight_first: bool,
    /// Finish the room before stepping through a door (see [`Rooms`]).
    pub rooms: bool,
}

/// Ring of the eight neighbours in circular order N, NE, E, SE, S, SW, W, NW (as
/// direction indices), and whether each is orthogonal.
const RING: [usize; 8] = [0, 4, 1, 5, 2, 6, 3, 7];

/// The greedy walk from `start` over every free cell of the board, as positions; with
/// `knobs.rooms`, room by room through `rooms` (see [`Rooms::new`]), and `None` when
/// there are none to go by.
pub(crate) fn walk(
    board: &Board,
    start: usize,
    knobs: Knobs,
    rooms: Option<&Rooms>,
    search: &mut Search,
) -> Option<Vec<usize>> {
    let rooms = if knobs.rooms {
        Some(rooms?.clone())
    } else {
        None
    };
    Some(cover(board, start, knobs, rooms, search))
}

/// The cells not visited yet: the open mask, their count, the block index for far
/// searches and, with rooms, the count per room.
struct Unvisited {
    open: Vec<bool>,
    left: usize,
    blocks: Blocks,
    rooms: Option<Rooms>,
}

impl Unvisited {
    /// Mark `p` visited (nothing if it already is).
    fn visit(&mut self, board: &Board, p: usize) {
        if std::mem::replace(&mut self.open[p], false) {
            self.blocks.visit(board, p);
            if let Some(r) = self.rooms.as_mut() {
                r.visit(p);
            }
            self.left -= 1;
        }
    }
}

/// [`walk`] with the rooms already found.
fn cover(
    board: &Board,
    start: usize,
    knobs: Knobs,
    rooms: Option<Rooms>,
    search: &mut Search,
) -> Vec<usize> {
    // free and not yet visited (a visited cell is one of the board's that is not open)
    let mut u = Unvisited {
        open: board.target.clone(),
        left: board.targets,
        blocks: Blocks::new(board),
        rooms,
    };
    let mut path = Vec::with_capacity(board.count * 5 / 4 + 8);
    let mut cur = start;
    u.visit(board, cur);
    path.push(cur);
    let mut heading: Option<usize> = None;
    while u.left > 0 {
        // the room we are in still has unvisited cells: leaving it costs most
        let here = u.rooms.as_ref().and_then(|r| r.unfinished(cur));
        // the room is done: on to the next room of the order that has unvisited cells
        if here.is_none()
            && let Some(t) = u.rooms.as_mut().and_then(Rooms::target)
        {
            let (open, rooms) = (&u.open, &u.rooms);
            let in_t = |p: usize| open[p] && rooms.as_ref().is_some_and(|r| r.room[p] == t);
            let Some(route) = search.nearest(board, cur, usize::MAX, in_t) else {
                // (cannot happen: every cell of the board is reachable) no more rooms
                if let Some(r) = u.rooms.as_mut() {
                    r.next = r.order.len();
                }
                continue;
            };
            // straight there: cells of other rooms passed on the way are visited (ending
            // the route in the first of them instead made rooms maps 0.6 % longer)
            for w in route.windows(2) {
                heading = board.dir_between(w[0], w[1]);
                path.push(w[1]);
                u.visit(board, w[1]);
            }
            cur = *route.last().unwrap_or(&cur);
            continue;
        }
        let open = &u.open;
        let leaves = |q: usize| -> u32 {
            u32::from(here.is_some_and(|k| u.rooms.as_ref().is_some_and(|r| r.room[q] != k))) << 12
        };
        // candidates: orthogonal first; diagonals only if no orthogonal one
        let mut best: Option<(u32, usize)> = None;
        for d in 0..4 {
            let q = board.step(cur, d);
            if !open[q] {
                continue;
            }
            let onward = (0..4).filter(|&e| open[board.step(q, e)]).count() as u32;
            let split = if knobs.avoid_split {
                u32::from(splits(board, open, q, cur))
            } else {
                0
            };
            let turn = u32::from(heading.is_some_and(|h| h != d));
            let key = if knobs.straight_first {
                (split << 8) | (turn << 4) | onward
            } else {
                (split << 8) | (onward << 4) | turn
            } | leaves(q);
            if best.is_none_or(|(k, _)| key < k) {
                best = Some((key, d));
            }
        }
        // the best straight step leaves an unfinished room: a diagonal step inside it,
        // or failing that the search for its nearest unvisited cell below, comes first
        let leaving = best.is_some_and(|(k, _)| k >> 12 != 0);
        if (best.is_none() || leaving) && board.ndirs == 8 {
            for d in 4..8 {
                if !board.can(cur, d) || !open[board.step(cur, d)] {
                    continue;
                }
                let q = board.step(cur, d);
                let onward = (0..4).filter(|&e| open[board.step(q, e)]).count() as u32;
                let turn = u32::from(heading.is_some_and(|h| h != d));
                let key = (onward << 4) | turn | leaves(q);
                if best.is_none_or(|(k, _)| key < k) {
                    best = Some((key, d));
                }
            }
        }
        let in_room = |search: &mut Search| {
            let k = here?;
            let r = u.rooms.as_ref()?;
            search.nearest(board, cur, NEAR, |p| open[p] && r.room[p] == k)
        };
        let mut route_in_room = None;
        if best.is_some_and(|(k, _)| k >> 12 != 0) {
            route_in_room = in_room(search);
        }
        if route_in_room.is_none()
            && let Some((_, d)) = best
        {
            cur = board.step(cur, d);
            u.visit(board, cur);
            path.push(cur);
            heading = Some(d);
            continue;
        }
        // nothing unvisited next to us (or only outside the room): the nearest unvisited
        // cell (two steps away, or found by a search), or when it is far (the search
        // settled NEAR cells), the unvisited cell nearest as the crow flies (on the block
        // index) by a shortest walk
        let in_room = route_in_room.or_else(|| in_room(search));
        let route = match in_room.or_else(|| two_steps(board, cur, open).map(|r| r.to_vec())) {
            Some(route) => route,
            None => match search.nearest(board, cur, NEAR, |p| open[p]) {
                Some(route) => route,
                None => match u.blocks.nearest(board, cur, open) {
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
            // cells passed on the way count as visited for the rooms (the plain walk, as
            // measured and documented, leaves them open: only the far fallback's way can
            // pass one, and the descent of its first visits takes care of it)
            if u.rooms.is_some() {
                u.visit(board, w[1]);
            }
        }
        cur = *route.last().unwrap_or(&cur);
        u.visit(board, cur);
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
        for p in board.cells().filter(|&p| board.target[p]) {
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
mod tests;
