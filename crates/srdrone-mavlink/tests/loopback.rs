//! MavlinkVehicle against the simulator's MAVLink endpoint, and against
//! misbehaving fake peers, all on 127.0.0.1.

mod common;

use common::{spin_until, wait_cmd};

use std::cell::RefCell;
use std::net::UdpSocket;
use std::rc::Rc;
use std::time::{Duration, Instant};

use mavlink::dialects::ardupilotmega as mav;
use srdrone_mavlink::{
    connect, Autopilot, ConnectOptions, Link, LinkUrl, MavlinkError, Msg, Received, ServeOptions,
};
use srdrone_msg::{
    ActionStatus, CommandState, EventKind, FlightMode, LandedState, TrajectorySetpoint, Vec3,
    Vehicle, VehicleCommand, VehicleError,
};

fn opts() -> ConnectOptions {
    ConnectOptions {
        connect_timeout: Duration::from_secs(10),
        log: false,
        ..Default::default()
    }
}

#[test]
fn flies_the_simulator_over_udp() {
    let served = common::serve(common::empty_sim(), 1.0);
    let mut v = connect(&format!("udpout:127.0.0.1:{}", served.port), opts()).unwrap();
    assert_eq!(v.autopilot(), Some(Autopilot::Px4));
    assert!(v.describe().contains("PX4"), "{}", v.describe());
    assert!(v.status().link_ok);
    assert!(spin_until(&mut v, 3.0, |v| v.status().landed == LandedState::OnGround));

    let t = v.send_command(VehicleCommand::Arm);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    assert!(spin_until(&mut v, 3.0, |v| v.status().armed));
    let t = v.send_command(VehicleCommand::Takeoff { altitude_m: 1.0 });
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    assert!(
        spin_until(&mut v, 15.0, |v| (v.local_position().position.z - 1.0)
            .abs()
            < 0.1),
        "climb: {:?}",
        v.local_position()
    );
    assert_eq!(v.status().mode, FlightMode::Offboard);
    // A NACK carries the autopilot's result name.
    let t = v.send_command(VehicleCommand::Disarm);
    assert_eq!(
        wait_cmd(&mut v, t, 5.0),
        CommandState::Rejected {
            reason: "DENIED".into()
        }
    );
    // Fly 1.5 m north-west and turn to 90° (towards +y in NWU).
    v.set_setpoint(TrajectorySetpoint {
        position: Some(Vec3::new(1.0, 1.0, 1.0)),
        yaw: Some(90f64.to_radians()),
        ..Default::default()
    });
    assert!(
        spin_until(&mut v, 20.0, |v| (v.local_position().position
            - Vec3::new(1.0, 1.0, 1.0))
        .norm()
            < 0.15
            && (v.attitude().yaw - 90f64.to_radians()).abs() < 0.1),
        "goto: {:?} yaw {}",
        v.local_position(),
        v.attitude().yaw
    );
    let t = v.send_command(VehicleCommand::Land);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    assert!(
        spin_until(&mut v, 20.0, |v| v.status().landed == LandedState::OnGround),
        "land: {:?}",
        v.local_position()
    );
    let t = v.send_command(VehicleCommand::Disarm);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    let st = v.stats();
    assert_eq!(st.bad_frames, 0);
    assert!(st.received > 100, "{st:?}");
    drop(v);
    let report = served.stop();
    assert!(report.setpoints > 50, "{report:?}");
    assert!(!report.crashed);
}

/// `srdrone run --reset sim`'s request: refused while armed, then the
/// vehicle and world are built again at the start; a server without a
/// reset (a real autopilot) answers UNSUPPORTED.
#[test]
fn a_served_simulator_resets_to_the_start_only_while_disarmed() {
    let quiet = || ServeOptions {
        log: false,
        ..Default::default()
    };
    let served = common::serve_resettable(
        common::empty_sim(),
        quiet(),
        Some(Box::new(|| Ok(common::empty_sim()))),
    );
    let mut v = connect(&format!("udpout:127.0.0.1:{}", served.port), opts()).unwrap();
    let t = v.send_command(VehicleCommand::Arm);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    let t = v.send_command(VehicleCommand::Takeoff { altitude_m: 1.0 });
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    v.set_setpoint(TrajectorySetpoint {
        position: Some(Vec3::new(1.0, 0.5, 1.0)),
        yaw: Some(0.0),
        ..Default::default()
    });
    assert!(spin_until(&mut v, 20.0, |v| (v.local_position().position
        - Vec3::new(1.0, 0.5, 1.0))
    .norm()
        < 0.2));
    let t = v.request_sim_reset();
    assert_eq!(
        wait_cmd(&mut v, t, 5.0),
        CommandState::Rejected {
            reason: "DENIED".into()
        }
    );
    let t = v.send_command(VehicleCommand::Land);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    assert!(spin_until(&mut v, 20.0, |v| v.status().landed == LandedState::OnGround));
    let t = v.send_command(VehicleCommand::Disarm);
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    assert!(spin_until(&mut v, 3.0, |v| !v.status().armed));
    assert!(v.local_position().position.x > 0.7);
    let t = v.request_sim_reset();
    assert_eq!(wait_cmd(&mut v, t, 5.0), CommandState::Accepted);
    assert!(
        spin_until(&mut v, 3.0, |v| v.local_position().position.norm() < 0.1),
        "after the reset: {:?}",
        v.local_position()
    );
    drop(v);
    served.stop();

    let plain = common::serve_with(common::empty_sim(), quiet());
    let mut v = connect(&format!("udpout:127.0.0.1:{}", plain.port), opts()).unwrap();
    let t = v.request_sim_reset();
    assert_eq!(
        wait_cmd(&mut v, t, 5.0),
        CommandState::Rejected {
            reason: "UNSUPPORTED".into()
        }
    );
}

/// A fake PX4 that heartbeats and reports a position but never answers commands.
struct FakePx4 {
    link: Link,
}

impl FakePx4 {
    fn new(port: u16) -> FakePx4 {
        let url = LinkUrl::parse(&format!("udpin:127.0.0.1:{port}")).unwrap();
        FakePx4 {
            link: Link::open(&url, 1, 1).unwrap(),
        }
    }
    fn heartbeat(&self) {
        let _ = self.link.send(&Msg::HEARTBEAT(mav::HEARTBEAT_DATA {
            custom_mode: 0x0304_0000,
            mavtype: mav::MavType::MAV_TYPE_QUADROTOR,
            autopilot: mav::MavAutopilot::MAV_AUTOPILOT_PX4,
            base_mode: mav::MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
            system_status: mav::MavState::MAV_STATE_STANDBY,
            mavlink_version: 3,
        }));
        let _ = self.link.send(&Msg::LOCAL_POSITION_NED(
            mav::LOCAL_POSITION_NED_DATA::default(),
        ));
    }
    /// Pumps for `secs`: heartbeats while `beat`, collects received commands.
    fn pump(&self, secs: f64, beat: bool, cmds: &mut Vec<mav::COMMAND_LONG_DATA>) {
        let until = Instant::now() + Duration::from_secs_f64(secs);
        let mut last = Instant::now() - Duration::from_secs(1);
        while Instant::now() < until {
            loop {
                match self.link.try_recv() {
                    Received::Message(_, m) => {
                        if let Msg::COMMAND_LONG(c) = *m {
                            cmds.push(c);
                        }
                    }
                    Received::Nothing => break,
                    _ => {}
                }
            }
            if beat && last.elapsed() > Duration::from_millis(200) {
                last = Instant::now();
                self.heartbeat();
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

fn fake_and_vehicle(o: ConnectOptions) -> (FakePx4, srdrone_mavlink::MavlinkVehicle) {
    let port = common::free_port();
    let fake = FakePx4::new(port);
    let url = format!("udpout:127.0.0.1:{port}");
    let h = std::thread::spawn(move || connect(&url, o));
    let mut cmds = Vec::new();
    // The fake hears the companion's heartbeat first, then answers.
    fake.pump(2.0, true, &mut cmds);
    let v = h.join().unwrap().unwrap();
    (fake, v)
}

#[test]
fn a_peer_that_never_acks_times_the_command_out_after_retries() {
    let (fake, mut v) = fake_and_vehicle(ConnectOptions {
        ack_timeout: Duration::from_millis(200),
        retries: 2,
        ..opts()
    });
    let t = v.send_command(VehicleCommand::Arm);
    let mut cmds = Vec::new();
    fake.pump(1.5, true, &mut cmds);
    assert_eq!(v.poll_command(t), CommandState::TimedOut);
    let arms: Vec<u8> = cmds
        .iter()
        .filter(|c| c.command == mav::MavCmd::MAV_CMD_COMPONENT_ARM_DISARM)
        .map(|c| c.confirmation)
        .collect();
    assert_eq!(
        arms,
        vec![0, 1, 2],
        "one send and two retries with confirmation++"
    );
    assert!(v.stats().resent >= 2);
}

#[test]
fn heartbeat_loss_fails_the_link_holds_then_lands() {
    let (fake, mut v) = fake_and_vehicle(ConnectOptions {
        land_after_link_loss: Some(Duration::from_millis(600)),
        ..opts()
    });
    assert!(v.spin(20_000).is_ok());
    let mut cmds = Vec::new();
    fake.pump(2.5, false, &mut cmds);
    assert!(!v.status().link_ok);
    assert!(matches!(v.spin(20_000), Err(VehicleError::LinkLost(_))));
    let fs: Vec<String> = v
        .drain_events()
        .into_iter()
        .filter_map(|e| match e.kind {
            EventKind::Failsafe { reason } => Some(reason),
            _ => None,
        })
        .collect();
    assert!(
        fs.len() >= 2 && fs[0].contains("hold") && fs[1].contains("land"),
        "{fs:?}"
    );
    let hold = cmds.iter().position(|c| {
        c.command == mav::MavCmd::MAV_CMD_DO_SET_MODE && c.param2 == 4.0 && c.param3 == 3.0
    });
    let land = cmds
        .iter()
        .position(|c| c.command == mav::MavCmd::MAV_CMD_NAV_LAND);
    assert!(hold.is_some() && land.is_some() && hold < land, "{cmds:?}");
    // Commands are refused while the link is down.
    let t = v.send_command(VehicleCommand::Arm);
    assert!(matches!(v.poll_command(t), CommandState::Rejected { .. }));
    // The link comes back with the heartbeat.
    fake.pump(0.5, true, &mut cmds);
    assert!(v.status().link_ok);
}

#[test]
fn malformed_frames_and_foreign_systems_are_ignored() {
    // The vehicle listens (udpin); the fake autopilot and a junk sender talk to it.
    let port = common::free_port();
    let url = format!("udpin:127.0.0.1:{port}");
    let h = std::thread::spawn(move || connect(&url, opts()));
    std::thread::sleep(Duration::from_millis(300));
    let fake = FakePx4 {
        link: Link::open(
            &LinkUrl::parse(&format!("udpout:127.0.0.1:{port}")).unwrap(),
            1,
            1,
        )
        .unwrap(),
    };
    let mut cmds = Vec::new();
    fake.pump(1.0, true, &mut cmds);
    let mut v = h.join().unwrap().unwrap();
    assert_eq!(v.target(), Some((1, 1)));
    // Garbage: random bytes, a MAVLink 2 frame with a bad CRC, a truncated frame.
    let junk = UdpSocket::bind("127.0.0.1:0").unwrap();
    let dest = format!("127.0.0.1:{port}");
    junk.send_to(b"hello, this is not MAVLink", &dest).unwrap();
    junk.send_to(
        &[
            0xFD, 9, 0, 0, 0, 1, 1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0xAB, 0xCD,
        ],
        &dest,
    )
    .unwrap();
    junk.send_to(&[0xFD, 30, 0, 0], &dest).unwrap();
    // Another autopilot (system 7) and a NaN position from ours.
    let other = FakePx4 {
        link: Link::open(
            &LinkUrl::parse(&format!("udpout:127.0.0.1:{port}")).unwrap(),
            7,
            1,
        )
        .unwrap(),
    };
    other.heartbeat();
    let _ = fake
        .link
        .send(&Msg::LOCAL_POSITION_NED(mav::LOCAL_POSITION_NED_DATA {
            x: f32::NAN,
            ..Default::default()
        }));
    // An unsolicited ACK matches nothing and is ignored.
    let _ = fake.link.send(&Msg::COMMAND_ACK(mav::COMMAND_ACK_DATA {
        command: mav::MavCmd::MAV_CMD_NAV_LAND,
        result: mav::MavResult::MAV_RESULT_DENIED,
        ..Default::default()
    }));
    fake.pump(0.5, true, &mut cmds);
    assert!(v.local_position().position.is_finite());
    assert!(v.spin(20_000).is_ok());
    assert!(v.status().link_ok);
    assert_eq!(v.target(), Some((1, 1)), "still talking to system 1");
    let st = v.stats();
    // rust-mavlink's parser skips bytes without a valid frame (bad CRC, truncated)
    // silently; frames that parse but carry bad values are counted in bad_frames.
    assert!(st.foreign >= 1, "{st:?}");
}

fn refusing_server(refuse_offboard: u32) -> common::Served {
    common::serve_with(
        common::empty_sim(),
        ServeOptions {
            refuse_offboard,
            log: false,
            ..Default::default()
        },
    )
}

fn takeoff_and_land(port: u16) -> srdrone_msg::FlightLog {
    let v = connect(&format!("udpout:127.0.0.1:{port}"), opts()).unwrap();
    let vehicle: Rc<RefCell<dyn Vehicle>> = Rc::new(RefCell::new(v));
    common::fly_tree(
        vehicle,
        r#"<Sequence><TakeOff takeoff_target="0;0;1"/><Land/></Sequence>"#,
        40.0,
    )
}

#[test]
fn takeoff_retries_offboard_while_the_autopilot_temporarily_rejects_it() {
    let served = refusing_server(2);
    let log = takeoff_and_land(served.port);
    let a = common::actions(&log);
    assert_eq!(log.actions.len(), 2, "{a:#?}");
    assert!(
        log.actions
            .iter()
            .all(|x| x.status == ActionStatus::Success),
        "{a:#?}"
    );
    let attempts: u32 = log.actions[0].ports["offboard_attempts"].parse().unwrap();
    assert!(attempts >= 3, "two refusals, then accepted: {a:#?}");
    // The refusals' reason reached the flight log as autopilot STATUSTEXT.
    assert!(
        log.events.iter().any(|e| matches!(&e.kind,
            EventKind::StatusText { text, .. } if text.contains("Offboard refused"))),
        "{:?}",
        log.events
    );
    assert!(!served.stop().crashed);
}

#[test]
fn takeoff_fails_with_the_autopilots_reason_when_offboard_stays_refused() {
    let served = refusing_server(1000);
    let log = takeoff_and_land(served.port);
    let t = &log.actions[0];
    assert_eq!(t.node_id, "TakeOff");
    assert_eq!(t.status, ActionStatus::Failure);
    let f = t.failure.as_ref().unwrap();
    assert_eq!(f.code, "command_rejected");
    assert!(
        f.reason.starts_with(
            "switch to offboard refused by the vehicle: TEMPORARILY_REJECTED (6 attempts over"
        ),
        "{}",
        f.reason
    );
    assert_eq!(log.actions.len(), 1, "the Sequence stops at TakeOff");
}

#[test]
fn a_peer_that_never_acks_fails_the_takeoff_node_with_a_reason() {
    let port = common::free_port();
    let fake = FakePx4::new(port);
    let pump = std::thread::spawn(move || {
        let mut cmds = Vec::new();
        fake.pump(6.0, true, &mut cmds);
        cmds
    });
    let v = connect(
        &format!("udpout:127.0.0.1:{port}"),
        ConnectOptions {
            ack_timeout: Duration::from_millis(200),
            retries: 2,
            ..opts()
        },
    )
    .unwrap();
    let vehicle: Rc<RefCell<dyn Vehicle>> = Rc::new(RefCell::new(v));
    let log = common::fly_tree(
        vehicle,
        r#"<Sequence><TakeOff takeoff_target="0;0;1"/><Land/></Sequence>"#,
        20.0,
    );
    let t = &log.actions[0];
    assert_eq!(
        t.status,
        ActionStatus::Failure,
        "{:?}",
        common::actions(&log)
    );
    let f = t.failure.as_ref().unwrap();
    assert_eq!(f.code, "command_rejected");
    assert_eq!(
        f.reason,
        "arming got no acknowledgement from the vehicle (timed out after its retries)"
    );
    let cmds = pump.join().unwrap();
    let arms = cmds
        .iter()
        .filter(|c| c.command == mav::MavCmd::MAV_CMD_COMPONENT_ARM_DISARM)
        .count();
    assert_eq!(arms, 3, "one send, two retries");
}

#[test]
fn a_wrong_target_system_is_a_clear_connect_error() {
    let served = common::serve(common::empty_sim(), 1.0);
    let e = connect(
        &format!("udpout:127.0.0.1:{}", served.port),
        ConnectOptions {
            target_system: Some(7),
            connect_timeout: Duration::from_millis(1500),
            ..opts()
        },
    )
    .unwrap_err();
    assert!(matches!(e, MavlinkError::NoAutopilot { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("heard autopilot system(s) {1} but target_system is 7"),
        "{text}"
    );
}

#[test]
fn the_server_survives_junk_foreign_targets_and_unexpected_commands() {
    let served = common::serve(common::empty_sim(), 1.0);
    let dest = format!("127.0.0.1:{}", served.port);
    // Junk first (the server's udpin replies to the last sender).
    let junk = UdpSocket::bind("127.0.0.1:0").unwrap();
    junk.send_to(b"\xfd\x09garbage that is not MAVLink", &dest)
        .unwrap();
    junk.send_to(
        &[0xFE, 9, 0, 1, 1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0x12, 0x34],
        &dest,
    )
    .unwrap();
    let gcs = Link::open(
        &LinkUrl::parse(&format!("udpout:{dest}")).unwrap(),
        255,
        190,
    )
    .unwrap();
    let cmd = |target: u8, command: mav::MavCmd, p: [f32; 7]| {
        Msg::COMMAND_LONG(mav::COMMAND_LONG_DATA {
            param1: p[0],
            param2: p[1],
            param3: p[2],
            param4: p[3],
            param5: p[4],
            param6: p[5],
            param7: p[6],
            command,
            target_system: target,
            target_component: 1,
            confirmation: 0,
        })
    };
    let nan = f32::NAN;
    let sends = [
        // For another vehicle: ignored, no ack.
        cmd(
            9,
            mav::MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
        // A command the simulator does not do: UNSUPPORTED.
        cmd(1, mav::MavCmd::MAV_CMD_DO_SET_SERVO, [1.0; 7]),
        // A mode change with NaN modes: DENIED.
        cmd(
            1,
            mav::MavCmd::MAV_CMD_DO_SET_MODE,
            [1.0, nan, nan, 0.0, 0.0, 0.0, 0.0],
        ),
        // A setpoint with NaN position, and one in a global frame: ignored.
        Msg::SET_POSITION_TARGET_LOCAL_NED(mav::SET_POSITION_TARGET_LOCAL_NED_DATA {
            x: nan,
            type_mask: mav::PositionTargetTypemask::from_bits_truncate(0x0DF8),
            target_system: 1,
            target_component: 1,
            coordinate_frame: mav::MavFrame::MAV_FRAME_LOCAL_NED,
            ..Default::default()
        }),
        Msg::SET_POSITION_TARGET_LOCAL_NED(mav::SET_POSITION_TARGET_LOCAL_NED_DATA {
            type_mask: mav::PositionTargetTypemask::from_bits_truncate(0x0DF8),
            target_system: 1,
            target_component: 1,
            coordinate_frame: mav::MavFrame::MAV_FRAME_GLOBAL,
            ..Default::default()
        }),
        // An ack nobody asked for.
        Msg::COMMAND_ACK(mav::COMMAND_ACK_DATA {
            command: mav::MavCmd::MAV_CMD_NAV_LAND,
            result: mav::MavResult::MAV_RESULT_ACCEPTED,
            ..Default::default()
        }),
        // Still a working vehicle: arming is accepted.
        cmd(
            1,
            mav::MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
    ];
    let mut acks = Vec::new();
    for m in &sends {
        gcs.send(m).unwrap();
        let until = Instant::now() + Duration::from_millis(300);
        while Instant::now() < until {
            match gcs.try_recv() {
                Received::Message(_, m) => {
                    if let Msg::COMMAND_ACK(a) = *m {
                        acks.push((a.command, a.result));
                    }
                }
                _ => std::thread::sleep(Duration::from_millis(5)),
            }
        }
    }
    use mav::MavCmd::*;
    use mav::MavResult::*;
    assert_eq!(
        acks,
        vec![
            (MAV_CMD_DO_SET_SERVO, MAV_RESULT_UNSUPPORTED),
            (MAV_CMD_DO_SET_MODE, MAV_RESULT_DENIED),
            (MAV_CMD_COMPONENT_ARM_DISARM, MAV_RESULT_ACCEPTED),
        ]
    );
    let report = served.stop();
    assert_eq!(report.foreign, 1, "{report:?}");
    assert_eq!(report.setpoints, 0, "{report:?}");
    assert!(!report.crashed);
}
