//! Plans of a random map (20 % obstacles, `boustro::generate::random`, seed 1) from the
//! free cell of the largest component nearest the lower-left corner, with stage timings
//! (the least of `RUNS` runs per stage, which a busy machine disturbs least):
//! `cargo run --release -p boustro-benchmarks --example plan_scale -- [SIDE] [PLANNER] [RUNS]`.
// an example: it reports on stdout
#![allow(clippy::print_stdout)]

use boustro::PlanOptions;
use boustro::metrics::{Report, validate};
use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let side: u32 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(2000);
    let planner = args.get(2).map_or("paper", String::as_str);
    let runs: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(1);
    let grid = boustro::generate::random(side, side, 0.2, 1);
    let start = boustro::generate::start_in_largest_component(&grid).expect("a free cell");
    let mut best = [Duration::MAX; 4];
    let mut plan = None;
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        let p = boustro::plan(&grid, start, planner, &PlanOptions::default()).expect("a plan");
        let total = t.elapsed();
        let tm = p.timings;
        for (b, d) in best
            .iter_mut()
            .zip([total, tm.decompose, tm.sequence, tm.transitions])
        {
            *b = (*b).min(d);
        }
        plan = Some(p);
    }
    let Some(plan) = plan else { return };
    let t = Instant::now();
    let report = Report::new(&grid, &plan.path);
    let reported = t.elapsed();
    let t = Instant::now();
    let v = validate(&grid, &plan.path, plan.length());
    let validated = t.elapsed();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!(
        "{side}x{side} {planner}: {} free, {} segments; plan {:.1} ms (decompose {:.1}, sequence {:.1}, transitions {:.1}; least of {runs}); report {:.1} ms; validate {:.1} ms ({}); length {:.1}, {} A* transitions",
        grid.free_count(),
        plan.segments.len(),
        ms(best[0]),
        ms(best[1]),
        ms(best[2]),
        ms(best[3]),
        ms(reported),
        ms(validated),
        if v.is_valid() { "valid" } else { "INVALID" },
        report.total_path,
        report.astar_transitions,
    );
}
