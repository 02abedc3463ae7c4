//! SIGINT and SIGTERM during a render: stop at the next safe point, remove what was
//! written, then die by the same signal.
//!
//! The handlers only set a flag (the one thing a signal handler may safely do); the
//! render's progress callback and the image writer poll it ([`pending`]) and unwind
//! normally, so every temporary file is removed by ordinary code, not in a handler.
//! A second signal while that happens takes the default action at once
//! (`signal_hook::flag::register_conditional_default`, the "double Ctrl-C" pattern of
//! signal-hook's documentation), so a stuck clean-up can still be interrupted.
//!
//! At the end the process kills itself with the signal ([`die`]) rather than calling
//! `exit(130)`: the shell reports 130 or 143 either way, but only a process that died of
//! SIGINT makes a shell script's loop stop too ("Proper handling of SIGINT/SIGQUIT",
//! <https://www.cons.org/cracauer/sigint.html>). Nothing is printed: the terminal
//! already echoed `^C`, and a shell reports a SIGTERM itself.

use crate::Failure;
use signal_hook::consts::{SIGINT, SIGTERM};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Whether a signal arrived (it arms the default action for a second one).
static PENDING: AtomicBool = AtomicBool::new(false);
/// The last signal that arrived.
static SIGNAL: AtomicUsize = AtomicUsize::new(0);

/// Installs the handlers of SIGINT and SIGTERM. Until then the default action applies:
/// that is right while nothing has been written.
pub fn install() -> Result<(), Failure> {
    for signal in [SIGINT, SIGTERM] {
        // The order matters: the conditional default must run before the flag is set,
        // or the first signal would already kill.
        signal_hook::flag::register_conditional_default(signal, &PENDING)
            .and_then(|_| signal_hook::flag::register_usize(signal, &SIGNAL, signal as usize))
            .and_then(|_| signal_hook::flag::register(signal, &PENDING))
            .map_err(|e| Failure(format!("cannot handle signal {signal}: {e}")))?;
    }
    Ok(())
}

/// The signal that asked the process to stop, if one did.
pub fn pending() -> Option<i32> {
    if PENDING.load(Ordering::SeqCst) {
        i32::try_from(SIGNAL.load(Ordering::SeqCst)).ok()
    } else {
        None
    }
}

/// Ends the process by `signal`'s default action (termination), as if no handler had
/// been installed; exit code 128 + `signal` if that fails.
pub fn die(signal: i32) -> ! {
    let _ = signal_hook::low_level::emulate_default_handler(signal);
    std::process::exit(128 + signal)
}
