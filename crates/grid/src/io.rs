//! Map readers and writers: Moving AI `.map` and plain ASCII rows.
//!
//! Every reader reports the first problem with the file name, the 1-based line and column,
//! and what was expected, and refuses a map larger than [`ReadOptions::max_cells`] before
//! allocating it.
//!
//! Moving AI format (`type octile`, `height H`, `width W`, `map`, then `H` rows of `W`
//! characters): `.`, `G` and `S` are free; `@`, `O`, `T` and `W` are blocked. CRLF line
//! endings are accepted. ASCII format: one row per line, `.` free and `#` blocked.

use crate::{Cell, Grid, GridError};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Errors reading a map.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// The file could not be read.
    #[error("{path}: cannot read the file: {source} (expected a readable map file)")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// The text is not a valid map.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// The file (or `<input>`).
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// The header asks for more cells than allowed.
    #[error(
        "{path}: {rows} x {cols} cells exceeds the limit of {limit} cells (expected at most {limit} cells; raise the cell limit if this is intended)"
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Rows in the header.
        rows: u64,
        /// Columns in the header.
        cols: u64,
        /// The limit in force.
        limit: u64,
    },
    /// The file's format could not be told from its name or contents.
    #[error(
        "{path}: unknown map format (expected a Moving AI .map file or ASCII rows of '.' and '#')"
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
}

/// The folder of the shared benchmark maps: `$BOUSTRO_SHARED_MAPS` if set, else
/// `shared/maps` beside the workspace root `workspace` (that is, `workspace/../shared/maps`).
/// Whether it exists is the caller's question (tests skip when it does not).
///
/// ```
/// use boustro_grid::io::shared_maps_dir;
/// use std::path::Path;
/// if std::env::var_os("BOUSTRO_SHARED_MAPS").is_none() {
///     assert_eq!(shared_maps_dir(Path::new("/w/boustro")), Path::new("/w/boustro/../shared/maps"));
/// }
/// ```
pub fn shared_maps_dir(workspace: &Path) -> PathBuf {
    std::env::var_os("BOUSTRO_SHARED_MAPS")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("../shared/maps"))
}

/// Options for the readers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReadOptions {
    /// The largest number of cells accepted (default [`Grid::DEFAULT_CELL_LIMIT`]).
    pub max_cells: u64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            max_cells: Grid::DEFAULT_CELL_LIMIT,
        }
    }
}

/// The map formats this module reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapFormat {
    /// Moving AI `.map`.
    MovingAi,
    /// ASCII rows of `.` and `#`.
    Ascii,
}

impl MapFormat {
    /// The format for a file name: `.map` is Moving AI, `.txt` and `.ascii` are ASCII.
    pub fn from_path(path: &Path) -> Option<MapFormat> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "map" => Some(MapFormat::MovingAi),
            "txt" | "ascii" => Some(MapFormat::Ascii),
            _ => None,
        }
    }
}

/// Read a map file, choosing the format by extension (and, failing that, by contents:
/// a first line starting with `type` means Moving AI).
pub fn read_map(path: &Path, opts: ReadOptions) -> Result<Grid, MapError> {
    let bytes = std::fs::read(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let format = match MapFormat::from_path(path) {
        Some(f) => f,
        None if bytes.starts_with(b"type") => MapFormat::MovingAi,
        None if bytes
            .iter()
            .all(|b| matches!(b, b'.' | b'#' | b'\n' | b'\r'))
            && !bytes.is_empty() =>
        {
            MapFormat::Ascii
        }
        None => {
            return Err(MapError::UnknownFormat {
                path: path.to_path_buf(),
            });
        }
    };
    let text = decode_utf8(&bytes, path)?;
    match format {
        MapFormat::MovingAi => parse_movingai(text, path, opts),
        MapFormat::Ascii => parse_ascii(text, path, opts),
    }
}

fn decode_utf8<'a>(bytes: &'a [u8], path: &Path) -> Result<&'a str, MapError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let before = &bytes[..e.valid_up_to()];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        MapError::Parse {
            path: path.to_path_buf(),
            line,
            column,
            message: "the file is not UTF-8 text (expected a text map)".into(),
        }
    })
}

fn parse_err(path: &Path, line: usize, column: usize, message: impl Into<String>) -> MapError {
    MapError::Parse {
        path: path.to_path_buf(),
        line,
        column,
        message: message.into(),
    }
}

/// Lines without their `\n` or `\r\n`, numbered from 1 (no empty line after the last `\n`).
fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().map(|(i, l)| (i + 1, l))
}

/// Parse the text of a Moving AI map. `path` names it in errors.
///
/// ```
/// use boustro_grid::io::{parse_movingai, ReadOptions};
/// use std::path::Path;
/// let text = "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@.\r\nGTS\r\n";
/// let g = parse_movingai(text, Path::new("m.map"), ReadOptions::default()).unwrap();
/// assert_eq!((g.rows(), g.cols(), g.free_count()), (2, 3, 4));
///
/// let err = parse_movingai("type octile\nheight 2\nwidth 3\nmap\n.@.\n.x.\n", Path::new("m.map"),
///     ReadOptions::default()).unwrap_err();
/// assert_eq!(err.to_string(),
///     "m.map:6:2: unexpected character 'x' (expected '.', 'G', 'S' free or '@', 'O', 'T', 'W' blocked)");
/// ```
pub fn parse_movingai(text: &str, path: &Path, opts: ReadOptions) -> Result<Grid, MapError> {
    let mut lines = numbered_lines(text);
    let mut next_header = |key: &str| -> Result<(usize, String), MapError> {
        loop {
            let Some((n, line)) = lines.next() else {
                return Err(parse_err(
                    path,
                    text.lines().count() + 1,
                    1,
                    format!("unexpected end of file (expected the header line `{key}`)"),
                ));
            };
            if line.trim().is_empty() {
                continue;
            }
            let mut words = line.split_whitespace();
            let first = words.next().unwrap_or("");
            if first != key {
                return Err(parse_err(
                    path,
                    n,
                    1,
                    format!(
                        "unexpected header line {:?} (expected `{key}`)",
                        line.trim()
                    ),
                ));
            }
            return Ok((n, words.collect::<Vec<_>>().join(" ")));
        }
    };
    let (n, kind) = next_header("type")?;
    if kind.is_empty() {
        return Err(parse_err(
            path,
            n,
            6,
            "expected a map type after `type` (for example `type octile`)",
        ));
    }
    let mut dim = |key: &str| -> Result<u64, MapError> {
        let (n, value) = next_header(key)?;
        value.parse::<u64>().map_err(|_| {
            parse_err(
                path,
                n,
                key.len() + 2,
                format!("{value:?} is not a whole number (expected the {key} after `{key}`)"),
            )
        })
    };
    let height = dim("height")?;
    let width = dim("width")?;
    let (n, rest) = next_header("map")?;
    if !rest.is_empty() {
        return Err(parse_err(
            path,
            n,
            5,
            format!("unexpected {rest:?} after `map` (expected nothing)"),
        ));
    }
    let mut grid = Grid::try_new(height, width, opts.max_cells).map_err(|e| match e {
        GridError::TooLarge { rows, cols, limit } => MapError::TooLarge {
            path: path.to_path_buf(),
            rows,
            cols,
            limit,
        },
        other => parse_err(path, n, 1, other.to_string()),
    })?;
    let mut row = 0u64;
    for (n, line) in lines {
        if row == height {
            if line.trim().is_empty() {
                continue;
            }
            return Err(parse_err(
                path,
                n,
                1,
                format!("more map rows than the header declares (expected {height})"),
            ));
        }
        let mut col = 0u64;
        for (i, ch) in line.chars().enumerate() {
            let free = match ch {
                '.' | 'G' | 'S' => true,
                '@' | 'O' | 'T' | 'W' => false,
                other => {
                    return Err(parse_err(
                        path,
                        n,
                        i + 1,
                        format!(
                            "unexpected character {other:?} (expected '.', 'G', 'S' free or '@', 'O', 'T', 'W' blocked)"
                        ),
                    ));
                }
            };
            if col == width {
                return Err(parse_err(
                    path,
                    n,
                    i + 1,
                    format!(
                        "row has more than {width} columns (expected {width} as the header declares)"
                    ),
                ));
            }
            if free {
                grid.set_free(Cell::new(row as u32, col as u32), true);
            }
            col += 1;
        }
        if col != width {
            return Err(parse_err(
                path,
                n,
                line.chars().count() + 1,
                format!("row has {col} columns (expected {width} as the header declares)"),
            ));
        }
        row += 1;
    }
    if row != height {
        return Err(parse_err(
            path,
            text.lines().count() + 1,
            1,
            format!("found {row} map rows (expected {height} as the header declares)"),
        ));
    }
    Ok(grid)
}

/// Parse ASCII rows (`.` free, `#` blocked). `path` names it in errors.
///
/// ```
/// use boustro_grid::io::{parse_ascii, ReadOptions};
/// use std::path::Path;
/// let g = parse_ascii("..#\n...\n", Path::new("a.txt"), ReadOptions::default()).unwrap();
/// assert_eq!(g.free_count(), 5);
/// ```
pub fn parse_ascii(text: &str, path: &Path, opts: ReadOptions) -> Result<Grid, MapError> {
    let rows = text
        .lines()
        .filter(|l| !l.trim_end_matches('\r').is_empty())
        .count() as u64;
    let cols = text
        .lines()
        .next()
        .map_or(0, |l| l.trim_end_matches('\r').chars().count()) as u64;
    if rows == 0 {
        return Err(parse_err(
            path,
            1,
            1,
            "empty map (expected rows of '.' and '#')",
        ));
    }
    if rows.saturating_mul(cols) > opts.max_cells {
        return Err(MapError::TooLarge {
            path: path.to_path_buf(),
            rows,
            cols,
            limit: opts.max_cells,
        });
    }
    Grid::from_ascii(text).map_err(|e| match e {
        GridError::RaggedRow {
            line,
            expected,
            found,
        } => parse_err(
            path,
            line,
            found.min(expected) + 1,
            format!("row has {found} columns (expected {expected} like the first row)"),
        ),
        GridError::BadChar {
            line,
            column,
            found,
        } => parse_err(
            path,
            line,
            column,
            format!("unexpected character {found:?} (expected '.' free or '#' blocked)"),
        ),
        other => parse_err(path, 1, 1, other.to_string()),
    })
}

/// The grid as a Moving AI map (`.` free, `@` blocked, LF line endings).
///
/// ```
/// use boustro_grid::{io::to_movingai, Grid};
/// let g = Grid::from_ascii(".#\n..").unwrap();
/// assert_eq!(to_movingai(&g), "type octile\nheight 2\nwidth 2\nmap\n.@\n..\n");
/// ```
pub fn to_movingai(grid: &Grid) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "type octile\nheight {}\nwidth {}\nmap\n",
        grid.rows(),
        grid.cols()
    );
    s.push_str(&grid.to_ascii().replace('#', "@"));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(text: &str) -> Result<Grid, MapError> {
        parse_movingai(text, Path::new("t.map"), ReadOptions::default())
    }

    #[test]
    fn header_errors_name_line_and_expectation() {
        let e = p("").unwrap_err().to_string();
        assert!(
            e.contains("unexpected end of file") && e.contains("`type`"),
            "{e}"
        );
        let e = p("type octile\nheight x\n").unwrap_err().to_string();
        assert_eq!(
            e,
            "t.map:2:8: \"x\" is not a whole number (expected the height after `height`)"
        );
        let e = p("type octile\nwidth 3\n").unwrap_err().to_string();
        assert!(
            e.starts_with("t.map:2:1: unexpected header line \"width 3\" (expected `height`)"),
            "{e}"
        );
    }

    #[test]
    fn row_count_and_width_must_match_header() {
        let e = p("type octile\nheight 2\nwidth 2\nmap\n..\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("found 1 map rows (expected 2"), "{e}");
        let e = p("type octile\nheight 1\nwidth 2\nmap\n...\n")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "t.map:5:3: row has more than 2 columns (expected 2 as the header declares)"
        );
        let e = p("type octile\nheight 1\nwidth 3\nmap\n..\n")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "t.map:5:3: row has 2 columns (expected 3 as the header declares)"
        );
        let e = p("type octile\nheight 1\nwidth 2\nmap\n..\n..\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("more map rows than the header declares (expected 1)"),
            "{e}"
        );
    }

    #[test]
    fn huge_header_is_refused_before_allocating() {
        let e = p("type octile\nheight 1000000000\nwidth 1000000000\nmap\n").unwrap_err();
        assert!(
            matches!(
                e,
                MapError::TooLarge {
                    rows: 1_000_000_000,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn movingai_round_trip() {
        let g = Grid::from_ascii("..#.\n#...\n....").unwrap();
        let back = p(&to_movingai(&g)).unwrap();
        assert_eq!(back, g);
    }

    #[test]
    fn ascii_errors() {
        let e = parse_ascii("..\n.x\n", Path::new("a.txt"), ReadOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.txt:2:2: unexpected character 'x' (expected '.' free or '#' blocked)"
        );
        let e = parse_ascii("", Path::new("a.txt"), ReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("empty map"));
    }
}
