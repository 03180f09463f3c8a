//! A map ready to plan on: read ([`load`]), checked against the options, reduced to the
//! tool's size ([`reduce`]); and the planned cell for a map-frame pose ([`pose_cell`]).
//! The command line (`boustro plan` and its robot options) and the Python package
//! (`boustro.load_map`) both prepare maps here, so they read the same map the same way.

use crate::reduce::{inflate_cells_for, reduce, tool_cells_for};
use crate::{Format, LoadError, LoadOptions, LoadedMap, MapMeta, PartialCells, ReduceOptions};
use crate::{Reduced, UnknownCells, load};
use boustro_grid::{Cell, Grid};
use std::path::Path;

/// How [`prepare`] reads and reduces a map: the robot-map options of `boustro plan`.
/// Error messages name the options by their command-line flags (`--tool-size`).
///
/// ```
/// use boustro_io::{PrepareOptions, PartialCells};
/// let opts = PrepareOptions { tool_cells: Some(2), partial_cells: Some(PartialCells::Majority), ..Default::default() };
/// assert_eq!(opts.load_options().max_cells, PrepareOptions::default().max_cells);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PrepareOptions {
    /// Read as this format instead of choosing by extension (`--format`).
    pub format: Option<Format>,
    /// What unknown cells become (`--unknown`).
    pub unknown: UnknownCells,
    /// Plain images: the grey value from which a pixel is free (`--free-threshold`);
    /// `None`: [`LoadOptions::DEFAULT_FREE_THRESHOLD`]. Refused for a ROS map.
    pub free_threshold: Option<u8>,
    /// Metres per cell for a map without a frame (`--resolution`). Refused for a ROS map.
    pub resolution_m: Option<f64>,
    /// The tool's width in metres (`--tool-size`); used instead of `tool_cells` when both
    /// are given (the command line refuses both).
    pub tool_size_m: Option<f64>,
    /// The tool's width in map cells (`--tool-cells`).
    pub tool_cells: Option<u32>,
    /// The rule for planned cells with blocked map cells (`--partial-cells`); given, it
    /// asks for a reduction even with a tool of one cell.
    pub partial_cells: Option<PartialCells>,
    /// The clearance kept from obstacles, in metres (`--inflate`).
    pub inflate_m: Option<f64>,
    /// The largest map read, in cells (`--max-cells`).
    pub max_cells: u64,
}

impl Default for PrepareOptions {
    fn default() -> Self {
        let load = LoadOptions::default();
        PrepareOptions {
            format: load.format,
            unknown: load.unknown,
            free_threshold: None,
            resolution_m: None,
            tool_size_m: None,
            tool_cells: None,
            partial_cells: None,
            inflate_m: None,
            max_cells: load.max_cells,
        }
    }
}

impl PrepareOptions {
    /// The options of [`load`] these give.
    ///
    /// ```
    /// use boustro_io::{LoadOptions, PrepareOptions};
    /// let opts = PrepareOptions { free_threshold: Some(200), ..Default::default() };
    /// assert_eq!(opts.load_options().free_threshold, 200);
    /// let default = PrepareOptions::default().load_options();
    /// assert_eq!(default.free_threshold, LoadOptions::DEFAULT_FREE_THRESHOLD);
    /// ```
    pub fn load_options(&self) -> LoadOptions {
        LoadOptions {
            format: self.format,
            unknown: self.unknown,
            free_threshold: self
                .free_threshold
                .unwrap_or(LoadOptions::DEFAULT_FREE_THRESHOLD),
            resolution_m: self.resolution_m,
            max_cells: self.max_cells,
        }
    }
}

/// A map read and reduced, ready to plan on (made by [`prepare`]).
///
/// ```
/// use boustro_io::{prepare, PrepareOptions};
/// let dir = std::env::temp_dir().join(format!("boustro-io-prepared-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// std::fs::write(dir.join("room.txt"), "....\n....\n").unwrap();
/// let p = prepare(&dir.join("room.txt"), &PrepareOptions::default()).unwrap();
/// // no reduction asked for: the grid planned on is the grid as read
/// assert!(p.reduced.is_none() && p.meta().is_none() && !p.is_robot_map());
/// assert_eq!((p.grid().rows(), p.grid().cols()), (2, 4));
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Debug)]
pub struct Prepared {
    /// The map as read.
    pub fine: LoadedMap,
    /// The reduction, if a tool size, inflation or a partial-cells rule was asked for.
    pub reduced: Option<Reduced>,
    /// The tool width asked for in metres, if given that way.
    pub tool_m: Option<f64>,
}

impl Prepared {
    /// The grid to plan on.
    ///
    /// ```
    /// use boustro_io::{prepare, PrepareOptions};
    /// let dir = std::env::temp_dir().join(format!("boustro-io-grid-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir).unwrap();
    /// std::fs::write(dir.join("room.txt"), "....\n....\n").unwrap();
    /// let opts = PrepareOptions { tool_cells: Some(2), ..Default::default() };
    /// let p = prepare(&dir.join("room.txt"), &opts).unwrap();
    /// assert_eq!((p.grid().rows(), p.grid().cols()), (1, 2));
    /// std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn grid(&self) -> &Grid {
        match &self.reduced {
            Some(r) => &r.grid,
            None => &self.fine.grid,
        }
    }

    /// The map frame of the grid planned on.
    ///
    /// ```
    /// use boustro_io::{prepare, PrepareOptions};
    /// let dir = std::env::temp_dir().join(format!("boustro-io-meta-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir).unwrap();
    /// std::fs::write(dir.join("room.txt"), "....\n....\n").unwrap();
    /// let opts = PrepareOptions { resolution_m: Some(0.1), tool_size_m: Some(0.2), ..Default::default() };
    /// let p = prepare(&dir.join("room.txt"), &opts).unwrap();
    /// assert!((p.meta().unwrap().resolution_m - 0.2).abs() < 1e-12);
    /// std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn meta(&self) -> Option<MapMeta> {
        match &self.reduced {
            Some(r) => r.meta,
            None => self.fine.meta,
        }
    }

    /// True for ROS and image maps, whose default start is in the largest free area.
    ///
    /// ```
    /// use boustro_io::{prepare, PrepareOptions};
    /// let dir = std::env::temp_dir().join(format!("boustro-io-robot-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir).unwrap();
    /// std::fs::write(dir.join("room.pgm"), b"P2\n2 1\n255\n254 254\n").unwrap();
    /// assert!(prepare(&dir.join("room.pgm"), &PrepareOptions::default()).unwrap().is_robot_map());
    /// std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn is_robot_map(&self) -> bool {
        matches!(self.fine.format, Format::Ros | Format::Image)
    }

    /// The map frame of the map as read, for `what` (an option, such as `--csv`) that
    /// needs map coordinates; `path` names the map in the error.
    ///
    /// ```
    /// use boustro_io::{prepare, PrepareOptions};
    /// let dir = std::env::temp_dir().join(format!("boustro-io-frame-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir).unwrap();
    /// let map = dir.join("room.txt");
    /// std::fs::write(&map, "..\n").unwrap();
    /// let p = prepare(&map, &PrepareOptions::default()).unwrap();
    /// let e = p.frame_for(&map, "--csv").unwrap_err().to_string();
    /// assert!(e.contains("--csv needs map coordinates") && e.contains("give --resolution"));
    /// std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn frame_for(&self, path: &Path, what: &str) -> Result<MapMeta, LoadError> {
        frame_for(&self.fine, path, what)
    }

    /// The planned cell for the map-frame position `(x, y)`, by [`pose_cell`]'s rule;
    /// `allowed(i)` says whether the robot may be in the free planned cell of index `i`
    /// (outside every keep-out area, for example).
    ///
    /// ```
    /// use boustro_io::{prepare, PrepareOptions};
    /// use boustro_grid::Cell;
    /// let dir = std::env::temp_dir().join(format!("boustro-io-pose-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir).unwrap();
    /// std::fs::write(dir.join("room.txt"), "....\n....\n").unwrap();
    /// let opts = PrepareOptions { resolution_m: Some(0.5), ..Default::default() };
    /// let p = prepare(&dir.join("room.txt"), &opts).unwrap();
    /// // x 1.2 m is column 2, y 0.2 m the bottom row
    /// assert_eq!(p.pose_cell(|_| true, 1.2, 0.2).unwrap(), Cell::new(1, 2));
    /// std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn pose_cell(
        &self,
        allowed: impl Fn(usize) -> bool,
        x: f64,
        y: f64,
    ) -> Result<Cell, PoseError> {
        pose_cell(
            &self.fine.grid,
            self.fine.meta.as_ref(),
            self.reduced.as_ref(),
            allowed,
            x,
            y,
        )
    }
}

fn frame_for(fine: &LoadedMap, path: &Path, what: &str) -> Result<MapMeta, LoadError> {
    fine.meta.ok_or_else(|| {
        LoadError::BadOption(format!(
            "{}: {what} needs map coordinates, but this {} map has no resolution (expected a map with a frame: give --resolution METERS)",
            path.display(),
            fine.format.name()
        ))
    })
}

/// Read `path` and reduce it as `opts` ask, checking every option against the map before
/// any planning: no `resolution_m` or `free_threshold` for a ROS map (its YAML gives
/// them), a frame for a tool size or inflation in metres, a tool of at least one cell.
/// A reduction is made when a tool size, inflation or partial-cells rule is given.
///
/// ```
/// use boustro_io::{prepare, PrepareOptions};
/// let dir = std::env::temp_dir().join(format!("boustro-io-prepare-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let map = dir.join("room.txt");
/// std::fs::write(&map, "....\n...#\n").unwrap();
/// let opts = PrepareOptions { tool_cells: Some(2), ..Default::default() };
/// let p = prepare(&map, &opts).unwrap();
/// assert_eq!(p.grid().to_ascii(), ".#\n");
/// assert_eq!(p.reduced.as_ref().unwrap().uncoverable, 3);
/// // a tool size in metres needs a map frame
/// let opts = PrepareOptions { tool_size_m: Some(0.5), ..Default::default() };
/// let e = prepare(&map, &opts).unwrap_err().to_string();
/// assert!(e.contains("--tool-size needs map coordinates"), "{e}");
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn prepare(path: &Path, opts: &PrepareOptions) -> Result<Prepared, LoadError> {
    let fine = load(path, &opts.load_options())?;
    prepare_loaded(fine, path, opts)
}

/// [`prepare`] for a map already read (from a ROS message, say): the options checked
/// against it and the reduction made; `path` names the map in messages. The options
/// that only steer reading (`format`, `unknown`, `max_cells`) are not used.
///
/// ```
/// use boustro_io::{load, prepare_loaded, LoadOptions, PrepareOptions};
/// let dir = std::env::temp_dir().join(format!("boustro-io-loaded-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("room.txt");
/// std::fs::write(&path, "....\n....\n").unwrap();
/// let fine = load(&path, &LoadOptions::default()).unwrap();
/// let opts = PrepareOptions { tool_cells: Some(2), ..Default::default() };
/// let p = prepare_loaded(fine, &path, &opts).unwrap();
/// assert_eq!((p.grid().rows(), p.grid().cols()), (1, 2));
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn prepare_loaded(
    fine: LoadedMap,
    path: &Path,
    opts: &PrepareOptions,
) -> Result<Prepared, LoadError> {
    if fine.format == Format::Ros {
        if opts.resolution_m.is_some() {
            return Err(LoadError::BadOption(format!(
                "{}: --resolution is for maps without one; a ROS map's resolution comes from its YAML (expected no --resolution with a ROS map)",
                path.display()
            )));
        }
        if opts.free_threshold.is_some() {
            return Err(LoadError::BadOption(format!(
                "{}: --free-threshold is for plain images; a ROS map's thresholds come from its YAML (expected free_thresh and occupied_thresh in the YAML, not --free-threshold)",
                path.display()
            )));
        }
    }
    let tool_cells = match (opts.tool_size_m, opts.tool_cells) {
        (Some(m), _) => Some(tool_cells_for(
            m,
            frame_for(&fine, path, "--tool-size")?.resolution_m,
        )?),
        (None, Some(0)) => {
            return Err(LoadError::BadOption(
                "--tool-cells 0 (expected at least 1 map cell per planned cell)".into(),
            ));
        }
        (None, k) => k,
    };
    let inflate_cells = match opts.inflate_m {
        Some(m) => inflate_cells_for(m, frame_for(&fine, path, "--inflate")?.resolution_m)?,
        None => 0,
    };
    let reduced = if tool_cells.is_some() || inflate_cells > 0 || opts.partial_cells.is_some() {
        let ro = ReduceOptions {
            tool_cells: tool_cells.unwrap_or(1),
            partial: opts.partial_cells.unwrap_or(PartialCells::All),
            inflate_cells,
        };
        Some(reduce(&fine.grid, fine.meta.as_ref(), &ro)?)
    } else {
        None
    };
    Ok(Prepared {
        fine,
        reduced,
        tool_m: opts.tool_size_m,
    })
}

/// Why a map-frame position has no planned cell ([`pose_cell`]). Each displays as the
/// rest of a sentence that starts with the option naming the pose (`--start-pose 1,2
/// is off the map (...)`), except [`PoseError::NoFrame`], which callers word themselves.
///
/// ```
/// use boustro_io::PoseError;
/// let e = PoseError::InObstacle { x: 1.0, y: 2.5, cell: boustro_grid::Cell::new(3, 1) };
/// assert_eq!(e.to_string(), "1,2.5 is inside an obstacle (map cell 3,1; expected a position in free space)");
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PoseError {
    /// The map (or its planned grid) has no frame.
    #[error("needs map coordinates, but the map has no resolution (expected a map with a frame)")]
    NoFrame,
    /// The position is outside the map.
    #[error(
        "{x},{y} is off the map (expected a position inside the map's {width_m:.3} x {height_m:.3} m)"
    )]
    OffMap {
        /// The position, map frame, metres.
        x: f64,
        /// The position, map frame, metres.
        y: f64,
        /// The map's width in metres.
        width_m: f64,
        /// The map's height in metres.
        height_m: f64,
    },
    /// The position is in a blocked cell of the map as read.
    #[error("{x},{y} is inside an obstacle (map cell {cell}; expected a position in free space)")]
    InObstacle {
        /// The position, map frame, metres.
        x: f64,
        /// The position, map frame, metres.
        y: f64,
        /// The map cell holding it.
        cell: Cell,
    },
    /// No allowed free planned cell has its centre within one tool width.
    #[error(
        "{x},{y} has no free planned cell within one tool width ({tool_m} m) outside the keep-out (expected a position the robot's footprint fits at)"
    )]
    NoCellNear {
        /// The position, map frame, metres.
        x: f64,
        /// The position, map frame, metres.
        y: f64,
        /// The tool width (one planned cell), metres.
        tool_m: f64,
    },
}

/// The planned cell for the map-frame position `(x, y)` on the map `fine` with frame
/// `fine_meta`, planned on `reduced` (or on `fine` itself): the planned cell holding it
/// if the robot may be there, else the nearest such cell whose centre is within one tool
/// width (one planned cell; the first found, in row-major order from the top left, on a
/// tie). The robot may be in a free planned cell of index `i` with `allowed(i)`. The
/// position itself must be on the map and in a free map cell.
///
/// ```
/// use boustro_io::{pose_cell, MapMeta, PoseError};
/// use boustro_grid::{Cell, Grid};
/// let grid = Grid::from_ascii("...\n.#.\n...").unwrap();
/// let meta = MapMeta::new(1.0, [0.0; 3]);
/// // the map's centre, (1.5, 1.5) m, lies in the blocked cell
/// let e = pose_cell(&grid, Some(&meta), None, |_| true, 1.5, 1.5).unwrap_err();
/// assert!(matches!(e, PoseError::InObstacle { .. }));
/// // a position in a forbidden cell moves to the nearest allowed cell within 1 m
/// let forbidden = grid.index(Cell::new(2, 0));
/// let c = pose_cell(&grid, Some(&meta), None, |i| i != forbidden, 0.6, 0.5).unwrap();
/// assert_eq!(c, Cell::new(2, 1));
/// assert_eq!(pose_cell(&grid, None, None, |_| true, 0.5, 0.5), Err(PoseError::NoFrame));
/// ```
pub fn pose_cell(
    fine: &Grid,
    fine_meta: Option<&MapMeta>,
    reduced: Option<&Reduced>,
    allowed: impl Fn(usize) -> bool,
    x: f64,
    y: f64,
) -> Result<Cell, PoseError> {
    let (grid, meta) = match reduced {
        Some(r) => (&r.grid, r.meta),
        None => (fine, fine_meta.copied()),
    };
    let (Some(fine_meta), Some(meta)) = (fine_meta, meta) else {
        return Err(PoseError::NoFrame);
    };
    let Some(fc) = fine_meta.cell_at(fine.rows(), fine.cols(), x, y) else {
        return Err(PoseError::OffMap {
            x,
            y,
            width_m: fine.cols() as f64 * fine_meta.resolution_m,
            height_m: fine.rows() as f64 * fine_meta.resolution_m,
        });
    };
    if !fine.is_free(fc) {
        return Err(PoseError::InObstacle { x, y, cell: fc });
    }
    let ok = |c: Cell| grid.is_free(c) && allowed(grid.index(c));
    let here = meta.cell_at(grid.rows(), grid.cols(), x, y);
    if let Some(c) = here
        && ok(c)
    {
        return Ok(c);
    }
    // the nearest allowed planned cell within one tool width (one planned cell)
    let res = meta.resolution_m;
    let centre = here.unwrap_or(Cell::new(0, 0));
    let mut best: Option<(f64, Cell)> = None;
    for dr in -2i64..=2 {
        for dc in -2i64..=2 {
            let (r, c) = (centre.row as i64 + dr, centre.col as i64 + dc);
            if r < 0 || c < 0 || r >= grid.rows() as i64 || c >= grid.cols() as i64 {
                continue;
            }
            let cell = Cell::new(r as u32, c as u32);
            if !ok(cell) {
                continue;
            }
            let (cx, cy) = meta.cell_centre(grid.rows(), cell);
            let d = ((cx - x).powi(2) + (cy - y).powi(2)).sqrt();
            if d <= res + 1e-9 && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, cell));
            }
        }
    }
    match best {
        Some((_, c)) => Ok(c),
        None => Err(PoseError::NoCellNear { x, y, tool_m: res }),
    }
}
