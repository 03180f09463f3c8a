//! A* queries on the Moving AI scenarios: ours against `pathfinding::directed::astar::astar`
//! on the same queries, both with exact costs (straight, diagonal) and the octile heuristic,
//! 8-connected without corner cutting. Lengths are checked identical before timing.

use boustro::astar::{AStar, Heuristic};
use boustro::grid::Length;
use boustro::{Cell, Connectivity, Grid};
use boustro_benchmarks::movingai;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::ops::Add;

/// Our exact length, wrapped to satisfy `pathfinding`'s `Zero` bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Default)]
struct Cost(Length);

impl Add for Cost {
    type Output = Cost;
    fn add(self, o: Cost) -> Cost {
        Cost(self.0 + o.0)
    }
}

impl num_traits::Zero for Cost {
    fn zero() -> Self {
        Cost(Length::ZERO)
    }
    fn is_zero(&self) -> bool {
        self.0 == Length::ZERO
    }
}

fn octile(a: Cell, b: Cell) -> Cost {
    Cost(Length::octile(
        a.row.abs_diff(b.row) as u64,
        a.col.abs_diff(b.col) as u64,
    ))
}

fn pathfinding_length(grid: &Grid, s: Cell, g: Cell) -> Option<Length> {
    pathfinding::directed::astar::astar(
        &s,
        |&c| {
            grid.neighbours(c, Connectivity::Eight)
                .map(|(n, l)| (n, Cost(l)))
                .collect::<Vec<_>>()
        },
        |&c| octile(c, g),
        |&c| c == g,
    )
    .map(|(_, c)| c.0)
}

fn bench(c: &mut Criterion) {
    for map in ["den312d.map", "Boston_0_256.map", "maze512-32-9.map"] {
        let Some((grid, queries)) = movingai(map) else {
            return;
        };
        // same answers first (exact lengths)
        let mut ours = AStar::new(&grid, Connectivity::Eight).with_heuristic(Heuristic::Octile);
        let sample: Vec<_> = queries
            .iter()
            .step_by((queries.len() / 200).max(1))
            .copied()
            .collect();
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
