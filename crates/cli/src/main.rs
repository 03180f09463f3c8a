//! `boustro`: coverage path planning from the command line.
// the binary: stdout is its output
#![allow(clippy::print_stdout)]

use anyhow::{Context, Result, bail};
use boustro::astar::{AStar, Heuristic};
use boustro::grid::components::Components;
use boustro::metrics::{Report, validate_with};
use boustro::output::{PlanDocument, SvgOptions, plan_svg};
use boustro::{Cell, Connectivity, Effort, Grid, PlanOptions, Zones, default_start};
use clap::{Parser, Subcommand, ValueEnum};
use std::io::Write as _;

/// `println!` that ignores a closed stdout (`boustro plan ... | head` must not panic).
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

mod batch;
mod files;
mod resume;
mod robot;
mod team;
mod view;
mod zones;

const EXAMPLES_PLAN: &str = "Examples:
  boustro plan maps/h2.map
  boustro plan maps/h3.map --start 0,0 --json h3.json --svg h3.svg
  boustro plan maps/h1.map maps/h2.map maps/h3.map --planner paper
  boustro plan maps/h2.map --connectivity 4 --return-home -v
  boustro plan ../shared/maps/ros/turtlebot3/map.yaml --tool-size 0.3 --png out.png
  boustro plan map.yaml --tool-size 0.3 --inflate 0.1 --waypoints turns --ros-path path.yaml --csv path.csv
  boustro plan floor.png --resolution 0.05 --tool-size 0.25 --json plan.json --export-grid planned.map
  boustro plan maps/h3.map --html h3.html
  boustro plan maps/h3.map --robots 4 --json team.json --svg team.svg --html team.html
  boustro plan map.yaml --tool-size 0.3 --robots 2 --start-pose 1,1 --start-pose=-2,0.5 --csv path.csv";

const EXAMPLES_BATCH: &str = "Examples:
  boustro batch maps/h1.map maps/h2.map maps/h3.map
  boustro batch maps/*.map --planner best --jobs 2 --out plans/";

const EXAMPLES_RESUME: &str = "Examples:
  boustro plan map.yaml --tool-size 0.3 --json plan.json --csv plan.csv
  boustro resume plan.json --done 120 --tool-size 0.3 --json rest.json --csv rest.csv
  boustro resume plan.json --done 120 --pose 1.2,-0.4 --map map-now.yaml --tool-size 0.3 --json rest.json
  boustro resume plan.json --covered covered.pgm --at 10,4 --tool-size 0.3 --json rest.json";

const EXAMPLES_ROUTE: &str = "Examples:
  boustro route maps/h3.map --from 49,0 --to 0,49
  boustro route maps/h2.map --from 14,0 --to 0,14 --heuristic octile --json route.json";

/// Coverage path planning for mobile robots on 2-D occupancy grids.
///
/// Cells are written ROW,COL with row 0 the first map line and column 0 its first
/// character. Map files: Moving AI `.map`, ASCII rows of '.' (free) and '#' (blocked),
/// ROS map_server `.yaml` (with its PGM/PNG image), or a plain PNG/PGM image.
#[derive(Parser, Debug)]
#[command(name = "boustro", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan a coverage path of every free cell reachable from the start.
    #[command(after_help = EXAMPLES_PLAN)]
    Plan(Box<PlanArgs>),
    /// Shortest path between two cells (A*).
    #[command(after_help = EXAMPLES_ROUTE)]
    Route(RouteArgs),
    /// Size, free and obstacle cells, segments and connected components of a map.
    #[command(after_help = "Example:\n  boustro stats maps/h3.map")]
    Stats {
        /// Map file(s).
        #[arg(required = true)]
        maps: Vec<PathBuf>,
        /// Largest map accepted, in cells.
        #[arg(long, default_value_t = Grid::DEFAULT_CELL_LIMIT)]
        max_cells: u64,
    },
    /// Plan many maps in parallel: one JSON plan per map and a summary table.
    #[command(after_help = EXAMPLES_BATCH)]
    Batch(Box<batch::BatchArgs>),
    /// Plan what is left of an interrupted plan, from where the robot is, on the map as
    /// it is now.
    #[command(after_help = EXAMPLES_RESUME)]
    Resume(Box<resume::ResumeArgs>),
    /// Draw a plan's JSON as one self-contained interactive HTML page (no network).
    #[command(after_help = view::EXAMPLES)]
    View(view::ViewArgs),
    /// List the planners.
    Planners,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum Conn {
    #[value(name = "8")]
    Eight,
    #[value(name = "4")]
    Four,
}

impl From<Conn> for Connectivity {
    fn from(c: Conn) -> Self {
        match c {
            Conn::Eight => Connectivity::Eight,
            Conn::Four => Connectivity::Four,
        }
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum HeuristicArg {
    Euclidean,
    Octile,
    Manhattan,
}

impl From<HeuristicArg> for Heuristic {
    fn from(h: HeuristicArg) -> Self {
        match h {
            HeuristicArg::Euclidean => Heuristic::Euclidean,
            HeuristicArg::Octile => Heuristic::Octile,
            HeuristicArg::Manhattan => Heuristic::Manhattan,
        }
    }
}

/// The planning options `plan` and `batch` share (flattened into both).
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct PlanningArgs {
    /// Planner (see `boustro planners`): `best` walks shortest; `paper` is the paper's
    /// method.
    #[arg(long, default_value = boustro::DEFAULT_PLANNER)]
    pub planner: String,
    /// Neighbourhood: 8 (diagonals without corner cutting) or 4.
    #[arg(long, value_enum, default_value = "8")]
    pub connectivity: Conn,
    /// A* heuristic for transitions.
    #[arg(long, value_enum, default_value = "euclidean")]
    pub heuristic: HeuristicArg,
    /// Walk back to the start at the end.
    #[arg(long)]
    pub return_home: bool,
    /// For `--planner best`: cost of one turn in cell lengths (cost = length + W x turns);
    /// 0 keeps the shortest walk, preferring one with fewer turns than `paper` when it is
    /// at most 5 % longer.
    #[arg(long, value_name = "W", default_value_t = 0.0, value_parser = parse_turn_weight)]
    pub turn_weight: f64,
    /// For `--planner best`: work spent improving the walk, by work done, never by the
    /// clock. `fast`: greedy walks only (about linear time); `normal`: a length descent
    /// (2-opt, Or-opt) with kicks (fewer a cell on larger maps) and, up to 20 000 cells,
    /// low-turn descents up to the first walk with fewer turns than paper's; greedy walks
    /// only above 8 000 000 cells; `thorough`: the full search (several
    /// turn costs, row and column sweeps, many kicks) at any size (slow on big maps).
    #[arg(long, default_value = "normal", value_parser = parse_effort)]
    pub effort: Effort,
    /// For `--planner best`: stop the search S seconds into the plan (with --robots,
    /// into the team plan: no balancing round begins after it) and keep the shortest
    /// walk found by then. Opt-in: a search
    /// cut short depends on the machine's speed, so the same input may give another
    /// walk; the summary says when the limit was reached. Default: no limit (the
    /// budget is by work alone).
    #[arg(long, value_name = "S", value_parser = parse_seconds, allow_negative_numbers = true)]
    pub max_seconds: Option<f64>,
    /// Largest map accepted, in cells.
    #[arg(long, default_value_t = Grid::DEFAULT_CELL_LIMIT)]
    pub max_cells: u64,
}

impl PlanningArgs {
    /// The library's options from these (no fixed end).
    pub(crate) fn options(&self) -> PlanOptions {
        PlanOptions {
            connectivity: self.connectivity.into(),
            return_home: self.return_home,
            heuristic: self.heuristic.into(),
            turn_weight: self.turn_weight,
            effort: self.effort,
            end: None,
            max_seconds: self.max_seconds,
        }
    }
}

#[derive(clap::Args, Debug)]
struct PlanArgs {
    /// Map file(s); with several, a summary table is printed.
    #[arg(required = true)]
    maps: Vec<PathBuf>,
    /// Start cell ROW,COL of the planned grid (default: the free cell nearest the
    /// lower-left corner; for ROS and image maps, within the largest free area). With
    /// --robots K, give it K times, one start per robot.
    #[arg(long, value_parser = parse_cell)]
    start: Vec<Cell>,
    /// Plan for K robots: the reachable cells split into K connected areas, one walk per
    /// robot, the longest walk as short as possible (starts: --start or --start-pose K
    /// times, or K spread starts; see docs/teams.md).
    #[arg(long, value_name = "K")]
    robots: Option<usize>,
    #[command(flatten)]
    planning: PlanningArgs,
    /// Write the plan as JSON (one map only).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Draw the plan as SVG (one map only).
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// Write one self-contained interactive HTML page of the plan: the walk playing over
    /// the map, visit counts, metrics (one map only). With --robots K, every robot's walk
    /// in its colour over its area, all moving together step by step.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// Print the time spent in each stage to stderr.
    #[arg(short, long)]
    verbose: bool,
    #[command(flatten)]
    robot: robot::RobotArgs,
    #[command(flatten)]
    zones: zones::ZoneArgs,
}

#[derive(clap::Args, Debug)]
struct RouteArgs {
    /// Map file.
    map: PathBuf,
    /// From ROW,COL.
    #[arg(long, value_parser = parse_cell)]
    from: Cell,
    /// To ROW,COL.
    #[arg(long, value_parser = parse_cell)]
    to: Cell,
    /// Neighbourhood: 8 (diagonals without corner cutting) or 4.
    #[arg(long, value_enum, default_value = "8")]
    connectivity: Conn,
    /// Heuristic (Manhattan is not admissible with 8-connectivity).
    #[arg(long, value_enum, default_value = "euclidean")]
    heuristic: HeuristicArg,
    /// Write the path as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Largest map accepted, in cells.
    #[arg(long, default_value_t = Grid::DEFAULT_CELL_LIMIT)]
    max_cells: u64,
}

/// An error naming the known planners unless `name` is one.
fn check_planner(name: &str) -> Result<()> {
    if boustro::planner(name).is_none() {
        let known: Vec<_> = boustro::planners().iter().map(|p| p.name()).collect();
        bail!(
            "unknown planner {name:?} (expected one of: {})",
            known.join(", ")
        );
    }
    Ok(())
}

pub(crate) fn parse_effort(text: &str) -> Result<Effort, String> {
    text.parse()
}

fn parse_turn_weight(text: &str) -> Result<f64, String> {
    parse_at_least_zero(text, "a number", "0.5")
}

pub(crate) fn parse_seconds(text: &str) -> Result<f64, String> {
    parse_at_least_zero(text, "a number of seconds", "2.5")
}

/// A finite number of at least 0, or the error naming `what` with an `example`.
fn parse_at_least_zero(text: &str, what: &str, example: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!(
            "expected {what} of at least 0 (for example {example}), found {text:?}"
        )),
    }
}

pub(crate) fn parse_cell(text: &str) -> Result<Cell, String> {
    Cell::parse(text).ok_or_else(|| {
        format!("{text:?} is not a cell (expected ROW,COL with whole numbers, for example 4,0)")
    })
}

/// The exit code of a run stopped by Ctrl-C or SIGTERM (128 + SIGINT, as shells report).
const INTERRUPTED: u8 = 130;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help, --version, and help shown for a missing subcommand: clap's own output
        Err(e)
            if !e.use_stderr()
                || e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand =>
        {
            e.exit()
        }
        Err(e) => {
            eprintln!("boustro: {}", clap_one_line(&e));
            return ExitCode::from(2);
        }
    };
    // Ctrl-C or SIGTERM: no temporary file is left and no output is half-written (each
    // is renamed into place whole, or not at all)
    let _ = ctrlc::set_handler(|| {
        let _held = files::remove_pending();
        let (done, total) = batch::progress();
        if total > 0 {
            eprintln!(
                "boustro: interrupted: {done} of {total} maps finished (run the same command again to plan them all)"
            );
        } else {
            eprintln!("boustro: interrupted: nothing more was written");
        }
        std::process::exit(INTERRUPTED.into());
    });
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("boustro: error: {}", one_line(&e));
            if e.downcast_ref::<files::WriteFailed>().is_some() {
                ExitCode::from(files::WriteFailed::EXIT_CODE)
            } else {
                ExitCode::from(2)
            }
        }
    }
}

/// An error and its causes on one line, leaving out a cause whose text the message
/// already contains (many errors print their source themselves).
fn one_line(e: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if msg.contains(&text) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&text);
    }
    msg.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A command-line usage error on one line: clap's message without the usage block.
fn clap_one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let msg: Vec<&str> = text
        .lines()
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .flat_map(str::split_whitespace)
        .collect();
    format!(
        "{} (expected the arguments `boustro --help` lists)",
        msg.join(" ")
    )
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Plan(args) => cmd_plan(*args),
        Command::Route(args) => cmd_route(args),
        Command::Stats { maps, max_cells } => cmd_stats(&maps, max_cells),
        Command::Batch(args) => batch::cmd_batch(*args),
        Command::Resume(args) => resume::cmd_resume(*args),
        Command::View(args) => view::cmd_view(args),
        Command::Planners => {
            for p in boustro::planners() {
                out!("{:<16} {}", p.name(), p.description());
            }
            Ok(())
        }
    }
}

fn load(path: &Path, max_cells: u64) -> Result<Grid> {
    robot::load_grid(path, max_cells)
}

fn cmd_plan(args: PlanArgs) -> Result<()> {
    if let Some(k) = args.robots {
        return team::cmd_plan_team(args, k);
    }
    check_plan_args(&args)?;
    let base = args.planning.options();
    let mut rows = Vec::new();
    for map in &args.maps {
        // no output may overwrite an input or another output
        let mut inputs = args.robot.inputs_of(map);
        inputs.extend(args.zones.inputs());
        let outputs = PlanFiles {
            json: args.json.as_deref(),
            svg: args.svg.as_deref(),
            html: args.html.as_deref(),
            robot: &args.robot,
        };
        outputs.check(&inputs)?;
        let t0 = Instant::now();
        let prepared = robot::prepare(map, &args.robot, args.planning.max_cells)?;
        let grid = prepared.grid();
        let zones = args.zones.zones(&prepared)?;
        let read_time = t0.elapsed();
        let allowed = if zones.is_empty() {
            grid.clone()
        } else {
            zones.passable(grid)
        };
        let start = start_cell(&args, map, &prepared, &zones, &allowed)?;
        let opts = PlanOptions {
            end: args.zones.end_cell(&prepared, &zones, map)?,
            ..base.clone()
        };
        let plan = boustro::plan_with_zones(grid, start, &args.planning.planner, &opts, &zones)
            .with_context(|| args.zones.label(map))?;
        let report = Report::with_rules(grid, &plan.path, &plan.rules());
        let v = validate_with(grid, &plan.path, plan.length(), &plan.rules());
        let t1 = Instant::now();
        write_plan(map, &prepared, &plan, &report, &v, outputs)?;
        let write_time = t1.elapsed();
        if args.verbose {
            let t = plan.timings;
            eprintln!(
                "{}: read {:.3} ms, decompose {:.3} ms, sequence {:.3} ms, transitions {:.3} ms, write {:.3} ms",
                map.display(),
                read_time.as_secs_f64() * 1e3,
                t.decompose.as_secs_f64() * 1e3,
                t.sequence.as_secs_f64() * 1e3,
                t.transitions.as_secs_f64() * 1e3,
                write_time.as_secs_f64() * 1e3
            );
        }
        if args.maps.len() == 1 {
            if prepared.is_robot_map() || prepared.reduced.is_some() || prepared.meta().is_some() {
                robot::print_summary(&prepared, start);
            }
            print_summary(map, grid, &plan, &report, &v.summary());
        }
        if !v.is_valid() {
            eprintln!("boustro: warning: {}: {}", map.display(), v.summary());
        }
        rows.push((
            map.clone(),
            grid.rows(),
            grid.cols(),
            plan.planner.clone(),
            report,
            v.is_valid(),
        ));
    }
    if args.maps.len() > 1 {
        print_table(rows);
    }
    Ok(())
}

/// Refuse before reading any map what cannot work: output files with several maps, an
/// unknown planner, an output whose folder cannot be written (so that a long plan does
/// not fail at the end).
fn check_plan_args(args: &PlanArgs) -> Result<()> {
    team::check_single(args)?;
    let robot_outputs = args.robot.outputs();
    if args.maps.len() > 1
        && (args.json.is_some()
            || args.svg.is_some()
            || args.html.is_some()
            || !robot_outputs.is_empty())
    {
        bail!(
            "output files (--json, --svg, --html, --png, --csv, ...) take one map; give a single map or use them per map"
        );
    }
    check_planner(&args.planning.planner)?;
    for out in [&args.json, &args.svg, &args.html]
        .into_iter()
        .flatten()
        .chain(robot_outputs)
    {
        files::check_writable(out)?;
    }
    Ok(())
}

/// The start of the plan of `map`: `--start`, the cell of `--start-pose`, or the default
/// start on `allowed` (the planned grid without the cells the zones forbid).
fn start_cell(
    args: &PlanArgs,
    map: &Path,
    prepared: &robot::Prepared,
    zones: &Zones,
    allowed: &Grid,
) -> Result<Cell> {
    let start = match (
        args.start.first().copied(),
        args.zones.start_pose.first().copied(),
    ) {
        (Some(s), _) => s,
        (None, Some((x, y))) => zones::pose_cell(
            prepared,
            zones,
            x,
            y,
            "--start-pose",
            &args.zones.label(map),
        )?,
        (None, None) if prepared.is_robot_map() => boustro::robot::start_in_largest_area(allowed)
            .with_context(|| {
            format!(
                "{}: the planned grid has no free cell (expected at least one free cell to cover)",
                map.display()
            )
        })?,
        (None, None) => default_start(allowed).with_context(|| {
            format!(
                "{}: the map has no free cell (expected at least one free cell to cover)",
                map.display()
            )
        })?,
    };
    Ok(start)
}

/// One row of the summary table of several maps: the map, its planned size, the planner,
/// the metrics and whether the walk is valid.
type TableRow = (PathBuf, u32, u32, String, Report, bool);

/// The summary table of several maps' plans, on stdout.
fn print_table(rows: Vec<TableRow>) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "| map | size | planner | cells | total path | A* | coverage density % | A* rate % | avg cell length | path efficiency | coverage % | length / LB | turns | valid |"
    );
    let _ = writeln!(
        out,
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for (map, r, c, planner, m, ok) in rows {
        let _ = writeln!(
            out,
            "| {} | {r}x{c} | {planner} | {} | {:.2} | {} | {:.2} | {:.2} | {:.2} | {:.3} | {:.2} | {:.3} | {} | {} |",
            map.display(),
            m.cells,
            m.total_path,
            m.astar_transitions,
            m.coverage_density_pct,
            m.astar_transition_rate_pct,
            m.average_cell_length,
            m.path_efficiency,
            m.coverage_pct,
            m.length_over_lower_bound,
            m.turns,
            if ok { "yes" } else { "NO" }
        );
    }
}

/// The files of one plan that `plan` and `resume` write: `--json`, `--svg`, `--html`
/// (each `None` when not asked for) and the robot outputs of `robot`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PlanFiles<'a> {
    pub(crate) json: Option<&'a Path>,
    pub(crate) svg: Option<&'a Path>,
    pub(crate) html: Option<&'a Path>,
    pub(crate) robot: &'a robot::RobotArgs,
}

impl PlanFiles<'_> {
    /// No output may overwrite an input (`inputs`, each with what it is) or another
    /// output.
    pub(crate) fn check(&self, inputs: &[(String, PathBuf)]) -> Result<()> {
        files::check_outputs(
            inputs,
            &[
                ("--json", self.json),
                ("--svg", self.svg),
                ("--html", self.html),
            ],
            self.robot.named_outputs(),
        )
    }
}

/// Write the plan's files (each atomically).
pub(crate) fn write_plan(
    map: &Path,
    prepared: &robot::Prepared,
    plan: &boustro::Plan,
    report: &Report,
    v: &boustro::metrics::Validation,
    outputs: PlanFiles<'_>,
) -> Result<()> {
    let PlanFiles {
        json,
        svg,
        html,
        robot: robot_args,
    } = outputs;
    let grid = prepared.grid();
    if json.is_some() || html.is_some() {
        let mut doc = PlanDocument::measured(grid, plan, report.clone(), v);
        if let Some(meta) = prepared.meta() {
            doc = doc.with_map(&meta, robot_args.waypoint_mode());
        }
        // where `resume` finds the map again
        doc.map_file = std::fs::canonicalize(map)
            .or_else(|_| std::path::absolute(map))
            .ok()
            .map(|p| p.display().to_string());
        if let Some(out) = json {
            files::write_atomic_with(out, |w| doc.write_json(w))?;
        }
        if let Some(out) = html {
            let page = view::page(&doc, Some(grid), &map.display().to_string(), u64::MAX)
                .with_context(|| map.display().to_string())?;
            files::write_atomic(out, page.as_bytes())?;
        }
    }
    if let Some(out) = svg {
        let title = format!("{} — {} planner", map.display(), plan.planner);
        files::write_atomic(
            out,
            plan_svg(
                grid,
                plan,
                &SvgOptions {
                    title: Some(title),
                    ..SvgOptions::default()
                },
            )
            .as_bytes(),
        )?;
    }
    robot::write_outputs(prepared, plan, robot_args)
}

pub(crate) fn print_summary(
    map: &Path,
    grid: &Grid,
    plan: &boustro::Plan,
    m: &Report,
    verdict: &str,
) {
    out!(
        "map         {} ({} x {}, {} free, {} obstacle)",
        map.display(),
        grid.rows(),
        grid.cols(),
        grid.free_count(),
        grid.obstacle_count()
    );
    out!(
        "planner     {} ({}-connected), start {}",
        plan.planner,
        plan.path.connectivity,
        plan.path.start
    );
    if let Some(limit) = plan.options.max_seconds {
        out!(
            "time limit  {limit} s: {}",
            if plan.timings.time_limit_reached {
                "reached, the search was cut short (another run may give another walk)"
            } else {
                "not reached (nothing was cut short)"
            }
        );
    }
    // planners that sweep the paper's segments report them and their transitions;
    // the others (best) their legs: cover runs and shortest-path transitions
    let sweeps_segments = !plan.order.visits.is_empty();
    if sweeps_segments {
        out!(
            "segments    {} ({} swept, {} unreachable)",
            plan.segments.len(),
            m.cells,
            plan.unreachable_segments.len()
        );
    }
    out!(
        "length      {:.3} over {} steps; lower bound {} (length / lower bound {:.3})",
        m.total_path,
        m.steps,
        m.lower_bound,
        m.length_over_lower_bound
    );
    let t = m.transitions;
    if sweeps_segments {
        out!(
            "transitions {} adjacent, {} direct, {} A*{}",
            t.adjacent,
            t.direct,
            t.astar,
            if t.straight > 0 {
                format!(", {} straight", t.straight)
            } else {
                String::new()
            }
        );
    } else {
        let legs = boustro::LegSummary::of(plan);
        out!(
            "legs        {} cover runs ({} new cells, length {:.3}), {} shortest-path transitions (length {:.3})",
            legs.cover_runs,
            legs.cover_cells,
            legs.cover_length,
            legs.transitions,
            legs.transition_length
        );
    }
    let (cover, transit) = plan.cover_and_transit_lengths(grid);
    out!("cover       length {cover:.3}; transit length {transit:.3}");
    if let Some(end) = plan.options.end.filter(|_| !plan.options.return_home) {
        out!("end         {end}");
    }
    let z = &plan.zones;
    if !z.is_empty() {
        out!("zones       {}", zones_summary(grid, z));
    }
    let what = if z.region.is_some() {
        "region cells"
    } else {
        "free cells"
    };
    out!(
        "coverage    {:.2} % of {} reachable {what}; {} revisits, {} turns",
        m.coverage_pct,
        m.reachable_cells,
        m.revisits,
        m.turns
    );
    if !plan.unreachable.is_empty() {
        out!(
            "unreachable {} {what} cannot be reached from the start",
            plan.unreachable.len()
        );
    }
    out!(
        "paper       coverage density {:.2} %, A* rate {:.2} %, avg cell length {:.2}, path efficiency {:.3}",
        m.coverage_density_pct,
        m.astar_transition_rate_pct,
        m.average_cell_length,
        m.path_efficiency
    );
    out!("validator   {verdict}");
}

/// The zones of a plan in a line of the summary: the free planned cells of the region
/// (outside the keep-out) and of the keep-out.
fn zones_summary(grid: &Grid, z: &Zones) -> String {
    // marked cells that are free on the map (planned cells of the zone)
    let count = |m: &Option<Vec<bool>>| {
        m.as_ref().map(|m| {
            (0..grid.len())
                .filter(|&i| m[i] && grid.is_free_index(i))
                .count()
        })
    };
    let mut parts = Vec::new();
    let kept_out = |i: usize| z.keepout.as_ref().is_some_and(|k| k[i]);
    let region = z.region.as_ref().map(|r| {
        (0..grid.len())
            .filter(|&i| r[i] && grid.is_free_index(i) && !kept_out(i))
            .count()
    });
    if let Some(n) = region {
        parts.push(format!(
            "region {n} free planned cells outside the keep-out{}",
            if z.stay_inside {
                ", transit inside it"
            } else {
                ", transit may leave it"
            }
        ));
    }
    if let Some(n) = count(&z.keepout) {
        parts.push(format!("keep-out {n} free planned cells (never entered)"));
    }
    parts.join("; ")
}

fn cmd_route(args: RouteArgs) -> Result<()> {
    if let Some(out) = &args.json {
        files::check_writable(out)?;
    }
    let grid = load(&args.map, args.max_cells)?;
    for (flag, cell) in [("--from", args.from), ("--to", args.to)] {
        if !grid.contains(cell) {
            bail!(
                "{}: {flag} {cell} is outside the {} x {} map (expected a row below {} and a column below {})",
                args.map.display(),
                grid.rows(),
                grid.cols(),
                grid.rows(),
                grid.cols()
            );
        }
        if !grid.is_free(cell) {
            bail!(
                "{}: {flag} {cell} is an obstacle (expected a free cell)",
                args.map.display()
            );
        }
    }
    let mut search =
        AStar::new(&grid, args.connectivity.into()).with_heuristic(args.heuristic.into());
    let route = search
        .route(args.from, args.to)
        .with_context(|| args.map.display().to_string())?;
    let Some(route) = route else {
        bail!(
            "{}: no path from {} to {} (expected two cells of one connected free area; they are in different components)",
            args.map.display(),
            args.from,
            args.to
        );
    };
    out!("length {}", route.length.to_f64());
    out!("cells {}", route.cells.len());
    if let Some(out) = &args.json {
        let doc = serde_json::json!({
            "from": args.from,
            "to": args.to,
            "connectivity": Connectivity::from(args.connectivity).degree(),
            "length": route.length.to_f64(),
            "path": route.cells,
        });
        files::write_atomic(out, (serde_json::to_string_pretty(&doc)? + "\n").as_bytes())?;
    }
    Ok(())
}

fn cmd_stats(maps: &[PathBuf], max_cells: u64) -> Result<()> {
    for map in maps {
        let grid = load(map, max_cells)?;
        let segments = boustro::decompose::decompose(&grid);
        let comps = Components::new(&grid);
        let largest = comps.sizes().iter().max().copied().unwrap_or(0);
        out!("map        {}", map.display());
        out!(
            "size       {} x {} ({} cells)",
            grid.rows(),
            grid.cols(),
            grid.len()
        );
        out!("free       {}", grid.free_count());
        out!("obstacle   {}", grid.obstacle_count());
        out!("segments   {}", segments.len());
        out!("components {} (largest {} cells)", comps.count(), largest);
    }
    Ok(())
}
