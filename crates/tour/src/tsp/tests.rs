//! Tests of the local search: moves never worsen the order, deltas are exact, closed
//! tours keep their ends.

use super::*;
use crate::board::Board;
use boustro_grid::components::reachable;
use boustro_grid::{Cell, Connectivity, Grid};

fn board(text: &str) -> (Grid, Board) {
    let g = Grid::from_ascii(text).unwrap();
    let r = reachable(&g, g.free_cells().next().unwrap());
    let b = Board::new(&g, &r, Connectivity::Eight);
    (g, b)
}

/// The search's parameters at turn cost `turn` (moves from turning links too when it
/// is above 0).
fn at_turn(turn: u32) -> Params {
    Params {
        turn,
        turn_links: turn > 0,
        ..Params::default()
    }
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
        let params = at_turn(turn);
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

/// The turns of an order as [`TurnGoal::walk_turns`] reads them, here the order's own
/// (a board of unit steps: its walk is the order).
fn order_turns(m: &Metric<'_>, ids: &[u32]) -> usize {
    (1..ids.len() - 1)
        .filter(|&j| {
            let (a, b, c) = (ids[j - 1], ids[j], ids[j + 1]);
            let step = |x: u32, y: u32| {
                let ((rx, cx), (ry, cy)) = (m.rc[x as usize], m.rc[y as usize]);
                (ry - rx, cy - cx)
            };
            let (s1, s2) = (step(a, b), step(b, c));
            let unit = |(dr, dc): (i32, i32)| dr.abs() <= 1 && dc.abs() <= 1;
            !unit(s1) || !unit(s2) || s1 != s2
        })
        .count()
}

/// A goal that asks nothing leaves the descent as it is: `StopOnceBelow` with nothing
/// below 0 turns and `StayBelow` with no cap give [`improve`]'s order.
#[test]
fn a_goal_that_asks_nothing_is_the_plain_descent() {
    let (_, b) = board("........\n..#.....\n........\n....#...\n........\n.#......");
    let params = Params::default().low_turn(15);
    let mut m = Metric::new(&b, &params);
    let start: Vec<u32> = (0..m.len() as u32).collect();
    let mut plain = start.clone();
    improve(&mut m, &mut plain, false, &params, 0);
    for (mode, below) in [
        (GoalMode::StopOnceBelow, 0),
        (GoalMode::StayBelow, usize::MAX),
    ] {
        let mut seq = start.clone();
        let mut walk_turns = |m: &Metric<'_>, ids: &[u32]| order_turns(m, ids);
        let goal = TurnGoal {
            below,
            mode,
            walk_turns: &mut walk_turns,
        };
        improve_until(&mut m, &mut seq, false, &params, goal);
        assert_eq!(seq, plain, "{mode:?}");
    }
}

/// `StopOnceBelow` stops at the first order under the goal: its walk meets it, a
/// goal the start order meets already changes nothing, and an order that stopped on
/// the way keeps more turns than the full descent's (it made fewer moves).
#[test]
fn stop_once_below_stops_at_the_goal() {
    let (_, b) =
        board("..........\n..#.......\n..........\n....#.....\n..........\n.#........\n..........");
    let params = Params::default().low_turn(15);
    let mut m = Metric::new(&b, &params);
    // a poor order: row-major with every third cell swapped further on (many jumps
    // and turns)
    let n = m.len() as u32;
    let mut start: Vec<u32> = (0..n).collect();
    for j in (1..n as usize - 7).step_by(3) {
        start.swap(j, j + 7);
    }
    let mut full = start.clone();
    improve(&mut m, &mut full, false, &params, 0);
    let (from, to) = (order_turns(&m, &start), order_turns(&m, &full));
    assert!(to + 4 < from, "the descent removes turns: {from} -> {to}");
    let mut calls = 0;
    let mut walk_turns = |m: &Metric<'_>, ids: &[u32]| {
        calls += 1;
        order_turns(m, ids)
    };
    let below = (from + to) / 2;
    let mut seq = start.clone();
    let goal = TurnGoal {
        below,
        mode: GoalMode::StopOnceBelow,
        walk_turns: &mut walk_turns,
    };
    improve_until(&mut m, &mut seq, false, &params, goal);
    let got = order_turns(&m, &seq);
    assert!(got < below && got > to, "{to} < {got} < {below}");
    assert!(calls >= 1);
    let mut sorted = seq.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "a permutation");
    assert_eq!(seq[0], start[0], "the start stays first");
    // already under the goal: nothing to do
    let mut same = start.clone();
    let mut walk_turns = |m: &Metric<'_>, ids: &[u32]| order_turns(m, ids);
    let goal = TurnGoal {
        below: from + 1,
        mode: GoalMode::StopOnceBelow,
        walk_turns: &mut walk_turns,
    };
    improve_until(&mut m, &mut same, false, &params, goal);
    assert_eq!(same, start);
}

/// `StayBelow` shortens an order at a low turn cost without letting its walk's turns
/// reach the goal; when the walk's turns run above the order's, the cap drops and the
/// walk still meets the goal, and a goal it cannot keep leaves the order as it was.
#[test]
fn stay_below_keeps_the_goal_while_it_shortens() {
    let (_, b) =
        board("..........\n..#.......\n..........\n....#.....\n..........\n.#........\n..........");
    let strict = Params::default().low_turn(60);
    let low = Params { turn: 2, ..strict };
    let mut m = Metric::new(&b, &strict);
    let n = m.len() as u32;
    // a few-turn order (row-major, always left to right, descended at a high turn cost)
    let mut start: Vec<u32> = (0..n).collect();
    improve(&mut m, &mut start, false, &strict, 0);
    let mut free = start.clone();
    improve(&mut m, &mut free, false, &low, 0);
    let (few, many) = (order_turns(&m, &start), order_turns(&m, &free));
    assert!(
        many > few + 2,
        "a low turn cost adds turns: {few} -> {many}"
    );
    let length = |m: &mut Metric<'_>, s: &[u32]| objective(m, s, 0);
    for (excess, below) in [(0, many), (2, many + 2), (0, few)] {
        let mut seq = start.clone();
        // the walk counted with `excess` more turns than the order has
        let mut walk_turns = |m: &Metric<'_>, ids: &[u32]| order_turns(m, ids) + excess;
        let goal = TurnGoal {
            below,
            mode: GoalMode::StayBelow,
            walk_turns: &mut walk_turns,
        };
        improve_until(&mut m, &mut seq, false, &low, goal);
        let turns = order_turns(&m, &seq) + excess;
        if below <= few + excess {
            assert_eq!(seq, start, "below {below}: a goal it cannot keep");
        } else {
            assert!(turns < below, "excess {excess}: {turns} !< {below}");
            let (before, after) = (length(&mut m, &start), length(&mut m, &seq));
            assert!(after <= before, "below {below}: {after} > {before}");
            if excess == 0 {
                assert!(after < before, "below {below}: {after} !< {before}");
            }
        }
    }
}

/// The moves' deltas are exact (below a bound, exact or at least the bound) and every
/// move undoes, on an array and on two-level lists (blocks of three cells, and one
/// block).
#[test]
fn delta_matches_full_recount() {
    delta_matches_full_recount_on(order::Flat::new);
    delta_matches_full_recount_on(|s, c| order::Blocked::with_base(s, c, 3));
    delta_matches_full_recount_on(|s, c| order::Blocked::with_base(s, c, c + 1));
}

fn delta_matches_full_recount_on<O: Positions>(make: fn(&[u32], usize) -> O) {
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
            // the turn flags and their count as improve keeps them
            let mut t = Tour::new(&mut m, make(&seq, cells), closed, &params);
            assert_eq!(t.last, last);
            let r = |k: u64| (x >> k) as usize;
            let mv = if x.is_multiple_of(2) {
                let p = 1 + r(8) % (last - 1);
                let q = p + 1 + r(16) % (last - p);
                Move::Reverse(p, q)
            } else {
                // short chains (the descent's) and long ones (the run kicks')
                let len = if r(40) % 3 == 0 {
                    11 + r(8) % 12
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
            let before = objective(&mut m, &t.seq.to_vec(), 10);
            let original = t.seq.to_vec();
            let d = t.delta(&mut m, mv);
            // the screens that spare most moves the full evaluation never exceed it
            let screen = match mv {
                Move::Reverse(p, q) => t.reverse_screen(&mut m, p, q),
                Move::Chain { s, len, .. } => {
                    let e = s + len - 1;
                    let removal = t.removal_part(&mut m, s, e);
                    t.chain_screen(&mut m, removal, e, mv)
                }
            };
            assert!(
                screen <= d,
                "closed {closed}: {mv:?}: screen {screen} above {d}"
            );
            // the cells the screens count as turning after the move for certain do
            let lower =
                |m: &Metric<'_>, a: usize, b: usize| m.table_or_lower(original[a], original[b]).0;
            let certain = match mv {
                Move::Reverse(p, q) => {
                    let second = if q + 1 < n { lower(&m, p, q + 1) } else { 0 };
                    t.reverse_jump_turns(p, q, lower(&m, p - 1, q), second)
                }
                Move::Chain { s, len, k, rev } => {
                    let e = s + len - 1;
                    let (x, y) = if rev { (e, s) } else { (s, e) };
                    let yk = if k + 1 < n { lower(&m, y, k + 1) } else { 0 };
                    t.chain_jump_turns(&m, mv, lower(&m, k, x), yk)
                }
            };
            // below a bound: exact, or a lower bound at least the bound
            let cut = t.delta_below(&mut m, mv, 0);
            assert!(
                cut == d || (cut >= 0 && cut <= d),
                "{mv:?}: {cut} against {d}"
            );
            t.apply_tracked(&mut m, mv);
            for &j in &certain.at[..certain.len] {
                let now = t.pos(original[j]).unwrap();
                assert!(t.turn_here(&mut m, now), "{mv:?}: position {j} turns");
            }
            let after = objective(&mut m, &t.seq.to_vec(), 10);
            assert_eq!(after - before, d, "closed {closed}: {mv:?}");
            if closed {
                assert_eq!(t.seq.get(n - 1), 0, "the start stays last");
            }
            // the inverse move restores the order (used to undo rejected kicks)
            let inv = t.inverse(mv);
            t.apply_tracked(&mut m, inv);
            assert_eq!(t.seq.to_vec(), original, "{mv:?} then {inv:?}");
            t.apply_tracked(&mut m, mv);
            for (k, &c) in t.seq.to_vec()[..=last].iter().enumerate() {
                assert_eq!(t.pos(c), Some(k));
            }
            // the kept turn flags and their count are the turns of the order as it is now
            let mut turns = 0;
            for j in 1..n - 1 {
                let kept = t.turns_at(&mut m, j);
                assert_eq!(kept, t.turn_here(&mut m, j), "{mv:?}: position {j}");
                turns += usize::from(kept);
            }
            assert_eq!(t.turns, turns, "{mv:?}");
        }
    }
    let _ = Cell::new(0, 0);
}

/// Or-3opt shifts stretches longer than Or-opt's chains: on a corridor of 16 cells the
/// order below is a local optimum of 2-opt and Or-opt (three wasteful links, each fixed
/// only by moving a stretch of four or six cells whole), and the descent with Or-3opt
/// moves ends on the straight walk.
#[test]
fn or_3opt_moves_a_long_stretch_where_or_opt_is_stuck() {
    let (_, b) = board("................");
    let with = Params::default();
    let without = Params {
        segments: false,
        ..with
    };
    let mut m = Metric::new(&b, &with);
    let order: Vec<u32> = [0, 1, 2, 15, 14, 13, 9, 10, 11, 12, 3, 4, 5, 6, 7, 8].into();
    let straight = (order.len() as i64 - 1) * STRAIGHT as i64;
    let mut stuck = order.clone();
    improve(&mut m, &mut stuck, false, &without, 0);
    assert!(objective(&mut m, &stuck, 0) > straight, "{stuck:?}");
    let mut seq = order.clone();
    improve(&mut m, &mut seq, false, &with, 0);
    assert_eq!(seq, (0..16).collect::<Vec<u32>>());
}

/// A passed deadline leaves an order as it is (the descent stops at its first link,
/// the kicks before the first), a low-turn descent kept to a turn goal too; one far
/// ahead gives the same order as none.
#[test]
fn a_passed_deadline_makes_no_move() {
    let (_, b) = board("........\n..#.....\n........\n....#...\n........\n.#......");
    let now = std::time::Instant::now();
    let later = now + std::time::Duration::from_secs(3600);
    for turn in [0, 8] {
        let params = at_turn(turn);
        let mut m = Metric::new(&b, &params);
        let poor: Vec<u32> = (0..m.len() as u32).collect();
        let run = |m: &mut Metric<'_>, deadline, kicks| {
            let mut seq = poor.clone();
            let params = Params { deadline, ..params };
            improve(m, &mut seq, false, &params, kicks);
            seq
        };
        for kicks in [0, 200] {
            let unlimited = run(&mut m, None, kicks);
            assert_ne!(unlimited, poor, "turn {turn}");
            assert_eq!(
                run(&mut m, Some(now), kicks),
                poor,
                "turn {turn} kicks {kicks}"
            );
            assert_eq!(run(&mut m, Some(later), kicks), unlimited, "turn {turn}");
        }
        if turn > 0 {
            let mut seq = poor.clone();
            let goal = TurnGoal {
                below: 1,
                mode: GoalMode::StopOnceBelow,
                // (never asked: the order's own turns never come below 1)
                walk_turns: &mut |_: &Metric<'_>, _: &[u32]| usize::MAX,
            };
            let stopped = Params {
                deadline: Some(now),
                ..params
            };
            improve_until(&mut m, &mut seq, false, &stopped, goal);
            assert_eq!(seq, poor);
        }
    }
}

/// A deadline that passes during the search (wherever that is: a descent, a kick, its
/// undoing) leaves a valid order: a permutation with the start first, never worse than
/// the order given.
#[test]
fn a_deadline_passing_mid_search_leaves_a_valid_order() {
    let g = boustro::generate::random(60, 60, 0.2, 5);
    let start = g.free_cells().next().unwrap();
    let r = reachable(&g, start);
    let b = Board::new(&g, &r, Connectivity::Eight);
    for turn in [0, 8] {
        let params = at_turn(turn);
        let mut m = Metric::new(&b, &params);
        let poor: Vec<u32> = (0..m.len() as u32).collect();
        let before = objective(&mut m, &poor, turn);
        for micros in [0, 50, 200, 1000, 5000, 20_000] {
            let deadline = std::time::Instant::now() + std::time::Duration::from_micros(micros);
            let timed = Params {
                deadline: Some(deadline),
                ..params
            };
            let mut seq = poor.clone();
            improve(&mut m, &mut seq, false, &timed, 2000);
            let mut sorted = seq.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, poor, "turn {turn}, {micros} us: a permutation");
            assert_eq!(seq[0], 0, "the start stays first");
            assert!(
                objective(&mut m, &seq, turn) <= before,
                "turn {turn}, {micros} us"
            );
        }
    }
}
