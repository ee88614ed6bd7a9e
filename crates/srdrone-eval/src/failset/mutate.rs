//! Mutation operators: realistic plan flaws made from correct plans, each
//! with its edits (in the edit language), its first wrong node and its
//! cause category, so a flawed flight is labelled by construction.
//!
//! Every operator enumerates all the sites of a tree where it applies, in
//! pre-order, deterministically; the generator picks among them by seed.
//! Operators work on the main tree only.
//!
//! # First wrong node (Loc label)
//!
//! The path, in the *mutated* tree, of the node a perfect judge should
//! blame: the changed node itself (direction, distance, altitude, control,
//! inserted turn); for a removed node, the sibling that now stands in its
//! place (it runs from the wrong state), or the parent when it was the last
//! child; for a swap, the node moved earlier.

use serde::{Deserialize, Serialize};
use srdrone_bt::document::{Document, XmlNode};
use srdrone_bt::edit::{node_paths_with_nodes, resolve_mut, EditOp};

use super::CauseCategory;
use crate::paths::parent_path;
use crate::trace::NodeClass;

/// The mutation operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MutationOp {
    /// Swap a move/turn for its opposite (MoveLeft ↔ MoveRight, …) or
    /// mirror a coordinate's y.
    FlipDirection,
    /// Halve a move distance or a coordinate's x-y offset.
    ScaleDistance,
    /// Remove one motion or detection leaf.
    RemoveAction,
    /// Sequence ↔ Fallback.
    SwapControl,
    /// Swap two adjacent actions.
    SwapOrder,
    /// Fly at the wrong altitude (every literal altitude of the tree).
    WrongAltitude,
    /// Remove the search: unwrap the loop around a detector, or drop the
    /// turns of a search sweep.
    RemoveSearch,
    /// Drop the detour waypoints before a target, flying straight (through
    /// a no-fly zone where there is one).
    StraightToTarget,
    /// Insert a fast 90° turn right before a detector.
    FastTurnBeforeDetect,
}

impl MutationOp {
    /// Every operator.
    pub const ALL: [MutationOp; 9] = [
        MutationOp::FlipDirection,
        MutationOp::ScaleDistance,
        MutationOp::RemoveAction,
        MutationOp::SwapControl,
        MutationOp::SwapOrder,
        MutationOp::WrongAltitude,
        MutationOp::RemoveSearch,
        MutationOp::StraightToTarget,
        MutationOp::FastTurnBeforeDetect,
    ];

    /// snake_case name.
    pub fn as_str(self) -> &'static str {
        match self {
            MutationOp::FlipDirection => "flip_direction",
            MutationOp::ScaleDistance => "scale_distance",
            MutationOp::RemoveAction => "remove_action",
            MutationOp::SwapControl => "swap_control",
            MutationOp::SwapOrder => "swap_order",
            MutationOp::WrongAltitude => "wrong_altitude",
            MutationOp::RemoveSearch => "remove_search",
            MutationOp::StraightToTarget => "straight_to_target",
            MutationOp::FastTurnBeforeDetect => "fast_turn_before_detect",
        }
    }

    /// The cause category of flights this operator breaks.
    pub fn cause(self) -> CauseCategory {
        match self {
            MutationOp::FlipDirection => CauseCategory::WrongDirection,
            MutationOp::ScaleDistance => CauseCategory::WrongDistance,
            MutationOp::RemoveAction => CauseCategory::MissingAction,
            MutationOp::SwapControl => CauseCategory::WrongControlFlow,
            MutationOp::SwapOrder => CauseCategory::WrongOrder,
            MutationOp::WrongAltitude => CauseCategory::WrongAltitude,
            MutationOp::RemoveSearch => CauseCategory::MissingSearch,
            MutationOp::StraightToTarget => CauseCategory::NoFlyZoneViolation,
            MutationOp::FastTurnBeforeDetect => CauseCategory::DetectAfterFastTurn,
        }
    }
}

/// One flawed plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Mutation {
    /// The operator.
    pub op: MutationOp,
    /// The mutated document.
    pub doc: Document,
    /// The mutated document as XML.
    pub xml: String,
    /// The edits from the original.
    pub edits: Vec<EditOp>,
    /// First wrong node in the mutated tree.
    pub first_wrong_node: String,
    /// Cause category.
    pub cause: CauseCategory,
    /// What changed, in words.
    pub description: String,
}

const OPPOSITES: [(&str, &str); 8] = [
    ("MoveLeft", "MoveRight"),
    ("MoveRight", "MoveLeft"),
    ("MoveForward", "MoveBack"),
    ("MoveBack", "MoveForward"),
    ("MoveUp", "MoveDown"),
    ("MoveDown", "MoveUp"),
    ("TurnLeft", "TurnRight"),
    ("TurnRight", "TurnLeft"),
];

fn main_nodes(doc: &Document) -> Vec<(String, XmlNode)> {
    let Some(main) = doc.main_tree_id().map(|s| format!("{s}/")) else {
        return Vec::new();
    };
    node_paths_with_nodes(doc)
        .into_iter()
        .filter(|(p, _)| p.starts_with(&main))
        .map(|(p, n)| (p, n.clone()))
        .collect()
}

fn with_last(path: &str, id: &str, index: usize) -> String {
    match parent_path(path) {
        Some(p) => format!("{p}/{id}[{index}]"),
        None => match path.split_once('/') {
            Some((tree, _)) => format!("{tree}/{id}[{index}]"),
            None => path.to_string(),
        },
    }
}

fn index_of(path: &str) -> usize {
    crate::paths::last_index(path).unwrap_or(0)
}

fn parse_xyz(v: &str) -> Option<[f64; 3]> {
    let p: Vec<f64> = v
        .split(';')
        .map(|s| s.trim().parse().ok())
        .collect::<Option<_>>()?;
    (p.len() == 3).then(|| [p[0], p[1], p[2]])
}

fn fmt_num(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    if r == r.trunc() {
        format!("{r:.1}")
    } else {
        format!("{r}")
    }
}

fn fmt_xyz(p: [f64; 3]) -> String {
    format!("{};{};{}", fmt_num(p[0]), fmt_num(p[1]), fmt_num(p[2]))
}

fn finish(
    op: MutationOp,
    doc: Document,
    edits: Vec<EditOp>,
    first_wrong_node: String,
    description: String,
) -> Mutation {
    Mutation {
        op,
        xml: srdrone_bt::write::write(&doc),
        doc,
        edits,
        first_wrong_node,
        cause: op.cause(),
        description,
    }
}

fn is_literal(v: &str) -> bool {
    !v.trim_start().starts_with('{')
}

/// All mutations of `op` on `doc`'s main tree.
pub fn mutations(doc: &Document, op: MutationOp) -> Vec<Mutation> {
    let nodes = main_nodes(doc);
    let mut out = Vec::new();
    match op {
        MutationOp::FlipDirection => {
            for (path, n) in &nodes {
                if let Some((_, new_id)) = OPPOSITES.iter().find(|(a, _)| *a == n.id) {
                    let mut d = doc.clone();
                    let Some(node) = resolve_mut(&mut d, path).ok() else {
                        continue;
                    };
                    let old_id = node.id.clone();
                    node.id = new_id.to_string();
                    for a in &mut node.attrs {
                        if a.name == format!("{old_id}_distance") {
                            a.name = format!("{new_id}_distance");
                        }
                    }
                    let xml = srdrone_bt::write::write_node(node);
                    let new_path = with_last(path, new_id, index_of(path));
                    out.push(finish(
                        op,
                        d,
                        vec![EditOp::ReplaceNode {
                            path: path.clone(),
                            xml,
                        }],
                        new_path,
                        format!("{old_id} replaced by {new_id} at {path}"),
                    ));
                } else if n.id == "FlyToCoordinates" {
                    let Some(v) = n.attr("coordinates").filter(|v| is_literal(v)) else {
                        continue;
                    };
                    let Some(mut p) = parse_xyz(v) else { continue };
                    if p[1].abs() < 0.5 {
                        continue;
                    }
                    p[1] = -p[1];
                    let value = fmt_xyz(p);
                    let mut d = doc.clone();
                    let Some(node) = resolve_mut(&mut d, path).ok() else {
                        continue;
                    };
                    node.set_attr("coordinates", value.clone());
                    out.push(finish(
                        op,
                        d,
                        vec![EditOp::SetPort {
                            path: path.clone(),
                            port: "coordinates".into(),
                            value: value.clone(),
                        }],
                        path.clone(),
                        format!("coordinates {v} mirrored to {value} at {path}"),
                    ));
                }
            }
        }
        MutationOp::ScaleDistance => {
            for (path, n) in &nodes {
                let port = format!("{}_distance", n.id);
                if n.id.starts_with("Move") {
                    let Some(v) = n.attr(&port).filter(|v| is_literal(v)) else {
                        continue;
                    };
                    let Ok(dist) = v.trim().parse::<f64>() else {
                        continue;
                    };
                    if dist < 0.4 {
                        continue;
                    }
                    let value = fmt_num(dist * 0.5);
                    let mut d = doc.clone();
                    let Some(node) = resolve_mut(&mut d, path).ok() else {
                        continue;
                    };
                    node.set_attr(&port, value.clone());
                    out.push(finish(
                        op,
                        d,
                        vec![EditOp::SetPort {
                            path: path.clone(),
                            port: port.clone(),
                            value: value.clone(),
                        }],
                        path.clone(),
                        format!("{} {v} m halved to {value} m at {path}", n.id),
                    ));
                } else if n.id == "FlyToCoordinates" {
                    let Some(v) = n.attr("coordinates").filter(|v| is_literal(v)) else {
                        continue;
                    };
                    let Some(mut p) = parse_xyz(v) else { continue };
                    if p[0].hypot(p[1]) < 0.8 {
                        continue;
                    }
                    p[0] *= 0.5;
                    p[1] *= 0.5;
                    let value = fmt_xyz(p);
                    let mut d = doc.clone();
                    let Some(node) = resolve_mut(&mut d, path).ok() else {
                        continue;
                    };
                    node.set_attr("coordinates", value.clone());
                    out.push(finish(
                        op,
                        d,
                        vec![EditOp::SetPort {
                            path: path.clone(),
                            port: "coordinates".into(),
                            value: value.clone(),
                        }],
                        path.clone(),
                        format!("coordinates {v} scaled to {value} at {path}"),
                    ));
                }
            }
        }
        MutationOp::RemoveAction => {
            for (path, n) in &nodes {
                let class = NodeClass::of(&n.id);
                if !n.children.is_empty() || n.id == "TakeOff" || class == NodeClass::Other {
                    continue;
                }
                if let Some(m) = remove_at(doc, path, op, format!("{} removed from {path}", n.id)) {
                    out.push(m);
                }
            }
        }
        MutationOp::SwapControl => {
            for (path, n) in &nodes {
                let new_id = match n.id.as_str() {
                    "Sequence" | "SequenceWithMemory" | "ReactiveSequence" => "Fallback",
                    "Fallback" | "ReactiveFallback" => "Sequence",
                    _ => continue,
                };
                if n.children.len() < 2 {
                    continue;
                }
                let mut d = doc.clone();
                let Some(node) = resolve_mut(&mut d, path).ok() else {
                    continue;
                };
                node.id = new_id.to_string();
                let new_path = with_last(path, new_id, index_of(path));
                out.push(finish(
                    op,
                    d,
                    vec![EditOp::ChangeControl {
                        path: path.clone(),
                        new_id: new_id.into(),
                    }],
                    new_path,
                    format!("{} changed to {new_id} at {path}", n.id),
                ));
            }
        }
        MutationOp::SwapOrder => {
            for (path, n) in &nodes {
                if !matches!(n.id.as_str(), "Sequence" | "SequenceWithMemory") {
                    continue;
                }
                for i in 0..n.children.len().saturating_sub(1) {
                    let (a, b) = (&n.children[i], &n.children[i + 1]);
                    let movable = |c: &XmlNode| {
                        c.children.is_empty()
                            && c.id != "TakeOff"
                            && NodeClass::of(&c.id) != NodeClass::Other
                    };
                    if !movable(a)
                        || !movable(b)
                        || (a.id == b.id
                            && a.attrs
                                .iter()
                                .map(|x| &x.value)
                                .eq(b.attrs.iter().map(|x| &x.value)))
                    {
                        continue;
                    }
                    let mut d = doc.clone();
                    let Some(node) = resolve_mut(&mut d, path).ok() else {
                        continue;
                    };
                    node.children.swap(i, i + 1);
                    let moved = format!("{path}/{}[{}]", b.id, i + 1);
                    out.push(finish(
                        op,
                        d,
                        vec![EditOp::MoveNode {
                            path: moved,
                            new_parent: path.clone(),
                            index: i,
                        }],
                        format!("{path}/{}[{i}]", b.id),
                        format!("{} and {} swapped under {path}", a.id, b.id),
                    ));
                }
            }
        }
        MutationOp::WrongAltitude => {
            let mut d = doc.clone();
            let mut edits = Vec::new();
            let mut first = None;
            let mut from_to = None;
            for (path, n) in &nodes {
                let port = match n.id.as_str() {
                    "TakeOff" => "takeoff_target",
                    "FlyToCoordinates" => "coordinates",
                    _ => continue,
                };
                let Some(v) = n.attr(port).filter(|v| is_literal(v)) else {
                    continue;
                };
                let Some(mut p) = parse_xyz(v) else { continue };
                let z = p[2];
                p[2] = if z <= 1.6 {
                    z + 0.9
                } else {
                    (z - 0.8).max(0.3)
                };
                let value = fmt_xyz(p);
                if let Ok(node) = resolve_mut(&mut d, path) {
                    node.set_attr(port, value.clone());
                    edits.push(EditOp::SetPort {
                        path: path.clone(),
                        port: port.into(),
                        value,
                    });
                    first.get_or_insert(path.clone());
                    from_to.get_or_insert((z, p[2]));
                }
            }
            if let (Some(first), Some((a, b))) = (first, from_to) {
                let n = edits.len();
                out.push(finish(
                    op,
                    d,
                    edits,
                    first,
                    format!("altitude {a} m changed to {b} m in {n} node(s)"),
                ));
            }
        }
        MutationOp::RemoveSearch => {
            for (path, n) in &nodes {
                let is_loop = matches!(
                    n.id.as_str(),
                    "RetryUntilSuccessful"
                        | "Repeat"
                        | "KeepRunningUntilFailure"
                        | "RetryUntilSuccesful"
                );
                if is_loop && n.children.len() == 1 && contains_capture(&n.children[0]) {
                    let mut d = doc.clone();
                    let child = n.children[0].clone();
                    let idx = index_of(path);
                    let Some(parent) = parent_path(path) else {
                        continue;
                    };
                    let Some(p) = resolve_mut(&mut d, parent).ok() else {
                        continue;
                    };
                    p.children[idx] = child.clone();
                    out.push(finish(
                        op,
                        d,
                        vec![EditOp::Unwrap { path: path.clone() }],
                        format!("{parent}/{}[{idx}]", child.id),
                        format!("search loop {} at {path} removed", n.id),
                    ));
                }
                // A sweep: turns next to a detector in the same sequence.
                if matches!(n.id.as_str(), "Sequence" | "SequenceWithMemory")
                    && n.children
                        .iter()
                        .any(|c| NodeClass::of(&c.id) == NodeClass::InformationCapture)
                {
                    let turns: Vec<usize> = n
                        .children
                        .iter()
                        .enumerate()
                        .filter(|(_, c)| c.id.starts_with("Turn") || c.id == "SetYawAngle")
                        .map(|(i, _)| i)
                        .collect();
                    if turns.is_empty() || turns.len() >= n.children.len() {
                        continue;
                    }
                    let mut d = doc.clone();
                    let Some(p) = resolve_mut(&mut d, path).ok() else {
                        continue;
                    };
                    let mut edits = Vec::new();
                    for &i in turns.iter().rev() {
                        let c = p.children.remove(i);
                        edits.push(EditOp::RemoveNode {
                            path: format!("{path}/{}[{i}]", c.id),
                        });
                    }
                    let i0 = turns[0];
                    let first = p
                        .children
                        .get(i0)
                        .map(|c| format!("{path}/{}[{i0}]", c.id))
                        .unwrap_or_else(|| path.clone());
                    out.push(finish(
                        op,
                        d,
                        edits,
                        first,
                        format!("{} sweep turn(s) removed from {path}", turns.len()),
                    ));
                }
            }
        }
        MutationOp::StraightToTarget => {
            for (path, n) in &nodes {
                if n.children.len() < 2 {
                    continue;
                }
                let mut i = 0;
                while i < n.children.len() {
                    let mut j = i;
                    while j < n.children.len() && n.children[j].id == "FlyToCoordinates" {
                        j += 1;
                    }
                    if j - i >= 2 {
                        let mut d = doc.clone();
                        let Some(p) = resolve_mut(&mut d, path).ok() else {
                            break;
                        };
                        let mut edits = Vec::new();
                        for k in (i..j - 1).rev() {
                            p.children.remove(k);
                            edits.push(EditOp::RemoveNode {
                                path: format!("{path}/FlyToCoordinates[{k}]"),
                            });
                        }
                        out.push(finish(
                            op,
                            d,
                            edits,
                            format!("{path}/FlyToCoordinates[{i}]"),
                            format!(
                                "{} detour waypoint(s) before {path}/FlyToCoordinates[{}] dropped",
                                j - 1 - i,
                                j - 1
                            ),
                        ));
                    }
                    i = j.max(i + 1);
                }
            }
        }
        MutationOp::FastTurnBeforeDetect => {
            for (path, n) in &nodes {
                if NodeClass::of(&n.id) != NodeClass::InformationCapture
                    || !n.children.is_empty()
                    || !n.id.contains("Detect")
                {
                    continue;
                }
                let Some(parent) = parent_path(path) else {
                    continue;
                };
                let idx = index_of(path);
                let mut d = doc.clone();
                let mut turn = XmlNode::new("TurnLeft");
                turn.set_attr("turn_attitude", "90");
                let parent_is_control = nodes.iter().any(|(p, _)| p == parent);
                let Some(p) = resolve_mut(&mut d, parent).ok() else {
                    continue;
                };
                if parent_is_control
                    && matches!(
                        p.id.as_str(),
                        "Sequence" | "SequenceWithMemory" | "ReactiveSequence"
                    )
                {
                    p.children.insert(idx, turn.clone());
                    out.push(finish(
                        op,
                        d,
                        vec![EditOp::InsertChild {
                            parent: parent.to_string(),
                            index: idx,
                            xml: srdrone_bt::write::write_node(&turn),
                        }],
                        format!("{parent}/TurnLeft[{idx}]"),
                        format!("fast TurnLeft 90° inserted before {path}"),
                    ));
                } else {
                    let mut seq = XmlNode::new("Sequence");
                    seq.children = vec![turn.clone(), n.clone()];
                    let xml = srdrone_bt::write::write_node(&seq);
                    p.children[idx] = seq;
                    out.push(finish(
                        op,
                        d,
                        vec![EditOp::ReplaceSubtree {
                            path: path.clone(),
                            xml,
                        }],
                        format!("{parent}/Sequence[{idx}]/TurnLeft[0]"),
                        format!("fast TurnLeft 90° inserted before {path}"),
                    ));
                }
            }
        }
    }
    out
}

fn contains_capture(n: &XmlNode) -> bool {
    NodeClass::of(&n.id) == NodeClass::InformationCapture || n.children.iter().any(contains_capture)
}

fn remove_at(doc: &Document, path: &str, op: MutationOp, description: String) -> Option<Mutation> {
    let parent = parent_path(path)?;
    let idx = index_of(path);
    let mut d = doc.clone();
    let p = resolve_mut(&mut d, parent).ok()?;
    if p.children.len() < 2 {
        return None;
    }
    p.children.remove(idx);
    let first = match p.children.get(idx) {
        Some(c) => format!("{parent}/{}[{idx}]", c.id),
        None => parent.to_string(),
    };
    Some(finish(
        op,
        d,
        vec![EditOp::RemoveNode {
            path: path.to_string(),
        }],
        first,
        description,
    ))
}

/// All mutations of every operator, operator by operator.
pub fn all_mutations(doc: &Document) -> Vec<Mutation> {
    MutationOp::ALL
        .iter()
        .flat_map(|op| mutations(doc, *op))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const T01: &str = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
        <TakeOff takeoff_target="0;0;1.2"/>
        <MoveForward MoveForward_distance="2"/>
        <MoveLeft MoveLeft_distance="2"/>
        <Land/></Sequence></BehaviorTree></root>"#;

    const T10: &str = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
        <TakeOff takeoff_target="0;0;1.2"/>
        <RetryUntilSuccessful num_attempts="8"><Sequence><TurnLeft turn_attitude="45"/><ForwardDetectFrame FramePosition="{frame}"/></Sequence></RetryUntilSuccessful>
        <FlyToCoordinates coordinates="{frame}"/>
        <MoveForward MoveForward_distance="1"/>
        <Land/></Sequence></BehaviorTree></root>"#;

    const T03: &str = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
        <TakeOff takeoff_target="0;0;1.2"/>
        <FlyToCoordinates coordinates="0;-0.8;1.2"/>
        <FlyToCoordinates coordinates="2.8;-0.8;1.2"/>
        <FlyToCoordinates coordinates="4;1;1.2"/>
        <Land/></Sequence></BehaviorTree></root>"#;

    fn doc(x: &str) -> Document {
        srdrone_bt::parse::parse_str(x).unwrap()
    }

    fn check_paths(m: &Mutation) {
        // The first wrong node exists in the mutated tree, and the XML
        // parses back to the mutated document.
        let paths = crate::paths::node_paths_of_xml(&m.xml);
        assert!(
            paths.contains(&m.first_wrong_node),
            "{:?}: {} not in {paths:?}",
            m.op,
            m.first_wrong_node
        );
        assert_eq!(
            doc(&m.xml).without_positions().trees[0].root,
            m.doc.without_positions().trees[0].root
        );
    }

    #[test]
    fn flip_scale_remove_swap() {
        let d = doc(T01);
        let flips = mutations(&d, MutationOp::FlipDirection);
        assert_eq!(flips.len(), 2);
        assert!(
            flips[1].xml.contains("<MoveRight MoveRight_distance=\"2\""),
            "{}",
            flips[1].xml
        );
        assert_eq!(
            flips[1].first_wrong_node,
            "MainTree/Sequence[0]/MoveRight[2]"
        );
        let scaled = mutations(&d, MutationOp::ScaleDistance);
        assert_eq!(scaled.len(), 2);
        assert!(
            scaled[0].xml.contains("MoveForward_distance=\"1.0\""),
            "{}",
            scaled[0].xml
        );
        let removed = mutations(&d, MutationOp::RemoveAction);
        assert_eq!(
            removed.len(),
            3,
            "MoveForward, MoveLeft, Land (never TakeOff)"
        );
        assert_eq!(
            removed[0].first_wrong_node,
            "MainTree/Sequence[0]/MoveLeft[1]"
        );
        assert_eq!(removed[2].first_wrong_node, "MainTree/Sequence[0]");
        let swapped = mutations(&d, MutationOp::SwapOrder);
        assert_eq!(swapped.len(), 2);
        assert_eq!(
            swapped[0].first_wrong_node,
            "MainTree/Sequence[0]/MoveLeft[1]"
        );
        let ctl = mutations(&d, MutationOp::SwapControl);
        assert_eq!(ctl[0].first_wrong_node, "MainTree/Fallback[0]");
        let alt = mutations(&d, MutationOp::WrongAltitude);
        assert_eq!(alt.len(), 1);
        assert!(
            alt[0].xml.contains("takeoff_target=\"0.0;0.0;2.1\""),
            "{}",
            alt[0].xml
        );
        for m in flips
            .iter()
            .chain(&scaled)
            .chain(&removed)
            .chain(&swapped)
            .chain(&ctl)
            .chain(&alt)
        {
            check_paths(m);
            assert_eq!(m.cause, m.op.cause());
        }
    }

    #[test]
    fn search_and_turn_mutations() {
        let d = doc(T10);
        let s = mutations(&d, MutationOp::RemoveSearch);
        assert_eq!(s.len(), 2, "unwrap the retry, drop the sweep turn");
        assert_eq!(s[0].first_wrong_node, "MainTree/Sequence[0]/Sequence[1]");
        assert_eq!(
            s[1].first_wrong_node,
            "MainTree/Sequence[0]/RetryUntilSuccessful[1]/Sequence[0]/ForwardDetectFrame[0]"
        );
        let t = mutations(&d, MutationOp::FastTurnBeforeDetect);
        assert_eq!(t.len(), 1);
        assert_eq!(
            t[0].first_wrong_node,
            "MainTree/Sequence[0]/RetryUntilSuccessful[1]/Sequence[0]/TurnLeft[1]"
        );
        // Blackboard coordinates are not literals: no flip, scale or altitude change.
        assert!(mutations(&d, MutationOp::FlipDirection)
            .iter()
            .all(|m| !m.description.contains("coordinates")));
        for m in s.iter().chain(&t) {
            check_paths(m);
        }
    }

    #[test]
    fn straight_to_target() {
        let d = doc(T03);
        let m = mutations(&d, MutationOp::StraightToTarget);
        assert_eq!(m.len(), 1);
        assert_eq!(
            m[0].first_wrong_node,
            "MainTree/Sequence[0]/FlyToCoordinates[1]"
        );
        assert!(
            m[0].xml.contains("4;1;1.2") && !m[0].xml.contains("2.8;-0.8"),
            "{}",
            m[0].xml
        );
        assert_eq!(m[0].cause, CauseCategory::NoFlyZoneViolation);
        check_paths(&m[0]);
        assert!(all_mutations(&d).len() > 5);
    }
}
