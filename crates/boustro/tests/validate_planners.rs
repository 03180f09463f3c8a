//! The independent validator over every planner and map: the bundled paper maps, the
//! shared benchmark maps (skipped when absent) and random grids.

use boustro::grid::io::{ReadOptions, read_map};
use boustro::metrics::{Report, validate};
use boustro::{
    Cell, Connectivity, Effort, Grid, PlanOptions, TransitionKind, default_start, planners,
};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

use boustro_testkit::shared_maps;

/// Plan with every planner and check the walk. Safe planners must be valid; planners
/// with straight transitions must cover everything, report their length truthfully, and
/// their only violations must be inside straight transitions, one collision each.
fn check_all(name: &str, grid: &Grid, start: Cell, conn: Connectivity) {
    // `best` at both of its budgets that differ on small maps
    let runs = planners().iter().flat_map(|&p| {
        let efforts: &[Effort] = if p.name() == "best" {
            &[Effort::Normal, Effort::Fast]
        } else {
            &[Effort::Normal]
        };
        efforts.iter().map(move |&e| (p, e))
    });
    for (p, effort) in runs {
        let opts = PlanOptions {
            connectivity: conn,
            effort,
            ..PlanOptions::default()
        };
        let plan = p
            .plan(grid, start, &opts)
            .unwrap_or_else(|e| panic!("{name} {} {effort}: {e}", p.name()));
        let v = validate(grid, &plan.path, plan.length());
        let r = Report::new(grid, &plan.path);
        assert_eq!(v.missed_count, 0, "{name} {}: {}", p.name(), v.summary());
        assert!(
            v.length_matches() && !v.wrong_start,
            "{name} {}: {}",
            p.name(),
            v.summary()
        );
        assert_eq!(r.covered_cells, r.reachable_cells);
        if p.name() == "best" {
            // best sweeps no segments: its walk is cover runs and transitions (legs)
            assert!(plan.order.visits.is_empty());
            let legs = boustro::LegSummary::of(&plan);
            assert_eq!(legs.cover_cells + 1, r.reachable_cells);
        } else {
            assert_eq!(r.cells, plan.order.visits.len());
        }
        let straight = plan
            .transitions()
            .iter()
            .filter(|t| t.kind == TransitionKind::Straight)
            .count();
        if straight == 0 {
            assert!(v.is_valid(), "{name} {}: {}", p.name(), v.summary());
            assert_eq!(r.collisions, 0);
        } else {
            assert!(
                v.jumps.is_empty() && r.collisions <= straight,
                "{name} {}: {}",
                p.name(),
                v.summary()
            );
            // every bad step lies inside a straight transition
            let bad: Vec<usize> = v
                .obstacle_entries
                .iter()
                .chain(&v.corner_cuts)
                .map(|s| s.index)
                .collect();
            for i in bad {
                let leg = plan
                    .path
                    .legs
                    .iter()
                    .find(|l| l.first <= i && i < l.last)
                    .unwrap();
                assert_eq!(
                    leg.kind,
                    boustro::LegKind::Transition {
                        kind: TransitionKind::Straight
                    }
                );
            }
        }
        // deterministic
        let again = p.plan(grid, start, &opts).unwrap();
        assert_eq!(
            again.path,
            plan.path,
            "{name} {} is not deterministic",
            p.name()
        );
    }
}

#[test]
fn paper_maps_every_planner() {
    for m in ["h1", "h2", "h3"] {
        let grid = read_map(
            &repo().join(format!("maps/{m}.map")),
            ReadOptions::default(),
        )
        .unwrap();
        let start = default_start(&grid).unwrap();
        check_all(m, &grid, start, Connectivity::Eight);
        check_all(m, &grid, start, Connectivity::Four);
        check_all(m, &grid, Cell::new(0, 0), Connectivity::Eight);
    }
}

#[test]
fn shared_maps_every_planner() {
    let Some(dir) = shared_maps() else { return };
    for m in [
        "mapf/empty-32-32.map",
        "mapf/random-32-32-10.map",
        "mapf/maze-32-32-2.map",
        "mapf/room-32-32-4.map",
        "movingai/den201d.map",
        "movingai/den312d.map",
        "movingai/arena.map",
    ] {
        let grid = read_map(&dir.join(m), ReadOptions::default()).unwrap();
        let start = default_start(&grid).unwrap();
        check_all(m, &grid, start, Connectivity::Eight);
    }
}

#[test]
fn paper_planner_lists_unreachable_cells() {
    let grid = read_map(
        Path::new(&repo().join("maps/h3.map")),
        ReadOptions::default(),
    )
    .unwrap();
    let plan = boustro::plan(&grid, Cell::new(0, 0), "paper", &PlanOptions::default()).unwrap();
    let r = Report::new(&grid, &plan.path);
    assert_eq!(
        plan.unreachable.len(),
        grid.free_count() - r.reachable_cells
    );
    assert!(!plan.unreachable.is_empty(), "h3 has isolated pockets");
    for c in &plan.unreachable {
        assert!(!plan.path.cells.contains(c));
    }
    // return home ends at the start
    let home = boustro::plan(
        &grid,
        Cell::new(0, 0),
        "paper",
        &PlanOptions {
            return_home: true,
            ..PlanOptions::default()
        },
    )
    .unwrap();
    assert_eq!(home.path.end(), Cell::new(0, 0));
    assert!(validate(&grid, &home.path, home.length()).is_valid());
}

#[test]
fn errors_for_bad_starts() {
    let grid = Grid::from_ascii("..#\n...").unwrap();
    let opts = PlanOptions::default();
    assert!(matches!(
        boustro::plan(&grid, Cell::new(0, 2), "paper", &opts),
        Err(boustro::PlanError::StartBlocked { .. })
    ));
    assert!(matches!(
        boustro::plan(&grid, Cell::new(9, 0), "paper", &opts),
        Err(boustro::PlanError::StartOutside { .. })
    ));
    assert!(matches!(
        boustro::plan(&grid, Cell::new(0, 0), "nope", &opts),
        Err(boustro::PlanError::UnknownPlanner { .. })
    ));
    let empty = Grid::from_ascii("##\n##").unwrap();
    assert_eq!(
        boustro::plan(&empty, Cell::new(0, 0), "paper", &opts).unwrap_err(),
        boustro::PlanError::NoFreeCell
    );
}

/// A start with nowhere to go: every planner returns the start alone, of length +0 (not
/// -0, which prints as "-0.000"), and it is valid.
#[test]
fn a_lone_cell_is_covered_where_it_stands() {
    let grid = Grid::from_ascii("###\n#.#\n###").unwrap();
    let start = Cell::new(1, 1);
    for p in planners() {
        for return_home in [false, true] {
            let opts = PlanOptions {
                return_home,
                ..PlanOptions::default()
            };
            let plan = boustro::plan(&grid, start, p.name(), &opts).unwrap();
            assert_eq!(plan.path.cells, vec![start], "{}", p.name());
            let r = Report::new(&grid, &plan.path);
            for len in [plan.length(), r.total_path] {
                assert!(len == 0.0 && len.is_sign_positive(), "{}: {len}", p.name());
            }
            assert!(validate(&grid, &plan.path, plan.length()).is_valid());
        }
    }
}

use boustro_testkit::random_grid;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_grids_every_planner(rows in 1u32..40, cols in 1u32..40, seed in any::<u64>(), pct in 0u64..60, pick in any::<u32>(), four in any::<bool>()) {
        let g = random_grid(rows, cols, seed, pct);
        let free: Vec<Cell> = g.free_cells().collect();
        prop_assume!(!free.is_empty());
        let start = free[pick as usize % free.len()];
        check_all("random", &g, start, if four { Connectivity::Four } else { Connectivity::Eight });
    }
}
