//! UpdateEnvironmentState: the persistent environment memory O.
//!
//! O starts from what the planner was told (the briefing's objects and
//! named points), never from the hidden world; hidden objects enter only
//! through observations. Re-sightings of the same class within
//! [`MERGE_RADIUS_M`] merge into one entry (running mean of the estimates,
//! spread as uncertainty); objects out of view persist.

use serde::{Deserialize, Serialize};
use srdrone_msg::{Briefing, CameraId, Shape, Vec3};

/// Sightings of one class closer than this to an entry merge into it, m.
pub const MERGE_RADIUS_M: f64 = 1.0;
/// Uncertainty assumed for a single sighting, m.
pub const SINGLE_SIGHTING_SIGMA_M: f64 = 0.15;

/// Where an entry of O came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// Told in the briefing (exact).
    Briefing,
    /// Seen by a camera during the flight (estimated).
    Observed,
}

/// One entry of the environment memory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MemoryObject {
    /// Id: the briefing id (`nfz-1`, `target`) or `class#n` for observed
    /// objects (`frame#1`).
    pub id: String,
    /// Class label (`frame`, `no_fly_zone`, `waypoint` for named points).
    pub class: String,
    /// Origin.
    pub origin: Origin,
    /// Estimated position, NWU m (a waypoint's z is 0 when only x-y matter).
    pub position: Vec3,
    /// Geometry, for briefed objects.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// First sighting, µs (`None` for briefed objects never seen).
    pub first_seen_us: Option<u64>,
    /// Last sighting, µs.
    pub last_seen_us: Option<u64>,
    /// Number of sightings.
    pub sightings: u32,
    /// Position uncertainty, m (0 for briefed geometry).
    pub uncertainty_m: f64,
    /// Cameras that saw it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cameras: Vec<CameraId>,
    /// Sum of squared deviations (Welford), for the uncertainty.
    #[serde(skip)]
    m2: f64,
}

impl MemoryObject {
    /// True for a named point (target, center, checkpoint).
    pub fn is_waypoint(&self) -> bool {
        self.class == "waypoint"
    }

    /// A short label: "target (4.00, 1.00)", "frame#1 at NWU(…)".
    pub fn label(&self) -> String {
        if self.is_waypoint() {
            if self.position.z == 0.0 {
                format!(
                    "{} ({:.2}, {:.2})",
                    self.id, self.position.x, self.position.y
                )
            } else {
                format!("{} {}", self.id, crate::geom::fmt_nwu(self.position))
            }
        } else {
            self.id.clone()
        }
    }
}

/// A sighting to merge into O.
#[derive(Debug, Clone, PartialEq)]
pub struct Sighting {
    /// Time, µs.
    pub t_us: u64,
    /// Class label.
    pub class: String,
    /// Estimated position, NWU m.
    pub position: Vec3,
    /// Camera.
    pub camera: CameraId,
}

/// The environment memory O.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnvironmentMemory {
    /// Entries, briefed first, then observed in order of first sighting.
    pub objects: Vec<MemoryObject>,
}

impl EnvironmentMemory {
    /// O_0 from the briefing: its objects and named points.
    pub fn from_briefing(b: &Briefing) -> Self {
        let mut objects = Vec::new();
        for o in &b.objects {
            objects.push(MemoryObject {
                id: o.id.clone(),
                class: o.shape.class_name().to_string(),
                origin: Origin::Briefing,
                position: o.shape.center(),
                shape: Some(o.shape.clone()),
                first_seen_us: None,
                last_seen_us: None,
                sightings: 0,
                uncertainty_m: 0.0,
                cameras: Vec::new(),
                m2: 0.0,
            });
        }
        for p in &b.points {
            objects.push(MemoryObject {
                id: p.name.clone(),
                class: "waypoint".into(),
                origin: Origin::Briefing,
                position: p.position,
                shape: None,
                first_seen_us: None,
                last_seen_us: None,
                sightings: 0,
                uncertainty_m: 0.0,
                cameras: Vec::new(),
                m2: 0.0,
            });
        }
        EnvironmentMemory { objects }
    }

    /// UpdateEnvironmentState(O, π_t) for one sighting: merges it into the
    /// nearest entry of the same class within [`MERGE_RADIUS_M`] (briefed
    /// geometry is kept, only the sighting counted) or adds `class#n`.
    /// Returns the entry's index and whether it is new.
    pub fn observe(&mut self, s: &Sighting) -> (usize, bool) {
        let best = self
            .objects
            .iter()
            .enumerate()
            .filter(|(_, o)| o.class == s.class)
            .map(|(i, o)| (i, o.position.dist(s.position)))
            .filter(|(_, d)| *d <= MERGE_RADIUS_M)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((i, _)) => {
                let o = &mut self.objects[i];
                o.sightings += 1;
                o.first_seen_us.get_or_insert(s.t_us);
                o.last_seen_us = Some(s.t_us);
                if !o.cameras.contains(&s.camera) {
                    o.cameras.push(s.camera);
                }
                if o.origin == Origin::Observed {
                    // Welford running mean of the position estimate.
                    let n = o.sightings as f64;
                    let delta = s.position - o.position;
                    o.position = o.position + delta.scale(1.0 / n);
                    o.m2 += delta.dot(s.position - o.position);
                    o.uncertainty_m = (o.m2 / n)
                        .max(0.0)
                        .sqrt()
                        .max(SINGLE_SIGHTING_SIGMA_M / n.sqrt());
                }
                (i, false)
            }
            None => {
                let n = self
                    .objects
                    .iter()
                    .filter(|o| o.class == s.class && o.origin == Origin::Observed)
                    .count()
                    + 1;
                self.objects.push(MemoryObject {
                    id: format!("{}#{n}", s.class),
                    class: s.class.clone(),
                    origin: Origin::Observed,
                    position: s.position,
                    shape: None,
                    first_seen_us: Some(s.t_us),
                    last_seen_us: Some(s.t_us),
                    sightings: 1,
                    uncertainty_m: SINGLE_SIGHTING_SIGMA_M,
                    cameras: vec![s.camera],
                    m2: 0.0,
                });
                (self.objects.len() - 1, true)
            }
        }
    }

    /// The entry nearest to `p` of `class` within `radius`, if any.
    pub fn nearest(&self, class: &str, p: Vec3, radius: f64) -> Option<&MemoryObject> {
        self.objects
            .iter()
            .filter(|o| o.class == class)
            .map(|o| (o, o.position.dist(p)))
            .filter(|(_, d)| *d <= radius)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(o, _)| o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resightings_merge_and_objects_persist() {
        let mut m = EnvironmentMemory::default();
        let s = |t, x: f64, class: &str| Sighting {
            t_us: t,
            class: class.into(),
            position: Vec3::new(x, 0.0, 1.0),
            camera: CameraId::Forward,
        };
        assert_eq!(m.observe(&s(1, 2.0, "frame")), (0, true));
        assert_eq!(m.observe(&s(2, 2.2, "frame")), (0, false));
        assert_eq!(m.observe(&s(3, 5.0, "frame")), (1, true));
        assert_eq!(m.observe(&s(4, 2.0, "balloon")), (2, true));
        let f = &m.objects[0];
        assert_eq!(f.id, "frame#1");
        assert_eq!(f.sightings, 2);
        assert!((f.position.x - 2.1).abs() < 1e-9);
        assert_eq!((f.first_seen_us, f.last_seen_us), (Some(1), Some(2)));
        assert_eq!(m.objects[1].id, "frame#2");
        assert_eq!(m.objects.len(), 3);
    }
}
