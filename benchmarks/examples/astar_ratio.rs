//! Quick side-by-side timing of our A* and `pathfinding`'s on the sampled Moving AI
//! queries of the criterion bench (one pass each, best of `--runs N`, default 5; `--map PREFIX` for one map).
//!
//! `cargo run --release -p boustro-benchmarks --example astar_ratio [-- --ours-only] [--runs N] [--map PREFIX]`
// an example: it reports on stdout
#![allow(clippy::print_stdout)]

use boustro::Connectivity;
use boustro::astar::{AStar, Heuristic};
use boustro_benchmarks::movingai;

#[path = "../benches/common/mod.rs"]
mod common;
use common::{pathfinding_length, sample_queries};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let ours_only = args.iter().any(|a| a == "--ours-only");
    let runs: usize = args
        .iter()
        .position(|a| a == "--runs")
        .and_then(|i| args.get(i + 1)?.parse().ok())
        .unwrap_or(5);
    let only: Option<&String> = args
        .iter()
        .position(|a| a == "--map")
        .and_then(|i| args.get(i + 1));
    for map in ["den312d.map", "Boston_0_256.map", "maze512-32-9.map"] {
        if only.is_some_and(|m| !map.starts_with(m.as_str())) {
            continue;
        }
        let Some((grid, queries)) = movingai(map) else {
            return;
        };
        let sample = sample_queries(&queries);
        let mut ours = AStar::new(&grid, Connectivity::Eight).with_heuristic(Heuristic::Octile);
        let mut best_ours = f64::INFINITY;
        let mut expanded = 0;
        for _ in 0..runs {
            let t = Instant::now();
            expanded = 0;
            for &(s, g, _) in &sample {
                std::hint::black_box(ours.length(s, g).ok());
                expanded += ours.expanded();
            }
            best_ours = best_ours.min(t.elapsed().as_secs_f64());
        }
        if ours_only {
            println!(
                "{map:<18} {} queries, boustro {:8.2} ms ({expanded} expanded)",
                sample.len(),
                best_ours * 1e3
            );
            continue;
        }
        let mut best_theirs = f64::INFINITY;
        for _ in 0..runs {
            let t = Instant::now();
            for &(s, g, _) in &sample {
                std::hint::black_box(pathfinding_length(&grid, s, g));
            }
            best_theirs = best_theirs.min(t.elapsed().as_secs_f64());
        }
        println!(
            "{map:<18} {} queries, boustro {:8.2} ms, pathfinding {:8.2} ms, ratio {:.2}x",
            sample.len(),
            best_ours * 1e3,
            best_theirs * 1e3,
            best_theirs / best_ours
        );
    }
}
