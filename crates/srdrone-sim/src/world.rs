//! The world built from a [`Scene`]: solid obstacles for collisions and
//! occlusion, no-fly zones, frames (gates) and detectable targets.

use srdrone_msg::{Room, Scene, Shape, Vec3};

use crate::error::SimError;

/// A convex solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Solid {
    /// Sphere.
    Sphere {
        /// Centre, m.
        center: Vec3,
        /// Radius, m.
        radius: f64,
    },
    /// Box rotated by a yaw about its centre.
    Obb {
        /// Centre, m.
        center: Vec3,
        /// Half extents in the box frame, m.
        half: Vec3,
        /// Yaw, rad.
        yaw: f64,
    },
    /// Vertical cylinder with flat caps.
    Cylinder {
        /// Centre of the base, m.
        base: Vec3,
        /// Radius, m.
        radius: f64,
        /// Height, m.
        height: f64,
    },
}

impl Solid {
    /// Distance from `p` to the solid (0 inside).
    pub fn distance(&self, p: Vec3) -> f64 {
        self.closest_point(p).dist(p)
    }

    /// The point of the solid closest to `p` (`p` itself when inside).
    pub fn closest_point(&self, p: Vec3) -> Vec3 {
        match *self {
            Solid::Sphere { center, radius } => {
                let d = p - center;
                let n = d.norm();
                if n <= radius {
                    p
                } else {
                    center + d * (radius / n)
                }
            }
            Solid::Obb { center, half, yaw } => {
                let l = (p - center).world_to_body(yaw);
                let c = Vec3::new(
                    l.x.clamp(-half.x, half.x),
                    l.y.clamp(-half.y, half.y),
                    l.z.clamp(-half.z, half.z),
                );
                center + c.body_to_world(yaw)
            }
            Solid::Cylinder {
                base,
                radius,
                height,
            } => {
                let dx = p.x - base.x;
                let dy = p.y - base.y;
                let r = (dx * dx + dy * dy).sqrt();
                let (cx, cy) = if r <= radius {
                    (p.x, p.y)
                } else {
                    (base.x + dx * radius / r, base.y + dy * radius / r)
                };
                Vec3::new(cx, cy, p.z.clamp(base.z, base.z + height))
            }
        }
    }

    /// True when the segment `a`→`b` passes through the solid.
    pub fn segment_hits(&self, a: Vec3, b: Vec3) -> bool {
        let d = b - a;
        match *self {
            Solid::Sphere { center, radius } => {
                // Closest point of the segment to the centre.
                let len2 = d.dot(d);
                let t = if len2 > 0.0 {
                    ((center - a).dot(d) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (a + d * t).dist(center) <= radius
            }
            Solid::Obb { center, half, yaw } => {
                let la = (a - center).world_to_body(yaw);
                let ld = d.world_to_body(yaw);
                slab(
                    [la.x, la.y, la.z],
                    [ld.x, ld.y, ld.z],
                    [-half.x, -half.y, -half.z],
                    [half.x, half.y, half.z],
                )
            }
            Solid::Cylinder {
                base,
                radius,
                height,
            } => {
                // Clip to the z slab, then test the disc in x-y.
                let (mut t0, mut t1) = (0.0f64, 1.0f64);
                let (z0, z1) = (base.z, base.z + height);
                if d.z.abs() < 1e-12 {
                    if a.z < z0 || a.z > z1 {
                        return false;
                    }
                } else {
                    let mut ta = (z0 - a.z) / d.z;
                    let mut tb = (z1 - a.z) / d.z;
                    if ta > tb {
                        std::mem::swap(&mut ta, &mut tb);
                    }
                    t0 = t0.max(ta);
                    t1 = t1.min(tb);
                    if t0 > t1 {
                        return false;
                    }
                }
                // Minimise the horizontal distance over [t0, t1].
                let ox = a.x - base.x;
                let oy = a.y - base.y;
                let dd = d.x * d.x + d.y * d.y;
                let t = if dd > 0.0 {
                    (-(ox * d.x + oy * d.y) / dd).clamp(t0, t1)
                } else {
                    t0
                };
                let hx = ox + d.x * t;
                let hy = oy + d.y * t;
                hx * hx + hy * hy <= radius * radius
            }
        }
    }

    /// A conservative radius around [`Solid::anchor`] that contains the solid.
    fn bound_radius(&self) -> f64 {
        match *self {
            Solid::Sphere { radius, .. } => radius,
            Solid::Obb { half, .. } => half.norm(),
            Solid::Cylinder { radius, height, .. } => {
                (radius * radius + height * height / 4.0).sqrt()
            }
        }
    }

    fn anchor(&self) -> Vec3 {
        match *self {
            Solid::Sphere { center, .. } | Solid::Obb { center, .. } => center,
            Solid::Cylinder { base, height, .. } => base + Vec3::new(0.0, 0.0, height / 2.0),
        }
    }
}

fn slab(o: [f64; 3], d: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for i in 0..3 {
        if d[i].abs() < 1e-12 {
            if o[i] < lo[i] || o[i] > hi[i] {
                return false;
            }
        } else {
            let mut ta = (lo[i] - o[i]) / d[i];
            let mut tb = (hi[i] - o[i]) / d[i];
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// One physical obstacle (a solid that belongs to a scene object).
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Index of the owning object in [`World::objects`].
    pub object: usize,
    /// The solid.
    pub solid: Solid,
    anchor: Vec3,
    bound: f64,
}

/// A no-fly zone: a polygon in x-y with an optional z range.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// Zone id.
    pub id: String,
    /// Vertices (x, y), m.
    pub polygon: Vec<[f64; 2]>,
    /// Lower bound, m (`-∞` when none).
    pub z_min: f64,
    /// Upper bound, m (`+∞` when none).
    pub z_max: f64,
}

impl Zone {
    /// True when `p` is inside the zone grown by `margin` (in x, y and z).
    pub fn contains_grown(&self, p: Vec3, margin: f64) -> bool {
        if p.z < self.z_min - margin || p.z > self.z_max + margin {
            return false;
        }
        point_in_polygon(&self.polygon, p.x, p.y)
            || polygon_edge_distance(&self.polygon, p.x, p.y) <= margin
    }
}

/// Even-odd point-in-polygon test.
pub fn point_in_polygon(poly: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (xi, yi) = (poly[i][0], poly[i][1]);
        let (xj, yj) = (poly[j][0], poly[j][1]);
        if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Distance from (x, y) to the polygon's boundary.
pub fn polygon_edge_distance(poly: &[[f64; 2]], x: f64, y: f64) -> f64 {
    let n = poly.len();
    let mut best = f64::INFINITY;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 {
            (((x - a[0]) * dx + (y - a[1]) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (px, py) = (a[0] + dx * t - x, a[1] + dy * t - y);
        best = best.min((px * px + py * py).sqrt());
    }
    best
}

/// A square frame (gate).
#[derive(Debug, Clone, PartialEq)]
pub struct Gate {
    /// Frame id.
    pub id: String,
    /// Centre of the opening, m.
    pub center: Vec3,
    /// Unit normal (horizontal), pointing along the frame's yaw.
    pub normal: Vec3,
    /// Unit lateral axis in the plane (horizontal).
    pub lateral: Vec3,
    /// Half the opening side, m.
    pub half_opening: f64,
    /// Half the outer side (opening plus bars), m.
    pub half_outer: f64,
}

/// An object a camera can detect.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Index in [`World::objects`].
    pub object: usize,
    /// Object id.
    pub id: String,
    /// Class label.
    pub class_name: &'static str,
    /// The point the detector localises (the object's centre).
    pub point: Vec3,
    /// Characteristic size for the apparent-size model, m.
    pub size_m: f64,
    /// Heading of the object's normal, degrees, for oriented objects (frames).
    pub yaw_deg: Option<f64>,
}

/// What the swept sphere touched first.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Fraction of the step at contact, in [0, 1].
    pub t: f64,
    /// Object id, or `wall` / `ceiling` for the room.
    pub object: String,
    /// Contact point on the obstacle, m.
    pub point: Vec3,
    /// True for the room boundary (also a geofence breach).
    pub room: bool,
}

/// The simulated world.
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    /// The room.
    pub room: Room,
    /// Scene objects (ground truth), in scene order.
    pub objects: Vec<srdrone_msg::SceneObject>,
    /// Physical obstacles.
    pub obstacles: Vec<Obstacle>,
    /// No-fly zones.
    pub zones: Vec<Zone>,
    /// Frames.
    pub gates: Vec<Gate>,
    /// Detectable targets.
    pub targets: Vec<Target>,
}

fn finite(v: f64) -> bool {
    v.is_finite()
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

impl World {
    /// Builds the world, checking every object's geometry.
    pub fn new(scene: &Scene) -> Result<World, SimError> {
        let room = scene.room;
        if !room.min.is_finite()
            || !room.max.is_finite()
            || room.min.x >= room.max.x
            || room.min.y >= room.max.y
            || room.min.z >= room.max.z
        {
            return Err(SimError::BadObject {
                object: "room".into(),
                reason: format!("min {} must be below max {}", room.min, room.max),
            });
        }
        let mut w = World {
            room,
            objects: scene.objects.clone(),
            obstacles: Vec::new(),
            zones: Vec::new(),
            gates: Vec::new(),
            targets: Vec::new(),
        };
        let mut ids = std::collections::BTreeSet::new();
        for (i, o) in scene.objects.iter().enumerate() {
            if !ids.insert(o.id.as_str()) {
                return Err(SimError::DuplicateId(o.id.clone()));
            }
            let bad = |reason: String| SimError::BadObject {
                object: o.id.clone(),
                reason,
            };
            let push = |w: &mut World, solid: Solid| {
                w.obstacles.push(Obstacle {
                    object: i,
                    anchor: solid.anchor(),
                    bound: solid.bound_radius(),
                    solid,
                })
            };
            match &o.shape {
                Shape::Balloon { center, radius } => {
                    if !center.is_finite() || !positive(*radius) {
                        return Err(bad(format!(
                            "balloon needs a finite centre and radius > 0, got radius {radius}"
                        )));
                    }
                    push(
                        &mut w,
                        Solid::Sphere {
                            center: *center,
                            radius: *radius,
                        },
                    );
                    w.targets.push(Target {
                        object: i,
                        id: o.id.clone(),
                        class_name: "balloon",
                        point: *center,
                        size_m: 2.0 * radius,
                        yaw_deg: None,
                    });
                }
                Shape::Frame {
                    center,
                    yaw_deg,
                    opening,
                    bar,
                } => {
                    if !center.is_finite()
                        || !finite(*yaw_deg)
                        || !positive(*opening)
                        || !positive(*bar)
                    {
                        return Err(bad(format!("frame needs finite centre and yaw, opening > 0 and bar > 0 (opening {opening}, bar {bar})")));
                    }
                    let yaw = yaw_deg.to_radians();
                    let normal = Vec3::new(yaw.cos(), yaw.sin(), 0.0);
                    let lateral = Vec3::new(-yaw.sin(), yaw.cos(), 0.0);
                    let ho = opening / 2.0;
                    let hb = bar / 2.0;
                    let outer = ho + bar;
                    // Top and bottom bars span the full outer width.
                    for s in [1.0, -1.0] {
                        push(
                            &mut w,
                            Solid::Obb {
                                center: *center + Vec3::new(0.0, 0.0, s * (ho + hb)),
                                half: Vec3::new(hb, outer, hb),
                                yaw,
                            },
                        );
                        push(
                            &mut w,
                            Solid::Obb {
                                center: *center + lateral * (s * (ho + hb)),
                                half: Vec3::new(hb, hb, ho),
                                yaw,
                            },
                        );
                    }
                    w.gates.push(Gate {
                        id: o.id.clone(),
                        center: *center,
                        normal,
                        lateral,
                        half_opening: ho,
                        half_outer: outer,
                    });
                    w.targets.push(Target {
                        object: i,
                        id: o.id.clone(),
                        class_name: "frame",
                        point: *center,
                        size_m: opening + 2.0 * bar,
                        yaw_deg: Some(*yaw_deg),
                    });
                }
                Shape::LandingMark { center, size } => {
                    if !center.is_finite() || !positive(*size) {
                        return Err(bad(format!(
                            "landing mark needs a finite centre and size > 0, got {size}"
                        )));
                    }
                    w.targets.push(Target {
                        object: i,
                        id: o.id.clone(),
                        class_name: "landing_mark",
                        point: *center,
                        size_m: *size,
                        yaw_deg: None,
                    });
                }
                Shape::Cylinder {
                    center,
                    radius,
                    height,
                } => {
                    if !center.is_finite() || !positive(*radius) || !positive(*height) {
                        return Err(bad(format!("cylinder needs a finite base, radius > 0 and height > 0 (radius {radius}, height {height})")));
                    }
                    push(
                        &mut w,
                        Solid::Cylinder {
                            base: *center,
                            radius: *radius,
                            height: *height,
                        },
                    );
                    w.targets.push(Target {
                        object: i,
                        id: o.id.clone(),
                        class_name: "cylinder",
                        point: *center + Vec3::new(0.0, 0.0, height / 2.0),
                        size_m: (2.0 * radius).max(height.min(2.0 * radius * 2.0)),
                        yaw_deg: None,
                    });
                }
                Shape::Box {
                    center,
                    size,
                    yaw_deg,
                } => {
                    if !center.is_finite()
                        || !size.is_finite()
                        || size.x <= 0.0
                        || size.y <= 0.0
                        || size.z <= 0.0
                        || !finite(*yaw_deg)
                    {
                        return Err(bad(format!(
                            "box needs a finite centre and yaw and positive size, got size {size}"
                        )));
                    }
                    push(
                        &mut w,
                        Solid::Obb {
                            center: *center,
                            half: *size * 0.5,
                            yaw: yaw_deg.to_radians(),
                        },
                    );
                    w.targets.push(Target {
                        object: i,
                        id: o.id.clone(),
                        class_name: "box",
                        point: *center,
                        size_m: size.x.max(size.y).min(size.z.max(size.x.min(size.y))),
                        yaw_deg: None,
                    });
                }
                Shape::NoFlyZone {
                    polygon,
                    z_min,
                    z_max,
                } => {
                    if polygon.len() < 3 {
                        return Err(bad(format!(
                            "no-fly zone needs at least 3 vertices, got {}",
                            polygon.len()
                        )));
                    }
                    if polygon.iter().any(|p| !finite(p[0]) || !finite(p[1])) {
                        return Err(bad("no-fly zone vertex is not finite".into()));
                    }
                    let lo = z_min.unwrap_or(f64::NEG_INFINITY);
                    let hi = z_max.unwrap_or(f64::INFINITY);
                    if lo.is_nan() || hi.is_nan() || lo >= hi {
                        return Err(bad(format!("no-fly zone z range [{lo}, {hi}] is empty")));
                    }
                    w.zones.push(Zone {
                        id: o.id.clone(),
                        polygon: polygon.clone(),
                        z_min: lo,
                        z_max: hi,
                    });
                }
                other => {
                    return Err(bad(format!("unsupported shape `{}`", other.class_name())));
                }
            }
        }
        Ok(w)
    }

    /// Distance from `p` to the nearest obstacle surface (room boundary
    /// excluded; floor excluded), with the obstacle's object id.
    pub fn nearest_obstacle(&self, p: Vec3) -> Option<(f64, &str)> {
        self.obstacles
            .iter()
            .map(|o| (o.solid.distance(p), self.objects[o.object].id.as_str()))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The first contact of a sphere of radius `r` swept from `a` to `b`
    /// with an obstacle, the walls or the ceiling (the floor is handled by
    /// the landing logic).
    pub fn sweep(&self, a: Vec3, b: Vec3, r: f64) -> Option<Contact> {
        let seg = a.dist(b);
        let mut best: Option<Contact> = None;
        // Room: walls and ceiling as half-spaces, exact along the segment.
        let room = &self.room;
        let planes: [(f64, f64, usize, f64, &str); 5] = [
            (a.x - room.min.x, b.x - room.min.x, 0, room.min.x, "wall"),
            (room.max.x - a.x, room.max.x - b.x, 0, room.max.x, "wall"),
            (a.y - room.min.y, b.y - room.min.y, 1, room.min.y, "wall"),
            (room.max.y - a.y, room.max.y - b.y, 1, room.max.y, "wall"),
            (room.max.z - a.z, room.max.z - b.z, 2, room.max.z, "ceiling"),
        ];
        for (da, db, axis, wall, name) in planes {
            if db < r || da < r {
                let t = if da <= r {
                    0.0
                } else {
                    ((da - r) / (da - db)).clamp(0.0, 1.0)
                };
                if best.as_ref().is_none_or(|c| t < c.t) {
                    let mut point = a + (b - a) * t;
                    match axis {
                        0 => point.x = wall,
                        1 => point.y = wall,
                        _ => point.z = wall,
                    }
                    best = Some(Contact {
                        t,
                        object: name.into(),
                        point,
                        room: true,
                    });
                }
            }
        }
        for o in &self.obstacles {
            // Broad phase: the distance along the segment changes by at most `seg`.
            let da = a.dist(o.anchor) - o.bound;
            if da > r + seg {
                continue;
            }
            let f = |t: f64| o.solid.distance(a + (b - a) * t);
            let f0 = f(0.0);
            let t_hit = if f0 <= r {
                Some(0.0)
            } else {
                // f is convex in t: golden-section search for its minimum.
                let (mut lo, mut hi) = (0.0f64, 1.0f64);
                let phi = 0.618_033_988_749_895;
                let mut x1 = hi - phi * (hi - lo);
                let mut x2 = lo + phi * (hi - lo);
                let (mut f1, mut f2) = (f(x1), f(x2));
                for _ in 0..24 {
                    if f1 < f2 {
                        hi = x2;
                        x2 = x1;
                        f2 = f1;
                        x1 = hi - phi * (hi - lo);
                        f1 = f(x1);
                    } else {
                        lo = x1;
                        x1 = x2;
                        f1 = f2;
                        x2 = lo + phi * (hi - lo);
                        f2 = f(x2);
                    }
                }
                let (mut tm, mut fm) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
                let f_end = f(1.0);
                if f_end < fm {
                    tm = 1.0;
                    fm = f_end;
                }
                if fm <= r {
                    // f decreases on [0, tm]: bisect for the first contact.
                    let (mut l, mut h) = (0.0, tm);
                    for _ in 0..30 {
                        let m = 0.5 * (l + h);
                        if f(m) <= r {
                            h = m;
                        } else {
                            l = m;
                        }
                    }
                    Some(h)
                } else {
                    None
                }
            };
            if let Some(t) = t_hit {
                if best.as_ref().is_none_or(|c| t < c.t) {
                    let p = a + (b - a) * t;
                    best = Some(Contact {
                        t,
                        object: self.objects[o.object].id.clone(),
                        point: o.solid.closest_point(p),
                        room: false,
                    });
                }
            }
        }
        best
    }

    /// True when the segment `a`→`b` is blocked by an obstacle that does not
    /// belong to object `except`.
    pub fn occluded(&self, a: Vec3, b: Vec3, except: usize) -> bool {
        self.obstacles
            .iter()
            .any(|o| o.object != except && o.solid.segment_hits(a, b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use srdrone_msg::SceneObject;

    fn scene(objects: Vec<SceneObject>) -> Scene {
        Scene {
            room: Room::default(),
            objects,
        }
    }
    fn obj(id: &str, shape: Shape) -> SceneObject {
        SceneObject {
            id: id.into(),
            shape,
        }
    }

    #[test]
    fn distances() {
        let s = Solid::Obb {
            center: Vec3::ZERO,
            half: Vec3::new(1.0, 0.5, 1.0),
            yaw: 90f64.to_radians(),
        };
        // Rotated 90°: the long axis is along y.
        assert!((s.distance(Vec3::new(0.0, 2.0, 0.0)) - 1.0).abs() < 1e-9);
        assert!((s.distance(Vec3::new(2.0, 0.0, 0.0)) - 1.5).abs() < 1e-9);
        let c = Solid::Cylinder {
            base: Vec3::ZERO,
            radius: 0.5,
            height: 1.0,
        };
        assert!((c.distance(Vec3::new(0.0, 0.0, 1.5)) - 0.5).abs() < 1e-9);
        assert!((c.distance(Vec3::new(1.5, 0.0, 0.5)) - 1.0).abs() < 1e-9);
        assert_eq!(c.distance(Vec3::new(0.1, 0.1, 0.5)), 0.0);
    }

    #[test]
    fn segment_tests() {
        let c = Solid::Cylinder {
            base: Vec3::ZERO,
            radius: 0.5,
            height: 1.0,
        };
        assert!(c.segment_hits(Vec3::new(-2.0, 0.0, 0.5), Vec3::new(2.0, 0.0, 0.5)));
        assert!(!c.segment_hits(Vec3::new(-2.0, 0.0, 1.5), Vec3::new(2.0, 0.0, 1.5)));
        assert!(c.segment_hits(Vec3::new(0.0, 0.0, 2.0), Vec3::new(0.0, 0.0, 0.9)));
        let s = Solid::Sphere {
            center: Vec3::new(1.0, 0.0, 0.0),
            radius: 0.2,
        };
        assert!(s.segment_hits(Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0)));
        assert!(!s.segment_hits(Vec3::ZERO, Vec3::new(0.5, 0.0, 0.0)));
        let b = Solid::Obb {
            center: Vec3::ZERO,
            half: Vec3::new(0.1, 1.0, 1.0),
            yaw: 0.0,
        };
        assert!(b.segment_hits(Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.3, 0.0)));
        assert!(!b.segment_hits(Vec3::new(-1.0, 2.0, 0.0), Vec3::new(1.0, 2.0, 0.0)));
    }

    #[test]
    fn sweep_finds_first_contact_without_tunnelling() {
        let w = World::new(&scene(vec![obj(
            "bar",
            Shape::Box {
                center: Vec3::new(1.0, 0.0, 1.0),
                size: Vec3::new(0.02, 2.0, 2.0),
                yaw_deg: 0.0,
            },
        )]))
        .unwrap();
        // A long step straight through a 2 cm wall is still caught.
        let c = w
            .sweep(Vec3::new(0.0, 0.0, 1.0), Vec3::new(2.0, 0.0, 1.0), 0.3)
            .unwrap();
        assert_eq!(c.object, "bar");
        assert!((c.t - (1.0 - 0.01 - 0.3) / 2.0).abs() < 1e-6, "{}", c.t);
        assert!(w
            .sweep(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.5, 0.0, 1.0), 0.3)
            .is_none());
        // The wall.
        let c = w
            .sweep(Vec3::new(5.0, 0.0, 1.0), Vec3::new(5.9, 0.0, 1.0), 0.3)
            .unwrap();
        assert_eq!(c.object, "wall");
        assert!(c.room);
        assert!((c.point.x - 6.0).abs() < 1e-9);
        let c = w
            .sweep(Vec3::new(-4.0, -4.5, 1.0), Vec3::new(-4.0, -4.9, 1.0), 0.3)
            .unwrap();
        assert!((c.point.y + 5.0).abs() < 1e-9);
        let c = w
            .sweep(Vec3::new(-4.0, 0.0, 2.5), Vec3::new(-4.0, 0.0, 2.9), 0.3)
            .unwrap();
        assert_eq!(c.object, "ceiling");
    }

    #[test]
    fn zones_and_bad_objects() {
        let z = Zone {
            id: "z".into(),
            polygon: vec![[1.0, 0.0], [2.0, 0.0], [2.0, 3.0], [1.0, 3.0]],
            z_min: f64::NEG_INFINITY,
            z_max: f64::INFINITY,
        };
        assert!(z.contains_grown(Vec3::new(1.5, 1.0, 1.0), 0.0));
        assert!(!z.contains_grown(Vec3::new(0.8, 1.0, 1.0), 0.0));
        assert!(z.contains_grown(Vec3::new(0.8, 1.0, 1.0), 0.3));
        assert!(!z.contains_grown(Vec3::new(0.6, 1.0, 1.0), 0.3));
        let e = World::new(&scene(vec![obj(
            "n",
            Shape::NoFlyZone {
                polygon: vec![[0.0, 0.0], [1.0, 0.0]],
                z_min: None,
                z_max: None,
            },
        )]))
        .unwrap_err();
        assert!(e.to_string().contains("`n`"), "{e}");
        let e = World::new(&scene(vec![
            obj(
                "a",
                Shape::Balloon {
                    center: Vec3::ZERO,
                    radius: 0.2,
                },
            ),
            obj(
                "a",
                Shape::Balloon {
                    center: Vec3::ZERO,
                    radius: 0.2,
                },
            ),
        ]))
        .unwrap_err();
        assert_eq!(e, SimError::DuplicateId("a".into()));
        let e = World::new(&scene(vec![obj(
            "b",
            Shape::Balloon {
                center: Vec3::ZERO,
                radius: -1.0,
            },
        )]))
        .unwrap_err();
        assert!(e.to_string().contains("radius"), "{e}");
    }

    #[test]
    fn frame_has_four_bars_and_a_gate() {
        let w = World::new(&scene(vec![obj(
            "f",
            Shape::Frame {
                center: Vec3::new(1.0, 0.0, 1.2),
                yaw_deg: 0.0,
                opening: 1.0,
                bar: 0.05,
            },
        )]))
        .unwrap();
        assert_eq!(w.obstacles.len(), 4);
        assert_eq!(w.gates.len(), 1);
        // Through the middle: clear; through the top bar: contact.
        assert!(w
            .sweep(Vec3::new(0.5, 0.0, 1.2), Vec3::new(1.5, 0.0, 1.2), 0.3)
            .is_none());
        assert!(w
            .sweep(Vec3::new(0.5, 0.0, 1.6), Vec3::new(1.5, 0.0, 1.6), 0.3)
            .is_some());
        assert!(w
            .sweep(Vec3::new(0.5, 0.45, 1.2), Vec3::new(1.5, 0.45, 1.2), 0.3)
            .is_some());
    }
}
