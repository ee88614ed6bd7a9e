//! Plan-level checks of the reflector that compare the flown tree with the
//! mission and with what the flight evidence shows:
//!
//! * **logic** ([`logic_flaws`]): a `Fallback` that stops after an action
//!   that always succeeds (`TakeOff`, a move, a `Sleep`) so the mission's
//!   later steps never run; a search step written as a `Sequence` that can
//!   never succeed (it holds a `ForceFailure`) or that gives up after its
//!   first alternative; a search loop whose detector is missing;
//! * **route** ([`route_flaws`]): for path missions (moves, points, shapes
//!   with no search or obstacle), where each motion of the flight ended
//!   (T_sem positions) against the waypoints the mission asks for; the
//!   first motion that ends off the route is corrected (direction,
//!   distance, target) or the missing leg is inserted.
//!
//! Each finding carries its concrete edits in the description's data tail
//! as `edit={json}` entries, so the modification step only replays them.

use srdrone_bt::document::{Document, XmlNode};
use srdrone_bt::edit::{node_paths_with_nodes, EditOp, NodePath};
use srdrone_bt::parse::parse_str;
use srdrone_msg::geometry::Vec3;

use crate::fixtures::reference_manifest;
use crate::intent::{MissionIntent, Step};
use crate::judge::Evidence;
use crate::knowledge::{f, SceneKnowledge};
use crate::planner::{coord, plan, PlanOptions};
use crate::reflect::Finding;
use crate::xml::{fragment, node};

/// Where a motion node of a straight-line tree starts and ends.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Leg {
    /// Node path.
    pub path: String,
    /// Node ID.
    pub id: String,
    /// Position before.
    pub from: Vec3,
    /// Heading before, degrees.
    pub yaw: f64,
    /// Position after (as written).
    pub to: Vec3,
}

/// Body unit vector of a `Move<Dir>` node ID.
fn body_dir(id: &str) -> Option<Vec3> {
    Some(match id {
        "MoveForward" => Vec3::new(1.0, 0.0, 0.0),
        "MoveBack" => Vec3::new(-1.0, 0.0, 0.0),
        "MoveLeft" => Vec3::new(0.0, 1.0, 0.0),
        "MoveRight" => Vec3::new(0.0, -1.0, 0.0),
        "MoveUp" => Vec3::new(0.0, 0.0, 1.0),
        "MoveDown" => Vec3::new(0.0, 0.0, -1.0),
        _ => return None,
    })
}

fn to_world(b: Vec3, yaw_deg: f64) -> Vec3 {
    let (s, c) = yaw_deg.to_radians().sin_cos();
    Vec3::new(c * b.x - s * b.y, s * b.x + c * b.y, b.z)
}

fn to_body(w: Vec3, yaw_deg: f64) -> Vec3 {
    to_world(w, -yaw_deg)
}

fn parse_xyz(v: &str) -> Option<Vec3> {
    let n: Vec<f64> = v.split(';').filter_map(|x| x.trim().parse().ok()).collect();
    (n.len() == 3).then(|| Vec3::new(n[0], n[1], n[2]))
}

fn is_motion(id: &str) -> bool {
    id == "FlyToCoordinates" || body_dir(id).is_some()
}

fn is_detector(id: &str) -> bool {
    id.contains("Detect")
}

/// The motion legs of the straight-line part of `doc`'s main tree (through
/// `Sequence`s only), simulated from `start`; stops at the first node it
/// cannot follow (a loop, a blackboard target).
pub(crate) fn legs(doc: &Document, start: Vec3, start_yaw: f64) -> Vec<Leg> {
    fn walk(n: &XmlNode, path: &str, pos: &mut Vec3, yaw: &mut f64, out: &mut Vec<Leg>) -> bool {
        match n.id.as_str() {
            "Sequence" | "SequenceWithMemory" => {
                for (i, c) in n.children.iter().enumerate() {
                    let p = format!("{path}/{}[{i}]", c.id);
                    if !walk(c, &p, pos, yaw, out) {
                        return false;
                    }
                }
                true
            }
            "TakeOff" => {
                if let Some(t) = n.attr("takeoff_target").and_then(parse_xyz) {
                    pos.z = t.z;
                }
                true
            }
            "TurnLeft" | "TurnRight" => {
                let a: f64 = n
                    .attr("turn_attitude")
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(0.0);
                *yaw += if n.id == "TurnLeft" { a } else { -a };
                true
            }
            "FlyToCoordinates" => {
                let Some(t) = n.attr("coordinates").and_then(parse_xyz) else {
                    return false;
                };
                out.push(Leg {
                    path: path.to_string(),
                    id: n.id.clone(),
                    from: *pos,
                    yaw: *yaw,
                    to: t,
                });
                *pos = t;
                true
            }
            id if body_dir(id).is_some() => {
                let d: f64 = match n
                    .attr(&format!("{id}_distance"))
                    .and_then(|v| v.parse().ok())
                {
                    Some(d) => d,
                    None => return false,
                };
                let to = *pos + to_world(body_dir(id).unwrap_or_default(), *yaw).scale(d);
                out.push(Leg {
                    path: path.to_string(),
                    id: id.to_string(),
                    from: *pos,
                    yaw: *yaw,
                    to,
                });
                *pos = to;
                true
            }
            "Land" | "Sleep" | "Hover" | "HLand" => true,
            _ => false,
        }
    }
    let mut out = Vec::new();
    let Some(t) = doc.main_tree_def() else {
        return out;
    };
    let tree = doc.main_tree_id().unwrap_or("MainTree").to_string();
    let root = &t.root;
    let mut pos = start;
    let mut yaw = start_yaw;
    walk(
        root,
        &format!("{tree}/{}[0]", root.id),
        &mut pos,
        &mut yaw,
        &mut out,
    );
    out
}

/// Heading before every node of the straight-line part (turns applied).
fn yaw_at(doc: &Document, start_yaw: f64, path: &str) -> f64 {
    let mut yaw = start_yaw;
    for (p, n) in node_paths_with_nodes(doc) {
        if p == path {
            break;
        }
        if let Some(a) = n.attr("turn_attitude").and_then(|v| v.parse::<f64>().ok()) {
            match n.id.as_str() {
                "TurnLeft" => yaw += a,
                "TurnRight" => yaw -= a,
                _ => {}
            }
        }
    }
    yaw
}

/// Gives the evidence steps that name only their node ID (the T_sem text
/// does not print paths) the path of the tree node that ran: the next node
/// with that ID in execution (pre-)order, wrapping around for loops.
pub(crate) fn assign_paths(doc: &Document, ev: &mut Evidence) {
    let Some(main) = doc.main_tree_id().map(|m| format!("{m}/")) else {
        return;
    };
    let nodes: Vec<(String, String)> = node_paths_with_nodes(doc)
        .into_iter()
        .filter(|(p, n)| p.starts_with(&main) && n.children.is_empty())
        .map(|(p, n)| (p, n.id.clone()))
        .collect();
    let mut cursor = 0usize;
    for s in &mut ev.steps {
        if let Some(p) = &s.path {
            if let Some(i) = nodes.iter().position(|(q, _)| q == p) {
                cursor = i + 1;
            }
            continue;
        }
        let Some(id) = s.node_id.clone() else {
            continue;
        };
        let found = (cursor..nodes.len())
            .chain(0..cursor.min(nodes.len()))
            .find(|&i| nodes[i].1 == id);
        if let Some(i) = found {
            s.path = Some(nodes[i].0.clone());
            cursor = i + 1;
        }
    }
}

fn edit_tail(cause: &str, edits: &[EditOp]) -> String {
    let mut s = format!(" [cause={cause}");
    for e in edits {
        if let Ok(j) = serde_json::to_string(e) {
            s.push_str("; edit=");
            s.push_str(&j);
        }
    }
    s.push(']');
    s
}

/// The `edit=` entries of a description's data tail.
pub(crate) fn tail_edits(desc: &str) -> Vec<EditOp> {
    let Some(start) = desc.rfind(" [cause=") else {
        return Vec::new();
    };
    let tail = &desc[start + 2..];
    let tail = tail.strip_suffix(']').unwrap_or(tail);
    tail.split("; ")
        .filter_map(|kv| kv.strip_prefix("edit="))
        .filter_map(|j| serde_json::from_str(j).ok())
        .collect()
}

pub(crate) fn finding(
    cause: &str,
    layer: &'static str,
    path: Option<String>,
    text: String,
    edits: &[EditOp],
) -> Finding {
    Finding {
        cause: cause.to_string(),
        layer,
        node_path: path,
        description: format!("{text}{}", edit_tail(cause, edits)),
    }
}

fn ran(ev: &Evidence, path: &str) -> bool {
    let sub = format!("{path}/");
    ev.steps.iter().any(|s| {
        s.path
            .as_deref()
            .is_some_and(|p| p == path || p.starts_with(&sub))
    })
}

fn step_ok(ev: &Evidence, path: &str) -> Option<bool> {
    ev.steps
        .iter()
        .rev()
        .find(|s| s.path.as_deref() == Some(path))
        .and_then(|s| s.ok)
}

fn contains_detector(n: &XmlNode) -> bool {
    is_detector(&n.id) || n.children.iter().any(contains_detector)
}

fn detector_ids(n: &XmlNode, out: &mut Vec<String>) {
    if is_detector(&n.id) {
        out.push(n.id.clone());
    }
    for c in &n.children {
        detector_ids(c, out);
    }
}

fn first_detector(n: &XmlNode) -> Option<&XmlNode> {
    if is_detector(&n.id) {
        return Some(n);
    }
    n.children.iter().find_map(first_detector)
}

/// Logic-layer flaws of the tree, confirmed by the evidence.
pub(crate) fn logic_flaws(
    doc: &Document,
    ev: &Evidence,
    planned: Option<&Document>,
    mission_turns: bool,
) -> Vec<Finding> {
    let paths = node_paths_with_nodes(doc);
    let mut out = Vec::new();
    for (p, n) in &paths {
        let kids = &n.children;
        match n.id.as_str() {
            "Fallback" | "ReactiveFallback" if kids.len() >= 2 => {
                // A Fallback stops at the first child that succeeds: an
                // action that always succeeds makes the rest dead code.
                let first = &kids[0];
                let always = first.children.is_empty()
                    && (is_motion(&first.id)
                        || matches!(first.id.as_str(), "TakeOff" | "Sleep" | "Land" | "Hover")
                        || first.id.starts_with("Turn"));
                let rest_ran = kids
                    .iter()
                    .enumerate()
                    .skip(1)
                    .any(|(i, c)| ran(ev, &format!("{p}/{}[{i}]", c.id)));
                if always && !rest_ran {
                    let e = EditOp::ChangeControl {
                        path: p.clone(),
                        new_id: "Sequence".into(),
                    };
                    out.push(finding(
                        "wrong_control",
                        "logic",
                        Some(p.clone()),
                        format!(
                            "{p} is a Fallback: it stopped when its first child {} succeeded, so the mission's next {} step(s) never ran; the steps must run in order (Sequence)",
                            first.id,
                            kids.len() - 1
                        ),
                        &[e],
                    ));
                }
            }
            "Sequence" | "SequenceWithMemory" | "ReactiveSequence" if kids.len() >= 2 => {
                // detect-or-turn written as a Sequence: it can never succeed.
                let has_ff = kids.iter().any(|c| c.id == "ForceFailure");
                let has_det = kids.iter().any(|c| is_detector(&c.id))
                    || kids.iter().any(|c| {
                        c.id == "Sequence" && c.children.iter().any(|x| is_detector(&x.id))
                    });
                if has_ff && has_det {
                    out.push(finding(
                        "wrong_control",
                        "logic",
                        Some(p.clone()),
                        format!(
                            "{p} is a Sequence holding a ForceFailure: it fails on every pass, so the search never turns to look elsewhere; detect-or-turn is a Fallback"
                        ),
                        &[EditOp::ChangeControl {
                            path: p.clone(),
                            new_id: "Fallback".into(),
                        }],
                    ));
                    continue;
                }
                // Alternatives of a search written as a Sequence: the first
                // failed search ends the whole search.
                let mut ids = Vec::new();
                detector_ids(n, &mut ids);
                let alternatives = kids.len() >= 2
                    && kids.iter().all(contains_detector)
                    && !ids.is_empty()
                    && ids.iter().all(|i| *i == ids[0]);
                if alternatives {
                    let first_path = format!("{p}/{}[0]", kids[0].id);
                    let first_failed =
                        ran(ev, &first_path) && step_ok(ev, &first_path) != Some(true);
                    let rest_ran = kids
                        .iter()
                        .enumerate()
                        .skip(1)
                        .any(|(i, c)| ran(ev, &format!("{p}/{}[{i}]", c.id)));
                    let found = ev.steps.iter().any(|s| !s.detections.is_empty());
                    if first_failed && !rest_ran && !found {
                        out.push(finding(
                            "wrong_control",
                            "logic",
                            Some(p.clone()),
                            format!(
                                "{p} runs its {} searches as a Sequence: the first search failed and ended it; the searches are alternatives (Fallback)",
                                kids.len()
                            ),
                            &[EditOp::ChangeControl {
                                path: p.clone(),
                                new_id: "Fallback".into(),
                            }],
                        ));
                    }
                }
            }
            _ => {}
        }
    }
    // A turn right before a detector in a mission that asks for no turn and
    // no search: the detector looks the wrong way (and through
    // a blurred image).
    if !mission_turns {
        for (p, n) in &paths {
            if !matches!(n.id.as_str(), "Sequence" | "SequenceWithMemory") {
                continue;
            }
            for i in 0..n.children.len().saturating_sub(1) {
                let (a, b) = (&n.children[i], &n.children[i + 1]);
                let turn = matches!(a.id.as_str(), "TurnLeft" | "TurnRight");
                if turn && contains_detector(b) && !b.children.iter().any(|c| c.id == "Fallback") {
                    let tp = format!("{p}/{}[{i}]", a.id);
                    if !ran(ev, &tp) {
                        continue;
                    }
                    out.push(finding(
                        "extra_turn",
                        "action",
                        Some(tp.clone()),
                        format!(
                            "{tp} turns the drone {}° right before {} although the mission asks for no turn, so the detector looks the wrong way through a blurred image: remove the turn",
                            a.attr("turn_attitude").unwrap_or("?"),
                            b.id
                        ),
                        &[EditOp::RemoveNode { path: tp }],
                    ));
                    return out;
                }
            }
        }
    }
    // One option of a search grid without its detector: the option
    // "succeeds" after flying there, so the search ends without looking.
    for (p, n) in &paths {
        if n.id != "Fallback" || n.children.len() < 3 {
            continue;
        }
        let with: Vec<&XmlNode> = n
            .children
            .iter()
            .filter(|c| c.id == "Sequence" && c.children.iter().any(|x| is_detector(&x.id)))
            .collect();
        if with.len() * 2 < n.children.len() {
            continue;
        }
        let Some(det) = with
            .first()
            .and_then(|c| c.children.iter().find(|x| is_detector(&x.id)))
        else {
            continue;
        };
        for (i, c) in n.children.iter().enumerate() {
            let cp = format!("{p}/{}[{i}]", c.id);
            let blind = c.id == "Sequence"
                && !c.children.is_empty()
                && !contains_detector(c)
                && c.children.iter().all(|x| is_motion(&x.id));
            let later_ran = n
                .children
                .iter()
                .enumerate()
                .skip(i + 1)
                .any(|(j, x)| ran(ev, &format!("{p}/{}[{j}]", x.id)));
            if blind && ran(ev, &cp) && !later_ran {
                out.push(finding(
                    "missing_detector",
                    "logic",
                    Some(cp.clone()),
                    format!(
                        "Search option {cp} flies but never looks, and its success ended the search: add {} at its end",
                        det.id
                    ),
                    &[EditOp::InsertChild {
                        parent: cp.clone(),
                        index: c.children.len(),
                        xml: fragment(det),
                    }],
                ));
            }
        }
    }
    // A search loop with its detector missing: Fallback{ForceFailure{turn}}
    // under a retry.
    for (p, n) in &paths {
        if n.id != "Fallback" || contains_detector(n) {
            continue;
        }
        let turns_only = n.children.len() == 1 && n.children[0].id == "ForceFailure";
        let under_retry = NodePath::parse(p)
            .ok()
            .and_then(|np| np.parent())
            .and_then(|pp| paths.iter().find(|(q, _)| *q == pp.to_string()))
            .is_some_and(|(_, x)| x.id == "RetryUntilSuccessful");
        if !(turns_only && under_retry) {
            continue;
        }
        // The detector: one from the same tree, else the planner's.
        let det = doc
            .main_tree_def()
            .and_then(|t| first_detector(&t.root))
            .or_else(|| {
                planned
                    .and_then(|d| d.main_tree_def())
                    .and_then(|t| first_detector(&t.root))
            })
            .cloned();
        let Some(det) = det else { continue };
        out.push(finding(
            "missing_detector",
            "logic",
            Some(p.clone()),
            format!(
                "The search loop at {p} only turns: it has no detector, so it can never find anything; put {} back as its first option",
                det.id
            ),
            &[EditOp::InsertChild {
                parent: p.clone(),
                index: 0,
                xml: fragment(&det),
            }],
        ));
    }
    out
}

/// True for missions made only of moves, turns, points and shapes.
pub(crate) fn is_path_mission(intent: &MissionIntent) -> bool {
    !intent.avoid_no_fly_zones
        && intent.steps.iter().all(|s| {
            matches!(
                s,
                Step::TakeOff { .. }
                    | Step::Land
                    | Step::Move { .. }
                    | Step::Turn { .. }
                    | Step::FlyTo { .. }
                    | Step::Shape { .. }
                    | Step::Hover { .. }
            )
        })
}

/// The offline planner's own tree for the mission (the waypoints it asks for).
pub(crate) fn planned_tree(instruction: &str, briefing: &str) -> Option<Document> {
    let k = SceneKnowledge::from_briefing_text(briefing);
    let p = plan(
        instruction,
        &k,
        &reference_manifest(),
        &PlanOptions::default(),
    )
    .ok()?;
    parse_str(&p.xml).ok()
}

const TOL: f64 = 0.35;

/// A motion from `from` (heading `yaw`) to `to`: a body-axis move when the
/// displacement is along one axis, else a flight to the point.
fn motion_to(from: Vec3, yaw: f64, to: Vec3) -> XmlNode {
    let d = to - from;
    let b = to_body(Vec3::new(d.x, d.y, 0.0), yaw);
    let (ax, ay) = (b.x.abs(), b.y.abs());
    let axis = if ay < 0.12 && ax > 0.2 {
        Some(if b.x > 0.0 {
            ("MoveForward", ax)
        } else {
            ("MoveBack", ax)
        })
    } else if ax < 0.12 && ay > 0.2 {
        Some(if b.y > 0.0 {
            ("MoveLeft", ay)
        } else {
            ("MoveRight", ay)
        })
    } else {
        None
    };
    match axis {
        Some((id, dist)) if (to.z - from.z).abs() < 0.15 => {
            node(id, &[(&format!("{id}_distance"), f(dist))])
        }
        _ => node("FlyToCoordinates", &[("coordinates", coord(to))]),
    }
}

/// The motion to `to` in the style of `like`: a flight to a point when
/// `like` is one (its altitude kept), else a body-axis move if possible.
fn motion_like(like: &XmlNode, from: Vec3, yaw: f64, to: Vec3) -> XmlNode {
    if like.id == "FlyToCoordinates" {
        let z = like
            .attr("coordinates")
            .and_then(parse_xyz)
            .map(|c| c.z)
            .unwrap_or(from.z);
        return node(
            "FlyToCoordinates",
            &[("coordinates", coord(Vec3::new(to.x, to.y, z)))],
        );
    }
    motion_to(from, yaw, Vec3::new(to.x, to.y, from.z))
}

fn flat(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, 0.0)
}

fn near(a: Vec3, b: Vec3) -> bool {
    flat(a).dist_xy(flat(b)) <= TOL
}

/// Route flaws of a path mission: the first motion that ends off the
/// mission's waypoints is corrected, or the missing legs are inserted.
pub(crate) fn route_flaws(
    doc: &Document,
    ev: &Evidence,
    k: &SceneKnowledge,
    planned: &Document,
) -> Vec<Finding> {
    let start = k.start.position;
    let syaw = k.start.yaw_deg;
    let mut want: Vec<Vec3> = legs(planned, start, syaw).iter().map(|l| l.to).collect();
    // A first waypoint at the start (lining up on a shape's first corner)
    // is met before any motion.
    while want.len() > 1 && near(want[0], start) {
        want.remove(0);
    }
    if want.is_empty() {
        return Vec::new();
    }
    let paths = node_paths_with_nodes(doc);
    let node_at = |p: &str| paths.iter().find(|(q, _)| q == p).map(|(_, n)| *n);
    // The flown motions with their start and end positions (T_sem).
    let mut flown: Vec<(String, String, Vec3, Vec3)> = Vec::new();
    let mut at = start;
    for s in &ev.steps {
        let (Some(p), Some(pos)) = (&s.path, s.pos) else {
            continue;
        };
        let Some(n) = node_at(p) else { continue };
        if is_motion(&n.id) {
            flown.push((p.clone(), n.id.clone(), at, pos));
        }
        at = pos;
    }
    // The waypoint order, or its reverse for a closed loop.
    let mut candidates = vec![want.clone()];
    if want.len() >= 3 && near(want[0], *want.last().unwrap_or(&want[0])) {
        let mut r: Vec<Vec3> = want[..want.len() - 1].to_vec();
        r.reverse();
        r.push(want[want.len() - 1]);
        candidates.push(r);
    }
    let score = |w: &[Vec3]| {
        let mut i = 0;
        for (_, _, _, end) in &flown {
            if i < w.len() && near(*end, w[i]) {
                i += 1;
            } else {
                break;
            }
        }
        i
    };
    let w = candidates
        .into_iter()
        .max_by_key(|c| score(c))
        .unwrap_or(want);
    let mut i = 0;
    for (p, id, from, end) in &flown {
        if i >= w.len() {
            break;
        }
        if near(*end, w[i]) {
            i += 1;
            continue;
        }
        let yaw = yaw_at(doc, syaw, p);
        let Some(n) = node_at(p) else { break };
        // A later waypoint reached: the legs before it are missing.
        if let Some(j) = (i + 1..w.len()).find(|&j| near(*end, w[j])) {
            let Ok(np) = NodePath::parse(p) else { break };
            let Some(par) = np.parent() else { break };
            let idx = np.index();
            let mut edits = Vec::new();
            let mut cur = *from;
            for (m, q) in w[i..j].iter().enumerate() {
                let q = Vec3::new(q.x, q.y, from.z);
                edits.push(EditOp::InsertChild {
                    parent: par.to_string(),
                    index: idx + m,
                    xml: fragment(&motion_like(n, cur, yaw, q)),
                });
                cur = q;
            }
            // The node after the inserted legs now starts at w[j-1]: fit it.
            let fixed = motion_like(n, cur, yaw, w[j]);
            let shifted = format!("{par}/{}[{}]", n.id, idx + (j - i));
            if fixed.id != n.id || !same_ports(&fixed, n) {
                edits.push(replace(&shifted, n, &fixed));
            }
            return vec![finding(
                "route",
                "action",
                Some(p.clone()),
                format!(
                    "{id} at {p} ended at ({}, {}), waypoint {} of the route, but waypoint(s) {} before it were never flown: insert the missing leg(s)",
                    f(end.x),
                    f(end.y),
                    j + 1,
                    (i + 1..=j).map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
                ),
                &edits,
            )];
        }
        // Off the route: aim this motion at the waypoint it should reach.
        let fixed = motion_like(n, *from, yaw, w[i]);
        let e = replace(p, n, &fixed);
        return vec![finding(
            "route",
            "action",
            Some(p.clone()),
            format!(
                "{id} at {p} flew from ({}, {}) to ({}, {}) but the mission's next waypoint is ({}, {}): {}",
                f(from.x),
                f(from.y),
                f(end.x),
                f(end.y),
                f(w[i].x),
                f(w[i].y),
                describe_fix(n, &fixed)
            ),
            &[e],
        )];
    }
    if i < w.len() && i > 0 {
        // The flight stopped short: append the missing legs after the last
        // motion that was on the route.
        let Some((p, _, _, end)) = flown.last().cloned() else {
            return Vec::new();
        };
        let Ok(np) = NodePath::parse(&p) else {
            return Vec::new();
        };
        let Some(par) = np.parent() else {
            return Vec::new();
        };
        let yaw = yaw_at(doc, syaw, &p);
        let Some(last) = node_at(&p) else {
            return Vec::new();
        };
        let mut edits = Vec::new();
        let mut cur = end;
        for (m, q) in w[i..].iter().enumerate() {
            let q = Vec3::new(q.x, q.y, end.z);
            edits.push(EditOp::InsertChild {
                parent: par.to_string(),
                index: np.index() + 1 + m,
                xml: fragment(&motion_like(last, cur, yaw, q)),
            });
            cur = q;
        }
        return vec![finding(
            "route",
            "action",
            Some(p.clone()),
            format!(
                "The flight's motions end at ({}, {}) after waypoint {} of {}: the leg(s) to the remaining waypoint(s) are missing; insert them after {p}",
                f(end.x),
                f(end.y),
                i,
                w.len()
            ),
            &edits,
        )];
    }
    Vec::new()
}

fn same_ports(a: &XmlNode, b: &XmlNode) -> bool {
    a.attrs.len() == b.attrs.len()
        && a.attrs.iter().all(|x| {
            b.attr(&x.name).is_some_and(|v| {
                v == x.value
                    || v.parse::<f64>()
                        .ok()
                        .zip(x.value.parse::<f64>().ok())
                        .is_some_and(|(p, q)| (p - q).abs() < 1e-6)
            })
        })
}

/// The smallest edit turning node `old` at `path` into `new`: a port change
/// when the node kind is kept, else a node replacement.
fn replace(path: &str, old: &XmlNode, new: &XmlNode) -> EditOp {
    if old.id == new.id && new.attrs.len() == 1 {
        EditOp::SetPort {
            path: path.to_string(),
            port: new.attrs[0].name.clone(),
            value: new.attrs[0].value.clone(),
        }
    } else {
        EditOp::ReplaceNode {
            path: path.to_string(),
            xml: fragment(new),
        }
    }
}

fn describe_fix(old: &XmlNode, new: &XmlNode) -> String {
    let v = |n: &XmlNode| {
        n.attrs
            .first()
            .map(|a| format!("{} {}", n.id, a.value))
            .unwrap_or_else(|| n.id.clone())
    };
    if old.id == new.id {
        format!("change {} to {}", v(old), v(new))
    } else if body_dir(&old.id).is_some() && body_dir(&new.id).is_some() {
        format!("wrong direction: {} instead of {}", v(new), v(old))
    } else {
        format!("replace {} with {}", v(old), v(new))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(x: &str) -> Document {
        parse_str(x).unwrap()
    }

    #[test]
    fn legs_follow_moves_turns_and_points() {
        let d = doc(
            r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
            <TakeOff takeoff_target="0;0;1.2"/><MoveForward MoveForward_distance="2"/>
            <TurnLeft turn_attitude="90"/><MoveForward MoveForward_distance="1"/>
            <FlyToCoordinates coordinates="0;0;1"/><Land/></Sequence></BehaviorTree></root>"#,
        );
        let l = legs(&d, Vec3::new(0.0, 0.0, 0.0), 0.0);
        assert_eq!(l.len(), 3);
        assert!(l[0].to.dist_xy(Vec3::new(2.0, 0.0, 0.0)) < 1e-9);
        assert!(
            l[1].to.dist_xy(Vec3::new(2.0, 1.0, 0.0)) < 1e-9,
            "{:?}",
            l[1]
        );
        assert_eq!(l[1].path, "MainTree/Sequence[0]/MoveForward[3]");
        assert!((l[0].to.z - 1.2).abs() < 1e-9);
    }

    #[test]
    fn motion_to_picks_a_body_axis_move() {
        let m = motion_to(Vec3::new(2.0, 0.0, 1.0), 0.0, Vec3::new(2.0, 2.0, 1.0));
        assert_eq!(m.id, "MoveLeft");
        assert_eq!(m.attr("MoveLeft_distance"), Some("2"));
        let m = motion_to(Vec3::new(2.0, 0.0, 1.0), 90.0, Vec3::new(2.0, 2.0, 1.0));
        assert_eq!(m.id, "MoveForward");
        let m = motion_to(Vec3::new(0.0, 0.0, 1.0), 0.0, Vec3::new(2.0, 2.0, 1.0));
        assert_eq!(m.id, "FlyToCoordinates");
    }

    #[test]
    fn tail_edits_round_trip() {
        let e = vec![EditOp::SetPort {
            path: "MainTree/Sequence[0]/MoveLeft[2]".into(),
            port: "MoveLeft_distance".into(),
            value: "2".into(),
        }];
        let d = format!("words; more words{}", edit_tail("route", &e));
        assert_eq!(tail_edits(&d), e);
    }
}
