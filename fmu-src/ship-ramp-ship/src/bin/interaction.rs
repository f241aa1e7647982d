//! The headline responses with and without the two hulls' hydrodynamic interaction, in the
//! linear model (docs/model.md §11, `pair::headline_sigmas`): PRY with the minimum springs,
//! the T-Craft on station keeping, `hydro.model = 2`, for each ramp length of the pair
//! database and the headings 0, 45, 90, 135 and 180° in the design seas (JONSWAP Hs
//! 1.88 m Tp 8.8 s, and the Saelid spectrum; 128 components, seed 1): σ of `attach.dz`,
//! the ramp's pitch and roll and the T-Craft's heave and pitch, each hull alone and
//! together.
//!
//! `interaction [PAIR.json]` (the crate's `hydro/pair-medium.json` by default).

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::pair::{headline_sigmas, Interaction, HEADLINE};
use ship_ramp_ship::waves::Spectrum;

fn fail(msg: &str) -> ! {
    eprintln!("interaction: {msg}");
    std::process::exit(2)
}

fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
    let file = std::env::args().nth(1).map_or_else(|| dir.join("pair-medium.json"), Into::into);
    let load = |f: &str| HydroDb::load(&dir.join(f)).unwrap_or_else(|e| fail(&e));
    let dbs = [load("sea-base.json"), load("t-craft.json")];
    let lengths = [5.0, 8.0, 12.0];
    // Every pair read before anything is printed: a wrong file fails at once.
    let pairs: Vec<Interaction> =
        lengths.iter().map(|&l| Interaction::load(&file, l).unwrap_or_else(|e| fail(&e))).collect();
    print!("{:<8} {:>6} {:>8}", "sea", "ramp", "heading");
    for (_, name, _) in HEADLINE {
        print!(" {:>26}", format!("{name} alone / with"));
    }
    println!();
    for (sea, sp) in [
        ("jonswap", Spectrum::jonswap(1.88, 8.8, 3.3, 128, 1)),
        ("saelid", Spectrum::saelid(0.714, 0.257, 0.6655, 128, 1)),
    ] {
        for (&length, pair) in lengths.iter().zip(&pairs) {
            for deg in [0.0f64, 45.0, 90.0, 135.0, 180.0] {
                let s =
                    headline_sigmas(&dbs, pair, &sp, deg.to_radians()).unwrap_or_else(|e| fail(&e));
                print!("{sea:<8} {length:>6.0} {deg:>8.0}");
                for (a, w) in s {
                    print!(" {:>26}", format!("{a:.3} / {w:.3}"));
                }
                println!();
            }
        }
    }
}
