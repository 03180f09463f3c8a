//! Property tests on random grids (1x1 to 64x64, 0-60 % obstacles, random free starts,
//! both connectivities):
//!
//! - every planner of `boustro::planners()` passes the independent validator (planners
//!   that use `TransitionKind::Straight` are baselines that may cross obstacles: for them
//!   full coverage, the right start and a truthful length only);
//! - planning twice gives the identical plan;
//! - `metrics::Report` agrees with a recount written here (turns, revisits, covered and
//!   reachable cells, steps, total length);
//! - A* lengths equal those of a plain Dijkstra written here, for random pairs, both
//!   connectivities and every admissible heuristic.
//!
//! Case counts (see docs/testing.md): `PLAN_CASES` grids for the planners (each planned
//! twice by all six planners; `best` on grids up to `BEST_MAX_CELLS` only), `ROUTE_CASES` grids of
//! `PAIRS` pairs each for A* (x 2 connectivities x 2-3 heuristics).

use boustro::astar::{AStar, Heuristic};
use boustro::metrics::{Report, validate};
use boustro::{Cell, Connectivity, Effort, Grid, LegKind, PlanOptions, TransitionKind, planners};
use proptest::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

const PLAN_CASES: u32 = 64;
const ROUTE_CASES: u32 = 128;
const PAIRS: usize = 8;
/// `best` plans only grids of at most this many cells here: it is being rewritten and
/// takes most of this test's time on the largest grids in debug builds (64 cases went
/// from 7 s to over 20 s while it changed). Every other planner gets the full 64 x 64;
/// `validate_planners.rs` and the `plan` fuzz target cover `best` on small grids too.
const BEST_MAX_CELLS: usize = 32 * 32;

use boustro_testkit::random_grid;

fn conn(four: bool) -> Connectivity {
    if four {
        Connectivity::Four
    } else {
        Connectivity::Eight
    }
}

/// Legal steps from `c`: both cells free; diagonals only with eight-connectivity and both
/// orthogonal cells free. Written from the rule, not from `Grid::neighbours`.
fn steps(g: &Grid, c: Cell, conn: Connectivity) -> Vec<(Cell, u64, u64)> {
    let mut out = Vec::new();
    let (r, k) = (c.row as i64, c.col as i64);
    for dr in -1i64..=1 {
        for dc in -1i64..=1 {
            if (dr, dc) == (0, 0) || (dr != 0 && dc != 0 && conn == Connectivity::Four) {
                continue;
            }
            let (nr, nc) = (r + dr, k + dc);
            if !g.is_free_at(nr, nc) {
                continue;
            }
            if dr != 0 && dc != 0 && (!g.is_free_at(r, nc) || !g.is_free_at(nr, k)) {
                continue;
            }
            let n = Cell::new(nr as u32, nc as u32);
            if dr != 0 && dc != 0 {
                out.push((n, 0, 1));
            } else {
                out.push((n, 1, 0));
            }
        }
    }
    out
}

/// Free cells reachable from `start` (a flood fill over [`steps`]).
fn reachable(g: &Grid, start: Cell, conn: Connectivity) -> Vec<bool> {
    let mut seen = vec![false; g.len()];
    if !g.is_free(start) {
        return seen;
    }
    let mut stack = vec![start];
    seen[g.index(start)] = true;
    while let Some(c) = stack.pop() {
        for (n, _, _) in steps(g, c, conn) {
            if !seen[g.index(n)] {
                seen[g.index(n)] = true;
                stack.push(n);
            }
        }
    }
    seen
}

/// Plain Dijkstra: the shortest length as (straight steps, diagonal steps), ordered by
/// `straight + diagonal * sqrt(2)`; `None` if `to` cannot be reached.
fn dijkstra(g: &Grid, from: Cell, to: Cell, conn: Connectivity) -> Option<(u64, u64)> {
    struct Cost(f64);
    impl PartialEq for Cost {
        fn eq(&self, o: &Self) -> bool {
            self.cmp(o).is_eq()
        }
    }
    impl Eq for Cost {}
    impl PartialOrd for Cost {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Cost {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            self.0.total_cmp(&o.0)
        }
    }
    let value = |(a, b): (u64, u64)| a as f64 + b as f64 * std::f64::consts::SQRT_2;
    let mut best: Vec<Option<(u64, u64)>> = vec![None; g.len()];
    let mut heap = BinaryHeap::new();
    best[g.index(from)] = Some((0, 0));
    heap.push(Reverse((Cost(0.0), from.row, from.col)));
    while let Some(Reverse((Cost(d), r, c))) = heap.pop() {
        let here = Cell::new(r, c);
        let cur = best[g.index(here)]?;
        if d > value(cur) {
            continue;
        }
        if here == to {
            return Some(cur);
        }
        for (n, s, dg) in steps(g, here, conn) {
            let cand = (cur.0 + s, cur.1 + dg);
            let better = match best[g.index(n)] {
                None => true,
                Some(old) => value(cand) < value(old) - 1e-12,
            };
            if better {
                best[g.index(n)] = Some(cand);
                heap.push(Reverse((Cost(value(cand)), n.row, n.col)));
            }
        }
    }
    None
}

/// The metrics recounted from the walk alone.
#[derive(Debug, PartialEq)]
struct Recount {
    turns: usize,
    revisits: usize,
    covered: usize,
    reachable: usize,
    steps: usize,
}

fn recount(g: &Grid, cells: &[Cell], start: Cell, conn: Connectivity) -> (Recount, f64) {
    let reach = reachable(g, start, conn);
    let mut visited = vec![false; g.len()];
    let mut revisits = 0;
    for (k, &c) in cells.iter().enumerate() {
        let i = g.index(c);
        if k > 0 && visited[i] {
            revisits += 1;
        }
        visited[i] = true;
    }
    // a turn: two consecutive non-zero moves that are not in the same direction
    // (cross product non-zero, or opposite), in exact integer arithmetic
    let moves: Vec<(i64, i64)> = cells
        .windows(2)
        .map(|w| {
            (
                w[1].row as i64 - w[0].row as i64,
                w[1].col as i64 - w[0].col as i64,
            )
        })
        .filter(|&m| m != (0, 0))
        .collect();
    let turns = moves
        .windows(2)
        .filter(|m| {
            let ((a, b), (c, d)) = (m[0], m[1]);
            a * d - b * c != 0 || a * c + b * d < 0
        })
        .count();
    let length = moves
        .iter()
        .map(|&(a, b)| ((a * a + b * b) as f64).sqrt())
        .sum();
    (
        Recount {
            turns,
            revisits,
            covered: (0..g.len()).filter(|&i| reach[i] && visited[i]).count(),
            reachable: reach.iter().filter(|&&r| r).count(),
            steps: cells.len().saturating_sub(1),
        },
        length,
    )
}

fn check_planners(g: &Grid, start: Cell, conn: Connectivity) -> Result<(), TestCaseError> {
    // `best` also at its fast budget
    let fast_best = boustro::planner("best").map(|p| (p, Effort::Fast));
    let runs = planners()
        .iter()
        .map(|&p| (p, Effort::Normal))
        .chain(fast_best);
    for (p, effort) in runs {
        let opts = PlanOptions {
            connectivity: conn,
            effort,
            ..PlanOptions::default()
        };
        let name = p.name();
        if name == "best" && effort == Effort::Normal && g.len() > BEST_MAX_CELLS {
            continue;
        }
        let plan = p
            .plan(g, start, &opts)
            .map_err(|e| TestCaseError::fail(format!("{name}: {e}")))?;
        // deterministic: the same plan again, bit for bit (timings aside)
        let again = p
            .plan(g, start, &opts)
            .map_err(|e| TestCaseError::fail(format!("{name}: {e}")))?;
        prop_assert_eq!(&plan.path, &again.path, "{} is not deterministic", name);
        prop_assert_eq!(&plan.order, &again.order, "{} order", name);
        prop_assert_eq!(
            &plan.unreachable,
            &again.unreachable,
            "{} unreachable",
            name
        );

        let v = validate(g, &plan.path, plan.length());
        let baseline = plan.path.legs.iter().any(|l| {
            l.kind
                == LegKind::Transition {
                    kind: TransitionKind::Straight,
                }
        });
        if baseline {
            prop_assert_eq!(v.missed_count, 0, "{}: {}", name, v.summary());
            prop_assert!(
                v.length_matches() && !v.wrong_start,
                "{}: {}",
                name,
                v.summary()
            );
        } else {
            prop_assert!(v.is_valid(), "{}: {}\n{:?}", name, v.summary(), g);
            // a legal cover walk makes at least the revisits its cut cells force
            let r = Report::new(g, &plan.path);
            let forced = boustro::metrics::revisit_lower_bound(g, start, conn);
            prop_assert!(
                r.revisits >= forced,
                "{}: {} revisits, the bound says {}\n{:?}",
                name,
                r.revisits,
                forced,
                g
            );
        }

        let r = Report::new(g, &plan.path);
        let (rc, length) = recount(g, &plan.path.cells, start, conn);
        let reported = Recount {
            turns: r.turns,
            revisits: r.revisits,
            covered: r.covered_cells,
            reachable: r.reachable_cells,
            steps: r.steps,
        };
        prop_assert_eq!(
            &reported,
            &rc,
            "{}: Report disagrees with the recount",
            name
        );
        prop_assert_eq!(rc.covered, rc.reachable, "{}: coverage", name);
        prop_assert!(
            (r.total_path - length).abs() <= 1e-9 * length.max(1.0),
            "{}: total_path {} vs recount {}",
            name,
            r.total_path,
            length
        );
        prop_assert!((plan.length() - length).abs() <= 1e-9 * length.max(1.0));
        // every free cell is covered or listed as unreachable, never both
        prop_assert_eq!(plan.unreachable.len() + rc.reachable, g.free_count());
        prop_assert_eq!(plan.path.start, start);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(PLAN_CASES))]
    #[test]
    fn every_planner_is_valid_deterministic_and_counted_right(
        rows in 1u32..=64,
        cols in 1u32..=64,
        seed in any::<u64>(),
        pct in 0u64..=60,
        pick in any::<u32>(),
        four in any::<bool>(),
    ) {
        let g = random_grid(rows, cols, seed, pct);
        let free: Vec<Cell> = g.free_cells().collect();
        prop_assume!(!free.is_empty());
        let start = free[pick as usize % free.len()];
        check_planners(&g, start, conn(four))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(ROUTE_CASES))]
    #[test]
    fn astar_lengths_equal_dijkstra(
        rows in 1u32..=64,
        cols in 1u32..=64,
        seed in any::<u64>(),
        pct in 0u64..=60,
        picks in proptest::collection::vec(any::<(u32, u32)>(), PAIRS),
    ) {
        let g = random_grid(rows, cols, seed, pct);
        let free: Vec<Cell> = g.free_cells().collect();
        prop_assume!(!free.is_empty());
        for c in [Connectivity::Eight, Connectivity::Four] {
            let heuristics: &[Heuristic] = match c {
                Connectivity::Eight => &[Heuristic::Euclidean, Heuristic::Octile],
                Connectivity::Four => {
                    &[Heuristic::Euclidean, Heuristic::Octile, Heuristic::Manhattan]
                }
            };
            for &h in heuristics {
                let mut search = AStar::new(&g, c).with_heuristic(h);
                for &(a, b) in &picks {
                    let (from, to) = (free[a as usize % free.len()], free[b as usize % free.len()]);
                    let expected = dijkstra(&g, from, to, c);
                    let route = search.route(from, to).map_err(|e| TestCaseError::fail(e.to_string()))?;
                    match (route, expected) {
                        (None, None) => {}
                        (Some(route), Some((s, d))) => {
                            prop_assert_eq!(
                                (route.length.straight, route.length.diagonal),
                                (s, d),
                                "{:?} {:?} {} -> {}", c, h, from, to
                            );
                            // the route itself is a legal walk of that length
                            prop_assert_eq!(route.cells.first(), Some(&from));
                            prop_assert_eq!(route.cells.last(), Some(&to));
                            for w in route.cells.windows(2) {
                                prop_assert!(g.can_step(w[0], w[1], c), "{} -> {}", w[0], w[1]);
                            }
                            prop_assert_eq!(boustro::grid::path::walk_length(&route.cells), route.length);
                        }
                        (route, expected) => {
                            return Err(TestCaseError::fail(format!(
                                "{c:?} {h:?} {from} -> {to}: A* {:?}, Dijkstra {expected:?}",
                                route.map(|r| r.length)
                            )));
                        }
                    }
                }
            }
        }
    }
}
