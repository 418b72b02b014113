//! The trace of a run kept in memory (for arrays: Python, tests); a trace
//! for a file streams through [`crate::sink::CsvSink`] instead.

use std::convert::Infallible;

use crate::sink::Sink;

/// Named columns of equal length, one row per logged control step, stored
/// row after row in one buffer: logging a step is one copy of its row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Column headers with units, e.g. `x [m]`.
    pub headers: Vec<String>,
    /// The rows, each `headers.len()` values long, one after the other.
    data: Vec<f64>,
    /// The rows to make room for when the headers arrive.
    room: usize,
}

impl Trace {
    /// An empty trace that makes room for `rows` rows when it learns the
    /// headers, so that filling it never reallocates.
    pub fn with_capacity(rows: usize) -> Self {
        Self {
            room: rows,
            ..Self::default()
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.headers.len()).unwrap_or(0)
    }

    /// True when no row was logged.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The rows, in time order.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks_exact(self.headers.len().max(1))
    }

    /// The position of the column whose header is `name` or starts with
    /// `name` followed by a space (`"x"` finds `"x [m]"`).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| {
            h == name
                || h.strip_prefix(name)
                    .is_some_and(|rest| rest.starts_with(' '))
        })
    }

    /// A copy of the column named as in [`Trace::index`].
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.index(name)?;
        Some(self.rows().filter_map(|row| row.get(i).copied()).collect())
    }

    /// The headers and the row-after-row buffer, for handing the trace to
    /// another owner (numpy) without a copy.
    pub fn into_parts(self) -> (Vec<String>, Vec<f64>) {
        (self.headers, self.data)
    }
}

/// The in-memory sink: rows are appended as they come. A row longer than
/// the headers is cut and a shorter one padded with NaN, so the layout
/// never shifts.
impl Sink for Trace {
    type Error = Infallible;
    fn begin(&mut self, headers: &[String]) -> Result<(), Infallible> {
        self.headers = headers.to_vec();
        self.data.clear();
        self.data
            .reserve_exact(self.room.saturating_mul(self.headers.len()));
        Ok(())
    }
    fn row(&mut self, row: &[f64]) -> Result<(), Infallible> {
        let width = self.headers.len();
        self.data.extend(row.iter().take(width));
        self.data.extend((row.len()..width).map(|_| f64::NAN));
        Ok(())
    }
    fn finish(&mut self) -> Result<(), Infallible> {
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_cut_or_padded_to_the_headers() {
        let mut trace = Trace::default();
        trace.begin(&["t [s]".into(), "x [m]".into()]).unwrap();
        trace.row(&[0.0, 1.0]).unwrap();
        trace.row(&[0.1, 2.0, 99.0]).unwrap();
        trace.row(&[0.2]).unwrap();
        assert_eq!(trace.len(), 3);
        assert_eq!(trace.column("t"), Some(vec![0.0, 0.1, 0.2]));
        let x = trace.column("x").unwrap_or_default();
        assert_eq!(x.get(..2), Some(&[1.0, 2.0][..]));
        assert!(x.get(2).is_some_and(|v| v.is_nan()));
        assert_eq!(trace.column("y"), None);
    }
}
