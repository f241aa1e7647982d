//! `rampsim plot`: a PNG from a results table, as a person would rather look at it than
//! read it. A run's CSV (a `time` column first) gives one panel per chosen column against
//! time. A sweep's table (`cell,configuration,…`) gives its metrics against one swept
//! variable (a line per configuration), or one metric as a heat map over two.
//!
//! In a sweep table the swept variables are the columns after `configuration` that name
//! `instance.variable` (they hold a dot), those equal row by row counted once (one sweep's
//! variables); the metrics are the rest before `error`.

use anyhow::{bail, Context, Result};
use cosim::csv::TextTable;
use plots::{heat_map, lines, Panel};
use std::path::Path;

/// A named line: its label, x and y.
type Line = (String, Vec<f64>, Vec<f64>);

/// A line as a panel draws it: its name, its x and its y.
type LineRef<'a> = (&'a str, &'a [f64], &'a [f64]);

/// Panels at most on one figure.
const MAX_PANELS: usize = 8;

pub struct PlotArgs<'a> {
    pub table: &'a Path,
    pub output_file: &'a Path,
    pub output: &'a [String],
    pub x: Option<&'a str>,
    pub y: Option<&'a str>,
    pub configuration: Option<&'a str>,
    pub title: Option<&'a str>,
    /// A polar plot over x, a heading: each metric over its largest, a curve per configuration.
    pub polar: bool,
    /// The unit of x on a polar plot: "deg" or "rad" (default: rad if every |x| <= 2π).
    pub angle_unit: Option<&'a str>,
}

/// Draws the figure into a temporary PNG, then copies it to `--output-file` through
/// `fmi_import::files::create` (the figure library opens its path itself, and a FIFO that
/// no process reads would keep that open waiting): a file, `/dev/stdout` or a pipe.
pub fn plot(a: &PlotArgs) -> Result<()> {
    let tmp = tempfile::Builder::new()
        .prefix("rampsim-plot-")
        .suffix(".png")
        .tempfile()
        .context("a temporary file for the figure")?;
    draw(&PlotArgs { output_file: tmp.path(), ..*a })?;
    let mut out = fmi_import::files::create(a.output_file, "output file")
        .with_context(|| format!("writing {}", a.output_file.display()))?;
    std::io::copy(&mut std::fs::File::open(tmp.path())?, &mut out)
        .with_context(|| format!("writing {}", a.output_file.display()))?;
    Ok(())
}

fn draw(a: &PlotArgs) -> Result<()> {
    // The header first: a run is read as a stream of the columns it plots (a run of a
    // million rows in the memory of those columns), a sweep's table whole.
    let names = cosim::csv::ColumnTable::header(a.table)?;
    plots::init_font();
    let is_sweep = names.len() >= 3
        && names[0] == "cell"
        && names[1] == "configuration"
        && names.last().is_some_and(|n| n == "error");
    if is_sweep {
        sweep_plot(&TextTable::read(a.table)?, a)
    } else if names.first().is_some_and(|n| n == "time") {
        run_plot(&names, a)
    } else {
        bail!(
            "{}: neither a run's results (a \"time\" column first) nor a sweep's table (\"cell,configuration,...,error\"); its columns: {}",
            a.table.display(),
            names.join(", ")
        )
    }
}

/// Chosen columns that exist, or an error naming the unknown one and what there is.
fn chosen<'t>(
    names: &'t [String],
    asked: &[String],
    default: Vec<&'t str>,
    path: &Path,
) -> Result<Vec<&'t str>> {
    if asked.is_empty() {
        return Ok(default);
    }
    asked
        .iter()
        .map(|c| {
            names.iter().find(|n| *n == c).map(String::as_str).with_context(|| {
                format!(
                    "{} has no column \"{c}\"{}",
                    path.display(),
                    cosim::system::did_you_mean(c, names.iter().map(String::as_str))
                )
            })
        })
        .collect()
}

/// Panel titles: the figure's title (`--title`, or the table's file name) and the first
/// column on the first panel, the column alone on the others.
fn panel_titles(a: &PlotArgs, cols: &[&str]) -> Vec<String> {
    let title = a.title.map(String::from).unwrap_or_else(|| {
        a.table.file_name().map_or(String::new(), |f| f.to_string_lossy().into_owned())
    });
    cols.iter()
        .enumerate()
        .map(|(i, c)| if i == 0 { format!("{title}: {c}") } else { c.to_string() })
        .collect()
}

/// One panel per column of `cols`, with the lines `series` gives it, against `x_label`.
fn draw_panels(
    a: &PlotArgs,
    cols: &[&str],
    x_label: &str,
    series: Vec<Vec<LineRef<'_>>>,
) -> Result<()> {
    let titles = panel_titles(a, cols);
    let panels: Vec<Panel> = cols
        .iter()
        .zip(series)
        .zip(&titles)
        .map(|((c, lines), title)| Panel { title, y_label: c, lines })
        .collect();
    lines(a.output_file, x_label, &panels)
}

fn too_many(n: usize, path: &Path) -> Result<()> {
    if n > MAX_PANELS {
        bail!("{}: {n} columns to plot, more than the {MAX_PANELS} panels of one figure: choose some with --output A,B,...", path.display());
    }
    if n == 0 {
        bail!("{}: no column to plot", path.display());
    }
    Ok(())
}

fn run_plot(names: &[String], a: &PlotArgs) -> Result<()> {
    let cols =
        chosen(names, a.output, names.iter().skip(1).map(String::as_str).collect(), a.table)?;
    too_many(cols.len(), a.table)?;
    let t = cosim::csv::ColumnTable::read(a.table, |i, n| i == 0 || cols.contains(&n))?;
    let time = t.numbers("time").unwrap_or_default().to_vec();
    let data: Vec<Vec<f64>> =
        cols.iter().map(|c| t.numbers(c).unwrap_or_default().to_vec()).collect();
    let series: Vec<Vec<LineRef>> =
        cols.iter().zip(&data).map(|(c, y)| vec![(*c, time.as_slice(), y.as_slice())]).collect();
    draw_panels(a, &cols, "time [s]", series)
}

fn sweep_plot(t: &TextTable, a: &PlotArgs) -> Result<()> {
    let inner = &t.names[2..t.names.len() - 1];
    // Swept variables that take each value together (one sweep's `variables`) are one
    // dimension: the first of them stands for it.
    let mut swept: Vec<&str> = Vec::new();
    for n in inner.iter().filter(|n| n.contains('.')) {
        let col = t.numbers(n).unwrap_or_default();
        if !swept.iter().any(|s| {
            t.numbers(s)
                .unwrap_or_default()
                .iter()
                .zip(&col)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        }) {
            swept.push(n);
        }
    }
    let metrics: Vec<&str> =
        inner.iter().filter(|n| !n.contains('.')).map(String::as_str).collect();
    let pick = |v: Option<&str>, default: Option<&str>, what: &str| -> Result<String> {
        let name = v.or(default).with_context(|| {
            format!(
                "{}: choose the {what} with --{what} (the table's swept variables: {})",
                a.table.display(),
                swept.join(", ")
            )
        })?;
        if !t.names.iter().any(|n| n == name) {
            bail!(
                "{} has no column \"{name}\"{}",
                a.table.display(),
                cosim::system::did_you_mean(name, t.names.iter().map(String::as_str))
            );
        }
        Ok(name.to_string())
    };
    let confs: Vec<String> = {
        let mut c: Vec<String> = Vec::new();
        for r in &t.rows {
            if !c.contains(&r[1]) {
                c.push(r[1].clone());
            }
        }
        c
    };
    let x = pick(a.x, swept.first().copied(), "x")?;
    let two = !a.polar && (a.y.is_some() || (a.x.is_none() && swept.len() >= 2));
    if two {
        let y = pick(a.y, swept.get(1).copied(), "y")?;
        let metric =
            chosen(&t.names, a.output, metrics.iter().take(1).copied().collect(), a.table)?;
        let [metric] = metric.as_slice() else {
            bail!("a heat map shows one metric: give one with --output")
        };
        let conf = match a.configuration {
            Some(c) if confs.iter().any(|x| x == c) => c.to_string(),
            Some(c) => bail!(
                "{} has no configuration \"{c}\" (it has: {})",
                a.table.display(),
                confs.join(", ")
            ),
            None => confs.first().cloned().unwrap_or_default(),
        };
        let k = |n: &str| t.names.iter().position(|c| c == n).unwrap_or(0);
        let (kx, ky, km) = (k(&x), k(&y), k(metric));
        let rows: Vec<&Vec<String>> = t.rows.iter().filter(|r| r[1] == conf).collect();
        let num = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
        let mut xs: Vec<f64> = rows.iter().map(|r| num(&r[kx])).filter(|v| v.is_finite()).collect();
        let mut ys: Vec<f64> = rows.iter().map(|r| num(&r[ky])).filter(|v| v.is_finite()).collect();
        for v in [&mut xs, &mut ys] {
            v.sort_by(f64::total_cmp);
            v.dedup();
        }
        if xs.len() < 2 || ys.len() < 2 {
            bail!("{}: a heat map needs at least two values of {x} and of {y}", a.table.display());
        }
        let mut z = vec![vec![f64::NAN; ys.len()]; xs.len()];
        for r in &rows {
            // The values are sorted and unique: a binary search keeps the map linear in its
            // cells (a search along them made a 2000 x 2000 map run for minutes).
            let at = |v: &[f64], x: f64| {
                v.binary_search_by(|p| p.partial_cmp(&x).unwrap_or(std::cmp::Ordering::Less)).ok()
            };
            let (Some(i), Some(j)) = (at(&xs, num(&r[kx])), at(&ys, num(&r[ky]))) else { continue };
            z[i][j] = num(&r[km]);
        }
        let best = (0..xs.len())
            .flat_map(|i| (0..ys.len()).map(move |j| (i, j)))
            .filter(|&(i, j)| z[i][j].is_finite())
            .min_by(|&(a, b), &(c, d)| z[a][b].total_cmp(&z[c][d]));
        let mark = best.map_or((f64::NAN, f64::NAN), |(i, j)| (xs[i], ys[j]));
        let title = a.title.map(String::from).unwrap_or_else(|| {
            format!(
                "{metric} over {x} and {y}{}",
                if conf.is_empty() { String::new() } else { format!(" ({conf})") }
            )
        });
        return heat_map(
            a.output_file,
            &title,
            &xs,
            &ys,
            &z,
            &x,
            &y,
            metric,
            (mark, "the smallest"),
            &[],
            &[],
        );
    }
    let cols = chosen(&t.names, a.output, metrics.clone(), a.table)?;
    too_many(cols.len(), a.table)?;
    let kx = t.names.iter().position(|c| *c == x).unwrap_or(0);
    if a.polar {
        let [metric] = cols.as_slice() else {
            bail!("a polar plot shows one metric: give one with --output")
        };
        let km = t.names.iter().position(|c| c == metric).unwrap_or(0);
        let num = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
        let xs: Vec<f64> = t.rows.iter().map(|r| num(&r[kx])).collect();
        let to_deg = match a.angle_unit {
            Some("deg") => 1.0,
            Some("rad") => 180.0 / std::f64::consts::PI,
            Some(u) => bail!("--angle-unit {u}: give deg or rad"),
            None if xs.iter().all(|x| x.abs() <= 2.0 * std::f64::consts::PI + 1e-9) => {
                180.0 / std::f64::consts::PI
            }
            None => 1.0,
        };
        let top = t
            .rows
            .iter()
            .map(|r| num(&r[km]).abs())
            .filter(|v| v.is_finite())
            .fold(0.0f64, f64::max);
        if top <= 0.0 {
            bail!(
                "{}: {metric} is zero or missing in every row: nothing to draw",
                a.table.display()
            );
        }
        let series: Vec<(String, Vec<(f64, f64)>)> = confs
            .iter()
            .map(|c| {
                let mut pts: Vec<(f64, f64)> = t
                    .rows
                    .iter()
                    .filter(|r| r[1] == *c)
                    .map(|r| (num(&r[kx]) * to_deg, num(&r[km]).abs() / top))
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                pts.sort_by(|p, q| p.0.total_cmp(&q.0));
                (if c.is_empty() { metric.to_string() } else { c.clone() }, pts)
            })
            .collect();
        let refs: Vec<(&str, Vec<(f64, f64)>)> =
            series.iter().map(|(n, p)| (n.as_str(), p.clone())).collect();
        let title = a
            .title
            .map(String::from)
            .unwrap_or_else(|| format!("{metric} over {x} (0 deg to the right, 90 deg up)"));
        return plots::polar(
            a.output_file,
            &title,
            &refs,
            &format!("{metric} / its largest ({top:.4})"),
        );
    }
    let series: Vec<Vec<Line>> = cols
        .iter()
        .map(|m| {
            let km = t.names.iter().position(|c| c == m).unwrap_or(0);
            confs
                .iter()
                .map(|c| {
                    let mut pts: Vec<(f64, f64)> = t
                        .rows
                        .iter()
                        .filter(|r| r[1] == *c)
                        .map(|r| {
                            (
                                r[kx].parse::<f64>().unwrap_or(f64::NAN),
                                r[km].parse::<f64>().unwrap_or(f64::NAN),
                            )
                        })
                        .filter(|p| p.0.is_finite())
                        .collect();
                    pts.sort_by(|p, q| p.0.total_cmp(&q.0));
                    let (xs, ys): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
                    (if c.is_empty() { m.to_string() } else { c.clone() }, xs, ys)
                })
                .collect()
        })
        .collect();
    let series = series
        .iter()
        .map(|s| s.iter().map(|(n, xs, ys)| (n.as_str(), xs.as_slice(), ys.as_slice())).collect())
        .collect();
    draw_panels(a, &cols, &x, series)
}
