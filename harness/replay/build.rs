//! Embeds the pinned three.js (harness/replay/node_modules, from `npm ci` against
//! package-lock.json) in the library at build time, so that an installed or moved
//! `rampsim` writes replays without the build tree. Where it is not installed the build
//! goes on without it, and `rampsim replay` says how to get it.

fn main() {
    let dir =
        std::path::PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let three = dir.join("node_modules/three/build/three.min.js");
    println!("cargo::rerun-if-changed={}", three.display());
    println!("cargo::rustc-check-cfg=cfg(replay_three)");
    let out =
        std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR")).join("three.min.js");
    if three.is_file() {
        std::fs::copy(&three, &out).expect("copying three.min.js");
        println!("cargo::rustc-cfg=replay_three");
    }
}
