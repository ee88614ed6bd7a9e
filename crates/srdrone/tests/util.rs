//! Helpers for the integration tests: run the built binary.

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Path of the built `srdrone` binary.
pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_srdrone"))
}

/// Runs `srdrone` with `args` in `dir` and returns its output.
pub fn srdrone(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .current_dir(dir)
        .output()
        .expect("spawn srdrone")
}

/// Repository root (for fixtures such as `tasks/`).
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A UDP port on loopback that was free a moment ago.
pub fn free_udp_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .expect("bind a loopback UDP socket")
        .local_addr()
        .expect("local address")
        .port()
}

/// Starts `srdrone sim serve --mavlink udpin:127.0.0.1:PORT --task TASK
/// --seed SEED --duration S --quiet` on a free port, output discarded.
/// Returns the server and the port.
pub fn sim_serve(
    task: &std::path::Path,
    seed: &str,
    duration_s: &str,
) -> (std::process::Child, u16) {
    let port = free_udp_port();
    let server = Command::new(bin())
        .args([
            "sim",
            "serve",
            "--mavlink",
            &format!("udpin:127.0.0.1:{port}"),
        ])
        .arg("--task")
        .arg(task)
        .args(["--seed", seed, "--duration", duration_s, "--quiet"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn srdrone sim serve");
    (server, port)
}
