//! Rooms: the map split at its one-wide doors, and a short order to visit them in (see
//! [`Rooms`]).

use crate::board::Board;

/// Rooms: the connected parts of the board left when the doors are taken out, a door
/// being a cell whose free orthogonal neighbours are exactly two opposite ones (a
/// one-wide passage between two walls), with their unvisited cells counted.
#[derive(Clone, Debug)]
pub(crate) struct Rooms {
    /// Room of each position (`u32::MAX`: a door or not a cell).
    pub(super) room: Vec<u32>,
    /// Unvisited cells left in each room.
    pub(super) left: Vec<u32>,
    /// The order to visit the rooms in (see [`room_order`]), and how far along it we are.
    pub(super) order: Vec<u32>,
    pub(super) next: usize,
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
    pub(super) fn target(&mut self) -> Option<u32> {
        while let Some(&k) = self.order.get(self.next) {
            if self.left[k as usize] > 0 {
                return Some(k);
            }
            self.next += 1;
        }
        None
    }

    pub(super) fn visit(&mut self, p: usize) {
        if let Some(l) = self.left.get_mut(self.room[p] as usize) {
            *l -= 1;
        }
    }

    /// The room of `p` if it has unvisited cells.
    pub(super) fn unfinished(&self, p: usize) -> Option<u32> {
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
pub(super) fn short_open_path(d: impl Fn(u32, u32) -> i64, n: usize, first: u32) -> Vec<u32> {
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
