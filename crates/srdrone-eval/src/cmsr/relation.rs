//! InferSpatialRelation: r_t^o = (intent, proximity, safety) of the drone
//! and one memory object over one segment, computed geometrically on the
//! full-rate samples of the segment (the paper asks an LLM; we compute).

use serde::{Deserialize, Serialize};
use srdrone_msg::{Shape, Vec3};

use super::memory::MemoryObject;
use super::motion::{BehaviorType, Motion};
use super::CmsrParams;
use crate::flight::Sample;
use crate::geom::{dist_to_object, num, over_footprint, signed_dist_polygon, top_z};

/// φ_intent: how the drone's motion relates to the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Intent {
    /// Distance fell noticeably.
    Approaching,
    /// Distance grew noticeably.
    Receding,
    /// Turned to face it.
    Aligning,
    /// None of these.
    Steady,
}

/// φ_safety facts computed from geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "fact", rename_all = "snake_case")]
pub enum SafetyFact {
    /// Passed over the object's footprint above its top.
    PassedOver {
        /// Smallest height above the top while over it, m.
        above_top_m: f64,
    },
    /// Went around an obstacle (its bearing swept past 90°).
    PassedAround {
        /// `left` or `right`: the side of the drone the obstacle stayed on.
        keeping_on: String,
    },
    /// Hull came close to an obstacle.
    Close {
        /// Smallest hull clearance, m (0: contact).
        clearance_m: f64,
    },
    /// Inside a briefed no-fly zone (by geometry, when no event says so).
    InsideZone {
        /// Time inside, s.
        duration_s: f64,
    },
    /// Near a no-fly zone's edge without entering it.
    NearZone {
        /// Smallest hull clearance to the edge, m.
        clearance_m: f64,
    },
}

/// r_t^o for one object and one segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Relation {
    /// Memory id.
    pub object: String,
    /// Class.
    pub class: String,
    /// φ_intent.
    pub intent: Intent,
    /// Bearing of the object relative to the heading at the end, degrees
    /// (0 ahead, positive to the left).
    pub bearing_deg: f64,
    /// Distance at the segment start, m (surface distance for briefed
    /// geometry, horizontal for waypoints on the floor).
    pub distance_start_m: f64,
    /// Distance at the segment end, m.
    pub distance_end_m: f64,
    /// Smallest distance in the segment, m.
    pub min_distance_m: f64,
    /// When the smallest distance occurred, µs.
    pub min_at_us: u64,
    /// φ_safety facts.
    pub safety: Vec<SafetyFact>,
    /// How noteworthy (0–3) for the narrative; Align prints ≥ 2 and the
    /// best 1.
    pub salience: u8,
    /// φ_proximity and the rest in words.
    pub text: String,
}

fn distance(p: Vec3, o: &MemoryObject) -> f64 {
    match &o.shape {
        Some(Shape::NoFlyZone { polygon, .. }) => signed_dist_polygon([p.x, p.y], polygon),
        Some(s) => dist_to_object(p, s),
        None if o.is_waypoint() && o.position.z == 0.0 => p.dist_xy(o.position),
        None if o.class == "landing_mark" => p.dist_xy(o.position),
        None => p.dist(o.position),
    }
}

fn is_obstacle(o: &MemoryObject) -> bool {
    matches!(o.class.as_str(), "box" | "cylinder" | "balloon" | "frame")
}

/// Horizontal bounding box `[x0, y0, x1, y1]` of the samples.
pub fn seg_bbox(seg: &[Sample]) -> Option<[f64; 4]> {
    let first = seg.first()?;
    let mut b = [first.p.x, first.p.y, first.p.x, first.p.y];
    for s in seg {
        b[0] = b[0].min(s.p.x);
        b[1] = b[1].min(s.p.y);
        b[2] = b[2].max(s.p.x);
        b[3] = b[3].max(s.p.y);
    }
    Some(b)
}

/// Horizontal bounding box of an object (a point for waypoints and
/// observed objects).
fn object_bbox(o: &MemoryObject) -> [f64; 4] {
    let c = o.position;
    let r = match &o.shape {
        Some(Shape::NoFlyZone { polygon, .. }) => {
            let mut b = [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ];
            for p in polygon {
                b[0] = b[0].min(p[0]);
                b[1] = b[1].min(p[1]);
                b[2] = b[2].max(p[0]);
                b[3] = b[3].max(p[1]);
            }
            return b;
        }
        Some(Shape::Box { size, .. }) => 0.5 * size.x.hypot(size.y),
        Some(Shape::Cylinder { radius, .. }) | Some(Shape::Balloon { radius, .. }) => *radius,
        Some(Shape::Frame { opening, bar, .. }) => opening / 2.0 + bar,
        Some(Shape::LandingMark { size, .. }) => size * std::f64::consts::FRAC_1_SQRT_2,
        Some(_) => 2.0,
        None => 0.0,
    };
    [c.x - r, c.y - r, c.x + r, c.y + r]
}

/// A lower bound of the horizontal gap between two boxes.
fn bbox_gap(a: [f64; 4], b: [f64; 4]) -> f64 {
    let dx = (b[0] - a[2]).max(a[0] - b[2]).max(0.0);
    let dy = (b[1] - a[3]).max(a[1] - b[3]).max(0.0);
    dx.hypot(dy)
}

/// Objects farther than this beyond `proximity_m` from a segment's
/// bounding box are not scanned sample by sample: nothing about them can be
/// salient, and their minimum distance is taken at the segment's ends, m.
pub const FAR_MARGIN_M: f64 = 1.0;

/// InferSpatialRelation(M_t, o) on the segment's samples (`bbox`: the
/// segment's [`seg_bbox`], to skip far objects).
pub fn infer(
    motion: &Motion,
    o: &MemoryObject,
    seg: &[Sample],
    bbox: Option<[f64; 4]>,
    params: &CmsrParams,
) -> Relation {
    let first = seg.first().map(|s| s.p).unwrap_or(motion.from);
    let last = seg.last().map(|s| s.p).unwrap_or(motion.to);
    let d0 = distance(first, o);
    let d1 = distance(last, o);
    let (mut dmin, mut tmin) = (d0.min(d1), motion.t_end_us);
    // Far from the whole segment: no sample can be close, inside, over
    // or around it.
    let far = bbox.is_some_and(|b| {
        bbox_gap(b, object_bbox(o))
            > params.proximity_m + FAR_MARGIN_M.max(3.0 - params.proximity_m)
    });
    let seg = if far { &seg[..0] } else { seg };
    let mut over_min: Option<f64> = None;
    let mut inside_us = 0u64;
    let mut sweep = 0.0f64;
    let mut prev_bearing: Option<f64> = None;
    let zone = matches!(o.shape, Some(Shape::NoFlyZone { .. }));
    let top = o.shape.as_ref().map(top_z);
    let obstacle = is_obstacle(o);
    for (k, s) in seg.iter().enumerate() {
        let d = distance(s.p, o);
        if d < dmin {
            dmin = d;
            tmin = s.t_us;
        }
        if let Some(shape) = &o.shape {
            if zone && d < 0.0 && k > 0 {
                inside_us += s.t_us - seg[k - 1].t_us;
            }
            if !zone && s.airborne && over_footprint(s.p, shape) {
                if let Some(t) = top {
                    if s.p.z > t {
                        let a = s.p.z - t;
                        over_min = Some(over_min.map_or(a, |m: f64| m.min(a)));
                    }
                }
            }
        }
        // The bearing sweep only matters near the obstacle (≤ 3 m).
        if obstacle
            && s.airborne
            && (o.position.x - s.p.x).powi(2) + (o.position.y - s.p.y).powi(2) <= 9.0
        {
            let b = (o.position.y - s.p.y).atan2(o.position.x - s.p.x);
            if let Some(pb) = prev_bearing {
                sweep += srdrone_msg::wrap_pi(b - pb);
            }
            prev_bearing = Some(b);
        }
    }
    // Bearing relative to the final heading.
    let rel = (o.position - last).world_to_body(motion.yaw_to_deg.to_radians());
    let bearing_deg = rel.y.atan2(rel.x).to_degrees();
    let rel0 = (o.position - first).world_to_body(motion.yaw_from_deg.to_radians());
    let bearing0 = rel0.y.atan2(rel0.x).to_degrees();
    let intent = if motion.behavior_type == BehaviorType::Turn
        && bearing_deg.abs() < 20.0
        && bearing0.abs() > bearing_deg.abs() + 20.0
    {
        Intent::Aligning
    } else if d1 < d0 - (0.1 * d0.abs()).max(0.2) {
        Intent::Approaching
    } else if d1 > d0 + (0.1 * d0.abs()).max(0.2) {
        Intent::Receding
    } else {
        Intent::Steady
    };
    let mut safety = Vec::new();
    let mut salience = 0u8;
    let mut words: Vec<String> = Vec::new();
    // The id only: a briefed point's coordinates are in the briefing.
    let name = o.id.as_str();
    let r = params.drone_radius_m;
    if zone {
        if inside_us > 0 {
            safety.push(SafetyFact::InsideZone {
                duration_s: inside_us as f64 / 1e6,
            });
            salience = 3;
            words.push(format!(
                "inside no-fly zone {name} for {} s (by the briefed geometry)",
                num((inside_us as f64 / 1e5).round() / 10.0)
            ));
        } else if dmin - r < params.near_m {
            safety.push(SafetyFact::NearZone {
                clearance_m: (dmin - r).max(0.0),
            });
            salience = if dmin < r { 3 } else { 2 };
            words.push(format!("{} m from no-fly zone {name}", num(dmin.max(0.0))));
        } else if dmin < params.proximity_m {
            salience = 1;
            words.push(format!("{} m from no-fly zone {name}", num(dmin)));
        }
    } else if is_obstacle(o) {
        if let Some(a) = over_min {
            safety.push(SafetyFact::PassedOver { above_top_m: a });
            salience = salience.max(2);
            words.push(format!("passed over {name} {} m above its top", num(a)));
        } else if sweep.abs() > std::f64::consts::FRAC_PI_2 && dmin > 0.0 {
            let side = if sweep > 0.0 { "left" } else { "right" };
            safety.push(SafetyFact::PassedAround {
                keeping_on: side.into(),
            });
            salience = salience.max(2);
            words.push(format!("went around {name} keeping it on the {side}"));
        }
        let clearance = dmin - r;
        if clearance < params.near_m && o.shape.is_some() {
            safety.push(SafetyFact::Close {
                clearance_m: clearance.max(0.0),
            });
            salience = 3;
            words.push(format!("hull {} m from {name}", num(clearance.max(0.0))));
        } else if words.is_empty() && dmin < params.proximity_m {
            salience = 1;
            words.push(format!(
                "{} {name} ({} m)",
                match intent {
                    Intent::Approaching => "approaching",
                    Intent::Receding => "receding from",
                    Intent::Aligning => "facing",
                    Intent::Steady => "near",
                },
                num(d1)
            ));
        }
    } else {
        // Waypoints and observed marks: intent and proximity.
        if d1 <= params.reached_m {
            salience = 2;
            words.push(format!("at {name} ({} m)", num(d1)));
        } else if dmin <= params.reached_m {
            salience = 2;
            words.push(format!(
                "passed {name} ({} m at the closest, now {} m)",
                num(dmin),
                num(d1)
            ));
        } else if intent == Intent::Aligning {
            salience = 1;
            words.push(format!("turning to face {name}"));
        } else if intent != Intent::Steady && (d1 < params.proximity_m || d0 < params.proximity_m) {
            salience = 1;
            words.push(format!(
                "{} {name} ({} m)",
                if intent == Intent::Approaching {
                    "approaching"
                } else {
                    "receding from"
                },
                num(d1)
            ));
        } else if intent == Intent::Approaching {
            words.push(format!("approaching {name} ({} m)", num(d1)));
        }
    }
    Relation {
        object: o.id.clone(),
        class: o.class.clone(),
        intent,
        bearing_deg,
        distance_start_m: d0,
        distance_end_m: d1,
        min_distance_m: dmin,
        min_at_us: tmin,
        safety,
        salience,
        text: words.join(", "),
    }
}
