use serde::{Deserialize, Serialize};
use std::fmt;

/// A grid cell, `(row, col)`: row 0 is the top (first map line), column 0 the left.
///
/// Serialised as the two-element array `[row, col]`.
///
/// ```
/// use boustro_grid::Cell;
/// let c = Cell::new(2, 5);
/// assert_eq!((c.row, c.col), (2, 5));
/// assert_eq!(c.to_string(), "2,5");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(from = "[u32; 2]", into = "[u32; 2]")]
pub struct Cell {
    /// Row index, 0 at the top.
    pub row: u32,
    /// Column index, 0 at the left.
    pub col: u32,
}

impl Cell {
    /// A cell at `row`, `col`.
    pub const fn new(row: u32, col: u32) -> Self {
        Cell { row, col }
    }

    /// Squared Euclidean distance between cell centres, exact.
    ///
    /// ```
    /// use boustro_grid::Cell;
    /// assert_eq!(Cell::new(0, 0).dist2(Cell::new(3, 4)), 25);
    /// ```
    pub fn dist2(self, other: Cell) -> u64 {
        let dr = (self.row as i64 - other.row as i64).unsigned_abs();
        let dc = (self.col as i64 - other.col as i64).unsigned_abs();
        dr * dr + dc * dc
    }

    /// Euclidean distance between cell centres (the paper's Eq. 3 and Eq. 8).
    pub fn euclidean(self, other: Cell) -> f64 {
        (self.dist2(other) as f64).sqrt()
    }

    /// Chebyshev distance: 1 for every one of the eight neighbours.
    pub fn chebyshev(self, other: Cell) -> u32 {
        self.row
            .abs_diff(other.row)
            .max(self.col.abs_diff(other.col))
    }

    /// Manhattan distance.
    pub fn manhattan(self, other: Cell) -> u32 {
        self.row.abs_diff(other.row) + self.col.abs_diff(other.col)
    }

    /// Parse `"ROW,COL"` (spaces allowed around the numbers).
    ///
    /// ```
    /// use boustro_grid::Cell;
    /// assert_eq!(Cell::parse("4, 0"), Some(Cell::new(4, 0)));
    /// assert_eq!(Cell::parse("4;0"), None);
    /// ```
    pub fn parse(text: &str) -> Option<Cell> {
        let (r, c) = text.split_once(',')?;
        Some(Cell::new(r.trim().parse().ok()?, c.trim().parse().ok()?))
    }
}

impl From<[u32; 2]> for Cell {
    fn from([row, col]: [u32; 2]) -> Self {
        Cell { row, col }
    }
}

impl From<Cell> for [u32; 2] {
    fn from(c: Cell) -> Self {
        [c.row, c.col]
    }
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{}", self.row, self.col)
    }
}

/// Which cells count as neighbours.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Connectivity {
    /// Up, down, left, right; every step costs 1.
    Four,
    /// The four plus the diagonals (cost `sqrt(2)`), diagonals only without corner cutting.
    #[default]
    Eight,
}

impl Connectivity {
    /// The eight neighbour offsets `(d_row, d_col)`: N, E, S, W, then NE, SE, SW, NW (the
    /// order of [`Connectivity::offsets`]).
    pub const EIGHT_OFFSETS: [(i32, i32); 8] = [
        (-1, 0),
        (0, 1),
        (1, 0),
        (0, -1),
        (-1, 1),
        (1, 1),
        (1, -1),
        (-1, -1),
    ];

    /// The neighbour offsets `(d_row, d_col)` in a fixed order: the four orthogonal ones
    /// (N, E, S, W) first, then for eight-connectivity NE, SE, SW, NW.
    pub fn offsets(self) -> &'static [(i32, i32)] {
        match self {
            Connectivity::Four => &Self::EIGHT_OFFSETS[..4],
            Connectivity::Eight => &Self::EIGHT_OFFSETS,
        }
    }

    /// `4` or `8`.
    pub fn degree(self) -> u32 {
        match self {
            Connectivity::Four => 4,
            Connectivity::Eight => 8,
        }
    }
}

impl fmt::Display for Connectivity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Connectivity::Four => "4",
            Connectivity::Eight => "8",
        })
    }
}

/// The heading of one step: the sign of its row and column change.
///
/// A *turn* is a change of heading between two consecutive steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Heading {
    /// Row change: -1, 0 or 1 for a legal step (the sign of it for a longer move).
    pub d_row: i8,
    /// Column change, likewise.
    pub d_col: i8,
}

impl Heading {
    /// The heading from `a` to `b` (the signs of the differences), `None` if `a == b`.
    ///
    /// ```
    /// use boustro_grid::{Cell, Heading};
    /// let h = Heading::between(Cell::new(3, 3), Cell::new(2, 4)).unwrap();
    /// assert_eq!((h.d_row, h.d_col), (-1, 1));
    /// ```
    pub fn between(a: Cell, b: Cell) -> Option<Heading> {
        if a == b {
            return None;
        }
        let sign = |x: u32, y: u32| -> i8 {
            match y.cmp(&x) {
                std::cmp::Ordering::Less => -1,
                std::cmp::Ordering::Equal => 0,
                std::cmp::Ordering::Greater => 1,
            }
        };
        Some(Heading {
            d_row: sign(a.row, b.row),
            d_col: sign(a.col, b.col),
        })
    }

    /// The heading angle in radians in a frame with x to the right and y up
    /// (so a step to a smaller row points up, `pi / 2`).
    pub fn yaw(self) -> f64 {
        f64::atan2(-(self.d_row as f64), self.d_col as f64)
    }
}
