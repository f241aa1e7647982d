//! CSV in and out, with a `time` column first.

use crate::error::{io, Error, Result};
use crate::observer::{ColumnKind, Observer};
use std::io::Write;
use std::path::Path;

/// Bytes gathered before they go to the file.
const CHUNK: usize = 1 << 16;
/// Numbers gathered before a batch goes to the formatting thread.
const BATCH: usize = 1 << 14;

type Out = Box<dyn Write + Send>;

/// What the formatting thread is sent.
enum Msg {
    /// Rows, each as its length, the time and the values.
    Rows(Vec<f64>),
    /// Write out everything received, flush, and answer.
    Flush(std::sync::mpsc::SyncSender<std::io::Result<()>>),
}

/// Writes rows as they come, so that a run that fails keeps what it had: the numbers
/// are formatted and written on a second thread, in batches, while the run goes on, and
/// everything is written out when the writer is flushed or dropped.
pub struct CsvWriter {
    what: String,
    /// What each value column holds: whole numbers (Integer and Boolean variables) are
    /// written without a fraction, texts quoted.
    kinds: Vec<ColumnKind>,
    /// Whether a column holds texts: such rows are formatted on the caller's thread.
    has_text: bool,
    /// The texts of the next row's String columns.
    texts: Vec<String>,
    batch: Vec<f64>,
    /// Formatted rows not yet written (rows formatted on the caller's thread).
    text: Vec<u8>,
    /// The output until the formatting thread takes it with the first batch.
    out: Option<Out>,
    thread:
        Option<(std::sync::mpsc::SyncSender<Msg>, std::thread::JoinHandle<std::io::Result<()>>)>,
}

/// 2^63: whole f64 values in [−2^63, 2^63) are those of i64.
const I64_END: f64 = 9_223_372_036_854_775_808.0;

/// Formats one row into `buf`: numbers in the shortest form that reads back exactly,
/// whole-number columns as integers, String columns quoted (from `texts`).
fn format_row(
    time: f64,
    values: &[f64],
    kinds: &[ColumnKind],
    texts: &[String],
    buf: &mut Vec<u8>,
) {
    let mut b = zmij::Buffer::new();
    buf.extend_from_slice(b.format(time).as_bytes());
    // Rows of numbers alone (no kinds set) take the short path.
    if kinds.is_empty() {
        for v in values {
            buf.push(b',');
            // NaN and infinities come out as "NaN", "inf", "-inf".
            buf.extend_from_slice(b.format(*v).as_bytes());
        }
        buf.push(b'\n');
        return;
    }
    let mut ib = itoa::Buffer::new();
    buf.reserve(25 * values.len() + 2);
    let kinds = kinds.iter().copied().chain(std::iter::repeat(ColumnKind::Number));
    for (c, (v, kind)) in values.iter().zip(kinds).enumerate() {
        buf.push(b',');
        match kind {
            ColumnKind::Number => buf.extend_from_slice(b.format(*v).as_bytes()),
            // An integer as an integer ("9007199254740992", not "9007199254740992.0"): every
            // whole f64 of i64's range converts to i64 exactly.
            ColumnKind::Whole if v.fract() == 0.0 && *v >= -I64_END && *v < I64_END => {
                buf.extend_from_slice(ib.format(*v as i64).as_bytes())
            }
            ColumnKind::Whole => buf.extend_from_slice(b.format(*v).as_bytes()),
            ColumnKind::Text => {
                buf.push(b'"');
                buf.extend_from_slice(
                    texts.get(c).map_or("", String::as_str).replace('"', "\"\"").as_bytes(),
                );
                buf.push(b'"');
            }
        }
    }
    buf.push(b'\n');
}

/// Formats a batch of rows, each given as its length, the time and the values.
fn format_rows(rows: &[f64], kinds: &[ColumnKind], buf: &mut Vec<u8>) {
    let mut i = 0;
    while i + 1 < rows.len() {
        let n = rows[i] as usize;
        let values = &rows[(i + 2).min(rows.len())..(i + 2 + n).min(rows.len())];
        format_row(rows[i + 1], values, kinds, &[], buf);
        i += 2 + n;
    }
}

/// The formatting thread: formats each batch, writes in chunks, answers flushes; stops at
/// the first write error, which it returns.
fn writer(
    mut out: Out,
    kinds: Vec<ColumnKind>,
    rx: std::sync::mpsc::Receiver<Msg>,
) -> std::io::Result<()> {
    let mut buf = Vec::with_capacity(CHUNK + 4096);
    for msg in rx {
        match msg {
            Msg::Rows(rows) => {
                format_rows(&rows, &kinds, &mut buf);
                if buf.len() >= CHUNK {
                    out.write_all(&buf)?;
                    buf.clear();
                }
            }
            Msg::Flush(reply) => {
                let r = out.write_all(&buf).and_then(|_| out.flush());
                buf.clear();
                let failed = r.as_ref().err().map(|e| std::io::Error::new(e.kind(), e.to_string()));
                let _ = reply.send(r);
                if let Some(e) = failed {
                    return Err(e);
                }
            }
        }
    }
    out.write_all(&buf)?;
    out.flush()
}

impl CsvWriter {
    /// Starts a CSV at `path` (standard output without one) and writes its header: `time`, then `header`, quoted where needed.
    pub fn create(path: Option<&Path>, header: &[String]) -> Result<Self> {
        let (mut out, what): (Out, String) = match path {
            Some(p) => (
                Box::new(
                    fmi_import::files::create(p, "output file")
                        .map_err(io(format!("creating {}", p.display())))?,
                ),
                p.display().to_string(),
            ),
            None => (Box::new(std::io::stdout()), "standard output".into()),
        };
        let mut line = String::from("time");
        for h in header {
            line.push(',');
            if h.contains(',') || h.contains('"') {
                line.push_str(&format!("\"{}\"", h.replace('"', "\"\"")));
            } else {
                line.push_str(h);
            }
        }
        line.push('\n');
        out.write_all(line.as_bytes()).map_err(io(format!("writing {what}")))?;
        Ok(CsvWriter {
            what,
            kinds: Vec::new(),
            has_text: false,
            texts: Vec::new(),
            batch: Vec::with_capacity(BATCH + 64),
            text: Vec::new(),
            out: Some(out),
            thread: None,
        })
    }

    /// What each value column holds (all numbers unless set).
    pub fn set_kinds(&mut self, kinds: &[ColumnKind]) {
        self.kinds = kinds.to_vec();
        self.has_text = kinds.contains(&ColumnKind::Text);
    }

    /// The texts of the String columns of the next row.
    pub fn set_texts(&mut self, texts: &[String]) {
        self.texts.clear();
        self.texts.extend_from_slice(texts);
    }

    /// One row; numbers in the shortest form that reads back exactly, whole-number
    /// columns as integers.
    pub fn row(&mut self, time: f64, values: &[f64]) -> Result<()> {
        // Rows with texts are formatted here (the texts change every row), the others on
        // the formatting thread.
        if self.has_text && self.thread.is_none() {
            format_row(time, values, &self.kinds, &self.texts, &mut self.text);
            if self.text.len() >= CHUNK {
                self.write_text()?;
            }
            return Ok(());
        }
        self.batch.push(values.len() as f64);
        self.batch.push(time);
        self.batch.extend_from_slice(values);
        if self.batch.len() >= BATCH {
            self.send_batch()?;
        }
        Ok(())
    }

    fn write_text(&mut self) -> Result<()> {
        let r = match self.out.as_mut() {
            Some(out) => out.write_all(&self.text),
            None => Err(std::io::Error::other("the CSV writer stopped")),
        };
        self.text.clear();
        r.map_err(|e| self.failed(e))
    }

    fn failed(&mut self, e: std::io::Error) -> Error {
        Error::Io { what: format!("writing {}", self.what), source: e }
    }

    /// The thread's own error once it has stopped (or a generic one).
    fn thread_error(&mut self) -> Error {
        let e = match self.thread.take() {
            Some((tx, handle)) => {
                drop(tx);
                match handle.join() {
                    Ok(Err(e)) => e,
                    _ => std::io::Error::other("the CSV writer stopped"),
                }
            }
            None => std::io::Error::other("the CSV writer stopped"),
        };
        self.failed(e)
    }

    fn send_batch(&mut self) -> Result<()> {
        if self.thread.is_none() {
            if !self.text.is_empty() {
                self.write_text()?;
            }
            let Some(out) = self.out.take() else {
                return Err(self.failed(std::io::Error::other("the CSV writer stopped")));
            };
            let (tx, rx) = std::sync::mpsc::sync_channel(4);
            let kinds = self.kinds.clone();
            let handle = std::thread::Builder::new()
                .name("csv-writer".into())
                .spawn(move || writer(out, kinds, rx))
                .map_err(|e| Error::Io {
                    what: "starting the CSV writer thread".into(),
                    source: e,
                })?;
            self.thread = Some((tx, handle));
        }
        let rows = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH + 64));
        let sent =
            self.thread.as_ref().map(|(tx, _)| tx.send(Msg::Rows(rows)).is_ok()).unwrap_or(false);
        if sent {
            Ok(())
        } else {
            Err(self.thread_error())
        }
    }

    /// Writes out every row so far.
    pub fn flush(&mut self) -> Result<()> {
        if self.thread.is_none() && self.batch.is_empty() {
            self.write_text()?;
            return match self.out.as_mut().map(|o| o.flush()) {
                Some(Err(e)) => Err(self.failed(e)),
                _ => Ok(()),
            };
        }
        self.send_batch()?;
        let (reply, answer) = std::sync::mpsc::sync_channel(1);
        let asked =
            self.thread.as_ref().map(|(tx, _)| tx.send(Msg::Flush(reply)).is_ok()).unwrap_or(false);
        match (asked, answer.recv()) {
            (true, Ok(Ok(()))) => Ok(()),
            (true, Ok(Err(e))) => {
                let _ = self.thread_error();
                Err(self.failed(e))
            }
            _ => Err(self.thread_error()),
        }
    }
}

impl Drop for CsvWriter {
    fn drop(&mut self) {
        let _ = self.flush();
        if let Some((tx, handle)) = self.thread.take() {
            drop(tx);
            let _ = handle.join();
        }
    }
}

/// The records of a CSV text as the csv crate reads them (RFC 4180: quoted fields may hold
/// commas, quotes and line breaks, so a header the writer quoted reads back), one at a
/// time with the line it starts on; fields trimmed, blank lines skipped and, for tables
/// that allow them, lines starting with `#`.
struct Records<'t> {
    reader: csv::Reader<&'t [u8]>,
    record: csv::StringRecord,
    comments: bool,
}

impl<'t> Records<'t> {
    fn new(text: &'t str, comments: bool) -> Self {
        let reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .comment(comments.then_some(b'#'))
            .from_reader(text.as_bytes());
        Records { reader, record: csv::StringRecord::new(), comments }
    }

    fn next(
        &mut self,
        bad: &dyn Fn(usize, String) -> Error,
    ) -> Result<Option<(usize, Vec<String>)>> {
        loop {
            let more = self.reader.read_record(&mut self.record).map_err(|e| {
                let line = e.position().map_or(0, |p| p.line() as usize);
                bad(line, format!("not a CSV record: {e}"))
            })?;
            if !more {
                return Ok(None);
            }
            let line = self.record.position().map_or(0, |p| p.line() as usize);
            let blank = self.record.iter().all(str::is_empty);
            let comment = self.comments && self.record.get(0).is_some_and(|f| f.starts_with('#'));
            if !blank && !comment {
                return Ok(Some((line, self.record.iter().map(str::to_string).collect())));
            }
        }
    }
}

/// A CSV with a header and cells as text, as a run or a sweep wrote it (for tools that
/// read results back, such as `rampsim plot`).
#[derive(Debug, Clone)]
pub struct TextTable {
    /// The column names, in the header's order.
    pub names: Vec<String>,
    /// The rows, one cell per column.
    pub rows: Vec<Vec<String>>,
}

/// A row's line in its file and its cells.
type LineCells = (usize, Vec<String>);

/// A table's header and its rows, each with the line it starts on and as long as the
/// header (at most [`fmi_import::archive::MAX_TABLE`] bytes; a byte-order mark skipped;
/// lines starting with `#` skipped where `comments`).
fn read_rows(path: &Path, comments: bool) -> Result<(Vec<String>, Vec<LineCells>)> {
    let text = fmi_import::archive::read_text(path, fmi_import::archive::MAX_TABLE, "table")
        .map_err(io(format!("reading {}", path.display())))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let bad = |line: usize, msg: String| table_error(path, line, msg);
    let mut records = Records::new(text, comments);
    let (_, names) = records.next(&bad)?.ok_or_else(|| bad(1, "the file has no header".into()))?;
    let mut rows = Vec::new();
    while let Some((line, cells)) = records.next(&bad)? {
        if cells.len() != names.len() {
            return Err(bad(
                line,
                format!("{} cells where the header has {}", cells.len(), names.len()),
            ));
        }
        rows.push((line, cells));
    }
    Ok((names, rows))
}

fn table_error(path: &Path, line: usize, msg: String) -> Error {
    Error::Csv(format!("{}, line {line}: {msg}", path.display()))
}

impl TextTable {
    /// Reads the table at `path` (at most [`fmi_import::archive::MAX_TABLE`] bytes); every
    /// row must be as long as the header.
    pub fn read(path: &Path) -> Result<Self> {
        let (names, rows) = read_rows(path, false)?;
        Ok(TextTable { names, rows: rows.into_iter().map(|r| r.1).collect() })
    }

    /// A column as numbers (NaN where a cell is not one), or None if there is no such column.
    pub fn numbers(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| r[k].parse::<f64>().unwrap_or(f64::NAN)).collect())
    }
}

/// Some columns of a CSV as numbers, read as a stream: only the columns asked for are
/// kept (8 bytes a value), never the file's text, so that a run of a million rows is read
/// in the memory its chosen columns take (for `rampsim plot` and `rampsim replay`).
#[derive(Debug, Clone)]
pub struct ColumnTable {
    /// Every column name, in the header's order.
    pub names: Vec<String>,
    /// Per column, its values where it was asked for (NaN where a cell is not a number).
    pub columns: Vec<Option<Vec<f64>>>,
    /// The number of rows.
    pub rows: usize,
}

impl ColumnTable {
    /// The header of the table at `path` (a regular file only).
    pub fn header(path: &Path) -> Result<Vec<String>> {
        Ok(Self::read(path, |_, _| false)?.names)
    }

    /// Reads the table at `path` (at most [`fmi_import::archive::MAX_TABLE`] bytes), keeping
    /// the columns for which `keep(index, name)` is true; every row must be as long as the
    /// header.
    pub fn read(path: &Path, keep: impl Fn(usize, &str) -> bool) -> Result<Self> {
        let file = fmi_import::files::open_read(path, "table")
            .map_err(io(format!("reading {}", path.display())))?;
        let max = fmi_import::archive::MAX_TABLE;
        let len = file.metadata().map_err(io(format!("reading {}", path.display())))?.len();
        if len > max {
            return Err(table_error(
                path,
                0,
                format!("the table is {len} bytes, more than the {max} one may have"),
            ));
        }
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(std::io::Read::take(std::io::BufReader::new(file), max + 1));
        let bad = |line: u64, msg: String| table_error(path, line as usize, msg);
        let mut record = csv::ByteRecord::new();
        let mut names: Option<Vec<String>> = None;
        let mut columns: Vec<Option<Vec<f64>>> = Vec::new();
        let mut rows = 0;
        loop {
            let more = reader.read_byte_record(&mut record).map_err(|e| {
                bad(e.position().map_or(0, |p| p.line()), format!("not a CSV record: {e}"))
            })?;
            if !more {
                break;
            }
            let line = record.position().map_or(0, |p| p.line());
            if record.iter().all(<[u8]>::is_empty) {
                continue;
            }
            let Some(names) = &names else {
                let header: Vec<String> =
                    record.iter().map(|f| String::from_utf8_lossy(f).into_owned()).collect();
                columns =
                    header.iter().enumerate().map(|(i, n)| keep(i, n).then(Vec::new)).collect();
                names = Some(header);
                if columns.iter().all(Option::is_none) {
                    break;
                }
                continue;
            };
            if record.len() != names.len() {
                return Err(bad(
                    line,
                    format!("{} cells where the header has {}", record.len(), names.len()),
                ));
            }
            for (c, f) in columns.iter_mut().zip(record.iter()) {
                if let Some(c) = c {
                    c.push(
                        std::str::from_utf8(f)
                            .ok()
                            .and_then(|t| t.parse::<f64>().ok())
                            .unwrap_or(f64::NAN),
                    );
                }
            }
            rows += 1;
        }
        // A file that grew past the limit while it was read was cut at it: refused, not
        // read short.
        if reader.position().byte() > max {
            return Err(table_error(
                path,
                0,
                format!("the table grew past {max} bytes while it was read"),
            ));
        }
        let names = names.ok_or_else(|| bad(1, "the file has no header".into()))?;
        Ok(ColumnTable { names, columns, rows })
    }

    /// A kept column's values, by name.
    pub fn numbers(&self, name: &str) -> Option<&[f64]> {
        let k = self.names.iter().position(|n| n == name)?;
        self.columns[k].as_deref()
    }
}

/// A CSV of numbers with a header: named columns, rows of values (a study's table of
/// value sets, such as a site's sea states). Lines starting with `#` are comments.
#[derive(Debug, Clone)]
pub struct NumberTable {
    /// The column names, in the header's order.
    pub names: Vec<String>,
    /// The rows, one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl NumberTable {
    /// Reads the table at `path`; every cell must be a finite number and every row as long as the header.
    pub fn read(path: &Path) -> Result<Self> {
        let (names, records) = read_rows(path, true)?;
        let rows = records
            .iter()
            .map(|(line, cells)| {
                cells
                    .iter()
                    .zip(&names)
                    .map(|(c, n)| {
                        c.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                            table_error(
                                path,
                                *line,
                                format!("\"{c}\" in column \"{n}\" is not a finite number"),
                            )
                        })
                    })
                    .collect::<Result<Vec<f64>>>()
            })
            .collect::<Result<_>>()?;
        Ok(NumberTable { names, rows })
    }
}

/// An input table: a `time` column and one column per input, linearly interpolated and
/// held constant outside its range.
#[derive(Debug, Clone)]
pub struct InputTable {
    /// The input columns' names, in the header's order (without `time`).
    pub names: Vec<String>,
    /// The rows' times, never decreasing \[s\].
    pub time: Vec<f64>,
    /// Each input column's values, one per row (`true` and `false` read as 1 and 0).
    pub columns: Vec<Vec<f64>>,
}

impl InputTable {
    /// Reads the input file at `path`: `time` first, no name twice, finite numbers, times that do not decrease, at least one row.
    pub fn read(path: &Path) -> Result<Self> {
        let text =
            fmi_import::archive::read_text(path, fmi_import::archive::MAX_TABLE, "input file")
                .map_err(io(format!("reading {}", path.display())))?;
        // Spreadsheets write a UTF-8 byte-order mark first.
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        let bad = |line: usize, msg: String| {
            Error::Csv(format!("{}, line {line}: {msg}", path.display()))
        };
        let mut records = Records::new(text, false);
        let (_, names) = records.next(&bad)?.ok_or_else(|| bad(1, "the file is empty".into()))?;
        if names.first().map(String::as_str) != Some("time") {
            return Err(bad(
                1,
                format!(
                    "the first column must be \"time\", not \"{}\"",
                    names.first().cloned().unwrap_or_default()
                ),
            ));
        }
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(bad(1, format!("the column \"{n}\" appears twice")));
            }
        }
        let mut time = Vec::new();
        let mut columns = vec![Vec::new(); names.len() - 1];
        while let Some((line, cells)) = records.next(&bad)? {
            if cells.len() != names.len() {
                return Err(bad(
                    line,
                    format!("{} cells where the header has {}", cells.len(), names.len()),
                ));
            }
            let mut vals = Vec::with_capacity(cells.len());
            for (c, cell) in cells.iter().enumerate() {
                // Boolean columns may say true and false (as fmpy's and spreadsheets' do).
                let v: f64 = match cell.to_ascii_lowercase().as_str() {
                    "true" if c > 0 => 1.0,
                    "false" if c > 0 => 0.0,
                    t => t.parse().map_err(|_| {
                        bad(line, format!("\"{cell}\" in column \"{}\" is not a number", names[c]))
                    })?,
                };
                if !v.is_finite() {
                    return Err(bad(line, format!("{v} in column \"{}\" is not finite", names[c])));
                }
                vals.push(v);
            }
            if let Some(&last) = time.last() {
                if vals[0] < last {
                    return Err(bad(line, "time must not decrease".into()));
                }
            }
            time.push(vals[0]);
            for (c, v) in vals[1..].iter().enumerate() {
                columns[c].push(*v);
            }
        }
        if time.is_empty() {
            return Err(bad(2, "the file has a header but no rows".into()));
        }
        Ok(InputTable { names: names[1..].to_vec(), time, columns })
    }

    /// The value of `column` at `t` held piecewise constant: that of the last row at or
    /// before t (rows within a millionth of `step` of t count as at t), the first row's
    /// before the table, the last row's after it, as fmpy holds discrete inputs.
    pub fn held(&self, column: usize, t: f64, step: f64) -> f64 {
        let (ts, xs) = (&self.time, &self.columns[column]);
        let tol = 1e-6 * step + 4.0 * f64::EPSILON * t.abs();
        let i = ts.partition_point(|&x| x <= t + tol);
        xs[i.saturating_sub(1).min(xs.len() - 1)]
    }

    /// The value of `column` at `t`, linearly interpolated.
    pub fn value(&self, column: usize, t: f64) -> f64 {
        let (ts, xs) = (&self.time, &self.columns[column]);
        let i = ts.partition_point(|&x| x <= t);
        if i == 0 {
            return xs[0];
        }
        if i >= ts.len() {
            return xs[ts.len() - 1];
        }
        let (t0, t1) = (ts[i - 1], ts[i]);
        if t1 == t0 {
            return xs[i];
        }
        xs[i - 1] + (xs[i] - xs[i - 1]) * (t - t0) / (t1 - t0)
    }
}

/// Every sample as a CSV row, the initial point first.
impl Observer for CsvWriter {
    fn column_kinds(&mut self, kinds: &[ColumnKind]) {
        self.set_kinds(kinds);
    }
    fn sample_texts(&mut self, texts: &[String]) {
        self.set_texts(texts);
    }
    fn sample(&mut self, _step: u64, time: f64, values: &[f64]) -> Result<()> {
        self.row(time, values)
    }
    fn finish(&mut self, _ok: bool) -> Result<()> {
        self.flush()
    }
}

#[cfg(test)]
mod format_tests {
    use super::*;

    #[test]
    fn a_column_table_keeps_only_the_columns_asked_for() {
        let d = std::env::temp_dir().join(format!("cosim-columns-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("dir");
        let path = d.join("run.csv");
        std::fs::write(&path, "time,\"a,b\",c\n0,1,x\n\n0.1,2,3\n").expect("write");
        let t = ColumnTable::read(&path, |i, n| i == 0 || n == "c").expect("read");
        assert_eq!(t.names, ["time", "a,b", "c"]);
        assert_eq!((t.rows, t.numbers("time")), (2, Some(&[0.0, 0.1][..])));
        assert!(t.numbers("a,b").is_none());
        let c = t.numbers("c").expect("c");
        assert!(c[0].is_nan() && c[1] == 3.0);
        assert_eq!(ColumnTable::header(&path).expect("header"), t.names);
        std::fs::write(&path, "time,a\n0,1\n0.1\n").expect("write");
        let e = ColumnTable::read(&path, |_, _| true).expect_err("short row").to_string();
        assert!(e.contains("line 3: 1 cells where the header has 2"), "{e}");
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn a_header_the_writer_quotes_reads_back_as_an_input_file() {
        // Regression: the readers split the header on every comma, so an output named
        // like an array element, x[1,2], did not read back.
        let path = std::env::temp_dir().join(format!("csv-quoted-{}.csv", std::process::id()));
        {
            let mut w = CsvWriter::create(Some(&path), &["x[1,2]".into(), "say \"hi\"".into()])
                .expect("create");
            w.row(0.0, &[1.5, 2.0]).expect("row");
            w.row(1.0, &[2.5, 3.0]).expect("row");
            w.flush().expect("flush");
        }
        let t = InputTable::read(&path).expect("reads back");
        assert_eq!(t.names, ["x[1,2]", "say \"hi\""]);
        assert_eq!(t.columns[0], [1.5, 2.5]);
        std::fs::write(&path, "# a comment, with a comma\nhs,tp\n\n 1.5 , 8\n# another\n2,9\n")
            .expect("write");
        let n = NumberTable::read(&path).expect("number table");
        assert_eq!(n.names, ["hs", "tp"]);
        assert_eq!(n.rows, [[1.5, 8.0], [2.0, 9.0]]);
        std::fs::write(&path, "hs,tp\n1,2\n3\n").expect("write");
        let e = NumberTable::read(&path).unwrap_err().to_string();
        assert!(e.contains("line 3: 1 cells where the header has 2"), "{e}");
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn rows_read_back_exactly_and_name_non_finite_values() {
        let path = std::env::temp_dir().join(format!("csv-format-{}.csv", std::process::id()));
        let values = [
            0.1,
            -2.5e-300,
            1e16,
            123456789.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
        ];
        {
            let mut w = CsvWriter::create(Some(&path), &["a".into()]).expect("create");
            w.row(0.30000000000000004, &values).expect("row");
        }
        let text = std::fs::read_to_string(&path).expect("read");
        let _ = std::fs::remove_file(&path);
        let row: Vec<&str> = text.lines().nth(1).expect("a row").split(',').collect();
        assert_eq!(row[0].parse::<f64>().ok(), Some(0.30000000000000004));
        for (s, v) in row[1..].iter().zip(values) {
            if v.is_nan() {
                assert_eq!(*s, "NaN");
            } else {
                assert_eq!(s.parse::<f64>().ok().map(f64::to_bits), Some(v.to_bits()), "{s}");
            }
        }
        assert_eq!(&row[6..8], &["inf", "-inf"]);
    }

    #[test]
    fn wide_rows_formatted_on_the_second_thread_all_arrive_in_order() {
        let path = std::env::temp_dir().join(format!("csv-threaded-{}.csv", std::process::id()));
        let n = 20_000;
        {
            let mut w = CsvWriter::create(
                Some(&path),
                &(0..8).map(|i| format!("c{i}")).collect::<Vec<_>>(),
            )
            .expect("create");
            let (r, z) = (ColumnKind::Number, ColumnKind::Whole);
            w.set_kinds(&[r, z, r, r, r, r, r, z]);
            for i in 0..n {
                let x = i as f64;
                w.row(x * 0.1, &[x / 3.0, x, -x, 1e-7 * x, x * x, f64::NAN, 0.5, (i % 2) as f64])
                    .expect("row");
                if i == n / 2 {
                    w.flush().expect("flush mid-run");
                }
            }
        }
        let text = std::fs::read_to_string(&path).expect("read");
        let _ = std::fs::remove_file(&path);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), n + 1);
        for (i, l) in lines[1..].iter().enumerate() {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 9, "{l}");
            assert_eq!(f[0].parse::<f64>().ok(), Some(i as f64 * 0.1));
            assert_eq!(f[1].parse::<f64>().ok(), Some(i as f64 / 3.0));
            assert_eq!(f[2], i.to_string());
            assert_eq!(f[8], (i % 2).to_string());
        }
    }

    #[test]
    fn integers_print_as_integers_across_the_range_of_int64() {
        // Regression: 2^53, the largest integer rampsim exchanges, printed as
        // "9007199254740992.0".
        let values = [
            9_007_199_254_740_992.0,
            -9_007_199_254_740_992.0,
            4_611_686_018_427_387_904.0,
            -I64_END,
            1e300,
            0.5,
        ];
        let mut buf = Vec::new();
        format_row(1.0, &values, &[ColumnKind::Whole; 6], &[], &mut buf);
        assert_eq!(
            String::from_utf8(buf).expect("UTF-8"),
            "1.0,9007199254740992,-9007199254740992,4611686018427387904,-9223372036854775808,1e+300,0.5\n"
        );
    }
}
