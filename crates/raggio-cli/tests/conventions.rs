//! The CLI's conventions, feedback and display outputs (issue 15, points 4–6): `-o -`,
//! `-` as the scene, `-o DIR/`, `--format`, completions, `--help`'s docs, the load's
//! spinner and a bar that fits the terminal, exposure, tone mapping, JPEG and 16-bit
//! PNG.

mod support;

use std::io::Write;
use std::path::Path;
use std::process::Stdio;
use support::*;

const EXR_MAGIC: &[u8] = b"\x76\x2f\x31\x01";

/// `raggio ARGS` in `dir` with `stdin` fed to it, stdout and stderr piped.
fn run_in(dir: &Path, args: &[&str], stdin: Option<Vec<u8>>) -> Run {
    let mut c = command(args);
    c.current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if stdin.is_some() {
        c.stdin(Stdio::piped());
    }
    let mut child = c.spawn().expect("cannot start raggio");
    let feeder = stdin.map(|bytes| {
        let mut pipe = child.stdin.take().unwrap();
        // raggio may stop reading (past the cap): a closed pipe is no failure here.
        std::thread::spawn(move || {
            let _ = pipe.write_all(&bytes);
        })
    });
    let run = finish(child);
    if let Some(f) = feeder {
        f.join().unwrap();
    }
    run
}

fn ok(what: &str, run: &Run) {
    assert_eq!(run.code(), Some(0), "{what}\n{}", run.describe());
}

fn single_sphere() -> String {
    seed_scene("single-sphere.toml")
        .to_string_lossy()
        .into_owned()
}

#[test]
fn dash_out_writes_the_whole_image_to_stdout() {
    let dir = tmp();
    let scene = single_sphere();
    let run = run_in(dir.path(), &["render", &scene, "-o", "file.png"], None);
    ok("file", &run);
    let file = std::fs::read(dir.path().join("file.png")).unwrap();
    let run = run_in(dir.path(), &["render", &scene, "-o", "-"], None);
    ok("-o -", &run);
    assert_eq!(run.stdout, file, "stdout is not the PNG the file has");
    assert!(
        run.stderr().contains("→ standard output:"),
        "{}",
        run.stderr()
    );
    for (format, magic) in [
        ("pfm", PFM_MAGIC),
        ("exr", EXR_MAGIC),
        ("jpeg", &b"\xff\xd8\xff"[..]),
    ] {
        let run = run_in(
            dir.path(),
            &["render", &scene, "-o", "-", "--format", format],
            None,
        );
        ok(format, &run);
        assert!(run.stdout.starts_with(magic), "{format}");
    }
    assert_eq!(listing(dir.path()), ["file.png"]);
    // Standard output appended to the scene itself is refused before anything is
    // written to it.
    let copy = dir.path().join("copy.toml");
    std::fs::copy(&scene, &copy).unwrap();
    let before = std::fs::read(&copy).unwrap();
    let append = std::fs::OpenOptions::new()
        .append(true)
        .open(&copy)
        .unwrap();
    let mut c = command(&["render", "copy.toml", "-o", "-"]);
    c.current_dir(dir.path())
        .stdout(append)
        .stderr(Stdio::piped());
    let run = exec(c);
    assert_failure(
        "stdout is the scene",
        &run,
        &["--output -", "copy.toml", "which this render reads"],
    );
    assert_eq!(std::fs::read(&copy).unwrap(), before);
    std::fs::remove_file(&copy).unwrap();
    // AOV files have no place beside standard output, except as an EXR's layers.
    let aovs = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("[image]\n", "[image]\naovs = [\"depth\"]\n");
    std::fs::write(dir.path().join("aovs.toml"), aovs).unwrap();
    let run = run_in(dir.path(), &["render", "aovs.toml", "-o", "-"], None);
    assert_failure(
        "aovs to stdout",
        &run,
        &["--output -", "aovs", "--format exr"],
    );
    assert!(run.stdout.is_empty());
    let run = run_in(
        dir.path(),
        &["render", "aovs.toml", "-o", "-", "--format", "exr"],
        None,
    );
    ok("aovs in an EXR on stdout", &run);
}

#[test]
fn dash_scene_reads_stdin_with_paths_from_the_working_directory() {
    let dir = tmp();
    let scene = single_sphere();
    let text = std::fs::read(&scene).unwrap();
    let run = run_in(dir.path(), &["render", &scene, "-o", "file.png"], None);
    ok("file", &run);
    let run = run_in(dir.path(), &["render", "-", "-o", "piped.png"], Some(text));
    ok("- as the scene", &run);
    assert!(
        run.stderr().starts_with("<stdin> → piped.png:"),
        "{}",
        run.stderr()
    );
    assert_eq!(
        std::fs::read(dir.path().join("piped.png")).unwrap(),
        std::fs::read(dir.path().join("file.png")).unwrap()
    );
    // A mesh named relatively is found in the working directory.
    std::fs::write(
        dir.path().join("tri.obj"),
        "v -50 -50 0\nv 50 -50 0\nv 0 50 0\nf 1 2 3\n",
    )
    .unwrap();
    let mesh = "[image]\nwidth = 8\nheight = 8\npixel_size = 20\n[[objects]]\ntype = \"mesh\"\n\
                file = \"tri.obj\"\nmaterial = { type = \"flat\", color = [1, 1, 1] }\n";
    let run = run_in(
        dir.path(),
        &["render", "-", "-o", "mesh.png"],
        Some(mesh.into()),
    );
    ok("a relative mesh", &run);
    // Errors name `<stdin>`; the scene cap holds for a stream too.
    let run = run_in(
        dir.path(),
        &["render", "-", "-o", "x.png"],
        Some(b"[image]\nwidth = -1\n".to_vec()),
    );
    assert_failure("bad stdin scene", &run, &["<stdin>:2:", "image.width"]);
    let big = vec![b'#'; 17 << 20];
    let run = run_in(dir.path(), &["render", "-", "-o", "x.png"], Some(big));
    assert_failure(
        "huge stdin scene",
        &run,
        &["<stdin>", "16 MiB limit for scene files"],
    );
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn dir_slash_out_writes_stem_dot_format_in_it() {
    let dir = tmp();
    std::fs::create_dir(dir.path().join("renders")).unwrap();
    let scene = single_sphere();
    ok(
        "renders/",
        &run_in(dir.path(), &["render", &scene, "-o", "renders/"], None),
    );
    let text = std::fs::read(&scene).unwrap();
    let run = run_in(
        dir.path(),
        &["render", "-", "-o", "renders/", "--format", "jpeg"],
        Some(text),
    );
    ok("stdin to renders/", &run);
    ok(
        ".",
        &run_in(
            &dir.path().join("renders"),
            &["render", &scene, "-o", ".", "--format", "exr"],
            None,
        ),
    );
    assert_eq!(
        listing(&dir.path().join("renders")),
        ["single-sphere.exr", "single-sphere.png", "stdin.jpg"]
    );
    let png = std::fs::read(dir.path().join("renders/single-sphere.png")).unwrap();
    assert!(png.starts_with(PNG_MAGIC));
    // Without its `/` a directory is still refused, with the hint.
    let run = run_in(dir.path(), &["render", &scene, "-o", "renders"], None);
    assert_failure("renders", &run, &["--output renders"]);
    // --format and OUT's extension must agree; it is checked before the load.
    let run = run_in(
        dir.path(),
        &["render", "missing.toml", "-o", "a.png", "--format", "exr"],
        None,
    );
    assert_failure(
        "disagreeing format",
        &run,
        &["a.png", "says png", "--format says exr"],
    );
    let run = run_in(
        dir.path(),
        &["render", &scene, "-o", "a.png", "--format", "gif"],
        None,
    );
    assert_failure("unknown format", &run, &["--format", "png, jpeg, pfm, exr"]);
}

#[test]
fn completions_for_each_shell() {
    let dir = tmp();
    for (shell, marker) in [
        ("bash", "complete -F"),
        ("zsh", "#compdef raggio"),
        ("fish", "complete -c raggio"),
    ] {
        let run = run_in(dir.path(), &["completions", shell], None);
        ok(shell, &run);
        let out = run.stdout();
        assert!(out.contains(marker), "{shell}: {out}");
        assert!(
            out.contains("render") && out.contains("max-triangles"),
            "{shell}"
        );
    }
    let run = run_in(dir.path(), &["completions", "tcsh"], None);
    assert_failure("tcsh", &run, &["tcsh", "bash"]);
}

#[test]
fn help_names_docs_that_exist_from_anywhere() {
    // From a directory that is not the repository's.
    let dir = tmp();
    let run = run_in(dir.path(), &["--help"], None);
    ok("--help", &run);
    let help = run.stdout();
    let paths: Vec<&str> = help
        .lines()
        .map(str::trim)
        .filter(|l| l.ends_with(".md"))
        .collect();
    assert_eq!(paths.len(), 2, "{help}");
    for p in paths {
        assert!(Path::new(p).is_absolute() && Path::new(p).is_file(), "{p}");
    }
}

/// Argument errors are one line naming the subcommand's help (every case of cli.rs's
/// `bad_arguments_fail_cleanly_naming_the_argument` is checked to be one line too).
#[test]
fn argument_errors_are_one_line() {
    let dir = tmp();
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["render", "--fromat", "png"],
            &[
                "'--fromat'",
                "a similar argument exists: '--format'",
                "`raggio render --help`",
            ],
        ),
        (&["rendr"], &["'rendr'", "'render'", "`raggio --help`"]),
        (
            &["render"],
            &["--output <OUT>, <SCENE>", "`raggio render --help`"],
        ),
        (
            &["render", "x.toml", "-o", "a.png", "--threads", "5000"],
            &["0..=1024", "`raggio render --help`"],
        ),
    ];
    for (args, needles) in cases {
        let run = run_in(dir.path(), args, None);
        assert_failure(&args.join(" "), &run, needles);
    }
}

/// On a terminal (a pseudo-terminal from `script`, 50 columns) the load shows what it
/// reads, and every line drawn fits the width.
#[test]
fn the_spinner_and_the_bar_fit_a_terminal() {
    if !std::process::Command::new("script")
        .arg("--version")
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
    {
        eprintln!("skipped: `script` is not available");
        return;
    }
    let dir = tmp();
    let scene = repo().join("scenes/mesh/files.toml");
    let cmd = format!(
        "stty cols 50 rows 20; '{}' render '{}' -o out.png --threads 1",
        env!("CARGO_BIN_EXE_raggio"),
        scene.display()
    );
    let mut c = std::process::Command::new("script");
    c.args(["-qec", &cmd, "/dev/null"]).current_dir(dir.path());
    c.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let run = exec(c);
    ok("script", &run);
    let shown = run.stdout();
    // The file's name comes before its folder, so that it shows whatever the length
    // of the checkout's path.
    assert!(shown.contains("reading knot.ply"), "{shown}");
    assert!(shown.contains("rendering ["), "{shown}");
    assert!(shown.contains("(eta "), "{shown}");
    for frame in shown.split(['\r', '\n']) {
        // Strip the escape sequences (`ESC [ … letter`) the bar clears lines with.
        let mut text = String::new();
        let mut chars = frame.chars();
        while let Some(ch) = chars.next() {
            if ch == '\u{1b}' {
                for e in chars.by_ref() {
                    if e.is_ascii_alphabetic() {
                        break;
                    }
                }
            } else {
                text.push(ch);
            }
        }
        if text.contains("rendering") || text.contains("reading") {
            assert!(
                text.chars().count() <= 50,
                "{} columns: {text:?}",
                text.chars().count()
            );
        }
    }
    // The summary is the last line, as without a terminal.
    assert!(
        shown
            .trim_end()
            .lines()
            .last()
            .unwrap()
            .contains("loaded in"),
        "{shown}"
    );
    // Without a terminal, no spinner or bar: only the summary line.
    let run = run_in(
        dir.path(),
        &["render", &scene.to_string_lossy(), "-o", "out.png"],
        None,
    );
    ok("no terminal", &run);
    assert_eq!(run.stderr().lines().count(), 1, "{}", run.stderr());
}

#[test]
fn exposure_tonemap_jpeg_and_sixteen_bits() {
    let dir = tmp();
    let scene = std::fs::read_to_string(single_sphere()).unwrap();
    let with = |keys: &str| scene.replace("[image]\n", &format!("[image]\n{keys}\n"));
    let render = |name: &str, text: String, out: &str| {
        std::fs::write(dir.path().join(name), text).unwrap();
        let run = run_in(dir.path(), &["render", name, "-o", out], None);
        ok(name, &run);
        image::open(dir.path().join(out)).unwrap()
    };
    let plain = render("plain.toml", with(""), "plain.png").to_rgb8();
    let dark = render("dark.toml", with("exposure = -2"), "dark.png").to_rgb8();
    let aces = render("aces.toml", with("tonemap = \"aces\""), "aces.png").to_rgb8();
    let (x, y) = (100, 100);
    let p = plain.get_pixel(x, y).0;
    assert!(p.iter().any(|&v| v > 0), "the centre of the sphere is lit");
    assert!(
        dark.get_pixel(x, y).0 < p,
        "{:?} {p:?}",
        dark.get_pixel(x, y).0
    );
    assert_ne!(aces.get_pixel(x, y).0, p);
    let deep = render("deep.toml", with("bit_depth = 16"), "deep.png");
    assert_eq!(deep.color(), image::ColorType::Rgb16);
    let d = deep.to_rgb16();
    // The same display value, 16 bits instead of 8 (within one 8-bit step).
    for (&w16, &w8) in d.get_pixel(x, y).0.iter().zip(&p) {
        let v16 = f64::from(w16) / 65535.0;
        let v8 = f64::from(w8) / 255.0;
        assert!((v16 - v8).abs() <= 0.5 / 255.0 + 1e-9, "{v16} {v8}");
    }
    let jpg = render("plain.toml", with(""), "plain.jpg");
    assert_eq!((jpg.width(), jpg.height()), (plain.width(), plain.height()));
    // `check` says what was set.
    std::fs::write(
        dir.path().join("all.toml"),
        with("exposure = 1.5\ntonemap = \"reinhard\"\nbit_depth = 16"),
    )
    .unwrap();
    let run = run_in(dir.path(), &["check", "all.toml"], None);
    ok("check", &run);
    assert!(
        run.stdout()
            .contains("exposure 1.5 stops, tonemap reinhard, 16-bit PNG"),
        "{}",
        run.stdout()
    );
    // JPEG has 8 bits: refused after the load, before the render.
    let run = run_in(dir.path(), &["render", "deep.toml", "-o", "deep.jpg"], None);
    assert_failure("16-bit JPEG", &run, &["deep.jpg", "bit_depth = 16"]);
    let run = {
        std::fs::write(dir.path().join("bad.toml"), with("tonemap = \"filmic\"")).unwrap();
        run_in(dir.path(), &["render", "bad.toml", "-o", "bad.png"], None)
    };
    assert_failure(
        "bad tonemap",
        &run,
        &["bad.toml:", "image.tonemap", "\"filmic\""],
    );
    assert!(!dir.path().join("deep.jpg").exists() && !dir.path().join("bad.png").exists());
}

/// `raggio check -` reads the scene from standard input, as `render -` does: the same
/// summary as for the file, under the name `<stdin>`, and errors that name it.
#[test]
fn check_reads_a_dash_scene_from_stdin() {
    let dir = tmp();
    let scene = single_sphere();
    let text = std::fs::read(&scene).unwrap();
    let file = run_in(dir.path(), &["check", &scene], None);
    ok("check FILE", &file);
    let piped = run_in(dir.path(), &["check", "-"], Some(text));
    ok("check -", &piped);
    let shown = piped.stdout();
    assert!(shown.starts_with("<stdin>: ok"), "{shown}");
    // Past the first line (the scene's name), the summaries agree.
    let rest = |s: &str| {
        s.split_once('\n')
            .map(|(_, r)| r.to_owned())
            .unwrap_or_default()
    };
    assert_eq!(rest(&shown), rest(&file.stdout()));
    let bad = run_in(
        dir.path(),
        &["check", "-"],
        Some(b"[image]\nwidth = -3\n".to_vec()),
    );
    assert_eq!(bad.code(), Some(2), "{}", bad.stderr());
    assert!(
        bad.stderr().starts_with("error: <stdin>:2:"),
        "{}",
        bad.stderr()
    );
}
