//! `cargo xtask scaling`: how planning time and memory grow with the map, written to
//! `docs/performance.md`.
//!
//! Maps: square random maps of 50, 250, 500, 1000 and 2000 cells a side with 20 %
//! obstacles ([`boustro::generate::random`], seed 1), and the 512 x 512 Moving AI map
//! `maze512-32-9` from the shared maps (left out, with a note, when absent). Each map is
//! planned from the free cell of its largest component nearest the lower-left corner
//! ([`boustro::generate::start_in_largest_component`]).
//!
//! Every run is a child process (this binary again, with the hidden `scaling-run`
//! command) on one thread (`RAYON_NUM_THREADS=1`), so that its peak memory (`VmHWM` of
//! `/proc/self/status`) is its own. The time is the wall time of [`boustro::plan`] alone
//! (decomposition, order, transitions; not making the map, nor metrics). Figures are
//! medians over the runs. A planner whose first run on a map exceeds the slow-run limit
//! is run only once there; one that exceeds the cap is stopped and not run on larger maps.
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
}

impl Case {
    /// The argument form: `random:SIDE` or `file:PATH`.
    pub fn to_arg(&self) -> String {
        match self {
            Case::Random(side) => format!("random:{side}"),
            Case::File(p) => format!("file:{}", p.display()),
        }
    }

    /// Parse the argument form.
    pub fn parse(text: &str) -> Result<Case> {
        if let Some(side) = text.strip_prefix("random:") {
            Ok(Case::Random(side.parse().context("random:SIDE")?))
        } else if let Some(path) = text.strip_prefix("file:") {
            Ok(Case::File(PathBuf::from(path)))
        } else {
            bail!("expected random:SIDE or file:PATH, found {text:?}")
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
        }
    }

    /// Make or read the map.
    pub fn grid(&self) -> Result<Grid> {
        match self {
            Case::Random(side) => Ok(boustro::generate::random(*side, *side, 0.2, 1)),
            Case::File(p) => read_map(p, ReadOptions::default())
                .with_context(|| format!("cannot read {}", p.display())),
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
    let start =
        boustro::generate::start_in_largest_component(&grid).context("the map has no free cell")?;
    let (name, opts) = planner_options(planner)?;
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

/// The maps measured, smallest random map first, then the shared map if present.
pub fn cases(settings: &Settings) -> (Vec<Case>, Option<String>) {
    let mut cases: Vec<Case> = SIDES.iter().map(|&s| Case::Random(s)).collect();
    let note = match &settings.shared_maps {
        Some(dir) if dir.join(SHARED).is_file() => {
            cases.push(Case::File(dir.join(SHARED)));
            None
        }
        Some(dir) => Some(format!(
            "The shared map `{SHARED}` was not found under `{}`, so its rows are missing.",
            dir.display()
        )),
        None => Some(format!(
            "The shared maps were not found (set `BOUSTRO_SHARED_MAPS`), so `{SHARED}` is missing."
        )),
    };
    (cases, note)
}

/// Measure every map with every planner, reporting progress on stderr.
pub fn measure(exe: &Path, settings: &Settings) -> Result<(Vec<Row>, Option<String>)> {
    let (cases, note) = cases(settings);
    let mut rows = Vec::new();
    for planner in PLANNERS {
        let mut over_cap = false;
        for case in &cases {
            // the shared map is measured whatever happened on the random series
            let random = matches!(case, Case::Random(_));
            if over_cap && random {
                rows.push(Row {
                    case: case.clone(),
                    planner,
                    outcome: Outcome::Skipped,
                });
                continue;
            }
            eprint!("{planner:>6} {:<24}", case.name());
            let mut runs = Vec::new();
            let mut outcome = None;
            for k in 0..settings.runs.max(1) {
                match child(exe, case, planner, settings.cap) {
                    Ok(Some(m)) => {
                        eprint!(" {}", xtask::fmt_time(m.time));
                        let slow = m.time > settings.slow;
                        runs.push(m);
                        if k == 0 && slow {
                            break;
                        }
                    }
                    Ok(None) => {
                        eprint!(" over the cap");
                        outcome = Some(Outcome::OverCap);
                        if random {
                            over_cap = true;
                        }
                        break;
                    }
                    Err(e) => {
                        outcome = Some(Outcome::Failed(format!("{e:#}")));
                        break;
                    }
                }
            }
            eprintln!();
            rows.push(Row {
                case: case.clone(),
                planner,
                outcome: outcome.unwrap_or(Outcome::Done(runs)),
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
         its largest component nearest the lower-left corner, 8-connected, default options. \
         Each run is its own process on one thread. **Time** is the wall time of \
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
                 and low-turn descents (up to the first walk with fewer turns than \
                 `paper`'s) up to 20 000 reachable cells, with a tenth of a kick a \
                 cell up to 200 000, and up to 8 000 000 with a descent by short moves first \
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
        for row in rows.iter().filter(|r| r.planner == planner) {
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
                        m.length_milli as f64 / 1000.0 / (m.reachable.max(2) - 1) as f64,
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
    d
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
        for case in [Case::Random(250), Case::File(PathBuf::from("/x/maze.map"))] {
            assert_eq!(Case::parse(&case.to_arg()).unwrap(), case);
        }
        assert_eq!(Case::File(PathBuf::from("/x/maze.map")).name(), "maze");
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
}
