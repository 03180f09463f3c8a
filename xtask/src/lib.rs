//! Library side of `cargo xtask`, so that its outputs can be snapshot-tested.
//!
//! - [`reproduce`]: the paper's Tables 1-4 and Figures 1-3 on the bundled maps H1-H3.
#![deny(missing_docs)]

pub mod reproduce;

use std::path::PathBuf;

/// The workspace root (the parent of this crate's folder).
pub fn repo_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(PathBuf::from).unwrap_or(here)
}

/// A rayon pool of `RAYON_NUM_THREADS` threads (default 2, the project's machine).
pub fn pool() -> anyhow::Result<rayon::ThreadPool> {
    let n = std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&n| n > 0)
        .unwrap_or(2);
    Ok(rayon::ThreadPoolBuilder::new().num_threads(n).build()?)
}

/// Replace every timing cell of a Markdown table (a cell holding a number followed by
/// `ns`, `µs`, `ms` or `s`) by `<time>`, so that tables can be compared across runs.
///
/// ```
/// assert_eq!(xtask::mask_timings("| a | 12.5 µs | 3 |\n"), "| a | <time> | 3 |\n");
/// ```
pub fn mask_timings(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        if !line.trim_start().starts_with('|') {
            out.push_str(line);
            continue;
        }
        let cells: Vec<String> = line
            .split('|')
            .map(|cell| {
                let t = cell.trim();
                let is_time = ["ns", "µs", "ms", "s"].iter().any(|unit| {
                    t.strip_suffix(unit)
                        .map(str::trim_end)
                        .is_some_and(|n| !n.is_empty() && n.parse::<f64>().is_ok())
                });
                if is_time {
                    " <time> ".to_string()
                } else {
                    cell.to_string()
                }
            })
            .collect();
        out.push_str(&cells.join("|"));
    }
    out
}

/// A duration as a short table cell: `850 ns`, `12.3 µs`, `4.56 ms` or `1.23 s`.
pub fn fmt_time(d: std::time::Duration) -> String {
    let s = d.as_secs_f64();
    if s < 1e-6 {
        format!("{:.0} ns", s * 1e9)
    } else if s < 1e-3 {
        format!("{:.1} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

/// Run `f` and time it: the result of the first run, and the median wall-clock time.
/// When the first run took less than `budget`, `f` is repeated until about `budget` has
/// passed (an odd number of runs, at most 1001) and the median is taken; a slow `f` is
/// timed by its single run.
pub fn timed<T>(budget: std::time::Duration, mut f: impl FnMut() -> T) -> (T, std::time::Duration) {
    let t = std::time::Instant::now();
    let first_result = f();
    let first = t.elapsed().max(std::time::Duration::from_nanos(1));
    if first >= budget {
        return (first_result, first);
    }
    let runs = ((budget.as_secs_f64() / first.as_secs_f64()) as usize).clamp(3, 1001) | 1;
    let mut times: Vec<std::time::Duration> = (0..runs)
        .map(|_| {
            let t = std::time::Instant::now();
            std::hint::black_box(f());
            t.elapsed()
        })
        .collect();
    times.sort();
    (first_result, times[times.len() / 2])
}
