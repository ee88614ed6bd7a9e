//! Camera field of view, range, occlusion, blur, false positives and noise.

mod common;
use common::*;
use srdrone_msg::{CameraId, EventKind, Shape, TrajectorySetpoint, Vec3, Vehicle};
use srdrone_sim::{SimParams, SimVehicle};

fn hover_and_look(
    objects: Vec<srdrone_msg::SceneObject>,
    params: SimParams,
    at: Vec3,
    yaw_deg: f64,
) -> SimVehicle {
    let mut v = sim(scene(objects), params, 9);
    takeoff(&mut v, at.z);
    goto(&mut v, at, Some(yaw_deg.to_radians()));
    let mut ev = Vec::new();
    fly(&mut v, 6.0, &mut ev);
    v.drain_events();
    v
}

/// Fraction of `n` frames in which `camera` sees class `class`.
fn seen(v: &mut SimVehicle, camera: CameraId, class: &str, n: usize) -> f64 {
    let mut k = 0;
    for _ in 0..n {
        v.spin(DT_US).unwrap();
        let d = v.latest_detections(camera).unwrap();
        if d.objects.iter().any(|o| o.class_name == class) {
            k += 1;
        }
    }
    k as f64 / n as f64
}

fn balloon(at: Vec3) -> srdrone_msg::SceneObject {
    obj(
        "balloon-1",
        Shape::Balloon {
            center: at,
            radius: 0.2,
        },
    )
}

#[test]
fn forward_camera_fov_and_range() {
    let b = balloon(Vec3::new(3.0, 0.0, 1.0));
    // Facing it: seen nearly every frame, with a position near the truth.
    let mut v = hover_and_look(
        vec![b.clone()],
        SimParams::default(),
        Vec3::new(0.0, 0.0, 1.0),
        0.0,
    );
    assert!(seen(&mut v, CameraId::Forward, "balloon", 100) > 0.8);
    let d = v.latest_detections(CameraId::Forward).unwrap();
    let det = d
        .objects
        .iter()
        .find(|o| o.class_name == "balloon")
        .expect("seen in the last frame");
    assert!(
        det.position.dist(Vec3::new(3.0, 0.0, 1.0)) < 0.4,
        "{}",
        det.position
    );
    assert!(
        det.position.dist(truth(&v)) > 2.0,
        "never the drone's own pose"
    );
    assert!((det.range_m - 2.8).abs() < 0.4);
    assert!(det.bbox_px[0] < 320.0 && det.bbox_px[2] > 320.0);
    // Facing away: never seen.
    let mut v = hover_and_look(
        vec![b.clone()],
        SimParams::default(),
        Vec3::new(0.0, 0.0, 1.0),
        180.0,
    );
    assert_eq!(seen(&mut v, CameraId::Forward, "balloon", 50), 0.0);
    // 50° to the side: outside the 87° horizontal FOV.
    let mut v = hover_and_look(
        vec![b.clone()],
        SimParams::ideal(),
        Vec3::new(0.0, 0.0, 1.0),
        50.0,
    );
    assert_eq!(seen(&mut v, CameraId::Forward, "balloon", 50), 0.0);
    // 30° to the side: inside.
    let mut v = hover_and_look(vec![b], SimParams::ideal(), Vec3::new(0.0, 0.0, 1.0), 30.0);
    assert!(seen(&mut v, CameraId::Forward, "balloon", 50) > 0.8);
    // Beyond the 6 m range.
    let mut v = hover_and_look(
        vec![balloon(Vec3::new(5.0, 0.0, 1.0))],
        SimParams::ideal(),
        Vec3::new(-2.0, 0.0, 1.0),
        0.0,
    );
    assert_eq!(seen(&mut v, CameraId::Forward, "balloon", 50), 0.0);
}

#[test]
fn detection_probability_falls_with_apparent_size() {
    let near = {
        let mut v = hover_and_look(
            vec![obj(
                "b",
                Shape::Balloon {
                    center: Vec3::new(2.0, 0.0, 1.0),
                    radius: 0.05,
                },
            )],
            SimParams::ideal(),
            Vec3::new(0.0, 0.0, 1.0),
            0.0,
        );
        seen(&mut v, CameraId::Forward, "balloon", 200)
    };
    let far = {
        let mut v = hover_and_look(
            vec![obj(
                "b",
                Shape::Balloon {
                    center: Vec3::new(4.5, 0.0, 1.0),
                    radius: 0.05,
                },
            )],
            SimParams::ideal(),
            Vec3::new(0.0, 0.0, 1.0),
            0.0,
        );
        seen(&mut v, CameraId::Forward, "balloon", 200)
    };
    assert!(near > far + 0.2, "near {near} far {far}");
}

#[test]
fn occlusion_by_an_obstacle() {
    let objects = vec![
        balloon(Vec3::new(3.0, 0.0, 1.0)),
        obj(
            "box-1",
            Shape::Box {
                center: Vec3::new(1.5, 0.0, 1.0),
                size: Vec3::new(0.2, 0.8, 2.0),
                yaw_deg: 0.0,
            },
        ),
    ];
    let mut v = hover_and_look(objects, SimParams::ideal(), Vec3::new(0.0, 0.0, 1.0), 0.0);
    assert_eq!(seen(&mut v, CameraId::Forward, "balloon", 50), 0.0);
    // The box itself is visible.
    assert!(seen(&mut v, CameraId::Forward, "box", 50) > 0.5);
}

#[test]
fn down_camera_sees_the_mark_below() {
    let mark = obj(
        "mark-1",
        Shape::LandingMark {
            center: Vec3::new(1.0, 1.0, 0.0),
            size: 0.4,
        },
    );
    let mut v = hover_and_look(
        vec![mark.clone()],
        SimParams::default(),
        Vec3::new(1.0, 1.0, 1.5),
        0.0,
    );
    assert!(seen(&mut v, CameraId::Down, "landing_mark", 100) > 0.8);
    let d = v.latest_detections(CameraId::Down).unwrap();
    if let Some(det) = d.objects.iter().find(|o| o.class_name == "landing_mark") {
        assert!(
            det.position.dist(Vec3::new(1.0, 1.0, 0.0)) < 0.2,
            "{}",
            det.position
        );
    }
    // Off to the side by 3 m at 1.5 m height: outside the down FOV.
    let mut v = hover_and_look(
        vec![mark],
        SimParams::ideal(),
        Vec3::new(-2.0, 1.0, 1.5),
        0.0,
    );
    assert_eq!(seen(&mut v, CameraId::Down, "landing_mark", 50), 0.0);
}

#[test]
fn motion_blur_during_a_fast_turn() {
    let mut v = hover_and_look(
        vec![balloon(Vec3::new(3.0, 0.0, 1.0))],
        SimParams::ideal(),
        Vec3::new(0.0, 0.0, 1.0),
        0.0,
    );
    v.set_setpoint(TrajectorySetpoint {
        position: Some(Vec3::new(0.0, 0.0, 1.0)),
        yaw_rate: Some(90f64.to_radians()),
        ..Default::default()
    });
    let mut blurred = 0;
    let mut with_objects = 0;
    for _ in 0..100 {
        v.spin(DT_US).unwrap();
        let d = v.latest_detections(CameraId::Forward).unwrap();
        if d.blurred {
            blurred += 1;
            assert!(d.objects.is_empty());
        }
        if v.attitude().yaw_rate.to_degrees().abs() > 35.0 && !d.objects.is_empty() {
            with_objects += 1;
        }
    }
    assert!(blurred > 80, "{blurred}");
    assert_eq!(with_objects, 0);
}

#[test]
fn false_positives_and_event_rate_limit() {
    let mut params = SimParams::ideal();
    params.forward_camera.false_positives_per_frame = 0.5;
    let mut v = hover_and_look(
        vec![balloon(Vec3::new(3.0, 0.0, 1.0))],
        params,
        Vec3::new(0.0, 0.0, 1.0),
        0.0,
    );
    let mut fp = 0;
    let mut ev = Vec::new();
    for _ in 0..250 {
        v.spin(DT_US).unwrap();
        ev.extend(v.drain_events());
        fp += v
            .latest_detections(CameraId::Forward)
            .unwrap()
            .objects
            .iter()
            .filter(|o| o.score < 0.6 && o.position.dist(Vec3::new(3.0, 0.0, 1.0)) > 0.5)
            .count();
    }
    assert!(fp > 60, "{fp}");
    // 5 s of detections: about one event per second per (object, camera).
    let truth_events = ev.iter().filter(|e| matches!(&e.kind, EventKind::Detection { truth_object: Some(o), camera: CameraId::Forward, .. } if o == "balloon-1")).count();
    assert!((4..=6).contains(&truth_events), "{truth_events}");
    assert!(ev.iter().any(|e| matches!(
        &e.kind,
        EventKind::Detection {
            truth_object: None,
            ..
        }
    )));
}

#[test]
fn disabled_camera_has_no_frames() {
    let mut params = SimParams::ideal();
    params.down_camera.enabled = false;
    let mut v = sim(scene(vec![]), params, 1);
    v.spin(DT_US).unwrap();
    assert!(v.latest_detections(CameraId::Down).is_none());
    assert!(v.latest_detections(CameraId::Forward).is_some());
}

#[test]
fn position_noise_grows_with_range() {
    let spread = |x: f64| {
        let target = Vec3::new(x, 0.0, 1.0);
        let mut v = hover_and_look(
            vec![balloon(target)],
            SimParams::default(),
            Vec3::new(-1.0, 0.0, 1.0),
            0.0,
        );
        let mut sum2 = 0.0;
        let mut n = 0.0;
        for _ in 0..200 {
            v.spin(DT_US).unwrap();
            for o in v.latest_detections(CameraId::Forward).unwrap().objects {
                if o.class_name == "balloon" && o.position.dist(target) < 1.0 {
                    sum2 += o.position.dist(target).powi(2);
                    n += 1.0;
                }
            }
        }
        assert!(n > 50.0, "too few detections at {x}: {n}");
        (sum2 / n).sqrt()
    };
    let near = spread(1.2);
    let far = spread(4.5);
    assert!(far > 2.0 * near, "near {near} far {far}");
}

#[test]
fn motion_blur_at_high_speed() {
    let mut v = hover_and_look(
        vec![balloon(Vec3::new(5.5, 0.0, 1.0))],
        SimParams::ideal(),
        Vec3::new(-4.0, 0.0, 1.0),
        0.0,
    );
    v.set_setpoint(TrajectorySetpoint {
        velocity: Some(Vec3::new(2.0, 0.0, 0.0)),
        yaw: Some(0.0),
        ..Default::default()
    });
    let mut fast_frames = 0;
    for _ in 0..150 {
        v.spin(DT_US).unwrap();
        if v.truth().unwrap().velocity.norm() > 1.6 {
            fast_frames += 1;
            let d = v.latest_detections(CameraId::Forward).unwrap();
            assert!(d.blurred && d.objects.is_empty());
        }
    }
    assert!(fast_frames > 50, "{fast_frames}");
}
