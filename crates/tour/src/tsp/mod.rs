//! 2-opt and Or-opt on the order of first visits, with neighbour lists.
//!
//! A cover walk is determined by the order in which it first enters the cells; between
//! two consecutive first entries it walks a shortest path. So its length is the cost of
//! an open travelling-salesman path over the cells under the geodesic metric, and the
//! classic local search applies:
//! - **2-opt** reverses a stretch of the order, replacing two links by two others;
//! - **Or-opt** moves a chain of one to three cells, either way round, between two
//!   other consecutive cells;
//! - **Or-3opt** moves a longer stretch the same way: the one between a wasteful link
//!   and a near neighbour of its end, whose new link closes the gap.
//!
//! The objective is `length + turn * turns`, where a turn is a change of heading at a
//! cell between its incoming and outgoing link (a link longer than one step counts as a
//! turn at both ends). Moves are judged by the change of the links they replace and of
//! the turns at those links' ends (every other turn stays), each candidate first
//! screened by lower bounds of both, so any objective of that local form works.
//!
//! Every improving move must remove a *wasteful* link (anything longer than one
//! straight step), so the search runs from a work list of wasteful links and tries only
//! new links to cells in the neighbour lists (cells within a small geodesic radius,
//! with their exact distances). The order is a two-level list (`order`), so a long
//! reversal costs about the square root of the order's length; reversals and shifts
//! may be limited to a window of positions. Distances beyond the radius are the
//! lower bound where a walk that long exists (`Board::octile_path`), else from a
//! bounded A*, and are memoised; everything is deterministic (the memo is
//! only looked up, never iterated).

use crate::board::{DIAGONAL, STRAIGHT};
use std::collections::VecDeque;
use std::time::Instant;

pub(crate) use crate::past;

mod metric;
mod moves;
mod order;
mod search;

pub(crate) use metric::Metric;
use order::Positions;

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
    /// Also try Or-3opt moves (a stretch of any length within `window` shifted whole):
    /// worth it where a new link must be shorter than the one it replaces (a length
    /// search); with a turn cost they widen every search for little.
    pub segments: bool,
    /// Cells a fallback distance search may settle.
    pub search_limit: usize,
    /// Cost of one turn (a change of heading between consecutive links) in step-cost
    /// units; 0 optimises length alone.
    pub turn: u32,
    /// Also start moves from straight links with a turn at one end (slower, fewer turns).
    pub turn_links: bool,
    /// Stop the search at this instant (descents and kicks end there, the order as it
    /// is then); `None` searches by work alone.
    pub deadline: Option<Instant>,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            radius: 3 * STRAIGHT,
            window: 50_000,
            max_chain: 3,
            segments: true,
            search_limit: 400,
            turn: 0,
            turn_links: false,
            deadline: None,
        }
    }
}

/// Improve an open order of cell ids (`seq[0]` is the start and stays first; with
/// `closed`, the last element is the start again and stays last): a local descent, then
/// `kicks` rounds of iterated local search (a random chain move near a wasteful link,
/// descent, kept only if the objective did not get worse), from a fixed seed. Orders of
/// [`order::BLOCKED_FROM`] cells or more with moves longer than [`order::FLAT_WINDOW`]
/// are searched as a two-level list.
pub(crate) fn improve(
    m: &mut Metric<'_>,
    seq: &mut [u32],
    closed: bool,
    params: &Params,
    kicks: usize,
) {
    if seq.len() < 3 {
        return;
    }
    let cells = m.len();
    let done = if blocked(seq.len(), params) {
        search(m, order::Blocked::new(seq, cells), closed, params, kicks)
    } else {
        search(m, order::Flat::new(seq, cells), closed, params, kicks)
    };
    seq.copy_from_slice(&done);
}

/// Whether an order of `len` cells is searched as a two-level list: from
/// [`order::BLOCKED_FROM`] cells, with moves longer than [`order::FLAT_WINDOW`].
fn blocked(len: usize, params: &Params) -> bool {
    len >= order::BLOCKED_FROM && params.window > order::FLAT_WINDOW
}

impl Params {
    /// These parameters for a low-turn search at turn cost `turn`: moves start at turns
    /// too, and no Or-3opt moves.
    pub(crate) fn low_turn(self, turn: u32) -> Params {
        Params {
            turn,
            turn_links: true,
            segments: false,
            ..self
        }
    }
}

/// A turn goal for [`improve_until`]: the walk through the order must have fewer than
/// `below` turns.
pub(crate) struct TurnGoal<'a> {
    /// The walk's turns must be fewer than this.
    pub below: usize,
    /// How the descent keeps to it.
    pub mode: GoalMode,
    /// The turns of the walk through an order (its cells by the metric's ids).
    pub walk_turns: &'a mut dyn FnMut(&Metric<'_>, &[u32]) -> usize,
}

/// How [`improve_until`] keeps to a [`TurnGoal`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum GoalMode {
    /// From an order with too many turns: stop at the first order on the way that meets
    /// the goal. A descent with a turn cost removes turns at a cost in length, so that
    /// order is the shortest of those it passes that meet the goal (and it comes sooner).
    StopOnceBelow,
    /// From an order that meets the goal, at a lower turn cost than it was made with:
    /// moves that would bring the turns up to the goal are not made, so the descent
    /// shortens the order as far as it can while it keeps the goal.
    StayBelow,
}

/// Tries of [`GoalMode::StayBelow`] with a lower cap when the walk misses the goal
/// that the order's own turns meet.
const STAY_BELOW_TRIES: usize = 3;

/// [`improve`] without kicks, kept to a turn goal ([`GoalMode`]). The order's own turns
/// (a link longer than a step turns at both ends) stand in for the walk's during the
/// descent; where the walk's, counted on its steps, still miss the goal, the order's
/// cap drops by the excess: `StopOnceBelow` goes on from where it stopped,
/// `StayBelow` starts again from the given order (after [`STAY_BELOW_TRIES`] tries it
/// leaves the order as it was).
pub(crate) fn improve_until(
    m: &mut Metric<'_>,
    seq: &mut [u32],
    closed: bool,
    params: &Params,
    goal: TurnGoal<'_>,
) {
    if seq.len() < 3 || params.turn == 0 {
        return improve(m, seq, closed, params, 0);
    }
    let cells = m.len();
    let blocked = blocked(seq.len(), params);
    let run = |m: &mut Metric<'_>, seq: &[u32], goal: &mut TurnGoal<'_>, cap: usize| {
        if blocked {
            search_until(
                m,
                order::Blocked::new(seq, cells),
                closed,
                params,
                goal,
                cap,
            )
        } else {
            search_until(m, order::Flat::new(seq, cells), closed, params, goal, cap)
        }
    };
    let mut goal = goal;
    match goal.mode {
        GoalMode::StopOnceBelow => {
            let below = goal.below;
            let (done, _) = run(m, seq, &mut goal, below);
            seq.copy_from_slice(&done);
        }
        GoalMode::StayBelow => {
            let mut cap = goal.below;
            for _ in 0..STAY_BELOW_TRIES {
                let (done, order_turns) = run(m, seq, &mut goal, cap);
                let walk = (goal.walk_turns)(m, &done);
                if walk < goal.below {
                    seq.copy_from_slice(&done);
                    return;
                }
                cap = order_turns.saturating_sub(walk + 1 - goal.below);
            }
        }
    }
}

/// [`improve_until`] on an order kept as `O` with the order's turns capped at `cap`
/// (stopped once below it, or kept below it); returns the order where it stopped and
/// its own turns.
fn search_until<O: Positions>(
    m: &mut Metric<'_>,
    seq: O,
    closed: bool,
    params: &Params,
    goal: &mut TurnGoal<'_>,
    cap: usize,
) -> (Vec<u32>, usize) {
    let mut t = Tour::new(m, seq, closed, params);
    let max_moves = 20 * t.n() + 1000;
    if goal.mode == GoalMode::StayBelow {
        t.turn_cap = cap;
        t.descend(m, None, max_moves);
        return (t.seq.to_vec(), t.turns);
    }
    t.stop_below = cap;
    loop {
        if t.turns < t.stop_below {
            let walk = (goal.walk_turns)(m, &t.seq.to_vec());
            if walk < goal.below {
                break;
            }
            t.stop_below = t.turns.saturating_sub(walk + 1 - goal.below);
        }
        t.descend(m, None, max_moves);
        if t.turns >= t.stop_below {
            // the descent ended (no move left, or its moves spent) above the goal
            break;
        }
    }
    (t.seq.to_vec(), t.turns)
}

/// [`improve`] on an order kept as `O`; returns the improved order.
fn search<O: Positions>(
    m: &mut Metric<'_>,
    seq: O,
    closed: bool,
    params: &Params,
    kicks: usize,
) -> Vec<u32> {
    let n = seq.len();
    let last = if closed { n - 2 } else { n - 1 };
    let mut t = Tour::new(m, seq, closed, params);
    t.descend(m, None, 20 * n + 1000);
    // a length-only order whose every link is one straight step is as short as any:
    // no kick can shorten it (kept up to date from the kicks' changes)
    let floor = (n as i64 - 1) * STRAIGHT as i64;
    let mut length = if params.turn == 0 && kicks > 0 {
        objective(m, &t.seq.to_vec(), 0)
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
    for kick in 0..kicks {
        if length <= floor || (kick % DEADLINE_EVERY == 0 && past(params.deadline)) {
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
    t.seq.to_vec()
}

/// Kicks, and links taken from a descent's work list, between two looks at the clock
/// when there is a deadline (a look costs about as much as a few candidate moves).
const DEADLINE_EVERY: usize = 64;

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

struct Tour<O> {
    seq: O,
    last: usize,
    params: Params,
    queue: VecDeque<u32>,
    queued: Vec<bool>,
    /// With a turn cost: whether the order turns at each cell (by id; kept up to date by
    /// [`Tour::apply_tracked`]), so that moves are screened without headings.
    turn_at: Vec<bool>,
    /// With a turn cost: how many cells `turn_at` marks.
    turns: usize,
    /// A descent stops once `turns` is below this (0: never).
    stop_below: usize,
    /// A descent makes no move that brings `turns` up to this (`usize::MAX`: none).
    turn_cap: usize,
}

impl<O: Positions> Tour<O> {
    /// The search state of order `seq`: its turns (with a turn cost) and every wasteful
    /// link queued.
    fn new(m: &mut Metric<'_>, seq: O, closed: bool, params: &Params) -> Tour<O> {
        let n = seq.len();
        let mut t = Tour {
            seq,
            last: if closed { n - 2 } else { n - 1 },
            params: *params,
            queue: VecDeque::new(),
            queued: vec![false; m.len()],
            turn_at: Vec::new(),
            turns: 0,
            stop_below: 0,
            turn_cap: usize::MAX,
        };
        if params.turn > 0 {
            t.turn_at = vec![false; m.len()];
            for j in 1..n - 1 {
                let c = t.seq.get(j);
                let here = t.turn_here(m, j);
                t.turn_at[c as usize] = here;
                t.turns += usize::from(here);
            }
        }
        for k in 0..n - 1 {
            if t.wasteful(m, k) {
                let c = t.seq.get(k);
                t.enqueue(c);
            }
        }
        t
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

/// The objective of an order (length in step-cost units plus `turn` per turn).
pub(crate) fn objective(m: &mut Metric<'_>, seq: &[u32], turn: u32) -> i64 {
    local(m, seq, turn, false)
}

#[cfg(test)]
mod tests;
