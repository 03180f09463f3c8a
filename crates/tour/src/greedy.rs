//! The greedy cover walk: step to an unvisited neighbour chosen by a Warnsdorff-like
//! rule (not splitting the unvisited region around it first, if asked, then the fewest
//! unvisited onward neighbours, then straight ahead, or with `straight_first` straight
//! ahead before the onward count), and when none is left walk the shortest way to the
//! nearest unvisited cell (beyond 1024 settled cells: the nearest as the crow flies).
//!
//! With `rooms`, the walk first splits the map into rooms at its one-wide doors
//! ([`Rooms`]) and orders them as a short open path between rooms ([`room_order`]:
//! nearest neighbour, 2-opt, Or-opt); it then finishes the room it is in before it
//! steps out (a step out ranks below every other preference, and below a diagonal step
//! or a search for the room's nearest unvisited cell within 1024 settled cells), and
//! from a finished room walks straight to the next room of the order that has
//! unvisited cells, visiting the cells it passes on the way. On maps of rooms joined by one-wide
//! doors the plain rule leaves rooms half done and comes back to them; this walk,
//! after the local descent, is shorter there than the others (docs/planners.md).

use crate::board::{Board, DIAGONAL, STRAIGHT, Search};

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

/// Rooms: the connected parts of the board left when the doors are taken out, a door
/// being a cell whose free orthogonal neighbours are exactly two opposite ones (a
/// one-wide passage between two walls), with their unvisited cells counted.
#[derive(Clone, Debug)]
pub(crate) struct Rooms {
    /// Room of each position (`u32::MAX`: a door or not a cell).
    room: Vec<u32>,
    /// Unvisited cells left in each room.
    left: Vec<u32>,
    /// The order to visit the rooms in (see [`room_order`]), and how far along it we are.
    order: Vec<u32>,
    next: usize,
}

impl Rooms {
    /// The rooms of the board and their order from `start`; `None` if there are fewer
    /// than two, or too many to order (see [`ROOM_WORK`]).
    pub(crate) fn new(board: &Board, start: usize) -> Option<Rooms> {
        let f = &board.free;
        let door = |p: usize| {
            let (n, e, s, w) = (
                f[board.step(p, 0)],
                f[board.step(p, 1)],
                f[board.step(p, 2)],
                f[board.step(p, 3)],
            );
            (n && s && !e && !w) || (e && w && !n && !s)
        };
        let mut room = vec![u32::MAX; f.len()];
        let mut left = Vec::new();
        let mut stack = Vec::new();
        for p in board.cells() {
            if room[p] != u32::MAX || door(p) {
                continue;
            }
            let k = left.len() as u32;
            let mut size = 0u32;
            room[p] = k;
            stack.push(p);
            while let Some(q) = stack.pop() {
                // cells crossed in transit only are no work left in the room
                size += u32::from(board.target[q]);
                for r in board.neighbours(q) {
                    if room[r] == u32::MAX && !door(r) {
                        room[r] = k;
                        stack.push(r);
                    }
                }
            }
            left.push(size);
        }
        if left.len() < 2 || left.len() * board.count > ROOM_WORK {
            return None;
        }
        let order = room_order(board, &room, left.len(), start);
        Some(Rooms {
            room,
            left,
            order,
            next: 0,
        })
    }

    /// The first room of the order with unvisited cells.
    fn target(&mut self) -> Option<u32> {
        while let Some(&k) = self.order.get(self.next) {
            if self.left[k as usize] > 0 {
                return Some(k);
            }
            self.next += 1;
        }
        None
    }

    fn visit(&mut self, p: usize) {
        if let Some(l) = self.left.get_mut(self.room[p] as usize) {
            *l -= 1;
        }
    }

    /// The room of `p` if it has unvisited cells.
    fn unfinished(&self, p: usize) -> Option<u32> {
        let k = self.room[p];
        self.left
            .get(k as usize)
            .is_some_and(|&l| l > 0)
            .then_some(k)
    }
}

/// Most `rooms x cells` the room order is computed for (its distances take a search
/// over the board from every room): 16.7 million, 800 rooms on a map of 20 000 cells.
const ROOM_WORK: usize = 1 << 24;

/// An order of the rooms from the room of `start` (or the room nearest to it): an open
/// travelling-salesman path under the walking distance between rooms (legal steps
/// between their nearest cells, one per step), by nearest neighbour, then 2-opt and
/// Or-opt to a local optimum.
fn room_order(board: &Board, room: &[u32], n: usize, start: usize) -> Vec<u32> {
    // distance between rooms: a breadth-first search from all the cells of each room
    let mut dist = vec![u32::MAX; n * n];
    let mut seen = vec![u32::MAX; room.len()];
    let mut frontier: Vec<usize> = Vec::new();
    let mut next: Vec<usize> = Vec::new();
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n];
    for p in board.cells() {
        if let Some(m) = members.get_mut(room[p] as usize) {
            m.push(p);
        }
    }
    for (a, cells) in members.iter().enumerate() {
        frontier.clear();
        frontier.extend_from_slice(cells);
        for &p in cells {
            seen[p] = a as u32;
        }
        let row = &mut dist[a * n..(a + 1) * n];
        let mut d = 0u32;
        let mut found = 0;
        while !frontier.is_empty() && found < n {
            next.clear();
            for &p in &frontier {
                if let Some(x) = row.get_mut(room[p] as usize)
                    && *x == u32::MAX
                {
                    *x = d;
                    found += 1;
                }
                for q in board.neighbours(p) {
                    if seen[q] != a as u32 {
                        seen[q] = a as u32;
                        next.push(q);
                    }
                }
            }
            std::mem::swap(&mut frontier, &mut next);
            d += 1;
        }
    }
    let d = |a: u32, b: u32| dist[a as usize * n + b as usize] as i64;
    // the first room: the start's, or the one nearest to it (fewest steps)
    let mut first = room[start];
    if first as usize >= n {
        let mut seen = vec![false; room.len()];
        let mut queue = std::collections::VecDeque::from([start]);
        seen[start] = true;
        'search: while let Some(p) = queue.pop_front() {
            for q in board.neighbours(p) {
                if (room[q] as usize) < n {
                    first = room[q];
                    break 'search;
                }
                if !std::mem::replace(&mut seen[q], true) {
                    queue.push_back(q);
                }
            }
        }
        if first as usize >= n {
            first = 0;
        }
    }
    short_open_path(d, n, first)
}

/// An open travelling-salesman path through `n` points from `first` under the distance
/// `d`: nearest neighbour (ties to the lower index), then 2-opt and Or-opt (chains of
/// up to three points, either way round) until neither improves it.
fn short_open_path(d: impl Fn(u32, u32) -> i64, n: usize, first: u32) -> Vec<u32> {
    // nearest neighbour
    let mut order = vec![first];
    let mut used = vec![false; n];
    used[first as usize] = true;
    for _ in 1..n {
        let cur = *order.last().unwrap_or(&first);
        let Some(b) = (0..n as u32)
            .filter(|&b| !used[b as usize])
            .min_by_key(|&b| (d(cur, b), b))
        else {
            break;
        };
        used[b as usize] = true;
        order.push(b);
    }
    // 2-opt and Or-opt (chains of up to three rooms) on the open path, the first fixed
    let len = order.len();
    let mut improved = true;
    while improved {
        improved = false;
        for i in 0..len.saturating_sub(1) {
            for j in i + 2..len {
                let (a, b, c) = (order[i], order[i + 1], order[j]);
                let after = order.get(j + 1).map_or(0, |&e| d(c, e));
                let now = d(a, b) + after;
                let new = d(a, c) + order.get(j + 1).map_or(0, |&e| d(b, e));
                if new < now {
                    order[i + 1..=j].reverse();
                    improved = true;
                }
            }
        }
        for l in 1..=3usize {
            let mut s = 1;
            while s + l <= len {
                let e = s + l - 1;
                let (x, y) = (order[s], order[e]);
                let prev = order[s - 1];
                let nxt = order.get(e + 1).copied();
                let gain = d(prev, x) + nxt.map_or(0, |z| d(y, z) - d(prev, z));
                let mut best: Option<(i64, usize, bool)> = None;
                for k in 0..len {
                    if k + 1 >= s && k <= e {
                        continue;
                    }
                    let a = order[k];
                    let b = order.get(k + 1).copied();
                    for rev in [false, true] {
                        let (f, t) = if rev { (y, x) } else { (x, y) };
                        let add = d(a, f) + b.map_or(0, |b| d(t, b) - d(a, b));
                        let delta = add - gain;
                        if delta < 0 && best.is_none_or(|(bd, _, _)| delta < bd) {
                            best = Some((delta, k, rev));
                        }
                    }
                }
                if let Some((_, k, rev)) = best {
                    let mut chain: Vec<u32> = order.drain(s..=e).collect();
                    if rev {
                        chain.reverse();
                    }
                    let at = if k > e { k + 1 - l } else { k + 1 };
                    order.splice(at..at, chain);
                    improved = true;
                }
                s += 1;
            }
        }
    }
    order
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

    fn board_of(text: &str) -> Board {
        let g = Grid::from_ascii(text).unwrap();
        let r = reachable(&g, g.free_cells().next().unwrap());
        Board::new(&g, &r, Connectivity::Eight)
    }

    /// Four 3 x 3 rooms in a line, joined by one-cell doors.
    const LINE: &str = "\
...#...#...#...
...............
...#...#...#...
";

    #[test]
    fn rooms_are_split_at_one_wide_doors() {
        let b = board_of(LINE);
        let r = Rooms::new(&b, b.pos(Cell::new(0, 0))).unwrap();
        assert_eq!(r.left, vec![9, 9, 9, 9]);
        // the doors (row 1, columns 3, 7 and 11) belong to no room
        for col in [3, 7, 11] {
            assert_eq!(r.room[b.pos(Cell::new(1, col))], u32::MAX);
        }
        assert_eq!(r.room[b.pos(Cell::new(1, 5))], 1);
        // an open floor is one room: nothing to order
        assert!(Rooms::new(&board_of("....\n....\n"), 0).is_none());
    }

    #[test]
    fn the_room_order_is_a_short_path_through_the_rooms() {
        // start in the second room: the first room next (two steps away), then back
        // through the second to the third and fourth, rather than the third, fourth and
        // then all the way back to the first
        let b = board_of(LINE);
        let r = Rooms::new(&b, b.pos(Cell::new(1, 5))).unwrap();
        assert_eq!(r.order, vec![1, 0, 2, 3]);
        let r = Rooms::new(&b, b.pos(Cell::new(1, 13))).unwrap();
        assert_eq!(r.order, vec![3, 2, 1, 0]);
        // starting on a door: a room beside it first (the first legal step's: east)
        let r = Rooms::new(&b, b.pos(Cell::new(1, 11))).unwrap();
        assert_eq!(r.order, vec![3, 2, 1, 0]);
    }

    /// Four 3 x 3 rooms in a ring, each joined to the next by a one-cell door.
    const RING: &str = "\
...#...
.......
...#...
#.###.#
...#...
.......
...#...
";

    /// With `rooms`, the walk covers every cell and, where the order's rooms are next to
    /// each other, goes room by room in that order, finishing each before the next.
    #[test]
    fn the_rooms_walk_covers_room_by_room() {
        let knobs = Knobs {
            avoid_split: true,
            straight_first: false,
            rooms: true,
        };
        let blocks_of = |b: &Board, start: Cell| {
            let rooms = Rooms::new(b, b.pos(start)).unwrap();
            let mut search = Search::new(b.free.len());
            let w = walk(b, b.pos(start), knobs, Some(&rooms), &mut search).unwrap();
            let mut seen = vec![false; b.free.len()];
            let mut blocks: Vec<u32> = Vec::new();
            for &p in &w {
                if std::mem::replace(&mut seen[p], true) || rooms.room[p] == u32::MAX {
                    continue;
                }
                if blocks.last() != Some(&rooms.room[p]) {
                    blocks.push(rooms.room[p]);
                }
            }
            assert!(b.cells().all(|p| seen[p]), "a cell is missed");
            (blocks, rooms.order)
        };
        let (blocks, order) = blocks_of(&board_of(LINE), Cell::new(1, 5));
        assert_eq!((blocks, order), (vec![1, 0, 2, 3], vec![1, 0, 2, 3]));
        // the ring from the top-left room: right, down, left (no room twice)
        let (blocks, order) = blocks_of(&board_of(RING), Cell::new(0, 0));
        assert_eq!((blocks, order), (vec![0, 1, 3, 2], vec![0, 1, 3, 2]));
        // generated rooms: every cell, whatever the way between rooms passes through
        for seed in 1..=4 {
            let g = boustro::generate::rooms(25, 31, 5, seed);
            let start = boustro::generate::start_in_largest_component(&g).unwrap();
            let reach = reachable(&g, start);
            let b = Board::new(&g, &reach, Connectivity::Eight);
            blocks_of(&b, start);
        }
    }

    /// The room order's improvement steps: on four points of a line at 0, 2, -4 and 7
    /// nearest neighbour from 0 goes 2, 7, -4 (18); 2-opt and Or-opt find -4, 2, 7 (15).
    #[test]
    fn the_room_order_improves_on_nearest_neighbour() {
        let x = [0i64, 2, -4, 7];
        let d = |a: u32, b: u32| (x[a as usize] - x[b as usize]).abs();
        assert_eq!(short_open_path(d, 4, 0), vec![0, 2, 1, 3]);
        // from the end of the line, nearest neighbour is already best
        assert_eq!(short_open_path(d, 4, 3), vec![3, 1, 0, 2]);
    }
}
