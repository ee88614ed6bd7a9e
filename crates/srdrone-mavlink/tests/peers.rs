//! Peers written elsewhere fly the simulator's MAVLink endpoint: pymavlink
//! 2.4.50 with raw messages and MAVSDK 4.1.0 (Action / Offboard /
//! Telemetry). They run from `.venv-mavlink/` (scripts/setup-mavlink-peers.sh);
//! without it the tests print a notice and skip, unless
//! `SRDRONE_REQUIRE_PEERS=1`, where they fail.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs a peer script against `port` with a wall-clock bound; returns its output.
fn run_peer(py: &Path, script: &str, port: u16, limit: Duration) -> (bool, String) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/peers")
        .join(script);
    let mut child = Command::new(py)
        .arg(&path)
        .arg(port.to_string())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn python");
    let start = Instant::now();
    loop {
        match child.try_wait().unwrap() {
            Some(_) => break,
            None if start.elapsed() > limit => {
                let _ = child.kill();
                break;
            }
            None => std::thread::sleep(Duration::from_millis(100)),
        }
    }
    let out = child.wait_with_output().unwrap();
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

#[test]
fn pymavlink_flies_the_simulator() {
    let Some(py) = common::peer_python() else {
        return;
    };
    let served = common::serve(common::empty_sim(), 1.0);
    let (ok, out) = run_peer(
        &py,
        "pymavlink_fly.py",
        served.port,
        Duration::from_secs(90),
    );
    println!("{out}");
    assert!(
        ok && out.contains("OK pymavlink"),
        "pymavlink peer failed:\n{out}"
    );
    assert!(out.contains("offboard without stream refused"), "{out}");
    let report = served.stop();
    assert!(report.setpoints > 20 && !report.crashed, "{report:?}");
}

#[test]
fn mavsdk_flies_the_simulator() {
    let Some(py) = common::peer_python() else {
        return;
    };
    let served = common::serve(common::empty_sim(), 1.0);
    let (ok, out) = run_peer(&py, "mavsdk_fly.py", served.port, Duration::from_secs(100));
    println!("{out}");
    assert!(
        ok && out.contains("OK mavsdk"),
        "MAVSDK peer failed:\n{out}"
    );
    let report = served.stop();
    assert!(report.setpoints > 20 && !report.crashed, "{report:?}");
}
