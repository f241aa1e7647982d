//! The time-domain plant against its linear frequency-domain model in small seas
//! (docs/model.md §9): for each joint case, hydrodynamic model, heading and sea, σ of
//! every output of `frequency::OUTPUTS` from a 2400 s time-domain run (the first 600 s
//! discarded) and from Σ |H(ω)|² a²/2 over the same components, and the elevation's
//! variance per frequency band at each vessel against the sea's. The T-Craft is on
//! station keeping, the joints carry the minimum springs, and the sea is the design sea
//! scaled to a = 0.02 m. Prints a table and exits 1 if a check fails.
//!
//! usage: `frequency-check [--quick] [--saelid-realisation 1|2]`
//! (`--quick`: the P and PRY cases at 45°; `--saelid-realisation 2`: the Saelid sea as
//! the paper's filter on white noise, compared with its spectrum)

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::JointCase;
use ship_ramp_ship::plant::frequency::{compare_in_small_sea, BANDS, OUTPUTS, SMALL_SEA};
use ship_ramp_ship::waves::{Saelid, Sea, Spectrum};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mut quick, mut old_saelid) = (false, false);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match (a.as_str(), it.clone().next().map(String::as_str)) {
            ("--quick", _) => quick = true,
            ("--saelid-realisation", Some(r @ ("1" | "2"))) => {
                old_saelid = r == "2";
                it.next();
            }
            _ => {
                eprintln!("frequency-check: unknown argument {a:?}\nusage: frequency-check [--quick] [--saelid-realisation 1|2]");
                std::process::exit(2);
            }
        }
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
    let dbs = [
        HydroDb::load(&dir.join("sea-base.json")).expect("sea-base.json"),
        HydroDb::load(&dir.join("t-craft.json")).expect("t-craft.json"),
    ];
    let a = SMALL_SEA;
    let cases: &[(&str, JointCase)] = if quick {
        &[("P", JointCase::Pitch), ("PRY", JointCase::PitchRollYaw)]
    } else {
        &[("P", JointCase::Pitch), ("PR", JointCase::PitchRoll), ("PRY", JointCase::PitchRollYaw)]
    };
    let headings: &[f64] = if quick { &[45.0] } else { &[0.0, 45.0, 90.0] };
    let seas = [
        ("jonswap", Spectrum::jonswap(1.88, 8.8, 3.3, 64, 1)),
        ("saelid", Spectrum::saelid(0.714, 0.257, 0.6655, 64, 1)),
    ];
    println!("time domain (td) against frequency domain (fd), a = {a} m; '-' = below the floor (not checked)");
    let mut failed = 0;
    let mut runs = 0;
    for &(cname, case) in cases {
        for hydro in [1, 2] {
            for &deg in headings {
                for (sname, sp) in &seas {
                    let sea = if *sname == "saelid" && old_saelid {
                        Sea::Saelid(Saelid::new(0.714, 0.257, 0.6655, 0.05, 1, 0.0))
                    } else {
                        Sea::Spectrum(sp.clone())
                    };
                    let h = if hydro == 2 { Some(dbs.clone()) } else { None };
                    let c = compare_in_small_sea(case, deg.to_radians(), h, sea, sp)
                        .expect("a run in the linear range");
                    let fails = c.failures();
                    runs += 1;
                    println!(
                        "\n{cname} hydro.model {hydro}, {deg}°, {sname}: {}",
                        if fails.is_empty() {
                            "pass".to_string()
                        } else {
                            format!("{} FAILED", fails.len())
                        }
                    );
                    let row: Vec<String> = c
                        .outputs
                        .iter()
                        .enumerate()
                        .map(|(i, (td, fd, chk))| {
                            format!(
                                "{}={}",
                                OUTPUTS[i],
                                if *chk { format!("{:.3}", td / fd) } else { "-".into() }
                            )
                        })
                        .collect();
                    println!("  td/fd σ: {}", row.join(" "));
                    for (v, bands) in c.elevation.iter().enumerate() {
                        let r: Vec<String> = bands
                            .iter()
                            .enumerate()
                            .map(|(b, (x, chk))| {
                                format!(
                                    "{}-{}:{}",
                                    BANDS[b],
                                    BANDS[b + 1],
                                    if *chk { format!("{x:.3}") } else { "-".into() }
                                )
                            })
                            .collect();
                        println!(
                            "  elevation at the {} / the sea's, per band [rad/s]: {}",
                            ["Sea Base", "T-Craft"][v],
                            r.join(" ")
                        );
                    }
                    for f in &fails {
                        println!("  FAILED {f}");
                    }
                    failed += usize::from(!fails.is_empty());
                }
            }
        }
    }
    println!("\n{} of {runs} runs pass", runs - failed);
    if failed > 0 {
        std::process::exit(1);
    }
}
