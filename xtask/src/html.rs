//! `cargo xtask html`: the size of the interactive HTML page (`--html`, `boustro view`)
//! on large maps, and the screenshots of it in `docs/figures/`.
//!
//! Sizes are counted in bytes, never timed, so they are the same on every machine: random
//! maps with 20 % obstacles (`boustro::generate::random`, seed 1, as in
//! docs/performance.md) planned from the largest component by `paper` and `best` (default
//! effort), and the shared `maze512-32-9` when present; team pages (`--robots K`) of
//! the 512x512 random map with 4 and 16 robots. The screenshots are taken with
//! headless Chromium (`chromium` on the PATH) from pages the release binary writes.

use anyhow::{Context, Result, bail};
use boustro::output::{HtmlOptions, plan_html, team_html};
use boustro::team::{TeamOptions, plan_team, spread_starts};
use boustro::{PlanOptions, generate};
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

/// The Markdown table of page sizes; the pages are also written to `keep`, if given.
pub fn sizes(root: &Path, keep: Option<&Path>) -> Result<String> {
    let mut maps: Vec<(String, boustro::Grid)> = vec![
        (
            "random 512x512, 20 %".into(),
            generate::random(512, 512, 0.2, 1),
        ),
        (
            "random 2000x2000, 20 %".into(),
            generate::random(2000, 2000, 0.2, 1),
        ),
    ];
    let maze = boustro::grid::io::shared_maps_dir(root).join("movingai/maze512-32-9.map");
    if maze.is_file() {
        let g = boustro::robot::load(&maze, &Default::default())
            .with_context(|| maze.display().to_string())?
            .grid;
        maps.push(("maze512-32-9".into(), g));
    }
    let mut out = String::from(
        "| map | planner | free cells | steps | turns | page | bytes a step |\n|---|---|---:|---:|---:|---:|---:|\n",
    );
    for (name, grid) in &maps {
        let Some(start) = generate::start_in_largest_component(grid) else {
            bail!("{name}: no free cell");
        };
        for planner in ["paper", "best"] {
            let plan = boustro::plan(grid, start, planner, &PlanOptions::default())?;
            let page = plan_html(grid, &plan, &HtmlOptions::default());
            let (turns, _) = boustro::metrics::turns(&plan.path.cells);
            let steps = plan.path.cells.len().saturating_sub(1);
            let _ = writeln!(
                out,
                "| {name} | {planner} | {} | {steps} | {turns} | {} | {:.2} |",
                grid.free_count(),
                size(page.len()),
                page.len() as f64 / steps.max(1) as f64
            );
            eprintln!("{name}, {planner}: {} bytes", page.len());
            if let Some(dir) = keep {
                let file: String = format!("{name}-{planner}.html")
                    .chars()
                    .filter(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '.'))
                    .collect();
                std::fs::write(dir.join(file), &page)?;
            }
        }
    }
    out.push('\n');
    out.push_str(&team_sizes(keep)?);
    Ok(out)
}

/// The Markdown table of team page sizes: the 512x512 random map (20 %, seed 1) with 4
/// and 16 robots from spread starts, default options; the pages also written to `keep`.
pub fn team_sizes(keep: Option<&Path>) -> Result<String> {
    let grid = generate::random(512, 512, 0.2, 1);
    let mut out = String::from(
        "| map | robots | free cells | makespan (steps) | steps of all robots | page | bytes a step |\n|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for k in [4, 16] {
        let opts = TeamOptions::default();
        let starts = spread_starts(&grid, k, opts.plan.connectivity)?;
        let team = plan_team(&grid, &starts, &opts)?;
        let page = team_html(&grid, &team, &HtmlOptions::default());
        let steps: Vec<usize> = team
            .robots
            .iter()
            .map(|p| p.path.cells.len().saturating_sub(1))
            .collect();
        let all: usize = steps.iter().sum();
        let _ = writeln!(
            out,
            "| random 512x512, 20 % | {k} | {} | {} | {all} | {} | {:.2} |",
            grid.free_count(),
            steps.iter().max().unwrap_or(&0),
            size(page.len()),
            page.len() as f64 / all.max(1) as f64
        );
        eprintln!("random 512x512, {k} robots: {} bytes", page.len());
        if let Some(dir) = keep {
            std::fs::write(dir.join(format!("random-512x512-team-{k}.html")), &page)?;
        }
    }
    Ok(out)
}

fn size(bytes: usize) -> String {
    if bytes >= 1 << 20 {
        format!("{:.2} MiB", bytes as f64 / f64::from(1 << 20))
    } else {
        format!("{:.0} KiB", bytes as f64 / 1024.0)
    }
}

/// Write `docs/figures/html-h3.png` (and `html-turtlebot3.png` with the shared maps):
/// pages written by the release binary, shot by headless Chromium at half the walk.
pub fn screenshots(root: &Path) -> Result<()> {
    if Command::new("chromium").arg("--version").output().is_err() {
        bail!("chromium is not installed (apt-get install chromium): it takes the screenshots");
    }
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "-p", "boustro-cli"])
        .status()?;
    if !status.success() {
        bail!("cargo build failed ({status})");
    }
    let exe = root.join("target/release/boustro");
    let tmp = std::env::temp_dir().join(format!("boustro-xtask-html-{}", std::process::id()));
    std::fs::create_dir_all(&tmp)?;
    let mut shots: Vec<(Vec<String>, &str, &str)> = vec![(
        vec![
            "plan".into(),
            "maps/h3.map".into(),
            "--planner".into(),
            "paper".into(),
        ],
        "html-h3.png",
        "at=0.5&hover=21,9",
    )];
    let tb3 = boustro::grid::io::shared_maps_dir(root).join("ros/turtlebot3/map.yaml");
    if tb3.is_file() {
        shots.push((
            [
                "plan",
                &tb3.strip_prefix(root).unwrap_or(&tb3).display().to_string(),
                "--tool-size",
                "0.2",
                "--region",
                "docs/examples/turtlebot3-west.geojson",
                "--keepout",
                "docs/examples/turtlebot3-keepout.geojson",
                "--start-pose",
                "1.5,1.5",
                "--end-pose",
                "1.5,-1.5",
            ]
            .map(String::from)
            .to_vec(),
            "html-turtlebot3.png",
            "at=0.6&hover=49,47&zoom=22",
        ));
    } else {
        eprintln!(
            "no shared maps at {}: docs/figures/html-turtlebot3.png not made",
            tb3.display()
        );
    }
    for (args, png, fragment) in shots {
        let page = tmp.join(png.replace(".png", ".html"));
        let o = Command::new(&exe)
            .current_dir(root)
            .args(&args)
            .arg("--html")
            .arg(&page)
            .output()?;
        if !o.status.success() {
            bail!(
                "boustro {}: {}",
                args.join(" "),
                String::from_utf8_lossy(&o.stderr)
            );
        }
        let out = root.join("docs/figures").join(png);
        let o = Command::new("chromium")
            .args([
                "--headless=new",
                "--no-sandbox",
                "--disable-gpu",
                "--hide-scrollbars",
                "--force-color-profile=srgb",
                "--window-size=1200,820",
                "--virtual-time-budget=3000",
            ])
            .arg(format!("--screenshot={}", out.display()))
            .arg(format!("file://{}#{fragment}", page.display()))
            .output()?;
        if !o.status.success() || !out.is_file() {
            bail!("chromium: {}", String::from_utf8_lossy(&o.stderr));
        }
        eprintln!("wrote {}", out.display());
    }
    let _ = std::fs::remove_dir_all(&tmp);
    Ok(())
}
