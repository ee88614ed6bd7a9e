//! Shared helpers of the integration tests.
#![allow(dead_code)]

use srdrone_msg::{
    CommandState, FlightEvent, LandedState, Scene, SceneObject, Shape, Start, TrajectorySetpoint,
    Vec3, Vehicle, VehicleCommand,
};
use srdrone_sim::{SimParams, SimVehicle};

/// 50 Hz control period, µs.
pub const DT_US: u64 = 20_000;

pub fn obj(id: &str, shape: Shape) -> SceneObject {
    SceneObject {
        id: id.into(),
        shape,
    }
}

pub fn scene(objects: Vec<SceneObject>) -> Scene {
    Scene {
        room: Default::default(),
        objects,
    }
}

pub fn sim(scene: Scene, params: SimParams, seed: u64) -> SimVehicle {
    SimVehicle::new(scene, Start::default(), params, seed).unwrap()
}

pub fn accept(v: &mut SimVehicle, c: VehicleCommand) {
    let t = v.send_command(c);
    assert_eq!(v.poll_command(t), CommandState::Accepted, "{c:?}");
}

/// Spins `seconds` of control cycles, collecting events; stops at a crash.
pub fn fly(v: &mut SimVehicle, seconds: f64, events: &mut Vec<FlightEvent>) {
    let n = (seconds * 50.0).round() as u64;
    for _ in 0..n {
        let r = v.spin(DT_US);
        events.extend(v.drain_events());
        if r.is_err() {
            return;
        }
    }
}

/// Arms, takes off to `alt` and waits until the vehicle holds.
pub fn takeoff(v: &mut SimVehicle, alt: f64) -> Vec<FlightEvent> {
    accept(v, VehicleCommand::Arm);
    accept(v, VehicleCommand::Takeoff { altitude_m: alt });
    let mut ev = Vec::new();
    for _ in 0..1000 {
        v.spin(DT_US).unwrap();
        ev.extend(v.drain_events());
        if v.status().landed == LandedState::InAir {
            break;
        }
    }
    assert_eq!(v.status().landed, LandedState::InAir);
    fly(v, 2.0, &mut ev);
    ev
}

/// Switches to offboard with a position setpoint.
pub fn goto(v: &mut SimVehicle, p: Vec3, yaw: Option<f64>) {
    v.set_setpoint(TrajectorySetpoint {
        position: Some(p),
        yaw,
        ..Default::default()
    });
    accept(
        v,
        VehicleCommand::SetMode {
            mode: srdrone_msg::FlightMode::Offboard,
        },
    );
}

pub fn truth(v: &SimVehicle) -> Vec3 {
    v.truth().unwrap().position
}
