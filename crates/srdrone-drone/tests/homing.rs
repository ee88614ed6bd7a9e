//! The way back to the start between flights (`srdrone_drone::homing`),
//! flown in the simulator from where a reference flight landed.

mod common;

use srdrone_drone::homing::{at_start, flown_path, return_plan};
use srdrone_drone::{EnvelopeMode, ExecOptions};
use srdrone_msg::{FlightLog, Start, Task};

fn enforce(seed: u64) -> ExecOptions {
    ExecOptions {
        seed,
        envelope: EnvelopeMode::Enforce,
        ..Default::default()
    }
}

fn landed(log: &FlightLog) -> Start {
    let s = log.telemetry.last().unwrap();
    Start {
        position: srdrone_msg::Vec3::new(s.position.x, s.position.y, 0.0),
        yaw_deg: s.yaw_deg,
    }
}

fn from(task: &Task, start: Start) -> Task {
    Task {
        start,
        ..task.clone()
    }
}

/// After the detour around the no-fly zone (t03) or the box (t08), the
/// retraced way back reaches the start pose under an enforcing envelope and
/// touches nothing, where the straight line home does not get there.
#[test]
fn the_way_back_retraces_the_detour_and_the_straight_line_would_not_do() {
    for (stem, plan) in [
        ("t03-avoid-nfz-to-target", "t03-correct.xml"),
        ("t08-around-box", "t08-correct.xml"),
    ] {
        let task = common::task(stem);
        let out = srdrone_drone::fly(&task, &common::plan(plan), &enforce(3)).unwrap();
        assert_eq!(out.end.as_ref().unwrap().tree_status, "SUCCESS", "{stem}");
        let there = landed(&out);
        assert!(!at_start(there.position, there.yaw_deg, &task.start));
        let back = return_plan(
            &flown_path(&out),
            there.position,
            there.yaw_deg,
            &task.start,
            0.3,
        )
        .expect("a way back");
        let home = srdrone_drone::fly(&from(&task, there), &back, &enforce(3)).unwrap();
        let end = home.end.as_ref().unwrap();
        assert_eq!(end.tree_status, "SUCCESS", "{stem}: {back}\n{end:?}");
        assert!(!end.crashed);
        assert!(
            home.events.iter().all(|e| !matches!(
                e.kind,
                srdrone_msg::EventKind::Collision { .. }
                    | srdrone_msg::EventKind::NoFlyZoneEnter { .. }
            )),
            "{stem}: {:?}",
            home.events
        );
        let last = home.telemetry.last().unwrap();
        assert!(
            at_start(last.position, last.yaw_deg, &task.start),
            "{stem}: ended at {:?} facing {}",
            last.position,
            last.yaw_deg
        );
        // The straight line home, for contrast: refused or hits something.
        let straight = return_plan(&[], there.position, there.yaw_deg, &task.start, 0.3).unwrap();
        let direct = srdrone_drone::fly(&from(&task, there), &straight, &enforce(3)).unwrap();
        let d = direct.end.as_ref().unwrap();
        let last = direct.telemetry.last().unwrap();
        assert!(
            d.tree_status != "SUCCESS"
                || d.crashed
                || !at_start(last.position, last.yaw_deg, &task.start),
            "{stem}: the straight way back should not have worked: {straight}"
        );
    }
}
