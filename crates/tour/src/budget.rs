//! The budgets of [`crate::Effort`]: which constructions are built and how much local
//! search improves them, by effort and the size of the map (counted in work, never in
//! time).

use crate::board::{Board, STRAIGHT, Search};
use crate::walks::{expand, finish, first_visits, hint_walk, order_of, transposed, walk_of};
use crate::{Coverage, Effort, Reference, TourOptions, greedy, score, sweep, tsp};
use boustro_grid::{Cell, Grid};

/// The greedy constructions' knobs: with and without the cut test, straight first,
/// and room by room with and without the cut test.
const KNOBS: [greedy::Knobs; 5] = [
    greedy::Knobs {
        avoid_split: true,
        straight_first: false,
        rooms: false,
    },
    greedy::Knobs {
        avoid_split: false,
        straight_first: false,
        rooms: false,
    },
    greedy::Knobs {
        avoid_split: true,
        straight_first: true,
        rooms: false,
    },
    greedy::Knobs {
        avoid_split: true,
        straight_first: false,
        rooms: true,
    },
    greedy::Knobs {
        avoid_split: false,
        straight_first: false,
        rooms: true,
    },
];

/// [`Effort::Fast`]: the greedy walks as they come, no local search; above [`LARGE`]
/// cells only the one without the cut test (faster, and shorter on open and random
/// maps); and the hint's walk, if any.
pub(crate) fn fast(
    board: &Board,
    s: usize,
    opts: &TourOptions,
    hint: Option<Vec<usize>>,
    search: &mut Search,
    walks: &mut Vec<Vec<Cell>>,
) {
    // the greedy walks as they come, no local search; above LARGE cells only the
    // one without the cut test (faster, and shorter on open and random maps)
    let ks = if board.targets > LARGE {
        &KNOBS[1..2]
    } else {
        &KNOBS[..2]
    };
    for &k in ks {
        if let Some(w) = greedy::walk(board, s, k, None, search) {
            walks.push(finish(board, w, s, opts, search, false));
        }
    }
    if let Some(h) = hint {
        walks.push(hint_candidate(board, &h, s, opts, search));
    }
}

/// The walk through the first-visit order `hint` (which may jump), its shortest paths
/// filled in, ending at the fixed end if there is one.
fn hint_candidate(
    board: &Board,
    hint: &[usize],
    s: usize,
    opts: &TourOptions,
    search: &mut Search,
) -> Vec<Cell> {
    let mut seq = first_visits(board, hint);
    if let Some(e) = opts.end.filter(|_| !opts.return_home) {
        let e = board.pos(e);
        seq.retain(|&p| p != e);
        seq.push(e);
    }
    let w = expand(board, &seq, search);
    finish(board, w, s, opts, search, false)
}

/// The default budget ([`Effort::Normal`]), by the number of reachable cells `n`: the
/// greedy constructions (a walk of them that steps straight into a new cell every time,
/// with fewer turns than the reference's and no turn weight, is taken as it is: no search
/// can give a walk chosen over it; else each with a descent first up to
/// [`QUICK_KICKS_UPTO`] cells),
/// the shortest of them improved for length alone (2-opt and
/// Or-opt descent; up to [`QUICK_KICKS_UPTO`] cells also [`QUICK_KICKS`] kicks a cell,
/// counting small maps as [`SMALL`] cells, up to [`QUICK_FEW_KICKS_UPTO`]
/// [`QUICK_FEW_KICKS`] a cell, both scaled by the waste the descent left
/// ([`by_waste`]; the second only down), and above it a descent with short moves first and
/// [`QUICK_LARGE_KICKS`] a cell), then, up to [`QUICK_KICKS_UPTO`] cells, low-turn
/// descents from that order that give [`crate::choose`] a walk with fewer turns to
/// prefer when it is nearly as short: with a `reference` to beat,
/// turn cost [`MID_TURN`] and then [`DEFAULT_TURN`], each stopped at the first order on
/// its way whose walk has fewer turns than the reference's, and no more once one has
/// (none if the shortest has them already, or more than [`HOPELESS_TURNS`] times as
/// many, and not the second if the first's walk has more than [`NEXT_HOPELESS`] times
/// as many); if none has, the reference's own order (when the reference is within
/// [`REF_REACH`] of the shortest) and a row sweep's, each descended at turn cost
/// [`REF_TURN`] and then at [`REF_SHORTEN_TURN`] while it keeps fewer turns (the shorter
/// of the two, when no longer than the reference and within 5 % of the shortest walk,
/// then polished: [`REF_POLISH_TURN`], then [`REF_SHORTEN_TURN`] again); without a
/// reference or with a turn weight,
/// also the shortest order descended at [`DEFAULT_TURN`] in full (so every weight above
/// 0 chooses among the same walks). One neighbour table serves them all.
pub(crate) fn quick(
    board: &Board,
    s: usize,
    opts: &TourOptions,
    hint: Option<Vec<usize>>,
    reference: Option<Reference<'_>>,
    search: &mut Search,
    walks: &mut Vec<Vec<Cell>>,
) {
    let base = tsp::Params {
        // long moves pay where the kicks follow them; a descent alone does better with
        // short ones
        window: QUICK_WINDOW,
        search_limit: if board.targets > QUICK_KICKS_UPTO {
            QUICK_SEARCH_LIMIT_LARGE
        } else {
            tsp::Params::default().search_limit
        },
        deadline: opts.deadline,
        ..tsp::Params::default()
    };
    let closed = opts.return_home || opts.end.is_some();
    let small = board.targets <= QUICK_KICKS_UPTO;
    let rooms = small.then(|| greedy::Rooms::new(board, s)).flatten();
    let mut built: Vec<Vec<usize>> = KNOBS[..2]
        .iter()
        .filter_map(|&k| greedy::walk(board, s, k, rooms.as_ref(), search))
        .collect();
    if rooms.is_some() {
        built.extend(
            KNOBS[3..]
                .iter()
                .filter_map(|&k| greedy::walk(board, s, k, rooms.as_ref(), search)),
        );
    }
    let finished: Vec<Vec<Cell>> = built
        .iter()
        .map(|w| finish(board, w.clone(), s, opts, search, false))
        .collect();
    // a walk of one straight step into each new cell is as short as any; when it also
    // has fewer turns than the reference's and turns weigh nothing, no other walk can be
    // chosen over it, so neither the neighbour table nor any search is needed
    let enough = |w: &Vec<Cell>| {
        let (length, turns) = score(w);
        !closed
            && opts.turn_weight == 0.0
            && length == board.targets.saturating_sub(1) as f64
            && reference.is_some_and(|r| turns < r.turns)
    };
    if let Some(w) = finished.iter().find(|w| enough(w)) {
        walks.push(w.clone());
        return;
    }
    walks.extend(finished);
    if out_of_time(opts) {
        // out of time before the search could begin: the greedy walks are the answer
        return;
    }
    let mut q = Quick {
        board,
        s,
        opts,
        closed,
        base,
        m: tsp::Metric::new(board, &base),
    };
    let Some(mut ids) = q.constructions(&built, small, hint, search, walks) else {
        return;
    };
    q.length_search(&mut ids);
    let shortest = q.walk(&ids, search);
    q.low_turn_walks(ids, shortest, reference, search, walks);
}

/// What the steps of [`quick`] share: the board, the start, the options, whether orders
/// are closed, the local search's parameters and the neighbour table.
struct Quick<'b> {
    board: &'b Board,
    s: usize,
    opts: &'b TourOptions,
    closed: bool,
    base: tsp::Params,
    m: tsp::Metric<'b>,
}

impl Quick<'_> {
    /// The walk through an order.
    fn walk(&self, ids: &[u32], search: &mut Search) -> Vec<Cell> {
        walk_of(self.board, &self.m, ids, self.s, self.opts, search, false)
    }

    /// The orders of the greedy constructions `built` (their walks already candidates)
    /// and of the hint, each descended first on `small` maps (the hint's walk a candidate
    /// too); returns the shortest order (ties to the earlier).
    fn constructions(
        &mut self,
        built: &[Vec<usize>],
        small: bool,
        hint: Option<Vec<usize>>,
        search: &mut Search,
        walks: &mut Vec<Vec<Cell>>,
    ) -> Option<Vec<u32>> {
        // on small maps every construction gets a descent first, and the shortest after
        // it goes on (which construction descends best is not the shortest one before)
        let mut pool: Vec<(i64, Vec<u32>)> =
            built.iter().map(|w| self.descended(w, small)).collect();
        // the hint's order, improved like the constructions (it is no walk: it jumps)
        if let Some(h) = hint {
            let (objective, ids) = self.descended(&h, small);
            walks.push(self.walk(&ids, search));
            pool.push((objective, ids));
        }
        let k = (0..pool.len()).min_by_key(|&k| (pool[k].0, k))?;
        Some(pool.swap_remove(k).1)
    }

    /// The first-visit order of `walk`, descended if `descend`, and its length.
    fn descended(&mut self, walk: &[usize], descend: bool) -> (i64, Vec<u32>) {
        let mut ids = order_of(self.board, &self.m, walk, self.opts, false);
        if descend {
            tsp::improve(&mut self.m, &mut ids, self.closed, &self.base, 0);
        }
        (tsp::objective(&mut self.m, &ids, 0), ids)
    }

    /// The length search by the size of the map: kicks a cell by size, up to
    /// [`QUICK_FEW_KICKS_UPTO`] cells scaled by the waste the descent left
    /// ([`by_waste`]), and above a descent with short moves first.
    fn length_search(&mut self, ids: &mut [u32]) {
        let n = self.board.targets;
        let (kicks, window) = if n <= QUICK_KICKS_UPTO {
            let kicks = kicks_for(n, QUICK_KICKS);
            (self.kicks_by_waste(ids, kicks), QUICK_WINDOW)
        } else if n <= QUICK_FEW_KICKS_UPTO {
            let kicks = (n as f64 * QUICK_FEW_KICKS) as usize;
            (self.kicks_by_waste(ids, kicks), QUICK_WINDOW)
        } else {
            // large maps: a descent with short moves first (cheap, and it ends shorter
            // than one with long moves), then moves of any length and a few kicks
            let short = tsp::Params {
                window: QUICK_WINDOW_LARGE,
                ..self.base
            };
            tsp::improve(&mut self.m, ids, self.closed, &short, 0);
            ((n as f64 * QUICK_LARGE_KICKS) as usize, usize::MAX)
        };
        let params = tsp::Params {
            window,
            ..self.base
        };
        tsp::improve(&mut self.m, ids, self.closed, &params, kicks);
    }

    /// `kicks` scaled by the waste the descent of `ids` leaves ([`by_waste`]): small
    /// maps' orders are descended already; above [`QUICK_KICKS_UPTO`] cells `ids` is
    /// descended here first, and the waste only lowers the kicks (time is short there).
    fn kicks_by_waste(&mut self, ids: &mut [u32], kicks: usize) -> usize {
        let (lo, hi) = WASTE_SCALE;
        let scale = if self.board.targets > QUICK_KICKS_UPTO {
            let params = tsp::Params {
                window: QUICK_WINDOW,
                ..self.base
            };
            tsp::improve(&mut self.m, ids, self.closed, &params, 0);
            (lo, 1.0)
        } else {
            (lo, hi)
        };
        by_waste(kicks, tsp::objective(&mut self.m, ids, 0), ids.len(), scale)
    }

    /// The shortest walk (order `ids`) and, up to [`QUICK_KICKS_UPTO`] cells, the
    /// low-turn walks: with the reference's turns to beat, [`Quick::goal_walks`]; without
    /// a reference, or with a turn weight (which trades turns whether or not the
    /// reference's are beaten), also the order descended at [`DEFAULT_TURN`] in full.
    fn low_turn_walks(
        &mut self,
        ids: Vec<u32>,
        shortest: Vec<Cell>,
        reference: Option<Reference<'_>>,
        search: &mut Search,
        walks: &mut Vec<Vec<Cell>>,
    ) {
        let small = self.board.targets <= QUICK_KICKS_UPTO;
        if small && out_of_time(self.opts) {
            walks.push(shortest);
            return;
        }
        let plain =
            (small && (reference.is_none() || self.opts.turn_weight > 0.0)).then(|| ids.clone());
        match reference {
            Some(r) if small => self.goal_walks(ids, shortest, r, search, walks),
            _ => walks.push(shortest),
        }
        if let Some(mut ids) = plain {
            let low = self.base.low_turn(DEFAULT_TURN);
            tsp::improve(&mut self.m, &mut ids, self.closed, &low, 0);
            walks.push(self.walk(&ids, search));
        }
    }

    /// The shortest walk (order `ids`) and walks with fewer turns than the reference's
    /// to prefer when nearly as short: descents at [`MID_TURN`] and then
    /// [`DEFAULT_TURN`], each stopped at the first order whose walk beats them, and no
    /// more once one has (none if the shortest beats them already, or has more than
    /// [`HOPELESS_TURNS`] times as many; no second if the first's walk has more than
    /// [`NEXT_HOPELESS`] times as many); then, if none has, the reference's own order
    /// and a row sweep's, kept to few turns, the shorter of their walks polished when
    /// it is no longer than the reference and within 5 % of the shortest walk.
    fn goal_walks(
        &mut self,
        mut ids: Vec<u32>,
        shortest: Vec<Cell>,
        reference: Reference<'_>,
        search: &mut Search,
        walks: &mut Vec<Vec<Cell>>,
    ) {
        let below = reference.turns;
        let (length, turns) = score(&shortest);
        walks.push(shortest);
        if turns < below {
            return;
        }
        let descents: &[u32] = if turns > HOPELESS_TURNS * below {
            &[]
        } else {
            &[MID_TURN, DEFAULT_TURN]
        };
        for &turn in descents {
            self.goal_descent(&mut ids, turn, below, tsp::GoalMode::StopOnceBelow, search);
            let w = self.walk(&ids, search);
            let left = score(&w).1;
            walks.push(w);
            if left < below {
                return;
            }
            if left as f64 > NEXT_HOPELESS * below as f64 {
                // too far for the next descent to close
                break;
            }
        }
        // still none: orders with few turns of their own, their waste removed at a turn
        // cost that keeps their turns few, then shortened at a lower one while they keep
        // fewer than the reference's: the reference's own and a row sweep's, each when
        // near enough to the shortest for that to come within the 5 % rule
        let mut few = Vec::with_capacity(2);
        if !reference.walk.is_empty() && reference.length <= REF_REACH * length {
            few.push(order_of(
                self.board,
                &self.m,
                &hint_walk(self.board, reference.walk, self.s),
                self.opts,
                false,
            ));
        }
        let sweep = sweep::walk(self.board, self.s, search);
        let sweep = order_of(self.board, &self.m, &sweep, self.opts, false);
        if score(&self.walk(&sweep, search)).0 <= REF_REACH * length {
            few.push(sweep);
        }
        // the shortest of their walks with fewer turns than the reference's
        let mut fewest: Option<((f64, usize), Vec<u32>)> = None;
        for mut ids in few {
            let keep = self.base.low_turn(REF_TURN);
            tsp::improve(&mut self.m, &mut ids, self.closed, &keep, 0);
            walks.push(self.walk(&ids, search));
            self.shorten_below(&mut ids, below, search);
            let w = self.walk(&ids, search);
            let (l, t) = score(&w);
            walks.push(w);
            if t < below
                && fewest
                    .as_ref()
                    .is_none_or(|((shortest_few, _), _)| l < *shortest_few)
            {
                fewest = Some(((l, t), ids));
            }
        }
        // polished only when the 5 % rule can return it (no longer than the reference,
        // near enough to the shortest walk), and kept only when shorter (or as long with
        // fewer turns) and still with fewer turns than the reference: so the polish may
        // shorten that walk but never lowers the length the rule measures from
        let shortest_walk = walks
            .iter()
            .map(|w| score(w).0)
            .fold(f64::INFINITY, f64::min);
        let eligible = fewest.filter(|((l, _), _)| {
            *l <= reference.length && *l <= shortest_walk * (1.0 + crate::TURN_SLACK)
        });
        // the shortening stopped where every shorter order had as many turns as the
        // reference's; a descent at a higher turn cost removes turns for a little
        // length, and the shortening again spends them on more length
        if let Some((before, mut ids)) = eligible
            && !out_of_time(self.opts)
        {
            let remove = self.base.low_turn(REF_POLISH_TURN);
            tsp::improve(&mut self.m, &mut ids, self.closed, &remove, 0);
            self.shorten_below(&mut ids, below, search);
            let w = self.walk(&ids, search);
            let after = score(&w);
            if after.1 < below && after.partial_cmp(&before) == Some(std::cmp::Ordering::Less) {
                walks.push(w);
            }
        }
    }

    /// The shortening of a few-turn order: a descent at [`REF_SHORTEN_TURN`] kept to
    /// walks of fewer than `below` turns ([`tsp::GoalMode::StayBelow`]).
    fn shorten_below(&mut self, ids: &mut [u32], below: usize, search: &mut Search) {
        self.goal_descent(
            ids,
            REF_SHORTEN_TURN,
            below,
            tsp::GoalMode::StayBelow,
            search,
        );
    }

    /// A low-turn descent of `ids` at turn cost `turn`, kept to walks of fewer than
    /// `below` turns as `mode` says.
    fn goal_descent(
        &mut self,
        ids: &mut [u32],
        turn: u32,
        below: usize,
        mode: tsp::GoalMode,
        search: &mut Search,
    ) {
        let params = self.base.low_turn(turn);
        let (board, s, opts) = (self.board, self.s, self.opts);
        let mut walk_turns = |m: &tsp::Metric<'_>, ids: &[u32]| {
            score(&walk_of(board, m, ids, s, opts, search, false)).1
        };
        let goal = tsp::TurnGoal {
            below,
            mode,
            walk_turns: &mut walk_turns,
        };
        tsp::improve_until(&mut self.m, ids, self.closed, &params, goal);
    }
}

/// Turn cost (step-cost units) of [`quick`]'s first low-turn descent when there are
/// turns to beat: often enough to beat them, and shorter than [`DEFAULT_TURN`]'s walk.
const MID_TURN: u32 = 8;

/// [`quick`] tries no further low-turn descent when the last one's walk has more than
/// this many times the turns to beat (the descent at [`DEFAULT_TURN`] after the one at
/// [`MID_TURN`] removes about a tenth of the turns).
const NEXT_HOPELESS: f64 = 1.15;

/// Turn cost (step-cost units) of [`quick`]'s descent from the reference's order: high
/// enough that it keeps the reference's few turns while it removes its waste.
const REF_TURN: u32 = 30;

/// Turn cost (step-cost units) of [`quick`]'s descent after the one at [`REF_TURN`]: it
/// shortens the reference's order further while the walk keeps fewer turns than the
/// reference's ([`tsp::GoalMode::StayBelow`]; boxes seed 2 1.035 -> 1.015 x LB, H2
/// 1.034 -> 1.023).
const REF_SHORTEN_TURN: u32 = 10;

/// Turn cost (step-cost units) of [`quick`]'s polish of the shorter few-turn walk from
/// the reference's order or a row sweep's: a descent that removes some turns between
/// two shortenings at [`REF_SHORTEN_TURN`] (turtlebot3 4-connected 1.0313 -> 1.0295 x LB, H2 1.0235 ->
/// 1.0204; at 20 and 30 about as good or worse).
const REF_POLISH_TURN: u32 = 25;

/// [`quick`] descends the reference's order (or a row sweep's) only when its walk is at
/// most this many times the shortest walk's length (the descents that keep its turns
/// shorten it by a few per cent, or on random 10 % maps by up to a tenth, and a walk
/// from farther does not come within [`crate::choose`]'s 5 % rule).
const REF_REACH: f64 = 1.15;

/// [`quick`] tries no low-turn descent when the shortest walk has more than this many
/// times the turns to beat (a descent removes about a fifth of the turns).
const HOPELESS_TURNS: usize = 2;

/// Reachable cells up to which [`quick`] kicks and adds the low-turn descent.
const QUICK_KICKS_UPTO: usize = 20_000;

/// Kicks a cell in [`quick`].
const QUICK_KICKS: f64 = 0.5;

/// Reachable cells up to which [`quick`] still kicks, [`QUICK_FEW_KICKS`] a cell.
const QUICK_FEW_KICKS_UPTO: usize = 200_000;

/// Kicks a cell in [`quick`] above [`QUICK_KICKS_UPTO`] cells.
const QUICK_FEW_KICKS: f64 = 0.1;

/// Kicks a cell in [`quick`] above [`QUICK_FEW_KICKS_UPTO`] cells (as many as a
/// 2000x2000 plan affords within 18x `paper`'s time: docs/performance.md).
const QUICK_LARGE_KICKS: f64 = 0.013;

/// Longest stretch of the order a move of [`quick`] reverses or shifts up to
/// [`QUICK_FEW_KICKS_UPTO`] cells: long moves close the long transitions of a greedy
/// walk. Above, after the short descent, moves have no limit (the two-level order makes
/// them cheap there: 1000x1000 random 20 % 1.135 -> 1.118 x LB against this limit).
const QUICK_WINDOW: usize = 50_000;

/// Cells a distance search beyond the neighbour table may settle in [`quick`] above
/// [`QUICK_KICKS_UPTO`] cells (the default below): long moves need the distances of long
/// new links (random 20 %: 500x500 1.100 -> 1.094, 1000x1000 1.123 -> 1.119 x LB, for
/// 2-6 % more time; no change on maps of a few thousand cells).
const QUICK_SEARCH_LIMIT_LARGE: usize = 1600;

/// The same in the first descent above [`QUICK_FEW_KICKS_UPTO`] cells, before the
/// long moves (a descent with short moves ends shorter there, and costs less).
const QUICK_WINDOW_LARGE: usize = 1000;

/// Reachable cells above which [`Effort::Normal`] keeps the greedy walks only (the
/// neighbour table takes about 100 bytes a cell: 300 MB at 3 million cells).
const QUICK_UPTO: usize = 8_000_000;

/// Continuations: from the result of variant `from`, steps of (turn cost, kicks per
/// cell), each from the last. The lowest-turn order's steps below 20 find walks with
/// fewer turns than the paper's close to the shortest where the other steps have none
/// (on 10 %-random maps; measured in the commit that added them).
const CONTINUATION: &[(usize, &[(u32, f64)])] = &[
    (0, &[(30, 0.1), (60, 0.1)]),
    (1, &[(12, 0.1), (9, 0.1), (6, 0.1)]),
    (2, &[(30, 0.1), (20, 0.1), (15, 0.1), (12, 0.1), (9, 0.1)]),
];

/// Bisection steps on the turn cost where a continuation step crosses the paper's turn
/// count.
const BISECTIONS: usize = 2;

/// Turn cost (in step-cost units, 29 per straight step) of the low-turn variant.
const DEFAULT_TURN: u32 = 15;

/// `kicks` scaled by the waste of an order of `len` cells whose length is `objective`
/// (step-cost units): its length over the lower bound (a straight step a link) less 1,
/// over [`WASTE_OF_ONE`], within `(lo, hi)` ([`WASTE_SCALE`] on small maps, at most 1
/// above them: random 20 % 250x250 1.080 -> 1.076 x LB at twice the time, over the 40x
/// `paper` target of docs/performance.md). Kicks can only remove waste: a map the
/// descent left near the bound (open indoor maps, boxes, sparse random ones) gains little
/// from them, one it left far from it (dense random maps, rooms with one-wide doors)
/// gains most (random 30 % 50x50: 1.1761 -> 1.1716 x LB, mean of seeds 1-6).
fn by_waste(kicks: usize, objective: i64, len: usize, (lo, hi): (f64, f64)) -> usize {
    let floor = (len.max(2) - 1) as f64 * STRAIGHT as f64;
    let waste = objective as f64 / floor - 1.0;
    (kicks as f64 * (waste / WASTE_OF_ONE).clamp(lo, hi)).round() as usize
}

/// The waste (length over the lower bound, less 1) after the descent at which
/// [`by_waste`] keeps the kicks by size: about that of random 20 % maps (50x50 seed 1:
/// 0.130).
const WASTE_OF_ONE: f64 = 0.13;

/// The least and most [`by_waste`] scales the kicks by size on small maps.
const WASTE_SCALE: (f64, f64) = (0.5, 2.0);

/// Rounds of iterated local search for a map of `count` reachable cells: `per_cell`
/// for each cell, counting small maps as [`SMALL`] cells (a kick on a small map is
/// cheap, and its few candidates decide more there) but at most 10 a cell, and at most
/// 50 000 in all.
fn kicks_for(count: usize, per_cell: f64) -> usize {
    ((count.max(SMALL) as f64 * per_cell) as usize)
        .min(10 * count)
        .min(50_000)
}

/// Maps of fewer reachable cells get the kicks of a map of this many (see [`kicks_for`]).
const SMALL: usize = 2000;

/// Reachable cells above which [`Effort::Fast`] keeps one greedy walk (the one without
/// the cut test: faster, and shorter on open and random maps).
pub(crate) const LARGE: usize = 200_000;

/// The budget of a run, from the user's effort and the size of the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Tier {
    /// Greedy walks only.
    Fast,
    /// The default budget ([`quick`]).
    Quick,
    /// Everything.
    Full,
}

impl Tier {
    pub(crate) fn of(effort: Effort, count: usize) -> Tier {
        match effort {
            Effort::Fast => Tier::Fast,
            Effort::Normal if count > QUICK_UPTO => Tier::Fast,
            Effort::Normal => Tier::Quick,
            Effort::Thorough => Tier::Full,
        }
    }
}

/// Whether `opts.deadline` has passed (no further step of the search begins then).
fn out_of_time(opts: &TourOptions) -> bool {
    crate::past(opts.deadline)
}

/// [`Effort::Thorough`], the full search of [`crate::candidates`]: every construction
/// (greedy walks with and without rooms, the hint, row and column sweeps), three turn
/// costs, the continuations between them and the bisections where they cross the
/// reference's turn count, and the constructions themselves as low-turn fallbacks.
#[allow(clippy::too_many_arguments)]
pub(crate) fn thorough(
    grid: &Grid,
    cover: &Coverage<'_>,
    start: Cell,
    opts: &TourOptions,
    board: &Board,
    hint: Option<Vec<usize>>,
    reference: Option<Reference<'_>>,
    search: &mut Search,
    walks: &mut Vec<Vec<Cell>>,
) {
    let paper_turns = reference.map_or(usize::MAX, |r| r.turns);
    let targets = cover.targets;
    let s = board.pos(start);
    let rooms = greedy::Rooms::new(board, s);
    let mut rows: Vec<Vec<usize>> = KNOBS
        .iter()
        .filter_map(|&k| greedy::walk(board, s, k, rooms.as_ref(), search))
        .collect();
    // (not last: the last row walk is also a low-turn fallback as it is)
    let hint_at = hint.is_some().then_some(rows.len());
    rows.extend(hint);
    rows.push(sweep::walk(board, s, search));
    let t_grid = grid.transposed();
    let t_start = Cell::new(start.col, start.row);
    let t_reach = transposed(cover.reach, grid.rows() as usize, grid.cols() as usize);
    let t_targets = targets.map(|t| transposed(t, grid.rows() as usize, grid.cols() as usize));
    let t_board = Board::with_targets(&t_grid, &t_reach, t_targets.as_deref(), opts.connectivity);
    let mut t_search = Search::new(t_board.free.len());
    let t_s = t_board.pos(t_start);
    let cols: Vec<Vec<usize>> = vec![sweep::walk(&t_board, t_s, &mut t_search)];
    if out_of_time(opts) {
        // out of time before the search could begin: the constructions are the answer
        // (the hint is an order that may jump: its walk fills the jumps in)
        for (k, w) in rows.into_iter().enumerate() {
            walks.push(if Some(k) == hint_at {
                hint_candidate(board, &w, s, opts, search)
            } else {
                finish(board, w, s, opts, search, false)
            });
        }
        for w in cols {
            walks.push(finish(&t_board, w, t_s, opts, &mut t_search, true));
        }
        return;
    }

    // (turn cost, start moves at turns too, kicks per cell, descend every construction)
    // The same candidates whatever `turn_weight` is, so that a larger weight can only
    // pick a walk with as few turns or fewer: length first (a turn is a tie-break worth
    // 1/29 of a step), a low-turn variant, and a very low-turn one.
    let variants: [(u32, bool, f64, bool); 3] = [
        (1, false, 5.0, true),
        (DEFAULT_TURN, true, 0.25, false),
        (4 * DEFAULT_TURN, true, 0.1, false),
    ];
    let base = tsp::Params {
        deadline: opts.deadline,
        ..tsp::Params::default()
    };
    // with the return home the orders are closed tours (the start first and last), so
    // the local search sees the way back
    let closed = opts.return_home || opts.end.is_some();
    let mut m_rows = tsp::Metric::new(board, &base);
    let mut m_cols = tsp::Metric::new(&t_board, &base);
    // the length variant's order, for the continuation below
    let mut finals: Vec<(bool, Vec<u32>)> = Vec::new();
    for (v, &(turn, turn_links, per_cell, descend_all)) in variants.iter().enumerate() {
        // (the first always runs once the tables are made: with the time gone its
        // descents stop at once, and it gives the best construction's walk)
        if v > 0 && out_of_time(opts) {
            break;
        }
        let params = if turn_links {
            base.low_turn(turn)
        } else {
            tsp::Params { turn, ..base }
        };
        // (objective, transposed, order)
        let mut pool: Vec<(i64, bool, Vec<u32>)> = Vec::new();

        for (flip, walks_of) in [(false, &rows), (true, &cols)] {
            let m = if flip { &mut m_cols } else { &mut m_rows };
            let b = if flip { &t_board } else { board };
            for w in walks_of.iter() {
                let mut ids = order_of(b, m, w, opts, flip);
                if descend_all {
                    tsp::improve(m, &mut ids, closed, &params, 0);
                }
                pool.push((tsp::objective(m, &ids, turn), flip, ids));
            }
        }
        // the best by objective (ties to the earlier construction)
        let Some(k) = (0..pool.len()).min_by_key(|&k| (pool[k].0, k)) else {
            continue;
        };
        let (_, flip, mut ids) = pool.swap_remove(k);
        let (b, m, search) = if flip {
            (&t_board, &mut m_cols, &mut t_search)
        } else {
            (board, &mut m_rows, &mut *search)
        };
        let kicks = kicks_for(b.targets, per_cell);
        tsp::improve(m, &mut ids, closed, &params, kicks);
        let home = b.pos(if flip { t_start } else { start });
        walks.push(walk_of(b, m, &ids, home, opts, search, flip));
        finals.push((flip, ids));
    }
    // continuations: from the shortest order up to fewer turns and from the low-turn
    // order down to shorter walks, a little at a time, each step from the last, to fill
    // in walks between the variants
    for &(from, steps) in CONTINUATION {
        let Some((flip, ids)) = finals.get(from) else {
            continue;
        };
        let (flip, mut ids) = (*flip, ids.clone());
        let (b, m, search) = if flip {
            (&t_board, &mut m_cols, &mut t_search)
        } else {
            (board, &mut m_rows, &mut *search)
        };
        let home = b.pos(if flip { t_start } else { start });
        // the last step's (turn cost, order, fewer turns than the paper's)
        let from_turn = variants.get(from).map_or(DEFAULT_TURN, |v| v.0);
        let first = walks.get(from).map(|w| score(w).1 < paper_turns);
        let mut last: Option<(u32, Vec<u32>, bool)> = first.map(|f| (from_turn, ids.clone(), f));
        for &(turn, per_cell) in steps {
            if out_of_time(opts) {
                break;
            }
            let params = base.low_turn(turn);
            let kicks = kicks_for(b.targets, per_cell);
            tsp::improve(m, &mut ids, closed, &params, kicks);
            let w = walk_of(b, m, &ids, home, opts, search, flip);
            let fewer = score(&w).1 < paper_turns;
            walks.push(w);
            // the step crossed the paper's turn count: bisect the turn cost between the
            // two, from the order with fewer turns, for the shortest walk that keeps them
            if let Some((t0, ids0, f0)) = last.take()
                && f0 != fewer
            {
                let (mut c_few, mut order, mut c_more) = if f0 {
                    (t0, ids0, turn)
                } else {
                    (turn, ids.clone(), t0)
                };
                for _ in 0..BISECTIONS {
                    let c = c_few.midpoint(c_more);
                    if c == c_few || c == c_more || out_of_time(opts) {
                        break;
                    }
                    let mut probe = order.clone();
                    let params = base.low_turn(c);
                    tsp::improve(m, &mut probe, closed, &params, kicks);
                    let w = walk_of(b, m, &probe, home, opts, search, flip);
                    if score(&w).1 < paper_turns {
                        (c_few, order) = (c, probe);
                    } else {
                        c_more = c;
                    }
                    walks.push(w);
                }
            }
            last = Some((turn, ids.clone(), fewer));
        }
    }
    // the constructions themselves, unimproved, as low-turn fallbacks
    for w in rows.iter().skip(rows.len() - 1) {
        walks.push(finish(board, w.clone(), s, opts, search, false));
    }
    for w in &cols {
        walks.push(finish(
            &t_board,
            w.clone(),
            t_board.pos(t_start),
            opts,
            &mut t_search,
            true,
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kicks_follow_the_waste_the_descent_left() {
        let len = 1001;
        let at = |waste: f64| ((1.0 + waste) * 1000.0 * STRAIGHT as f64).round() as i64;
        // at random 20 % maps' waste, the kicks by size
        assert_eq!(by_waste(1000, at(WASTE_OF_ONE), len, WASTE_SCALE), 1000);
        // near the bound half, far from it twice, and no further either way
        assert_eq!(by_waste(1000, at(0.0), len, WASTE_SCALE), 500);
        assert_eq!(
            by_waste(1000, at(WASTE_OF_ONE / 4.0), len, WASTE_SCALE),
            500
        );
        assert_eq!(
            by_waste(1000, at(1.5 * WASTE_OF_ONE), len, WASTE_SCALE),
            1500
        );
        assert_eq!(
            by_waste(1000, at(5.0 * WASTE_OF_ONE), len, WASTE_SCALE),
            2000
        );
        // above small maps never more than by size
        assert_eq!(
            by_waste(1000, at(5.0 * WASTE_OF_ONE), len, (0.5, 1.0)),
            1000
        );
    }
}
