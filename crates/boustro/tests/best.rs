//! The `best` planner: complete and legal on every map family, never longer than `paper`,
//! exact on trees, deterministic; its length targets and fewer turns than `paper` where
//! they are met (mazes, trees, one boxes map); the `table` prints the rest.
//!
//! `cargo test -p boustro --release --test best -- --ignored --nocapture table` prints the
//! comparison table (`BEST_ONLY=NAME` for some maps, `BEST_EFFORT=fast|normal|thorough`,
//! `BEST_DEBUG=1` also prints every candidate walk's length / LB and turns).
// the study views print their tables
#![allow(clippy::print_stdout)]

use boustro::generate;
use boustro::grid::io::{ReadOptions, read_map};
use boustro::metrics::{Report, validate};
use boustro::{Cell, Effort, Grid, Plan, PlanOptions, default_start, planner};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shared_maps() -> Option<PathBuf> {
    let dir = boustro::grid::io::shared_maps_dir(&repo());
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("SKIPPED: shared maps not found at {}", dir.display());
        None
    }
}

/// A named map with a start and (if any) its length target over the lower bound.
struct Case {
    name: String,
    grid: Grid,
    start: Cell,
    target: Target,
}

#[derive(Clone, Copy, Debug)]
enum Target {
    /// length / lower bound at most this.
    Ratio(f64),
    /// within this fraction of the optimum `2 (n - 1) - eccentricity(start)` on a tree.
    Tree(f64),
    /// no length target.
    None,
}

fn case(name: String, grid: Grid, target: Target) -> Case {
    let start = generate::start_in_largest_component(&grid).expect("a free cell");
    Case {
        name,
        grid,
        start,
        target,
    }
}

fn generated(seeds: &[u64]) -> Vec<Case> {
    let mut v = Vec::new();
    for &s in seeds {
        for (pct, t) in [(10, 1.06), (20, 1.12), (30, 1.25)] {
            v.push(case(
                format!("random{pct} s{s}"),
                generate::random(50, 50, pct as f64 / 100.0, s),
                Target::Ratio(t),
            ));
        }
        v.push(case(
            format!("rooms s{s}"),
            generate::rooms(49, 49, 5, s),
            Target::Ratio(1.04),
        ));
        v.push(case(
            format!("boxes s{s}"),
            generate::boxes(50, 50, 14, 7, s),
            Target::Ratio(1.03),
        ));
        v.push(case(
            format!("maze3 s{s}"),
            generate::maze(49, 49, 3, s),
            Target::Ratio(1.05),
        ));
        v.push(case(
            format!("tree s{s}"),
            generate::maze(49, 49, 1, s),
            Target::Tree(0.02),
        ));
    }
    v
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
            target: Target::None,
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
        target: Target::None,
    });
    v.extend(robot_maps());
    if let Some(dir) = shared_maps() {
        for (f, t) in [
            ("mapf/empty-32-32.map", Target::None),
            ("mapf/random-32-32-10.map", Target::Ratio(1.06)),
            ("mapf/maze-32-32-2.map", Target::None),
            ("mapf/room-32-32-4.map", Target::Ratio(1.04)),
            ("movingai/den312d.map", Target::Ratio(1.04)),
        ] {
            let g = read_map(&dir.join(f), ReadOptions::default()).unwrap();
            let start = default_start(&g).unwrap();
            v.push(Case {
                name: f.rsplit('/').next().unwrap_or(f).to_string(),
                grid: g,
                start,
                target: t,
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
            target: Target::Ratio(1.04),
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

fn meets(c: &Case, r: &Report) -> Option<(f64, f64)> {
    match c.target {
        Target::Ratio(t) => Some((r.length_over_lower_bound, t)),
        Target::Tree(f) => Some((r.total_path / tree_optimum(c), 1.0 + f)),
        Target::None => None,
    }
}

fn small_families(seed: u64) -> Vec<Case> {
    vec![
        case(
            format!("random10 s{seed}"),
            generate::random(24, 30, 0.1, seed),
            Target::None,
        ),
        case(
            format!("random20 s{seed}"),
            generate::random(24, 30, 0.2, seed),
            Target::None,
        ),
        case(
            format!("random30 s{seed}"),
            generate::random(24, 30, 0.3, seed),
            Target::None,
        ),
        case(
            format!("rooms s{seed}"),
            generate::rooms(25, 31, 5, seed),
            Target::None,
        ),
        case(
            format!("boxes s{seed}"),
            generate::boxes(24, 30, 6, 5, seed),
            Target::None,
        ),
        case(
            format!("maze3 s{seed}"),
            generate::maze(25, 29, 3, seed),
            Target::None,
        ),
        case(
            format!("tree s{seed}"),
            generate::maze(25, 29, 1, seed),
            Target::Tree(0.0),
        ),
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
        let mut shortest = f64::INFINITY;
        // every planner whose walk is legal and complete (the baselines' walks may jump)
        for p in boustro::planners::planners() {
            let plan = p.plan(&c.grid, c.start, &opts).unwrap();
            let v = validate(&c.grid, &plan.path, plan.length());
            if v.is_valid() && Report::new(&c.grid, &plan.path).coverage_pct == 100.0 {
                shortest = shortest.min(plan.length());
            }
        }
        let (best, _, _) = run("best", &c, &opts);
        assert!(shortest <= best.length() + 1e-9);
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
        let c = case(
            format!("tree s{seed}"),
            generate::maze(41, 61, 1, seed),
            Target::None,
        );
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
    let c = case(
        "boxes".into(),
        generate::boxes(20, 20, 5, 4, 3),
        Target::None,
    );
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
    let c = case("h2".into(), h2, Target::None);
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

#[test]
fn turn_weight_trades_length_for_turns() {
    for c in small_families(5) {
        let mut last: Option<(f64, usize)> = None;
        for w in [0.0, 1.0, 4.0, 16.0] {
            let opts = PlanOptions {
                turn_weight: w,
                ..PlanOptions::default()
            };
            let (_, r, _) = run("best", &c, &opts);
            if let Some((_, turns)) = last
                && w > 1.0
            {
                assert!(r.turns <= turns, "{} w={w}: {} > {turns}", c.name, r.turns);
            }
            last = Some((r.total_path, r.turns));
        }
    }
}

#[test]
#[ignore = "prints the comparison table; run with --release --ignored --nocapture"]
fn table() {
    let mut cases = real_maps();
    // BEST_SEEDS=4,5,6 for maps that took no part in tuning
    let seeds: Vec<u64> = std::env::var("BEST_SEEDS").map_or(vec![1, 2, 3], |v| {
        v.split(',').map(|x| x.parse().unwrap()).collect()
    });
    cases.extend(generated(&seeds));
    let effort = std::env::var("BEST_EFFORT").map_or(Effort::Normal, |e| e.parse().unwrap());
    let opts = PlanOptions {
        effort,
        ..PlanOptions::default()
    };
    println!(
        "| map | cells | paper len/LB | paper turns | paper ms | best cov % | best len/LB | best turns | best ms | target | LB'/LB | best len/LB' |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut missed = Vec::new();
    let only = std::env::var("BEST_ONLY").unwrap_or_default();
    let debug = std::env::var_os("BEST_DEBUG").is_some();
    let hk = std::env::var_os("BEST_HK").is_some();
    for c in cases.iter().filter(|c| c.name.contains(only.as_str())) {
        if debug {
            // every candidate the choice is made from (the paper's last)
            let scores = boustro::planners::Best
                .candidate_scores(&c.grid, c.start, &opts)
                .unwrap();
            let lb = boustro::grid::components::reachable(&c.grid, c.start)
                .iter()
                .filter(|&&r| r)
                .count() as f64
                - 1.0;
            for (len, turns) in scores {
                eprintln!("  candidate len/LB {:.4} turns {turns}", len / lb);
            }
        }
        let (_, rp, tp) = run("paper", c, &opts);
        let (_, rb, tb) = run("best", c, &opts);
        let target = match meets(c, &rb) {
            Some((got, want)) => {
                let ok = got <= want + 1e-9;
                if !ok {
                    missed.push(format!("{} {got:.4} > {want}", c.name));
                }
                format!("{got:.4} <= {want} {}", if ok { "ok" } else { "MISSED" })
            }
            None => "-".to_string(),
        };
        let forced = boustro::metrics::revisit_lower_bound(&c.grid, c.start, opts.connectivity);
        let tight = rb.lower_bound + forced as f64;
        if hk {
            // the Held-Karp bound (slow: a dense distance table)
            let t = Instant::now();
            let b = boustro::metrics::held_karp_bound(
                &c.grid,
                c.start,
                opts.connectivity,
                rb.total_path,
                std::env::var("BEST_HK").unwrap().parse().unwrap_or(3000),
            );
            eprintln!(
                "  {} HK/LB {} best/HK {} ({:.1} s)",
                c.name,
                b.map_or("-".into(), |b| format!("{:.4}", b / rb.lower_bound)),
                b.map_or("-".into(), |b| format!("{:.4}", rb.total_path / b)),
                t.elapsed().as_secs_f64()
            );
        }
        println!(
            "| {} | {} | {:.4} | {} | {:.3} | {:.1} | {:.4} | {} | {:.3} | {} | {:.4} | {:.4} |",
            c.name,
            rb.reachable_cells,
            rp.length_over_lower_bound,
            rp.turns,
            tp.as_secs_f64() * 1e3,
            rb.coverage_pct,
            rb.length_over_lower_bound,
            rb.turns,
            tb.as_secs_f64() * 1e3,
            target,
            tight / rb.lower_bound,
            rb.total_path / tight
        );
    }
    println!("missed: {missed:?}");
}

#[test]
#[ignore = "debug view: BEST_MAP=rooms|random20|...|FILE.map prints visit counts"]
fn view() {
    let which = std::env::var("BEST_MAP").unwrap_or_else(|_| "rooms".into());
    let seed: u64 = std::env::var("BEST_SEED").map_or(1, |s| s.parse().unwrap());
    let g = match which.as_str() {
        "rooms" => generate::rooms(25, 25, 5, 1),
        "rooms49" => generate::rooms(49, 49, 5, seed),
        "random20" => generate::random(30, 30, 0.2, 1),
        "random30" => generate::random(30, 30, 0.3, 1),
        "h3" => read_map(&repo().join("maps/h3.map"), ReadOptions::default()).unwrap(),
        f if f.ends_with(".map") => read_map(Path::new(f), ReadOptions::default()).unwrap(),
        _ => generate::boxes(30, 30, 8, 6, 1),
    };
    let c = case(which, g, Target::None);
    let (plan, r, _) = run("best", &c, &PlanOptions::default());
    let mut count = vec![0u32; c.grid.len()];
    for &x in &plan.path.cells {
        count[c.grid.index(x)] += 1;
    }
    let mut first = vec![usize::MAX; c.grid.len()];
    for (k, &x) in plan.path.cells.iter().enumerate() {
        let i = c.grid.index(x);
        if first[i] == usize::MAX {
            first[i] = k;
        }
    }
    for row in 0..c.grid.rows() {
        let mut line = String::new();
        for col in 0..c.grid.cols() {
            let i = c.grid.index(Cell::new(row, col));
            line.push(if !c.grid.is_free_index(i) {
                '#'
            } else if count[i] == 1 {
                '.'
            } else {
                char::from_digit(count[i].min(9), 10).unwrap()
            });
        }
        println!("{line}");
    }
    println!(
        "len/LB {:.4} turns {} start {}",
        r.length_over_lower_bound, r.turns, c.start
    );
}

#[test]
#[ignore = "timing at scale; run with --release --ignored --nocapture"]
fn scale() {
    // BEST_SCALE=2000 and BEST_EFFORT=fast run one size, one effort
    let sizes: Vec<u32> = std::env::var("BEST_SCALE").map_or(vec![50, 500, 2000], |v| {
        v.split(',').map(|x| x.parse().unwrap()).collect()
    });
    let efforts: Vec<Effort> = std::env::var("BEST_EFFORT")
        .map_or(vec![Effort::Fast, Effort::Normal], |e| {
            vec![e.parse().unwrap()]
        });
    for n in sizes {
        let g = generate::random(n, n, 0.2, 1);
        let c = case(format!("random20 {n}"), g, Target::None);
        for &effort in &efforts {
            let opts = PlanOptions {
                effort,
                ..PlanOptions::default()
            };
            let t = Instant::now();
            let plan = planner("best")
                .unwrap()
                .plan(&c.grid, c.start, &opts)
                .unwrap();
            let dt = t.elapsed();
            let r = Report::new(&c.grid, &plan.path);
            println!(
                "{} {effort}: {:.1} ms, len/LB {:.4}, turns {}",
                c.name,
                dt.as_secs_f64() * 1e3,
                r.length_over_lower_bound,
                r.turns
            );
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
        let c = case(
            format!("maze3 s{s}"),
            generate::maze(49, 49, 3, s),
            Target::None,
        );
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
        let t = case(
            format!("tree s{s}"),
            generate::maze(49, 49, 1, s),
            Target::None,
        );
        let (_, rb, _) = run("best", &t, &opts);
        let (_, rp, _) = run("paper", &t, &opts);
        assert!(rb.turns < rp.turns, "{}", t.name);
    }
    let c = case(
        "boxes s3".into(),
        generate::boxes(50, 50, 14, 7, 3),
        Target::None,
    );
    let (_, rb, _) = run("best", &c, &opts);
    assert!(
        rb.length_over_lower_bound <= 1.03,
        "{}",
        rb.length_over_lower_bound
    );
}

#[test]
#[ignore = "prints the turn-weight curve; run with --release --ignored --nocapture"]
fn curve() {
    let mut cases: Vec<Case> = generated(&[2])
        .into_iter()
        .filter(|c| !c.name.starts_with("tree"))
        .collect();
    let h3 = read_map(&repo().join("maps/h3.map"), ReadOptions::default()).unwrap();
    cases.insert(0, case("h3".into(), h3, Target::None));
    println!("| map | W = 0 | W = 0.25 | W = 0.5 | W = 1 | W = 2 | W = 4 |");
    println!("|---|---|---|---|---|---|---|");
    for c in &cases {
        let mut row = format!("| {} |", c.name);
        for w in [0.0, 0.25, 0.5, 1.0, 2.0, 4.0] {
            let opts = PlanOptions {
                turn_weight: w,
                ..PlanOptions::default()
            };
            let (_, r, _) = run("best", c, &opts);
            row.push_str(&format!(
                " {:.3} / {} |",
                r.length_over_lower_bound, r.turns
            ));
        }
        println!("{row}");
    }
}
