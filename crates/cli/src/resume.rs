//! `boustro resume`: after an interruption (an e-stop, a blocked corridor), plan what is
//! left of a plan from where the robot is, on the map as it is now.
//!
//! The plan's JSON says what it covers (its `cover` runs), on which map (`map_file`,
//! `map_hash`) and under which zones and options (all but `max_seconds`, which is this
//! run's own); `--done N` or `--covered FILE` say
//! what is done; the rest goes to [`boustro::replan`], and the result is written in every
//! format `plan` writes.

use crate::PlanFiles;
use crate::zones::{pose_cell, read_planned};
use crate::{files, robot};
use anyhow::{Context, Result, bail};
use boustro::grid::Heading;
use boustro::metrics::{Report, validate_with};
use boustro::output::{PlanDocument, map_hash};
use boustro::robot::zones::ZoneKind;
use boustro::{Cell, Effort, Grid, PlanOptions, Zones};
use std::path::{Path, PathBuf};

/// Arguments of `boustro resume`.
#[derive(clap::Args, Debug)]
pub struct ResumeArgs {
    /// The plan being driven: a `--json` file of `boustro plan` (or of an earlier
    /// `resume`).
    pub plan: PathBuf,
    /// The map now (for example with new obstacles), read with the same robot-map
    /// options as the plan's; default: the plan's own map file (`map_file` in its JSON).
    #[arg(long, value_name = "MAP")]
    pub map: Option<PathBuf>,
    /// Waypoints of the plan already driven: entries of its JSON's `waypoints` (maps with
    /// a frame; every cell or the turning points, as it was written), else of `path`.
    #[arg(long, value_name = "N", required_unless_present = "covered")]
    pub done: Option<usize>,
    /// Cells already covered, as a mask in the formats of `--region` (marked = covered;
    /// a planned cell counts when all its map cells are marked; a mask that marks nothing
    /// plans everything again from where the robot is).
    #[arg(long, value_name = "FILE", conflicts_with = "done")]
    pub covered: Option<PathBuf>,
    /// Where the robot is now, map-frame X,Y in metres; default with --done: the last
    /// waypoint driven.
    #[arg(long, value_name = "X,Y", value_parser = crate::zones::parse_point, conflicts_with = "at")]
    pub pose: Option<(f64, f64)>,
    /// Where the robot is now, as a planned cell ROW,COL.
    #[arg(long, value_name = "ROW,COL", value_parser = crate::parse_cell)]
    pub at: Option<Cell>,
    /// More keep-out areas (as for `plan`), besides the plan's own.
    #[arg(long, value_name = "FILE")]
    pub keepout: Vec<PathBuf>,
    /// Planner for the rest (default: the plan's).
    #[arg(long)]
    pub planner: Option<String>,
    /// Effort for `best` (default: the plan's).
    #[arg(long, value_parser = crate::parse_effort)]
    pub effort: Option<Effort>,
    /// A time limit on `best`'s search in seconds (as `boustro plan --max-seconds`;
    /// default: none; a limit the plan was made with is not reused, since it is about
    /// that run's time).
    #[arg(long, value_name = "S", value_parser = crate::parse_seconds, allow_negative_numbers = true)]
    pub max_seconds: Option<f64>,
    /// Write the new plan as JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Draw the new plan as SVG.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Write the new plan as one interactive HTML page.
    #[arg(long, value_name = "FILE")]
    pub html: Option<PathBuf>,
    /// Largest map accepted, in cells.
    #[arg(long, default_value_t = Grid::DEFAULT_CELL_LIMIT)]
    pub max_cells: u64,
    #[command(flatten)]
    pub robot: robot::RobotArgs,
}

/// Run `boustro resume`.
pub fn cmd_resume(args: ResumeArgs) -> Result<()> {
    for out in [&args.json, &args.svg, &args.html]
        .into_iter()
        .flatten()
        .chain(args.robot.outputs())
    {
        files::check_writable(out)?;
    }
    let doc = read_plan(&args.plan)?;
    let map = map_of(&args, &doc)?;
    let outputs = PlanFiles {
        json: args.json.as_deref(),
        svg: args.svg.as_deref(),
        html: args.html.as_deref(),
        robot: &args.robot,
    };
    outputs.check(&inputs(&args, &map))?;

    let prepared = robot::prepare(&map, &args.robot, args.max_cells)?;
    let grid = prepared.grid();
    check_same_map(&args, &doc, &prepared, &map)?;
    let zones = zones_now(&args, &doc, &prepared)?;

    // what the plan covers, and what of it is done
    let cover_idx = cover_indices(&doc, &args.plan)?;
    let mut to_cover = vec![false; grid.len()];
    for &k in &cover_idx {
        to_cover[grid.index(doc.path[k])] = true;
    }
    let (covered, stopped, ahead) = done(&args, &doc, &prepared, &cover_idx)?;
    let start = where_now(&args, &prepared, &zones, stopped, &map)?;

    let planner = args.planner.clone().unwrap_or_else(|| doc.planner.clone());
    let left = boustro::Leftover {
        to_cover: &to_cover,
        covered: &covered,
        ahead,
    };
    let r = boustro::replan(grid, &left, start, &planner, &options(&args, &doc), &zones)
        .with_context(|| map.display().to_string())?;
    let plan = &r.plan;
    let rules = plan.rules();
    let report = Report::with_rules(grid, &plan.path, &rules);
    let v = validate_with(grid, &plan.path, plan.length(), &rules);
    crate::write_plan(&map, &prepared, plan, &report, &v, outputs)?;
    let done = (0..grid.len())
        .filter(|&i| to_cover[i] && covered[i])
        .count();
    out!(
        "resume      {} of {} cells of the plan still to cover ({} done); {} now blocked (map or keep-out), {} no longer reachable",
        r.remaining + r.newly_blocked.len(),
        cover_idx.len(),
        done,
        r.newly_blocked.len(),
        plan.unreachable.len()
    );
    crate::print_summary(&map, grid, plan, &report, &v.summary());
    if !v.is_valid() {
        eprintln!("boustro: warning: {}: {}", map.display(), v.summary());
    }
    Ok(())
}

/// The map to plan on: `--map`, else the plan's own map file.
fn map_of(args: &ResumeArgs, doc: &PlanDocument) -> Result<PathBuf> {
    Ok(match (&args.map, &doc.map_file) {
        (Some(m), _) => m.clone(),
        (None, Some(m)) => PathBuf::from(m),
        (None, None) => bail!(
            "{}: the plan names no map file (expected --map MAP, the map it was planned on or the map now)",
            args.plan.display()
        ),
    })
}

/// The files `resume` reads, each with what it is (no output may overwrite one): the
/// map's, the plan, the `--keepout` files and the `--covered` file.
fn inputs(args: &ResumeArgs, map: &Path) -> Vec<(String, PathBuf)> {
    let mut inputs = args.robot.inputs_of(map);
    inputs.push((
        format!("the plan {}", args.plan.display()),
        args.plan.clone(),
    ));
    for k in &args.keepout {
        inputs.push((format!("the --keepout file {}", k.display()), k.clone()));
    }
    if let Some(c) = &args.covered {
        inputs.push((format!("the --covered file {}", c.display()), c.clone()));
    }
    inputs
}

/// The plan's zones, with the `--keepout` areas added to its keep-out.
fn zones_now(args: &ResumeArgs, doc: &PlanDocument, prepared: &robot::Prepared) -> Result<Zones> {
    let grid = prepared.grid();
    let mut zones: Zones = doc
        .zones
        .as_ref()
        .map(|z| z.to_zones(grid.rows(), grid.cols()))
        .unwrap_or_default();
    for k in &args.keepout {
        let planned = read_planned(k, ZoneKind::Keepout, prepared)?;
        let all = zones.keepout.get_or_insert_with(|| vec![false; grid.len()]);
        for (a, &b) in all.iter_mut().zip(planned.as_slice()) {
            *a |= b;
        }
    }
    Ok(zones)
}

/// What of the plan is done, by `--done N` or `--covered FILE`: the cells covered,
/// where the robot stopped (with `--done`) and the walk ahead of it.
fn done<'d>(
    args: &ResumeArgs,
    doc: &'d PlanDocument,
    prepared: &robot::Prepared,
    cover_idx: &[usize],
) -> Result<(Vec<bool>, Option<Cell>, &'d [Cell])> {
    let grid = prepared.grid();
    Ok(match (args.done, &args.covered) {
        (Some(n), _) => {
            let last = driven_until(doc, n, &args.plan)?;
            let mut covered = vec![false; grid.len()];
            if let Some(last) = last {
                for &k in cover_idx.iter().filter(|&&k| k <= last) {
                    covered[grid.index(doc.path[k])] = true;
                }
            }
            let next = last.map_or(0, |k| k + 1);
            (
                covered,
                Some(last.map_or(doc.start, |k| doc.path[k])),
                &doc.path[next..],
            )
        }
        (None, Some(file)) => {
            let planned = read_planned(file, ZoneKind::Covered, prepared)
                .with_context(|| format!("{}: --covered", args.plan.display()))?;
            (planned.as_slice().to_vec(), None, &doc.path[..])
        }
        (None, None) => {
            bail!("give --done N or --covered FILE (expected what of the plan is done)")
        }
    })
}

/// Where the robot is now: `--pose`, `--at`, else where it stopped.
fn where_now(
    args: &ResumeArgs,
    prepared: &robot::Prepared,
    zones: &Zones,
    stopped: Option<Cell>,
    map: &Path,
) -> Result<Cell> {
    Ok(match (args.pose, args.at, stopped) {
        (Some((x, y)), _, _) => {
            pose_cell(prepared, zones, x, y, "--pose", &map.display().to_string())?
        }
        (None, Some(c), _) => c,
        (None, None, Some(c)) => c,
        (None, None, None) => bail!(
            "{}: with --covered, give where the robot is now (expected --pose X,Y or --at ROW,COL)",
            args.plan.display()
        ),
    })
}

/// The plan's options, its way home now a way to its start, `--effort`, and this
/// run's `--max-seconds` (not the plan's).
fn options(args: &ResumeArgs, doc: &PlanDocument) -> PlanOptions {
    let mut opts: PlanOptions = doc.options.clone();
    if opts.return_home {
        opts.return_home = false;
        opts.end = Some(doc.start);
    }
    if let Some(e) = args.effort {
        opts.effort = e;
    }
    opts.max_seconds = args.max_seconds;
    opts
}

/// The plan document, or one line saying why it is not one.
pub(crate) fn read_plan(path: &Path) -> Result<PlanDocument> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        anyhow::anyhow!(
            "{}: cannot read the plan: {e} (expected the --json file of boustro plan)",
            path.display()
        )
    })?;
    let value = serde_json::from_str::<serde_json::Value>(&text).ok();
    if is_team(value.as_ref()) {
        bail!(
            "{}: this is a plan for several robots (expected the --json file of a one-robot boustro plan; resume each robot's walk from its own plan)",
            path.display()
        );
    }
    plan_from_text(path, &text, value.as_ref())
}

/// Whether a plan's JSON (`None`: not JSON) is a team document (it has `robots`).
pub(crate) fn is_team(value: Option<&serde_json::Value>) -> bool {
    value.is_some_and(|v| v.get("robots").is_some())
}

/// A single plan's document from its JSON text (and that text read as a JSON value,
/// if it is JSON), checked as `resume` and `view` need it.
pub(crate) fn plan_from_text(
    path: &Path,
    text: &str,
    value: Option<&serde_json::Value>,
) -> Result<PlanDocument> {
    let doc: PlanDocument = serde_json::from_str(text).map_err(|e| {
        anyhow::anyhow!(
            "{}:{}:{}: not a Boustro plan: {e} (expected the --json file of boustro plan)",
            path.display(),
            e.line(),
            e.column()
        )
    })?;
    if value.is_some_and(|v| v.get("cover").is_none()) {
        bail!(
            "{}: the plan has no `cover` runs (expected the --json file of boustro plan, which lists its cover waypoints)",
            path.display()
        );
    }
    if doc.path.first() != Some(&doc.start) {
        bail!(
            "{}: the plan's path does not begin at its start {} (expected the --json file of boustro plan)",
            path.display(),
            doc.start
        );
    }
    Ok(doc)
}

/// The map read now must be the plan's (same hash), or with `--map` a map of the same
/// size and frame.
fn check_same_map(
    args: &ResumeArgs,
    doc: &PlanDocument,
    p: &robot::Prepared,
    map: &Path,
) -> Result<()> {
    let grid = p.grid();
    let plan = args.plan.display();
    if (grid.rows(), grid.cols()) != (doc.rows, doc.cols) {
        bail!(
            "{plan}: the plan was made for another map: its planned grid is {} x {}, {} gives {} x {} (expected the same map and --tool-size/--inflate options it was planned with)",
            doc.rows,
            doc.cols,
            map.display(),
            grid.rows(),
            grid.cols()
        );
    }
    let frame = p.meta().map(|m| (m.resolution_m, m.origin));
    let planned_frame = doc.resolution_m.zip(doc.origin);
    if frame != planned_frame {
        bail!(
            "{plan}: the plan was made for another map frame ({}), {} has {} (expected the map it was planned on)",
            describe(planned_frame),
            map.display(),
            describe(frame)
        );
    }
    if args.map.is_none() && !doc.map_hash.is_empty() && map_hash(grid) != doc.map_hash {
        bail!(
            "{plan}: the plan was made for another map: its map hash is {}, {} now gives {} (expected the map it was planned on, read with the same options; give --map MAP for a changed map)",
            doc.map_hash,
            map.display(),
            map_hash(grid)
        );
    }
    Ok(())
}

fn describe(frame: Option<(f64, [f64; 3])>) -> String {
    match frame {
        Some((res, o)) => format!("{res} m per cell, origin ({}, {}, {})", o[0], o[1], o[2]),
        None => "no map frame".to_string(),
    }
}

/// The indices into `path` of the plan's cover waypoints, checked against the path.
fn cover_indices(doc: &PlanDocument, path: &Path) -> Result<Vec<usize>> {
    let mut out = Vec::new();
    for &[a, b] in &doc.cover {
        if a > b || b >= doc.path.len() {
            bail!(
                "{}: cover run [{a}, {b}] is outside the path of {} cells (expected runs of indices into path)",
                path.display(),
                doc.path.len()
            );
        }
        out.extend(a..=b);
    }
    for &k in &out {
        let c = doc.path[k];
        if c.row >= doc.rows || c.col >= doc.cols {
            bail!(
                "{}: path cell {c} is outside the {} x {} map (expected cells of the map)",
                path.display(),
                doc.rows,
                doc.cols
            );
        }
    }
    Ok(out)
}

/// The index into `path` of the last of the first `n` waypoints driven (`None` for
/// none). The JSON's `waypoints` are every cell or the turning points, as written.
fn driven_until(doc: &PlanDocument, n: usize, path: &Path) -> Result<Option<usize>> {
    let cells = &doc.path;
    // the path indices of the waypoints
    let index: Vec<usize> = match &doc.waypoints {
        Some(w) if w.len() != cells.len() => turning_points(cells),
        _ => (0..cells.len()).collect(),
    };
    let total = doc.waypoints.as_ref().map_or(cells.len(), Vec::len);
    if index.len() != total {
        bail!(
            "{}: its {} waypoints do not match its path of {} cells (expected every cell or the turning points)",
            path.display(),
            total,
            cells.len()
        );
    }
    if n > total {
        bail!(
            "{}: --done {n} is past the end of the plan (it has {total} waypoints; expected at most {total})",
            path.display()
        );
    }
    Ok(n.checked_sub(1).map(|k| index[k]))
}

/// The indices of the first and last cell and of every cell where the heading changes
/// (`WaypointMode::Turns`).
fn turning_points(cells: &[Cell]) -> Vec<usize> {
    let heading =
        |i: usize| -> Option<Heading> { Heading::between(*cells.get(i)?, *cells.get(i + 1)?) };
    (0..cells.len())
        .filter(|&i| i == 0 || i + 1 == cells.len() || heading(i) != heading(i - 1))
        .collect()
}
