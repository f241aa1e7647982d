//! A bounded in-process fuzzer of the file readers rampsim exposes to users' files: model
//! descriptions (FMI 2.0 and 3.0), SSP `.ssd`, OSP system structures, TOML system files,
//! study files and CSV tables. Each input is a mutation of a seed (a byte changed, a token
//! inserted, a range deleted, repeated or cut off); every read runs under `catch_unwind`
//! and is timed. It reports, per reader, the inputs read, the panics (crashes), the slowest
//! input and how its time per byte compares with the seeds' (super-linear suspects, timed
//! again before they count and kept in `target/parser-fuzz/`), and exits 1 on any crash or
//! suspect.
//!
//! usage: `parser-fuzz [INPUTS-PER-READER] [SEED] [SECONDS-PER-READER]`, or
//! `parser-fuzz --retime` to time the inputs kept in `target/parser-fuzz/` again (best of
//! five, against the seeds' best of five), on a quiet machine
//! (run by `cargo xtask fuzz` and, briefly, by `cargo xtask test`)

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A small deterministic generator (xorshift64*), so that a run can be repeated by seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

/// Tokens the readers care about, inserted whole.
const TOKENS: &[&str] = &[
    "<",
    ">",
    "</",
    "/>",
    "\"",
    "'",
    "=",
    ",",
    "\n",
    "\r\n",
    "[[",
    "]]",
    "[",
    "]",
    "{",
    "}",
    "#",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "NaN",
    "inf",
    "4294967296",
    "\u{0}",
    "\u{feff}",
    "&amp;",
    "&#0;",
    "<![CDATA[",
    "]]>",
    "<!--",
    "-->",
    "<?xml",
    "xmlns=\"\"",
    "name=\"x\"",
    "valueReference=\"0\"",
    "causality=\"output\"",
    "<ScalarVariable",
    "<Real/>",
    "<ssd:Component",
    "<ssd:System",
    "<Simulator",
    "time,",
    "true",
    "\"\"\"",
];

fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = b.len();
        match rng.below(6) {
            0 if n > 0 => {
                let i = rng.below(n);
                b[i] = rng.next() as u8;
            }
            1 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                let i = rng.below(n + 1);
                b.splice(i..i, t.iter().copied());
            }
            2 if n > 0 => {
                let i = rng.below(n);
                let j = (i + 1 + rng.below(64)).min(n);
                b.drain(i..j);
            }
            3 if n > 0 => {
                // A range repeated many times: where reading is super-linear, this shows.
                let i = rng.below(n);
                let j = (i + 1 + rng.below(200)).min(n);
                let chunk = b[i..j].to_vec();
                let k = 1 + rng.below(2000);
                let at = j;
                b.splice(at..at, chunk.iter().copied().cycle().take(chunk.len() * k));
            }
            4 if n > 0 => b.truncate(rng.below(n)),
            _ => {
                let i = rng.below(n + 1);
                b.insert(i, rng.next() as u8);
            }
        }
    }
    b
}

/// One reader: its name, seeds, the file name it reads, and the read itself (Ok or a
/// reported error both count as handled; only a panic is a crash).
struct Reader {
    name: &'static str,
    file: &'static str,
    seeds: Vec<Vec<u8>>,
    read: fn(&Path, &[u8]),
}

fn seed(root: &Path, rel: &str) -> Vec<u8> {
    std::fs::read(root.join(rel)).unwrap_or_default()
}

const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" name="s" version="1.0">
  <ssd:System name="root">
    <ssd:Connectors><ssd:Connector name="gain" kind="parameter"><ssc:Real/></ssd:Connector></ssd:Connectors>
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters><ssv:Parameter name="gain"><ssv:Real value="3"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="a" source="a.fmu"><ssd:Connectors><ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors></ssd:Component>
      <ssd:System name="sub"><ssd:Connectors><ssd:Connector name="in" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:Elements><ssd:Component name="b" source="b.fmu"/></ssd:Elements>
        <ssd:Connections><ssd:Connection startConnector="in" endElement="b" endConnector="u"/></ssd:Connections></ssd:System>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="gain" endElement="a" endConnector="k"/>
      <ssd:Connection startElement="a" startConnector="y" endElement="sub" endConnector="in"><ssc:LinearTransformation factor="2" offset="1"/></ssd:Connection>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#;

const OSP: &str = r#"<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <BaseStepSize>0.25</BaseStepSize>
  <Simulators>
    <Simulator name="a" source="a.fmu"><InitialValues><InitialValue variable="u"><Real value="2"/></InitialValue></InitialValues></Simulator>
    <Simulator name="b" source="b.fmu"/>
  </Simulators>
  <Functions><LinearTransformation name="f" factor="0.5" offset="1.25"/></Functions>
  <Connections>
    <VariableConnection><Variable simulator="b" name="u"/><Variable simulator="a" name="y"/></VariableConnection>
    <SignalConnection><Variable simulator="b" name="y"/><Signal function="f" name="in"/></SignalConnection>
    <SignalConnection><Signal function="f" name="out"/><Variable simulator="a" name="u"/></SignalConnection>
  </Connections>
</OspSystemStructure>
"#;

fn readers(root: &Path) -> Vec<Reader> {
    vec![
        Reader {
            name: "model-description",
            file: "modelDescription.xml",
            seeds: vec![
                seed(root, "modelDescription/ExtremumSeeking.xml"),
                seed(root, "modelDescription/FinLqr.xml"),
                seed(root, "tests/fmus/Fmi3Types.xml"),
            ],
            read: |_, b| {
                let _ = fmi_import::md::parse_any(&String::from_utf8_lossy(b));
            },
        },
        Reader {
            name: "ssd",
            file: "SystemStructure.ssd",
            seeds: vec![SSD.as_bytes().to_vec()],
            read: |p, _| {
                let _ = cosim::ssp::read_ssd(p);
            },
        },
        Reader {
            name: "osp",
            file: "OspSystemStructure.xml",
            seeds: vec![OSP.as_bytes().to_vec()],
            read: |p, _| {
                let _ = cosim::osp::read(p);
            },
        },
        Reader {
            name: "system-toml",
            file: "system.toml",
            seeds: vec![
                seed(root, "harness/systems/plant-es.toml"),
                seed(root, "harness/systems/plant-fins.toml"),
            ],
            read: |p, _| {
                let _ = cosim::system::load_system(p, &cosim::system::Overrides::default());
            },
        },
        Reader {
            name: "study",
            file: "study.toml",
            seeds: vec![
                seed(root, "studies/smoke.toml"),
                seed(root, "studies/operability-north-atlantic.toml"),
            ],
            read: |p, _| {
                let _ = cosim_study::Study::read(p);
            },
        },
        Reader {
            name: "csv",
            file: "table.csv",
            seeds: vec![
                b"time,u,k\n0,1,2\n0.5,1.5,2\n1,2,2\n".to_vec(),
                seed(root, "studies/north-atlantic-sea-states.csv"),
            ],
            read: |p, _| {
                let _ = cosim::csv::InputTable::read(p);
                let _ = cosim::csv::NumberTable::read(p);
            },
        },
    ]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let inputs: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(20_000);
    let seed: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let budget = Duration::from_secs_f64(args.get(2).and_then(|a| a.parse().ok()).unwrap_or(600.0));
    let root: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let dir = match tempfile::Builder::new().prefix("rampsim-parser-fuzz-").tempdir() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("parser-fuzz: no temporary folder: {e}");
            std::process::exit(2);
        }
    };
    // Panics are findings, counted and reported here, not printed one by one.
    std::panic::set_hook(Box::new(|_| {}));
    if args.first().map(String::as_str) == Some("--retime") {
        retime(&root, dir.path());
        return;
    }
    let mut problems = 0;
    println!(
        "{:<18} {:>8} {:>8} {:>12} {:>12} {:>14}",
        "reader", "inputs", "crashes", "slowest ms", "its bytes", "ns/byte vs seed"
    );
    for r in readers(&root) {
        let seeds: Vec<&Vec<u8>> = r.seeds.iter().filter(|s| !s.is_empty()).collect();
        if seeds.is_empty() {
            eprintln!("parser-fuzz: {}: no seed found", r.name);
            problems += 1;
            continue;
        }
        let path = dir.path().join(r.file);
        let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ r.name.len() as u64 | 1);
        // The seeds' own time per byte, the yardstick for super-linear inputs.
        let (mut seed_rate, mut seed_time): (f64, f64) = (0.0, 0.0);
        for s in &seeds {
            let _ = std::fs::write(&path, s);
            let t = Instant::now();
            let _ = std::panic::catch_unwind(|| (r.read)(&path, s));
            let took = t.elapsed().as_secs_f64();
            seed_rate = seed_rate.max(took / s.len().max(1) as f64);
            seed_time = seed_time.max(took);
        }
        // Below the smallest seed's size a reader's fixed cost dominates: such an input is
        // compared by its whole time with the slowest seed's, not per byte.
        let smallest = seeds.iter().map(|s| s.len()).min().unwrap_or(1);
        let (mut n, mut crashes, mut slowest, mut slowest_len, mut worst_ratio) =
            (0usize, 0usize, 0.0f64, 0usize, 0.0f64);
        let t0 = Instant::now();
        while n < inputs && t0.elapsed() < budget {
            let pick = rng.below(seeds.len());
            let input = mutate(&mut rng, seeds[pick]);
            if std::fs::write(&path, &input).is_err() {
                continue;
            }
            let t = Instant::now();
            let ok = std::panic::catch_unwind(|| (r.read)(&path, &input)).is_ok();
            let s = t.elapsed().as_secs_f64();
            n += 1;
            if !ok {
                crashes += 1;
                if crashes <= 3 {
                    let keep = dir.path().join(format!("crash-{}-{crashes}", r.name));
                    let _ = std::fs::write(&keep, &input);
                    eprintln!("parser-fuzz: {}: a panic on a {}-byte input", r.name, input.len());
                }
            }
            if s > slowest {
                slowest = s;
                slowest_len = input.len();
            }
            // Only inputs that take long enough to time well are compared; one that looks
            // slow is timed again (the best of three), so that a busy machine is not taken
            // for a super-linear reader.
            if s > 0.005 {
                let rate = |s: f64| {
                    if input.len() >= smallest {
                        s / input.len().max(1) as f64 / seed_rate.max(1e-12)
                    } else {
                        s / seed_time.max(1e-12)
                    }
                };
                let mut ratio = rate(s);
                if ratio > 10.0 {
                    let best = (0..3)
                        .map(|_| {
                            let t = Instant::now();
                            let _ = std::panic::catch_unwind(|| (r.read)(&path, &input));
                            t.elapsed().as_secs_f64()
                        })
                        .fold(s, f64::min);
                    ratio = rate(best);
                    if ratio > 10.0 {
                        let keep = root.join("target/parser-fuzz");
                        let _ = std::fs::create_dir_all(&keep);
                        let _ = std::fs::write(keep.join(format!("slow-{}-{n}", r.name)), &input);
                    }
                }
                worst_ratio = worst_ratio.max(ratio);
            }
        }
        // Super-linear: an input at least 5 ms long whose time per byte is 10 times the
        // seeds' (repeated ranges make inputs up to ~400 times larger).
        let suspect = worst_ratio > 10.0;
        println!(
            "{:<18} {n:>8} {crashes:>8} {:>12.2} {slowest_len:>12} {:>14.1}",
            r.name,
            slowest * 1e3,
            worst_ratio
        );
        if crashes > 0 || suspect {
            problems += 1;
        }
    }
    if problems > 0 {
        println!("parser-fuzz: {problems} readers with crashes or super-linear inputs");
        std::process::exit(1);
    }
    println!("parser-fuzz: no crash, no super-linear input");
}

/// Times each kept slow input again, best of five against the seeds' best of five: a
/// suspect from a busy machine shows its true ratio here.
fn retime(root: &Path, tmp: &Path) {
    let kept = root.join("target/parser-fuzz");
    let files: Vec<PathBuf> = std::fs::read_dir(&kept)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect())
        .unwrap_or_default();
    let best = |r: &Reader, path: &Path, bytes: &[u8]| -> f64 {
        let _ = std::fs::write(path, bytes);
        (0..5)
            .map(|_| {
                let t = Instant::now();
                let _ = std::panic::catch_unwind(|| (r.read)(path, bytes));
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let mut worst = 0.0f64;
    for r in readers(root) {
        let path = tmp.join(r.file);
        let seed_rate = r
            .seeds
            .iter()
            .filter(|s| !s.is_empty())
            .map(|s| best(&r, &path, s) / s.len() as f64)
            .fold(0.0, f64::max);
        for f in files.iter().filter(|f| {
            f.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(&format!("slow-{}-", r.name)))
        }) {
            let Ok(bytes) = std::fs::read(f) else { continue };
            let t = best(&r, &path, &bytes);
            let ratio = t / bytes.len().max(1) as f64 / seed_rate.max(1e-12);
            worst = worst.max(ratio);
            println!(
                "{:<18} {:>10} bytes {:>10.2} ms {:>8.1}x the seeds' time per byte  {}",
                r.name,
                bytes.len(),
                t * 1e3,
                ratio,
                f.display()
            );
        }
    }
    println!("parser-fuzz: worst ratio on a second timing {worst:.1}");
}
