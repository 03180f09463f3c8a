use crate::{Cell, Connectivity, Length};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Errors building a grid from values.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// The rows of an ASCII picture have different lengths.
    #[error("line {line}: expected {expected} columns, found {found}")]
    RaggedRow {
        /// 1-based line number.
        line: usize,
        /// Columns of the first row.
        expected: usize,
        /// Columns of this row.
        found: usize,
    },
    /// A character that is neither free nor blocked.
    #[error(
        "line {line}, column {column}: unexpected character {found:?}, expected '.' (free) or '#' (blocked)"
    )]
    BadChar {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The character found.
        found: char,
    },
    /// More cells than the limit, or too many to address.
    #[error("{rows} x {cols} cells exceeds the limit of {limit} cells")]
    TooLarge {
        /// Rows asked for.
        rows: u64,
        /// Columns asked for.
        cols: u64,
        /// The limit in force.
        limit: u64,
    },
    /// A serialised grid whose bit vector does not fit its size.
    #[error("a {rows} x {cols} grid needs {expected} words of bits, found {found}")]
    BadBits {
        /// Rows.
        rows: u32,
        /// Columns.
        cols: u32,
        /// Words needed.
        expected: usize,
        /// Words present.
        found: usize,
    },
    /// The cells fit the limit, but memory for them could not be allocated.
    #[error(
        "cannot allocate memory for {rows} x {cols} cells (expected a map that fits in memory; lower the cell limit)"
    )]
    OutOfMemory {
        /// Rows asked for.
        rows: u64,
        /// Columns asked for.
        cols: u64,
    },
    /// The postcard bytes could not be decoded.
    #[error("binary grid: {0}")]
    Binary(String),
}

/// A rectangular occupancy grid of free and blocked cells (the paper's Eq. 1).
///
/// Cells outside the grid count as blocked. Free cells are stored one bit each.
///
/// ```
/// use boustro_grid::{Cell, Grid};
/// let mut g = Grid::new(2, 3); // all blocked
/// g.set_free(Cell::new(1, 2), true);
/// assert!(g.is_free(Cell::new(1, 2)));
/// assert!(!g.is_free(Cell::new(0, 0)));
/// assert!(!g.is_free(Cell::new(5, 5))); // outside
/// assert_eq!(g.to_ascii(), "###\n##.\n");
/// ```
#[derive(Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "GridRepr", into = "GridRepr")]
pub struct Grid {
    rows: u32,
    cols: u32,
    free: Vec<u64>,
    free_count: usize,
}

#[derive(Serialize, Deserialize)]
struct GridRepr {
    rows: u32,
    cols: u32,
    free: Vec<u64>,
}

impl TryFrom<GridRepr> for Grid {
    type Error = GridError;
    fn try_from(r: GridRepr) -> Result<Self, GridError> {
        let cells = r.rows as usize * r.cols as usize;
        let expected = cells.div_ceil(64);
        if r.free.len() != expected {
            return Err(GridError::BadBits {
                rows: r.rows,
                cols: r.cols,
                expected,
                found: r.free.len(),
            });
        }
        let mut free = r.free;
        if !cells.is_multiple_of(64)
            && let Some(last) = free.last_mut()
        {
            *last &= (1u64 << (cells % 64)) - 1;
        }
        let free_count = free.iter().map(|w| w.count_ones() as usize).sum();
        Ok(Grid {
            rows: r.rows,
            cols: r.cols,
            free,
            free_count,
        })
    }
}

impl From<Grid> for GridRepr {
    fn from(g: Grid) -> Self {
        GridRepr {
            rows: g.rows,
            cols: g.cols,
            free: g.free,
        }
    }
}

impl fmt::Debug for Grid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Grid {}x{} ({} free)\n{}",
            self.rows,
            self.cols,
            self.free_count,
            self.to_ascii()
        )
    }
}

impl Grid {
    /// Default limit on the number of cells a reader accepts (100 million).
    pub const DEFAULT_CELL_LIMIT: u64 = 100_000_000;

    /// A grid of `rows x cols` blocked cells.
    ///
    /// # Panics
    /// If `rows * cols` does not fit in memory addressing; use [`Grid::try_new`] for sizes
    /// that come from user input.
    pub fn new(rows: u32, cols: u32) -> Self {
        let cells = rows as usize * cols as usize;
        Grid {
            rows,
            cols,
            free: vec![0; cells.div_ceil(64)],
            free_count: 0,
        }
    }

    /// A grid of blocked cells, refusing more than `limit` cells before allocating, and
    /// returning [`GridError::OutOfMemory`] instead of aborting when the memory for a
    /// grid within the limit cannot be had.
    ///
    /// ```
    /// use boustro_grid::{Grid, GridError};
    /// assert!(Grid::try_new(1_000_000_000, 1_000_000_000, Grid::DEFAULT_CELL_LIMIT).is_err());
    /// assert!(Grid::try_new(10, 10, 100).is_ok());
    /// // within an unlimited limit, but 125 PB of bits: an error, not an abort
    /// assert!(matches!(Grid::try_new(1_000_000_000, 1_000_000_000, u64::MAX),
    ///     Err(GridError::OutOfMemory { .. })));
    /// ```
    pub fn try_new(rows: u64, cols: u64, limit: u64) -> Result<Self, GridError> {
        let (Ok(r), Ok(c)) = (u32::try_from(rows), u32::try_from(cols)) else {
            return Err(GridError::TooLarge { rows, cols, limit });
        };
        let cells = match rows.checked_mul(cols) {
            Some(n) if n <= limit => n,
            _ => return Err(GridError::TooLarge { rows, cols, limit }),
        };
        let words = usize::try_from(cells.div_ceil(64))
            .map_err(|_| GridError::OutOfMemory { rows, cols })?;
        let mut free = Vec::new();
        free.try_reserve_exact(words)
            .map_err(|_| GridError::OutOfMemory { rows, cols })?;
        free.resize(words, 0);
        Ok(Grid {
            rows: r,
            cols: c,
            free,
            free_count: 0,
        })
    }

    /// A grid from rows of characters: `.` free, `#` blocked, one row per line.
    /// Empty lines at the end are ignored; `\r\n` is accepted.
    pub fn from_ascii(text: &str) -> Result<Self, GridError> {
        let lines: Vec<&str> = text
            .lines()
            .map(|l| l.strip_suffix('\r').unwrap_or(l))
            .collect();
        let n = lines
            .iter()
            .rposition(|l| !l.is_empty())
            .map_or(0, |i| i + 1);
        let lines = &lines[..n];
        let cols = lines.first().map_or(0, |l| l.chars().count());
        let mut g = Grid::try_new(lines.len() as u64, cols as u64, Self::DEFAULT_CELL_LIMIT)?;
        for (r, line) in lines.iter().enumerate() {
            let found = line.chars().count();
            if found != cols {
                return Err(GridError::RaggedRow {
                    line: r + 1,
                    expected: cols,
                    found,
                });
            }
            for (c, ch) in line.chars().enumerate() {
                match ch {
                    '.' => g.set_free(Cell::new(r as u32, c as u32), true),
                    '#' => {}
                    found => {
                        return Err(GridError::BadChar {
                            line: r + 1,
                            column: c + 1,
                            found,
                        });
                    }
                }
            }
        }
        Ok(g)
    }

    /// The grid as ASCII rows (`.` free, `#` blocked), each line ending in `\n`.
    pub fn to_ascii(&self) -> String {
        let mut s = String::with_capacity((self.cols as usize + 1) * self.rows as usize);
        for r in 0..self.rows {
            for c in 0..self.cols {
                s.push(if self.is_free(Cell::new(r, c)) {
                    '.'
                } else {
                    '#'
                });
            }
            s.push('\n');
        }
        s
    }

    /// Number of rows.
    pub fn rows(&self) -> u32 {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> u32 {
        self.cols
    }

    /// `rows * cols`.
    pub fn len(&self) -> usize {
        self.rows as usize * self.cols as usize
    }

    /// True for a grid without cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.free_count
    }

    /// Number of blocked cells.
    pub fn obstacle_count(&self) -> usize {
        self.len() - self.free_count
    }

    /// True if `cell` lies inside the grid.
    #[inline]
    pub fn contains(&self, cell: Cell) -> bool {
        cell.row < self.rows && cell.col < self.cols
    }

    /// The dense index `row * cols + col` of a cell inside the grid.
    #[inline]
    pub fn index(&self, cell: Cell) -> usize {
        cell.row as usize * self.cols as usize + cell.col as usize
    }

    /// The cell at a dense index.
    #[inline]
    pub fn cell(&self, index: usize) -> Cell {
        let cols = self.cols.max(1) as usize;
        Cell::new((index / cols) as u32, (index % cols) as u32)
    }

    /// True if the cell at a dense index is free (false past the end).
    #[inline]
    pub fn is_free_index(&self, index: usize) -> bool {
        self.free
            .get(index / 64)
            .is_some_and(|w| w >> (index % 64) & 1 == 1)
    }

    /// True if `cell` is inside the grid and free.
    #[inline]
    pub fn is_free(&self, cell: Cell) -> bool {
        self.contains(cell) && self.is_free_index(self.index(cell))
    }

    /// True if the cell at signed coordinates is inside and free.
    #[inline]
    pub fn is_free_at(&self, row: i64, col: i64) -> bool {
        row >= 0
            && col >= 0
            && row < self.rows as i64
            && col < self.cols as i64
            && self.is_free_index(row as usize * self.cols as usize + col as usize)
    }

    /// Mark a cell free (`true`) or blocked (`false`). Cells outside are ignored.
    pub fn set_free(&mut self, cell: Cell, free: bool) {
        if !self.contains(cell) {
            return;
        }
        let i = self.index(cell);
        let (w, b) = (i / 64, 1u64 << (i % 64));
        let was = self.free[w] & b != 0;
        if free && !was {
            self.free[w] |= b;
            self.free_count += 1;
        } else if !free && was {
            self.free[w] &= !b;
            self.free_count -= 1;
        }
    }

    /// All free cells in row-major order.
    pub fn free_cells(&self) -> impl Iterator<Item = Cell> + '_ {
        (0..self.len())
            .filter(|&i| self.is_free_index(i))
            .map(|i| self.cell(i))
    }

    /// True if one step from `a` to `b` is legal: both free, `b` one of `a`'s neighbours
    /// under `conn`, and for a diagonal both orthogonal cells free (no corner cutting).
    pub fn can_step(&self, a: Cell, b: Cell, conn: Connectivity) -> bool {
        if !self.is_free(a) || !self.is_free(b) {
            return false;
        }
        let dr = a.row.abs_diff(b.row);
        let dc = a.col.abs_diff(b.col);
        match (dr, dc) {
            (0, 1) | (1, 0) => true,
            (1, 1) => {
                conn == Connectivity::Eight
                    && self.is_free(Cell::new(a.row, b.col))
                    && self.is_free(Cell::new(b.row, a.col))
            }
            _ => false,
        }
    }

    /// The legal neighbours of a free cell with their step lengths, in the fixed order of
    /// [`Connectivity::offsets`].
    ///
    /// ```
    /// use boustro_grid::{Cell, Connectivity, Grid, Length};
    /// let g = Grid::from_ascii("..\n..").unwrap();
    /// let n: Vec<_> = g.neighbours(Cell::new(0, 0), Connectivity::Eight).collect();
    /// assert_eq!(n, vec![
    ///     (Cell::new(0, 1), Length::STRAIGHT),
    ///     (Cell::new(1, 0), Length::STRAIGHT),
    ///     (Cell::new(1, 1), Length::DIAGONAL),
    /// ]);
    /// ```
    pub fn neighbours(
        &self,
        cell: Cell,
        conn: Connectivity,
    ) -> impl Iterator<Item = (Cell, Length)> + '_ {
        let (r, c) = (cell.row as i64, cell.col as i64);
        let here = self.is_free(cell);
        conn.offsets().iter().filter_map(move |&(dr, dc)| {
            let (nr, nc) = (r + dr as i64, c + dc as i64);
            if !here || !self.is_free_at(nr, nc) {
                return None;
            }
            if dr != 0 && dc != 0 {
                if !self.is_free_at(r, nc) || !self.is_free_at(nr, c) {
                    return None;
                }
                Some((Cell::new(nr as u32, nc as u32), Length::DIAGONAL))
            } else {
                Some((Cell::new(nr as u32, nc as u32), Length::STRAIGHT))
            }
        })
    }

    /// The grid with rows and columns swapped (cell `(r, c)` becomes `(c, r)`).
    pub fn transposed(&self) -> Grid {
        let mut t = Grid::new(self.cols, self.rows);
        for cell in self.free_cells() {
            t.set_free(Cell::new(cell.col, cell.row), true);
        }
        t
    }

    /// Encode as compact postcard bytes (a few bytes of header plus one bit per cell).
    ///
    /// ```
    /// use boustro_grid::Grid;
    /// let g = Grid::from_ascii(".#.\n...").unwrap();
    /// let bytes = g.to_postcard();
    /// assert_eq!(Grid::from_postcard(&bytes).unwrap(), g);
    /// ```
    pub fn to_postcard(&self) -> Vec<u8> {
        // Serialising plain integers and vectors into a Vec cannot fail.
        postcard::to_allocvec(self).unwrap_or_default()
    }

    /// Decode postcard bytes written by [`Grid::to_postcard`].
    pub fn from_postcard(bytes: &[u8]) -> Result<Self, GridError> {
        postcard::from_bytes(bytes).map_err(|e| GridError::Binary(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn neighbours_respect_corner_cutting() {
        let g = Grid::from_ascii(".#\n..").unwrap();
        let n: Vec<_> = g
            .neighbours(Cell::new(1, 0), Connectivity::Eight)
            .map(|(c, _)| c)
            .collect();
        assert_eq!(n, vec![Cell::new(0, 0), Cell::new(1, 1)]);
        assert!(!g.can_step(Cell::new(0, 0), Cell::new(1, 1), Connectivity::Eight));
        assert!(
            g.neighbours(Cell::new(0, 1), Connectivity::Eight)
                .next()
                .is_none()
        );
    }

    #[test]
    fn ascii_errors() {
        assert_eq!(
            Grid::from_ascii("..\n...").unwrap_err(),
            GridError::RaggedRow {
                line: 2,
                expected: 2,
                found: 3
            }
        );
        assert!(matches!(
            Grid::from_ascii("..\n.x").unwrap_err(),
            GridError::BadChar {
                line: 2,
                column: 2,
                found: 'x'
            }
        ));
    }

    #[test]
    fn serde_json_round_trip_and_bad_bits() {
        let g = Grid::from_ascii(".#.#\n##..\n....").unwrap();
        let json = serde_json::to_string(&g).unwrap();
        assert_eq!(serde_json::from_str::<Grid>(&json).unwrap(), g);
        let bad = r#"{"rows":100,"cols":100,"free":[1]}"#;
        assert!(serde_json::from_str::<Grid>(bad).is_err());
    }

    fn arb_grid() -> impl Strategy<Value = Grid> {
        (1u32..40, 1u32..40).prop_flat_map(|(r, c)| {
            proptest::collection::vec(any::<bool>(), (r * c) as usize).prop_map(move |bits| {
                let mut g = Grid::new(r, c);
                for (i, b) in bits.into_iter().enumerate() {
                    g.set_free(g.cell(i), b);
                }
                g
            })
        })
    }

    proptest! {
        #[test]
        fn postcard_round_trip(g in arb_grid()) {
            let bytes = g.to_postcard();
            let back = Grid::from_postcard(&bytes).unwrap();
            prop_assert_eq!(back.free_count(), g.free_count());
            prop_assert_eq!(&back, &g);
            // compact: at most a byte per 8 cells plus a small header
            prop_assert!(bytes.len() <= g.len() / 8 + 8 * (g.len() / 64 + 1) + 16);
        }

        #[test]
        fn ascii_round_trip(g in arb_grid()) {
            prop_assert_eq!(Grid::from_ascii(&g.to_ascii()).unwrap(), g);
        }

        #[test]
        fn transpose_twice_is_identity(g in arb_grid()) {
            prop_assert_eq!(g.transposed().transposed(), g);
        }
    }
}
