//! Where command output goes: stdout (a closed pipe ends quietly; `-` names
//! it explicitly) or a file written atomically (see
//! [`gearscope::atomic_write`]: a unique temporary file, fsync, rename; an
//! existing character device is written in place, other non-regular paths
//! are refused).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::CliError;

/// A buffered output destination.
pub struct Sink {
    buf: Vec<u8>,
    path: Option<PathBuf>,
}

impl Sink {
    /// Output to `path`, or stdout when `None` or `-`.
    pub fn new(path: Option<&Path>) -> Self {
        Sink {
            buf: Vec::with_capacity(1 << 16),
            path: path.filter(|p| !is_stdout(p)).map(Path::to_path_buf),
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

/// Whether `path` is `-`, the name of stdout.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Write `data` to `path` atomically, or to stdout for `-` (see the module
/// conventions).
pub fn write_atomic(path: &Path, data: &[u8]) -> Result<(), CliError> {
    if is_stdout(path) {
        let mut out = io::stdout().lock();
        out.write_all(data)?;
        out.flush()?;
        return Ok(());
    }
    gearscope::atomic_write::write_atomic(path, data).map_err(|e| match e {
        gearscope::atomic_write::WriteError::NotRegular { .. } => CliError::input(e),
        other => CliError::failure(other),
    })
}
