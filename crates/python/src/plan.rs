//! `boustro.plan` and `boustro.Plan`: a coverage plan made as the command line's `plan`
//! makes it, with the CLI's `--json` document.

use crate::convert::{self, cells_to_array, flags_to_array, to_py};
use crate::errors;
use crate::map::Map;
use boustro::astar::Heuristic;
use boustro::metrics::{Report, Validation, validate_with};
use boustro::output::{PlanDocument, WaypointKind, WaypointMode, plan_waypoints};
use boustro::robot::MapMeta;
use boustro::robot::zones::ZoneKind;
use boustro::{Cell, Connectivity, Effort, Grid, PlanOptions, Zones, default_start};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList, PyString, PyTuple};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::sync::OnceLock;

/// The grid argument: a `Map`, or an array made into one (no file, no frame).
pub enum Input<'py> {
    /// A `boustro.Map`.
    Map(Bound<'py, Map>),
    /// A numpy array.
    Array(Box<Map>),
}

impl Input<'_> {
    /// The map.
    pub fn map(&self) -> &Map {
        match self {
            Input::Map(m) => m.get(),
            Input::Array(m) => m,
        }
    }
}

/// A `Map` or a 2-D bool / uint8 array.
pub fn input<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Input<'py>> {
    if let Ok(m) = obj.cast::<Map>() {
        return Ok(Input::Map(m.clone()));
    }
    let grid = convert::grid_from_array(obj)?;
    Ok(Input::Array(Box::new(Map::from_grid(grid, None))))
}

/// An error naming the known planners unless `name` is one (the CLI's message).
pub fn check_planner(name: &str) -> PyResult<()> {
    if boustro::planner(name).is_none() {
        let known: Vec<_> = boustro::planners().iter().map(|p| p.name()).collect();
        return Err(errors::value(format!(
            "unknown planner {name:?} (expected one of: {})",
            known.join(", ")
        )));
    }
    Ok(())
}

/// `8` or `4`.
pub fn connectivity(n: u32) -> PyResult<Connectivity> {
    match n {
        8 => Ok(Connectivity::Eight),
        4 => Ok(Connectivity::Four),
        _ => Err(errors::value(format!(
            "connectivity {n} (expected 8, diagonals without corner cutting, or 4)"
        ))),
    }
}

/// The CLI's `--heuristic` values.
pub fn heuristic(name: &str) -> PyResult<Heuristic> {
    match name {
        "euclidean" => Ok(Heuristic::Euclidean),
        "octile" => Ok(Heuristic::Octile),
        "manhattan" => Ok(Heuristic::Manhattan),
        _ => Err(errors::value(format!(
            "heuristic {name:?} (expected euclidean, octile or manhattan)"
        ))),
    }
}

fn waypoint_mode(name: &str) -> PyResult<WaypointMode> {
    match name {
        "all" => Ok(WaypointMode::All),
        "turns" => Ok(WaypointMode::Turns),
        _ => Err(errors::value(format!(
            "waypoints {name:?} (expected all, every cell of the path, or turns, only the start, the end and the cells where the heading changes)"
        ))),
    }
}

/// One zone given to `plan` or `validate`: an array of the grid's shape or, for a map,
/// a zone file. Returns the mask on the planned grid and the file, if it was one.
pub fn zone_item(
    obj: &Bound<'_, PyAny>,
    kind: ZoneKind,
    map: &Map,
) -> PyResult<(Vec<bool>, Option<PathBuf>)> {
    let what = match kind {
        ZoneKind::Region => "region mask",
        ZoneKind::Keepout => "keep-out mask",
        ZoneKind::Covered => "covered mask",
    };
    let grid = map.planned();
    if obj.cast::<numpy::PyUntypedArray>().is_ok() {
        let (r, c, cells) = convert::bool_cells(obj, what)?;
        if (r, c) != (grid.rows(), grid.cols()) {
            return Err(errors::value(format!(
                "the {what} is {r} x {c} cells but the grid is {} x {} (expected an array of the grid's shape)",
                grid.rows(),
                grid.cols()
            )));
        }
        return Ok((cells, None));
    }
    let Ok(path) = obj.extract::<PathBuf>() else {
        return Err(errors::type_error(format!(
            "the {} is a {} (expected a 2-D bool or uint8 array of the grid's shape, or a zone file's path)",
            what.trim_end_matches(" mask"),
            convert::type_name(obj)
        )));
    };
    let mask = map.zone_file(&path, kind)?;
    Ok((mask, Some(path)))
}

/// The zones of `plan` / `validate`, with the files given (flag and path) for the
/// label, checked as the CLI checks them.
pub fn zones_arg(
    region: Option<&Bound<'_, PyAny>>,
    keepout: Option<&Bound<'_, PyAny>>,
    stay_inside: bool,
    map: &Map,
) -> PyResult<(Zones, Vec<(&'static str, PathBuf)>)> {
    let mut files = Vec::new();
    if stay_inside && region.is_none() {
        return Err(errors::value(
            "stay_inside needs a region (expected region= with it, as --stay-inside needs --region)",
        ));
    }
    let grid = map.planned();
    let region = match region {
        None => None,
        Some(obj) => {
            let (r, file) = zone_item(obj, ZoneKind::Region, map)?;
            let any_free = r
                .iter()
                .enumerate()
                .any(|(i, &on)| on && grid.is_free_index(i));
            if !any_free {
                let msg = "the region holds no free planned cell (expected a region over free space, at least one tool footprint wide)";
                return Err(errors::value(match &file {
                    Some(p) => format!("{}: {msg}", p.display()),
                    None => msg.to_string(),
                }));
            }
            if let Some(p) = file {
                files.push(("--region", p));
            }
            Some(r)
        }
    };
    let mut keep: Option<Vec<bool>> = None;
    if let Some(obj) = keepout {
        let items: Vec<Bound<'_, PyAny>> =
            if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
                obj.try_iter()?.collect::<PyResult<_>>()?
            } else {
                vec![obj.clone()]
            };
        for item in &items {
            let (k, file) = zone_item(item, ZoneKind::Keepout, map)?;
            if let Some(p) = file {
                files.push(("--keepout", p));
            }
            keep = Some(match keep {
                None => k,
                Some(mut all) => {
                    for (a, b) in all.iter_mut().zip(k) {
                        *a |= b;
                    }
                    all
                }
            });
        }
    }
    Ok((
        Zones {
            region,
            keepout: keep,
            stay_inside,
        },
        files,
    ))
}

/// The CLI's name for the map with its zone files (`map.yaml with --keepout k.geojson`);
/// `None` for a grid without a file.
fn label(map: &Map, files: &[(&str, PathBuf)]) -> Option<String> {
    let mut s = map.name()?.to_string();
    for (i, (flag, f)) in files.iter().enumerate() {
        s.push_str(if i == 0 { " with " } else { " " });
        s.push_str(&format!("{flag} {}", f.display()));
    }
    Some(s)
}

/// The measured form of a plan: its report and the validator's verdict.
#[derive(Debug)]
struct Measured {
    report: Report,
    validation: Validation,
}

/// A coverage plan: the walk, its metrics, the validator's verdict and, on a map with a
/// frame, its map-frame waypoints.
///
/// Made by :func:`boustro.plan`. Arrays are new on every access. ``to_json()`` is the
/// command line's ``--json`` document, byte for byte. Plans can be pickled.
#[pyclass(frozen, module = "boustro", name = "Plan")]
#[derive(Debug)]
pub struct Plan {
    inner: boustro::Plan,
    grid: Grid,
    meta: Option<MapMeta>,
    map_file: Option<String>,
    mode: WaypointMode,
    measured: OnceLock<Measured>,
    /// Wall time of the Rust planning call inside `plan()` (for the overhead benchmark).
    seconds: f64,
}

/// The pickled form of a [`Plan`].
#[derive(Serialize, Deserialize)]
struct PlanState {
    plan: boustro::Plan,
    grid: Grid,
    meta: Option<MapMeta>,
    map_file: Option<String>,
    mode: WaypointMode,
}

impl Plan {
    fn measured(&self, py: Python<'_>) -> &Measured {
        if let Some(m) = self.measured.get() {
            return m;
        }
        // measuring a large walk takes a while: other threads run meanwhile
        let m = py.detach(|| {
            let rules = self.inner.rules();
            Measured {
                report: Report::with_rules(&self.grid, &self.inner.path, &rules),
                validation: validate_with(
                    &self.grid,
                    &self.inner.path,
                    self.inner.length(),
                    &rules,
                ),
            }
        });
        self.measured.get_or_init(|| m)
    }

    /// The plan's walk and rules, for `validate`.
    pub fn inner(&self) -> &boustro::Plan {
        &self.inner
    }

    /// `(rows, cols)` of the grid it was planned on.
    pub fn grid_shape(&self) -> (u32, u32) {
        (self.grid.rows(), self.grid.cols())
    }

    fn document(&self, py: Python<'_>) -> PlanDocument {
        let m = self.measured(py);
        py.detach(|| {
            let mut doc =
                PlanDocument::measured(&self.grid, &self.inner, m.report.clone(), &m.validation);
            if let Some(meta) = &self.meta {
                doc = doc.with_map(meta, self.mode);
            }
            doc.map_file = self.map_file.clone();
            doc
        })
    }
}

/// Rebuild a pickled `Plan` (used by pickle; not part of the API).
#[pyfunction]
pub fn _plan_from_state(state: &[u8]) -> PyResult<Plan> {
    let s: PlanState = serde_json::from_slice(state)
        .map_err(|e| errors::value(format!("not a pickled boustro.Plan: {e}")))?;
    let z = &s.plan.zones;
    for (what, m) in [("region", &z.region), ("keep-out", &z.keepout)] {
        if m.as_ref().is_some_and(|m| m.len() != s.grid.len()) {
            return Err(errors::value(format!(
                "not a pickled boustro.Plan: its {what} mask does not fit its grid"
            )));
        }
    }
    Ok(Plan {
        inner: s.plan,
        grid: s.grid,
        meta: s.meta,
        map_file: s.map_file,
        mode: s.mode,
        measured: OnceLock::new(),
        seconds: 0.0,
    })
}

#[pymethods]
impl Plan {
    /// The walk: an ``(N, 2)`` int32 array of ``[row, col]``, each consecutive pair one
    /// legal step.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        cells_to_array(py, &self.inner.path.cells)
    }

    /// The walked length in cell units (a straight step 1, a diagonal ``sqrt(2)``).
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }

    /// The metrics, as the JSON's ``metrics`` object: the paper's (Eq. 9-12) and the
    /// honest ones (coverage, revisits, turns, lower bound, ...).
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.measured(py).report)
    }

    /// Whether the independent validator accepts the walk.
    #[getter]
    fn valid(&self, py: Python<'_>) -> bool {
        self.measured(py).validation.is_valid()
    }

    /// The validator's one-line verdict.
    #[getter]
    fn validation(&self, py: Python<'_>) -> String {
        self.measured(py).validation.summary()
    }

    /// Map-frame waypoints, an ``(M, 3)`` float64 array of ``x, y`` in metres and
    /// ``yaw`` in radians (every cell, or only turning points with
    /// ``waypoints="turns"``); ``None`` when the grid has no map frame.
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        let Some(meta) = &self.meta else {
            return Ok(None);
        };
        let wps = plan_waypoints(&self.grid, &self.inner, meta, self.mode);
        let flat: Vec<f64> = wps.iter().flat_map(|w| [w.x, w.y, w.yaw]).collect();
        Ok(Some(PyArray1::from_vec(py, flat).reshape([wps.len(), 3])?))
    }

    /// ``"cover"`` or ``"transit"`` for each waypoint (``None`` without a map frame).
    #[getter]
    fn waypoint_kinds(&self) -> Option<Vec<&'static str>> {
        let meta = self.meta.as_ref()?;
        let wps = plan_waypoints(&self.grid, &self.inner, meta, self.mode);
        Some(
            wps.iter()
                .map(|w| match w.kind {
                    WaypointKind::Cover => "cover",
                    _ => "transit",
                })
                .collect(),
        )
    }

    /// For each cell of ``path``: ``True`` where the walk first enters a cell to cover
    /// (a cover waypoint), ``False`` for transit.
    #[getter]
    fn cover<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        flags_to_array(py, self.inner.cover_flags(&self.grid))
    }

    /// Length of the cover steps (those that enter a cell to cover for the first time).
    #[getter]
    fn cover_length(&self) -> f64 {
        self.inner.cover_and_transit_lengths(&self.grid).0
    }

    /// Length of the transit steps.
    #[getter]
    fn transit_length(&self) -> f64 {
        self.inner.cover_and_transit_lengths(&self.grid).1
    }

    /// Where the walk starts, ``(row, col)``.
    #[getter]
    fn start(&self) -> (u32, u32) {
        let s = self.inner.path.start;
        (s.row, s.col)
    }

    /// Where the walk ends, ``(row, col)``.
    #[getter]
    fn end(&self) -> (u32, u32) {
        let e = self.inner.path.end();
        (e.row, e.col)
    }

    /// The planner's name.
    #[getter]
    fn planner(&self) -> String {
        self.inner.planner.clone()
    }

    /// 8 or 4.
    #[getter]
    fn connectivity(&self) -> u32 {
        self.inner.path.connectivity.degree()
    }

    /// The options the plan was made with, as the JSON's ``options``.
    #[getter]
    fn options<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.inner.options)
    }

    /// Whether ``max_seconds`` cut the search short (the walk then depends on the
    /// machine's speed); ``False`` without a limit.
    #[getter]
    fn time_limit_reached(&self) -> bool {
        self.inner.timings.time_limit_reached
    }

    /// ``(rows, cols)`` of the grid planned on.
    #[getter]
    fn shape(&self) -> (u32, u32) {
        (self.grid.rows(), self.grid.cols())
    }

    /// Metres per planned cell (``None`` without a map frame).
    #[getter]
    fn resolution(&self) -> Option<f64> {
        self.meta.map(|m| m.resolution_m)
    }

    /// ``(x, y, yaw)`` of the planned grid's lower-left corner (``None`` without a frame).
    #[getter]
    fn origin(&self) -> Option<(f64, f64, f64)> {
        self.meta.map(|m| (m.origin[0], m.origin[1], m.origin[2]))
    }

    /// The map file, absolute, as the JSON's ``map_file`` (``None`` for a numpy grid).
    #[getter]
    fn map_file(&self) -> Option<String> {
        self.map_file.clone()
    }

    /// Cells to cover that the start cannot reach, ``(K, 2)`` int32 (not part of the
    /// coverage claim).
    #[getter]
    fn unreachable<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        cells_to_array(py, &self.inner.unreachable)
    }

    /// The region the plan covered, ``(rows, cols)`` bool, or ``None``.
    #[getter]
    fn region<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<bool>>>> {
        self.mask(py, self.inner.zones.region.as_deref())
    }

    /// The keep-out cells, ``(rows, cols)`` bool, or ``None``.
    #[getter]
    fn keepout<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<bool>>>> {
        self.mask(py, self.inner.zones.keepout.as_deref())
    }

    /// Seconds the Rust planning call took inside :func:`plan` (``plan_with_zones``, GIL
    /// released); 0 for an unpickled plan. For the overhead benchmark, not part of the API.
    #[getter]
    fn _plan_seconds(&self) -> f64 {
        self.seconds
    }

    /// The plan as the command line's ``--json`` document (schema: docs/json-schema.md),
    /// the same text byte for byte for the same map and options.
    fn to_json<'py>(&self, py: Python<'py>) -> Bound<'py, PyString> {
        let doc = self.document(py);
        let text = py.detach(|| doc.to_json());
        PyString::new(py, &text)
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan(planner={:?}, {} x {} grid, {} cells, length={:.3})",
            self.inner.planner,
            self.grid.rows(),
            self.grid.cols(),
            self.inner.path.cells.len(),
            self.inner.length()
        )
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let state = PlanState {
            plan: self.inner.clone(),
            grid: self.grid.clone(),
            meta: self.meta,
            map_file: self.map_file.clone(),
            mode: self.mode,
        };
        let bytes = serde_json::to_vec(&state)
            .map_err(|e| errors::value(format!("cannot pickle the plan: {e}")))?;
        let f = py.import("boustro._boustro")?.getattr("_plan_from_state")?;
        Ok((f, (PyBytes::new(py, &bytes),)))
    }
}

impl Plan {
    fn mask<'py>(
        &self,
        py: Python<'py>,
        m: Option<&[bool]>,
    ) -> PyResult<Option<Bound<'py, PyArray2<bool>>>> {
        let Some(m) = m else {
            return Ok(None);
        };
        let a = PyArray1::from_vec(py, m.to_vec())
            .reshape([self.grid.rows() as usize, self.grid.cols() as usize])?;
        Ok(Some(a))
    }
}

/// Plan a coverage walk of every free cell reachable from the start, as ``boustro plan``.
///
/// Parameters
/// ----------
/// grid : Map or numpy.ndarray
///     A :class:`Map` (from :func:`load_map` or :meth:`Map.from_array`) or a 2-D ``bool``
///     or ``uint8`` array in C or Fortran order: ``True`` (nonzero) is a free cell, row 0
///     is the top of the map.
/// start : (row, col) or "ROW,COL", optional
///     The start cell of the planned grid. Default: the free cell nearest the lower-left
///     corner (the paper's rule); on ROS and image maps within the largest free area;
///     with zones, a cell they allow.
/// planner : str
///     ``"best"`` (the default), ``"paper"`` (the paper's method), ``"boustrophedon"``,
///     ``"zigzag"``, ``"tsp"`` or ``"astar-assisted"`` (see :func:`planners`).
/// connectivity : int
///     8 (diagonal steps, never cutting a blocked corner) or 4.
/// return_home : bool
///     Walk back to the start at the end.
/// heuristic : str
///     A* heuristic for transitions: ``"euclidean"``, ``"octile"`` or ``"manhattan"``.
/// effort : str
///     For ``best``: ``"fast"``, ``"normal"`` or ``"thorough"``, counted in work done,
///     never in time, so a plan is the same on every machine.
/// turn_weight : float
///     For ``best``: the cost of one turn in cell lengths (``length + W x turns``), at
///     least 0; 0 keeps the shortest walk.
/// max_seconds : float, optional
///     For ``best``: stop the search after this many seconds and keep the shortest walk
///     found by then (at least 0). Opt-in: a search cut short depends on the machine's
///     speed, so the same input may give another walk; ``Plan.time_limit_reached`` says
///     whether it was. Default: no limit.
/// end : (row, col) or "ROW,COL", optional
///     A cell the walk must end in (a dock).
/// region : numpy.ndarray or path, optional
///     Cover only these cells: a bool / uint8 array of the planned grid's shape, or a zone
///     file as the CLI's ``--region`` (GeoJSON in map-frame metres, a ROS YAML mask, an
///     image of the map's size), placed on the map's fine grid and then on the planned one.
/// keepout : numpy.ndarray, path or list of them, optional
///     Never enter these cells, not even in transit (the CLI's ``--keepout``; a list is
///     the union).
/// stay_inside : bool
///     With ``region``: transit stays inside it too.
/// start_pose : (x, y), optional
///     Start at this map-frame position in metres (maps with a frame), as ``--start-pose``.
/// end_pose : (x, y), optional
///     End at this map-frame position (a dock), as ``--end-pose``.
/// waypoints : str
///     ``"all"`` (every cell) or ``"turns"`` (the start, the end and the cells where the
///     heading changes), for ``Plan.waypoints`` and the JSON's ``waypoints``.
///
/// Returns
/// -------
/// Plan
///     ``Plan.to_json()`` is the CLI's ``--json`` for the same map and options.
///
/// Raises
/// ------
/// ValueError
///     A bad value, with the message the CLI prints; for a map read from a file it starts
///     with the map's path as given (``maps/h1.map: start 9,9 is outside the 5 x 5 map
///     (expected a row below 5 and a column below 5)``), for a numpy grid it has no prefix.
/// OSError
///     A zone file that cannot be read (``FileNotFoundError``, ...).
/// TypeError
///     An argument of the wrong type, such as a grid of another dtype.
///
/// The GIL is released while planning, so threads plan maps in parallel.
#[pyfunction]
#[pyo3(signature = (
    grid, start=None, planner="best", *, connectivity=8, return_home=false,
    heuristic="euclidean", effort="normal", turn_weight=0.0, max_seconds=None, end=None,
    region=None, keepout=None, stay_inside=false, start_pose=None, end_pose=None,
    waypoints="all"
))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    grid: &Bound<'_, PyAny>,
    start: Option<&Bound<'_, PyAny>>,
    planner: &str,
    connectivity: u32,
    return_home: bool,
    heuristic: &str,
    effort: &str,
    turn_weight: f64,
    max_seconds: Option<f64>,
    end: Option<&Bound<'_, PyAny>>,
    region: Option<&Bound<'_, PyAny>>,
    keepout: Option<&Bound<'_, PyAny>>,
    stay_inside: bool,
    start_pose: Option<(f64, f64)>,
    end_pose: Option<(f64, f64)>,
    waypoints: &str,
) -> PyResult<Plan> {
    check_planner(planner)?;
    let conn = self::connectivity(connectivity)?;
    let heuristic = self::heuristic(heuristic)?;
    let effort: Effort = effort.parse().map_err(errors::value)?;
    if !(turn_weight.is_finite() && turn_weight >= 0.0) {
        return Err(errors::value(format!(
            "turn_weight {turn_weight}: expected a number of at least 0 (for example 0.5)"
        )));
    }
    if let Some(s) = max_seconds.filter(|s| !(s.is_finite() && *s >= 0.0)) {
        return Err(errors::value(format!(
            "max_seconds {s}: expected a number of seconds of at least 0 (for example 2.5)"
        )));
    }
    let mode = waypoint_mode(waypoints)?;
    if start.is_some() && start_pose.is_some() {
        return Err(errors::value(
            "start and start_pose cannot be used together (expected one of them)",
        ));
    }
    if end.is_some() && end_pose.is_some() {
        return Err(errors::value(
            "end and end_pose cannot be used together (expected one of them)",
        ));
    }
    if return_home && (end.is_some() || end_pose.is_some()) {
        return Err(errors::value(
            "return_home ends the walk at its start, so it cannot be used with end or end_pose (expected one of them)",
        ));
    }
    let start = start.map(|s| convert::cell_arg(s, "start")).transpose()?;
    let end = end.map(|e| convert::cell_arg(e, "end")).transpose()?;
    let input = input(grid)?;
    let map = input.map();
    let (zones, files) = zones_arg(region, keepout, stay_inside, map)?;
    let place = label(map, &files);
    let g = map.planned();
    let start = match (start, start_pose) {
        (Some(s), _) => s,
        (None, Some((x, y))) => map.pose_cell(&zones, x, y, "--start-pose", place.as_deref())?,
        (None, None) => {
            let allowed = if zones.is_empty() {
                g.clone()
            } else {
                zones.passable(g)
            };
            // the default start is one the zones allow
            if map.is_robot_map() {
                boustro::robot::start_in_largest_area(&allowed).ok_or_else(|| {
                    errors::value(errors::ctx(
                        map.name(),
                        "the planned grid has no free cell (expected at least one free cell to cover)",
                    ))
                })?
            } else {
                default_start(&allowed).ok_or_else(|| {
                    errors::value(errors::ctx(
                        map.name(),
                        "the map has no free cell (expected at least one free cell to cover)",
                    ))
                })?
            }
        }
    };
    let end = match (end, end_pose) {
        (Some(c), _) => Some(c),
        (None, Some((x, y))) => {
            Some(map.pose_cell(&zones, x, y, "--end-pose", place.as_deref())?)
        }
        (None, None) => None,
    };
    let opts = PlanOptions {
        connectivity: conn,
        return_home,
        heuristic,
        turn_weight,
        effort,
        end,
        max_seconds,
    };
    let (made, seconds) = py.detach(|| {
        let t = std::time::Instant::now();
        let made = boustro::plan_with_zones(g, start, planner, &opts, &zones);
        (made, t.elapsed().as_secs_f64())
    });
    let made =
        made.map_err(|e| errors::value(errors::ctx(place.as_deref(), &errors::chain_text(&e))))?;
    Ok(Plan {
        inner: made,
        grid: g.clone(),
        meta: map.meta(),
        map_file: map.map_file.clone(),
        mode,
        measured: OnceLock::new(),
        seconds,
    })
}

/// The seconds `boustro::plan` alone takes on this grid, for the overhead benchmark
/// (`crates/python/bench/overhead.py`; not part of the API).
#[pyfunction]
#[pyo3(signature = (grid, start, planner="best", effort="normal"))]
pub fn _rust_plan_seconds(
    py: Python<'_>,
    grid: &Bound<'_, PyAny>,
    start: &Bound<'_, PyAny>,
    planner: &str,
    effort: &str,
) -> PyResult<f64> {
    let input = input(grid)?;
    let g = input.map().planned();
    let start = convert::cell_arg(start, "start")?;
    let opts = PlanOptions {
        effort: effort.parse().map_err(errors::value)?,
        ..PlanOptions::default()
    };
    py.detach(|| {
        let t = std::time::Instant::now();
        let p = boustro::plan(g, start, planner, &opts);
        let secs = t.elapsed().as_secs_f64();
        p.map(|_| secs)
    })
    .map_err(|e| errors::value(errors::chain_text(&e)))
}

/// A cell of the grid's default start rule, for Python (`default_start`,
/// `start_in_largest_area`).
pub fn start_rule(grid: &Bound<'_, PyAny>, largest: bool) -> PyResult<Option<(u32, u32)>> {
    let input = input(grid)?;
    let g = input.map().planned();
    let c: Option<Cell> = if largest {
        boustro::robot::start_in_largest_area(g)
    } else {
        default_start(g)
    };
    Ok(c.map(|c| (c.row, c.col)))
}
