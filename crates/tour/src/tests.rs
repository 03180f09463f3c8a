//! Tests of the engine's entry points: scores, targets and transit, fixed ends.

use super::*;

#[test]
fn score_counts_length_and_turns_as_the_metrics_do() {
    // unit steps, diagonals, a pause, a long jump and a jump along a diagonal line
    let walk: Vec<Cell> = [
        (0, 0),
        (0, 1),
        (0, 2),
        (1, 3),
        (2, 4),
        (2, 4),
        (2, 3),
        (5, 7),
        (7, 9),
        (8, 10),
        (8, 11),
        (7, 11),
    ]
    .iter()
    .map(|&(r, c)| Cell::new(r, c))
    .collect();
    let (len, turns) = score(&walk);
    let want: f64 = walk.windows(2).map(|w| w[0].euclidean(w[1])).sum();
    assert!((len - want).abs() < 1e-9, "{len} {want}");
    assert_eq!(turns, boustro_metrics::turns(&walk).0);
    assert_eq!(score(&walk[..1]), (0.0, 0));
}

fn legal(grid: &Grid, w: &[Cell], conn: Connectivity) -> bool {
    w.windows(2).all(|p| grid.can_step(p[0], p[1], conn))
}

/// A map with pillars, rooms and a one-wide door, so that every construction runs.
fn map() -> Grid {
    Grid::from_ascii(
        "..........#.......\n\
         .##..##...#..##...\n\
         .##..##...........\n\
         ..........#..##...\n\
         ######.####.......\n\
         ..........#..#....\n\
         ..##..##..#..#....\n\
         ..................",
    )
    .unwrap()
}

#[test]
fn only_the_targets_are_covered_and_transit_crosses_the_rest() {
    let grid = map();
    let start = Cell::new(7, 0);
    let reach = reachable(&grid, start);
    // cover the right part only (columns 11 and up): the start is outside it
    let targets: Vec<bool> = (0..grid.len()).map(|i| grid.cell(i).col >= 11).collect();
    for effort in Effort::ALL {
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let opts = TourOptions {
                effort,
                connectivity: conn,
                ..Default::default()
            };
            let walks = candidates(
                &grid,
                &Coverage {
                    targets: Some(&targets),
                    ..Coverage::all(&reach)
                },
                start,
                &opts,
                None,
            );
            assert!(!walks.is_empty());
            let full = choose(
                candidates(&grid, &Coverage::all(&reach), start, &opts, None),
                None,
                0.0,
            );
            for w in &walks {
                assert_eq!(w[0], start);
                assert!(legal(&grid, w, conn), "{effort} {conn:?}");
                for i in 0..grid.len() {
                    if targets[i] && reach[i] {
                        assert!(
                            w.contains(&grid.cell(i)),
                            "{effort}: {} missed",
                            grid.cell(i)
                        );
                    }
                }
            }
            // covering part of the map is shorter than covering all of it
            let part = choose(walks, None, 0.0);
            assert!(score(&part).0 < score(&full).0, "{effort} {conn:?}");
        }
    }
}

#[test]
fn a_fixed_end_is_where_every_walk_ends() {
    let grid = map();
    let start = Cell::new(7, 0);
    let reach = reachable(&grid, start);
    let targets: Vec<bool> = (0..grid.len()).map(|i| grid.cell(i).row >= 5).collect();
    // an end inside the cells to cover and one outside them
    for end in [Cell::new(5, 17), Cell::new(0, 0)] {
        for effort in Effort::ALL {
            for t in [None, Some(&targets[..])] {
                let opts = TourOptions {
                    effort,
                    end: Some(end),
                    ..Default::default()
                };
                let walks = candidates(
                    &grid,
                    &Coverage {
                        targets: t,
                        ..Coverage::all(&reach)
                    },
                    start,
                    &opts,
                    None,
                );
                for w in &walks {
                    assert_eq!((w[0], *w.last().unwrap()), (start, end), "{effort}");
                    assert!(legal(&grid, w, Connectivity::Eight));
                    let want = |i: usize| reach[i] && t.is_none_or(|t| t[i]);
                    assert!(
                        (0..grid.len())
                            .filter(|&i| want(i))
                            .all(|i| w.contains(&grid.cell(i)))
                    );
                }
                // the way to the end is planned with the rest: no longer than the
                // open walk and the shortest way from its end appended
                let open = TourOptions { end: None, ..opts };
                let o = choose(
                    candidates(
                        &grid,
                        &Coverage {
                            targets: t,
                            ..Coverage::all(&reach)
                        },
                        start,
                        &open,
                        None,
                    ),
                    None,
                    0.0,
                );
                let mut tail =
                    Search::new(Board::new(&grid, &reach, Connectivity::Eight).free.len());
                let b = Board::new(&grid, &reach, Connectivity::Eight);
                let back = tail
                    .route(&b, b.pos(*o.last().unwrap()), b.pos(end))
                    .unwrap();
                let appended =
                    score(&o).0 + score(&back.iter().map(|&p| b.cell(p)).collect::<Vec<_>>()).0;
                let fixed = score(&choose(walks, None, 0.0)).0;
                assert!(
                    fixed <= appended + 1e-9,
                    "{effort} {end}: {fixed} > {appended}"
                );
            }
        }
    }
    let bad = TourOptions {
        end: Some(Cell::new(4, 0)),
        ..Default::default()
    };
    assert_eq!(
        cover_walk(&grid, Cell::new(7, 0), &bad),
        Err(TourError::BadEnd {
            end: Cell::new(4, 0)
        })
    );
}

/// On an open rectangle a greedy walk steps straight into a new cell every time, as short
/// as any walk: when it has fewer turns than the reference's it is the default effort's
/// only candidate (no walk could be chosen over it), and against a reference with no
/// more turns than it the search for a walk with fewer still runs.
#[test]
fn a_walk_of_straight_steps_is_taken_as_it_is_when_it_beats_the_reference() {
    let grid = Grid::from_ascii(&["............"; 9].join("\n")).unwrap();
    let start = Cell::new(8, 0);
    let reach = reachable(&grid, start);
    for connectivity in [Connectivity::Four, Connectivity::Eight] {
        let opts = TourOptions {
            connectivity,
            ..Default::default()
        };
        let plan = |turns: usize| {
            let reference = Reference {
                length: 1e9,
                turns,
                walk: &[],
            };
            candidates(&grid, &Coverage::all(&reach), start, &opts, Some(reference))
        };
        let one = plan(1000);
        assert_eq!(one.len(), 1, "{connectivity:?}");
        let (length, turns) = score(&one[0]);
        assert_eq!(length, (grid.free_count() - 1) as f64);
        assert!(turns < 1000 && legal(&grid, &one[0], connectivity));
        assert_eq!(one[0][0], start);
        let searched = plan(turns);
        assert!(searched.len() > 1, "{connectivity:?}");
        assert!(searched.contains(&one[0]));
    }
}

/// A deadline that has passed stops the search before its first move, so the walks are
/// the constructions' own (longer than the searched walk, every one complete and legal,
/// a hint's jumps filled in), the same on every run, and said to be cut short; a
/// deadline far ahead changes nothing and cuts nothing; the greedy walks alone
/// (`fast`) are never cut.
#[test]
fn a_passed_deadline_stops_the_search_and_a_far_one_changes_nothing() {
    let grid = map();
    let start = Cell::new(7, 0);
    let reach = reachable(&grid, start);
    // a first-visit order that jumps: column by column
    let mut hint: Vec<Cell> = grid.free_cells().collect();
    hint.sort_by_key(|c| (c.col, c.row));
    for hint in [None, Some(&hint[..])] {
        let cover = Coverage {
            hint,
            ..Coverage::all(&reach)
        };
        for effort in Effort::ALL {
            for connectivity in [Connectivity::Four, Connectivity::Eight] {
                let opts = TourOptions {
                    effort,
                    connectivity,
                    ..Default::default()
                };
                let run = |deadline| {
                    let opts = TourOptions { deadline, ..opts };
                    let (walks, cut) = candidates_within(&grid, &cover, start, &opts, None);
                    for w in &walks {
                        assert_eq!(w[0], start);
                        assert!(legal(&grid, w, connectivity), "{effort} {connectivity:?}");
                        assert!(grid.free_cells().all(|c| w.contains(&c)));
                    }
                    (choose(walks, None, 0.0), cut)
                };
                let (unlimited, cut) = run(None);
                assert!(!cut);
                let later = std::time::Instant::now() + std::time::Duration::from_secs(3600);
                assert_eq!(run(Some(later)), (unlimited.clone(), false));
                let now = std::time::Instant::now();
                let (walk, cut) = run(Some(now));
                assert_eq!(run(Some(std::time::Instant::now())), (walk.clone(), cut));
                let what = format!("{effort} {connectivity:?} hint {}", hint.is_some());
                if effort == Effort::Fast {
                    assert_eq!((&walk, cut), (&unlimited, false), "{what}");
                } else {
                    assert!(cut, "{what}");
                    assert!(score(&walk).0 > score(&unlimited).0, "{what}: not stopped");
                }
            }
        }
    }
}
