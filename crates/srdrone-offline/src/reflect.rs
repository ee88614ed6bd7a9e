//! The reflector: a failed verdict + the tree + the evidence → flaws per
//! layer ([`analyze`]) → structured edits in the edit language
//! ([`modify`]).
//!
//! Each cause has one rule. Analysis (which sees the briefing and the
//! evidence) computes the concrete numbers a fix needs — detour corners,
//! the missed target, scan waypoints, the distance to a detected frame —
//! and writes them into the flaw's description as a bracketed tail
//! (`[cause=nfz_entry; waypoints=(0.8, -0.6, 1.5) (2.2, -0.6, 1.5)]`), so the
//! modification step, which sees only the flaws and the tree, can act on
//! them. Rules:
//!
//! | cause | layer | edits |
//! |---|---|---|
//! | `nfz_entry` | mission/action | insert detour waypoints (shortest path around the grown zones) before the offending flight |
//! | `target_missed` | action | set the flight's coordinates to the target, or add a second approach |
//! | `not_detected` | logic | wrap a bare detector in a yaw-sweep loop; a sweep without waypoints gets a lawn-mower fallback; an exhausted search gets finer steps and settles |
//! | `blur` | action | insert a settle (`Sleep`) before every such detector |
//! | `frame_collision` | action | fly to `{frame_position}` (altitude from the detected centre); if it did, approach in two stages with a re-detection |
//! | `collision` | action | fly higher over the obstacle / detour with more clearance |
//! | `no_crossing` | action | continue further through the frame |
//! | `wrong_altitude` | action | set the flights' z to the asked altitude |
//! | `landing_off` | action | re-detect the mark from above and re-centre before landing |
//! | `no_landing` | logic | append `Land` |
//! | other failed node | action | retry it |
//!
//! Before these rules, the plan-level checks of `route.rs` run: logic flaws
//! the evidence confirms (a `Fallback` that stops after an action that
//! always succeeds, a detect-or-turn `Sequence`, search alternatives run as
//! a `Sequence`, a search without its detector, an unasked turn right
//! before a detector) and, for path missions, the route flown against the
//! mission's waypoints (wrong direction, distance, order, missing legs).

use srdrone_bt::document::{Document, XmlNode};
use srdrone_bt::edit::{node_paths_with_nodes, EditOp, NodePath};
use srdrone_bt::manifest::Manifest;
use srdrone_bt::parse::{parse_fragment, parse_str};
use srdrone_msg::geometry::Vec3;
use srdrone_msg::scene::Shape;

use crate::error::OfflineError;
use crate::geometry::{box_footprint, circle_footprint, shortest_safe_path, P2};
use crate::intent::{parse_instruction, PointRef, Step};
use crate::judge::{judge, Evidence, EvidenceKind, Judgment};
use crate::knowledge::{f, normalise, tuples, SceneKnowledge};
use crate::planner::{coord, position_key, usable};
use crate::route;
use crate::xml::{fragment, node, parent};

/// One flaw found by analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// Cause code (see the module table).
    pub cause: String,
    /// `action`, `logic` or `mission`.
    pub layer: &'static str,
    /// Node the flaw is at.
    pub node_path: Option<String>,
    /// What is wrong, with the bracketed data tail.
    pub description: String,
}

/// One experience: OPERATION, RATIONALE and its edits.
#[derive(Debug, Clone, PartialEq)]
pub struct Fix {
    /// `action`, `logic` or `mission`.
    pub layer: &'static str,
    /// OPERATION (imperative).
    pub operation: String,
    /// RATIONALE.
    pub rationale: String,
    /// The edits, in order.
    pub edits: Vec<EditOp>,
}

fn doc_of(tree_xml: &str) -> Result<Document, OfflineError> {
    parse_str(tree_xml).map_err(|e| OfflineError::BadTree(e.to_string()))
}

/// Classifies a free-text explanation into a cause code (for verdicts from
/// other judges and the "explanation only" ablation).
pub fn classify(explanation: &str) -> Option<&'static str> {
    let l = normalise(explanation);
    let rules: [(&str, &[&str]); 13] = [
        ("nfz_entry", &["no-fly", "no fly", "nfz", "restricted zone"]),
        ("blur", &["blur"]),
        (
            "frame_collision",
            &[
                "collided with square frame",
                "frame bar",
                "hit the frame",
                "collided with the frame",
                "collision with the frame",
                "collided with frame",
            ],
        ),
        ("collision", &["collid", "collision", "crash"]),
        (
            "no_crossing",
            &[
                "never passed through",
                "did not pass through",
                "not cross",
                "never crossed",
                "missed the opening",
            ],
        ),
        (
            "not_detected",
            &[
                "never detected",
                "not detected",
                "no detection",
                "was not found",
                "not found",
                "no balloon",
                "no frame",
                "no landing",
            ],
        ),
        ("landing_off", &["landed", "from the detected"]),
        ("no_landing", &["never landed", "did not land"]),
        ("wrong_altitude", &["instead of", "altitude", "height"]),
        ("target_missed", &["never came within", "target", "missed"]),
        ("corner_missed", &["corner"]),
        ("not_past", &["never got past", "not past"]),
        (
            "node_failed",
            &["failed", "failure", "timeout", "timed out"],
        ),
    ];
    // "never landed" must win over "landed".
    if l.contains("never landed") || l.contains("did not land") {
        return Some("no_landing");
    }
    rules
        .iter()
        .find(|(_, w)| w.iter().any(|x| l.contains(x)))
        .map(|(c, _)| *c)
}

fn data_tail(cause: &str, items: &[(&str, String)]) -> String {
    let mut s = format!(" [cause={cause}");
    for (k, v) in items {
        s.push_str(&format!("; {k}={v}"));
    }
    s.push(']');
    s
}

fn pts_text(p: &[Vec3]) -> String {
    p.iter()
        .map(|v| format!("({}, {}, {})", f(v.x), f(v.y), f(v.z)))
        .collect::<Vec<_>>()
        .join(" ")
}

fn parse_xyz(v: &str) -> Option<Vec3> {
    let n: Vec<f64> = v.split(';').filter_map(|x| x.trim().parse().ok()).collect();
    (n.len() == 3).then(|| Vec3::new(n[0], n[1], n[2]))
}

/// Hierarchical analysis: flaws per layer, with the data a fix needs.
pub fn analyze(
    instruction: &str,
    briefing: &str,
    tree_xml: &str,
    verdict: &Judgment,
    evidence_text: &str,
) -> Result<Vec<Finding>, OfflineError> {
    if verdict.success {
        return Ok(Vec::new());
    }
    let doc = doc_of(tree_xml)?;
    let k = SceneKnowledge::from_briefing_text(briefing);
    let mut ev = Evidence::from_text_of(evidence_text, tree_xml);
    route::assign_paths(&doc, &mut ev);
    // The cause: the verdict's own code, else re-judge, else the words.
    let cause = verdict
        .cause
        .clone()
        .or_else(|| {
            judge(
                EvidenceKind::Continuous,
                instruction,
                briefing,
                tree_xml,
                &ev,
            )
            .cause
        })
        .or_else(|| classify(&verdict.explanation).map(str::to_string))
        .unwrap_or_else(|| "node_failed".into());
    let intent = parse_instruction(instruction).ok();
    let paths = node_paths_with_nodes(&doc);
    let node_at = |p: &str| paths.iter().find(|(q, _)| q == p).map(|(_, n)| *n);
    let failing = verdict
        .failing_node
        .clone()
        .filter(|p| node_at(p).is_some());
    let alt = intent.as_ref().and_then(|i| i.altitude).unwrap_or(1.5);
    let layer = verdict.layer.unwrap_or("action");
    // Plan-level checks first: logic flaws the evidence confirms, then the
    // route of a path mission against its waypoints.
    let planned = route::planned_tree(instruction, briefing);
    let mission_turns = intent.as_ref().is_none_or(|i| {
        i.steps.iter().any(|s| {
            matches!(
                s,
                Step::Turn { .. } | Step::Shape { .. } | Step::Search { .. }
            )
        })
    });
    let logic = route::logic_flaws(&doc, &ev, planned.as_ref(), mission_turns);
    if !logic.is_empty() {
        return Ok(logic);
    }
    if let (Some(i), Some(pl)) = (&intent, &planned) {
        let safety = matches!(
            cause.as_str(),
            "collision" | "frame_collision" | "geofence" | "nfz_entry" | "wrong_altitude"
        );
        if route::is_path_mission(i) && !safety {
            let r = route::route_flaws(&doc, &ev, &k, pl);
            if !r.is_empty() {
                return Ok(r);
            }
        }
    }
    let mut out = Vec::new();
    let mut push = |cause: &str,
                    layer: &'static str,
                    path: Option<String>,
                    text: String,
                    data: Vec<(&str, String)>| {
        out.push(Finding {
            cause: cause.to_string(),
            layer,
            node_path: path,
            description: format!("{text}{}", data_tail(cause, &data)),
        });
    };
    match cause.as_str() {
        "nfz_entry" => {
            let path = failing.clone().or_else(|| first_flight(&paths));
            let target = path
                .as_deref()
                .and_then(node_at)
                .and_then(|n| n.attr("coordinates"))
                .and_then(parse_xyz);
            let prev = leg_start(&doc, &k, path.as_deref()).unwrap_or_else(|| {
                let step_idx = ev.steps.iter().position(|s| s.path == path);
                step_idx
                    .and_then(|i| ev.steps[..i].iter().rev().find_map(|s| s.pos))
                    .unwrap_or(Vec3::new(k.start.position.x, k.start.position.y, alt))
            });
            let zones: Vec<Vec<P2>> = k.no_fly_zones().iter().map(|(_, p)| p.to_vec()).collect();
            let mut corners = Vec::new();
            if let Some(t) = target {
                let bounds = Some([
                    [k.room.min.x + 0.3, k.room.min.y + 0.3],
                    [k.room.max.x - 0.3, k.room.max.y - 0.3],
                ]);
                if let Some(p) =
                    shortest_safe_path([prev.x, prev.y], [t.x, t.y], &zones, 0.65, bounds)
                {
                    corners = p[..p.len().saturating_sub(1)]
                        .iter()
                        .map(|c| Vec3::new(c[0], c[1], t.z.max(0.5)))
                        .collect();
                }
            }
            push(
                "nfz_entry",
                if tree_xml.contains("Detour corner") { "action" } else { "mission" },
                path,
                format!(
                    "The flight to the target crossed a no-fly zone: the plan {} the zones' polygons",
                    if tree_xml.contains("Detour corner") { "detours too tightly around" } else { "ignores" }
                ),
                vec![("waypoints", pts_text(&corners))],
            );
        }
        "target_missed" => {
            let target = intent.as_ref().and_then(|i| {
                i.steps.iter().rev().find_map(|s| match s {
                    Step::FlyTo { point }
                    | Step::Move {
                        to: Some(point), ..
                    } => match point {
                        PointRef::At(v) => Some(*v),
                        PointRef::Start => Some(k.start.position),
                        PointRef::Named(n) => k.point(n),
                    },
                    _ => None,
                })
            });
            let path = last_flight(&paths);
            let z = path
                .as_deref()
                .and_then(node_at)
                .and_then(|n| n.attr("coordinates"))
                .and_then(parse_xyz)
                .map(|p| p.z)
                .unwrap_or(alt);
            let t = target.map(|t| Vec3::new(t.x, t.y, if t.z > 0.0 { t.z } else { z }));
            push(
                "target_missed",
                "action",
                path,
                "The last flight does not end at the target point".into(),
                vec![("target", t.map(|t| pts_text(&[t])).unwrap_or_default())],
            );
        }
        "not_detected" | "blur" => {
            let det = failing
                .clone()
                .filter(|p| node_at(p).is_some_and(is_detector))
                .or_else(|| {
                    paths
                        .iter()
                        .find(|(_, n)| is_detector(n))
                        .map(|(p, _)| p.clone())
                });
            let structure = det
                .as_deref()
                .map(|p| search_structure(&doc, p))
                .unwrap_or(SearchShape::None);
            let down = det
                .as_deref()
                .and_then(node_at)
                .is_some_and(|n| n.id.starts_with("Down"));
            let wps = if down {
                down_grid(&k, alt)
            } else {
                forward_points(&k, alt)
            };
            if cause == "blur" {
                push("blur", "action", det, "The detector ran while the image was blurred right after a fast turn; it needs a settle before detecting".into(), vec![]);
            } else {
                let (layer, text) = match structure {
                    SearchShape::None => ("logic", "The detector runs once with no search loop: a single look cannot find a hidden object"),
                    SearchShape::Sweep => ("logic", "The yaw sweep from one place did not see the object: the search needs waypoints across the room"),
                    SearchShape::Waypoints => ("action", "The full search missed the object: scan in finer steps and let the image settle"),
                };
                push(
                    "not_detected",
                    layer,
                    det,
                    text.into(),
                    vec![("waypoints", pts_text(&wps))],
                );
            }
        }
        "frame_collision" => {
            let fly = paths
                .iter()
                .find(|(_, n)| {
                    n.id == "FlyToCoordinates"
                        && n.attr("coordinates").is_some_and(|c| c.contains("frame"))
                })
                .map(|(p, _)| p.clone());
            let (text, dist) = if fly.is_some() {
                // Distance from the detecting pose to the detected frame.
                let det = ev
                    .steps
                    .iter()
                    .find(|s| s.detections.iter().any(|d| d.0 == "frame"));
                let d = det
                    .and_then(|s| {
                        let fp = s
                            .detections
                            .iter()
                            .find(|d| d.0 == "frame")
                            .and_then(|d| d.1)?;
                        let at = s.pos?;
                        Some(at.dist_xy(fp))
                    })
                    .unwrap_or(2.0);
                ("The drone hit a frame bar on its way to the detected centre: the far detection was not precise enough; approach, then detect again", d)
            } else {
                ("The drone hit a frame bar: the crossing altitude was not taken from the detected frame centre", 0.0)
            };
            push(
                "frame_collision",
                "action",
                fly.or(failing.clone()),
                text.into(),
                vec![("distance", f(dist))],
            );
        }
        "collision" => {
            let over = intent
                .as_ref()
                .is_some_and(|i| i.steps.iter().any(|s| matches!(s, Step::FlyOver { .. })));
            let path = failing.clone().or_else(|| first_flight(&paths));
            let mut data = vec![];
            if !over {
                let target = path
                    .as_deref()
                    .and_then(node_at)
                    .and_then(|n| n.attr("coordinates"))
                    .and_then(parse_xyz);
                let prev = leg_start(&doc, &k, path.as_deref()).unwrap_or_else(|| {
                    let step_idx = ev.steps.iter().position(|s| s.path == path);
                    step_idx
                        .and_then(|i| ev.steps[..i].iter().rev().find_map(|s| s.pos))
                        .unwrap_or(k.start.position)
                });
                let polys: Vec<Vec<P2>> = k
                    .objects
                    .iter()
                    .filter_map(|o| match &o.shape {
                        Shape::Box {
                            center,
                            size,
                            yaw_deg,
                        } => Some(box_footprint(center.x, center.y, size.x, size.y, *yaw_deg)),
                        Shape::Cylinder { center, radius, .. } => {
                            Some(circle_footprint(center.x, center.y, *radius))
                        }
                        _ => None,
                    })
                    .collect();
                let mut polys = polys;
                // The leg ends inside the obstacle: the waypoint itself is
                // unreachable, drop it (the next leg is checked next flight).
                if let (Some(t), Some(p)) = (target, path.clone()) {
                    let inside = polys.iter().any(|q| {
                        crate::geometry::inside_convex(&crate::geometry::grow(q, 0.45), [t.x, t.y])
                    });
                    let siblings = p
                        .rsplit_once('/')
                        .and_then(|(pp, _)| paths.iter().find(|(q, _)| q == pp))
                        .map(|(_, n)| n.children.len())
                        .unwrap_or(0);
                    if inside && siblings > 2 {
                        return Ok(vec![route::finding(
                            "collision",
                            "action",
                            Some(p.clone()),
                            format!(
                                "{p} aims at ({}, {}), inside the obstacle it collided with: the waypoint cannot be reached; remove it",
                                f(t.x),
                                f(t.y)
                            ),
                            &[EditOp::RemoveNode { path: p }],
                        )]);
                    }
                }
                // Obstacles nobody briefed: the contact points of the flight
                // stand for them (a disc just beyond each contact).
                if let Some(t) = target {
                    for c in contact_points(&ev) {
                        let known = polys.iter().any(|p| {
                            crate::geometry::inside_convex(
                                &crate::geometry::grow(p, 0.35),
                                [c.x, c.y],
                            ) || p.iter().any(|q| (q[0] - c.x).hypot(q[1] - c.y) < 0.45)
                        });
                        if known {
                            continue;
                        }
                        let d = Vec3::new(t.x - prev.x, t.y - prev.y, 0.0);
                        let u = d.scale(1.0 / d.norm_xy().max(1e-6));
                        let centre = Vec3::new(c.x + 0.4 * u.x, c.y + 0.4 * u.y, 0.0);
                        polys.push(circle_footprint(centre.x, centre.y, 0.6));
                    }
                }
                if let Some(t) = target {
                    if let Some(p) =
                        shortest_safe_path([prev.x, prev.y], [t.x, t.y], &polys, 0.7, None)
                    {
                        let c: Vec<Vec3> = p[..p.len().saturating_sub(1)]
                            .iter()
                            .map(|c| Vec3::new(c[0], c[1], t.z))
                            .collect();
                        data.push(("waypoints", pts_text(&c)));
                    }
                }
            }
            push(
                "collision",
                "action",
                path,
                if over {
                    "The drone touched the obstacle it should fly over: fly higher".into()
                } else {
                    "The drone touched the obstacle: keep more clearance".into()
                },
                if over {
                    vec![("raise", "0.3".into())]
                } else {
                    data
                },
            );
        }
        "no_crossing" => {
            let mv = failing
                .clone()
                .filter(|p| {
                    node_at(p).is_some_and(|n| n.id.starts_with("Move") && n.id != "MoveForward")
                })
                .or_else(|| {
                    paths
                        .iter()
                        .rev()
                        .find(|(_, n)| n.id == "MoveForward")
                        .map(|(p, _)| p.clone())
                });
            push(
                "no_crossing",
                "action",
                mv.or(failing.clone()),
                "The drone stopped short of the frame's plane: continue further forward".into(),
                vec![],
            );
        }
        "wrong_altitude" => {
            push(
                "wrong_altitude",
                "action",
                failing.clone(),
                format!(
                    "The flight altitude differs from the {} m the instruction asks",
                    f(alt)
                ),
                vec![("z", f(alt))],
            );
        }
        "landing_off" => {
            let land = paths
                .iter()
                .rev()
                .find(|(_, n)| n.id == "Land" || n.id == "HLand")
                .map(|(p, _)| p.clone());
            push("landing_off", "action", land, "The landing point is off the mark: re-detect it from above and re-centre before landing".into(), vec![]);
        }
        "no_landing" => {
            push(
                "no_landing",
                "logic",
                None,
                "The plan does not end with a landing".into(),
                vec![],
            );
        }
        "not_over" | "not_past" | "corner_missed" | "wrong_order" => {
            push(
                &cause,
                "mission",
                failing.clone(),
                format!(
                    "The path does not follow the mission: {}",
                    verdict.explanation
                ),
                vec![],
            );
        }
        _ => {
            let mapped = match layer {
                "logic" => "logic",
                "mission" => "mission",
                _ => "action",
            };
            push(
                "node_failed",
                mapped,
                failing.clone(),
                format!("A node failed: {}", verdict.explanation),
                vec![],
            );
        }
    }
    Ok(out)
}

/// Where the flight of node `path` starts, by following the tree's
/// straight-line part from the start (the evidence lines may end with other
/// positions, e.g. an envelope warning's).
fn leg_start(doc: &Document, k: &SceneKnowledge, path: Option<&str>) -> Option<Vec3> {
    let path = path?;
    route::legs(doc, k.start.position, k.start.yaw_deg)
        .into_iter()
        .find(|l| l.path == path)
        .map(|l| l.from)
}

/// Contact points of the collisions the evidence reports
/// (`COLLIDED with box-1 at (1.7, 0.01, 1.53) at 5.2 s …`, or `NWU(…)`).
fn contact_points(ev: &Evidence) -> Vec<Vec3> {
    let mut out = Vec::new();
    for s in &ev.steps {
        for e in s.events.iter().filter(|e| e.kind == "collision") {
            let l = e.text.to_lowercase();
            let Some(i) = l.find("collided with") else {
                continue;
            };
            let rest = &l[i..];
            let Some(j) = rest.find('(') else { continue };
            let inner = &rest[j + 1..];
            let Some(k) = inner.find(')') else { continue };
            let n: Vec<f64> = inner[..k]
                .split(',')
                .filter_map(|x| x.trim().parse().ok())
                .collect();
            if n.len() == 3 {
                out.push(Vec3::new(n[0], n[1], n[2]));
            }
        }
    }
    out
}

fn is_detector(n: &XmlNode) -> bool {
    n.id.contains("Detect")
}

fn first_flight(paths: &[(String, &XmlNode)]) -> Option<String> {
    paths
        .iter()
        .find(|(_, n)| n.id == "FlyToCoordinates" || n.id.starts_with("Move"))
        .map(|(p, _)| p.clone())
}

fn last_flight(paths: &[(String, &XmlNode)]) -> Option<String> {
    paths
        .iter()
        .rev()
        .find(|(_, n)| n.id == "FlyToCoordinates" || n.id.starts_with("Move"))
        .map(|(p, _)| p.clone())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SearchShape {
    None,
    Sweep,
    Waypoints,
}

/// The search around detector `path`: bare, a yaw sweep, or sweeps at waypoints.
fn search_structure(doc: &Document, path: &str) -> SearchShape {
    let Some(sweep) = sweep_root(doc, path) else {
        // A Fallback of Sequences containing this detector = a waypoint grid.
        let np = NodePath::parse(path).ok();
        let in_grid = np
            .and_then(|p| p.parent())
            .and_then(|p| p.parent())
            .and_then(|gp| srdrone_bt::edit::resolve(doc, &gp.to_string()).ok())
            .is_some_and(|g| g.id == "Fallback" && g.children.len() > 2);
        return if in_grid {
            SearchShape::Waypoints
        } else {
            SearchShape::None
        };
    };
    let np = NodePath::parse(&sweep).ok();
    let parent = np.and_then(|p| p.parent()).and_then(|pp| {
        srdrone_bt::edit::resolve(doc, &pp.to_string())
            .ok()
            .cloned()
    });
    match parent {
        Some(p) if p.id == "Fallback" && p.children.len() > 1 => SearchShape::Waypoints,
        Some(p) if p.id == "Sequence" && p.children.iter().any(|c| c.id == "FlyToCoordinates") => {
            SearchShape::Waypoints
        }
        _ => SearchShape::Sweep,
    }
}

/// The `RetryUntilSuccessful` of the sweep that contains detector `path`, if any.
fn sweep_root(doc: &Document, path: &str) -> Option<String> {
    let np = NodePath::parse(path).ok()?;
    let mut cur = np.parent();
    // detector ← (Sequence settle)? ← Fallback ← RetryUntilSuccessful
    for _ in 0..3 {
        let p = cur?;
        let n = srdrone_bt::edit::resolve(doc, &p.to_string()).ok()?;
        if n.id == "RetryUntilSuccessful" && n.children.first().is_some_and(|c| c.id == "Fallback")
        {
            return Some(p.to_string());
        }
        cur = p.parent();
    }
    None
}

fn forward_points(k: &SceneKnowledge, alt: f64) -> Vec<Vec3> {
    let r = &k.room;
    let mut v = Vec::new();
    for fx in [0.25, 0.75] {
        for fy in [0.25, 0.75] {
            v.push(Vec3::new(
                r.min.x + fx * (r.max.x - r.min.x),
                r.min.y + fy * (r.max.y - r.min.y),
                alt,
            ));
        }
    }
    v
}

fn down_grid(k: &SceneKnowledge, alt: f64) -> Vec<Vec3> {
    let r = &k.room;
    let mut v = Vec::new();
    let s = 1.2;
    let mut x = r.min.x + 0.8;
    let mut row = 0;
    while x <= r.max.x - 0.8 {
        let mut ys: Vec<f64> = Vec::new();
        let mut y = r.min.y + 0.8;
        while y <= r.max.y - 0.8 {
            ys.push(y);
            y += s;
        }
        if row % 2 == 1 {
            ys.reverse();
        }
        v.extend(ys.into_iter().map(|y| Vec3::new(x, y, alt)));
        x += s;
        row += 1;
    }
    v
}

/// The bracketed data of a flaw description.
fn data(desc: &str, key: &str) -> Option<String> {
    let start = desc.rfind("[cause=")?;
    let tail = desc[start + 1..].trim_end_matches(']');
    tail.split("; ")
        .find_map(|kv| kv.strip_prefix(&format!("{key}=")).map(str::to_string))
}

fn cause_of(desc: &str) -> Option<String> {
    data(desc, "cause")
}

/// Node-level modification: edits for each finding, checked against the
/// strategy space (`allowed` node IDs; empty = everything in `manifest`).
pub fn modify(
    tree_xml: &str,
    findings: &[Finding],
    manifest: &Manifest,
    allowed: &[String],
) -> Result<Vec<Fix>, OfflineError> {
    let doc = doc_of(tree_xml)?;
    let ok =
        |id: &str| (allowed.is_empty() || allowed.iter().any(|a| a == id)) && usable(manifest, id);
    let paths = node_paths_with_nodes(&doc);
    let node_at = |p: &str| paths.iter().find(|(q, _)| q == p).map(|(_, n)| *n);
    let mut fixes = Vec::new();
    for fnd in findings {
        // Findings of the plan-level checks carry their edits.
        let carried = route::tail_edits(&fnd.description);
        if !carried.is_empty() {
            let text = fnd
                .description
                .rfind(" [cause=")
                .map(|i| &fnd.description[..i])
                .unwrap_or(&fnd.description);
            let (why, what) = match text.rsplit_once(": ") {
                Some((a, b)) => (a.to_string(), b.to_string()),
                None => (text.to_string(), text.to_string()),
            };
            let mut op = what;
            if let Some(c) = op.get(..1) {
                op = format!("{}{}", c.to_uppercase(), &op[1..]);
            }
            fixes.push(Fix {
                layer: fnd.layer,
                operation: op,
                rationale: why,
                edits: carried,
            });
            continue;
        }
        let cause = cause_of(&fnd.description).unwrap_or_else(|| fnd.cause.clone());
        let target = fnd.node_path.clone();
        let mut edits = Vec::new();
        let (operation, rationale): (String, String);
        match cause.as_str() {
            "nfz_entry" => {
                let Some((p, corners, inserts)) = waypoints_before(&fnd.description, &target)
                else {
                    continue;
                };
                edits.extend(inserts);
                operation = format!(
                    "Insert {} detour waypoint(s) {} before {p}",
                    corners.len(),
                    pts_text(&corners)
                );
                rationale = "The straight leg crossed a no-fly zone; the waypoints are the corners of the shortest path around the zones grown by a safety margin".into();
            }
            "target_missed" => {
                let Some(t) =
                    data(&fnd.description, "target").and_then(|w| tuples(&w).first().copied())
                else {
                    continue;
                };
                let Some(p) = target.clone() else { continue };
                let Some(n) = node_at(&p) else { continue };
                if n.id == "FlyToCoordinates"
                    && n.attr("coordinates")
                        .and_then(parse_xyz)
                        .is_some_and(|c| c.dist_xy(t) > 0.1)
                {
                    edits.push(EditOp::SetPort {
                        path: p.clone(),
                        port: "coordinates".into(),
                        value: coord(t),
                    });
                    operation = format!("Set the coordinates of {p} to the target {}", coord(t));
                } else if n.id.starts_with("Move") {
                    edits.push(EditOp::ReplaceNode {
                        path: p.clone(),
                        xml: fragment(&node("FlyToCoordinates", &[("coordinates", coord(t))])),
                    });
                    operation = format!(
                        "Replace the relative move {p} with a flight to the target {}",
                        coord(t)
                    );
                } else {
                    let Some((par, idx)) = parent_and_index(&p) else {
                        continue;
                    };
                    edits.push(EditOp::InsertChild {
                        parent: par,
                        index: idx + 1,
                        xml: fragment(&node("FlyToCoordinates", &[("coordinates", coord(t))])),
                    });
                    operation = format!("Approach the target {} a second time after {p}", coord(t));
                }
                rationale = "The flight ended away from the target point; flying to its absolute coordinates removes the error".into();
            }
            "not_detected" => {
                let Some(p) = target.clone() else { continue };
                let Some(det) = node_at(&p).cloned() else {
                    continue;
                };
                let shape = search_structure(&doc, &p);
                let wps = data(&fnd.description, "waypoints")
                    .map(|w| tuples(&w))
                    .unwrap_or_default();
                let down = det.id.starts_with("Down");
                match (shape, down) {
                    (SearchShape::None, false) => {
                        if !(ok("TurnLeft")
                            && ok("ForceFailure")
                            && ok("RetryUntilSuccessful")
                            && ok("Fallback"))
                        {
                            continue;
                        }
                        // Replace the detector (or its retry) with a sweep loop.
                        let at = retry_parent(&doc, &p).unwrap_or(p.clone());
                        edits.push(EditOp::ReplaceSubtree {
                            path: at.clone(),
                            xml: fragment(&sweep(&det, 45.0)),
                        });
                        operation = format!("Wrap the detector {at} in a yaw-sweep loop (RetryUntilSuccessful over Fallback{{detect, turn 45°}})");
                        rationale = "A single detection only sees one heading; sweeping the heading looks all around before giving up".into();
                    }
                    (SearchShape::Sweep, false) => {
                        let Some(root) = sweep_root(&doc, &p) else {
                            continue;
                        };
                        let Some(sw) = node_at(&root).cloned() else {
                            continue;
                        };
                        let mut options = vec![sw.clone()];
                        for w in &wps {
                            options.push(parent(
                                "Sequence",
                                &[],
                                vec![
                                    node("FlyToCoordinates", &[("coordinates", coord(*w))]),
                                    sw.clone(),
                                ],
                            ));
                        }
                        edits.push(EditOp::ReplaceSubtree {
                            path: root.clone(),
                            xml: fragment(&parent("Fallback", &[], options)),
                        });
                        operation = format!("Extend the sweep {root} with the same sweep at {} waypoints across the room (lawn-mower)", wps.len());
                        rationale = "The object is not visible from the start; sweeping from several places covers the room".into();
                    }
                    (SearchShape::None, true) => {
                        let mut options = vec![det.clone()];
                        for w in &wps {
                            options.push(parent(
                                "Sequence",
                                &[],
                                vec![
                                    node("FlyToCoordinates", &[("coordinates", coord(*w))]),
                                    det.clone(),
                                ],
                            ));
                        }
                        edits.push(EditOp::ReplaceSubtree {
                            path: p.clone(),
                            xml: fragment(&parent("Fallback", &[], options)),
                        });
                        operation = format!("Replace the single down-camera look {p} with a lawn-mower search over {} waypoints", wps.len());
                        rationale = "The down camera sees only the floor below; a hidden mark needs a grid search".into();
                    }
                    _ => {
                        // An exhausted search: settle before every look, finer sweep steps.
                        if ok("Sleep") {
                            edits.extend(settle_edits(&paths, &det.id, 600));
                        }
                        for (q, n) in &paths {
                            if n.id == "TurnLeft"
                                && n.attr("turn_attitude")
                                    .and_then(|v| v.parse::<f64>().ok())
                                    .is_some_and(|a| a > 31.0)
                                && sweep_root_of_turn(&doc, q)
                            {
                                edits.push(EditOp::SetPort {
                                    path: q.clone(),
                                    port: "turn_attitude".into(),
                                    value: "30".into(),
                                });
                            }
                            if n.id == "RetryUntilSuccessful"
                                && n.children.first().is_some_and(|c| c.id == "Fallback")
                                && n.attr("num_attempts").is_some_and(|a| a != "13")
                            {
                                edits.push(EditOp::SetPort {
                                    path: q.clone(),
                                    port: "num_attempts".into(),
                                    value: "13".into(),
                                });
                            }
                        }
                        if edits.is_empty() {
                            continue;
                        }
                        operation = "Scan in 30° steps and pause before each detection".into();
                        rationale = "The whole search ran and still missed the object: smaller steps overlap the camera's view and a settled image detects reliably".into();
                    }
                }
            }
            "blur" => {
                let Some(p) = target.clone() else { continue };
                let Some(det) = node_at(&p) else { continue };
                if ok("Sleep") {
                    edits.extend(settle_edits(&paths, &det.id, 600));
                    operation = format!("Insert a 600 ms settle (Sleep) before every {}", det.id);
                } else if ok("Delay") {
                    for (q, n) in &paths {
                        if n.id == det.id {
                            edits.push(EditOp::Wrap {
                                path: q.clone(),
                                decorator: "Delay".into(),
                                ports: [("delay_msec".to_string(), "600".to_string())].into(),
                            });
                        }
                    }
                    operation = format!("Delay every {} by 600 ms", det.id);
                } else {
                    continue;
                }
                if edits.is_empty() {
                    continue;
                }
                rationale = "Detection right after a fast turn sees a blurred image; letting the drone settle first makes the detector usable".into();
            }
            "frame_collision" => {
                let Some(p) = target.clone() else { continue };
                let Some(n) = node_at(&p) else { continue };
                let det = paths
                    .iter()
                    .find(|(_, n)| {
                        n.id == "ForwardDetectFrame" || n.attr("classtype") == Some("frame")
                    })
                    .map(|(_, n)| (*n).clone());
                let key = det
                    .as_ref()
                    .and_then(|d| {
                        d.attrs
                            .iter()
                            .find(|a| {
                                a.value.starts_with('{')
                                    && (a.name.contains("Position") || a.value.contains("position"))
                            })
                            .map(|a| a.value.clone())
                    })
                    .unwrap_or_else(|| format!("{{{}}}", position_key("frame")));
                if n.id == "FlyToCoordinates"
                    && !n.attr("coordinates").is_some_and(|c| c.starts_with('{'))
                {
                    edits.push(EditOp::SetPort {
                        path: p.clone(),
                        port: "coordinates".into(),
                        value: key.clone(),
                    });
                    operation = format!(
                        "Fly {p} to the detected frame centre {key} instead of a fixed point"
                    );
                    rationale = "The frame's height is only known from its detection; using the detected centre sets the crossing altitude".into();
                } else if let (Some(d), true) =
                    (det, ok("MoveForward") && ok("RetryUntilSuccessful"))
                {
                    let dist: f64 = data(&fnd.description, "distance")
                        .and_then(|v| v.parse().ok())
                        .unwrap_or(2.0);
                    let Some((par, idx)) = parent_and_index(&p) else {
                        continue;
                    };
                    let approach = (dist - 1.3).clamp(0.3, 3.0);
                    if dist < 1.6 {
                        continue;
                    }
                    edits.push(EditOp::InsertChild {
                        parent: par.clone(),
                        index: idx,
                        xml: fragment(&node(
                            "MoveForward",
                            &[("MoveForward_distance", f(approach))],
                        )),
                    });
                    edits.push(EditOp::InsertChild {
                        parent: par,
                        index: idx + 1,
                        xml: fragment(&parent(
                            "RetryUntilSuccessful",
                            &[("num_attempts", "3".into())],
                            vec![d.clone()],
                        )),
                    });
                    operation = format!(
                        "Approach {} m towards the frame and detect it again before {p}",
                        f(approach)
                    );
                    rationale = "The frame was detected from far away and its estimated centre was off; a second detection from about 1.3 m is precise enough to pass the opening".into();
                } else {
                    continue;
                }
            }
            "collision" => {
                if let Some(raise) =
                    data(&fnd.description, "raise").and_then(|v| v.parse::<f64>().ok())
                {
                    for (q, n) in &paths {
                        if let Some(c) = n.attr("coordinates").and_then(parse_xyz) {
                            if n.id == "FlyToCoordinates" {
                                edits.push(EditOp::SetPort {
                                    path: q.clone(),
                                    port: "coordinates".into(),
                                    value: coord(Vec3::new(c.x, c.y, (c.z + raise).min(2.6))),
                                });
                            }
                        }
                        if n.id == "TakeOff" {
                            if let Some(c) = n.attr("takeoff_target").and_then(parse_xyz) {
                                edits.push(EditOp::SetPort {
                                    path: q.clone(),
                                    port: "takeoff_target".into(),
                                    value: coord(Vec3::new(c.x, c.y, (c.z + raise).min(2.6))),
                                });
                            }
                        }
                    }
                    operation = format!("Raise every flight by {} m", f(raise));
                    rationale = "The drone touched the obstacle it passes over; more height gives clearance".into();
                } else {
                    let Some((p, corners, inserts)) = waypoints_before(&fnd.description, &target)
                    else {
                        continue;
                    };
                    edits.extend(inserts);
                    operation = format!(
                        "Insert waypoints {} with more clearance before {p}",
                        pts_text(&corners)
                    );
                    rationale = "The path passed too close to the obstacle; the new corners keep 0.7 m from it".into();
                }
            }
            "no_crossing" => {
                let Some(p) = target.clone() else { continue };
                let Some(n) = node_at(&p) else { continue };
                if n.id == "MoveForward" {
                    let d: f64 = n
                        .attr("MoveForward_distance")
                        .and_then(|v| v.parse().ok())
                        .unwrap_or(1.0);
                    edits.push(EditOp::SetPort {
                        path: p.clone(),
                        port: "MoveForward_distance".into(),
                        value: f(d + 0.7),
                    });
                    operation = format!(
                        "Continue {} m instead of {} m through the frame",
                        f(d + 0.7),
                        f(d)
                    );
                } else if n.id.starts_with("Move") && ok("MoveForward") {
                    // A move sideways or back after reaching the frame: the
                    // crossing goes forward, through the opening.
                    let d: f64 = n
                        .attr(&format!("{}_distance", n.id))
                        .and_then(|v| v.parse().ok())
                        .unwrap_or(1.0);
                    edits.push(EditOp::ReplaceNode {
                        path: p.clone(),
                        xml: fragment(&node(
                            "MoveForward",
                            &[("MoveForward_distance", f(d.max(1.0)))],
                        )),
                    });
                    operation = format!(
                        "Replace {} at {p} with MoveForward {} m through the opening",
                        n.id,
                        f(d.max(1.0))
                    );
                } else {
                    let Some((par, idx)) = parent_and_index(&p) else {
                        continue;
                    };
                    edits.push(EditOp::InsertChild {
                        parent: par,
                        index: idx + 1,
                        xml: fragment(&node(
                            "MoveForward",
                            &[("MoveForward_distance", "1.2".into())],
                        )),
                    });
                    operation = "Move 1.2 m forward after reaching the frame centre".into();
                }
                rationale = "Stopping at the frame centre does not cross its plane; flying on passes through the opening".into();
            }
            "wrong_altitude" => {
                let Some(z) = data(&fnd.description, "z").and_then(|v| v.parse::<f64>().ok())
                else {
                    continue;
                };
                for (q, n) in &paths {
                    if n.id == "FlyToCoordinates" {
                        if let Some(c) = n.attr("coordinates").and_then(parse_xyz) {
                            edits.push(EditOp::SetPort {
                                path: q.clone(),
                                port: "coordinates".into(),
                                value: coord(Vec3::new(c.x, c.y, z)),
                            });
                        }
                    }
                    if n.id == "TakeOff" {
                        edits.push(EditOp::SetPort {
                            path: q.clone(),
                            port: "takeoff_target".into(),
                            value: coord(Vec3::new(0.0, 0.0, z)),
                        });
                    }
                }
                operation = format!("Fly at {} m as asked", f(z));
                rationale = "The instruction fixes the altitude".into();
            }
            "landing_off" => {
                let Some(p) = target.clone() else { continue };
                let Some((par, idx)) = parent_and_index(&p) else {
                    continue;
                };
                let det = paths
                    .iter()
                    .rev()
                    .find(|(_, n)| n.id.starts_with("Down") && is_detector(n))
                    .map(|(_, n)| (*n).clone());
                let above = paths
                    .iter()
                    .rev()
                    .find(|(_, n)| {
                        n.id == "FlyToCoordinates"
                            && n.attr("coordinates").is_some_and(|c| c.starts_with('{'))
                    })
                    .map(|(_, n)| (*n).clone());
                let (Some(d), Some(a)) = (det, above) else {
                    continue;
                };
                let settle = if ok("Sleep") {
                    Some(node("Sleep", &[("msec", "600".into())]))
                } else {
                    None
                };
                let mut seq = Vec::new();
                seq.extend(settle);
                seq.push(d);
                edits.push(EditOp::InsertChild {
                    parent: par.clone(),
                    index: idx,
                    xml: fragment(&parent(
                        "RetryUntilSuccessful",
                        &[("num_attempts", "3".into())],
                        vec![parent("Sequence", &[], seq)],
                    )),
                });
                edits.push(EditOp::InsertChild {
                    parent: par,
                    index: idx + 1,
                    xml: fragment(&a),
                });
                operation = format!("Detect the mark again and re-centre over it before {p}");
                rationale =
                    "A settled look from straight above gives the most precise mark position"
                        .into();
            }
            "no_landing" => {
                let root = paths.first().map(|(p, n)| (p.clone(), n.children.len()));
                let Some((rp, n)) = root else { continue };
                edits.push(EditOp::InsertChild {
                    parent: rp,
                    index: n,
                    xml: "<Land/>".into(),
                });
                operation = "Append Land at the end of the mission".into();
                rationale = "The mission ends on the ground".into();
            }
            _ => {
                let Some(p) = target.clone() else { continue };
                let Some(n) = node_at(&p) else { continue };
                if n.id == "RetryUntilSuccessful" || !ok("RetryUntilSuccessful") {
                    continue;
                }
                let parent_is_retry = parent_and_index(&p)
                    .and_then(|(pp, _)| node_at(&pp))
                    .is_some_and(|x| x.id == "RetryUntilSuccessful");
                if parent_is_retry {
                    continue;
                }
                edits.push(EditOp::Wrap {
                    path: p.clone(),
                    decorator: "RetryUntilSuccessful".into(),
                    ports: [("num_attempts".to_string(), "3".to_string())].into(),
                });
                operation = format!("Retry {p} up to 3 times");
                rationale =
                    "The node failed once; a transient failure is absorbed by retrying".into();
            }
        }
        // Every fragment must parse before it leaves the reflector.
        for e in &edits {
            if let EditOp::InsertChild { xml, .. }
            | EditOp::ReplaceNode { xml, .. }
            | EditOp::ReplaceSubtree { xml, .. } = e
            {
                parse_fragment(xml).map_err(|er| OfflineError::BadTree(er.to_string()))?;
            }
        }
        if !edits.is_empty() {
            fixes.push(Fix {
                layer: fnd.layer,
                operation,
                rationale,
                edits,
            });
        }
    }
    Ok(fixes)
}

fn sweep_root_of_turn(doc: &Document, turn_path: &str) -> bool {
    // TurnLeft ← ForceFailure ← Fallback ← RetryUntilSuccessful
    let np = NodePath::parse(turn_path).ok();
    let up3 = np
        .and_then(|p| p.parent())
        .and_then(|p| p.parent())
        .and_then(|p| p.parent());
    up3.and_then(|p| srdrone_bt::edit::resolve(doc, &p.to_string()).ok())
        .is_some_and(|n| n.id == "RetryUntilSuccessful")
}

/// Edits that put a Sleep before every `detector_id` not already settled.
fn settle_edits(paths: &[(String, &XmlNode)], detector_id: &str, ms: u64) -> Vec<EditOp> {
    let mut out = Vec::new();
    for (q, n) in paths {
        if n.id != detector_id {
            continue;
        }
        // Already preceded by a Sleep in a small Sequence?
        let settled = parent_and_index(q)
            .and_then(|(pp, i)| paths.iter().find(|(x, _)| *x == pp).map(|(_, p)| (p, i)))
            .is_some_and(|(p, i)| i > 0 && p.children[i - 1].id == "Sleep");
        if settled {
            continue;
        }
        out.push(EditOp::ReplaceSubtree {
            path: q.clone(),
            xml: fragment(&parent(
                "Sequence",
                &[],
                vec![node("Sleep", &[("msec", ms.to_string())]), (*n).clone()],
            )),
        });
    }
    out
}

fn retry_parent(doc: &Document, p: &str) -> Option<String> {
    let np = NodePath::parse(p).ok()?.parent()?;
    let n = srdrone_bt::edit::resolve(doc, &np.to_string()).ok()?;
    (n.id == "RetryUntilSuccessful").then(|| np.to_string())
}

fn sweep(det: &XmlNode, step: f64) -> XmlNode {
    let attempts = (360.0 / step).ceil() as u32 + 1;
    parent(
        "RetryUntilSuccessful",
        &[("num_attempts", attempts.to_string())],
        vec![parent(
            "Fallback",
            &[],
            vec![
                det.clone(),
                parent(
                    "ForceFailure",
                    &[],
                    vec![node("TurnLeft", &[("turn_attitude", f(step))])],
                ),
            ],
        )],
    )
}

/// The `waypoints` a finding's description carries, as `FlyToCoordinates`
/// inserted in order before the finding's node: (node path, waypoints,
/// edits). `None` without a node, a parent or any waypoint.
fn waypoints_before(
    description: &str,
    target: &Option<String>,
) -> Option<(String, Vec<Vec3>, Vec<EditOp>)> {
    let corners = data(description, "waypoints")
        .map(|w| tuples(&w))
        .unwrap_or_default();
    let p = target.clone()?;
    let (par, idx) = parent_and_index(&p)?;
    if corners.is_empty() {
        return None;
    }
    let edits = corners
        .iter()
        .enumerate()
        .map(|(i, c)| EditOp::InsertChild {
            parent: par.clone(),
            index: idx + i,
            xml: fragment(&node("FlyToCoordinates", &[("coordinates", coord(*c))])),
        })
        .collect();
    Some((p, corners, edits))
}

fn parent_and_index(p: &str) -> Option<(String, usize)> {
    let np = NodePath::parse(p).ok()?;
    let idx = np.index();
    Some((np.parent()?.to_string(), idx))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::reference_manifest;
    use srdrone_bt::edit::apply_all;

    fn apply(xml: &str, fixes: &[Fix]) -> Document {
        let doc = parse_str(xml).unwrap();
        let edits: Vec<EditOp> = fixes.iter().flat_map(|f| f.edits.clone()).collect();
        apply_all(&doc, &edits, &reference_manifest())
            .unwrap_or_else(|e| panic!("{e:?}\n{edits:#?}"))
    }

    fn failed(cause: &str, node: &str, expl: &str) -> Judgment {
        Judgment {
            success: false,
            explanation: expl.into(),
            failing_node: Some(node.into()),
            layer: Some("action"),
            confidence: 0.9,
            evidence_line: None,
            cause: Some(cause.into()),
        }
    }

    const STRAIGHT: &str = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
        <TakeOff takeoff_target="0;0;1.5"/><FlyToCoordinates coordinates="4;1;1.5"/><Land/></Sequence></BehaviorTree></root>"#;

    #[test]
    fn nfz_entry_inserts_detour_waypoints() {
        let brief = "The target point is at (4, 1). A no-fly zone covers x from 1 to 2 m and y from 0 to 3 m.";
        let j = failed(
            "nfz_entry",
            "MainTree/Sequence[0]/FlyToCoordinates[1]",
            "entered a no-fly zone",
        );
        let ev = "1. During [t0, t1]: The drone TakeOff (MainTree/Sequence[0]/TakeOff[0]) up to NWU(0.00, 0.00, 1.50).\n";
        let fl = analyze(
            "Avoid No-Fly zones and proceed to the target point",
            brief,
            STRAIGHT,
            &j,
            ev,
        )
        .unwrap();
        assert_eq!(fl[0].layer, "mission");
        let fixes = modify(STRAIGHT, &fl, &reference_manifest(), &[]).unwrap();
        let doc = apply(STRAIGHT, &fixes);
        let seq = &doc.trees[0].root;
        assert_eq!(seq.children.len(), 5, "two corners inserted");
        let c1 = parse_xyz(seq.children[1].attr("coordinates").unwrap()).unwrap();
        assert!(c1.y < 0.0 && c1.x < 1.0, "{c1:?}");
    }

    #[test]
    fn missing_search_gets_a_scan_loop_then_waypoints() {
        let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
            <TakeOff takeoff_target="0;0;1.5"/><ForwardDetectBalloon BalloonPosition="{balloon_position}"/><Land/></Sequence></BehaviorTree></root>"#;
        let j = failed(
            "not_detected",
            "MainTree/Sequence[0]/ForwardDetectBalloon[1]",
            "No balloon was ever detected",
        );
        let fl = analyze("Find a balloon in the room", "", xml, &j, "").unwrap();
        assert_eq!(fl[0].layer, "logic");
        let fixes = modify(xml, &fl, &reference_manifest(), &[]).unwrap();
        let doc = apply(xml, &fixes);
        let r = &doc.trees[0].root.children[1];
        assert_eq!(r.id, "RetryUntilSuccessful");
        assert_eq!(r.children[0].id, "Fallback");
        // A second failure inside the sweep extends it with waypoints.
        let xml2 = crate::xml::write_document(&doc.trees[0].root);
        let j2 = failed(
            "not_detected",
            "MainTree/Sequence[0]/RetryUntilSuccessful[1]/Fallback[0]/ForwardDetectBalloon[0]",
            "No balloon was ever detected",
        );
        let fl2 = analyze("Find a balloon in the room", "", &xml2, &j2, "").unwrap();
        let fixes2 = modify(&xml2, &fl2, &reference_manifest(), &[]).unwrap();
        let doc2 = apply(&xml2, &fixes2);
        let fb = &doc2.trees[0].root.children[1];
        assert_eq!(fb.id, "Fallback");
        assert_eq!(fb.children.len(), 5);
    }

    #[test]
    fn blur_inserts_settles_everywhere() {
        let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
            <TakeOff takeoff_target="0;0;1.5"/><TurnLeft turn_attitude="90"/><ForwardDetectFrame FramePosition="{frame_position}"/><Land/></Sequence></BehaviorTree></root>"#;
        let j = failed(
            "blur",
            "MainTree/Sequence[0]/ForwardDetectFrame[2]",
            "blurred",
        );
        let fl = analyze("Locate the square frame", "", xml, &j, "").unwrap();
        let fixes = modify(xml, &fl, &reference_manifest(), &[]).unwrap();
        let doc = apply(xml, &fixes);
        let s = &doc.trees[0].root.children[2];
        assert_eq!(s.id, "Sequence");
        assert_eq!(s.children[0].id, "Sleep");
        // Without Sleep in the strategy space nothing is proposed.
        let none = modify(xml, &fl, &reference_manifest(), &["TakeOff".to_string()]).unwrap();
        assert!(none.is_empty());
    }

    #[test]
    fn frame_collision_uses_the_detected_centre() {
        let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
            <TakeOff takeoff_target="0;0;1.5"/><ForwardDetectFrame FramePosition="{frame_position}"/><FlyToCoordinates coordinates="1;0;1.5"/><MoveForward MoveForward_distance="1"/><Land/></Sequence></BehaviorTree></root>"#;
        let j = failed(
            "frame_collision",
            "MainTree/Sequence[0]/FlyToCoordinates[2]",
            "collided with square frame",
        );
        let fl = analyze("Cross through the square frame", "", xml, &j, "").unwrap();
        let fixes = modify(xml, &fl, &reference_manifest(), &[]).unwrap();
        let doc = apply(xml, &fixes);
        assert_eq!(
            doc.trees[0].root.children[2].attr("coordinates"),
            Some("{frame_position}")
        );
    }

    #[test]
    fn target_missed_and_no_landing() {
        let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
            <TakeOff takeoff_target="0;0;1.5"/><MoveForward MoveForward_distance="3"/></Sequence></BehaviorTree></root>"#;
        let j = failed(
            "target_missed",
            "MainTree/Sequence[0]/MoveForward[1]",
            "never came within 0.3 m of the target",
        );
        let fl = analyze(
            "Fly to the target point",
            "The target point is at (4, 1).",
            xml,
            &j,
            "",
        )
        .unwrap();
        let fixes = modify(xml, &fl, &reference_manifest(), &[]).unwrap();
        let doc = apply(xml, &fixes);
        assert_eq!(
            doc.trees[0].root.children[1].attr("coordinates"),
            Some("4;1;1.5")
        );
        let j = failed(
            "no_landing",
            "MainTree/Sequence[0]/MoveForward[1]",
            "never landed",
        );
        let fl = analyze("Fly to the target point and land", "", xml, &j, "").unwrap();
        let fixes = modify(xml, &fl, &reference_manifest(), &[]).unwrap();
        let doc = apply(xml, &fixes);
        assert_eq!(doc.trees[0].root.children.last().unwrap().id, "Land");
    }

    #[test]
    fn classify_words() {
        assert_eq!(
            classify("The drone entered a no-fly zone at line 3"),
            Some("nfz_entry")
        );
        assert_eq!(
            classify("No balloon was ever detected"),
            Some("not_detected")
        );
        assert_eq!(classify("image blurred after the turn"), Some("blur"));
        assert_eq!(classify("the drone never landed"), Some("no_landing"));
    }
}
