//! Hostile inputs under a memory limit (issue 12, family 1): run under
//! `ulimit -v 2000000` (a 2 GB address space), every one ends with `error: …` and exit
//! code 2, never an abort; and the budgets' flags raise them.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_raggio");

/// The exit code and stderr of `raggio ARGS` run in `dir` under a 2 GB address-space
/// limit, killed after 60 s; `None` when there is no `sh` to set the limit.
fn limited(dir: &Path, args: &str) -> Option<(Option<i32>, String)> {
    limited_to(dir, 2_000_000, args)
}

/// [`limited`] under an address-space limit of `kb` KiB.
fn limited_to(dir: &Path, kb: u64, args: &str) -> Option<(Option<i32>, String)> {
    let script = format!("ulimit -v {kb} && exec \"{BIN}\" {args}");
    let mut child = match Command::new("sh")
        .arg("-c")
        .arg(script)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
    {
        Ok(c) => c,
        Err(e) => {
            eprintln!("skipped: cannot run sh: {e}");
            return None;
        }
    };
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("raggio {args} did not end within 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    Some((
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    ))
}

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) {
    std::fs::write(dir.join(name), bytes).unwrap();
}

const SPHERE: &str = "[[objects]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\n";

/// Asserts that `raggio ARGS` under the limit fails cleanly with a message containing
/// `expected`.
fn fails_cleanly(dir: &Path, args: &str, expected: &str) {
    fails_cleanly_within(dir, 2_000_000, args, expected);
}

/// [`fails_cleanly`] under an address-space limit of `kb` KiB.
fn fails_cleanly_within(dir: &Path, kb: u64, args: &str, expected: &str) {
    let Some((code, err)) = limited_to(dir, kb, args) else {
        return;
    };
    assert_eq!(code, Some(2), "raggio {args}: {err}");
    assert!(err.starts_with("error: "), "raggio {args}: {err}");
    assert_eq!(err.lines().count(), 1, "raggio {args}: {err}");
    assert!(err.contains(expected), "raggio {args}: {err}");
}

#[test]
fn a_film_that_does_not_fit_is_an_out_of_memory_error_not_too_large() {
    let dir = tempfile::tempdir().unwrap();
    // 2²⁸ pixels, the largest image allowed: 3 GiB of film, more than the limit.
    let text = format!(
        "[image]\nwidth = 16384\nheight = 16384\n{SPHERE}material = {{ type = \"flat\", color = [1.0, 0.0, 0.0] }}\n"
    );
    write(dir.path(), "big.toml", text);
    fails_cleanly(
        dir.path(),
        "render big.toml -o big.png --threads 2 -q",
        "out of memory: a 16384×16384 image needs 3221225472 bytes",
    );
    let Some((_, err)) = limited(dir.path(), "render big.toml -o big.png --threads 2 -q") else {
        return;
    };
    assert!(!err.contains("too large"), "{err}");
}

#[test]
fn hostile_images_and_meshes_fail_cleanly_under_a_memory_limit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A 4×4 EXR from raggio itself, its header then claiming 65536 × 65536 pixels.
    write(
        d,
        "tiny.toml",
        format!("[image]\nwidth = 4\nheight = 4\n{SPHERE}material = {{ type = \"flat\", color = [1.0, 0.0, 0.0] }}\n"),
    );
    let ok = Command::new(BIN)
        .args(["render", "tiny.toml", "-o", "tiny.exr", "-q"])
        .current_dir(d)
        .status()
        .unwrap();
    assert!(ok.success());
    let mut exr = std::fs::read(d.join("tiny.exr")).unwrap();
    for name in [&b"dataWindow\0box2i\0"[..], b"displayWindow\0box2i\0"] {
        let at = exr.windows(name.len()).position(|w| w == name).unwrap() + name.len() + 4;
        for (i, v) in [0i32, 0, 65535, 65535].iter().enumerate() {
            exr[at + 4 * i..at + 4 * i + 4].copy_from_slice(&v.to_le_bytes());
        }
    }
    write(d, "huge.exr", exr);
    write(
        d,
        "env.toml",
        format!("[image]\nwidth = 4\nheight = 4\n[[lights]]\ntype = \"environment\"\nimage = \"huge.exr\"\n{SPHERE}material = {{ type = \"matte\" }}\n"),
    );
    write(
        d,
        "tex.toml",
        format!("[image]\nwidth = 4\nheight = 4\n{SPHERE}material = {{ type = \"matte\", color = {{ type = \"image\", file = \"huge.exr\" }} }}\n"),
    );
    for scene in ["env.toml", "tex.toml"] {
        fails_cleanly(
            d,
            &format!("render {scene} -o out.png -q"),
            "65536×65536 = 4294967296 texels, over the texel budget",
        );
        fails_cleanly(d, &format!("check {scene}"), "over the texel budget");
    }
    let mesh = |source: &str| {
        format!("[image]\nwidth = 4\nheight = 4\n[[objects]]\ntype = \"mesh\"\n{source}\nmaterial = {{ type = \"flat\", color = [1.0, 1.0, 1.0] }}\n")
    };
    write(d, "grid.toml", mesh("grid = [16777216, 1]"));
    fails_cleanly(d, "render grid.toml -o out.png -q", "nx·ny at most 2097152");
    write(d, "ico.toml", mesh("icosphere = 10"));
    fails_cleanly(d, "check ico.toml", "over the triangle budget");
    write(
        d,
        "huge.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n\
property float y\nproperty float z\nend_header\n",
    );
    write(d, "ply.toml", mesh("file = \"huge.ply\""));
    fails_cleanly(
        d,
        "check ply.toml",
        "4000000000 vertices, over the triangle budget",
    );
    // Within the budget, but not within the memory: a grid of 4.2M triangles is made
    // (its arrays are reserved fallibly), and its hierarchy, which the builder
    // allocates as it goes, would abort halfway under 700 MB; its peak is reserved
    // first, so the load fails cleanly instead.
    write(d, "grid-big.toml", mesh("grid = [2048, 1024]"));
    fails_cleanly_within(
        d,
        700_000,
        "check grid-big.toml",
        "out of memory: building the hierarchy of 4194304 triangles",
    );
    // The flags raise the budgets: the same icosphere is refused below its size and
    // accepted at it.
    write(d, "ico2.toml", mesh("icosphere = 2"));
    fails_cleanly(d, "check ico2.toml --max-triangles 319", "--max-triangles");
    let ok = Command::new(BIN)
        .args(["check", "ico2.toml", "--max-triangles", "320"])
        .current_dir(d)
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    // Raised above the claim, the EXR is read, and found truncated: still an error.
    fails_cleanly(
        d,
        "check env.toml --max-texels 4294967295",
        "over the texel budget",
    );
    fails_cleanly(d, "check env.toml --max-texels 5000000000", "huge.exr");
}

#[test]
fn a_ply_element_raggio_skips_takes_no_memory() {
    // Five million one-byte entries of an element raggio does not read, after a valid
    // triangle: a 5 MB file. Kept as a map per entry, they took over 500 MB.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let n = 5_000_000;
    let mut ply = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
element junk {n}\nproperty uchar a\nend_header\n"
    )
    .into_bytes();
    for c in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        ply.extend_from_slice(&c.to_le_bytes());
    }
    ply.push(3);
    for i in [0i32, 1, 2] {
        ply.extend_from_slice(&i.to_le_bytes());
    }
    ply.resize(ply.len() + n, 0);
    write(d, "junk.ply", ply);
    write(
        d,
        "junk.toml",
        "[image]\nwidth = 4\nheight = 4\n[[objects]]\ntype = \"mesh\"\nfile = \"junk.ply\"\n\
material = { type = \"flat\", color = [1.0, 1.0, 1.0] }\n",
    );
    let Some((code, err)) = limited_to(d, 400_000, "check junk.toml") else {
        return;
    };
    assert_eq!(code, Some(0), "{err}");
}

#[cfg(unix)]
#[test]
fn a_fifo_or_a_device_as_the_scene_ends_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let made = Command::new("mkfifo").arg(d.join("fifo.toml")).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.toml")).unwrap();
    fails_cleanly(d, "check fifo.toml", "not a regular file (a FIFO)");
    fails_cleanly(
        d,
        "check zero.toml",
        "not a regular file (a character device)",
    );
}
