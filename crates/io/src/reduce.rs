//! Planning at the robot's size: obstacle inflation and tool-size coarse grids.
//!
//! A coverage robot with a square tool `k` cells wide covers a `k x k` block of the fine
//! map from one pose. [`reduce`] builds the grid of those blocks, so that a walk over the
//! coarse cells is a walk of the tool's footprint:
//!
//! 1. **Inflation** (optional, on the fine grid): every free cell whose centre is within
//!    `r` cells (Euclidean, a disc) of an obstacle cell's centre becomes blocked. The map
//!    border is not an obstacle: the map's own walls or unknown space bound it.
//! 2. **Coarsening**: coarse cell `(R, C)` is free if its fine cells pass the
//!    [`PartialCells`] rule; by default all of them must be free, so the tool never
//!    overlaps an obstacle. Fine cells outside the map count as blocked.
//! 3. **Alignment with the map frame**: blocks are aligned to the map's lower-left corner
//!    (the ROS origin), not to row 0: when `k` does not divide the number of rows, the
//!    *top* coarse row is the partial one. So the coarse map has the same origin and a
//!    resolution `k` times coarser ([`crate::MapMeta::coarsened`]), and the centre of a
//!    coarse cell is the centre of its block.
//!
//! What the reduction costs is measured, not hidden: [`Reduced::uncoverable`] counts the
//! fine free cells that lie in no free coarse cell (the tool can never sweep them).

use crate::{LoadError, MapMeta};
use boustro_grid::{Cell, Grid};

/// When a coarse cell with some blocked fine cells is free.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PartialCells {
    /// Only if every fine cell is free: the tool never touches an obstacle (default).
    #[default]
    All,
    /// If more than half of its fine cells are free: the tool may overlap obstacles
    /// at the edges; only for soft obstacles or maps with speckle noise.
    Majority,
    /// If any fine cell is free: covers everything, but the tool overlaps obstacles;
    /// for drawing or estimates, not for driving a robot.
    Any,
}

/// Options for [`reduce`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReduceOptions {
    /// Fine cells per coarse cell along each axis (`k >= 1`; 1 keeps the resolution).
    pub tool_cells: u32,
    /// The rule for coarse cells with blocked fine cells.
    pub partial: PartialCells,
    /// Inflation radius in fine cells (0 for none).
    pub inflate_cells: u32,
}

impl Default for ReduceOptions {
    fn default() -> Self {
        ReduceOptions {
            tool_cells: 1,
            partial: PartialCells::All,
            inflate_cells: 0,
        }
    }
}

/// The result of [`reduce`]: the grid to plan on and what the reduction cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduced {
    /// The coarse grid.
    pub grid: Grid,
    /// Its map frame (the fine frame coarsened), if the fine map had one.
    pub meta: Option<MapMeta>,
    /// Fine cells per coarse cell along each axis.
    pub tool_cells: u32,
    /// Fine rows of padding above the map that align the blocks to its bottom edge.
    pub pad_rows: u32,
    /// Rows of the fine grid.
    pub fine_rows: u32,
    /// Columns of the fine grid.
    pub fine_cols: u32,
    /// Free cells of the fine grid before inflation.
    pub fine_free: usize,
    /// Fine free cells that inflation blocked.
    pub inflated: usize,
    /// Fine free cells (before inflation) inside no free coarse cell.
    pub uncoverable: usize,
}

impl Reduced {
    /// The fine cells of coarse cell `c`, clipped to the fine map:
    /// `(first_row..end_row, first_col..end_col)`.
    ///
    /// ```
    /// use boustro_io::reduce::{reduce, ReduceOptions};
    /// use boustro_grid::{Cell, Grid};
    /// // 5 rows, k = 2: the top coarse row holds fine row 0 only
    /// let g = Grid::from_ascii("....\n....\n....\n....\n....").unwrap();
    /// let r = reduce(&g, None, &ReduceOptions { tool_cells: 2, ..Default::default() }).unwrap();
    /// assert_eq!((r.grid.rows(), r.grid.cols(), r.pad_rows), (3, 2, 1));
    /// assert_eq!(r.fine_block(Cell::new(0, 1)), (0..1, 2..4));
    /// assert_eq!(r.fine_block(Cell::new(2, 0)), (3..5, 0..2));
    /// ```
    pub fn fine_block(&self, c: Cell) -> (std::ops::Range<u32>, std::ops::Range<u32>) {
        let k = self.tool_cells as i64;
        let top = c.row as i64 * k - self.pad_rows as i64;
        let r0 = top.clamp(0, self.fine_rows as i64) as u32;
        let r1 = (top + k).clamp(0, self.fine_rows as i64) as u32;
        let c0 = (c.col as i64 * k).clamp(0, self.fine_cols as i64) as u32;
        let c1 = (c.col as i64 * k + k).clamp(0, self.fine_cols as i64) as u32;
        (r0..r1, c0..c1)
    }

    /// The fine free area that became uncoverable, in square metres, with the fine map's
    /// frame.
    pub fn uncoverable_m2(&self, fine: &MapMeta) -> f64 {
        self.uncoverable as f64 * fine.cell_area_m2()
    }
}

/// Fine cells per coarse cell for a tool `tool_m` metres wide on a map of `resolution_m`
/// metres per cell: the largest `k` with `k * resolution <= tool` (so the coarse cell
/// fits inside the tool's footprint and sweeps of neighbouring cells leave no gaps).
///
/// ```
/// use boustro_io::reduce::tool_cells_for;
/// assert_eq!(tool_cells_for(0.3, 0.05).unwrap(), 6);
/// assert_eq!(tool_cells_for(0.32, 0.05).unwrap(), 6);
/// assert!(tool_cells_for(0.01, 0.05).is_err());
/// ```
pub fn tool_cells_for(tool_m: f64, resolution_m: f64) -> Result<u32, LoadError> {
    if !(tool_m.is_finite() && tool_m > 0.0) {
        return Err(LoadError::BadOption(format!(
            "tool size {tool_m} m (expected a width in metres greater than 0)"
        )));
    }
    let k = (tool_m / resolution_m + 1e-9).floor();
    if k < 1.0 {
        return Err(LoadError::BadOption(format!(
            "tool size {tool_m} m is smaller than one map cell of {resolution_m} m (expected at least the resolution)"
        )));
    }
    if k > 65_536.0 {
        return Err(LoadError::BadOption(format!(
            "tool size {tool_m} m is {k} map cells wide (expected at most 65536 cells)"
        )));
    }
    Ok(k as u32)
}

/// Inflation radius in cells for a clearance of `inflate_m` metres: the smallest `r`
/// with `r * resolution >= inflate`.
///
/// ```
/// use boustro_io::reduce::inflate_cells_for;
/// assert_eq!(inflate_cells_for(0.1, 0.05).unwrap(), 2);
/// assert_eq!(inflate_cells_for(0.11, 0.05).unwrap(), 3);
/// assert_eq!(inflate_cells_for(0.0, 0.05).unwrap(), 0);
/// ```
pub fn inflate_cells_for(inflate_m: f64, resolution_m: f64) -> Result<u32, LoadError> {
    if !(inflate_m.is_finite() && inflate_m >= 0.0) {
        return Err(LoadError::BadOption(format!(
            "inflation {inflate_m} m (expected a distance in metres, 0 or more)"
        )));
    }
    let r = (inflate_m / resolution_m - 1e-9).ceil().max(0.0);
    if r > 4096.0 {
        return Err(LoadError::BadOption(format!(
            "inflation {inflate_m} m is {r} map cells (expected at most 4096 cells)"
        )));
    }
    Ok(r as u32)
}

/// Block every free cell within `r` cells (centre to centre, Euclidean) of an obstacle.
///
/// ```
/// use boustro_io::reduce::inflate;
/// use boustro_grid::Grid;
/// let g = Grid::from_ascii(".....\n.....\n..#..\n.....\n.....").unwrap();
/// assert_eq!(inflate(&g, 1).to_ascii(), ".....\n..#..\n.###.\n..#..\n.....\n");
/// ```
pub fn inflate(grid: &Grid, r: u32) -> Grid {
    if r == 0 || grid.obstacle_count() == 0 {
        return grid.clone();
    }
    let (rows, cols) = (grid.rows() as usize, grid.cols() as usize);
    // horizontal distance to the nearest obstacle in the same row, capped at r + 1
    let cap = r as u64 + 1;
    let mut h = vec![cap; rows * cols];
    for row in 0..rows {
        let line = &mut h[row * cols..(row + 1) * cols];
        let mut last: Option<usize> = None;
        for (c, v) in line.iter_mut().enumerate() {
            if !grid.is_free(Cell::new(row as u32, c as u32)) {
                last = Some(c);
            }
            if let Some(l) = last {
                *v = ((c - l) as u64).min(cap);
            }
        }
        let mut next: Option<usize> = None;
        for c in (0..cols).rev() {
            if !grid.is_free(Cell::new(row as u32, c as u32)) {
                next = Some(c);
            }
            if let Some(n) = next {
                line[c] = line[c].min(((n - c) as u64).min(cap));
            }
        }
    }
    let r2 = (r as u64) * (r as u64);
    let ri = r as usize;
    let mut out = grid.clone();
    for row in 0..rows {
        for c in 0..cols {
            let cell = Cell::new(row as u32, c as u32);
            if !grid.is_free(cell) {
                continue;
            }
            let lo = row.saturating_sub(ri);
            let hi = (row + ri).min(rows - 1);
            let near = (lo..=hi).any(|rr| {
                let dy = rr.abs_diff(row) as u64;
                let dx = h[rr * cols + c];
                dx < cap && dx * dx + dy * dy <= r2
            });
            if near {
                out.set_free(cell, false);
            }
        }
    }
    out
}

/// Inflate, then coarsen `grid` as the [module docs](self) describe.
///
/// ```
/// use boustro_io::reduce::{reduce, ReduceOptions};
/// use boustro_io::MapMeta;
/// use boustro_grid::Grid;
/// let g = Grid::from_ascii("....\n...#\n....\n....").unwrap();
/// let r = reduce(&g, Some(&MapMeta::new(0.05, [0.0; 3])),
///     &ReduceOptions { tool_cells: 2, ..Default::default() }).unwrap();
/// assert_eq!(r.grid.to_ascii(), ".#\n..\n");
/// assert_eq!(r.uncoverable, 3); // the three free cells beside the obstacle's block
/// assert!((r.meta.unwrap().resolution_m - 0.1).abs() < 1e-12);
/// ```
pub fn reduce(
    grid: &Grid,
    meta: Option<&MapMeta>,
    opts: &ReduceOptions,
) -> Result<Reduced, LoadError> {
    let k = opts.tool_cells;
    if k == 0 {
        return Err(LoadError::BadOption(
            "tool size of 0 cells (expected at least 1 fine cell per coarse cell)".into(),
        ));
    }
    let inflated_grid = inflate(grid, opts.inflate_cells);
    let (rows, cols) = (grid.rows(), grid.cols());
    let crows = rows.div_ceil(k);
    let ccols = cols.div_ceil(k);
    let pad = (crows as u64 * k as u64 - rows as u64) as u32;
    let mut counts = vec![0u64; crows as usize * ccols as usize];
    let block_of = |c: Cell| -> usize {
        let br = (c.row as u64 + pad as u64) / k as u64;
        let bc = c.col as u64 / k as u64;
        br as usize * ccols as usize + bc as usize
    };
    for c in inflated_grid.free_cells() {
        if let Some(n) = counts.get_mut(block_of(c)) {
            *n += 1;
        }
    }
    let full = k as u64 * k as u64;
    let mut coarse = Grid::new(crows, ccols);
    for (i, &n) in counts.iter().enumerate() {
        let free = match opts.partial {
            PartialCells::All => n == full,
            PartialCells::Majority => 2 * n > full,
            PartialCells::Any => n > 0,
        };
        if free {
            coarse.set_free(coarse.cell(i), true);
        }
    }
    let uncoverable = grid
        .free_cells()
        .filter(|&c| !coarse.is_free_index(block_of(c)))
        .count();
    Ok(Reduced {
        meta: meta.map(|m| m.coarsened(k)),
        tool_cells: k,
        pad_rows: pad,
        fine_rows: rows,
        fine_cols: cols,
        fine_free: grid.free_count(),
        inflated: grid.free_count() - inflated_grid.free_count(),
        uncoverable,
        grid: coarse,
    })
}
