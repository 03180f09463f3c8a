//! Occupancy grids for coverage planning: the bottom layer of Boustro.
//!
//! A [`Grid`] is an `rows x cols` map of free and blocked cells (the paper's Eq. 1:
//! `M(i, j) = 0` free, `1` obstacle). Row 0 is the first line of a map file, column 0 its
//! first character, so a [`Cell`] is `(row, col)` with the origin at the top left.
//!
//! Design choices:
//! - **Compact storage.** Free cells are one bit each in `u64` words; a 2000 x 2000 map is
//!   500 kB. Cells are addressed by a dense `usize` index (`row * cols + col`) so that the
//!   layers above can keep flat per-cell arrays instead of hash maps.
//! - **No corner cutting.** A diagonal step is legal only when both orthogonal cells are free
//!   ([`Grid::can_step`]). A consequence used throughout: with this rule 8-connected
//!   reachability equals 4-connected reachability, since every legal diagonal step can be
//!   replaced by two orthogonal ones through a free cell.
//! - **Exact lengths.** A walk on the grid is `a + b * sqrt(2)` units for whole numbers
//!   `a` (straight steps) and `b` (diagonal steps). [`Length`] keeps both counts and
//!   compares them exactly, so A* and the validator never disagree by rounding.
//! - **Exact line of sight.** [`line::supercover`] lists every cell a straight segment
//!   between two cell centres touches, in integer arithmetic; a line that passes exactly
//!   through a grid corner touches both side cells, so "line of sight" never cuts a corner.
//! - **Readers return errors, never panic.** [`io`] reads Moving AI `.map` files and
//!   plain ASCII rows, reporting file, line and column of the first problem, and refuses
//!   maps larger than a configurable cell limit before allocating them.
//! - **The path contract lives here.** [`path::CoveragePath`] (a walk plus the legs that
//!   explain it) is a plain value type of cells, so every layer above (planners, metrics,
//!   writers) can share it without depending on each other.
//!
//! ```
//! use boustro_grid::{Cell, Connectivity, Grid};
//!
//! let grid = Grid::from_ascii("...\n.#.\n...").unwrap();
//! assert_eq!(grid.free_count(), 8);
//! // Diagonal steps around the obstacle's corner are not allowed:
//! assert!(!grid.can_step(Cell::new(0, 1), Cell::new(1, 2), Connectivity::Eight));
//! assert!(grid.can_step(Cell::new(0, 0), Cell::new(0, 1), Connectivity::Four));
//! ```
#![deny(missing_docs)]
// no panics on user input: library code returns errors (see docs/testing.md)
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod cell;
pub mod components;
mod grid;
pub mod io;
mod length;
pub mod line;
pub mod path;

pub use cell::{Cell, Connectivity, Heading};
pub use grid::{Grid, GridError};
pub use length::Length;
