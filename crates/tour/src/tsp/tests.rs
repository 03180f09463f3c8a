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

/// The moves' deltas are exact and every move undoes, on an array and on two-level
/// lists (blocks of three cells, and one block).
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
            let mut t = Tour {
                seq: make(&seq, cells),
                last,
                params,
                queue: VecDeque::new(),
                queued: vec![false; cells],
                turn_at: vec![false; cells],
            };
            // the turn flags as improve keeps them
            for j in 1..n - 1 {
                let c = t.seq.get(j);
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
            let before = objective(&mut m, &t.seq.to_vec(), 10);
            let original = t.seq.to_vec();
            let d = t.delta(&mut m, mv);
            t.apply_tracked(&mut m, mv);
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
            // the kept turn flags are the turns of the order as it is now
            for j in 1..n - 1 {
                let kept = t.turns_at(&mut m, j);
                assert_eq!(kept, t.turn_here(&mut m, j), "{mv:?}: position {j}");
            }
        }
    }
    let _ = Cell::new(0, 0);
}
