//! The paper reproduction, snapshot-tested: `cargo test` fails when regeneration would
//! change the tables, when the committed docs are stale, or when the thread count matters.

use xtask::reproduce::{PAPER, run_in};
use xtask::{mask_timings, repo_root};

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}

#[test]
fn tables_snapshot() {
    let repro = run_in(&repo_root(), &pool(2)).unwrap();
    insta::assert_snapshot!("paper_tables", mask_timings(&repro.tables));
}

#[test]
fn maps_match_the_papers_counts() {
    let repro = run_in(&repo_root(), &pool(2)).unwrap();
    for (m, p) in repro.maps.iter().zip(PAPER) {
        assert_eq!(
            (m.grid.rows(), m.grid.cols()),
            (p.side, p.side),
            "{}",
            p.name
        );
        assert_eq!(
            m.grid.free_count() as u32,
            p.free,
            "{} free grids (Table 1)",
            p.name
        );
        assert_eq!(
            m.grid.obstacle_count() as u32,
            p.obstacles,
            "{} obstacle grids (Table 1)",
            p.name
        );
        let paper = m.of("paper").unwrap();
        assert_eq!(
            paper.plan.segments.len() as u32,
            p.cells,
            "{} cells (Table 2)",
            p.name
        );
        for r in &m.results {
            assert_eq!(r.report.coverage_pct, 100.0, "{} {}", p.name, r.planner);
            assert!(r.validation.length_matches());
        }
        assert!(
            paper.validation.is_valid(),
            "{}",
            paper.validation.summary()
        );
    }
}

#[test]
fn output_does_not_depend_on_thread_count() {
    let one = run_in(&repo_root(), &pool(1)).unwrap();
    let two = run_in(&repo_root(), &pool(2)).unwrap();
    assert_eq!(mask_timings(&one.tables), mask_timings(&two.tables));
    assert_eq!(one.figures, two.figures);
    for (a, b) in one.maps.iter().zip(&two.maps) {
        for (x, y) in a.results.iter().zip(&b.results) {
            assert_eq!(x.plan.path, y.plan.path);
        }
    }
}

/// Like rust-analyzer's `ensure_file_contents`: fails when the committed reproduction is
/// stale and (outside CI) rewrites it, so the next run passes.
#[test]
fn committed_reproduction_is_up_to_date() {
    let root = repo_root();
    let repro = run_in(&root, &pool(2)).unwrap();
    let stale = repro.stale_files(&root).unwrap();
    if !stale.is_empty() {
        if std::env::var_os("CI").is_none() {
            repro.write(&root).unwrap();
        }
        panic!(
            "{} out of date: run `cargo xtask reproduce-paper` and commit the result",
            stale.join(", ")
        );
    }
}
