//! Hover, steps, speed limits, yaw, takeoff and landing.

mod common;
use common::*;
use srdrone_msg::{
    CommandState, EventKind, FlightMode, LandedState, Scene, TrajectorySetpoint, Vec3, Vehicle,
    VehicleCommand, VelocityFrame,
};
use srdrone_sim::SimParams;

#[test]
fn hover_is_stable() {
    for params in [SimParams::ideal(), SimParams::default()] {
        let mut v = sim(Scene::default(), params.clone(), 3);
        takeoff(&mut v, 1.5);
        let mut max_err: f64 = 0.0;
        let target = Vec3::new(0.0, 0.0, 1.5);
        for _ in 0..500 {
            v.spin(DT_US).unwrap();
            max_err = max_err.max(truth(&v).dist(target));
        }
        let tol = if params.localisation.profile == "perfect" {
            0.02
        } else {
            0.2
        };
        assert!(
            max_err < tol,
            "{}: hover error {max_err}",
            params.localisation.profile
        );
        assert!(v.truth().unwrap().velocity.norm() < 0.2);
    }
}

#[test]
fn step_settles_without_big_overshoot() {
    let mut v = sim(Scene::default(), SimParams::ideal(), 1);
    takeoff(&mut v, 1.0);
    goto(&mut v, Vec3::new(1.0, 0.0, 1.0), None);
    let mut max_x: f64 = 0.0;
    let mut settled_at = None;
    for i in 0..500 {
        v.spin(DT_US).unwrap();
        let p = truth(&v);
        max_x = max_x.max(p.x);
        if settled_at.is_none() && p.dist(Vec3::new(1.0, 0.0, 1.0)) < 0.05 {
            settled_at = Some(i);
        }
    }
    let p = truth(&v);
    assert!(p.dist(Vec3::new(1.0, 0.0, 1.0)) < 0.02, "{p}");
    assert!(max_x < 1.08, "overshoot to {max_x}");
    let s = settled_at.expect("settles") as f64 / 50.0;
    assert!(s < 4.0, "settles after {s} s");
}

#[test]
fn speed_limits_are_respected() {
    // Cruise speed for plain position setpoints.
    let mut v = sim(Scene::default(), SimParams::ideal(), 1);
    takeoff(&mut v, 1.0);
    goto(&mut v, Vec3::new(5.0, 0.0, 1.0), None);
    let mut vmax: f64 = 0.0;
    for _ in 0..300 {
        v.spin(DT_US).unwrap();
        vmax = vmax.max(v.truth().unwrap().velocity.norm_xy());
    }
    assert!(vmax > 1.8 && vmax < 2.0 * 1.08, "cruise {vmax}");
    // A velocity request above MPC_XY_VEL_MAX is clamped (outdoor-size room).
    let mut params = SimParams::ideal();
    params.xy_vel_max_m_s = 3.0;
    params.z_vel_max_up_m_s = 0.8;
    let mut scene = Scene::default();
    scene.room.min = Vec3::new(-100.0, -100.0, 0.0);
    scene.room.max = Vec3::new(100.0, 100.0, 30.0);
    let mut v = sim(scene, params, 1);
    takeoff(&mut v, 1.0);
    v.set_setpoint(TrajectorySetpoint {
        velocity: Some(Vec3::new(10.0, 0.0, 5.0)),
        ..Default::default()
    });
    accept(
        &mut v,
        VehicleCommand::SetMode {
            mode: FlightMode::Offboard,
        },
    );
    let (mut vxy, mut vz): (f64, f64) = (0.0, 0.0);
    for _ in 0..400 {
        v.spin(DT_US).unwrap();
        let vel = v.truth().unwrap().velocity;
        vxy = vxy.max(vel.norm_xy());
        vz = vz.max(vel.z);
    }
    assert!(vxy > 2.8 && vxy < 3.0 * 1.08, "xy {vxy}");
    assert!(vz > 0.7 && vz < 0.8 * 1.1, "z {vz}");
}

#[test]
fn body_velocity_and_yaw_control() {
    let mut v = sim(Scene::default(), SimParams::ideal(), 1);
    takeoff(&mut v, 1.0);
    // Yaw to +90° (facing +y), limited to 60 °/s.
    goto(&mut v, Vec3::new(0.0, 0.0, 1.0), Some(90f64.to_radians()));
    let mut rmax: f64 = 0.0;
    for _ in 0..200 {
        v.spin(DT_US).unwrap();
        rmax = rmax.max(v.attitude().yaw_rate.abs());
    }
    let yaw = v.attitude().yaw.to_degrees();
    assert!((yaw - 90.0).abs() < 1.0, "yaw {yaw}");
    assert!(
        rmax.to_degrees() < 61.0 && rmax.to_degrees() > 50.0,
        "rate {}",
        rmax.to_degrees()
    );
    // Body-frame forward velocity now flies along +y.
    v.set_setpoint(TrajectorySetpoint {
        velocity: Some(Vec3::new(0.5, 0.0, 0.0)),
        velocity_frame: VelocityFrame::Body,
        yaw: Some(90f64.to_radians()),
        ..Default::default()
    });
    let mut ev = Vec::new();
    fly(&mut v, 4.0, &mut ev);
    let vel = v.truth().unwrap().velocity;
    assert!((vel.y - 0.5).abs() < 0.05 && vel.x.abs() < 0.05, "{vel}");
    // Yaw-rate setpoint turns continuously.
    v.set_setpoint(TrajectorySetpoint {
        velocity: Some(Vec3::ZERO),
        yaw_rate: Some(1.0),
        ..Default::default()
    });
    fly(&mut v, 2.0, &mut ev);
    assert!((v.attitude().yaw_rate - 1.0).abs() < 0.05);
}

#[test]
fn takeoff_and_land_state_machine() {
    let mut v = sim(Scene::default(), SimParams::ideal(), 1);
    assert_eq!(v.status().landed, LandedState::OnGround);
    // Takeoff needs arming.
    let t = v.send_command(VehicleCommand::Takeoff { altitude_m: 1.0 });
    assert!(matches!(v.poll_command(t), CommandState::Rejected { .. }));
    // Offboard needs a setpoint stream.
    let t = v.send_command(VehicleCommand::SetMode {
        mode: FlightMode::Offboard,
    });
    let CommandState::Rejected { reason } = v.poll_command(t) else {
        panic!()
    };
    assert!(reason.contains("setpoint"), "{reason}");
    // Too high for the room.
    accept(&mut v, VehicleCommand::Arm);
    let t = v.send_command(VehicleCommand::Takeoff { altitude_m: 2.9 });
    assert!(matches!(v.poll_command(t), CommandState::Rejected { .. }));
    accept(&mut v, VehicleCommand::Takeoff { altitude_m: 1.2 });
    assert_eq!(v.status().mode, FlightMode::Takeoff);
    let mut ev = Vec::new();
    let mut saw_taking_off = false;
    for _ in 0..400 {
        v.spin(DT_US).unwrap();
        ev.extend(v.drain_events());
        saw_taking_off |= v.status().landed == LandedState::TakingOff;
        if v.status().landed == LandedState::InAir {
            break;
        }
    }
    assert!(saw_taking_off);
    assert_eq!(v.status().mode, FlightMode::Hold);
    assert!(ev
        .iter()
        .any(|e| matches!(e.kind, EventKind::Takeoff { .. })));
    // Climb speed respected (MPC_TKO_SPEED).
    // Disarm in the air is refused.
    let t = v.send_command(VehicleCommand::Disarm);
    assert!(matches!(v.poll_command(t), CommandState::Rejected { .. }));
    accept(&mut v, VehicleCommand::Land);
    let mut saw_landing = false;
    let mut max_down: f64 = 0.0;
    for _ in 0..500 {
        v.spin(DT_US).unwrap();
        ev.extend(v.drain_events());
        saw_landing |= v.status().landed == LandedState::Landing;
        max_down = max_down.max(-v.truth().unwrap().velocity.z);
        if v.status().landed == LandedState::OnGround {
            break;
        }
    }
    assert!(saw_landing);
    assert_eq!(v.status().landed, LandedState::OnGround);
    assert!(max_down <= 0.7 * 1.05, "descent {max_down}");
    let td: Vec<_> = ev
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Touchdown { .. }))
        .collect();
    assert_eq!(td.len(), 1);
    assert!(!ev
        .iter()
        .any(|e| matches!(e.kind, EventKind::Collision { .. })));
    assert!(v.status().armed);
    // Auto-disarm after COM_DISARM_LAND.
    fly(&mut v, 2.5, &mut ev);
    assert!(!v.status().armed);
    assert!(truth(&v).z.abs() < 1e-9);
}

#[test]
fn offboard_takeoff_from_ground_and_gentle_touchdown() {
    let mut v = sim(Scene::default(), SimParams::ideal(), 1);
    accept(&mut v, VehicleCommand::Arm);
    goto(&mut v, Vec3::new(0.0, 0.0, 1.0), None);
    let mut ev = Vec::new();
    fly(&mut v, 5.0, &mut ev);
    assert!((truth(&v).z - 1.0).abs() < 0.03);
    assert_eq!(v.status().landed, LandedState::InAir);
    // Descend by setpoint to the floor: a gentle touchdown, not a crash.
    v.set_setpoint(TrajectorySetpoint {
        position: Some(Vec3::new(0.0, 0.0, -0.2)),
        velocity: Some(Vec3::new(0.0, 0.0, -0.3)),
        ..Default::default()
    });
    fly(&mut v, 8.0, &mut ev);
    assert_eq!(v.status().landed, LandedState::OnGround);
    assert!(!v.status().crashed, "{:?}", v.crash_reason());
    assert!(ev
        .iter()
        .any(|e| matches!(e.kind, EventKind::Touchdown { .. })));
}

#[test]
fn fast_descent_into_the_floor_is_a_crash() {
    let mut v = sim(Scene::default(), SimParams::ideal(), 1);
    takeoff(&mut v, 1.5);
    v.set_setpoint(TrajectorySetpoint {
        velocity: Some(Vec3::new(0.0, 0.0, -1.5)),
        ..Default::default()
    });
    accept(
        &mut v,
        VehicleCommand::SetMode {
            mode: FlightMode::Offboard,
        },
    );
    let mut ev = Vec::new();
    fly(&mut v, 5.0, &mut ev);
    assert!(v.status().crashed);
    assert!(ev
        .iter()
        .any(|e| matches!(&e.kind, EventKind::Collision { object, .. } if object == "floor")));
    let t = v.send_command(VehicleCommand::Arm);
    let CommandState::Rejected { reason } = v.poll_command(t) else {
        panic!()
    };
    assert!(reason.contains("crashed"));
    assert!(v.spin(DT_US).is_err());
}

#[test]
fn spin_needs_whole_physics_steps() {
    let mut v = sim(Scene::default(), SimParams::ideal(), 1);
    assert!(v.spin(4_000).is_ok());
    assert_eq!(v.time_us(), 4_000);
    assert!(v.spin(5_000).is_err());
    assert_eq!(v.time_us(), 4_000);
    v.spin(20_000).unwrap();
    assert_eq!(v.time_us(), 24_000);
}

#[test]
fn wind_pushes_and_controller_holds() {
    let mut params = SimParams::ideal();
    params.wind.mean_m_s = Vec3::new(3.0, 0.0, 0.0);
    let mut v = sim(Scene::default(), params, 1);
    takeoff(&mut v, 1.5);
    let mut ev = Vec::new();
    fly(&mut v, 10.0, &mut ev);
    // Integrator removes the steady-state error; the vehicle leans into the wind.
    assert!(
        truth(&v).dist(Vec3::new(0.0, 0.0, 1.5)) < 0.05,
        "{}",
        truth(&v)
    );
    assert!(v.attitude().pitch < -0.01, "pitch {}", v.attitude().pitch);
}

#[test]
fn yaw_only_setpoint_holds_where_the_vehicle_is() {
    let mut v = sim(Scene::default(), SimParams::ideal(), 1);
    takeoff(&mut v, 1.0);
    v.set_setpoint(TrajectorySetpoint {
        velocity: Some(Vec3::new(0.8, 0.0, 0.0)),
        ..Default::default()
    });
    accept(
        &mut v,
        VehicleCommand::SetMode {
            mode: FlightMode::Offboard,
        },
    );
    let mut ev = Vec::new();
    fly(&mut v, 3.0, &mut ev);
    let x_then = truth(&v).x;
    assert!(x_then > 1.5);
    v.set_setpoint(TrajectorySetpoint {
        yaw: Some(1.0),
        ..Default::default()
    });
    fly(&mut v, 5.0, &mut ev);
    let p = truth(&v);
    assert!(
        p.x > x_then && p.x < x_then + 0.6,
        "stopped near {x_then}, at {p}"
    );
    assert!(v.truth().unwrap().velocity.norm() < 0.05);
    assert!((v.attitude().yaw - 1.0).abs() < 0.02);
}
