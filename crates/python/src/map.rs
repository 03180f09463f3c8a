//! `boustro.Map` and `boustro.load_map`: a map read as the command line reads it,
//! reduced to the tool's size, with its frame.

use crate::convert::{self, grid_to_array};
use crate::errors;
use boustro::robot::zones::{CellMask, ZoneKind, load_zone};
use boustro::robot::{
    self, CellCounts, Format, MapMeta, PartialCells, PoseError, PrepareOptions, Prepared, Reduced,
    UnknownCells, pose_cell,
};
use boustro::{Cell, Grid, Zones};
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a map came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Read from a file of this format.
    File(Format),
    /// Made from a numpy array (`Map.from_array`).
    Array,
}

/// A map ready to plan on: the grid as read (the fine grid), the reduction to the tool's
/// size, and the map frame of both.
///
/// Made by :func:`boustro.load_map` (every format the command line reads) or
/// :meth:`Map.from_array`. ``Map.grid`` is the grid planned on (after ``tool_size`` /
/// ``tool_cells`` / ``inflate``): a ``(rows, cols)`` bool array, ``True`` for a free cell,
/// row 0 the top of the map. Maps can be pickled (for Dask and multiprocessing).
#[pyclass(frozen, module = "boustro", name = "Map")]
#[derive(Debug)]
pub struct Map {
    /// The grid as read.
    pub fine: Grid,
    /// The frame of the grid as read.
    pub fine_meta: Option<MapMeta>,
    /// Its format.
    pub source: Source,
    /// Free, occupied and unknown cells as read.
    pub counts: CellCounts,
    /// The reduction, if a tool size, tool cells, inflation or a partial-cells rule was
    /// asked for.
    pub reduced: Option<Reduced>,
    /// The path as given (for messages, as the CLI names the map).
    pub path: Option<String>,
    /// The path made absolute (the JSON's `map_file`, as the CLI writes it).
    pub map_file: Option<String>,
    /// The tool width asked for, in metres.
    pub tool_m: Option<f64>,
}

/// The options of `load_map`, as the CLI's robot options.
#[derive(Debug, Default)]
pub struct LoadArgs {
    pub format: Option<String>,
    pub unknown: String,
    pub free_threshold: Option<u8>,
    pub resolution: Option<f64>,
    pub tool_size: Option<f64>,
    pub tool_cells: Option<u32>,
    pub partial_cells: Option<String>,
    pub inflate: Option<f64>,
    pub max_cells: u64,
}

impl Map {
    /// A map of a grid made in memory (no file, no reduction), with a frame if given.
    pub fn from_grid(grid: Grid, meta: Option<MapMeta>) -> Map {
        let free = grid.free_count();
        let occupied = grid.len() - free;
        Map {
            fine: grid,
            fine_meta: meta,
            source: Source::Array,
            counts: CellCounts {
                free,
                occupied,
                unknown: 0,
            },
            reduced: None,
            path: None,
            map_file: None,
            tool_m: None,
        }
    }

    /// The grid to plan on.
    pub fn planned(&self) -> &Grid {
        match &self.reduced {
            Some(r) => &r.grid,
            None => &self.fine,
        }
    }

    /// The map frame of the grid planned on.
    pub fn meta(&self) -> Option<MapMeta> {
        match &self.reduced {
            Some(r) => r.meta,
            None => self.fine_meta,
        }
    }

    /// True for ROS and image maps, whose default start is in the largest free area.
    pub fn is_robot_map(&self) -> bool {
        matches!(self.source, Source::File(Format::Ros | Format::Image))
    }

    /// The name the CLI gives the map in messages (`maps/h1.map`); `None` for an array.
    pub fn name(&self) -> Option<&str> {
        self.path.as_deref()
    }

    fn format_name(&self) -> &'static str {
        match self.source {
            Source::File(f) => f.name(),
            Source::Array => "array",
        }
    }

    /// Read a zone file onto the planned grid, as the CLI's `--region` / `--keepout`.
    pub fn zone_file(&self, path: &Path, kind: ZoneKind) -> PyResult<Vec<bool>> {
        let fine = load_zone(
            path,
            kind,
            self.fine.rows(),
            self.fine.cols(),
            self.fine_meta.as_ref(),
        )
        .map_err(|e| errors::zone(e, path))?;
        let planned: CellMask = match &self.reduced {
            Some(r) => fine.on_planned(kind, r),
            None => fine,
        };
        Ok(planned.as_slice().to_vec())
    }

    /// The planned cell for a map-frame position, as the CLI's `--start-pose` /
    /// `--end-pose` (the library's [`pose_cell`]: the cell holding it if the robot may be
    /// there, else the nearest such cell whose centre is within one tool width).
    pub fn pose_cell(
        &self,
        zones: &Zones,
        x: f64,
        y: f64,
        flag: &str,
        place: Option<&str>,
    ) -> PyResult<Cell> {
        let rules = zones.rules(None);
        let at = pose_cell(
            &self.fine,
            self.fine_meta.as_ref(),
            self.reduced.as_ref(),
            |i| rules.allows(i),
            x,
            y,
        );
        at.map_err(|e| {
            let msg = match e {
                PoseError::NoFrame => format!(
                    "{flag} needs map coordinates, but this {} map has no resolution (expected a map with a frame: give --resolution METERS, or a cell with --start/--end)",
                    self.format_name()
                ),
                e => format!("{flag} {e}"),
            };
            errors::value(errors::ctx(place, &msg))
        })
    }
}

/// Read `path` and reduce it as the options ask, checking every option against the map
/// before any planning: the library's [`robot::prepare`], as the CLI calls it, after
/// reading the options from their Python names.
pub fn prepare(path: &Path, a: &LoadArgs) -> PyResult<Map> {
    let format = match &a.format {
        None => None,
        Some(name) => Some(Format::from_name(name).ok_or_else(|| {
            errors::value(format!(
                "unknown format {name:?} (expected ros, image, movingai or ascii)"
            ))
        })?),
    };
    let unknown = match a.unknown.as_str() {
        "obstacle" => UnknownCells::Obstacle,
        "free" => UnknownCells::Free,
        other => {
            return Err(errors::value(format!(
                "unknown {other:?} (expected obstacle or free)"
            )));
        }
    };
    let partial = match a.partial_cells.as_deref() {
        None => None,
        Some("all") => Some(PartialCells::All),
        Some("majority") => Some(PartialCells::Majority),
        Some("any") => Some(PartialCells::Any),
        Some(other) => {
            return Err(errors::value(format!(
                "partial_cells {other:?} (expected all, majority or any)"
            )));
        }
    };
    if a.tool_size.is_some() && a.tool_cells.is_some() {
        return Err(errors::value(
            "the argument '--tool-size <METERS>' cannot be used with '--tool-cells <K>' (expected tool_size or tool_cells, not both)",
        ));
    }
    let opts = PrepareOptions {
        format,
        unknown,
        free_threshold: a.free_threshold,
        resolution_m: a.resolution,
        tool_size_m: a.tool_size,
        tool_cells: a.tool_cells,
        partial_cells: partial,
        inflate_m: a.inflate,
        max_cells: a.max_cells,
    };
    let Prepared {
        fine,
        reduced,
        tool_m,
    } = robot::prepare(path, &opts).map_err(errors::load)?;
    // where `resume` finds the map again: the CLI's `map_file`
    let map_file = std::fs::canonicalize(path)
        .or_else(|_| std::path::absolute(path))
        .ok()
        .map(|p| p.display().to_string());
    Ok(Map {
        fine: fine.grid,
        fine_meta: fine.meta,
        source: Source::File(fine.format),
        counts: fine.counts,
        reduced,
        path: Some(path.display().to_string()),
        map_file,
        tool_m,
    })
}

/// A map frame from Python values.
pub fn frame(
    resolution: Option<f64>,
    origin: Option<(f64, f64, f64)>,
) -> PyResult<Option<MapMeta>> {
    match (resolution, origin) {
        (None, None) => Ok(None),
        (None, Some(_)) => Err(errors::value(
            "origin needs a resolution (expected resolution=METERS with it)",
        )),
        (Some(r), o) => {
            if !(r.is_finite() && r > 0.0) {
                return Err(errors::value(format!(
                    "resolution {r} (expected metres per cell, a number greater than 0)"
                )));
            }
            let (x, y, yaw) = o.unwrap_or((0.0, 0.0, 0.0));
            if !(x.is_finite() && y.is_finite() && yaw.is_finite()) {
                return Err(errors::value(format!(
                    "origin ({x}, {y}, {yaw}) (expected three finite numbers (x, y, yaw))"
                )));
            }
            Ok(Some(MapMeta::new(r, [x, y, yaw])))
        }
    }
}

/// The pickled form of a [`Map`].
#[derive(Serialize, Deserialize)]
struct MapState {
    fine: Grid,
    fine_meta: Option<MapMeta>,
    /// `None` for an array, else the format's name for `Format::from_name`.
    format: Option<String>,
    counts: [usize; 3],
    reduced: Option<ReducedState>,
    path: Option<String>,
    map_file: Option<String>,
    tool_m: Option<f64>,
}

#[derive(Serialize, Deserialize)]
struct ReducedState {
    grid: Grid,
    meta: Option<MapMeta>,
    tool_cells: u32,
    pad_rows: u32,
    fine_rows: u32,
    fine_cols: u32,
    fine_free: usize,
    inflated: usize,
    uncoverable: usize,
}

fn format_key(f: Format) -> &'static str {
    match f {
        Format::Ros => "ros",
        Format::Image => "image",
        Format::MovingAi => "movingai",
        Format::Ascii => "ascii",
    }
}

impl Map {
    fn state(&self) -> MapState {
        MapState {
            fine: self.fine.clone(),
            fine_meta: self.fine_meta,
            format: match self.source {
                Source::File(f) => Some(format_key(f).to_string()),
                Source::Array => None,
            },
            counts: [self.counts.free, self.counts.occupied, self.counts.unknown],
            reduced: self.reduced.as_ref().map(|r| ReducedState {
                grid: r.grid.clone(),
                meta: r.meta,
                tool_cells: r.tool_cells,
                pad_rows: r.pad_rows,
                fine_rows: r.fine_rows,
                fine_cols: r.fine_cols,
                fine_free: r.fine_free,
                inflated: r.inflated,
                uncoverable: r.uncoverable,
            }),
            path: self.path.clone(),
            map_file: self.map_file.clone(),
            tool_m: self.tool_m,
        }
    }

    fn from_state(s: MapState) -> Map {
        let [free, occupied, unknown] = s.counts;
        Map {
            fine: s.fine,
            fine_meta: s.fine_meta,
            source: match s.format.as_deref().and_then(Format::from_name) {
                Some(f) => Source::File(f),
                None => Source::Array,
            },
            counts: CellCounts {
                free,
                occupied,
                unknown,
            },
            reduced: s.reduced.map(|r| Reduced {
                grid: r.grid,
                meta: r.meta,
                tool_cells: r.tool_cells,
                pad_rows: r.pad_rows,
                fine_rows: r.fine_rows,
                fine_cols: r.fine_cols,
                fine_free: r.fine_free,
                inflated: r.inflated,
                uncoverable: r.uncoverable,
            }),
            path: s.path,
            map_file: s.map_file,
            tool_m: s.tool_m,
        }
    }
}

/// Rebuild a pickled `Map` (used by pickle; not part of the API).
#[pyfunction]
pub fn _map_from_state(state: &[u8]) -> PyResult<Map> {
    let s: MapState = serde_json::from_slice(state)
        .map_err(|e| errors::value(format!("not a pickled boustro.Map: {e}")))?;
    Ok(Map::from_state(s))
}

#[pymethods]
impl Map {
    /// A map from a 2-D bool or uint8 array (``True`` or nonzero: a free cell; row 0 is
    /// the top of the map), optionally with a map frame: ``resolution`` in metres per
    /// cell and ``origin = (x, y, yaw)`` of the lower-left corner (default ``(0, 0, 0)``).
    /// With a frame, plans on it have map-frame waypoints and accept GeoJSON zones.
    #[staticmethod]
    #[pyo3(signature = (grid, resolution=None, origin=None))]
    fn from_array(
        grid: &Bound<'_, PyAny>,
        resolution: Option<f64>,
        origin: Option<(f64, f64, f64)>,
    ) -> PyResult<Map> {
        let g = convert::grid_from_array(grid)?;
        let meta = frame(resolution, origin)?;
        Ok(Map::from_grid(g, meta))
    }

    /// The grid planned on, ``(rows, cols)`` bool, ``True`` for a free cell (a new array
    /// each time).
    #[getter]
    fn grid<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        grid_to_array(py, self.planned())
    }

    /// The grid as read, before ``tool_size`` / ``tool_cells`` / ``inflate`` (the same as
    /// ``grid`` without them).
    #[getter]
    fn fine_grid<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        grid_to_array(py, &self.fine)
    }

    /// ``(rows, cols)`` of the grid planned on.
    #[getter]
    fn shape(&self) -> (u32, u32) {
        (self.planned().rows(), self.planned().cols())
    }

    /// Metres per planned cell, or ``None`` without a map frame.
    #[getter]
    fn resolution(&self) -> Option<f64> {
        self.meta().map(|m| m.resolution_m)
    }

    /// ``(x, y, yaw)`` of the planned grid's lower-left corner in the map frame (metres,
    /// radians), or ``None`` without a frame.
    #[getter]
    fn origin(&self) -> Option<(f64, f64, f64)> {
        self.meta().map(|m| (m.origin[0], m.origin[1], m.origin[2]))
    }

    /// The format read: ``"ROS map_server"``, ``"image"``, ``"Moving AI"``, ``"ASCII"``,
    /// or ``"array"`` for :meth:`Map.from_array`.
    #[getter]
    fn format(&self) -> &'static str {
        self.format_name()
    }

    /// The path as given to :func:`load_map` (``None`` for an array).
    #[getter]
    fn path(&self) -> Option<String> {
        self.path.clone()
    }

    /// The path made absolute, as the JSON's ``map_file`` (``None`` for an array).
    #[getter]
    fn map_file(&self) -> Option<String> {
        self.map_file.clone()
    }

    /// Map cells per planned cell along each side (``None`` without a reduction).
    #[getter]
    fn tool_cells(&self) -> Option<u32> {
        self.reduced.as_ref().map(|r| r.tool_cells)
    }

    /// Free map cells (before inflation) that lie in no free planned cell: the area the
    /// tool can never sweep (``None`` without a reduction).
    #[getter]
    fn uncoverable(&self) -> Option<usize> {
        self.reduced.as_ref().map(|r| r.uncoverable)
    }

    /// The cells as read: ``{"free": n, "occupied": n, "unknown": n}`` (unknown cells
    /// of a ROS map or transparent pixels, already made free or blocked by ``unknown=``).
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("free", self.counts.free)?;
        d.set_item("occupied", self.counts.occupied)?;
        d.set_item("unknown", self.counts.unknown)?;
        Ok(d)
    }

    /// Free cells of the grid planned on.
    #[getter]
    fn free_cells(&self) -> usize {
        self.planned().free_count()
    }

    /// The map-frame centre ``(x, y)`` in metres of the planned cell ``(row, col)``.
    /// Raises ``ValueError`` without a frame or for a cell outside the grid.
    fn cell_centre(&self, cell: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
        let c = convert::cell_arg(cell, "cell")?;
        let Some(meta) = self.meta() else {
            return Err(errors::value(
                "this map has no frame (expected a map with a resolution: a ROS map, or resolution=)",
            ));
        };
        let g = self.planned();
        if !g.contains(c) {
            return Err(errors::value(format!(
                "cell {c} is outside the {} x {} map (expected a row below {} and a column below {})",
                g.rows(),
                g.cols(),
                g.rows(),
                g.cols()
            )));
        }
        Ok(meta.cell_centre(g.rows(), c))
    }

    /// The planned cell ``(row, col)`` holding the map-frame point ``(x, y)``, or
    /// ``None`` off the grid. Raises ``ValueError`` without a frame.
    fn cell_at(&self, x: f64, y: f64) -> PyResult<Option<(u32, u32)>> {
        let Some(meta) = self.meta() else {
            return Err(errors::value(
                "this map has no frame (expected a map with a resolution: a ROS map, or resolution=)",
            ));
        };
        let g = self.planned();
        Ok(meta
            .cell_at(g.rows(), g.cols(), x, y)
            .map(|c| (c.row, c.col)))
    }

    fn __repr__(&self) -> String {
        let g = self.planned();
        let name = match &self.path {
            Some(p) => format!("{p:?}"),
            None => "array".to_string(),
        };
        let frame = match self.meta() {
            Some(m) => format!(", resolution={}", m.resolution_m),
            None => String::new(),
        };
        format!(
            "Map({name}, {} x {} cells, {} free{frame})",
            g.rows(),
            g.cols(),
            g.free_count()
        )
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let bytes = serde_json::to_vec(&self.state())
            .map_err(|e| errors::value(format!("cannot pickle the map: {e}")))?;
        let f = py.import("boustro._boustro")?.getattr("_map_from_state")?;
        Ok((f, (PyBytes::new(py, &bytes),)))
    }
}

// the default of `max_cells` above, written out for the signature Python shows
const _: () = assert!(100000000 == Grid::DEFAULT_CELL_LIMIT);

/// Read a map file of any format the command line reads, with its frame, and reduce it
/// to the tool's size as ``boustro plan`` does.
///
/// Parameters
/// ----------
/// path : str or os.PathLike
///     A ROS map_server YAML (with the PGM/PNG it names), a PNG/PGM image, a Moving AI
///     ``.map`` or ASCII rows of ``.`` and ``#``; chosen by extension, else by contents.
/// tool_size : float, optional
///     Plan for a square tool this wide (metres): each planned cell is ``k x k`` map cells
///     with ``k = floor(tool_size / resolution)`` (``--tool-size``).
/// tool_cells : int, optional
///     Plan for a tool this many map cells wide, no resolution needed (``--tool-cells``).
/// inflate : float, optional
///     Keep this clearance (metres) from obstacles: map cells within it are blocked
///     before the reduction (``--inflate``).
/// unknown : str
///     What unknown cells of a ROS map (transparent pixels of an image) become:
///     ``"obstacle"`` (the default) or ``"free"`` (``--unknown``).
/// resolution : float, optional
///     Metres per cell for maps without one (images, ``.map``, ASCII); gives them a map
///     frame with origin (0, 0) (``--resolution``).
/// free_threshold : int, optional
///     Plain images: a pixel is free if its grey value is at least this, default 250
///     (``--free-threshold``).
/// partial_cells : str, optional
///     When a planned cell with blocked map cells is free: ``"all"`` (the default: only
///     if every map cell is free), ``"majority"`` or ``"any"`` (``--partial-cells``).
/// format : str, optional
///     Read as ``"ros"``, ``"image"``, ``"movingai"`` or ``"ascii"`` whatever the
///     extension (``--format``).
/// max_cells : int
///     The largest map accepted, in cells, checked before decoding (``--max-cells``).
///
/// Returns
/// -------
/// Map
///
/// Raises
/// ------
/// OSError
///     The file (or the image a YAML names) cannot be read: ``FileNotFoundError``,
///     ``IsADirectoryError``, ``PermissionError``, with the CLI's message.
/// ValueError
///     Bad contents or options, with the message the CLI prints, which names the CLI's
///     options (``--tool-size``, ``--max-cells``): the keyword arguments of the same name.
///
/// The GIL is released while reading.
#[pyfunction]
#[pyo3(signature = (
    path, tool_size=None, *, tool_cells=None, inflate=None, unknown="obstacle",
    resolution=None, free_threshold=None, partial_cells=None, format=None,
    max_cells=100000000
))]
#[allow(clippy::too_many_arguments)]
pub fn load_map(
    py: Python<'_>,
    path: PathBuf,
    tool_size: Option<f64>,
    tool_cells: Option<u32>,
    inflate: Option<f64>,
    unknown: &str,
    resolution: Option<f64>,
    free_threshold: Option<u8>,
    partial_cells: Option<String>,
    format: Option<String>,
    max_cells: u64,
) -> PyResult<Map> {
    let args = LoadArgs {
        format,
        unknown: unknown.to_string(),
        free_threshold,
        resolution,
        tool_size,
        tool_cells,
        partial_cells,
        inflate,
        max_cells,
    };
    // reading and reducing a large map takes a while: other threads run meanwhile
    py.detach(|| prepare(&path, &args))
}
