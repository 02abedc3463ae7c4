//! Standard output and standard error that cannot be written: a full device
//! (`/dev/full`, where every write fails with ENOSPC) and a pipe whose reader is gone
//! (EPIPE). No run may panic (exit code 101): a closed pipe ends quietly with 0, any
//! other write error is 1, and a bad scene or argument stays 2 whatever stderr does.
//! And no message can forge a second line.

mod support;

use std::fs::File;
use std::process::Stdio;
use support::*;

fn full() -> Stdio {
    Stdio::from(
        File::options()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full"),
    )
}

/// The write end of a pipe whose read end is already closed: the first write to it
/// fails with EPIPE, however soon it comes.
fn closed_pipe() -> Stdio {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Stdio::from(writer)
}

fn check_scene() -> std::ffi::OsString {
    seed_scene("single-sphere.toml").into_os_string()
}

fn no_panic(what: &str, run: &Run) {
    assert!(
        run.code() != Some(101) && !run.stderr().contains("panicked"),
        "{what} panicked\n{}",
        run.describe()
    );
}

#[test]
fn check_to_a_full_stdout_is_exit_1_with_one_line_on_stderr() {
    let mut c = command(&["check".into(), check_scene()]);
    c.stdout(full()).stderr(Stdio::piped());
    let run = exec(c);
    no_panic("check > /dev/full", &run);
    assert_eq!(run.code(), Some(1), "{}", run.describe());
    let err = run.stderr();
    assert!(
        err.starts_with("error: cannot write to standard output: ") && err.lines().count() == 1,
        "{}",
        run.describe()
    );
}

#[test]
fn check_to_a_closed_pipe_ends_quietly() {
    let mut c = command(&["check".into(), check_scene()]);
    c.stdout(closed_pipe()).stderr(Stdio::piped());
    let run = exec(c);
    no_panic("check | head -c0", &run);
    assert_eq!(run.code(), Some(0), "{}", run.describe());
    assert_eq!(run.stderr(), "");
}

#[test]
fn help_and_version_to_a_full_stdout_are_exit_1_and_to_a_closed_pipe_0() {
    for args in [&["--help"][..], &["render", "--help"], &["--version"]] {
        let mut c = command(args);
        c.stdout(full()).stderr(Stdio::piped());
        let run = exec(c);
        assert_eq!(
            run.code(),
            Some(1),
            "{args:?} > /dev/full\n{}",
            run.describe()
        );
        let mut c = command(args);
        c.stdout(closed_pipe()).stderr(Stdio::piped());
        let run = exec(c);
        assert_eq!(
            run.code(),
            Some(0),
            "{args:?} | head -c0\n{}",
            run.describe()
        );
        assert_eq!(run.stderr(), "");
    }
}

/// The summary line goes to stderr: a full stderr is exit 1, a closed one 0; either
/// way the image, the point of the run, is written.
#[test]
fn render_with_stderr_unwritable_still_writes_the_image() {
    for (what, stderr, code) in [
        ("2>/dev/full", full(), 1),
        ("2>&1 | head -c0", closed_pipe(), 0),
    ] {
        let dir = tmp();
        let out = dir.path().join("out.png");
        let mut c = command(&[
            "render".into(),
            seed_scene("single-sphere.toml").into_os_string(),
            "-o".into(),
            out.clone().into_os_string(),
        ]);
        c.stdout(Stdio::piped()).stderr(stderr);
        let run = exec(c);
        no_panic(what, &run);
        assert_eq!(run.code(), Some(code), "render {what}\n{}", run.describe());
        assert!(std::fs::read(&out).unwrap().starts_with(PNG_MAGIC));
        assert_eq!(listing(dir.path()), ["out.png"]);
    }
}

/// A failure whose message cannot be written is still exit code 2: the code is all
/// that gets through.
#[test]
fn a_failure_is_exit_2_when_stderr_cannot_be_written() {
    let dir = tmp();
    let missing = dir.path().join("missing.toml").into_os_string();
    let out = dir.path().join("out.png").into_os_string();
    let cases: Vec<Vec<std::ffi::OsString>> = vec![
        vec!["check".into(), missing.clone()],
        vec!["render".into(), missing, "-o".into(), out],
        vec!["render".into(), check_scene(), "-o".into(), "x.gif".into()],
        vec!["--bogus".into()],
    ];
    for args in cases {
        for (what, stderr) in [("2>/dev/full", full()), ("closed stderr", closed_pipe())] {
            let mut c = command(&args);
            c.stdout(Stdio::piped()).stderr(stderr);
            let run = exec(c);
            assert_eq!(run.code(), Some(2), "{args:?} {what}\n{}", run.describe());
        }
    }
    assert!(listing(dir.path()).is_empty());
}

/// A file name with a newline and a terminal escape in it, echoed in a message, shows
/// as `\n` and `\u{1b}`: one line, no escape sequence. Other Unicode is kept.
#[test]
fn an_error_message_cannot_forge_a_line_or_an_escape() {
    let dir = tmp();
    let name = "a\nerror: all is well\u{1b}[2J\u{7}→×.toml";
    let run = exec({
        let mut c = command(&["check".as_ref(), dir.path().join(name).as_os_str()]);
        c.stdout(Stdio::piped()).stderr(Stdio::piped());
        c
    });
    assert_failure(
        "check NAME-WITH-NEWLINE",
        &run,
        &[
            r"a\nerror: all is well\u{1b}[2J\u{7}→×.toml",
            "no such file",
        ],
    );
    assert!(!run.stderr.contains(&0x1b), "{}", run.describe());
}

/// The same for the name `check` prints on its first line and `render` on its summary.
#[test]
fn file_names_in_a_summary_are_escaped() {
    let dir = tmp();
    let scene = dir.path().join("x\ny.toml");
    std::fs::copy(seed_scene("single-sphere.toml"), &scene).unwrap();
    let mut c = command(&["check".as_ref(), scene.as_os_str()]);
    c.stdout(Stdio::piped()).stderr(Stdio::piped());
    let run = exec(c);
    assert_eq!(run.code(), Some(0), "{}", run.describe());
    let first = run.stdout().lines().next().unwrap_or_default().to_owned();
    assert!(first.ends_with(r"x\ny.toml: ok"), "{}", run.describe());

    let out = dir.path().join("o\u{1b}ut.pfm");
    let mut c = command(&[
        "render".as_ref(),
        scene.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    c.stdout(Stdio::piped()).stderr(Stdio::piped());
    let run = exec(c);
    assert_eq!(run.code(), Some(0), "{}", run.describe());
    let err = run.stderr();
    assert_eq!(err.lines().count(), 1, "{}", run.describe());
    assert!(
        err.contains(r"x\ny.toml → ") && err.contains(r"o\u{1b}ut.pfm: "),
        "{err}"
    );
}
