//! A signal stops the main job between steps: exit code 130, no panic, and a message that
//! says what was kept.

#![allow(clippy::unwrap_used)]
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn a_signal_stops_the_main_job_and_says_what_was_kept() {
    let root =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().to_path_buf();
    assert!(root.join("target/fmu/ShipRampShip.fmu").exists(), "run `cargo xtask fmus` first");
    let out = std::env::temp_dir().join(format!("paper-interrupt-{}", std::process::id()));
    let child = Command::new(env!("CARGO_BIN_EXE_paper"))
        .args(["--quick", "--out", out.to_str().unwrap()])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_secs(3));
    let sent = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(sent.success());
    let t0 = Instant::now();
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(t0.elapsed() < Duration::from_secs(30), "the job did not stop promptly");
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(
        err.contains("paper: stopped by a signal")
            && err.contains("nothing of this run was written"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.join("summary.json").exists());
    let _ = std::fs::remove_dir_all(&out);
}
