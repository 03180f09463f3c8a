//! A certified lower bound on the shortest cover walk: the Held-Karp 1-tree bound.
//!
//! A walk from `start` that covers every reachable cell is no shorter than the
//! shortest open travelling-salesman path from `start` through those cells under the
//! geodesic metric (between two first entries it walks at least the shortest way). A
//! path from `start` ending anywhere is a tour through the cells and one extra node
//! joined to `start` and to the end at no cost. Held and Karp's relaxation of such a
//! tour is the *1-tree*: a minimum spanning tree of the cells plus the extra node's two
//! links; it is no dearer than any tour, and stays so when every link `(u, v)` costs
//! `d(u, v) + pi_u + pi_v` and `2 * sum(pi)` is taken back off, for any node prices
//! `pi`. Subgradient ascent on `pi` (raise the price of cells of degree above two,
//! lower it below two) tightens the bound; every round's value is a valid bound, so
//! the best one seen is returned.
//!
//! Unlike [`crate::revisit_lower_bound`] this sees every kind of waste (parity in
//! rooms, dead ends wider than one cell, detours around obstacles), and on most maps it
//! comes within a percent or two of the best walks known. It costs a dense distance
//! table (4 bytes per pair of cells) and `O(cells^2)` time per round, so it is for
//! maps of up to [`HELD_KARP_MAX_CELLS`] reachable cells: studying planners, not
//! planning.

use boustro_grid::components::reachable;
use boustro_grid::{Cell, Connectivity, Grid};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The most reachable cells [`held_karp_bound`] takes on (a distance table of 64 MiB).
pub const HELD_KARP_MAX_CELLS: usize = 4096;

/// A lower bound on the length of any walk from `start` under `conn` (diagonals
/// without corner cutting) that visits every free cell reachable from `start`:
/// Held and Karp's 1-tree bound after `rounds` rounds of subgradient ascent.
///
/// `upper` is the length of some cover walk (the best one known); it sets the step size
/// only, so a poor value makes the bound weaker, never wrong. `None` if `start` is not
/// a free cell or more than [`HELD_KARP_MAX_CELLS`] cells are reachable.
///
/// ```
/// use boustro_grid::{Cell, Connectivity, Grid};
/// use boustro_metrics::held_karp_bound;
/// // a 1-wide corridor entered in the middle: 2 cells to one end, back, 4 to the other
/// let corridor = Grid::from_ascii(".......").unwrap();
/// let lb = held_karp_bound(&corridor, Cell::new(0, 2), Connectivity::Four, 8.0, 200).unwrap();
/// assert!(lb <= 8.0 + 1e-9 && lb > 7.9, "{lb}");
/// // 3 x 3 cells with a free corner to start from: 8 steps, and no fewer
/// let room = Grid::from_ascii("...\n...\n...").unwrap();
/// let lb = held_karp_bound(&room, Cell::new(0, 0), Connectivity::Eight, 8.0, 200).unwrap();
/// assert!(lb <= 8.0 + 1e-9 && lb > 7.99, "{lb}");
/// ```
pub fn held_karp_bound(
    grid: &Grid,
    start: Cell,
    conn: Connectivity,
    upper: f64,
    rounds: usize,
) -> Option<f64> {
    if !grid.contains(start) || !grid.is_free(start) {
        return None;
    }
    let reach = reachable(grid, start);
    let cells: Vec<usize> = (0..grid.len()).filter(|&i| reach[i]).collect();
    let n = cells.len();
    if n > HELD_KARP_MAX_CELLS {
        return None;
    }
    if n <= 1 {
        return Some(0.0);
    }
    // the start is reachable from itself, so it is among the cells
    let Ok(s) = cells.binary_search(&grid.index(start)) else {
        return None;
    };
    let dist = distances(grid, &cells, conn);

    let mut pi = vec![0.0f64; n];
    let mut best = f64::NEG_INFINITY;
    let mut lambda = 2.0f64;
    let mut since_better = 0usize;
    let patience = (n / 8).clamp(20, 100);
    // Prim's scratch: the cells not yet in the tree, packed, with their keys
    let mut rest: Vec<u32> = Vec::with_capacity(n);
    let mut key = vec![0.0f64; n];
    let mut parent = vec![0u32; n];
    let mut degree = vec![0i64; n];
    for _ in 0..rounds.max(1) {
        // minimum spanning tree of the cells under d + pi_u + pi_v
        degree.fill(0);
        rest.clear();
        rest.extend(1..n as u32);
        let mut tree = 0.0;
        for v in 1..n {
            key[v] = dist[v] as f64 + pi[0] + pi[v];
            parent[v] = 0;
        }
        while !rest.is_empty() {
            // the nearest cell not in the tree joins it
            let mut at = 0;
            let mut ku = f64::INFINITY;
            for (k, &v) in rest.iter().enumerate() {
                if key[v as usize] < ku {
                    ku = key[v as usize];
                    at = k;
                }
            }
            let v = rest.swap_remove(at) as usize;
            tree += ku;
            degree[v] += 1;
            degree[parent[v] as usize] += 1;
            let row = &dist[v * n..(v + 1) * n];
            let pu = pi[v];
            for &w in &rest {
                let w = w as usize;
                let c = row[w] as f64 + pu + pi[w];
                if c < key[w] {
                    key[w] = c;
                    parent[w] = v as u32;
                }
            }
        }
        // the extra node: to the start, and to the cheapest other cell (the end)
        let Some(end) = (0..n)
            .filter(|&v| v != s)
            .min_by(|&a, &b| pi[a].total_cmp(&pi[b]).then(a.cmp(&b)))
        else {
            // n >= 2, so there is another cell
            return None;
        };
        degree[s] += 1;
        degree[end] += 1;
        let value = tree + pi[s] + pi[end] - 2.0 * pi.iter().sum::<f64>();
        if value > best + 1e-9 {
            best = value;
            since_better = 0;
        } else {
            since_better += 1;
            if since_better >= patience {
                lambda /= 2.0;
                since_better = 0;
                if lambda < 1e-4 {
                    break;
                }
            }
        }
        let norm: i64 = degree.iter().map(|&g| (g - 2) * (g - 2)).sum();
        if norm == 0 {
            // the 1-tree is a path from the start: an optimal walk, and the bound is exact
            break;
        }
        let step = lambda * (upper - value).max(1e-3 * upper.max(1.0)) / norm as f64;
        for v in 0..n {
            pi[v] += step * (degree[v] - 2) as f64;
        }
    }
    Some(best.max(0.0))
}

/// Shortest legal walk lengths between every pair of `cells` (row-major table), each
/// rounded down to an `f32` so that the table never overstates a distance.
fn distances(grid: &Grid, cells: &[usize], conn: Connectivity) -> Vec<f32> {
    let n = cells.len();
    let mut id = vec![u32::MAX; grid.len()];
    for (k, &i) in cells.iter().enumerate() {
        id[i] = k as u32;
    }
    // adjacency once: (neighbour id, length)
    let adj: Vec<Vec<(u32, f64)>> = cells
        .iter()
        .map(|&i| {
            grid.neighbours(grid.cell(i), conn)
                .map(|(c, len)| (id[grid.index(c)], len.to_f64()))
                .collect()
        })
        .collect();
    let mut table = vec![0.0f32; n * n];
    let mut dist = vec![f64::INFINITY; n];
    let mut heap: BinaryHeap<Reverse<(u64, u32)>> = BinaryHeap::new();
    for src in 0..n {
        dist.fill(f64::INFINITY);
        dist[src] = 0.0;
        heap.push(Reverse((0f64.to_bits(), src as u32)));
        while let Some(Reverse((bits, u))) = heap.pop() {
            let du = f64::from_bits(bits);
            if du > dist[u as usize] {
                continue;
            }
            for &(v, len) in &adj[u as usize] {
                let dv = du + len;
                if dv < dist[v as usize] {
                    dist[v as usize] = dv;
                    // non-negative floats order as their bit patterns
                    heap.push(Reverse((dv.to_bits(), v)));
                }
            }
        }
        for (v, &dv) in dist.iter().enumerate() {
            table[src * n + v] = round_down(dv);
        }
    }
    table
}

/// The largest `f32` not above `x` (for `x >= 0`).
fn round_down(x: f64) -> f32 {
    let f = x as f32;
    if f as f64 > x && f > 0.0 {
        f32::from_bits(f.to_bits() - 1)
    } else {
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_down_never_rounds_up() {
        for x in [
            0.0,
            1.0,
            std::f64::consts::SQRT_2,
            1234.5678,
            1e-7,
            7.0 / 3.0,
        ] {
            let f = round_down(x);
            assert!(
                f as f64 <= x && (x - f as f64) < 1e-3 * x.max(1e-6),
                "{x} {f}"
            );
        }
    }

    #[test]
    fn exact_on_a_corridor_and_a_comb() {
        // a comb: a spine along row 0 and three teeth; from the left end the optimum
        // goes down and back up the first two teeth, on to the spine's end, back one
        // and down the last tooth
        let comb = Grid::from_ascii(".......\n#.#.#.#\n#.#.#.#").unwrap();
        let start = Cell::new(0, 0);
        let optimum = 6.0 + 8.0 + 1.0 + 2.0;
        let lb = held_karp_bound(&comb, start, Connectivity::Four, optimum, 500).unwrap();
        assert!(lb <= optimum + 1e-9, "{lb}");
        assert!(lb > optimum - 0.05, "{lb}");
    }

    /// Brute force: the shortest open path from the start through every cell of the
    /// distance table (all orders), for a handful of cells.
    fn optimum(grid: &Grid, start: Cell, conn: Connectivity) -> f64 {
        let reach = reachable(grid, start);
        let cells: Vec<usize> = (0..grid.len()).filter(|&i| reach[i]).collect();
        let n = cells.len();
        let dist = distances(grid, &cells, conn);
        let s = cells.binary_search(&grid.index(start)).unwrap();
        let mut rest: Vec<usize> = (0..n).filter(|&v| v != s).collect();
        let mut best = f64::INFINITY;
        fn go(
            at: usize,
            rest: &mut Vec<usize>,
            k: usize,
            len: f64,
            n: usize,
            d: &[f32],
            best: &mut f64,
        ) {
            if len >= *best {
                return;
            }
            if k == rest.len() {
                *best = len;
                return;
            }
            for i in k..rest.len() {
                rest.swap(k, i);
                let v = rest[k];
                go(v, rest, k + 1, len + d[at * n + v] as f64, n, d, best);
                rest.swap(k, i);
            }
        }
        go(s, &mut rest, 0, 0.0, n, &dist, &mut best);
        best
    }

    #[test]
    fn never_above_the_optimum_and_never_below_the_cell_count() {
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut rnd = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut tight = 0;
        for _ in 0..60 {
            let mut g = Grid::new(3, 4);
            for r in 0..3 {
                for c in 0..4 {
                    g.set_free(Cell::new(r, c), rnd() % 4 != 0);
                }
            }
            let Some(start) = g.free_cells().next() else {
                continue;
            };
            for conn in [Connectivity::Eight, Connectivity::Four] {
                let reach = reachable(&g, start).iter().filter(|&&r| r).count();
                let opt = optimum(&g, start, conn);
                let lb = held_karp_bound(&g, start, conn, opt, 300).unwrap();
                assert!(lb <= opt + 1e-6, "{lb} > optimum {opt}\n{}", g.to_ascii());
                assert!(lb >= (reach - 1) as f64 - 1e-6, "{lb} < {}", reach - 1);
                tight += usize::from(lb > opt - 0.01);
            }
        }
        // the bound is exact on most of these small maps
        assert!(tight > 60, "{tight}");
    }

    #[test]
    fn refuses_what_it_cannot_take() {
        let g = Grid::from_ascii("..#\n...").unwrap();
        assert_eq!(
            held_karp_bound(&g, Cell::new(0, 2), Connectivity::Eight, 5.0, 10),
            None
        );
        assert_eq!(
            held_karp_bound(&g, Cell::new(1, 0), Connectivity::Eight, 5.0, 10).map(|_| ()),
            Some(())
        );
    }
}
