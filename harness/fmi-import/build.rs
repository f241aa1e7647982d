//! Links SUNDIALS' CVODE statically where its
//! development files are installed (Debian's libsundials-dev; `cargo xtask test` installs
//! them where missing), setting `cfg(cvode)`. Without them the crate builds all the same,
//! and Model Exchange runs with the explicit Euler solver only.
use std::path::Path;

const LIBS: [&str; 5] = [
    "sundials_cvode",
    "sundials_sunlinsoldense",
    "sundials_sunmatrixdense",
    "sundials_nvecserial",
    "sundials_generic",
];

fn main() {
    println!("cargo::rustc-check-cfg=cfg(cvode)");
    let dir =
        std::env::var("SUNDIALS_LIB_DIR").unwrap_or_else(|_| "/usr/lib/x86_64-linux-gnu".into());
    println!("cargo:rerun-if-env-changed=SUNDIALS_LIB_DIR");
    let found = LIBS.iter().all(|l| {
        let p = Path::new(&dir).join(format!("lib{l}.a"));
        // A path that does not exist makes cargo run this script again on every build,
        // so installing the library later is noticed.
        println!("cargo:rerun-if-changed={}", p.display());
        p.is_file()
    });
    if found {
        println!("cargo:rustc-link-search=native={dir}");
        for l in LIBS {
            println!("cargo:rustc-link-lib=static={l}");
        }
        println!("cargo:rustc-link-lib=m");
        println!("cargo:rustc-cfg=cvode");
    } else {
        println!(
            "cargo:warning=SUNDIALS CVODE (libsundials-dev) not found in {dir}: Model Exchange FMUs run with the Euler solver only"
        );
    }
}
