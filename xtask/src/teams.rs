//! `cargo xtask teams`: several robots on one map, written to `docs/teams.md` with the
//! pictures `docs/figures/teams-rooms-k4.svg` and `.png` (and `teams-depot-k4.png` when
//! the shared maps are present).
//!
//! Random maps with 10, 20 and 30 % obstacles and indoor maps (generated rooms, the
//! shared ROS and coverage maps at a tool size when present) planned by
//! [`boustro::team::plan_team`] for K = 2, 4, 8 and 16 robots from spread starts
//! ([`boustro::team::spread_starts`]): the makespan over its lower bound
//! ([`boustro::metrics::team_lower_bound`]), the total length over `N - K`, the vertex
//! conflicts, the time; every team walk goes through the validator
//! ([`boustro::metrics::validate_team`]) and the study stops at the first that fails.
//! Then 256x256 maps timed for K = 1 to 32 at the default effort, the same plan on one
//! thread and on two, and robots that all start at one depot. Timings depend on the
//! machine, so CI does not run this.

use anyhow::{Context, Result, ensure};
use boustro::output::{team_png, team_svg};
use boustro::team::{TeamOptions, TeamPlan, plan_team, spread_starts};
use boustro::{Cell, Grid, PlanOptions, generate};
use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

/// The target of the issue: makespan at most this times the lower bound.
const TARGET: f64 = 1.15;
/// The target time of 256x256 with 16 robots.
const TARGET_TIME: Duration = Duration::from_secs(5);

/// One planned instance.
struct Row {
    family: &'static str,
    map: String,
    cells: usize,
    robots: usize,
    makespan: f64,
    bound: f64,
    distance_bound: bool,
    total: f64,
    spread: f64,
    conflicts: usize,
    rounds: u32,
    time: Duration,
    /// One robot's `best` walk over the map: its length over `N - 1` (`None`: not
    /// measured).
    single: Option<f64>,
}

impl Row {
    fn ratio(&self) -> f64 {
        if self.bound > 0.0 {
            self.makespan / self.bound
        } else {
            1.0
        }
    }

    fn total_ratio(&self) -> f64 {
        let lb = self.cells.saturating_sub(self.robots) as f64;
        if lb > 0.0 { self.total / lb } else { 1.0 }
    }
}

/// A map of the study.
struct Map {
    family: &'static str,
    name: String,
    grid: Grid,
}

/// The maps of the table, and notes on the shared maps missing.
fn maps(root: &Path) -> Result<(Vec<Map>, Vec<String>)> {
    let mut maps = Vec::new();
    let mut notes = Vec::new();
    for (density, family) in [
        (0.1, "random 10 %"),
        (0.2, "random 20 %"),
        (0.3, "random 30 %"),
    ] {
        for seed in [1, 2] {
            maps.push(Map {
                family,
                name: format!("random {:.0} % 128x128 s{seed}", density * 100.0),
                grid: generate::random(128, 128, density, seed),
            });
        }
    }
    for seed in [1, 2] {
        maps.push(Map {
            family: "indoor",
            name: format!("rooms 128x128 (12x12 rooms) s{seed}"),
            grid: generate::rooms(128, 128, 12, seed),
        });
    }
    for (name, rel, tool) in [
        ("turtlebot3 at 0.2 m", "ros/turtlebot3/map.yaml", 0.2),
        ("depot at 0.3 m", "ros/depot/depot.yaml", 0.3),
        ("coverage grid at 0.25 m", "coverage/grid.yaml", 0.25),
    ] {
        match shared_map(root, rel, tool)? {
            Some(grid) => maps.push(Map {
                family: "indoor",
                name: name.to_string(),
                grid,
            }),
            None => notes.push(format!(
                "The shared map `{rel}` was not found (set `BOUSTRO_SHARED_MAPS`), so its rows are missing."
            )),
        }
    }
    Ok((maps, notes))
}

/// A shared map reduced to a tool size, or `None` when absent.
fn shared_map(root: &Path, rel: &str, tool: f64) -> Result<Option<Grid>> {
    let path = boustro::grid::io::shared_maps_dir(root).join(rel);
    if !path.exists() {
        return Ok(None);
    }
    let map = boustro::robot::load(&path, &boustro::robot::LoadOptions::default())
        .with_context(|| path.display().to_string())?;
    let meta = map.meta.context("a ROS map has a resolution")?;
    let opts = boustro::robot::reduce::ReduceOptions {
        tool_cells: boustro::robot::reduce::tool_cells_for(tool, meta.resolution_m)?,
        ..Default::default()
    };
    Ok(Some(
        boustro::robot::reduce::reduce(&map.grid, Some(&meta), &opts)?.grid,
    ))
}

/// Plan a team from `starts` and check it: the row and the plan.
fn instance(
    family: &'static str,
    name: &str,
    grid: &Grid,
    starts: Option<Vec<Cell>>,
    k: usize,
    opts: &TeamOptions,
) -> Result<(Row, TeamPlan)> {
    let t = Instant::now();
    let starts = match starts {
        Some(s) => s,
        None => spread_starts(grid, k, opts.plan.connectivity)?,
    };
    let team = plan_team(grid, &starts, opts)?;
    let time = t.elapsed();
    let v = team.validate(grid);
    ensure!(v.is_valid(), "{name} with {k} robots: {}", v.summary());
    ensure!(
        v.missed_count == 0 && team.unreachable.len() + v.reachable == reachable_free(grid),
        "{name} with {k} robots: cells lost"
    );
    let shortest = team
        .robots
        .iter()
        .map(|p| p.length())
        .fold(f64::INFINITY, f64::min);
    let row = Row {
        family,
        map: name.to_string(),
        cells: team.bound.cells,
        robots: k,
        makespan: team.makespan(),
        bound: team.bound.value,
        distance_bound: team.bound.distance_term > team.bound.cells_term,
        total: team.total_length(),
        spread: if shortest > 0.0 {
            team.makespan() / shortest
        } else {
            1.0
        },
        conflicts: v.vertex_conflicts,
        rounds: team.rounds,
        time,
        single: None,
    };
    eprintln!(
        "teams: {name}, K = {k}: makespan / bound {:.3}, {:.2} s",
        row.ratio(),
        time.as_secs_f64()
    );
    Ok((row, team))
}

/// Free cells of the map (every one must be in an area or listed unreachable).
fn reachable_free(grid: &Grid) -> usize {
    grid.free_count()
}

/// One robot's `best` walk: its length over `N - 1` on the largest free area.
fn single(grid: &Grid) -> Result<(f64, usize)> {
    let start = generate::start_in_largest_component(grid).context("a free cell")?;
    let p = boustro::plan_default(grid, start, &PlanOptions::default())?;
    let n = boustro::grid::components::reachable(grid, start)
        .iter()
        .filter(|&&r| r)
        .count();
    Ok((p.length() / n.saturating_sub(1).max(1) as f64, n))
}

/// The K free cells nearest the map's lower-left free cell by breadth-first search: a
/// depot where every robot starts.
fn depot(grid: &Grid, k: usize) -> Vec<Cell> {
    let Some(first) = generate::start_in_largest_component(grid) else {
        return Vec::new();
    };
    let mut seen = vec![false; grid.len()];
    seen[grid.index(first)] = true;
    let mut queue = std::collections::VecDeque::from([first]);
    let mut out = Vec::new();
    while let Some(c) = queue.pop_front() {
        out.push(c);
        if out.len() == k {
            break;
        }
        for (n, _) in grid.neighbours(c, boustro::Connectivity::Four) {
            if !std::mem::replace(&mut seen[grid.index(n)], true) {
                queue.push_back(n);
            }
        }
    }
    out
}

/// Run the study, write the figures and return `docs/teams.md`.
pub fn run(root: &Path) -> Result<String> {
    let load = crate::scaling::load_average();
    let (maps, notes) = maps(root)?;
    let opts = TeamOptions::default();
    let mut rows = Vec::new();
    let mut singles = Vec::new();
    for m in &maps {
        let one = single(&m.grid)?;
        singles.push((m.name.clone(), one));
        for k in [2, 4, 8, 16] {
            let mut row = instance(m.family, &m.name, &m.grid, None, k, &opts)?.0;
            row.single = Some(one.0);
            rows.push(row);
        }
    }
    // 256 x 256 maps: time and growth with K
    let big = [
        ("random 20 % 256x256 s1", generate::random(256, 256, 0.2, 1)),
        (
            "rooms 256x256 (12x12 rooms) s1",
            generate::rooms(256, 256, 12, 1),
        ),
    ];
    let mut growth = Vec::new();
    for (name, grid) in &big {
        for k in [1, 2, 4, 8, 16, 32] {
            growth.push(instance("large", name, grid, None, k, &opts)?.0);
        }
    }
    // the same plan on one thread and on two
    let (name, grid) = &big[0];
    let starts = spread_starts(grid, 16, opts.plan.connectivity)?;
    let on = |threads: usize| -> Result<Vec<Vec<Cell>>> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let team = pool.install(|| plan_team(grid, &starts, &opts))?;
        Ok(team.robots.iter().map(|p| p.path.cells.clone()).collect())
    };
    let (one, two) = (on(1)?, on(2)?);
    ensure!(
        one == two,
        "{name}: the walks differ on one and two threads"
    );
    // robots that all start at one depot
    let mut depots = Vec::new();
    for m in maps.iter().filter(|m| {
        m.name.starts_with("random 20 % 128x128 s1") || m.name.starts_with("rooms 128x128")
    }) {
        for k in [4, 16] {
            let starts = depot(&m.grid, k);
            depots.push(instance(m.family, &m.name, &m.grid, Some(starts), k, &opts)?.0);
        }
    }
    figures(root)?;
    Ok(document(&rows, &singles, &growth, &depots, &notes, load))
}

/// The pictures of one indoor map with K = 4.
fn figures(root: &Path) -> Result<()> {
    let dir = root.join("docs/figures");
    let grid = generate::rooms(48, 64, 10, 3);
    let starts = spread_starts(&grid, 4, boustro::Connectivity::Eight)?;
    let team = plan_team(&grid, &starts, &TeamOptions::default())?;
    ensure!(team.validate(&grid).is_valid(), "the figure's team");
    let title = "rooms 48x64 (10x10 rooms), 4 robots from spread starts";
    std::fs::write(
        dir.join("teams-rooms-k4.svg"),
        team_svg(&grid, &team, Some(title)),
    )?;
    std::fs::write(dir.join("teams-rooms-k4.png"), team_png(&grid, &team)?)?;
    if let Some(grid) = shared_map(root, "ros/depot/depot.yaml", 0.3)? {
        let starts = spread_starts(&grid, 4, boustro::Connectivity::Eight)?;
        let team = plan_team(&grid, &starts, &TeamOptions::default())?;
        ensure!(team.validate(&grid).is_valid(), "the depot figure's team");
        std::fs::write(dir.join("teams-depot-k4.png"), team_png(&grid, &team)?)?;
    }
    Ok(())
}

fn document(
    rows: &[Row],
    singles: &[(String, (f64, usize))],
    growth: &[Row],
    depots: &[Row],
    notes: &[String],
    load: Option<f64>,
) -> String {
    let mut d = String::new();
    let _ = writeln!(
        d,
        "# Several robots\n\n\
         Generated by `cargo xtask teams` (release build; not run in CI: timings depend on the machine and its load); do not edit. \
         Machine: {}{}.\n",
        crate::scaling::machine(),
        load.map(|l| format!("; load average {l:.2} when the measurements began"))
            .unwrap_or_default()
    );
    let _ = writeln!(
        d,
        "`boustro plan MAP --robots K` (library: `boustro::team::plan_team`) splits the free cells \
         reachable from the starts into K connected areas, one per robot, and plans each with `best` \
         at the default effort; the objective is the **makespan** (the longest walk, transit \
         included), then the total length. How: areas grow from the starts by breadth-first \
         layers, the cheapest area taking the next cell, over a few growths in which the areas that \
         came out costliest grow slower; cells then move across borders from costlier areas to \
         cheaper neighbours (a cell its area reaches only through itself moves with what hangs on \
         it), so every area stays connected and holds its start (robots bunched at a depot grow \
         their areas from cells spread over the map instead, and walk there first). A few rounds of \
         quick plans (`fast` effort, greedy walks) re-balance with each robot's way to its area and \
         length per cell as its cost; then every area is planned at the default effort (on the \
         rectangle around it; its robot may cross other areas in transit), and rounds shrink the \
         area of the longest walk and plan the changed areas again while that shortens the \
         makespan. The budget is a count of rounds, passes and cells, never the clock: the same \
         input gives the same \
         plan on any machine and thread count (checked below). The one exception is opt-in: with \
         `--max-seconds S` the team plan stops S seconds in (no balancing round begins after \
         that, each robot's search gets the time left, and the summary says `time limit  S s: \
         reached` when it cut the plan short).\n"
    );
    let _ = writeln!(
        d,
        "**Lower bound** (`boustro::metrics::team_lower_bound`), in cell units like the lengths: \
         the larger of\n\
         - the **cells term** `ceil((N - K) / K)`, over the connected parts holding a start (N the \
         part's cells to cover, K its robots): a walk of L steps enters at most L cells besides its \
         start, so the K walks enter at most `sum L + K` cells and the longest has at least \
         `(N - K) / K` steps, each at least 1 long;\n\
         - the **distance term**: the largest over the cells of the shortest legal walk (octile, no \
         corner cutting) from the nearest start, since some robot walks there.\n\n\
         Both hold for any team walk, so `makespan / bound` is at most how far from the optimum the \
         plan can be. Starts are spread by farthest-point sampling over the largest free area \
         (`boustro::team::spread_starts`). **total / (N - K)**: the robots' lengths summed over the \
         fewest steps that enter every cell. **longest / shortest**: how even the walks are. \
         **conflicts**: vertex conflicts at unit speed (two robots on one cell at one step; \
         each robot parks at its last cell), counted by the validator and not avoided. Every team \
         walk passes `boustro::metrics::validate_team` (each walk legal under its area, every \
         reachable cell covered, none by two robots), and no cell is lost: each free cell is in an \
         area or reported unreachable.\n"
    );
    for n in notes {
        let _ = writeln!(d, "{n}\n");
    }
    let _ = writeln!(d, "## Random and indoor maps, K = 2, 4, 8, 16\n");
    table(&mut d, rows);
    // summary per family
    let _ = writeln!(
        d,
        "\n## Summary (target: makespan at most {TARGET:.2} x the bound)\n"
    );
    let _ = writeln!(
        d,
        "| family | instances | worst makespan / bound | where | mean | one robot's length / (N - 1) | target |"
    );
    let _ = writeln!(d, "|---|---:|---:|---|---:|---:|---|");
    let mut families: Vec<&str> = rows.iter().map(|r| r.family).collect();
    families.dedup();
    for f in families {
        let of: Vec<&Row> = rows.iter().filter(|r| r.family == f).collect();
        let Some(worst) = of.iter().max_by(|a, b| a.ratio().total_cmp(&b.ratio())) else {
            continue;
        };
        let mean = of.iter().map(|r| r.ratio()).sum::<f64>() / of.len() as f64;
        let one: Vec<f64> = singles
            .iter()
            .filter(|(n, _)| of.iter().any(|r| &r.map == n))
            .map(|(_, (ratio, _))| *ratio)
            .collect();
        let one_range = match (
            one.iter().copied().reduce(f64::min),
            one.iter().copied().reduce(f64::max),
        ) {
            (Some(a), Some(b)) => format!("{a:.3} - {b:.3}"),
            _ => "-".to_string(),
        };
        let met = of.iter().filter(|r| r.ratio() <= TARGET).count();
        let _ = writeln!(
            d,
            "| {f} | {} | {:.3} | {}, K = {} | {mean:.3} | {one_range} | {} |",
            of.len(),
            worst.ratio(),
            worst.map,
            worst.robots,
            if met == of.len() {
                "met".to_string()
            } else {
                format!("missed on {} of {}", of.len() - met, of.len())
            }
        );
    }
    let all_ok = rows.iter().all(|r| r.ratio() <= TARGET);
    let _ = writeln!(
        d,
        "\nEvery instance was planned and every team walk is validator-clean. {}\n",
        if all_ok {
            format!("The makespan is within {TARGET:.2} x the bound on every map.")
        } else {
            format!(
                "Where the target is missed, the column *one robot's length / (N - 1)* says why: \
                 the cells term assumes every cell entered once by a unit step, but on those maps \
                 even one robot's `best` walk of the whole map (from the lower-left corner) is that \
                 much longer than its own bound `N - 1`. Random maps with 30 % obstacles are full of \
                 dead ends and cut cells that force revisits and diagonal steps; docs/planners.md \
                 shows that even the Held-Karp bound there is 1.11-1.15 x `N - 1`, so no walk, for one \
                 robot or K, comes near the cells term, and a makespan at {TARGET:.2} x this bound \
                 is out of reach of any planner on such maps. Splitting adds little: \
                 compare `total / (N - K)` with one robot's ratio."
            )
        }
    );
    // large maps
    let _ = writeln!(
        d,
        "## 256 x 256, K = 1 to 32 (time at the default effort)\n\n\
         One run each (the whole `plan_team` call with the spread starts: split, rounds of \
         planning on the machine's two threads). Growth: the time over the time with half as \
         many robots.\n"
    );
    let _ = writeln!(
        d,
        "| map | cells N | K | makespan / bound | total / (N - K) | longest / shortest | rounds | time | growth |"
    );
    let _ = writeln!(d, "|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (j, r) in growth.iter().enumerate() {
        let prev = j
            .checked_sub(1)
            .and_then(|p| growth.get(p))
            .filter(|p| p.map == r.map);
        let g = prev.map_or(String::new(), |p| {
            format!(
                "{:.2}x",
                r.time.as_secs_f64() / p.time.as_secs_f64().max(1e-9)
            )
        });
        let _ = writeln!(
            d,
            "| {} | {} | {} | {:.3} | {:.3} | {:.3} | {} | {} | {g} |",
            r.map,
            r.cells,
            r.robots,
            r.ratio(),
            r.total_ratio(),
            r.spread,
            r.rounds,
            xtask::fmt_time(r.time)
        );
    }
    let k16: Vec<&Row> = growth.iter().filter(|r| r.robots == 16).collect();
    let worst16 = k16.iter().map(|r| r.time).max().unwrap_or_default();
    let _ = writeln!(
        d,
        "\nTarget: 256 x 256 with K = 16 in at most {} s: {} (slowest {}). The same 16 walks on one \
         thread and on two (random 20 %, checked by the study: the areas are planned in \
         parallel and collected in robot order, and no budget depends on time).\n",
        TARGET_TIME.as_secs(),
        if worst16 <= TARGET_TIME {
            "met"
        } else {
            "missed"
        },
        xtask::fmt_time(worst16)
    );
    let _ = writeln!(
        d,
        "## All robots at one depot\n\n\
         The K free cells nearest the lower-left corner (breadth-first), so every robot first \
         travels to its area. The bound's distance term is then the farthest cell from the depot, \
         and its cells term ignores the travel, so the bound is weak here: the ratios say more \
         about the bound than about the plans.\n"
    );
    table(&mut d, depots);
    let _ = writeln!(
        d,
        "\n## Pictures\n\n\
         Four robots on a generated rooms map (spread starts; each area tinted in its robot's \
         colour, borders dark, cover solid and transit dashed, start circles numbered, end \
         squares):\n\n\
         ![rooms 48x64 with four robots](figures/teams-rooms-k4.svg)\n"
    );
    if notes.iter().all(|n| !n.contains("depot")) {
        let _ = writeln!(
            d,
            "The nav2 depot map at a 0.3 m tool with four robots (PNG):\n\n\
             ![depot with four robots](figures/teams-depot-k4.png)\n"
        );
    }
    let _ = writeln!(
        d,
        "## Commands\n\n\
         ```sh\n\
         cargo xtask teams                                     # this document and its pictures\n\
         boustro plan maps/h3.map --robots 4 --json team.json --svg team.svg\n\
         boustro plan map.yaml --tool-size 0.3 --robots 2 --start-pose 1,1 --start-pose=-2,0.5 --csv path.csv   # path-0.csv, path-1.csv\n\
         boustro plan maps/h3.map --robots 4 --html team.html    # the interactive page: every robot in its colour\n\
         boustro view team.json -o team.html                   # the same page from the team JSON\n\
         ```\n\n\
         The page (docs/html.md) plays all robots together, one step a tick at unit speed as the \
         vertex conflicts above are counted, so its scrubber runs to the makespan in steps; each \
         walk is drawn in its robot's colour over its tinted area (borders from 4 pixels a cell), \
         the metrics panel gives the makespan, its bound, the total and a line per robot, and \
         hovering a cell names the robot whose area it is and the steps at which each robot \
         visits it."
    );
    d
}

fn table(d: &mut String, rows: &[Row]) {
    let _ = writeln!(
        d,
        "| family | map | cells N | K | makespan | bound | makespan / bound | total / (N - K) | one robot / (N - 1) | longest / shortest | conflicts | rounds | time |"
    );
    let _ = writeln!(
        d,
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for r in rows {
        let _ = writeln!(
            d,
            "| {} | {} | {} | {} | {:.1} | {:.1}{} | {:.3} | {:.3} | {} | {:.3} | {} | {} | {} |",
            r.family,
            r.map,
            r.cells,
            r.robots,
            r.makespan,
            r.bound,
            if r.distance_bound { " (d)" } else { "" },
            r.ratio(),
            r.total_ratio(),
            r.single.map_or("-".to_string(), |x| format!("{x:.3}")),
            r.spread,
            r.conflicts,
            r.rounds,
            xtask::fmt_time(r.time)
        );
    }
    let _ = writeln!(
        d,
        "\n(d): the distance term is the larger; otherwise the cells term. *one robot / (N - 1)*: \
         one robot's `best` walk over the whole map (from the lower-left corner of its largest free \
         area) over its own bound, the overhead per cell no split can take away."
    );
}
