//! Shared helpers: free loopback ports, a simulator server thread, the
//! peers' Python.

#![allow(dead_code)]

use std::net::UdpSocket;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use std::cell::RefCell;
use std::rc::Rc;

use srdrone_drone::{fly_vehicle, Envelope, EnvelopeMode, Profile, VehicleFlight};
use srdrone_mavlink::{MavlinkServer, ServeOptions, ServeReport};
use srdrone_msg::{FlightHeader, FlightLog, Scene, Start, Vehicle};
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
    serve_with(
        sim,
        ServeOptions {
            speed,
            log: false,
            ..Default::default()
        },
    )
}

/// Serves `sim` on `udpin:127.0.0.1:PORT` with `opts`.
pub fn serve_with(sim: SimVehicle, opts: ServeOptions) -> Served {
    serve_resettable(sim, opts, None)
}

/// Serves `sim` on `udpin:127.0.0.1:PORT` with `opts`, taking reset
/// requests when `reset` builds the vehicle again.
pub fn serve_resettable(
    sim: SimVehicle,
    opts: ServeOptions,
    reset: Option<srdrone_mavlink::ResetFn<SimVehicle>>,
) -> Served {
    let port = free_port();
    serve_on(format!("udpin:127.0.0.1:{port}"), port, sim, opts, reset)
}

/// Serves `sim` on `url` (`port` is only reported back).
pub fn serve_on(
    url: String,
    port: u16,
    sim: SimVehicle,
    opts: ServeOptions,
    reset: Option<srdrone_mavlink::ResetFn<SimVehicle>>,
) -> Served {
    let stop = Arc::new(AtomicBool::new(false));
    let s2 = stop.clone();
    let (tx, rx) = std::sync::mpsc::channel();
    let handle = std::thread::spawn(move || {
        let mut server = MavlinkServer::new(&url, sim, opts).unwrap();
        if let Some(r) = reset {
            server = server.with_reset(r);
        }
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

/// Flies the tree `body` (inside `<Sequence>` … of a MainTree) on `vehicle`
/// in T01's empty room, with the executor and the indoor PX4 profile.
pub fn fly_tree(vehicle: Rc<RefCell<dyn Vehicle>>, body: &str, time_limit_s: f64) -> FlightLog {
    let root = repo_root();
    let task = srdrone_eval::load_task(root.join("tasks/t01-forward-then-left.toml")).unwrap();
    let profile = Profile::resolve(&task.profile, Some(&root.join("profiles"))).unwrap();
    let envelope = Envelope::new(
        EnvelopeMode::Monitor,
        task.room,
        profile.sim_params().radius_m,
        &profile.limits,
    );
    let header = FlightHeader {
        schema_version: 0,
        task_id: None,
        instruction: None,
        seed: 0,
        plan_xml: String::new(),
        profile: String::new(),
        vehicle: String::new(),
        envelope: String::new(),
        start: task.start,
        briefing: task.briefing.clone(),
        world: Scene {
            room: task.room,
            objects: Vec::new(),
        },
        telemetry_period_us: 20_000,
    };
    let plan = format!(
        r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree">{body}</BehaviorTree></root>"#
    );
    fly_vehicle(
        vehicle,
        &plan,
        VehicleFlight {
            header,
            profile,
            envelope,
            time_limit_s,
            record_transitions: false,
            settle_s: 0.0,
        },
    )
    .unwrap()
}

/// One line per action: node, status, failure, ports.
pub fn actions(log: &FlightLog) -> Vec<String> {
    log.actions
        .iter()
        .map(|a| format!("{} {:?} {:?} {:?}", a.node_id, a.status, a.failure, a.ports))
        .collect()
}

/// Polls `t` until it leaves `Pending` or `secs` pass, spinning `v`.
pub fn wait_cmd<V: Vehicle>(
    v: &mut V,
    t: srdrone_msg::CommandTicket,
    secs: f64,
) -> srdrone_msg::CommandState {
    let until = std::time::Instant::now() + Duration::from_secs_f64(secs);
    loop {
        let s = v.poll_command(t);
        if s != srdrone_msg::CommandState::Pending || std::time::Instant::now() > until {
            return s;
        }
        let _ = v.spin(20_000);
    }
}

/// Spins `v` until `ok` holds (true) or `secs` pass (false).
pub fn spin_until<V: Vehicle>(v: &mut V, secs: f64, mut ok: impl FnMut(&V) -> bool) -> bool {
    let until = std::time::Instant::now() + Duration::from_secs_f64(secs);
    while std::time::Instant::now() < until {
        let _ = v.spin(20_000);
        if ok(v) {
            return true;
        }
    }
    false
}
