//! `boustro batch`: plan many maps in parallel, one JSON plan per map, one summary table.
//!
//! Maps are read exactly as `plan` reads them ([`crate::robot::prepare`], so every format
//! and the robot-map options work), planned in a rayon pool of `--jobs` threads, and
//! reported in input order whatever the thread count. A progress bar goes to stderr when
//! it is a terminal.

use crate::{files, robot};
use anyhow::{Context, Result, bail};
use boustro::metrics::{Report, validate};
use boustro::output::PlanDocument;
use boustro::{PlanOptions, default_start};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::io::{IsTerminal as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Arguments of `boustro batch`.
#[derive(clap::Args, Debug)]
pub struct BatchArgs {
    /// Map files (every format `plan` reads).
    #[arg(required = true)]
    pub maps: Vec<PathBuf>,
    /// Start cell ROW,COL for every map (default: as `plan` chooses it for each map).
    #[arg(long, value_parser = crate::parse_cell)]
    pub start: Option<boustro::Cell>,
    #[command(flatten)]
    pub planning: crate::PlanningArgs,
    /// Maps planned at the same time (threads).
    #[arg(short, long, default_value_t = 2, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: u16,
    /// Write each plan as JSON into this directory (created if missing), named after its
    /// map: `maps/h2.map` gives `DIR/h2.json`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub robot: robot::RobotArgs,
}

/// One planned map, for the table.
struct Done {
    cells: usize,
    length: f64,
    length_over_lower_bound: f64,
    turns: usize,
    time: Duration,
    /// `--max-seconds` cut the search short.
    time_limit_reached: bool,
    valid: bool,
}

/// The JSON file for each map: `DIR/STEM.json`, refusing two maps with the same stem.
fn outputs(maps: &[PathBuf], dir: &Path) -> Result<Vec<PathBuf>> {
    let mut seen: Vec<(String, &PathBuf)> = Vec::new();
    let mut out = Vec::with_capacity(maps.len());
    for map in maps {
        let stem = map
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .filter(|s| !s.is_empty())
            .with_context(|| format!("{}: no file name to name its plan after", map.display()))?;
        if let Some((_, first)) = seen.iter().find(|(s, _)| *s == stem) {
            bail!(
                "{} and {} would both be written to {} (expected maps with different file names; plan them in separate batches or rename one)",
                first.display(),
                map.display(),
                dir.join(format!("{stem}.json")).display()
            );
        }
        out.push(dir.join(format!("{stem}.json")));
        seen.push((stem, map));
    }
    Ok(out)
}

/// Plan one map as `plan` would (same reading, same default start) and write its JSON.
fn plan_one(map: &Path, json: Option<&Path>, args: &BatchArgs, opts: &PlanOptions) -> Result<Done> {
    let prepared = robot::prepare(map, &args.robot, args.planning.max_cells)?;
    let grid = prepared.grid();
    let start = if let Some(s) = args.start {
        Some(s)
    } else if prepared.is_robot_map() {
        boustro::robot::start_in_largest_area(grid)
    } else {
        default_start(grid)
    }
    .with_context(|| {
        format!(
            "{}: the map has no free cell (expected at least one free cell to cover)",
            map.display()
        )
    })?;
    let t = Instant::now();
    let plan = boustro::plan(grid, start, &args.planning.planner, opts)
        .with_context(|| map.display().to_string())?;
    let time = t.elapsed();
    let report = Report::new(grid, &plan.path);
    let validation = validate(grid, &plan.path, plan.length());
    let valid = validation.is_valid();
    if let Some(out) = json {
        let meta = prepared.meta();
        let mut doc = PlanDocument::measured(grid, &plan, report.clone(), &validation);
        if let Some(m) = meta.as_ref() {
            doc = doc.with_map(m, args.robot.waypoint_mode());
        }
        // where `resume` finds the map again, as `plan` writes it
        doc.map_file = std::fs::canonicalize(map)
            .or_else(|_| std::path::absolute(map))
            .ok()
            .map(|p| p.display().to_string());
        files::write_atomic_with(out, |w| doc.write_json(w))?;
    }
    Ok(Done {
        cells: report.covered_cells,
        length: report.total_path,
        length_over_lower_bound: report.length_over_lower_bound,
        turns: report.turns,
        time,
        time_limit_reached: plan.timings.time_limit_reached,
        valid,
    })
}

/// Maps finished and maps in the running batch (both 0 outside `batch`).
static PROGRESS: (AtomicUsize, AtomicUsize) = (AtomicUsize::new(0), AtomicUsize::new(0));

/// `(finished, total)` maps of the running batch, for the interrupt handler.
pub fn progress() -> (usize, usize) {
    (
        PROGRESS.0.load(Ordering::SeqCst),
        PROGRESS.1.load(Ordering::SeqCst),
    )
}

/// `boustro batch`.
pub fn cmd_batch(args: BatchArgs) -> Result<()> {
    PROGRESS.1.store(args.maps.len(), Ordering::SeqCst);
    crate::check_planner(&args.planning.planner)?;
    if !args.robot.outputs().is_empty() {
        bail!(
            "batch writes one JSON plan per map (--out DIR); the per-map outputs (--png, --csv, --ros-path, --geojson, --export-grid) are options of `boustro plan`"
        );
    }
    let jsons: Vec<Option<PathBuf>> = match &args.out {
        Some(dir) => {
            let files = outputs(&args.maps, dir)?;
            // no plan may overwrite a map or a map's image
            let inputs: Vec<(String, PathBuf)> = args
                .maps
                .iter()
                .flat_map(|m| args.robot.inputs_of(m))
                .collect();
            let inputs: Vec<files::Role<'_>> = inputs
                .iter()
                .map(|(r, p)| (r.clone(), p.as_path()))
                .collect();
            let named: Vec<files::Role<'_>> = files
                .iter()
                .map(|f| ("--out".to_string(), f.as_path()))
                .collect();
            files::check_distinct(&inputs, &named)?;
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create directory {}", dir.display()))?;
            for f in &files {
                files::check_writable(f)?;
            }
            files.into_iter().map(Some).collect()
        }
        None => vec![None; args.maps.len()],
    };
    let opts = args.planning.options();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs as usize)
        .build()
        .context("cannot start the worker threads")?;
    let bar = ProgressBar::with_draw_target(
        Some(args.maps.len() as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    if let Ok(style) = ProgressStyle::with_template("{bar:30} {pos}/{len} maps {elapsed} {msg}") {
        bar.set_style(style);
    }
    // collect keeps the input order, whatever order the threads finish in
    let results: Vec<Result<Done>> = pool.install(|| {
        args.maps
            .par_iter()
            .zip(jsons.par_iter())
            .map(|(map, json)| {
                let r = plan_one(map, json.as_deref(), &args, &opts);
                PROGRESS.0.fetch_add(1, Ordering::SeqCst);
                bar.set_message(map.display().to_string());
                bar.inc(1);
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "| map | cells covered | length | length / lower bound | turns | plan time | valid |"
    )?;
    writeln!(out, "|---|---:|---:|---:|---:|---:|---|")?;
    let mut failed = 0;
    for (map, r) in args.maps.iter().zip(&results) {
        match r {
            Ok(d) => writeln!(
                out,
                "| {} | {} | {:.3} | {:.3} | {} | {:.3} ms{} | {} |",
                map.display(),
                d.cells,
                d.length,
                d.length_over_lower_bound,
                d.turns,
                d.time.as_secs_f64() * 1e3,
                if d.time_limit_reached {
                    " (time limit reached)"
                } else {
                    ""
                },
                if d.valid { "yes" } else { "NO" }
            )?,
            Err(e) => {
                failed += 1;
                writeln!(out, "| {} | error | | | | | |", map.display())?;
                eprintln!("boustro: error: {}", crate::one_line(e));
            }
        }
    }
    if let Some(dir) = &args.out {
        let written = results.iter().filter(|r| r.is_ok()).count();
        eprintln!("wrote {written} plans into {}", dir.display());
    }
    if failed > 0 {
        bail!("{failed} of {} maps could not be planned", args.maps.len());
    }
    Ok(())
}
