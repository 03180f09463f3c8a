//! Our planners (`paper`, `best`, and `best` at `Effort::Fast`) against the grid coverage
//! planners of the crate `rust_robotics_planning` 0.1.0 (a dev-dependency), on the paper
//! maps H1-H3, the shared benchmark maps, indoor robot maps reduced to robot-sized cells
//! and a seeded generated family; writes Markdown to `--out FILE` (default stdout). `cargo xtask compare` runs it to write `docs/planners.md`.
//!
//! `cargo run --release -p boustro-benchmarks --example compare -- --out docs/planners.md`
//!
//! Every walk, ours and the peers', is judged by `boustro::metrics::validate` and
//! `Report` on the same map from the same start; peers' jumps, corner cuts and obstacle
//! entries are counted and printed, not repaired. Everything but the time column is
//! deterministic.
// an example: it reports on stdout
#![allow(clippy::print_stdout)]

use boustro::astar::bfs_steps;
use boustro::generate;
use boustro::grid::io::{ReadOptions, read_map};
use boustro::metrics::{
    HELD_KARP_MAX_CELLS, Report, Validation, held_karp_bound, revisit_lower_bound, validate,
};
use boustro::{
    Cell, Connectivity, CoveragePath, Effort, Grid, PlanOptions, default_start, planner,
};
use boustro_benchmarks::shared_maps;
use rust_robotics_planning::coverage_planning::{
    CoverageGrid, boustrophedon_coverage, spiral_coverage,
};
use rust_robotics_planning::spiral_spanning_tree_cpp::{OccupancyGrid, SpiralSpanningTreePlanner};
use rust_robotics_planning::wavefront_cpp::{WavefrontCppConfig, WavefrontGrid, wavefront_cpp};
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Seeds of the generated family. Seed 1 was used while tuning `best`; it is left out.
const SEEDS: [u64; 2] = [2, 3];
/// Timed runs per planner and map (the median is reported) ...
const RUNS: usize = 5;
/// ... unless the first run takes longer than this: then that one run is reported.
const SLOW: Duration = Duration::from_millis(100);

/// The planners compared, in table order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Who {
    /// One of ours, by registry name, with the default options.
    Ours(&'static str),
    /// `best` at `Effort::Fast` (`--effort fast`).
    BestFast,
    /// `wavefront_cpp::wavefront_cpp`.
    Wavefront,
    /// `spiral_spanning_tree_cpp::SpiralSpanningTreePlanner`.
    SpiralStc,
    /// `coverage_planning::boustrophedon_coverage`.
    RrpBoustrophedon,
    /// `coverage_planning::spiral_coverage`.
    RrpSpiral,
}

const WHO: [Who; 7] = [
    Who::Ours("paper"),
    Who::Ours("best"),
    Who::BestFast,
    Who::Wavefront,
    Who::SpiralStc,
    Who::RrpBoustrophedon,
    Who::RrpSpiral,
];

impl Who {
    fn name(self) -> &'static str {
        match self {
            Who::Ours(n) => n,
            Who::BestFast => "best-fast",
            Who::Wavefront => "wavefront",
            Who::SpiralStc => "spiral-STC",
            Who::RrpBoustrophedon => "rrp-boustrophedon",
            Who::RrpSpiral => "rrp-spiral",
        }
    }

    fn is_peer(self) -> bool {
        !matches!(self, Who::Ours(_) | Who::BestFast)
    }

    /// For ours: the registry name and the options.
    fn ours(self) -> Option<(&'static str, PlanOptions)> {
        match self {
            Who::Ours(n) => Some((n, PlanOptions::default())),
            Who::BestFast => Some((
                "best",
                PlanOptions {
                    effort: Effort::Fast,
                    ..PlanOptions::default()
                },
            )),
            _ => None,
        }
    }
}

/// A map to plan, with its family and start.
struct Case {
    family: &'static str,
    name: String,
    grid: Grid,
    start: Cell,
    start_rule: &'static str,
    /// How the map was made, for the Maps section (robot maps only).
    how: Option<String>,
}

/// What one planner did on one map.
enum Outcome {
    Ran {
        report: Box<Report>,
        validation: Validation,
        time: Duration,
        note: String,
    },
    /// The peer cannot be run on this map (the reason).
    NotApplicable(String),
    /// The planner returned an error.
    Failed(String),
    /// The planner panicked (the message).
    Panicked(String),
}

type Run<'a> = Box<dyn Fn() -> Result<Vec<Cell>, String> + 'a>;

/// Convert the map for `who` (outside the timed part) and return the timed call and a
/// note on what was assumed for this map.
fn prepare<'a>(who: Who, grid: &'a Grid, start: Cell) -> Result<(Run<'a>, String), String> {
    let rows = grid.rows() as usize;
    let cols = grid.cols() as usize;
    match who {
        Who::Ours(_) | Who::BestFast => {
            let (name, opts) = who.ours().ok_or("not one of ours")?;
            let p = planner(name).ok_or_else(|| format!("no planner {name}"))?;
            let run: Run<'a> = Box::new(move || {
                p.plan(grid, start, &opts)
                    .map(|plan| plan.path.cells)
                    .map_err(|e| e.to_string())
            });
            Ok((run, String::new()))
        }
        Who::Wavefront => {
            // (row, col), row-major, true = obstacle: the same layout as ours.
            let blocked: Vec<bool> = (0..grid.len()).map(|i| !grid.is_free_index(i)).collect();
            let wg = WavefrontGrid::from_vec(rows, cols, blocked);
            // It needs a goal different from the start (start == goal returns at once):
            // the reachable cell farthest from the start in 4-connected steps, so the
            // start is the crest of the goal's distance transform, as the method intends.
            let d = bfs_steps(grid, start, Connectivity::Four);
            let goal = (0..grid.len())
                .filter(|&i| d[i] != u32::MAX)
                .max_by_key(|&i| (d[i], std::cmp::Reverse(i)))
                .map(|i| grid.cell(i))
                .unwrap_or(start);
            let run: Run<'a> = Box::new(move || {
                Ok(wavefront_cpp(
                    &wg,
                    (start.row as usize, start.col as usize),
                    (goal.row as usize, goal.col as usize),
                    &WavefrontCppConfig::default(),
                )
                .into_iter()
                .map(|(r, c)| Cell::new(r as u32, c as u32))
                .collect())
            });
            Ok((run, format!("goal {goal}")))
        }
        Who::SpiralStc => {
            // width and height must be even: pad with blocked cells at the bottom and the
            // right, which keeps every coordinate and adds no free cell.
            let (h, w) = (rows.div_ceil(2) * 2, cols.div_ceil(2) * 2);
            let mut data = vec![false; h * w];
            for c in grid.free_cells() {
                data[c.row as usize * w + c.col as usize] = true;
            }
            let block_free = |i: usize, j: usize| {
                data[2 * i * w + 2 * j]
                    && data[2 * i * w + 2 * j + 1]
                    && data[(2 * i + 1) * w + 2 * j]
                    && data[(2 * i + 1) * w + 2 * j + 1]
            };
            // It plans on 2x2 blocks whose four cells are free, from a block given by the
            // caller (it does not check it), and covers only the blocks joined to that one
            // through free blocks. In the peer's favour we give it the largest such set
            // that the start reaches (ties to the one nearest the start), and in it the
            // block nearest the start (ties row-major).
            let (mh, mw) = (h / 2, w / 2);
            let reach = bfs_steps(grid, start, Connectivity::Four);
            let mut label = vec![usize::MAX; mh * mw];
            let mut sets: Vec<(usize, u64, usize, usize)> = Vec::new(); // (size, dist2, i, j)
            for i0 in 0..mh {
                for j0 in 0..mw {
                    let top_left = Cell::new(2 * i0 as u32, 2 * j0 as u32);
                    if label[i0 * mw + j0] != usize::MAX
                        || !block_free(i0, j0)
                        || reach[grid.index(top_left)] == u32::MAX
                    {
                        continue;
                    }
                    let id = sets.len();
                    let mut nearest = (u64::MAX, i0, j0);
                    let mut size = 0;
                    let mut stack = vec![(i0, j0)];
                    label[i0 * mw + j0] = id;
                    while let Some((i, j)) = stack.pop() {
                        size += 1;
                        let d = [(0, 0), (0, 1), (1, 0), (1, 1)]
                            .iter()
                            .map(|&(a, b)| {
                                start.dist2(Cell::new((2 * i + a) as u32, (2 * j + b) as u32))
                            })
                            .min()
                            .unwrap_or(u64::MAX);
                        if (d, i, j) < nearest {
                            nearest = (d, i, j);
                        }
                        let mut next = Vec::with_capacity(4);
                        if i > 0 {
                            next.push((i - 1, j));
                        }
                        if i + 1 < mh {
                            next.push((i + 1, j));
                        }
                        if j > 0 {
                            next.push((i, j - 1));
                        }
                        if j + 1 < mw {
                            next.push((i, j + 1));
                        }
                        for (a, b) in next {
                            if label[a * mw + b] == usize::MAX && block_free(a, b) {
                                label[a * mw + b] = id;
                                stack.push((a, b));
                            }
                        }
                    }
                    sets.push((size, nearest.0, nearest.1, nearest.2));
                }
            }
            let node = sets
                .iter()
                .min_by_key(|&&(size, d, i, j)| (std::cmp::Reverse(size), d, i, j))
                .map(|&(_, d, i, j)| (d, i, j));
            let (_, i, j) = node.ok_or("no free 2x2 block reachable from the start")?;
            let mut notes = Vec::new();
            if (h, w) != (rows, cols) {
                notes.push(format!("padded to {h}x{w}"));
            }
            if (i, j) != (start.row as usize / 2, start.col as usize / 2) {
                notes.push(format!("start block {},{}", 2 * i, 2 * j));
            }
            let stc = SpiralSpanningTreePlanner::new(OccupancyGrid::new(w, h, data.clone()));
            let run: Run<'a> = Box::new(move || {
                // its output is a list of (entry, exit) sub-cell pairs, one per move
                // between blocks; we walk them in order, dropping repeated cells
                let result = stc.plan((i as i32, j as i32));
                let mut cells: Vec<Cell> = Vec::new();
                for seg in &result.path {
                    for p in seg {
                        let c = Cell::new(p[0] as u32, p[1] as u32);
                        if cells.last() != Some(&c) {
                            cells.push(c);
                        }
                    }
                }
                Ok(cells)
            });
            Ok((run, notes.join(", ")))
        }
        Who::RrpBoustrophedon | Who::RrpSpiral => {
            // Cell { x, y } with x the column and y the row, index y * width + x.
            let mut cg = CoverageGrid::new(cols as i32, rows as i32);
            for i in 0..grid.len() {
                if !grid.is_free_index(i) {
                    let c = grid.cell(i);
                    cg.set_blocked(c.col as i32, c.row as i32, true);
                }
            }
            let spiral = who == Who::RrpSpiral;
            let run: Run<'a> = Box::new(move || {
                let cells = if spiral {
                    spiral_coverage(&cg, start.col as i32, start.row as i32)
                } else {
                    boustrophedon_coverage(&cg)
                };
                Ok(cells
                    .into_iter()
                    .map(|c| Cell::new(c.y as u32, c.x as u32))
                    .collect())
            });
            Ok((run, String::new()))
        }
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let msg = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_string());
    let one_line = msg.replace(['\n', '|'], " ");
    if one_line.chars().count() > 90 {
        format!("{}...", one_line.chars().take(90).collect::<String>())
    } else {
        one_line
    }
}

/// Plan, time and judge one planner on one map.
fn measure(who: Who, case: &Case) -> Outcome {
    let (run, note) = match prepare(who, &case.grid, case.start) {
        Ok(x) => x,
        Err(why) => return Outcome::NotApplicable(why),
    };
    // peers may panic: catch it, and keep the default hook from printing a backtrace
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let t = Instant::now();
    let first = catch_unwind(AssertUnwindSafe(&run));
    let mut times = vec![t.elapsed()];
    if first.as_ref().is_ok_and(|r| r.is_ok()) && times[0] <= SLOW {
        for _ in 1..RUNS {
            let t = Instant::now();
            let _ = std::hint::black_box(catch_unwind(AssertUnwindSafe(&run)));
            times.push(t.elapsed());
        }
    }
    std::panic::set_hook(hook);
    let cells = match first {
        Err(payload) => return Outcome::Panicked(panic_message(payload.as_ref())),
        Ok(Err(e)) => return Outcome::Failed(e),
        Ok(Ok(cells)) => cells,
    };
    times.sort();
    let path = CoveragePath {
        start: case.start,
        connectivity: Connectivity::Eight,
        cells,
        legs: Vec::new(),
    };
    // the length a walk claims is the length of its moves; the validator checks the moves
    let walked: f64 = path.cells.windows(2).map(|w| w[0].euclidean(w[1])).sum();
    let validation = validate(&case.grid, &path, walked);
    let mut note = note;
    if validation.wrong_start {
        let begins = path
            .cells
            .first()
            .map_or("an empty walk".to_string(), |c| format!("begins at {c}"));
        note = join(&note, &begins);
    }
    Outcome::Ran {
        report: Box::new(Report::new(&case.grid, &path)),
        validation,
        time: times[times.len() / 2],
        note,
    }
}

fn fmt_time(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 1e-3 {
        format!("{:.1} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

fn load(path: &Path) -> Result<Grid, String> {
    read_map(path, ReadOptions::default()).map_err(|e| e.to_string())
}

/// The maps, in document order, and notes on what was skipped.
fn cases(root: &Path) -> Result<(Vec<Case>, Vec<String>), String> {
    let mut v = Vec::new();
    let mut skipped = Vec::new();
    for h in ["h1", "h2", "h3"] {
        let grid = load(&root.join(format!("maps/{h}.map")))?;
        let (start, start_rule) = if h == "h3" {
            // the paper's Figure 3 starts H3 in the top-left corner
            let s = grid
                .free_cells()
                .min_by_key(|&c| (c.dist2(Cell::new(0, 0)), c.row, c.col));
            (s, "free cell nearest the top-left corner")
        } else {
            (
                default_start(&grid),
                "`boustro::default_start` (lower left)",
            )
        };
        v.push(Case {
            family: "paper maps H1-H3",
            name: h.to_uppercase(),
            start: start.ok_or("no free cell")?,
            grid,
            start_rule,
            how: None,
        });
    }
    match shared_maps() {
        Some(dir) => {
            for (family, f) in [
                ("shared 32x32 maps", "mapf/empty-32-32.map"),
                ("shared 32x32 maps", "mapf/random-32-32-10.map"),
                ("shared 32x32 maps", "mapf/maze-32-32-2.map"),
                ("shared 32x32 maps", "mapf/room-32-32-4.map"),
                ("den312d", "movingai/den312d.map"),
            ] {
                let grid = load(&dir.join(f))?;
                v.push(Case {
                    family,
                    name: f.rsplit('/').next().unwrap_or(f).trim_end_matches(".map").to_string(),
                    start: default_start(&grid).ok_or("no free cell")?,
                    grid,
                    start_rule: "`boustro::default_start` (lower left)",
                    how: None,
                });
            }
            match robot_maps(&dir) {
                Ok(robot) => v.extend(robot),
                Err(why) => skipped.push(format!(
                    "The indoor robot maps are skipped: {why}."
                )),
            }
        }
        None => skipped.push(
            "The shared maps (`$BOUSTRO_SHARED_MAPS`, default `../shared/maps`) were not found: the 32x32 maps, den312d and the indoor robot maps are skipped.".to_string(),
        ),
    }
    // the same generator parameters as crates/boustro/tests/best.rs
    type Gen = fn(u64) -> Grid;
    let families: [(&str, &str, Gen); 7] = [
        ("random 10 %", "random10", |s| {
            generate::random(50, 50, 0.1, s)
        }),
        ("random 20 %", "random20", |s| {
            generate::random(50, 50, 0.2, s)
        }),
        ("random 30 %", "random30", |s| {
            generate::random(50, 50, 0.3, s)
        }),
        ("rooms with doors", "rooms", |s| {
            generate::rooms(49, 49, 5, s)
        }),
        ("boxes", "boxes", |s| generate::boxes(50, 50, 14, 7, s)),
        ("mazes, 3-wide corridors", "maze3", |s| {
            generate::maze(49, 49, 3, s)
        }),
        ("tree mazes, 1-wide corridors", "tree", |s| {
            generate::maze(49, 49, 1, s)
        }),
    ];
    for (family, short, make) in families {
        for seed in SEEDS {
            let grid = make(seed);
            v.push(Case {
                family,
                name: format!("{short} s{seed}"),
                start: generate::start_in_largest_component(&grid).ok_or("no free cell")?,
                grid,
                start_rule: "`generate::start_in_largest_component`",
                how: None,
            });
        }
    }
    Ok((v, skipped))
}

/// The ROS/PNG maps of the shared folder at robot-sized cells, loaded and reduced as
/// `crates/boustro/tests/best.rs` (`robot_maps`) does; an error if one is missing.
fn robot_maps(dir: &Path) -> Result<Vec<Case>, String> {
    use boustro::robot::reduce::{ReduceOptions, inflate_cells_for, reduce, tool_cells_for};
    use boustro::robot::{LoadOptions, load, start_in_largest_area};
    let mut v = Vec::new();
    for (name, f, tool, inflate) in [
        ("turtlebot3", "ros/turtlebot3/map.yaml", 0.3, 0.0),
        ("depot", "ros/depot/depot.yaml", 0.3, 0.0),
        ("coverage grid", "coverage/grid.yaml", 0.25, 0.05),
    ] {
        let path = dir.join(f);
        if !path.is_file() {
            return Err(format!("`{f}` was not found in the shared maps"));
        }
        let e = |e: boustro::robot::LoadError| format!("`{f}`: {e}");
        let map = load(&path, &LoadOptions::default()).map_err(e)?;
        let meta = map.meta.ok_or(format!("`{f}` has no resolution"))?;
        let opts = ReduceOptions {
            tool_cells: tool_cells_for(tool, meta.resolution_m).map_err(e)?,
            inflate_cells: inflate_cells_for(inflate, meta.resolution_m).map_err(e)?,
            ..ReduceOptions::default()
        };
        let r = reduce(&map.grid, Some(&meta), &opts).map_err(e)?;
        let start = start_in_largest_area(&r.grid).ok_or(format!("`{f}` has no free cell"))?;
        let k = opts.tool_cells;
        let how = format!(
            "`{f}`, {} x {} cells of {} m; tool {tool} m ({k} x {k} fine cells per cell), {}; {} of {} fine free cells lie in no free cell",
            r.fine_rows,
            r.fine_cols,
            meta.resolution_m,
            if opts.inflate_cells == 0 {
                "no inflation".to_string()
            } else {
                format!(
                    "obstacles inflated by {inflate} m ({} fine cell{}, {} free cells blocked)",
                    opts.inflate_cells,
                    if opts.inflate_cells == 1 { "" } else { "s" },
                    r.inflated
                )
            },
            r.uncoverable,
            r.fine_free
        );
        v.push(Case {
            family: "indoor robot maps (ROS/PNG at robot-sized cells)",
            name: format!("{name} at {tool} m"),
            grid: r.grid,
            start,
            start_rule: "lower-left cell of the largest free area (`boustro::robot::start_in_largest_area`)",
            how: Some(how),
        });
    }
    Ok(v)
}

/// `2 (n - 1) - eccentricity(start)`: the optimum on a tree (every edge twice, except
/// those on the way to where the walk ends).
fn tree_optimum(case: &Case) -> f64 {
    let d = bfs_steps(&case.grid, case.start, Connectivity::Four);
    let reach: Vec<u32> = d.into_iter().filter(|&x| x != u32::MAX).collect();
    2.0 * (reach.len() as f64 - 1.0) - reach.iter().copied().max().unwrap_or(0) as f64
}

fn illegal(v: &Validation) -> usize {
    v.jumps.len() + v.corner_cuts.len() + v.obstacle_entries.len()
}

fn cell_text(o: &Outcome) -> String {
    match o {
        Outcome::NotApplicable(why) => format!("n/a: {why}"),
        Outcome::Failed(e) => format!("error: {e}"),
        Outcome::Panicked(m) => format!("panicked: {m}"),
        Outcome::Ran { .. } => String::new(),
    }
}

fn document(cases: &[Case], results: &[Vec<Outcome>], skipped: &[String]) -> String {
    // per map: the reachable cells (from the first walk judged), LB = reachable - 1 and
    // LB' = LB + the revisits cut cells force
    let reachable: Vec<usize> = results
        .iter()
        .map(|r| {
            r.iter()
                .find_map(|o| match o {
                    Outcome::Ran { report, .. } => Some(report.reachable_cells),
                    _ => None,
                })
                .unwrap_or(0)
        })
        .collect();
    let lb: Vec<usize> = reachable.iter().map(|n| n.saturating_sub(1)).collect();
    let lb2: Vec<usize> = cases
        .iter()
        .zip(&lb)
        .map(|(c, &lb)| lb + revisit_lower_bound(&c.grid, c.start, Connectivity::Eight))
        .collect();
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "# Planners compared\n");
    let _ = writeln!(
        w,
        "Generated by `cargo xtask compare` (`benchmarks/examples/compare.rs`); do not edit by hand. Our planners `paper` (the paper's method), `best`, and `best-fast` (`best` at `--effort fast`, `PlanOptions {{ effort: Effort::Fast, .. }}`: greedy cover walks only, no local search: about linear time), against the grid coverage planners of the crate [`rust_robotics_planning`](https://crates.io/crates/rust_robotics_planning) 0.1.0 (a dev-dependency of `boustro-benchmarks`), on the same maps from the same starts. Every walk, ours and the peers', goes through the same independent validator (`boustro::metrics::validate`) and `Report`; the peers' jumps, corner cuts and obstacle entries are counted and shown, not repaired.\n"
    );
    for note in skipped {
        let _ = writeln!(w, "> {note}\n");
    }
    let _ = writeln!(
        w,
        "- **coverage %**: distinct free cells visited, of the free cells reachable from the start (4-connected flood fill of the validator).\n- **length**: the walked length, every move counted by its straight-line length (1, √2, or longer for a jump).\n- **length / LB**: length over the lower bound LB = reachable free cells - 1 (every cell entered once by a unit step). On tree mazes no walk comes near LB; their optimum is given under their table.\n- **LB'**: LB' = LB + the revisits forced by cut cells (articulation points of the legal-step graph, such as one-wide doors): each must be passed again for every dead-end part beyond it, except the part the walk ends in; exact on tree mazes (`boustro::metrics::revisit_lower_bound`). A walk at LB' is provably optimal; length / LB above 1 by LB'/LB is unavoidable.\n- **turns**: changes of heading between consecutive moves.\n- **time**: wall clock of the planning call alone (map conversion excepted), release build, median of {RUNS} runs, or 1 run when the first takes over {} ms; the project machine has 2 shared cores, so times are indicative. Only this column changes between runs.\n- **jumps**: moves to a cell that is not one of the 8 neighbours (standing still included); **corner cuts**: diagonal moves past a blocked orthogonal cell; **obstacle entries**: moves onto a blocked cell or off the map. All walks are judged as 8-connected without corner cutting, the rule our planners follow.\n",
        SLOW.as_millis()
    );
    // ---- summary ----
    let _ = writeln!(w, "## Summary\n");
    let _ = writeln!(
        w,
        "Per map family, `best`'s mean length / LB and mean length / LB', and `best`'s length over each other planner's on the same maps (geometric mean over the family's maps; below 1 means `best` is shorter). In brackets: the other planner's mean length / LB, and for peers their mean coverage and total illegal moves (jumps + corner cuts + obstacle entries) over the family. A peer's shorter walk is only comparable when its coverage is 100 % and it has no illegal move. Maps where a planner panicked, could not be run (n/a) or returned an empty walk are left out of its cell and counted after it. Generated maps use seeds {} and {} only: seed 1 was used while tuning `best` and is left out here.\n",
        SEEDS[0], SEEDS[1]
    );
    let mut families: Vec<&str> = Vec::new();
    for c in cases {
        if !families.contains(&c.family) {
            families.push(c.family);
        }
    }
    let best = WHO
        .iter()
        .position(|&x| x == Who::Ours("best"))
        .unwrap_or(1);
    let _ = write!(
        w,
        "| family | maps | best length / LB | best length / LB' |"
    );
    for who in WHO.iter().filter(|&&x| x != Who::Ours("best")) {
        let _ = write!(w, " best / {} |", who.name());
    }
    let _ = writeln!(w);
    let _ = write!(w, "|---|---:|---:|---:|");
    for _ in 1..WHO.len() {
        let _ = write!(w, "---|");
    }
    let _ = writeln!(w);
    for fam in &families {
        let idx: Vec<usize> = (0..cases.len())
            .filter(|&i| cases[i].family == *fam)
            .collect();
        let ran = |k: usize, i: usize| match &results[i][k] {
            Outcome::Ran {
                report, validation, ..
            } => Some((report, validation)),
            _ => None,
        };
        let best_lb: Vec<f64> = idx
            .iter()
            .filter_map(|&i| ran(best, i).map(|(r, _)| r.length_over_lower_bound))
            .collect();
        // over LB', as `Report` does over LB: 1 when the bound is 0
        let best_lb2: Vec<f64> = idx
            .iter()
            .filter_map(|&i| {
                ran(best, i).map(|(r, _)| {
                    if lb2[i] > 0 {
                        r.total_path / lb2[i] as f64
                    } else {
                        1.0
                    }
                })
            })
            .collect();
        let mean = |v: &[f64]| {
            if v.len() == idx.len() {
                format!("{:.3}", v.iter().sum::<f64>() / v.len() as f64)
            } else {
                "incomplete".to_string()
            }
        };
        let _ = write!(
            w,
            "| {fam} | {} | {} | {} |",
            idx.len(),
            mean(&best_lb),
            mean(&best_lb2)
        );
        for (k, who) in WHO.iter().enumerate() {
            if k == best {
                continue;
            }
            let mut log_sum = 0.0;
            let mut lb_sum = 0.0;
            let mut cov_sum = 0.0;
            let mut bad = 0;
            let mut n = 0usize;
            let mut missing = Vec::new();
            for &i in &idx {
                match (ran(best, i), ran(k, i)) {
                    (Some((b, _)), Some((r, v))) if r.total_path > 0.0 => {
                        log_sum += (b.total_path / r.total_path).ln();
                        lb_sum += r.length_over_lower_bound;
                        cov_sum += r.coverage_pct;
                        bad += illegal(v);
                        n += 1;
                    }
                    _ => missing.push(match &results[i][k] {
                        Outcome::Panicked(_) => "panicked",
                        Outcome::NotApplicable(_) => "n/a",
                        Outcome::Failed(_) => "error",
                        Outcome::Ran { .. } => "empty walk",
                    }),
                }
            }
            let mut cell = if n == 0 {
                "-".to_string()
            } else {
                let nf = n as f64;
                let ratio = (log_sum / nf).exp();
                if who.is_peer() {
                    format!(
                        "{ratio:.3} ({:.3}; {:.1} %; {bad} illegal)",
                        lb_sum / nf,
                        cov_sum / nf
                    )
                } else {
                    format!("{ratio:.3} ({:.3})", lb_sum / nf)
                }
            };
            for m in ["empty walk", "n/a", "error", "panicked"] {
                let count = missing.iter().filter(|&&x| x == m).count();
                if count > 0 {
                    let _ = write!(cell, "; {m} on {count} of {}", idx.len());
                }
            }
            let _ = write!(w, " {cell} |");
        }
        let _ = writeln!(w);
    }
    let _ = writeln!(w);
    // ---- peers ----
    let _ = writeln!(w, "## The peers and how they were run\n");
    let _ = writeln!(
        w,
        "Their source was read in `rust_robotics_planning-0.1.0/src/`; each is called as documented, with the map converted to its conventions, and its output taken as it comes.\n\n\
- **wavefront** (`wavefront_cpp::wavefront_cpp`, Zelinsky's wavefront, default `WavefrontCppConfig`: chessboard distance transform). Grid `(row, col)`, row-major, `true` = obstacle, as ours. It needs a goal besides the start and stops when it steps on the goal; the goal is the reachable cell farthest from the start in 4-connected steps (ties to the first in row-major order), so the start is the crest of the transform, as the method intends. It moves to any of the 8 neighbours without checking corners, and when stuck it continues from the unvisited neighbour of the latest earlier cell of its walk, without walking back there: these moves are the jumps in its rows.\n\
- **spiral-STC** (`spiral_spanning_tree_cpp::SpiralSpanningTreePlanner`, Gabriely's Spiral-STC). `OccupancyGrid::new(width, height, data)` with `data[row * width + col]`, `true` = free, and it asserts even width and height: odd maps are padded with a blocked row and/or column at the bottom and the right (coordinates unchanged, no free cell added; noted \"padded\"). It plans on 2x2 blocks whose four cells are all free, so a free cell in a block with any blocked cell is never covered, and a 1-wide corridor has no block at all. It takes a start block and does not check it, and covers only the free blocks joined to that one through free blocks; in its favour we give it the largest such set of blocks that the start reaches and, in it, the block nearest the start (noted \"start block\" when that is not the start's own block; the way from the start to it is not counted), and report n/a when there is none. Its result lists one (entry, exit) sub-cell pair per move between blocks (a single block gives an empty list); we walk those cells in order, dropping immediate repeats. The step from one pair's exit to the next pair's entry is often the diagonal of a free block, a legal move that skips the block's other two cells: this is why it misses cells even on the empty map. Blocks are aligned to even rows and columns; on the rooms maps, whose rooms start at odd rows and columns and are joined by 1-wide doors, each room is a set of its own (another alignment was not tried). Its backtracking can produce route steps it cannot turn into moves; it then panics, reported as \"panicked\".\n\
- **rrp-boustrophedon** (`coverage_planning::boustrophedon_coverage`). `Cell {{ x, y }}` with x the column and y the row. It takes no start: it lists the free cells column by column, alternating up and down, and begins at the first free cell of the first column (noted \"begins at\"). It steps over obstacles and between components: the jumps.\n\
- **rrp-spiral** (`coverage_planning::spiral_coverage`), same grid, started at our start (`x` = column, `y` = row). It spirals clockwise to unvisited 4-neighbours and, once stuck, appends every unvisited free cell in row-major order (a raster of jumps), including cells the start cannot reach.\n\
\nThe crate's `grid_based_sweep_cpp` plans on polygons in world coordinates, not on an occupancy grid, and is not compared.\n"
    );
    // ---- maps ----
    let _ = writeln!(w, "## Maps\n");
    let robot: Vec<&Case> = cases.iter().filter(|c| c.how.is_some()).collect();
    if !robot.is_empty() {
        let _ = writeln!(
            w,
            "The {} are ROS `map_server` maps (YAML and PGM; the coverage grid is a PNG with a YAML) from the shared maps folder, read by `boustro::robot::load` with its default options (unknown cells are not free) and reduced by `boustro::robot::reduce::reduce` to one cell per tool footprint: obstacles are first inflated by the given distance, and a cell is free only when all its fine cells are free, so a walk over the cells is a walk of the tool that never overlaps an obstacle (the same maps and options as `crates/boustro/tests/best.rs`). Fine free cells in no free cell are too narrow for the tool; coverage in the tables is of the reduced cells.\n",
            robot[0].family
        );
        for c in &robot {
            let _ = writeln!(w, "- {}: {}.", c.name, c.how.as_deref().unwrap_or(""));
        }
        let _ = writeln!(w);
    }
    let _ = writeln!(
        w,
        "| map | family | size | free | reachable | LB | LB' | start | start rule |\n|---|---|---|---:|---:|---:|---:|---|---|"
    );
    for (i, c) in cases.iter().enumerate() {
        let _ = writeln!(
            w,
            "| {} | {} | {} x {} | {} | {} | {} | {} | {} | {} |",
            c.name,
            c.family,
            c.grid.rows(),
            c.grid.cols(),
            c.grid.free_count(),
            reachable[i],
            lb[i],
            lb2[i],
            c.start,
            c.start_rule
        );
    }
    let _ = writeln!(w);
    // ---- tables ----
    for fam in &families {
        let _ = writeln!(w, "## {}\n", capitalise(fam));
        let _ = writeln!(
            w,
            "| map | planner | coverage % | length | length / LB | turns | time | jumps | corner cuts | obstacle entries | notes |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
        );
        let mut trees = Vec::new();
        for (i, c) in cases.iter().enumerate().filter(|(_, c)| c.family == *fam) {
            for (k, who) in WHO.iter().enumerate() {
                match &results[i][k] {
                    Outcome::Ran {
                        report: r,
                        validation: v,
                        time,
                        note,
                        ..
                    } => {
                        let _ = writeln!(
                            w,
                            "| {} | {} | {:.2} | {:.1} | {:.3} | {} | {} | {} | {} | {} | {} |",
                            c.name,
                            who.name(),
                            r.coverage_pct,
                            // + 0.0: an empty walk sums to -0.0
                            r.total_path + 0.0,
                            r.length_over_lower_bound + 0.0,
                            r.turns,
                            fmt_time(*time),
                            v.jumps.len(),
                            v.corner_cuts.len(),
                            v.obstacle_entries.len(),
                            note
                        );
                    }
                    other => {
                        let _ = writeln!(
                            w,
                            "| {} | {} | - | - | - | - | - | - | - | - | {} |",
                            c.name,
                            who.name(),
                            cell_text(other)
                        );
                    }
                }
            }
            if fam.starts_with("tree") {
                trees.push(i);
            }
        }
        let _ = writeln!(w);
        if !trees.is_empty() {
            let _ = writeln!(
                w,
                "On a tree every walk covering all cells walks each edge twice except those on its way to where it ends, so the optimum is 2 (n - 1) - eccentricity(start), with n the reachable cells:\n"
            );
            for &i in &trees {
                let opt = tree_optimum(&cases[i]);
                let mut line = format!("- {}: optimum {opt:.0}", cases[i].name);
                for (k, who) in WHO.iter().enumerate() {
                    if let Outcome::Ran { report, .. } = &results[i][k] {
                        if who.is_peer() {
                            continue;
                        }
                        let _ = write!(
                            line,
                            "; {} walks {:.3} x the optimum",
                            who.name(),
                            report.total_path / opt
                        );
                    }
                }
                let _ = writeln!(w, "{line}");
            }
            let _ = writeln!(w);
        }
    }
    s
}

/// Rounds of subgradient ascent for the Held-Karp bound.
const HK_ROUNDS: usize = 3000;

/// The length target the issue sets for a map (length / LB at most this), if any.
fn target(case: &Case) -> Option<f64> {
    match case.family {
        "den312d" | "indoor robot maps (ROS/PNG at robot-sized cells)" | "rooms with doors" => {
            Some(1.04)
        }
        "shared 32x32 maps" if case.name == "room-32-32-4" => Some(1.04),
        "shared 32x32 maps" if case.name == "random-32-32-10" => Some(1.06),
        "random 10 %" => Some(1.06),
        "random 20 %" => Some(1.12),
        "random 30 %" => Some(1.25),
        "boxes" => Some(1.03),
        "mazes, 3-wide corridors" => Some(1.05),
        _ => None,
    }
}

/// `best`'s outcome on map `i`.
fn best_report(results: &[Vec<Outcome>], i: usize) -> Option<&Report> {
    let k = WHO.iter().position(|&x| x == Who::Ours("best"))?;
    match &results[i][k] {
        Outcome::Ran { report, .. } => Some(report),
        _ => None,
    }
}

/// The length of `best`'s walk at `effort` with turn weight `turn_weight`, `None` if it
/// failed or its walk is not valid (untimed).
fn best_length(c: &Case, effort: Effort, turn_weight: f64) -> Option<f64> {
    let opts = PlanOptions {
        effort,
        turn_weight,
        ..PlanOptions::default()
    };
    let plan = planner("best")?.plan(&c.grid, c.start, &opts).ok()?;
    let walked: f64 = plan
        .path
        .cells
        .windows(2)
        .map(|w| w[0].euclidean(w[1]))
        .sum();
    validate(&c.grid, &plan.path, walked)
        .is_valid()
        .then_some(walked)
}

/// A map's Held-Karp bound, the length of the shortest walk `best` found at the
/// default effort (a turn weight of [`TIE_BREAK_WEIGHT`]; it returns another by the 5 %
/// rule), and the lengths at the thorough effort: the walk it returns (turn weight 0)
/// and the shortest it found.
#[derive(Clone, Copy, Default)]
struct Optimum {
    bound: Option<f64>,
    shortest: Option<f64>,
    thorough: Option<f64>,
    thorough_shortest: Option<f64>,
}

/// A turn weight that only breaks ties in length: with it `best` returns the shortest
/// of its candidates (every effort searches the same candidates for every weight above 0).
const TIE_BREAK_WEIGHT: f64 = 1e-6;

/// The Held-Karp bound of every map but the trees (exact there already) with at most
/// [`HELD_KARP_MAX_CELLS`] reachable cells, `best`'s length setting the step size, and
/// `best`'s length there at the thorough effort; on two threads, after the timed runs.
fn held_karp_bounds(cases: &[Case], results: &[Vec<Outcome>]) -> Vec<Optimum> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let out: Vec<std::sync::Mutex<Optimum>> = cases
        .iter()
        .map(|_| std::sync::Mutex::new(Optimum::default()))
        .collect();
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(c) = cases.get(i) else { break };
                    if c.family.starts_with("tree") {
                        continue;
                    }
                    let Some(r) = best_report(results, i) else {
                        continue;
                    };
                    let bound = held_karp_bound(
                        &c.grid,
                        c.start,
                        Connectivity::Eight,
                        r.total_path,
                        HK_ROUNDS,
                    );
                    let length =
                        |effort, weight| bound.and_then(|_| best_length(c, effort, weight));
                    *out[i].lock().expect("no panic holds it") = Optimum {
                        bound,
                        shortest: length(Effort::Normal, TIE_BREAK_WEIGHT),
                        thorough: length(Effort::Thorough, 0.0),
                        thorough_shortest: length(Effort::Thorough, TIE_BREAK_WEIGHT),
                    };
                }
            });
        }
    });
    out.into_iter()
        .map(|m| m.into_inner().expect("no panic holds it"))
        .collect()
}

/// `chosen / hk (shortest / hk)`, as far as they are known.
fn ratio_and_shortest(chosen: Option<f64>, shortest: Option<f64>, hk: f64) -> String {
    match (chosen, shortest) {
        (Some(t), Some(u)) => format!("{:.3} ({:.3})", t / hk, u / hk),
        (Some(t), None) => format!("{:.3}", t / hk),
        _ => "-".to_string(),
    }
}

/// How far `best` (and `paper`) are from the optimum, by the Held-Karp lower bound, and
/// which length targets no walk can meet.
fn optimum_section(w: &mut String, cases: &[Case], results: &[Vec<Outcome>], bounds: &[Optimum]) {
    let _ = writeln!(
        w,
        "## How far from the optimum
"
    );
    let _ = writeln!(
        w,
        "LB and LB' can be far below the shortest cover walk. The Held-Karp bound HK (`boustro::metrics::held_karp_bound`, {HK_ROUNDS} rounds of subgradient ascent on the 1-tree relaxation of the open travelling-salesman path through the cells under the geodesic metric) is a certified lower bound that sees every kind of waste; no walk is shorter than HK (nor than LB'; the ascent can stop a little below LB'). So `best / HK` bounds how much shorter any walk could be than `best`'s, and a target below max(HK, LB') / LB cannot be met by any planner. `best / HK`: the walk `best` returns at the default effort (by the 5 % rule it may be up to 5 % longer than the shortest it found, for fewer turns than `paper`'s) and, in brackets, the shortest it found (`--turn-weight 0.000001`, untimed); `thorough / HK` the same at `--effort thorough` (`Effort::Thorough`, untimed). Maps of up to {HELD_KARP_MAX_CELLS} reachable cells; tree mazes are left out (LB' is their optimum).\n"
    );
    let _ = writeln!(
        w,
        "| map | cells | LB' / LB | HK / LB | best / LB | best / HK | thorough / HK | paper / HK | target | |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    let paper = WHO.iter().position(|&x| x == Who::Ours("paper"));
    for (i, c) in cases.iter().enumerate() {
        let (Some(hk), Some(b)) = (bounds[i].bound, best_report(results, i)) else {
            continue;
        };
        let lb = b.lower_bound;
        if lb <= 0.0 {
            continue;
        }
        let lb2 = lb + revisit_lower_bound(&c.grid, c.start, Connectivity::Eight) as f64;
        let paper_len = paper.and_then(|k| match &results[i][k] {
            Outcome::Ran { report, .. } => Some(report.total_path),
            _ => None,
        });
        // both are lower bounds; the ascent can stop below LB'
        let floor = hk.max(lb2);
        let verdict = match target(c) {
            Some(t) if floor / lb > t + 1e-9 => {
                format!("{t}: impossible (max(HK, LB') / LB > {t})")
            }
            Some(t) if b.length_over_lower_bound <= t + 1e-9 => format!("{t}: met"),
            Some(t) => format!("{t}: missed"),
            None => "-".to_string(),
        };
        let (t, v) = verdict.split_once(": ").unwrap_or(("-", ""));
        let _ = writeln!(
            w,
            "| {} | {} | {:.3} | {:.3} | {:.3} | {} | {} | {} | {t} | {v} |",
            c.name,
            b.reachable_cells,
            lb2 / lb,
            hk / lb,
            b.length_over_lower_bound,
            ratio_and_shortest(Some(b.total_path), bounds[i].shortest, hk),
            ratio_and_shortest(bounds[i].thorough, bounds[i].thorough_shortest, hk),
            paper_len.map_or("-".to_string(), |p| format!("{:.3}", p / hk)),
        );
    }
    let _ = writeln!(w);
}

/// Turn weights of the curve.
const WEIGHTS: [f64; 6] = [0.0, 0.25, 0.5, 1.0, 2.0, 4.0];

/// One row of the turn-weight curve: a map and, per weight, (length / LB, turns).
struct CurveRow {
    name: String,
    points: Vec<Option<(f64, usize)>>,
}

/// `best` on the first map of each family (tree mazes aside: they have one optimal walk)
/// at every weight of [`WEIGHTS`]; a walk the validator rejects is left out (`None`).
fn turn_curve(cases: &[Case]) -> Vec<CurveRow> {
    let mut seen: Vec<&str> = Vec::new();
    let mut rows = Vec::new();
    let Some(best) = boustro::planner("best") else {
        return rows;
    };
    for c in cases {
        if seen.contains(&c.family) || c.family.starts_with("tree") {
            continue;
        }
        seen.push(c.family);
        let points = WEIGHTS
            .iter()
            .map(|&w| {
                let opts = PlanOptions {
                    turn_weight: w,
                    ..PlanOptions::default()
                };
                let plan = best.plan(&c.grid, c.start, &opts).ok()?;
                let v = validate(&c.grid, &plan.path, plan.length());
                if !v.is_valid() {
                    return None;
                }
                let r = Report::new(&c.grid, &plan.path);
                Some((r.length_over_lower_bound, r.turns))
            })
            .collect();
        rows.push(CurveRow {
            name: c.name.clone(),
            points,
        });
    }
    rows
}

/// The curve as a markdown section.
fn curve_section(w: &mut String, rows: &[CurveRow]) {
    let _ = writeln!(w, "## Trading length for turns (`--turn-weight W`)\n");
    let _ = writeln!(
        w,
        "`best` minimises `length + W x turns` over its candidate walks (W in cell lengths per turn; with W = 0 it takes the shortest walk, or one with fewer turns than `paper`'s if that is at most 5 % longer). The candidates are the same for every W > 0, so among W > 0 a larger W never gives more turns (W = 0 is the 5 % rule, whose low-turn search stops at the first walk with fewer turns than `paper`'s, and can give fewer turns than a small W). First map of each family, length / LB and turns:\n"
    );
    let mut head = String::from("| map |");
    let mut rule = String::from("|---|");
    for wt in WEIGHTS {
        let _ = write!(head, " W = {wt} |");
        rule.push_str("---|");
    }
    let _ = writeln!(w, "{head}\n{rule}");
    for r in rows {
        let mut line = format!("| {} |", r.name);
        for p in &r.points {
            match p {
                Some((ratio, turns)) => {
                    let _ = write!(line, " {ratio:.3} / {turns} |");
                }
                None => line.push_str(" invalid |"),
            }
        }
        let _ = writeln!(w, "{line}");
    }
    let _ = writeln!(w);
}

fn join(a: &str, b: &str) -> String {
    if a.is_empty() {
        b.to_string()
    } else {
        format!("{a}, {b}")
    }
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let out: Option<PathBuf> = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let t = Instant::now();
    let (cases, skipped) = match cases(&root) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("compare: error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut results = Vec::new();
    for c in &cases {
        let t_map = Instant::now();
        results.push(WHO.iter().map(|&who| measure(who, c)).collect::<Vec<_>>());
        eprintln!(
            "{:<24} {:>8.0} ms",
            c.name,
            t_map.elapsed().as_secs_f64() * 1e3
        );
    }
    let curve = turn_curve(&cases);
    let t_hk = Instant::now();
    let bounds = held_karp_bounds(&cases, &results);
    eprintln!("Held-Karp bounds in {:.1} s", t_hk.elapsed().as_secs_f64());
    let mut doc = document(&cases, &results, &skipped);
    // the distance to the optimum and the curve after the summary
    if let Some(at) = doc.find("## The peers and how they were run") {
        let mut section = String::new();
        optimum_section(&mut section, &cases, &results, &bounds);
        curve_section(&mut section, &curve);
        doc.insert_str(at, &section);
    }
    match out {
        Some(path) => {
            // write atomically: a temporary file beside the target, then rename
            let tmp = path.with_extension("md.tmp");
            if let Err(e) = std::fs::write(&tmp, &doc).and_then(|()| std::fs::rename(&tmp, &path)) {
                eprintln!("compare: error: cannot write {}: {e}", path.display());
                return ExitCode::from(2);
            }
            eprintln!(
                "wrote {} ({} maps) in {:.1} s",
                path.display(),
                cases.len(),
                t.elapsed().as_secs_f64()
            );
        }
        None => print!("{doc}"),
    }
    ExitCode::SUCCESS
}
