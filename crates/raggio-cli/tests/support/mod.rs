//! What the tests of standard streams and output safety share: running `raggio` with
//! chosen standard streams, directory and environment, and looking at directories.

#![allow(dead_code)] // Each test file uses its own part.

use std::ffi::OsStr;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::thread;
use std::time::{Duration, Instant};
use tempfile::TempDir;

/// Longer than any run here takes in a debug build, so that a hang fails the test
/// instead of stalling it.
pub const TIMEOUT: Duration = Duration::from_secs(120);

pub const PNG_MAGIC: &[u8] = b"\x89PNG\r\n\x1a\n";
pub const PFM_MAGIC: &[u8] = b"PF\n";

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the repository root")
}

pub fn seed_scene(name: &str) -> PathBuf {
    repo().join("scenes/seed").join(name)
}

/// A fresh directory in the target directory.
pub fn tmp() -> TempDir {
    tempfile::Builder::new()
        .prefix("cli-")
        .tempdir_in(env!("CARGO_TARGET_TMPDIR"))
        .expect("cannot create a temporary directory")
}

/// The names in `dir`, sorted.
pub fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("cannot list the directory")
        .map(|e| {
            e.expect("directory entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}

/// `raggio ARGS` with standard input closed and the other two streams as given.
pub fn command<S: AsRef<OsStr>>(args: &[S]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_raggio"));
    c.args(args).stdin(Stdio::null());
    c
}

/// How a run ended and what it wrote to the streams that were piped.
pub struct Run {
    pub status: ExitStatus,
    pub stdout: Vec<u8>,
    pub stderr: Vec<u8>,
}

impl Run {
    pub fn code(&self) -> Option<i32> {
        self.status.code()
    }
    pub fn stderr(&self) -> String {
        String::from_utf8_lossy(&self.stderr).into_owned()
    }
    pub fn stdout(&self) -> String {
        String::from_utf8_lossy(&self.stdout).into_owned()
    }
    pub fn describe(&self) -> String {
        format!(
            "{}\n--- stdout\n{}--- stderr\n{}---",
            self.status,
            self.stdout(),
            self.stderr()
        )
    }
}

/// Spawns `command`, reads whatever of stdout and stderr is piped, and waits for it,
/// killing it (and failing) if it outlives [`TIMEOUT`].
pub fn exec(mut command: Command) -> Run {
    let child = command.spawn().expect("cannot start raggio");
    finish(child)
}

/// Reads the piped streams of `child` to their end and waits for it.
pub fn finish(mut child: Child) -> Run {
    let drain = |r: Option<Box<dyn Read + Send>>| {
        thread::spawn(move || {
            let mut s = Vec::new();
            if let Some(mut r) = r {
                r.read_to_end(&mut s).expect("cannot read output");
            }
            s
        })
    };
    let out = drain(
        child
            .stdout
            .take()
            .map(|s| Box::new(s) as Box<dyn Read + Send>),
    );
    let err = drain(
        child
            .stderr
            .take()
            .map(|s| Box::new(s) as Box<dyn Read + Send>),
    );
    let status = wait(&mut child, TIMEOUT);
    Run {
        status,
        stdout: out.join().expect("reader thread"),
        stderr: err.join().expect("reader thread"),
    }
}

/// Waits for `child` for at most `limit`, killing it and failing after that.
pub fn wait(child: &mut Child, limit: Duration) -> ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("cannot wait for raggio") {
            return status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("raggio did not finish in {limit:?}");
        }
        thread::sleep(Duration::from_millis(5));
    }
}

/// Checks that `run` is an ordinary failure: exit code 2, one `error: ` line on stderr
/// that contains every needle, no panic.
pub fn assert_failure(what: &str, run: &Run, needles: &[&str]) {
    let err = run.stderr();
    let ok = run.code() == Some(2)
        && err.starts_with("error: ")
        && err.lines().count() == 1
        && !err.contains("panicked")
        && needles.iter().all(|n| err.contains(n));
    assert!(ok, "{what}: wanted {needles:?}\n{}", run.describe());
}
