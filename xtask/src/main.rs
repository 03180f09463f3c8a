//! `cargo xtask <command>`: project automation (see `cargo xtask --help`).
// the binary: stdout is its output
#![allow(clippy::print_stdout)]

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;
use std::time::Duration;

mod batch_load;
mod html;
mod lkh;
mod resume_study;
mod scaling;
mod study;
mod teams;

/// Project automation for Boustro.
#[derive(Parser, Debug)]
#[command(name = "cargo xtask")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan H1-H3 with every planner; print Tables 1-4 and write docs/reproduction.md and
    /// docs/figures/h1.svg, h2.svg, h3.svg (Figures 1-3).
    ReproducePaper {
        /// Only check that the committed files are up to date (timings excepted).
        #[arg(long)]
        check: bool,
    },
    /// Compare paper and best with the coverage planners of rust_robotics_planning on
    /// H1-H3, the shared maps and a generated family; write docs/planners.md.
    Compare,
    /// Measure planning time and peak memory from 50x50 to 2000x2000 random maps and the
    /// shared maze512-32-9, for the paper and best planners, and both 4-connected on the
    /// shared indoor maps; set best against paper with issue #13's targets; write
    /// docs/performance.md.
    /// Takes minutes; timings depend on the machine, so CI does not run it.
    Scaling {
        /// Runs per map and planner (the median is reported).
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Stop a run after this many seconds and skip the planner on larger maps.
        #[arg(long, default_value_t = 120.0)]
        cap: f64,
        /// Do not repeat a first run that takes longer than this many seconds.
        #[arg(long, default_value_t = 5.0)]
        slow: f64,
    },
    /// Run `boustro batch` over 10 000 small maps, three 1000x1000 ones and 20 bad files;
    /// check every plan and error line; write docs/batch-load.md. Takes minutes; not in CI.
    BatchLoad,
    /// Resume an interrupted plan (stopped halfway, new obstacles ahead) on random and
    /// rooms maps up to 1000x1000, against a fresh plan and a replay of the old walk;
    /// write docs/resume.md. Takes about a minute; not in CI.
    Resume,
    /// Plan the Held-Karp table's maps where best is furthest from the bound with LKH
    /// (the elkai Python package, installed into target/lkh-venv) and with best; write
    /// docs/lkh-reference.md (how far best is from the shortest walks known). Takes
    /// minutes a map; not in CI.
    LkhReference {
        /// LKH runs per map (the shortest is kept).
        #[arg(long, default_value_t = 1)]
        runs: usize,
    },
    /// Plan teams of 2 to 16 robots on random and indoor maps (and 256x256 with 16 robots
    /// for time); check every team walk; write docs/teams.md and its figures. Takes
    /// minutes; not in CI.
    Teams,
    /// Print the size of the interactive HTML page (`--html`, `boustro view`) of plans on
    /// 512x512 and 2000x2000 random maps and of team plans on 512x512 (bytes, not timed:
    /// about a minute, for the 2000x2000 plans), for docs/html.md; with --screenshots, also write
    /// docs/figures/html-h3.png (and html-turtlebot3.png with the shared maps) with
    /// headless Chromium. Not in CI.
    Html {
        /// Also take the screenshots (needs `chromium`).
        #[arg(long)]
        screenshots: bool,
        /// Only take the screenshots.
        #[arg(long)]
        no_sizes: bool,
        /// Only the team pages' sizes (512x512 with 4 and 16 robots; under a minute).
        #[arg(long)]
        teams_only: bool,
        /// Also write the measured pages into this folder (to try them in a browser).
        #[arg(long, value_name = "DIR")]
        keep: Option<std::path::PathBuf>,
    },
    /// Views for tuning `best`, printed: `turn-curve` (length / LB and turns by turn
    /// weight), `view MAP` (visit counts of the walk), `candidates MAP` (every candidate
    /// walk and the one chosen). MAP: h1-h3, rooms, random10|20|30, boxes, maze3, tree or
    /// a .map file.
    Study {
        /// `turn-curve`, `view` or `candidates`.
        what: String,
        /// The map for `view` and `candidates`.
        map: Option<String>,
    },
    /// One measured plan, for `scaling` (prints one line; run in a child process).
    #[command(hide = true)]
    ScalingRun {
        /// `random:SIDE` or `file:PATH`.
        #[arg(long)]
        case: String,
        /// The planner.
        #[arg(long)]
        planner: String,
    },
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    let root = xtask::repo_root();
    match cli.command {
        Command::ReproducePaper { check } => {
            let t = std::time::Instant::now();
            let repro = xtask::reproduce::run(&root)?;
            print!("{}", repro.tables);
            if check {
                let stale = repro.stale_files(&root)?;
                if !stale.is_empty() {
                    anyhow::bail!(
                        "out of date: {} (run `cargo xtask reproduce-paper`)",
                        stale.join(", ")
                    );
                }
                eprintln!("docs/reproduction.md and docs/figures are up to date");
            } else {
                repro.write(&root)?;
                eprintln!(
                    "wrote docs/reproduction.md and docs/figures/h1.svg, h2.svg, h3.svg in {:.0} ms",
                    t.elapsed().as_secs_f64() * 1e3
                );
            }
        }
        Command::Compare => {
            // the peers are dev-dependencies of boustro-benchmarks: run its example
            let out = root.join("docs/planners.md");
            let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
            let status = std::process::Command::new(cargo)
                .current_dir(&root)
                .args([
                    "run",
                    "--release",
                    "-p",
                    "boustro-benchmarks",
                    "--example",
                    "compare",
                    "--",
                    "--out",
                ])
                .arg(&out)
                .status()?;
            if !status.success() {
                anyhow::bail!("the compare example failed ({status})");
            }
        }
        Command::Scaling { runs, cap, slow } => {
            let shared = boustro::grid::io::shared_maps_dir(&root);
            let settings = scaling::Settings {
                runs,
                cap: Duration::from_secs_f64(cap),
                slow: Duration::from_secs_f64(slow),
                shared_maps: shared.is_dir().then_some(shared),
            };
            let doc = scaling::run(&root, &settings)?;
            print!("{doc}");
            eprintln!("wrote docs/performance.md");
        }
        Command::BatchLoad => {
            let doc = batch_load::run(&root)?;
            std::fs::write(root.join("docs/batch-load.md"), &doc)?;
            print!("{doc}");
            eprintln!("wrote docs/batch-load.md");
        }
        Command::Resume => {
            let doc = resume_study::run()?;
            std::fs::write(root.join("docs/resume.md"), &doc)?;
            print!("{doc}");
            eprintln!("wrote docs/resume.md");
        }
        Command::Html {
            screenshots,
            no_sizes,
            teams_only,
            keep,
        } => {
            if screenshots || no_sizes {
                html::screenshots(&root)?;
            }
            if teams_only {
                print!("{}", html::team_sizes(keep.as_deref())?);
            } else if !no_sizes {
                print!("{}", html::sizes(&root, keep.as_deref())?);
            }
        }
        Command::Study { what, map } => {
            let map = map.as_deref().unwrap_or("rooms");
            let text = match what.as_str() {
                "turn-curve" => study::turn_curve(&root)?,
                "view" => study::view(map, &root)?,
                "candidates" => study::candidate_walks(map, &root)?,
                _ => anyhow::bail!(
                    "unknown study {what:?} (expected turn-curve, view or candidates)"
                ),
            };
            print!("{text}");
        }
        Command::LkhReference { runs } => {
            let doc = lkh::run(&root, runs)?;
            std::fs::write(root.join("docs/lkh-reference.md"), &doc)?;
            print!("{doc}");
            eprintln!("wrote docs/lkh-reference.md");
        }
        Command::Teams => {
            let doc = teams::run(&root)?;
            std::fs::write(root.join("docs/teams.md"), &doc)?;
            print!("{doc}");
            eprintln!("wrote docs/teams.md");
        }
        Command::ScalingRun { case, planner } => {
            println!(
                "{}",
                scaling::run_one(&scaling::Case::parse(&case)?, &planner)?
            );
        }
    }
    Ok(())
}
