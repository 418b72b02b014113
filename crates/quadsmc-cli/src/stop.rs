//! The signals that stop a command which writes files as it runs
//! (`run --out`, `compare --out`, `montecarlo`), and the exit status they
//! leave.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::flag;

use crate::report::{bad_input, Failure};

/// The signals that stop a command which writes files as it runs, cleanly:
/// Ctrl-C's SIGINT, and the SIGTERM of `kill` or of a batch scheduler at a
/// job's time limit. (SIGHUP is left alone: `nohup` ignores it, and a
/// closed terminal takes the output with it.)
const STOPPING: [i32; 2] = [SIGINT, SIGTERM];

/// What stops a command that writes files as it runs: the flag its run
/// polls, set by the first of [`STOPPING`] to arrive, and that signal.
pub struct Stop {
    flag: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
}

impl Stop {
    /// The flag set by any of [`STOPPING`]. A second one ends the process
    /// at once, with 128 + its number.
    pub fn on_signals() -> Result<Self, Failure> {
        let stop = Self::never();
        for signal in STOPPING {
            // The shutdown first, so that only a second signal finds the
            // flag set; the signal's number before the flag, so that it is
            // known once the flag is seen.
            let registered =
                flag::register_conditional_shutdown(signal, 128 + signal, Arc::clone(&stop.flag))
                    .and_then(|_| {
                        // A signal's number is positive.
                        flag::register_usize(signal, Arc::clone(&stop.signal), signal as usize)
                    })
                    .and_then(|_| flag::register(signal, Arc::clone(&stop.flag)));
            registered.map_err(|e| Failure(2, format!("cannot catch signal {signal}: {e}")))?;
        }
        Ok(stop)
    }

    /// A flag that nothing sets.
    pub fn never() -> Self {
        Self {
            flag: Arc::new(AtomicBool::new(false)),
            signal: Arc::new(AtomicUsize::new(0)),
        }
    }

    /// The flag the run polls.
    pub fn flag(&self) -> &AtomicBool {
        &self.flag
    }

    /// Whether a signal asked the command to stop.
    pub fn stopped(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }

    /// The exit status of a command the signal stopped: 128 + its number,
    /// as a shell reports a process the signal ended (130 for SIGINT, 143
    /// for SIGTERM).
    pub fn status(&self) -> u8 {
        let signal = self.signal.load(Ordering::SeqCst);
        u8::try_from(128 + signal).unwrap_or(u8::MAX)
    }

    /// The failure of a command whose run ended with `e`: stopped by a
    /// signal ([`Stop::status`]) when the flag was set, bad input or output
    /// (2) otherwise.
    pub fn failed(&self, e: impl std::fmt::Display, what: &str) -> Failure {
        if self.stopped() {
            Failure(self.status(), format!("interrupted: {what}"))
        } else {
            bad_input(e)
        }
    }
}
