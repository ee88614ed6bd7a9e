//! `srdrone sim serve --mavlink URL`: bad input, and a pymavlink peer
//! flying the served simulator (skipped without `.venv-mavlink/` unless
//! `SRDRONE_REQUIRE_PEERS=1`).

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::{bin, free_udp_port, repo_root, sim_serve};

#[test]
fn sim_serve_rejects_a_bad_url_with_exit_2() {
    let out = Command::new(bin())
        .args([
            "sim",
            "serve",
            "--mavlink",
            "ftp:1.2.3.4:5",
            "--json",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["success"], false);
    assert!(
        v["error"].as_str().unwrap().contains("unknown scheme"),
        "{v}"
    );
}

#[test]
fn sim_serve_stops_after_its_duration() {
    let port = free_udp_port();
    let out = Command::new(bin())
        .args([
            "sim",
            "serve",
            "--mavlink",
            &format!("udpin:127.0.0.1:{port}"),
        ])
        .args(["--duration", "0.5", "--json", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["success"], true);
    assert!(v["steps"].as_u64().unwrap() > 5, "{v}");
}

#[test]
fn pymavlink_flies_sim_serve() {
    let py = repo_root().join(".venv-mavlink/bin/python");
    if !py.exists() {
        if std::env::var("SRDRONE_REQUIRE_PEERS").as_deref() == Ok("1") {
            panic!(
                "SRDRONE_REQUIRE_PEERS=1 but {} is missing: run scripts/setup-mavlink-peers.sh",
                py.display()
            );
        }
        eprintln!(
            "SKIP: pymavlink_flies_sim_serve: {} not found",
            py.display()
        );
        return;
    }
    let task = repo_root().join("tasks/t01-forward-then-left.toml");
    let (mut server, port) = sim_serve(&task, "2", "90");
    std::thread::sleep(Duration::from_millis(500));
    let mut peer = Command::new(&py)
        .arg(repo_root().join("crates/srdrone-mavlink/tests/peers/pymavlink_fly.py"))
        .arg(port.to_string())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while peer.try_wait().unwrap().is_none() && start.elapsed() < Duration::from_secs(90) {
        std::thread::sleep(Duration::from_millis(100));
    }
    let _ = peer.kill();
    let out = peer.wait_with_output().unwrap();
    let _ = server.kill();
    let _ = server.wait();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success() && text.contains("OK pymavlink"),
        "{text}"
    );
}

/// `srdrone exec --vehicle mavlink:URL` against `srdrone sim serve` gets the
/// direct simulator run's verdict. The flight starts right after the server,
/// before a setpoint stream could be fresh: `TakeOff` retries OFFBOARD.
#[test]
fn exec_over_mavlink_matches_the_direct_verdict() {
    let task = repo_root().join("tasks/t01-forward-then-left.toml");
    let plan = repo_root().join("tasks/plans/t01-correct.xml");
    let exec = |vehicle: Option<String>| {
        let mut c = Command::new(bin());
        c.arg("exec")
            .arg("--task")
            .arg(&task)
            .arg(&plan)
            .args(["--seed", "1", "--json"]);
        if let Some(v) = vehicle {
            c.arg("--vehicle").arg(v);
        }
        let out = c.output().unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
            panic!(
                "{e}: {}\n{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            )
        });
        (out.status.code(), v)
    };
    let (direct_code, direct) = exec(None);
    let (mut server, port) = sim_serve(&task, "1", "90");
    std::thread::sleep(Duration::from_millis(300));
    let (mav_code, mav) = exec(Some(format!("mavlink:udpout:127.0.0.1:{port}")));
    let _ = server.kill();
    let _ = server.wait();
    let criteria = |v: &serde_json::Value| -> Vec<(String, bool)> {
        v["verdict"]["criteria"]
            .as_array()
            .unwrap_or(&Vec::new())
            .iter()
            .map(|c| {
                (
                    c["kind"].as_str().unwrap_or("?").to_string(),
                    c["passed"].as_bool().unwrap_or(false),
                )
            })
            .collect()
    };
    assert_eq!(direct["success"], true, "{direct}");
    assert_eq!(mav["success"], direct["success"], "mavlink: {mav}");
    assert_eq!(criteria(&mav), criteria(&direct), "mavlink: {mav}");
    assert_eq!(mav_code, direct_code);
    assert_eq!(mav["actions"][0]["node_id"], "TakeOff", "{mav}");
}
