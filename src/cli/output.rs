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

/// Write `data` to `path` atomically (see [`gearscope::preset::write_atomic`]).
pub fn write_atomic(path: &Path, data: &[u8]) -> Result<(), CliError> {
    gearscope::preset::write_atomic(path, data)
        .map_err(|e| CliError::Failure(format!("{}: {e}", path.display())))
}
