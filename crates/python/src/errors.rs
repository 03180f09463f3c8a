//! Errors as Python exceptions, with the command line's messages.
//!
//! The CLI prints `boustro: error: MESSAGE`; Python raises the same `MESSAGE`:
//! `OSError` (its subclass for the system's reason: `FileNotFoundError`,
//! `PermissionError`, `IsADirectoryError`) when a file cannot be read, `ValueError` for
//! bad contents and bad values, `TypeError` for an argument of the wrong type.

use boustro::robot::LoadError;
use pyo3::PyErr;
use pyo3::exceptions::{
    PyFileNotFoundError, PyIsADirectoryError, PyOSError, PyPermissionError, PyTypeError,
    PyValueError,
};
use std::path::Path;

/// A message on one line, as the CLI prints it (runs of white space become one space).
pub fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `ValueError(message)`.
pub fn value(msg: impl AsRef<str>) -> PyErr {
    PyValueError::new_err(one_line(msg.as_ref()))
}

/// `TypeError(message)`.
pub fn type_error(msg: impl AsRef<str>) -> PyErr {
    PyTypeError::new_err(one_line(msg.as_ref()))
}

/// The `OSError` subclass for an I/O error kind, with `message`.
pub fn os(kind: std::io::ErrorKind, msg: impl AsRef<str>) -> PyErr {
    let msg = one_line(msg.as_ref());
    match kind {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(msg),
        std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(msg),
        std::io::ErrorKind::IsADirectory => PyIsADirectoryError::new_err(msg),
        _ => PyOSError::new_err(msg),
    }
}

/// An error and its causes on one line, leaving out a cause whose text the message
/// already holds (as the CLI's `one_line` does for its error chains).
pub fn chain_text(e: &(dyn std::error::Error + 'static)) -> String {
    let mut msg = String::new();
    let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(c) = cause {
        let text = c.to_string();
        if !msg.contains(&text) {
            if !msg.is_empty() {
                msg.push_str(": ");
            }
            msg.push_str(&text);
        }
        cause = c.source();
    }
    one_line(&msg)
}

/// A reader error as the command line reports it: a map refused for its size names the
/// option that raises the limit (`--max-cells`, `max_cells=` here); a file that cannot be
/// read is an `OSError`.
pub fn load(e: LoadError) -> PyErr {
    match &e {
        LoadError::TooLarge {
            path,
            rows,
            cols,
            limit,
        } => value(format!(
            "{}: {rows} rows x {cols} columns exceeds --max-cells {limit} (expected at most {limit} cells; raise --max-cells if this map is intended)",
            path.display()
        )),
        LoadError::Io { source, .. } | LoadError::MissingImage { source, .. } => {
            os(source.kind(), chain_text(&e))
        }
        LoadError::Map(boustro::grid::io::MapError::Io { source, .. }) => {
            os(source.kind(), chain_text(&e))
        }
        _ => value(chain_text(&e)),
    }
}

/// A zone file's error: an `OSError` when the file itself cannot be opened (the reader
/// reports that as a zone error with the system's reason in its text), else as [`load`].
pub fn zone(e: LoadError, path: &Path) -> PyErr {
    if let LoadError::Zone { .. } = e
        && let Err(io) = std::fs::File::open(path).and_then(|f| f.metadata())
    {
        return os(io.kind(), chain_text(&e));
    }
    if let LoadError::Zone { .. } = e
        && path.is_dir()
    {
        return os(std::io::ErrorKind::IsADirectory, chain_text(&e));
    }
    load(e)
}

/// `message` after the map's name, as the CLI puts it (`maps/h1.map: start 9,9 is ...`);
/// `message` alone for a grid without a file.
pub fn ctx(place: Option<&str>, msg: &str) -> String {
    match place {
        Some(p) => format!("{p}: {msg}"),
        None => msg.to_string(),
    }
}
