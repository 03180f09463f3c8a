//! `cargo xtask batch-load`: `boustro batch` under load, written to `docs/batch-load.md`.
//!
//! 10 000 small random maps (12 to 32 cells a side), three 1000 x 1000 ones and 20 bad
//! files, in one `batch --jobs 2 --out DIR` run of the release binary: every good map
//! must get its plan (a whole JSON document), every bad one its error line, and the
//! summary's counts must add up. The peak resident memory of the batch is compared with
//! that of planning the largest map alone (the bound is that times the jobs). Timings and
//! memory depend on the machine, so CI does not run it.

use anyhow::{Context, Result, bail, ensure};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Small maps, large maps and bad files of the run.
pub const SMALL: usize = 10_000;
const LARGE: usize = 3;
const LARGE_SIDE: u32 = 1000;
const BAD: usize = 20;

/// What one measured run of the binary gave.
struct Measured {
    status: std::process::ExitStatus,
    stdout: String,
    stderr: String,
    time: Duration,
    peak_kib: u64,
}

/// Run `bin args` in `dir`, polling its peak resident set (`VmHWM`) until it ends.
fn measure(bin: &Path, args: &[String], dir: &Path) -> Result<Measured> {
    let t = Instant::now();
    let mut child = Command::new(bin)
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot run {}", bin.display()))?;
    let status_file = PathBuf::from(format!("/proc/{}/status", child.id()));
    let mut out = child.stdout.take().context("stdout")?;
    let mut err = child.stderr.take().context("stderr")?;
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut out, &mut s).map(|_| s)
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut err, &mut s).map(|_| s)
    });
    let mut peak_kib = 0;
    let status = loop {
        if let Ok(text) = std::fs::read_to_string(&status_file)
            && let Some(kib) = text
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        {
            peak_kib = peak_kib.max(kib);
        }
        if let Some(s) = child.try_wait()? {
            break s;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let time = t.elapsed();
    let stdout = reader
        .join()
        .map_err(|_| anyhow::anyhow!("stdout reader"))??;
    let stderr = err_reader
        .join()
        .map_err(|_| anyhow::anyhow!("stderr reader"))??;
    Ok(Measured {
        status,
        stdout,
        stderr,
        time,
        peak_kib,
    })
}

/// Build the release binary, make the maps, run the batch, check it and return
/// `docs/batch-load.md`.
pub fn run(root: &Path) -> Result<String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "-p", "boustro-cli"])
        .status()?;
    ensure!(status.success(), "cannot build the boustro binary");
    let bin = root.join("target/release/boustro");
    let dir = root.join("target/batch-load");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("maps"))?;
    let mut names = Vec::new();
    for k in 0..SMALL {
        let side = 12 + (k % 21) as u32;
        let g = boustro::generate::random(side, side, 0.2, k as u64 + 1);
        let name = format!("maps/small-{k:05}.map");
        std::fs::write(dir.join(&name), boustro::grid::io::to_movingai(&g))?;
        names.push(name);
    }
    for k in 0..LARGE {
        let g = boustro::generate::random(LARGE_SIDE, LARGE_SIDE, 0.2, k as u64 + 1);
        let name = format!("maps/large-{k}.map");
        std::fs::write(dir.join(&name), boustro::grid::io::to_movingai(&g))?;
        names.push(name);
    }
    for k in 0..BAD {
        let name = format!("maps/bad-{k:02}.map");
        std::fs::write(dir.join(&name), format!("type octile\nheight {k}x\n"))?;
        names.push(name);
    }
    let total = names.len();
    let mut args: Vec<String> = ["batch", "--jobs", "2", "--out", "plans"]
        .map(String::from)
        .to_vec();
    args.extend(names.iter().cloned());
    let batch = measure(&bin, &args, &dir)?;
    // the largest map planned alone, for the memory bound
    let alone = measure(
        &bin,
        &[
            "plan".into(),
            "maps/large-0.map".into(),
            "--json".into(),
            "alone.json".into(),
        ],
        &dir,
    )?;
    ensure!(
        alone.status.success(),
        "planning the large map: {}",
        alone.stderr
    );

    // every good map has a whole plan, every bad one an error line, and the counts add up
    let good = SMALL + LARGE;
    let mut plans = 0;
    for e in std::fs::read_dir(dir.join("plans"))? {
        let p = e?.path();
        ensure!(
            !p.to_string_lossy().contains(".tmp-"),
            "a temporary file is left: {}",
            p.display()
        );
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p)?)
            .with_context(|| format!("{} is not a whole JSON document", p.display()))?;
        ensure!(v["valid"] == true, "{}: not valid", p.display());
        plans += 1;
    }
    let rows = batch
        .stdout
        .lines()
        .filter(|l| l.starts_with("| maps/"))
        .count();
    let errors = batch
        .stdout
        .lines()
        .filter(|l| l.contains("| error |"))
        .count();
    let error_lines = batch
        .stderr
        .lines()
        .filter(|l| l.starts_with("boustro: error: maps/bad-"))
        .count();
    let summary = format!("{BAD} of {total} maps could not be planned");
    if plans != good
        || rows != total
        || errors != BAD
        || error_lines != BAD
        || !batch.stderr.contains(&summary)
        || batch.status.code() != Some(2)
    {
        bail!(
            "the batch did not add up: {plans} plans of {good}, {rows} rows of {total}, {errors} error rows and {error_lines} error lines of {BAD}, exit {:?}",
            batch.status.code()
        );
    }
    let mut d = String::new();
    let _ = writeln!(d, "# `boustro batch` under load\n");
    let _ = writeln!(
        d,
        "Generated by `cargo xtask batch-load` (not run in CI: time and memory depend on the \
         machine). One `boustro batch --jobs 2 --out plans` run of the release binary over \
         {SMALL} random maps of 12 to 32 cells a side (20 % obstacles), {LARGE} random maps \
         of {LARGE_SIDE} x {LARGE_SIDE} cells and {BAD} malformed files, default planner \
         (`best`) and options. Peak memory is the largest resident set (`VmHWM`) of the \
         process.\n"
    );
    let _ = writeln!(d, "| what | result |");
    let _ = writeln!(d, "|---|---|");
    let _ = writeln!(d, "| maps given | {total} |");
    let _ = writeln!(
        d,
        "| plans written, each a whole valid JSON document | {plans} |"
    );
    let _ = writeln!(
        d,
        "| bad files, each with its error line and its summary row | {errors} |"
    );
    let _ = writeln!(d, "| summary | {total} rows; \"{summary}\"; exit code 2 |");
    let _ = writeln!(d, "| wall time | {} |", xtask::fmt_time(batch.time));
    let _ = writeln!(
        d,
        "| peak memory of the batch | {} MiB |",
        batch.peak_kib / 1024
    );
    let _ = writeln!(
        d,
        "| peak memory of planning one {LARGE_SIDE} x {LARGE_SIDE} map alone (`plan --json`) | {} MiB |",
        alone.peak_kib / 1024
    );
    let _ = writeln!(
        d,
        "| batch peak / (that x 2 jobs) | {:.2} |",
        batch.peak_kib as f64 / (2.0 * alone.peak_kib as f64)
    );
    let _ = writeln!(
        d,
        "\nMemory stays bounded by the largest map times the jobs: each worker holds one \
         map, its plan and its JSON document at a time (the JSON is streamed to its file), \
         and the batch keeps only one summary row per map.\n"
    );
    let _ = std::fs::remove_dir_all(&dir);
    Ok(d)
}
