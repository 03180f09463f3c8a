//! `cargo xtask study ...`: views for tuning `best`, printed, never written to docs (the
//! tables that are kept come from `compare` and `scaling`).
//!
//! - `turn-curve`: length / LB and turns at turn weights 0 to 4 on H3 and one seed of the
//!   generated families (what `--turn-weight` buys);
//! - `view MAP`: the map with each free cell's visit count (`.` once, `2`-`9` more, `#`
//!   blocked), to see where a walk doubles back;
//! - `candidates MAP`: every candidate walk the engine chooses from (length / LB, turns),
//!   the paper's last, with the one chosen.

use anyhow::{Context, Result, bail};
use boustro::grid::io::{ReadOptions, read_map};
use boustro::metrics::Report;
use boustro::tour::{Coverage, Reference, TourOptions, candidates, choose, score};
use boustro::{Cell, Grid, PlanOptions, generate};
use std::path::Path;

/// A map by name: `h1`-`h3`, `rooms`, `random10|20|30`, `boxes`, `maze3`, `tree` (seed
/// 1, about 50 x 50), or a `.map` file.
fn map(name: &str, root: &Path) -> Result<Grid> {
    Ok(match name {
        "h1" | "h2" | "h3" => read_map(
            &root.join(format!("maps/{name}.map")),
            ReadOptions::default(),
        )?,
        "rooms" => generate::rooms(49, 49, 5, 1),
        "random10" => generate::random(50, 50, 0.1, 1),
        "random20" => generate::random(50, 50, 0.2, 1),
        "random30" => generate::random(50, 50, 0.3, 1),
        "boxes" => generate::boxes(50, 50, 14, 7, 1),
        "maze3" => generate::maze(49, 49, 3, 1),
        "tree" => generate::maze(49, 49, 1, 1),
        f if f.ends_with(".map") => read_map(Path::new(f), ReadOptions::default())?,
        _ => bail!(
            "unknown map {name:?} (expected h1, h2, h3, rooms, random10, random20, random30, boxes, maze3, tree or a .map file)"
        ),
    })
}

fn start(grid: &Grid) -> Result<Cell> {
    generate::start_in_largest_component(grid).context("the map has no free cell")
}

/// `length / LB` and turns of `best` at several turn weights, as a Markdown table.
pub fn turn_curve(root: &Path) -> Result<String> {
    let mut out = String::from(
        "| map | W = 0 | W = 0.25 | W = 0.5 | W = 1 | W = 2 | W = 4 |\n|---|---|---|---|---|---|---|\n",
    );
    for name in [
        "h3", "random10", "random20", "random30", "rooms", "boxes", "maze3",
    ] {
        let grid = map(name, root)?;
        let s = start(&grid)?;
        let mut row = format!("| {name} |");
        for w in [0.0, 0.25, 0.5, 1.0, 2.0, 4.0] {
            let opts = PlanOptions {
                turn_weight: w,
                ..PlanOptions::default()
            };
            let p = boustro::plan_default(&grid, s, &opts)?;
            let r = Report::new(&grid, &p.path);
            row.push_str(&format!(
                " {:.3} / {} |",
                r.length_over_lower_bound, r.turns
            ));
        }
        out.push_str(&row);
        out.push('\n');
    }
    Ok(out)
}

/// The map with the visit count of every free cell of `best`'s walk.
pub fn view(name: &str, root: &Path) -> Result<String> {
    let grid = map(name, root)?;
    let s = start(&grid)?;
    let p = boustro::plan_default(&grid, s, &PlanOptions::default())?;
    let mut count = vec![0u32; grid.len()];
    for &c in &p.path.cells {
        count[grid.index(c)] += 1;
    }
    let mut out = String::new();
    for row in 0..grid.rows() {
        for col in 0..grid.cols() {
            let i = grid.index(Cell::new(row, col));
            out.push(if !grid.is_free_index(i) {
                '#'
            } else if count[i] == 1 {
                '.'
            } else {
                char::from_digit(count[i].min(9), 10).unwrap_or('9')
            });
        }
        out.push('\n');
    }
    let r = Report::new(&grid, &p.path);
    out.push_str(&format!(
        "len/LB {:.4} turns {} start {s}\n",
        r.length_over_lower_bound, r.turns
    ));
    Ok(out)
}

/// Every candidate walk of the engine on a map (and the paper's, last), with the chosen
/// one marked, as `best` chooses at the default options.
pub fn candidate_walks(name: &str, root: &Path) -> Result<String> {
    let grid = map(name, root)?;
    let s = start(&grid)?;
    let opts = PlanOptions::default();
    let paper = boustro::plan(&grid, s, "paper", &opts)?.path.cells;
    let (length, turns) = score(&paper);
    let reference = Reference {
        length,
        turns,
        walk: &[],
    };
    let reach = boustro::grid::components::reachable(&grid, s);
    let lb = reach
        .iter()
        .filter(|&&r| r)
        .count()
        .saturating_sub(1)
        .max(1) as f64;
    let tour = TourOptions {
        connectivity: opts.connectivity,
        return_home: opts.return_home,
        effort: opts.effort,
        turn_weight: opts.turn_weight,
        end: None,
        deadline: None,
    };
    let mut walks = candidates(&grid, &Coverage::all(&reach), s, &tour, Some(reference));
    walks.push(paper);
    let chosen = score(&choose(walks.clone(), Some(reference), opts.turn_weight));
    let mut out = String::new();
    for (k, w) in walks.iter().enumerate() {
        let (len, turns) = score(w);
        let last = if k + 1 == walks.len() { " (paper)" } else { "" };
        let mark = if (len, turns) == chosen {
            "  <- chosen"
        } else {
            ""
        };
        out.push_str(&format!(
            "candidate {k}: len/LB {:.4} turns {turns}{last}{mark}\n",
            len / lb
        ));
    }
    Ok(out)
}
