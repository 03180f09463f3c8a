//! Seeded, deterministic map generators for tests and benchmarks.
//!
//! Every generator takes a size and a `seed` and returns a [`Grid`]; the same arguments
//! always give the same map, on every machine (a small internal SplitMix64 generator, no
//! external randomness). The families:
//!
//! - [`random`]: every cell blocked independently with a given probability;
//! - [`rooms`]: a grid of rooms separated by one-cell walls, joined by doors;
//! - [`boxes`]: an open floor with scattered rectangular obstacles;
//! - [`maze`]: a perfect maze with corridors `width` cells wide and one-cell walls
//!   (with `width` 1 the free cells form a tree).
//!
//! ```
//! use boustro::generate;
//! let a = generate::random(20, 30, 0.2, 7);
//! assert_eq!((a.rows(), a.cols()), (20, 30));
//! assert_eq!(a, generate::random(20, 30, 0.2, 7)); // deterministic
//! let m = generate::maze(21, 21, 1, 3);
//! // a tree: every free cell reachable, and no 2x2 block of free cells
//! assert_eq!(boustro::grid::components::Components::new(&m).count(), 1);
//! ```

#[cfg(test)]
use crate::grid::components::Components;
use crate::{Cell, Grid};

/// SplitMix64: a tiny, fast, well-mixed deterministic generator.
#[derive(Clone, Debug)]
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`).
    fn below(&mut self, n: u64) -> u64 {
        ((self.next_u64() as u128 * n as u128) >> 64) as u64
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A `rows x cols` map with every cell blocked independently with probability
/// `density` (clamped to `0..=1`).
///
/// ```
/// let g = boustro::generate::random(100, 100, 0.3, 1);
/// let blocked = g.obstacle_count() as f64 / g.len() as f64;
/// assert!((blocked - 0.3).abs() < 0.03);
/// ```
pub fn random(rows: u32, cols: u32, density: f64, seed: u64) -> Grid {
    let density = density.clamp(0.0, 1.0);
    let mut rng = Rng::new(seed);
    let mut g = Grid::new(rows, cols);
    for r in 0..rows {
        for c in 0..cols {
            if rng.unit() >= density {
                g.set_free(Cell::new(r, c), true);
            }
        }
    }
    g
}

/// Rooms of `room x room` free cells (at least 1) in a grid, separated by walls one
/// cell thick, with a wall around the whole map. Rooms are joined by doors one cell wide
/// at random places in their shared walls: a random spanning tree of doors (so every room
/// is reachable) plus each remaining wall with probability 0.3.
///
/// The map is `rows x cols`; rooms that do not fit entirely are left out (blocked).
///
/// ```
/// let g = boustro::generate::rooms(33, 33, 7, 5);
/// assert_eq!(boustro::grid::components::Components::new(&g).count(), 1);
/// // 4 x 4 rooms of 49 cells, and at least the 15 doors of a spanning tree
/// assert!(g.free_count() >= 16 * 49 + 15 && g.free_count() <= 16 * 49 + 24);
/// ```
pub fn rooms(rows: u32, cols: u32, room: u32, seed: u64) -> Grid {
    let room = room.max(1);
    let pitch = room + 1;
    let nr = rows.saturating_sub(1) / pitch;
    let nc = cols.saturating_sub(1) / pitch;
    let mut rng = Rng::new(seed);
    let mut g = Grid::new(rows, cols);
    for i in 0..nr {
        for j in 0..nc {
            for r in 0..room {
                for c in 0..room {
                    g.set_free(Cell::new(1 + i * pitch + r, 1 + j * pitch + c), true);
                }
            }
        }
    }
    // walls between rooms: (room a, room b, vertical?)
    let id = |i: u32, j: u32| (i * nc + j) as usize;
    let mut walls: Vec<(u32, u32, bool)> = Vec::new();
    for i in 0..nr {
        for j in 0..nc {
            if j + 1 < nc {
                walls.push((i, j, true)); // wall to the east
            }
            if i + 1 < nr {
                walls.push((i, j, false)); // wall to the south
            }
        }
    }
    shuffle(&mut walls, &mut rng);
    let mut parent: Vec<usize> = (0..(nr * nc) as usize).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for &(i, j, east) in &walls {
        let (a, b) = if east {
            (id(i, j), id(i, j + 1))
        } else {
            (id(i, j), id(i + 1, j))
        };
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        let open = if ra != rb {
            parent[ra] = rb;
            true
        } else {
            rng.unit() < 0.3
        };
        if open {
            let k = rng.below(room as u64) as u32;
            let door = if east {
                Cell::new(1 + i * pitch + k, (j + 1) * pitch)
            } else {
                Cell::new((i + 1) * pitch, 1 + j * pitch + k)
            };
            g.set_free(door, true);
        }
    }
    g
}

/// An open `rows x cols` floor with `count` rectangular boxes of random sizes (sides 1
/// to `max_side`) at random places. Boxes may touch or overlap, so some free cells can
/// end up enclosed; plan from a start in the largest component (see
/// [`start_in_largest_component`]).
///
/// ```
/// let g = boustro::generate::boxes(40, 40, 12, 6, 2);
/// assert!(g.free_count() < 40 * 40 && g.free_count() > 40 * 40 / 2);
/// ```
pub fn boxes(rows: u32, cols: u32, count: u32, max_side: u32, seed: u64) -> Grid {
    let max_side = max_side.max(1);
    let mut rng = Rng::new(seed);
    let mut g = Grid::new(rows, cols);
    for r in 0..rows {
        for c in 0..cols {
            g.set_free(Cell::new(r, c), true);
        }
    }
    if rows == 0 || cols == 0 {
        return g;
    }
    for _ in 0..count {
        let h = 1 + rng.below(max_side as u64) as u32;
        let w = 1 + rng.below(max_side as u64) as u32;
        let r0 = rng.below(rows as u64) as u32;
        let c0 = rng.below(cols as u64) as u32;
        for r in r0..(r0 + h).min(rows) {
            for c in c0..(c0 + w).min(cols) {
                g.set_free(Cell::new(r, c), false);
            }
        }
    }
    g
}

/// A perfect maze (exactly one route between any two places) with corridors `width`
/// cells wide (at least 1) and walls one cell thick, carved by a randomised depth-first
/// search, in a `rows x cols` map with a wall around it. With `width` 1 the free cells
/// form a tree under legal steps: corridors have no 2x2 block of free cells, so no
/// diagonal step is legal.
///
/// ```
/// let g = boustro::generate::maze(31, 31, 3, 4);
/// assert_eq!(boustro::grid::components::Components::new(&g).count(), 1);
/// ```
pub fn maze(rows: u32, cols: u32, width: u32, seed: u64) -> Grid {
    let w = width.max(1);
    let pitch = w + 1;
    let nr = rows.saturating_sub(1) / pitch;
    let nc = cols.saturating_sub(1) / pitch;
    let mut g = Grid::new(rows, cols);
    if nr == 0 || nc == 0 {
        return g;
    }
    let mut rng = Rng::new(seed);
    let carve = |g: &mut Grid, r0: u32, c0: u32, h: u32, wd: u32| {
        for r in r0..r0 + h {
            for c in c0..c0 + wd {
                g.set_free(Cell::new(r, c), true);
            }
        }
    };
    let n = (nr * nc) as usize;
    let mut seen = vec![false; n];
    let mut stack = vec![(0u32, 0u32)];
    seen[0] = true;
    carve(&mut g, 1, 1, w, w);
    while let Some(&(i, j)) = stack.last() {
        let mut next: Vec<(u32, u32)> = Vec::with_capacity(4);
        if i > 0 && !seen[((i - 1) * nc + j) as usize] {
            next.push((i - 1, j));
        }
        if i + 1 < nr && !seen[((i + 1) * nc + j) as usize] {
            next.push((i + 1, j));
        }
        if j > 0 && !seen[(i * nc + j - 1) as usize] {
            next.push((i, j - 1));
        }
        if j + 1 < nc && !seen[(i * nc + j + 1) as usize] {
            next.push((i, j + 1));
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (a, b) = next[rng.below(next.len() as u64) as usize];
        seen[(a * nc + b) as usize] = true;
        carve(&mut g, 1 + a * pitch, 1 + b * pitch, w, w);
        // the wall between (i, j) and (a, b)
        if a != i {
            let r = 1 + i.max(a) * pitch - 1;
            carve(&mut g, r, 1 + j * pitch, 1, w);
        } else {
            let c = 1 + j.max(b) * pitch - 1;
            carve(&mut g, 1 + i * pitch, c, w, 1);
        }
        stack.push((a, b));
    }
    g
}

/// A start for planning on generated maps: among the free cells of the largest connected
/// component, the one nearest the lower-left corner (as [`crate::default_start`] picks
/// among all free cells). `None` if the map has no free cell.
///
/// ```
/// use boustro::{generate, Cell, Grid};
/// let g = Grid::from_ascii("...#\n#.#.\n##.#").unwrap();
/// assert_eq!(generate::start_in_largest_component(&g), Some(Cell::new(1, 1)));
/// ```
pub fn start_in_largest_component(grid: &Grid) -> Option<Cell> {
    boustro_grid::components::start_in_largest_area(grid)
}

fn shuffle<T>(v: &mut [T], rng: &mut Rng) {
    for i in (1..v.len()).rev() {
        let j = rng.below(i as u64 + 1) as usize;
        v.swap(i, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_maze_is_a_tree() {
        for seed in 0..5 {
            let g = maze(41, 61, 1, seed);
            assert_eq!(Components::new(&g).count(), 1);
            // edges (4-neighbour pairs) = cells - 1
            let mut edges = 0;
            for c in g.free_cells() {
                if g.is_free(Cell::new(c.row, c.col + 1)) {
                    edges += 1;
                }
                if g.is_free(Cell::new(c.row + 1, c.col)) {
                    edges += 1;
                }
            }
            assert_eq!(edges + 1, g.free_count());
        }
    }

    #[test]
    fn rooms_are_connected_and_seeds_differ() {
        let a = rooms(41, 41, 4, 1);
        assert_eq!(Components::new(&a).count(), 1);
        assert_ne!(a, rooms(41, 41, 4, 2));
        assert_ne!(random(30, 30, 0.2, 1), random(30, 30, 0.2, 2));
    }
}
