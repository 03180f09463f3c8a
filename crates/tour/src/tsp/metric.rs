//! The distances the local search reads: a box of exact distances around each cell,
//! neighbour lists from it, and a bounded, memoised search beyond it.

use super::{FAR, NONE, Params};
use crate::board::{Board, DIAGONAL, STRAIGHT, Search};
use std::collections::HashMap;

/// Cells with compact ids and the exact distances to the cells around each (from which
/// the neighbour lists are read: about 95 bytes a cell in all).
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
    pub(super) rc: Vec<(i32, i32)>,
    /// Exact distances to the cells of the `(2 BOX + 1)^2` box around each id (`u8::MAX`:
    /// not within [`TABLE_RADIUS`]).
    table: Vec<u8>,
    /// The board position offset of each box index from the box's centre.
    offset: [isize; BOX_CELLS],
    memo: HashMap<(u32, u32), u32, Fast>,
    beyond: std::collections::HashSet<(u32, u32), Fast>,
    search: Search,
    limit: usize,
}

/// The exact distances from `p` to the cells of its box (`row`, `SIDE * SIDE` entries,
/// `u8::MAX` where farther than [`TABLE_RADIUS`]). A walk of cost at most
/// `TABLE_RADIUS` has at most `BOX + 1` steps (`BOX + 2` cost more), and one that
/// leaves the box (`BOX + 1` steps out) cannot come back into it within them, so
/// relaxing legal steps `BOX + 1` times inside the box is exact. `offset` is
/// [`box_offsets`] for the board's width.
fn box_distances(board: &Board, p: usize, offset: &[isize; BOX_CELLS], row: &mut [u8]) {
    let center = (BOX * SIDE + BOX) as usize;
    row[center] = 0;
    // frontier: box indices whose distance changed in the last round
    let mut frontier = [0u8; BOX_CELLS];
    let mut next = [0u8; BOX_CELLS];
    let mut in_next = [false; BOX_CELLS];
    frontier[0] = center as u8;
    let mut nf = 1;
    for _ in 0..=BOX {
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

/// Whether every cell of the box around `p` is reachable: its [`box_distances`] are then
/// those of an open box, the same for every such `p` (a legal step between two cells of
/// the box depends only on cells of the box, as a diagonal's two orthogonal cells lie
/// between its ends).
fn open_box(board: &Board, p: usize) -> bool {
    let (w, b) = (board.w, BOX as usize);
    let (r, c) = (p / w, p % w);
    if r < b || c < b || c + b >= w || (r + b + 1) * w > board.free.len() {
        return false;
    }
    (r - b..=r + b).all(|rr| {
        board.free[rr * w + c - b..=rr * w + c + b]
            .iter()
            .all(|&f| f)
    })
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

/// Half the side of the distance box kept per cell (7 x 7; 9 x 9 gave a fifth fewer
/// distance searches and 3-6 % less time on 50x50 maps, but 8 % more on random 20 %
/// 500x500 and 20 % more on 4-connected depot at `--tool-cells 2`, for 32 more bytes a
/// cell).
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
        // the row and list of the first box with every cell reachable: every such box
        // has the same (open indoor maps are mostly such boxes)
        let mut open: Option<(Vec<u8>, Vec<u8>)> = None;
        for (&p, row) in pos.iter().zip(table.chunks_exact_mut(cells)) {
            start.push(list.len() as u32);
            let is_open = open_box(board, p as usize);
            if let Some((open_row, open_list)) = open.as_ref().filter(|_| is_open) {
                row.copy_from_slice(open_row);
                list.extend_from_slice(open_list);
                continue;
            }
            box_distances(board, p as usize, &offset, row);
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
            // (the nearest NEAR_CAP: the default radius has at most 28)
            nk = nk.min(NEAR_CAP);
            let from = list.len();
            list.extend(keys[..nk].iter().map(|&k| k as u8));
            if is_open {
                open = Some((row.to_vec(), list[from..].to_vec()));
            }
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
            offset,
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
            buf: [(0, 0); NEAR_CAP],
            len: 0,
        };
        let row = &self.table[a as usize * (SIDE * SIDE) as usize..][..(SIDE * SIDE) as usize];
        let p = self.pos[a as usize] as isize;
        let list = &self.list[self.start[a as usize] as usize..self.start[a as usize + 1] as usize];
        for &b in list {
            let d = row[b as usize] as u32;
            if d > radius {
                break;
            }
            out.buf[out.len] = (self.id[(p + self.offset[b as usize]) as usize], d);
            out.len += 1;
        }
        out
    }

    /// The exact distance from the table (`true`) when `b` is in `a`'s box and within
    /// [`TABLE_RADIUS`], else a lower bound (`false`).
    #[inline(always)]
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
    #[inline(always)]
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
    #[inline(always)]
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
        // most far links on open maps are as long as their lower bound; a search would
        // settle no more cells than that rectangle holds, so within the limit it gives
        // the same answer
        let found = if self.board.octile_path(pa, pb, limit) {
            Some(self.board.octile(pa, pb))
        } else {
            self.search
                .astar(self.board, pa, pb, limit, false)
                .map(|(d, _)| d)
        };
        match found {
            Some(d) => {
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

/// Most entries of a neighbour list (the cells within 3 straight steps: at most 28).
const NEAR_CAP: usize = 32;

/// A neighbour list on the stack (at most [`NEAR_CAP`] entries, nearest first).
pub(crate) struct Near {
    buf: [(u32, u32); NEAR_CAP],
    len: usize,
}

impl Near {
    pub fn items(&self) -> &[(u32, u32)] {
        &self.buf[..self.len]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use boustro_grid::components::reachable;
    use boustro_grid::{Cell, Connectivity, Grid};

    /// The table and lists with the open-box shortcut are those of [`box_distances`] run
    /// on every cell, on a map with open boxes, boxes cut by walls and boxes at its edge.
    #[test]
    fn open_boxes_get_the_rows_and_lists_of_a_full_search() {
        // 18 x 22, a lone obstacle and a wall
        let text: String = (0..18)
            .map(|r| {
                (0..22)
                    .map(|c| match (r, c) {
                        (3, 6) | (8, 3..=6) => '#',
                        _ => '.',
                    })
                    .chain(['\n'])
                    .collect::<String>()
            })
            .collect();
        let grid = Grid::from_ascii(text.trim_end()).unwrap();
        let reach = reachable(&grid, Cell::new(0, 0));
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let board = Board::new(&grid, &reach, conn);
            let params = Params::default();
            let m = Metric::new(&board, &params);
            let offset = box_offsets(board.w);
            let mut opened = 0;
            for (i, &p) in m.pos.iter().enumerate() {
                let mut row = [u8::MAX; BOX_CELLS];
                box_distances(&board, p as usize, &offset, &mut row);
                assert_eq!(
                    &m.table[i * BOX_CELLS..][..BOX_CELLS],
                    &row[..],
                    "row of {p}"
                );
                // the list: nearest first, ties by box index
                let mut want: Vec<(u8, usize)> = (0..BOX_CELLS)
                    .filter(|&b| row[b] > 0 && row[b] as u32 <= params.radius.min(TABLE_RADIUS))
                    .map(|b| (row[b], b))
                    .collect();
                want.sort();
                let got = &m.list[m.start[i] as usize..m.start[i + 1] as usize];
                let want: Vec<u8> = want.iter().map(|&(_, b)| b as u8).collect();
                assert_eq!(got, &want[..], "list of {p}");
                opened += usize::from(open_box(&board, p as usize));
            }
            // the shortcut was taken, and not everywhere
            assert!(opened > 10 && opened < m.len(), "{opened} open boxes");
        }
    }
}
