//! The tables an assessment reads: the scatter diagram, the sea states and headings
//! (`cosim::csv::NumberTable`), and the cells table (with the csv crate: an error text may
//! hold commas).

use anyhow::{Context, Result};
use std::path::Path;

/// The index of the column `name` among `names`, the columns of the file `path`.
pub(crate) fn column(names: &[String], path: &Path, name: &str) -> Result<usize> {
    names
        .iter()
        .position(|c| c == name)
        .with_context(|| format!("{}: no column {name}", path.display()))
}

/// The cells table at `path`, opened, and its header.
pub(crate) fn cells(path: &Path) -> Result<(csv::Reader<std::fs::File>, Vec<String>)> {
    let mut reader = csv::ReaderBuilder::new()
        .from_path(path)
        .with_context(|| format!("reading {}", path.display()))?;
    let header = reader.headers()?.iter().map(str::to_string).collect();
    Ok((reader, header))
}
