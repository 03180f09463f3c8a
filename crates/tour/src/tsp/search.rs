//! Finding an improving move for a wasteful link (2-opt, Or-opt and Or-3opt through
//! the neighbour lists) and the kicks of the iterated local search.

use super::order::Positions;
use super::{MAX_RUN, Metric, Move, Tour};
use crate::board::DIAGONAL;

impl<O: Positions> Tour<O> {
    /// One round of iterated local search: make `mv` (whatever it costs), descend, and
    /// undo both unless the objective did not get worse; returns the change kept (0 when
    /// undone). `undo` is scratch space.
    pub(super) fn kick(&mut self, m: &mut Metric<'_>, mv: Move, undo: &mut Vec<Move>) -> i64 {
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
    pub(super) fn run_kick(&self, m: &mut Metric<'_>, i: usize, runs: usize) -> Option<Move> {
        let last = self.last;
        let mut i = i;
        let mut tries = 0;
        while i < last && m.d(self.seq.get(i), self.seq.get(i + 1)) <= DIAGONAL {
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
                && m.d(self.seq.get(e), self.seq.get(e + 1)) <= DIAGONAL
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
        let mut best: Option<(i64, Move)> = None;
        for end in [self.seq.get(s), self.seq.get(e)] {
            let near = m.adjacent(end);
            for &(c, _) in near.items() {
                let Some(j) = self.pos(c) else { continue };
                for k in [j, j.wrapping_sub(1)] {
                    if !self.insertable(s, e, k) {
                        continue;
                    }
                    for rev in [false, true] {
                        let mv = Move::Chain { s, len, k, rev };
                        let d = self.delta_below(m, mv, best.map_or(i64::MAX, |(b, _)| b));
                        if best.is_none_or(|(b, _)| d < b) {
                            best = Some((d, mv));
                        }
                    }
                }
            }
        }
        best.map(|(_, mv)| mv)
    }

    /// Whether the chain at positions `s..=e` may be put after position `k`: outside the
    /// chain and its gap, before the fixed end, within the window.
    fn insertable(&self, s: usize, e: usize, k: usize) -> bool {
        k < self.n()
            && k <= self.last
            && !(k + 1 >= s && k <= e)
            && k.abs_diff(s) <= self.params.window
    }

    /// An improving move that removes the wasteful link after position `i`.
    pub(super) fn find(&mut self, m: &mut Metric<'_>, i: usize) -> Option<(Move, i64)> {
        let w = self.params.window;
        let last = self.last;
        let (a, b) = (self.seq.get(i), self.seq.get(i + 1));
        let e = m.d(a, b);
        let na = m.neighbours(a);
        let nb = m.neighbours(b);
        let (na, nb) = (na.items(), nb.items());
        let turn = self.params.turn as i64;
        let try_move = |t: &Self, m: &mut Metric<'_>, mv: Move| -> Option<(Move, i64)> {
            let d = t.delta_below(m, mv, 0);
            (d < 0).then_some((mv, d))
        };
        // each candidate screened first by lower bounds of its change
        let try_reverse = |t: &Self, m: &mut Metric<'_>, p: usize, q: usize| {
            if t.reverse_screen(m, p, q) >= 0 {
                return None;
            }
            try_move(t, m, Move::Reverse(p, q))
        };
        let try_chain = |t: &Self, m: &mut Metric<'_>, removal: i64, e: usize, mv: Move| {
            if t.chain_screen(m, removal, e, mv) >= 0 {
                return None;
            }
            try_move(t, m, mv)
        };
        // 2-opt: new link (a, c)
        for &(c, dac) in na {
            if dac >= e + self.params.turn * 2 {
                break;
            }
            let Some(j) = self.pos(c) else { continue };
            let stretch = if j > i + 1 && j <= last && j - i <= w {
                Some((i + 1, j))
            } else if j < i && i - j <= w {
                Some((j + 1, i))
            } else {
                None
            };
            if let Some((p, q)) = stretch
                && let Some(found) = try_reverse(self, m, p, q)
            {
                return Some(found);
            }
        }
        // 2-opt: new link (c, b)
        for &(c, dbc) in nb {
            if dbc >= e + self.params.turn * 2 {
                break;
            }
            let Some(j) = self.pos(c) else { continue };
            let stretch = if j > i + 2 && j <= last + 1 && j - i <= w {
                Some((i + 1, j - 1))
            } else if j < i && j >= 1 && i - j <= w {
                Some((j, i))
            } else {
                None
            };
            if let Some((p, q)) = stretch
                && let Some(found) = try_reverse(self, m, p, q)
            {
                return Some(found);
            }
        }
        // Or-opt: a chain next to the link moved next to a neighbour of its ends
        for len in 1..=self.params.max_chain {
            let starts = [
                (i + 1 > len).then(|| i + 1 - len),
                (i + len <= last).then_some(i + 1),
            ];
            for s in starts.into_iter().flatten() {
                let e = s + len - 1;
                if s == 0 || e > last {
                    continue;
                }
                let (x, y) = (self.seq.get(s), self.seq.get(e));
                // a lower bound on the link change of any move of the chain: putting it
                // between k and k + 1 adds d(k, x) + d(y, k + 1) - d(k, k + 1) for its
                // ends x, y (either way round), at least -d(x, y) by the triangle
                // inequality, so at least minus the chain's own links
                let links = self.removal_links(m, s, e);
                let inner: i64 = (s..e)
                    .map(|j| m.d(self.seq.get(j), self.seq.get(j + 1)) as i64)
                    .sum();
                if links - inner >= 6 * turn {
                    // no insertion can make up for taking the chain out, even with the
                    // turns at the six cells a move changes
                    continue;
                }
                // next to a unit-step neighbour c of the end it is put beside: c before
                // that end (the chain after c) or after it (the chain before c)
                let ax = m.adjacent(x);
                let ay = if len == 1 { None } else { Some(m.adjacent(y)) };
                let ends = [
                    (ax.items(), true),
                    (ay.as_ref().map_or(&[][..], |a| a.items()), false),
                ];
                let removal = self.less_removal_turns(m, s, e, links);
                for &(near, at_x) in &ends[..if len == 1 { 1 } else { 2 }] {
                    for &(c, _) in near {
                        let Some(j) = self.pos(c) else { continue };
                        for (k, rev) in beside(j, at_x) {
                            if !self.insertable(s, e, k) {
                                continue;
                            }
                            let mv = Move::Chain { s, len, k, rev };
                            if let Some(found) = try_chain(self, m, removal, e, mv) {
                                return Some(found);
                            }
                        }
                    }
                }
            }
        }
        // Or-3opt: the stretch from b up to a neighbour c of a (or from a neighbour c of b
        // up to a), longer than Or-opt's chains, moved whole next to a neighbour of one of
        // its ends, either way round; the new link (a, c) or (c, b) closes the gap
        if self.params.segments {
            let shortest = self.params.max_chain + 1;
            for (after, list) in [(true, na), (false, nb)] {
                for &(c, dc) in list {
                    if dc >= e + self.params.turn * 2 {
                        break;
                    }
                    let Some(j) = self.pos(c) else { continue };
                    let (s, t) = if after {
                        if j <= i + shortest || j > last + 1 {
                            continue;
                        }
                        (i + 1, j - 1)
                    } else {
                        if j + shortest >= i {
                            continue;
                        }
                        (j + 1, i)
                    };
                    let len = t + 1 - s;
                    if len > w {
                        continue;
                    }
                    let removal = self.removal_part(m, s, t);
                    for end in [s, t] {
                        let near = m.adjacent(self.seq.get(end));
                        for &(x, _) in near.items() {
                            let Some(jx) = self.pos(x) else { continue };
                            for (k, rev) in beside(jx, end == s) {
                                if !self.insertable(s, t, k) {
                                    continue;
                                }
                                let mv = Move::Chain { s, len, k, rev };
                                if let Some(found) = try_chain(self, m, removal, t, mv) {
                                    return Some(found);
                                }
                            }
                        }
                    }
                }
            }
        }
        // Or-opt: a chain with an end c next to a (or b) moved into the link, c beside a
        // (or b): c first or last in the chain, either way round to put it there
        for (near, at_a) in [(na, true), (nb, false)] {
            for c in near
                .iter()
                .take_while(|&&(_, d)| d <= DIAGONAL)
                .map(|&(c, _)| c)
            {
                let Some(j) = self.pos(c) else { continue };
                for len in 1..=self.params.max_chain {
                    // c the chain's first cell, then its last: beside a the first goes
                    // forwards and the last reversed, beside b the other way
                    let ends: &[(bool, bool)] = if len == 1 {
                        &[(false, false)]
                    } else {
                        &[(false, !at_a), (true, at_a)]
                    };
                    for &(c_last, rev) in ends {
                        let s = if c_last {
                            (j + 1).checked_sub(len)
                        } else {
                            Some(j)
                        };
                        let Some(s) = s else { continue };
                        let e = s + len - 1;
                        if s >= 1 && e <= last && (e < i || s > i + 1) && i.abs_diff(s) <= w {
                            let mv = Move::Chain { s, len, k: i, rev };
                            let removal = self.removal_part(m, s, e);
                            if let Some(found) = try_chain(self, m, removal, e, mv) {
                                return Some(found);
                            }
                        }
                    }
                }
            }
        }
        None
    }
}

/// The two ways to put a chain beside the cell at position `j`, as `(k, rev)` of a
/// [`Move::Chain`]: after it (`k = j`) or before it (`k = j - 1`), turned so that the
/// chain's first cell (`first`) or its last is the one next to it.
fn beside(j: usize, first: bool) -> [(usize, bool); 2] {
    [(j, !first), (j.wrapping_sub(1), first)]
}
