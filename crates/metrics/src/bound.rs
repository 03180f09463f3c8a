//! A lower bound on the length of any cover walk that counts the revisits cut cells force.
//!
//! `reachable - 1` assumes every cell is entered once. A *cut cell* (an articulation
//! point of the legal-step graph, such as a one-wide door) cannot always be: if removing
//! cell `v` leaves `k` groups of cells apart from the start's, a walk must enter each
//! group through `v` and, except for the group it ends in, come back through `v`. So `v`
//! is visited at least `k` times (`k + 1` if the walk ends on the start's side), which is
//! `k - 1` or `k` visits more than once. Summed over all cut cells, with the end placed in
//! the cell that saves the most (the one inside the most such groups), this is the
//! fewest revisits any cover walk makes; each visit is one more step, of length at
//! least one. On a tree (one-wide corridors) the bound is `2 (n - 1) - eccentricity(start)`, the
//! exact optimum; on a map without cut cells it is `reachable - 1`.
//!
//! The cut cells come from one iterative depth-first search (Hopcroft-Tarjan low points)
//! over the legal steps, in time linear in the cells.

use boustro_grid::{Cell, Connectivity, Grid};

/// The fewest revisits (visits of a cell after its first) that any walk from `start`
/// covering every reachable free cell must make, under `conn` (diagonals without corner
/// cutting). 0 if `start` is not a free cell.
///
/// A lower bound on the walk's length is then `reachable - 1 + revisit_lower_bound`.
///
/// ```
/// use boustro_grid::{Cell, Connectivity, Grid};
/// use boustro_metrics::revisit_lower_bound;
/// // a corridor entered in the middle: one end must be walked back from
/// let corridor = Grid::from_ascii(".....").unwrap();
/// assert_eq!(revisit_lower_bound(&corridor, Cell::new(0, 2), Connectivity::Eight), 2);
/// assert_eq!(revisit_lower_bound(&corridor, Cell::new(0, 0), Connectivity::Eight), 0);
/// // an open room has no cut cell
/// let room = Grid::from_ascii("...\n...\n...").unwrap();
/// assert_eq!(revisit_lower_bound(&room, Cell::new(1, 1), Connectivity::Eight), 0);
/// ```
pub fn revisit_lower_bound(grid: &Grid, start: Cell, conn: Connectivity) -> usize {
    if !grid.contains(start) || !grid.is_free(start) {
        return 0;
    }
    const UNSEEN: u32 = u32::MAX;
    let n = grid.len();
    // discovery order, low point, and the number of separated groups below each cell
    let mut disc = vec![UNSEEN; n];
    let mut low = vec![0u32; n];
    let mut groups = vec![0u32; n];
    // how many cells above this one (strictly) it is separated from the start by
    let mut depth = vec![0u32; n];
    let mut time = 0u32;
    let root = grid.index(start);
    // (cell, how many of its neighbours were looked at); the neighbours are recomputed
    // (at most eight) rather than stored, so the stack stays two words a cell
    let mut stack: Vec<(usize, u8)> = Vec::new();
    let neighbour = |i: usize, k: u8| -> Option<usize> {
        grid.neighbours(grid.cell(i), conn)
            .nth(k as usize)
            .map(|(c, _)| grid.index(c))
    };
    disc[root] = time;
    low[root] = time;
    time += 1;
    stack.push((root, 0));
    let mut parent = vec![usize::MAX; n];
    while let Some(top) = stack.last_mut() {
        let v = top.0;
        if let Some(w) = neighbour(v, top.1) {
            top.1 += 1;
            if disc[w] == UNSEEN {
                disc[w] = time;
                low[w] = time;
                time += 1;
                parent[w] = v;
                stack.push((w, 0));
            } else if w != parent[v] {
                low[v] = low[v].min(disc[w]);
            }
            continue;
        }
        stack.pop();
        let p = parent[v];
        if p != usize::MAX {
            low[p] = low[p].min(low[v]);
            if low[v] >= disc[p] {
                // v's subtree is cut off from the start by p
                groups[p] += 1;
            }
        }
    }
    // depth: the cut cells between the start and each cell, in discovery order (a
    // parent is discovered before its child)
    let mut order: Vec<usize> = (0..n).filter(|&i| disc[i] != UNSEEN).collect();
    order.sort_unstable_by_key(|&i| disc[i]);
    let mut deepest = 0;
    for &v in &order {
        let p = parent[v];
        if p != usize::MAX {
            depth[v] = depth[p] + u32::from(low[v] >= disc[p]);
            deepest = deepest.max(depth[v]);
        }
    }
    let total: u64 = order.iter().map(|&v| groups[v] as u64).sum();
    (total - deepest as u64) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_bound_is_the_tree_optimum() {
        // a comb: spine along row 0, teeth down from every second column
        let g = Grid::from_ascii(".......\n.#.#.#.\n.#.#.#.").unwrap();
        let start = Cell::new(0, 0);
        let n = g.free_count();
        // 4-connected: a tree; optimum 2 (n - 1) - eccentricity
        let d = |c: Cell| c.row + c.col; // the tree distance from the corner here
        let ecc = g.free_cells().map(d).max().unwrap() as usize;
        let revisits = revisit_lower_bound(&g, start, Connectivity::Four);
        assert_eq!(n - 1 + revisits, 2 * (n - 1) - ecc);
    }

    #[test]
    fn rooms_joined_by_doors_force_revisits() {
        // three 3x2 rooms in a row joined by one-wide doors in the middle row; from the
        // middle room one side room must be left again, through three cut cells: the
        // door and the cells on either side of it
        let g = Grid::from_ascii("..#..#..\n........\n..#..#..").unwrap();
        assert_eq!(
            revisit_lower_bound(&g, Cell::new(0, 3), Connectivity::Eight),
            3
        );
        // from an end room nothing forces a revisit
        assert_eq!(
            revisit_lower_bound(&g, Cell::new(0, 0), Connectivity::Eight),
            0
        );
    }

    #[test]
    fn blocked_start_and_cycles() {
        let ring = Grid::from_ascii("...\n.#.\n...").unwrap();
        assert_eq!(
            revisit_lower_bound(&ring, Cell::new(0, 0), Connectivity::Four),
            0
        );
        assert_eq!(
            revisit_lower_bound(&ring, Cell::new(1, 1), Connectivity::Four),
            0
        );
        assert_eq!(
            revisit_lower_bound(&ring, Cell::new(9, 9), Connectivity::Four),
            0
        );
    }
}
