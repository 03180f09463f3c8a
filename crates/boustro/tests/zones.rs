//! Zones (issue #14) in the library: on random maps with random regions, keep-outs,
//! starts and ends, every planner that takes legal steps only is checked against the
//! independent validator *and* against this file's own recomputation of what the zones
//! demand (its own flood fill over the allowed cells); the straight-transition baselines
//! refuse a keep-out. Then small maps whose answers are known: a region in two parts
//! joined only through outside cells, a keep-out wall that splits the map, an end inside
//! and outside the region, and the errors for bad starts, ends and masks.

use boustro::metrics::{Rules, validate_with};
use boustro::{
    Cell, Connectivity, Effort, Grid, Plan, PlanError, PlanOptions, Planner, Zones,
    plan_with_zones, planners,
};
use proptest::prelude::*;

// ---------------------------------------------------------------- helpers

/// A small deterministic generator for the zones (the map comes from
/// `boustro::generate::random`).
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// A number in `0..n` (`n >= 1`).
    fn below(&mut self, n: u32) -> u32 {
        (self.next() % u64::from(n)) as u32
    }
}

/// Mark a random rectangle of at most `max_h x max_w` cells.
fn add_rect(grid: &Grid, rng: &mut Rng, mask: &mut [bool], max_h: u32, max_w: u32) {
    let h = 1 + rng.below(max_h.clamp(1, grid.rows()));
    let w = 1 + rng.below(max_w.clamp(1, grid.cols()));
    let r0 = rng.below(grid.rows() - h.min(grid.rows()) + 1);
    let c0 = rng.below(grid.cols() - w.min(grid.cols()) + 1);
    for r in r0..(r0 + h).min(grid.rows()) {
        for c in c0..(c0 + w).min(grid.cols()) {
            mask[grid.index(Cell::new(r, c))] = true;
        }
    }
}

/// A random blob: a random walk of four-neighbour steps from a random cell, marking
/// every cell it passes (free or blocked alike, as a drawn region would).
fn add_blob(grid: &Grid, rng: &mut Rng, mask: &mut [bool]) {
    let steps = grid.len() as u32 / 3 + rng.below(grid.len() as u32 / 2 + 1);
    let (mut r, mut c) = (rng.below(grid.rows()), rng.below(grid.cols()));
    for _ in 0..steps {
        mask[grid.index(Cell::new(r, c))] = true;
        match rng.below(4) {
            0 if r > 0 => r -= 1,
            1 if r + 1 < grid.rows() => r += 1,
            2 if c > 0 => c -= 1,
            3 if c + 1 < grid.cols() => c += 1,
            _ => {}
        }
    }
}

/// May a walk enter cell `i`? Recomputed here from the zones, not taken from the library.
fn allowed(grid: &Grid, zones: &Zones, i: usize) -> bool {
    grid.is_free_index(i)
        && !zones.keepout.as_ref().is_some_and(|k| k[i])
        && !(zones.stay_inside && zones.region.as_ref().is_some_and(|r| !r[i]))
}

/// Is cell `i` one to cover (when reachable)?
fn in_region(zones: &Zones, i: usize) -> bool {
    zones.region.as_ref().is_none_or(|r| r[i])
}

/// The cells reachable from `start` through allowed cells (four-neighbour steps, which
/// is eight-neighbour reachability without corner cutting): this file's own flood fill.
fn reach_allowed(grid: &Grid, zones: &Zones, start: Cell) -> Vec<bool> {
    let mut seen = vec![false; grid.len()];
    if !allowed(grid, zones, grid.index(start)) {
        return seen;
    }
    let mut stack = vec![start];
    seen[grid.index(start)] = true;
    while let Some(c) = stack.pop() {
        let (r, k) = (i64::from(c.row), i64::from(c.col));
        for (dr, dk) in [(-1, 0), (1, 0), (0, -1), (0, 1)] {
            let (nr, nk) = (r + dr, k + dk);
            if nr < 0 || nk < 0 || nr >= i64::from(grid.rows()) || nk >= i64::from(grid.cols()) {
                continue;
            }
            let n = Cell::new(nr as u32, nk as u32);
            let i = grid.index(n);
            if !seen[i] && allowed(grid, zones, i) {
                seen[i] = true;
                stack.push(n);
            }
        }
    }
    seen
}

/// The runs the property test makes for each planner that takes legal steps: `best` at
/// the two budgets that differ on small maps, the others once.
fn legal_runs() -> Vec<(&'static dyn Planner, Effort)> {
    let mut runs = Vec::new();
    for &p in planners() {
        if !p.legal_steps() {
            continue;
        }
        if p.name() == "best" {
            runs.push((p, Effort::Fast));
            runs.push((p, Effort::Normal));
        } else {
            runs.push((p, Effort::Normal));
        }
    }
    runs
}

/// Everything a zoned plan must satisfy, checked by the validator and again by this
/// file's own recomputation. `what` names the case in failure messages.
fn check_plan(what: &str, grid: &Grid, zones: &Zones, start: Cell, opts: &PlanOptions, p: &Plan) {
    let v = validate_with(grid, &p.path, p.length(), &p.rules());
    assert!(v.is_valid(), "{what}: {}", v.summary());
    assert_eq!(p.zones, *zones, "{what}: the plan keeps its zones");
    let cells = &p.path.cells;
    assert_eq!(cells.first(), Some(&start), "{what}: starts at the start");
    assert_eq!(p.path.start, start, "{what}");
    // no cell kept out (nor, with stay_inside, outside the region) is ever entered
    for (k, c) in cells.iter().enumerate() {
        assert!(
            grid.contains(*c) && grid.is_free(*c),
            "{what}: step {k} {c}"
        );
        let i = grid.index(*c);
        assert!(
            !zones.keepout.as_ref().is_some_and(|m| m[i]),
            "{what}: waypoint {k} {c} is in the keep-out"
        );
        if zones.stay_inside {
            assert!(
                in_region(zones, i),
                "{what}: waypoint {k} {c} leaves the region"
            );
        }
    }
    // the region cells reachable through allowed cells: each is a cover waypoint exactly
    // once, and no other cell is
    let reach = reach_allowed(grid, zones, start);
    let cover = p.cover_flags(grid);
    assert_eq!(cover.len(), cells.len(), "{what}");
    let mut covered = vec![0u32; grid.len()];
    for (k, (&c, &f)) in cells.iter().zip(&cover).enumerate() {
        if f {
            let i = grid.index(c);
            assert!(
                in_region(zones, i),
                "{what}: cover waypoint {k} {c} is outside the region"
            );
            covered[i] += 1;
        }
    }
    let mut visited = vec![false; grid.len()];
    for &c in cells {
        visited[grid.index(c)] = true;
    }
    for i in 0..grid.len() {
        let target = reach[i] && in_region(zones, i);
        assert_eq!(
            covered[i],
            u32::from(target),
            "{what}: cell {} covered {} times (to cover: {target})",
            grid.cell(i),
            covered[i]
        );
        if target {
            assert!(
                visited[i],
                "{what}: region cell {} never visited",
                grid.cell(i)
            );
        }
    }
    let (c_len, t_len) = p.cover_and_transit_lengths(grid);
    assert!(
        (c_len + t_len - p.length()).abs() < 1e-9 * p.length().max(1.0),
        "{what}: cover {c_len} + transit {t_len} != length {}",
        p.length()
    );
    // where it ends
    if opts.return_home {
        assert_eq!(cells.last(), Some(&start), "{what}: returns home");
        assert_eq!(p.rules().end, None, "{what}: no fixed end with return home");
    } else if let Some(end) = opts.end {
        assert_eq!(cells.last(), Some(&end), "{what}: ends at the end");
        assert_eq!(p.rules().end, Some(end), "{what}");
    }
    // exactly the region's free cells outside the keep-out that the start cannot reach,
    // row-major
    let unreachable: Vec<Cell> = (0..grid.len())
        .filter(|&i| {
            grid.is_free_index(i)
                && in_region(zones, i)
                && !zones.keepout.as_ref().is_some_and(|k| k[i])
                && !reach[i]
        })
        .map(|i| grid.cell(i))
        .collect();
    assert_eq!(p.unreachable, unreachable, "{what}: unreachable cells");
}

/// One random task: the map, zones, start, options.
#[derive(Debug)]
struct Task {
    grid: Grid,
    zones: Zones,
    start: Cell,
    opts: PlanOptions,
}

#[allow(clippy::too_many_arguments)]
fn random_task(
    rows: u32,
    cols: u32,
    pct: u32,
    seed: u64,
    region_kind: u8,
    keepout_kind: u8,
    stay_inside: bool,
    goal: u8,
    four: bool,
) -> Option<Task> {
    let grid = boustro::generate::random(rows, cols, f64::from(pct) / 100.0, seed);
    let mut rng = Rng::new(seed ^ 0x5EED);
    let region = match region_kind {
        0 => None,
        1 => {
            let mut m = vec![false; grid.len()];
            for _ in 0..1 + rng.below(3) {
                add_rect(&grid, &mut rng, &mut m, rows * 2 / 3, cols * 2 / 3);
            }
            Some(m)
        }
        _ => {
            let mut m = vec![false; grid.len()];
            add_blob(&grid, &mut rng, &mut m);
            if rng.below(2) == 0 {
                add_blob(&grid, &mut rng, &mut m);
            }
            Some(m)
        }
    };
    let keepout = (keepout_kind > 0).then(|| {
        let mut m = vec![false; grid.len()];
        for _ in 0..keepout_kind {
            add_rect(&grid, &mut rng, &mut m, rows / 3, cols / 3);
        }
        m
    });
    let zones = Zones {
        region,
        keepout,
        stay_inside,
    };
    let starts: Vec<usize> = (0..grid.len())
        .filter(|&i| allowed(&grid, &zones, i))
        .collect();
    if starts.is_empty() {
        return None;
    }
    let start = grid.cell(starts[rng.below(starts.len() as u32) as usize]);
    // an end: a free allowed cell the start reaches (goal 1), or the return home (goal
    // 2), or both (goal 3: the return home wins)
    let reach = reach_allowed(&grid, &zones, start);
    let ends: Vec<usize> = (0..grid.len()).filter(|&i| reach[i]).collect();
    let end =
        (goal == 1 || goal == 3).then(|| grid.cell(ends[rng.below(ends.len() as u32) as usize]));
    let opts = PlanOptions {
        connectivity: if four {
            Connectivity::Four
        } else {
            Connectivity::Eight
        },
        return_home: goal >= 2,
        end,
        ..PlanOptions::default()
    };
    Some(Task {
        grid,
        zones,
        start,
        opts,
    })
}

fn run_every_planner(t: &Task) {
    let Task {
        grid,
        zones,
        start,
        opts,
    } = t;
    let paper = plan_with_zones(grid, *start, "paper", opts, zones)
        .unwrap_or_else(|e| panic!("paper: {e}"));
    for (p, effort) in legal_runs() {
        let what = format!("{} {effort}", p.name());
        let o = PlanOptions {
            effort,
            ..opts.clone()
        };
        let plan = plan_with_zones(grid, *start, p.name(), &o, zones)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(plan.planner, p.name());
        check_plan(&what, grid, zones, *start, &o, &plan);
        let again = plan_with_zones(grid, *start, p.name(), &o, zones).unwrap();
        assert_eq!(again.path, plan.path, "{what} is not deterministic");
        assert_eq!(again.unreachable, plan.unreachable, "{what}");
        if p.name() == "best" {
            assert!(
                plan.length() <= paper.length() + 1e-9,
                "{what}: best {} is longer than paper {}",
                plan.length(),
                paper.length()
            );
        }
    }
    for &p in planners().iter().filter(|p| !p.legal_steps()) {
        let r = plan_with_zones(grid, *start, p.name(), opts, zones);
        // fenced in: a keep-out, or a region transit must stay inside
        if zones.keepout.is_some() || (zones.stay_inside && zones.region.is_some()) {
            assert_eq!(
                r.unwrap_err(),
                PlanError::CannotKeepOut {
                    name: p.name().to_string()
                },
                "{}",
                p.name()
            );
        } else {
            // straight transitions may cross obstacles and outside cells (that is what
            // the baselines are for), but the walk still starts, covers and ends right
            let plan = r.unwrap_or_else(|e| panic!("{}: {e}", p.name()));
            let v = validate_with(grid, &plan.path, plan.length(), &plan.rules());
            assert!(
                !v.wrong_start && !v.wrong_end && v.missed_count == 0 && v.length_matches(),
                "{}: {}",
                p.name(),
                v.summary()
            );
            let again = plan_with_zones(grid, *start, p.name(), opts, zones).unwrap();
            assert_eq!(again.path, plan.path, "{} is not deterministic", p.name());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn random_zones_every_planner(
        rows in 6u32..=24,
        cols in 6u32..=24,
        pct in 0u32..=35,
        seed in any::<u64>(),
        region_kind in 0u8..3,
        keepout_kind in 0u8..3,
        stay_inside in any::<bool>(),
        goal in 0u8..4,
        four in any::<bool>(),
    ) {
        let task = random_task(rows, cols, pct, seed, region_kind, keepout_kind, stay_inside, goal, four);
        prop_assume!(task.is_some());
        run_every_planner(&task.unwrap());
    }
}

#[test]
fn the_planners_that_can_keep_out() {
    let legal: Vec<&str> = planners()
        .iter()
        .filter(|p| p.legal_steps())
        .map(|p| p.name())
        .collect();
    for name in ["paper", "astar-assisted", "best"] {
        assert!(legal.contains(&name), "{name} takes legal steps: {legal:?}");
    }
    for name in ["boustrophedon", "zigzag", "tsp"] {
        assert!(!legal.contains(&name), "{name} has straight transitions");
    }
}

// ------------------------------------------------------------ known answers

fn mask(grid: &Grid, f: impl Fn(Cell) -> bool) -> Vec<bool> {
    (0..grid.len()).map(|i| f(grid.cell(i))).collect()
}

fn legal_names() -> Vec<&'static str> {
    planners()
        .iter()
        .filter(|p| p.legal_steps())
        .map(|p| p.name())
        .collect()
}

/// Both connectivities.
fn both() -> [PlanOptions; 2] {
    [Connectivity::Eight, Connectivity::Four].map(|connectivity| PlanOptions {
        connectivity,
        ..PlanOptions::default()
    })
}

/// A region of two parts (columns 0-2 and 6-8) that touch only through the outside
/// columns 3-5: the walk must leave the region in transit; with `stay_inside` it cannot,
/// and the far part is unreachable.
#[test]
fn region_in_two_parts_joined_through_outside_cells() {
    let grid = Grid::from_ascii(".........\n.........\n.....#...\n.........").unwrap();
    let outside = |c: Cell| (3..6).contains(&c.col);
    let region = mask(&grid, |c| !outside(c));
    let start = Cell::new(0, 0);
    for name in legal_names() {
        for opts in both() {
            let what = format!("{name} {}", opts.connectivity);
            let zones = Zones {
                region: Some(region.clone()),
                ..Zones::default()
            };
            let p = plan_with_zones(&grid, start, name, &opts, &zones).unwrap();
            check_plan(&what, &grid, &zones, start, &opts, &p);
            assert!(
                p.path.cells.iter().any(|&c| outside(c)),
                "{what}: the transit between the parts crosses the outside columns"
            );
            let cover = p.cover_flags(&grid);
            assert_eq!(cover.iter().filter(|&&f| f).count(), 24, "{what}");
            let (_, transit) = p.cover_and_transit_lengths(&grid);
            // the steps into columns 3, 4 and 5 at least (the step into column 6 covers)
            assert!(transit >= 3.0 - 1e-9, "{what}: transit {transit}");
            assert!(p.unreachable.is_empty(), "{what}: {:?}", p.unreachable);

            let inside = Zones {
                stay_inside: true,
                ..zones
            };
            let p = plan_with_zones(&grid, start, name, &opts, &inside).unwrap();
            check_plan(
                &format!("{what} stay-inside"),
                &grid,
                &inside,
                start,
                &opts,
                &p,
            );
            assert!(
                p.path.cells.iter().all(|&c| c.col < 3),
                "{what}: {:?}",
                p.path.cells
            );
            let far: Vec<Cell> = grid.free_cells().filter(|c| c.col >= 6).collect();
            assert_eq!(far.len(), 12);
            assert_eq!(p.unreachable, far, "{what}: the far part is unreachable");
            let v = validate_with(&grid, &p.path, p.length(), &p.rules());
            assert_eq!((v.reachable, v.covered), (12, 12), "{what}");
            // the stay-inside walk breaks the plain region's rules: it misses the far part
            let v = validate_with(
                &grid,
                &p.path,
                p.length(),
                &Rules {
                    region: Some(&region),
                    ..Rules::default()
                },
            );
            assert_eq!(v.missed_count, 12, "{what}");
        }
    }
}

/// A keep-out column splits the map: the cells behind it are unreachable and reported,
/// the wall is never entered, and an end behind it or on it is refused.
#[test]
fn keepout_wall_splits_the_map() {
    let grid = Grid::from_ascii(".........\n..#......\n.........\n......#..\n.........").unwrap();
    let wall = mask(&grid, |c| c.col == 4);
    let start = Cell::new(2, 0);
    let behind: Vec<Cell> = grid.free_cells().filter(|c| c.col > 4).collect();
    for name in legal_names() {
        for opts in both() {
            let what = format!("{name} {}", opts.connectivity);
            let zones = Zones {
                keepout: Some(wall.clone()),
                ..Zones::default()
            };
            let p = plan_with_zones(&grid, start, name, &opts, &zones).unwrap();
            check_plan(&what, &grid, &zones, start, &opts, &p);
            assert!(p.path.cells.iter().all(|c| c.col < 4), "{what}");
            assert_eq!(p.unreachable, behind, "{what}");
            // 5 rows x 4 columns left of the wall, one of them an obstacle
            assert_eq!(p.cover_flags(&grid).iter().filter(|&&f| f).count(), 19);

            // with a region of rows 1-3 across the wall: its cells behind it
            let zones = Zones {
                region: Some(mask(&grid, |c| (1..4).contains(&c.row))),
                keepout: Some(wall.clone()),
                stay_inside: false,
            };
            let p = plan_with_zones(&grid, start, name, &opts, &zones).unwrap();
            check_plan(&format!("{what} region"), &grid, &zones, start, &opts, &p);
            let behind_region: Vec<Cell> = behind
                .iter()
                .copied()
                .filter(|c| (1..4).contains(&c.row))
                .collect();
            assert_eq!(behind_region.len(), 11);
            assert_eq!(p.unreachable, behind_region, "{what}");

            // ends behind the wall, on it, on an obstacle, off the map
            for (end, want) in [
                (
                    Cell::new(0, 8),
                    PlanError::EndUnreachable {
                        end: Cell::new(0, 8),
                    },
                ),
                (
                    Cell::new(2, 4),
                    PlanError::EndUnreachable {
                        end: Cell::new(2, 4),
                    },
                ),
                (
                    Cell::new(1, 2),
                    PlanError::EndBlocked {
                        end: Cell::new(1, 2),
                    },
                ),
                (
                    Cell::new(5, 0),
                    PlanError::EndOutside {
                        end: Cell::new(5, 0),
                        rows: 5,
                        cols: 9,
                    },
                ),
            ] {
                let o = PlanOptions {
                    end: Some(end),
                    ..opts.clone()
                };
                assert_eq!(
                    plan_with_zones(&grid, start, name, &o, &zones).unwrap_err(),
                    want,
                    "{what} end {end}"
                );
            }
        }
    }
}

/// A fixed end inside the region and outside it: the walk ends there; outside, the last
/// steps are transit; with `stay_inside` an end outside the region is refused; with the
/// return home the end is ignored.
#[test]
fn end_inside_and_outside_the_region() {
    let grid =
        Grid::from_ascii("........\n.##.....\n........\n....##..\n........\n........").unwrap();
    let region = mask(&grid, |c| c.col < 4 && c.row >= 1);
    let start = Cell::new(5, 0);
    for name in legal_names() {
        for opts in both() {
            for effort in [Effort::Fast, Effort::Normal] {
                let what = format!("{name} {} {effort}", opts.connectivity);
                let zones = Zones {
                    region: Some(region.clone()),
                    ..Zones::default()
                };
                for end in [
                    Cell::new(1, 0),
                    Cell::new(4, 3),
                    Cell::new(0, 7),
                    Cell::new(5, 6),
                ] {
                    let o = PlanOptions {
                        end: Some(end),
                        effort,
                        ..opts.clone()
                    };
                    let p = plan_with_zones(&grid, start, name, &o, &zones).unwrap();
                    check_plan(&format!("{what} end {end}"), &grid, &zones, start, &o, &p);
                    assert_eq!(p.path.end(), end, "{what}");
                    let cover = p.cover_flags(&grid);
                    let last_cover = cover.iter().rposition(|&f| f).unwrap();
                    if !region[grid.index(end)] {
                        // the end is not a cell to cover: the walk ends in transit
                        assert!(!cover[cover.len() - 1], "{what} end {end}");
                        assert!(last_cover < cover.len() - 1, "{what} end {end}");
                    }
                    // a walk that stops anywhere else breaks the rule
                    let mut other = p.path.clone();
                    other.cells.pop();
                    if !other.cells.is_empty() && other.cells.last() != Some(&end) {
                        let len = other.cells.windows(2).map(|w| w[0].euclidean(w[1])).sum();
                        let v = validate_with(&grid, &other, len, &p.rules());
                        assert!(v.wrong_end && !v.is_valid(), "{what}: {}", v.summary());
                    }
                    // with return home, the end is ignored: home it goes
                    let home = PlanOptions {
                        return_home: true,
                        ..o.clone()
                    };
                    let p = plan_with_zones(&grid, start, name, &home, &zones).unwrap();
                    check_plan(&format!("{what} home"), &grid, &zones, start, &home, &p);
                    assert_eq!(p.path.end(), start, "{what}");
                }
                // transit inside the region only: an end outside it cannot be reached
                let inside = Zones {
                    stay_inside: true,
                    ..zones.clone()
                };
                let o = PlanOptions {
                    end: Some(Cell::new(0, 7)),
                    effort,
                    ..opts.clone()
                };
                assert_eq!(
                    plan_with_zones(&grid, start, name, &o, &inside).unwrap_err(),
                    PlanError::EndUnreachable {
                        end: Cell::new(0, 7)
                    },
                    "{what}"
                );
                let o = PlanOptions {
                    end: Some(Cell::new(2, 2)),
                    ..o
                };
                let p = plan_with_zones(&grid, start, name, &o, &inside).unwrap();
                check_plan(
                    &format!("{what} stay-inside"),
                    &grid,
                    &inside,
                    start,
                    &o,
                    &p,
                );
                assert_eq!(p.path.end(), Cell::new(2, 2));
            }
        }
    }
}

#[test]
fn bad_starts_and_masks_are_errors() {
    let grid = Grid::from_ascii("....\n.#..\n....").unwrap();
    let keepout = mask(&grid, |c| c.col == 3);
    let region = mask(&grid, |c| c.row == 0);
    let opts = PlanOptions::default();
    for &p in planners() {
        let name = p.name();
        let zones = Zones {
            region: Some(region.clone()),
            keepout: Some(keepout.clone()),
            stay_inside: false,
        };
        let err = plan_with_zones(&grid, Cell::new(2, 3), name, &opts, &zones).unwrap_err();
        if p.legal_steps() {
            assert_eq!(
                err,
                PlanError::StartKeptOut {
                    start: Cell::new(2, 3)
                },
                "{name}"
            );
        } else {
            assert_eq!(
                err,
                PlanError::CannotKeepOut { name: name.into() },
                "{name}"
            );
        }
        let inside = Zones {
            region: Some(region.clone()),
            keepout: None,
            stay_inside: true,
        };
        let want = if p.legal_steps() {
            PlanError::StartOutsideRegion {
                start: Cell::new(2, 0),
            }
        } else {
            PlanError::CannotKeepOut { name: name.into() }
        };
        assert_eq!(
            plan_with_zones(&grid, Cell::new(2, 0), name, &opts, &inside).unwrap_err(),
            want,
            "{name}"
        );
        // outside the region is a fine start when transit may leave it
        let outside = Zones {
            stay_inside: false,
            ..inside.clone()
        };
        assert!(
            plan_with_zones(&grid, Cell::new(2, 0), name, &opts, &outside).is_ok(),
            "{name}"
        );
        assert_eq!(
            plan_with_zones(&grid, Cell::new(1, 1), name, &opts, &outside).unwrap_err(),
            PlanError::StartBlocked {
                start: Cell::new(1, 1)
            },
            "{name}"
        );
        for (what, zones) in [
            (
                "region",
                Zones {
                    region: Some(vec![true; 11]),
                    ..Zones::default()
                },
            ),
            (
                "keep-out",
                Zones {
                    keepout: Some(vec![false; 13]),
                    ..Zones::default()
                },
            ),
        ] {
            let e = plan_with_zones(&grid, Cell::new(0, 0), name, &opts, &zones).unwrap_err();
            assert!(
                matches!(e, PlanError::MaskSize { what: w, cells: 12, .. } if w == what),
                "{name} {what}: {e}"
            );
        }
    }
}

/// A region with no free cell: nothing to cover, the walk is the start alone (or its way
/// to the end), and it is valid.
#[test]
fn a_region_without_free_cells_covers_nothing() {
    let grid = Grid::from_ascii("....\n.##.\n....").unwrap();
    let zones = Zones {
        region: Some(mask(&grid, |c| {
            c == Cell::new(1, 1) || c == Cell::new(1, 2)
        })),
        ..Zones::default()
    };
    for name in legal_names() {
        let opts = PlanOptions::default();
        let p = plan_with_zones(&grid, Cell::new(0, 0), name, &opts, &zones).unwrap();
        check_plan(name, &grid, &zones, Cell::new(0, 0), &opts, &p);
        assert_eq!(p.path.cells, vec![Cell::new(0, 0)], "{name}");
        let o = PlanOptions {
            end: Some(Cell::new(2, 3)),
            ..PlanOptions::default()
        };
        let p = plan_with_zones(&grid, Cell::new(0, 0), name, &o, &zones).unwrap();
        check_plan(name, &grid, &zones, Cell::new(0, 0), &o, &p);
        assert!(p.cover_flags(&grid).iter().all(|&f| !f), "{name}");
    }
}
