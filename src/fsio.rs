//! File output that never loses or silently overwrites a user's file.
//!
//! Every file fogcal writes (points, models, reports, exports, simulated logs) goes
//! through [`write_atomic`]: the bytes are written to a temporary file in the same
//! directory, flushed to disk and renamed over the destination, so a crash or a full
//! disk leaves either the old file or the new one, never half of either. An existing
//! destination is an error unless the caller passes [`Overwrite::Allow`] (the CLI's
//! `--force`).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Whether an existing destination may be replaced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overwrite {
    /// Refuse to replace an existing file (the default for every command).
    Refuse,
    /// Replace an existing file (the CLI's `--force`, or a confirmed GUI dialog).
    Allow,
}

impl Overwrite {
    /// `Allow` when `force` is set, else `Refuse`.
    pub fn from_force(force: bool) -> Self {
        if force { Self::Allow } else { Self::Refuse }
    }
}

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The destination exists and overwriting was not allowed.
    #[error("{}: file exists; not overwriting it (use --force to replace it)", path.display())]
    Exists {
        /// The destination that already exists.
        path: PathBuf,
    },
    /// The operating system refused a step of the write.
    #[error("{}: cannot write: {source}", path.display())]
    Io {
        /// The destination being written.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
}

/// Write `bytes` to `path` atomically (temporary file, fsync, rename).
///
/// With [`Overwrite::Refuse`] an existing `path` is an error and is left untouched.
pub fn write_atomic(path: &Path, bytes: &[u8], overwrite: Overwrite) -> Result<(), WriteError> {
    write_atomic_with(path, overwrite, |w| w.write_all(bytes))
}

/// Like [`write_atomic`], but the content is produced by `fill`, which writes into a
/// buffered writer on the temporary file (for large outputs such as simulated logs).
///
/// The temporary file has a unique name in the destination's folder (so that
/// concurrent writers, threads or processes, never share one), and with
/// [`Overwrite::Refuse`] it is moved into place by `tempfile`'s `persist_noclobber`
/// (`renameat2(RENAME_NOREPLACE)` or a hard link where the system has them): a file
/// that appears at the destination meanwhile is never replaced.
pub fn write_atomic_with(
    path: &Path,
    overwrite: Overwrite,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), WriteError> {
    let io_err = |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    ensure_writable(path, overwrite)?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_owned());
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".fogcal-tmp");
    // Created as `File::create` creates a file (read and write for whom the umask
    // allows), not for its owner alone as tempfile's private scratch files are: a
    // report or model goes to colleagues and to shared folders.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let tmp = builder.tempfile_in(&dir).map_err(io_err)?;
    // On any error below, dropping `tmp` (or the error's file) removes the temporary.
    let mut w = io::BufWriter::new(tmp);
    fill(&mut w).map_err(io_err)?;
    let tmp = w.into_inner().map_err(|e| io_err(e.into_error()))?;
    tmp.as_file().sync_all().map_err(io_err)?;
    let persisted = match overwrite {
        Overwrite::Refuse => tmp.persist_noclobber(path),
        Overwrite::Allow => tmp.persist(path),
    };
    persisted.map(drop).map_err(|e| {
        if overwrite == Overwrite::Refuse && e.error.kind() == io::ErrorKind::AlreadyExists {
            WriteError::Exists {
                path: path.to_path_buf(),
            }
        } else {
            io_err(e.error)
        }
    })
}

/// Fail early, before any expensive work, when `path` exists and may not be replaced.
pub fn ensure_writable(path: &Path, overwrite: Overwrite) -> Result<(), WriteError> {
    if overwrite == Overwrite::Refuse && path.exists() {
        return Err(WriteError::Exists {
            path: path.to_path_buf(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::fs;

    use super::*;

    #[cfg(unix)]
    #[test]
    fn a_written_file_has_the_permissions_of_a_file_created_plainly() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain.txt");
        fs::File::create(&plain).unwrap();
        let ours = dir.path().join("ours.txt");
        write_atomic(&ours, b"x", Overwrite::Refuse).unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
        // Under the usual umask 0o022 both are 0o644; tempfile's own default is 0o600.
        assert_eq!(mode(&ours), mode(&plain));
    }

    #[test]
    fn refuses_to_overwrite_an_existing_file_and_leaves_it_intact() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("model.json");
        fs::write(&p, b"precious").unwrap();
        let err = write_atomic(&p, b"new", Overwrite::Refuse).unwrap_err();
        assert!(matches!(err, WriteError::Exists { .. }), "{err}");
        assert!(err.to_string().contains("--force"));
        assert_eq!(fs::read(&p).unwrap(), b"precious");
    }

    #[test]
    fn replaces_with_allow_and_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("model.json");
        fs::write(&p, b"old").unwrap();
        write_atomic(&p, b"new", Overwrite::Allow).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"new");
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn concurrent_writers_of_one_file_never_overwrite_each_other() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("model.json");
        let results: Vec<Result<(), WriteError>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..8u8)
                .map(|i| {
                    let p = &p;
                    s.spawn(move || write_atomic(p, &[b'0' + i; 4096], Overwrite::Refuse))
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        let won = results.iter().filter(|r| r.is_ok()).count();
        assert_eq!(won, 1, "exactly one writer may create the file");
        assert!(
            results
                .iter()
                .filter_map(|r| r.as_ref().err())
                .all(|e| matches!(e, WriteError::Exists { .. }))
        );
        let bytes = fs::read(&p).unwrap();
        assert!(
            bytes.iter().all(|b| *b == bytes[0]),
            "one writer's bytes, whole"
        );
        assert_eq!(
            fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary left"
        );
    }

    #[test]
    fn a_failing_writer_leaves_no_file_behind() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        let err = write_atomic_with(&p, Overwrite::Refuse, |_| {
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("disk full"));
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
