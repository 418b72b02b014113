//! The columnar trace of a run and its CSV file.

use std::io::Write;

/// Named columns of equal length, one row per logged control step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Column headers with units, e.g. `x [m]`.
    pub headers: Vec<String>,
    /// The columns, in the order of `headers`.
    pub columns: Vec<Vec<f64>>,
}

impl Trace {
    /// An empty trace with the given headers and room for `rows` rows.
    pub fn with_capacity(headers: Vec<String>, rows: usize) -> Self {
        let columns = headers.iter().map(|_| Vec::with_capacity(rows)).collect();
        Self { headers, columns }
    }

    /// Appends one row; `row` must have one value per column (extra values
    /// are ignored, missing ones leave the column short — callers build
    /// rows from the same layout as the headers).
    pub fn push(&mut self, row: &[f64]) {
        for (column, value) in self.columns.iter_mut().zip(row) {
            column.push(*value);
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// True when no row was logged.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column whose header starts with `name` followed by a space or the end.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.headers
            .iter()
            .position(|h| {
                h == name
                    || h.strip_prefix(name)
                        .is_some_and(|rest| rest.starts_with(' '))
            })
            .and_then(|i| self.columns.get(i))
            .map(Vec::as_slice)
    }

    /// Writes the trace as CSV: the header row, then one row per sample.
    pub fn write_csv<W: Write>(&self, out: W) -> Result<(), csv::Error> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(&self.headers)?;
        let mut record = Vec::with_capacity(self.columns.len());
        for row in 0..self.len() {
            record.clear();
            for column in &self.columns {
                record.push(column.get(row).map_or_else(String::new, |v| v.to_string()));
            }
            w.write_record(&record)?;
        }
        w.flush()?;
        Ok(())
    }
}
