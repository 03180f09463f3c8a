//! `boustro._boustro`: the native half of the Python package `boustro` (PyO3, abi3).
//!
//! numpy grids (or maps read from files) in, coverage paths out, through the facade crate
//! `boustro` exactly as the command line uses it: `plan` is the CLI's `plan`, `Plan.to_json`
//! its `--json` document byte for byte, `load_map` its map reading and `--tool-size` /
//! `--inflate` reduction, `route` its `route`, and every bad input raises the message the
//! CLI prints (without `boustro: error: `). The GIL is released while planning, reading,
//! measuring and writing, so Python threads plan maps in parallel.
//!
//! The Python half (`python/boustro/__init__.py`) re-exports this module; the stubs
//! (`__init__.pyi`) document the API. No function here panics on user input: every
//! failure is returned as a Python exception (the crate denies `unwrap`, `expect`,
//! `panic!` and slice indexing).

mod convert;
mod errors;
mod map;
mod plan;
mod route;

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The planners, ``{name: description}``, in the order ``boustro planners`` lists them.
#[pyfunction]
fn planners(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for p in boustro::planners() {
        d.set_item(p.name(), p.description())?;
    }
    Ok(d)
}

/// The paper's start rule: the free cell nearest the lower-left corner, ``(row, col)``,
/// or ``None`` when the grid has no free cell.
#[pyfunction]
fn default_start(grid: &Bound<'_, PyAny>) -> PyResult<Option<(u32, u32)>> {
    plan::start_rule(grid, false)
}

/// The paper's start rule within the largest connected free area (the default start on
/// ROS and image maps), ``(row, col)``, or ``None`` when the grid has no free cell.
#[pyfunction]
fn start_in_largest_area(grid: &Bound<'_, PyAny>) -> PyResult<Option<(u32, u32)>> {
    plan::start_rule(grid, true)
}

/// The native module.
#[pymodule]
fn _boustro(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DEFAULT_PLANNER", boustro::DEFAULT_PLANNER)?;
    m.add("DEFAULT_MAX_CELLS", boustro::Grid::DEFAULT_CELL_LIMIT)?;
    m.add_class::<map::Map>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<route::Route>()?;
    m.add_class::<route::Validation>()?;
    m.add_function(wrap_pyfunction!(map::load_map, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(route::route, m)?)?;
    m.add_function(wrap_pyfunction!(route::validate, m)?)?;
    m.add_function(wrap_pyfunction!(planners, m)?)?;
    m.add_function(wrap_pyfunction!(default_start, m)?)?;
    m.add_function(wrap_pyfunction!(start_in_largest_area, m)?)?;
    m.add_function(wrap_pyfunction!(map::_map_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_plan_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_rust_plan_seconds, m)?)?;
    Ok(())
}
