//! Synthetic flight logs for the oracle and CMSR tests.

use srdrone_msg::{
    ActionRecord, ActionStatus, Briefing, Category, EventKind, FlightEnd, FlightEvent,
    FlightHeader, FlightLog, FlightMode, LandedState, Pose, Room, Scene, SceneObject, Start,
    SuccessCriterion, Task, TelemetrySample, Vec3, FLIGHT_LOG_SCHEMA_VERSION,
};

/// A task with these criteria and world objects (briefing empty).
pub fn task(success: Vec<SuccessCriterion>) -> Task {
    Task {
        id: "TX".into(),
        title: "test".into(),
        category: Category::PathPlanning,
        instruction: "test".into(),
        profile: "indoor-px4".into(),
        reading: String::new(),
        start: Start::default(),
        room: Room::default(),
        briefing: Briefing::default(),
        hidden: vec![],
        success,
    }
}

/// An empty log over `world`.
pub fn log(world: Vec<SceneObject>) -> FlightLog {
    FlightLog::new(FlightHeader {
        schema_version: FLIGHT_LOG_SCHEMA_VERSION,
        task_id: Some("TX".into()),
        instruction: Some("test".into()),
        seed: 1,
        plan_xml: String::new(),
        profile: "indoor-px4".into(),
        vehicle: "synthetic".into(),
        envelope: "monitor".into(),
        start: Start::default(),
        briefing: Briefing::default(),
        world: Scene {
            room: Room::default(),
            objects: world,
        },
        telemetry_period_us: 20_000,
    })
}

/// Appends telemetry flying straight through `waypoints` (x, y, z) at
/// `speed` m/s from the log's last sample (or the first waypoint), sampled
/// at 50 Hz, yaw along the motion. Airborne while z > 0.05.
pub fn fly(log: &mut FlightLog, waypoints: &[[f64; 3]], speed: f64) {
    let mut t = log.telemetry.last().map(|s| s.t_us + 20_000).unwrap_or(0);
    let mut cur = log
        .telemetry
        .last()
        .map(|s| s.truth.unwrap_or(s.position))
        .unwrap_or(Vec3::new(waypoints[0][0], waypoints[0][1], waypoints[0][2]));
    let mut yaw = log.telemetry.last().map(|s| s.yaw_deg).unwrap_or(0.0);
    for w in waypoints {
        let target = Vec3::new(w[0], w[1], w[2]);
        let d = target - cur;
        let n = ((d.norm() / speed) / 0.02).ceil().max(1.0) as usize;
        if d.norm_xy() > 1e-6 {
            yaw = d.y.atan2(d.x).to_degrees();
        }
        for i in 1..=n {
            let p = cur + d.scale(i as f64 / n as f64);
            push(log, t, p, yaw, d.scale(1.0 / (n as f64 * 0.02)));
            t += 20_000;
        }
        cur = target;
    }
}

/// Appends one sample.
pub fn push(log: &mut FlightLog, t_us: u64, p: Vec3, yaw: f64, v: Vec3) {
    log.telemetry.push(TelemetrySample {
        t_us,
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

/// Appends an action record spanning `[t0, t1]` with poses taken from the
/// telemetry.
pub fn action(
    log: &mut FlightLog,
    t0: u64,
    t1: u64,
    path: &str,
    node: &str,
    status: ActionStatus,
) -> usize {
    let pose_at = |log: &FlightLog, t: u64| {
        let i = log
            .telemetry
            .partition_point(|s| s.t_us < t)
            .min(log.telemetry.len().saturating_sub(1));
        let s = &log.telemetry[i];
        Pose {
            position: s.position,
            yaw_deg: s.yaw_deg,
        }
    };
    let rec = ActionRecord {
        t_start_us: t0,
        t_end_us: t1,
        uid: log.actions.len() as u32 + 1,
        path: path.into(),
        node_id: node.into(),
        ports: Default::default(),
        status,
        pose: pose_at(log, t1),
        start_pose: pose_at(log, t0),
        failure: None,
        observations: vec![],
    };
    log.actions.push(rec);
    log.actions.len() - 1
}

/// Appends an event.
pub fn event(log: &mut FlightLog, t_us: u64, kind: EventKind) {
    log.events.push(FlightEvent { t_us, kind });
}

/// Ends the log cleanly.
pub fn end(log: &mut FlightLog) {
    let t = log.telemetry.last().map(|s| s.t_us).unwrap_or(0);
    log.end = Some(FlightEnd {
        t_us: t,
        tree_status: "SUCCESS".into(),
        reason: "tree finished".into(),
        crashed: false,
    });
}
