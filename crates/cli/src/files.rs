//! Writing output files without ever leaving a half-written one.

use anyhow::{Context, Result, bail};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// A file the run reads or writes, with what it is there (`the map m.yaml`, `--json`,
/// ...), for the messages of [`check_distinct`].
pub type Role<'a> = (String, &'a Path);

/// Fail, before anything is written, if an output would overwrite an input or another
/// output: paths are compared after resolving `.`, `..` and symlinks, and existing files
/// also by identity (device and inode), so a hard link to an input is caught too.
pub fn check_distinct(inputs: &[Role<'_>], outputs: &[Role<'_>]) -> Result<()> {
    for (k, (flag, out)) in outputs.iter().enumerate() {
        if let Some((what, _)) = inputs.iter().find(|(_, i)| same_file(out, i)) {
            bail!(
                "{}: {flag} would overwrite {what} (expected an output file that is not an input)",
                out.display()
            );
        }
        if let Some((first, _)) = outputs[..k].iter().find(|(_, o)| same_file(out, o)) {
            bail!(
                "{}: {first} and {flag} name the same file (expected a separate file for each output)",
                out.display()
            );
        }
    }
    Ok(())
}

/// Whether `a` and `b` name the same file, existing or not.
pub fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        use std::os::unix::fs::MetadataExt as _;
        return (ma.dev(), ma.ino()) == (mb.dev(), mb.ino());
    }
    resolved(a) == resolved(b)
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
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => break (tmp, f),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
            }
            Err(e) => {
                return Err(e).with_context(|| {
                    format!(
                        "{}: cannot create a temporary file in {} (expected a writable directory)",
                        path.display(),
                        dir.display()
                    )
                });
            }
        }
    };
    let result = (|| -> Result<()> {
        let written = {
            let mut buffered = std::io::BufWriter::with_capacity(1 << 20, &mut f);
            fill(&mut buffered).and_then(|()| buffered.flush())
        };
        written.and_then(|()| f.sync_all()).with_context(|| {
            format!(
                "{}: cannot write {} (expected free disk space)",
                path.display(),
                tmp.display()
            )
        })?;
        drop(f);
        std::fs::rename(&tmp, path).with_context(|| {
            format!(
                "{}: cannot rename {} to it (expected a replaceable file)",
                path.display(),
                tmp.display()
            )
        })?;
        // make the rename itself durable; not every platform can open a directory
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tempdir(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("boustro-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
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
