//! Same seed → bit-identical telemetry; different seeds differ.

mod common;
use common::*;
use srdrone_msg::{Shape, TrajectorySetpoint, Vec3, Vehicle};
use srdrone_sim::SimParams;

fn run(seed: u64) -> (String, String) {
    let objects = vec![
        obj(
            "balloon-1",
            Shape::Balloon {
                center: Vec3::new(3.0, 1.0, 1.0),
                radius: 0.2,
            },
        ),
        obj(
            "mark-1",
            Shape::LandingMark {
                center: Vec3::new(2.0, 0.0, 0.0),
                size: 0.4,
            },
        ),
        obj(
            "nfz-1",
            Shape::NoFlyZone {
                polygon: vec![[1.0, 0.5], [2.0, 0.5], [2.0, 3.0], [1.0, 3.0]],
                z_min: None,
                z_max: None,
            },
        ),
    ];
    let mut params = SimParams::default();
    params.wind.gust_sigma_m_s = Vec3::new(0.8, 0.8, 0.2);
    let mut v = sim(scene(objects), params, seed);
    let mut ev = takeoff(&mut v, 1.2);
    goto(&mut v, Vec3::new(3.0, -1.0, 1.2), Some(0.3));
    let mut tel = String::new();
    for i in 0..400 {
        if i == 200 {
            v.set_setpoint(TrajectorySetpoint {
                velocity: Some(Vec3::new(-0.5, 0.2, 0.0)),
                yaw_rate: Some(0.5),
                ..Default::default()
            });
        }
        v.spin(DT_US).unwrap();
        ev.extend(v.drain_events());
        tel.push_str(&serde_json::to_string(&v.telemetry_sample()).unwrap());
        tel.push_str(
            &serde_json::to_string(&v.latest_detections(srdrone_msg::CameraId::Forward)).unwrap(),
        );
        tel.push('\n');
    }
    (tel, serde_json::to_string(&ev).unwrap())
}

#[test]
fn same_seed_is_bit_identical_and_seeds_differ() {
    let a = run(42);
    let b = run(42);
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
    let c = run(43);
    assert_ne!(a.0, c.0);
}
