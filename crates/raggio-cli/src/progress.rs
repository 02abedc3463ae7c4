//! The progress bar of a render, on standard error when it is a terminal.
//!
//! indicatif ignores the errors of its writes; the bar draws through [`Guarded`], which
//! keeps the first error, draws nothing after it, and hands it back at the end so that
//! a broken standard error ends the command as [`crate::stream`] says.

use crate::stream::{Stream, StreamError};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle, TermLike};
use raggio::render::Progress;
use std::io::{self, IsTerminal};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

/// How often the bar is redrawn, per second (indicatif's own default for stderr).
const REFRESH_HZ: u8 = 20;

/// A progress bar, or nothing when it is not wanted.
pub struct Bar {
    bar: Option<ProgressBar>,
    failed: Arc<Mutex<Option<io::Error>>>,
    /// The time limit of a progressive render, shown beside the pass.
    limit: Option<Duration>,
    /// The pass shown, so that the message changes once per pass.
    pass: AtomicU32,
}

impl Bar {
    /// A bar on standard error when it is a terminal and `quiet` is off; `limit` is the
    /// time limit of a progressive render.
    pub fn new(quiet: bool, limit: Option<Duration>) -> Bar {
        let failed = Arc::new(Mutex::new(None));
        let bar = (!quiet && io::stderr().is_terminal()).then(|| {
            let term = Guarded {
                inner: console::Term::buffered_stderr(),
                failed: Arc::clone(&failed),
            };
            let target = ProgressDrawTarget::term_like_with_hz(Box::new(term), REFRESH_HZ);
            let bar = ProgressBar::with_draw_target(None, target);
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} rendering {msg}[{bar:40}] {percent:>3}% {elapsed_precise} (eta {eta})",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar
        });
        Bar {
            bar,
            failed,
            limit,
            pass: AtomicU32::new(0),
        }
    }

    /// Shows `p`: the tiles of the pass in the bar and, for a render of several
    /// passes, the pass (`pass 2/8`, or `pass 2, limit 10 s`) before it; the elapsed
    /// time is the whole render's.
    pub fn update(&self, p: Progress) {
        if let Some(bar) = &self.bar {
            if self.pass.swap(p.pass, Ordering::Relaxed) != p.pass {
                bar.set_message(pass_message(p, self.limit));
            }
            bar.set_length(p.tiles_total as u64);
            bar.set_position(p.tiles_done as u64);
        }
    }

    /// Removes the bar from the terminal; the first write error it met, if any.
    pub fn finish(self) -> Result<(), StreamError> {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        match lock(&self.failed).take() {
            Some(error) => Err(StreamError {
                stream: Stream::Stderr,
                error,
            }),
            None => Ok(()),
        }
    }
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
        };
        let e = bar.finish().expect_err("the error is reported");
        assert_eq!(e.stream, Stream::Stderr);
        assert_eq!(e.error.raw_os_error(), Some(28));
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
