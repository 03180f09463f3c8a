//! Connected components of the free cells, and the cells reachable from a start.
//!
//! With the no-corner-cutting rule, eight-connected reachability is the same as
//! four-connected reachability (a legal diagonal step can always be replaced by two
//! orthogonal steps through a free cell), so one labelling serves both connectivities.

use crate::{Cell, Grid};

/// A labelling of the free cells by connected component.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Components {
    labels: Vec<u32>,
    sizes: Vec<usize>,
}

impl Components {
    /// Label every free cell of `grid`. Components are numbered from 1 in row-major order
    /// of their first cell; blocked cells get label 0.
    ///
    /// ```
    /// use boustro_grid::{components::Components, Cell, Grid};
    /// let g = Grid::from_ascii(".#.\n.#.\n##.").unwrap();
    /// let comps = Components::new(&g);
    /// assert_eq!(comps.count(), 2);
    /// assert_eq!(comps.sizes(), &[2, 3]);
    /// assert_eq!(comps.label(&g, Cell::new(2, 2)), 2);
    /// ```
    pub fn new(grid: &Grid) -> Self {
        let mut labels = vec![0u32; grid.len()];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for i in 0..grid.len() {
            if labels[i] != 0 || !grid.is_free_index(i) {
                continue;
            }
            let label = sizes.len() as u32 + 1;
            let size = flood(grid, i, &mut stack, |j| {
                if labels[j] == 0 {
                    labels[j] = label;
                    true
                } else {
                    false
                }
            });
            sizes.push(size);
        }
        Components { labels, sizes }
    }

    /// Number of components.
    pub fn count(&self) -> usize {
        self.sizes.len()
    }

    /// Cells in each component, by label starting at 1.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// The label of a cell (0 for blocked or outside).
    pub fn label(&self, grid: &Grid, cell: Cell) -> u32 {
        if grid.contains(cell) {
            self.labels[grid.index(cell)]
        } else {
            0
        }
    }
}

/// Four-connected flood fill from dense index `from`; `claim(j)` marks a cell and
/// returns false if it was already marked. Returns how many cells were claimed.
fn flood(
    grid: &Grid,
    from: usize,
    stack: &mut Vec<usize>,
    mut claim: impl FnMut(usize) -> bool,
) -> usize {
    let cols = grid.cols() as usize;
    let mut n = 0;
    stack.clear();
    if claim(from) {
        stack.push(from);
        n += 1;
    }
    while let Some(i) = stack.pop() {
        let (r, c) = (i / cols, i % cols);
        let mut push = |j: usize, stack: &mut Vec<usize>| {
            if grid.is_free_index(j) && claim(j) {
                stack.push(j);
                n += 1;
            }
        };
        if r > 0 {
            push(i - cols, stack);
        }
        if r + 1 < grid.rows() as usize {
            push(i + cols, stack);
        }
        if c > 0 {
            push(i - 1, stack);
        }
        if c + 1 < cols {
            push(i + 1, stack);
        }
    }
    n
}

/// The free cells reachable from `start` (including it), as a flag per dense index.
/// All false if `start` is blocked or outside.
///
/// ```
/// use boustro_grid::{components::reachable, Cell, Grid};
/// let g = Grid::from_ascii("..#.\n..#.").unwrap();
/// let r = reachable(&g, Cell::new(0, 0));
/// assert_eq!(r.iter().filter(|&&x| x).count(), 4);
/// assert!(!r[g.index(Cell::new(0, 3))]);
/// ```
pub fn reachable(grid: &Grid, start: Cell) -> Vec<bool> {
    let mut seen = vec![false; grid.len()];
    if grid.is_free(start) {
        let mut stack = Vec::new();
        flood(grid, grid.index(start), &mut stack, |j| {
            !std::mem::replace(&mut seen[j], true)
        });
    }
    seen
}

/// The paper's start rule: of the free cells `keep` accepts, the one nearest the
/// lower-left corner (Euclidean distance to the cell `(rows - 1, 0)`; ties to the lower
/// row, then the left column). `None` if it accepts no free cell. The one place this rule
/// lives: [`corner_start`] and [`start_in_largest_area`] are it with and without a
/// restriction.
fn nearest_lower_left(grid: &Grid, keep: impl Fn(Cell) -> bool) -> Option<Cell> {
    let corner = Cell::new(grid.rows().saturating_sub(1), 0);
    grid.free_cells()
        .filter(|&c| keep(c))
        .min_by_key(|&c| (c.dist2(corner), std::cmp::Reverse(c.row), c.col))
}

/// The paper's start: the free cell nearest the lower-left corner (ties to the lower row,
/// then the left column). `None` if the map has no free cell.
///
/// ```
/// use boustro_grid::{components::corner_start, Cell, Grid};
/// let g = Grid::from_ascii("...\n#..").unwrap();
/// assert_eq!(corner_start(&g), Some(Cell::new(1, 1)));
/// ```
pub fn corner_start(grid: &Grid) -> Option<Cell> {
    nearest_lower_left(grid, |_| true)
}

/// The paper's start rule restricted to the largest connected free area (ties between
/// equally large areas to the one labelled first, row-major): on a SLAM map the cell
/// nearest a corner is often a speck of free space outside the building, and a
/// generated map's corner may be cut off. `None` without free cells.
///
/// ```
/// use boustro_grid::{components::start_in_largest_area, Cell, Grid};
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
    nearest_lower_left(grid, |c| comps.label(grid, c) == label)
}
