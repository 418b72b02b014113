//! Where a run's logged rows go as they are produced: nowhere
//! ([`Discard`]), into memory ([`crate::trace::Trace`], only where arrays
//! are asked for), or out to a CSV file as they come ([`CsvSink`]). The
//! runner never keeps rows itself, so a run's memory does not grow with its
//! length unless its caller asked for a trace in memory.

use std::convert::Infallible;
use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, Ordering};

/// A consumer of the trace's rows.
pub trait Sink {
    /// What can go wrong ([`Infallible`] for sinks in memory).
    type Error;

    /// Whether rows are wanted at all: when false the runner builds none.
    fn wants_rows(&self) -> bool {
        true
    }

    /// Called once, before the first row, with the column headers.
    fn begin(&mut self, headers: &[String]) -> Result<(), Self::Error>;

    /// One logged row, `headers.len()` values long. An error stops the run.
    fn row(&mut self, row: &[f64]) -> Result<(), Self::Error>;

    /// Called once after the last row (flush here).
    fn finish(&mut self) -> Result<(), Self::Error>;

    /// Called every [`PROCEED_EVERY`] control steps, logged or not: an
    /// error stops the run there (an interrupt, see [`Stoppable`]).
    fn proceed(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// How often, in control steps, the runner asks its sink whether to go on
/// ([`Sink::proceed`]): about every half millisecond of computing.
pub const PROCEED_EVERY: usize = 1024;

/// The error of a run its stop flag ended ([`Until`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("stopped")]
pub struct Stopped;

/// Keeps no row, like [`Discard`], and stops the run once `stop` is set:
/// a Monte Carlo run in flight when the batch is interrupted.
#[derive(Clone, Copy, Debug)]
pub struct Until<'a> {
    /// Set from elsewhere to stop.
    pub stop: &'a AtomicBool,
}

impl Sink for Until<'_> {
    type Error = Stopped;
    fn wants_rows(&self) -> bool {
        false
    }
    fn begin(&mut self, _headers: &[String]) -> Result<(), Stopped> {
        Ok(())
    }
    fn row(&mut self, _row: &[f64]) -> Result<(), Stopped> {
        Ok(())
    }
    fn finish(&mut self) -> Result<(), Stopped> {
        Ok(())
    }
    fn proceed(&mut self) -> Result<(), Stopped> {
        if self.stop.load(Ordering::Relaxed) {
            Err(Stopped)
        } else {
            Ok(())
        }
    }
}

/// Keeps nothing: runs that only want their summary.
#[derive(Clone, Copy, Debug, Default)]
pub struct Discard;

impl Sink for Discard {
    type Error = Infallible;
    fn wants_rows(&self) -> bool {
        false
    }
    fn begin(&mut self, _headers: &[String]) -> Result<(), Infallible> {
        Ok(())
    }
    fn row(&mut self, _row: &[f64]) -> Result<(), Infallible> {
        Ok(())
    }
    fn finish(&mut self) -> Result<(), Infallible> {
        Ok(())
    }
}

/// Writes the header row, then each row as it comes, as CSV through a
/// buffer (the `csv` crate's).
pub struct CsvSink<W: Write> {
    writer: csv::Writer<W>,
}

impl<W: Write> CsvSink<W> {
    /// A sink writing to `out`.
    pub fn new(out: W) -> Self {
        Self {
            writer: csv::Writer::from_writer(out),
        }
    }
}

impl<W: Write> Sink for CsvSink<W> {
    type Error = io::Error;
    fn begin(&mut self, headers: &[String]) -> io::Result<()> {
        Ok(self.writer.write_record(headers)?)
    }
    fn row(&mut self, row: &[f64]) -> io::Result<()> {
        Ok(self.writer.serialize(row)?)
    }
    fn finish(&mut self) -> io::Result<()> {
        self.writer.flush()
    }
}

/// A sink that ends the run once `stop` is set (Ctrl-C): its next row, or
/// its next [`Sink::proceed`], fails with [`io::ErrorKind::Interrupted`],
/// so a file being written is dropped whole rather than left half-written.
pub struct Stoppable<'a, S> {
    /// The sink that takes the rows.
    pub inner: S,
    /// Set from elsewhere (a signal handler) to stop.
    pub stop: &'a AtomicBool,
}

impl<S: Sink<Error = io::Error>> Sink for Stoppable<'_, S> {
    type Error = io::Error;
    fn wants_rows(&self) -> bool {
        self.inner.wants_rows()
    }
    fn begin(&mut self, headers: &[String]) -> io::Result<()> {
        self.inner.begin(headers)
    }
    fn row(&mut self, row: &[f64]) -> io::Result<()> {
        self.proceed()?;
        self.inner.row(row)
    }
    fn finish(&mut self) -> io::Result<()> {
        self.inner.finish()
    }
    fn proceed(&mut self) -> io::Result<()> {
        if self.stop.load(Ordering::Relaxed) {
            return Err(io::Error::new(io::ErrorKind::Interrupted, "interrupted"));
        }
        self.inner.proceed()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn csv_sink_writes_headers_then_rows() {
        let mut bytes = Vec::new();
        {
            let mut sink = CsvSink::new(&mut bytes);
            sink.begin(&["t [s]".into(), "x [m]".into()]).unwrap();
            sink.row(&[0.0, 1.5]).unwrap();
            sink.row(&[0.001, -2.0]).unwrap();
            sink.finish().unwrap();
        }
        assert_eq!(
            String::from_utf8(bytes).unwrap(),
            "t [s],x [m]\n0.0,1.5\n0.001,-2.0\n"
        );
    }

    #[test]
    fn a_stoppable_sink_refuses_rows_once_stopped() {
        let stop = AtomicBool::new(false);
        let mut sink = Stoppable {
            inner: CsvSink::new(Vec::new()),
            stop: &stop,
        };
        sink.begin(&["t [s]".into()]).unwrap();
        sink.row(&[0.0]).unwrap();
        stop.store(true, Ordering::Relaxed);
        let e = sink.row(&[0.001]).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::Interrupted);
    }
}
