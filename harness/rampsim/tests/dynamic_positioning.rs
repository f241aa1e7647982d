//! The DynamicPositioning FMU in the loop with the plant (examples/dynamic-positioning.toml):
//! PRY joints, the seakeeping model, the design Saelid sea at 45°, against the plant's
//! spring station keeping and the free T-Craft (docs/controller.md, "Dynamic positioning").

// Test helpers unwrap too: a panic there is the failure report.
#![allow(clippy::unwrap_used)]

mod common;
use common::*;

/// The recorded plant outputs compared.
const SIGNALS: [&str; 5] = [
    "plant.tcraft.surge",
    "plant.tcraft.sway",
    "plant.tcraft.yaw",
    "plant.joint.tc.yaw",
    "plant.joint.sb.yaw",
];

/// Statistics are taken from this time on \[s\], past the loops' start.
const SETTLE: f64 = 300.0;
const STOP: &str = "1800";

/// (σ, max |x|) of each of [`SIGNALS`] from [`SETTLE`] on, for the example run with `starts`.
fn run(name: &str, starts: &[&str]) -> Vec<(f64, f64)> {
    let dir = tmp(&format!("dp-{name}"));
    let csv = dir.join("out.csv");
    let system = root().join("examples/dynamic-positioning.toml");
    let mut args = vec!["run", system.to_str().unwrap(), "--stop-time", STOP, "--quiet"];
    for s in starts {
        args.extend(["--start-value", s]);
    }
    args.extend(["--output-file", csv.to_str().unwrap()]);
    let o = rampsim(&args);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<usize> =
        SIGNALS.iter().map(|s| header.iter().position(|h| h == s).unwrap()).collect();
    let mut data = vec![Vec::new(); SIGNALS.len()];
    let mut last = 0.0;
    for l in lines {
        let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        last = f[0];
        if f[0] >= SETTLE {
            for (d, &c) in data.iter_mut().zip(&cols) {
                d.push(f[c]);
            }
        }
    }
    assert!(last >= 1799.0, "{name}: the run ends at {last} s");
    let _ = std::fs::remove_dir_all(&dir);
    data.iter()
        .map(|x| {
            let n = x.len() as f64;
            let mean = x.iter().sum::<f64>() / n;
            let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
            (sd, x.iter().fold(0.0f64, |m, v| m.max(v.abs())))
        })
        .collect()
}

#[test]
fn dynamic_positioning_holds_the_t_craft_in_the_design_sea_where_the_free_craft_drifts() {
    let dp = run("dp", &[]);
    let spring = run("spring", &["dp.enabled=false", "plant.tcraft.stationKeeping=true"]);
    let free = run("free", &["dp.enabled=false"]);
    println!("sigma / max |x| from {SETTLE} s to {STOP} s:");
    for (k, s) in SIGNALS.iter().enumerate() {
        println!(
            "  {s:<20} DP {:.3} / {:.3}   spring {:.3} / {:.3}   free {:.3} / {:.3}",
            dp[k].0, dp[k].1, spring[k].0, spring[k].1, free[k].0, free[k].1
        );
    }
    // The accuracy docs/controller.md states for this sea: surge and sway within 5 m and
    // their sigma within 1 m, the T-Craft's yaw within 0.3 rad.
    let bounds = [(1.0, 5.0), (1.0, 5.0), (0.15, 0.3)];
    for (k, (sd, most)) in bounds.iter().enumerate() {
        assert!(dp[k].0 <= *sd && dp[k].1 <= *most, "DP {}: {:?}", SIGNALS[k], dp[k]);
    }
    // The bounds tell a held craft from a free one: the free T-Craft drifts off in sway.
    assert!(free[1].1 > 2.0 * bounds[1].1, "the free T-Craft's sway {:?}", free[1]);
    // The spring holds the same sea within the same bounds.
    for (k, (sd, most)) in bounds.iter().enumerate() {
        assert!(
            spring[k].0 <= *sd && spring[k].1 <= *most,
            "spring {}: {:?}",
            SIGNALS[k],
            spring[k]
        );
    }
}
