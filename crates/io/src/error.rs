//! The one error type of this crate.

use boustro_grid::io::MapError;
use std::path::PathBuf;

/// Why a map could not be read or reduced. Every variant displays as one line that names
/// the file and says what was expected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// A file could not be read.
    #[error("{}: cannot read the file: {source} (expected a readable map file)", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// The image a ROS YAML names could not be read.
    #[error(
        "{}: cannot read the image {} named by `image:`: {source} (expected an image file at that path, relative to the YAML's folder)",
        yaml.display(),
        image.display()
    )]
    MissingImage {
        /// The YAML file.
        yaml: PathBuf,
        /// The image path, resolved against the YAML's folder.
        image: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// The YAML text is not valid YAML, or a value has the wrong type.
    #[error("{}{}: {message}", path.display(), location(*line, *column))]
    Yaml {
        /// The YAML file.
        path: PathBuf,
        /// 1-based line, where the YAML parser gives one.
        line: Option<u64>,
        /// 1-based column, where the YAML parser gives one.
        column: Option<u64>,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A ROS map key is missing or has a value out of range.
    #[error("{}: {message}", path.display())]
    BadKey {
        /// The YAML file.
        path: PathBuf,
        /// The key.
        key: &'static str,
        /// What was wrong and what was expected.
        message: String,
    },
    /// The image could not be decoded (not a PNG or PGM, truncated, corrupt).
    #[error("{}: {message}", path.display())]
    Image {
        /// The image file.
        path: PathBuf,
        /// What was wrong and what was expected.
        message: String,
    },
    /// The map has more cells than allowed; refused before decoding (the only "too
    /// large" error this crate returns: a Moving AI or ASCII reader's is turned into it).
    #[error(
        "{}: {rows} rows x {cols} columns exceeds the limit of {limit} cells (expected at most {limit} cells; raise the cell limit if this is intended)",
        path.display()
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Rows (image height).
        rows: u64,
        /// Columns (image width).
        cols: u64,
        /// The limit in force.
        limit: u64,
    },
    /// A zone file (a region to cover or a keep-out mask, see [`crate::zones`]) cannot be
    /// read, is malformed, or does not fit the map.
    #[error("{}{}: {message}", path.display(), location(*line, *column))]
    Zone {
        /// The zone file.
        path: PathBuf,
        /// 1-based line, where the JSON parser gives one.
        line: Option<u64>,
        /// 1-based column, where the JSON parser gives one.
        column: Option<u64>,
        /// What was wrong and what was expected.
        message: String,
    },
    /// An option has a value that cannot work (for example a tool smaller than a cell).
    #[error("{0}")]
    BadOption(String),
    /// A Moving AI or ASCII map could not be read.
    #[error(transparent)]
    Map(MapError),
}

impl From<MapError> for LoadError {
    fn from(e: MapError) -> Self {
        match e {
            MapError::TooLarge {
                path,
                rows,
                cols,
                limit,
            } => LoadError::TooLarge {
                path,
                rows,
                cols,
                limit,
            },
            e => LoadError::Map(e),
        }
    }
}

/// The line and column (from 1) of the first byte of `bytes` that is not UTF-8, for the
/// error `e` of `std::str::from_utf8(bytes)`.
pub(crate) fn utf8_error_at(bytes: &[u8], e: &std::str::Utf8Error) -> (usize, usize) {
    let before = bytes.get(..e.valid_up_to()).unwrap_or_default();
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
    (line, column)
}

fn location(line: Option<u64>, column: Option<u64>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}:{c}"),
        (Some(l), None) => format!(":{l}"),
        _ => String::new(),
    }
}
