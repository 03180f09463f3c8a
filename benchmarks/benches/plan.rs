//! Planning time: the paper maps H1-H3, and 250 x 250 and 1000 x 1000 maps with 20 %
//! random obstacles, for the paper planner and the best planner (at its default and its
//! fast effort).

use boustro::grid::io::{ReadOptions, read_map};
use boustro::{Effort, PlanOptions, default_start};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::PathBuf;

fn bench(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    // (label, planner, options)
    let with = |effort| PlanOptions {
        effort,
        ..PlanOptions::default()
    };
    let planners = [
        ("paper", "paper", PlanOptions::default()),
        ("best", "best", with(Effort::Normal)),
        ("best-fast", "best", with(Effort::Fast)),
    ];
    let mut group = c.benchmark_group("plan");
    for m in ["h1", "h2", "h3"] {
        let grid = read_map(&root.join(format!("maps/{m}.map")), ReadOptions::default())
            .expect("bundled map");
        let start = default_start(&grid).expect("free cell");
        for (label, p, opts) in &planners {
            group.bench_function(format!("{label}/{m}"), |b| {
                b.iter(|| black_box(boustro::plan(&grid, start, p, opts).ok()))
            });
        }
    }
    group.finish();
    for side in [250, 1000] {
        // the maps of docs/performance.md (`cargo xtask scaling`), from the same start
        let grid = boustro::generate::random(side, side, 0.2, 1);
        let start = boustro::generate::start_in_largest_component(&grid).expect("free cell");
        let mut group = c.benchmark_group(format!("plan-{side}x{side}-random20"));
        group.sample_size(10);
        for (label, p, opts) in &planners {
            group.bench_function(*label, |b| {
                b.iter(|| black_box(boustro::plan(&grid, start, p, opts).ok()))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
