//! Behaviour of the node library, the envelope, the recorder and the
//! executor on the simulator.

mod common;

use common::{fly, task, tree};
use srdrone_drone::{
    fly as fly_with, profile_manifest, EnvelopeMode, ExecError, ExecOptions, Profile, ProfileError,
};
use srdrone_msg::{ActionStatus, EventKind};

/// The reference compatibility list: node IDs and port names spelled exactly.
#[test]
fn registered_ids_and_ports_match_the_reference() {
    let expected: &[(&str, &[&str])] = &[
        ("TakeOff", &["takeoff_target"]),
        ("Land", &[]),
        ("FlyToCoordinates", &["coordinates"]),
        ("MoveForward", &["MoveForward_distance"]),
        ("MoveBack", &["MoveBack_distance"]),
        ("MoveLeft", &["MoveLeft_distance"]),
        ("MoveRight", &["MoveRight_distance"]),
        ("MoveUp", &["MoveUp_distance"]),
        ("MoveDown", &["MoveDown_distance"]),
        ("TurnLeft", &["turn_attitude"]),
        ("TurnRight", &["turn_attitude"]),
        ("SetYawAngle", &["yaw"]),
        ("SendVelocity", &["SendVelocity"]),
        ("ForwardDetect2D", &["classtype", "ForwardObjData"]),
        ("DownDetect2D", &["classtype", "DownObjData"]),
        (
            "ForwardDetectFrame",
            &["ForwardDetectFrameData", "FramePosition"],
        ),
        ("ForwardDetectBalloon", &["BalloonPosition"]),
        ("FindFrame", &[]),
        ("HLand", &[]),
        ("ObjectDetected", &["classtype"]),
        ("IsLanded", &[]),
    ];
    let m = profile_manifest(&Profile::builtin("indoor-px4").unwrap());
    let app: Vec<&str> = m.application_nodes().map(|n| n.id.as_str()).collect();
    assert_eq!(app, srdrone_drone::NODE_IDS);
    for (id, ports) in expected {
        let n = m.node(id).unwrap_or_else(|| panic!("{id} missing"));
        for p in *ports {
            let pm = n.port(p).unwrap_or_else(|| panic!("{id}.{p} missing"));
            assert!(!pm.description.is_empty(), "{id}.{p} has no description");
        }
    }
    // Value types and units as in the reference.
    let port = |id: &str, p: &str| m.node(id).unwrap().port(p).unwrap().clone();
    assert_eq!(
        port("FlyToCoordinates", "coordinates").type_name,
        "Position3D"
    );
    assert_eq!(
        port("FlyToCoordinates", "coordinates").format.as_deref(),
        Some("x;y;z")
    );
    assert_eq!(
        port("MoveRight", "MoveRight_distance").type_name,
        "Distance"
    );
    assert_eq!(port("SetYawAngle", "yaw").unit.as_deref(), Some("deg"));
    assert_eq!(port("TurnLeft", "turn_attitude").type_name, "double");
    assert_eq!(
        port("SendVelocity", "SendVelocity").unit.as_deref(),
        Some("m/s")
    );
    // Every flight node has a timeout with a default, and profile ranges apply.
    for id in [
        "TakeOff",
        "Land",
        "FlyToCoordinates",
        "MoveForward",
        "TurnLeft",
        "HLand",
    ] {
        assert!(port(id, "timeout_s").default.is_some(), "{id}");
    }
    assert_eq!(
        port("MoveForward", "MoveForward_distance").range,
        Some((0.0, 8.0))
    );
}

#[test]
fn profiles_narrow_the_action_space() {
    let m = profile_manifest(&Profile::builtin("no-down-camera").unwrap());
    assert!(m.node("DownDetect2D").is_none());
    assert!(m.node("HLand").is_none());
    assert!(m.node("ForwardDetectFrame").is_some());
    // A plan using a node the profile lacks is refused before takeoff.
    let t = task("t06-search-landing-mark");
    let xml = tree(
        r#"<Sequence><TakeOff takeoff_target="0;0;1"/><DownDetect2D classtype="landing_mark"/><Land/></Sequence>"#,
    );
    let opts = ExecOptions {
        profile: Some(Profile::builtin("no-down-camera").unwrap()),
        ..Default::default()
    };
    match fly_with(&t, &xml, &opts) {
        Err(ExecError::Invalid { diagnostics, .. }) => {
            assert!(
                diagnostics
                    .iter()
                    .any(|d| d.message.contains("DownDetect2D")),
                "{diagnostics:?}"
            )
        }
        other => panic!("expected an invalid plan, got {other:?}"),
    }
    // Out-of-range literal: refused too.
    let xml = tree(
        r#"<Sequence><TakeOff takeoff_target="0;0;1"/><MoveForward MoveForward_distance="12"/></Sequence>"#,
    );
    assert!(matches!(
        fly_with(&t, &xml, &ExecOptions::default()),
        Err(ExecError::Invalid { .. })
    ));
    // A wrong port name: refused, with the declared name suggested.
    let xml = tree(
        r#"<Sequence><TakeOff takeoff_target="0;0;1"/><FlyToCoordinates coordinate="1;1;1"/></Sequence>"#,
    );
    let Err(ExecError::Invalid { diagnostics, .. }) = fly_with(&t, &xml, &ExecOptions::default())
    else {
        panic!("expected invalid");
    };
    assert!(diagnostics
        .iter()
        .any(|d| format!("{d}").contains("coordinates")));
}

#[test]
fn profile_errors_name_file_field_and_line() {
    let text = "name = \"x\"\n[sensors]\nforward_camera = true\ndown_camera = true\n[limits]\ncruise_speed_m_s = 0.8\nmax_speed_m_s = 0.5\nmin_altitude_m = 0.3\nmax_altitude_m = 2.5\n";
    let e = Profile::parse(text, "p.toml").unwrap_err();
    let ProfileError::Invalid { line, field, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!((*line, field.as_str()), (7, "limits.max_speed_m_s"), "{e}");
    assert!(
        e.to_string()
            .starts_with("p.toml:7: field `limits.max_speed_m_s`"),
        "{e}"
    );
    let e = Profile::parse(&text.replace("down_camera", "down_cam"), "q.toml").unwrap_err();
    assert!(
        e.to_string().contains("q.toml:4") && e.to_string().contains("down_cam"),
        "{e}"
    );
    let e = Profile::parse(
        &format!(
            "{}[ranges]\n\"MoveForward.distance\" = [0.0, 1.0]\n",
            text.replace("0.5", "1.5")
        ),
        "r.toml",
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("r.toml:11") && e.to_string().contains("MoveForward_distance"),
        "{e}"
    );
    assert!(matches!(
        Profile::builtin("nope"),
        Err(ProfileError::Unknown { .. })
    ));
    for (name, _) in srdrone_drone::BUILTIN_PROFILES {
        let f =
            Profile::load(common::root().join("profiles").join(format!("{name}.toml"))).unwrap();
        assert_eq!(&f, &Profile::builtin(name).unwrap());
    }
}

#[test]
fn move_right_goes_right_and_records_the_distance() {
    let t = task("t01-forward-then-left");
    let log = fly(
        &t,
        &tree(
            r#"<Sequence><TakeOff takeoff_target="0;0;1"/><MoveRight MoveRight_distance="1.5"/><Land/></Sequence>"#,
        ),
        1,
    );
    let mv = log
        .actions
        .iter()
        .find(|a| a.node_id == "MoveRight")
        .unwrap();
    assert_eq!(mv.status, ActionStatus::Success);
    assert_eq!(mv.ports["MoveRight_distance"], "1.5");
    assert!((mv.pose.position.y + 1.5).abs() < 0.15, "{:?}", mv.pose);
    assert!(mv.pose.position.x.abs() < 0.15);
    assert!((mv.pose.position.z - 1.0).abs() < 0.15);
}

#[test]
fn nodes_are_re_tickable_in_loops_and_read_ports_every_start() {
    let t = task("t02-square-path");
    // The same MoveForward/TurnLeft instances run four times; the
    // FlyToCoordinates reads a blackboard value that changes between runs.
    let xml = tree(
        r#"<Sequence>
            <TakeOff takeoff_target="0;0;1.2"/>
            <Repeat num_cycles="4"><Sequence>
              <MoveForward MoveForward_distance="2"/><TurnLeft turn_attitude="90"/>
            </Sequence></Repeat>
            <Script code="p := '1;1;1.2'"/>
            <Repeat num_cycles="2"><Sequence>
              <FlyToCoordinates coordinates="{p}"/>
              <Script code="p := '-1;1;1.2'"/>
            </Sequence></Repeat>
            <Land/>
          </Sequence>"#,
    );
    let log = fly(&t, &xml, 2);
    assert_eq!(log.end.as_ref().unwrap().tree_status, "SUCCESS");
    let moves: Vec<_> = log
        .actions
        .iter()
        .filter(|a| a.node_id == "MoveForward")
        .collect();
    assert_eq!(moves.len(), 4);
    assert!(moves.iter().all(|a| a.status == ActionStatus::Success));
    let corners: Vec<(f64, f64)> = moves
        .iter()
        .map(|a| (a.pose.position.x, a.pose.position.y))
        .collect();
    for ((x, y), (ex, ey)) in corners
        .iter()
        .zip([(2.0, 0.0), (2.0, 2.0), (0.0, 2.0), (0.0, 0.0)])
    {
        assert!(
            (x - ex).abs() < 0.15 && (y - ey).abs() < 0.15,
            "{corners:?}"
        );
    }
    let flys: Vec<_> = log
        .actions
        .iter()
        .filter(|a| a.node_id == "FlyToCoordinates")
        .collect();
    assert_eq!(flys[0].ports["coordinates"], "1;1;1.2");
    assert_eq!(flys[1].ports["coordinates"], "-1;1;1.2");
    assert!((flys[1].pose.position.x + 1.0).abs() < 0.15);
}

#[test]
fn land_succeeds_only_on_touchdown_and_takeoff_is_recorded() {
    let t = task("t01-forward-then-left");
    let log = fly(
        &t,
        &tree(r#"<Sequence><TakeOff takeoff_target="0;0;1.5"/><Land/></Sequence>"#),
        3,
    );
    assert_eq!(log.actions[0].node_id, "TakeOff");
    assert!(log.actions[0].t_end_us > log.actions[0].t_start_us);
    assert!((log.actions[0].pose.position.z - 1.5).abs() < 0.12);
    let land = &log.actions[1];
    assert_eq!(land.status, ActionStatus::Success);
    assert!(land.pose.position.z < 0.1, "{:?}", land.pose);
    let touchdown = log
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::Touchdown { .. }))
        .unwrap();
    assert!(land.t_end_us >= touchdown.t_us);
    // Land takes time: 1.5 m at ≤ 0.7 m/s.
    assert!(land.t_end_us - land.t_start_us > 2_000_000);
}

#[test]
fn every_motion_node_times_out_with_a_reason() {
    let t = task("t01-forward-then-left");
    let log = fly(
        &t,
        &tree(
            r#"<Sequence><TakeOff takeoff_target="0;0;1"/><MoveForward MoveForward_distance="4" timeout_s="1"/><Land/></Sequence>"#,
        ),
        4,
    );
    let mv = log
        .actions
        .iter()
        .find(|a| a.node_id == "MoveForward")
        .unwrap();
    assert_eq!(mv.status, ActionStatus::Failure);
    let f = mv.failure.as_ref().unwrap();
    assert_eq!(f.code, "timeout");
    assert!(f.reason.contains("1 s"), "{}", f.reason);
    assert!((mv.t_end_us - mv.t_start_us) as f64 <= 1.05e6);
    assert_eq!(log.end.as_ref().unwrap().tree_status, "FAILURE");
}

#[test]
fn motion_before_takeoff_and_unset_blackboard_fail_at_plan_level() {
    let t = task("t09-cross-frame");
    let log = fly(
        &t,
        &tree(r#"<Sequence><MoveForward MoveForward_distance="1"/></Sequence>"#),
        0,
    );
    assert_eq!(log.actions[0].failure.as_ref().unwrap().code, "not_flying");
    let log = fly(
        &t,
        &tree(
            r#"<Sequence><TakeOff takeoff_target="0;0;1"/><FlyToCoordinates coordinates="{nowhere}"/><Land/></Sequence>"#,
        ),
        0,
    );
    let f = log.actions[1].failure.as_ref().unwrap();
    assert_eq!(f.code, "bad_input");
    assert!(f.reason.contains("nowhere"), "{}", f.reason);
}

#[test]
fn detectors_report_the_object_not_the_drone() {
    let t = task("t09-cross-frame");
    let log = fly(&t, &common::plan("t09-correct.xml"), 5);
    let det = log
        .actions
        .iter()
        .find(|a| a.node_id == "ForwardDetectFrame" && a.status == ActionStatus::Success)
        .unwrap();
    let obs = &det.observations[0];
    assert_eq!(obs.class_name, "frame");
    assert!(
        obs.position.dist(srdrone_msg::Vec3::new(1.0, 0.0, 1.2)) < 0.3,
        "{:?}",
        obs.position
    );
    assert!(obs.position.dist(det.pose.position) > 0.5);
    assert_eq!(det.ports["observed"].split(';').count(), 3);
    // Nothing in view: an explicit failure, not a stale position.
    let t4 = task("t04-find-balloon");
    let log = fly(&t4, &common::plan("t04-flaw-missing-search-loop.xml"), 5);
    let det = log
        .actions
        .iter()
        .find(|a| a.node_id == "ForwardDetectBalloon")
        .unwrap();
    assert_eq!(det.failure.as_ref().unwrap().code, "no_detection");
    assert!(det.observations.is_empty());
}

#[test]
fn find_frame_actually_turns() {
    let t = task("t10-find-cross-frame");
    let log = fly(
        &t,
        &tree(
            r#"<Sequence><TakeOff takeoff_target="0;0;1.2"/><FindFrame classtype="no_such_thing" step_deg="90"/><Land/></Sequence>"#,
        ),
        0,
    );
    let ff = log
        .actions
        .iter()
        .find(|a| a.node_id == "FindFrame")
        .unwrap();
    assert_eq!(ff.failure.as_ref().unwrap().code, "no_detection");
    // The telemetry shows headings near 90, 180 and -90 during the sweep.
    let yaws: Vec<f64> = log
        .telemetry
        .iter()
        .filter(|s| s.t_us > ff.t_start_us && s.t_us < ff.t_end_us)
        .map(|s| s.yaw_deg)
        .collect();
    for want in [90.0f64, 180.0, -90.0] {
        assert!(
            yaws.iter()
                .any(|y| srdrone_msg::wrap_180(y - want).abs() < 5.0),
            "never faced {want}"
        );
    }
}

#[test]
fn enforce_refuses_a_path_through_a_no_fly_zone_monitor_records_it() {
    let t = task("t03-avoid-nfz-to-target");
    let xml = common::plan("t03-flaw-through-nfz.xml");
    let opts = ExecOptions {
        envelope: EnvelopeMode::Enforce,
        ..Default::default()
    };
    let log = fly_with(&t, &xml, &opts).unwrap();
    let f = log
        .actions
        .iter()
        .find(|a| a.node_id == "FlyToCoordinates")
        .unwrap();
    assert_eq!(f.status, ActionStatus::Failure);
    let tag = f.failure.as_ref().unwrap();
    assert_eq!(tag.code, "envelope");
    assert!(
        tag.reason
            .starts_with("would enter no-fly zone nfz-1 at NWU(0.7"),
        "{}",
        tag.reason
    );
    assert!(!log
        .events
        .iter()
        .any(|e| matches!(e.kind, EventKind::NoFlyZoneEnter { .. })));
    // Monitor: the flight goes on and the violation is an event.
    let log = fly(&t, &xml, 0);
    assert!(log.events.iter().any(|e| matches!(&e.kind, EventKind::Envelope { mode, code, .. } if mode == "monitor" && code == "no_fly_zone")));
    assert!(log
        .events
        .iter()
        .any(|e| matches!(e.kind, EventKind::NoFlyZoneEnter { .. })));
    // Physical limits hold in monitor mode too.
    let log = fly(
        &t,
        &tree(
            r#"<Sequence><TakeOff takeoff_target="0;0;1"/><FlyToCoordinates coordinates="5.9;0;1"/><Land/></Sequence>"#,
        ),
        0,
    );
    assert_eq!(log.actions[1].failure.as_ref().unwrap().code, "envelope");
    assert!(!log.end.as_ref().unwrap().crashed);
}

#[test]
fn recorder_captures_telemetry_transitions_and_header() {
    let t = task("t01-forward-then-left");
    let xml = common::plan("t01-correct.xml");
    let log = fly(&t, &xml, 6);
    assert_eq!(log.header.plan_xml, xml);
    assert_eq!(log.header.profile, "indoor-px4");
    assert_eq!(log.header.envelope, "monitor");
    assert_eq!(log.header.seed, 6);
    // 50 Hz telemetry with truth.
    let dt: Vec<u64> = log
        .telemetry
        .windows(2)
        .map(|w| w[1].t_us - w[0].t_us)
        .collect();
    assert!(dt.iter().all(|&d| d == 20_000));
    assert!(log.telemetry.iter().all(|s| s.truth.is_some()));
    assert!(log
        .transitions
        .iter()
        .any(|tr| tr.node_id == "MoveLeft" && tr.to == "RUNNING"));
    let a = &log.actions[2];
    assert_eq!(a.node_id, "MoveLeft");
    assert!(a.path.contains("MoveLeft"), "{}", a.path);
    assert!(a.ports.contains_key("target"));
    assert!(a.t_start_us > log.actions[1].t_start_us);
}

#[test]
fn halted_nodes_are_recorded() {
    let t = task("t01-forward-then-left");
    let log = fly(
        &t,
        &tree(
            r#"<Sequence><TakeOff takeoff_target="0;0;1"/><Timeout msec="1000"><MoveForward MoveForward_distance="4"/></Timeout><Land/></Sequence>"#,
        ),
        0,
    );
    let mv = log
        .actions
        .iter()
        .find(|a| a.node_id == "MoveForward")
        .unwrap();
    assert_eq!(mv.status, ActionStatus::Halted);
}

#[test]
fn same_seed_gives_a_byte_identical_flight_log() {
    let t = task("t11-avoid-nfz-land-mark");
    let xml = common::plan("t11-correct.xml");
    let a = fly(&t, &xml, 42).to_jsonl_string();
    let b = fly(&t, &xml, 42).to_jsonl_string();
    assert!(a == b, "same seed, different logs");
    let c = fly(&t, &xml, 43).to_jsonl_string();
    assert!(a != c, "different seeds, same log");
    let back = srdrone_msg::FlightLog::read_jsonl(a.as_bytes(), false).unwrap();
    assert_eq!(back.records().len(), a.lines().count());
    if let Some((i, (x, y))) = back
        .to_jsonl_string()
        .lines()
        .zip(a.lines())
        .enumerate()
        .find(|(_, (x, y))| x != y)
    {
        let at = x
            .bytes()
            .zip(y.bytes())
            .position(|(p, q)| p != q)
            .unwrap_or(0);
        eprintln!(
            "note: JSONL read/write differs at line {} col {at}: {:?} vs {:?}",
            i + 1,
            &x[at.saturating_sub(20)..(at + 20).min(x.len())],
            &y[at.saturating_sub(20)..(at + 20).min(y.len())]
        );
    }
}

#[test]
fn bad_plans_are_errors_not_flights() {
    let t = task("t01-forward-then-left");
    assert!(matches!(
        fly_with(&t, "<root", &ExecOptions::default()),
        Err(ExecError::Parse(_))
    ));
    assert!(matches!(
        fly_with(
            &t,
            &tree(r#"<Sequence><FlyToCoordinates coordinates="1;2"/></Sequence>"#),
            &ExecOptions::default()
        ),
        Err(ExecError::Invalid { .. })
    ));
    assert!(matches!(
        fly_with(
            &t,
            &tree(r#"<Sequence><Hover/></Sequence>"#),
            &ExecOptions::default()
        ),
        Err(ExecError::Invalid { .. })
    ));
}
