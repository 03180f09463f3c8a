//! `boustro plan MAP --robots K`: a team of robots on one map. The starts come from
//! `--start` or `--start-pose` given K times, or are spread over the map; the outputs
//! are the team's: one JSON document with a `robots` array, one picture and one
//! interactive page with a colour per robot, and per-robot waypoint files (`--csv out.csv` writes `out-0.csv`,
//! `out-1.csv`, ...; the same for `--ros-path` and `--geojson`).

use crate::{PlanArgs, check_planner, files, robot, zones};
use anyhow::{Context, Result, bail};
use boustro::output::{
    TeamDocument, path_geojson, plan_waypoints, ros_path_yaml, team_png, team_svg, waypoints_csv,
};
use boustro::team::{TeamOptions, TeamPlan, plan_team, spread_starts};
use boustro::{Cell, Grid, PlanOptions, Zones};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Several starts without `--robots` are an error: a single robot's plan takes one.
pub(crate) fn check_single(args: &PlanArgs) -> Result<()> {
    for (flag, n) in [
        ("--start", args.start.len()),
        ("--start-pose", args.zones.start_pose.len()),
    ] {
        if n > 1 {
            bail!(
                "{flag} is given {n} times but there is one robot (expected one {flag}, or --robots {n} for a team of {n} robots)"
            );
        }
    }
    Ok(())
}

/// The file robot `robot`'s copy of output `path` goes to: `out.csv` becomes
/// `out-0.csv`, `out` becomes `out-0`.
pub(crate) fn robot_file(path: &Path, robot: usize) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}-{robot}.{}", ext.to_string_lossy()),
        None => format!("{stem}-{robot}"),
    };
    path.with_file_name(name)
}

/// The per-robot waypoint outputs asked for: (flag, the file of each robot).
fn robot_outputs(args: &PlanArgs, k: usize) -> Vec<(&'static str, Vec<PathBuf>)> {
    [
        ("--csv", &args.robot.csv),
        ("--ros-path", &args.robot.ros_path),
        ("--geojson", &args.robot.geojson),
    ]
    .into_iter()
    .filter_map(|(flag, p)| {
        p.as_ref()
            .map(|p| (flag, (0..k).map(|i| robot_file(p, i)).collect()))
    })
    .collect()
}

/// Options of a single robot's plan that a team does not take.
fn refuse_unsupported(args: &PlanArgs) -> Result<()> {
    let z = &args.zones;
    let unsupported = [
        ("--region", z.region.is_some()),
        ("--stay-inside", z.stay_inside),
        ("--end", z.end.is_some()),
        ("--end-pose", z.end_pose.is_some()),
    ];
    if let Some((flag, _)) = unsupported.iter().find(|(_, given)| *given) {
        bail!(
            "{flag} is not available with --robots (expected --keepout, --return-home and the outputs --json, --svg, --html, --png, --csv, --ros-path, --geojson, --export-grid)"
        );
    }
    Ok(())
}

pub(crate) fn cmd_plan_team(args: PlanArgs, k: usize) -> Result<()> {
    check_team_args(&args, k)?;
    let map = &args.maps[0];
    let per_robot = robot_outputs(&args, k);
    check_team_files(&args, map, &per_robot)?;

    let t0 = Instant::now();
    let prepared = robot::prepare(map, &args.robot, args.planning.max_cells)?;
    let grid = prepared.grid();
    let zones = args.zones.zones(&prepared)?;
    let label = args.zones.label(map);
    let read_time = t0.elapsed();
    let plan_opts = args.planning.options();
    let spread = args.start.is_empty() && args.zones.start_pose.is_empty();
    let starts = team_starts(&args, k, &prepared, &zones, &label, &plan_opts)?;
    let opts = TeamOptions {
        plan: plan_opts,
        planner: args.planning.planner.clone(),
        keepout: zones.keepout.clone(),
        max_rounds: None,
    };
    let t1 = Instant::now();
    let team = plan_team(grid, &starts, &opts).with_context(|| label.clone())?;
    let plan_time = t1.elapsed();
    let v = team.validate(grid);
    let t2 = Instant::now();
    write_outputs(map, &prepared, &team, &v, &args, &per_robot)?;
    let write_time = t2.elapsed();
    if args.verbose {
        eprintln!(
            "{}: read {:.3} ms, split {:.3} ms, plan {:.3} ms ({} rounds), write {:.3} ms (plan total {:.3} ms)",
            map.display(),
            read_time.as_secs_f64() * 1e3,
            team.timings.split.as_secs_f64() * 1e3,
            team.timings.plan.as_secs_f64() * 1e3,
            team.rounds,
            write_time.as_secs_f64() * 1e3,
            plan_time.as_secs_f64() * 1e3
        );
    }
    if prepared.is_robot_map() || prepared.reduced.is_some() || prepared.meta().is_some() {
        robot::print_summary(&prepared, starts[0]);
    }
    print_summary(map, grid, &team, &v, spread, &prepared, &zones);
    if !v.is_valid() {
        eprintln!("boustro: warning: {}: {}", map.display(), v.summary());
    }
    Ok(())
}

/// Refuse before reading the map what a team cannot take: other than one map, no
/// robots, a single robot's options, starts given neither once per robot nor not at
/// all, an unknown planner.
fn check_team_args(args: &PlanArgs, k: usize) -> Result<()> {
    if args.maps.len() != 1 {
        bail!(
            "--robots plans one map, but {} are given (expected a single map)",
            args.maps.len()
        );
    }
    if k == 0 {
        bail!("--robots 0 (expected at least 1 robot)");
    }
    refuse_unsupported(args)?;
    for (flag, n) in [
        ("--start", args.start.len()),
        ("--start-pose", args.zones.start_pose.len()),
    ] {
        if n != 0 && n != k {
            let times = if n == 1 {
                "once".to_string()
            } else {
                format!("{n} times")
            };
            bail!(
                "--robots {k} but {flag} is given {times} (expected {flag} once per robot, {k} times, or not at all for spread starts)"
            );
        }
    }
    check_planner(&args.planning.planner)
}

/// Every output's folder must be writable, and no output may overwrite an input or
/// another output (the team's files and each robot's).
fn check_team_files(
    args: &PlanArgs,
    map: &Path,
    per_robot: &[(&'static str, Vec<PathBuf>)],
) -> Result<()> {
    let single: Vec<(&str, &Path)> = [
        ("--json", args.json.as_deref()),
        ("--svg", args.svg.as_deref()),
        ("--html", args.html.as_deref()),
        ("--png", args.robot.png.as_deref()),
        ("--export-grid", args.robot.export_grid.as_deref()),
    ]
    .into_iter()
    .filter_map(|(f, p)| p.map(|p| (f, p)))
    .collect();
    for (_, p) in &single {
        files::check_writable(p)?;
    }
    for (_, ps) in per_robot {
        for p in ps {
            files::check_writable(p)?;
        }
    }
    let mut inputs = args.robot.inputs_of(map);
    inputs.extend(args.zones.inputs());
    let mut outputs: Vec<files::Role<'_>> =
        single.iter().map(|(f, p)| (f.to_string(), *p)).collect();
    for (flag, ps) in per_robot {
        for (i, p) in ps.iter().enumerate() {
            outputs.push((format!("{flag} (robot {i})"), p.as_path()));
        }
    }
    files::check_outputs(&inputs, &[], outputs)
}

/// The robots' starts: `--start`, else `--start-pose` (each onto its planned cell), else
/// `k` starts spread over the passable map.
fn team_starts(
    args: &PlanArgs,
    k: usize,
    prepared: &robot::Prepared,
    zones: &Zones,
    label: &str,
    plan_opts: &PlanOptions,
) -> Result<Vec<Cell>> {
    Ok(if !args.start.is_empty() {
        args.start.clone()
    } else if !args.zones.start_pose.is_empty() {
        let mut v = Vec::new();
        for (i, &(x, y)) in args.zones.start_pose.iter().enumerate() {
            v.push(
                zones::pose_cell(prepared, zones, x, y, "--start-pose", label)
                    .with_context(|| format!("robot {i}"))?,
            );
        }
        v
    } else {
        let passable = zones.passable(prepared.grid());
        spread_starts(&passable, k, plan_opts.connectivity).with_context(|| label.to_string())?
    })
}

fn write_outputs(
    map: &Path,
    prepared: &robot::Prepared,
    team: &TeamPlan,
    v: &boustro::metrics::TeamValidation,
    args: &PlanArgs,
    per_robot: &[(&'static str, Vec<PathBuf>)],
) -> Result<()> {
    let grid = prepared.grid();
    let meta = prepared.meta();
    let mode = args.robot.waypoint_mode();
    if args.json.is_some() || args.html.is_some() {
        let mut doc = TeamDocument::new(grid, team, v, meta.as_ref().map(|m| (m, mode)));
        doc.map_file = std::fs::canonicalize(map)
            .or_else(|_| std::path::absolute(map))
            .ok()
            .map(|p| p.display().to_string());
        if let Some(out) = &args.json {
            files::write_atomic_with(out, |w| doc.write_json(w))?;
        }
        if let Some(out) = &args.html {
            let page =
                crate::view::team_page(&doc, Some(grid), &map.display().to_string(), u64::MAX)
                    .with_context(|| map.display().to_string())?;
            files::write_atomic(out, page.as_bytes())?;
        }
    }
    if let Some(out) = &args.svg {
        let title = format!(
            "{} — {} robots, {} planner",
            map.display(),
            team.robots.len(),
            team.options.planner
        );
        files::write_atomic(out, team_svg(grid, team, Some(&title)).as_bytes())?;
    }
    if let Some(out) = &args.robot.png {
        let png = team_png(grid, team)
            .map_err(|e| anyhow::anyhow!("cannot encode {}: {e}", out.display()))?;
        files::write_atomic(out, &png)?;
    }
    if let Some(out) = &args.robot.export_grid {
        files::write_atomic(out, boustro::grid::io::to_movingai(grid).as_bytes())?;
    }
    if per_robot.is_empty() {
        return Ok(());
    }
    let Some(meta) = meta else {
        // robot::prepare refused this already
        bail!("waypoint outputs need map coordinates (give --resolution METERS)");
    };
    for (i, p) in team.robots.iter().enumerate() {
        let wps = plan_waypoints(grid, p, &meta, mode);
        for (flag, files_of) in per_robot {
            let text = match *flag {
                "--csv" => waypoints_csv(&wps),
                "--ros-path" => ros_path_yaml(&wps, "map"),
                _ => path_geojson(&wps),
            };
            files::write_atomic(&files_of[i], text.as_bytes())?;
        }
    }
    Ok(())
}

fn print_summary(
    map: &Path,
    grid: &Grid,
    team: &TeamPlan,
    v: &boustro::metrics::TeamValidation,
    spread: bool,
    prepared: &robot::Prepared,
    zones: &Zones,
) {
    let k = team.robots.len();
    out!(
        "map         {} ({} x {}, {} free, {} obstacle)",
        map.display(),
        grid.rows(),
        grid.cols(),
        grid.free_count(),
        grid.obstacle_count()
    );
    out!(
        "robots      {k} ({}, {}-connected), starts {}{}",
        team.options.planner,
        team.options.plan.connectivity,
        if spread {
            "spread over the largest free area"
        } else {
            "given"
        },
        if team.options.plan.return_home {
            ", each back home at the end"
        } else {
            ""
        }
    );
    if let Some(limit) = team.options.plan.max_seconds {
        let cut = team
            .robots
            .iter()
            .filter(|p| p.timings.time_limit_reached)
            .count();
        out!(
            "time limit  {limit} s: {}",
            if team.timings.time_limit_reached && cut > 0 {
                format!(
                    "reached, {cut} of {k} walks' searches were cut short (another run may give other walks)"
                )
            } else if team.timings.time_limit_reached {
                "reached, the planning rounds stopped early (another run may give other walks)"
                    .to_string()
            } else {
                "not reached (nothing was cut short)".to_string()
            }
        );
    }
    let meta = prepared.meta();
    let longest = (0..k).max_by(|&a, &b| {
        team.robots[a]
            .length()
            .total_cmp(&team.robots[b].length())
            .then(b.cmp(&a))
    });
    for (i, p) in team.robots.iter().enumerate() {
        let (cover, transit) = p.cover_and_transit_lengths(grid);
        let pose = meta
            .map(|m| {
                let (x, y) = m.cell_centre(grid.rows(), p.path.start);
                format!(" (x {x:.3} m, y {y:.3} m)")
            })
            .unwrap_or_default();
        out!(
            "robot {i:<5} start {}{pose}: length {:.3} over {} steps, {} cells (cover {cover:.3}, transit {transit:.3}), {} turns",
            p.path.start,
            p.length(),
            p.path.cells.len().saturating_sub(1),
            team.split.sizes[i],
            boustro::metrics::turns(&p.path.cells).0
        );
    }
    let b = team.bound;
    let makespan = team.makespan();
    out!(
        "makespan    {makespan:.3} (robot {}); lower bound {} (cells term {}, distance term {:.3}); makespan / bound {:.3}",
        longest.unwrap_or(0),
        fmt_number(b.value),
        fmt_number(b.cells_term),
        b.distance_term,
        if b.value > 0.0 {
            makespan / b.value
        } else {
            1.0
        }
    );
    let n_minus_k = b.cells.saturating_sub(k) as f64;
    out!(
        "total       {:.3} over {k} walks; total / (N - K) {:.3} with N = {} cells to cover",
        team.total_length(),
        if n_minus_k > 0.0 {
            team.total_length() / n_minus_k
        } else {
            1.0
        },
        b.cells
    );
    if let Some(keepout) = &zones.keepout {
        let n = (0..grid.len())
            .filter(|&i| keepout[i] && grid.is_free_index(i))
            .count();
        out!("zones       keep-out {n} free planned cells (never entered)");
    }
    if !team.unreachable.is_empty() {
        out!(
            "unreachable {} free cells no start can reach",
            team.unreachable.len()
        );
    }
    out!("validator   {}", v.summary());
}

/// A bound that is a whole number without decimals, else with three.
fn fmt_number(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.3}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn robot_files_are_numbered_before_the_extension() {
        assert_eq!(
            robot_file(Path::new("out/path.csv"), 0),
            PathBuf::from("out/path-0.csv")
        );
        assert_eq!(robot_file(Path::new("path"), 12), PathBuf::from("path-12"));
    }
}
