//! A batch's rows: one per run, its draws and its metrics, as CSV and as
//! typed columns.

use crate::controllers::ControllerKind;
use crate::summary::{Summary, BATCH_METRICS};

/// One run of a batch.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The run's index, 0-based.
    pub run: usize,
    /// The drawn values, in the order of [`Batch::drawn_names`].
    pub drawn: Vec<f64>,
    /// Status and metrics.
    pub summary: Summary,
}

/// A flown batch.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    /// The scenario's name.
    pub scenario: String,
    /// Who flew.
    pub controller: ControllerKind,
    /// The batch seed.
    pub seed: u64,
    /// The variations as written.
    pub variations: Vec<String>,
    /// The names of the drawn values.
    pub drawn_names: Vec<&'static str>,
    /// One row per run, in run order.
    pub rows: Vec<Row>,
}

/// One field of a row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// A run index.
    Index(u64),
    /// A number; `None` where the run has no value (an empty CSV field).
    Number(Option<f64>),
    /// A word (`status`, `divergence_reason`; empty when there is none).
    Text(&'static str),
}

impl Cell {
    /// The field as CSV text.
    pub fn text(self) -> String {
        match self {
            Cell::Index(i) => i.to_string(),
            Cell::Number(Some(x)) if !x.is_nan() => x.to_string(),
            Cell::Number(_) => String::new(),
            Cell::Text(s) => s.to_string(),
        }
    }
}

/// The columns' names for a batch drawing `drawn_names`: `run`, the drawn
/// values, `status`, `divergence_reason`, `diverged_at_s`, then
/// [`BATCH_METRICS`]; [`cells`] gives a row's fields in the same order.
fn headers(drawn_names: &[&'static str]) -> Vec<&'static str> {
    ["run"]
        .into_iter()
        .chain(drawn_names.iter().copied())
        .chain(["status", "divergence_reason", "diverged_at_s"])
        .chain(BATCH_METRICS.iter().map(|m| m.key))
        .collect()
}

/// The fields of `row`, in the order of [`headers`].
fn cells(row: &Row) -> impl Iterator<Item = Cell> + '_ {
    let s = &row.summary;
    [Cell::Index(row.run as u64)]
        .into_iter()
        .chain(row.drawn.iter().map(|x| Cell::Number(Some(*x))))
        .chain([
            Cell::Text(s.status),
            Cell::Text(s.divergence_reason.unwrap_or("")),
            Cell::Number(s.diverged_at_s),
        ])
        .chain(
            BATCH_METRICS
                .iter()
                .map(move |m| Cell::Number((m.value)(s))),
        )
}

/// Writes a batch's rows as CSV as they come: the header line first, then
/// one line per row.
pub struct CsvRows<W: std::io::Write> {
    writer: csv::Writer<W>,
}

impl<W: std::io::Write> CsvRows<W> {
    /// Writes the header line for a batch drawing `drawn_names` to `out`.
    pub fn new(out: W, drawn_names: &[&'static str]) -> Result<Self, csv::Error> {
        let mut writer = csv::Writer::from_writer(out);
        writer.write_record(headers(drawn_names))?;
        Ok(Self { writer })
    }

    /// Writes one row.
    pub fn write(&mut self, row: &Row) -> Result<(), csv::Error> {
        self.writer.write_record(cells(row).map(Cell::text))
    }

    /// Flushes what is buffered.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
    }
}

/// One column of a batch's table.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Run indices.
    Index(Vec<u64>),
    /// Numbers; NaN where a run has no value (an empty CSV field).
    Number(Vec<f64>),
    /// Words (`status`, `divergence_reason`; empty when there is none).
    Text(Vec<&'static str>),
}

impl Column {
    /// An empty column of `cell`'s kind.
    fn of(cell: Cell) -> Self {
        match cell {
            Cell::Index(_) => Column::Index(Vec::new()),
            Cell::Number(_) => Column::Number(Vec::new()),
            Cell::Text(_) => Column::Text(Vec::new()),
        }
    }

    /// Appends `cell` (of this column's kind).
    fn push(&mut self, cell: Cell) {
        match (self, cell) {
            (Column::Index(v), Cell::Index(i)) => v.push(i),
            (Column::Number(v), Cell::Number(x)) => v.push(x.unwrap_or(f64::NAN)),
            (Column::Text(v), Cell::Text(t)) => v.push(t),
            _ => {}
        }
    }
}

impl Batch {
    /// The table of the batch, column by column, named as in the CSV's
    /// header line: `run`, the drawn values, `status`, `divergence_reason`,
    /// `diverged_at_s`, then the metrics.
    pub fn columns(&self) -> Vec<(String, Column)> {
        let names = headers(&self.drawn_names);
        let mut columns: Vec<(String, Column)> = Vec::with_capacity(names.len());
        for row in &self.rows {
            for (j, cell) in cells(row).enumerate() {
                match columns.get_mut(j) {
                    Some((_, column)) => column.push(cell),
                    None => {
                        let mut column = Column::of(cell);
                        column.push(cell);
                        let name = names.get(j).copied().unwrap_or_default();
                        columns.push((name.to_string(), column));
                    }
                }
            }
        }
        columns
    }

    /// Writes the table as CSV, a header line then one line per run.
    pub fn write_csv<W: std::io::Write>(&self, writer: W) -> Result<(), csv::Error> {
        let mut csv = CsvRows::new(writer, &self.drawn_names)?;
        for row in &self.rows {
            csv.write(row)?;
        }
        csv.flush()?;
        Ok(())
    }
}
