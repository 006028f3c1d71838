//! Reading a file the user named as an input (a map part, a checkpoint, a
//! map to resume) without trusting what it is: only a regular file is read
//! (a FIFO, a device such as `/dev/zero`, a directory or a socket is refused
//! before a byte is read, so nothing can block or stream forever), and only
//! up to [`MAX_INPUT_BYTES`].
//!
//! Conventions: the file is opened non-blocking (opening a FIFO with no
//! writer then returns at once) and checked on the open descriptor (`fstat`),
//! so a file swapped for another between check and read is still checked;
//! the text must be UTF-8.

use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

/// The largest input read, bytes (1 GiB: a map of about four million cells).
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// Why an input file was not read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// Nothing at the path.
    #[error("{path}: no such file")]
    Missing {
        /// The path, escaped.
        path: String,
    },
    /// Not a regular file.
    #[error("{path}: is {what}, not a regular file; refusing to read it")]
    NotRegular {
        /// The path, escaped.
        path: String,
        /// What it is.
        what: &'static str,
    },
    /// Larger than the bound.
    #[error("{path}: {size} bytes, above the limit of {limit} bytes for an input file")]
    TooLarge {
        /// The path, escaped.
        path: String,
        /// Its size.
        size: u64,
        /// [`MAX_INPUT_BYTES`].
        limit: u64,
    },
    /// Not UTF-8, or an I/O error.
    #[error("{path}: cannot read it: {detail}")]
    Unreadable {
        /// The path, escaped.
        path: String,
        /// The cause.
        detail: String,
    },
}

/// What a non-regular file is, in words.
fn kind(ft: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_dir() {
        "a directory"
    } else if ft.is_fifo() {
        "a FIFO"
    } else if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else if ft.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// The text of the regular file `path` (see the module conventions).
pub fn read_text(path: &Path) -> Result<String, InputError> {
    let shown = crate::numfmt::clean(&path.display().to_string());
    let unreadable = |e: std::io::Error| InputError::Unreadable {
        path: shown.clone(),
        detail: e.to_string(),
    };
    let file = match std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(path)
    {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(InputError::Missing { path: shown });
        }
        Err(e) => return Err(unreadable(e)),
    };
    let meta = file.metadata().map_err(unreadable)?;
    if !meta.is_file() {
        return Err(InputError::NotRegular {
            path: shown,
            what: kind(meta.file_type()),
        });
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(InputError::TooLarge {
            path: shown,
            size: meta.len(),
            limit: MAX_INPUT_BYTES,
        });
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // A file that grows while read is still cut at the bound.
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(InputError::TooLarge {
            path: shown,
            size: bytes.len() as u64,
            limit: MAX_INPUT_BYTES,
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        InputError::Unreadable {
            path: shown.clone(),
            detail: format!("invalid UTF-8 on line {line}"),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_fifos_and_directories_are_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_text(Path::new("/dev/zero")).unwrap_err();
        assert!(e.to_string().contains("a character device"), "{e}");
        let e = read_text(dir.path()).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        let fifo = dir.path().join("fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo");
        // No writer: a blocking open would wait forever.
        let e = read_text(&fifo).unwrap_err();
        assert!(e.to_string().contains("a FIFO"), "{e}");
        let e = read_text(&dir.path().join("nothing")).unwrap_err();
        assert!(matches!(e, InputError::Missing { .. }), "{e}");
        let bad = dir.path().join("bad");
        std::fs::write(&bad, b"ok\nok\n\xff\n").unwrap();
        let e = read_text(&bad).unwrap_err();
        assert!(e.to_string().contains("invalid UTF-8 on line 3"), "{e}");
        let good = dir.path().join("good");
        std::fs::write(&good, "a\n").unwrap();
        assert_eq!(read_text(&good).unwrap(), "a\n");
    }
}
