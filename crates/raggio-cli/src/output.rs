//! Writing an image so that the target is never half-written.

use crate::Failure;
use raggio::film::ImageFormat;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Where an image goes: its format and the existing directory it is written in.
pub struct Target {
    pub path: PathBuf,
    pub format: ImageFormat,
    dir: PathBuf,
}

impl Target {
    /// Checks the output path before any work is done: a known extension and an existing
    /// directory.
    pub fn new(path: &Path) -> Result<Target, Failure> {
        let shown = path.display();
        let format = ImageFormat::from_path(path).ok_or_else(|| {
            let ext = path.extension().map_or("no extension".to_owned(), |e| {
                format!("`.{}`", e.to_string_lossy())
            });
            Failure(format!(
                "--output {shown}: unknown image format ({ext}); use .png, .pfm or .exr"
            ))
        })?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(Failure(format!(
                "--output {shown}: directory {} does not exist",
                dir.display()
            )));
        }
        if path.is_dir() {
            return Err(Failure(format!("--output {shown}: is a directory")));
        }
        Ok(Target {
            path: path.to_path_buf(),
            format,
            dir,
        })
    }

    /// Writes `bytes` to a temporary file in the target's directory, then renames it onto
    /// the target: readers see the old file or the whole new one, never a part.
    pub fn write(&self, bytes: &[u8]) -> Result<(), Failure> {
        let fail =
            |e: std::io::Error| Failure(format!("cannot write {}: {e}", self.path.display()));
        let mut tmp = tempfile::Builder::new()
            .prefix(".raggio-")
            .suffix(".tmp")
            .tempfile_in(&self.dir)
            .map_err(fail)?;
        tmp.write_all(bytes).map_err(fail)?;
        // Temporary files are private (0600); an image should get the permissions of the
        // file it replaces, or the usual 0644 when it is new.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode =
                std::fs::metadata(&self.path).map_or(0o644, |m| m.permissions().mode() & 0o7777);
            std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(mode))
                .map_err(fail)?;
        }
        tmp.as_file().sync_all().map_err(fail)?;
        tmp.persist(&self.path).map_err(|e| fail(e.error))?;
        Ok(())
    }
}
