//! Ctrl-C while Rust flies without the GIL: Python's pending signals
//! checked every [`SIGNAL_CHECK`], by the flying thread itself
//! ([`Signals`], [`Interruptible`]) or by the caller's while the work
//! runs on a thread of its own ([`watching_signals`]).

use std::sync::atomic::{AtomicBool, Ordering};

use pyo3::prelude::*;
use quadsmc_sim::sink::{Sink, Stopped};
use quadsmc_sim::trace::Trace;

/// How often a long call, flying without the GIL, takes it back for a
/// moment to let Python handle its signals (Ctrl-C).
pub(crate) const SIGNAL_CHECK: std::time::Duration = std::time::Duration::from_millis(50);

/// Python's pending signals, checked at most every [`SIGNAL_CHECK`] with
/// the GIL taken for the check only; the error a handler raised
/// (`KeyboardInterrupt`) is kept for the caller to raise.
pub(crate) struct Signals {
    checked: std::time::Instant,
    pub(crate) raised: Option<PyErr>,
}

impl Signals {
    pub(crate) fn new() -> Self {
        Self {
            checked: std::time::Instant::now(),
            raised: None,
        }
    }

    /// False once a signal handler raised (now or before).
    pub(crate) fn go_on(&mut self) -> bool {
        if self.raised.is_none() && self.checked.elapsed() >= SIGNAL_CHECK {
            self.checked = std::time::Instant::now();
            self.raised = Python::attach(|py| py.check_signals()).err();
        }
        self.raised.is_none()
    }
}

/// The in-memory trace of a run that Ctrl-C can stop.
pub(crate) struct Interruptible {
    pub(crate) trace: Trace,
    pub(crate) signals: Signals,
}

impl Sink for Interruptible {
    type Error = Stopped;
    fn begin(&mut self, headers: &[String]) -> Result<(), Stopped> {
        let Ok(()) = self.trace.begin(headers);
        Ok(())
    }
    fn row(&mut self, row: &[f64]) -> Result<(), Stopped> {
        let Ok(()) = self.trace.row(row);
        Ok(())
    }
    fn finish(&mut self) -> Result<(), Stopped> {
        Ok(())
    }
    fn proceed(&mut self) -> Result<(), Stopped> {
        if self.signals.go_on() {
            Ok(())
        } else {
            Err(Stopped)
        }
    }
}

/// Runs `work` on a thread of its own, without the GIL, while this thread
/// checks Python's signals every [`SIGNAL_CHECK`] and sets `stop` once a
/// handler raised (`work` is to watch it); returns what `work` returned
/// and the handler's error.
pub(crate) fn watching_signals<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> (T, Option<PyErr>) {
    py.detach(|| {
        let mut signals = Signals::new();
        let caller = std::thread::current();
        std::thread::scope(|scope| {
            let worker = scope.spawn(move || {
                let done = work();
                caller.unpark();
                done
            });
            while !worker.is_finished() {
                std::thread::park_timeout(SIGNAL_CHECK);
                if !signals.go_on() {
                    stop.store(true, Ordering::Relaxed);
                }
            }
            match worker.join() {
                Ok(done) => (done, signals.raised),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        })
    })
}
