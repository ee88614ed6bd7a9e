//! A whole task tree flown by the drone executor through `MavlinkVehicle`
//! and the simulator's MAVLink endpoint (loopback UDP) gets the same oracle
//! verdict as the direct simulator run.

mod common;

use std::cell::RefCell;
use std::path::PathBuf;
use std::rc::Rc;
use std::time::Duration;

use srdrone_drone::{
    fly, fly_vehicle, Envelope, EnvelopeMode, ExecOptions, Profile, VehicleFlight,
};
use srdrone_mavlink::{connect, ConnectOptions};
use srdrone_msg::{EventKind, FlightHeader, Scene, Vehicle};
use srdrone_sim::SimVehicle;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn t01_over_mavlink_matches_the_direct_simulator_verdict() {
    let seed = 1;
    let task = srdrone_eval::load_task(root().join("tasks/t01-forward-then-left.toml")).unwrap();
    let plan = std::fs::read_to_string(root().join("tasks/plans/t01-correct.xml")).unwrap();
    let profiles = root().join("profiles");
    let direct = fly(
        &task,
        &plan,
        &ExecOptions {
            seed,
            profiles_dir: Some(profiles.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    let direct_verdict = srdrone_eval::oracle::check(&task, &direct);

    // The same world, served over MAVLink.
    let profile = Profile::resolve(&task.profile, Some(&profiles)).unwrap();
    let params = profile.sim_params();
    let radius = params.radius_m;
    let mut world = srdrone_sim::instantiate(&task, seed).unwrap();
    world.room = task.room;
    let sim = SimVehicle::new(world.clone(), task.start, params, seed).unwrap();
    let served = common::serve(sim, 1.0);
    let v = connect(
        &format!("udpout:127.0.0.1:{}", served.port),
        ConnectOptions {
            log: false,
            ..Default::default()
        },
    )
    .unwrap();
    let mut envelope = Envelope::new(EnvelopeMode::Monitor, task.room, radius, &profile.limits);
    envelope.add_zones_from(&Scene {
        room: task.room,
        objects: task.briefing.objects.clone(),
    });
    envelope.add_zones_from(&world);
    let header = FlightHeader {
        schema_version: 0,
        task_id: Some(task.id.clone()),
        instruction: Some(task.instruction.clone()),
        seed,
        plan_xml: String::new(),
        profile: String::new(),
        vehicle: String::new(),
        envelope: String::new(),
        start: task.start,
        briefing: task.briefing.clone(),
        world,
        telemetry_period_us: 20_000,
    };
    let vehicle: Rc<RefCell<dyn Vehicle>> = Rc::new(RefCell::new(v));
    let log = fly_vehicle(
        vehicle,
        &plan,
        VehicleFlight {
            header,
            profile,
            envelope,
            time_limit_s: 90.0,
            record_transitions: true,
            settle_s: 10.0,
        },
    )
    .unwrap();
    let report = served.stop();
    assert!(
        log.header.vehicle.contains("mavlink:udpout:127.0.0.1"),
        "{}",
        log.header.vehicle
    );
    let mav_verdict = srdrone_eval::oracle::check(&task, &log);
    let end = log.end.clone().unwrap();
    assert_eq!(
        mav_verdict.success, direct_verdict.success,
        "over MAVLink: {} ({:?}); direct: {}; server {report:?}",
        mav_verdict.reason, end, direct_verdict.reason
    );
    let names = |v: &srdrone_eval::OracleVerdict| {
        v.criteria
            .iter()
            .map(|c| (c.kind.clone(), c.passed))
            .collect::<Vec<_>>()
    };
    assert_eq!(names(&mav_verdict), names(&direct_verdict));
    assert!(
        direct_verdict.success,
        "the reference plan passes: {}",
        direct_verdict.reason
    );
    assert!(!log
        .events
        .iter()
        .any(|e| matches!(e.kind, EventKind::Failsafe { .. })));
    let _ = Duration::from_secs(0);
}
