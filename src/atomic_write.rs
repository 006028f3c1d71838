//! Writing a file so that it is never half-written or clobbered: the one
//! atomic write of the application (command output, figures, saved presets).
//!
//! Conventions:
//! - The bytes go to a unique temporary file in the target's directory
//!   (`.gearscope-PID-XXXXXX.tmp`, created by the `tempfile` crate, so threads
//!   and processes never share one; 30 bytes or so, whatever the target's
//!   name, so every legal name of up to 255 bytes can be written), which is
//!   synced, renamed over the target, and the directory synced. On any error
//!   the temporary file is removed.
//! - Modes: a new file gets `0666` less the umask (`0644` under `022`), as
//!   `open(2)` would give it; a replaced file keeps its permission bits and,
//!   where the process may set them, its owner and group.
//! - A temporary file left by a process that was killed (its PID no longer
//!   runs) is removed by the next write to the same directory.
//! - Only a missing path or an existing regular file is replaced. An
//!   existing character device (`/dev/null`, a terminal) is written in place,
//!   never replaced; anything else (directory, symlink to a non-device, FIFO,
//!   socket) is refused with [`WriteError::NotRegular`].

use std::io::Write;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

/// What is at an output path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// Nothing yet: created.
    Missing,
    /// A regular file: replaced atomically.
    Regular,
    /// A character device (possibly through a symlink): written in place.
    CharDevice,
}

/// Why a path cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The path exists and is neither a regular file nor a character device.
    #[error("{path}: is {what}, not a regular file; refusing to replace it")]
    NotRegular {
        /// The path.
        path: PathBuf,
        /// What it is ("a directory", "a FIFO", "a symbolic link", …).
        what: &'static str,
    },
    /// An I/O error.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
}

/// Classify what is at `path` (see the module conventions).
pub fn target(path: &Path) -> Result<Target, WriteError> {
    use std::os::unix::fs::FileTypeExt;
    let Ok(meta) = std::fs::symlink_metadata(path) else {
        return Ok(Target::Missing);
    };
    let ft = meta.file_type();
    if ft.is_file() {
        return Ok(Target::Regular);
    }
    if std::fs::metadata(path).is_ok_and(|m| m.file_type().is_char_device()) {
        return Ok(Target::CharDevice);
    }
    let what = if ft.is_dir() {
        "a directory"
    } else if ft.is_symlink() {
        "a symbolic link"
    } else if ft.is_fifo() {
        "a FIFO"
    } else if ft.is_socket() {
        "a socket"
    } else if ft.is_block_device() {
        "a block device"
    } else {
        "not a regular file"
    };
    Err(WriteError::NotRegular {
        path: path.to_path_buf(),
        what,
    })
}

/// Write `data` to `path` (see the module conventions).
pub fn write_atomic(path: &Path, data: &[u8]) -> Result<(), WriteError> {
    let io = |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    if target(path)? == Target::CharDevice {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io)?;
        return f.write_all(data).and_then(|_| f.flush()).map_err(io);
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    remove_stale(dir);
    let old = std::fs::metadata(path).ok().filter(|m| m.is_file());
    // Created with 0666: open(2) takes the umask off, as for any new file.
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!("{TEMP_PREFIX}{}-", std::process::id()))
        .suffix(".tmp")
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(dir)
        .map_err(io)?;
    if let Some(old) = &old {
        keep_mode_and_owner(tmp.as_file(), old).map_err(io)?;
    }
    tmp.write_all(data).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    // On error `persist` hands the file back and dropping it removes it.
    tmp.persist(path).map_err(|e| io(e.error))?;
    if let Ok(d) = std::fs::File::open(dir) {
        // Not every file system syncs a directory; the rename is done anyway.
        let _ = d.sync_all();
    }
    Ok(())
}

/// The start of every temporary file's name.
const TEMP_PREFIX: &str = ".gearscope-";

/// Give the temporary file `f` the permission bits of the file it replaces
/// and, where allowed (root, or a group the process is in), its owner and
/// group; a refused `chown` leaves the writer's own, as an editor does.
fn keep_mode_and_owner(f: &std::fs::File, old: &std::fs::Metadata) -> std::io::Result<()> {
    use std::os::unix::fs::MetadataExt;
    let _ = std::os::unix::fs::fchown(f, Some(old.uid()), Some(old.gid()))
        .or_else(|_| std::os::unix::fs::fchown(f, None, Some(old.gid())));
    // After chown, which may clear set-id bits.
    f.set_permissions(std::fs::Permissions::from_mode(old.mode() & 0o7777))
}

/// Remove `.gearscope-PID-*.tmp` files of `dir` whose PID no longer runs.
fn remove_stale(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = file.strip_prefix(TEMP_PREFIX) else {
            continue;
        };
        let Some((pid, tail)) = rest.split_once('-') else {
            continue;
        };
        let alive = Path::new("/proc").join(pid).exists();
        if tail.ends_with(".tmp") && pid.parse::<u32>().is_ok() && !alive {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_regular_files_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn refuses_directories_fifos_and_symlinks_and_writes_devices_in_place() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomic(dir.path(), b"x").unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(dir.path().join("elsewhere"), &link).unwrap();
        let e = write_atomic(&link, b"x").unwrap_err();
        assert!(e.to_string().contains("symbolic link"), "{e}");
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        let fifo = dir.path().join("fifo");
        let ok = std::process::Command::new("mkfifo").arg(&fifo).status();
        if ok.is_ok_and(|s| s.success()) {
            let e = write_atomic(&fifo, b"x").unwrap_err();
            assert!(e.to_string().contains("FIFO"), "{e}");
        }
        // /dev/null stays a device.
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
        assert_eq!(target(Path::new("/dev/null")).unwrap(), Target::CharDevice);
    }

    #[test]
    fn a_dead_writer_s_temporary_file_is_removed() {
        let dir = tempfile::tempdir().unwrap();
        // PID 4194304 is above Linux's pid_max: never running.
        let stale = dir.path().join(".gearscope-4194304-abc123.tmp");
        std::fs::write(&stale, b"half").unwrap();
        let mine = dir
            .path()
            .join(format!(".gearscope-{}-live.tmp", std::process::id()));
        std::fs::write(&mine, b"busy").unwrap();
        write_atomic(&dir.path().join("out.txt"), b"whole").unwrap();
        assert!(!stale.exists());
        assert!(mine.exists(), "a running writer's file is kept");
    }

    fn mode(p: &Path) -> u32 {
        std::fs::metadata(p).unwrap().permissions().mode() & 0o7777
    }

    #[test]
    fn new_files_follow_the_umask_and_replaced_files_keep_their_mode() {
        let dir = tempfile::tempdir().unwrap();
        // The umask of this process, read without changing it.
        let status = std::fs::read_to_string("/proc/self/status").unwrap();
        let umask = status
            .lines()
            .find_map(|l| l.strip_prefix("Umask:"))
            .map(|v| u32::from_str_radix(v.trim(), 8).unwrap())
            .unwrap();
        let new = dir.path().join("new.json");
        write_atomic(&new, b"x").unwrap();
        assert_eq!(mode(&new), 0o666 & !umask);
        for kept in [0o644, 0o600, 0o640, 0o755, 0o444] {
            let p = dir.path().join(format!("old-{kept:o}"));
            std::fs::write(&p, b"old").unwrap();
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(kept)).unwrap();
            write_atomic(&p, b"new").unwrap();
            assert_eq!(mode(&p), kept, "{}", p.display());
            assert_eq!(std::fs::read(&p).unwrap(), b"new");
        }
    }

    #[test]
    fn every_legal_name_up_to_255_bytes_can_be_written() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["y".repeat(250), "y".repeat(255), "𝒜".repeat(63)] {
            let p = dir.path().join(&name);
            write_atomic(&p, b"x").unwrap();
            assert_eq!(std::fs::read(&p).unwrap(), b"x", "{} bytes", name.len());
        }
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 3);
    }
}
