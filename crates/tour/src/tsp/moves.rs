//! The moves on the order (2-opt reversals and Or-opt chain shifts): their exact
//! changes of the objective, applying and undoing them, and the descent from a work
//! list of wasteful links.

use super::order::Positions;
use super::{DEADLINE_EVERY, JUMP, Metric, Move, Tour, heading, past};
use crate::board::{DIAGONAL, STRAIGHT};

impl<O: Positions> Tour<O> {
    pub(super) fn n(&self) -> usize {
        self.seq.len()
    }

    pub(super) fn enqueue(&mut self, c: u32) {
        if !self.queued[c as usize] {
            self.queued[c as usize] = true;
            self.queue.push_back(c);
        }
    }

    pub(super) fn clear_queue(&mut self) {
        while let Some(c) = self.queue.pop_front() {
            self.queued[c as usize] = false;
        }
    }

    /// Apply improving moves from the work list until it is empty, `max_moves` were
    /// made or the deadline has passed; returns the summed change of the objective (negative), logging the inverse
    /// of every move into `undo` if given.
    pub(super) fn descend(
        &mut self,
        m: &mut Metric<'_>,
        mut undo: Option<&mut Vec<Move>>,
        max_moves: usize,
    ) -> i64 {
        let mut total = 0i64;
        let mut moves = 0usize;
        let mut taken = 0usize;
        let n = self.n();
        while let Some(a) = self.queue.pop_front() {
            self.queued[a as usize] = false;
            taken += 1;
            // (at the first link too: a descent begun after the deadline makes no move)
            if taken % DEADLINE_EVERY == 1 && past(self.params.deadline) {
                self.clear_queue();
                break;
            }
            let Some(i) = self.pos(a) else { continue };
            if i + 1 >= n || !self.wasteful(m, i) {
                continue;
            }
            if let Some((mv, d)) = self.find(m, i) {
                let touched = self.apply_tracked(m, mv);
                // (a move up to the cap is no improvement to `delta_below`)
                debug_assert!(self.turns < self.turn_cap);
                total += d;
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
                if self.turns < self.stop_below {
                    // (the queue stays: the descent may go on from here)
                    break;
                }
            }
        }
        total
    }

    /// The move that undoes `mv` (applied right after it).
    pub(super) fn inverse(&self, mv: Move) -> Move {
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
    pub(super) fn wasteful(&self, m: &mut Metric<'_>, k: usize) -> bool {
        let n = self.n();
        if k + 1 >= n {
            return false;
        }
        if m.d(self.seq.get(k), self.seq.get(k + 1)) > STRAIGHT {
            return true;
        }
        if self.params.turn == 0 || !self.params.turn_links {
            return false;
        }
        self.turns_at(m, k) || self.turns_at(m, k + 1)
    }

    /// Whether the order changes heading at position `j` (never at either end).
    pub(super) fn turn_here(&self, m: &mut Metric<'_>, j: usize) -> bool {
        if j == 0 || j + 1 >= self.n() {
            return false;
        }
        let (a, b, c) = (self.seq.get(j - 1), self.seq.get(j), self.seq.get(j + 1));
        let (dab, dbc) = (m.d(a, b), m.d(b, c));
        let (h1, h2) = (heading(m, a, b, dab), heading(m, b, c, dbc));
        h1 == JUMP || h2 == JUMP || h1 != h2
    }

    /// [`Tour::turn_here`] from the kept flags where there are any.
    #[inline]
    pub(super) fn turns_at(&self, m: &mut Metric<'_>, j: usize) -> bool {
        if self.turn_at.is_empty() {
            self.turn_here(m, j)
        } else {
            j != 0 && j + 1 < self.n() && self.turn_at[self.seq.get(j) as usize]
        }
    }

    /// [`Tour::apply`], keeping the turn flags of the cells whose links changed.
    pub(super) fn apply_tracked(&mut self, m: &mut Metric<'_>, mv: Move) -> Vec<u32> {
        let touched = self.apply(mv);
        if !self.turn_at.is_empty() {
            for &c in &touched {
                if let Some(j) = self.pos(c) {
                    let here = self.turn_here(m, j);
                    let was = std::mem::replace(&mut self.turn_at[c as usize], here);
                    self.turns = self.turns + usize::from(here) - usize::from(was);
                }
            }
        }
        touched
    }

    /// The change of the summed link lengths alone (turns ignored) for a move; at or
    /// above `bound`, possibly only a lower bound on it.
    pub(super) fn link_delta(&self, m: &mut Metric<'_>, mv: Move, bound: i64) -> i64 {
        let n = self.n();
        let l = |m: &mut Metric<'_>, a: usize, b: usize, new: bool| -> i64 {
            if b >= n {
                0
            } else if new {
                m.d_new(self.seq.get(a), self.seq.get(b)) as i64
            } else {
                m.d(self.seq.get(a), self.seq.get(b)) as i64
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
        let mut lower = [None; 3];
        for (j, &(a, b)) in new.iter().enumerate() {
            if b < n {
                let (d, known) = m.table_or_lower(self.seq.get(a), self.seq.get(b));
                floor += d as i64;
                if !known {
                    lower[j] = Some(d);
                }
            }
        }
        // then the searches one by one, each raising the floor: the first that reaches
        // `bound` settles it (the caller only needs the change below `bound`)
        for (j, &(a, b)) in new.iter().enumerate() {
            if floor >= bound {
                break;
            }
            if let Some(d) = lower[j] {
                floor += l(m, a, b, true) - d as i64;
            }
        }
        floor
    }

    /// What taking the chain at positions `s..=e` out adds to [`Tour::chain_screen`],
    /// the same wherever it goes: [`Tour::removal_links`] less the turn cost of the turns
    /// now at the ends of the links it replaces.
    pub(super) fn removal_part(&self, m: &mut Metric<'_>, s: usize, e: usize) -> i64 {
        let links = self.removal_links(m, s, e);
        self.less_removal_turns(m, s, e, links)
    }

    /// The lower bound of the new link `(s - 1, e + 1)` less the two links it replaces
    /// when the chain at positions `s..=e` is taken out.
    #[inline(always)]
    pub(super) fn removal_links(&self, m: &mut Metric<'_>, s: usize, e: usize) -> i64 {
        let at = |j: usize| self.seq.get(j);
        let mut part = -(m.d(at(s - 1), at(s)) as i64);
        if e + 1 < self.n() {
            part += m.table_or_lower(at(s - 1), at(e + 1)).0 as i64 - m.d(at(e), at(e + 1)) as i64;
        }
        part
    }

    /// `links` less the turn cost of the turns now at the ends of the links that taking
    /// the chain at positions `s..=e` out replaces.
    pub(super) fn less_removal_turns(
        &self,
        m: &mut Metric<'_>,
        s: usize,
        e: usize,
        links: i64,
    ) -> i64 {
        if self.params.turn == 0 {
            return links;
        }
        let ends: &[usize] = if e == s {
            &[s - 1, s, s + 1]
        } else {
            &[s - 1, s, e, e + 1]
        };
        let turns = ends.iter().filter(|&&j| self.turns_at(m, j)).count();
        links - self.params.turn as i64 * turns as i64
    }

    /// A lower bound on what [`Move::Chain`] `mv` of the chain ending at `e` can gain
    /// back from its [`Tour::removal_part`]: [`Tour::link_delta`]'s first floor (new
    /// links by their table distances or lower bounds, no search) less the turn cost of
    /// every turn whose cell's links change, plus that of the turns the move makes for
    /// certain ([`Tour::chain_jump_turns`]); when the new links, counted as a straight
    /// step each, already bring it to 0, that smaller bound. At 0 or above the move
    /// cannot improve the objective, and needs no closer look.
    #[inline(always)]
    pub(super) fn chain_screen(&self, m: &mut Metric<'_>, removal: i64, e: usize, mv: Move) -> i64 {
        let Move::Chain { s, k, rev, .. } = mv else {
            return i64::MIN;
        };
        let at = |j: usize| self.seq.get(j);
        let (x, y) = if rev { (e, s) } else { (s, e) };
        let mut screen = removal;
        if self.params.turn > 0 {
            // (the removal counted the turns at `s - 1` and `e + 1` already)
            let turns = usize::from(k != e + 1 && self.turns_at(m, k))
                + usize::from(k + 2 != s && self.turns_at(m, k + 1));
            screen -= self.params.turn as i64 * turns as i64;
        }
        let inside = k + 1 < self.n();
        if inside {
            screen -= m.d(at(k), at(k + 1)) as i64;
        }
        // each new link joins two cells, at least a straight step: often that settles it
        let new = if inside { 2 } else { 1 };
        if screen + new * STRAIGHT as i64 >= 0 {
            return screen + new * STRAIGHT as i64;
        }
        let kx = m.table_or_lower(at(k), at(x)).0;
        screen += kx as i64;
        let yk = if inside {
            m.table_or_lower(at(y), at(k + 1)).0
        } else {
            0
        };
        screen += yk as i64;
        if self.params.turn > 0 && screen < 0 {
            let certain = self.chain_jump_turns(m, mv, kx, yk);
            screen += self.params.turn as i64 * certain.len as i64;
        }
        screen
    }

    /// The positions of the cells that turn after chain move `mv` for certain: where a
    /// new link is longer than a diagonal step (`kx`, `yk`: lower bounds of the links
    /// from `k` to the chain and from it to `k + 1`, and the gap's new link from the
    /// table), a jump, so its end cells turn wherever they keep a link on the other side.
    pub(super) fn chain_jump_turns(&self, m: &Metric<'_>, mv: Move, kx: u32, yk: u32) -> Marks {
        let mut certain = Marks::default();
        let Move::Chain { s, len, k, rev } = mv else {
            return certain;
        };
        let n = self.n();
        let e = s + len - 1;
        let inside = k + 1 < n;
        let (x, y) = if rev { (e, s) } else { (s, e) };
        if kx > DIAGONAL {
            // k keeps its link before it (k - 1, or the gap's end when the chain was
            // right before it); the chain's first cell one after it, unless it is last
            if k >= 1 {
                certain.add(k);
            }
            if len > 1 || inside {
                certain.add(x);
            }
        }
        if inside && yk > DIAGONAL {
            certain.add(y);
            // k + 1 keeps a link after it unless the chain was all that followed it
            let followed = if k + 2 == s { e + 1 < n } else { k + 2 < n };
            if followed {
                certain.add(k + 1);
            }
        }
        if e + 1 < n {
            // (the chain's removal looked this bound up too: passing it down costs more)
            let gap = m.table_or_lower(self.seq.get(s - 1), self.seq.get(e + 1)).0;
            if gap > DIAGONAL {
                if s >= 2 {
                    certain.add(s - 1);
                }
                if e + 2 < n || k == e + 1 {
                    certain.add(e + 1);
                }
            }
        }
        certain
    }

    /// [`Tour::chain_jump_turns`] for [`Move::Reverse`] `(p, q)`, `first` and `second`
    /// lower bounds of its new links `(p - 1, q)` and `(p, q + 1)`: each jump turns at
    /// both ends where they keep a link on the other side.
    pub(super) fn reverse_jump_turns(&self, p: usize, q: usize, first: u32, second: u32) -> Marks {
        let mut certain = Marks::default();
        if p >= q {
            return certain;
        }
        if first > DIAGONAL {
            if p >= 2 {
                certain.add(p - 1);
            }
            certain.add(q);
        }
        if q + 1 < self.n() && second > DIAGONAL {
            certain.add(p);
            if q + 2 < self.n() {
                certain.add(q + 1);
            }
        }
        certain
    }

    /// [`Tour::chain_screen`] for [`Move::Reverse`] `(p, q)`: the first floor of its
    /// link change (the new links `(p - 1, q)` and `(p, q + 1)` by table distances or
    /// lower bounds) less the turn cost of the turns at the four cells whose links
    /// change, plus that of those it makes for certain ([`Tour::reverse_jump_turns`]).
    /// At 0 or above the move cannot improve the objective.
    #[inline(always)]
    pub(super) fn reverse_screen(&self, m: &mut Metric<'_>, p: usize, q: usize) -> i64 {
        let at = |j: usize| self.seq.get(j);
        let n = self.n();
        let first = m.table_or_lower(at(p - 1), at(q)).0;
        let mut screen = first as i64 - m.d(at(p - 1), at(p)) as i64;
        let second = if q + 1 < n {
            let d = m.table_or_lower(at(p), at(q + 1)).0;
            screen += d as i64 - m.d(at(q), at(q + 1)) as i64;
            d
        } else {
            0
        };
        if self.params.turn > 0 {
            let turns = [p - 1, p, q, q + 1]
                .iter()
                .filter(|&&j| self.turns_at(m, j))
                .count();
            screen -= self.params.turn as i64 * turns as i64;
            if screen < 0 {
                let certain = self.reverse_jump_turns(p, q, first, second);
                screen += self.params.turn as i64 * certain.len as i64;
            }
        }
        screen
    }

    /// `objective after - objective before` for a move: its change of the link lengths
    /// and the turn cost of the turns at the cells whose links change.
    pub(super) fn delta(&self, m: &mut Metric<'_>, mv: Move) -> i64 {
        self.delta_below(m, mv, i64::MAX)
    }

    /// [`Tour::delta`] when it is below `bound`; at or above it, possibly only a lower
    /// bound on it (the link change and the turns after the move are looked at only until
    /// they settle that). A move that would bring the turns up to [`Tour::turn_cap`] is
    /// no better than `bound`, so that a capped descent tries the next move instead.
    pub(super) fn delta_below(&self, m: &mut Metric<'_>, mv: Move, bound: i64) -> i64 {
        let turn = self.params.turn as i64;
        let at = changed_positions(mv);
        let before = if turn > 0 {
            self.turns_among(m, &at)
        } else {
            0
        };
        // turns can only change at the ends of the changed links: the move cannot come
        // below the bound unless its links alone come within the turns there now
        let spare = bound.saturating_add(turn * before);
        let links = self.link_delta(m, mv, spare);
        if links >= spare || turn == 0 {
            return links - turn * before;
        }
        // the turns after the move at those cells (inside a reversed stretch or a moved
        // chain every turn stays), counted until they settle it
        let n = self.n();
        let mut delta = links - turn * before;
        let mut after = 0;
        for &j in at.iter().take_while(|&&j| j < n) {
            if delta >= bound {
                // the turns after can only add
                return delta;
            }
            // the turn at the cell's place after the move, from its new neighbours
            let a = after_position(mv, j);
            if a == 0 || a + 1 >= n {
                continue;
            }
            let (u, v, w) = (
                self.seq.get(source_position(mv, a - 1)),
                self.seq.get(j),
                self.seq.get(source_position(mv, a + 1)),
            );
            let (duv, dvw) = (m.d_new(u, v), m.d_new(v, w));
            let (h1, h2) = (heading(m, u, v, duv), heading(m, v, w, dvw));
            let turns = h1 == JUMP || h2 == JUMP || h1 != h2;
            delta += turn * i64::from(turns);
            after += usize::from(turns);
        }
        if delta < bound
            && self.turn_cap != usize::MAX
            && self.turns + after >= self.turn_cap + before as usize
        {
            // a move that brings the turns up to the cap is no better than the bound
            return bound;
        }
        delta
    }

    /// The turns now at positions `at` ([`changed_positions`]: the cells whose turn can
    /// change under a move).
    fn turns_among(&self, m: &mut Metric<'_>, at: &[usize; 6]) -> i64 {
        let n = self.n();
        at.iter()
            .take_while(|&&j| j < n)
            .filter(|&&j| self.turns_at(m, j))
            .count() as i64
    }

    /// Apply a move; returns the cells whose links changed.
    pub(super) fn apply(&mut self, mv: Move) -> Vec<u32> {
        let n = self.n();
        let pick = |seq: &O, ks: &[usize]| -> Vec<u32> {
            ks.iter().filter(|&&k| k < n).map(|&k| seq.get(k)).collect()
        };
        match mv {
            Move::Reverse(p, q) => {
                let mut t = pick(&self.seq, &[p.saturating_sub(1), p, q, q + 1]);
                self.seq.reverse(p, q);
                t.extend(pick(&self.seq, &[p, q]));
                t
            }
            Move::Chain { s, len, k, rev } => {
                let e = s + len - 1;
                let t = pick(&self.seq, &[s - 1, s, e, e + 1, k, k + 1]);
                self.seq.shift(s, len, k, rev);
                t
            }
        }
    }

    pub(super) fn pos(&self, c: u32) -> Option<usize> {
        self.seq.pos(c)
    }
}

/// The position before `mv` of the cell at position `k` after it.
fn source_position(mv: Move, k: usize) -> usize {
    match mv {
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
    }
}

/// The position after `mv` of the cell at position `j` before it (the inverse of
/// [`source_position`]).
fn after_position(mv: Move, j: usize) -> usize {
    match mv {
        Move::Reverse(p, q) if j >= p && j <= q => p + q - j,
        Move::Reverse(..) => j,
        Move::Chain { s, len, k, rev } => {
            let e = s + len - 1;
            let (first, off) = if k > e {
                // the chain ends at k; the part after it moves left
                if j > e && j <= k {
                    return j - len;
                }
                (k + 1 - len, j.wrapping_sub(s))
            } else {
                // the chain starts after k; the part from k + 1 to the chain moves right
                if j > k && j < s {
                    return j + len;
                }
                (k + 1, j.wrapping_sub(s))
            };
            if j < s || j > e {
                j
            } else if rev {
                first + len - 1 - off
            } else {
                first + off
            }
        }
    }
}

/// The positions whose turn can change under `mv` (the ends of the links it replaces),
/// each once, in order, then `usize::MAX`.
fn changed_positions(mv: Move) -> [usize; 6] {
    let mut at = [usize::MAX; 6];
    match mv {
        Move::Reverse(p, q) => at[..4].copy_from_slice(&[p - 1, p, q, q + 1]),
        Move::Chain { s, len, k, .. } => {
            let e = s + len - 1;
            at.copy_from_slice(&[s - 1, s, e, e + 1, k, k + 1]);
        }
    }
    at.sort_unstable();
    let mut once = [usize::MAX; 6];
    let mut k = 0;
    for j in at {
        if k == 0 || once[k - 1] != j {
            once[k] = j;
            k += 1;
        }
    }
    once
}

/// Distinct positions, at most the six whose links a move changes.
#[derive(Debug, Default)]
pub(super) struct Marks {
    pub(super) at: [usize; 6],
    pub(super) len: usize,
}

impl Marks {
    fn add(&mut self, j: usize) {
        if !self.at[..self.len].contains(&j) {
            self.at[self.len] = j;
            self.len += 1;
        }
    }
}
