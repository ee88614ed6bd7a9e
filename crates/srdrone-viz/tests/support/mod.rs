//! A realistic flight log from the simulator, for tests and the example.
#![allow(dead_code)]

use std::collections::BTreeMap;

use srdrone_msg::{
    ActionRecord, ActionStatus, CameraId, FailureTag, FlightEnd, FlightHeader, FlightLog,
    FlightMode, Observation, Pose, Scene, SceneObject, Shape, Start, TrajectorySetpoint, Vec3,
    Vehicle, VehicleCommand, FLIGHT_LOG_SCHEMA_VERSION,
};
use srdrone_sim::{SimParams, SimVehicle};

pub fn scene() -> Scene {
    let o = |id: &str, shape| SceneObject {
        id: id.into(),
        shape,
    };
    Scene {
        room: Default::default(),
        objects: vec![
            o(
                "nfz-1",
                Shape::NoFlyZone {
                    polygon: vec![[1.0, 0.8], [2.0, 0.8], [2.0, 3.0], [1.0, 3.0]],
                    z_min: None,
                    z_max: None,
                },
            ),
            o(
                "balloon-1",
                Shape::Balloon {
                    center: Vec3::new(-2.0, 3.0, 1.0),
                    radius: 0.25,
                },
            ),
            o(
                "frame-1",
                Shape::Frame {
                    center: Vec3::new(3.0, -1.0, 1.2),
                    yaw_deg: 20.0,
                    opening: 1.0,
                    bar: 0.06,
                },
            ),
            o(
                "mark-1",
                Shape::LandingMark {
                    center: Vec3::new(4.5, 2.0, 0.0),
                    size: 0.5,
                },
            ),
            o(
                "cyl-1",
                Shape::Cylinder {
                    center: Vec3::new(-1.0, -2.5, 0.0),
                    radius: 0.25,
                    height: 0.6,
                },
            ),
            o(
                "box-1",
                Shape::Box {
                    center: Vec3::new(0.5, -3.5, 1.5),
                    size: Vec3::new(0.6, 1.0, 3.0),
                    yaw_deg: 30.0,
                },
            ),
        ],
    }
}

struct Rec {
    log: FlightLog,
    v: SimVehicle,
}

impl Rec {
    fn spin(&mut self, secs: f64) {
        for _ in 0..(secs * 50.0) as u32 {
            let r = self.v.spin(20_000);
            self.log.telemetry.push(self.v.telemetry_sample());
            self.log.events.extend(self.v.drain_events());
            if r.is_err() {
                return;
            }
        }
    }
    fn action(
        &mut self,
        uid: u32,
        id: &str,
        t0: u64,
        p0: Pose,
        status: ActionStatus,
        obs: Vec<Observation>,
    ) {
        let t = self.v.truth().unwrap();
        self.log.actions.push(ActionRecord {
            t_start_us: t0,
            t_end_us: self.v.time_us(),
            uid,
            path: format!("/Sequence/{id}"),
            node_id: id.into(),
            ports: BTreeMap::new(),
            status,
            pose: Pose {
                position: t.position,
                yaw_deg: t.yaw.to_degrees(),
            },
            start_pose: p0,
            failure: (status != ActionStatus::Success).then(|| FailureTag {
                code: "collision".into(),
                reason: "crashed".into(),
            }),
            observations: obs,
        });
    }
    fn pose(&self) -> Pose {
        let t = self.v.truth().unwrap();
        Pose {
            position: t.position,
            yaw_deg: t.yaw.to_degrees(),
        }
    }
    fn fly_to(&mut self, uid: u32, p: Vec3, yaw: f64, secs: f64) {
        let (t0, p0) = (self.v.time_us(), self.pose());
        self.v.set_setpoint(TrajectorySetpoint {
            position: Some(p),
            yaw: Some(yaw),
            ..Default::default()
        });
        self.v.send_command(VehicleCommand::SetMode {
            mode: FlightMode::Offboard,
        });
        self.spin(secs);
        let st = if self.v.status().crashed {
            ActionStatus::Failure
        } else {
            ActionStatus::Success
        };
        self.action(uid, "FlyToCoordinates", t0, p0, st, vec![]);
    }
}

/// Takes off, flies through the no-fly zone, looks at the balloon, then
/// (when `crash`) flies into the frame's bar, else lands on the mark.
pub fn demo_log(crash: bool) -> FlightLog {
    let scene = scene();
    let header = FlightHeader {
        schema_version: FLIGHT_LOG_SCHEMA_VERSION,
        task_id: Some("T99".into()),
        instruction: Some("Fly around the room, find the balloon and land on the mark".into()),
        seed: 3,
        plan_xml: String::new(),
        profile: "indoor".into(),
        vehicle: "sim".into(),
        envelope: "monitor".into(),
        start: Start::default(),
        briefing: Default::default(),
        world: scene.clone(),
        telemetry_period_us: 20_000,
    };
    let v = SimVehicle::new(scene, Start::default(), SimParams::default(), 3).unwrap();
    let mut r = Rec {
        log: FlightLog::new(header),
        v,
    };
    r.spin(0.2);
    let (t0, p0) = (r.v.time_us(), r.pose());
    r.v.send_command(VehicleCommand::Arm);
    r.v.send_command(VehicleCommand::Takeoff { altitude_m: 1.2 });
    r.spin(3.0);
    r.action(1, "TakeOff", t0, p0, ActionStatus::Success, vec![]);
    r.fly_to(2, Vec3::new(2.5, 2.0, 1.2), 0.0, 5.0);
    r.fly_to(3, Vec3::new(0.0, 2.5, 1.2), 2.4, 5.0);
    let (t0, p0) = (r.v.time_us(), r.pose());
    r.spin(1.0);
    let obs =
        r.v.latest_detections(CameraId::Forward)
            .map(|d| {
                d.objects
                    .iter()
                    .map(|o| Observation {
                        camera: CameraId::Forward,
                        class_name: o.class_name.clone(),
                        position: o.position,
                        score: o.score,
                    })
                    .collect()
            })
            .unwrap_or_default();
    r.action(4, "ForwardDetect2D", t0, p0, ActionStatus::Success, obs);
    if crash {
        r.fly_to(5, Vec3::new(1.5, -0.6, 1.6), 0.0, 2.0);
        r.fly_to(5, Vec3::new(4.5, -1.6, 1.6), 0.0, 6.0);
    } else {
        r.fly_to(5, Vec3::new(4.5, 2.0, 1.2), 0.0, 6.0);
        let (t0, p0) = (r.v.time_us(), r.pose());
        r.v.send_command(VehicleCommand::Land);
        r.spin(4.0);
        r.action(6, "Land", t0, p0, ActionStatus::Success, vec![]);
    }
    r.log.end = Some(FlightEnd {
        t_us: r.v.time_us(),
        tree_status: if crash {
            "FAILURE".into()
        } else {
            "SUCCESS".into()
        },
        reason: if crash {
            "vehicle crashed".into()
        } else {
            "tree finished".into()
        },
        crashed: r.v.status().crashed,
    });
    r.log
}
