//! A start cell that suits a robot map.

use boustro_grid::components::Components;
use boustro_grid::{Cell, Grid};

/// The paper's start rule (the free cell nearest the lower-left corner; ties to the lower
/// row, then the left column), restricted to the largest connected free area.
///
/// On a SLAM map the cell nearest a corner is often a speck of free space outside the
/// building; a coverage robot wants the area it can actually sweep. Ties between
/// equally large areas go to the one labelled first (row-major). `None` without free cells.
///
/// ```
/// use boustro_io::start_in_largest_area;
/// use boustro_grid::{Cell, Grid};
/// // the lower-left free cell (2, 0) is alone; the large area is on the right
/// let g = Grid::from_ascii("#...\n##..\n.#..").unwrap();
/// assert_eq!(start_in_largest_area(&g), Some(Cell::new(2, 2)));
/// ```
pub fn start_in_largest_area(grid: &Grid) -> Option<Cell> {
    let comps = Components::new(grid);
    let (best, _) = comps
        .sizes()
        .iter()
        .enumerate()
        .max_by_key(|&(i, &s)| (s, std::cmp::Reverse(i)))?;
    let label = best as u32 + 1;
    let corner = Cell::new(grid.rows().saturating_sub(1), 0);
    grid.free_cells()
        .filter(|&c| comps.label(grid, c) == label)
        .min_by_key(|&c| (c.dist2(corner), std::cmp::Reverse(c.row), c.col))
}
