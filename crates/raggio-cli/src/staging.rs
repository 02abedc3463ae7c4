//! The temporary file an image is written to before it is put in place as OUT.
//!
//! On Linux it is an unnamed file (`open(dir, O_TMPFILE)`, open(2)): it has no
//! directory entry while it is written, so no signal, not even SIGKILL, can leave it
//! behind. When it is complete it gets a name with `linkat` (the `/proc/self/fd/N`
//! form with `AT_SYMLINK_FOLLOW`, which open(2) gives for this purpose and which needs
//! no privilege). `linkat` cannot replace a file, so:
//!
//! - when OUT does not exist, the file is linked as OUT directly: nothing stray, ever;
//! - when OUT exists, it is linked under a unique name `.raggio-XXXXXX.tmp` and renamed
//!   over OUT. SIGKILL between those two system calls (a few microseconds) would leave
//!   that name; SIGINT and SIGTERM are only acted on before or after them.
//!
//! Where `O_TMPFILE` is not supported (another system, an older kernel, a file system
//! without it), the file is a named `.raggio-XXXXXX.tmp` from the start, created only
//! when the image is ready to be written; SIGINT and SIGTERM remove it ([`interrupt`]),
//! SIGKILL during the write leaves it.
//!
//! Two environment variables exist for the tests only (tests/output_safety.rs) and are
//! not part of the interface: `RAGGIO_TEST_NAMED_TEMP=1` takes the named path even where
//! `O_TMPFILE` works, and `RAGGIO_TEST_PAUSE_UNTIL=FILE` waits, once the image is in the
//! temporary file and before it is put in place, until FILE exists (or a signal comes),
//! after printing `raggio: test pause` to standard error.
//!
//! [`interrupt`]: crate::interrupt

use crate::interrupt;
use std::fs::File;
use std::io::{self, Write};
use std::path::Path;
use std::time::{Duration, Instant};

/// How much is written between two looks at the interrupt flag: small enough to stop
/// promptly, large enough that the looks cost nothing.
const CHUNK: usize = 1 << 20;

/// The longest a test pause waits, so that a forgotten test cannot leave a process.
const PAUSE_LIMIT: Duration = Duration::from_secs(120);

/// Why an image was not put in place.
#[derive(Debug)]
pub enum WriteError {
    Io(io::Error),
    /// A signal asked to stop; nothing is left of the temporary file.
    Interrupted(i32),
}

impl From<io::Error> for WriteError {
    fn from(e: io::Error) -> Self {
        WriteError::Io(e)
    }
}

/// A temporary file in OUT's directory, not yet written.
#[derive(Debug)]
pub enum Staging {
    /// An open `O_TMPFILE`: it exists, without a name, from the moment OUT is checked.
    #[cfg(target_os = "linux")]
    Unnamed(File),
    /// A named file, created when the image is written.
    Named,
}

impl Staging {
    /// Makes the temporary file in `dir` now, which is also the real test that `dir` is
    /// writable: an unnamed file where the system supports it, else a named file that is
    /// removed again at once.
    pub fn open(dir: &Path) -> io::Result<Staging> {
        #[cfg(target_os = "linux")]
        if std::env::var_os("RAGGIO_TEST_NAMED_TEMP").is_none() {
            if let Some(file) = unnamed(dir)? {
                return Ok(Staging::Unnamed(file));
            }
        }
        drop(named(dir)?);
        Ok(Staging::Named)
    }

    /// Whether the file has no name (the `O_TMPFILE` path).
    #[cfg(test)]
    pub fn is_unnamed(&self) -> bool {
        !matches!(self, Staging::Named)
    }

    /// Writes `bytes` with permissions `mode` (Unix), syncs them, and puts them in
    /// place as `path` in `dir`: readers see the old file or the whole new one.
    pub fn commit(
        self,
        dir: &Path,
        path: &Path,
        mode: u32,
        bytes: &[u8],
    ) -> Result<(), WriteError> {
        match self {
            #[cfg(target_os = "linux")]
            Staging::Unnamed(mut file) => {
                fill(&mut file, mode, bytes)?;
                test_pause()?;
                linux::place(&file, dir, path)?;
            }
            Staging::Named => {
                let mut tmp = named(dir)?;
                fill(tmp.as_file_mut(), mode, bytes)?;
                test_pause()?;
                // Dropping `tmp` on any error or interruption above removes it.
                tmp.persist(path).map_err(|e| e.error)?;
            }
        }
        Ok(())
    }
}

/// Writes, sets the mode and syncs, looking at the interrupt flag between chunks.
fn fill(file: &mut File, mode: u32, bytes: &[u8]) -> Result<(), WriteError> {
    for chunk in bytes.chunks(CHUNK) {
        interrupted()?;
        file.write_all(chunk)?;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        file.set_permissions(std::fs::Permissions::from_mode(mode))?;
    }
    #[cfg(not(unix))]
    let _ = mode;
    file.sync_all()?;
    interrupted()
}

fn interrupted() -> Result<(), WriteError> {
    match interrupt::pending() {
        Some(signal) => Err(WriteError::Interrupted(signal)),
        None => Ok(()),
    }
}

/// A named temporary file in `dir`, private (0600) until [`fill`] sets the image's mode.
/// Made by `make_in` rather than `tempfile_in`, whose errors name the random file that
/// was never created: the caller names the directory.
fn named(dir: &Path) -> io::Result<tempfile::NamedTempFile> {
    tempfile::Builder::new()
        .prefix(".raggio-")
        .suffix(".tmp")
        .make_in(dir, |name| {
            let mut options = std::fs::OpenOptions::new();
            options.write(true).create_new(true);
            #[cfg(unix)]
            std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
            options.open(name)
        })
}

/// See the module documentation: the test-only pause before the file is put in place.
fn test_pause() -> Result<(), WriteError> {
    let Some(until) = std::env::var_os("RAGGIO_TEST_PAUSE_UNTIL") else {
        return Ok(());
    };
    let _ = crate::stream::err("raggio: test pause\n");
    let start = Instant::now();
    while !Path::new(&until).exists() && start.elapsed() < PAUSE_LIMIT {
        interrupted()?;
        std::thread::sleep(Duration::from_millis(5));
    }
    interrupted()
}

#[cfg(target_os = "linux")]
use linux::unnamed;

#[cfg(target_os = "linux")]
mod linux {
    use rustix::fs::{AtFlags, Mode, OFlags, CWD};
    use rustix::io::Errno;
    use std::fs::File;
    use std::io;
    use std::os::fd::AsRawFd;
    use std::path::Path;

    /// An unnamed file in `dir`, or `None` where `O_TMPFILE` is not supported there.
    pub fn unnamed(dir: &Path) -> io::Result<Option<File>> {
        let flags = OFlags::TMPFILE | OFlags::WRONLY | OFlags::CLOEXEC;
        match rustix::fs::open(dir, flags, Mode::from_raw_mode(0o600)) {
            Ok(fd) => Ok(Some(File::from(fd))),
            // open(2): EOPNOTSUPP where the file system lacks O_TMPFILE; EISDIR where the
            // kernel predates it (it reads the flag as O_DIRECTORY); EINVAL for flags it
            // does not know.
            Err(Errno::OPNOTSUPP | Errno::ISDIR | Errno::INVAL) => Ok(None),
            Err(e) => Err(e.into()),
        }
    }

    /// Gives the unnamed `file` the name `path`, replacing what is there.
    pub fn place(file: &File, dir: &Path, path: &Path) -> io::Result<()> {
        match link(file, path) {
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            done => return done,
        }
        // `make_in` retries with another random name when one is taken, and removes the
        // name again if `persist` fails.
        let tmp = tempfile::Builder::new()
            .prefix(".raggio-")
            .suffix(".tmp")
            .make_in(dir, |name| link(file, name))?;
        tmp.persist(path).map_err(|e| e.error)?;
        Ok(())
    }

    /// `linkat` of an open file to `to` (it fails with `AlreadyExists` if `to` exists).
    fn link(file: &File, to: &Path) -> io::Result<()> {
        let proc = format!("/proc/self/fd/{}", file.as_raw_fd());
        match rustix::fs::linkat(CWD, proc.as_str(), CWD, to, AtFlags::SYMLINK_FOLLOW) {
            // Without /proc, the AT_EMPTY_PATH form: it needs CAP_DAC_READ_SEARCH.
            Err(Errno::NOENT) if !Path::new("/proc/self/fd").is_dir() => {
                rustix::fs::linkat(file, "", CWD, to, AtFlags::EMPTY_PATH).map_err(Into::into)
            }
            r => r.map_err(Into::into),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> tempfile::TempDir {
        tempfile::tempdir().expect("a temporary directory")
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_new_file_and_a_replaced_one_leave_only_the_target() {
        let d = dir();
        let out = d.path().join("out.png");
        Staging::open(d.path())
            .unwrap()
            .commit(d.path(), &out, 0o644, b"first")
            .unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"first");
        Staging::open(d.path())
            .unwrap()
            .commit(d.path(), &out, 0o644, b"second")
            .unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"second");
        assert_eq!(names(d.path()), ["out.png"]);
    }

    /// An unnamed file is where the system supports it: on Linux's tmpfs and ext4, and
    /// it adds no entry to the directory before it is committed.
    #[cfg(target_os = "linux")]
    #[test]
    fn an_open_staging_file_has_no_name() {
        let d = dir();
        let s = Staging::open(d.path()).unwrap();
        assert!(
            s.is_unnamed(),
            "O_TMPFILE is not supported in {:?}",
            d.path()
        );
        assert!(names(d.path()).is_empty());
        drop(s);
        assert!(names(d.path()).is_empty());
    }

    #[test]
    fn an_unwritable_directory_fails_at_open() {
        let d = dir();
        let missing = d.path().join("missing");
        assert!(Staging::open(&missing).is_err());
    }
}
