//! numpy arrays and Python values to and from Boustro's types.

use crate::errors;
use boustro::{Cell, Grid};
use numpy::ndarray::ArrayView2;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};

/// The size of a 2-D array as `(rows, cols)` in the grid's `u32`s.
fn dims(shape: &[usize], what: &str) -> PyResult<(u32, u32)> {
    let (Some(&r), Some(&c)) = (shape.first(), shape.get(1)) else {
        return Err(errors::value(format!(
            "the {what} has {} dimensions (expected a 2-D array of rows and columns)",
            shape.len()
        )));
    };
    match (u32::try_from(r), u32::try_from(c)) {
        (Ok(r), Ok(c)) => Ok((r, c)),
        _ => Err(errors::value(format!(
            "the {what} is {r} x {c} cells (expected at most {} rows and columns)",
            u32::MAX
        ))),
    }
}

/// The cells of a 2-D bool or uint8 array as a row-major `Vec<bool>` (`True` or nonzero
/// marks a cell), with its shape. Any memory layout (C or Fortran order, strided views).
pub fn bool_cells(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(u32, u32, Vec<bool>)> {
    fn collect<T: Copy>(v: ArrayView2<'_, T>, on: impl Fn(T) -> bool) -> Vec<bool> {
        // `iter` walks in logical (row-major) order whatever the strides
        v.iter().map(|&x| on(x)).collect()
    }
    if let Ok(a) = obj.cast::<PyArray2<bool>>() {
        let ro = a
            .try_readonly()
            .map_err(|e| errors::value(format!("the {what} cannot be read: {e}")))?;
        let (r, c) = dims(ro.shape(), what)?;
        return Ok((r, c, collect(ro.as_array(), |x| x)));
    }
    if let Ok(a) = obj.cast::<PyArray2<u8>>() {
        let ro = a
            .try_readonly()
            .map_err(|e| errors::value(format!("the {what} cannot be read: {e}")))?;
        let (r, c) = dims(ro.shape(), what)?;
        return Ok((r, c, collect(ro.as_array(), |x| x != 0)));
    }
    if let Ok(a) = obj.cast::<PyUntypedArray>() {
        if a.ndim() != 2 {
            return Err(errors::value(format!(
                "the {what} has {} dimensions (expected a 2-D array of rows and columns)",
                a.ndim()
            )));
        }
        let dtype = a.dtype().str().map(|s| s.to_string()).unwrap_or_default();
        return Err(errors::type_error(format!(
            "the {what} has dtype {dtype} (expected bool or uint8, True or nonzero marking a cell; convert with .astype(bool))"
        )));
    }
    Err(errors::type_error(format!(
        "the {what} is a {} (expected a 2-D numpy array of bool or uint8{})",
        type_name(obj),
        if what == "grid" {
            ", or a boustro.Map"
        } else {
            ""
        }
    )))
}

/// A grid from a 2-D bool or uint8 array: `True` (nonzero) is a free cell.
pub fn grid_from_array(obj: &Bound<'_, PyAny>) -> PyResult<Grid> {
    let (rows, cols, cells) = bool_cells(obj, "grid")?;
    grid_from_cells(rows, cols, &cells)
}

/// A grid of `rows x cols` whose free cells are the `true` entries (row-major).
pub fn grid_from_cells(rows: u32, cols: u32, cells: &[bool]) -> PyResult<Grid> {
    let mut g = Grid::try_new(u64::from(rows), u64::from(cols), u64::MAX)
        .map_err(|e| errors::value(format!("the grid cannot be made: {e}")))?;
    for (i, _) in cells.iter().enumerate().filter(|(_, f)| **f) {
        g.set_free(g.cell(i), true);
    }
    Ok(g)
}

/// The grid as a `(rows, cols)` bool array, `True` for free cells.
pub fn grid_to_array<'py>(py: Python<'py>, g: &Grid) -> PyResult<Bound<'py, PyArray2<bool>>> {
    let cells: Vec<bool> = (0..g.len()).map(|i| g.is_free_index(i)).collect();
    PyArray1::from_vec(py, cells).reshape([g.rows() as usize, g.cols() as usize])
}

/// Cells as an `(N, 2)` int32 array of `[row, col]`.
pub fn cells_to_array<'py>(py: Python<'py>, cells: &[Cell]) -> PyResult<Bound<'py, PyArray2<i32>>> {
    let mut flat = Vec::with_capacity(cells.len() * 2);
    for c in cells {
        // rows and columns of a grid fit i32 unless the grid has over 2^31 rows: then
        // saturate (such a grid takes 2^31 x cols bits; not a grid anyone plans on)
        flat.push(i32::try_from(c.row).unwrap_or(i32::MAX));
        flat.push(i32::try_from(c.col).unwrap_or(i32::MAX));
    }
    PyArray1::from_vec(py, flat).reshape([cells.len(), 2])
}

/// Flags as a 1-D bool array.
pub fn flags_to_array<'py>(py: Python<'py>, flags: Vec<bool>) -> Bound<'py, PyArray1<bool>> {
    PyArray1::from_vec(py, flags)
}

/// The Python type name of `obj`, for messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "object".to_string())
}

/// A cell argument: a `(row, col)` pair of whole numbers of at least 0 (tuple, list or
/// array), or the CLI's text `"ROW,COL"`.
pub fn cell_arg(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Cell> {
    if let Ok(s) = obj.cast::<PyString>() {
        let text = s.to_cow()?;
        // the CLI's message for an unparsable cell
        return Cell::parse(&text).ok_or_else(|| {
            errors::value(format!(
                "{what} {text:?} is not a cell (expected ROW,COL with whole numbers, for example 4,0)"
            ))
        });
    }
    let bad = || {
        errors::value(format!(
            "{what} {} is not a cell (expected (row, col) with whole numbers of at least 0, for example (4, 0))",
            obj.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    };
    let items: Vec<Bound<'_, PyAny>> = if let Ok(t) = obj.cast::<PyTuple>() {
        t.iter().collect()
    } else if let Ok(l) = obj.cast::<PyList>() {
        l.iter().collect()
    } else if obj.cast::<PyUntypedArray>().is_ok() {
        obj.try_iter()?.collect::<PyResult<_>>()?
    } else {
        return Err(errors::type_error(format!(
            "{what} is a {} (expected a (row, col) pair of whole numbers, or \"ROW,COL\")",
            type_name(obj)
        )));
    };
    let [r, c] = items.as_slice() else {
        return Err(bad());
    };
    // whole numbers only: Python ints and numpy integers, not floats or bools
    let whole = |v: &Bound<'_, PyAny>| -> Option<u32> {
        if v.is_instance_of::<pyo3::types::PyBool>() || v.is_instance_of::<pyo3::types::PyFloat>() {
            return None;
        }
        v.call_method0("__index__").ok()?.extract::<u32>().ok()
    };
    match (whole(r), whole(c)) {
        (Some(r), Some(c)) => Ok(Cell::new(r, c)),
        _ => Err(bad()),
    }
}

/// A JSON value as the Python value `json.loads` would give.
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_u64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for x in items {
                list.append(json_to_py(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let d = PyDict::new(py);
            for (k, x) in map {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A serialisable value as a Python dict (or list, number, ...), through JSON.
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(v)
        .map_err(|e| errors::value(format!("cannot convert to Python: {e}")))?;
    json_to_py(py, &value)
}
