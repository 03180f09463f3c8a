//! 2-opt and Or-opt on the order of first visits, with neighbour lists.
//!
//! A cover walk is determined by the order in which it first enters the cells; between
//! two consecutive first entries it walks a shortest path. So its length is the cost of
//! an open travelling-salesman path over the cells under the geodesic metric, and the
//! classic local search applies:
//! - **2-opt** reverses a stretch of the order, replacing two links by two others;
//! - **Or-opt** moves a chain of one to three cells, either way round, between two
//!   other consecutive cells.
//!
//! The objective is `length + turn * turns`, where a turn is a change of heading at a
//! cell between its incoming and outgoing link (a link longer than one step counts as a
//! turn at both ends). Moves are judged by recomputing the objective over the few
//! cells around the links they change, so any objective of that local form works.
//!
//! Every improving move must remove a *wasteful* link (anything longer than one
//! straight step), so the search runs from a work list of wasteful links and tries only
//! new links to cells in the neighbour lists (cells within a small geodesic radius,
//! with their exact distances). Reversals and shifts are limited to a window of
//! positions, which keeps each move cheap on large maps. Distances beyond the radius
//! come from a bounded A* and are memoised; everything is deterministic (the memo is
//! only looked up, never iterated).

use crate::board::{Board, DIAGONAL, STRAIGHT, Search};
use std::collections::{HashMap, VecDeque};

const NONE: u32 = u32::MAX;
/// A distance that no move can afford.
const FAR: u32 = u32::MAX / 8;

/// Tunables of the local search.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Params {
    /// Neighbour-list radius in step-cost units.
    pub radius: u32,
    /// Longest stretch a move may reverse or shift, in positions.
    pub window: usize,
    /// Longest chain Or-opt moves.
    pub max_chain: usize,
    /// Cells a fallback distance search may settle.
    pub search_limit: usize,
    /// Cost of one turn (a change of heading between consecutive links) in step-cost
    /// units; 0 optimises length alone.
    pub turn: u32,
    /// Also start moves from straight links with a turn at one end (slower, fewer turns).
    pub turn_links: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            radius: 3 * STRAIGHT,
            window: 50_000,
            max_chain: 3,
            search_limit: 400,
            turn: 0,
            turn_links: false,
        }
    }
}

/// Cells with compact ids and the exact distances to the cells around each (from which
/// the neighbour lists are read: about 70 bytes a cell in all).
pub(crate) struct Metric<'b> {
    board: &'b Board,
    /// Board position of each id.
    pos: Vec<u32>,
    /// Id of each board position (`NONE` if not a reachable cell).
    id: Vec<u32>,
    /// Where the neighbour list of each id starts in `list` (one more entry at the end).
    start: Vec<u32>,
    /// The neighbour lists: box indices (into the id's `table` row) of the cells within
    /// the radius, nearest first, ties by position (which is id order).
    list: Vec<u8>,
    /// Row and column of each id.
    rc: Vec<(i32, i32)>,
    /// Exact distances to the cells of the `(2 BOX + 1)^2` box around each id (`u8::MAX`:
    /// not within [`TABLE_RADIUS`]).
    table: Vec<u8>,
    memo: HashMap<(u32, u32), u32, Fast>,
    beyond: std::collections::HashSet<(u32, u32), Fast>,
    search: Search,
    limit: usize,
}

/// The exact distances from `p` to the cells of its box (`row`, `SIDE * SIDE` entries,
/// `u8::MAX` where farther than [`TABLE_RADIUS`]). A walk of cost at most
/// `TABLE_RADIUS` has at most four steps (five cost at least 145), and one that leaves
/// the box cannot come back into it within four, so relaxing legal steps four times
/// inside the box is exact. `offset` is [`box_offsets`] for the board's width.
fn box_distances(board: &Board, p: usize, offset: &[isize; BOX_CELLS], row: &mut [u8]) {
    let center = (BOX * SIDE + BOX) as usize;
    row[center] = 0;
    // frontier: box indices whose distance changed in the last round
    let mut frontier = [0u8; BOX_CELLS];
    let mut next = [0u8; BOX_CELLS];
    let mut in_next = [false; BOX_CELLS];
    frontier[0] = center as u8;
    let mut nf = 1;
    for _ in 0..4 {
        let mut nn = 0;
        for &b in &frontier[..nf] {
            let q = (p as isize + offset[b as usize]) as usize;
            let base = row[b as usize] as u32;
            let to = &BOX_STEPS[b as usize];
            // the legal steps that stay in the box
            let mut moves = board.moves[q] & BOX_MOVES[b as usize];
            while moves != 0 {
                let dir = moves.trailing_zeros() as usize;
                moves &= moves - 1;
                let nd = base + if dir < 4 { STRAIGHT } else { DIAGONAL };
                let r = to[dir] as usize;
                if nd <= TABLE_RADIUS && nd < row[r] as u32 {
                    row[r] = nd as u8;
                    if !in_next[r] {
                        in_next[r] = true;
                        next[nn] = r as u8;
                        nn += 1;
                    }
                }
            }
        }
        for &r in &next[..nn] {
            in_next[r as usize] = false;
        }
        frontier[..nn].copy_from_slice(&next[..nn]);
        nf = nn;
        if nf == 0 {
            break;
        }
    }
}

/// Cells of the distance box.
const BOX_CELLS: usize = (SIDE * SIDE) as usize;

/// For each box index and direction, the box index one step that way (only read where
/// [`BOX_MOVES`] allows the direction).
const BOX_STEPS: [[u8; 8]; BOX_CELLS] = {
    let mut t = [[0u8; 8]; BOX_CELLS];
    let mut b = 0;
    while b < BOX_CELLS {
        let (br, bc) = (b as i32 / SIDE, b as i32 % SIDE);
        let mut d = 0;
        while d < 8 {
            let (r, c) = (br + STEPS[d].0, bc + STEPS[d].1);
            if r >= 0 && r < SIDE && c >= 0 && c < SIDE {
                t[b][d] = (r * SIDE + c) as u8;
            }
            d += 1;
        }
        b += 1;
    }
    t
};

/// For each box index, the directions (as a move mask) whose step stays in the box.
const BOX_MOVES: [u8; BOX_CELLS] = {
    let mut t = [0u8; BOX_CELLS];
    let mut b = 0;
    while b < BOX_CELLS {
        let (br, bc) = (b as i32 / SIDE, b as i32 % SIDE);
        let mut d = 0;
        while d < 8 {
            let (r, c) = (br + STEPS[d].0, bc + STEPS[d].1);
            if r >= 0 && r < SIDE && c >= 0 && c < SIDE {
                t[b] |= 1 << d;
            }
            d += 1;
        }
        b += 1;
    }
    t
};

/// The position offset of each box index from the box's centre on a board `w` wide.
fn box_offsets(w: usize) -> [isize; BOX_CELLS] {
    let mut o = [0isize; BOX_CELLS];
    for (b, o) in o.iter_mut().enumerate() {
        let (dr, dc) = (b as i32 / SIDE - BOX, b as i32 % SIDE - BOX);
        *o = dr as isize * w as isize + dc as isize;
    }
    o
}

/// `(row, column)` offsets of the directions N, E, S, W, NE, SE, SW, NW (the board's
/// direction order).
const STEPS: [(i32, i32); 8] = boustro_grid::Connectivity::EIGHT_OFFSETS;

/// Half the side of the distance box kept per cell.
const BOX: i32 = 3;
const SIDE: i32 = 2 * BOX + 1;
/// Distances up to this many step-cost units are kept in the box table.
const TABLE_RADIUS: u32 = BOX as u32 * DIAGONAL;

/// A fast deterministic hasher for pairs of ids (multiplicative).
#[derive(Clone, Copy, Default, Debug)]
struct FastHasher(u64);

impl std::hash::Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(5) ^ b as u64).wrapping_mul(0x51_7C_C1_B7_27_22_0A_95);
        }
    }
    fn write_u32(&mut self, v: u32) {
        self.0 = (self.0.rotate_left(32) ^ v as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

type Fast = std::hash::BuildHasherDefault<FastHasher>;

impl<'b> Metric<'b> {
    pub fn new(board: &'b Board, params: &Params) -> Metric<'b> {
        let mut id = vec![NONE; board.free.len()];
        let mut pos = Vec::with_capacity(board.count);
        for p in board.cells() {
            id[p] = pos.len() as u32;
            pos.push(p as u32);
        }
        let rc: Vec<(i32, i32)> = pos
            .iter()
            .map(|&p| ((p as usize / board.w) as i32, (p as usize % board.w) as i32))
            .collect();
        let cells = (SIDE * SIDE) as usize;
        let mut table = vec![u8::MAX; pos.len() * cells];
        let radius = params.radius.min(TABLE_RADIUS);
        let mut start = Vec::with_capacity(pos.len() + 1);
        let mut list = Vec::with_capacity(pos.len() * 24);
        let offset = box_offsets(board.w);
        for (&p, row) in pos.iter().zip(table.chunks_exact_mut(cells)) {
            box_distances(board, p as usize, &offset, row);
            start.push(list.len() as u32);
            // nearest first, ties by box index: sorted as (distance, index) keys
            let mut keys = [0u16; BOX_CELLS];
            let mut nk = 0;
            for (b, &d) in row.iter().enumerate() {
                if d > 0 && d as u32 <= radius {
                    keys[nk] = (d as u16) << 8 | b as u16;
                    nk += 1;
                }
            }
            keys[..nk].sort_unstable();
            list.extend(keys[..nk].iter().map(|&k| k as u8));
        }
        start.push(list.len() as u32);
        Metric {
            board,
            pos,
            id,
            start,
            list,
            rc,
            table,
            memo: HashMap::default(),
            beyond: std::collections::HashSet::default(),
            search: Search::new(board.free.len()),
            limit: params.search_limit,
        }
    }

    pub fn len(&self) -> usize {
        self.pos.len()
    }

    pub fn id_of(&self, p: usize) -> u32 {
        self.id[p]
    }

    pub fn pos_of(&self, i: u32) -> usize {
        self.pos[i as usize] as usize
    }

    /// The cells within the neighbour-list radius of `a` (not `a`), as `(id, distance)`
    /// nearest first, ties by id.
    pub fn neighbours(&self, a: u32) -> Near {
        self.near(a, u32::MAX)
    }

    /// The cells one legal step from `a`, as `(id, distance)` nearest first, ties by id.
    pub fn adjacent(&self, a: u32) -> Near {
        self.near(a, DIAGONAL)
    }

    /// The first entries of `a`'s neighbour list, up to distance `radius`.
    fn near(&self, a: u32, radius: u32) -> Near {
        let mut out = Near {
            buf: [(0, 0); 64],
            len: 0,
        };
        let row = &self.table[a as usize * (SIDE * SIDE) as usize..][..(SIDE * SIDE) as usize];
        let p = self.pos[a as usize] as isize;
        let w = self.board.w as isize;
        let list = &self.list[self.start[a as usize] as usize..self.start[a as usize + 1] as usize];
        for &b in list {
            let d = row[b as usize] as u32;
            if d > radius {
                break;
            }
            let (dr, dc) = (
                b as isize / SIDE as isize - BOX as isize,
                b as isize % SIDE as isize - BOX as isize,
            );
            out.buf[out.len] = (self.id[(p + dr * w + dc) as usize], d);
            out.len += 1;
        }
        out
    }

    /// The exact distance from the table (`true`) when `b` is in `a`'s box and within
    /// [`TABLE_RADIUS`], else a lower bound (`false`).
    #[inline]
    pub fn table_or_lower(&self, a: u32, b: u32) -> (u32, bool) {
        if a == b {
            return (0, true);
        }
        match self.boxed(a, b) {
            Some(u8::MAX) => (self.lower(a, b).max(TABLE_RADIUS + 1), false),
            Some(t) => (t as u32, true),
            None => (self.lower(a, b), false),
        }
    }

    /// The table entry of `b` in `a`'s box (`u8::MAX`: farther than [`TABLE_RADIUS`]),
    /// `None` when `b` is outside the box.
    #[inline]
    fn boxed(&self, a: u32, b: u32) -> Option<u8> {
        let (ra, ca) = self.rc[a as usize];
        let (rb, cb) = self.rc[b as usize];
        let (dr, dc) = (rb - ra, cb - ca);
        (dr.unsigned_abs() <= BOX as u32 && dc.unsigned_abs() <= BOX as u32).then(|| {
            self.table
                [a as usize * (SIDE * SIDE) as usize + ((dr + BOX) * SIDE + dc + BOX) as usize]
        })
    }

    /// A lower bound on [`Metric::d`] from the cells' rows and columns alone (octile, or
    /// Manhattan when four-connected).
    #[inline]
    pub fn lower(&self, a: u32, b: u32) -> u32 {
        let (ra, ca) = self.rc[a as usize];
        let (rb, cb) = self.rc[b as usize];
        let (dr, dc) = (ra.abs_diff(rb), ca.abs_diff(cb));
        let (lo, hi) = if dr < dc { (dr, dc) } else { (dc, dr) };
        if self.board.ndirs == 8 {
            (hi - lo) * STRAIGHT + lo * DIAGONAL
        } else {
            (hi + lo) * STRAIGHT
        }
    }

    /// The exact geodesic distance in step-cost units (for links of the current order).
    #[inline]
    pub fn d(&mut self, a: u32, b: u32) -> u32 {
        self.lookup(a, b, usize::MAX)
    }

    /// The distance if a bounded search finds it, else `FAR` (for proposed links: a
    /// move whose new link is that far is not worth making).
    #[inline]
    pub fn d_new(&mut self, a: u32, b: u32) -> u32 {
        let limit = self.limit;
        self.lookup(a, b, limit)
    }

    /// The distance from the box table when `b` is in `a`'s box, else from the memo or a
    /// search ([`Metric::lookup_far`], kept out of line so that this stays small).
    #[inline]
    fn lookup(&mut self, a: u32, b: u32, limit: usize) -> u32 {
        if a == b {
            return 0;
        }
        match self.boxed(a, b) {
            Some(t) if t != u8::MAX => t as u32,
            _ => self.lookup_far(a, b, limit),
        }
    }

    #[inline(never)]
    fn lookup_far(&mut self, a: u32, b: u32, limit: usize) -> u32 {
        let key = if a < b { (a, b) } else { (b, a) };
        if let Some(&d) = self.memo.get(&key) {
            return d;
        }
        if limit != usize::MAX && self.beyond.contains(&key) {
            return FAR;
        }
        let (pa, pb) = (self.pos_of(a), self.pos_of(b));
        match self.search.astar(self.board, pa, pb, limit, false) {
            Some((d, _)) => {
                self.memo.insert(key, d);
                d
            }
            None => {
                if limit != usize::MAX {
                    self.beyond.insert(key);
                }
                FAR
            }
        }
    }
}

/// Improve an open order of cell ids (`seq[0]` is the start and stays first; with
/// `closed`, the last element is the start again and stays last): a local descent, then
/// `kicks` rounds of iterated local search (a random chain move near a wasteful link,
/// descent, kept only if the objective did not get worse), from a fixed seed.
pub(crate) fn improve(
    m: &mut Metric<'_>,
    seq: &mut [u32],
    closed: bool,
    params: &Params,
    kicks: usize,
) {
    let n = seq.len();
    if n < 3 {
        return;
    }
    let mut at = vec![NONE; m.len()];
    for (k, &c) in seq.iter().enumerate() {
        if !(closed && k == n - 1) {
            at[c as usize] = k as u32;
        }
    }
    let last = if closed { n - 2 } else { n - 1 };
    let mut t = Tour {
        seq,
        at,
        last,
        params: *params,
        queue: VecDeque::new(),
        queued: vec![false; m.len()],
        turn_at: Vec::new(),
    };
    if params.turn > 0 {
        t.turn_at = vec![false; m.len()];
        for j in 1..n - 1 {
            let c = t.seq[j];
            t.turn_at[c as usize] = t.turn_here(m, j);
        }
    }
    for k in 0..n - 1 {
        if t.wasteful(m, k) {
            let c = t.seq[k];
            t.enqueue(c);
        }
    }
    t.descend(m, None, 20 * n + 1000);
    // a length-only order whose every link is one straight step is as short as any:
    // no kick can shorten it (kept up to date from the kicks' changes)
    let floor = (n as i64 - 1) * STRAIGHT as i64;
    let mut length = if params.turn == 0 && kicks > 0 {
        objective(m, t.seq, 0)
    } else {
        i64::MAX
    };
    let mut rng = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    let mut undo: Vec<Move> = Vec::new();
    for _ in 0..kicks {
        if length <= floor {
            break;
        }
        if next() % 3 == 0 {
            // a run kick: the run of unit steps after a transition (with the one or two
            // runs after it, at random), moved whole
            let i = 1 + (next() as usize) % (last.max(2) - 1);
            let runs = 1 + (next() as usize) % BLOCK_RUNS;
            if let Some(mv) = t.run_kick(m, i, runs) {
                length = length.saturating_add(t.kick(m, mv, &mut undo));
            }
            continue;
        }
        // a wasteful link near a random position
        let mut i = 1 + (next() as usize) % (last.max(2) - 1);
        let mut tries = 0;
        while i + 1 < t.n() && !t.wasteful(m, i) && tries < 64 {
            i += 1;
            tries += 1;
        }
        if i + 1 >= t.n() || i == 0 {
            continue;
        }
        let len = 1 + (next() as usize) % 8;
        let (s, k) = if next() % 2 == 0 {
            // chain after the link moved forward
            let s = i + 1;
            (s, s + len - 1 + 1 + (next() as usize) % 24)
        } else {
            // chain before the link moved backward
            if i + 1 < len + 1 {
                continue;
            }
            let s = i + 1 - len;
            (s, s.saturating_sub(2 + (next() as usize) % 24))
        };
        let e = s + len - 1;
        if s == 0 || e > last || k > last || (k + 1 >= s && k <= e) || k.abs_diff(s) > params.window
        {
            continue;
        }
        let mv = Move::Chain {
            s,
            len,
            k,
            rev: next() % 2 == 0,
        };
        length = length.saturating_add(t.kick(m, mv, &mut undo));
    }
}

/// Heading of the link `a -> b`: the direction index of a unit step, or `JUMP`.
const JUMP: u8 = 255;

fn heading(m: &Metric<'_>, a: u32, b: u32, d: u32) -> u8 {
    if d > DIAGONAL {
        return JUMP;
    }
    let (ra, ca) = m.rc[a as usize];
    let (rb, cb) = m.rc[b as usize];
    match (rb - ra, cb - ca) {
        (-1, 0) => 0,
        (0, 1) => 1,
        (1, 0) => 2,
        (0, -1) => 3,
        (-1, 1) => 4,
        (1, 1) => 5,
        (1, -1) => 6,
        (-1, -1) => 7,
        _ => JUMP,
    }
}

/// `sum of links + turn * turns at interior cells` of a short run of cells. Existing
/// links use exact distances; with `proposed`, links may be new and use bounded ones.
fn local(m: &mut Metric<'_>, cells: &[u32], turn: u32, proposed: bool) -> i64 {
    let mut cost = 0i64;
    let mut prev_h: Option<u8> = None;
    for w in cells.windows(2) {
        let d = if proposed {
            m.d_new(w[0], w[1])
        } else {
            m.d(w[0], w[1])
        };
        cost += d as i64;
        if turn > 0 {
            let h = heading(m, w[0], w[1], d);
            if let Some(ph) = prev_h
                && (ph == JUMP || h == JUMP || ph != h)
            {
                cost += turn as i64;
            }
            prev_h = Some(h);
        }
    }
    cost
}

#[derive(Clone, Copy, Debug)]
enum Move {
    /// Reverse positions `p..=q`.
    Reverse(usize, usize),
    /// Move the chain at `s..s+len` to after position `k`, reversed if `rev`.
    Chain {
        s: usize,
        len: usize,
        k: usize,
        rev: bool,
    },
}

struct Tour<'s> {
    seq: &'s mut [u32],
    at: Vec<u32>,
    last: usize,
    params: Params,
    queue: VecDeque<u32>,
    queued: Vec<bool>,
    /// With a turn cost: whether the order turns at each cell (by id; kept up to date by
    /// [`Tour::apply_tracked`]), so that moves are screened without headings.
    turn_at: Vec<bool>,
}

/// A neighbour list on the stack (at most 48 entries, nearest first).
pub(crate) struct Near {
    buf: [(u32, u32); 64],
    len: usize,
}

impl Near {
    pub fn items(&self) -> &[(u32, u32)] {
        &self.buf[..self.len]
    }
}

/// Collects a few cells into a stack buffer.
#[derive(Default)]
struct Run {
    buf: [u32; 16],
    len: usize,
}

impl Run {
    fn push(&mut self, c: u32) {
        if self.len < self.buf.len() {
            self.buf[self.len] = c;
            self.len += 1;
        }
    }
    fn cells(&self) -> &[u32] {
        &self.buf[..self.len]
    }
}

impl Tour<'_> {
    fn n(&self) -> usize {
        self.seq.len()
    }

    fn enqueue(&mut self, c: u32) {
        if !self.queued[c as usize] {
            self.queued[c as usize] = true;
            self.queue.push_back(c);
        }
    }

    fn clear_queue(&mut self) {
        while let Some(c) = self.queue.pop_front() {
            self.queued[c as usize] = false;
        }
    }

    /// Apply improving moves from the work list until it is empty or `max_moves` were
    /// made; returns the summed change of the objective (negative), logging the inverse
    /// of every move into `undo` if given.
    fn descend(
        &mut self,
        m: &mut Metric<'_>,
        mut undo: Option<&mut Vec<Move>>,
        max_moves: usize,
    ) -> i64 {
        let mut total = 0i64;
        let mut moves = 0usize;
        let n = self.n();
        while let Some(a) = self.queue.pop_front() {
            self.queued[a as usize] = false;
            let i = self.at[a as usize];
            if i == NONE || i as usize + 1 >= n || !self.wasteful(m, i as usize) {
                continue;
            }
            if let Some((mv, d)) = self.find(m, i as usize) {
                total += d;
                let touched = self.apply_tracked(m, mv);
                if let Some(u) = undo.as_deref_mut() {
                    u.push(self.inverse(mv));
                }
                for c in touched {
                    self.enqueue(c);
                }
                moves += 1;
                if moves >= max_moves {
                    self.clear_queue();
                    break;
                }
            }
        }
        total
    }

    /// The move that undoes `mv` (applied right after it).
    fn inverse(&self, mv: Move) -> Move {
        match mv {
            Move::Reverse(..) => mv,
            Move::Chain { s, len, k, rev } => {
                let e = s + len - 1;
                if k > e {
                    Move::Chain {
                        s: k + 1 - len,
                        len,
                        k: s - 1,
                        rev,
                    }
                } else {
                    Move::Chain {
                        s: k + 1,
                        len,
                        k: e,
                        rev,
                    }
                }
            }
        }
    }

    /// True if the link after position `k` is not a single straight step, or (when
    /// turns cost) the heading changes at one of its ends.
    fn wasteful(&self, m: &mut Metric<'_>, k: usize) -> bool {
        let n = self.n();
        if k + 1 >= n {
            return false;
        }
        if m.d(self.seq[k], self.seq[k + 1]) > STRAIGHT {
            return true;
        }
        if self.params.turn == 0 || !self.params.turn_links {
            return false;
        }
        self.turns_at(m, k) || self.turns_at(m, k + 1)
    }

    /// Whether the order changes heading at position `j` (never at either end).
    fn turn_here(&self, m: &mut Metric<'_>, j: usize) -> bool {
        if j == 0 || j + 1 >= self.n() {
            return false;
        }
        let (a, b, c) = (self.seq[j - 1], self.seq[j], self.seq[j + 1]);
        let (dab, dbc) = (m.d(a, b), m.d(b, c));
        let (h1, h2) = (heading(m, a, b, dab), heading(m, b, c, dbc));
        h1 == JUMP || h2 == JUMP || h1 != h2
    }

    /// [`Tour::turn_here`] from the kept flags where there are any.
    #[inline]
    fn turns_at(&self, m: &mut Metric<'_>, j: usize) -> bool {
        if self.turn_at.is_empty() {
            self.turn_here(m, j)
        } else {
            j != 0 && j + 1 < self.n() && self.turn_at[self.seq[j] as usize]
        }
    }

    /// [`Tour::apply`], keeping the turn flags of the cells whose links changed.
    fn apply_tracked(&mut self, m: &mut Metric<'_>, mv: Move) -> Vec<u32> {
        let touched = self.apply(mv);
        if !self.turn_at.is_empty() {
            for &c in &touched {
                if let Some(j) = self.pos(c) {
                    self.turn_at[c as usize] = self.turn_here(m, j);
                }
            }
        }
        touched
    }

    /// The cells at positions `lo..=hi` (clipped) of the order as it would be after
    /// `mv`, without applying it.
    fn after(&self, mv: Move, lo: usize, hi: usize) -> Run {
        let mut r = Run::default();
        let n = self.n();
        for k in lo..=hi.min(n - 1) {
            let src = match mv {
                Move::Reverse(p, q) if k >= p && k <= q => p + q - k,
                Move::Reverse(..) => k,
                Move::Chain { s, len, k: at, rev } => {
                    let e = s + len - 1;
                    if at > e {
                        // positions s..=at: the part after the chain moves left, chain at the end
                        if k < s || k > at {
                            k
                        } else if k + len <= at {
                            k + len
                        } else {
                            let off = k - (at + 1 - len);
                            if rev { e - off } else { s + off }
                        }
                    } else if k <= at || k > e {
                        k
                    } else if k <= at + len {
                        let off = k - (at + 1);
                        if rev { e - off } else { s + off }
                    } else {
                        k - len
                    }
                }
            };
            r.push(self.seq[src]);
        }
        r
    }

    fn before(&self, lo: usize, hi: usize) -> Run {
        let mut r = Run::default();
        for k in lo..=hi.min(self.n() - 1) {
            r.push(self.seq[k]);
        }
        r
    }

    /// The change of the summed link lengths alone (turns ignored) for a move.
    fn link_delta(&self, m: &mut Metric<'_>, mv: Move, bound: i64) -> i64 {
        let n = self.n();
        let l = |m: &mut Metric<'_>, a: usize, b: usize, new: bool| -> i64 {
            if b >= n {
                0
            } else if new {
                m.d_new(self.seq[a], self.seq[b]) as i64
            } else {
                m.d(self.seq[a], self.seq[b]) as i64
            }
        };
        let (old, new) = match mv {
            Move::Reverse(p, q) => (
                [(p - 1, p), (q, q + 1), (0, n)],
                [(p - 1, q), (p, q + 1), (0, n)],
            ),
            Move::Chain { s, len, k, rev } => {
                let e = s + len - 1;
                let (x, y) = if rev { (e, s) } else { (s, e) };
                (
                    [(s - 1, s), (e, e + 1), (k, k + 1)],
                    [(s - 1, e + 1), (k, x), (y, k + 1)],
                )
            }
        };
        let old: i64 = old.iter().map(|&(a, b)| l(m, a, b, false)).sum();
        // new links from the table where it has them, else their lower bounds first: a
        // move those already rule out needs no distance search
        let mut floor = -old;
        let mut exact = true;
        for &(a, b) in &new {
            if b < n {
                let (d, known) = m.table_or_lower(self.seq[a], self.seq[b]);
                floor += d as i64;
                exact &= known;
            }
        }
        if exact || floor >= bound {
            return floor;
        }
        new.iter().map(|&(a, b)| l(m, a, b, true)).sum::<i64>() - old
    }

    /// `objective after - objective before` for a move.
    fn delta(&self, m: &mut Metric<'_>, mv: Move) -> i64 {
        let n = self.n();
        let turn = self.params.turn;
        let eval = |m: &mut Metric<'_>, lo: usize, hi: usize| -> i64 {
            let before = self.before(lo, hi);
            let after = self.after(mv, lo, hi);
            local(m, after.cells(), turn, true) - local(m, before.cells(), turn, false)
        };
        match mv {
            Move::Reverse(p, q) => {
                if q <= p + 3 || q - p + 5 <= 16 {
                    eval(m, p.saturating_sub(2), (q + 2).min(n - 1))
                } else {
                    eval(m, p.saturating_sub(2), p + 1) + eval(m, q - 1, (q + 2).min(n - 1))
                }
            }
            Move::Chain { len, .. } if len > LONG_CHAIN => self.delta_long(m, mv),
            Move::Chain { s, len, k, rev } => {
                let e = s + len - 1;
                let lo = s.min(k + 1).saturating_sub(2);
                let hi = (e.max(k + 1) + 2).min(n - 1);
                if hi - lo < 16 {
                    return eval(m, lo, hi);
                }
                // far apart: the removal and the insertion separately
                let mut rb = Run::default();
                let mut ra = Run::default();
                for j in s.saturating_sub(2)..=(e + 2).min(n - 1) {
                    rb.push(self.seq[j]);
                    if j < s || j > e {
                        ra.push(self.seq[j]);
                    }
                }
                let mut ib = Run::default();
                let mut ia = Run::default();
                for j in k.saturating_sub(1)..=(k + 2).min(n - 1) {
                    ib.push(self.seq[j]);
                    ia.push(self.seq[j]);
                    if j == k {
                        for o in 0..len {
                            ia.push(self.seq[if rev { e - o } else { s + o }]);
                        }
                    }
                }
                local(m, ra.cells(), turn, true) - local(m, rb.cells(), turn, false)
                    + local(m, ia.cells(), turn, true)
                    - local(m, ib.cells(), turn, false)
            }
        }
    }

    /// The turns now at the cells whose turn can change under `mv` (the ends of the
    /// links it replaces; inside a reversed stretch every turn stays).
    fn turns_at_changed(&self, m: &mut Metric<'_>, mv: Move) -> i64 {
        let mut at = [usize::MAX; 6];
        match mv {
            Move::Reverse(p, q) => at[..4].copy_from_slice(&[p - 1, p, q, q + 1]),
            Move::Chain { s, len, k, .. } => {
                let e = s + len - 1;
                at.copy_from_slice(&[s - 1, s, e, e + 1, k, k + 1]);
            }
        }
        at.sort_unstable();
        let n = self.n();
        let mut count = 0;
        let mut last = usize::MAX;
        for &j in &at {
            if j == last || j == 0 || j >= n - 1 {
                continue;
            }
            last = j;
            if self.turns_at(m, j) {
                count += 1;
            }
        }
        count
    }

    /// [`Tour::delta`] for a chain longer than [`LONG_CHAIN`] (kicks only): the removal
    /// and the insertion as three windows of four cells when they are apart, else the
    /// whole stretch between them.
    fn delta_long(&self, m: &mut Metric<'_>, mv: Move) -> i64 {
        let Move::Chain { s, len, k, rev } = mv else {
            return 0;
        };
        let n = self.n();
        let turn = self.params.turn;
        let e = s + len - 1;
        let at = |j: isize| -> Option<u32> {
            (j >= 0 && (j as usize) < n).then(|| self.seq[j as usize])
        };
        let run = |js: &[isize]| -> Vec<u32> { js.iter().filter_map(|&j| at(j)).collect() };
        let (si, ei, ki) = (s as isize, e as isize, k as isize);
        let apart = ki >= ei + 4 || ki + 5 <= si;
        if apart {
            // only the links at s-1, e, k and the turns at s-1, s, e, e+1, k, k+1 change
            // (into links at s-1, k, the chain's far end, and turns at s-1, e+1, k, the
            // chain's two ends, k+1): each window of four holds one changed link with the
            // turns at its ends, and the chain's inner links and turns stay (a reversal
            // keeps every turn, since a turn is a change of heading either way round)
            let (x0, x1, y1, y0) = if rev {
                (ei, ei - 1, si + 1, si)
            } else {
                (si, si + 1, ei - 1, ei)
            };
            let before = local(m, &run(&[si - 2, si - 1, si, si + 1]), turn, false)
                + local(m, &run(&[ei - 1, ei, ei + 1, ei + 2]), turn, false)
                + local(m, &run(&[ki - 1, ki, ki + 1, ki + 2]), turn, false);
            let after = local(m, &run(&[si - 2, si - 1, ei + 1, ei + 2]), turn, true)
                + local(m, &run(&[ki - 1, ki, x0, x1]), turn, true)
                + local(m, &run(&[y1, y0, ki + 1, ki + 2]), turn, true);
            return after - before;
        }
        let lo = s.min(k + 1).saturating_sub(2);
        let hi = (e.max(k + 1) + 2).min(n - 1);
        let before = &self.seq[lo..=hi];
        let mut moved = before.to_vec();
        apply_chain(&mut moved, s - lo, len, k - lo, rev);
        local(m, &moved, turn, true) - local(m, before, turn, false)
    }

    /// Apply a move; returns the cells whose links changed.
    fn apply(&mut self, mv: Move) -> Vec<u32> {
        let n = self.n();
        let closed = self.last + 1 < n;
        let pick = |seq: &[u32], ks: &[usize]| -> Vec<u32> {
            ks.iter().filter(|&&k| k < n).map(|&k| seq[k]).collect()
        };
        match mv {
            Move::Reverse(p, q) => {
                let mut t = pick(self.seq, &[p.saturating_sub(1), p, q, q + 1]);
                self.seq[p..=q].reverse();
                for k in p..=q {
                    self.at[self.seq[k] as usize] = k as u32;
                }
                t.extend(pick(self.seq, &[p, q]));
                t
            }
            Move::Chain { s, len, k, rev } => {
                let e = s + len - 1;
                let t = pick(self.seq, &[s - 1, s, e, e + 1, k, k + 1]);
                let (lo, hi) = apply_chain(self.seq, s, len, k, rev);
                for j in lo..=hi {
                    if !(closed && j == n - 1) {
                        self.at[self.seq[j] as usize] = j as u32;
                    }
                }
                t
            }
        }
    }

    fn pos(&self, c: u32) -> Option<usize> {
        let j = self.at[c as usize];
        (j != NONE).then_some(j as usize)
    }

    /// One round of iterated local search: make `mv` (whatever it costs), descend, and
    /// undo both unless the objective did not get worse; returns the change kept (0 when
    /// undone). `undo` is scratch space.
    fn kick(&mut self, m: &mut Metric<'_>, mv: Move, undo: &mut Vec<Move>) -> i64 {
        undo.clear();
        let mut total = self.delta(m, mv);
        let touched = self.apply_tracked(m, mv);
        undo.push(self.inverse(mv));
        for c in touched {
            self.enqueue(c);
        }
        total += self.descend(m, Some(undo), 200);
        if total > 0 {
            while let Some(u) = undo.pop() {
                self.apply_tracked(m, u);
            }
            self.clear_queue();
            return 0;
        }
        total
    }

    /// The best place (even if worse) for the run of unit steps that follows the first
    /// transition (a link longer than a diagonal step) at or after position `i`, taken
    /// with the `runs - 1` runs after it (at most `MAX_RUN * runs` cells): next to a
    /// neighbour of either end of the block, either way round. `None` if there is none.
    fn run_kick(&self, m: &mut Metric<'_>, i: usize, runs: usize) -> Option<Move> {
        let last = self.last;
        let mut i = i;
        let mut tries = 0;
        while i < last && m.d(self.seq[i], self.seq[i + 1]) <= DIAGONAL {
            i += 1;
            tries += 1;
            if tries > 64 {
                return None;
            }
        }
        let s = i + 1;
        if s > last {
            return None;
        }
        let mut e = s;
        let mut more = runs;
        loop {
            while e < last
                && e + 1 - s < MAX_RUN * runs
                && m.d(self.seq[e], self.seq[e + 1]) <= DIAGONAL
            {
                e += 1;
            }
            if more <= 1 || e >= last || e + 1 - s >= MAX_RUN * runs {
                break;
            }
            more -= 1;
            e += 1;
        }
        let len = e + 1 - s;
        if len < 2 {
            return None;
        }
        let w = self.params.window;
        let mut best: Option<(i64, Move)> = None;
        for end in [self.seq[s], self.seq[e]] {
            let near = m.adjacent(end);
            for &(c, _) in near.items() {
                let Some(j) = self.pos(c) else { continue };
                for k in [j, j.wrapping_sub(1)] {
                    if k >= self.n() || k > last || (k + 1 >= s && k <= e) || k.abs_diff(s) > w {
                        continue;
                    }
                    for rev in [false, true] {
                        let mv = Move::Chain { s, len, k, rev };
                        let d = self.delta(m, mv);
                        if best.is_none_or(|(b, _)| d < b) {
                            best = Some((d, mv));
                        }
                    }
                }
            }
        }
        best.map(|(_, mv)| mv)
    }

    /// An improving move that removes the wasteful link after position `i`.
    fn find(&mut self, m: &mut Metric<'_>, i: usize) -> Option<(Move, i64)> {
        let w = self.params.window;
        let last = self.last;
        let (a, b) = (self.seq[i], self.seq[i + 1]);
        let e = m.d(a, b);
        let na = m.neighbours(a);
        let nb = m.neighbours(b);
        let (na, nb) = (na.items(), nb.items());
        // a move changes turns at six cells at most: skip it unless its links alone come
        // within that much of an improvement
        let slack = 6 * self.params.turn as i64;
        let turn = self.params.turn as i64;
        let try_move = |t: &Self, m: &mut Metric<'_>, mv: Move| -> Option<i64> {
            let ld = t.link_delta(m, mv, slack);
            if ld >= slack {
                return None;
            }
            // turns can only change at the ends of the changed links: the move cannot
            // improve by more than the turns there now
            if turn > 0 && ld - turn * t.turns_at_changed(m, mv) >= 0 {
                return None;
            }
            let d = if slack == 0 { ld } else { t.delta(m, mv) };
            (d < 0).then_some(d)
        };
        // 2-opt: new link (a, c)
        for &(c, dac) in na {
            if dac >= e + self.params.turn * 2 {
                break;
            }
            let Some(j) = self.pos(c) else { continue };
            if j > i + 1 && j <= last && j - i <= w {
                let mv = Move::Reverse(i + 1, j);
                if let Some(d) = try_move(self, m, mv) {
                    return Some((mv, d));
                }
            } else if j < i && i - j <= w {
                let mv = Move::Reverse(j + 1, i);
                if let Some(d) = try_move(self, m, mv) {
                    return Some((mv, d));
                }
            }
        }
        // 2-opt: new link (c, b)
        for &(c, dbc) in nb {
            if dbc >= e + self.params.turn * 2 {
                break;
            }
            let Some(j) = self.pos(c) else { continue };
            if j > i + 2 && j <= last + 1 && j - i <= w {
                let mv = Move::Reverse(i + 1, j - 1);
                if let Some(d) = try_move(self, m, mv) {
                    return Some((mv, d));
                }
            } else if j < i && j >= 1 && i - j <= w {
                let mv = Move::Reverse(j, i);
                if let Some(d) = try_move(self, m, mv) {
                    return Some((mv, d));
                }
            }
        }
        // Or-opt: a chain next to the link moved next to a neighbour of its ends
        for len in 1..=self.params.max_chain {
            let mut starts = Vec::with_capacity(2);
            if i + 1 > len {
                starts.push(i + 1 - len);
            }
            if i + len <= last {
                starts.push(i + 1);
            }
            for s in starts {
                let e = s + len - 1;
                if s == 0 || e > last {
                    continue;
                }
                let (x, y) = (self.seq[s], self.seq[e]);
                let (ax, ay) = (m.adjacent(x), m.adjacent(y));
                let mut cands = [0u32; 16];
                let mut nc = 0;
                for &(c, _) in ax.items().iter().chain(ay.items()) {
                    cands[nc] = c;
                    nc += 1;
                }
                let cands = &mut cands[..nc];
                cands.sort_unstable();
                let mut kept = 0;
                for j in 0..cands.len() {
                    if j == 0 || cands[j] != cands[kept - 1] {
                        cands[kept] = cands[j];
                        kept += 1;
                    }
                }
                for &c in &cands[..kept] {
                    let Some(j) = self.pos(c) else { continue };
                    for k in [j, j.wrapping_sub(1)] {
                        if k >= self.n() || (k + 1 >= s && k <= e) || k.abs_diff(s) > w || k > last
                        {
                            continue;
                        }
                        for rev in [false, true] {
                            let mv = Move::Chain { s, len, k, rev };
                            if let Some(d) = try_move(self, m, mv) {
                                return Some((mv, d));
                            }
                        }
                    }
                }
            }
        }
        // Or-opt: a chain near a or b moved into the link
        let close = |l: &[(u32, u32)]| {
            l.iter()
                .take_while(|&&(_, d)| d <= DIAGONAL)
                .map(|&(c, _)| c)
                .collect::<Vec<u32>>()
        };
        let (ca, cb) = (close(na), close(nb));
        for c in ca
            .iter()
            .copied()
            .chain(cb.iter().copied().filter(|c| !ca.contains(c)))
        {
            let Some(j) = self.pos(c) else { continue };
            for len in 1..=self.params.max_chain {
                for s in [j, (j + 1).saturating_sub(len)] {
                    let e = s + len - 1;
                    if s >= 1 && e <= last && (e < i || s > i + 1) && i.abs_diff(s) <= w {
                        for rev in [false, true] {
                            let mv = Move::Chain { s, len, k: i, rev };
                            if let Some(d) = try_move(self, m, mv) {
                                return Some((mv, d));
                            }
                        }
                    }
                }
            }
        }
        None
    }
}

/// Move the chain `s..s+len` of `seq` to after position `k` (reversed if `rev`); returns
/// the range of positions that changed.
fn apply_chain(seq: &mut [u32], s: usize, len: usize, k: usize, rev: bool) -> (usize, usize) {
    let e = s + len - 1;
    if k > e {
        seq[s..=k].rotate_left(len);
        if rev {
            seq[k + 1 - len..=k].reverse();
        }
        (s, k)
    } else {
        seq[k + 1..=e].rotate_right(len);
        if rev {
            seq[k + 1..k + 1 + len].reverse();
        }
        (k + 1, e)
    }
}

/// Longest run a run kick moves (per run it takes).
const MAX_RUN: usize = 48;

/// Most runs a run kick moves together (one to this many, at random).
const BLOCK_RUNS: usize = 3;

/// Chains longer than this (moved by run kicks only) get [`Tour::delta_long`].
const LONG_CHAIN: usize = 10;

/// The objective of an order (length in step-cost units plus `turn` per turn).
pub(crate) fn objective(m: &mut Metric<'_>, seq: &[u32], turn: u32) -> i64 {
    local(m, seq, turn, false)
}

#[cfg(test)]
mod tests {
    use super::*;
    use boustro_grid::components::reachable;
    use boustro_grid::{Cell, Connectivity, Grid};

    fn board(text: &str) -> (Grid, Board) {
        let g = Grid::from_ascii(text).unwrap();
        let r = reachable(&g, g.free_cells().next().unwrap());
        let b = Board::new(&g, &r, Connectivity::Eight);
        (g, b)
    }

    #[test]
    fn moves_never_worsen_and_delta_is_exact() {
        let (_, b) = board("........\n..#.....\n........\n....#...\n........\n.#......");
        for turn in [0, 8, 29] {
            let params = Params {
                turn,
                ..Params::default()
            };
            let mut m = Metric::new(&b, &params);
            // a poor order: row-major, always left to right
            let mut seq: Vec<u32> = (0..m.len() as u32).collect();
            let before = objective(&mut m, &seq, turn);
            improve(&mut m, &mut seq, false, &params, 200);
            let after = objective(&mut m, &seq, turn);
            assert!(after < before, "turn {turn}: {after} !< {before}");
            let mut sorted = seq.clone();
            sorted.sort();
            assert_eq!(
                sorted,
                (0..m.len() as u32).collect::<Vec<_>>(),
                "a permutation"
            );
            assert_eq!(seq[0], 0, "start stays first");
        }
    }

    /// A closed tour (the start first and last) stays closed: the local search and the
    /// kicks never move either end, and the tour gets shorter with the way back counted.
    #[test]
    fn closed_tours_keep_the_start_at_both_ends() {
        let (_, b) = board("........\n..#.....\n........\n....#...\n........\n.#......");
        for turn in [0, 8, 29] {
            let params = Params {
                turn,
                turn_links: turn > 0,
                ..Params::default()
            };
            let mut m = Metric::new(&b, &params);
            // row-major, always left to right, then back to the start
            let n = m.len() as u32;
            let mut seq: Vec<u32> = (0..n).chain([0]).collect();
            let before = objective(&mut m, &seq, turn);
            improve(&mut m, &mut seq, true, &params, 300);
            let after = objective(&mut m, &seq, turn);
            assert!(after < before, "turn {turn}: {after} !< {before}");
            assert_eq!((seq[0], seq[seq.len() - 1]), (0, 0), "turn {turn}");
            let mut inner = seq[..seq.len() - 1].to_vec();
            inner.sort_unstable();
            assert_eq!(inner, (0..n).collect::<Vec<_>>(), "a permutation");
        }
    }

    #[test]
    fn delta_matches_full_recount() {
        let (_, b) = board("..........\n..##......\n..........\n......#...\n..........");
        let params = Params {
            turn: 10,
            ..Params::default()
        };
        let mut m = Metric::new(&b, &params);
        let cells = m.len();
        let mut x = 12345u64;
        // open orders, and closed tours (the start again at the end, never moved)
        for closed in [false, true] {
            let mut base: Vec<u32> = (0..cells as u32).collect();
            if closed {
                base.push(0);
            }
            let n = base.len();
            // the last position a move may touch
            let last = if closed { n - 2 } else { n - 1 };
            for _ in 0..1500 {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                let mut seq = base.clone();
                // shuffle a little
                seq[1..=last].rotate_left((x % 7) as usize);
                let mut at = vec![NONE; cells];
                for (k, &c) in seq[..=last].iter().enumerate() {
                    at[c as usize] = k as u32;
                }
                let mut t = Tour {
                    seq: &mut seq,
                    at,
                    last,
                    params,
                    queue: VecDeque::new(),
                    queued: vec![false; cells],
                    turn_at: vec![false; cells],
                };
                // the turn flags as improve keeps them
                for j in 1..n - 1 {
                    let c = t.seq[j];
                    t.turn_at[c as usize] = t.turn_here(&mut m, j);
                }
                let r = |k: u64| (x >> k) as usize;
                let mv = if x.is_multiple_of(2) {
                    let p = 1 + r(8) % (last - 1);
                    let q = p + 1 + r(16) % (last - p);
                    Move::Reverse(p, q)
                } else {
                    // short chains (the descent's) and long ones (the run kicks')
                    let len = if r(40) % 3 == 0 {
                        LONG_CHAIN + 1 + r(8) % 12
                    } else {
                        1 + r(8) % 3
                    };
                    let s = 1 + r(12) % (last - len);
                    let k = r(20) % (last + 1);
                    if k + 1 >= s && k < s + len {
                        continue;
                    }
                    Move::Chain {
                        s,
                        len,
                        k,
                        rev: r(30) % 2 == 1,
                    }
                };
                let before = objective(&mut m, t.seq, 10);
                let original = t.seq.to_vec();
                let d = t.delta(&mut m, mv);
                t.apply_tracked(&mut m, mv);
                let after = objective(&mut m, t.seq, 10);
                assert_eq!(after - before, d, "closed {closed}: {mv:?}");
                if closed {
                    assert_eq!(t.seq[n - 1], 0, "the start stays last");
                }
                // the inverse move restores the order (used to undo rejected kicks)
                let inv = t.inverse(mv);
                t.apply_tracked(&mut m, inv);
                assert_eq!(t.seq.to_vec(), original, "{mv:?} then {inv:?}");
                t.apply_tracked(&mut m, mv);
                for (k, &c) in t.seq[..=last].iter().enumerate() {
                    assert_eq!(t.at[c as usize] as usize, k);
                }
                // the kept turn flags are the turns of the order as it is now
                for j in 1..n - 1 {
                    let kept = t.turns_at(&mut m, j);
                    assert_eq!(kept, t.turn_here(&mut m, j), "{mv:?}: position {j}");
                }
            }
        }
        let _ = Cell::new(0, 0);
    }
}
