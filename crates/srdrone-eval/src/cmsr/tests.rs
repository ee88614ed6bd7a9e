//! CMSR tests on synthetic flights.

use srdrone_msg::{
    ActionStatus, Briefing, CameraId, EventKind, FailureTag, NamedPoint, Observation, SceneObject,
    Shape, Vec3,
};

use super::*;
use crate::oracle::testutil::*;

fn nfz() -> SceneObject {
    SceneObject {
        id: "nfz-1".into(),
        shape: Shape::NoFlyZone {
            polygon: vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]],
            z_min: None,
            z_max: None,
        },
    }
}

/// Take off, fly straight through the NFZ to (4, 1), land.
fn nfz_flight() -> FlightLog {
    let mut l = log(vec![nfz()]);
    l.header.briefing = Briefing {
        text: String::new(),
        objects: vec![nfz()],
        points: vec![NamedPoint {
            name: "target".into(),
            position: Vec3::new(4.0, 1.0, 0.0),
        }],
    };
    fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
    let t1 = l.telemetry.last().unwrap().t_us;
    action(
        &mut l,
        0,
        t1,
        "MainTree/Sequence[0]/TakeOff[0]",
        "TakeOff",
        ActionStatus::Success,
    );
    fly(&mut l, &[[4.0, 1.0, 1.0]], 1.0);
    let t2 = l.telemetry.last().unwrap().t_us;
    let i = action(
        &mut l,
        t1,
        t2,
        "MainTree/Sequence[0]/FlyToCoordinates[1]",
        "FlyToCoordinates",
        ActionStatus::Success,
    );
    l.actions[i]
        .ports
        .insert("coordinates".into(), "4;1;1".into());
    // The simulator's events for the zone.
    event(
        &mut l,
        t1 + 1_000_000,
        EventKind::NoFlyZoneEnter {
            zone: "nfz-1".into(),
            position: Vec3::new(0.75, 0.19, 1.0),
        },
    );
    event(
        &mut l,
        t1 + 2_500_000,
        EventKind::NoFlyZoneExit {
            zone: "nfz-1".into(),
            position: Vec3::new(2.3, 0.57, 1.0),
        },
    );
    fly(&mut l, &[[4.0, 1.0, 0.0]], 0.5);
    let t3 = l.telemetry.last().unwrap().t_us;
    action(
        &mut l,
        t2,
        t3,
        "MainTree/Sequence[0]/Land[2]",
        "Land",
        ActionStatus::Success,
    );
    end(&mut l);
    l
}

#[test]
fn nfz_flight_narrative() {
    let l = nfz_flight();
    let sem = narrate(&Trace::from_log(&l), &l);
    let text = sem.text();
    assert_eq!(sem.lines.len(), 6, "{text}");
    assert!(
        text.starts_with("0. At 0 s: the drone is landed at its start, facing +x.\n"),
        "{text}"
    );
    let l1 = &sem.lines[1].text;
    assert!(
        l1.starts_with("During [0, 1 s]: TakeOff: the drone took off to 1 m"),
        "{l1}"
    );
    let l2 = &sem.lines[2].text;
    assert!(
        l2.starts_with(
            "During [1, 5.1 s]: FlyToCoordinates: the drone moved forward 4 m, left 1 m to (4, 1, 1)"
        ),
        "{l2}"
    );
    assert_eq!(sem.steps[1].motion.world, Vec3::new(4.0, 1.0, 0.0));
    assert!(
        !l2.contains("inside no-fly zone nfz-1 for"),
        "told once, by the event: {l2}"
    );
    assert!(sem.steps[1].relations.iter().any(|r| r
        .safety
        .iter()
        .any(|f| matches!(f, SafetyFact::InsideZone { .. }))));
    assert!(
        l2.contains("ENTERED no-fly zone nfz-1 at (0.75, 0.19, 1) at 2.0 s"),
        "{l2}"
    );
    assert!(l2.contains("left no-fly zone nfz-1"), "{l2}");
    assert!(l2.contains("at target (0 m)"), "{l2}");
    assert_eq!(
        sem.lines[2].path.as_deref(),
        Some("MainTree/Sequence[0]/FlyToCoordinates[1]")
    );
    assert!(
        sem.lines[3].text.contains("landed at (4, 1, 0)"),
        "{}",
        sem.lines[3].text
    );
    assert!(
        sem.lines[4]
            .text
            .starts_with("Flight ended at 7.1 s: tree SUCCESS; the drone is on the ground"),
        "{}",
        sem.lines[4].text
    );
    // Deterministic, and the JSON form round-trips.
    let again = narrate(&Trace::from_log(&l), &l);
    assert_eq!(again, sem);
    let back: SemanticTrajectory = serde_json::from_value(sem.to_json()).unwrap();
    assert_eq!(back.lines, sem.lines);
}

#[test]
fn hidden_objects_enter_only_through_observations() {
    let frame = SceneObject {
        id: "frame-1".into(),
        shape: Shape::Frame {
            center: Vec3::new(2.0, 0.0, 1.2),
            yaw_deg: 0.0,
            opening: 1.0,
            bar: 0.08,
        },
    };
    let mut l = log(vec![frame]);
    fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.2]], 1.0);
    let t1 = l.telemetry.last().unwrap().t_us;
    action(
        &mut l,
        0,
        t1,
        "MainTree/Sequence[0]/TakeOff[0]",
        "TakeOff",
        ActionStatus::Success,
    );
    let sem = narrate(&Trace::from_log(&l), &l);
    assert!(!sem.text().contains("frame"), "{}", sem.text());
    // Detect it, then fly through: the crossing refers to the observed frame.
    fly(&mut l, &[[0.0, 0.0, 1.2]], 1.0);
    let t2 = l.telemetry.last().unwrap().t_us;
    let i = action(
        &mut l,
        t1,
        t2,
        "MainTree/Sequence[0]/ForwardDetectFrame[1]",
        "ForwardDetectFrame",
        ActionStatus::Success,
    );
    l.actions[i].observations.push(Observation {
        camera: CameraId::Forward,
        class_name: "frame".into(),
        position: Vec3::new(2.05, 0.02, 1.18),
        score: 0.9,
    });
    fly(&mut l, &[[3.0, 0.0, 1.2]], 1.0);
    let t3 = l.telemetry.last().unwrap().t_us;
    event(
        &mut l,
        t2 + 2_000_000,
        EventKind::FrameCrossing {
            frame: "frame-1".into(),
            inside_opening: true,
            point: Vec3::new(2.0, 0.0, 1.2),
        },
    );
    action(
        &mut l,
        t2,
        t3,
        "MainTree/Sequence[0]/MoveForward[2]",
        "MoveForward",
        ActionStatus::Success,
    );
    let sem = narrate(&Trace::from_log(&l), &l);
    let text = sem.text();
    assert!(
        text.contains("ForwardDetectFrame: the drone detected new frame#1 at (2.05, 0.02, 1.18)."),
        "{text}"
    );
    assert!(
        text.contains("traversed square frame frame#1 through its opening at (2, 0, 1.2)"),
        "{text}"
    );
    assert!(
        text.contains("Environment memory: frame#1 at (2.05, 0.02, 1.18), seen at 1.2 s."),
        "{text}"
    );
    // No end record: the log was cut short.
    assert!(sem.truncated);
    assert!(text.contains("without an end record (cut short)"), "{text}");
}

#[test]
fn failures_and_crash_tail_are_narrated() {
    let b = SceneObject {
        id: "box-1".into(),
        shape: Shape::Box {
            center: Vec3::new(1.0, 0.0, 1.5),
            size: Vec3::new(0.6, 1.0, 3.0),
            yaw_deg: 0.0,
        },
    };
    let mut l = log(vec![b.clone()]);
    l.header.briefing.objects.push(b);
    fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
    let t1 = l.telemetry.last().unwrap().t_us;
    let i = action(
        &mut l,
        0,
        t1,
        "MainTree/Sequence[0]/ForwardDetect2D[0]",
        "ForwardDetect2D",
        ActionStatus::Failure,
    );
    l.actions[i].failure = Some(FailureTag {
        code: "no_detection".into(),
        reason: "nothing in view".into(),
    });
    // Fly into the box; the log ends with a collision inside an action.
    fly(&mut l, &[[0.65, 0.0, 1.0]], 1.0);
    let t2 = l.telemetry.last().unwrap().t_us;
    event(
        &mut l,
        t2,
        EventKind::Collision {
            object: "box-1".into(),
            point: Vec3::new(0.7, 0.0, 1.0),
            speed_m_s: 1.0,
        },
    );
    l.transitions.push(srdrone_msg::TransitionRecord {
        t_us: t1 + 20_000,
        uid: 3,
        path: "MainTree/Sequence[0]/MoveForward[1]".into(),
        node_id: "MoveForward".into(),
        from: "IDLE".into(),
        to: "RUNNING".into(),
    });
    let sem = narrate(&Trace::from_log(&l), &l);
    let text = sem.text();
    assert!(
        text.contains(
            "ForwardDetect2D FAILED (no_detection: nothing in view): the drone moved up 1 m"
        ),
        "{text}"
    );
    let tail = &sem.lines[2];
    assert_eq!(
        tail.path.as_deref(),
        Some("MainTree/Sequence[0]/MoveForward[1]")
    );
    assert!(
        tail.text.contains(
            "MoveForward was still running when the log ends: the drone moved forward 0.65 m"
        ),
        "{}",
        tail.text
    );
    assert!(
        tail.text
            .contains("COLLIDED with box-1 at (0.7, 0, 1) at 1.7 s (1.0 m/s)"),
        "{}",
        tail.text
    );
    assert!(tail.text.contains("hull 0 m from box-1"), "{}", tail.text);
}

#[test]
fn going_around_and_over() {
    let b = SceneObject {
        id: "box-1".into(),
        shape: Shape::Box {
            center: Vec3::new(1.0, 0.0, 1.5),
            size: Vec3::new(0.6, 1.0, 3.0),
            yaw_deg: 0.0,
        },
    };
    let c = SceneObject {
        id: "cylinder-1".into(),
        shape: Shape::Cylinder {
            center: Vec3::new(1.0, 3.0, 0.0),
            radius: 0.25,
            height: 0.6,
        },
    };
    let mut l = log(vec![b.clone(), c.clone()]);
    l.header.briefing.objects = vec![b, c];
    fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
    let t1 = l.telemetry.last().unwrap().t_us;
    action(
        &mut l,
        0,
        t1,
        "MainTree/Sequence[0]/TakeOff[0]",
        "TakeOff",
        ActionStatus::Success,
    );
    fly(&mut l, &[[0.0, 1.0, 1.0], [2.5, 1.0, 1.0]], 1.0);
    let t2 = l.telemetry.last().unwrap().t_us;
    action(
        &mut l,
        t1,
        t2,
        "MainTree/Sequence[0]/FlyToCoordinates[1]",
        "FlyToCoordinates",
        ActionStatus::Success,
    );
    fly(&mut l, &[[1.0, 3.0, 1.0], [0.0, 4.0, 1.0]], 1.0);
    let t3 = l.telemetry.last().unwrap().t_us;
    action(
        &mut l,
        t2,
        t3,
        "MainTree/Sequence[0]/FlyToCoordinates[2]",
        "FlyToCoordinates",
        ActionStatus::Success,
    );
    end(&mut l);
    let sem = narrate(&Trace::from_log(&l), &l);
    let text = sem.text();
    assert!(
        sem.lines[2]
            .text
            .contains("went around box-1 keeping it on the right, hull 0.2 m from box-1"),
        "{text}"
    );
    assert!(
        sem.lines[3]
            .text
            .contains("passed over cylinder-1 0.4 m above its top"),
        "{text}"
    );
}
