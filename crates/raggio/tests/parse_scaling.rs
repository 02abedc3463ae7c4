//! Loading a scene takes time linear in its size, whatever its shape (issue 12, family
//! 3): each hostile shape is loaded at size n and 4n, and the time must grow well
//! below the 16× of a quadratic cost (under 8×, the best of a few runs). The sizes are
//! small enough for a debug build and large enough that the quadratic paths these
//! tests guard against (a column counted from the line's start for every value, a
//! duplicate check or a name lookup by linear search) show. Name lookups are timed
//! without the parsers, in `scene::load`'s unit tests, as the debug build's parsing
//! cost per value would hide them at these sizes.

use raggio::scene::{Scene, Syntax};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Timings are taken one test at a time, so that tests running in parallel do not
/// disturb each other's.
static CLOCK: Mutex<()> = Mutex::new(());

/// This thread's CPU time (`/proc/thread-self/schedstat`, first field, in ns), which,
/// unlike wall time, does not count other processes' turns on a loaded machine; `None`
/// where `/proc` does not have it.
fn thread_cpu() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(Duration::from_nanos(
        s.split_whitespace().next()?.parse().ok()?,
    ))
}

/// How long `text` takes to load: CPU time where the system tells it, else wall time.
fn load_time(text: &str, syntax: Syntax) -> Duration {
    let (cpu, wall) = (thread_cpu(), Instant::now());
    let _ = std::hint::black_box(Scene::parse(text, syntax, "t"));
    match (cpu, thread_cpu()) {
        (Some(a), Some(b)) => b.saturating_sub(a),
        _ => wall.elapsed(),
    }
}

/// Asserts that the scene `make(n)` loads in time linear in `n`: 4n takes under 8× as
/// long as n (a quadratic cost takes 16×). The best of five runs of each, taken in
/// turn so that a disturbance falls on both; below a floor of 2 ms, times are mostly
/// noise and are taken as the floor.
fn assert_linear(what: &str, syntax: Syntax, n: usize, make: impl Fn(usize) -> String) {
    let (small, large) = (make(n), make(4 * n));
    let _one_at_a_time = CLOCK.lock().unwrap_or_else(|e| e.into_inner());
    let floor = Duration::from_millis(2);
    let (mut t1, mut t4) = (Duration::MAX, Duration::MAX);
    for _ in 0..5 {
        t1 = t1.min(load_time(&small, syntax).max(floor));
        t4 = t4.min(load_time(&large, syntax).max(floor));
    }
    let ratio = t4.as_secs_f64() / t1.as_secs_f64();
    eprintln!("{what}: {t1:?} → {t4:?}, {ratio:.1}×");
    assert!(
        ratio < 8.0,
        "{what}: {n} took {t1:?}, {} took {t4:?}: {ratio:.1}× (linear is 4×, quadratic 16×)",
        4 * n
    );
    // Generous, for a debug build on a loaded machine: a quadratic cost at these sizes
    // takes far longer.
    assert!(t4 < Duration::from_secs(20), "{what}: {t4:?}");
}

const IMAGE: &str = "[image]\nwidth = 4\nheight = 4\n\n";
const SPHERE: &str = "[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\n";
const FLAT: &str = "material = { type = \"flat\", color = [1, 1, 1] }\n";

/// `n` named flat materials `m0` … (after `[image]`).
fn materials(n: usize) -> String {
    let mut s = IMAGE.to_owned();
    for i in 0..n {
        s += &format!("[materials.m{i}]\ntype = \"flat\"\ncolor = [1, 1, 1]\n");
    }
    s
}

#[test]
fn a_one_line_toml_array() {
    // Spaces between the values lengthen the line, which a column counted from the
    // line's start pays for at every value.
    assert_linear("a one-line array", Syntax::Toml, 10_000, |n| {
        let items = vec!["1.5"; n].join(&format!(",{}", " ".repeat(30)));
        format!("{IMAGE}background = [{items}]\n[[objects]]\ntype = \"sphere\"\n")
    });
}

#[test]
fn a_one_line_transform() {
    assert_linear("a transform of n operations", Syntax::Toml, 10_000, |n| {
        let ops = vec!["{ rotate_y = 1 }"; n].join(&format!(",{}", " ".repeat(30)));
        format!("{IMAGE}{SPHERE}{FLAT}transform = [{ops}]\n")
    });
}

#[test]
fn a_json_object_of_many_keys() {
    // Keys of one length, so that comparing two takes a comparison of their bytes.
    assert_linear("a JSON object of n keys", Syntax::Json, 30_000, |n| {
        let keys: Vec<String> = (0..n).map(|i| format!("\"k{i:07}\": 1")).collect();
        format!(
            "{{\"image\": {{\"width\": 4, \"height\": 4}}, \"objects\": [{{\"type\": \"sphere\", {}}}]}}",
            keys.join(", ")
        )
    });
}

#[test]
fn a_toml_table_of_many_keys() {
    assert_linear("a TOML object of n keys", Syntax::Toml, 15_000, |n| {
        let keys: String = (0..n).map(|i| format!("k{i:07} = 1\n")).collect();
        format!("{IMAGE}[[objects]]\n{keys}type = \"sphere\"\n")
    });
}

#[test]
fn a_long_key_over_a_table_of_many_keys() {
    // The key path of every value under a long key: extended in place, not copied.
    assert_linear("a long key over n keys", Syntax::Json, 25_000, |n| {
        let keys: Vec<String> = (0..n).map(|i| format!("\"k{i}\": 1")).collect();
        format!("{{\"{}\": {{{}}}}}", "a".repeat(10 * n), keys.join(", "))
    });
}

#[test]
fn an_nff_scene_on_one_line() {
    assert_linear("an NFF line of n spheres", Syntax::Nff, 10_000, |n| {
        let view = "v from 0 -5 0 at 0 0 0 up 0 0 1 angle 40 hither 1 resolution 4 4 ";
        format!("{view}{}", "s 0 0 0 1 ".repeat(n))
    });
}

/// Shapes that were linear already, kept so; and a long value is echoed short.
#[test]
fn many_objects_long_strings_and_deep_nesting() {
    assert_linear("n objects", Syntax::Toml, 2_000, |n| {
        format!("{IMAGE}{}", format!("{SPHERE}{FLAT}").repeat(n))
    });
    let value = |n: usize| format!("{IMAGE}sampler = \"{}\"\n", "x".repeat(n));
    assert_linear(
        "a long unknown string value",
        Syntax::Toml,
        1_000_000,
        value,
    );
    let e = Scene::parse(&value(1_000_000), Syntax::Toml, "t").unwrap_err();
    assert!(e.to_string().len() < 600, "{} bytes", e.to_string().len());
    assert_linear("deep JSON nesting", Syntax::Json, 200_000, |n| {
        "[".repeat(n)
    });
    assert_linear("deep TOML nesting", Syntax::Toml, 200_000, |n| {
        format!("a = {}", "[".repeat(n))
    });
}

#[test]
fn a_long_unknown_key_and_a_long_typo() {
    // A long name is loaded in linear time and repeated in a message of bounded length.
    let key = |n: usize| format!("{IMAGE}{} = 1\n", "a".repeat(n));
    assert_linear("a long unknown key", Syntax::Toml, 200_000, key);
    let e = Scene::parse(&key(1_000_000), Syntax::Toml, "t").unwrap_err();
    assert!(e.to_string().len() < 400, "{} bytes", e.to_string().len());
    let typo = |n: usize| {
        format!(
            "{}{SPHERE}material = \"{}\"\n",
            materials(n),
            "q".repeat(1000)
        )
    };
    assert_linear(
        "n materials and a 1000-character typo",
        Syntax::Toml,
        3_000,
        typo,
    );
    let e = Scene::parse(&typo(20_000), Syntax::Toml, "t").unwrap_err();
    assert!(e.to_string().len() < 1000, "{} bytes", e.to_string().len());
}
