//! CSV in and out, with a `time` column first.

use crate::error::{io, Error, Result};
use std::io::Write;
use std::path::Path;

/// Writes rows as they come, so that a run that fails keeps what it had.
pub struct CsvWriter {
    out: Box<dyn Write>,
    what: String,
    line: String,
}

impl CsvWriter {
    pub fn create(path: Option<&Path>, header: &[String]) -> Result<Self> {
        let (out, what): (Box<dyn Write>, String) = match path {
            Some(p) => (
                Box::new(std::io::BufWriter::with_capacity(1 << 16, std::fs::File::create(p).map_err(io(format!("creating {}", p.display())))?)),
                p.display().to_string(),
            ),
            None => (Box::new(std::io::BufWriter::new(std::io::stdout())), "standard output".into()),
        };
        let mut w = CsvWriter { out, what, line: String::new() };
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
        w.out.write_all(line.as_bytes()).map_err(io(format!("writing {}", w.what)))?;
        Ok(w)
    }

    /// One row; numbers in the shortest form that reads back exactly.
    pub fn row(&mut self, time: f64, values: &[f64]) -> Result<()> {
        self.line.clear();
        let mut b = ryu::Buffer::new();
        self.line.push_str(b.format(time));
        for v in values {
            self.line.push(',');
            // ryu writes NaN and infinities as "NaN", "inf", "-inf".
            self.line.push_str(b.format(*v));
        }
        self.line.push('\n');
        let what = &self.what;
        self.out.write_all(self.line.as_bytes()).map_err(|e| Error::Io { what: format!("writing {what}"), source: e })
    }

    pub fn flush(&mut self) -> Result<()> {
        self.out.flush().map_err(io(format!("writing {}", self.what)))
    }
}

impl Drop for CsvWriter {
    fn drop(&mut self) {
        let _ = self.out.flush();
    }
}

/// An input table: a `time` column and one column per input, linearly interpolated and
/// held constant outside its range.
#[derive(Debug, Clone)]
pub struct InputTable {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
}

impl InputTable {
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(io(format!("reading {}", path.display())))?;
        // Spreadsheets write a UTF-8 byte-order mark first.
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        let bad = |line: usize, msg: String| Error::Csv(format!("{}, line {line}: {msg}", path.display()));
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| bad(1, "the file is empty".into()))?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().trim_matches('"').to_string()).collect();
        if names.first().map(String::as_str) != Some("time") {
            return Err(bad(1, format!("the first column must be \"time\", not \"{}\"", names.first().cloned().unwrap_or_default())));
        }
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(bad(1, format!("the column \"{n}\" appears twice")));
            }
        }
        let mut time = Vec::new();
        let mut columns = vec![Vec::new(); names.len() - 1];
        for (i, l) in lines {
            let cells: Vec<&str> = l.split(',').collect();
            if cells.len() != names.len() {
                return Err(bad(i + 1, format!("{} cells where the header has {}", cells.len(), names.len())));
            }
            let mut vals = Vec::with_capacity(cells.len());
            for (c, cell) in cells.iter().enumerate() {
                let v: f64 =
                    cell.trim().parse().map_err(|_| bad(i + 1, format!("\"{}\" in column \"{}\" is not a number", cell.trim(), names[c])))?;
                if !v.is_finite() {
                    return Err(bad(i + 1, format!("{v} in column \"{}\" is not finite", names[c])));
                }
                vals.push(v);
            }
            if let Some(&last) = time.last() {
                if vals[0] < last {
                    return Err(bad(i + 1, "time must not decrease".into()));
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
