//! Shared helpers: free loopback ports, a simulator server thread, the
//! peers' Python.

#![allow(dead_code)]

use std::net::UdpSocket;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use srdrone_mavlink::{MavlinkServer, ServeOptions, ServeReport};
use srdrone_msg::{Scene, Start};
use srdrone_sim::{SimParams, SimVehicle};

/// A UDP port free on 127.0.0.1 right now.
pub fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A running simulator server; stops when dropped.
pub struct Served {
    pub port: u16,
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<ServeReport>>,
}

impl Served {
    pub fn stop(mut self) -> ServeReport {
        self.stop.store(true, Ordering::SeqCst);
        self.handle.take().unwrap().join().unwrap()
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// Serves `sim` on `udpin:127.0.0.1:PORT`.
pub fn serve(sim: SimVehicle, speed: f64) -> Served {
    let port = free_port();
    let stop = Arc::new(AtomicBool::new(false));
    let s2 = stop.clone();
    let url = format!("udpin:127.0.0.1:{port}");
    let (tx, rx) = std::sync::mpsc::channel();
    let handle = std::thread::spawn(move || {
        let opts = ServeOptions {
            speed,
            log: false,
            ..Default::default()
        };
        let mut server = MavlinkServer::new(&url, sim, opts).unwrap();
        tx.send(()).unwrap();
        server.run(&s2).unwrap()
    });
    rx.recv_timeout(Duration::from_secs(10)).unwrap();
    Served {
        port,
        stop,
        handle: Some(handle),
    }
}

/// An empty-room simulator.
pub fn empty_sim() -> SimVehicle {
    SimVehicle::new(Scene::default(), Start::default(), SimParams::default(), 3).unwrap()
}

/// The repository root.
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The peers venv's python (`SRDRONE_PEERS_PYTHON`, else `.venv-mavlink/`),
/// or `None` (skip, with a notice) — panics when `SRDRONE_REQUIRE_PEERS=1`.
pub fn peer_python() -> Option<PathBuf> {
    let py = std::env::var_os("SRDRONE_PEERS_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join(".venv-mavlink/bin/python"));
    if py.exists() {
        return Some(py);
    }
    if std::env::var("SRDRONE_REQUIRE_PEERS").as_deref() == Ok("1") {
        panic!(
            "SRDRONE_REQUIRE_PEERS=1 but {} is missing: run scripts/setup-mavlink-peers.sh",
            py.display()
        );
    }
    eprintln!(
        "SKIP: MAVLink peer test: {} not found (run scripts/setup-mavlink-peers.sh)",
        py.display()
    );
    None
}
