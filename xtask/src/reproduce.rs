//! `cargo xtask reproduce-paper`: the paper's experiments on the bundled maps H1-H3.
//!
//! Every planner of [`boustro::planners()`] plans every map in a rayon pool (two threads
//! by default); results are collected in input order, so the output does not depend on
//! the thread count. The tables show, side by side, the paper's printed value, the value
//! recomputed from the paper's own Tables 1-2 with its own Eq. 9-12, and ours.

use anyhow::{Context, Result};
use boustro::grid::io::{ReadOptions, read_map};
use boustro::metrics::{Report, Validation, validate};
use boustro::output::{SvgOptions, plan_svg};
use boustro::{Cell, Grid, Plan, PlanOptions};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

/// Which corner the paper starts from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Lower left (H1, H2: "the robot started from the lower left corner").
    LowerLeft,
    /// Top left (H3: Figure 3 "beginning at the green circular node in the top-left corner").
    TopLeft,
}

/// One map's row of the paper's Tables 1-3, as printed.
#[derive(Clone, Copy, Debug)]
pub struct PaperRow {
    /// H1, H2, H3.
    pub name: &'static str,
    /// Size (square).
    pub side: u32,
    /// Table 1: free grids.
    pub free: u32,
    /// Table 1: obstacle grids.
    pub obstacles: u32,
    /// Table 2: number of cells.
    pub cells: u32,
    /// Table 2: total path (units).
    pub total_path: f64,
    /// Table 2: number of A* transitions.
    pub astar: u32,
    /// Table 3: coverage density (%).
    pub density: f64,
    /// Table 3: A* transition rate (%).
    pub rate: f64,
    /// Table 3: average cell length.
    pub avg_cell: f64,
    /// Table 3: path efficiency.
    pub efficiency: f64,
    /// Where the paper starts.
    pub corner: Corner,
}

/// The paper's Tables 1-3.
pub const PAPER: [PaperRow; 3] = [
    PaperRow {
        name: "H1",
        side: 5,
        free: 21,
        obstacles: 4,
        cells: 7,
        total_path: 38.5,
        astar: 4,
        density: 100.00,
        rate: 33.33,
        avg_cell: 4.67,
        efficiency: 1.000,
        corner: Corner::LowerLeft,
    },
    PaperRow {
        name: "H2",
        side: 15,
        free: 189,
        obstacles: 36,
        cells: 27,
        total_path: 420.5,
        astar: 22,
        density: 96.97,
        rate: 28.57,
        avg_cell: 6.36,
        efficiency: 0.970,
        corner: Corner::LowerLeft,
    },
    PaperRow {
        name: "H3",
        side: 50,
        free: 2227,
        obstacles: 273,
        cells: 77,
        total_path: 4900.5,
        astar: 55,
        density: 91.74,
        rate: 25.00,
        avg_cell: 6.97,
        efficiency: 0.917,
        corner: Corner::TopLeft,
    },
];

/// The paper's qualitative Table 4, as printed: method, coverage, path, time, collisions.
pub const PAPER_TABLE4: [(&str, &str, &str, &str, &str); 5] = [
    (
        "Boustrophedon [1,5]",
        "95–98",
        "Medium (high redundancy)",
        "Low",
        "None (static environment)",
    ),
    (
        "Zigzag / Spiral [7]",
        "92–96",
        "Medium-High",
        "Low",
        "1–2 (high-density obstacles)",
    ),
    (
        "TSP-based CPP [8,10]",
        "97–99",
        "Low-Medium",
        "Medium-High",
        "None (low obstacles)",
    ),
    (
        "A*-assisted transition [12,13]",
        "98–100",
        "Low",
        "Medium",
        "None (high obstacles)",
    ),
    (
        "Proposed Method (Ours)",
        "99–100",
        "Low",
        "Medium-Low",
        "None (high obstacles)",
    ),
];

/// One planner's result on one map.
#[derive(Debug)]
pub struct PlannerResult {
    /// The planner's name.
    pub planner: String,
    /// Its plan.
    pub plan: Plan,
    /// Metrics.
    pub report: Report,
    /// The validator's verdict.
    pub validation: Validation,
    /// Median planning time.
    pub time: Duration,
}

/// Everything measured on one map.
#[derive(Debug)]
pub struct MapResult {
    /// The paper's row for it.
    pub paper: PaperRow,
    /// The grid.
    pub grid: Grid,
    /// The start used.
    pub start: Cell,
    /// One result per planner, in [`boustro::planners()`] order.
    pub results: Vec<PlannerResult>,
}

impl MapResult {
    /// The result of the named planner.
    pub fn of(&self, planner: &str) -> Option<&PlannerResult> {
        self.results.iter().find(|r| r.planner == planner)
    }
}

/// The regenerated reproduction.
#[derive(Debug)]
pub struct Reproduction {
    /// The per-map results.
    pub maps: Vec<MapResult>,
    /// Tables 1-4 as Markdown (what the command prints).
    pub tables: String,
    /// The whole of `docs/reproduction.md`.
    pub document: String,
    /// `(file name, SVG)` for Figures 1-3.
    pub figures: Vec<(String, String)>,
}

/// The free cell nearest a corner (Euclidean; ties to the row nearer that corner, then
/// the column nearer the left edge).
pub fn corner_start(grid: &Grid, corner: Corner) -> Option<Cell> {
    match corner {
        Corner::LowerLeft => boustro::default_start(grid),
        Corner::TopLeft => grid
            .free_cells()
            .min_by_key(|&c| (c.dist2(Cell::new(0, 0)), c.row, c.col)),
    }
}

/// Plan H1-H3 from `root/maps` with every planner and build the tables and figures, in
/// the pool of [`crate::pool`].
pub fn run(root: &Path) -> Result<Reproduction> {
    run_in(root, &crate::pool()?)
}

/// [`run`] in a given rayon pool.
pub fn run_in(root: &Path, pool: &rayon::ThreadPool) -> Result<Reproduction> {
    let mut maps = Vec::new();
    for paper in PAPER {
        let path = root
            .join("maps")
            .join(format!("{}.map", paper.name.to_lowercase()));
        let grid = read_map(&path, ReadOptions::default())?;
        let start = corner_start(&grid, paper.corner)
            .with_context(|| format!("{}: no free cell", path.display()))?;
        maps.push((paper, grid, start));
    }
    let jobs: Vec<(usize, &'static dyn boustro::Planner)> = (0..maps.len())
        .flat_map(|m| boustro::planners().iter().map(move |&p| (m, p)))
        .collect();
    let opts = PlanOptions::default();
    let results: Vec<Result<PlannerResult>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(m, planner)| {
                let (paper, grid, start) = &maps[m];
                let (plan, time) = crate::timed(Duration::from_millis(15), || {
                    planner.plan(grid, *start, &opts)
                });
                let plan = plan.with_context(|| format!("{} {}", paper.name, planner.name()))?;
                let report = Report::new(grid, &plan.path);
                let validation = validate(grid, &plan.path, plan.length());
                Ok(PlannerResult {
                    planner: planner.name().to_string(),
                    plan,
                    report,
                    validation,
                    time,
                })
            })
            .collect()
    });
    let mut results = results.into_iter();
    let maps: Vec<MapResult> = maps
        .into_iter()
        .map(|(paper, grid, start)| {
            let results = results
                .by_ref()
                .take(boustro::planners().len())
                .collect::<Result<Vec<_>>>()?;
            Ok(MapResult {
                paper,
                grid,
                start,
                results,
            })
        })
        .collect::<Result<_>>()?;
    let tables = tables(&maps);
    let figures = maps
        .iter()
        .enumerate()
        .filter_map(|(k, m)| {
            let r = m.of("paper")?;
            let title = format!(
                "Figure {}. {} ({}x{}), paper planner, start {}",
                k + 1,
                m.paper.name,
                m.grid.rows(),
                m.grid.cols(),
                m.start
            );
            let svg = plan_svg(
                &m.grid,
                &r.plan,
                &SvgOptions {
                    title: Some(title),
                    ..SvgOptions::default()
                },
            );
            Some((format!("{}.svg", m.paper.name.to_lowercase()), svg))
        })
        .collect();
    let document = document(&maps, &tables);
    Ok(Reproduction {
        maps,
        tables,
        document,
        figures,
    })
}

fn paper_recomputed(p: &PaperRow) -> (f64, f64, f64) {
    let density = p.free as f64 / p.total_path * 100.0;
    let rate = p.astar as f64 / (p.cells as f64 - 1.0) * 100.0;
    let efficiency = p.free as f64 / p.total_path;
    (density, rate, efficiency)
}

/// Tables 1-4 as Markdown.
pub fn tables(maps: &[MapResult]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "### Table 1. Map properties\n");
    let _ = writeln!(
        s,
        "| Map | Size (paper) | Size (ours) | Free grids (paper) | Free grids (ours) | Obstacle grids (paper) | Obstacle grids (ours) | Start (ours) | Reachable free (ours) |"
    );
    let _ = writeln!(s, "|---|---|---|---:|---:|---:|---:|---|---:|");
    for m in maps {
        let p = &m.paper;
        let reach = m.of("paper").map_or(0, |r| r.report.reachable_cells);
        let _ = writeln!(
            s,
            "| {} | {}x{} | {}x{} | {} | {} | {} | {} | {} | {} |",
            p.name,
            p.side,
            p.side,
            m.grid.rows(),
            m.grid.cols(),
            p.free,
            m.grid.free_count(),
            p.obstacles,
            m.grid.obstacle_count(),
            m.start,
            reach
        );
    }
    let _ = writeln!(
        s,
        "\n### Table 2. Coverage performance summary (paper planner)\n"
    );
    let _ = writeln!(
        s,
        "| Map | Cells (paper) | Cells (ours) | Cells swept (ours) | Total path (paper) | Total path (ours) | A* transitions (paper) | A* transitions (ours) | Direct (ours) | Adjacent (ours) |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for m in maps {
        let p = &m.paper;
        if let Some(r) = m.of("paper") {
            let t = r.report.transitions;
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.1} | {:.2} | {} | {} | {} | {} |",
                p.name,
                p.cells,
                r.plan.segments.len(),
                r.report.cells,
                p.total_path,
                r.report.total_path,
                p.astar,
                t.astar,
                t.direct,
                t.adjacent
            );
        }
    }
    let _ = writeln!(s, "\n### Table 3. Metric values (paper planner)\n");
    let _ = writeln!(
        s,
        "Each metric: the paper's printed value / the paper's value recomputed from its own Tables 1-2 with its own Eq. 9-12 / ours.\n"
    );
    let _ = writeln!(
        s,
        "| Map | Coverage density % (Eq. 9): printed / recomputed / ours | A* transition rate % (Eq. 10): printed / recomputed / ours | Average cell length (Eq. 11): printed / recomputed / ours | Path efficiency (Eq. 12): printed / recomputed / ours |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for m in maps {
        let p = &m.paper;
        if let Some(r) = m.of("paper") {
            let (d, rate, e) = paper_recomputed(p);
            let o = &r.report;
            let _ = writeln!(
                s,
                "| {} | {:.2} / {:.2} / {:.2} | {:.2} / {:.2} / {:.2} | {:.2} / n/a / {:.2} | {:.3} / {:.3} / {:.3} |",
                p.name,
                p.density,
                d,
                o.coverage_density_pct,
                p.rate,
                rate,
                o.astar_transition_rate_pct,
                p.avg_cell,
                o.average_cell_length,
                p.efficiency,
                e,
                o.path_efficiency
            );
        }
    }
    let _ = writeln!(s, "\nHonest metrics beside them (ours, paper planner):\n");
    let _ = writeln!(
        s,
        "| Map | Coverage of reachable free cells % | Lower bound (reachable - 1) | Length / lower bound | Revisits | Turns | Validator |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---|");
    for m in maps {
        if let Some(r) = m.of("paper") {
            let o = &r.report;
            let _ = writeln!(
                s,
                "| {} | {:.2} | {} | {:.3} | {} | {} | {} |",
                m.paper.name,
                o.coverage_pct,
                o.lower_bound,
                o.length_over_lower_bound,
                o.revisits,
                o.turns,
                if r.validation.is_valid() {
                    "valid"
                } else {
                    "INVALID"
                }
            );
        }
    }
    let _ = writeln!(
        s,
        "\n### Table 4. Method families, measured (the paper's Table 4 is qualitative; see below)\n"
    );
    let _ = writeln!(
        s,
        "| Method | Map | Coverage % | Total path | Length / LB | Turns | Time (median) | Collisions |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|");
    for (k, p) in boustro::planners().iter().enumerate() {
        for m in maps {
            let r = &m.results[k];
            let o = &r.report;
            let _ = writeln!(
                s,
                "| {} | {} | {:.2} | {:.2} | {:.3} | {} | {} | {} |",
                p.name(),
                m.paper.name,
                o.coverage_pct,
                o.total_path,
                o.length_over_lower_bound,
                o.turns,
                crate::fmt_time(r.time),
                o.collisions
            );
        }
    }
    let _ = writeln!(s, "\nThe paper's Table 4, as printed:\n");
    let _ = writeln!(
        s,
        "| Method | Coverage rate (%) | Total path length | Computation time | Collision count |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for (a, b, c, d, e) in PAPER_TABLE4 {
        let _ = writeln!(s, "| {a} | {b} | {c} | {d} | {e} |");
    }
    s
}

fn document(maps: &[MapResult], tables: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Reproducing the paper's experiments\n");
    let _ = writeln!(
        s,
        "Generated by `cargo xtask reproduce-paper`; do not edit by hand (a test fails when this file is out of date, timings excepted).\n"
    );
    let _ = writeln!(
        s,
        "The paper publishes only the counts of its maps H1-H3, not the maps; ours are designed to match those counts exactly (see [maps.md](maps.md)), so cell-for-cell comparisons of path length are not possible. H1 and H2 start at the free cell nearest the lower-left corner, H3 at the one nearest the top-left corner, as the paper states. Connectivity is 8 (no corner cutting), the heuristic Euclidean.\n"
    );
    s.push_str(tables);
    let _ = writeln!(s, "\n## Where the paper contradicts itself\n");
    for m in maps {
        let p = &m.paper;
        let (d, rate, e) = paper_recomputed(p);
        let _ = writeln!(
            s,
            "- **{}**: Eq. 9 on Tables 1-2 gives {} / {} = {:.2} %, not the printed {:.2} %; Eq. 12 gives {:.3}, not {:.3}; Eq. 10 gives {} / ({} - 1) = {:.2} %, not {:.2} %.",
            p.name,
            p.free,
            p.total_path,
            d,
            p.density,
            e,
            p.efficiency,
            p.astar,
            p.cells,
            rate,
            p.rate
        );
    }
    let _ = writeln!(
        s,
        "- The printed A* rates match other transition counts than Table 2's: 33.33 % is 2 of 6 transitions for H1 (Table 2 says 4), and 25.00 % of H3's 76 transitions is 19 (Table 2 says 55)."
    );
    let _ = writeln!(
        s,
        "- Eq. 9 (coverage density) and Eq. 12 (path efficiency) are the same ratio, free grids / total path, once in percent; neither measures coverage. A value of 100 % means the path is exactly as long as the number of free grids, yet a walk through N cells is only N - 1 long, and H1's printed total path of 38.5 for 21 free grids is not 21."
    );
    let _ = writeln!(
        s,
        "- Eq. 11 (average cell length) cannot be recomputed from the tables (the intra-cell distance is not published). Sweeping each row segment once costs (free grids - cells) units inside cells: for H1 that is 21 - 7 = 14, an average of 2.00, while the paper prints 4.67."
    );
    let _ = writeln!(
        s,
        "- Figure 3's caption numbers H3's regions 1 to 74, Table 2 says 77 cells. Section 3.1 says the robot starts in the lower-left corner on every map, Figure 3 starts H3 in the top-left corner. Figure 1 marks the start with a blue square and the goal with a green circle, Figures 2-3 the other way round."
    );
    let _ = writeln!(
        s,
        "- Table 4 gives ranges and words (\"Low\", \"Medium\") instead of measurements; we measure the same method families above."
    );
    let _ = writeln!(s, "\n## Why our numbers differ\n");
    if let (Some(h1), Some(h3)) = (
        maps.first().and_then(|m| m.of("paper")),
        maps.get(2).and_then(|m| m.of("paper")),
    ) {
        let ours: Vec<String> = maps
            .iter()
            .filter_map(|m| m.of("paper"))
            .map(|r| format!("{:.2}", r.report.total_path))
            .collect();
        let theirs: Vec<String> = maps
            .iter()
            .map(|m| format!("{:.1}", m.paper.total_path))
            .collect();
        let _ = writeln!(
            s,
            "- **Total path** ({} for H1-H3, against the paper's {}): the maps differ (the paper's are unknown), and our walk counts every step exactly, 1 or sqrt(2). The paper's H1 path of {:.1} for 21 free grids would revisit about 17 cells; ours needs {:.2}.",
            ours.join(", "),
            theirs.join(", "),
            PAPER[0].total_path,
            h1.report.total_path
        );
        let _ = writeln!(
            s,
            "- **A* transitions** are fewer: a transition to an adjacent cell is one step and a free straight line is walked directly; A* is used only where both fail (Section 2.4 of the paper). Our H3 has {} A*, {} direct and {} adjacent transitions.",
            h3.report.transitions.astar,
            h3.report.transitions.direct,
            h3.report.transitions.adjacent
        );
        let _ = writeln!(
            s,
            "- **Cells swept** can be fewer than cells: H3 has isolated pockets, and segments the start cannot reach are listed as unreachable, not covered ({} of {} swept). Eq. 10 and Eq. 11 use the cells swept.",
            h3.report.cells,
            h3.plan.segments.len()
        );
    }
    let _ = writeln!(
        s,
        "- **Coverage density / path efficiency** follow Eq. 9 and 12 exactly; with every reachable cell covered they are the free grids over the walked length, so below 100 % whenever any cell is revisited."
    );
    let _ = writeln!(
        s,
        "- **Table 4**: the baselines that use straight-line transitions (boustrophedon, zigzag, TSP) cover every cell but cross obstacles; each transition that enters an obstacle or cuts a corner is one collision. A*-assisted and the paper planner never collide."
    );
    let _ = writeln!(s, "\n## Figures\n");
    for (k, m) in maps.iter().enumerate() {
        let _ = writeln!(
            s,
            "Figure {}: {} ({}x{}).\n\n![Figure {}](figures/{}.svg)\n",
            k + 1,
            m.paper.name,
            m.grid.rows(),
            m.grid.cols(),
            k + 1,
            m.paper.name.to_lowercase()
        );
    }
    s
}

impl Reproduction {
    fn files(&self, root: &Path) -> Vec<(std::path::PathBuf, String)> {
        let mut files = vec![(root.join("docs/reproduction.md"), self.document.clone())];
        for (name, svg) in &self.figures {
            files.push((root.join("docs/figures").join(name), svg.clone()));
        }
        files
    }

    /// Write `docs/reproduction.md` and the figures.
    pub fn write(&self, root: &Path) -> Result<()> {
        std::fs::create_dir_all(root.join("docs/figures"))?;
        for (path, text) in self.files(root) {
            std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        }
        Ok(())
    }

    /// The files whose committed contents differ from these (timings excepted).
    pub fn stale_files(&self, root: &Path) -> Result<Vec<String>> {
        let mut stale = Vec::new();
        for (path, text) in self.files(root) {
            let old = std::fs::read_to_string(&path).unwrap_or_default();
            if crate::mask_timings(&old) != crate::mask_timings(&text) {
                stale.push(
                    path.strip_prefix(root)
                        .unwrap_or(&path)
                        .display()
                        .to_string(),
                );
            }
        }
        Ok(stale)
    }
}
