//! The spinner of a scene load and the progress bar of a render, on standard error when
//! it is a terminal.
//!
//! indicatif ignores the errors of its writes; the bar draws through [`Guarded`], which
//! keeps the first error, draws nothing after it, and hands it back at the end so that
//! a broken standard error ends the command as [`crate::stream`] says.

use crate::stream::{Stream, StreamError};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle, TermLike};
use raggio::render::Progress;
use raggio::scene::LoadStep;
use std::fmt::Write as _;
use std::io::{self, IsTerminal};
use std::path::Path;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// How often the bar is redrawn, per second (indicatif's own default for stderr).
const REFRESH_HZ: u8 = 20;

/// The time between two frames of the load's spinner.
const SPIN: Duration = Duration::from_millis(100);

/// A drawn bar on standard error, through a [`Guarded`] terminal whose first write
/// error lands in `failed`; none unless standard error is a terminal and not `quiet`.
fn drawn(quiet: bool, failed: &Arc<Mutex<Option<io::Error>>>) -> Option<ProgressBar> {
    (!quiet && io::stderr().is_terminal()).then(|| {
        let term = Guarded {
            inner: console::Term::buffered_stderr(),
            failed: Arc::clone(failed),
        };
        let target = ProgressDrawTarget::term_like_with_hz(Box::new(term), REFRESH_HZ);
        ProgressBar::with_draw_target(None, target)
    })
}

/// The spinner of a scene load: what is being read, or the index being built.
#[derive(Clone)]
pub struct Spinner {
    bar: Option<ProgressBar>,
    failed: Arc<Mutex<Option<io::Error>>>,
}

impl Spinner {
    /// A spinner saying `loading SCENE` on standard error when it is a terminal and
    /// `quiet` is off; it turns on its own until [`Spinner::finish`].
    pub fn new(quiet: bool, scene: &str) -> Spinner {
        let failed = Arc::new(Mutex::new(None));
        let bar = drawn(quiet, &failed);
        if let Some(bar) = &bar {
            // `{wide_msg}` cuts the message to the terminal's width.
            bar.set_style(
                ProgressStyle::with_template("{spinner} {elapsed} {wide_msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            bar.set_message(format!("loading {}", name_first(Path::new(scene))));
            bar.enable_steady_tick(SPIN);
        }
        Spinner { bar, failed }
    }

    /// Shows the load's step.
    pub fn step(&self, step: LoadStep<'_>) {
        if let Some(bar) = &self.bar {
            bar.set_message(step_message(step));
        }
    }

    /// Removes the spinner; the first write error it met, if any.
    pub fn finish(self) -> Result<(), StreamError> {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        take_error(&self.failed)
    }
}

/// What the spinner says for a step.
fn step_message(step: LoadStep<'_>) -> String {
    match step {
        LoadStep::Reading(p) => format!("reading {}", name_first(p)),
        LoadStep::Indexing { objects } => {
            format!(
                "indexing {objects} object{}",
                if objects == 1 { "" } else { "s" }
            )
        }
    }
}

/// A path as the spinner shows it: the file's name, then the folder it is in.
/// `{wide_msg}` cuts a message at the terminal's right edge, and a long folder would
/// otherwise push out the one part that changes from step to step.
fn name_first(path: &Path) -> String {
    let shown = |p: &Path| crate::stream::printable(&p.display().to_string()).into_owned();
    match (path.file_name(), path.parent()) {
        (Some(name), Some(dir)) if !dir.as_os_str().is_empty() => {
            format!("{} in {}", shown(Path::new(name)), shown(dir))
        }
        _ => shown(path),
    }
}

/// A progress bar, or nothing when it is not wanted.
pub struct Bar {
    bar: Option<ProgressBar>,
    failed: Arc<Mutex<Option<io::Error>>>,
    /// The time limit of a progressive render, shown beside the pass.
    limit: Option<Duration>,
    /// The pass shown, so that the message changes once per pass.
    pass: AtomicU32,
    /// When the render started, for the ETA.
    start: Instant,
    /// The ETA shown ([`eta`]), as text.
    eta: Arc<Mutex<String>>,
}

impl Bar {
    /// A bar on standard error when it is a terminal and `quiet` is off; `limit` is the
    /// time limit of a progressive render. The bar takes what is left of the
    /// terminal's width (`{wide_bar}`), so the line fits it.
    pub fn new(quiet: bool, limit: Option<Duration>) -> Bar {
        let failed = Arc::new(Mutex::new(None));
        let eta = Arc::new(Mutex::new(String::from("eta –")));
        let bar = drawn(quiet, &failed);
        if let Some(bar) = &bar {
            let shown = Arc::clone(&eta);
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} rendering {msg}[{wide_bar}] {percent:>3}% {elapsed_precise} ({eta_honest})",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .with_key(
                    "eta_honest",
                    move |_: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                        let _ = w.write_str(&lock(&shown));
                    },
                )
                .progress_chars("=> "),
            );
        }
        Bar {
            bar,
            failed,
            limit,
            pass: AtomicU32::new(0),
            start: Instant::now(),
            eta,
        }
    }

    /// Shows `p`: the tiles of the pass in the bar and, for a render of several
    /// passes, the pass (`pass 2/8`, or `pass 2, limit 10 s`) before it; the elapsed
    /// time is the whole render's, and the ETA the whole render's too ([`eta`]).
    pub fn update(&self, p: Progress) {
        if let Some(bar) = &self.bar {
            if self.pass.swap(p.pass, Ordering::Relaxed) != p.pass {
                bar.set_message(pass_message(p, self.limit));
            }
            let text = match eta(self.start.elapsed(), p, self.limit) {
                Some(d) => format!("eta {}", clock(d)),
                None => "eta –".to_owned(),
            };
            *lock(&self.eta) = text;
            bar.set_length(p.tiles_total as u64);
            bar.set_position(p.tiles_done as u64);
        }
    }

    /// Removes the bar from the terminal; the first write error it met, if any.
    pub fn finish(self) -> Result<(), StreamError> {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        take_error(&self.failed)
    }
}

fn take_error(failed: &Mutex<Option<io::Error>>) -> Result<(), StreamError> {
    match lock(failed).take() {
        Some(error) => Err(StreamError {
            stream: Stream::Stderr,
            error,
        }),
        None => Ok(()),
    }
}

/// The least of the work done before an ETA is shown, and the least time: before
/// either, the rate of the first tiles (the sky, or the costliest objects) says little
/// about the rest.
const ETA_MIN_WORK: f64 = 0.05;
const ETA_MIN_TIME: Duration = Duration::from_secs(2);

/// The time left of a render `elapsed` into it at `p`, from the work *done*: tiles
/// finished (not started), counted over all passes when their number is known,
/// extrapolated at the mean rate so far; with a time limit, at most the time left to
/// it (and only that when the number of passes is not known). Until at least a tile
/// is done and [`ETA_MIN_WORK`] of the work or [`ETA_MIN_TIME`] has passed, only the
/// time left to the limit, or `None` without one.
fn eta(elapsed: Duration, p: Progress, limit: Option<Duration>) -> Option<Duration> {
    let to_limit = limit.map(|l| l.saturating_sub(elapsed));
    let Some(passes) = p.passes else {
        return to_limit;
    };
    if p.tiles_total == 0 || passes == 0 {
        return to_limit;
    }
    let done = (f64::from(p.pass.saturating_sub(1)) + p.tiles_done as f64 / p.tiles_total as f64)
        / f64::from(passes);
    let tile = 1.0 / (p.tiles_total as f64 * f64::from(passes));
    if done < tile || (done < ETA_MIN_WORK && elapsed < ETA_MIN_TIME) {
        return to_limit;
    }
    let left = Duration::from_secs_f64(elapsed.as_secs_f64() * (1.0 - done).max(0.0) / done);
    Some(match to_limit {
        Some(t) => left.min(t),
        None => left,
    })
}

/// `d` as `H:MM:SS`, rounded up to the second (an ETA of 0.4 s is not 0).
fn clock(d: Duration) -> String {
    let s = d.as_secs() + u64::from(d.subsec_nanos() > 0);
    let mut out = String::new();
    let _ = write!(out, "{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
    out
}

/// What the bar shows before itself: nothing for a render of one pass, else the pass
/// and how many there are or the time limit.
fn pass_message(p: Progress, limit: Option<Duration>) -> String {
    match (p.passes, limit) {
        (Some(1), None) => String::new(),
        (Some(n), None) => format!("pass {}/{n} ", p.pass),
        (Some(n), Some(l)) => format!("pass {}/{n}, limit {} s ", p.pass, l.as_secs_f64()),
        (None, Some(l)) => format!("pass {}, limit {} s ", p.pass, l.as_secs_f64()),
        (None, None) => format!("pass {} ", p.pass),
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A panic elsewhere while drawing leaves the slot usable: it holds an error or none.
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// A terminal that stops at its first write error and keeps it.
#[derive(Debug)]
struct Guarded<T> {
    inner: T,
    failed: Arc<Mutex<Option<io::Error>>>,
}

impl<T: TermLike> Guarded<T> {
    fn guard(&self, f: impl FnOnce(&T) -> io::Result<()>) -> io::Result<()> {
        let mut slot = lock(&self.failed);
        if slot.is_none() {
            if let Err(e) = f(&self.inner) {
                *slot = Some(e);
            }
        }
        Ok(())
    }
}

impl<T: TermLike> TermLike for Guarded<T> {
    fn width(&self) -> u16 {
        self.inner.width()
    }
    fn height(&self) -> u16 {
        self.inner.height()
    }
    fn move_cursor_up(&self, n: usize) -> io::Result<()> {
        self.guard(|t| t.move_cursor_up(n))
    }
    fn move_cursor_down(&self, n: usize) -> io::Result<()> {
        self.guard(|t| t.move_cursor_down(n))
    }
    fn move_cursor_right(&self, n: usize) -> io::Result<()> {
        self.guard(|t| t.move_cursor_right(n))
    }
    fn move_cursor_left(&self, n: usize) -> io::Result<()> {
        self.guard(|t| t.move_cursor_left(n))
    }
    fn write_line(&self, s: &str) -> io::Result<()> {
        self.guard(|t| t.write_line(s))
    }
    fn write_str(&self, s: &str) -> io::Result<()> {
        self.guard(|t| t.write_str(s))
    }
    fn clear_line(&self) -> io::Result<()> {
        self.guard(|t| t.clear_line())
    }
    fn flush(&self) -> io::Result<()> {
        self.guard(|t| t.flush())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn the_spinner_names_the_file_before_its_folder() {
        let deep = Path::new("/a/very/long/checkout/path/scenes/mesh/data/knot.ply");
        assert_eq!(
            step_message(LoadStep::Reading(deep)),
            "reading knot.ply in /a/very/long/checkout/path/scenes/mesh/data"
        );
        assert_eq!(
            step_message(LoadStep::Reading(Path::new("knot.ply"))),
            "reading knot.ply"
        );
        let forged = Path::new("/tmp/bad\nname/x\u{1b}.ply");
        assert!(!step_message(LoadStep::Reading(forged))
            .chars()
            .any(char::is_control));
    }

    /// A terminal whose writes fail after the first `ok` calls.
    #[derive(Debug)]
    struct Failing {
        ok: usize,
        calls: AtomicUsize,
    }

    impl Failing {
        fn call(&self) -> io::Result<()> {
            if self.calls.fetch_add(1, Ordering::SeqCst) < self.ok {
                Ok(())
            } else {
                Err(io::Error::from_raw_os_error(28))
            }
        }
    }

    impl TermLike for Failing {
        fn width(&self) -> u16 {
            80
        }
        fn move_cursor_up(&self, _: usize) -> io::Result<()> {
            self.call()
        }
        fn move_cursor_down(&self, _: usize) -> io::Result<()> {
            self.call()
        }
        fn move_cursor_right(&self, _: usize) -> io::Result<()> {
            self.call()
        }
        fn move_cursor_left(&self, _: usize) -> io::Result<()> {
            self.call()
        }
        fn write_line(&self, _: &str) -> io::Result<()> {
            self.call()
        }
        fn write_str(&self, _: &str) -> io::Result<()> {
            self.call()
        }
        fn clear_line(&self) -> io::Result<()> {
            self.call()
        }
        fn flush(&self) -> io::Result<()> {
            self.call()
        }
    }

    /// A bar drawn on a terminal that fails: the first error is kept for the end, and
    /// nothing is written after it.
    #[test]
    fn a_failing_terminal_is_reported_once_at_the_end() {
        let failed = Arc::new(Mutex::new(None));
        let term = Guarded {
            inner: Failing {
                ok: 3,
                calls: AtomicUsize::new(0),
            },
            failed: Arc::clone(&failed),
        };
        let calls = |t: &Guarded<Failing>| t.inner.calls.load(Ordering::SeqCst);
        for _ in 0..3 {
            term.write_str("ok").unwrap();
        }
        assert!(lock(&failed).is_none());
        term.write_line("fails").unwrap();
        assert_eq!(calls(&term), 4);
        for _ in 0..10 {
            term.write_str("not tried").unwrap();
            term.flush().unwrap();
        }
        assert_eq!(calls(&term), 4, "it went on writing after an error");
        let bar = Bar {
            bar: None,
            failed,
            limit: None,
            pass: AtomicU32::new(0),
            start: Instant::now(),
            eta: Arc::default(),
        };
        let e = bar.finish().expect_err("the error is reported");
        assert_eq!(e.stream, Stream::Stderr);
        assert_eq!(e.error.raw_os_error(), Some(28));
    }

    #[test]
    fn the_eta_waits_for_work_done_and_counts_every_pass() {
        let p = |tiles_done, pass, passes| Progress {
            tiles_done,
            tiles_total: 100,
            pass,
            passes,
        };
        let s = Duration::from_secs;
        // Nothing done, or too little too soon: no ETA.
        assert_eq!(eta(s(0), p(0, 1, Some(1)), None), None);
        assert_eq!(eta(s(1), p(0, 1, Some(1)), None), None);
        assert_eq!(eta(s(1), p(4, 1, Some(1)), None), None);
        // A fifth done in 2 s: 8 s left.
        assert_eq!(eta(s(2), p(20, 1, Some(1)), None), Some(s(8)));
        // Past the time floor a little work is enough: 1% in 3 s, 297 s left.
        assert_eq!(eta(s(3), p(1, 1, Some(1)), None), Some(s(297)));
        // The second pass of four half done: 3/8 done in 6 s, 10 s left.
        assert_eq!(eta(s(6), p(50, 2, Some(4)), None), Some(s(10)));
        // A time limit bounds it, and is all there is without a number of passes.
        assert_eq!(eta(s(6), p(50, 2, Some(4)), Some(s(9))), Some(s(3)));
        assert_eq!(eta(s(6), p(50, 2, None), Some(s(10))), Some(s(4)));
        assert_eq!(clock(Duration::from_millis(400)), "0:00:01");
        assert_eq!(clock(s(3725)), "1:02:05");
    }

    #[test]
    fn the_pass_is_shown_for_more_than_one() {
        let p = |pass, passes| Progress {
            tiles_done: 1,
            tiles_total: 4,
            pass,
            passes,
        };
        let limit = Some(Duration::from_millis(1500));
        assert_eq!(pass_message(p(1, Some(1)), None), "");
        assert_eq!(pass_message(p(2, Some(5)), None), "pass 2/5 ");
        assert_eq!(pass_message(p(3, None), limit), "pass 3, limit 1.5 s ");
        assert_eq!(pass_message(p(3, Some(8)), limit), "pass 3/8, limit 1.5 s ");
    }
}
