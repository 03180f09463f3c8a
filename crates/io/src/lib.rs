//! Robot maps for Boustro: ROS map_server YAML, PNG and PGM images, map-frame
//! coordinates, and planning at the robot's size.
//!
//! ```text
//! map.yaml + map.pgm ─► load() ─► LoadedMap { grid, meta, counts } ─► reduce() ─► Reduced { grid, meta, uncoverable }
//!   (ROS map_server)      (classify pixels)    (fine grid, map frame)   (inflate, tool-size blocks)   (plan on this grid)
//! ```
//!
//! Design choices:
//! - **ROS semantics, not a look-alike.** [`ros`] reads every key map_server reads
//!   (`image` relative to the YAML, `resolution`, `origin`, `negate`, `occupied_thresh`,
//!   `free_thresh`, `mode`) and classifies pixels with map_server's own arithmetic: the
//!   channel mean (alpha averaged in for trinary mode, as map_server does), occupancy
//!   `p = (255 - v) / 255` (or `v / 255` with `negate: 1`), occupied if
//!   `p > occupied_thresh`, free if `p < free_thresh`, unknown otherwise. So the grid is
//!   the one a ROS robot would see; nothing is hard-coded (the depot map's grey 205 is
//!   free because its `free_thresh` is 0.25; the TurtleBot3 map's is unknown at 0.196).
//! - **Unknown is not free** unless asked ([`UnknownCells`]): a coverage robot should not
//!   drive into space nobody has scanned.
//! - **Plain images** have no thresholds, so one is chosen: a pixel is free if its grey
//!   value (ITU-R BT.601 luminance for colour) is at least
//!   [`LoadOptions::DEFAULT_FREE_THRESHOLD`] = 250, near-white only; a fully transparent
//!   pixel is unknown.
//! - **Decoding by the `image` crate** (PNG and PNM only). Its PNM reader accepts `#`
//!   comments anywhere in the header, as ROS map_saver writes them; a truncated file is an
//!   error. The size is read from the header and checked against the cell limit before
//!   a pixel is decoded.
//! - **One coordinate convention** ([`MapMeta`]): image row 0 is the top of the map (the
//!   largest y); the origin is the lower-left corner; cell centres are
//!   `x = ox + (col + 0.5) res`, `y = oy + (rows - 1 - row + 0.5) res`, rotated by the
//!   origin's yaw about the origin.
//! - **Tool size is a coarser grid** ([`reduce()`]): a coarse cell is one footprint of the
//!   tool, free only if all its fine cells are free, aligned to the map origin so the
//!   coarse frame keeps the same origin. The free area this makes uncoverable is
//!   reported, never hidden.
//! - **A start the robot can use** ([`start_in_largest_area`]): the paper's lower-left rule
//!   within the largest free area, since a SLAM map's corner cell is often a speck outside.
//! - **Zones are cell masks on the fine map, then on the planned grid** ([`zones`]): a
//!   region to cover or keep-out areas, from GeoJSON polygons in map-frame metres, a ROS
//!   YAML mask (read with the map's own parser and classifier, resampled by geometry), or
//!   a plain image of the map's size. Marked mask pixels are the ones a map would call
//!   occupied, as in Nav2's filter masks. Both kinds err on the safe side: a fine cell is
//!   in the region when its centre is (so a mask drawn by cell centres gives the same
//!   cells as the polygon), but is forbidden when its square overlaps a keep-out area at
//!   all; a planned cell is in the region only when all its fine cells are, and
//!   forbidden when any is.
//! - **One way to prepare a map** ([`prepare()`]): read, check the options against the
//!   map (no `--resolution` for a ROS map, a frame for sizes in metres), reduce; and one
//!   rule for a map-frame pose ([`pose_cell`]: the planned cell holding it, or the
//!   nearest allowed one within one tool width). The command line and the Python package
//!   both use them.
//! - **Errors, not panics.** Every failure is a [`LoadError`] that prints as one line
//!   naming the file (and line and column where the YAML parser gives them) and what was
//!   expected.
//!
//! This crate depends only on `boustro-grid`; the facade crate `boustro` re-exports it
//! as `boustro::robot` and adds the writers (waypoints, CSV, ROS path, GeoJSON, PNG).
//!
//! ```
//! use boustro_io::{load, reduce::{reduce, tool_cells_for, ReduceOptions}, LoadOptions};
//! let dir = std::env::temp_dir().join(format!("boustro-io-lib-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! // a 4 x 4 room at 0.1 m per pixel with one occupied pixel (0) in a free (254) floor
//! let mut pgm = b"P5\n# CREATOR: hand\n4 4\n255\n".to_vec();
//! pgm.extend([254u8; 16]);
//! let n = pgm.len();
//! pgm[n - 16 + 7] = 0; // row 1, column 3
//! std::fs::write(dir.join("room.pgm"), &pgm).unwrap();
//! std::fs::write(dir.join("room.yaml"), "image: room.pgm\nresolution: 0.1\n\
//!     origin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n").unwrap();
//! let map = load(&dir.join("room.yaml"), &LoadOptions::default()).unwrap();
//! let meta = map.meta.unwrap();
//! let k = tool_cells_for(0.2, meta.resolution_m).unwrap();
//! let coarse = reduce(&map.grid, Some(&meta), &ReduceOptions { tool_cells: k, ..Default::default() }).unwrap();
//! assert_eq!(coarse.grid.to_ascii(), ".#\n..\n");
//! assert_eq!(coarse.uncoverable, 3);
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```
#![deny(missing_docs)]
// no panics on user input: library code returns errors (see docs/testing.md)
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod error;
mod load;
mod meta;
mod prepare;
mod raster;
pub mod reduce;
pub mod ros;
mod start;
pub mod zones;

pub use error::LoadError;
pub use load::{
    CellCounts, Format, LoadOptions, LoadedMap, UnknownCells, load, load_image_from_bytes,
    load_ros_from_bytes,
};
pub use meta::MapMeta;
pub use prepare::{PoseError, PrepareOptions, Prepared, pose_cell, prepare, prepare_loaded};
pub use reduce::{PartialCells, ReduceOptions, Reduced, reduce};
pub use start::start_in_largest_area;
