//! Scenes: the room and the objects in it, as data.
//!
//! A scene is what the simulator builds its world from, what a briefing tells
//! a planner, and what an oracle checks against. Coordinates are NWU metres,
//! yaw in degrees (user-facing files).

use serde::{Deserialize, Serialize};

use crate::geometry::Vec3;

/// An axis-aligned room (walls, floor, ceiling); flights must stay inside.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Room {
    /// Minimum corner (x, y, z), m. z is the floor.
    pub min: Vec3,
    /// Maximum corner (x, y, z), m. z is the ceiling.
    pub max: Vec3,
}

impl Default for Room {
    /// The benchmark room: x ∈ [-5, 6], y ∈ [-5, 5], z ∈ [0, 3].
    fn default() -> Self {
        Room {
            min: Vec3::new(-5.0, -5.0, 0.0),
            max: Vec3::new(6.0, 5.0, 3.0),
        }
    }
}

impl Room {
    /// True when `p` is inside the room.
    pub fn contains(&self, p: Vec3) -> bool {
        p.x >= self.min.x
            && p.x <= self.max.x
            && p.y >= self.min.y
            && p.y <= self.max.y
            && p.z >= self.min.z
            && p.z <= self.max.z
    }
}

/// One object of a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneObject {
    /// Unique id within the scene, e.g. `balloon-1`, `nfz-1`.
    pub id: String,
    /// Geometry and class.
    #[serde(flatten)]
    pub shape: Shape,
}

/// Object geometry. The class label a detector reports is
/// [`Shape::class_name`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Shape {
    /// A balloon: a sphere.
    Balloon {
        /// Centre, m.
        center: Vec3,
        /// Radius, m.
        radius: f64,
    },
    /// A square frame: four bars around a square opening, standing
    /// vertically; the opening's normal is the heading `yaw_deg`.
    Frame {
        /// Centre of the opening, m.
        center: Vec3,
        /// Heading of the frame normal, degrees (0: normal along +x).
        yaw_deg: f64,
        /// Side length of the square opening, m.
        opening: f64,
        /// Bar thickness (square section), m.
        bar: f64,
    },
    /// A landing mark: a flat square pad on the floor.
    LandingMark {
        /// Centre (z is the floor height), m.
        center: Vec3,
        /// Side length, m.
        size: f64,
    },
    /// A vertical cylinder standing on the floor.
    Cylinder {
        /// Centre of the base, m.
        center: Vec3,
        /// Radius, m.
        radius: f64,
        /// Height, m.
        height: f64,
    },
    /// A box, axis-aligned after rotation by `yaw_deg` about its centre.
    Box {
        /// Centre, m.
        center: Vec3,
        /// Full extents (x, y, z) before rotation, m.
        size: Vec3,
        /// Rotation about z, degrees.
        #[serde(default)]
        yaw_deg: f64,
    },
    /// A no-fly zone: a polygon in x-y, optionally limited in z.
    NoFlyZone {
        /// Polygon vertices (x, y), m, in order.
        polygon: Vec<[f64; 2]>,
        /// Lower z bound, m (default: floor).
        #[serde(default)]
        z_min: Option<f64>,
        /// Upper z bound, m (default: ceiling).
        #[serde(default)]
        z_max: Option<f64>,
    },
}

impl Shape {
    /// The detector class label of this object.
    pub fn class_name(&self) -> &'static str {
        match self {
            Shape::Balloon { .. } => "balloon",
            Shape::Frame { .. } => "frame",
            Shape::LandingMark { .. } => "landing_mark",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Box { .. } => "box",
            Shape::NoFlyZone { .. } => "no_fly_zone",
        }
    }

    /// A representative point: centre (or polygon centroid at mid height).
    pub fn center(&self) -> Vec3 {
        match self {
            Shape::Balloon { center, .. }
            | Shape::Frame { center, .. }
            | Shape::LandingMark { center, .. }
            | Shape::Box { center, .. } => *center,
            Shape::Cylinder { center, height, .. } => {
                Vec3::new(center.x, center.y, center.z + height / 2.0)
            }
            Shape::NoFlyZone { polygon, .. } => {
                let n = polygon.len().max(1) as f64;
                let (sx, sy) = polygon
                    .iter()
                    .fold((0.0, 0.0), |(a, b), p| (a + p[0], b + p[1]));
                Vec3::new(sx / n, sy / n, 0.0)
            }
        }
    }
}

/// A room and its objects.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// The room.
    #[serde(default)]
    pub room: Room,
    /// Objects.
    #[serde(default)]
    pub objects: Vec<SceneObject>,
}

impl Scene {
    /// The object with `id`, if any.
    pub fn object(&self, id: &str) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.id == id)
    }
}
