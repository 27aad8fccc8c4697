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

/// Creates a fresh temporary next to the target; `create_new` guarantees we never
/// truncate somebody else's file.
fn create_temp(
    dir: &Path,
    file_name: &std::ffi::OsStr,
    target: &Path,
) -> Result<(PathBuf, File), OutputError> {
    let mut last_err = None;
    for _ in 0..MAX_ATTEMPTS {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut name = std::ffi::OsString::from(".");
        name.push(file_name);
        name.push(format!(".tmp-{}-{n}", std::process::id()));
        let tmp = dir.join(name);
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last_err = Some(e),
            Err(e) => {
                return Err(OutputError::io(
                    "cannot create temporary file for",
                    target,
                    e,
                ));
            }
        }
    }
    Err(OutputError::io(
        "cannot create temporary file for",
        target,
        last_err.unwrap_or_else(|| io::Error::other("no free temporary name")),
    ))
}

/// Makes the rename itself durable. Best effort: some platforms and filesystems
/// cannot open or sync a directory, and the data is already safe in the file.
fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Removes the temporaries that writers killed mid-write (SIGKILL, power loss) left
/// in `dir`: files named `.<target>.tmp-<pid>-<n>` whose process is gone. On Linux a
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
        if abandoned && fs::remove_file(entry.path()).is_ok() {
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
    fn path_without_file_name_is_an_error() {
        let err = write_atomic(Path::new("/"), b"x").expect_err("root has no file name");
        assert_eq!(err.path(), Path::new("/"));
    }
}
