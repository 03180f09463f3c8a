//! Teams of robots (`boustro::team`): every team walk validator-clean on random maps,
//! the same plan on every run and thread count, one robot's plan the single-robot plan,
//! keep-out and return home honoured, starts in several parts of the map, the makespan
//! never below its bound, balanced areas where growth alone walls a robot in, and the
//! errors. The shared maps (`BOUSTRO_SHARED_MAPS`) are used when present.

use boustro::metrics::{RobotWalk, TeamRules, validate_team};
use boustro::team::{
    NO_ROBOT, TeamError, TeamOptions, TeamPlan, plan_team, split_areas, spread_starts,
};
use boustro::{Cell, Connectivity, Effort, Grid, PlanError, PlanOptions, generate};
use boustro_testkit::shared;
use proptest::prelude::*;

fn check(grid: &Grid, team: &TeamPlan) {
    let v = team.validate(grid);
    assert!(v.is_valid(), "{}", v.summary());
    assert!(
        team.makespan() + 1e-9 >= team.bound.value,
        "makespan {} below the bound {:?}",
        team.makespan(),
        team.bound
    );
    // every free cell is in one area or listed unreachable
    let unreachable: std::collections::BTreeSet<Cell> = team.unreachable.iter().copied().collect();
    for i in 0..grid.len() {
        let c = grid.cell(i);
        if grid.is_free_index(i) && team.options.keepout.as_ref().is_none_or(|k| !k[i]) {
            assert_eq!(
                team.split.area_of[i] == NO_ROBOT,
                unreachable.contains(&c),
                "cell {c}"
            );
        }
    }
    for (r, p) in team.robots.iter().enumerate() {
        assert!(team.split.is_connected(grid, r), "robot {r}'s area");
        assert_eq!(team.split.area_of[grid.index(team.seeds[r])], r as u32);
        assert_eq!(p.path.start, team.starts()[r]);
    }
}

fn fast() -> TeamOptions {
    TeamOptions {
        plan: PlanOptions {
            effort: Effort::Fast,
            ..PlanOptions::default()
        },
        max_rounds: Some(2),
        ..TeamOptions::default()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn teams_of_one_to_six_are_validator_clean(
        rows in 6u32..22,
        cols in 6u32..22,
        density in 0.0f64..0.3,
        seed in any::<u64>(),
        k in 1usize..7,
    ) {
        let grid = generate::random(rows, cols, density, seed);
        let Ok(starts) = spread_starts(&grid, k, Connectivity::Eight) else {
            // fewer free cells than robots
            return Ok(());
        };
        let team = plan_team(&grid, &starts, &fast()).unwrap();
        check(&grid, &team);
        prop_assert_eq!(team.robots.len(), starts.len());
    }
}

#[test]
fn the_default_effort_is_clean_on_every_family() {
    let maps = [
        generate::random(40, 40, 0.2, 3),
        generate::rooms(41, 41, 9, 3),
        generate::boxes(40, 40, 12, 8, 3),
        generate::maze(41, 41, 3, 3),
        generate::maze(31, 31, 1, 3),
    ];
    for grid in &maps {
        for k in [2, 5] {
            let starts = spread_starts(grid, k, Connectivity::Eight).unwrap();
            let team = plan_team(grid, &starts, &TeamOptions::default()).unwrap();
            check(grid, &team);
        }
    }
}

#[test]
fn the_same_plan_on_every_run_and_thread_count() {
    let grid = generate::random(48, 48, 0.2, 7);
    let starts = spread_starts(&grid, 5, Connectivity::Eight).unwrap();
    let walks = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let team = pool
            .install(|| plan_team(&grid, &starts, &TeamOptions::default()))
            .unwrap();
        (
            team.split.area_of.clone(),
            team.robots
                .iter()
                .map(|p| p.path.cells.clone())
                .collect::<Vec<_>>(),
        )
    };
    let one = walks(1);
    assert_eq!(one, walks(2));
    assert_eq!(one, walks(3));
    assert_eq!(
        spread_starts(&grid, 5, Connectivity::Eight).unwrap(),
        starts
    );
}

/// `max_seconds` bounds the whole team plan: a limit reached at once still gives a
/// clean team plan, said to be cut short, each robot's options recording the limit as
/// given; a limit far away gives the plan without one; a negative one is an error.
#[test]
fn a_time_limit_cuts_the_team_plan_short_and_says_so() {
    let grid = generate::random(40, 40, 0.2, 3);
    let starts = spread_starts(&grid, 3, Connectivity::Eight).unwrap();
    let with = |max_seconds| TeamOptions {
        plan: PlanOptions {
            max_seconds,
            ..PlanOptions::default()
        },
        ..TeamOptions::default()
    };
    let walks = |t: &TeamPlan| {
        t.robots
            .iter()
            .map(|p| p.path.cells.clone())
            .collect::<Vec<_>>()
    };
    let full = plan_team(&grid, &starts, &with(None)).unwrap();
    assert!(!full.timings.time_limit_reached);
    let far = plan_team(&grid, &starts, &with(Some(3600.0))).unwrap();
    assert_eq!(walks(&far), walks(&full));
    assert!(!far.timings.time_limit_reached);
    let cut = plan_team(&grid, &starts, &with(Some(0.0))).unwrap();
    check(&grid, &cut);
    assert!(cut.timings.time_limit_reached);
    assert_eq!(cut.rounds, 1, "no round after the first");
    assert!(
        cut.robots
            .iter()
            .all(|p| p.options.max_seconds == Some(0.0))
    );
    assert!(matches!(
        plan_team(&grid, &starts, &with(Some(-1.0))),
        Err(TeamError::Options(PlanError::BadTimeLimit { .. }))
    ));
}

#[test]
fn one_robot_plans_as_the_single_robot_planner() {
    for grid in [
        generate::random(30, 30, 0.2, 1),
        generate::rooms(33, 33, 7, 2),
    ] {
        let start = generate::start_in_largest_component(&grid).unwrap();
        let single = boustro::plan_default(&grid, start, &PlanOptions::default()).unwrap();
        let team = plan_team(&grid, &[start], &TeamOptions::default()).unwrap();
        check(&grid, &team);
        assert_eq!(team.robots[0].path.cells, single.path.cells);
        assert_eq!(team.makespan(), single.length());
        assert_eq!(team.robots[0].unreachable, single.unreachable);
    }
}

#[test]
fn more_robots_shorten_the_makespan() {
    let grid = generate::random(40, 40, 0.1, 5);
    let mut last = f64::INFINITY;
    for k in [1, 2, 4, 8] {
        let starts = spread_starts(&grid, k, Connectivity::Eight).unwrap();
        let team = plan_team(&grid, &starts, &TeamOptions::default()).unwrap();
        check(&grid, &team);
        assert!(
            team.makespan() < 0.7 * last,
            "K = {k}: {} after {last}",
            team.makespan()
        );
        // within 15 % of the bound on an open map
        assert!(
            team.makespan() <= 1.15 * team.bound.value,
            "K = {k}: {} over {:?}",
            team.makespan(),
            team.bound
        );
        last = team.makespan();
    }
}

#[test]
fn a_robot_walled_in_by_its_neighbours_gets_its_share() {
    // growth alone leaves the corner robot a few rooms behind one door (found on this
    // map with 8 robots): the split must balance it
    let grid = generate::rooms(128, 128, 12, 1);
    let starts = spread_starts(&grid, 8, Connectivity::Eight).unwrap();
    let split = split_areas(&grid, &starts).unwrap();
    let (lo, hi) = (
        *split.sizes.iter().min().unwrap(),
        *split.sizes.iter().max().unwrap(),
    );
    assert!(hi as f64 <= 1.05 * lo as f64, "{:?}", split.sizes);
    for r in 0..8 {
        assert!(split.is_connected(&grid, r));
    }
}

#[test]
fn keep_out_and_return_home_are_honoured() {
    let grid = generate::random(30, 30, 0.15, 9);
    // keep out a band of columns 10..13
    let keepout: Vec<bool> = (0..grid.len())
        .map(|i| (10..13).contains(&grid.cell(i).col))
        .collect();
    let passable = boustro::Zones {
        keepout: Some(keepout.clone()),
        ..Default::default()
    }
    .passable(&grid);
    let starts = spread_starts(&passable, 3, Connectivity::Eight).unwrap();
    let opts = TeamOptions {
        keepout: Some(keepout.clone()),
        plan: PlanOptions {
            return_home: true,
            ..PlanOptions::default()
        },
        ..TeamOptions::default()
    };
    let team = plan_team(&grid, &starts, &opts).unwrap();
    check(&grid, &team);
    for p in &team.robots {
        assert!(p.path.cells.iter().all(|c| !keepout[grid.index(*c)]));
        assert_eq!(p.path.cells.last(), Some(&p.path.start));
    }
    // the band cuts the map: the cells right of it are no start's (the starts are in the
    // largest part, left or right)
    assert!(!team.unreachable.is_empty());
    // the bound for closed walks: twice the farthest distance at least
    assert!(team.bound.distance_term > 0.0);
    // and the validator sees a robot that does not come home
    let mut open = team.clone();
    open.robots[0].path.cells.pop();
    let masks: Vec<Vec<bool>> = (0..3).map(|i| open.area(i)).collect();
    let walks: Vec<RobotWalk<'_>> = open
        .robots
        .iter()
        .zip(&masks)
        .map(|(p, m)| RobotWalk {
            path: &p.path,
            reported_length: p.path.length().to_f64(),
            area: m,
        })
        .collect();
    let v = validate_team(
        &grid,
        &walks,
        &TeamRules {
            keepout: Some(&keepout),
            return_home: true,
        },
    );
    assert!(!v.is_valid() && v.robots[0].wrong_end, "{}", v.summary());
}

#[test]
fn robots_leaving_one_depot_share_the_map() {
    // eight robots side by side in one room of a rooms map: grown from the starts, the
    // first through the door would take nearly everything
    let grid = generate::rooms(65, 65, 15, 4);
    let first = generate::start_in_largest_component(&grid).unwrap();
    let starts: Vec<Cell> = (0..8)
        .map(|c| Cell::new(first.row, first.col + c))
        .collect();
    assert!(starts.iter().all(|&c| grid.is_free(c)));
    let team = plan_team(&grid, &starts, &TeamOptions::default()).unwrap();
    check(&grid, &team);
    assert_ne!(team.seeds, starts, "spread seeds for bunched starts");
    let lengths: Vec<f64> = team.robots.iter().map(|p| p.length()).collect();
    let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(team.makespan() <= 1.3 * shortest, "{lengths:?}");
    assert!(
        team.makespan() <= 1.35 * team.bound.value,
        "{} / {:?}",
        team.makespan(),
        team.bound
    );
}

#[test]
fn robots_in_different_parts_cover_their_parts() {
    // three parts: left (two robots), middle (one), right (none)
    let grid = Grid::from_ascii(
        "......#....#...\n\
         ......#....#...\n\
         ......#....#...",
    )
    .unwrap();
    let starts = [Cell::new(0, 0), Cell::new(2, 5), Cell::new(1, 8)];
    let team = plan_team(&grid, &starts, &TeamOptions::default()).unwrap();
    check(&grid, &team);
    assert_eq!(team.split.sizes, vec![9, 9, 12]);
    assert_eq!(team.unreachable.len(), 9);
    assert!(team.unreachable.iter().all(|c| c.col >= 12));
    // the middle robot has its part to itself: planned as a single robot's plan
    assert!(team.robots[2].zones.region.is_none());
}

#[test]
fn errors_say_what_is_wrong() {
    let grid = Grid::from_ascii("....\n.#..\n....").unwrap();
    let o = TeamOptions::default();
    assert_eq!(plan_team(&grid, &[], &o), Err(TeamError::NoRobots));
    let dup = plan_team(
        &grid,
        &[Cell::new(0, 0), Cell::new(2, 3), Cell::new(0, 0)],
        &o,
    );
    assert_eq!(
        dup,
        Err(TeamError::DuplicateStart {
            start: Cell::new(0, 0),
            first: 0,
            second: 2
        })
    );
    let blocked = plan_team(&grid, &[Cell::new(0, 0), Cell::new(1, 1)], &o).unwrap_err();
    assert_eq!(
        blocked,
        TeamError::Start {
            robot: 1,
            source: PlanError::StartBlocked {
                start: Cell::new(1, 1)
            }
        }
    );
    assert_eq!(
        blocked.to_string(),
        "robot 1: start 1,1 is an obstacle (expected a free cell)"
    );
    let outside = plan_team(&grid, &[Cell::new(9, 9)], &o).unwrap_err();
    assert!(
        outside.to_string().contains("outside the 3 x 4 map"),
        "{outside}"
    );
    let kept = TeamOptions {
        keepout: Some((0..grid.len()).map(|i| i == 0).collect()),
        ..TeamOptions::default()
    };
    assert!(matches!(
        plan_team(&grid, &[Cell::new(0, 0)], &kept),
        Err(TeamError::Start {
            robot: 0,
            source: PlanError::StartKeptOut { .. }
        })
    ));
    let short = TeamOptions {
        keepout: Some(vec![false; 3]),
        ..TeamOptions::default()
    };
    assert!(matches!(
        plan_team(&grid, &[Cell::new(0, 0)], &short),
        Err(TeamError::Options(PlanError::MaskSize { .. }))
    ));
    let end = TeamOptions {
        plan: PlanOptions {
            end: Some(Cell::new(2, 3)),
            ..PlanOptions::default()
        },
        ..TeamOptions::default()
    };
    let e = plan_team(&grid, &[Cell::new(0, 0)], &end).unwrap_err();
    assert!(e.to_string().contains("fixed end") && e.to_string().contains("expected"));
    let unknown = TeamOptions {
        planner: "nope".into(),
        ..TeamOptions::default()
    };
    assert!(matches!(
        plan_team(&grid, &[Cell::new(0, 0)], &unknown),
        Err(TeamError::Options(PlanError::UnknownPlanner { .. }))
    ));
    assert_eq!(
        spread_starts(&grid, 12, Connectivity::Eight),
        Err(TeamError::TooManyRobots {
            robots: 12,
            cells: 11
        })
    );
    assert_eq!(
        spread_starts(&grid, 0, Connectivity::Eight),
        Err(TeamError::NoRobots)
    );
    let empty = Grid::from_ascii("##\n##").unwrap();
    assert_eq!(
        spread_starts(&empty, 1, Connectivity::Eight),
        Err(TeamError::Options(PlanError::NoFreeCell))
    );
}

#[test]
fn spread_starts_are_far_apart() {
    let grid = generate::random(40, 40, 0.0, 1);
    let s = spread_starts(&grid, 4, Connectivity::Eight).unwrap();
    // the four corners of an open square
    let mut sorted = s.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        vec![
            Cell::new(0, 0),
            Cell::new(0, 39),
            Cell::new(39, 0),
            Cell::new(39, 39)
        ]
    );
}

#[test]
fn shared_robot_maps_are_planned_clean() {
    let Some(path) = shared("ros/turtlebot3/map.yaml") else {
        return;
    };
    let map = boustro::robot::load(&path, &Default::default()).unwrap();
    let meta = map.meta.unwrap();
    let opts = boustro::robot::reduce::ReduceOptions {
        tool_cells: boustro::robot::reduce::tool_cells_for(0.2, meta.resolution_m).unwrap(),
        ..Default::default()
    };
    let grid = boustro::robot::reduce::reduce(&map.grid, Some(&meta), &opts)
        .unwrap()
        .grid;
    for k in [2, 4] {
        let starts = spread_starts(&grid, k, Connectivity::Eight).unwrap();
        let team = plan_team(&grid, &starts, &TeamOptions::default()).unwrap();
        check(&grid, &team);
        assert!(team.makespan() <= 1.15 * team.bound.value);
    }
}
