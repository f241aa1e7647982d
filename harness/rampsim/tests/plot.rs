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
    let o = rampsim(&[
        "sweep",
        root().join("studies/smoke.toml").to_str().unwrap(),
        "--output-file",
        table.to_str().unwrap(),
        "--quiet",
    ]);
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
    let o = rampsim(&[
        "plot",
        csv.to_str().unwrap(),
        "--output-file",
        one.to_str().unwrap(),
        "--output",
        "attach.dzz",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).1.contains("has no column \"attach.dzz\"")
            && text(&o).1.contains("did you mean \"attach.dz\""),
        "{}",
        text(&o).1
    );
    let not_a_table = d.join("x.csv");
    std::fs::write(&not_a_table, "a,b\n1,2\n").unwrap();
    let o =
        rampsim(&["plot", not_a_table.to_str().unwrap(), "--output-file", one.to_str().unwrap()]);
    assert!(text(&o).1.contains("neither a run's results"), "{}", text(&o).1);
}

/// Data at the ends of the floating-point range: the axis stays finite (its padding used
/// to be infinite, and the tick marks never ended) and the figure is drawn.
#[test]
fn a_series_at_the_ends_of_the_range_is_drawn() {
    let d = tmp("plot-extremes");
    let csv = d.join("alt.csv");
    let mut s = String::from("time,y,z\n");
    for i in 0..200 {
        s.push_str(&format!(
            "{},{},{}\n",
            i as f64 * 0.1,
            if i % 2 == 0 { 1e308 } else { -1e308 },
            f64::MAX
        ));
    }
    std::fs::write(&csv, s).unwrap();
    let png = d.join("alt.png");
    let o = rampsim(&["plot", csv.to_str().unwrap(), "--output-file", png.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o).1);
    let (w, h, inked) = png_stats(&png);
    assert!(w > 0 && h > 0 && inked > 0.01);
}

/// A run longer than a replay page holds: every stride-th row and the last are drawn,
/// and both the command and the page say so.
#[test]
fn a_long_run_is_replayed_in_a_bounded_number_of_frames() {
    let d = tmp("replay-long");
    let csv = d.join("long.csv");
    let o = rampsim(&[
        "simulate",
        fmu("ShipRampShip").to_str().unwrap(),
        "--stop-time",
        "6000",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let html = d.join("long.html");
    let o = rampsim(&["replay", csv.to_str().unwrap(), "--output-file", html.to_str().unwrap()]);
    let err = text(&o).1;
    assert!(o.status.success(), "{err}");
    assert!(err.contains("rampsim replay: 60001 rows; one in 2 is drawn, and the last (30001 frames: a replay shows at most 50000)"), "{err}");
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("\"rows\":60001") && page.contains("\"stride\":2"));
}
