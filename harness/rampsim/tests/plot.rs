//! `rampsim plot` on a run's CSV and on a sweep's table: the PNG exists, has the figure's
//! size, is not blank, and changes with what it is asked to draw; bad columns are named.

#![allow(clippy::unwrap_used)]

use std::path::Path;
mod common;
use common::{fmu, rampsim, root, text, tmp};

/// Width, height and the fraction of pixels that are not white.
fn png_stats(path: &Path) -> (u32, u32, f64) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let px = &buf[..info.buffer_size()];
    let n = px.len() / channels;
    let inked = px.chunks(channels).filter(|p| p.iter().take(3).any(|&c| c < 240)).count();
    (info.width, info.height, inked as f64 / n as f64)
}

#[test]
fn a_runs_csv_and_a_sweeps_table_become_figures() {
    let d = tmp("plot");
    let csv = d.join("run.csv");
    let o = rampsim(&[
        "simulate",
        fmu("ShipRampShip").to_str().unwrap(),
        "--stop-time",
        "60",
        "--output",
        "ramp.pitch,attach.dz,tcraft.heave",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let (all, one) = (d.join("all.png"), d.join("one.png"));
    for (png, extra) in [(&all, vec![]), (&one, vec!["--output", "attach.dz"])] {
        let mut args = vec!["plot", csv.to_str().unwrap(), "--output-file", png.to_str().unwrap()];
        args.extend(extra);
        let o = rampsim(&args);
        assert!(o.status.success(), "{}", text(&o).1);
    }
    let (w, h, ink) = png_stats(&all);
    assert_eq!(w, 1100);
    assert!(h > png_stats(&one).1, "three panels are taller than one: {h}");
    assert!(ink > 0.02, "the figure is blank: {ink}");
    assert_ne!(std::fs::read(&all).unwrap(), std::fs::read(&one).unwrap());

    // A sweep over ramp length and heading: a heat map by default, lines along one of them.
    let table = d.join("smoke.csv");
    let o = rampsim(&["sweep", root().join("studies/smoke.toml").to_str().unwrap(), "--output-file", table.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", text(&o).1);
    let (map, line) = (d.join("map.png"), d.join("line.png"));
    let o = rampsim(&["plot", table.to_str().unwrap(), "--output-file", map.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o).1);
    let o = rampsim(&[
        "plot",
        table.to_str().unwrap(),
        "--output-file",
        line.to_str().unwrap(),
        "--x",
        "plant.heading.initial",
        "--output",
        "pitch_amplitude,dz_rms",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let (mw, _, mink) = png_stats(&map);
    assert_eq!(mw, 1100);
    assert!(mink > 0.3, "a heat map fills its grid: {mink}");
    assert!(png_stats(&line).2 > 0.02);

    // A polar plot over heading (radians in this table).
    let polar = d.join("polar.png");
    let o = rampsim(&[
        "plot",
        table.to_str().unwrap(),
        "--output-file",
        polar.to_str().unwrap(),
        "--polar",
        "--x",
        "plant.heading.initial",
        "--output",
        "pitch_amplitude",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let (pw, ph, pink) = png_stats(&polar);
    assert_eq!((pw, ph), (900, 560));
    assert!(pink > 0.01);

    // Bad requests are named.
    let o = rampsim(&["plot", csv.to_str().unwrap(), "--output-file", one.to_str().unwrap(), "--output", "attach.dzz"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("has no column \"attach.dzz\"") && text(&o).1.contains("did you mean \"attach.dz\""), "{}", text(&o).1);
    let not_a_table = d.join("x.csv");
    std::fs::write(&not_a_table, "a,b\n1,2\n").unwrap();
    let o = rampsim(&["plot", not_a_table.to_str().unwrap(), "--output-file", one.to_str().unwrap()]);
    assert!(text(&o).1.contains("neither a run's results"), "{}", text(&o).1);
}
