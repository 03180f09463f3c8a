//! `cargo xtask scaling`: how planning time and memory grow with the map, written to
//! `docs/performance.md`.
//!
//! Maps: square random maps of 50, 250, 500, 1000 and 2000 cells a side with 20 %
//! obstacles ([`boustro::generate::random`], seed 1), and the 512 x 512 Moving AI map
//! `maze512-32-9` from the shared maps (left out, with a note, when absent). Each map is
//! planned from the free cell of its largest component nearest the lower-left corner
//! ([`boustro::generate::start_in_largest_component`]). The shared indoor maps ([`INDOOR`])
//! are planned 4-connected at their own resolution and with a tool of two cells, from the
//! robot-map start rule ([`boustro::robot::start_in_largest_area`]), by `paper` and `best`
//! only. A last table sets `best` against `paper` on every map, with the targets of
//! issue #13 ([`target`]).
//!
//! Every run is a child process (this binary again, with the hidden `scaling-run`
//! command) on one thread (`RAYON_NUM_THREADS=1`), so that its peak memory (`VmHWM` of
//! `/proc/self/status`) is its own. The time is the wall time of [`boustro::plan`] alone
//! (decomposition, order, transitions; not making the map, nor metrics). Figures are
//! medians over the runs. A planner whose first run on a map exceeds the slow-run limit
//! is run only once there; one that exceeds the cap is stopped and not run on larger maps.
//! On each map the planners take turns, run by run, so that their ratios hold on a
//! machine whose speed drifts.
//!
//! Timings depend on the machine and its load, so nothing here runs in CI.

use anyhow::{Context, Result, bail};
use boustro::grid::io::{ReadOptions, read_map};
use boustro::{Grid, PlanOptions};
use std::fmt::Write as _;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Sides of the random maps, smallest first.
pub const SIDES: [u32; 5] = [50, 250, 500, 1000, 2000];
/// The shared map planned besides them (path under the shared maps folder).
pub const SHARED: &str = "movingai/maze512-32-9.map";
/// The planners measured: a planner name, with `:EFFORT` for another budget than the
/// default.
pub const PLANNERS: [&str; 4] = ["paper", "best", "best:fast", "best:thorough"];

/// The shared indoor maps (path under the shared maps folder, name), planned 4-connected
/// by [`INDOOR_PLANNERS`] with a tool of each of [`INDOOR_TOOLS`] cells.
pub const INDOOR: [(&str, &str); 3] = [
    ("ros/turtlebot3/map.yaml", "turtlebot3"),
    ("ros/depot/depot.yaml", "depot"),
    ("coverage/grid.yaml", "coverage grid"),
];
/// Tool widths, in map cells, the indoor maps are planned with (1: the map's own cells).
pub const INDOOR_TOOLS: [u32; 2] = [1, 2];
/// The planners measured on the indoor maps.
pub const INDOOR_PLANNERS: [&str; 2] = ["paper", "best"];

/// A planner spec of [`PLANNERS`] as planner name and options.
pub fn planner_options(spec: &str) -> Result<(&str, PlanOptions)> {
    let (name, effort) = match spec.split_once(':') {
        Some((name, effort)) => (name, effort.parse().map_err(anyhow::Error::msg)?),
        None => (spec, boustro::Effort::default()),
    };
    Ok((
        name,
        PlanOptions {
            effort,
            ..PlanOptions::default()
        },
    ))
}

/// A planner spec as a heading: `` `best`, `--effort fast` ``.
fn heading(spec: &str) -> String {
    match spec.split_once(':') {
        Some((name, effort)) => format!("`{name}`, `--effort {effort}`"),
        None => format!("`{spec}`"),
    }
}

/// What `cargo xtask scaling` measures and how long it may take.
#[derive(Clone, Debug)]
pub struct Settings {
    /// Runs per map and planner (the median is reported).
    pub runs: usize,
    /// A run taking longer than this is stopped; the planner is then not run on larger maps.
    pub cap: Duration,
    /// A first run taking longer than this is not repeated.
    pub slow: Duration,
    /// Where the shared maps are (`None`: absent).
    pub shared_maps: Option<PathBuf>,
}

/// One map to plan, as passed to the child process.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Case {
    /// A random `side x side` map with 20 % obstacles, seed 1.
    Random(u32),
    /// A map file.
    File(PathBuf),
    /// A robot map (ROS map_server or image), reduced to a tool of `tool_cells` map
    /// cells and planned 4-connected.
    Indoor {
        /// The map's YAML file.
        path: PathBuf,
        /// The tool's width in map cells.
        tool_cells: u32,
    },
}

impl Case {
    /// The argument form: `random:SIDE`, `file:PATH` or `indoor:TOOL_CELLS:PATH`.
    pub fn to_arg(&self) -> String {
        match self {
            Case::Random(side) => format!("random:{side}"),
            Case::File(p) => format!("file:{}", p.display()),
            Case::Indoor { path, tool_cells } => format!("indoor:{tool_cells}:{}", path.display()),
        }
    }

    /// Parse the argument form.
    pub fn parse(text: &str) -> Result<Case> {
        if let Some(side) = text.strip_prefix("random:") {
            Ok(Case::Random(side.parse().context("random:SIDE")?))
        } else if let Some(path) = text.strip_prefix("file:") {
            Ok(Case::File(PathBuf::from(path)))
        } else if let Some((k, path)) = text.strip_prefix("indoor:").and_then(|t| t.split_once(':'))
        {
            Ok(Case::Indoor {
                path: PathBuf::from(path),
                tool_cells: k.parse().context("indoor:TOOL_CELLS:PATH")?,
            })
        } else {
            bail!("expected random:SIDE, file:PATH or indoor:TOOL_CELLS:PATH, found {text:?}")
        }
    }

    /// The map's name in the table.
    pub fn name(&self) -> String {
        match self {
            Case::Random(side) => format!("random {side}x{side}, 20 %"),
            Case::File(p) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            Case::Indoor { path, tool_cells } => {
                let name = INDOOR
                    .iter()
                    .find(|(rel, _)| path.ends_with(rel))
                    .map_or_else(|| path.display().to_string(), |(_, n)| n.to_string());
                match tool_cells {
                    1 => format!("{name}, own cells"),
                    k => format!("{name}, tool {k} cells"),
                }
            }
        }
    }

    /// Make or read the map.
    pub fn grid(&self) -> Result<Grid> {
        match self {
            Case::Random(side) => Ok(boustro::generate::random(*side, *side, 0.2, 1)),
            Case::File(p) => read_map(p, ReadOptions::default())
                .with_context(|| format!("cannot read {}", p.display())),
            Case::Indoor { path, tool_cells } => {
                let opts = boustro::robot::PrepareOptions {
                    tool_cells: (*tool_cells > 1).then_some(*tool_cells),
                    ..Default::default()
                };
                let prepared = boustro::robot::prepare(path, &opts)
                    .with_context(|| format!("cannot read {}", path.display()))?;
                Ok(prepared.grid().clone())
            }
        }
    }

    /// The start: the robot-map rule on indoor maps, else the lower-left free cell of
    /// the largest component.
    pub fn start(&self, grid: &Grid) -> Result<boustro::Cell> {
        match self {
            Case::Indoor { .. } => boustro::robot::start_in_largest_area(grid),
            _ => boustro::generate::start_in_largest_component(grid),
        }
        .context("the map has no free cell")
    }

    /// Legal steps: 4-connected on indoor maps, else 8-connected.
    pub fn connectivity(&self) -> boustro::Connectivity {
        match self {
            Case::Indoor { .. } => boustro::Connectivity::Four,
            _ => boustro::Connectivity::Eight,
        }
    }
}

/// What one run measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measure {
    /// Rows and columns.
    pub rows: u32,
    /// Columns.
    pub cols: u32,
    /// Free cells of the map.
    pub free: usize,
    /// Free cells the start reaches (those the plan covers).
    pub reachable: usize,
    /// Row segments.
    pub segments: usize,
    /// Wall time of the plan.
    pub time: Duration,
    /// Peak resident memory of the process, in bytes.
    pub peak: u64,
    /// Length of the walk, in thousandths of a cell.
    pub length_milli: u64,
}

impl Measure {
    /// The walk's length over the lower bound (covered cells - 1).
    fn length_over_bound(&self) -> f64 {
        self.length_milli as f64 / 1000.0 / (self.reachable.max(2) - 1) as f64
    }

    fn to_line(self) -> String {
        format!(
            "{} {} {} {} {} {} {} {}",
            self.rows,
            self.cols,
            self.free,
            self.reachable,
            self.segments,
            self.time.as_nanos(),
            self.peak,
            self.length_milli
        )
    }

    fn parse(line: &str) -> Result<Measure> {
        let f: Vec<u64> = line
            .split_whitespace()
            .map(|w| w.parse::<u64>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("bad scaling-run output {line:?}"))?;
        let [
            rows,
            cols,
            free,
            reachable,
            segments,
            nanos,
            peak,
            length_milli,
        ] = f[..]
        else {
            bail!("bad scaling-run output {line:?}");
        };
        Ok(Measure {
            rows: rows as u32,
            cols: cols as u32,
            free: free as usize,
            reachable: reachable as usize,
            segments: segments as usize,
            time: Duration::from_nanos(nanos),
            peak,
            length_milli,
        })
    }
}

/// The child's side: plan `case` with `planner` once and print the measure as one line.
pub fn run_one(case: &Case, planner: &str) -> Result<String> {
    let grid = case.grid()?;
    let start = case.start(&grid)?;
    let (name, mut opts) = planner_options(planner)?;
    opts.connectivity = case.connectivity();
    let t = Instant::now();
    let plan = boustro::plan(&grid, start, name, &opts)?;
    let time = t.elapsed();
    let reachable = grid.free_count() - plan.unreachable.len();
    let m = Measure {
        rows: grid.rows(),
        cols: grid.cols(),
        free: grid.free_count(),
        reachable,
        segments: plan.segments.len(),
        time,
        peak: peak_memory().unwrap_or(0),
        length_milli: (plan.length() * 1000.0).round() as u64,
    };
    drop(plan);
    Ok(m.to_line())
}

/// This process's peak resident memory (`VmHWM`), in bytes; `None` off Linux.
pub fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// How a (map, planner) pair went.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// Measured: every run's measure.
    Done(Vec<Measure>),
    /// A run was stopped at the cap.
    OverCap,
    /// Not run (the planner was over the cap on a smaller map).
    Skipped,
    /// The child failed.
    Failed(String),
}

/// One row of the table.
#[derive(Clone, Debug)]
pub struct Row {
    /// The map.
    pub case: Case,
    /// The planner.
    pub planner: &'static str,
    /// What happened.
    pub outcome: Outcome,
}

/// Run one child: `exe scaling-run --case CASE --planner P`, stopped after `cap`.
fn child(exe: &Path, case: &Case, planner: &str, cap: Duration) -> Result<Option<Measure>> {
    let mut c = Command::new(exe)
        .args([
            "scaling-run",
            "--case",
            &case.to_arg(),
            "--planner",
            planner,
        ])
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot run {}", exe.display()))?;
    let t = Instant::now();
    loop {
        if let Some(status) = c.try_wait()? {
            let mut out = String::new();
            let mut err = String::new();
            if let Some(mut o) = c.stdout.take() {
                o.read_to_string(&mut out)?;
            }
            if let Some(mut e) = c.stderr.take() {
                e.read_to_string(&mut err)?;
            }
            if !status.success() {
                bail!("{} on {}: {}", planner, case.name(), err.trim());
            }
            return Measure::parse(out.trim()).map(Some);
        }
        if t.elapsed() > cap {
            c.kill()?;
            c.wait()?;
            return Ok(None);
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The maps measured, smallest random map first, then the shared maps if present.
pub fn cases(settings: &Settings) -> (Vec<Case>, Option<String>) {
    let mut cases: Vec<Case> = SIDES.iter().map(|&s| Case::Random(s)).collect();
    let Some(dir) = &settings.shared_maps else {
        return (
            cases,
            Some(format!(
                "The shared maps were not found (set `BOUSTRO_SHARED_MAPS`), so `{SHARED}` \
                 and the indoor maps are missing."
            )),
        );
    };
    // each shared map on its own: one that is absent leaves only its own rows out
    let mut missing = Vec::new();
    if dir.join(SHARED).is_file() {
        cases.push(Case::File(dir.join(SHARED)));
    } else {
        missing.push(SHARED);
    }
    for (rel, _) in INDOOR {
        if !dir.join(rel).is_file() {
            missing.push(rel);
            continue;
        }
        for tool_cells in INDOOR_TOOLS {
            cases.push(Case::Indoor {
                path: dir.join(rel),
                tool_cells,
            });
        }
    }
    let note = (!missing.is_empty()).then(|| {
        format!(
            "Not found under `{}`, so their rows are missing: `{}`.",
            dir.display(),
            missing.join("`, `")
        )
    });
    (cases, note)
}

/// One planner's runs on one map while they are made.
struct Runs {
    planner: &'static str,
    runs: Vec<Measure>,
    /// Set when the runs stopped early (over the cap, failed) or by the slow-run rule.
    done: Option<Outcome>,
}

/// Measure every map with every planner, reporting progress on stderr. On each map the
/// planners take turns run by run, so that a change in the machine's speed (a shared
/// machine's is not steady) falls on all of them alike and the ratios between them
/// hold.
pub fn measure(exe: &Path, settings: &Settings) -> Result<(Vec<Row>, Option<String>)> {
    let (cases, note) = cases(settings);
    let mut rows = Vec::new();
    let mut over_cap = [false; PLANNERS.len()];
    for case in &cases {
        // the shared maps are measured whatever happened on the random series
        let random = matches!(case, Case::Random(_));
        let mut turns: Vec<(usize, Runs)> = Vec::new();
        for (p, planner) in PLANNERS.into_iter().enumerate() {
            if matches!(case, Case::Indoor { .. }) && !INDOOR_PLANNERS.contains(&planner) {
                continue;
            }
            let done = (over_cap[p] && random).then_some(Outcome::Skipped);
            turns.push((
                p,
                Runs {
                    planner,
                    runs: Vec::new(),
                    done,
                },
            ));
        }
        for _ in 0..settings.runs.max(1) {
            for (p, r) in turns.iter_mut().filter(|(_, r)| r.done.is_none()) {
                match child(exe, case, r.planner, settings.cap) {
                    Ok(Some(m)) => {
                        eprintln!(
                            "{:>13} {:<34} {}",
                            r.planner,
                            case.name(),
                            xtask::fmt_time(m.time)
                        );
                        let slow = m.time > settings.slow;
                        r.runs.push(m);
                        if r.runs.len() == 1 && slow {
                            r.done = Some(Outcome::Done(std::mem::take(&mut r.runs)));
                        }
                    }
                    Ok(None) => {
                        eprintln!("{:>13} {:<34} over the cap", r.planner, case.name());
                        r.done = Some(Outcome::OverCap);
                        if random {
                            over_cap[*p] = true;
                        }
                    }
                    Err(e) => r.done = Some(Outcome::Failed(format!("{e:#}"))),
                }
            }
        }
        for (_, r) in turns {
            rows.push(Row {
                case: case.clone(),
                planner: r.planner,
                outcome: r.done.unwrap_or(Outcome::Done(r.runs)),
            });
        }
    }
    Ok((rows, note))
}

/// The median of some durations (the lower middle one for an even count).
pub fn median(mut times: Vec<Duration>) -> Duration {
    times.sort();
    times
        .get((times.len().max(1) - 1) / 2)
        .copied()
        .unwrap_or_default()
}

/// The machine: CPU model and logical CPUs, from `/proc/cpuinfo`.
pub fn machine() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, m)| m.trim().to_string())
        .unwrap_or_else(|| "unknown CPU".to_string());
    let cpus = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{model}, {cpus} logical CPUs, {}", std::env::consts::OS)
}

fn mib(bytes: u64) -> String {
    format!("{:.0} MiB", bytes as f64 / (1024.0 * 1024.0))
}

/// `docs/performance.md` from the measured rows.
pub fn document(rows: &[Row], note: Option<&str>, settings: &Settings, machine: &str) -> String {
    let mut d = String::new();
    let _ = writeln!(d, "# Performance\n");
    let _ = writeln!(
        d,
        "Generated by `cargo xtask scaling` (not run in CI: timings depend on the machine and \
         its load). Machine: {machine}.\n"
    );
    let _ = writeln!(
        d,
        "Maps: square random maps with 20 % obstacles (`boustro::generate::random`, seed 1) \
         and the 512 x 512 Moving AI map `maze512-32-9`, each planned from the free cell of \
         its largest component nearest the lower-left corner, 8-connected, default options \
         (the indoor maps of the last table: 4-connected). \
         Each run is its own process on one thread; on each map the planners take \
         turns, run by run, so that a drift in the machine's speed falls on all alike. \
         **Time** is the wall time of \
         `boustro::plan` (decomposition, order, transitions; not making or reading the map, \
         nor metrics), the **median of {} runs** (fewer where the column says so: a first \
         run over {} is not repeated). **Per cell** is that time divided by the free cells \
         the plan covers. **Length / LB** is the walk's length over the lower bound (covered \
         cells - 1). **Growth** compares a random map with the one of half its side \
         (4x the cells): linear scaling is 4.0x. **Peak memory** is the largest resident \
         set (`VmHWM`) of the runs' processes, making the map included. A run over {} is \
         stopped and the planner not run on larger random maps.\n",
        settings.runs,
        xtask::fmt_time(settings.slow),
        xtask::fmt_time(settings.cap),
    );
    if let Some(n) = note {
        let _ = writeln!(d, "{n}\n");
    }
    for planner in PLANNERS {
        let _ = writeln!(d, "## {}\n", heading(planner));
        if planner == "best" {
            let _ = writeln!(
                d,
                "Its default effort (`normal`) sets the budget by the map's size: the shortest \
                 greedy walk improved for length by 2-opt, Or-opt and Or-3opt with half a \
                 kick a cell \
                 (a quarter to one by the waste over the lower bound the descent left) \
                 and low-turn descents (up to the first walk with fewer turns than \
                 `paper`'s; where none has them, `paper`'s order and a row sweep's \
                 shortened below its turns, the shorter polished) up to 20 000 reachable \
                 cells, with a tenth of a kick a \
                 cell (down to half, by the same waste) up to 200 000, and up to 8 000 000 with a descent by short moves first \
                 and then moves of any length (the order kept as a two-level list) with \
                 0.013 kicks a cell; greedy walks only beyond (then it is `--effort \
                 fast`).\n"
            );
        }
        let _ = writeln!(
            d,
            "| map | size | covered cells | segments | length / LB | runs | time | per cell | growth | peak memory |"
        );
        let _ = writeln!(d, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
        let mut previous: Option<(Duration, usize)> = None;
        let in_table = |r: &&Row| r.planner == planner && !matches!(r.case, Case::Indoor { .. });
        for row in rows.iter().filter(in_table) {
            let random = matches!(row.case, Case::Random(_));
            match &row.outcome {
                Outcome::Done(runs) if !runs.is_empty() => {
                    let m = runs[0];
                    let time = median(runs.iter().map(|m| m.time).collect());
                    let peak = runs.iter().map(|m| m.peak).max().unwrap_or(0);
                    let per_cell = time.as_secs_f64() / m.reachable.max(1) as f64;
                    let growth = match previous {
                        Some((t, _)) if random && t > Duration::ZERO => {
                            let g = time.as_secs_f64() / t.as_secs_f64();
                            if g < 0.95 {
                                format!("{g:.2}x")
                            } else {
                                format!("{g:.1}x")
                            }
                        }
                        _ => "".to_string(),
                    };
                    if random {
                        previous = Some((time, m.reachable));
                    }
                    let _ = writeln!(
                        d,
                        "| {} | {}x{} | {} | {} | {:.3} | {} | {} | {:.0} ns | {} | {} |",
                        row.case.name(),
                        m.rows,
                        m.cols,
                        m.reachable,
                        m.segments,
                        m.length_over_bound(),
                        runs.len(),
                        xtask::fmt_time(time),
                        per_cell * 1e9,
                        growth,
                        mib(peak)
                    );
                }
                Outcome::Done(_) => {}
                Outcome::OverCap => {
                    let _ = writeln!(
                        d,
                        "| {} | | | | | | over {} (stopped) | | | |",
                        row.case.name(),
                        xtask::fmt_time(settings.cap)
                    );
                    if random {
                        previous = None;
                    }
                }
                Outcome::Skipped => {
                    let _ = writeln!(
                        d,
                        "| {} | | | | | | not run (over the cap on a smaller map) | | | |",
                        row.case.name()
                    );
                }
                Outcome::Failed(e) => {
                    let _ = writeln!(d, "| {} | | | | | | failed: {} | | | |", row.case.name(), e);
                }
            }
        }
        let _ = writeln!(d);
    }
    against_paper(&mut d, rows);
    d
}

/// Issue #13's targets for `best` (default effort) against `paper` on a map: at most
/// this many times `paper`'s planning time in the same run, and at most this length /
/// LB. `None`: no target.
pub fn target(case: &Case) -> Option<(f64, f64)> {
    match case {
        Case::Random(50) => Some((40.0, 1.07)),
        Case::Random(250) => Some((40.0, 1.09)),
        Case::Random(500) => Some((40.0, 1.10)),
        Case::Random(2000) => Some((18.0, 1.12)),
        Case::Indoor { .. } => Some((25.0, 1.03)),
        _ => None,
    }
}

/// A measured row's median time and length / LB.
fn summary(rows: &[Row], case: &Case, planner: &str) -> Option<(Duration, f64, usize)> {
    let row = rows
        .iter()
        .find(|r| &r.case == case && r.planner == planner)?;
    let Outcome::Done(runs) = &row.outcome else {
        return None;
    };
    let m = runs.first()?;
    let time = median(runs.iter().map(|m| m.time).collect());
    Some((time, m.length_over_bound(), m.reachable))
}

/// The section that sets `best` against `paper` on every map, with [`target`].
fn against_paper(d: &mut String, rows: &[Row]) {
    let _ = writeln!(
        d,
        "## `best` against `paper`\n\n\
         Both planners from the runs above, on every map both finished: **time ratio** is \
         `best`'s median time over `paper`'s. The targets are issue #13's for the default \
         effort (the time ratio is how they are checked on a shared machine): random maps \
         at most 40x `paper`'s time up to 500 x 500 and 18x at 2000 x 2000, and at most \
         1.07, 1.09, 1.10 and 1.12 x LB at 50, 250, 500 and 2000 cells a side; the shared \
         indoor maps (`{}`), planned 4-connected (`--connectivity 4`) at their own cells \
         and with a tool of two cells (`--tool-cells 2`) from the robot-map start, at most \
         25x `paper`'s time and 1.03 x LB (the issue allows 2 % above the Held-Karp bound \
         where that is higher; not computed here).\n",
        INDOOR.map(|(rel, _)| rel).join("`, `")
    );
    let _ = writeln!(
        d,
        "| map | steps | covered cells | `paper` length / LB | `paper` time | `best` length / LB | `best` time | time ratio | target | |"
    );
    let _ = writeln!(d, "|---|---|---:|---:|---:|---:|---:|---:|---|---|");
    let mut seen: Vec<&Case> = Vec::new();
    for row in rows {
        if seen.contains(&&row.case) {
            continue;
        }
        seen.push(&row.case);
        let (Some(paper), Some(best)) = (
            summary(rows, &row.case, "paper"),
            summary(rows, &row.case, "best"),
        ) else {
            continue;
        };
        let ratio = best.0.as_secs_f64() / paper.0.as_secs_f64().max(1e-9);
        let (goal, verdict) = match target(&row.case) {
            Some((times, length)) => {
                let slow = ratio > times;
                let long = best.1 > length;
                let verdict = match (slow, long) {
                    (false, false) => "met",
                    (true, false) => "missed: time",
                    (false, true) => "missed: length",
                    (true, true) => "missed: time and length",
                };
                (format!("<= {times:.0}x, <= {length:.2}"), verdict)
            }
            None => (String::new(), ""),
        };
        let steps = match row.case.connectivity() {
            boustro::Connectivity::Four => "4",
            boustro::Connectivity::Eight => "8",
        };
        let _ = writeln!(
            d,
            "| {} | {steps} | {} | {:.3} | {} | {:.3} | {} | {ratio:.1}x | {goal} | {verdict} |",
            row.case.name(),
            best.2,
            paper.1,
            xtask::fmt_time(paper.0),
            best.1,
            xtask::fmt_time(best.0),
        );
    }
    let _ = writeln!(d);
}

/// The optimised xtask binary to run the measured children: this one if it is a release
/// build, else the release build made now (`cargo xtask` runs a debug build, whose
/// timings would say nothing).
fn release_exe(root: &Path) -> Result<PathBuf> {
    if !cfg!(debug_assertions) {
        return std::env::current_exe().context("cannot find the xtask binary");
    }
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    eprintln!("building the release xtask for the measured runs");
    let status = Command::new(cargo)
        .args(["build", "--release", "--quiet", "--package", "xtask"])
        .current_dir(root)
        .status()
        .context("cannot run cargo build --release")?;
    if !status.success() {
        bail!("cargo build --release --package xtask failed");
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let exe = target
        .join("release")
        .join(format!("xtask{}", std::env::consts::EXE_SUFFIX));
    if !exe.is_file() {
        bail!("no release xtask at {}", exe.display());
    }
    Ok(exe)
}

/// The load average over the last minute, from `/proc/loadavg` (`None` off Linux).
pub fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Measure and write `docs/performance.md` under `root`; returns the document.
pub fn run(root: &Path, settings: &Settings) -> Result<String> {
    let exe = release_exe(root)?;
    let load = load_average();
    let (rows, note) = measure(&exe, settings)?;
    let mut machine = machine();
    if let Some(l) = load {
        let _ = write!(machine, "; load average {l:.2} when the measurements began");
    }
    let doc = document(&rows, note.as_deref(), settings, &machine);
    let path = root.join("docs/performance.md");
    std::fs::write(&path, &doc).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(doc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_and_measure_round_trip() {
        let indoor = Case::Indoor {
            path: PathBuf::from("/x/ros/depot/depot.yaml"),
            tool_cells: 2,
        };
        for case in [
            Case::Random(250),
            Case::File(PathBuf::from("/x/maze.map")),
            indoor.clone(),
        ] {
            assert_eq!(Case::parse(&case.to_arg()).unwrap(), case);
        }
        assert_eq!(Case::File(PathBuf::from("/x/maze.map")).name(), "maze");
        assert_eq!(indoor.name(), "depot, tool 2 cells");
        assert_eq!(indoor.connectivity(), boustro::Connectivity::Four);
        assert!(Case::parse("indoor:x:/a.yaml").is_err());
        let m = Measure {
            rows: 3,
            cols: 4,
            free: 10,
            reachable: 9,
            segments: 5,
            time: Duration::from_nanos(123_456),
            peak: 1 << 20,
            length_milli: 9_414,
        };
        assert_eq!(Measure::parse(&m.to_line()).unwrap(), m);
        assert!(Measure::parse("1 2 3").is_err());
    }

    #[test]
    fn each_shared_map_is_measured_when_present() {
        let dir =
            boustro_testkit::TempDir::new(&format!("xtask-scaling-cases-{}", std::process::id()));
        let tb3 = dir.join(INDOOR[0].0);
        std::fs::create_dir_all(tb3.parent().unwrap()).unwrap();
        std::fs::write(&tb3, "").unwrap();
        let settings = |shared_maps| Settings {
            runs: 1,
            cap: Duration::from_secs(1),
            slow: Duration::from_secs(1),
            shared_maps,
        };
        // the maze absent, one indoor map present: its rows stay, the others are named
        let (found, note) = cases(&settings(Some(dir.to_path_buf())));
        let indoor: Vec<u32> = found
            .iter()
            .filter_map(|c| match c {
                Case::Indoor { path, tool_cells } if *path == tb3 => Some(*tool_cells),
                _ => None,
            })
            .collect();
        assert_eq!(indoor, INDOOR_TOOLS);
        assert_eq!(found.len(), SIDES.len() + INDOOR_TOOLS.len());
        let note = note.expect("a note on the missing maps");
        assert!(
            note.contains(SHARED) && note.contains(INDOOR[1].0),
            "{note}"
        );
        assert!(!note.contains(INDOOR[0].0), "{note}");
        let (found, note) = cases(&settings(None));
        assert_eq!(found.len(), SIDES.len());
        assert!(note.is_some());
    }

    #[test]
    fn planner_specs() {
        let (name, opts) = planner_options("best:fast").unwrap();
        assert_eq!((name, opts.effort), ("best", boustro::Effort::Fast));
        let (name, opts) = planner_options("paper").unwrap();
        assert_eq!((name, opts.effort), ("paper", boustro::Effort::Normal));
        assert!(planner_options("best:max").is_err());
        assert_eq!(heading("best:fast"), "`best`, `--effort fast`");
    }

    #[test]
    fn median_and_document() {
        let ms = Duration::from_millis;
        assert_eq!(median(vec![ms(3), ms(1), ms(2)]), ms(2));
        assert_eq!(median(vec![ms(4), ms(1), ms(2), ms(3)]), ms(2));
        let m = |side: u32, t: u64| Measure {
            rows: side,
            cols: side,
            free: (side * side) as usize,
            reachable: (side * side) as usize,
            segments: side as usize,
            time: ms(t),
            peak: 100 << 20,
            length_milli: (side * side) as u64 * 1000,
        };
        let rows = vec![
            Row {
                case: Case::Random(250),
                planner: "paper",
                outcome: Outcome::Done(vec![m(250, 10), m(250, 12), m(250, 11)]),
            },
            Row {
                case: Case::Random(500),
                planner: "paper",
                outcome: Outcome::Done(vec![m(500, 44)]),
            },
            Row {
                case: Case::Random(250),
                planner: "best",
                outcome: Outcome::OverCap,
            },
            Row {
                case: Case::Random(500),
                planner: "best",
                outcome: Outcome::Skipped,
            },
        ];
        let settings = Settings {
            runs: 3,
            cap: Duration::from_secs(60),
            slow: Duration::from_secs(10),
            shared_maps: None,
        };
        let doc = document(&rows, Some("no shared maps"), &settings, "a test machine");
        assert!(doc.contains("| random 250x250, 20 % | 250x250 | 62500 | 250 | 1.000 | 3 | 11.00 ms | 176 ns |  | 100 MiB |"), "{doc}");
        assert!(doc.contains("| 4.0x |"), "{doc}");
        assert!(doc.contains("over 60.00 s (stopped)"), "{doc}");
        assert!(
            doc.contains("not run (over the cap on a smaller map)"),
            "{doc}"
        );
        assert!(doc.contains("a test machine") && doc.contains("no shared maps"));
    }

    #[test]
    fn best_against_paper_with_the_targets() {
        let ms = Duration::from_millis;
        let m = |cells: usize, t: u64, length: u64| Measure {
            rows: 50,
            cols: 50,
            free: cells,
            reachable: cells,
            segments: 1,
            time: ms(t),
            peak: 1 << 20,
            length_milli: length * 1000,
        };
        let indoor = Case::Indoor {
            path: PathBuf::from("/x/ros/turtlebot3/map.yaml"),
            tool_cells: 1,
        };
        let done = |case: &Case, planner, runs| Row {
            case: case.clone(),
            planner,
            outcome: Outcome::Done(runs),
        };
        let rows = vec![
            // paper 2 ms, best 60 ms (30x: within 40x), length 1.05 x LB (1.07: met)
            done(&Case::Random(50), "paper", vec![m(1001, 2, 1500)]),
            done(
                &Case::Random(50),
                "best",
                vec![m(1001, 60, 1050), m(1001, 70, 1050)],
            ),
            // 4-connected: 100 ms against 2 ms (50x, over 25x) at 1.04 x LB (over 1.03)
            done(&indoor, "paper", vec![m(1001, 2, 1100)]),
            done(&indoor, "best", vec![m(1001, 100, 1040)]),
            // no target and no paper run: no row
            done(&Case::Random(1000), "best", vec![m(1001, 5, 1040)]),
        ];
        let settings = Settings {
            runs: 1,
            cap: Duration::from_secs(60),
            slow: Duration::from_secs(10),
            shared_maps: None,
        };
        let doc = document(&rows, None, &settings, "a test machine");
        let section = doc
            .split("## `best` against `paper`")
            .nth(1)
            .expect("the section");
        assert!(
            section.contains("| random 50x50, 20 % | 8 | 1001 | 1.500 | 2.00 ms | 1.050 | 60.00 ms | 30.0x | <= 40x, <= 1.07 | met |"),
            "{section}"
        );
        assert!(
            section.contains("| turtlebot3, own cells | 4 | 1001 | 1.100 | 2.00 ms | 1.040 | 100.00 ms | 50.0x | <= 25x, <= 1.03 | missed: time and length |"),
            "{section}"
        );
        assert!(!section.contains("1000x1000"), "{section}");
        // the indoor maps are only in this table
        let best_table = doc.split("## `best`\n").nth(1).expect("best's table");
        assert!(
            !best_table
                .split("## ")
                .next()
                .unwrap_or("")
                .contains("turtlebot3")
        );
    }
}
