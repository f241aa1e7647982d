//! Runs one fuzz target's entry on files, as the fuzzer would: `cargo run -p fuzz-entry
//! --example replay -- TARGET FILE...` (with `FUZZ_ENTRY_TRACE=1`, the call-sequence
//! targets print each call's state change).

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(entry) = args.first().and_then(|t| fuzz_entry::target(t)) else {
        let names: Vec<&str> = fuzz_entry::TARGETS.iter().map(|(n, _)| *n).collect();
        eprintln!("usage: replay TARGET FILE... (targets: {})", names.join(", "));
        std::process::exit(2);
    };
    for f in &args[1..] {
        match std::fs::read(f) {
            Ok(data) => {
                entry(&data);
                println!("{f}: no finding");
            }
            Err(e) => {
                eprintln!("{f}: {e}");
                std::process::exit(2);
            }
        }
    }
}
