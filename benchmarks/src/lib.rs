//! Shared inputs for the benchmarks: the shared Moving AI maps and their scenarios, and
//! the A* of the `pathfinding` crate set up on a grid the same way as ours.
#![deny(missing_docs)]

use boustro::grid::io::{ReadOptions, read_map};
use boustro::{Cell, Grid};
use std::path::PathBuf;

/// `$BOUSTRO_SHARED_MAPS`, default `../shared/maps` beside the workspace; `None` (with a
/// message on stderr) when absent.
pub fn shared_maps() -> Option<PathBuf> {
    let dir =
        boustro::grid::io::shared_maps_dir(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".."));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "SKIPPED: shared maps not found at {} (set BOUSTRO_SHARED_MAPS)",
            dir.display()
        );
        None
    }
}

/// One scenario query: start, goal and the published optimal length.
pub type Query = (Cell, Cell, f64);

/// A Moving AI map and its scenario queries `(start, goal, optimal length)`; unreachable
/// queries (length 0 with start != goal) are left out.
pub fn movingai(map: &str) -> Option<(Grid, Vec<Query>)> {
    let dir = shared_maps()?;
    let grid = read_map(&dir.join(format!("movingai/{map}")), ReadOptions::default()).ok()?;
    let text = std::fs::read_to_string(dir.join(format!("movingai/{map}.scen"))).ok()?;
    let queries = text
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            let n = |i: usize| f.get(i)?.trim().parse::<u32>().ok();
            let opt: f64 = f.get(8)?.trim().parse().ok()?;
            let (s, g) = (Cell::new(n(5)?, n(4)?), Cell::new(n(7)?, n(6)?));
            (opt > 0.0 || s == g).then_some((s, g, opt))
        })
        .collect();
    Some((grid, queries))
}
