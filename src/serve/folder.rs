//! The sessions' own folders: each made owner-only (0700) in the system's
//! temporary directory, removed when its session ends, and every one still
//! live removed when the server stops on a signal.

use std::collections::BTreeSet;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The folders of the live sessions.
#[derive(Debug, Default, Clone)]
pub struct Folders {
    live: Arc<Mutex<BTreeSet<PathBuf>>>,
}

impl Folders {
    fn live(&self) -> std::sync::MutexGuard<'_, BTreeSet<PathBuf>> {
        self.live.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// A new session's folder, `gearscope-serve-…`, mode 0700.
    pub fn make(&self) -> std::io::Result<SessionFolder> {
        let dir = tempfile::Builder::new()
            .prefix("gearscope-serve-")
            .permissions(std::fs::Permissions::from_mode(0o700))
            .tempdir()?;
        self.live().insert(dir.path().to_path_buf());
        Ok(SessionFolder {
            dir: Some(dir),
            folders: self.clone(),
        })
    }

    /// Remove every live session's folder (the server is stopping); how many.
    pub fn remove_all(&self) -> usize {
        let live = std::mem::take(&mut *self.live());
        for path in &live {
            let _ = std::fs::remove_dir_all(path);
        }
        live.len()
    }

    /// How many sessions hold a folder.
    #[cfg(test)]
    pub fn count(&self) -> usize {
        self.live().len()
    }
}

/// One session's folder, removed (and forgotten) when dropped.
#[derive(Debug)]
pub struct SessionFolder {
    dir: Option<tempfile::TempDir>,
    folders: Folders,
}

impl SessionFolder {
    /// Where it is.
    pub fn path(&self) -> &Path {
        self.dir.as_ref().map_or(Path::new(""), |d| d.path())
    }
}

impl Drop for SessionFolder {
    fn drop(&mut self) {
        if let Some(dir) = self.dir.take() {
            self.folders.live().remove(dir.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_is_owner_only_and_gone_when_dropped_or_when_the_server_stops() {
        let folders = Folders::default();
        let a = folders.make().unwrap();
        let b = folders.make().unwrap();
        let mode = std::fs::metadata(a.path()).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o700);
        assert_eq!(folders.count(), 2);
        let (pa, pb) = (a.path().to_path_buf(), b.path().to_path_buf());
        drop(a);
        assert!(!pa.exists());
        assert_eq!(folders.count(), 1);
        assert_eq!(folders.remove_all(), 1);
        assert!(!pb.exists());
        assert_eq!(folders.count(), 0);
        drop(b); // its folder is already gone: dropping it is harmless
    }
}
