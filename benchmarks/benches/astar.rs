//! A* queries on the Moving AI scenarios: ours against `pathfinding::directed::astar::astar`
//! on the same queries, both with exact costs (straight, diagonal) and the octile heuristic,
//! 8-connected without corner cutting. Lengths are checked identical before timing.

mod common;

use boustro::Connectivity;
use boustro::astar::{AStar, Heuristic};
use boustro_benchmarks::movingai;
use common::{pathfinding_length, sample_queries};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    for map in ["den312d.map", "Boston_0_256.map", "maze512-32-9.map"] {
        let Some((grid, queries)) = movingai(map) else {
            return;
        };
        // same answers first (exact lengths)
        let mut ours = AStar::new(&grid, Connectivity::Eight).with_heuristic(Heuristic::Octile);
        let sample = sample_queries(&queries);
        for &(s, g, opt) in &sample {
            let a = ours.length(s, g).ok().flatten();
            let b = pathfinding_length(&grid, s, g);
            assert_eq!(a, b, "{map} {s} -> {g}");
            assert!((a.map_or(0.0, |l| l.to_f64()) - opt).abs() <= 1e-5 * opt.max(1.0));
        }
        let mut group = c.benchmark_group(format!("astar/{map}"));
        group.sample_size(10);
        group.bench_function("boustro", |b| {
            b.iter(|| {
                for &(s, g, _) in &sample {
                    black_box(ours.length(s, g).ok());
                }
            })
        });
        group.bench_function("pathfinding", |b| {
            b.iter(|| {
                for &(s, g, _) in &sample {
                    black_box(pathfinding_length(&grid, s, g));
                }
            })
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
