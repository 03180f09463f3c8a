//! Map-frame coordinates of grid cells.

use boustro_grid::Cell;
use serde::{Deserialize, Serialize};

/// Where a grid sits in the world: the size of a cell and the pose of the map's lower-left
/// corner, as in a ROS map_server YAML.
///
/// Grid row 0 is the top of the map (the largest y), so the cell `(row, col)` of a grid
/// with `rows` rows has its centre at, before the origin's rotation,
/// `x = origin_x + (col + 0.5) * res` and `y = origin_y + (rows - 1 - row + 0.5) * res`.
/// A non-zero origin yaw rotates the map about the origin (counter-clockwise), as ROS
/// defines it.
///
/// ```
/// use boustro_io::MapMeta;
/// use boustro_grid::Cell;
/// let meta = MapMeta::new(0.05, [-10.0, -10.0, 0.0]);
/// // The bottom-left cell of a 384-row map is half a cell from the origin:
/// let (x, y) = meta.cell_centre(384, Cell::new(383, 0));
/// assert!((x + 9.975).abs() < 1e-12 && (y + 9.975).abs() < 1e-12);
/// // and the top-left cell is at the largest y:
/// let (_, y) = meta.cell_centre(384, Cell::new(0, 0));
/// assert!((y - 9.175).abs() < 1e-9);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapMeta {
    /// Metres per cell.
    pub resolution_m: f64,
    /// `[x, y, yaw]` of the lower-left corner of the lower-left cell, metres and radians.
    pub origin: [f64; 3],
}

impl MapMeta {
    /// A map frame with this resolution (metres per cell) and origin `[x, y, yaw]`.
    pub fn new(resolution_m: f64, origin: [f64; 3]) -> Self {
        MapMeta {
            resolution_m,
            origin,
        }
    }

    /// The centre `(x, y)` in metres of `cell` in a grid of `rows` rows.
    pub fn cell_centre(&self, rows: u32, cell: Cell) -> (f64, f64) {
        let res = self.resolution_m;
        let lx = (cell.col as f64 + 0.5) * res;
        let ly = (rows as f64 - 1.0 - cell.row as f64 + 0.5) * res;
        self.local_to_map(lx, ly)
    }

    /// A point `(lx, ly)` measured from the origin along the grid's axes, in the map frame.
    pub fn local_to_map(&self, lx: f64, ly: f64) -> (f64, f64) {
        let [ox, oy, yaw] = self.origin;
        if yaw == 0.0 {
            (ox + lx, oy + ly)
        } else {
            let (s, c) = yaw.sin_cos();
            (ox + c * lx - s * ly, oy + s * lx + c * ly)
        }
    }

    /// The cell of a grid of `rows x cols` cells that holds the map-frame point `(x, y)`,
    /// `None` outside the grid (the inverse of [`MapMeta::cell_centre`]).
    ///
    /// ```
    /// use boustro_io::MapMeta;
    /// use boustro_grid::Cell;
    /// let meta = MapMeta::new(0.5, [1.0, 2.0, 0.3]);
    /// let (x, y) = meta.cell_centre(10, Cell::new(7, 3));
    /// assert_eq!(meta.cell_at(10, 20, x, y), Some(Cell::new(7, 3)));
    /// assert_eq!(meta.cell_at(10, 20, -100.0, 0.0), None);
    /// ```
    pub fn cell_at(&self, rows: u32, cols: u32, x: f64, y: f64) -> Option<Cell> {
        let [ox, oy, yaw] = self.origin;
        let (dx, dy) = (x - ox, y - oy);
        let (s, c) = yaw.sin_cos();
        let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        let col = (lx / self.resolution_m).floor();
        let up = (ly / self.resolution_m).floor();
        if !(col >= 0.0 && col < cols as f64 && up >= 0.0 && up < rows as f64) {
            return None;
        }
        Some(Cell::new(rows - 1 - up as u32, col as u32))
    }

    /// The yaw in the map frame of a heading measured in the grid (x along columns, y up).
    pub fn map_yaw(&self, grid_yaw: f64) -> f64 {
        let y = grid_yaw + self.origin[2];
        // normalise to (-pi, pi]
        let two_pi = std::f64::consts::TAU;
        let mut y = y % two_pi;
        if y > std::f64::consts::PI {
            y -= two_pi;
        } else if y <= -std::f64::consts::PI {
            y += two_pi;
        }
        y
    }

    /// The frame of a grid whose cells are `k x k` of this one's, with the same origin
    /// (see [`crate::reduce()`] for how the blocks are aligned to it).
    ///
    /// ```
    /// use boustro_io::MapMeta;
    /// let m = MapMeta::new(0.05, [-10.0, -10.0, 0.0]).coarsened(6);
    /// assert_eq!(m.resolution_m, 0.3);
    /// assert_eq!(m.origin, [-10.0, -10.0, 0.0]);
    /// ```
    pub fn coarsened(&self, k: u32) -> MapMeta {
        MapMeta {
            // rounded to 1e-12 m so that 0.05 * 6 prints as 0.3
            resolution_m: (self.resolution_m * k as f64 * 1e12).round() / 1e12,
            origin: self.origin,
        }
    }

    /// The area of one cell in square metres.
    pub fn cell_area_m2(&self) -> f64 {
        self.resolution_m * self.resolution_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centres_follow_the_ros_convention() {
        let m = MapMeta::new(0.5, [1.0, 2.0, 0.0]);
        // 4 rows: row 3 is the bottom row, its centre 0.25 m above the origin
        assert_eq!(m.cell_centre(4, Cell::new(3, 0)), (1.25, 2.25));
        assert_eq!(m.cell_centre(4, Cell::new(0, 2)), (2.25, 3.75));
    }

    #[test]
    fn origin_yaw_rotates_about_the_origin() {
        let m = MapMeta::new(1.0, [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        // bottom-left cell centre (0.5, 0.5) in grid axes -> (-0.5, 0.5) after a quarter turn
        let (x, y) = m.cell_centre(1, Cell::new(0, 0));
        assert!(
            (x + 0.5).abs() < 1e-12 && (y - 0.5).abs() < 1e-12,
            "{x} {y}"
        );
        assert!((m.map_yaw(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((m.map_yaw(std::f64::consts::PI) + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(m.cell_at(1, 1, x, y), Some(Cell::new(0, 0)));
    }

    #[test]
    fn cell_at_inverts_cell_centre_everywhere() {
        let m = MapMeta::new(0.05, [-10.0, -10.0, 0.7]);
        for r in 0..13 {
            for c in 0..7 {
                let (x, y) = m.cell_centre(13, Cell::new(r, c));
                assert_eq!(m.cell_at(13, 7, x, y), Some(Cell::new(r, c)));
            }
        }
    }
}
