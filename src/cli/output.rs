//! Where command output goes: stdout (a closed pipe ends quietly) or a file
//! written atomically (temporary file in the same directory, then rename).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::CliError;

/// A buffered output destination.
pub struct Sink {
    buf: Vec<u8>,
    path: Option<PathBuf>,
}

impl Sink {
    /// Output to `path`, or stdout when `None`.
    pub fn new(path: Option<&Path>) -> Self {
        Sink {
            buf: Vec::with_capacity(1 << 16),
            path: path.map(Path::to_path_buf),
        }
    }

    /// Write everything out.
    pub fn finish(self) -> Result<(), CliError> {
        match &self.path {
            None => {
                let mut out = io::stdout().lock();
                out.write_all(&self.buf)?;
                out.flush()?;
                Ok(())
            }
            Some(p) => write_atomic(p, &self.buf),
        }
    }
}

impl Write for Sink {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        self.buf.extend_from_slice(data);
        Ok(data.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Write `data` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, data: &[u8]) -> Result<(), CliError> {
    let fail = |e: io::Error| CliError::Failure(format!("{}: {e}", path.display()));
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(fail)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let res = std::fs::write(&tmp, data).and_then(|_| std::fs::rename(&tmp, path));
    if res.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    res.map_err(fail)
}
