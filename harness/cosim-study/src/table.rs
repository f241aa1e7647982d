//! The results table: rows formatted, checked for a resume, sorted, locked and written
//! by a sweep.

use crate::*;
use cosim::error::{io, Error, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A results row: the cell's index, configuration and swept values, then its metrics or
/// an error (metrics NaN), formatted as `rampsim sweep` writes it: one line, by the `csv`
/// crate's writer (a field with a comma or a quote is quoted).
///
/// A row is one line, so that a resume can tell a complete row from one an interrupted
/// append cut off, and engines that merge rows by line (the Dask driver) keep them whole:
/// a line break in a configuration's name or an error's message becomes a space.
pub fn format_row(study: &Study, cell: &Cell, result: &CellResult) -> String {
    let mut b = zmij::Buffer::new();
    let one_line = |s: &str| s.replace(['\r', '\n'], " ");
    let mut fields: Vec<String> =
        Vec::with_capacity(3 + cell.values.len() + study.file.metrics.len());
    fields.push(cell.index.to_string());
    fields.push(one_line(&study.configurations[cell.configuration].0));
    fields.extend(cell.values.iter().map(|x| b.format(*x).to_string()));
    match result {
        Ok(v) => {
            fields.extend(v.iter().map(|x| b.format(*x).to_string()));
            fields.push(String::new());
        }
        Err(e) => {
            fields.extend(study.file.metrics.iter().map(|_| "NaN".to_string()));
            fields.push(one_line(e));
        }
    }
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::with_capacity(16 * fields.len()));
    // Writing to memory cannot fail, and every field is UTF-8.
    let _ = w.write_record(&fields);
    let mut line =
        w.into_inner().map(|v| String::from_utf8_lossy(&v).into_owned()).unwrap_or_default();
    line.pop();
    line
}

/// The number of fields of a CSV row, with quoted fields (which may hold commas).
pub(crate) fn csv_fields(line: &str) -> usize {
    let (mut n, mut quoted) = (1, false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => n += 1,
            _ => {}
        }
    }
    n
}

/// study's: its header, the study hash its provenance names (a file from another version
/// of the study is refused, not trusted), and every complete row (a number of fields that
/// fits the header, the index of a cell of the study, named once). A last line cut off by
/// an interrupted write has no end of line: it is run again.
pub fn done_cells(study: &Study, path: &Path) -> Result<std::collections::HashSet<usize>> {
    let mut done = std::collections::HashSet::new();
    let text = match fmi_import::archive::read_text(
        path,
        fmi_import::archive::MAX_RESULTS,
        "results table",
    ) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(done),
        Err(e) => return Err(io(format!("reading {}", path.display()))(e)),
    };
    let header = study.header().join(",");
    let mut lines = text.lines();
    if lines.next() != Some(header.as_str()) {
        return Err(bad(path, "exists with other columns than this study's: remove it or choose another --output-file"));
    }
    let complete = if text.ends_with('\n') {
        &text[..]
    } else {
        &text[..text.rfind('\n').map_or(0, |i| i + 1)]
    };
    let rows = complete.lines().skip(1).count();
    if rows > 0 {
        let prov = provenance_path(path);
        let written_by = fmi_import::archive::read_text(
            &prov,
            fmi_import::archive::MAX_DESCRIPTION,
            "provenance file",
        )
        .ok();
        match written_by.as_deref().map(provenance_hash) {
            Some(Some(h)) if h == study.hash => {}
            Some(Some(h)) => {
                return Err(bad(
                    path,
                    format!(
                        "holds results of another version of the study (its provenance names study hash {h}, the study now hashes to {}): \
                            its rows would not be this study's; remove it or choose another --output-file",
                        study.hash
                    ),
                ))
            }
            _ => {
                return Err(bad(
                    path,
                    format!(
                        "has rows but no provenance ({}) naming the study that wrote them: remove it or choose another \
                        --output-file",
                        prov.display()
                    ),
                ))
            }
        }
    }
    let fields = study.header().len();
    for (k, l) in complete.lines().enumerate().skip(1) {
        let line = k + 1;
        let cell = l.split(',').next().and_then(|c| c.parse::<usize>().ok());
        let Some(cell) = cell.filter(|_| csv_fields(l) == fields) else {
            return Err(bad(
                path,
                format!("line {line} is not a row of this study's table ({fields} fields, the cell's index first): repair or remove it"),
            ));
        };
        if cell >= study.cells.len() {
            return Err(bad(
                path,
                format!(
                    "line {line} is a row of cell {cell}, but the study has {} cells",
                    study.cells.len()
                ),
            ));
        }
        if !done.insert(cell) {
            return Err(bad(path, format!("line {line} repeats cell {cell}")));
        }
    }
    Ok(done)
}

/// Puts the rows of a results file in cell order (a resume after `--cells` appends earlier
/// cells after later ones), through a temporary file renamed over it.
pub fn sort_rows(path: &Path) -> Result<()> {
    let text =
        fmi_import::archive::read_text(path, fmi_import::archive::MAX_RESULTS, "results table")
            .map_err(io(format!("reading {}", path.display())))?;
    // A cut-off last line (an interrupted write) is not a row: it stays out of the sort,
    // which would otherwise end it and put it among the rows, and is run again.
    let complete = &text[..text.rfind('\n').map_or(0, |i| i + 1)];
    let mut lines = complete.lines();
    let Some(header) = lines.next() else { return Ok(()) };
    let key =
        |l: &str| l.split(',').next().and_then(|c| c.parse::<usize>().ok()).unwrap_or(usize::MAX);
    let mut rows: Vec<&str> = lines.collect();
    if rows.windows(2).all(|w| key(w[0]) <= key(w[1])) && complete.len() == text.len() {
        return Ok(());
    }
    rows.sort_by_key(|l| key(l));
    let mut out = String::with_capacity(text.len());
    out.push_str(header);
    out.push('\n');
    for r in rows {
        out.push_str(r);
        out.push('\n');
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".sorting");
    let tmp = PathBuf::from(tmp);
    fmi_import::files::write(&tmp, out, "results table")
        .map_err(io(format!("writing {}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(io(format!(
        "renaming {} to {}",
        tmp.display(),
        path.display()
    )))
}

/// Takes the writer's lock of a results table (created if missing), which goes with the
/// returned file and with the process however it ends: every writer and every rewrite of
/// the table (a resume, `--check`'s sort) holds it, so that no rename replaces the file
/// under a sweep that appends to it.
pub fn lock_table(out: &Path) -> Result<std::fs::File> {
    let lock = fmi_import::files::append(out, "results table")
        .map_err(io(format!("opening {}", out.display())))?;
    if lock.try_lock().is_err() {
        return Err(bad(
            out,
            "another sweep is writing this file: wait for it or choose another --output-file",
        ));
    }
    Ok(lock)
}

/// Runs the cells not yet in `out` on `jobs` threads, appending rows in cell order as they
/// complete in order; `progress` is told of each finished cell. Returns (run, failed).
pub fn sweep(
    study: &Study,
    out: &Path,
    jobs: usize,
    cells_only: Option<&[usize]>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(usize, usize)> {
    use std::io::Write;
    let prep = study.prepare()?;
    for w in &prep.warnings {
        eprintln!("rampsim: warning: {w}");
    }
    let header = study.header().join(",");
    // One writer at a time: the table stays locked while this sweep writes it (the lock
    // goes with the process, however it ends).
    let lock = lock_table(out)?;
    // The cells look at a stop request between steps and the writer between rows.
    let _polling = cosim::interrupt::Polling::start();
    let fresh = lock.metadata().map(|m| m.len() == 0).unwrap_or(false);
    let done = if fresh { Default::default() } else { done_cells(study, out)? };
    if !fresh {
        let first =
            fmi_import::archive::read_text(out, fmi_import::archive::MAX_RESULTS, "results table")
                .map_err(io(format!("reading {}", out.display())))?;
        // Drop a cut-off last line before appending: truncated in place, on the locked
        // file (a rewrite of the whole table could itself be cut off).
        if !first.ends_with('\n') {
            let keep = first.rfind('\n').map_or(0, |i| i + 1);
            lock.set_len(keep as u64).map_err(io(format!("writing {}", out.display())))?;
        }
    }
    let todo: Vec<&Cell> = study
        .cells
        .iter()
        .filter(|c| !done.contains(&c.index) && cells_only.is_none_or(|o| o.contains(&c.index)))
        .collect();
    let mut file = fmi_import::files::append(out, "results table")
        .map_err(io(format!("opening {}", out.display())))?;
    if fresh {
        writeln!(file, "{header}").map_err(io(format!("writing {}", out.display())))?;
        write_provenance(study, &prep, out)?;
    }
    let mut failed = 0;
    let (written, total) = sweep_rows(study, &prep, &todo, jobs, progress, &mut |cell, r| {
        // The row and its end of line in one write: a row is never seen without it.
        let mut row = format_row(study, cell, r);
        row.push('\n');
        file.write_all(row.as_bytes()).map_err(io(format!("writing {}", out.display())))?;
        file.flush().map_err(io(format!("writing {}", out.display())))?;
        failed += usize::from(r.is_err());
        Ok(())
    })?;
    if cosim::interrupt::requested() && written < total {
        // A stop the caller asked for (it knows from cosim::interrupt); the message says
        // how far the sweep came.
        return Err(Error::System(format!("interrupted after {written} of {total} cells")));
    }
    drop(file);
    sort_rows(out)?;
    drop(lock);
    Ok((written, failed))
}

/// A cell's result: its metrics, or why it failed.
pub type CellResult = std::result::Result<Vec<f64>, String>;

/// Runs `cells` (of the prepared `study`) on `jobs` threads and hands each result to
/// `sink` in the cells' order, a finished cell waiting for those before it; `progress` is
/// told of each one handed over. A stop request ends the run between cells (a cell it cut
/// short is not handed over). Returns (handed over, cells), with an error from `sink`
/// ending the run.
pub fn sweep_rows(
    study: &Study,
    prep: &Prepared,
    cells: &[&Cell],
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    sink: &mut dyn FnMut(&Cell, &CellResult) -> Result<()>,
) -> Result<(usize, usize)> {
    let total = cells.len();
    // The cells look at a stop request between steps.
    let _polling = cosim::interrupt::Polling::start();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| Error::System(format!("starting {jobs} threads: {e}")))?;
    let (tx, rx) = std::sync::mpsc::channel::<(usize, CellResult)>();
    let mut written = 0;
    // Set when the sink fails: the cells not yet started are not run.
    let failed = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|s| -> Result<()> {
        let failed = &failed;
        s.spawn(move || {
            pool.install(|| {
                use rayon::prelude::*;
                cells.par_iter().enumerate().for_each_with(tx, |tx, (k, cell)| {
                    if cosim::interrupt::requested()
                        || failed.load(std::sync::atomic::Ordering::Relaxed)
                    {
                        return;
                    }
                    let r = run_cell(study, prep, cell);
                    // A cell cut short by the interrupt is no result: it is not handed
                    // over, and a resume runs it again.
                    if r.is_err() && cosim::interrupt::requested() {
                        return;
                    }
                    let _ = tx.send((k, r));
                });
            });
        });
        // Results go out in cell order: a finished cell waits for those before it.
        let mut pending: BTreeMap<usize, CellResult> = BTreeMap::new();
        for (k, r) in rx {
            pending.insert(k, r);
            while let Some(r) = pending.remove(&written) {
                if let Err(e) = sink(cells[written], &r) {
                    failed.store(true, std::sync::atomic::Ordering::Relaxed);
                    return Err(e);
                }
                written += 1;
                progress(written, total);
            }
        }
        Ok(())
    })?;
    Ok((written, total))
}
