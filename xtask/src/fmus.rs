//! Building and packaging the FMUs, and the C ABI test.

use crate::{cargo, root, run};
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::PathBuf;
use std::process::Command;

/// Test-only FMUs, packaged into `target/test-fmu`.
pub const TEST_FMUS: &[Fmu] = &[
    Fmu {
        package: "trivial-fmu",
        lib: "libtrivial_fmu.so",
        id: "Trivial",
        xml_bin: "trivial-model-description",
        resources: &[],
    },
    Fmu {
        package: "pd-fin",
        lib: "libpd_fin.so",
        id: "PdFin",
        xml_bin: "pd-fin-model-description",
        resources: &[],
    },
    Fmu {
        package: "typed-fmu",
        lib: "libtyped_fmu.so",
        id: "Typed",
        xml_bin: "typed-model-description",
        resources: &[],
    },
];

/// One FMU of the project: the cargo package that builds its cdylib, the library file it
/// produces, and the binary that prints its model description.
pub struct Fmu {
    pub package: &'static str,
    pub lib: &'static str,
    pub id: &'static str,
    pub xml_bin: &'static str,
    /// Files packed into `resources/` (paths from the repository's root).
    pub resources: &'static [&'static str],
}

pub const FMUS: &[Fmu] = &[
    Fmu {
        package: "extremum-seeking",
        lib: "libextremum_seeking.so",
        id: "ExtremumSeeking",
        xml_bin: "es-model-description",
        resources: &[],
    },
    Fmu {
        package: "ship-ramp-ship-fmu",
        lib: "libship_ramp_ship_fmu.so",
        id: "ShipRampShip",
        xml_bin: "srs-model-description",
        // The hydrodynamic databases of the default hulls (hydro.model = 2).
        resources: &[
            "fmu-src/ship-ramp-ship/hydro/sea-base.json",
            "fmu-src/ship-ramp-ship/hydro/t-craft.json",
        ],
    },
    Fmu {
        package: "fin-lqr",
        lib: "libfin_lqr.so",
        id: "FinLqr",
        xml_bin: "finlqr-model-description",
        resources: &[],
    },
    Fmu {
        package: "dynamic-positioning",
        lib: "libdynamic_positioning.so",
        id: "DynamicPositioning",
        xml_bin: "dp-model-description",
        resources: &[],
    },
];

fn release_dir() -> PathBuf {
    root().join("target/release")
}

fn build() -> Result<()> {
    let mut cmd = cargo();
    cmd.args(["build", "--release"]);
    for f in FMUS.iter().chain(TEST_FMUS) {
        cmd.args(["-p", f.package]);
    }
    // The model-description printers, the master and the Riccati command line.
    cmd.args(["-p", "ship-ramp-ship", "-p", "rampsim"]);
    run(&mut cmd, "building the FMU binaries (release)")
}

fn model_description(f: &Fmu) -> Result<String> {
    description_bin(f, &[])
}

/// The FMI 3.0 model description of the same table.
fn model_description3(f: &Fmu) -> Result<String> {
    description_bin(f, &["--fmi3"])
}

/// The FMU's documentation/index.html, from the same variable table.
fn documentation(f: &Fmu) -> Result<String> {
    description_bin(f, &["--documentation"])
}

fn description_bin(f: &Fmu, args: &[&str]) -> Result<String> {
    let out = Command::new(release_dir().join(f.xml_bin))
        .args(args)
        .output()
        .with_context(|| format!("running {}", f.xml_bin))?;
    if !out.status.success() {
        bail!("{} failed", f.xml_bin);
    }
    Ok(String::from_utf8(out.stdout)?)
}

/// Builds every FMU and writes `target/fmu/<id>.fmu` (and the test FMUs into
/// `target/test-fmu`); returns the paths of the project's FMUs.
pub fn build_all() -> Result<Vec<PathBuf>> {
    build()?;
    package(TEST_FMUS, "target/test-fmu", Version::Two)?;
    crate::exporters::build_all()?;
    let two = package(FMUS, "target/fmu", Version::Two)?;
    package(FMUS, "target/fmu/3.0", Version::Three)?;
    Ok(two)
}

/// The FMI version an archive is packaged for: its model description and the platform
/// folder of its binary (the same shared library, which exports both versions' functions).
#[derive(Clone, Copy, PartialEq)]
enum Version {
    Two,
    Three,
}

fn package(list: &[Fmu], folder: &str, version: Version) -> Result<Vec<PathBuf>> {
    let dir = root().join(folder);
    std::fs::create_dir_all(&dir)?;
    let mut paths = Vec::new();
    for f in list {
        let (xml, platform) = match version {
            Version::Two => (model_description(f)?, "linux64"),
            Version::Three => (model_description3(f)?, "x86_64-linux"),
        };
        let lib = std::fs::read(release_dir().join(f.lib))
            .with_context(|| format!("reading {}", f.lib))?;
        let path = dir.join(format!("{}.fmu", f.id));
        let tmp = dir.join(format!(".{}.fmu.part", f.id));
        {
            let file = std::fs::File::create(&tmp)?;
            let mut z = zip::ZipWriter::new(file);
            let opts = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated);
            z.start_file("modelDescription.xml", opts)?;
            z.write_all(xml.as_bytes())?;
            z.add_directory("binaries/", opts)?;
            z.add_directory(format!("binaries/{platform}/"), opts)?;
            z.start_file(format!("binaries/{platform}/{}.so", f.id), opts.unix_permissions(0o755))?;
            z.write_all(&lib)?;
            if !f.resources.is_empty() {
                z.add_directory("resources/", opts)?;
                for r in f.resources {
                    let p = root().join(r);
                    let bytes = std::fs::read(&p)
                        .with_context(|| format!("reading the resource {}", p.display()))?;
                    let name = p.file_name().and_then(|n| n.to_str()).context("resource name")?;
                    z.start_file(format!("resources/{name}"), opts)?;
                    z.write_all(&bytes)?;
                }
            }
            z.add_directory("documentation/", opts)?;
            z.start_file("documentation/index.html", opts)?;
            z.write_all(documentation(f)?.as_bytes())?;
            z.finish()?;
        }
        std::fs::rename(&tmp, &path)?;
        eprintln!("xtask: packaged {}", path.display());
        paths.push(path);
    }
    Ok(paths)
}

pub fn write_model_descriptions() -> Result<()> {
    build()?;
    std::fs::create_dir_all(root().join("modelDescription/3.0"))?;
    for f in FMUS {
        let p = root().join("modelDescription").join(format!("{}.xml", f.id));
        std::fs::write(&p, model_description(f)?)?;
        eprintln!("xtask: wrote {}", p.display());
        let p = root().join("modelDescription/3.0").join(format!("{}.xml", f.id));
        std::fs::write(&p, model_description3(f)?)?;
        eprintln!("xtask: wrote {}", p.display());
    }
    Ok(())
}

fn attr<'a>(xml: &'a str, anchor: &str, name: &str) -> Option<&'a str> {
    let at = xml.find(anchor)?;
    let rest = &xml[at..];
    let key = format!("{name}=\"");
    let s = rest.find(&key)? + key.len();
    let e = rest[s..].find('"')?;
    Some(&rest[s..s + e])
}

/// Compiles tests/c/NAME.c with the C compiler `cc` finds into target/c-abi/NAME.
fn compile_c(name: &str, opt_level: u32, what: &str) -> Result<PathBuf> {
    let root = root();
    let exe = root.join("target/c-abi").join(name);
    std::fs::create_dir_all(exe.parent().context("path")?)?;
    let compiler = cc::Build::new()
        .cargo_metadata(false)
        .target("x86_64-unknown-linux-gnu")
        .host("x86_64-unknown-linux-gnu")
        .opt_level(opt_level)
        .get_compiler();
    let mut cmd = compiler.to_command();
    let src = root.join("tests/c").join(format!("{name}.c"));
    cmd.arg("-std=c99")
        .arg("-Wall")
        .arg("-Werror")
        .arg("-o")
        .arg(&exe)
        .arg(&src)
        .arg("-ldl")
        .arg("-lm");
    run(&mut cmd, &format!("compiling {what} (tests/c/{name}.c)"))?;
    Ok(exe)
}

/// An FMU archive unpacked for the C programs: what they are given of it.
struct Unpacked {
    id: String,
    xml: String,
    /// The shared library.
    so: PathBuf,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0).
    token: String,
    /// The resources as the version passes them: a file URI (FMI 2.0) or a folder path
    /// ending in a separator (FMI 3.0).
    resources: String,
    three: bool,
}

/// Unpacks `fmu` into `<folder>/<id>` (FMI 3.0 archives into `<folder>/3.0/<id>`).
fn unpack(fmu: &std::path::Path, folder: &str) -> Result<Unpacked> {
    let id = fmu.file_stem().and_then(|s| s.to_str()).context("FMU name")?.to_string();
    let three = fmu.parent().and_then(|p| p.file_name()).is_some_and(|n| n == "3.0");
    let dir = root().join(folder).join(if three { "3.0" } else { "." }).join(&id);
    if dir.exists() {
        std::fs::remove_dir_all(&dir)?;
    }
    std::fs::create_dir_all(&dir)?;
    zip::ZipArchive::new(std::fs::File::open(fmu)?)?.extract(&dir)?;
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))?;
    let (key, platform) =
        if three { ("instantiationToken", "x86_64-linux") } else { ("guid", "linux64") };
    let token = attr(&xml, "<fmiModelDescription", key)
        .with_context(|| format!("{id}: {key}"))?
        .to_string();
    let resources = if three {
        format!("{}/", dir.join("resources").display())
    } else {
        format!("file://{}", dir.join("resources").display())
    };
    Ok(Unpacked {
        so: dir.join("binaries").join(platform).join(format!("{id}.so")),
        id,
        xml,
        token,
        resources,
        three,
    })
}

/// The FMI 3.0 archive beside an FMI 2.0 one (`target/fmu/3.0/<id>.fmu`).
pub fn fmi3_of(fmu: &std::path::Path) -> PathBuf {
    fmu.with_file_name("3.0").join(fmu.file_name().unwrap_or_default())
}

/// Compiles tests/c/cosim.c and tests/c/cosim3.c with the C compiler `cc` finds and runs
/// them on each FMU's binary, of both versions: the whole call sequence through plain C
/// function pointers.
pub fn c_abi_test(fmus: &[PathBuf]) -> Result<()> {
    let two = compile_c("cosim", 1, "the C ABI test")?;
    let three = compile_c("cosim3", 1, "the FMI 3.0 C ABI test")?;
    for fmu in fmus.iter().cloned().chain(fmus.iter().map(|f| fmi3_of(f))) {
        let u = unpack(&fmu, "target/c-abi")?;
        let (input, output) = c_test_variables(&u.id);
        let in_vr =
            attr(&u.xml, &format!("name=\"{input}\""), "valueReference").context("input vr")?;
        let out_vr =
            attr(&u.xml, &format!("name=\"{output}\""), "valueReference").context("output vr")?;
        let (exe, version) = if u.three { (&three, "3.0") } else { (&two, "2.0") };
        run(
            Command::new(exe).arg(&u.so).arg(&u.token).arg(&u.resources).arg(in_vr).arg(out_vr),
            &format!("C ABI test on {} (FMI {version})", u.id),
        )?;
    }
    Ok(())
}

/// Compiles the call-sequence fuzzer (tests/c/fuzz.c) and runs `sequences` random call
/// sequences against each FMU's binary through its C ABI, of both versions, each batch in
/// a child process.
pub fn fuzz(fmus: &[PathBuf], sequences: u64, seed: u64) -> Result<()> {
    let exe = compile_c("fuzz", 2, "the call-sequence fuzzer")?;
    let mut failures = Vec::new();
    for fmu in fmus.iter().cloned().chain(fmus.iter().map(|f| fmi3_of(f))) {
        let u = unpack(&fmu, "target/c-abi/fuzz-fmus")?;
        // The variables: FMI 2.0's ScalarVariables, FMI 3.0's elements with a causality.
        let nvars = if u.three {
            u.xml.matches(" causality=\"").count()
        } else {
            u.xml.matches("<ScalarVariable").count()
        };
        let version = if u.three { "3.0" } else { "2.0" };
        eprintln!("xtask: fuzzing {}.fmu (FMI {version}) with {sequences} call sequences", u.id);
        let mut cmd = Command::new(&exe);
        cmd.arg(&u.so)
            .arg(&u.token)
            .arg(&u.resources)
            .arg(nvars.to_string())
            .arg(sequences.to_string())
            .arg(seed.to_string());
        if u.three {
            cmd.arg("3");
        }
        let out = cmd.output()?;
        let text = String::from_utf8_lossy(&out.stdout);
        for l in text.lines() {
            println!("{}: {l}", u.id);
        }
        if !out.status.success() {
            failures.push(format!(
                "{} (FMI {version}): {}",
                u.id,
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
    }
    if !failures.is_empty() {
        anyhow::bail!("the fuzzer found problems: {}", failures.join("; "));
    }
    Ok(())
}

/// The input the C test drives and the output it reads, per FMU.
fn c_test_variables(id: &str) -> (&'static str, &'static str) {
    match id {
        "ExtremumSeeking" => ("y", "amplitude"),
        "ShipRampShip" => ("fin.torque", "ramp.pitch"),
        "FinLqr" => ("tcraft.heave", "fin.torque"),
        "DynamicPositioning" => ("tcraft.sway", "tcraft.thrust.sway"),
        _ => ("", ""),
    }
}
