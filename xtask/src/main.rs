//! `cargo xtask <command>`: project automation (see `cargo xtask --help`).

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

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
    }
    Ok(())
}
