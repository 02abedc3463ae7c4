//! Input files: the one way the library opens a file a user named (a scene, a mesh, an
//! MTL library, an image).
//!
//! A name in a scene is untrusted: it may be a FIFO (whose `open` blocks until a writer
//! comes), a device such as `/dev/zero` (which never ends), a directory, or a file far
//! larger than any scene needs. So [`open`] opens without blocking, checks on the opened
//! handle (`fstat`, not a second look-up of the path, which could have changed in
//! between) that it is a regular file, and returns a reader that fails past a documented
//! size, the way ripgrep skips special files and ImageMagick's policy caps its inputs.

use std::fmt;
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::Path;

/// The kind of an input file, with the most bytes raggio reads of one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Kind {
    /// What the file is, for messages ("scene files", "MTL files", …).
    pub what: &'static str,
    /// The most bytes read; a longer file is an error.
    pub cap: u64,
}

/// One mebibyte.
pub const MIB: u64 = 1 << 20;

impl Kind {
    /// A scene file (TOML, JSON or NFF): read whole into memory and parsed into trees
    /// of several dozen bytes per value (`[0,0,…]` costs them every two bytes), so its
    /// size bounds the loader's memory.
    pub const SCENE: Kind = Kind {
        what: "scene files",
        cap: 16 * MIB,
    };
    /// An MTL library: a few hundred bytes of memory per `newmtl` statement.
    pub const MTL: Kind = Kind {
        what: "MTL files",
        cap: 16 * MIB,
    };
    /// A mesh file (PLY or OBJ), read as a stream; its triangles are also counted
    /// against the triangle budget.
    pub const MESH: Kind = Kind {
        what: "mesh files",
        cap: 2048 * MIB,
    };
    /// An image file (PNG, OpenEXR or Radiance HDR), read as a stream; its texels are also counted
    /// against the texel budget before they are decoded.
    pub const IMAGE: Kind = Kind {
        what: "image files",
        cap: 2048 * MIB,
    };
}

/// Why an input file could not be opened or read.
#[derive(Debug)]
pub enum InputError {
    /// No file of that name.
    NotFound,
    /// The name is not a regular file: "a FIFO", "a directory", ….
    NotRegular(&'static str),
    /// The file is longer than its kind's cap.
    TooLarge {
        /// The file's length, when known before reading.
        len: Option<u64>,
        /// The kind whose cap it exceeds.
        kind: Kind,
    },
    /// Any other I/O error.
    Io(io::Error),
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::NotFound => f.write_str("no such file"),
            InputError::NotRegular(t) => write!(f, "not a regular file ({t})"),
            InputError::TooLarge { len, kind } => {
                match len {
                    Some(n) => write!(f, "the file is {}, ", amount(*n))?,
                    None => f.write_str("the file is ")?,
                }
                write!(
                    f,
                    "larger than the {} limit for {}",
                    amount(kind.cap),
                    kind.what
                )
            }
            InputError::Io(e) => write!(f, "cannot read: {e}"),
        }
    }
}

impl std::error::Error for InputError {}

impl From<io::Error> for InputError {
    fn from(e: io::Error) -> InputError {
        // The cap's error travels through `Read` as an `io::Error`; unwrap it.
        if let Some(&InputError::TooLarge { len, kind }) =
            e.get_ref().and_then(|i| i.downcast_ref::<InputError>())
        {
            return InputError::TooLarge { len, kind };
        }
        match e.kind() {
            io::ErrorKind::NotFound => InputError::NotFound,
            _ => InputError::Io(e),
        }
    }
}

/// `n` bytes for a message: in MiB (rounded up) from 1 MiB on.
fn amount(n: u64) -> String {
    if n < MIB {
        format!("{n} bytes")
    } else {
        format!("{} MiB", n.div_ceil(MIB))
    }
}

/// An opened regular file, read through its cap.
#[derive(Debug)]
pub struct Input {
    inner: io::Take<File>,
    kind: Kind,
    /// The length `fstat` reported, a hint for buffers (the file may still grow).
    len: u64,
}

impl Input {
    /// The length of the file when it was opened.
    pub fn len_hint(&self) -> u64 {
        self.len
    }

    /// Reads the rest of the file.
    pub fn read_all(mut self) -> Result<Vec<u8>, InputError> {
        let mut out = Vec::new();
        // `len` is at most the cap (checked at open), so the reservation is bounded.
        out.try_reserve_exact(self.len as usize)
            .map_err(|_| InputError::Io(io::Error::from(io::ErrorKind::OutOfMemory)))?;
        self.read_to_end(&mut out)?;
        Ok(out)
    }
}

impl Read for Input {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        // `inner` stops at cap + 1 bytes: reaching the last one means the file is longer
        // than the cap (it grew after `fstat`, or `fstat` could not tell).
        if self.inner.limit() == 0 && n > 0 {
            return Err(io::Error::other(InputError::TooLarge {
                len: None,
                kind: self.kind,
            }));
        }
        Ok(n)
    }
}

impl Seek for Input {
    /// Seeks in the file; the cap stays where it was, at the same byte of the file.
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        let at = self.inner.get_mut().seek(pos)?;
        self.inner.set_limit((self.kind.cap + 1).saturating_sub(at));
        Ok(at)
    }
}

/// The kind of a file that is not a regular one, for messages.
fn describe(t: std::fs::FileType) -> &'static str {
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a file"
}

/// Opens `path` for reading as a `kind` file: follows symlinks, refuses anything but a
/// regular file without blocking on it, and refuses a file longer than the cap.
pub fn open(path: &Path, kind: Kind) -> Result<Input, InputError> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        // Without O_NONBLOCK, opening a FIFO for reading waits for a writer (open(2),
        // fifo(7)); with it the open returns at once and the check below refuses it.
        // On a regular file the flag has no effect on reads.
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path)?;
    // `File::metadata` is fstat(2) on the opened descriptor: the file that will be read.
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(InputError::NotRegular(describe(meta.file_type())));
    }
    if meta.len() > kind.cap {
        return Err(InputError::TooLarge {
            len: Some(meta.len()),
            kind,
        });
    }
    Ok(Input {
        inner: file.take(kind.cap + 1),
        kind,
        len: meta.len(),
    })
}

/// Reads a stream (standard input, a pipe) to its end as a `kind` file: the same cap
/// as a file of that kind, found by reading at most one byte past it.
pub fn read_stream(r: impl Read, kind: Kind) -> Result<Vec<u8>, InputError> {
    let mut out = Vec::new();
    r.take(kind.cap + 1).read_to_end(&mut out)?;
    if out.len() as u64 > kind.cap {
        return Err(InputError::TooLarge { len: None, kind });
    }
    Ok(out)
}

/// Reads the whole `kind` file at `path` (see [`open`]).
pub fn read(path: &Path, kind: Kind) -> Result<Vec<u8>, InputError> {
    open(path, kind)?.read_all()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: Kind = Kind {
        what: "test files",
        cap: 8,
    };

    #[test]
    fn streams_read_up_to_the_cap() {
        assert_eq!(read_stream(&b"12345678"[..], SMALL).unwrap(), b"12345678");
        let e = read_stream(&b"123456789"[..], SMALL).unwrap_err();
        assert!(matches!(e, InputError::TooLarge { len: None, .. }), "{e:?}");
    }

    #[test]
    fn regular_files_read_up_to_the_cap() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, b"12345678").unwrap();
        assert_eq!(read(&p, SMALL).unwrap(), b"12345678");
        std::fs::write(&p, b"123456789").unwrap();
        let e = read(&p, SMALL).unwrap_err().to_string();
        assert_eq!(
            e,
            "the file is 9 bytes, larger than the 8 bytes limit for test files"
        );
        assert!(matches!(
            read(&dir.path().join("missing"), SMALL),
            Err(InputError::NotFound)
        ));
        let e = read(dir.path(), SMALL).unwrap_err().to_string();
        assert_eq!(e, "not a regular file (a directory)");
    }

    #[cfg(unix)]
    #[test]
    fn a_device_behind_a_symlink_is_refused_without_reading() {
        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("zero.mtl");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let e = read(&link, Kind::MTL).unwrap_err().to_string();
        assert_eq!(e, "not a regular file (a character device)");
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("scene.toml");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("skipped: mkfifo is not available");
            return;
        }
        // On a thread, so that a regression (a blocking open) fails the test instead of
        // hanging the suite.
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(read(&fifo, Kind::SCENE).map_err(|e| e.to_string()));
        });
        let r = rx
            .recv_timeout(std::time::Duration::from_secs(10))
            .expect("opening a FIFO blocked");
        assert_eq!(r.unwrap_err(), "not a regular file (a FIFO)");
    }

    #[test]
    fn a_file_growing_past_the_cap_is_cut_off() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, b"1234").unwrap();
        let mut input = open(&p, SMALL).unwrap();
        // The file grows after the open's fstat.
        std::fs::write(&p, b"1234567890").unwrap();
        let mut out = Vec::new();
        let e = InputError::from(input.read_to_end(&mut out).unwrap_err());
        assert!(matches!(e, InputError::TooLarge { len: None, .. }), "{e:?}");
    }
}
