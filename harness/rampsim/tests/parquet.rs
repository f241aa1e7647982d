//! `--output-format parquet`: the same rows as the CSV, typed columns (Reals DOUBLE,
//! Integers and Booleans INT64, Strings UTF-8), and a run that fails keeps its rows in a
//! valid file.

#![allow(clippy::unwrap_used)]

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
mod common;
use common::{fmu, rampsim, text, tmp, FOLD_OVER};

/// The file's rows as text cells, as the CSV writes them.
fn rows(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let r = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let names = r
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let rows = r
        .get_row_iter(None)
        .unwrap()
        .map(|row| {
            row.unwrap()
                .get_column_iter()
                .map(|(_, f)| match f {
                    Field::Double(x) => format!("{x:?}"),
                    Field::Long(i) => i.to_string(),
                    Field::Str(s) => s.clone(),
                    other => panic!("unexpected {other:?}"),
                })
                .collect()
        })
        .collect();
    (names, rows)
}

#[test]
fn parquet_holds_the_csvs_rows_typed() {
    let d = tmp("parquet");
    let typed = fmu("Typed");
    let (csv, pq) = (d.join("t.csv"), d.join("t.parquet"));
    for out in [&csv, &pq] {
        let o = rampsim(&[
            "simulate",
            typed.to_str().unwrap(),
            "--stop-time",
            "2",
            "--start-value",
            "ui=3",
            "--start-value",
            "ub=true",
            "--output-file",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
    }
    let (names, got) = rows(&pq);
    let table = cosim::csv::TextTable::read(&csv).unwrap();
    assert_eq!(names, table.names);
    let want = table.rows;
    assert_eq!(got.len(), 21);
    for (g, w) in got.iter().zip(&want) {
        for (a, b) in g.iter().zip(w) {
            // Numbers compare by value (the CSV writes 3 for an integer, 0.5 for a Real).
            let same = a == b
                || a.parse::<f64>()
                    .ok()
                    .zip(b.parse::<f64>().ok())
                    .is_some_and(|(x, y)| x.to_bits() == y.to_bits());
            assert!(same, "{a} against {b}\n{g:?}\n{w:?}");
        }
    }
    // --output-format parquet needs a file.
    let o = rampsim(&["simulate", typed.to_str().unwrap(), "--output-format", "parquet"]);
    assert!(text(&o).1.contains("--output-format parquet needs --output-file"), "{}", text(&o).1);
}

#[test]
fn a_failing_run_keeps_its_rows_in_a_valid_parquet_file() {
    let d = tmp("parquet-fail");
    let pq = d.join("f.parquet");
    let plant = fmu("ShipRampShip");
    let mut args = vec![
        "simulate",
        plant.to_str().unwrap(),
        "--stop-time",
        "60",
        "--output",
        "ramp.pitch",
        "--output-file",
        pq.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(FOLD_OVER);
    let o = rampsim(&args);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o).1);
    let (names, got) = rows(&pq);
    assert_eq!(names, ["time", "ramp.pitch"]);
    assert!(got.len() > 50 && got.len() < 600, "{} rows", got.len());
}
