//! The bad-input corpus (`tests/corpus/README.md` at the repository root): every row run
//! through the `boustro` binary with a 10 s guard. An error is exit code 2 and exactly one
//! line on stderr that contains the table's text, the corpus file the command reads and
//! the word "expected", never a panic or a backtrace.

use std::collections::BTreeSet;
use std::io::Read as _;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TIMEOUT: Duration = Duration::from_secs(10);

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[derive(Debug)]
struct Case {
    name: String,
    args: Vec<String>,
    exit: i32,
    expected: String,
}

/// The text of a table cell without its code-span backticks (`` `x` `` or ``` `` x `` ```).
fn unquote(cell: &str) -> String {
    let c = cell.trim();
    if let Some(inner) = c.strip_prefix("``").and_then(|c| c.strip_suffix("``")) {
        return inner.trim().to_string();
    }
    if let Some(inner) = c.strip_prefix('`').and_then(|c| c.strip_suffix('`')) {
        return inner.to_string();
    }
    c.to_string()
}

fn cases() -> Vec<Case> {
    let table = std::fs::read_to_string(repo().join("tests/corpus/README.md")).unwrap();
    let mut cases = Vec::new();
    for line in table.lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").collect();
        if cells.len() != 4 || cells[0].trim() == "case" || cells[0].starts_with("---") {
            continue;
        }
        cases.push(Case {
            name: cells[0].trim().to_string(),
            args: unquote(cells[1])
                .split_whitespace()
                .map(String::from)
                .collect(),
            exit: cells[2].trim().parse().unwrap_or_else(|_| panic!("{line}")),
            expected: unquote(cells[3]),
        });
    }
    assert!(cases.len() >= 40, "only {} cases parsed", cases.len());
    cases
}

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

/// Run the binary, killing it (and failing) after `timeout`.
fn run(args: &[String], timeout: Duration) -> Result<Run, String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_boustro"))
        .args(args)
        .current_dir(repo())
        .env_remove("RUST_BACKTRACE")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    // read both pipes on threads so a chatty child cannot block on a full pipe
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = out.read_to_end(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err.read_to_end(&mut s);
        s
    });
    let t0 = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
            break status;
        }
        if t0.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("still running after {timeout:?}: killed"));
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Ok(Run {
        code: status.code(),
        stdout: String::from_utf8_lossy(&out.join().unwrap()).into_owned(),
        stderr: String::from_utf8_lossy(&err.join().unwrap()).into_owned(),
    })
}

fn check(case: &Case) -> Result<(), String> {
    let r = run(&case.args, TIMEOUT)?;
    let ctx = || {
        format!(
            "exit {:?}\nstdout: {}\nstderr: {}",
            r.code, r.stdout, r.stderr
        )
    };
    if r.code != Some(case.exit) {
        return Err(format!("expected exit {}, got {}", case.exit, ctx()));
    }
    if case.exit == 0 {
        if !r.stdout.contains(&case.expected) {
            return Err(format!("stdout lacks {:?}: {}", case.expected, ctx()));
        }
        return Ok(());
    }
    let lines: Vec<&str> = r.stderr.lines().collect();
    let [line] = lines[..] else {
        return Err(format!("expected exactly one line on stderr, {}", ctx()));
    };
    if !line.contains(&case.expected) {
        return Err(format!("stderr lacks {:?}: {}", case.expected, ctx()));
    }
    if !line.starts_with("boustro: error: ") || !line.contains("expected") {
        return Err(format!(
            "not `boustro: error: ... (expected ...)`: {}",
            ctx()
        ));
    }
    for bad in ["panicked", "backtrace", "RUST_BACKTRACE", "stack"] {
        if r.stderr.contains(bad) {
            return Err(format!("stderr mentions {bad:?}: {}", ctx()));
        }
    }
    // the corpus file the command reads is named
    for arg in case.args.iter().filter(|a| a.starts_with("tests/corpus/")) {
        if !line.contains(arg.as_str()) {
            return Err(format!("stderr does not name {arg}: {}", ctx()));
        }
    }
    if !r.stdout.is_empty() {
        return Err(format!("an error run printed to stdout: {}", ctx()));
    }
    Ok(())
}

#[test]
fn every_corpus_case_fails_cleanly() {
    let mut failures = Vec::new();
    for case in cases() {
        if let Err(e) = check(&case) {
            failures.push(format!(
                "{} (boustro {}): {e}",
                case.name,
                case.args.join(" ")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} corpus case(s) failed:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn corpus_table_and_files_agree() {
    let dir = repo().join("tests/corpus");
    let files: BTreeSet<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "README.md")
        .collect();
    let listed: BTreeSet<String> = cases()
        .iter()
        .flat_map(|c| c.args.clone())
        .filter_map(|a| a.strip_prefix("tests/corpus/").map(String::from))
        .collect();
    let unlisted: Vec<_> = files.difference(&listed).collect();
    let missing: Vec<_> = listed.difference(&files).collect();
    assert!(
        unlisted.is_empty() && missing.is_empty(),
        "files no row uses: {unlisted:?}; rows naming absent files: {missing:?}"
    );
    let names: Vec<String> = cases().into_iter().map(|c| c.name).collect();
    let unique: BTreeSet<&String> = names.iter().collect();
    assert_eq!(unique.len(), names.len(), "case names repeat");
}

#[test]
fn the_timeout_guard_kills_a_hang() {
    // reading a FIFO that nobody writes blocks forever: the guard (here 1 s instead of
    // the corpus's 10 s) must kill it and fail the run (Unix only)
    #[cfg(unix)]
    {
        // removed when the test ends, skipped, passed or failed
        let dir =
            boustro_testkit::TempDir::new(&format!("boustro-corpus-fifo-{}", std::process::id()));
        let fifo = dir.join("hang.map");
        let made = Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("SKIPPED: mkfifo not available");
            return;
        }
        let t0 = Instant::now();
        let r = run(
            &["plan".into(), fifo.to_string_lossy().into_owned()],
            Duration::from_secs(1),
        );
        assert!(
            r.is_err_and(|e| e.contains("killed")),
            "reading a silent FIFO returned"
        );
        assert!(t0.elapsed() < Duration::from_secs(5));
    }
}
