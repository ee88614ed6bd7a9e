//! 60 s of simulated flight with both cameras on a scene with several
//! objects. Target: ≤ 60 ms per flight (≥ 1000× real time).

use criterion::{criterion_group, criterion_main, Criterion};
use srdrone_msg::{
    FlightMode, Scene, SceneObject, Shape, Start, TrajectorySetpoint, Vec3, Vehicle, VehicleCommand,
};
use srdrone_sim::{SimParams, SimVehicle};

fn scene() -> Scene {
    let o = |id: &str, shape| SceneObject {
        id: id.into(),
        shape,
    };
    Scene {
        room: Default::default(),
        objects: vec![
            o(
                "balloon-1",
                Shape::Balloon {
                    center: Vec3::new(-2.0, 3.0, 1.0),
                    radius: 0.2,
                },
            ),
            o(
                "frame-1",
                Shape::Frame {
                    center: Vec3::new(4.0, 0.0, 1.2),
                    yaw_deg: 180.0,
                    opening: 1.0,
                    bar: 0.05,
                },
            ),
            o(
                "mark-1",
                Shape::LandingMark {
                    center: Vec3::new(3.5, 2.5, 0.0),
                    size: 0.4,
                },
            ),
            o(
                "cyl-1",
                Shape::Cylinder {
                    center: Vec3::new(1.0, 1.0, 0.0),
                    radius: 0.25,
                    height: 0.6,
                },
            ),
            o(
                "box-1",
                Shape::Box {
                    center: Vec3::new(1.0, -2.5, 1.5),
                    size: Vec3::new(0.6, 1.0, 3.0),
                    yaw_deg: 0.0,
                },
            ),
            o(
                "nfz-1",
                Shape::NoFlyZone {
                    polygon: vec![[-3.0, -1.0], [-2.0, -1.0], [-2.0, -3.0], [-3.0, -3.0]],
                    z_min: None,
                    z_max: None,
                },
            ),
        ],
    }
}

/// Flies 60 s: takeoff, a loop of waypoints with yaw changes, and returns
/// the number of events (so the work is not optimised away).
fn flight() -> usize {
    let mut v = SimVehicle::new(scene(), Start::default(), SimParams::default(), 11).unwrap();
    v.send_command(VehicleCommand::Arm);
    v.send_command(VehicleCommand::Takeoff { altitude_m: 1.2 });
    let waypoints = [
        Vec3::new(2.5, 0.0, 1.2),
        Vec3::new(2.5, 2.5, 1.2),
        Vec3::new(-2.0, 2.0, 1.2),
        Vec3::new(-1.0, -0.5, 1.2),
        Vec3::new(0.0, 0.0, 1.2),
    ];
    let mut events = 0;
    for i in 0..3000u32 {
        if i == 150 {
            v.set_setpoint(TrajectorySetpoint {
                position: Some(waypoints[0]),
                yaw: Some(0.0),
                ..Default::default()
            });
            v.send_command(VehicleCommand::SetMode {
                mode: FlightMode::Offboard,
            });
        }
        if i > 150 && i % 500 == 0 {
            let k = (i / 500) as usize % waypoints.len();
            v.set_setpoint(TrajectorySetpoint {
                position: Some(waypoints[k]),
                yaw: Some(k as f64),
                ..Default::default()
            });
        }
        v.spin(20_000).expect("no crash in the bench flight");
        events += v.drain_events().len();
        events += v
            .latest_detections(srdrone_msg::CameraId::Forward)
            .map_or(0, |d| d.objects.len());
    }
    events
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim");
    g.sample_size(20)
        .measurement_time(std::time::Duration::from_secs(3));
    g.bench_function("flight_60s_full_sensing", |b| {
        b.iter(|| std::hint::black_box(flight()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
