//! `boustro.route` (A*, the CLI's `route`) and `boustro.validate` (the independent
//! validator).

use crate::convert::{self, cells_to_array};
use crate::errors;
use crate::plan::{Plan, connectivity, heuristic, input, zones_arg};
use boustro::astar::AStar;
use boustro::grid::path::CoveragePath;
use boustro::metrics::{Rules, Validation as V, validate_with};
use boustro::{Cell, Connectivity};
use numpy::{PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// A shortest path between two cells (A*), as the command line's ``route`` finds it.
#[pyclass(frozen, module = "boustro", name = "Route")]
#[derive(Debug)]
pub struct Route {
    from: Cell,
    to: Cell,
    conn: Connectivity,
    cells: Vec<Cell>,
    length: f64,
}

#[pymethods]
impl Route {
    /// The cells from ``a`` to ``b`` inclusive, ``(N, 2)`` int32.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        cells_to_array(py, &self.cells)
    }

    /// The exact length (a straight step 1, a diagonal ``sqrt(2)``).
    #[getter]
    fn length(&self) -> f64 {
        self.length
    }

    /// The command line's ``route --json`` document: ``{connectivity, from, length,
    /// path, to}``.
    fn to_json(&self) -> PyResult<String> {
        let doc = serde_json::json!({
            "from": self.from,
            "to": self.to,
            "connectivity": self.conn.degree(),
            "length": self.length,
            "path": self.cells,
        });
        serde_json::to_string_pretty(&doc)
            .map(|s| s + "\n")
            .map_err(|e| errors::value(format!("cannot write the route: {e}")))
    }

    fn __repr__(&self) -> String {
        format!(
            "Route({} -> {}, {} cells, length={:.3})",
            self.from,
            self.to,
            self.cells.len(),
            self.length
        )
    }
}

/// The shortest path from ``a`` to ``b`` (A*), as ``boustro route``.
///
/// Parameters
/// ----------
/// grid : Map or numpy.ndarray
///     As for :func:`plan` (a map's planned grid).
/// a, b : (row, col) or "ROW,COL"
///     From and to: free cells of the grid.
/// connectivity : int
///     8 (diagonals without corner cutting) or 4.
/// heuristic : str
///     ``"euclidean"``, ``"octile"`` or ``"manhattan"`` (not admissible with 8).
///
/// Returns
/// -------
/// Route
///     ``path`` (``(N, 2)`` int32, ``a`` to ``b``) and ``length``.
///
/// Raises
/// ------
/// ValueError
///     An end outside the map or on an obstacle, or no path between them, with the CLI's
///     message (which names the ends ``--from`` and ``--to``).
#[pyfunction]
#[pyo3(signature = (grid, a, b, *, connectivity=8, heuristic="euclidean"))]
pub fn route(
    py: Python<'_>,
    grid: &Bound<'_, PyAny>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    connectivity: u32,
    heuristic: &str,
) -> PyResult<Route> {
    let conn = self::connectivity(connectivity)?;
    let h = self::heuristic(heuristic)?;
    let from = convert::cell_arg(a, "--from")?;
    let to = convert::cell_arg(b, "--to")?;
    let input = input(grid)?;
    let map = input.map();
    let g = map.planned();
    let place = map.name();
    for (flag, cell) in [("--from", from), ("--to", to)] {
        if !g.contains(cell) {
            return Err(errors::value(errors::ctx(
                place,
                &format!(
                    "{flag} {cell} is outside the {} x {} map (expected a row below {} and a column below {})",
                    g.rows(),
                    g.cols(),
                    g.rows(),
                    g.cols()
                ),
            )));
        }
        if !g.is_free(cell) {
            return Err(errors::value(errors::ctx(
                place,
                &format!("{flag} {cell} is an obstacle (expected a free cell)"),
            )));
        }
    }
    let found = py
        .detach(|| {
            let mut search = AStar::new(g, conn).with_heuristic(h);
            search.route(from, to)
        })
        .map_err(|e| errors::value(errors::ctx(place, &errors::chain_text(&e))))?;
    let Some(r) = found else {
        return Err(errors::value(errors::ctx(
            place,
            &format!(
                "no path from {from} to {to} (expected two cells of one connected free area; they are in different components)"
            ),
        )));
    };
    Ok(Route {
        from,
        to,
        conn,
        length: r.length.to_f64(),
        cells: r.cells,
    })
}

/// What the independent validator found (``bool(v)`` is ``v.valid``).
#[pyclass(frozen, module = "boustro", name = "Validation")]
#[derive(Debug)]
pub struct Validation {
    v: V,
}

#[pymethods]
impl Validation {
    /// True when the walk starts at the start, every step is legal (no jump, no obstacle,
    /// no corner cut, no keep-out cell), it ends at the end asked for, it covers every
    /// reachable cell to cover, and its length is the one reported.
    #[getter]
    fn valid(&self) -> bool {
        self.v.is_valid()
    }

    /// One line: ``valid: N of M reachable cells covered`` or ``invalid: ...``.
    #[getter]
    fn summary(&self) -> String {
        self.v.summary()
    }

    /// Cells to cover reachable from the start.
    #[getter]
    fn reachable(&self) -> usize {
        self.v.reachable
    }

    /// Of them, the cells the walk visits.
    #[getter]
    fn covered(&self) -> usize {
        self.v.covered
    }

    /// How many reachable cells to cover the walk misses.
    #[getter]
    fn missed_count(&self) -> usize {
        self.v.missed_count
    }

    /// The first (at most 100) of them, ``(K, 2)`` int32.
    #[getter]
    fn missed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        cells_to_array(py, &self.v.missed)
    }

    /// Steps to a cell that is not a neighbour (or standing still).
    #[getter]
    fn jumps(&self) -> usize {
        self.v.jumps.len()
    }

    /// Steps onto an obstacle or off the map.
    #[getter]
    fn obstacle_entries(&self) -> usize {
        self.v.obstacle_entries.len()
    }

    /// Diagonal steps past a blocked corner.
    #[getter]
    fn corner_cuts(&self) -> usize {
        self.v.corner_cuts.len()
    }

    /// Steps onto a keep-out cell (or, with ``stay_inside``, a cell outside the region).
    #[getter]
    fn forbidden_entries(&self) -> usize {
        self.v.forbidden_entries.len()
    }

    /// The walk does not begin at the start.
    #[getter]
    fn wrong_start(&self) -> bool {
        self.v.wrong_start
    }

    /// The start is not a free cell of the map.
    #[getter]
    fn start_blocked(&self) -> bool {
        self.v.start_blocked
    }

    /// The walk does not end at the end asked for.
    #[getter]
    fn wrong_end(&self) -> bool {
        self.v.wrong_end
    }

    /// The length walked, by the straight-line length of every step.
    #[getter]
    fn walked_length(&self) -> f64 {
        self.v.walked_length
    }

    /// The length the walk was reported with (``length=``, the plan's, or the walked
    /// length).
    #[getter]
    fn reported_length(&self) -> f64 {
        self.v.reported_length
    }

    fn __bool__(&self) -> bool {
        self.v.is_valid()
    }

    fn __repr__(&self) -> String {
        format!("Validation({:?})", self.v.summary())
    }
}

/// An `(N, 2)` array-like of whole numbers as cells.
fn path_arg(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Vec<Cell>> {
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj,)).map_err(|_| {
        errors::type_error(format!(
            "the path is a {} (expected an (N, 2) array of [row, col] whole numbers)",
            convert::type_name(obj)
        ))
    })?;
    let a = arr.cast::<numpy::PyUntypedArray>().map_err(|_| {
        errors::type_error(
            "the path is not an array (expected an (N, 2) array of [row, col] whole numbers)",
        )
    })?;
    let kind: String = a.dtype().getattr("kind")?.extract()?;
    let shape = a.shape().to_vec();
    if a.ndim() != 2 || shape.get(1) != Some(&2) {
        return Err(errors::value(format!(
            "the path has shape {shape:?} (expected (N, 2): one [row, col] a line)"
        )));
    }
    if shape.first() == Some(&0) {
        return Err(errors::value(
            "the path has no cells (expected at least the start)",
        ));
    }
    if kind != "i" && kind != "u" {
        return Err(errors::type_error(format!(
            "the path has dtype {} (expected whole numbers: an integer array)",
            a.dtype().str().map(|s| s.to_string()).unwrap_or_default()
        )));
    }
    let wide = np.call_method1("ascontiguousarray", (arr, "int64"))?;
    let wide = wide
        .cast::<PyArray2<i64>>()
        .map_err(|e| errors::value(e.to_string()))?;
    let ro = wide
        .try_readonly()
        .map_err(|e| errors::value(e.to_string()))?;
    let view = ro.as_array();
    let mut cells = Vec::with_capacity(view.nrows());
    for (k, row) in view.rows().into_iter().enumerate() {
        let (Some(&r), Some(&c)) = (row.get(0), row.get(1)) else {
            continue;
        };
        match (u32::try_from(r), u32::try_from(c)) {
            (Ok(r), Ok(c)) => cells.push(Cell::new(r, c)),
            _ => {
                return Err(errors::value(format!(
                    "path entry {k} is [{r}, {c}] (expected a row and a column from 0 to {})",
                    u32::MAX
                )));
            }
        }
    }
    Ok(cells)
}

/// Check a walk with the independent validator (it shares no code with the planners).
///
/// Parameters
/// ----------
/// grid : Map or numpy.ndarray
///     The grid the walk claims to cover (a map's planned grid).
/// path : Plan or array-like
///     A :class:`Plan` (checked under its own zones, start and end), or an ``(N, 2)``
///     array-like of whole numbers ``[row, col]``.
/// start : (row, col), optional
///     Where the walk must begin; default its first cell.
/// connectivity : int, optional
///     8 (the default) or 4: which steps are legal.
/// region, keepout, stay_inside :
///     The zones the walk must respect, as for :func:`plan`.
/// end : (row, col), optional
///     Where the walk must end.
/// length : float, optional
///     The length the walk is claimed to have; default the walked length (a plan's own).
///
/// Returns
/// -------
/// Validation
///     ``valid``, a one-line ``summary`` and what was found; ``bool(v)`` is ``v.valid``.
#[pyfunction]
#[pyo3(signature = (
    grid, path, *, start=None, connectivity=None, region=None, keepout=None,
    stay_inside=false, end=None, length=None
))]
#[allow(clippy::too_many_arguments)]
pub fn validate(
    py: Python<'_>,
    grid: &Bound<'_, PyAny>,
    path: &Bound<'_, PyAny>,
    start: Option<&Bound<'_, PyAny>>,
    connectivity: Option<u32>,
    region: Option<&Bound<'_, PyAny>>,
    keepout: Option<&Bound<'_, PyAny>>,
    stay_inside: bool,
    end: Option<&Bound<'_, PyAny>>,
    length: Option<f64>,
) -> PyResult<Validation> {
    let input = input(grid)?;
    let map = input.map();
    let g = map.planned();
    // a Plan: its walk under its own rules
    if let Ok(plan) = path.cast::<Plan>() {
        let p = plan.get().inner();
        if region.is_some() || keepout.is_some() || end.is_some() || start.is_some() {
            return Err(errors::value(
                "a Plan is validated under its own zones, start and end (expected only the grid with a Plan, or the path as an array)",
            ));
        }
        let (pr, pc) = plan.get().grid_shape();
        if (g.rows(), g.cols()) != (pr, pc) {
            return Err(errors::value(format!(
                "the plan was made on a {pr} x {pc} grid, and this grid is {} x {} (expected the grid it was planned on)",
                g.rows(),
                g.cols()
            )));
        }
        let v = py.detach(|| validate_with(g, &p.path, length.unwrap_or(p.length()), &p.rules()));
        return Ok(Validation { v });
    }
    let cells = path_arg(py, path)?;
    let conn = match connectivity {
        Some(n) => self::connectivity(n)?,
        None => Connectivity::Eight,
    };
    let start = match start {
        Some(s) => convert::cell_arg(s, "start")?,
        None => cells.first().copied().unwrap_or(Cell::new(0, 0)),
    };
    let end = end.map(|e| convert::cell_arg(e, "end")).transpose()?;
    let (zones, _) = zones_arg(region, keepout, stay_inside, map)?;
    let mut walk = CoveragePath::new(start, conn);
    // the validator reads the start, the connectivity and the cells, never the legs
    walk.cells = cells;
    let rules = Rules {
        end,
        ..zones.rules(None)
    };
    let mut v = py.detach(|| validate_with(g, &walk, length.unwrap_or(0.0), &rules));
    if length.is_none() {
        v.reported_length = v.walked_length;
    }
    Ok(Validation { v })
}
