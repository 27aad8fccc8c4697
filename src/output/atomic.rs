//! Crash-safe file replacement.
//!
//! Every file the suite produces (figures, CSV, `results.json`) goes through
//! [`write_atomic`], so a run that is interrupted, runs out of disk or fails half-way
//! never leaves a truncated file where a good one used to be: readers see either the
//! old content or the new, never a mix.
//!
//! The bytes go to a uniquely named temporary file in the target's own directory
//! (a rename is only atomic within one filesystem), are flushed to disk, and the
//! temporary is then renamed over the target. On any error the temporary is removed.
//!
//! A set of files that only makes sense whole (a CFD boundary-condition export of
//! hundreds of time directories) goes through [`write_tree_atomic`] instead: the tree
//! is built in a temporary directory next to the target, which is then swapped in.

use super::OutputError;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporaries of concurrent writes from one process (threads writing
/// different figures to one directory); the process id separates processes.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// How many unique names to try before giving up; collisions only happen with stale
/// temporaries of a crashed process that had the same pid.
const MAX_ATTEMPTS: u32 = 64;

/// Replaces the content of `path` with `bytes` atomically.
///
/// The parent directory must exist: creating it here would hide a mistyped output
/// path. On success the target has exactly `bytes` (and default permissions); on
/// failure the previous target, if any, is untouched and no temporary remains. A
/// symbolic link at `path` is replaced by a regular file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let file_name = path.file_name().ok_or_else(|| {
        OutputError::io(
            "cannot write",
            path,
            io::Error::new(io::ErrorKind::InvalidInput, "the path has no file name"),
        )
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };

    let (tmp_path, mut file) = create_temp(&dir, file_name, path)?;
    let written = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .map_err(|e| OutputError::io("cannot write temporary file for", path, e));
    drop(file);
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp_path);
        return Err(e);
    }
    if let Err(e) = fs::rename(&tmp_path, path) {
        let _ = fs::remove_file(&tmp_path);
        return Err(OutputError::io("cannot replace", path, e));
    }
    sync_dir(&dir);
    Ok(())
}

/// Replaces the directory `dir` with a directory holding exactly `files` (paths
/// relative to `dir`, no `..`), so that readers see the old tree or the new one,
/// never a part of it.
///
/// The parent of `dir` must exist. The tree is written into a temporary directory
/// `.<name>.tmp-<pid>-<n>` beside `dir`, an existing `dir` is renamed aside (to
/// another such name) and the new tree renamed into place, then the old one deleted.
/// Files are not synced one by one (hundreds of small files would take seconds);
/// the directory rename is what makes the swap all-or-nothing. On an error nothing
/// is left but the previous `dir`; a killed process leaves only a temporary that
/// [`remove_stale_temporaries`] removes.
pub fn write_tree_atomic(dir: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<(), OutputError> {
    let invalid = |why: &str| {
        OutputError::io(
            "cannot write",
            dir,
            io::Error::new(io::ErrorKind::InvalidInput, why.to_owned()),
        )
    };
    let name = dir
        .file_name()
        .ok_or_else(|| invalid("the path has no file name"))?;
    let parent = match dir.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if files.iter().any(|(rel, _)| {
        rel.is_absolute()
            || rel
                .components()
                .any(|c| !matches!(c, std::path::Component::Normal(_)))
    }) {
        return Err(invalid("a file path is absolute or leaves the directory"));
    }
    let tmp = create_temp_dir(&parent, name, dir)?;
    for (rel, bytes) in files {
        let path = tmp.join(rel);
        let written = path
            .parent()
            .map_or(Ok(()), fs::create_dir_all)
            .and_then(|()| fs::write(&path, bytes));
        if let Err(e) = written {
            let _ = fs::remove_dir_all(&tmp);
            return Err(OutputError::io("cannot write", dir.join(rel), e));
        }
    }
    let old = if dir.exists() {
        let aside = create_temp_dir(&parent, name, dir)?;
        // `aside` only reserved a unique name: rename needs it absent (or empty).
        let _ = fs::remove_dir(&aside);
        if let Err(e) = fs::rename(dir, &aside) {
            let _ = fs::remove_dir_all(&tmp);
            return Err(OutputError::io("cannot replace", dir, e));
        }
        Some(aside)
    } else {
        None
    };
    if let Err(e) = fs::rename(&tmp, dir) {
        if let Some(aside) = &old {
            let _ = fs::rename(aside, dir);
        }
        let _ = fs::remove_dir_all(&tmp);
        return Err(OutputError::io("cannot replace", dir, e));
    }
    if let Some(aside) = old {
        let _ = fs::remove_dir_all(aside);
    }
    sync_dir(&parent);
    Ok(())
}

/// A fresh, empty temporary directory `.<name>.tmp-<pid>-<n>` in `parent`.
fn create_temp_dir(
    parent: &Path,
    name: &std::ffi::OsStr,
    target: &Path,
) -> Result<PathBuf, OutputError> {
    let what = "cannot create temporary directory for";
    create_unique(parent, name, target, what, |p| fs::create_dir(p)).map(|(p, ())| p)
}

/// Creates `create(path)` at the first free temporary name beside the target, trying
/// [`MAX_ATTEMPTS`] names; `create` must fail with `AlreadyExists` on a taken name.
fn create_unique<T>(
    dir: &Path,
    name: &std::ffi::OsStr,
    target: &Path,
    what: &'static str,
    create: impl Fn(&Path) -> io::Result<T>,
) -> Result<(PathBuf, T), OutputError> {
    let mut last_err = None;
    for _ in 0..MAX_ATTEMPTS {
        let tmp = dir.join(temporary_name(name));
        match create(&tmp) {
            Ok(made) => return Ok((tmp, made)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last_err = Some(e),
            Err(e) => return Err(OutputError::io(what, target, e)),
        }
    }
    Err(OutputError::io(
        what,
        target,
        last_err.unwrap_or_else(|| io::Error::other("no free temporary name")),
    ))
}

/// `.<name>.tmp-<pid>-<n>`, unique within this process.
fn temporary_name(name: &std::ffi::OsStr) -> std::ffi::OsString {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut tmp = std::ffi::OsString::from(".");
    tmp.push(name);
    tmp.push(format!(".tmp-{}-{n}", std::process::id()));
    tmp
}

/// Creates a fresh temporary next to the target; `create_new` guarantees we never
/// truncate somebody else's file.
fn create_temp(
    dir: &Path,
    file_name: &std::ffi::OsStr,
    target: &Path,
) -> Result<(PathBuf, File), OutputError> {
    create_unique(
        dir,
        file_name,
        target,
        "cannot create temporary file for",
        |p| OpenOptions::new().write(true).create_new(true).open(p),
    )
}

/// Makes the rename itself durable. Best effort: some platforms and filesystems
/// cannot open or sync a directory, and the data is already safe in the file.
fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Removes the temporaries that writers killed mid-write (SIGKILL, power loss) left
/// in `dir`: files (and directories) named `.<target>.tmp-<pid>-<n>` whose process is gone. On Linux a
/// process is gone when `/proc/<pid>` is; elsewhere a temporary older than ten
/// minutes is taken as abandoned (no write takes that long). Returns what it removed;
/// errors (an unreadable directory) remove nothing.
pub fn remove_stale_temporaries(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = fs::read_dir(dir) else {
        return vec![];
    };
    let proc_fs = Path::new("/proc/self").exists();
    let mut removed = vec![];
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(temporary_pid) else {
            continue;
        };
        let abandoned = if proc_fs {
            pid != std::process::id() && !Path::new("/proc").join(pid.to_string()).exists()
        } else {
            entry
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() > 600)
        };
        if !abandoned {
            continue;
        }
        // A temporary directory is an interrupted `write_tree_atomic`.
        let gone = if entry.file_type().is_ok_and(|t| t.is_dir()) {
            fs::remove_dir_all(entry.path())
        } else {
            fs::remove_file(entry.path())
        };
        if gone.is_ok() {
            removed.push(entry.path());
        }
    }
    removed
}

/// The writer's pid of a temporary's file name `.<target>.tmp-<pid>-<n>`.
pub fn temporary_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    let (_, suffix) = rest.rsplit_once(".tmp-")?;
    let (pid, n) = suffix.split_once('-')?;
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_recognised() {
        assert_eq!(temporary_pid(".fig2.png.tmp-1234-7"), Some(1234));
        assert_eq!(temporary_pid("fig2.png"), None);
        assert_eq!(temporary_pid(".fig2.png.tmp-x-7"), None);
    }

    #[test]
    fn tree_paths_must_stay_inside_and_stale_tree_temporaries_are_removed() {
        let root = std::env::temp_dir().join(format!("microjet-tree-{}", std::process::id()));
        fs::create_dir_all(&root).unwrap();
        let dir = root.join("export");
        let outside = vec![(PathBuf::from("../escape"), b"x".to_vec())];
        assert!(write_tree_atomic(&dir, &outside).is_err());
        assert!(!dir.exists() && !root.join("escape").exists());
        write_tree_atomic(&dir, &[(PathBuf::from("a/b.txt"), b"1".to_vec())]).unwrap();
        assert_eq!(fs::read(dir.join("a/b.txt")).unwrap(), b"1");
        // A tree temporary of a process that is gone (pids never reach 999999999).
        let stale = root.join(".export.tmp-999999999-0");
        fs::create_dir_all(stale.join("sub")).unwrap();
        if Path::new("/proc/self").exists() {
            assert_eq!(remove_stale_temporaries(&root), vec![stale.clone()]);
            assert!(!stale.exists() && dir.exists());
        }
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn path_without_file_name_is_an_error() {
        let err = write_atomic(Path::new("/"), b"x").expect_err("root has no file name");
        assert_eq!(err.path(), Path::new("/"));
    }
}
