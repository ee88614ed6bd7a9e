//! Our `MavlinkVehicle` against a vehicle written elsewhere: MAVSDK 4.1.0's
//! server plugins (ActionServer, TelemetryServer, MavlinkDirectServer) run as
//! an autopilot component by `tests/peers/mavsdk_vehicle.py`. Loopback UDP,
//! bounded in time; skipped without `.venv-mavlink/` unless
//! `SRDRONE_REQUIRE_PEERS=1`.
//!
//! What the MAVSDK side can and cannot do is listed in that script and in the
//! crate README ("MAVSDK server-side vehicle").

mod common;

use common::{spin_until, wait_cmd};

use std::cell::RefCell;
use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::rc::Rc;
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

use srdrone_mavlink::{connect, Autopilot, ConnectOptions, MavlinkError, MavlinkVehicle};
use srdrone_msg::{
    ActionStatus, CommandState, EventKind, FlightMode, LandedState, Vec3, Vehicle, VehicleCommand,
};

/// The MAVSDK vehicle process; told to quit (then killed) when dropped.
struct MavsdkVehicle {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<String>,
    seen: Vec<String>,
}

impl MavsdkVehicle {
    fn start(py: &std::path::Path, port: u16) -> MavsdkVehicle {
        let script = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("tests/peers/mavsdk_vehicle.py");
        let mut child = Command::new(py)
            .arg(&script)
            .arg(port.to_string())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null()) // MAVSDK's own log
            .spawn()
            .expect("spawn the MAVSDK vehicle");
        let stdout = child.stdout.take().unwrap();
        let stdin = child.stdin.take();
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let mut v = MavsdkVehicle {
            child,
            stdin,
            lines: rx,
            seen: Vec::new(),
        };
        assert!(
            v.wait_line("READY", Duration::from_secs(20)).is_some(),
            "the MAVSDK vehicle did not start: {:?}",
            v.seen
        );
        v
    }

    /// Waits for a line starting with `prefix`.
    fn wait_line(&mut self, prefix: &str, limit: Duration) -> Option<String> {
        let until = Instant::now() + limit;
        while Instant::now() < until {
            if let Ok(l) = self.lines.recv_timeout(Duration::from_millis(100)) {
                self.seen.push(l.clone());
                if l.starts_with(prefix) {
                    return Some(l);
                }
            }
        }
        None
    }

    /// Asks for the summary and returns it as JSON.
    fn finish(&mut self) -> serde_json::Value {
        if let Some(mut s) = self.stdin.take() {
            let _ = writeln!(s, "quit");
        }
        let line = self
            .wait_line("SUMMARY ", Duration::from_secs(10))
            .unwrap_or_else(|| panic!("no summary from the MAVSDK vehicle: {:?}", self.seen));
        serde_json::from_str(&line["SUMMARY ".len()..]).unwrap()
    }
}

impl Drop for MavsdkVehicle {
    fn drop(&mut self) {
        drop(self.stdin.take());
        let until = Instant::now() + Duration::from_secs(3);
        while Instant::now() < until {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn command(v: &mut MavlinkVehicle, cmd: VehicleCommand) -> CommandState {
    let t = v.send_command(cmd);
    wait_cmd(v, t, 6.0)
}

fn temporarily_rejected() -> CommandState {
    CommandState::Rejected {
        reason: "TEMPORARILY_REJECTED".into(),
    }
}

#[test]
fn mavlink_vehicle_flies_a_mavsdk_server_side_vehicle() {
    let Some(py) = common::peer_python() else {
        return;
    };
    let port = common::free_port();
    let mut peer = MavsdkVehicle::start(&py, port);
    let url = format!("udpout:127.0.0.1:{port}");

    // 1. MAVSDK announces MAV_AUTOPILOT_GENERIC: by default that is no
    //    autopilot we fly, and the error says what was heard.
    let e = connect(
        &url,
        ConnectOptions {
            system_id: 246,
            connect_timeout: Duration::from_secs(3),
            log: false,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, MavlinkError::NoAutopilot { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("MAV_AUTOPILOT_GENERIC") && text.contains("system 1 component 1"),
        "{text}"
    );

    // 2. Flown as PX4-like (MAVSDK's ActionServer speaks PX4 custom modes).
    let mut v = connect(
        &url,
        ConnectOptions {
            generic_autopilot: Some(Autopilot::Px4),
            connect_timeout: Duration::from_secs(10),
            log: false,
            ..Default::default()
        },
    )
    .expect("connect to the MAVSDK vehicle");
    assert_eq!(v.autopilot(), Some(Autopilot::Px4));
    assert_eq!(v.target(), Some((1, 1)));
    assert_eq!(
        v.heartbeat_kind(),
        Some((0, 0)),
        "GENERIC autopilot, GENERIC type"
    );
    assert!(v.status().link_ok);

    // 3. Telemetry from TelemetryServer, converted NED → NWU: published at
    //    N 0.5, E -0.25, D 0, heading 30° (NED) → NWU (0.5, 0.25, 0), yaw -30°.
    assert!(
        spin_until(&mut v, 5.0, |v| {
            (v.local_position().position - Vec3::new(0.5, 0.25, 0.0)).norm() < 1e-3
                && (v.attitude().yaw + 30f64.to_radians()).abs() < 1e-3
                && v.status().landed == LandedState::OnGround
        }),
        "telemetry: {:?} {:?} {:?}",
        v.local_position(),
        v.attitude(),
        v.status()
    );
    // STATUSTEXT (published every 2 s) becomes a flight event.
    let mut texts: Vec<String> = Vec::new();
    let until = Instant::now() + Duration::from_secs(5);
    while Instant::now() < until && !texts.iter().any(|t| t == "MAVSDK vehicle ready") {
        let _ = v.spin(20_000);
        texts.extend(v.drain_events().into_iter().filter_map(|e| match e.kind {
            EventKind::StatusText { text, .. } => Some(text),
            _ => None,
        }));
    }
    assert!(
        texts.iter().any(|t| t == "MAVSDK vehicle ready"),
        "{texts:?}"
    );

    // 4. ActionServer: not armable at first → TEMPORARILY_REJECTED, then armed.
    assert_eq!(command(&mut v, VehicleCommand::Arm), temporarily_rejected());
    assert!(!v.status().armed);
    assert_eq!(command(&mut v, VehicleCommand::Arm), CommandState::Accepted);
    assert!(spin_until(&mut v, 3.0, |v| v.status().armed), "armed flag");
    // Not disarmable until it has flown and landed.
    assert_eq!(
        command(&mut v, VehicleCommand::Disarm),
        temporarily_rejected()
    );
    // Hold (AUTO.LOITER) is no mode ActionServer allows: a NACK with its reason.
    assert_eq!(
        command(
            &mut v,
            VehicleCommand::SetMode {
                mode: FlightMode::Hold
            }
        ),
        temporarily_rejected()
    );

    // 5. A task tree through the executor: TakeOff retries OFFBOARD (refused
    //    twice by ActionServer), climbs on our setpoint stream (followed by the
    //    script through MavlinkDirectServer), flies, lands (NAV_LAND acked by
    //    the script: ActionServer has no handler for it).
    let shared = Rc::new(RefCell::new(v));
    let vehicle: Rc<RefCell<dyn Vehicle>> = shared.clone();
    let log = common::fly_tree(
        vehicle,
        r#"<Sequence>
            <TakeOff takeoff_target="0.5;0.25;1"/>
            <FlyToCoordinates coordinates="1.5;0.25;1"/>
            <Land/>
          </Sequence>"#,
        60.0,
    );
    let summary = common::actions(&log);
    assert_eq!(log.actions.len(), 3, "{summary:#?}");
    assert!(
        log.actions
            .iter()
            .all(|a| a.status == ActionStatus::Success),
        "{summary:#?}"
    );
    assert_eq!(
        log.actions[0]
            .ports
            .get("offboard_attempts")
            .map(String::as_str),
        Some("3"),
        "two TEMPORARILY_REJECTED, then accepted: {summary:#?}"
    );
    let end = log.actions[1].pose;
    assert!(
        (end.position - Vec3::new(1.5, 0.25, 1.0)).norm() < 0.2,
        "{end:?}"
    );

    // 6. Back on the ground: MAVSDK allows disarming again.
    let stats = {
        let mut v = shared.borrow_mut();
        let v = &mut *v;
        assert_eq!(v.status().landed, LandedState::OnGround);
        assert_eq!(command(v, VehicleCommand::Disarm), CommandState::Accepted);
        assert!(spin_until(v, 3.0, |v| !v.status().armed));
        v.stats()
    };
    drop(shared);

    let s = peer.finish();
    println!("MAVSDK vehicle: {s}\nour link: {stats:?}");
    assert_eq!(s["arm_denied"], 1, "{s}");
    assert_eq!(s["offboard_denied"], 2, "{s}");
    assert_eq!(s["offboard_ok"], 1, "{s}");
    assert_eq!(s["disarm_denied"], 1, "{s}");
    assert!(s["disarm_ok"].as_u64() >= Some(1), "{s}");
    assert_eq!(s["lands"], 1, "{s}");
    // Our setpoints, as MAVSDK decoded them: LOCAL_NED (1), position +
    // velocity feed-forward + yaw (0x09C0), addressed to system 1 component 1.
    assert!(s["setpoints"].as_u64().unwrap() > 100, "{s}");
    assert_eq!(s["frames"], serde_json::json!([1]), "{s}");
    assert_eq!(s["masks"], serde_json::json!([0x09C0]), "{s}");
    assert_eq!(s["targets_addressed"], serde_json::json!([[1, 1]]), "{s}");
    assert_eq!(stats.bad_frames, 0, "{stats:?}");
}
