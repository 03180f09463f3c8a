//! Nothing the user gave is overwritten: every output flag against every input role
//! (the map, a ROS map's image) and every other output, named the same way, through
//! `..`, a symlink or a hard link. Each collision is one error line, exit 2, and leaves
//! every file as it was.

mod common;
use common::{TempDir, repo, stderr, tempdir};
use std::path::Path;
use std::process::{Command, Output};

/// The output flags of `plan` (all of them work on a ROS map, which has a map frame).
const OUTPUTS: [&str; 8] = [
    "--json",
    "--svg",
    "--html",
    "--png",
    "--csv",
    "--ros-path",
    "--geojson",
    "--export-grid",
];

/// Run the binary in `dir`.
fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_boustro"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run boustro")
}

/// A folder with a small ROS map (`map.yaml` naming `map.pgm`) and a Moving AI map,
/// removed when the returned guard is dropped.
fn workspace(name: &str) -> TempDir {
    let d = tempdir(name);
    for (from, to) in [
        ("tests/corpus/comments.yaml", "map.yaml"),
        ("tests/corpus/comments.pgm", "comments.pgm"),
        ("maps/h1.map", "h1.map"),
    ] {
        std::fs::copy(repo().join(from), d.join(to)).unwrap();
    }
    d
}

/// Every file of `dir` with its bytes, sorted by name.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let bytes = std::fs::read(e.path()).unwrap_or_default();
            (e.file_name().to_string_lossy().into_owned(), bytes)
        })
        .collect();
    files.sort();
    files
}

/// The run failed with one error line containing every one of `needles`, and changed no
/// file.
fn refused(dir: &Path, args: &[&str], needles: &[&str]) {
    let before = snapshot(dir);
    let o = run_in(dir, args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: {err:?} lacks {needle:?}");
    }
    assert!(err.contains("expected"), "{args:?}: {err}");
    assert_eq!(snapshot(dir), before, "{args:?} changed a file");
}

#[test]
fn no_output_flag_overwrites_an_input() {
    let d = workspace("inputs");
    // the same file named four ways: as given, through `..`, by a symlink, by a hard link
    std::fs::create_dir(d.join("sub")).unwrap();
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink("map.yaml", d.join("yaml-link")).unwrap();
        std::os::unix::fs::symlink("comments.pgm", d.join("image-link")).unwrap();
    }
    std::fs::hard_link(d.join("map.yaml"), d.join("yaml-hard")).unwrap();
    std::fs::hard_link(d.join("comments.pgm"), d.join("image-hard")).unwrap();
    let mut runs = 0;
    for (role, names) in [
        (
            "the map map.yaml",
            ["map.yaml", "sub/../map.yaml", "yaml-link", "yaml-hard"],
        ),
        (
            "the image comments.pgm of the map map.yaml",
            [
                "comments.pgm",
                "sub/../comments.pgm",
                "image-link",
                "image-hard",
            ],
        ),
    ] {
        for flag in OUTPUTS {
            for name in names {
                if cfg!(not(unix)) && name.ends_with("-link") {
                    continue;
                }
                let needle = format!("{name}: {flag} would overwrite {role}");
                refused(&d, &["plan", "map.yaml", flag, name], &[&needle]);
                runs += 1;
            }
        }
    }
    assert!(runs >= 2 * OUTPUTS.len() * 3, "{runs}");
}

#[test]
fn no_two_outputs_share_a_file() {
    let d = workspace("outputs");
    for (i, a) in OUTPUTS.iter().enumerate() {
        for b in &OUTPUTS[i + 1..] {
            let (fa, fb) = (format!("{a} "), format!("{b} "));
            refused(
                &d,
                &["plan", "map.yaml", a, "out.x", b, "./out.x"],
                &["name the same file", &fa, &fb],
            );
        }
    }
    // without a collision the same outputs are all written
    let names: Vec<String> = OUTPUTS.iter().map(|f| format!("out{f}")).collect();
    let mut args = vec!["plan", "map.yaml"];
    for (f, n) in OUTPUTS.iter().zip(&names) {
        args.extend([*f, n.as_str()]);
    }
    let o = run_in(&d, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    for n in &names {
        assert!(d.join(n).is_file(), "{n} not written");
    }
}

#[test]
fn batch_never_overwrites_a_map() {
    let d = workspace("batch");
    // a Moving AI map whose plan would be named like itself in the output folder
    std::fs::create_dir(d.join("plans")).unwrap();
    std::fs::copy(d.join("h1.map"), d.join("plans/h1.json")).unwrap();
    refused(
        &d,
        &[
            "batch",
            "plans/h1.json",
            "--format",
            "movingai",
            "--out",
            "plans",
        ],
        &["plans/h1.json: --out would overwrite the map plans/h1.json ("],
    );
    // into another folder it plans
    let o = run_in(
        &d,
        &[
            "batch",
            "plans/h1.json",
            "--format",
            "movingai",
            "--out",
            "elsewhere",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join("elsewhere/h1.json").is_file());
}
