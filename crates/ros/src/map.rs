//! A `nav_msgs/OccupancyGrid` as the map the planner takes: classified by map_server's
//! thresholds as the ROS YAML loader of `boustro-io` classifies pixels, then prepared
//! (reduced to the tool's size, inflated) by the same library calls as
//! `boustro_io::prepare`.

use crate::msg::OccupancyGrid;
use boustro::robot::{
    CellCounts, Format, LoadError, LoadedMap, MapMeta, PartialCells, PrepareOptions, Prepared,
    UnknownCells, prepare_loaded,
};
use boustro::{Cell, Grid};
use std::path::Path;

/// How occupancy values become free, occupied and unknown cells. An OccupancyGrid
/// carries occupancy `p` in percent (`-1` unknown); as in the YAML loader, a cell is
/// occupied if `p > occupied_thresh`, free if `p < free_thresh`, unknown otherwise. Nav2's
/// map_server publishes a trinary map as 0, 100 and -1, which any thresholds in (0, 1)
/// classify as it did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// Above this (0-1) a cell is occupied (map_server's default 0.65).
    pub occupied: f64,
    /// Below this (0-1) a cell is free (map_server's default 0.25).
    pub free: f64,
    /// What unknown cells become (`--unknown`).
    pub unknown: UnknownCells,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            occupied: 0.65,
            free: 0.25,
            unknown: UnknownCells::Obstacle,
        }
    }
}

/// Why an OccupancyGrid cannot be planned on.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// `data` does not hold `width x height` values.
    #[error(
        "the OccupancyGrid has {got} values for {width} x {height} cells (expected width x height values)"
    )]
    Size {
        /// Values in `data`.
        got: usize,
        /// `info.width`.
        width: u32,
        /// `info.height`.
        height: u32,
    },
    /// The resolution is not a positive number.
    #[error("the OccupancyGrid's resolution is {0} (expected metres per cell above 0)")]
    Resolution(f32),
    /// The origin is not finite.
    #[error("the OccupancyGrid's origin is not finite (expected a pose in metres)")]
    Origin,
    /// The thresholds are out of order or range.
    #[error("thresholds free {free} and occupied {occupied} (expected 0 <= free <= occupied <= 1)")]
    Thresholds {
        /// The free threshold.
        free: f64,
        /// The occupied threshold.
        occupied: f64,
    },
    /// Reading or reducing the map failed (too large, a bad tool size, ...).
    #[error(transparent)]
    Load(#[from] LoadError),
}

/// The resolution of a map message as the decimal a YAML would have held: `resolution`
/// is a float32 on the wire (0.05 arrives as 0.0500000007...), and the shortest decimal
/// that is the same float32 is what map_server read from its YAML.
pub fn resolution_of(resolution: f32) -> f64 {
    resolution.to_string().parse().unwrap_or(resolution as f64)
}

/// The map in `msg` as `boustro-io` reads a ROS map: the grid (its first row the top
/// one, as in the map image), the map frame (origin x, y and the yaw of the origin's
/// quaternion) and the counts of free, occupied and unknown cells. At most `max_cells`
/// cells.
///
/// ```
/// use boustro_ros::map::{loaded_map, Thresholds};
/// use boustro_ros::msg::OccupancyGrid;
/// let mut m = OccupancyGrid::default();
/// (m.info.width, m.info.height, m.info.resolution) = (3, 2, 0.5);
/// // the bottom row first: free, occupied, unknown; then the top row, all free
/// m.data = vec![0, 100, -1, 0, 0, 0];
/// let map = loaded_map(&m, &Thresholds::default(), 100).unwrap();
/// assert_eq!(map.grid.to_ascii(), "...\n.##\n");
/// assert_eq!((map.counts.free, map.counts.occupied, map.counts.unknown), (4, 1, 1));
/// ```
pub fn loaded_map(
    msg: &OccupancyGrid,
    th: &Thresholds,
    max_cells: u64,
) -> Result<LoadedMap, MapError> {
    let (w, h) = (msg.info.width, msg.info.height);
    let cells = w as u64 * h as u64;
    if msg.data.len() as u64 != cells {
        return Err(MapError::Size {
            got: msg.data.len(),
            width: w,
            height: h,
        });
    }
    let res = msg.info.resolution;
    if !(res.is_finite() && res > 0.0) {
        return Err(MapError::Resolution(res));
    }
    let o = &msg.info.origin;
    let yaw = o.orientation.yaw();
    if !(o.position.x.is_finite() && o.position.y.is_finite() && yaw.is_finite()) {
        return Err(MapError::Origin);
    }
    if !(0.0 <= th.free && th.free <= th.occupied && th.occupied <= 1.0) {
        return Err(MapError::Thresholds {
            free: th.free,
            occupied: th.occupied,
        });
    }
    let mut grid = Grid::try_new(h as u64, w as u64, max_cells).map_err(|e| {
        LoadError::BadOption(format!(
            "the OccupancyGrid of {w} x {h} cells: {e} (expected at most {max_cells} cells: give --max-cells)"
        ))
    })?;
    let mut counts = CellCounts::default();
    let cols = w.max(1) as usize;
    for (i, &v) in msg.data.iter().enumerate() {
        let free = if v < 0 {
            counts.unknown += 1;
            th.unknown == UnknownCells::Free
        } else {
            let p = f64::from(v) / 100.0;
            if p > th.occupied {
                counts.occupied += 1;
                false
            } else if p < th.free {
                counts.free += 1;
                true
            } else {
                counts.unknown += 1;
                th.unknown == UnknownCells::Free
            }
        };
        if free {
            // the message's row 0 is the bottom row, the grid's the top one
            let row = h - 1 - (i / cols) as u32;
            grid.set_free(Cell::new(row, (i % cols) as u32), true);
        }
    }
    Ok(LoadedMap {
        grid,
        meta: Some(MapMeta::new(
            resolution_of(res),
            [o.position.x, o.position.y, yaw],
        )),
        format: Format::Ros,
        counts,
        ros: None,
    })
}

/// How a map is reduced for a request: the robot-map options of `boustro plan`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reduction {
    /// The tool's width in metres (`--tool-size`); `None`: one map cell.
    pub tool_size_m: Option<f64>,
    /// The clearance kept from obstacles, metres (`--inflate`).
    pub inflate_m: Option<f64>,
    /// The rule for planned cells with blocked map cells (`--partial-cells`).
    pub partial_cells: Option<PartialCells>,
}

/// The map ready to plan on, by `boustro_io::prepare_loaded` (what `boustro plan` does
/// after reading a map): a reduction when a tool size, inflation or partial-cells rule
/// is given.
///
/// ```
/// use boustro_ros::map::{loaded_map, prepared, Reduction, Thresholds};
/// use boustro_ros::msg::OccupancyGrid;
/// let mut m = OccupancyGrid::default();
/// (m.info.width, m.info.height, m.info.resolution) = (4, 2, 0.1);
/// m.data = vec![0; 8];
/// let map = loaded_map(&m, &Thresholds::default(), 100).unwrap();
/// let r = Reduction { tool_size_m: Some(0.2), ..Default::default() };
/// assert_eq!(prepared(map, &r).unwrap().grid().to_ascii(), "..\n");
/// ```
pub fn prepared(fine: LoadedMap, r: &Reduction) -> Result<Prepared, MapError> {
    let opts = PrepareOptions {
        tool_size_m: r.tool_size_m,
        inflate_m: r.inflate_m,
        partial_cells: r.partial_cells,
        ..Default::default()
    };
    Ok(prepare_loaded(fine, Path::new("/map"), &opts)?)
}
