//! Synthetic flight logs for benchmarks and tests (no simulator needed):
//! a long patrol over a briefed scene with sightings, zone events and
//! frame crossings.

use srdrone_msg::{
    ActionRecord, ActionStatus, Briefing, CameraId, EventKind, FlightEnd, FlightEvent,
    FlightHeader, FlightLog, FlightMode, LandedState, NamedPoint, Observation, Pose, Room, Scene,
    SceneObject, Shape, Start, TelemetrySample, Vec3, FLIGHT_LOG_SCHEMA_VERSION,
};

/// A flight of `duration_s` seconds at 50 Hz with `actions` action
/// records: take off, then alternating moves on a 4 × 4 m square patrol
/// with a detector every fifth action, a no-fly-zone entry/exit pair and
/// a frame crossing every tenth action, then land. Deterministic.
pub fn patrol(duration_s: f64, actions: usize) -> FlightLog {
    let nfz = SceneObject {
        id: "nfz-1".into(),
        shape: Shape::NoFlyZone {
            polygon: vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]],
            z_min: None,
            z_max: None,
        },
    };
    let boxed = SceneObject {
        id: "box-1".into(),
        shape: Shape::Box {
            center: Vec3::new(-2.0, -2.0, 1.5),
            size: Vec3::new(0.6, 1.0, 3.0),
            yaw_deg: 0.0,
        },
    };
    let frame = SceneObject {
        id: "frame-1".into(),
        shape: Shape::Frame {
            center: Vec3::new(4.0, 2.0, 1.2),
            yaw_deg: 90.0,
            opening: 1.0,
            bar: 0.08,
        },
    };
    let briefing = Briefing {
        text: "Patrol.".into(),
        objects: vec![nfz.clone(), boxed.clone()],
        points: vec![NamedPoint {
            name: "target".into(),
            position: Vec3::new(4.0, 1.0, 0.0),
        }],
    };
    let mut log = FlightLog::new(FlightHeader {
        schema_version: FLIGHT_LOG_SCHEMA_VERSION,
        task_id: Some("SYN".into()),
        instruction: Some("Patrol the square.".into()),
        seed: 0,
        plan_xml: String::new(),
        profile: "indoor-px4".into(),
        vehicle: "synthetic".into(),
        envelope: "monitor".into(),
        start: Start::default(),
        briefing,
        world: Scene {
            room: Room::default(),
            objects: vec![nfz, boxed, frame],
        },
        telemetry_period_us: 20_000,
    });
    let n = (duration_s * 50.0).round().max(2.0) as u64;
    let actions = actions.max(2) as u64;
    let corners = [
        Vec3::new(0.0, -1.0, 1.2),
        Vec3::new(4.0, -1.0, 1.2),
        Vec3::new(4.0, 3.5, 1.2),
        Vec3::new(0.0, 3.5, 1.2),
    ];
    let per = n / actions;
    let pos_at = |k: u64| -> Vec3 {
        let a = k / per.max(1);
        let f = (k % per.max(1)) as f64 / per.max(1) as f64;
        if a == 0 {
            return Vec3::new(0.0, 0.0, 1.2 * f);
        }
        if a >= actions - 1 {
            let c = corners[((actions - 2) % 4) as usize];
            return Vec3::new(c.x, c.y, 1.2 * (1.0 - f));
        }
        let from = corners[((a - 1) % 4) as usize];
        let to = corners[(a % 4) as usize];
        from + (to - from).scale(f)
    };
    for k in 0..n {
        let p = pos_at(k);
        let q = pos_at(k + 1);
        let v = (q - p).scale(50.0);
        let yaw = if v.norm_xy() > 1e-3 {
            v.y.atan2(v.x).to_degrees()
        } else {
            0.0
        };
        log.telemetry.push(TelemetrySample {
            t_us: k * 20_000,
            position: p,
            velocity: v,
            yaw_deg: yaw,
            roll_deg: 0.0,
            pitch_deg: 0.0,
            armed: true,
            mode: FlightMode::Offboard,
            landed: if p.z > 0.05 {
                LandedState::InAir
            } else {
                LandedState::OnGround
            },
            truth: Some(p),
        });
    }
    for a in 0..actions {
        let k0 = a * per;
        let k1 = if a == actions - 1 {
            n - 1
        } else {
            (a + 1) * per - 1
        };
        let s0 = log.telemetry[k0 as usize];
        let s1 = log.telemetry[k1 as usize];
        let (node, path) = match a {
            0 => ("TakeOff", "MainTree/Sequence[0]/TakeOff[0]".to_string()),
            x if x == actions - 1 => ("Land", format!("MainTree/Sequence[0]/Land[{x}]")),
            x if x % 5 == 0 => (
                "ForwardDetectFrame",
                format!("MainTree/Sequence[0]/ForwardDetectFrame[{x}]"),
            ),
            x => (
                "FlyToCoordinates",
                format!("MainTree/Sequence[0]/FlyToCoordinates[{x}]"),
            ),
        };
        let mut observations = Vec::new();
        if node == "ForwardDetectFrame" {
            observations.push(Observation {
                camera: CameraId::Forward,
                class_name: "frame".into(),
                position: Vec3::new(4.0 + 0.01 * (a % 7) as f64, 2.0, 1.2),
                score: 0.9,
            });
        }
        log.actions.push(ActionRecord {
            t_start_us: s0.t_us,
            t_end_us: s1.t_us,
            uid: a as u32 + 1,
            path,
            node_id: node.into(),
            ports: Default::default(),
            status: ActionStatus::Success,
            pose: Pose {
                position: s1.position,
                yaw_deg: s1.yaw_deg,
            },
            start_pose: Pose {
                position: s0.position,
                yaw_deg: s0.yaw_deg,
            },
            failure: None,
            observations,
        });
        if a % 10 == 3 {
            let mid = log.telemetry[((k0 + k1) / 2) as usize];
            log.events.push(FlightEvent {
                t_us: mid.t_us,
                kind: EventKind::NoFlyZoneEnter {
                    zone: "nfz-1".into(),
                    position: mid.position,
                },
            });
            log.events.push(FlightEvent {
                t_us: mid.t_us + 20_000,
                kind: EventKind::NoFlyZoneExit {
                    zone: "nfz-1".into(),
                    position: mid.position,
                },
            });
        }
        if a % 10 == 7 {
            let mid = log.telemetry[((k0 + k1) / 2) as usize];
            log.events.push(FlightEvent {
                t_us: mid.t_us,
                kind: EventKind::FrameCrossing {
                    frame: "frame-1".into(),
                    inside_opening: true,
                    point: mid.position,
                },
            });
            log.events.push(FlightEvent {
                t_us: mid.t_us + 20_000,
                kind: EventKind::Detection {
                    camera: CameraId::Down,
                    class_name: "landing_mark".into(),
                    position: Vec3::new(2.0, -1.0, 0.0),
                    truth_object: None,
                },
            });
        }
    }
    log.events.sort_by_key(|e| e.t_us);
    log.end = Some(FlightEnd {
        t_us: log.telemetry.last().map_or(0, |s| s.t_us),
        tree_status: "SUCCESS".into(),
        reason: "tree finished".into(),
        crashed: false,
    });
    log
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{cmsr, Trace};

    #[test]
    fn every_critical_event_is_in_t_sem() {
        let log = patrol(600.0, 60);
        let sem = cmsr::narrate(&Trace::from_log(&log), &log);
        let missing = crate::critical::missing_events(&log, &sem);
        assert!(missing.is_empty(), "{missing:?}");
        let r = crate::tokens::token_report(&log, &Trace::from_log(&log), &sem);
        assert!(r.t_sem_percent_of_raw() < 2.0, "{r:?}");
    }
}
