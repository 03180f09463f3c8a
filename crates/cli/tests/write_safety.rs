//! Runs that stop half-way leave nothing half-done: Ctrl-C and SIGTERM at random points of
//! a large `batch` (no temporary file, every plan written whole, the count of finished
//! maps reported), and a write that fails for a file size limit (one error line, its own
//! exit code, the earlier output intact). Unix only: signals and `ulimit` come from the
//! system's `kill` and `sh`.
#![cfg(unix)]

mod common;
use common::{repo, stderr, tempdir};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// The folder's entries that are temporary files of an atomic write.
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .filter(|n| n.contains(".tmp-"))
                .collect()
        })
        .unwrap_or_default()
}

/// Every plan in `dir` is a complete JSON document; their count.
fn complete_plans(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut n = 0;
    for e in entries {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "json") {
            let text = std::fs::read_to_string(&p).unwrap();
            let v: serde_json::Value = serde_json::from_str(&text)
                .unwrap_or_else(|e| panic!("{} is not whole: {e}", p.display()));
            assert_eq!(v["valid"], true, "{}", p.display());
            n += 1;
        }
    }
    n
}

#[test]
fn interrupted_batches_leave_no_partial_or_temporary_file() {
    let d = tempdir("interrupt");
    let maps_dir = d.join("maps");
    std::fs::create_dir(&maps_dir).unwrap();
    // the paper's planner on H3: planning is quick and the plans are large, so that
    // most of the run is spent writing them (where an interruption matters)
    let text = std::fs::read_to_string(repo().join("maps/h3.map")).unwrap();
    let maps: Vec<String> = (0..1000)
        .map(|k| {
            let name = format!("maps/m{k:04}.map");
            std::fs::write(d.join(&name), &text).unwrap();
            name
        })
        .collect();
    let out = d.join("plans");
    let mut args = vec!["batch".to_string(), "--jobs".into(), "2".into()];
    args.extend(["--planner".to_string(), "paper".to_string()]);
    args.extend(["--out".to_string(), "plans".to_string()]);
    args.extend(maps.iter().cloned());
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    let mut interrupted = 0;
    // interruptions that came after the first plan was written
    let mut written_before = 0;
    for round in 0..24 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        // from the start of the run to well into the writing of the plans
        let delay = Duration::from_millis(5 + x % 700);
        let signal = if round % 2 == 0 { "-INT" } else { "-TERM" };
        let child = Command::new(env!("CARGO_BIN_EXE_boustro"))
            .args(&args)
            .current_dir(&d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        let _ = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status();
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(
            temporaries(&out),
            Vec::<String>::new(),
            "round {round}: {err}"
        );
        let whole = complete_plans(&out);
        if o.status.code() == Some(130) {
            interrupted += 1;
            written_before += usize::from(whole > 0);
            assert!(
                err.contains("boustro: interrupted: ") && err.contains(" of 1000 maps finished"),
                "round {round}: {err}"
            );
        } else {
            // finished before the signal came
            assert!(o.status.success(), "round {round}: {err}");
            assert_eq!(whole, 1000);
        }
    }
    assert!(
        interrupted >= 20,
        "only {interrupted} of 24 runs were interrupted"
    );
    // and most of them after plans had been written, while others were being written
    assert!(
        written_before >= 10,
        "only {written_before} runs were interrupted after the first plan"
    );
    // the same command again completes
    let o = Command::new(env!("CARGO_BIN_EXE_boustro"))
        .args(&args)
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(complete_plans(&out), 1000);
    assert!(temporaries(&out).is_empty());
}

#[test]
fn a_signal_during_a_write_leaves_the_earlier_file_and_no_temporary() {
    let d = tempdir("during-write");
    std::fs::write(d.join("out.json"), "earlier\n").unwrap();
    for signal in ["-INT", "-TERM"] {
        // every write holds for 3 s with its temporary file written, not yet renamed
        let child = Command::new(env!("CARGO_BIN_EXE_boustro"))
            .args(["plan", &repo().join("maps/h3.map").display().to_string()])
            .args(["--json", "out.json"])
            .env("BOUSTRO_TEST_WRITE_PAUSE_MS", "3000")
            .current_dir(&d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // wait until the temporary file is there
        for _ in 0..200 {
            if !temporaries(&d).is_empty() {
                break;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        assert_eq!(temporaries(&d).len(), 1, "no write under way");
        let _ = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status();
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(130), "{signal}: {err}");
        assert!(err.contains("boustro: interrupted"), "{err}");
        assert!(
            temporaries(&d).is_empty(),
            "{signal}: {:?}",
            temporaries(&d)
        );
        assert_eq!(
            std::fs::read_to_string(d.join("out.json")).unwrap(),
            "earlier\n"
        );
    }
}

#[test]
fn a_write_over_the_file_size_limit_fails_cleanly() {
    let d = tempdir("fsize");
    std::fs::write(d.join("out.json"), "earlier\n").unwrap();
    // 8 KiB at most per file; SIGXFSZ ignored so that the write returns an error
    let script = format!(
        "trap '' XFSZ; ulimit -f 8; exec '{}' plan '{}' --json out.json",
        env!("CARGO_BIN_EXE_boustro"),
        repo().join("maps/h3.map").display()
    );
    let o = Command::new("sh")
        .args(["-c", &script])
        .current_dir(&d)
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("out.json: cannot write") && err.contains("expected free disk space"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(d.join("out.json")).unwrap(),
        "earlier\n"
    );
    assert!(temporaries(&d).is_empty());
}

#[test]
fn two_batches_into_one_folder_leave_every_plan_whole() {
    let d = tempdir("two-batches");
    std::fs::create_dir(d.join("maps")).unwrap();
    let text = std::fs::read_to_string(repo().join("maps/h3.map")).unwrap();
    let mut args = vec!["batch", "--planner", "paper", "--out", "plans"];
    let names: Vec<String> = (0..300).map(|k| format!("maps/m{k:03}.map")).collect();
    for n in &names {
        std::fs::write(d.join(n), &text).unwrap();
    }
    args.extend(names.iter().map(String::as_str));
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_boustro"))
            .args(&args)
            .current_dir(&d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    for o in [a.wait_with_output().unwrap(), b.wait_with_output().unwrap()] {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert_eq!(complete_plans(&d.join("plans")), 300);
    assert!(temporaries(&d.join("plans")).is_empty());
}
