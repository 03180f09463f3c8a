//! Robot maps on the command line: reading ROS and image maps, reducing them to the
//! tool's size, and writing waypoints, CSV, ROS paths, GeoJSON, PNG and the planned grid.

use crate::files;
use anyhow::{Result, bail};
use boustro::Grid;
use boustro::grid::io::to_movingai;
use boustro::output::{
    PngOptions, WaypointMode, path_geojson, plan_png, plan_waypoints, ros_path_yaml, waypoints_csv,
};
pub use boustro::robot::Prepared;
use boustro::robot::{
    Format, LoadError, LoadOptions, PartialCells, PrepareOptions, UnknownCells, load,
};
use clap::ValueEnum;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum FormatArg {
    /// ROS map_server YAML plus its PGM/PNG image.
    Ros,
    /// Plain PNG or PGM image.
    Image,
    /// Moving AI .map.
    Movingai,
    /// ASCII rows of '.' and '#'.
    Ascii,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum UnknownArg {
    /// Unknown cells are blocked.
    Obstacle,
    /// Unknown cells are free.
    Free,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum PartialArg {
    /// A coarse cell is free only if all its fine cells are (the default).
    All,
    /// Free if more than half of its fine cells are: the tool may overlap obstacles.
    Majority,
    /// Free if any fine cell is: the tool overlaps obstacles; not for driving.
    Any,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum WaypointsArg {
    /// Every cell of the path.
    All,
    /// Only the start, the end and the cells where the heading changes.
    Turns,
}

/// Options of `plan` for robot maps (flattened into its arguments).
#[derive(clap::Args, Debug)]
#[command(next_help_heading = "Robot maps")]
pub struct RobotArgs {
    /// Read the map as this format instead of choosing by extension
    /// (.yaml/.yml ROS, .png/.pgm image, .map Moving AI, .txt ASCII).
    #[arg(long, value_enum)]
    pub format: Option<FormatArg>,
    /// What unknown cells of a ROS map (or transparent pixels of an image) become.
    #[arg(long, value_enum, default_value = "obstacle")]
    pub unknown: UnknownArg,
    /// Plain images: a pixel is free if its grey value is at least this [default: 250].
    #[arg(long, value_name = "GREY")]
    pub free_threshold: Option<u8>,
    /// Metres per cell for maps that carry none (images, .map, ASCII); gives them a map
    /// frame with origin (0, 0).
    #[arg(long, value_name = "METERS")]
    pub resolution: Option<f64>,
    /// Plan for a square tool this wide: each planned cell is k x k map cells with
    /// k = floor(tool / resolution).
    #[arg(long, value_name = "METERS", conflicts_with = "tool_cells")]
    pub tool_size: Option<f64>,
    /// Plan for a tool K map cells wide (no resolution needed).
    #[arg(long, value_name = "K")]
    pub tool_cells: Option<u32>,
    /// Relax the reduction: a coarse cell with blocked fine cells is free by this rule
    /// (alone: majority; put it after the map file or give the rule).
    #[arg(long, value_enum, value_name = "RULE", num_args = 0..=1, default_missing_value = "majority")]
    pub partial_cells: Option<PartialArg>,
    /// Keep this clearance from obstacles: map cells within it are blocked before the
    /// reduction.
    #[arg(long, value_name = "METERS")]
    pub inflate: Option<f64>,
    /// Write the grid actually planned on (after reduction and inflation) as a Moving AI
    /// map; path cells in --json are cells of this grid.
    #[arg(long, value_name = "FILE.map")]
    pub export_grid: Option<PathBuf>,
    /// Waypoints in --json, --csv, --ros-path and --geojson: every cell or only turning
    /// points.
    #[arg(long, value_enum, default_value = "all")]
    pub waypoints: WaypointsArg,
    /// Write the waypoints as CSV (x,y,yaw in metres and radians, map frame).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the waypoints as a nav_msgs/Path YAML (frame_id map) for a ROS 2 node.
    #[arg(long, value_name = "FILE")]
    pub ros_path: Option<PathBuf>,
    /// Write the path as a GeoJSON LineString in map coordinates (metres).
    #[arg(long, value_name = "FILE")]
    pub geojson: Option<PathBuf>,
    /// Draw the plan as PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

impl RobotArgs {
    /// Every output file asked for, with its flag.
    pub fn named_outputs(&self) -> Vec<(String, &Path)> {
        [
            ("--export-grid", &self.export_grid),
            ("--csv", &self.csv),
            ("--ros-path", &self.ros_path),
            ("--geojson", &self.geojson),
            ("--png", &self.png),
        ]
        .into_iter()
        .filter_map(|(n, p)| p.as_deref().map(|p| (n.to_string(), p)))
        .collect()
    }

    /// The files reading `map` takes in, each with what it is: the map itself and, for a
    /// ROS map, the image its YAML names (when the YAML can be read; a YAML that cannot is reported by the
    /// reader).
    pub fn inputs_of(&self, map: &Path) -> Vec<(String, PathBuf)> {
        let mut files = vec![(format!("the map {}", map.display()), map.to_path_buf())];
        let ros = match self.format {
            Some(f) => matches!(f, FormatArg::Ros),
            None => Format::from_path(map) == Some(Format::Ros),
        };
        if ros
            && let Ok(text) = std::fs::read_to_string(map)
            && let Ok(info) = boustro::robot::ros::parse_ros_yaml(&text, map)
        {
            let what = format!(
                "the image {} of the map {}",
                info.image.display(),
                map.display()
            );
            files.push((what, info.image));
        }
        files
    }

    /// Every output file asked for.
    pub fn outputs(&self) -> Vec<&PathBuf> {
        [
            &self.export_grid,
            &self.csv,
            &self.ros_path,
            &self.geojson,
            &self.png,
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    fn waypoint_outputs(&self) -> Vec<(&'static str, &PathBuf)> {
        [
            ("--csv", &self.csv),
            ("--ros-path", &self.ros_path),
            ("--geojson", &self.geojson),
        ]
        .into_iter()
        .filter_map(|(n, p)| p.as_ref().map(|p| (n, p)))
        .collect()
    }

    pub fn waypoint_mode(&self) -> WaypointMode {
        match self.waypoints {
            WaypointsArg::All => WaypointMode::All,
            WaypointsArg::Turns => WaypointMode::Turns,
        }
    }

    fn prepare_options(&self, max_cells: u64) -> PrepareOptions {
        PrepareOptions {
            format: self.format.map(|f| match f {
                FormatArg::Ros => Format::Ros,
                FormatArg::Image => Format::Image,
                FormatArg::Movingai => Format::MovingAi,
                FormatArg::Ascii => Format::Ascii,
            }),
            unknown: match self.unknown {
                UnknownArg::Obstacle => UnknownCells::Obstacle,
                UnknownArg::Free => UnknownCells::Free,
            },
            free_threshold: self.free_threshold,
            resolution_m: self.resolution,
            tool_size_m: self.tool_size,
            tool_cells: self.tool_cells,
            partial_cells: self.partial_cells.map(|p| match p {
                PartialArg::All => PartialCells::All,
                PartialArg::Majority => PartialCells::Majority,
                PartialArg::Any => PartialCells::Any,
            }),
            inflate_m: self.inflate,
            max_cells,
        }
    }
}

/// Read a map of any format with default options (for `route` and `stats`).
pub fn load_grid(path: &Path, max_cells: u64) -> Result<Grid> {
    let opts = LoadOptions {
        max_cells,
        ..LoadOptions::default()
    };
    Ok(load(path, &opts).map_err(load_error)?.grid)
}

/// A reader error as the command line reports it: a map refused for its size names the
/// option that raises the limit.
fn load_error(e: LoadError) -> anyhow::Error {
    let size = match &e {
        LoadError::TooLarge {
            path,
            rows,
            cols,
            limit,
        } => Some((path, rows, cols, limit)),
        _ => None,
    };
    match size {
        Some((path, rows, cols, limit)) => anyhow::anyhow!(
            "{}: {rows} rows x {cols} columns exceeds --max-cells {limit} (expected at most {limit} cells; raise --max-cells if this map is intended)",
            path.display()
        ),
        None => e.into(),
    }
}

/// Read `path` and reduce it as the options ask ([`boustro::robot::prepare`]), checking
/// every option against the map before any planning (the waypoint outputs need a frame).
pub fn prepare(path: &Path, args: &RobotArgs, max_cells: u64) -> Result<Prepared> {
    let prepared =
        boustro::robot::prepare(path, &args.prepare_options(max_cells)).map_err(load_error)?;
    for (flag, _) in args.waypoint_outputs() {
        prepared.frame_for(path, flag)?;
    }
    Ok(prepared)
}

/// Lines for the plan summary about how the map was read and reduced.
pub fn print_summary(p: &Prepared, start: boustro::Cell) {
    let f = &p.fine;
    let c = f.counts;
    let read = match &f.ros {
        Some(info) => format!(
            "ROS map_server ({}, negate {}, occupied_thresh {}, free_thresh {})",
            info.mode.name(),
            u8::from(info.negate),
            info.occupied_thresh,
            info.free_thresh
        ),
        None => f.format.name().to_string(),
    };
    let res = f
        .meta
        .map(|m| format!(" of {} m", m.resolution_m))
        .unwrap_or_default();
    let unknown = if c.unknown > 0 {
        format!(", {} unknown", c.unknown)
    } else {
        String::new()
    };
    out!(
        "read        {read}: {} x {} cells{res}; {} free, {} occupied{unknown}",
        f.grid.rows(),
        f.grid.cols(),
        c.free,
        c.occupied
    );
    if let Some(r) = &p.reduced {
        let tool = match (p.tool_m, f.meta) {
            (Some(m), Some(meta)) => format!(
                "tool {m} m = {k} x {k} cells of {} m",
                meta.resolution_m,
                k = r.tool_cells
            ),
            _ => format!("tool {k} x {k} cells", k = r.tool_cells),
        };
        let area = |cells: usize| -> String {
            match f.meta {
                Some(m) => format!("{cells} cells, {:.2} m²", cells as f64 * m.cell_area_m2()),
                None => format!("{cells} cells"),
            }
        };
        let pct = if r.fine_free > 0 {
            100.0 * r.uncoverable as f64 / r.fine_free as f64
        } else {
            0.0
        };
        out!(
            "reduction   {tool}; planned on {} x {} cells ({} free){}",
            r.grid.rows(),
            r.grid.cols(),
            r.grid.free_count(),
            if r.inflated > 0 {
                format!("; inflation blocked {}", area(r.inflated))
            } else {
                String::new()
            }
        );
        let (lost, total) = match f.meta {
            Some(m) => (
                format!("{:.2} m²", r.uncoverable as f64 * m.cell_area_m2()),
                format!("{:.2} m²", r.fine_free as f64 * m.cell_area_m2()),
            ),
            None => (
                format!("{} cells", r.uncoverable),
                format!("{} cells", r.fine_free),
            ),
        };
        out!(
            "uncoverable {lost} of {total} free ({pct:.1} %, {} of {} map cells) lies in no free planned cell",
            r.uncoverable,
            r.fine_free
        );
    }
    if let Some(m) = p.meta() {
        let (x, y) = m.cell_centre(p.grid().rows(), start);
        out!(
            "map frame   {} m per planned cell, origin ({}, {}, {}); start at x {x:.3} m, y {y:.3} m",
            m.resolution_m,
            m.origin[0],
            m.origin[1],
            m.origin[2]
        );
    }
}

/// Write the robot outputs asked for (all atomically).
pub fn write_outputs(p: &Prepared, plan: &boustro::Plan, args: &RobotArgs) -> Result<()> {
    let grid = p.grid();
    if let Some(out) = &args.export_grid {
        files::write_atomic(out, to_movingai(grid).as_bytes())?;
    }
    if let Some(out) = &args.png {
        let png = plan_png(grid, plan, &PngOptions::default())
            .map_err(|e| anyhow::anyhow!("cannot encode {}: {e}", out.display()))?;
        files::write_atomic(out, &png)?;
    }
    let outs = args.waypoint_outputs();
    if outs.is_empty() {
        return Ok(());
    }
    let Some(meta) = p.meta() else {
        // prepare() refused this already
        bail!("waypoint outputs need map coordinates (give --resolution METERS)");
    };
    let wps = plan_waypoints(grid, plan, &meta, args.waypoint_mode());
    for (flag, out) in outs {
        let text = match flag {
            "--csv" => waypoints_csv(&wps),
            "--ros-path" => ros_path_yaml(&wps, "map"),
            _ => path_geojson(&wps),
        };
        files::write_atomic(out, text.as_bytes())?;
    }
    Ok(())
}
