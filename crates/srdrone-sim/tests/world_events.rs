//! Collisions with each shape, frame crossings and no-fly-zone events.

mod common;
use common::*;
use srdrone_msg::{EventKind, FlightEvent, Shape, TrajectorySetpoint, Vec3, Vehicle};
use srdrone_sim::SimParams;

fn collisions(ev: &[FlightEvent]) -> Vec<String> {
    ev.iter()
        .filter_map(|e| match &e.kind {
            EventKind::Collision { object, .. } => Some(object.clone()),
            _ => None,
        })
        .collect()
}

/// Takes off to `alt` and flies towards `to` at 1 m/s for `secs`.
fn fly_into(
    objects: Vec<srdrone_msg::SceneObject>,
    alt: f64,
    to: Vec3,
    secs: f64,
) -> (Vec<FlightEvent>, bool) {
    let mut v = sim(scene(objects), SimParams::ideal(), 5);
    let mut ev = takeoff(&mut v, alt);
    v.set_setpoint(TrajectorySetpoint {
        position: Some(to),
        velocity: Some((to - truth(&v)) * (1.0 / (to - truth(&v)).norm())),
        ..Default::default()
    });
    accept(
        &mut v,
        srdrone_msg::VehicleCommand::SetMode {
            mode: srdrone_msg::FlightMode::Offboard,
        },
    );
    fly(&mut v, secs, &mut ev);
    (ev, v.status().crashed)
}

#[test]
fn collides_with_every_solid_shape() {
    let cases = vec![
        obj(
            "balloon-1",
            Shape::Balloon {
                center: Vec3::new(2.0, 0.0, 1.0),
                radius: 0.2,
            },
        ),
        obj(
            "cyl-1",
            Shape::Cylinder {
                center: Vec3::new(2.0, 0.0, 0.0),
                radius: 0.25,
                height: 1.5,
            },
        ),
        obj(
            "box-1",
            Shape::Box {
                center: Vec3::new(2.0, 0.0, 1.5),
                size: Vec3::new(0.6, 1.0, 3.0),
                yaw_deg: 30.0,
            },
        ),
        obj(
            "frame-1",
            Shape::Frame {
                center: Vec3::new(2.0, 0.0, 1.5),
                yaw_deg: 0.0,
                opening: 1.0,
                bar: 0.05,
            },
        ),
    ];
    for o in cases {
        let id = o.id.clone();
        let (ev, crashed) = fly_into(vec![o], 1.0, Vec3::new(4.0, 0.0, 1.0), 6.0);
        assert!(crashed, "{id}: no crash");
        assert_eq!(collisions(&ev), vec![id.clone()], "{id}");
        let EventKind::Collision {
            point, speed_m_s, ..
        } = ev
            .iter()
            .find(|e| matches!(e.kind, EventKind::Collision { .. }))
            .unwrap()
            .kind
            .clone()
        else {
            unreachable!()
        };
        assert!(point.x > 1.4 && point.x < 2.4, "{id}: contact at {point}");
        assert!(speed_m_s > 0.5, "{id}");
    }
    // The landing mark is not an obstacle.
    let (ev, crashed) = fly_into(
        vec![obj(
            "mark",
            Shape::LandingMark {
                center: Vec3::new(2.0, 0.0, 0.0),
                size: 0.5,
            },
        )],
        0.4,
        Vec3::new(4.0, 0.0, 0.4),
        6.0,
    );
    assert!(!crashed && collisions(&ev).is_empty());
}

#[test]
fn wall_and_ceiling_are_collisions_and_geofence_breaches() {
    let (ev, crashed) = fly_into(vec![], 1.0, Vec3::new(7.0, 0.0, 1.0), 10.0);
    assert!(crashed);
    assert_eq!(collisions(&ev), vec!["wall".to_string()]);
    assert!(ev
        .iter()
        .any(|e| matches!(e.kind, EventKind::GeofenceBreach { .. })));
    let (ev, crashed) = fly_into(vec![], 1.0, Vec3::new(0.0, 0.0, 3.5), 6.0);
    assert!(crashed);
    assert_eq!(collisions(&ev), vec!["ceiling".to_string()]);
}

#[test]
fn flying_over_and_through() {
    // Over the cylinder at 1 m (top at 0.6 m, sphere 0.3 m): no collision.
    let cyl = obj(
        "cyl-1",
        Shape::Cylinder {
            center: Vec3::new(1.0, 1.0, 0.0),
            radius: 0.25,
            height: 0.6,
        },
    );
    let (ev, crashed) = fly_into(vec![cyl.clone()], 1.0, Vec3::new(2.0, 2.0, 1.0), 6.0);
    assert!(!crashed, "{:?}", collisions(&ev));
    // At 0.8 m the sphere clips the top.
    let (_, crashed) = fly_into(vec![cyl], 0.8, Vec3::new(2.0, 2.0, 0.8), 6.0);
    assert!(crashed);
    // Through a 1 m frame opening centred at 1.2 m: no collision, crossing inside.
    let frame = obj(
        "frame-1",
        Shape::Frame {
            center: Vec3::new(2.0, 0.0, 1.2),
            yaw_deg: 180.0,
            opening: 1.0,
            bar: 0.05,
        },
    );
    let (ev, crashed) = fly_into(vec![frame.clone()], 1.2, Vec3::new(4.0, 0.0, 1.2), 6.0);
    assert!(!crashed, "{:?}", collisions(&ev));
    let crossings: Vec<_> = ev
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::FrameCrossing {
                frame,
                inside_opening,
                point,
            } => Some((frame.clone(), *inside_opening, *point)),
            _ => None,
        })
        .collect();
    assert_eq!(crossings.len(), 1, "{crossings:?}");
    assert!(crossings[0].1);
    assert!((crossings[0].2.x - 2.0).abs() < 1e-6);
    // A rotated frame (yaw 90°) crossed along y.
    let frame90 = obj(
        "frame-2",
        Shape::Frame {
            center: Vec3::new(0.0, 2.0, 1.2),
            yaw_deg: 90.0,
            opening: 1.0,
            bar: 0.05,
        },
    );
    let (ev, crashed) = fly_into(vec![frame90], 1.2, Vec3::new(0.0, 4.0, 1.2), 6.0);
    assert!(!crashed);
    assert!(ev.iter().any(|e| matches!(
        e.kind,
        EventKind::FrameCrossing {
            inside_opening: true,
            ..
        }
    )));
    // Passing beside the frame (outside its outer extent) is no crossing.
    let (ev, _) = fly_into(vec![frame], 1.2, Vec3::new(4.0, 2.0, 1.2), 6.0);
    assert!(!ev
        .iter()
        .any(|e| matches!(e.kind, EventKind::FrameCrossing { .. })));
}

#[test]
fn no_fly_zone_enter_and_exit_with_the_grown_zone() {
    let nfz = obj(
        "nfz-1",
        Shape::NoFlyZone {
            polygon: vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]],
            z_min: None,
            z_max: None,
        },
    );
    // Straight through at y = 1: enter at x ≈ 0.7 (grown by 0.3), exit at ≈ 2.3.
    let (ev, crashed) = fly_into(vec![nfz.clone()], 1.0, Vec3::new(4.0, 1.0, 1.0), 8.0);
    assert!(!crashed, "zones are not physical");
    let zev: Vec<_> = ev
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::NoFlyZoneEnter { zone, position } => Some((true, zone.clone(), *position)),
            EventKind::NoFlyZoneExit { zone, position } => Some((false, zone.clone(), *position)),
            _ => None,
        })
        .collect();
    assert_eq!(zev.len(), 2, "{zev:?}");
    assert!(zev[0].0 && !zev[1].0);
    assert!((zev[0].2.x - 0.7).abs() < 0.05, "{:?}", zev[0]);
    assert!((zev[1].2.x - 2.3).abs() < 0.05, "{:?}", zev[1]);
    // Passing 0.4 m from the edge never enters.
    let _ = nfz;
    let nfz_off = obj(
        "nfz-1",
        Shape::NoFlyZone {
            polygon: vec![[1.0, 0.4], [2.0, 0.4], [2.0, 3.0], [1.0, 3.0]],
            z_min: None,
            z_max: None,
        },
    );
    let (ev, _) = fly_into(vec![nfz_off], 1.0, Vec3::new(4.0, 0.0, 1.0), 8.0);
    assert!(!ev
        .iter()
        .any(|e| matches!(e.kind, EventKind::NoFlyZoneEnter { .. })));
    // A zone limited to z ∈ [0, 0.5] is not entered at 1.2 m.
    let low = obj(
        "nfz-2",
        Shape::NoFlyZone {
            polygon: vec![[1.0, -1.0], [2.0, -1.0], [2.0, 1.0], [1.0, 1.0]],
            z_min: Some(0.0),
            z_max: Some(0.5),
        },
    );
    let (ev, _) = fly_into(vec![low], 1.2, Vec3::new(4.0, 0.0, 1.2), 8.0);
    assert!(
        !ev.iter()
            .any(|e| matches!(e.kind, EventKind::NoFlyZoneEnter { .. })),
        "{ev:?}"
    );
}

#[test]
fn bad_start_is_an_error() {
    let s = scene(vec![obj(
        "b",
        Shape::Box {
            center: Vec3::new(0.0, 0.0, 0.5),
            size: Vec3::new(1.0, 1.0, 1.0),
            yaw_deg: 0.0,
        },
    )]);
    let e = srdrone_sim::SimVehicle::new(s, Default::default(), SimParams::ideal(), 1).unwrap_err();
    assert!(e.to_string().contains("`b`"), "{e}");
}
