//! The fuzz targets' shared code: [`harness`] (what each target does with an input) and
//! the per-process directory the file-based targets write their inputs into.

pub mod harness;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A directory of this process's own, made on first use: `$RAGGIO_FUZZ_DIR/PID` (set by
/// `fuzz/run.sh`, which removes it afterwards), else under `/dev/shm` where it exists
/// (no disk writes per execution), else under the system's temporary directory. One per
/// process, because the harness writes fixed file names and libFuzzer's `-fork`/`-jobs`
/// run several processes at once.
pub fn process_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let root = match std::env::var_os("RAGGIO_FUZZ_DIR") {
            Some(d) => PathBuf::from(d),
            None if Path::new("/dev/shm").is_dir() => PathBuf::from("/dev/shm/raggio-fuzz"),
            None => std::env::temp_dir().join("raggio-fuzz"),
        };
        let dir = root.join(std::process::id().to_string());
        std::fs::create_dir_all(&dir).expect("cannot create the fuzz directory");
        dir
    })
}
