//! The output image: checked completely before any work is done, and written so that it
//! is never half-written and never one of the render's inputs.

use crate::staging::{Staging, WriteError};
use crate::{Failure, Stop};
use raggio::film::ImageFormat;
use std::io::{self, IsTerminal};
use std::path::{Path, PathBuf};

/// Where an image goes: its format, the existing, writable directory it is written in,
/// and the temporary file it is written to first.
pub struct Target {
    pub path: PathBuf,
    pub format: ImageFormat,
    dir: PathBuf,
    staging: Staging,
}

/// Where `--output` sends the image: a file, or standard output (`-o -`).
pub enum Output {
    /// A file, written through a temporary file.
    File(Target),
    /// Standard output, written in one piece once the image is encoded.
    Stdout(ImageFormat),
}

impl Output {
    /// Checks `--output` and `--format` before any work is done: `-` is standard output
    /// (in `format`, PNG by default; not a terminal); `DIR/` (ending in `/`, or `.`,
    /// `..`) for an existing directory is `DIR/STEM.EXT`, `STEM` the scene's and `EXT`
    /// the format's; anything else is a file whose extension must agree with `format`.
    pub fn new(path: &Path, format: Option<ImageFormat>, stem: &str) -> Result<Output, Failure> {
        if path.as_os_str() == "-" {
            if io::stdout().is_terminal() {
                return Err(Failure(
                    "--output -: standard output is a terminal, where an image is garbage;                      redirect it to a file or a pipe"
                        .to_owned(),
                ));
            }
            return Ok(Output::Stdout(format.unwrap_or(ImageFormat::Png)));
        }
        if !names_a_file(path) && std::fs::metadata(path).is_ok_and(|m| m.is_dir()) {
            let format = format.unwrap_or(ImageFormat::Png);
            let file = path.join(format!("{stem}.{}", format.extension()));
            return Target::new(&file).map(Output::File);
        }
        let target = Target::new(path)?;
        if let Some(f) = format {
            if f != target.format {
                return Err(Failure(format!(
                    "--output {}: its extension says {}, --format says {}; make them agree",
                    path.display(),
                    target.format.name(),
                    f.name()
                )));
            }
        }
        Ok(Output::File(target))
    }

    /// Refuses an output that is one of `inputs` ([`Target::refuse_inputs`]); for
    /// standard output, when it is redirected to one of them (`>> mesh.ply`).
    pub fn refuse_inputs<I>(&self, inputs: I) -> Result<(), Failure>
    where
        I: IntoIterator,
        I::Item: AsRef<Path>,
    {
        match self {
            Output::File(t) => t.refuse_inputs(inputs),
            Output::Stdout(_) => {
                let Some(out) = stdout_identity() else {
                    return Ok(());
                };
                for input in inputs {
                    let input = input.as_ref();
                    if identity(input).as_ref() == Some(&out) {
                        return Err(Failure(format!(
                            "--output -: standard output is {}, which this render reads; \
                             redirect it elsewhere",
                            input.display()
                        )));
                    }
                }
                Ok(())
            }
        }
    }

    /// The image format.
    pub fn format(&self) -> ImageFormat {
        match self {
            Output::File(t) => t.format,
            Output::Stdout(f) => *f,
        }
    }
}

impl Target {
    /// Checks the output path before any work is done, so that a mistake in it costs no
    /// render: a file name (not a directory, no trailing `/`), a known extension, an
    /// existing directory in which a file can be created (by creating the temporary
    /// file the image will be written to: the real test, where permission bits, a
    /// read-only mount or a full quota would each answer differently).
    pub fn new(path: &Path) -> Result<Target, Failure> {
        let shown = path.display();
        let fail = |what: String| Failure(format!("--output {shown}: {what}"));
        if !names_a_file(path) {
            return Err(fail(
                "is not a file name (it ends with `/`, `.` or `..`) nor an existing directory"
                    .to_owned(),
            ));
        }
        let format = ImageFormat::from_path(path).ok_or_else(|| {
            let ext = path.extension().map_or("no extension".to_owned(), |e| {
                format!("`.{}`", e.to_string_lossy())
            });
            fail(format!(
                "unknown image format ({ext}); use .png, .jpg, .pfm or .exr"
            ))
        })?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        match std::fs::metadata(&dir) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => {
                return Err(fail(format!("{} is not a directory", dir.display())));
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return Err(fail(format!("directory {} does not exist", dir.display())));
            }
            Err(e) => return Err(fail(format!("cannot use directory {}: {e}", dir.display()))),
        }
        // `metadata` follows a symbolic link: a link to a directory is refused too. A link
        // to a file, or a dangling one, is replaced by the image (the rename replaces the
        // directory entry, as every atomic writer does), never written through, so a link
        // planted at OUT cannot redirect the write.
        if std::fs::metadata(path).is_ok_and(|m| m.is_dir()) {
            return Err(fail(format!(
                "is a directory (`{shown}/` writes the image in it)"
            )));
        }
        let staging = Staging::open(&dir)
            .map_err(|e| fail(format!("cannot create a file in {}: {e}", dir.display())))?;
        Ok(Target {
            path: path.to_path_buf(),
            format,
            dir,
            staging,
        })
    }

    /// Refuses a target that is one of `inputs`, the files the render reads (the scene
    /// before loading, every file the load read after it): the same file, however it is
    /// named (`./x` and `x`, a symbolic link, a hard link). Under its own name the input
    /// would be replaced by the image; under a link, that name would become the image
    /// while the input lived on under its other names: a mistake either way. An input that does not exist cannot be OUT.
    pub fn refuse_inputs<I>(&self, inputs: I) -> Result<(), Failure>
    where
        I: IntoIterator,
        I::Item: AsRef<Path>,
    {
        let Some(out) = identity(&self.path) else {
            return Ok(());
        };
        for input in inputs {
            let input = input.as_ref();
            if identity(input).as_ref() == Some(&out) {
                return Err(Failure(format!(
                    "--output {}: is the same file as {}, which this render reads; \
                     choose another output",
                    self.path.display(),
                    input.display()
                )));
            }
        }
        Ok(())
    }

    /// Writes `bytes` through the temporary file and puts it in place as the target:
    /// readers see the old file or the whole new one, never a part. A SIGINT or SIGTERM
    /// meanwhile leaves the target as it was and no temporary file.
    pub fn write(self, bytes: &[u8]) -> Result<(), Stop> {
        put_in_place(self.staging, &self.dir, &self.path, bytes)
    }
}

/// Whether `path`'s last component, as written, is its file name: `x.png/`, `x.png/.`
/// and `..` are not (`Path` would quietly drop the trailing `/` and `.`, and the write
/// would fail only after the render).
fn names_a_file(path: &Path) -> bool {
    let Some(name) = path.file_name() else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        path.as_os_str().as_bytes().ends_with(name.as_bytes())
    }
    #[cfg(not(unix))]
    {
        let (p, n) = (path.to_string_lossy(), name.to_string_lossy());
        p.ends_with(&*n)
    }
}

/// What makes two names the same file: device and inode on Unix (through symbolic
/// links; hard links share them), the canonical path elsewhere. `None` if `path` does
/// not exist.
#[cfg(unix)]
fn identity(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

#[cfg(not(unix))]
fn identity(path: &Path) -> Option<PathBuf> {
    std::fs::canonicalize(path).ok()
}

/// The identity of the file standard output is ([`identity`]), if it is one.
#[cfg(unix)]
fn stdout_identity() -> Option<(u64, u64)> {
    let st = rustix::fs::fstat(io::stdout()).ok()?;
    Some((st.st_dev as u64, st.st_ino as u64))
}

#[cfg(not(unix))]
fn stdout_identity() -> Option<PathBuf> {
    None
}

/// Writes `bytes` through `staging` (a temporary file in `dir`) and puts them in place
/// at `path`: readers see the old file or the whole new one, never a part, and a SIGINT
/// or SIGTERM meanwhile leaves `path` as it was and no temporary file. The file gets the
/// permissions of the one it replaces, or the usual 0644 when it is new (a temporary
/// file is private, 0600). For the image and `explain`'s SVG alike.
pub fn put_in_place(staging: Staging, dir: &Path, path: &Path, bytes: &[u8]) -> Result<(), Stop> {
    #[cfg(unix)]
    let mode = {
        use std::os::unix::fs::PermissionsExt;
        std::fs::metadata(path).map_or(0o644, |m| m.permissions().mode() & 0o7777)
    };
    #[cfg(not(unix))]
    let mode = 0o644;
    staging.commit(dir, path, mode, bytes).map_err(|e| match e {
        WriteError::Interrupted(signal) => Stop::Signal(signal),
        WriteError::Io(e) => {
            Stop::Failure(Failure(format!("cannot write {}: {e}", path.display())))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_last_component_as_written_names_a_file() {
        for p in ["x.png", "./x.png", "a/b/x.png", "/x.png", "a/./x.png"] {
            assert!(names_a_file(Path::new(p)), "{p}");
        }
        for p in ["x.png/", "x.png//", "x.png/.", "a/..", "..", ".", "/", ""] {
            assert!(!names_a_file(Path::new(p)), "{p}");
        }
    }

    #[test]
    fn the_same_file_under_other_names_is_refused() {
        let d = tempfile::tempdir().unwrap();
        let scene = d.path().join("scene.png");
        std::fs::write(&scene, "[image]\n").unwrap();
        let target = Target::new(&scene).unwrap();
        let dotted = d.path().join(".").join("scene.png");
        let hard = d.path().join("hard.toml");
        std::fs::hard_link(&scene, &hard).unwrap();
        #[cfg(unix)]
        let soft = {
            let s = d.path().join("soft.toml");
            std::os::unix::fs::symlink("scene.png", &s).unwrap();
            s
        };
        #[cfg(not(unix))]
        let soft = scene.clone();
        for input in [&scene, &dotted, &hard, &soft] {
            let e = target.refuse_inputs([input]).expect_err("refused");
            assert!(e.0.contains("which this render reads"), "{}", e.0);
        }
        let other = d.path().join("other.toml");
        std::fs::write(&other, "[image]\n").unwrap();
        let missing = d.path().join("missing.toml");
        assert!(target.refuse_inputs([&other, &missing]).is_ok());
        // A target that does not exist yet is no input.
        let new = Target::new(&d.path().join("new.png")).unwrap();
        assert!(new.refuse_inputs([&scene, &missing]).is_ok());
    }
}
