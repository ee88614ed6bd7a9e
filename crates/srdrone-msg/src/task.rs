//! Benchmark tasks as data: instruction, briefing, hidden truth, profile and
//! a success specification that a task oracle checks on the flight log.
//!
//! Task files live under `tasks/` in TOML; see [`Task`]. The oracle itself is
//! in `srdrone-eval`; hidden placements are drawn per seed by `srdrone-sim`.

use serde::{Deserialize, Serialize};

use crate::geometry::Vec3;
use crate::scene::{Room, SceneObject};
use crate::topics::CameraId;

/// The paper's four task categories.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Category {
    /// Path planning (tasks 1–3).
    PathPlanning,
    /// Object searching (tasks 4–6).
    ObjectSearching,
    /// Obstacle navigation (tasks 7–9).
    ObstacleNavigation,
    /// Composite tasks (10–11).
    Composite,
}

impl Category {
    /// All categories in the paper's order.
    pub const ALL: [Category; 4] = [
        Category::PathPlanning,
        Category::ObjectSearching,
        Category::ObstacleNavigation,
        Category::Composite,
    ];

    /// Display name as in the paper.
    pub fn title(self) -> &'static str {
        match self {
            Category::PathPlanning => "Path Planning",
            Category::ObjectSearching => "Object Searching",
            Category::ObstacleNavigation => "Obstacle Navigation",
            Category::Composite => "Composite Task",
        }
    }
}

/// Where and how the drone starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Start {
    /// Start position, NWU m (landed).
    pub position: Vec3,
    /// Start heading, degrees.
    pub yaw_deg: f64,
}

impl Default for Start {
    /// Landed at the origin facing +x.
    fn default() -> Self {
        Start {
            position: Vec3::ZERO,
            yaw_deg: 0.0,
        }
    }
}

/// What the planner is told about the scene.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Briefing {
    /// Free-text scene description for the planner.
    #[serde(default)]
    pub text: String,
    /// Objects the planner may know exactly (targets, no-fly zones, obstacles).
    #[serde(default)]
    pub objects: Vec<SceneObject>,
    /// Named points the planner may know (e.g. `target`, `center`).
    #[serde(default)]
    pub points: Vec<NamedPoint>,
}

/// A named point of interest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NamedPoint {
    /// Name, e.g. `target`.
    pub name: String,
    /// Position, NWU m (z may be 0 when only x-y matters).
    pub position: Vec3,
}

/// A hidden object: its nominal placement, optionally randomised per seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HiddenObject {
    /// The object at its nominal placement.
    pub object: SceneObject,
    /// How to randomise it per seed (`None`: fixed).
    #[serde(default)]
    pub placement: Option<Placement>,
}

/// Randomised placement ranges (uniform), applied to the object's centre.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// Range of x, m.
    #[serde(default)]
    pub x: Option<[f64; 2]>,
    /// Range of y, m.
    #[serde(default)]
    pub y: Option<[f64; 2]>,
    /// Range of z, m.
    #[serde(default)]
    pub z: Option<[f64; 2]>,
    /// Range of yaw, degrees (frames, boxes).
    #[serde(default)]
    pub yaw_deg: Option<[f64; 2]>,
    /// Minimum horizontal distance of the centre from the start, m.
    #[serde(default)]
    pub min_dist_from_start: Option<f64>,
    /// Ids of objects (e.g. no-fly zones) the centre must lie outside of,
    /// with `clearance_m`.
    #[serde(default)]
    pub avoid: Vec<String>,
    /// Clearance from the `avoid` objects, m.
    #[serde(default)]
    pub clearance_m: Option<f64>,
}

/// One success criterion. A flight succeeds when every criterion holds and
/// there was no collision, crash or geofence breach.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum SuccessCriterion {
    /// Pass within `tolerance_m` (horizontally) of each point, in this order.
    VisitInOrder {
        /// Points (x, y), m.
        points: Vec<[f64; 2]>,
        /// Tolerance, m.
        tolerance_m: f64,
    },
    /// Visit the corners of a closed path in cyclic order (either direction
    /// if `either_direction`), starting anywhere, and return to the first.
    VisitCycle {
        /// Corners (x, y), m.
        points: Vec<[f64; 2]>,
        /// Tolerance, m.
        tolerance_m: f64,
        /// Accept the reverse order too.
        #[serde(default)]
        either_direction: bool,
    },
    /// While airborne between the first and last visited point, stay within
    /// `max_deviation_m` of the polyline (closed if `closed`).
    StayNearPath {
        /// Polyline (x, y), m.
        path: Vec<[f64; 2]>,
        /// Whether the polyline is closed.
        #[serde(default)]
        closed: bool,
        /// Maximum horizontal deviation, m.
        max_deviation_m: f64,
    },
    /// Reach a point (horizontally, optionally within a z band).
    Reach {
        /// Point (x, y), m.
        point: [f64; 2],
        /// Tolerance, m.
        tolerance_m: f64,
        /// Optional z band, m.
        #[serde(default)]
        z: Option<[f64; 2]>,
    },
    /// Reach a region given by optional bounds.
    ReachRegion {
        /// x ≥ this, m.
        #[serde(default)]
        x_min: Option<f64>,
        /// x ≤ this, m.
        #[serde(default)]
        x_max: Option<f64>,
        /// y ≥ this, m.
        #[serde(default)]
        y_min: Option<f64>,
        /// y ≤ this, m.
        #[serde(default)]
        y_max: Option<f64>,
    },
    /// Never enter any no-fly zone grown by `margin_m`.
    AvoidNoFlyZones {
        /// Growth of the zones (the drone radius), m.
        margin_m: f64,
    },
    /// A detector node succeeds with an observation of `class` within
    /// `tolerance_m` of a true object of that class.
    Detect {
        /// Class label.
        class: String,
        /// Position tolerance, m.
        tolerance_m: f64,
        /// Required camera, if any.
        #[serde(default)]
        camera: Option<CameraId>,
    },
    /// Pass over the footprint of `object` with z in the band.
    PassOver {
        /// Object id.
        object: String,
        /// Lower z bound, m.
        z_min: f64,
        /// Upper z bound, m.
        z_max: f64,
    },
    /// Keep at least `min_m` between the drone's hull and `object`.
    Clearance {
        /// Object id.
        object: String,
        /// Minimum clearance, m.
        min_m: f64,
    },
    /// Cross the plane of frame `object` inside its opening.
    CrossFrame {
        /// Frame id.
        object: String,
    },
    /// End landed (touchdown) within `tolerance_m` of `object`'s centre.
    LandOn {
        /// Landing-mark id.
        object: String,
        /// Tolerance, m.
        tolerance_m: f64,
    },
}

/// A benchmark task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Task {
    /// Task id, e.g. `T01`.
    pub id: String,
    /// Short title.
    pub title: String,
    /// Category.
    pub category: Category,
    /// The natural-language instruction given to the planner.
    pub instruction: String,
    /// Hardware profile name (a file under `profiles/`).
    pub profile: String,
    /// Our reading of the paper's task table (documentation).
    #[serde(default)]
    pub reading: String,
    /// Start state.
    #[serde(default)]
    pub start: Start,
    /// Room.
    #[serde(default)]
    pub room: Room,
    /// What the planner may know.
    #[serde(default)]
    pub briefing: Briefing,
    /// Hidden truth (objects in the world the planner is not told about, or
    /// told about only vaguely).
    #[serde(default)]
    pub hidden: Vec<HiddenObject>,
    /// Success specification.
    pub success: Vec<SuccessCriterion>,
}
