//! Writing output files without ever leaving a half-written one.

use anyhow::{Result, bail};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// A file the run reads or writes, with what it is there (`the map m.yaml`, `--json`,
/// ...), for the messages of [`check_distinct`].
pub type Role<'a> = (String, &'a Path);

/// [`check_distinct`] as the commands call it: the inputs as (what, path), the output
/// flags with their paths (`None` when not asked for), and more outputs.
pub fn check_outputs(
    inputs: &[(String, PathBuf)],
    flags: &[(&str, Option<&Path>)],
    more: Vec<Role<'_>>,
) -> Result<()> {
    let inputs: Vec<Role<'_>> = inputs
        .iter()
        .map(|(r, p)| (r.clone(), p.as_path()))
        .collect();
    let mut outputs: Vec<Role<'_>> = flags
        .iter()
        .filter_map(|(f, p)| p.map(|p| (f.to_string(), p)))
        .collect();
    outputs.extend(more);
    check_distinct(&inputs, &outputs)
}

/// Fail, before anything is written, if an output would overwrite an input or another
/// output: paths are compared after resolving `.`, `..` and symlinks, and existing files
/// also by identity (device and inode), so a hard link to an input is caught too.
pub fn check_distinct(inputs: &[Role<'_>], outputs: &[Role<'_>]) -> Result<()> {
    // each file's identity once: n inputs and m outputs cost n + m look-ups, not n x m
    let mut seen: std::collections::BTreeMap<Identity, (bool, &str)> = Default::default();
    for (what, input) in inputs {
        seen.entry(identity(input)).or_insert((true, what));
    }
    for (flag, out) in outputs {
        match seen.entry(identity(out)) {
            std::collections::btree_map::Entry::Vacant(v) => {
                v.insert((false, flag));
            }
            std::collections::btree_map::Entry::Occupied(o) => {
                let (is_input, what) = *o.get();
                if is_input {
                    bail!(
                        "{}: {flag} would overwrite {what} (expected an output file that is not an input)",
                        out.display()
                    );
                }
                bail!(
                    "{}: {what} and {flag} name the same file (expected a separate file for each output)",
                    out.display()
                );
            }
        }
    }
    Ok(())
}

/// What makes two paths one file: its device and inode where it exists (so hard links
/// and symlinks agree), else its resolved path.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Identity {
    Inode(u64, u64),
    Path(PathBuf),
}

fn identity(path: &Path) -> Identity {
    #[cfg(unix)]
    if let Ok(m) = std::fs::metadata(path) {
        use std::os::unix::fs::MetadataExt as _;
        return Identity::Inode(m.dev(), m.ino());
    }
    Identity::Path(resolved(path))
}

/// `path` with symlinks, `.` and `..` resolved as far as it exists: the file itself if
/// it exists, else its resolved directory and its name.
fn resolved(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    match (dir.canonicalize(), path.file_name()) {
        (Ok(d), Some(name)) => d.join(name),
        _ => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
    }
}

/// Fail early if `path`'s directory does not exist or `path` is a directory.
pub fn check_writable(path: &Path) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        bail!(
            "{}: cannot write: directory {} does not exist (expected an existing directory)",
            path.display(),
            dir.display()
        );
    }
    if path.is_dir() {
        bail!(
            "{}: cannot write: it is a directory (expected a file name)",
            path.display()
        );
    }
    Ok(())
}

/// Write `bytes` to `path` atomically: into a new temporary file in the same directory
/// (so the rename cannot cross file systems), flushed to disk, then renamed over `path`,
/// and the directory flushed. A failed run removes its temporary file and leaves any
/// earlier file untouched; a run killed mid-write leaves at most a `.NAME.tmp-PID-N` file
/// beside it, never a half-written `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] with the contents written by `fill` into a buffered writer of the
/// temporary file, so that large outputs are streamed to disk instead of held in memory.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<()> {
    check_writable(path)?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // a fresh name: never truncate a file that happens to have the temporary's name
    let mut attempt = 0u32;
    let (tmp, mut f) = loop {
        let tmp = dir.join(format!(".{name}.tmp-{}-{attempt}", std::process::id()));
        // created and registered under the registry's lock, so that an interruption
        // either sees it or comes before it exists
        let mut list = PENDING.lock().unwrap_or_else(|e| e.into_inner());
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => {
                list.push(tmp.clone());
                break (tmp, f);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
            }
            Err(e) => {
                return Err(WriteFailed(format!(
                    "{}: cannot create a temporary file in {}: {e} (expected a writable directory)",
                    path.display(),
                    dir.display()
                ))
                .into());
            }
        }
    };
    let result = (|| -> Result<(), WriteFailed> {
        let written = {
            let mut buffered = std::io::BufWriter::with_capacity(1 << 20, &mut f);
            fill(&mut buffered).and_then(|()| buffered.flush())
        };
        pause_for_tests();
        written.and_then(|()| f.sync_all()).map_err(|e| {
            WriteFailed(format!(
                "{}: cannot write {}: {e} (expected free disk space and a file size within the limits)",
                path.display(),
                tmp.display()
            ))
        })?;
        drop(f);
        std::fs::rename(&tmp, path).map_err(|e| {
            WriteFailed(format!(
                "{}: cannot rename {} to it: {e} (expected a replaceable file)",
                path.display(),
                tmp.display()
            ))
        })?;
        // make the rename itself durable; not every platform can open a directory
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    {
        let mut list = PENDING.lock().unwrap_or_else(|e| e.into_inner());
        if result.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        if let Some(k) = list.iter().position(|p| *p == tmp) {
            list.swap_remove(k);
        }
    }
    Ok(result?)
}

/// Tests of interruptions set `BOUSTRO_TEST_WRITE_PAUSE_MS` to hold every write that long
/// with its temporary file written but not yet renamed, so that a signal can be sent
/// exactly then.
fn pause_for_tests() {
    if let Some(ms) = std::env::var_os("BOUSTRO_TEST_WRITE_PAUSE_MS")
        .and_then(|v| v.to_str().and_then(|v| v.parse::<u64>().ok()))
    {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}

/// A failure to write an output (a full disk, a file size limit, a read-only folder):
/// the binary exits with [`WriteFailed::EXIT_CODE`] for it, not the code of bad input.
#[derive(Debug)]
pub struct WriteFailed(String);

impl WriteFailed {
    /// The exit code of a failed write.
    pub const EXIT_CODE: u8 = 3;
}

impl std::fmt::Display for WriteFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for WriteFailed {}

/// Temporary files being written now, removed by [`remove_pending`] when the run is
/// interrupted.
static PENDING: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Remove every temporary file being written (for the interrupt handler: what is not
/// yet renamed into place is not an output). Holds the registry until the process
/// exits, so no write registers a new one meanwhile.
pub fn remove_pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    let list = PENDING.lock().unwrap_or_else(|e| e.into_inner());
    for p in list.iter() {
        let _ = std::fs::remove_file(p);
    }
    list
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh empty directory for one test, removed when the guard is dropped.
    fn tempdir(name: &str) -> boustro_testkit::TempDir {
        boustro_testkit::TempDir::new(&format!("boustro-files-{name}-{}", std::process::id()))
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn replaces_the_file_and_leaves_no_temporary() {
        let d = tempdir("replace");
        let p = d.join("out.json");
        std::fs::write(&p, "old").unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(names(&d), ["out.json"]);
    }

    #[test]
    fn a_stray_file_with_the_temporary_name_is_not_touched() {
        let d = tempdir("stray");
        let stray = d.join(format!(".out.json.tmp-{}-0", std::process::id()));
        std::fs::write(&stray, "someone else's").unwrap();
        write_atomic(&d.join("out.json"), b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&stray).unwrap(), "someone else's");
        assert_eq!(std::fs::read_to_string(d.join("out.json")).unwrap(), "new");
        assert_eq!(names(&d).len(), 2);
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_removes_the_temporary() {
        let d = tempdir("fail");
        // the target is a non-empty directory: refused before anything is written
        std::fs::create_dir_all(d.join("out.svg/inside")).unwrap();
        let e = write_atomic(&d.join("out.svg"), b"new").unwrap_err();
        assert!(format!("{e:#}").contains("it is a directory"), "{e:#}");
        assert!(d.join("out.svg/inside").is_dir());
        assert_eq!(names(&d), ["out.svg"]);
        // the directory is missing
        let e = write_atomic(&d.join("nope/out.svg"), b"new").unwrap_err();
        assert!(format!("{e:#}").contains("does not exist"), "{e:#}");
    }
}
