//! Exact straight lines between cell centres: the paper's "direct connection".
//!
//! [`supercover`] lists every cell that the closed segment between two cell centres
//! touches. It works in integers: at step `(ix, iy)` the next grid line crossed is the
//! vertical one when `(2 ix + 1) * dy < (2 iy + 1) * dx`, the horizontal one when greater,
//! and both at once (the segment passes exactly through a grid corner) when equal. At such
//! a corner the two side cells are touched too and are reported, so a free line of sight
//! never squeezes between two diagonal obstacles.

use crate::{Cell, Connectivity, Grid};

/// Every cell touched by the segment between the centres of `a` and `b`, from `a` to `b`.
///
/// Consecutive cells are orthogonal neighbours, except at an exact corner crossing,
/// where the two side cells are listed first (the one reached by the column move, then
/// the one reached by the row move) and the diagonal cell after them.
///
/// ```
/// use boustro_grid::{line::supercover, Cell};
/// let cells = supercover(Cell::new(0, 0), Cell::new(1, 2));
/// assert_eq!(cells, vec![Cell::new(0, 0), Cell::new(0, 1), Cell::new(1, 1), Cell::new(1, 2)]);
/// // exactly through a corner: both side cells are touched
/// let diag = supercover(Cell::new(0, 0), Cell::new(1, 1));
/// assert_eq!(diag, vec![Cell::new(0, 0), Cell::new(0, 1), Cell::new(1, 0), Cell::new(1, 1)]);
/// ```
pub fn supercover(a: Cell, b: Cell) -> Vec<Cell> {
    let mut out = Vec::with_capacity((a.manhattan(b) + 1) as usize);
    walk_line(a, b, |c| {
        out.push(c);
        true
    });
    out
}

/// Calls `visit` for each cell of [`supercover`] in order, stopping early (and returning
/// false) as soon as `visit` returns false.
pub fn walk_line(a: Cell, b: Cell, mut visit: impl FnMut(Cell) -> bool) -> bool {
    let dx = a.col.abs_diff(b.col) as i64;
    let dy = a.row.abs_diff(b.row) as i64;
    let sx: i64 = if b.col >= a.col { 1 } else { -1 };
    let sy: i64 = if b.row >= a.row { 1 } else { -1 };
    let (mut x, mut y) = (a.col as i64, a.row as i64);
    if !visit(a) {
        return false;
    }
    let (mut ix, mut iy) = (0i64, 0i64);
    while ix < dx || iy < dy {
        let decision = (2 * ix + 1) * dy - (2 * iy + 1) * dx;
        if decision == 0 {
            // exact corner: touch both side cells, then the diagonal one
            if !visit(Cell::new(y as u32, (x + sx) as u32))
                || !visit(Cell::new((y + sy) as u32, x as u32))
            {
                return false;
            }
            x += sx;
            y += sy;
            ix += 1;
            iy += 1;
        } else if decision < 0 {
            x += sx;
            ix += 1;
        } else {
            y += sy;
            iy += 1;
        }
        if !visit(Cell::new(y as u32, x as u32)) {
            return false;
        }
    }
    true
}

/// True if every cell of the segment between the centres of `a` and `b` is free.
///
/// ```
/// use boustro_grid::{line::line_of_sight, Cell, Grid};
/// let g = Grid::from_ascii("...\n.#.\n...").unwrap();
/// assert!(line_of_sight(&g, Cell::new(0, 0), Cell::new(0, 2)));
/// assert!(!line_of_sight(&g, Cell::new(0, 0), Cell::new(2, 2)));
/// assert!(!line_of_sight(&g, Cell::new(0, 1), Cell::new(1, 2))); // corner of the obstacle
/// ```
pub fn line_of_sight(grid: &Grid, a: Cell, b: Cell) -> bool {
    walk_line(a, b, |c| grid.is_free(c))
}

/// A walk of legal steps from `a` to `b` along the straight line, if the line is free.
///
/// With eight-connectivity, two orthogonal steps of the line (one along a row, one along a
/// column) are merged into one diagonal step whenever that step is legal, which makes the
/// walk as short as the octile distance when nothing is in the way. With
/// four-connectivity the line's cells are walked one by one.
///
/// ```
/// use boustro_grid::{line::line_walk, Cell, Connectivity, Grid};
/// let g = Grid::from_ascii("....\n....").unwrap();
/// let w = line_walk(&g, Cell::new(0, 0), Cell::new(1, 3), Connectivity::Eight).unwrap();
/// assert_eq!(w.len(), 4); // three steps: octile distance 2 + sqrt(2)
/// assert_eq!(w.last(), Some(&Cell::new(1, 3)));
/// ```
pub fn line_walk(grid: &Grid, a: Cell, b: Cell, conn: Connectivity) -> Option<Vec<Cell>> {
    let (mut chain, mut walk) = (Vec::new(), Vec::new());
    line_walk_into(grid, a, b, conn, Some(grid), &mut chain, &mut walk).then_some(walk)
}

/// The walk of [`line_walk`] without allocating: written into `walk`, with `chain` as
/// scratch space. With `blocked_by: Some(grid)` the line must be free (returns false and
/// leaves `walk` empty otherwise); with `None` it is walked whatever it crosses, and a row
/// move and a column move are merged into a diagonal whenever they are consecutive (a
/// baseline's "straight transition", whose collisions the metrics count).
///
/// ```
/// use boustro_grid::{line::line_walk_into, Cell, Connectivity, Grid};
/// let g = Grid::from_ascii("...\n.#.\n...").unwrap();
/// let (mut chain, mut walk) = (Vec::new(), Vec::new());
/// assert!(!line_walk_into(&g, Cell::new(0, 0), Cell::new(2, 2), Connectivity::Eight, Some(&g), &mut chain, &mut walk));
/// assert!(line_walk_into(&g, Cell::new(0, 0), Cell::new(2, 2), Connectivity::Eight, None, &mut chain, &mut walk));
/// assert_eq!(walk, vec![Cell::new(0, 0), Cell::new(1, 1), Cell::new(2, 2)]);
/// ```
pub fn line_walk_into(
    grid: &Grid,
    a: Cell,
    b: Cell,
    conn: Connectivity,
    blocked_by: Option<&Grid>,
    chain: &mut Vec<Cell>,
    walk: &mut Vec<Cell>,
) -> bool {
    walk.clear();
    chain.clear();
    // The supercover as a chain of orthogonal steps: at a corner crossing keep the first
    // side cell (reached by the column move) and drop the second, which is diagonal to
    // it; the diagonal cell after them is again one orthogonal step away.
    let free = walk_line(a, b, |c| {
        if blocked_by.is_some_and(|g| !g.is_free(c)) {
            return false;
        }
        if chain.last().is_none_or(|&last| last.manhattan(c) == 1) {
            chain.push(c);
        }
        true
    });
    if !free {
        chain.clear();
        return false;
    }
    if conn == Connectivity::Four {
        walk.extend_from_slice(chain);
        return true;
    }
    let mut i = 0;
    while i < chain.len() {
        let here = chain[i];
        walk.push(here);
        if i + 2 < chain.len() {
            let two = chain[i + 2];
            let legal = blocked_by.is_none() || grid.can_step(here, two, conn);
            if here.chebyshev(two) == 1 && legal {
                i += 2;
                continue;
            }
        }
        i += 1;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_force_touches(a: Cell, b: Cell, cell: Cell) -> bool {
        // Does the closed segment between centres touch the closed unit square of `cell`?
        // Sample finely and test with a small tolerance on both sides of the square.
        let (x0, y0) = (a.col as f64 + 0.5, a.row as f64 + 0.5);
        let (x1, y1) = (b.col as f64 + 0.5, b.row as f64 + 0.5);
        let (cx0, cy0) = (cell.col as f64, cell.row as f64);
        // Liang-Barsky clip against the closed square
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let (dx, dy) = (x1 - x0, y1 - y0);
        for (p, q) in [
            (-dx, x0 - cx0),
            (dx, cx0 + 1.0 - x0),
            (-dy, y0 - cy0),
            (dy, cy0 + 1.0 - y0),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        t0 <= t1 + 1e-12
    }

    proptest! {
        #[test]
        fn supercover_is_exactly_the_touched_cells(ar in 0u32..12, ac in 0u32..12, br in 0u32..12, bc in 0u32..12) {
            let (a, b) = (Cell::new(ar, ac), Cell::new(br, bc));
            let cover = supercover(a, b);
            prop_assert_eq!(cover[0], a);
            prop_assert_eq!(*cover.last().unwrap(), b);
            for r in 0..12 {
                for c in 0..12 {
                    let cell = Cell::new(r, c);
                    prop_assert_eq!(cover.contains(&cell), brute_force_touches(a, b, cell), "cell {}", cell);
                }
            }
        }

        #[test]
        fn straight_walk_through_obstacles_is_shortest(ar in 0u32..10, ac in 0u32..10, br in 0u32..10, bc in 0u32..10, seed in any::<u64>()) {
            // a random grid: the line is walked whatever it crosses, in unit moves
            let mut g = Grid::new(10, 10);
            let mut x = seed | 1;
            for i in 0..g.len() {
                x ^= x << 13; x ^= x >> 7; x ^= x << 17;
                g.set_free(g.cell(i), x % 3 != 0);
            }
            let (a, b) = (Cell::new(ar, ac), Cell::new(br, bc));
            let (mut chain, mut walk) = (Vec::new(), Vec::new());
            for conn in [Connectivity::Four, Connectivity::Eight] {
                prop_assert!(line_walk_into(&g, a, b, conn, None, &mut chain, &mut walk));
                prop_assert_eq!(walk[0], a);
                prop_assert_eq!(*walk.last().unwrap(), b);
                let cover = supercover(a, b);
                for p in walk.windows(2) {
                    prop_assert!(p[0].chebyshev(p[1]) == 1);
                    prop_assert!(cover.contains(&p[1]), "stays on the line");
                }
                let steps = walk.len() as u32 - 1;
                match conn {
                    Connectivity::Four => prop_assert_eq!(steps, a.manhattan(b)),
                    Connectivity::Eight => prop_assert_eq!(steps, a.chebyshev(b)),
                }
                // with the grid as the obstacle test it succeeds exactly when the line is free
                let free = cover.iter().all(|&c| g.is_free(c));
                prop_assert_eq!(line_walk_into(&g, a, b, conn, Some(&g), &mut chain, &mut walk), free);
            }
        }

        #[test]
        fn line_walk_is_legal_and_octile_on_empty_grid(ar in 0u32..10, ac in 0u32..10, br in 0u32..10, bc in 0u32..10) {
            let g = Grid::from_ascii(&"..........\n".repeat(10)).unwrap();
            let (a, b) = (Cell::new(ar, ac), Cell::new(br, bc));
            for conn in [Connectivity::Four, Connectivity::Eight] {
                let w = line_walk(&g, a, b, conn).unwrap();
                prop_assert_eq!(w[0], a);
                prop_assert_eq!(*w.last().unwrap(), b);
                for p in w.windows(2) {
                    prop_assert!(g.can_step(p[0], p[1], conn), "{} -> {}", p[0], p[1]);
                }
                let steps = w.len() as u32 - 1;
                match conn {
                    Connectivity::Four => prop_assert_eq!(steps, a.manhattan(b)),
                    Connectivity::Eight => prop_assert_eq!(steps, a.chebyshev(b)),
                }
            }
        }
    }
}
