//! The `raggio` binary end to end: exit codes, messages and the files it writes (or,
//! for bad input, does not write).
//!
//! Every file of the bad-input corpus `tests/corpus/bad/` must be listed in its
//! `EXPECTED.tsv` with the line, column and part of the message it must produce.

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::thread;
use std::time::{Duration, Instant};
use support::{listing, repo, seed_scene, tmp, PFM_MAGIC, PNG_MAGIC, TIMEOUT};

mod support;

const EXR_MAGIC: &[u8] = &[0x76, 0x2f, 0x31, 0x01];

/// What a run of `raggio` printed and how it ended.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

impl Run {
    fn describe(&self) -> String {
        format!(
            "exit code {:?}\n--- stdout\n{}--- stderr\n{}---",
            self.code, self.stdout, self.stderr
        )
    }
}

/// Runs `raggio` with `args`, killing it (and failing) if it outlives [`TIMEOUT`].
fn raggio<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_raggio"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot start raggio");
    // Read both pipes while waiting, so a chatty child cannot block on a full pipe.
    let drain = |mut r: Box<dyn Read + Send>| {
        thread::spawn(move || {
            let mut s = Vec::new();
            r.read_to_end(&mut s).map(|_| s)
        })
    };
    let out = drain(Box::new(child.stdout.take().expect("piped stdout")));
    let err = drain(Box::new(child.stderr.take().expect("piped stderr")));
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("cannot wait for raggio") {
            break status;
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            let shown: Vec<_> = args.iter().map(|a| a.as_ref().to_string_lossy()).collect();
            panic!("raggio {} did not finish in {TIMEOUT:?}", shown.join(" "));
        }
        thread::sleep(Duration::from_millis(5));
    };
    let text = |h: thread::JoinHandle<std::io::Result<Vec<u8>>>| {
        let bytes = h
            .join()
            .expect("reader thread")
            .expect("cannot read output");
        String::from_utf8(bytes).expect("output is not UTF-8")
    };
    Run {
        code: status.code(),
        stdout: text(out),
        stderr: text(err),
    }
}

/// The 16-spp jittered, lit scene: the one whose pixels depend on the seed.
fn lit_scene() -> PathBuf {
    seed_scene("multiple-objects-lit.toml")
}

/// Checks the shape every failure must have: exit code 2, one `error: ` message on
/// stderr that contains `needles`, no panic, nothing on stdout.
fn check_failure(what: &str, run: &Run, needles: &[&str]) -> Result<(), String> {
    let mut problems = Vec::new();
    if run.code != Some(2) {
        problems.push("exit code is not 2".to_owned());
    }
    if !run.stderr.starts_with("error: ") {
        problems.push("stderr does not start with `error: `".to_owned());
    }
    // One line, as the README promises: clap's usage block and tips are folded in.
    if run.stderr.lines().count() != 1 {
        problems.push("stderr is not one line".to_owned());
    }
    if run.stderr.contains("panicked") || run.stderr.contains("RUST_BACKTRACE") {
        problems.push("it panicked".to_owned());
    }
    if !run.stdout.is_empty() {
        problems.push("stdout is not empty".to_owned());
    }
    for n in needles {
        if !run.stderr.contains(n) {
            problems.push(format!("stderr does not contain {n:?}"));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{what}: {}\n{}",
            problems.join("; "),
            run.describe()
        ))
    }
}

/// One line of `EXPECTED.tsv`.
struct Expected {
    file: String,
    line: usize,
    column: usize,
    message: String,
}

fn corpus_dir() -> PathBuf {
    repo().join("tests/corpus/bad")
}

fn manifest() -> Vec<Expected> {
    let path = corpus_dir().join("EXPECTED.tsv");
    let text = std::fs::read_to_string(&path).expect("cannot read EXPECTED.tsv");
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
        .map(|(i, l)| {
            let fields: Vec<&str> = l.split('\t').collect();
            let [file, line, column, message] = fields[..] else {
                panic!(
                    "EXPECTED.tsv:{}: expected 4 tab-separated fields, found {}",
                    i + 1,
                    fields.len()
                )
            };
            let number = |s: &str| {
                s.parse()
                    .unwrap_or_else(|_| panic!("EXPECTED.tsv:{}: bad number {s:?}", i + 1))
            };
            assert!(!message.is_empty(), "EXPECTED.tsv:{}: no message", i + 1);
            Expected {
                file: file.to_owned(),
                line: number(line),
                column: number(column),
                message: message.to_owned(),
            }
        })
        .collect()
}

#[test]
fn the_manifest_lists_exactly_the_corpus() {
    let listed: Vec<String> = manifest().into_iter().map(|e| e.file).collect();
    let unique: BTreeSet<&String> = listed.iter().collect();
    assert_eq!(
        unique.len(),
        listed.len(),
        "EXPECTED.tsv lists a file twice"
    );
    let on_disk: BTreeSet<String> = listing(&corpus_dir())
        .into_iter()
        .filter(|n| n != "EXPECTED.tsv")
        .collect();
    let listed: BTreeSet<String> = listed.into_iter().collect();
    let unlisted: Vec<_> = on_disk.difference(&listed).collect();
    let missing: Vec<_> = listed.difference(&on_disk).collect();
    assert!(
        unlisted.is_empty() && missing.is_empty(),
        "corpus files not in EXPECTED.tsv: {unlisted:?}; listed but not found: {missing:?}"
    );
    assert!(
        listed.len() >= 25,
        "the corpus has only {} files",
        listed.len()
    );
}

#[test]
fn every_bad_scene_fails_cleanly_naming_file_line_and_key() {
    let dir = tmp();
    let out = dir.path().join("out.png");
    let mut failures = Vec::new();
    for e in manifest() {
        let scene = corpus_dir().join(&e.file);
        let at = format!("{}:{}:{}: ", scene.display(), e.line, e.column);
        let needles = [at.as_str(), e.message.as_str()];
        let render = raggio(&[
            "render".as_ref(),
            scene.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ]);
        let check = raggio(&["check".as_ref(), scene.as_os_str()]);
        let results = [
            check_failure(&format!("render {}", e.file), &render, &needles),
            check_failure(&format!("check {}", e.file), &check, &needles),
        ];
        failures.extend(results.into_iter().filter_map(Result::err));
        if render.stderr.lines().count() != 1 {
            failures.push(format!(
                "render {}: more than one line\n{}",
                e.file,
                render.describe()
            ));
        }
        if check.stderr != render.stderr {
            failures.push(format!(
                "{}: check and render disagree:\n{}\n{}",
                e.file, check.stderr, render.stderr
            ));
        }
        let left = listing(dir.path());
        if !left.is_empty() {
            failures.push(format!("render {}: left files behind: {left:?}", e.file));
            for name in left {
                let _ = std::fs::remove_file(dir.path().join(name));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

#[test]
fn a_bad_scene_leaves_an_existing_output_untouched() {
    let dir = tmp();
    let out = dir.path().join("out.png");
    std::fs::write(&out, b"old").unwrap();
    let bad = corpus_dir().join("radius-zero.toml");
    let run = raggio(&[
        "render".as_ref(),
        bad.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    check_failure("render radius-zero.toml", &run, &["objects[0].radius"]).unwrap();
    assert_eq!(std::fs::read(&out).unwrap(), b"old");
    assert_eq!(listing(dir.path()), ["out.png"]);
}

/// Bad arguments: each case is the arguments after `render SCENE` (with `{dir}` the
/// temporary directory) and what the message must contain.
#[test]
fn bad_arguments_fail_cleanly_naming_the_argument() {
    let scene = seed_scene("single-sphere.toml");
    let scene = scene.to_str().expect("a UTF-8 path");
    let cases: &[(&[&str], &[&str])] = &[
        (
            &[scene, "-o", "{dir}/out.gif"],
            &["--output", "unknown image format", "`.gif`", ".jpg"],
        ),
        (
            &[scene, "-o", "{dir}/out"],
            &["--output", "unknown image format"],
        ),
        (
            &[scene, "-o", "{dir}/no/such/dir/out.png"],
            &["--output", "does not exist"],
        ),
        (
            &[scene, "-o", "{dir}/sub.png"],
            &["--output", "is a directory"],
        ),
        (
            &["{dir}/missing.toml", "-o", "{dir}/out.png"],
            &["missing.toml", "no such file"],
        ),
        (&["{dir}", "-o", "{dir}/out.png"], &["cannot read"]),
        (
            &[scene, "-o", "{dir}/out.png", "--width", "0"],
            &["--width"],
        ),
        (
            &[scene, "-o", "{dir}/out.png", "--height", "0"],
            &["--height"],
        ),
        (&[scene, "-o", "{dir}/out.png", "--width", "-3"], &["-3"]),
        (
            &[
                scene,
                "-o",
                "{dir}/out.png",
                "--width",
                "100000",
                "--height",
                "100000",
            ],
            &["--width", "too large", "100000×100000"],
        ),
        (
            &[scene, "-o", "{dir}/out.png", "--height", "4294967295"],
            &["--height", "too large"],
        ),
        (
            &[scene, "-o", "{dir}/out.png", "--samples", "0"],
            &["--samples"],
        ),
        (
            &[scene, "-o", "{dir}/out.png", "--samples", "65537"],
            &["--samples", "65536"],
        ),
        (
            &[scene, "-o", "{dir}/out.png", "--samples", "99999999999"],
            &["--samples"],
        ),
        (
            &[scene, "-o", "{dir}/out.png", "--threads", "x"],
            &["--threads"],
        ),
        (
            &[scene, "-o", "{dir}/out.png", "--threads", "100000"],
            &["--threads", "0..=1024"],
        ),
        (
            &[scene, "-o", "{dir}/out.png", "--seed", "abc"],
            &["--seed"],
        ),
        (&[scene, "-o", "{dir}/out.png", "--bogus"], &["--bogus"]),
        (&[scene], &["--output"]),
        (&["-o", "{dir}/out.png"], &["<SCENE>"]),
    ];
    let mut failures = Vec::new();
    for (args, needles) in cases {
        let dir = tmp();
        std::fs::create_dir(dir.path().join("sub.png")).unwrap();
        let d = dir.path().to_str().expect("a UTF-8 path");
        let mut full = vec!["render".to_owned()];
        full.extend(args.iter().map(|a| a.replace("{dir}", d)));
        let run = raggio(&full);
        let what = format!("raggio {}", full.join(" "));
        failures.extend(check_failure(&what, &run, needles).err());
        let left = listing(dir.path());
        if left != ["sub.png"] {
            failures.push(format!("{what}: the directory holds {left:?}"));
        }
    }
    for (args, needles) in [
        (&["check"][..], &["<SCENE>"][..]),
        (
            &["check", "no-such-scene.toml"],
            &["no-such-scene.toml", "no such file"],
        ),
        (&["frobnicate"], &["frobnicate"]),
    ] {
        let run = raggio(args);
        failures.extend(check_failure(&args.join(" "), &run, needles).err());
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

fn render_ok(scene: &Path, out: &Path, extra: &[&str]) -> Run {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "render".as_ref(),
        scene.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    let run = raggio(&args);
    assert_eq!(
        run.code,
        Some(0),
        "render {} -o {} {extra:?}\n{}",
        scene.display(),
        out.display(),
        run.describe()
    );
    run
}

fn seed_scenes() -> Vec<PathBuf> {
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(repo().join("scenes/seed"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    assert!(!scenes.is_empty());
    scenes
}

/// The load and render times of a summary line, `… spp, loaded in L s, rendered in R s;
/// rays: …` (the benchmark reads them the same way).
fn load_and_render_seconds(line: &str) -> Option<(f64, f64)> {
    let rest = line.split(" spp, loaded in ").nth(1)?;
    let (load, rest) = rest.split_once(" s, rendered in ")?;
    let (render, _) = rest.split_once(" s; rays: ")?;
    Some((load.parse().ok()?, render.parse().ok()?))
}

#[test]
fn every_seed_scene_renders_to_every_format() {
    let dir = tmp();
    let mut written = Vec::new();
    for scene in seed_scenes() {
        let stem = scene.file_stem().unwrap().to_string_lossy().into_owned();
        for (ext, magic) in [("png", PNG_MAGIC), ("pfm", PFM_MAGIC), ("exr", EXR_MAGIC)] {
            let name = format!("{stem}.{ext}");
            let out = dir.path().join(&name);
            let run = render_ok(&scene, &out, &[]);
            assert!(run.stdout.is_empty(), "{name}: stdout: {}", run.stdout);
            let last = run.stderr.lines().last().unwrap_or("");
            for word in ["Mrays/s", "primary", "secondary", "shadow"] {
                assert!(
                    last.contains(word),
                    "{name}: last line {last:?} lacks {word:?}"
                );
            }
            let (load, render) = load_and_render_seconds(last)
                .unwrap_or_else(|| panic!("{name}: no load and render times in {last:?}"));
            assert!(
                load >= 0.0 && render >= 0.0,
                "{name}: negative times in {last:?}"
            );
            let bytes = std::fs::read(&out).unwrap();
            assert!(
                bytes.starts_with(magic),
                "{name} does not start with {magic:?}"
            );
            assert!(bytes.len() > 64, "{name} is only {} bytes", bytes.len());
            written.push(name);
        }
    }
    written.sort();
    // Nothing but the images: no temporary files left beside them.
    assert_eq!(listing(dir.path()), written);
}

#[test]
fn quiet_prints_nothing() {
    let dir = tmp();
    let out = dir.path().join("out.png");
    let run = render_ok(&seed_scene("single-sphere.toml"), &out, &["--quiet"]);
    assert_eq!((run.stdout.as_str(), run.stderr.as_str()), ("", ""));
    let run = render_ok(&seed_scene("single-sphere.toml"), &out, &["-q"]);
    assert_eq!((run.stdout.as_str(), run.stderr.as_str()), ("", ""));
    assert_eq!(listing(dir.path()), ["out.png"]);
}

#[test]
fn check_prints_a_summary() {
    for scene in seed_scenes() {
        let run = raggio(&["check".as_ref(), scene.as_os_str()]);
        assert_eq!(run.code, Some(0), "{}", run.describe());
        assert!(run.stderr.is_empty(), "{}", run.describe());
        let first = format!("{}: ok\n", scene.display());
        assert!(run.stdout.starts_with(&first), "{}", run.describe());
        for field in [
            "image",
            "camera",
            "objects",
            "materials",
            "lights",
            "background",
        ] {
            assert!(run.stdout.contains(field), "no {field}: {}", run.describe());
        }
    }
    let run = raggio(&["check".as_ref(), lit_scene().as_os_str()]);
    assert!(run.stdout.contains("200×200"), "{}", run.stdout);
    assert!(
        run.stdout.contains("16 samples per pixel"),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains("point at"), "{}", run.stdout);
    // The integrator, with its depth where it recurses.
    let book = repo().join("scenes/book");
    let run = raggio(&[
        "check".as_ref(),
        book.join("materials-reflective.toml").as_os_str(),
    ]);
    assert!(
        run.stdout.contains("  integrator  whitted, max depth 6\n"),
        "{}",
        run.stdout
    );
    let run = raggio(&["check".as_ref(), seed_scenes()[0].as_os_str()]);
    assert!(run.stdout.contains("  integrator  "), "{}", run.stdout);
}

#[test]
fn help_mentions_every_flag() {
    let run = raggio(&["--help"]);
    assert_eq!(run.code, Some(0), "{}", run.describe());
    for word in ["render", "check", "--help", "--version"] {
        assert!(
            run.stdout.contains(word),
            "--help lacks {word}:\n{}",
            run.stdout
        );
    }
    let run = raggio(&["render", "--help"]);
    assert_eq!(run.code, Some(0), "{}", run.describe());
    for flag in [
        "<SCENE>",
        "-o, --output <OUT>",
        "--width <W>",
        "--height <H>",
        "--samples <N>",
        "--threads <N>",
        "--seed <S>",
        "-q, --quiet",
        "--help",
    ] {
        assert!(
            run.stdout.contains(flag),
            "render --help lacks {flag}:\n{}",
            run.stdout
        );
    }
    let run = raggio(&["check", "--help"]);
    assert_eq!(run.code, Some(0), "{}", run.describe());
    assert!(run.stdout.contains("<SCENE>"), "{}", run.stdout);
    let run = raggio(&["--version"]);
    assert_eq!(run.code, Some(0), "{}", run.describe());
    assert!(run.stdout.starts_with("raggio "), "{}", run.stdout);
}

#[test]
fn the_thread_count_does_not_change_a_byte() {
    let dir = tmp();
    for ext in ["png", "pfm"] {
        let images: Vec<Vec<u8>> = ["1", "2", "3"]
            .iter()
            .map(|n| {
                let out = dir.path().join(format!("t{n}.{ext}"));
                render_ok(&lit_scene(), &out, &["--quiet", "--threads", n]);
                std::fs::read(&out).unwrap()
            })
            .collect();
        assert!(images[0] == images[1], ".{ext}: 1 and 2 threads differ");
        assert!(images[0] == images[2], ".{ext}: 1 and 3 threads differ");
    }
}

#[test]
fn the_seed_decides_the_image() {
    let dir = tmp();
    let render = |name: &str, seed: &str| {
        let out = dir.path().join(name);
        render_ok(&lit_scene(), &out, &["--quiet", "--seed", seed]);
        std::fs::read(&out).unwrap()
    };
    for ext in ["png", "pfm"] {
        let a = render(&format!("a.{ext}"), "7");
        let b = render(&format!("b.{ext}"), "7");
        let c = render(&format!("c.{ext}"), "8");
        assert!(a == b, ".{ext}: the same seed gave different images");
        assert!(a != c, ".{ext}: different seeds gave the same image");
    }
}

#[test]
fn overwriting_an_output_replaces_it_and_leaves_no_temporary_file() {
    let dir = tmp();
    let out = dir.path().join("out.pfm");
    std::fs::write(&out, b"an old file").unwrap();
    render_ok(&seed_scene("single-sphere.toml"), &out, &["--quiet"]);
    let first = std::fs::read(&out).unwrap();
    assert!(first.starts_with(PFM_MAGIC));
    render_ok(&seed_scene("resolution.toml"), &out, &["--quiet"]);
    let second = std::fs::read(&out).unwrap();
    assert!(second.starts_with(b"PF\n150 100\n"), "{:?}", &second[..16]);
    assert_ne!(first, second);
    assert_eq!(listing(dir.path()), ["out.pfm"]);
}

/// A new image is readable by everyone (0644), not private like the temporary file it
/// was written as; a replaced image keeps the permissions it had.
#[cfg(unix)]
#[test]
fn outputs_get_ordinary_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tmp();
    let out = dir.path().join("new.png");
    render_ok(&seed_scene("single-sphere.toml"), &out, &["--quiet"]);
    assert_eq!(
        std::fs::metadata(&out).unwrap().permissions().mode() & 0o777,
        0o644
    );
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o600)).unwrap();
    render_ok(&seed_scene("single-sphere.toml"), &out, &["--quiet"]);
    assert_eq!(
        std::fs::metadata(&out).unwrap().permissions().mode() & 0o777,
        0o600
    );
}

/// The width and height in a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn nff_scenes_render_and_check_by_their_extension() {
    let scene = repo().join("scenes/nff/tiny.nff");
    let dir = tmp();
    let out = dir.path().join("tiny.png");
    // 400×300 in the file; --width keeps the window, so the height follows: 40×30.
    let run = render_ok(&scene, &out, &["--width", "40", "-q"]);
    assert!(run.stderr.is_empty(), "{}", run.describe());
    let bytes = std::fs::read(&out).unwrap();
    assert!(bytes.starts_with(PNG_MAGIC));
    assert_eq!(png_size(&bytes), (40, 30));
    let run = raggio(&["check".as_ref(), scene.as_os_str()]);
    assert_eq!(run.code, Some(0), "{}", run.describe());
    // The documented mapping: a pinhole camera, 8 spheres, a cone, a cylinder and two
    // polygon meshes (the floor, the smooth dome), three equal lights of π/√3 without
    // falloff, the background colour.
    let third = std::f64::consts::PI / 3f64.sqrt();
    for want in [
        "400×300 pixels of 1".to_owned(),
        "camera      pinhole".to_owned(),
        "8 spheres, 1 cylinder, 2 meshes, 1 cone".to_owned(),
        format!("colour (1, 1, 1) × {third}, no falloff, shadows"),
        format!("colour (0.9, 0.85, 0.7) × {third}, no falloff"),
        "background  (0.078, 0.361, 0.753)".to_owned(),
        "ambient     (0, 0, 0)".to_owned(),
    ] {
        assert!(
            run.stdout.contains(&want),
            "no {want:?}: {}",
            run.describe()
        );
    }
}

#[test]
fn mesh_scenes_render_and_check() {
    let dir = tmp();
    for name in ["icospheres", "files", "instances"] {
        let scene = repo().join(format!("scenes/mesh/{name}.toml"));
        let out = dir.path().join(format!("{name}.png"));
        render_ok(&scene, &out, &["--width", "40", "--samples", "1", "-q"]);
        assert_eq!(png_size(&std::fs::read(&out).unwrap()), (40, 30));
        let run = raggio(&["check".as_ref(), scene.as_os_str()]);
        assert_eq!(run.code, Some(0), "{}", run.describe());
        assert!(run.stdout.contains("meshes"), "{}", run.describe());
    }
}
