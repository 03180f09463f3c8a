//! Helpers shared by the end-to-end tests of the `boustro` binary (each test file uses
//! some of them).
#![allow(dead_code)]

pub use boustro_testkit::TempDir;
use std::path::PathBuf;
use std::process::{Command, Output};

/// The workspace root (bundled maps are named relative to it).
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Run the binary with `args` from the workspace root.
pub fn boustro(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_boustro"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("run boustro")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh empty directory for one test, named after the test file and `name`, removed
/// when the returned guard is dropped (at the end of the test, passed or failed).
pub fn tempdir(name: &str) -> TempDir {
    TempDir::new(&format!(
        "boustro-{}-{name}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ))
}
