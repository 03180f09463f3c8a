//! Test support shared by Boustro's test suites (a dev-dependency only, never published):
//! where the shared benchmark maps are, a seeded xorshift generator, random grids and a
//! scratch directory removed when dropped, so that no test file carries its own copy.
//!
//! The shared maps (`$BOUSTRO_SHARED_MAPS`, default `../shared/maps` beside the workspace)
//! are not part of the repository. A test that needs them skips with a message when they
//! are absent, except under CI (`CI` set), where a missing map is a failure unless
//! `BOUSTRO_SHARED_MAPS_OPTIONAL=1` says the machine has none (`.ci/run` sets it only after
//! looking for them and printing that they are missing).
//!
//! ```
//! use boustro_testkit::{Rng, random_grid};
//! let mut rng = Rng::new(7);
//! assert!(rng.below(10) < 10);
//! let g = random_grid(5, 6, 1, 30);
//! assert_eq!((g.rows(), g.cols()), (5, 6));
//! assert_eq!(g, random_grid(5, 6, 1, 30));
//! assert_eq!(random_grid(4, 4, 2, 100).free_count(), 0);
//! ```
#![deny(missing_docs)]

use boustro_grid::Grid;
use std::ops::Deref;
use std::path::{Path, PathBuf};

/// The workspace root (the parent of `crates/`).
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The shared maps folder, or `None` (after saying so on stderr) when it is absent. Under
/// CI a missing folder panics unless `BOUSTRO_SHARED_MAPS_OPTIONAL=1`.
pub fn shared_maps() -> Option<PathBuf> {
    let dir = boustro_grid::io::shared_maps_dir(&workspace());
    if dir.is_dir() {
        Some(dir)
    } else {
        missing(&dir)
    }
}

/// One file or folder of the shared maps (`rel` inside the folder), or `None` as for
/// [`shared_maps`].
pub fn shared(rel: &str) -> Option<PathBuf> {
    let p = boustro_grid::io::shared_maps_dir(&workspace()).join(rel);
    if p.exists() { Some(p) } else { missing(&p) }
}

fn missing(p: &Path) -> Option<PathBuf> {
    let required = std::env::var_os("CI").is_some_and(|v| !v.is_empty())
        && std::env::var("BOUSTRO_SHARED_MAPS_OPTIONAL").as_deref() != Ok("1");
    assert!(
        !required,
        "{} not found: under CI the shared maps are required (set BOUSTRO_SHARED_MAPS, or BOUSTRO_SHARED_MAPS_OPTIONAL=1 on a machine without them)",
        p.display()
    );
    eprintln!(
        "SKIPPED: {} not found (set BOUSTRO_SHARED_MAPS to the shared maps folder)",
        p.display()
    );
    None
}

/// A xorshift64 generator: small, seeded, the same numbers on every machine.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed` (any value; zero is mapped to a fixed non-zero state).
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.0 = x;
        x
    }

    /// A number below `n` (`n` at least 1).
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n.max(1)
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        unit < p
    }
}

/// A `rows x cols` grid from `seed` with about `blocked_pct` % of its cells blocked (a
/// cell is free when the next number modulo 100 is at least `blocked_pct`).
pub fn random_grid(rows: u32, cols: u32, seed: u64, blocked_pct: u64) -> Grid {
    let mut g = Grid::new(rows, cols);
    let mut rng = Rng::new(seed);
    for i in 0..g.len() {
        g.set_free(g.cell(i), rng.next_u64() % 100 >= blocked_pct);
    }
    g
}

/// A scratch directory for one test: `std::env::temp_dir()` joined with a name, made
/// empty when the guard is made and removed with everything in it when the guard is
/// dropped, so a test leaves nothing behind whether it passes or panics. It derefs to the
/// [`Path`], so `dir.join(..)`, `&dir` where a `&Path` is expected and `AsRef<Path>`
/// arguments work as with a `PathBuf`. Keep it alive (bound to a name, not `_`) for as
/// long as the test or a child process uses the directory.
///
/// ```
/// use boustro_testkit::TempDir;
/// let dir = TempDir::new(&format!("boustro-testkit-doc-{}", std::process::id()));
/// std::fs::write(dir.join("a.txt"), "a").unwrap();
/// let kept = dir.to_path_buf();
/// assert!(kept.join("a.txt").is_file());
/// drop(dir);
/// assert!(!kept.exists());
/// ```
#[derive(Debug)]
pub struct TempDir(PathBuf);

impl TempDir {
    /// The directory `name` in the system's temporary directory, emptied if an earlier
    /// run left it there, and created. Panics when it cannot be made.
    pub fn new(name: &str) -> TempDir {
        let dir = std::env::temp_dir().join(name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir)
            .unwrap_or_else(|e| panic!("cannot make {}: {e}", dir.display()));
        TempDir(dir)
    }

    /// The directory's path.
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Deref for TempDir {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TempDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    /// Removes the directory and everything in it; an error (already gone, a file still
    /// open elsewhere) is ignored: a test's outcome never depends on its cleanup.
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
