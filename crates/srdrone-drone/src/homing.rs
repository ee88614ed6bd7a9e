//! Back to the start between flights: the refinement loop flies a real
//! vehicle several times, and every flight must begin where the task
//! begins.
//!
//! [`return_plan`] writes a tree that retraces the path the last flight
//! flew, backwards, like ArduPilot's SmartRTL: the path was free when it was
//! flown, so it is the safest way back that the vehicle knows of (a straight
//! line home may cross the very obstacle or no-fly zone the plan went
//! around). The path is thinned to its corners (Ramer–Douglas–Peucker,
//! [`SIMPLIFY_M`]), then the tree climbs, flies the corners in reverse,
//! turns to the start heading above the start point and lands. It is an
//! ordinary plan for this library's nodes, so it is validated and flown
//! like any other; `srdrone run` flies it with the envelope enforcing, so
//! that no-fly zones are hard limits on the way back. Unlike SmartRTL it
//! does not cut out loops of the path, so the way back is as long as the
//! flight (minus what the thinning removes).

use srdrone_msg::{FlightLog, Start, Vec3};

/// Within this horizontal distance of the start the vehicle is there, m.
pub const AT_START_M: f64 = 0.3;
/// Within this heading difference of the start the vehicle is there, °.
pub const AT_START_DEG: f64 = 10.0;
/// Thinning tolerance of the retraced path, m.
pub const SIMPLIFY_M: f64 = 0.15;
/// Samples higher than this above the start are airborne, m.
const AIRBORNE_M: f64 = 0.3;
/// The lowest transit altitude above the start, m.
const MIN_TRANSIT_M: f64 = 0.8;

/// True when `position` / `yaw_deg` are at the task's start pose.
pub fn at_start(position: Vec3, yaw_deg: f64, start: &Start) -> bool {
    let d = (position - start.position).norm_xy();
    d <= AT_START_M && heading_error(yaw_deg, start.yaw_deg) <= AT_START_DEG
}

fn heading_error(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// The positions a flight flew, in order (its telemetry).
pub fn flown_path(log: &FlightLog) -> Vec<Vec3> {
    log.telemetry.iter().map(|s| s.position).collect()
}

/// The tree that brings a vehicle landed at `position` / `yaw_deg` back to
/// `start`, retracing `flown` (the positions of the flight that brought it
/// there, [`flown_path`]) when that flight ended near `position`; a straight
/// transit at the flight's highest altitude otherwise. Every waypoint is at
/// least `min_altitude_m` (the profile's limit) and 0.8 m above the start.
/// A vehicle on the start point that only faces the wrong way climbs,
/// turns and lands. `None` when the vehicle is already at the start.
pub fn return_plan(
    flown: &[Vec3],
    position: Vec3,
    yaw_deg: f64,
    start: &Start,
    min_altitude_m: f64,
) -> Option<String> {
    if at_start(position, yaw_deg, start) {
        return None;
    }
    let ground = start.position.z;
    let on_start = (position - start.position).norm_xy() <= AT_START_M;
    let airborne: Vec<Vec3> = flown
        .iter()
        .filter(|p| p.z - ground > AIRBORNE_M && p.is_finite())
        .copied()
        .collect();
    let ends_here = airborne
        .last()
        .is_some_and(|p| (*p - position).norm_xy() <= 1.0);
    let mut path: Vec<Vec3> = if ends_here && !on_start {
        let mut back = simplify(&airborne, SIMPLIFY_M);
        back.reverse();
        back
    } else {
        Vec::new()
    };
    let floor = ground + MIN_TRANSIT_M.max(min_altitude_m);
    for p in &mut path {
        p.z = p.z.max(floor);
    }
    let near = |p: &Vec3, q: Vec3| (*p - q).norm_xy() <= AT_START_M;
    // Climb straight up where the vehicle stands, to the altitude the last
    // flight came down from there; a straight transit flies at the last
    // flight's highest altitude.
    let cruise = if on_start {
        floor
    } else {
        airborne.iter().map(|p| p.z).fold(floor, f64::max)
    };
    let mut climb_to: Option<f64> = None;
    while path.first().is_some_and(|p| near(p, position)) {
        let z = path.remove(0).z;
        climb_to = Some(climb_to.map_or(z, |c: f64| c.max(z)));
    }
    let climb_to = climb_to
        .or_else(|| path.first().map(|p| p.z))
        .unwrap_or(cruise)
        .max(floor);
    // The end of the retrace is the original climb: one point above the
    // start replaces it, at the altitude the path reached the start.
    let mut over_start: Option<f64> = None;
    while path.last().is_some_and(|p| near(p, start.position)) {
        let z = path.pop().map_or(floor, |p| p.z);
        over_start = Some(over_start.map_or(z, |c: f64| c.max(z)));
    }
    let over_start_z = over_start
        .or_else(|| path.last().map(|p| p.z))
        .unwrap_or(climb_to)
        .max(floor);
    let mut body = String::new();
    body.push_str(&format!(
        "      <TakeOff takeoff_target=\"{}\"/>\n",
        xyz(Vec3::new(position.x, position.y, climb_to))
    ));
    for p in &path {
        body.push_str(&format!(
            "      <FlyToCoordinates coordinates=\"{}\"/>\n",
            xyz(*p)
        ));
    }
    body.push_str(&format!(
        "      <FlyToCoordinates coordinates=\"{}\"/>\n",
        xyz(Vec3::new(start.position.x, start.position.y, over_start_z))
    ));
    body.push_str(&format!(
        "      <SetYawAngle yaw=\"{}\"/>\n",
        num(start.yaw_deg)
    ));
    body.push_str("      <Land/>\n");
    Some(format!(
        "<root BTCPP_format=\"4\" main_tree_to_execute=\"ReturnToStart\">\n  \
         <BehaviorTree ID=\"ReturnToStart\">\n    <Sequence>\n{body}    </Sequence>\n  \
         </BehaviorTree>\n</root>\n"
    ))
}

fn num(v: f64) -> String {
    let s = format!("{:.2}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn xyz(p: Vec3) -> String {
    format!("{};{};{}", num(p.x), num(p.y), num(p.z))
}

/// Ramer–Douglas–Peucker: the points of `pts` needed to keep every
/// dropped point within `eps` of the polyline; the ends are always kept.
pub fn simplify(pts: &[Vec3], eps: f64) -> Vec<Vec3> {
    if pts.len() <= 2 {
        return pts.to_vec();
    }
    let mut keep = vec![false; pts.len()];
    keep[0] = true;
    keep[pts.len() - 1] = true;
    // An explicit stack: an hour of telemetry must not recurse 180 000 deep.
    let mut stack = vec![(0usize, pts.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (mut worst, mut at) = (0.0, a);
        for (i, p) in pts.iter().enumerate().take(b).skip(a + 1) {
            let d = segment_distance(*p, pts[a], pts[b]);
            if d > worst {
                worst = d;
                at = i;
            }
        }
        if worst > eps {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
    pts.iter()
        .zip(keep)
        .filter_map(|(p, k)| k.then_some(*p))
        .collect()
}

fn segment_distance(p: Vec3, a: Vec3, b: Vec3) -> f64 {
    let ab = b - a;
    let len2 = ab.dot(ab);
    if len2 <= 1e-12 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plan's FlyToCoordinates lines.
    fn fly_lines(plan: &str) -> Vec<&str> {
        plan.lines()
            .filter(|l| l.contains("FlyToCoordinates"))
            .collect()
    }

    /// Densely sampled straight legs through `corners`.
    fn legs(corners: &[Vec3]) -> Vec<Vec3> {
        let mut out = Vec::new();
        for w in corners.windows(2) {
            for k in 0..50 {
                out.push(w[0] + (w[1] - w[0]) * (k as f64 / 50.0));
            }
        }
        out.push(*corners.last().unwrap());
        out
    }

    #[test]
    fn simplify_keeps_corners_and_drops_the_rest() {
        let c = [
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(2.0, 0.0, 1.0),
            Vec3::new(2.0, 2.0, 1.0),
        ];
        let s = simplify(&legs(&c), 0.05);
        assert_eq!(s.len(), 3, "{s:?}");
        for (a, b) in s.iter().zip(c) {
            assert!((*a - b).norm() < 1e-9);
        }
    }

    #[test]
    fn at_start_means_no_plan() {
        let start = Start::default();
        assert!(return_plan(&[], Vec3::new(0.1, -0.1, 0.0), 5.0, &start, 0.0).is_none());
        assert!(return_plan(&[], Vec3::new(0.1, 0.0, 0.0), 90.0, &start, 0.0).is_some());
        assert!(at_start(Vec3::ZERO, 359.0, &start), "headings wrap");
    }

    #[test]
    fn the_way_back_retraces_the_detour_not_the_straight_line() {
        // Out around a zone: up, right 2, forward 4, left 2 (back on the
        // axis), down. The way back must go through (4, -2) and (0, -2).
        let corners = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 1.2),
            Vec3::new(0.0, -2.0, 1.2),
            Vec3::new(4.0, -2.0, 1.2),
            Vec3::new(4.0, 0.0, 1.2),
            Vec3::new(4.0, 0.0, 0.0),
        ];
        let plan = return_plan(
            &legs(&corners),
            Vec3::new(4.0, 0.0, 0.0),
            0.0,
            &Start::default(),
            0.3,
        )
        .unwrap();
        let fly = fly_lines(&plan);
        assert!(
            plan.contains("<TakeOff takeoff_target=\"4;0;1.2\"/>"),
            "{plan}"
        );
        assert_eq!(fly.len(), 3, "{plan}");
        assert!(fly[0].contains("\"4;-2;1.2\""), "{plan}");
        assert!(fly[1].contains("\"0;-2;1.2\""), "{plan}");
        assert!(fly[2].contains("\"0;0;1.2\""), "{plan}");
        assert!(plan.contains("<SetYawAngle yaw=\"0\"/>"));
        assert!(plan.trim_end().ends_with("</root>"));
    }

    #[test]
    fn a_vehicle_moved_by_hand_flies_straight_back() {
        let flown = legs(&[Vec3::new(0.0, 0.0, 1.0), Vec3::new(3.0, 0.0, 1.0)]);
        // It landed at (3, 0) but is now at (1, 5): the log is not its way back.
        let plan = return_plan(
            &flown,
            Vec3::new(1.0, 5.0, 0.0),
            30.0,
            &Start::default(),
            0.3,
        )
        .unwrap();
        let fly = fly_lines(&plan);
        assert_eq!(fly.len(), 1, "{plan}");
        assert!(fly[0].contains("\"0;0;1\""), "{plan}");
        assert!(plan.contains("takeoff_target=\"1;5;1\""), "{plan}");
    }

    #[test]
    fn only_the_heading_wrong_turns_on_the_spot_and_waypoints_keep_the_floor() {
        // Landed on the start, facing 90°: no retrace of the whole mission.
        let flown = legs(&[
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(3.0, 0.0, 1.0),
            Vec3::new(0.1, 0.0, 1.0),
        ]);
        let plan = return_plan(
            &flown,
            Vec3::new(0.1, 0.0, 0.0),
            90.0,
            &Start::default(),
            0.3,
        )
        .unwrap();
        let fly = fly_lines(&plan);
        assert_eq!(fly.len(), 1, "{plan}");
        assert!(fly[0].contains("\"0;0;0.8\""), "{plan}");
        // A profile floor above the transit minimum lifts every waypoint.
        let low = legs(&[
            Vec3::new(0.0, 0.0, 0.5),
            Vec3::new(3.0, 0.0, 0.5),
            Vec3::new(3.0, 2.0, 0.5),
        ]);
        let plan =
            return_plan(&low, Vec3::new(3.0, 2.0, 0.0), 0.0, &Start::default(), 1.5).unwrap();
        for l in plan
            .lines()
            .filter(|l| l.contains("coordinates=") || l.contains("takeoff_target="))
        {
            let z: f64 = l
                .rsplit(';')
                .next()
                .unwrap()
                .trim_end_matches("\"/>")
                .parse()
                .unwrap();
            assert!(z >= 1.5, "{l}\n{plan}");
        }
    }
}
