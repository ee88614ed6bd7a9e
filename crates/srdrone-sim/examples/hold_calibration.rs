//! Horizontal hold error about the takeoff point (truth) under the default (indoor) and outdoor parameters:
//! `cargo run --release -p srdrone-sim --example hold_calibration`.

use srdrone_msg::{Room, Scene, Start, Vec3, Vehicle, VehicleCommand};
use srdrone_sim::{SimParams, SimVehicle};

fn main() {
    for (name, params, big) in [
        ("indoor (lio, gusts 0.15 m/s)", SimParams::default(), false),
        (
            "outdoor (gps, wind 2 m/s + 1 m/s gusts)",
            SimParams::outdoor(),
            true,
        ),
    ] {
        let mut sum2 = 0.0;
        let mut n = 0.0;
        let mut max: f64 = 0.0;
        for seed in 0..10 {
            let scene = if big {
                Scene {
                    room: Room {
                        min: Vec3::new(-100.0, -100.0, 0.0),
                        max: Vec3::new(100.0, 100.0, 50.0),
                    },
                    objects: vec![],
                }
            } else {
                Scene::default()
            };
            let mut v = SimVehicle::new(scene, Start::default(), params.clone(), seed).unwrap();
            v.send_command(VehicleCommand::Arm);
            v.send_command(VehicleCommand::Takeoff {
                altitude_m: if big { 10.0 } else { 1.5 },
            });
            for _ in 0..500 {
                v.spin(20_000).unwrap();
            }
            let mut pts = Vec::new();
            for _ in 0..3000 {
                v.spin(20_000).unwrap();
                pts.push(v.truth().unwrap().position);
            }
            for p in &pts {
                let e = p.dist_xy(Vec3::ZERO);
                sum2 += e * e;
                n += 1.0;
                max = max.max(e);
            }
        }
        println!(
            "{name}: horizontal hold error RMS {:.3} m, max {:.3} m (10 seeds × 60 s)",
            (sum2 / n).sqrt(),
            max
        );
    }
}
