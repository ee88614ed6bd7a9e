//! Instantiating a task's world for a seed: briefing objects plus hidden
//! objects with their randomised placements.

use rand::Rng;
use srdrone_msg::{Scene, SceneObject, Shape, Task, Vec3};

use crate::error::SimError;
use crate::rng::{stream, Subsystem};
use crate::world::{point_in_polygon, polygon_edge_distance, World};

/// Samples drawn per hidden object before giving up.
pub const PLACEMENT_TRIES: u32 = 2000;

/// The task's world for `seed`: the room, every briefing object, and every
/// hidden object with its `Placement` ranges sampled (uniformly, by
/// rejection sampling that honours `min_dist_from_start`, `avoid` with
/// `clearance_m`, the room, and [`START_CLEARANCE_M`] between any solid and
/// the start). Deterministic in `seed`; objects keep the
/// order briefing-then-hidden. An object id present both in the briefing
/// and in the hidden list is taken from the hidden list (the briefing may
/// show a nominal placement).
pub fn instantiate(task: &Task, seed: u64) -> Result<Scene, SimError> {
    let mut rng = stream(seed, Subsystem::Placement);
    let mut objects: Vec<SceneObject> = task
        .briefing
        .objects
        .iter()
        .filter(|b| !task.hidden.iter().any(|h| h.object.id == b.id))
        .cloned()
        .collect();
    let start = task.start.position;
    for h in &task.hidden {
        let obj = &h.object;
        let Some(pl) = &h.placement else {
            objects.push(obj.clone());
            continue;
        };
        for id in &pl.avoid {
            if !objects.iter().any(|o| &o.id == id) {
                return Err(SimError::UnknownAvoid {
                    object: obj.id.clone(),
                    avoid: id.clone(),
                });
            }
        }
        let check_range = |name: &str, r: Option<[f64; 2]>| -> Result<(), SimError> {
            if let Some([a, b]) = r {
                if !(a.is_finite() && b.is_finite() && a <= b) {
                    return Err(SimError::BadObject {
                        object: obj.id.clone(),
                        reason: format!(
                            "placement range {name} = [{a}, {b}] is not a finite interval"
                        ),
                    });
                }
            }
            Ok(())
        };
        check_range("x", pl.x)?;
        check_range("y", pl.y)?;
        check_range("z", pl.z)?;
        check_range("yaw_deg", pl.yaw_deg)?;
        let nominal = anchor(&obj.shape);
        let clearance = pl.clearance_m.unwrap_or(0.0);
        let mut last_reason = String::from("no sample drawn");
        let mut placed = None;
        for _ in 0..PLACEMENT_TRIES {
            let mut draw = |r: Option<[f64; 2]>, nom: f64| match r {
                Some([a, b]) if b > a => rng.random_range(a..b),
                Some([a, _]) => a,
                None => nom,
            };
            let c = Vec3::new(
                draw(pl.x, nominal.x),
                draw(pl.y, nominal.y),
                draw(pl.z, nominal.z),
            );
            let yaw = pl.yaw_deg.map(|r| draw(Some(r), 0.0));
            let shape = moved(&obj.shape, c, yaw);
            if let Some(m) = pl.min_dist_from_start {
                let d = c.dist_xy(start);
                if d < m {
                    last_reason = format!("centre {d:.2} m from the start < {m} m");
                    continue;
                }
            }
            if let Some(why) = blocks_start(&shape, start) {
                last_reason = why;
                continue;
            }
            if let Some(why) = outside_room(&shape, task) {
                last_reason = why;
                continue;
            }
            let mut blocked = None;
            for id in &pl.avoid {
                let other = objects.iter().find(|o| &o.id == id).expect("checked above");
                if too_close(&other.shape, c, clearance) {
                    blocked = Some(format!("centre within {clearance} m of `{id}`"));
                    break;
                }
            }
            if let Some(why) = blocked {
                last_reason = why;
                continue;
            }
            placed = Some(SceneObject {
                id: obj.id.clone(),
                shape,
            });
            break;
        }
        match placed {
            Some(o) => objects.push(o),
            None => {
                return Err(SimError::Placement {
                    object: obj.id.clone(),
                    tries: PLACEMENT_TRIES,
                    reason: last_reason,
                })
            }
        }
    }
    let scene = Scene {
        room: task.room,
        objects,
    };
    // Validate the geometry now so that errors name the object.
    World::new(&scene)?;
    Ok(scene)
}

/// The point a placement moves: the shape's own centre field (the base
/// centre for a cylinder, the centroid for a no-fly zone).
fn anchor(s: &Shape) -> Vec3 {
    match s {
        Shape::Cylinder { center, .. } => *center,
        other => other.center(),
    }
}

fn moved(s: &Shape, c: Vec3, yaw: Option<f64>) -> Shape {
    let mut s = s.clone();
    match &mut s {
        Shape::Balloon { center, .. }
        | Shape::LandingMark { center, .. }
        | Shape::Cylinder { center, .. } => *center = c,
        Shape::Frame {
            center, yaw_deg, ..
        }
        | Shape::Box {
            center, yaw_deg, ..
        } => {
            *center = c;
            if let Some(y) = yaw {
                *yaw_deg = y;
            }
        }
        Shape::NoFlyZone { polygon, .. } => {
            let n = anchor(&Shape::NoFlyZone {
                polygon: polygon.clone(),
                z_min: None,
                z_max: None,
            });
            for p in polygon.iter_mut() {
                p[0] += c.x - n.x;
                p[1] += c.y - n.y;
            }
        }
        _ => {}
    }
    s
}

/// Clearance every placed solid keeps from the start position, m (the
/// default drone radius plus a margin), so the vehicle can always be built.
pub const START_CLEARANCE_M: f64 = 0.5;

/// Why a solid placed as `s` would block the start, if it does.
fn blocks_start(s: &Shape, start: Vec3) -> Option<String> {
    if matches!(s, Shape::NoFlyZone { .. } | Shape::LandingMark { .. }) {
        return None;
    }
    let w = World::new(&Scene {
        room: Default::default(),
        objects: vec![SceneObject {
            id: "x".into(),
            shape: s.clone(),
        }],
    })
    .ok()?;
    match w.nearest_obstacle(start) {
        Some((d, _)) if d < START_CLEARANCE_M => Some(format!(
            "solid within {d:.2} m of the start (< {START_CLEARANCE_M} m)"
        )),
        _ => None,
    }
}

/// Why the shape sticks out of the room, if it does.
fn outside_room(s: &Shape, task: &Task) -> Option<String> {
    let r = &task.room;
    let (lo, hi) = match s {
        Shape::Balloon { center, radius } => (
            *center - Vec3::new(*radius, *radius, *radius),
            *center + Vec3::new(*radius, *radius, *radius),
        ),
        Shape::Frame {
            center,
            opening,
            bar,
            ..
        } => {
            let e = opening / 2.0 + bar;
            (*center - Vec3::new(e, e, e), *center + Vec3::new(e, e, e))
        }
        Shape::LandingMark { center, size } => {
            let e = size / 2.0 * std::f64::consts::SQRT_2;
            (
                *center - Vec3::new(e, e, 0.0),
                *center + Vec3::new(e, e, 0.0),
            )
        }
        Shape::Cylinder {
            center,
            radius,
            height,
        } => (
            *center - Vec3::new(*radius, *radius, 0.0),
            *center + Vec3::new(*radius, *radius, *height),
        ),
        Shape::Box { center, size, .. } => {
            let e = (size.x * size.x + size.y * size.y).sqrt() / 2.0;
            (
                *center - Vec3::new(e, e, size.z / 2.0),
                *center + Vec3::new(e, e, size.z / 2.0),
            )
        }
        Shape::NoFlyZone { polygon, .. } => {
            let (mut lo, mut hi) = (
                Vec3::new(f64::INFINITY, f64::INFINITY, r.min.z),
                Vec3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, r.min.z),
            );
            for p in polygon {
                lo.x = lo.x.min(p[0]);
                lo.y = lo.y.min(p[1]);
                hi.x = hi.x.max(p[0]);
                hi.y = hi.y.max(p[1]);
            }
            (lo, hi)
        }
        _ => return None,
    };
    let eps = 1e-9;
    if lo.x < r.min.x - eps
        || lo.y < r.min.y - eps
        || lo.z < r.min.z - eps
        || hi.x > r.max.x + eps
        || hi.y > r.max.y + eps
        || hi.z > r.max.z + eps
    {
        Some(format!("object would stick out of the room ({lo} .. {hi})"))
    } else {
        None
    }
}

/// True when `c` lies inside `s` or within `clearance` of it (horizontally
/// for no-fly zones, landing marks).
fn too_close(s: &Shape, c: Vec3, clearance: f64) -> bool {
    match s {
        Shape::NoFlyZone { polygon, .. } => {
            point_in_polygon(polygon, c.x, c.y)
                || polygon_edge_distance(polygon, c.x, c.y) < clearance
        }
        Shape::LandingMark { center, size } => c.dist_xy(*center) < size / 2.0 + clearance,
        other => {
            let w = World::new(&Scene {
                room: Default::default(),
                objects: vec![SceneObject {
                    id: "x".into(),
                    shape: other.clone(),
                }],
            });
            match w {
                Ok(w) => w
                    .nearest_obstacle(c)
                    .is_some_and(|(d, _)| d < clearance.max(1e-9)),
                Err(_) => false,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use srdrone_msg::{Category, HiddenObject, Placement, Start};

    fn task() -> Task {
        Task {
            id: "T".into(),
            title: "t".into(),
            category: Category::Composite,
            instruction: "land on the mark".into(),
            profile: "indoor".into(),
            reading: String::new(),
            start: Start::default(),
            room: Default::default(),
            briefing: srdrone_msg::Briefing {
                text: String::new(),
                objects: vec![SceneObject {
                    id: "nfz-1".into(),
                    shape: Shape::NoFlyZone {
                        polygon: vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]],
                        z_min: None,
                        z_max: None,
                    },
                }],
                points: vec![],
            },
            hidden: vec![HiddenObject {
                object: SceneObject {
                    id: "mark".into(),
                    shape: Shape::LandingMark {
                        center: Vec3::new(3.0, 1.0, 0.0),
                        size: 0.4,
                    },
                },
                placement: Some(Placement {
                    x: Some([0.0, 5.0]),
                    y: Some([-1.0, 4.0]),
                    min_dist_from_start: Some(1.5),
                    avoid: vec!["nfz-1".into()],
                    clearance_m: Some(0.5),
                    ..Default::default()
                }),
            }],
            success: vec![],
        }
    }

    #[test]
    fn placements_honour_constraints_and_seed() {
        let t = task();
        let mut seen = std::collections::BTreeSet::new();
        for seed in 0..200 {
            let s = instantiate(&t, seed).unwrap();
            assert_eq!(s.objects.len(), 2);
            let c = s.object("mark").unwrap().shape.center();
            assert!(c.norm_xy() >= 1.5, "{c}");
            assert!(
                (0.0..=5.0).contains(&c.x) && (-1.0..=4.0).contains(&c.y),
                "{c}"
            );
            assert!(
                !(c.x > 0.5 && c.x < 2.5 && c.y > -0.5 && c.y < 3.5),
                "in NFZ + clearance: {c}"
            );
            seen.insert(((c.x * 1000.0) as i64, (c.y * 1000.0) as i64));
            assert_eq!(instantiate(&t, seed).unwrap(), s);
        }
        assert!(seen.len() > 190, "seeds give different placements");
    }

    #[test]
    fn impossible_and_unknown() {
        let mut t = task();
        t.hidden[0].placement.as_mut().unwrap().min_dist_from_start = Some(50.0);
        let e = instantiate(&t, 1).unwrap_err();
        assert!(matches!(e, SimError::Placement { .. }), "{e}");
        assert!(e.to_string().contains("mark"));
        let mut t = task();
        t.hidden[0].placement.as_mut().unwrap().avoid = vec!["nope".into()];
        assert!(matches!(
            instantiate(&t, 1).unwrap_err(),
            SimError::UnknownAvoid { .. }
        ));
        let mut t = task();
        t.hidden[0].placement.as_mut().unwrap().x = Some([3.0, f64::NAN]);
        assert!(instantiate(&t, 1)
            .unwrap_err()
            .to_string()
            .contains("range x"));
    }

    #[test]
    fn solids_keep_clear_of_the_start_and_for_task_builds() {
        let mut t = task();
        t.hidden = vec![HiddenObject {
            object: SceneObject {
                id: "box-1".into(),
                shape: Shape::Box {
                    center: Vec3::new(1.0, 0.0, 1.5),
                    size: Vec3::new(0.6, 1.0, 3.0),
                    yaw_deg: 0.0,
                },
            },
            placement: Some(Placement {
                x: Some([-1.5, 1.5]),
                y: Some([-1.5, 1.5]),
                ..Default::default()
            }),
        }];
        for seed in 0..100 {
            let s = instantiate(&t, seed).unwrap();
            let w = World::new(&s).unwrap();
            let (d, _) = w.nearest_obstacle(Vec3::ZERO).unwrap();
            assert!(d >= START_CLEARANCE_M, "seed {seed}: {d}");
            crate::SimVehicle::for_task(&t, crate::SimParams::default(), seed).unwrap();
        }
    }

    #[test]
    fn frames_get_a_yaw_and_stay_in_the_room() {
        let mut t = task();
        t.hidden = vec![HiddenObject {
            object: SceneObject {
                id: "frame-1".into(),
                shape: Shape::Frame {
                    center: Vec3::new(2.0, 0.0, 1.2),
                    yaw_deg: 0.0,
                    opening: 1.0,
                    bar: 0.05,
                },
            },
            placement: Some(Placement {
                x: Some([-6.0, 7.0]),
                y: Some([-5.0, 5.0]),
                yaw_deg: Some([-180.0, 180.0]),
                ..Default::default()
            }),
        }];
        for seed in 0..50 {
            let s = instantiate(&t, seed).unwrap();
            let Shape::Frame {
                center, yaw_deg, ..
            } = &s.object("frame-1").unwrap().shape
            else {
                panic!()
            };
            assert!(
                center.x >= -5.0 + 0.55 && center.x <= 6.0 - 0.55,
                "{center}"
            );
            assert!((-180.0..=180.0).contains(yaw_deg));
        }
    }
}
