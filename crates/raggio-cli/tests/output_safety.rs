//! OUT is never an input, is checked before any work, and is never left half-written
//! or accompanied by a stray temporary file, even when a signal comes during the write.
//!
//! The write tests use two test-only environment variables of `raggio` (documented in
//! src/staging.rs): `RAGGIO_TEST_PAUSE_UNTIL=FILE` holds the write after the image is in
//! its temporary file and before it is put in place, and `RAGGIO_TEST_NAMED_TEMP=1`
//! takes the named temporary file where `O_TMPFILE` would be used.

mod support;

use std::ffi::OsString;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Stdio};
use std::sync::mpsc;
use std::time::Duration;
use support::*;

/// The scene as a TOML file named like an image, `scene.png`, with the other names
/// of it a user could give: a hard link and a symbolic link.
fn scene_dir() -> tempfile::TempDir {
    let dir = tmp();
    let scene = dir.path().join("scene.png");
    std::fs::copy(seed_scene("single-sphere.toml"), &scene).unwrap();
    std::fs::hard_link(&scene, dir.path().join("hard.png")).unwrap();
    std::os::unix::fs::symlink("scene.png", dir.path().join("soft.png")).unwrap();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    dir
}

#[test]
fn the_scene_is_refused_as_out_under_any_name() {
    let dir = scene_dir();
    let original = std::fs::read(dir.path().join("scene.png")).unwrap();
    let before = listing(dir.path());
    let abs = dir.path().join("scene.png").into_os_string();
    let cases: &[(OsString, OsString)] = &[
        ("scene.png".into(), "scene.png".into()),
        ("scene.png".into(), "./scene.png".into()),
        ("./scene.png".into(), "sub/../scene.png".into()),
        (abs.clone(), "scene.png".into()),
        ("scene.png".into(), abs),
        ("scene.png".into(), "hard.png".into()),
        ("hard.png".into(), "scene.png".into()),
        ("scene.png".into(), "soft.png".into()),
        ("soft.png".into(), "scene.png".into()),
    ];
    for (scene, out) in cases {
        let mut c = command(&["render".as_ref(), scene.as_os_str(), "-o".as_ref(), out]);
        c.current_dir(dir.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        let run = exec(c);
        let what = format!("render {scene:?} -o {out:?}");
        assert_failure(&what, &run, &["--output", "which this render reads"]);
        assert_eq!(
            std::fs::read(dir.path().join("scene.png")).unwrap(),
            original,
            "{what}"
        );
        assert_eq!(listing(dir.path()), before, "{what}");
    }
}

/// Every mistake in OUT is found before the scene is loaded: the scene here does not
/// exist, so a check made after loading would report that instead. The same holds
/// for `--width` and `--height` that make the image too large, and each message names
/// the flags.
#[test]
fn out_and_the_resolution_flags_are_checked_before_the_scene_loads() {
    let dir = tmp();
    std::fs::write(dir.path().join("file.txt"), "").unwrap();
    std::os::unix::fs::symlink("sub", dir.path().join("dirlink.png")).unwrap();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    let cases: &[(&[&str], &[&str])] = &[
        (&["-o", "x.png/"], &["--output x.png/", "not a file name"]),
        (&["-o", "x.png//"], &["not a file name"]),
        (&["-o", "x.png/."], &["not a file name"]),
        (&["-o", "nodir/.."], &["not a file name"]),
        (&["-o", "nodir/x.png"], &["directory nodir does not exist"]),
        (&["-o", "file.txt/x.png"], &["file.txt is not a directory"]),
        (&["-o", "sub"], &["unknown image format"]),
        (&["-o", "dirlink.png"], &["is a directory"]),
        // No file can be created in /proc, whoever runs the test (root included).
        (&["-o", "/proc/x.png"], &["cannot create a file in /proc"]),
        (
            &["-o", "x.png", "--width", "100000", "--height", "100000"],
            &[
                "--width 100000 --height 100000",
                "too large",
                "100000×100000",
            ],
        ),
        (
            &["-o", "x.png", "--width", "300000000"],
            &["--width 300000000", "too large"],
        ),
        (
            &["-o", "x.png", "--height", "300000000"],
            &["--height 300000000", "too large"],
        ),
    ];
    let before = listing(dir.path());
    for (args, needles) in cases {
        let mut full = vec!["render", "missing.toml"];
        full.extend_from_slice(args);
        let mut c = command(&full);
        c.current_dir(dir.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        let run = exec(c);
        let what = format!("raggio {}", full.join(" "));
        assert_failure(&what, &run, needles);
        assert!(
            !run.stderr().contains("missing.toml"),
            "{what}: the scene was loaded first"
        );
        assert_eq!(listing(dir.path()), before, "{what}");
    }
}

/// A film wider than the view plane (a stereo pair) that the flags make too large is
/// reported after loading, naming the flags.
#[test]
fn flags_that_make_the_film_too_large_are_named() {
    let dir = tmp();
    let run = exec({
        let mut c = command(&[
            "render".as_ref(),
            repo().join("scenes/book/cameras-stereo.toml").as_os_str(),
            "-o".as_ref(),
            dir.path().join("x.png").as_os_str(),
            "--width".as_ref(),
            "16384".as_ref(),
            "--height".as_ref(),
            "16384".as_ref(),
        ]);
        c.stdout(Stdio::piped()).stderr(Stdio::piped());
        c
    });
    assert_failure(
        "stereo at 16384×16384",
        &run,
        &[
            "--width 16384 --height 16384",
            "too large",
            "the film would be",
        ],
    );
    assert!(listing(dir.path()).is_empty());
}

/// A symbolic link at OUT, dangling or not, is replaced by the image and never written
/// through: a link planted at OUT cannot redirect the write (the old code's rename did
/// the same; this keeps it so).
#[test]
fn a_symbolic_link_at_out_is_replaced_not_followed() {
    let dir = tmp();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, b"keep me").unwrap();
    for (link, to) in [
        ("planted.pfm", "victim.txt"),
        ("dangling.pfm", "nowhere.pfm"),
    ] {
        let out = dir.path().join(link);
        std::os::unix::fs::symlink(to, &out).unwrap();
        let run = exec({
            let mut c = command(&[
                "render".as_ref(),
                seed_scene("single-sphere.toml").as_os_str(),
                "-o".as_ref(),
                out.as_os_str(),
                "--quiet".as_ref(),
            ]);
            c.stdout(Stdio::piped()).stderr(Stdio::piped());
            c
        });
        assert_eq!(run.code(), Some(0), "{link}: {}", run.describe());
        let meta = std::fs::symlink_metadata(&out).unwrap();
        assert!(meta.is_file(), "{link} is still a link");
        assert!(std::fs::read(&out).unwrap().starts_with(PFM_MAGIC));
    }
    assert_eq!(std::fs::read(&victim).unwrap(), b"keep me");
    assert_eq!(
        listing(dir.path()),
        ["dangling.pfm", "planted.pfm", "victim.txt"]
    );
}

/// What a write under test looks like.
struct Paused {
    child: Child,
    /// The file whose creation lets the write go on (outside the output directory).
    resume: tempfile::TempDir,
}

impl Paused {
    fn go_on(self) -> Run {
        std::fs::write(self.resume.path().join("go"), "").unwrap();
        finish(self.child)
    }
}

/// Starts `raggio render` of a small image to `out` and returns once it is paused with
/// the image in its temporary file, not yet in place.
fn paused_render(out: &Path, named: bool) -> Paused {
    let resume = tmp();
    let mut c = command(&[
        "render".as_ref(),
        seed_scene("single-sphere.toml").as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--width".as_ref(),
        "32".as_ref(),
        "--quiet".as_ref(),
    ]);
    c.env("RAGGIO_TEST_PAUSE_UNTIL", resume.path().join("go"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if named {
        c.env("RAGGIO_TEST_NAMED_TEMP", "1");
    }
    let mut child = c.spawn().expect("cannot start raggio");
    let stderr = child.stderr.take().expect("piped stderr");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            if line == "raggio: test pause" {
                let _ = tx.send(());
            }
        }
    });
    if rx.recv_timeout(TIMEOUT).is_err() {
        let _ = child.kill();
        let _ = child.wait();
        panic!(
            "raggio never paused before putting {} in place",
            out.display()
        );
    }
    Paused { child, resume }
}

fn temporaries(dir: &Path) -> Vec<String> {
    listing(dir)
        .into_iter()
        .filter(|n| n.starts_with(".raggio-"))
        .collect()
}

/// On Linux the image is written to a file without a name: while it is written, the
/// directory holds nothing new, so no signal, not even SIGKILL, can leave a file.
#[cfg(target_os = "linux")]
#[test]
fn an_image_being_written_has_no_directory_entry() {
    for existing in [false, true] {
        let dir = tmp();
        let out = dir.path().join("out.pfm");
        if existing {
            std::fs::write(&out, b"old").unwrap();
        }
        let before = listing(dir.path());
        let paused = paused_render(&out, false);
        assert_eq!(listing(dir.path()), before, "existing OUT: {existing}");
        if existing {
            assert_eq!(std::fs::read(&out).unwrap(), b"old");
        }
        let run = paused.go_on();
        assert_eq!(run.code(), Some(0), "{}", run.describe());
        assert_eq!(listing(dir.path()), ["out.pfm"]);
        assert!(std::fs::read(&out).unwrap().starts_with(PFM_MAGIC));
    }
}

/// SIGKILL during the write of a new image leaves nothing at all (the unnamed file
/// goes with the process).
#[cfg(target_os = "linux")]
#[test]
fn sigkill_during_the_write_of_a_new_image_leaves_nothing() {
    let dir = tmp();
    let out = dir.path().join("out.exr");
    let mut paused = paused_render(&out, false);
    paused.child.kill().unwrap();
    let status = wait(&mut paused.child, TIMEOUT);
    assert!(!status.success());
    assert!(listing(dir.path()).is_empty(), "{:?}", listing(dir.path()));
}

/// SIGINT or SIGTERM during the write (unnamed or named temporary file, new or
/// existing OUT) leaves OUT as it was and no temporary file, and the process dies of
/// the signal, as the shell expects (it shows 130 or 143).
#[test]
fn sigint_and_sigterm_during_the_write_leave_out_as_it_was() {
    use rustix::process::{kill_process, Pid, Signal};
    use std::os::unix::process::ExitStatusExt;
    for signal in [Signal::INT, Signal::TERM] {
        for named in [false, true] {
            if !named && !cfg!(target_os = "linux") {
                continue;
            }
            for existing in [false, true] {
                let what =
                    format!("{signal:?}, named temporary: {named}, existing OUT: {existing}");
                let dir = tmp();
                let out = dir.path().join("out.pfm");
                if existing {
                    std::fs::write(&out, b"old").unwrap();
                }
                let before = listing(dir.path());
                let mut paused = paused_render(&out, named);
                // The named file is there while the write is held, so the signal comes
                // while there is something to clean up.
                assert_eq!(temporaries(dir.path()).len(), usize::from(named), "{what}");
                kill_process(Pid::from_child(&paused.child), signal).unwrap();
                let status = wait(&mut paused.child, TIMEOUT);
                assert_eq!(status.signal(), Some(signal.as_raw()), "{what}: {status}");
                assert_eq!(listing(dir.path()), before, "{what}");
                if existing {
                    assert_eq!(std::fs::read(&out).unwrap(), b"old", "{what}");
                }
            }
        }
    }
}

/// SIGINT during the render cancels it promptly: nothing is written, and the process
/// dies of the signal. The render asked for would take far longer than the wait.
#[test]
fn sigint_during_the_render_stops_it_promptly() {
    use rustix::process::{kill_process, Pid, Signal};
    use std::os::unix::process::ExitStatusExt;
    let dir = tmp();
    let out = dir.path().join("big.png");
    let mut child = command(&[
        "render".as_ref(),
        seed_scene("multiple-objects-lit.toml").as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--width".as_ref(),
        "4000".as_ref(),
        "--samples".as_ref(),
        "256".as_ref(),
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::piped())
    .spawn()
    .expect("cannot start raggio");
    // Enough for the small scene to load and the render to start.
    std::thread::sleep(Duration::from_millis(500));
    kill_process(Pid::from_child(&child), Signal::INT).unwrap();
    let status = wait(&mut child, Duration::from_secs(20));
    assert_eq!(status.signal(), Some(Signal::INT.as_raw()), "{status}");
    assert!(listing(dir.path()).is_empty(), "{:?}", listing(dir.path()));
}
