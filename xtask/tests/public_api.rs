//! Tidy check: the public items of every library crate, one line each, snapshot-tested, so
//! that the API cannot grow (or shrink) by accident. After a deliberate change, review the
//! new list and accept it with `INSTA_UPDATE=always cargo test -p xtask --test public_api`.

use std::fmt::Write as _;
use std::path::Path;

const CRATES: &[&str] = &[
    "grid",
    "decompose",
    "astar",
    "sequence",
    "metrics",
    "tour",
    "io",
    "boustro",
];

/// `pub` items (not `pub(crate)`), by file, up to the file's test module.
fn public_items(dir: &Path, out: &mut String) {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for f in files {
        if f.is_dir() {
            public_items(&f, out);
            continue;
        }
        if f.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let mut test_attr = false;
        for line in text.lines() {
            let t = line.trim();
            if t == "#[cfg(test)]" {
                test_attr = true;
                continue;
            }
            if test_attr && t.starts_with("mod ") {
                break;
            }
            test_attr = test_attr && t.starts_with("#[");
            if !t.starts_with("pub ") || t.starts_with("pub(") {
                continue;
            }
            let item = t.trim_end_matches('{').trim_end_matches(',').trim();
            let _ = writeln!(out, "  {name}: {item}");
        }
    }
}

#[test]
fn the_public_api_is_the_listed_one() {
    let root = xtask::repo_root();
    let mut out = String::new();
    for c in CRATES {
        let _ = writeln!(out, "{c}");
        public_items(&root.join("crates").join(c).join("src"), &mut out);
    }
    insta::assert_snapshot!("public_api", out);
}
