//! DeriveMotion: the ego-motion semantics M_t of one pair (π_{t−1}, π_t).

use serde::{Deserialize, Serialize};
use srdrone_msg::{wrap_180, Pose, Vec3};

use crate::geom::{fmt_p, num};
use crate::trace::{NodeClass, TraceStep};

/// Moves smaller than this are "held position", m.
pub const MIN_MOVE_M: f64 = 0.10;
/// Turns smaller than this are "no turn", degrees.
pub const MIN_TURN_DEG: f64 = 5.0;

/// The discrete behaviour type of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BehaviorType {
    /// Left the ground.
    TakeOff,
    /// Came down to the ground (or tried to).
    Land,
    /// Horizontal or mixed translation.
    Translate,
    /// Mostly vertical up.
    Climb,
    /// Mostly vertical down (not a landing).
    Descend,
    /// Yaw change in place.
    Turn,
    /// Neither moved nor turned.
    Hold,
    /// Information capture (detector, search).
    Sense,
}

/// M_t = (behaviour type, displacement, orientation change) over an
/// interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    /// Behaviour type.
    pub behavior_type: BehaviorType,
    /// Interval start, µs (end of the previous state).
    pub t_start_us: u64,
    /// Interval end, µs (this state's capture time).
    pub t_end_us: u64,
    /// Position at the start, NWU m.
    pub from: Vec3,
    /// Position at the end, NWU m.
    pub to: Vec3,
    /// Displacement in the world frame, m.
    pub world: Vec3,
    /// Displacement in the body frame (forward, left, up) of the starting
    /// heading, m.
    pub body: Vec3,
    /// Yaw at the start, degrees.
    pub yaw_from_deg: f64,
    /// Yaw at the end, degrees.
    pub yaw_to_deg: f64,
    /// Signed yaw change, degrees (positive: left / counter-clockwise).
    pub yaw_change_deg: f64,
    /// Path length flown in the interval (from the full-rate segment), m.
    pub path_length_m: f64,
    /// Displacement in words ("moved forward 1 m to (1, 0, 1.2)").
    pub displacement_text: String,
    /// Orientation change in words ("turned left 90°, now facing +y").
    pub orientation_text: String,
}

/// "+x", "-y", … when `yaw_deg` is within 10° of an axis, else "yaw 37°".
pub fn facing(yaw_deg: f64) -> String {
    let y = wrap_180(yaw_deg);
    for (a, name) in [
        (0.0, "+x"),
        (90.0, "+y"),
        (180.0, "-x"),
        (-180.0, "-x"),
        (-90.0, "-y"),
    ] {
        if (y - a).abs() <= 10.0 {
            return format!("facing {name}");
        }
    }
    format!("facing yaw {:.0}°", y)
}

fn component(v: f64, pos: &str, neg: &str) -> Option<String> {
    (v.abs() >= MIN_MOVE_M)
        .then(|| format!("{} {} m", if v >= 0.0 { pos } else { neg }, num(v.abs())))
}

/// Body-frame words for a displacement, e.g. "forward 1.00 m, left 0.20 m".
pub fn body_words(b: Vec3) -> String {
    let parts: Vec<String> = [
        component(b.x, "forward", "back"),
        component(b.y, "left", "right"),
        component(b.z, "up", "down"),
    ]
    .into_iter()
    .flatten()
    .collect();
    parts.join(", ")
}

/// World-frame words, e.g. "+x 1 m, -y 0.2 m".
pub fn world_words(w: Vec3) -> String {
    let parts: Vec<String> = [
        component(w.x, "+x", "-x"),
        component(w.y, "+y", "-y"),
        component(w.z, "+z", "-z"),
    ]
    .into_iter()
    .flatten()
    .collect();
    parts.join(", ")
}

/// DeriveMotion(π_{t−1}, π_t): `prev` is the previous state (s_{t−1}),
/// `step` the current action; `path_length_m` comes from the full-rate
/// segment.
pub fn derive_motion(prev: Pose, t_prev_us: u64, step: &TraceStep, path_length_m: f64) -> Motion {
    let from = prev.position;
    let to = step.pose.position;
    let world = to - from;
    let body = world.world_to_body(prev.yaw_deg.to_radians());
    let yaw_change = wrap_180(step.pose.yaw_deg - prev.yaw_deg);
    let horiz = world.norm_xy();
    // Moved: some body-frame component reached MIN_MOVE_M (so the words
    // are never empty).
    let moved = [body.x, body.y, body.z]
        .iter()
        .any(|c| c.abs() >= MIN_MOVE_M);
    let turned = yaw_change.abs() >= MIN_TURN_DEG;
    let behavior_type = match step.node_id.as_str() {
        "TakeOff" => BehaviorType::TakeOff,
        "Land" | "HLand" => BehaviorType::Land,
        _ if step.class == NodeClass::InformationCapture && !moved => BehaviorType::Sense,
        _ if moved && world.z.abs() > 2.0 * horiz => {
            if world.z > 0.0 {
                BehaviorType::Climb
            } else {
                BehaviorType::Descend
            }
        }
        _ if moved => BehaviorType::Translate,
        _ if turned => BehaviorType::Turn,
        _ => BehaviorType::Hold,
    };
    // World frame: the end position (and the components in the JSON form).
    let displacement_text = match behavior_type {
        BehaviorType::TakeOff if horiz >= MIN_MOVE_M => {
            format!("took off to {} m at {}", num(to.z), fmt_p(to))
        }
        BehaviorType::TakeOff => format!("took off to {} m", num(to.z)),
        BehaviorType::Land if to.z <= 0.10 => format!("landed at {}", fmt_p(to)),
        BehaviorType::Land => format!(
            "descended to {} m at {} but is not on the ground",
            num(to.z),
            fmt_p(to)
        ),
        _ if !moved => "held position".to_string(),
        _ => format!("moved {} to {}", body_words(body), fmt_p(to)),
    };
    let orientation_text = if turned {
        format!(
            "turned {} {:.0}°, now {}",
            if yaw_change > 0.0 { "left" } else { "right" },
            yaw_change.abs(),
            facing(step.pose.yaw_deg)
        )
    } else {
        String::new()
    };
    Motion {
        behavior_type,
        t_start_us: t_prev_us,
        t_end_us: step.t_end_us,
        from,
        to,
        world,
        body,
        yaw_from_deg: prev.yaw_deg,
        yaw_to_deg: step.pose.yaw_deg,
        yaw_change_deg: yaw_change,
        path_length_m,
        displacement_text,
        orientation_text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words() {
        assert_eq!(facing(91.0), "facing +y");
        assert_eq!(facing(-179.0), "facing -x");
        assert_eq!(facing(37.0), "facing yaw 37°");
        // Facing +y, a world +y move is body forward.
        let b = Vec3::new(0.0, 1.0, 0.0).world_to_body(90f64.to_radians());
        assert_eq!(body_words(b), "forward 1 m");
        assert_eq!(
            body_words(Vec3::new(0.0, -0.5, 0.3)),
            "right 0.5 m, up 0.3 m"
        );
        assert_eq!(world_words(Vec3::new(0.0, -0.5, 0.3)), "-y 0.5 m, +z 0.3 m");
    }
}
