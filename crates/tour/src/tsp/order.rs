//! The order of first visits with positions: [`Flat`], an array (every reversal
//! rewrites its stretch), and [`Blocked`], a two-level list in which reversing a long
//! stretch costs about the square root of the order's length instead of the stretch's.
//!
//! [`Blocked`] cuts the order into blocks, each a range of one backing array read either
//! way round. Reversing positions `p..=q` splits the blocks at both ends and turns the
//! blocks between around (their order and their direction), touching no cell; a short
//! stretch is rewritten in place instead. Cells keep their slot in the backing array,
//! so the position of a cell is its block's start plus its offset. When splits have
//! made too many blocks, the order is laid out again in blocks of the base size. The
//! local search is generic over the two, so orders below [`BLOCKED_FROM`] cells keep
//! the array's plain reads.

use super::NONE;
use std::cell::Cell as Memo;

/// Orders of at least this many cells are [`Blocked`] when moves may span more than
/// [`FLAT_WINDOW`] positions; others [`Flat`].
pub(super) const BLOCKED_FROM: usize = 200_000;

/// Moves spanning at most this many positions keep an order [`Flat`] (its reversals
/// are no longer than this; a blocked order would only slow its reads).
pub(super) const FLAT_WINDOW: usize = 50_000;

/// An order of cell ids with positions: what the local search reads and changes.
pub(super) trait Positions {
    /// Positions in the order.
    fn len(&self) -> usize;
    /// The cell at position `k`.
    fn get(&self, k: usize) -> u32;
    /// The position of cell `c` (its first, for the start of a closed order).
    fn pos(&self, c: u32) -> Option<usize>;
    /// Reverse positions `p..=q`.
    fn reverse(&mut self, p: usize, q: usize);
    /// Move the chain at positions `s..s + len` to after position `k`, reversed if
    /// `rev` (as [`super::apply_chain`]).
    fn shift(&mut self, s: usize, len: usize, k: usize, rev: bool);
    /// The cells in order.
    fn to_vec(&self) -> Vec<u32>;
}

/// The order as an array, with the position of every cell.
#[derive(Debug)]
pub(super) struct Flat {
    seq: Vec<u32>,
    at: Vec<u32>,
}

impl Flat {
    /// The order `seq` over cell ids below `cells`.
    pub(super) fn new(seq: &[u32], cells: usize) -> Flat {
        let mut at = vec![NONE; cells];
        for (k, &c) in seq.iter().enumerate().rev() {
            at[c as usize] = k as u32;
        }
        Flat {
            seq: seq.to_vec(),
            at,
        }
    }

    fn renumber(&mut self, lo: usize, hi: usize) {
        let at = &mut self.at;
        for (k, &c) in (lo as u32..).zip(&self.seq[lo..=hi]) {
            at[c as usize] = k;
        }
    }
}

impl Positions for Flat {
    #[inline(always)]
    fn len(&self) -> usize {
        self.seq.len()
    }

    #[inline(always)]
    fn get(&self, k: usize) -> u32 {
        self.seq[k]
    }

    #[inline(always)]
    fn pos(&self, c: u32) -> Option<usize> {
        let j = self.at[c as usize];
        (j != NONE).then_some(j as usize)
    }

    fn reverse(&mut self, p: usize, q: usize) {
        self.seq[p..=q].reverse();
        self.renumber(p, q);
    }

    fn shift(&mut self, s: usize, len: usize, k: usize, rev: bool) {
        let (lo, hi) = super::apply_chain(&mut self.seq, s, len, k, rev);
        self.renumber(lo, hi);
    }

    fn to_vec(&self) -> Vec<u32> {
        self.seq.clone()
    }
}

/// One block: slots `off..off + len` of the backing array, at positions
/// `start..start + len` of the order, read backwards if `rev`.
#[derive(Clone, Copy, Debug)]
struct Block {
    off: u32,
    len: u32,
    start: u32,
    rev: bool,
}

/// The order as a two-level list (see the module's documentation).
#[derive(Debug)]
pub(super) struct Blocked {
    /// The cells, block by block (each block a range).
    store: Vec<u32>,
    /// The slot of each cell id (`NONE` if absent; a cell listed twice, the start of a
    /// closed order, keeps its first slot).
    slot: Vec<u32>,
    /// The block of each slot.
    owner: Vec<u32>,
    blocks: Vec<Block>,
    /// Block ids in the order's order.
    ranked: Vec<u32>,
    /// The blocks in the order's order (copies of `blocks`, read by position).
    by_rank: Vec<Block>,
    /// Base block length.
    base: usize,
    /// Stretches up to this long are reversed in place.
    short: usize,
    /// The rank last read (reads come in runs).
    hit: Memo<[usize; 2]>,
}

impl Blocked {
    /// The order `seq` over cell ids below `cells`, in blocks of about the square root
    /// of its length.
    pub(super) fn new(seq: &[u32], cells: usize) -> Blocked {
        Blocked::with_base(seq, cells, ((seq.len() as f64).sqrt() as usize).max(64))
    }

    /// The order `seq` in blocks of `base` cells (stretches shorter than two blocks are
    /// reversed in place; with one block, every stretch).
    pub(super) fn with_base(seq: &[u32], cells: usize, base: usize) -> Blocked {
        let n = seq.len();
        let mut o = Blocked {
            store: Vec::new(),
            slot: vec![NONE; cells],
            owner: Vec::new(),
            blocks: Vec::new(),
            ranked: Vec::new(),
            by_rank: Vec::new(),
            base,
            short: if base >= n { n } else { 2 * base },
            hit: Memo::new([0, 0]),
        };
        o.lay_out(seq.to_vec());
        o
    }

    /// Lay `seq` out in blocks of the base length.
    fn lay_out(&mut self, seq: Vec<u32>) {
        let n = seq.len();
        self.store = seq;
        self.owner.clear();
        self.owner.resize(n, 0);
        self.blocks.clear();
        self.ranked.clear();
        self.by_rank.clear();
        let mut off = 0;
        while off < n {
            let len = self.base.min(n - off);
            let b = self.blocks.len() as u32;
            let bl = Block {
                off: off as u32,
                len: len as u32,
                start: off as u32,
                rev: false,
            };
            self.blocks.push(bl);
            self.ranked.push(b);
            self.by_rank.push(bl);
            self.owner[off..off + len].fill(b);
            off += len;
        }
        for s in (0..n).rev() {
            self.slot[self.store[s] as usize] = s as u32;
        }
        self.hit.set([0, 0]);
    }

    /// The cells in order.
    pub(super) fn to_vec(&self) -> Vec<u32> {
        let mut v = Vec::with_capacity(self.len());
        for bl in &self.by_rank {
            let r = &self.store[bl.off as usize..(bl.off + bl.len) as usize];
            if bl.rev {
                v.extend(r.iter().rev());
            } else {
                v.extend_from_slice(r);
            }
        }
        v
    }

    /// Positions in the order.
    pub(super) fn len(&self) -> usize {
        self.store.len()
    }

    /// The rank of the block holding position `k`.
    #[inline]
    fn rank_of(&self, k: usize) -> usize {
        let k = k as u32;
        let [r0, r1] = self.hit.get();
        let inside = |r: usize| k.wrapping_sub(self.by_rank[r].start) < self.by_rank[r].len;
        if inside(r0) {
            return r0;
        }
        if inside(r1) {
            self.hit.set([r1, r0]);
            return r1;
        }
        let r = self.by_rank.partition_point(|b| b.start <= k) - 1;
        self.hit.set([r, r0]);
        r
    }

    /// The slot of position `k`.
    #[inline]
    fn slot_at(&self, k: usize) -> usize {
        let bl = self.by_rank[self.rank_of(k)];
        let o = k as u32 - bl.start;
        (if bl.rev {
            bl.off + bl.len - 1 - o
        } else {
            bl.off + o
        }) as usize
    }

    /// The cell at position `k`.
    #[inline]
    pub(super) fn get(&self, k: usize) -> u32 {
        self.store[self.slot_at(k)]
    }

    /// The position of cell `c` (its first, for the start of a closed order).
    #[inline]
    pub(super) fn pos(&self, c: u32) -> Option<usize> {
        let s = self.slot[c as usize];
        if s == NONE {
            return None;
        }
        let bl = self.blocks[self.owner[s as usize] as usize];
        let o = if bl.rev {
            bl.off + bl.len - 1 - s
        } else {
            s - bl.off
        };
        Some((bl.start + o) as usize)
    }

    /// Put `cells` at positions `lo..lo + cells.len()` (a rearrangement of what is
    /// there; never the first or a closed order's last position, whose cell is listed
    /// twice).
    pub(super) fn write(&mut self, lo: usize, cells: &[u32]) {
        for (j, &c) in cells.iter().enumerate() {
            let s = self.slot_at(lo + j);
            self.store[s] = c;
            self.slot[c as usize] = s as u32;
        }
    }

    /// The cells at positions `lo..=hi`.
    pub(super) fn read(&self, lo: usize, hi: usize) -> Vec<u32> {
        (lo..=hi).map(|k| self.get(k)).collect()
    }

    /// Move the chain at positions `s..s + len` to after position `k`, reversed if
    /// `rev` (as [`super::apply_chain`]); returns the range of positions that changed.
    pub(super) fn shift(&mut self, s: usize, len: usize, k: usize, rev: bool) -> (usize, usize) {
        let e = s + len - 1;
        let (lo, hi) = if k > e { (s, k) } else { (k + 1, e) };
        if hi - lo < self.short {
            let mut cells = self.read(lo, hi);
            let m = cells.len();
            if k > e {
                cells.rotate_left(len);
                if rev {
                    cells[m - len..].reverse();
                }
            } else {
                cells.rotate_right(len);
                if rev {
                    cells[..len].reverse();
                }
            }
            self.write(lo, &cells);
            return (lo, hi);
        }
        // a rotation as three reversals (the chain's own one left out to reverse it)
        let (a, b) = if k > e {
            ((s, e), (e + 1, k))
        } else {
            ((k + 1, s - 1), (s, e))
        };
        if !(rev && k > e) {
            self.reverse(a.0, a.1);
        }
        if !(rev && k < s) {
            self.reverse(b.0, b.1);
        }
        self.reverse(lo, hi);
        (lo, hi)
    }

    /// Reverse positions `p..=q`.
    pub(super) fn reverse(&mut self, p: usize, q: usize) {
        if q <= p {
            return;
        }
        if q - p < self.short {
            let mut cells = self.read(p, q);
            cells.reverse();
            self.write(p, &cells);
            return;
        }
        let r1 = self.split(p);
        let r2 = if q + 1 < self.len() {
            self.split(q + 1)
        } else {
            self.ranked.len()
        };
        self.ranked[r1..r2].reverse();
        self.by_rank[r1..r2].reverse();
        let mut at = p as u32;
        for r in r1..r2 {
            let b = &mut self.by_rank[r];
            b.rev = !b.rev;
            b.start = at;
            at += b.len;
            self.blocks[self.ranked[r] as usize] = *b;
        }
        if self.ranked.len() > 4 * self.len().div_ceil(self.base) {
            let v = self.to_vec();
            self.lay_out(v);
        }
    }

    /// Make a block start at position `k` (`0 < k < len`); returns its rank.
    fn split(&mut self, k: usize) -> usize {
        let r = self.rank_of(k);
        let id = self.ranked[r];
        let bl = self.blocks[id as usize];
        let cut = k as u32 - bl.start;
        if cut == 0 {
            return r;
        }
        // positions start..k and k..start+len; in slots, the first part is the low
        // range unless the block reads backwards
        let (first, second) = if bl.rev {
            let hi = Block {
                off: bl.off + bl.len - cut,
                len: cut,
                start: bl.start,
                rev: true,
            };
            let lo = Block {
                off: bl.off,
                len: bl.len - cut,
                start: k as u32,
                rev: true,
            };
            (hi, lo)
        } else {
            let lo = Block {
                off: bl.off,
                len: cut,
                start: bl.start,
                rev: false,
            };
            let hi = Block {
                off: bl.off + cut,
                len: bl.len - cut,
                start: k as u32,
                rev: false,
            };
            (lo, hi)
        };
        // the old id keeps the larger part; the smaller part's slots get a new owner
        let new = self.blocks.len() as u32;
        let (keep, moved, moved_first) = if first.len >= second.len {
            (first, second, false)
        } else {
            (second, first, true)
        };
        self.blocks[id as usize] = keep;
        self.blocks.push(moved);
        self.owner[moved.off as usize..(moved.off + moved.len) as usize].fill(new);
        let (a, b) = if moved_first { (new, id) } else { (id, new) };
        self.ranked[r] = a;
        self.ranked.insert(r + 1, b);
        self.by_rank[r] = first;
        self.by_rank.insert(r + 1, second);
        r + 1
    }
}

impl Positions for Blocked {
    fn len(&self) -> usize {
        Blocked::len(self)
    }

    fn get(&self, k: usize) -> u32 {
        Blocked::get(self, k)
    }

    fn pos(&self, c: u32) -> Option<usize> {
        Blocked::pos(self, c)
    }

    fn reverse(&mut self, p: usize, q: usize) {
        Blocked::reverse(self, p, q);
    }

    fn shift(&mut self, s: usize, len: usize, k: usize, rev: bool) {
        Blocked::shift(self, s, len, k, rev);
    }

    fn to_vec(&self) -> Vec<u32> {
        Blocked::to_vec(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Orders in small blocks under many reversals and chain shifts (short, long, up to
    /// the ends) read, position and lay out exactly as a flat array moved the same way.
    #[test]
    fn blocked_order_matches_a_flat_array() {
        for (n, base) in [(3000, 16), (5000, 70), (BLOCKED_FROM + 123, 450)] {
            let seq: Vec<u32> = (0..n as u32).collect();
            let mut flat = seq.clone();
            let mut o = if n > BLOCKED_FROM {
                Blocked::new(&seq, n)
            } else {
                Blocked::with_base(&seq, n, base)
            };
            assert!(o.ranked.len() > 1, "blocked");
            let mut rng = 7u64;
            let mut next = move |k: usize| {
                rng ^= rng << 13;
                rng ^= rng >> 7;
                rng ^= rng << 17;
                (rng % k.max(1) as u64) as usize
            };
            for round in 0..2000 {
                let p = 1 + next(n - 2);
                let span = if round % 3 == 0 {
                    next(n - p)
                } else {
                    next(40.min(n - p))
                };
                if round % 2 == 0 {
                    let q = p + span;
                    o.reverse(p, q);
                    flat[p..=q].reverse();
                } else {
                    let len = 1 + next(12.min(n - p));
                    let k = next(n);
                    if k + 1 >= p && k < p + len {
                        continue;
                    }
                    let rev = next(2) == 1;
                    o.shift(p, len, k, rev);
                    super::super::apply_chain(&mut flat, p, len, k, rev);
                }
                if round % 400 == 0 {
                    assert_eq!(o.to_vec(), flat, "n {n}, round {round}");
                }
                for _ in 0..5 {
                    let k = next(n);
                    assert_eq!(o.get(k), flat[k]);
                    assert_eq!(o.pos(flat[k]), Some(k));
                }
            }
            assert_eq!(o.to_vec(), flat);
            assert!((0..n).all(|k| o.pos(flat[k]) == Some(k)));
        }
    }
}
