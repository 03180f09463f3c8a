//! Tests of the greedy walk and the rooms.

use super::rooms::short_open_path;
use super::*;
use boustro_grid::components::reachable;
use boustro_grid::{Cell, Connectivity, Grid};

/// The two-step shortcut finds a cell exactly as near as the full search does.
#[test]
fn two_steps_is_the_nearest_open_cell() {
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    let mut rnd = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let mut checked = 0;
    for _ in 0..200 {
        let mut g = Grid::new(9, 9);
        for r in 0..9 {
            for c in 0..9 {
                g.set_free(Cell::new(r, c), rnd() % 4 != 0);
            }
        }
        let Some(start) = g.free_cells().next() else {
            continue;
        };
        let reach = reachable(&g, start);
        for conn in [Connectivity::Eight, Connectivity::Four] {
            let b = Board::new(&g, &reach, conn);
            let mut search = Search::new(b.free.len());
            // open: a random half of the cells, none next to the walker
            let cur = b.pos(start);
            let mut open: Vec<bool> = b.free.iter().map(|&f| f && rnd() % 2 == 0).collect();
            open[cur] = false;
            for d in 0..b.ndirs {
                open[b.step(cur, d)] = false;
            }
            let cost = |w: &[usize]| -> u32 {
                w.windows(2)
                    .map(|s| {
                        if b.dir_between(s[0], s[1]).unwrap() < 4 {
                            STRAIGHT
                        } else {
                            DIAGONAL
                        }
                    })
                    .sum()
            };
            let exact = search.nearest(&b, cur, usize::MAX, |p| open[p]);
            match two_steps(&b, cur, &open) {
                Some(w) => {
                    assert!(open[w[2]] && b.can(w[0], b.dir_between(w[0], w[1]).unwrap()));
                    assert_eq!(Some(cost(&w)), exact.as_deref().map(cost));
                    checked += 1;
                }
                // nothing two steps away: the nearest is farther or there is none
                None => assert!(exact.is_none_or(|e| cost(&e) > 2 * DIAGONAL)),
            }
        }
    }
    assert!(checked > 50, "{checked}");
}

fn board_of(text: &str) -> Board {
    let g = Grid::from_ascii(text).unwrap();
    let r = reachable(&g, g.free_cells().next().unwrap());
    Board::new(&g, &r, Connectivity::Eight)
}

/// Four 3 x 3 rooms in a line, joined by one-cell doors.
const LINE: &str = "\
...#...#...#...
...............
...#...#...#...
";

#[test]
fn rooms_are_split_at_one_wide_doors() {
    let b = board_of(LINE);
    let r = Rooms::new(&b, b.pos(Cell::new(0, 0))).unwrap();
    assert_eq!(r.left, vec![9, 9, 9, 9]);
    // the doors (row 1, columns 3, 7 and 11) belong to no room
    for col in [3, 7, 11] {
        assert_eq!(r.room[b.pos(Cell::new(1, col))], u32::MAX);
    }
    assert_eq!(r.room[b.pos(Cell::new(1, 5))], 1);
    // an open floor is one room: nothing to order
    assert!(Rooms::new(&board_of("....\n....\n"), 0).is_none());
}

#[test]
fn the_room_order_is_a_short_path_through_the_rooms() {
    // start in the second room: the first room next (two steps away), then back
    // through the second to the third and fourth, rather than the third, fourth and
    // then all the way back to the first
    let b = board_of(LINE);
    let r = Rooms::new(&b, b.pos(Cell::new(1, 5))).unwrap();
    assert_eq!(r.order, vec![1, 0, 2, 3]);
    let r = Rooms::new(&b, b.pos(Cell::new(1, 13))).unwrap();
    assert_eq!(r.order, vec![3, 2, 1, 0]);
    // starting on a door: a room beside it first (the first legal step's: east)
    let r = Rooms::new(&b, b.pos(Cell::new(1, 11))).unwrap();
    assert_eq!(r.order, vec![3, 2, 1, 0]);
}

/// Four 3 x 3 rooms in a ring, each joined to the next by a one-cell door.
const RING: &str = "\
...#...
.......
...#...
#.###.#
...#...
.......
...#...
";

/// With `rooms`, the walk covers every cell and, where the order's rooms are next to
/// each other, goes room by room in that order, finishing each before the next.
#[test]
fn the_rooms_walk_covers_room_by_room() {
    let knobs = Knobs {
        avoid_split: true,
        straight_first: false,
        rooms: true,
    };
    let blocks_of = |b: &Board, start: Cell| {
        let rooms = Rooms::new(b, b.pos(start)).unwrap();
        let mut search = Search::new(b.free.len());
        let w = walk(b, b.pos(start), knobs, Some(&rooms), &mut search).unwrap();
        let mut seen = vec![false; b.free.len()];
        let mut blocks: Vec<u32> = Vec::new();
        for &p in &w {
            if std::mem::replace(&mut seen[p], true) || rooms.room[p] == u32::MAX {
                continue;
            }
            if blocks.last() != Some(&rooms.room[p]) {
                blocks.push(rooms.room[p]);
            }
        }
        assert!(b.cells().all(|p| seen[p]), "a cell is missed");
        (blocks, rooms.order)
    };
    let (blocks, order) = blocks_of(&board_of(LINE), Cell::new(1, 5));
    assert_eq!((blocks, order), (vec![1, 0, 2, 3], vec![1, 0, 2, 3]));
    // the ring from the top-left room: right, down, left (no room twice)
    let (blocks, order) = blocks_of(&board_of(RING), Cell::new(0, 0));
    assert_eq!((blocks, order), (vec![0, 1, 3, 2], vec![0, 1, 3, 2]));
    // generated rooms: every cell, whatever the way between rooms passes through
    for seed in 1..=4 {
        let g = boustro::generate::rooms(25, 31, 5, seed);
        let start = boustro::generate::start_in_largest_component(&g).unwrap();
        let reach = reachable(&g, start);
        let b = Board::new(&g, &reach, Connectivity::Eight);
        blocks_of(&b, start);
    }
}

/// The room order's improvement steps: on four points of a line at 0, 2, -4 and 7
/// nearest neighbour from 0 goes 2, 7, -4 (18); 2-opt and Or-opt find -4, 2, 7 (15).
#[test]
fn the_room_order_improves_on_nearest_neighbour() {
    let x = [0i64, 2, -4, 7];
    let d = |a: u32, b: u32| (x[a as usize] - x[b as usize]).abs();
    assert_eq!(short_open_path(d, 4, 0), vec![0, 2, 1, 3]);
    // from the end of the line, nearest neighbour is already best
    assert_eq!(short_open_path(d, 4, 3), vec![3, 1, 0, 2]);
}
