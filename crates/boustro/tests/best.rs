//! The `best` planner: complete and legal on every map family, never longer than `paper`
//! or any other legal planner, exact on trees, deterministic; its length targets and
//! fewer turns than `paper` where they are met (mazes, trees, one boxes map). The tables
//! are generated: `cargo xtask compare` (docs/planners.md), `cargo xtask scaling`
//! (docs/performance.md); tuning views: `cargo xtask study`.

use boustro::generate;
use boustro::grid::io::{ReadOptions, read_map};
use boustro::metrics::{Report, validate};
use boustro::{Cell, Effort, Grid, Plan, PlanOptions, default_start, planner};
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

use boustro_testkit::shared_maps;

/// A named map with a start and (if any) its length target over the lower bound.
struct Case {
    name: String,
    grid: Grid,
    start: Cell,
}

fn case(name: String, grid: Grid) -> Case {
    let start = generate::start_in_largest_component(&grid).expect("a free cell");
    Case { name, grid, start }
}

fn real_maps() -> Vec<Case> {
    let mut v = Vec::new();
    for h in ["h1", "h2", "h3"] {
        let g = read_map(
            &repo().join(format!("maps/{h}.map")),
            ReadOptions::default(),
        )
        .unwrap();
        let start = default_start(&g).unwrap();
        v.push(Case {
            name: h.to_string(),
            grid: g,
            start,
        });
    }
    // H3 from the top-left corner, as the paper's Figure 3 starts it
    let g = read_map(&repo().join("maps/h3.map"), ReadOptions::default()).unwrap();
    let start = g
        .free_cells()
        .min_by_key(|&c| (c.dist2(Cell::new(0, 0)), c.row, c.col))
        .unwrap();
    v.push(Case {
        name: "h3 top-left".to_string(),
        grid: g,
        start,
    });
    v.extend(robot_maps());
    if let Some(dir) = shared_maps() {
        for f in [
            "mapf/empty-32-32.map",
            "mapf/random-32-32-10.map",
            "mapf/maze-32-32-2.map",
            "mapf/room-32-32-4.map",
            "movingai/den312d.map",
        ] {
            let g = read_map(&dir.join(f), ReadOptions::default()).unwrap();
            let start = default_start(&g).unwrap();
            v.push(Case {
                name: f.rsplit('/').next().unwrap_or(f).to_string(),
                grid: g,
                start,
            });
        }
    }
    v
}

/// The ROS and PNG maps of the shared folder at robot-sized cells (tool size, inflation
/// in metres), from the lower-left cell of the largest free area.
fn robot_maps() -> Vec<Case> {
    use boustro::robot::reduce::{ReduceOptions, inflate_cells_for, reduce, tool_cells_for};
    use boustro::robot::{LoadOptions, load, start_in_largest_area};
    let Some(dir) = shared_maps() else {
        return Vec::new();
    };
    let mut v = Vec::new();
    for (f, tool, inflate) in [
        ("ros/turtlebot3/map.yaml", 0.3, 0.0),
        ("ros/depot/depot.yaml", 0.3, 0.0),
        ("coverage/grid.yaml", 0.25, 0.05),
    ] {
        let map = load(&dir.join(f), &LoadOptions::default()).unwrap();
        let meta = map.meta.unwrap();
        let opts = ReduceOptions {
            tool_cells: tool_cells_for(tool, meta.resolution_m).unwrap(),
            inflate_cells: inflate_cells_for(inflate, meta.resolution_m).unwrap(),
            ..ReduceOptions::default()
        };
        let r = reduce(&map.grid, Some(&meta), &opts).unwrap();
        let start = start_in_largest_area(&r.grid).unwrap();
        v.push(Case {
            name: format!("{} at {tool} m", f.rsplit('/').next().unwrap_or(f)),
            grid: r.grid,
            start,
        });
    }
    v
}

fn run(name: &str, c: &Case, opts: &PlanOptions) -> (Plan, Report, Duration) {
    let p = planner(name).unwrap();
    let t = Instant::now();
    let plan = p.plan(&c.grid, c.start, opts).unwrap();
    let dt = t.elapsed();
    let v = validate(&c.grid, &plan.path, plan.length());
    assert!(v.is_valid(), "{} {name}: {}", c.name, v.summary());
    let r = Report::new(&c.grid, &plan.path);
    (plan, r, dt)
}

/// The optimum on a tree: `2 (n - 1) - eccentricity(start)`.
fn tree_optimum(c: &Case) -> f64 {
    let d = boustro::astar::bfs_steps(&c.grid, c.start, boustro::Connectivity::Four);
    let reach = d.iter().filter(|&&x| x != u32::MAX).count();
    let ecc = d
        .iter()
        .filter(|&&x| x != u32::MAX)
        .max()
        .copied()
        .unwrap_or(0);
    2.0 * (reach as f64 - 1.0) - ecc as f64
}

fn small_families(seed: u64) -> Vec<Case> {
    vec![
        case(
            format!("random10 s{seed}"),
            generate::random(24, 30, 0.1, seed),
        ),
        case(
            format!("random20 s{seed}"),
            generate::random(24, 30, 0.2, seed),
        ),
        case(
            format!("random30 s{seed}"),
            generate::random(24, 30, 0.3, seed),
        ),
        case(format!("rooms s{seed}"), generate::rooms(25, 31, 5, seed)),
        case(
            format!("boxes s{seed}"),
            generate::boxes(24, 30, 6, 5, seed),
        ),
        case(format!("maze3 s{seed}"), generate::maze(25, 29, 3, seed)),
        case(format!("tree s{seed}"), generate::maze(25, 29, 1, seed)),
    ]
}

#[test]
fn valid_complete_and_never_longer_than_paper_on_every_family() {
    let mut cases = real_maps();
    for seed in 10..14 {
        cases.extend(small_families(seed));
    }
    for conn in [boustro::Connectivity::Eight, boustro::Connectivity::Four] {
        let opts = PlanOptions {
            connectivity: conn,
            ..PlanOptions::default()
        };
        for c in &cases {
            // run() asserts the validator's verdict
            let (_, rb, _) = run("best", c, &opts);
            let (_, rp, _) = run("paper", c, &opts);
            assert_eq!(rb.coverage_pct, 100.0, "{}", c.name);
            assert!(
                rb.total_path <= rp.total_path + 1e-9,
                "{} {conn:?}: best {} > paper {}",
                c.name,
                rb.total_path,
                rp.total_path
            );
        }
    }
}

/// The Held-Karp bound is a certified lower bound: no planner's legal complete walk is
/// shorter, on any family; and it is never below LB.
#[test]
fn no_walk_beats_the_held_karp_bound() {
    let opts = PlanOptions::default();
    let mut checked = 0;
    for c in small_families(20) {
        // the other planners whose walk is legal and complete (the baselines' walks may
        // jump): best is no longer than any of them
        let mut others = f64::INFINITY;
        for p in boustro::planners::planners()
            .iter()
            .filter(|p| p.name() != "best")
        {
            let plan = p.plan(&c.grid, c.start, &opts).unwrap();
            let v = validate(&c.grid, &plan.path, plan.length());
            if v.is_valid() && Report::new(&c.grid, &plan.path).coverage_pct == 100.0 {
                others = others.min(plan.length());
            }
        }
        let (best, _, _) = run("best", &c, &opts);
        assert!(
            best.length() <= others + 1e-9,
            "{}: best {} > another planner's {others}",
            c.name,
            best.length()
        );
        let shortest = best.length();
        let hk =
            boustro::metrics::held_karp_bound(&c.grid, c.start, opts.connectivity, shortest, 400)
                .expect("a small map");
        let reach = boustro::grid::components::reachable(&c.grid, c.start)
            .iter()
            .filter(|&&r| r)
            .count();
        assert!(
            hk <= shortest + 1e-6,
            "{}: HK {hk} > walk {shortest}",
            c.name
        );
        assert!(
            hk >= (reach - 1) as f64 - 1e-6,
            "{}: HK {hk} below LB {}",
            c.name,
            reach - 1
        );
        checked += 1;
    }
    assert_eq!(checked, 7);
}

#[test]
fn exact_on_trees() {
    for seed in 0..4 {
        let c = case(format!("tree s{seed}"), generate::maze(41, 61, 1, seed));
        let (_, r, _) = run("best", &c, &PlanOptions::default());
        assert!((r.total_path - tree_optimum(&c)).abs() < 1e-9, "{}", c.name);
        // the cut-cell bound is that optimum on trees
        let forced =
            boustro::metrics::revisit_lower_bound(&c.grid, c.start, boustro::Connectivity::Eight);
        assert_eq!(
            r.lower_bound + forced as f64,
            tree_optimum(&c),
            "{}",
            c.name
        );
    }
}

#[test]
fn return_home_ends_at_the_start() {
    let c = case("boxes".into(), generate::boxes(20, 20, 5, 4, 3));
    let opts = PlanOptions {
        return_home: true,
        ..PlanOptions::default()
    };
    let (plan, _, _) = run("best", &c, &opts);
    assert_eq!(plan.path.cells.last(), Some(&c.start));
    // the search sees the way back: on H2 the closed walk is shorter than the open walk
    // plus the shortest way home, and with the full search it comes within 1 % of the
    // closed lower bound, one step per reachable cell
    let h2 = read_map(&repo().join("maps/h2.map"), ReadOptions::default()).unwrap();
    let c = case("h2".into(), h2);
    let (open, _, _) = run("best", &c, &PlanOptions::default());
    let end = *open.path.cells.last().unwrap();
    let way_home = boustro::astar::AStar::new(&c.grid, opts.connectivity)
        .route(end, c.start)
        .unwrap()
        .unwrap()
        .length
        .to_f64();
    let (plan, r, _) = run("best", &c, &opts);
    assert_eq!(plan.path.cells.last(), Some(&c.start));
    assert_eq!(r.lower_bound, r.reachable_cells as f64);
    assert!(
        r.total_path < open.length() + way_home - 0.5,
        "{} against {} + {way_home}",
        r.total_path,
        open.length()
    );
    let thorough = PlanOptions {
        effort: Effort::Thorough,
        ..opts.clone()
    };
    let (_, r, _) = run("best", &c, &thorough);
    assert!(
        r.length_over_lower_bound <= 1.01,
        "{} / {}",
        r.total_path,
        r.lower_bound
    );
}

#[test]
fn deterministic() {
    for c in small_families(3) {
        let opts = PlanOptions::default();
        let (a, _, _) = run("best", &c, &opts);
        let (b, _, _) = run("best", &c, &opts);
        assert_eq!(a.path, b.path, "{}", c.name);
    }
}

/// `max_seconds`: no limit at all, a limit already reached (the search stops at once:
/// a valid walk, never longer than `paper`'s, said to be cut short) and one far away
/// (the same walk as without a limit); a negative one is an error.
#[test]
fn a_time_limit_cuts_the_search_short_and_says_so() {
    for c in small_families(2)
        .into_iter()
        .filter(|c| !c.name.starts_with("tree"))
    {
        let (full, _, _) = run("best", &c, &PlanOptions::default());
        assert!(!full.timings.time_limit_reached);
        let limit = |s| PlanOptions {
            max_seconds: Some(s),
            ..PlanOptions::default()
        };
        let (far, _, _) = run("best", &c, &limit(3600.0));
        assert_eq!(far.path, full.path, "{}", c.name);
        assert!(!far.timings.time_limit_reached);
        let (cut, r, _) = run("best", &c, &limit(0.0));
        assert!(cut.timings.time_limit_reached, "{}", c.name);
        assert_eq!(r.coverage_pct, 100.0, "{}", c.name);
        let (_, paper, _) = run("paper", &c, &PlanOptions::default());
        assert!(cut.length() <= paper.total_path + 1e-9, "{}", c.name);
        assert_eq!(cut.options.max_seconds, Some(0.0));
    }
    let c = &small_families(1)[0];
    let err = planner("best")
        .unwrap()
        .plan(
            &c.grid,
            c.start,
            &PlanOptions {
                max_seconds: Some(-1.0),
                ..PlanOptions::default()
            },
        )
        .unwrap_err();
    assert!(
        matches!(err, boustro::PlanError::BadTimeLimit { .. }),
        "{err}"
    );
}

#[test]
fn turn_weight_trades_length_for_turns() {
    for c in small_families(5) {
        // every weight above 0 chooses among the same walks, so a larger one never
        // picks more turns; and among them are the walks of weight 0 (the 5 % rule),
        // so none costs more than that one under the weight
        let (_, r0, _) = run("best", &c, &PlanOptions::default());
        let mut last: Option<(f64, usize)> = None;
        for w in [0.25, 1.0, 4.0, 16.0] {
            let opts = PlanOptions {
                turn_weight: w,
                ..PlanOptions::default()
            };
            let (_, r, _) = run("best", &c, &opts);
            if let Some((_, turns)) = last {
                assert!(r.turns <= turns, "{} w={w}: {} > {turns}", c.name, r.turns);
            }
            let cost = |len: f64, turns: usize| len + w * turns as f64;
            assert!(
                cost(r.total_path, r.turns) <= cost(r0.total_path, r0.turns) + 1e-9,
                "{} w={w}: {} / {} costs more than weight 0's {} / {}",
                c.name,
                r.total_path,
                r.turns,
                r0.total_path,
                r0.turns
            );
            last = Some((r.total_path, r.turns));
        }
    }
}

/// The targets where they are met today (see the table for the rest): 3-wide
/// mazes at most 1.05 x the lower bound, boxes seed 3 at most 1.03, and fewer turns than
/// `paper` on those maps and on trees.
#[test]
fn targets_met_on_mazes_and_fewer_turns() {
    let opts = PlanOptions::default();
    for s in 1..=3 {
        let c = case(format!("maze3 s{s}"), generate::maze(49, 49, 3, s));
        let (_, rb, _) = run("best", &c, &opts);
        let (_, rp, _) = run("paper", &c, &opts);
        assert!(
            rb.length_over_lower_bound <= 1.05,
            "{}: {}",
            c.name,
            rb.length_over_lower_bound
        );
        assert!(
            rb.turns < rp.turns,
            "{}: {} >= {}",
            c.name,
            rb.turns,
            rp.turns
        );
        let t = case(format!("tree s{s}"), generate::maze(49, 49, 1, s));
        let (_, rb, _) = run("best", &t, &opts);
        let (_, rp, _) = run("paper", &t, &opts);
        assert!(rb.turns < rp.turns, "{}", t.name);
    }
    let c = case("boxes s3".into(), generate::boxes(50, 50, 14, 7, 3));
    let (_, rb, _) = run("best", &c, &opts);
    assert!(
        rb.length_over_lower_bound <= 1.03,
        "{}",
        rb.length_over_lower_bound
    );
}

/// The indoor target where it is met at the map's own cells: the turtlebot3
/// map, 4-connected from the robot-map start (as `cargo xtask scaling` plans it), at
/// most 1.03 x the lower bound with fewer turns than `paper`'s (the few-turn walk the
/// 5 % rule returns, polished).
#[test]
fn turtlebot3_own_cells_within_the_indoor_target() {
    let Some(dir) = shared_maps() else {
        return;
    };
    let prepared = boustro::robot::prepare(
        &dir.join("ros/turtlebot3/map.yaml"),
        &boustro::robot::PrepareOptions::default(),
    )
    .unwrap();
    let grid = prepared.grid().clone();
    let start = boustro::robot::start_in_largest_area(&grid).unwrap();
    let c = Case {
        name: "turtlebot3 own cells".into(),
        grid,
        start,
    };
    let opts = PlanOptions {
        connectivity: boustro::Connectivity::Four,
        ..PlanOptions::default()
    };
    let (_, rb, _) = run("best", &c, &opts);
    let (_, rp, _) = run("paper", &c, &opts);
    assert!(
        rb.length_over_lower_bound <= 1.03 && rb.turns < rp.turns,
        "{}: {} x LB, {} turns against paper's {}",
        c.name,
        rb.length_over_lower_bound,
        rb.turns,
        rp.turns
    );
}

/// The 5 % rule on the robot maps and a seed of every family: the walk returned is the
/// shortest found (`--turn-weight` 0.000001 returns that), or at most 5 % longer with
/// fewer turns than `paper`'s; on the depot at 0.3 m, where the shortest walk has about
/// five times `paper`'s turns, a few-turn order (a row sweep's) gives one.
#[test]
fn longer_than_the_shortest_only_for_fewer_turns_than_paper() {
    let shortest_opts = PlanOptions {
        turn_weight: 1e-6,
        ..PlanOptions::default()
    };
    for c in robot_maps().into_iter().chain(small_families(2)) {
        let (_, r, _) = run("best", &c, &PlanOptions::default());
        let (_, s, _) = run("best", &c, &shortest_opts);
        let (_, p, _) = run("paper", &c, &PlanOptions::default());
        assert!(
            r.total_path <= 1.05 * s.total_path + 1e-9,
            "{}: {} > 1.05 x {}",
            c.name,
            r.total_path,
            s.total_path
        );
        if r.total_path > s.total_path + 1e-9 {
            assert!(r.turns < p.turns, "{}: {} >= {}", c.name, r.turns, p.turns);
        }
        if c.name == "depot.yaml at 0.3 m" {
            assert!(
                r.turns < p.turns && s.turns > 2 * p.turns,
                "{}: best {} / shortest {} / paper {} turns",
                c.name,
                r.turns,
                s.turns,
                p.turns
            );
        }
    }
}
