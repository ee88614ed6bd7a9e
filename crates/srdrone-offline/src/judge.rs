//! The judge: explicit rules derived from the instruction, checked against
//! the evidence an evaluator gives — and only that evidence.
//!
//! Evidence is read into [`Evidence`]: one [`EvStep`] per action with its
//! node path, status, failure, end position, events (collision, no-fly-zone
//! entry, frame crossing, …) and detections, each tied to the 1-based line
//! of the evidence text it came from. The continuous evaluator's T_sem JSON
//! (`steps`, `lines`) is read when given; otherwise the text is read line by
//! line (T_sem lines, a final-state summary or a numeric table). A
//! final-state input has one state and one observation, so the rules that
//! need the whole flight cannot fire on it: the judge then says so and
//! lowers its confidence, rather than inventing what it was not shown.

use serde_json::Value;
use srdrone_msg::geometry::Vec3;

use crate::intent::{parse_instruction, MissionIntent, PathShape, PointRef, Step};
use crate::knowledge::{f, has_any, normalise, numbers, SceneKnowledge};

/// Which evaluator's evidence is being judged (mirrors the reasoners
/// crate's `EvaluatorKind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EvidenceKind {
    /// T_sem of the whole flight.
    Continuous,
    /// Last state and last observation only.
    FinalState,
    /// Filtered numeric states as a table.
    RawStream,
}

/// One event inside a step.
#[derive(Debug, Clone, PartialEq)]
pub struct EvEvent {
    /// `collision`, `nfz_enter`, `frame_crossing`, `geofence`, `passed_over`,
    /// `passed_around`, `blur`, …
    pub kind: String,
    /// The words.
    pub text: String,
}

/// One action as the evidence shows it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EvStep {
    /// 1-based line of the evidence text.
    pub line: usize,
    /// Node path, when given.
    pub path: Option<String>,
    /// Node ID, when given.
    pub node_id: Option<String>,
    /// `Some(true)` success, `Some(false)` failure/halt, `None` unknown.
    pub ok: Option<bool>,
    /// Failure code/reason text.
    pub failure: Option<String>,
    /// Position at the end of the step.
    pub pos: Option<Vec3>,
    /// Events.
    pub events: Vec<EvEvent>,
    /// Detections: class and estimated position.
    pub detections: Vec<(String, Option<Vec3>)>,
    /// The line's text.
    pub text: String,
}

/// Everything the judge reads.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Evidence {
    /// Steps in order.
    pub steps: Vec<EvStep>,
}

impl Evidence {
    /// Reads evidence of a flight of `tree_xml`: JSON first (T_sem form),
    /// else text.
    pub fn read(text: &str, json: Option<&Value>, tree_xml: &str) -> Evidence {
        if let Some(j) = json {
            let e = Self::from_tsem_json(j, text);
            if !e.steps.is_empty() {
                return e;
            }
        }
        Self::from_text_of(text, tree_xml)
    }

    /// Reads any text form line by line; node IDs are those written in the
    /// text's own node paths.
    pub fn from_text(text: &str) -> Evidence {
        Self::from_text_of(text, "")
    }

    /// The T_sem JSON form (`steps` with `path`, `node_id`, `status`,
    /// `failure`, `motion.to`, `events`, `detections`; `lines` with `n`, `path`).
    pub fn from_tsem_json(j: &Value, text: &str) -> Evidence {
        let text_lines: Vec<&str> = text.lines().collect();
        let line_of_n = |n: u64| -> usize {
            let pfx = format!("{n}.");
            text_lines
                .iter()
                .position(|l| l.trim_start().starts_with(&pfx))
                .map(|i| i + 1)
                .unwrap_or(0)
        };
        let lines = j
            .get("lines")
            .and_then(Value::as_array)
            .cloned()
            .unwrap_or_default();
        let mut out = Evidence::default();
        for s in j
            .get("steps")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let path = s.get("path").and_then(Value::as_str).map(str::to_string);
            let (line, ltext) = lines
                .iter()
                .find(|l| {
                    l.get("path").and_then(Value::as_str) == path.as_deref() && path.is_some()
                })
                .map(|l| {
                    let n = l.get("n").and_then(Value::as_u64).unwrap_or(0);
                    (
                        line_of_n(n),
                        l.get("text")
                            .and_then(Value::as_str)
                            .unwrap_or("")
                            .to_string(),
                    )
                })
                .unwrap_or((0, String::new()));
            let status = s.get("status").and_then(Value::as_str);
            let mut st = EvStep {
                line,
                path,
                node_id: s.get("node_id").and_then(Value::as_str).map(str::to_string),
                ok: status.map(|x| x == "success"),
                failure: s
                    .get("failure")
                    .and_then(|v| {
                        v.as_str()
                            .map(str::to_string)
                            .or_else(|| Some(v.to_string()))
                    })
                    .filter(|x| x != "null"),
                pos: s
                    .get("motion")
                    .and_then(|m| m.get("to"))
                    .and_then(vec3)
                    .or_else(|| s.get("pose").and_then(|p| p.get("position")).and_then(vec3)),
                text: ltext,
                ..EvStep::default()
            };
            // Trace JSON (raw-stream input): no T_sem lines; cite the table row.
            if st.line == 0 {
                if let Some(p) = &st.path {
                    if let Some(i) = text_lines.iter().position(|l| l.contains(p.as_str())) {
                        st.line = i + 1;
                        st.text = text_lines[i].trim().to_string();
                    }
                }
            }
            if let Some(fl) = &st.failure {
                if fl.to_lowercase().contains("blur") {
                    st.events.push(EvEvent {
                        kind: "blur".into(),
                        text: fl.clone(),
                    });
                }
            }
            for o in s
                .get("observations")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                if let Some(c) = o.get("class_name").and_then(Value::as_str) {
                    if st.ok != Some(false) {
                        st.detections
                            .push((c.to_string(), o.get("position").and_then(vec3)));
                    }
                }
            }
            for e in s
                .get("events")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                st.events.push(EvEvent {
                    kind: e
                        .get("kind")
                        .and_then(Value::as_str)
                        .unwrap_or("")
                        .to_string(),
                    text: e
                        .get("text")
                        .and_then(Value::as_str)
                        .unwrap_or("")
                        .to_string(),
                });
            }
            for r in s
                .get("relations")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                for fact in r
                    .get("safety")
                    .and_then(Value::as_array)
                    .into_iter()
                    .flatten()
                {
                    let kind = fact.get("fact").and_then(Value::as_str).unwrap_or("");
                    let obj = r.get("class").and_then(Value::as_str).unwrap_or("");
                    let k = match kind {
                        "passed_over" => "passed_over",
                        "passed_around" => "passed_around",
                        "inside_zone" => "nfz_enter",
                        _ => continue,
                    };
                    st.events.push(EvEvent {
                        kind: k.into(),
                        text: format!("{kind} {obj}"),
                    });
                }
            }
            for d in s
                .get("detections")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                if let Some(t) = d.as_str() {
                    st.detections.push(detection_from_words(t));
                } else if let Some(c) = d
                    .get("class_name")
                    .or_else(|| d.get("class"))
                    .and_then(Value::as_str)
                {
                    st.detections
                        .push((c.to_string(), d.get("position").and_then(vec3)));
                }
            }
            for e in st.events.clone() {
                if e.kind == "sighting" {
                    let d = detection_from_words(&e.text);
                    if !d.0.is_empty()
                        && !st.detections.iter().any(|x| x.0 == d.0)
                        && st.ok == Some(true)
                        && is_detector(st.node_id.as_deref())
                    {
                        st.detections.push(d);
                    }
                }
            }
            out.steps.push(st);
        }
        out
    }

    /// Reads any text form of a flight of `tree_xml` line by line; node IDs
    /// are the tree's leaves and those written in the text's node paths.
    pub fn from_text_of(text: &str, tree_xml: &str) -> Evidence {
        let ids = evidence_node_ids(tree_xml, text);
        let mut out = Evidence::default();
        for (i, raw) in text.lines().enumerate() {
            let l = normalise(raw);
            if l.trim().is_empty() {
                continue;
            }
            let mut st = EvStep {
                line: i + 1,
                text: raw.trim().to_string(),
                ..EvStep::default()
            };
            st.path = raw
                .split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ',')
                // A full path (`MainTree/…`, `OtherTree/…`); T_sem's short
                // suffixes (`Sequence[1]/TurnLeft[0]`) are not paths.
                .find(|w| {
                    w.starts_with("MainTree/")
                        || (w.contains('/')
                            && w.contains('[')
                            && !w.split('/').next().unwrap_or("").contains('['))
                })
                .map(|w| w.trim_end_matches([':', '.', ';']).to_string());
            st.node_id = node_id_in(raw, &ids);
            st.pos = last_nwu(&l).or_else(|| table_pos(&l));
            if has_any(
                &l,
                &[
                    "failure",
                    "failed",
                    "fail:",
                    "halted",
                    "timed out",
                    "timeout",
                ],
            ) {
                st.ok = Some(false);
                st.failure = Some(raw.trim().to_string());
            } else if has_any(
                &l,
                &["success", "finished", "completed", "succeeded", "during ["],
            ) {
                st.ok = Some(true);
            }
            for (kind, words) in [
                (
                    "collision",
                    &["collid", "collision", "crash", "hit the", "contact with"][..],
                ),
                (
                    "nfz_enter",
                    &[
                        "entered no-fly",
                        "enters no-fly",
                        "inside no-fly",
                        "entered the no-fly",
                        "inside the no-fly",
                        "nfz entry",
                        "nfz_enter",
                        "into no-fly zone",
                        "violat",
                    ][..],
                ),
                (
                    "frame_crossing",
                    &[
                        "travers",
                        "crossed the frame",
                        "through the opening",
                        "crossing the frame",
                        "frame_crossing",
                        "crossed frame",
                    ][..],
                ),
                (
                    "geofence",
                    &["geofence", "left the room", "out of bounds"][..],
                ),
                (
                    "passed_over",
                    &[
                        "passed over",
                        "passing over",
                        "over the cylinder",
                        "over the box",
                    ][..],
                ),
                (
                    "passed_around",
                    &[
                        "passed around",
                        "went around",
                        "around the box",
                        "around the cylinder",
                        "around the obstacle",
                    ][..],
                ),
                ("blur", &["blur"][..]),
                ("landed", &["touchdown", "touched down", "landed"][..]),
            ] {
                if has_any(&l, words)
                    && !(kind == "nfz_enter"
                        && has_any(
                            &l,
                            &[
                                "without entering",
                                "not enter",
                                "outside",
                                "near no-fly",
                                "clearance to",
                            ],
                        ))
                {
                    st.events.push(EvEvent {
                        kind: kind.into(),
                        text: raw.trim().to_string(),
                    });
                }
            }
            if has_any(
                &l,
                &[
                    "detected",
                    "detection",
                    "sighted",
                    "observed",
                    "saw ",
                    "sees ",
                    "observation",
                ],
            ) && !has_any(
                &l,
                &[
                    "no detection",
                    "nothing detected",
                    "not detected",
                    "no object",
                ],
            ) {
                let d = detection_from_words(&l);
                if !d.0.is_empty() {
                    st.detections.push(d);
                }
            }
            out.steps.push(st);
        }
        out
    }

    /// Positions in order.
    fn positions(&self) -> impl Iterator<Item = (usize, Vec3, &EvStep)> + '_ {
        self.steps
            .iter()
            .filter_map(|s| s.pos.map(|p| (s.line, p, s)))
    }
}

fn is_detector(id: Option<&str>) -> bool {
    id.is_some_and(|i| i.contains("Detect") || i.contains("Find"))
}

fn vec3(v: &Value) -> Option<Vec3> {
    Some(Vec3::new(
        v.get("x")?.as_f64()?,
        v.get("y")?.as_f64()?,
        v.get("z")?.as_f64()?,
    ))
}

const CLASSES: [(&str, &[&str]); 6] = [
    ("frame", &["frame", "gate"]),
    (
        "landing_mark",
        &["landing_mark", "landing mark", "landing pad", "mark", "pad"],
    ),
    ("balloon", &["balloon"]),
    ("cylinder", &["cylinder"]),
    ("box", &["box"]),
    ("ball", &["ball "]),
];

fn detection_from_words(t: &str) -> (String, Option<Vec3>) {
    let l = normalise(t);
    let class = CLASSES
        .iter()
        .find(|(_, w)| has_any(&l, w))
        .map(|(c, _)| c.to_string())
        .unwrap_or_default();
    // The position written right after the class, else the first NWU(...).
    let pos = CLASSES
        .iter()
        .find(|(c, _)| *c == class)
        .and_then(|(_, words)| words.iter().find_map(|w| l.find(w)))
        .and_then(|i| first_nwu(&l[i..]))
        .or_else(|| first_nwu(&l));
    (class, pos)
}

/// The node IDs the evidence can name: the leaves of the flown tree, and the
/// last segment of every node path written in the evidence itself
/// (`MainTree/Sequence[0]/TakeOff[0]` names `TakeOff`). The judge knows no
/// node library of its own: whatever the profile's manifest allowed in the
/// tree is what it looks for.
pub fn evidence_node_ids(tree_xml: &str, text: &str) -> Vec<String> {
    let mut ids: Vec<String> = Vec::new();
    if let Ok(doc) = srdrone_bt::parse::parse_str(tree_xml) {
        for (_, n) in srdrone_bt::edit::node_paths_with_nodes(&doc) {
            if n.children.is_empty() && n.id != "SubTree" {
                ids.push(n.id.clone());
            }
        }
    }
    for w in text.split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ',') {
        if !w.contains('/') {
            continue;
        }
        let last = w
            .trim_end_matches([':', '.', ';'])
            .rsplit('/')
            .next()
            .unwrap_or("");
        let id = last.split('[').next().unwrap_or("");
        // A node ID: `TakeOff`, `ForwardDetect2D`; not "yes/no" or "3/12".
        if id.len() > 1
            && id.starts_with(|c: char| c.is_ascii_uppercase())
            && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            ids.push(id.to_string());
        }
    }
    ids.sort();
    ids.dedup();
    ids
}

fn node_id_in(raw: &str, ids: &[String]) -> Option<String> {
    // Earliest match; at the same place the longest (Land vs HLand).
    let b = raw.as_bytes();
    let mut best: Option<(usize, &str)> = None;
    for id in ids {
        let whole = raw.match_indices(id.as_str()).find(|(i, _)| {
            let end = i + id.len();
            (*i == 0 || !b[i - 1].is_ascii_alphanumeric())
                && (end == b.len() || !b[end].is_ascii_alphanumeric())
        });
        if let Some((i, _)) = whole {
            if best.is_none_or(|(bi, bid)| i < bi || (i == bi && id.len() > bid.len())) {
                best = Some((i, id));
            }
        }
    }
    best.map(|(_, id)| id.to_string())
}

fn parse_nwu_at(s: &str, i: usize) -> Option<Vec3> {
    let rest = &s[i..];
    let open = rest.find('(')?;
    let close = rest[open..].find(')')? + open;
    let nums: Vec<f64> = rest[open + 1..close]
        .split([',', ';'])
        .filter_map(|p| p.trim().parse::<f64>().ok())
        .collect();
    (nums.len() >= 3).then(|| Vec3::new(nums[0], nums[1], nums[2]))
}

/// The first `NWU(x, y, z)`, else the first `at (x, y, z)` (T_sem writes
/// positions without the prefix).
fn first_nwu(s: &str) -> Option<Vec3> {
    s.find("nwu(")
        .and_then(|i| parse_nwu_at(s, i))
        .or_else(|| s.find("at (").and_then(|i| parse_nwu_at(s, i)))
}

/// Where the step of a line ended: the last `NWU(x, y, z)`, preferring
/// `to NWU(…)`; in T_sem's compact form, `to (x, y, z)` of the motion, or
/// `landed at (x, y, z)`.
fn last_nwu(s: &str) -> Option<Vec3> {
    // "to NWU(...)" is the end position; otherwise the last one.
    if let Some(i) = s.rfind("to nwu(") {
        return parse_nwu_at(s, i);
    }
    if let Some(p) = s.rfind("nwu(").and_then(|i| parse_nwu_at(s, i)) {
        return Some(p);
    }
    ["to (", "landed at (", " m at ("]
        .iter()
        .find_map(|k| s.find(k).and_then(|i| parse_nwu_at(s, i)))
}

/// A table row: `… x y z yaw …` — the first 3 of at least 4 numbers after
/// a node name.
fn table_pos(s: &str) -> Option<Vec3> {
    if !(s.contains('|') || s.contains('\t') || s.split_whitespace().count() >= 5) {
        return None;
    }
    let nums: Vec<f64> = numbers(s).into_iter().map(|(_, v)| v).collect();
    // Rows start with an index and a time or two; take the last four as x y z yaw.
    (nums.len() >= 5).then(|| {
        let n = nums.len();
        Vec3::new(nums[n - 4], nums[n - 3], nums[n - 2])
    })
}

/// A judgment before it is wrapped into the reasoners crate's `Verdict`.
#[derive(Debug, Clone, PartialEq)]
pub struct Judgment {
    /// Mission succeeded.
    pub success: bool,
    /// Why, naming the evidence line.
    pub explanation: String,
    /// First wrong node path.
    pub failing_node: Option<String>,
    /// Layer guess: `action`, `logic` or `mission`.
    pub layer: Option<&'static str>,
    /// Confidence in [0, 1].
    pub confidence: f64,
    /// 1-based evidence line.
    pub evidence_line: Option<usize>,
    /// Stable cause code (`collision`, `nfz_entry`, `not_detected`,
    /// `target_missed`, `no_crossing`, `blur`, `wrong_altitude`, …) for the
    /// reflector.
    pub cause: Option<String>,
}

impl Judgment {
    fn ok(expl: String, line: Option<usize>, confidence: f64) -> Self {
        Judgment {
            success: true,
            explanation: expl,
            failing_node: None,
            layer: None,
            confidence,
            evidence_line: line,
            cause: None,
        }
    }
    fn fail(
        cause: &str,
        expl: String,
        step: Option<&EvStep>,
        layer: &'static str,
        confidence: f64,
    ) -> Self {
        Judgment {
            success: false,
            explanation: expl,
            failing_node: step.and_then(|s| s.path.clone()),
            layer: Some(layer),
            confidence,
            evidence_line: step.map(|s| s.line).filter(|l| *l > 0),
            cause: Some(cause.to_string()),
        }
    }
}

fn cite(s: &EvStep) -> String {
    if s.line > 0 {
        format!("line {} (\"{}\")", s.line, clip(&s.text))
    } else {
        format!("step {}", s.path.as_deref().unwrap_or("?"))
    }
}

fn clip(s: &str) -> String {
    let t: String = s.chars().take(140).collect();
    if t.len() < s.len() {
        format!("{t}…")
    } else {
        t
    }
}

/// Judges one flight: the rules below decide success; for a failure seen
/// over the whole flight, [`diagnose`] then looks for the first node whose
/// effect went wrong (a control node that stopped early, a move in the
/// wrong direction or of the wrong length, a missing or misplaced leg) and
/// names it and the cause.
pub fn judge(
    kind: EvidenceKind,
    instruction: &str,
    briefing: &str,
    tree_xml: &str,
    ev: &Evidence,
) -> Judgment {
    let j = judge_rules(kind, instruction, briefing, tree_xml, ev);
    if kind == EvidenceKind::FinalState {
        return j;
    }
    if j.success {
        // The instruction's order of moves ("forward first, then left") is
        // a rule too: a flight that reached the point by other legs failed.
        let k = SceneKnowledge::from_briefing_text(briefing);
        let legs = parse_instruction(instruction)
            .ok()
            .and_then(|i| motion_legs(&i, &k, ev));
        return match legs {
            Some(d)
                if d.words.starts_with("Wrong order") || d.words.starts_with("Wrong direction") =>
            {
                Judgment {
                    success: false,
                    explanation: d.words,
                    failing_node: d.node,
                    layer: Some(d.layer),
                    confidence: 0.7,
                    evidence_line: d.line,
                    cause: Some(
                        if d.layer == "logic" {
                            "wrong_order"
                        } else {
                            "wrong_leg"
                        }
                        .into(),
                    ),
                }
            }
            _ => j,
        };
    }
    // Collisions, geofence breaches and no-fly-zone entries name their own
    // step and cause.
    let safety = matches!(
        j.cause.as_deref(),
        Some("collision" | "frame_collision" | "geofence" | "nfz_entry")
    );
    let k = SceneKnowledge::from_briefing_text(briefing);
    let d = if safety {
        // Only a landing that came before the rest of its sequence is
        // blamed over the event's own step.
        land_too_early(tree_xml, ev)
    } else {
        diagnose(instruction, &k, tree_xml, ev)
    };
    match d {
        Some(d) => Judgment {
            explanation: format!("{} {}", d.words, j.explanation),
            failing_node: d.node.or(j.failing_node),
            layer: Some(d.layer),
            evidence_line: d.line.or(j.evidence_line),
            ..j
        },
        None => j,
    }
}

/// What [`diagnose`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// The first wrong node's path.
    pub node: Option<String>,
    /// The cause in words.
    pub words: String,
    /// Layer guess.
    pub layer: &'static str,
    /// Evidence line.
    pub line: Option<usize>,
}

/// Finds the first node whose effect went wrong in a failed flight, from
/// the node paths and positions of the evidence and the flown tree:
///
/// 1. **control flow**: a Fallback that stopped after a child succeeded
///    while its later children (not alternatives of that child) never ran,
///    or a Sequence that stopped after a child failed while a later child
///    that is an alternative of it (same node) never ran;
/// 2. **motion legs** of a mission of relative moves ("forward, then left
///    to the target") or of a shape: the first translation that went the
///    wrong way, stopped short or overshot, flew a later leg first (wrong
///    order), or the leg no node flew (missing).
pub fn diagnose(
    instruction: &str,
    k: &SceneKnowledge,
    tree_xml: &str,
    ev: &Evidence,
) -> Option<Diagnosis> {
    land_too_early(tree_xml, ev)
        .or_else(|| fast_turn_before_detect(ev))
        .or_else(|| control_flow(tree_xml, ev))
        .or_else(|| odd_sibling(tree_xml, ev))
        .or_else(|| no_search(tree_xml, ev))
        .or_else(|| {
            let intent = parse_instruction(instruction).ok()?;
            motion_legs(&intent, k, ev)
        })
}

/// A Land that ran while motion nodes after it in the same sequence never
/// ran: the landing came too early (the order of the two is wrong).
fn land_too_early(tree_xml: &str, ev: &Evidence) -> Option<Diagnosis> {
    let doc = srdrone_bt::parse::parse_str(tree_xml).ok()?;
    let nodes = srdrone_bt::edit::node_paths_with_nodes(&doc);
    let land = ev.steps.iter().find(|s| {
        s.node_id
            .as_deref()
            .is_some_and(|i| i == "Land" || i == "HLand")
    })?;
    let path = land.path.as_deref()?;
    let (parent, _) = path.rsplit_once('/')?;
    let idx = crate::knowledge::numbers(path.rsplit('/').next()?)
        .first()
        .map(|(_, v)| *v as usize)?;
    let later: Vec<String> = nodes
        .iter()
        .filter_map(|(p, n)| {
            let (pp, last) = p.rsplit_once('/')?;
            let i = crate::knowledge::numbers(last)
                .first()
                .map(|(_, v)| *v as usize)?;
            (pp == parent
                && i > idx
                && (n.id.starts_with("Move") || n.id == "FlyToCoordinates")
                && !ev
                    .steps
                    .iter()
                    .any(|s| s.path.as_deref() == Some(p.as_str())))
            .then(|| n.id.clone())
        })
        .collect();
    if later.is_empty() {
        return None;
    }
    Some(Diagnosis {
        node: Some(path.to_string()),
        words: format!(
            "Wrong order: {} ran too early, before {} that should come before it and never ran.",
            land.node_id.as_deref().unwrap_or("Land"),
            later.join(", ")
        ),
        layer: "logic",
        line: Some(land.line).filter(|l| *l > 0),
    })
}

/// The turn angle a T_sem line reports ("turned left 90°"), degrees.
fn turned_deg(text: &str) -> Option<f64> {
    let l = normalise(text);
    let i = l.find("turned ")?;
    numbers(&l[i..]).first().map(|(_, v)| v.abs())
}

/// A detector that failed right after a turn of 80° or more (whose
/// camera was still swinging or pointing away): the turn is to blame.
fn fast_turn_before_detect(ev: &Evidence) -> Option<Diagnosis> {
    for w in ev.steps.windows(2) {
        let (t, d) = (&w[0], &w[1]);
        if is_detector(d.node_id.as_deref())
            && d.ok == Some(false)
            && t.node_id.as_deref().is_some_and(|i| i.starts_with("Turn"))
        {
            let deg = turned_deg(&t.text).unwrap_or(0.0);
            if deg >= 80.0 {
                return Some(Diagnosis {
                    node: t.path.clone(),
                    words: format!(
                        "Detect after fast turn: {} ran right after {} turned {} deg, so the camera was pointing away (blurred, still turning) and found nothing.",
                        d.node_id.as_deref().unwrap_or("the detector"),
                        t.node_id.as_deref().unwrap_or("a turn"),
                        f(deg)
                    ),
                    layer: "action",
                    line: Some(t.line).filter(|l| *l > 0),
                });
            }
        }
    }
    None
}

/// A repeated pattern (the sweep steps of a Fallback or Sequence, each
/// `Sequence[FlyToCoordinates, DownDetect2D]`) where one step that ran
/// lacks a node all its siblings have: that node is missing there.
fn odd_sibling(tree_xml: &str, ev: &Evidence) -> Option<Diagnosis> {
    let doc = srdrone_bt::parse::parse_str(tree_xml).ok()?;
    let nodes = srdrone_bt::edit::node_paths_with_nodes(&doc);
    let ids = |n: &srdrone_bt::document::XmlNode| -> Vec<String> {
        n.children.iter().map(|c| c.id.clone()).collect()
    };
    for (path, n) in &nodes {
        let composite: Vec<usize> = (0..n.children.len())
            .filter(|i| !n.children[*i].children.is_empty())
            .collect();
        if composite.len() < 3 {
            continue;
        }
        // The pattern most children share.
        let pats: Vec<Vec<String>> = composite.iter().map(|i| ids(&n.children[*i])).collect();
        let best = pats
            .iter()
            .max_by_key(|p| pats.iter().filter(|q| q == p).count())?;
        if pats.iter().filter(|q| *q == best).count() + 1 < composite.len() {
            continue;
        }
        for (k, i) in composite.iter().enumerate() {
            let mine = &pats[k];
            if mine == best || mine.len() + 1 != best.len() {
                continue;
            }
            let child = format!("{path}/{}[{i}]", n.children[*i].id);
            let ran = ev.steps.iter().any(|s| {
                s.path
                    .as_deref()
                    .is_some_and(|p| p.starts_with(&format!("{child}/")))
            });
            if !ran {
                continue;
            }
            // Where the missing node would stand.
            let at = (0..best.len())
                .find(|j| mine.get(*j) != Some(&best[*j]))
                .unwrap_or(best.len() - 1);
            let node = match mine.get(at) {
                Some(id) => format!("{child}/{id}[{at}]"),
                None => child.clone(),
            };
            return Some(Diagnosis {
                line: line_of(ev, &node).or_else(|| {
                    ev.steps
                        .iter()
                        .find(|s| s.path.as_deref().is_some_and(|p| p.starts_with(&child)))
                        .map(|s| s.line)
                }),
                node: Some(node),
                words: format!(
                    "Missing action: {child} lacks the {} node its sibling steps have, so that step never ran it.",
                    best[at]
                ),
                layer: "action",
            });
        }
    }
    None
}

/// Every detector run failed and none of them sits in a search (a retry or
/// repeat loop, or a sequence with a turn that sweeps the camera).
fn no_search(tree_xml: &str, ev: &Evidence) -> Option<Diagnosis> {
    let dets: Vec<&EvStep> = ev
        .steps
        .iter()
        .filter(|s| is_detector(s.node_id.as_deref()))
        .collect();
    if dets.is_empty() || dets.iter().any(|s| s.ok != Some(false)) {
        return None;
    }
    let doc = srdrone_bt::parse::parse_str(tree_xml).ok()?;
    let nodes = srdrone_bt::edit::node_paths_with_nodes(&doc);
    let d = dets.last()?;
    let path = d.path.as_deref()?;
    let looped = path.contains("RetryUntilSuccessful")
        || path.contains("Repeat")
        || path.contains("KeepRunningUntilFailure");
    let parent = path.rsplit_once('/').map(|(h, _)| h.to_string())?;
    let sweeps = nodes.iter().any(|(p, n)| {
        p.starts_with(&format!("{parent}/")) && (n.id.starts_with("Turn") || n.id == "SetYawAngle")
    });
    // A sweep over waypoints: the detector's step is one of several
    // alternatives (a Fallback whose children hold detectors).
    let swept = nodes.iter().any(|(p, n)| {
        n.id.contains("Fallback")
            && path.starts_with(&format!("{p}/"))
            && n.children
                .iter()
                .filter(|c| {
                    let mut l = Vec::new();
                    leaf_ids(c, &mut l);
                    l.iter().any(|i| i.contains("Detect"))
                })
                .count()
                >= 2
    });
    if (looped && sweeps) || swept {
        return None;
    }
    Some(if !looped {
        Diagnosis {
            node: Some(parent.clone()),
            words: format!(
                "No search: {} ran without a search loop around it (no retry or repeat that turns and looks again), so the object was never found.",
                d.node_id.as_deref().unwrap_or("the detector")
            ),
            layer: "logic",
            line: Some(d.line).filter(|l| *l > 0),
        }
    } else {
        Diagnosis {
            node: d.path.clone(),
            words: format!(
                "No search sweep: the loop around {} has no sweep turn, so every attempt looked the same way and the object was never found.",
                d.node_id.as_deref().unwrap_or("the detector")
            ),
            layer: "logic",
            line: Some(d.line).filter(|l| *l > 0),
        }
    })
}

fn line_of(ev: &Evidence, path: &str) -> Option<usize> {
    ev.steps
        .iter()
        .find(|s| s.path.as_deref() == Some(path))
        .map(|s| s.line)
        .filter(|l| *l > 0)
}

fn is_control(id: &str) -> bool {
    matches!(
        id,
        "Sequence" | "Fallback" | "ReactiveSequence" | "ReactiveFallback" | "SequenceWithMemory"
    )
}

/// The action leaves under a node (ids), for "alternative" tests.
fn leaf_ids(n: &srdrone_bt::document::XmlNode, out: &mut Vec<String>) {
    if n.children.is_empty() {
        out.push(n.id.clone());
    }
    for c in &n.children {
        leaf_ids(c, out);
    }
}

fn control_flow(tree_xml: &str, ev: &Evidence) -> Option<Diagnosis> {
    let doc = srdrone_bt::parse::parse_str(tree_xml).ok()?;
    let nodes = srdrone_bt::edit::node_paths_with_nodes(&doc);
    let ran = |prefix: &str| {
        ev.steps.iter().any(|s| {
            s.path
                .as_deref()
                .is_some_and(|p| p == prefix || p.starts_with(&format!("{prefix}/")))
        })
    };
    let outcome = |prefix: &str| -> Option<bool> {
        // The last step under the child decides its result.
        ev.steps
            .iter()
            .rev()
            .find(|s| {
                s.path
                    .as_deref()
                    .is_some_and(|p| p == prefix || p.starts_with(&format!("{prefix}/")))
            })
            .and_then(|s| s.ok)
    };
    for (path, n) in &nodes {
        if !is_control(&n.id) || n.children.len() < 2 {
            continue;
        }
        let child_paths: Vec<String> = n
            .children
            .iter()
            .enumerate()
            .map(|(i, c)| format!("{path}/{}[{i}]", c.id))
            .collect();
        let fallback = n.id.contains("Fallback");
        for (i, cp) in child_paths.iter().enumerate() {
            if !ran(cp) {
                continue;
            }
            let later: Vec<usize> = (i + 1..child_paths.len())
                .filter(|j| !ran(&child_paths[*j]))
                .collect();
            if later.len() + i + 1 != child_paths.len() || later.is_empty() {
                continue;
            }
            let mut mine = Vec::new();
            leaf_ids(&n.children[i], &mut mine);
            let alternative = |j: usize| {
                let mut theirs = Vec::new();
                leaf_ids(&n.children[j], &mut theirs);
                theirs.iter().any(|t| mine.contains(t))
            };
            let skipped: Vec<String> = later.iter().map(|j| n.children[*j].id.clone()).collect();
            let what = n.children[i].id.clone();
            match outcome(cp) {
                Some(true) if fallback && later.iter().any(|j| !alternative(*j)) => {
                    return Some(Diagnosis {
                        node: Some(path.clone()),
                        words: format!(
                            "Wrong control flow: the Fallback {path} stopped after its child {what} succeeded, so {} never ran (a Fallback runs its children only until one succeeds; these steps needed a Sequence).",
                            skipped.join(", ")
                        ),
                        layer: "logic",
                        line: line_of(ev, cp),
                    });
                }
                Some(false) if !fallback && later.iter().any(|j| alternative(*j)) => {
                    return Some(Diagnosis {
                        node: Some(path.clone()),
                        words: format!(
                            "Wrong control flow: the Sequence {path} stopped when its child {what} failed, so the alternative {} never ran (a Sequence stops at the first failure; trying alternatives needs a Fallback).",
                            skipped.join(", ")
                        ),
                        layer: "logic",
                        line: line_of(ev, cp),
                    });
                }
                _ => {}
            }
        }
    }
    None
}

fn world_dir(d: crate::intent::Direction, yaw_deg: f64) -> Option<Vec3> {
    use crate::intent::Direction as D;
    let (b, a) = match d {
        D::Forward => (1.0, 0.0),
        D::Back => (-1.0, 0.0),
        D::Left => (0.0, 1.0),
        D::Right => (0.0, -1.0),
        _ => return None,
    };
    let y = yaw_deg.to_radians();
    Some(Vec3::new(
        b * y.cos() - a * y.sin(),
        b * y.sin() + a * y.cos(),
        0.0,
    ))
}

fn dir_words(v: Vec3) -> &'static str {
    if v.x.abs() >= v.y.abs() {
        if v.x >= 0.0 {
            "+x (forward)"
        } else {
            "-x (back)"
        }
    } else if v.y >= 0.0 {
        "+y (left)"
    } else {
        "-y (right)"
    }
}

fn cos2(a: Vec3, b: Vec3) -> f64 {
    let (na, nb) = (a.norm_xy(), b.norm_xy());
    if na < 1e-6 || nb < 1e-6 {
        return 0.0;
    }
    (a.x * b.x + a.y * b.y) / (na * nb)
}

fn is_translation(s: &EvStep) -> bool {
    s.node_id.as_deref().is_some_and(|i| {
        i.starts_with("Move") && i != "MoveUp" && i != "MoveDown" || i == "FlyToCoordinates"
    })
}

fn motion_legs(intent: &MissionIntent, k: &SceneKnowledge, ev: &Evidence) -> Option<Diagnosis> {
    let start = k.start.position;
    // Translations with their start and end positions.
    let mut legs: Vec<(&EvStep, Vec3, Vec3)> = Vec::new();
    let mut prev = start;
    for s in &ev.steps {
        let Some(p) = s.pos else { continue };
        if is_translation(s) && p.dist_xy(prev) >= 0.15 {
            legs.push((s, prev, p));
        }
        prev = p;
    }
    let after = |s: &EvStep| -> Option<&EvStep> {
        let i = ev.steps.iter().position(|x| std::ptr::eq(x, s))?;
        ev.steps[i + 1..].iter().find(|x| x.path.is_some())
    };
    let found = |s: &EvStep, words: String| Diagnosis {
        node: s.path.clone(),
        words,
        layer: "action",
        line: Some(s.line).filter(|l| *l > 0),
    };
    // A mission of relative moves.
    let moves: Vec<(Vec3, Option<Vec3>, crate::intent::Direction)> = intent
        .steps
        .iter()
        .filter_map(|st| match st {
            Step::Move { dir, to, .. } => Some((
                world_dir(*dir, k.start.yaw_deg)?,
                to.as_ref().and_then(|p| resolve(p, k)),
                *dir,
            )),
            _ => None,
        })
        .collect();
    if !moves.is_empty() {
        for (i, (dir, target, d)) in moves.iter().enumerate() {
            let Some((s, from, to)) = legs.get(i).copied() else {
                let last = legs
                    .last()
                    .map(|l| l.0)
                    .and_then(after)
                    .or(ev.steps.last())?;
                return Some(found(
                    last,
                    format!(
                        "Missing action: no node flew the {} leg of the mission; {} ran in its place.",
                        d.word(),
                        last.node_id.as_deref().unwrap_or("the next node")
                    ),
                ));
            };
            let disp = to - from;
            let c = cos2(disp, *dir);
            if c < 0.7 {
                let next = moves.get(i + 1).map(|m| m.0);
                if next.is_some_and(|nd| cos2(disp, nd) > 0.9) {
                    let later = legs[i + 1..].iter().any(|l| cos2(l.2 - l.1, *dir) > 0.9);
                    return Some(found(
                        s,
                        if later {
                            format!(
                                "Wrong order: {} flew the {} leg before the {} leg it should come after.",
                                s.node_id.as_deref().unwrap_or("a node"),
                                dir_words(disp),
                                d.word()
                            )
                        } else {
                            format!(
                                "Missing action: no node flew the {} leg; {} flew the next leg ({}) in its place.",
                                d.word(),
                                s.node_id.as_deref().unwrap_or("a node"),
                                dir_words(disp)
                            )
                        },
                    ));
                }
                return Some(found(
                    s,
                    format!(
                        "Wrong direction: {} moved {} m toward {} instead of {} ({}).",
                        s.node_id.as_deref().unwrap_or("a node"),
                        f(disp.norm_xy()),
                        dir_words(disp),
                        d.word(),
                        dir_words(*dir)
                    ),
                ));
            }
            if let Some(t) = target {
                let need = *t - from;
                let along = disp.norm_xy() * cos2(disp, need);
                if to.dist_xy(*t) > 0.3 && need.norm_xy() > 0.3 {
                    return Some(found(
                        s,
                        if along < need.norm_xy() {
                            format!(
                                "Wrong distance: {} stopped short of ({}, {}): it flew {} m of the {} m needed (too short).",
                                s.node_id.as_deref().unwrap_or("a node"),
                                f(t.x),
                                f(t.y),
                                f(along),
                                f(need.norm_xy())
                            )
                        } else {
                            format!(
                                "Wrong distance: {} flew {} m where {} m were needed and overshot ({}, {}) (too far).",
                                s.node_id.as_deref().unwrap_or("a node"),
                                f(along),
                                f(need.norm_xy()),
                                f(t.x),
                                f(t.y)
                            )
                        },
                    ));
                }
            }
        }
        return None;
    }
    // A shape: corners visited cyclically from the start.
    let corners = intent.steps.iter().find_map(|st| match st {
        Step::Shape { shape, center, .. } => {
            let c = center.as_ref().and_then(|p| resolve(p, k))?;
            match shape {
                PathShape::Square { side } => Some(rect_pts(c, *side, *side)),
                PathShape::Rectangle { length, width } => Some(rect_pts(c, *length, *width)),
                _ => None,
            }
        }
        _ => None,
    })?;
    let n = corners.len();
    let mut at = (0..n).min_by(|a, b| {
        corners[*a]
            .dist_xy(start)
            .total_cmp(&corners[*b].dist_xy(start))
    })?;
    let mut visited = vec![false; n];
    visited[at] = true;
    for &(s, from, to) in &legs {
        if let Some(j) = (0..n).find(|j| !visited[*j] && corners[*j].dist_xy(to) <= 0.3) {
            visited[j] = true;
            at = j;
            continue;
        }
        if corners[at].dist_xy(to) <= 0.3 {
            continue;
        }
        // The best adjacent unvisited corner.
        let cand: Vec<usize> = [(at + 1) % n, (at + n - 1) % n]
            .into_iter()
            .filter(|j| !visited[*j])
            .collect();
        let disp = to - from;
        let best = cand.iter().copied().max_by(|a, b| {
            cos2(disp, corners[*a] - from).total_cmp(&cos2(disp, corners[*b] - from))
        });
        let Some(b) = best else { continue };
        let need = corners[b] - from;
        let c = cos2(disp, need);
        let along = disp.norm_xy() * c;
        let q = corners[b];
        return Some(found(
            s,
            if c > 0.9 && along < need.norm_xy() {
                format!(
                    "Wrong distance: {} stopped short of corner ({}, {}): {} m of the {} m side (too short).",
                    s.node_id.as_deref().unwrap_or("a node"),
                    f(q.x),
                    f(q.y),
                    f(along),
                    f(need.norm_xy())
                )
            } else if c > 0.9 {
                format!(
                    "Wrong distance: {} flew past corner ({}, {}) (too far).",
                    s.node_id.as_deref().unwrap_or("a node"),
                    f(q.x),
                    f(q.y)
                )
            } else {
                format!(
                    "Wrong direction: {} moved toward {} away from the square's next corner ({}, {}).",
                    s.node_id.as_deref().unwrap_or("a node"),
                    dir_words(disp),
                    f(q.x),
                    f(q.y)
                )
            },
        ));
    }
    if visited.iter().all(|v| *v) {
        return None;
    }
    let last = legs
        .last()
        .map(|l| l.0)
        .and_then(after)
        .or(ev.steps.last())?;
    Some(found(
        last,
        format!(
            "Missing action: no node flew to the remaining corner(s) of the square; {} ran in their place.",
            last.node_id.as_deref().unwrap_or("the next node")
        ),
    ))
}

fn judge_rules(
    kind: EvidenceKind,
    instruction: &str,
    briefing: &str,
    tree_xml: &str,
    ev: &Evidence,
) -> Judgment {
    let k = SceneKnowledge::from_briefing_text(briefing);
    let intent = parse_instruction(instruction).ok();
    let whole_flight = kind != EvidenceKind::FinalState;
    let conf = if whole_flight { 0.9 } else { 0.45 };

    // 1. Safety events, whatever the mission.
    for s in &ev.steps {
        if let Some(e) = s.events.iter().find(|e| e.kind == "collision") {
            let frame =
                normalise(&e.text).contains("frame") || normalise(&s.text).contains("frame");
            return Judgment::fail(
                if frame {
                    "frame_collision"
                } else {
                    "collision"
                },
                format!("The drone collided at {}: {}", cite(s), clip(&e.text)),
                Some(s),
                "action",
                conf,
            );
        }
        if let Some(e) = s.events.iter().find(|e| e.kind == "geofence") {
            return Judgment::fail(
                "geofence",
                format!(
                    "The flight left the allowed volume at {}: {}",
                    cite(s),
                    clip(&e.text)
                ),
                Some(s),
                "action",
                conf,
            );
        }
    }
    let Some(intent) = intent else {
        // Without a readable mission only the node results can be judged.
        return match ev.steps.iter().find(|s| s.ok == Some(false)) {
            Some(s) => Judgment::fail(
                "node_failed",
                format!("A node failed at {}", cite(s)),
                Some(s),
                "action",
                0.4,
            ),
            None => Judgment::ok(
                "No failure is visible, but the instruction could not be read into rules".into(),
                None,
                0.3,
            ),
        };
    };
    if intent.avoid_no_fly_zones {
        if let Some(s) = ev
            .steps
            .iter()
            .find(|s| s.events.iter().any(|e| e.kind == "nfz_enter"))
        {
            let detour = tree_xml.contains("Detour corner")
                || tree_xml.matches("FlyToCoordinates").count() > 2;
            return Judgment::fail(
                "nfz_entry",
                format!("The drone entered a no-fly zone at {}", cite(s)),
                Some(s),
                if detour { "action" } else { "mission" },
                conf,
            );
        }
    }
    // 2. Blurred detections explain a failed search.
    let blurred = ev
        .steps
        .iter()
        .find(|s| s.events.iter().any(|e| e.kind == "blur") || normalise(&s.text).contains("blur"));

    // 3. Mission rules, step by step of the intent.
    let mut last_line = None;
    for (i, step) in intent.steps.iter().enumerate() {
        let r = check_step(step, &intent, i, &k, ev, whole_flight, conf, blurred);
        match r {
            Ok(line) => last_line = line.or(last_line),
            Err(j) => return j,
        }
    }
    // 4. Any node that failed outright while the mission checks held.
    let failed_motion = ev.steps.iter().find(|s| {
        s.ok == Some(false)
            && !is_detector(s.node_id.as_deref())
            && s.node_id.as_deref().is_some_and(|id| {
                id.starts_with("Move") || id.starts_with("Fly") || id == "TakeOff" || id == "Land"
            })
    });
    if let Some(s) = failed_motion {
        if whole_flight {
            return Judgment::fail(
                "node_failed",
                format!(
                    "{} failed at {}",
                    s.node_id.as_deref().unwrap_or("A node"),
                    cite(s)
                ),
                Some(s),
                "action",
                0.7,
            );
        }
    }
    let what = describe(&intent);
    Judgment::ok(
        format!(
            "Every rule of the mission ({what}) holds in the evidence{}{}",
            match last_line {
                Some(l) => format!("; the decisive evidence is line {l}"),
                None => String::new(),
            },
            if whole_flight {
                ""
            } else {
                " (final state only: the path itself was not shown)"
            }
        ),
        last_line,
        if whole_flight { 0.85 } else { 0.4 },
    )
}

fn describe(intent: &MissionIntent) -> String {
    let v: Vec<String> = intent
        .steps
        .iter()
        .map(|s| match s {
            Step::TakeOff { .. } => "take off".into(),
            Step::Land => "land".into(),
            Step::Move { dir, .. } => format!("move {}", dir.word()),
            Step::Turn { .. } => "turn".into(),
            Step::FlyTo { .. } => "reach the point".into(),
            Step::Shape { .. } => "fly the shape".into(),
            Step::Search { class, .. } => format!("find the {}", class.replace('_', " ")),
            Step::CrossFrame => "cross the frame".into(),
            Step::FlyOver { .. } => "fly over the obstacle".into(),
            Step::GoAround { .. } => "go around the obstacle".into(),
            Step::LandOn { .. } => "land on the mark".into(),
            Step::Hover { .. } => "hover".into(),
        })
        .collect();
    let mut s = v.join(", ");
    if intent.avoid_no_fly_zones {
        s.push_str(", never inside a no-fly zone");
    }
    s
}

fn resolve(p: &PointRef, k: &SceneKnowledge) -> Option<Vec3> {
    match p {
        PointRef::At(v) => Some(*v),
        PointRef::Start => Some(k.start.position),
        PointRef::Named(n) => k.point(n),
    }
}

fn closest(ev: &Evidence, target: Vec3) -> Option<(f64, &EvStep)> {
    ev.positions()
        .map(|(_, p, s)| (p.dist_xy(target), s))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

fn last_step(ev: &Evidence) -> Option<&EvStep> {
    ev.steps
        .iter()
        .rev()
        .find(|s| s.path.is_some() || s.pos.is_some())
        .or(ev.steps.last())
}

/// Checks one step of the intent; `Ok(line)` with the evidence line that
/// shows it, or the failing judgment.
#[allow(clippy::too_many_arguments)]
fn check_step(
    step: &Step,
    intent: &MissionIntent,
    index: usize,
    k: &SceneKnowledge,
    ev: &Evidence,
    whole: bool,
    conf: f64,
    blurred: Option<&EvStep>,
) -> Result<Option<usize>, Judgment> {
    let tol = 0.3;
    match step {
        Step::FlyTo { point }
        | Step::Move {
            to: Some(point), ..
        } => {
            let Some(target) = resolve(point, k) else {
                return Ok(None);
            };
            match closest(ev, target) {
                Some((d, s)) if d <= tol => Ok(Some(s.line)),
                Some((d, s)) => Err(Judgment::fail(
                    "target_missed",
                    format!("The drone never came within {} m of the target ({}, {}); closest {} m at {}", f(tol), f(target.x), f(target.y), f(d), cite(s)),
                    Some(s),
                    "action",
                    conf,
                )),
                None => Err(Judgment::fail("no_evidence", "The evidence shows no position".into(), None, "action", 0.3)),
            }
        }
        Step::Shape {
            shape,
            center,
            clockwise,
        } => {
            let Some(c) = center.as_ref().and_then(|p| resolve(p, k)) else {
                return Ok(None);
            };
            if !whole {
                return Ok(None);
            }
            let corners: Vec<Vec3> = match shape {
                PathShape::Square { side } => rect_pts(c, *side, *side),
                PathShape::Rectangle { length, width } => rect_pts(c, *length, *width),
                _ => return Ok(None),
            };
            let _ = clockwise;
            // Every corner visited (order checked by first visit, cyclic, either way).
            let mut first_visit = Vec::new();
            for (ci, q) in corners.iter().enumerate() {
                match ev.positions().find(|(_, p, _)| p.dist_xy(*q) <= tol) {
                    Some((line, _, _)) => first_visit.push((line, ci)),
                    None => {
                        let (d, s) = closest(ev, *q)
                            .map(|(d, s)| (d, Some(s)))
                            .unwrap_or((f64::INFINITY, None));
                        return Err(Judgment::fail(
                            "corner_missed",
                            format!(
                                "Corner ({}, {}) of the shape was never visited (closest {} m{})",
                                f(q.x),
                                f(q.y),
                                f(d),
                                s.map(|s| format!(" at {}", cite(s))).unwrap_or_default()
                            ),
                            s,
                            "action",
                            conf,
                        ));
                    }
                }
            }
            first_visit.sort();
            let order: Vec<usize> = first_visit.iter().map(|x| x.1).collect();
            let n = order.len();
            let cyc = |step: isize| {
                (1..n).all(|i| {
                    (order[i] as isize - order[i - 1] as isize).rem_euclid(n as isize)
                        == step.rem_euclid(n as isize)
                })
            };
            if !(cyc(1) || cyc(-1)) {
                let s = ev.steps.iter().find(|s| s.line == first_visit[1].0);
                return Err(Judgment::fail(
                    "wrong_order",
                    "The corners were visited out of cyclic order".into(),
                    s,
                    "logic",
                    conf,
                ));
            }
            Ok(first_visit.last().map(|x| x.0))
        }
        Step::Move { .. } | Step::Turn { .. } | Step::TakeOff { .. } | Step::Hover { .. } => {
            Ok(None)
        }
        Step::Land => {
            let l = last_step(ev);
            match l {
                Some(s) if s.ok == Some(false) && s.node_id.as_deref() == Some("Land") => {
                    Err(Judgment::fail(
                        "land_failed",
                        format!("Land failed at {}", cite(s)),
                        Some(s),
                        "action",
                        conf,
                    ))
                }
                _ => Ok(None),
            }
        }
        Step::Search { class, .. } => {
            let found = ev
                .steps
                .iter()
                .find(|s| s.ok != Some(false) && s.detections.iter().any(|d| d.0 == *class));
            match found {
                Some(s) => Ok(Some(s.line)),
                None => {
                    let what = class.replace('_', " ");
                    let last_det = ev
                        .steps
                        .iter()
                        .rev()
                        .find(|s| is_detector(s.node_id.as_deref()));
                    if !whole && last_det.is_none() {
                        return Err(Judgment::fail(
                            "not_detected",
                            format!("The last observation shows no {what}"),
                            last_step(ev),
                            "logic",
                            conf,
                        ));
                    }
                    if let Some(b) = blurred {
                        return Err(Judgment::fail("blur", format!("No {what} was detected; the camera image was blurred at {} (detection right after a fast turn)", cite(b)), Some(b), "action", conf));
                    }
                    Err(Judgment::fail(
                        "not_detected",
                        format!(
                            "No {what} was ever detected{}",
                            last_det
                                .map(|s| format!("; the last detector attempt is {}", cite(s)))
                                .unwrap_or_else(|| " and no detector ran".into())
                        ),
                        last_det,
                        "logic",
                        conf,
                    ))
                }
            }
        }
        Step::CrossFrame => {
            let crossing = ev.steps.iter().find(|s| {
                s.events
                    .iter()
                    .any(|e| e.kind == "frame_crossing" && !normalise(&e.text).contains("outside"))
            });
            match crossing {
                Some(s) => Ok(Some(s.line)),
                None if !whole => Ok(None),
                None => {
                    // Was the frame found at all?
                    let found = ev
                        .steps
                        .iter()
                        .any(|s| s.detections.iter().any(|d| d.0 == "frame"));
                    let searched = intent.steps[..index]
                        .iter()
                        .any(|s| matches!(s, Step::Search { .. }));
                    if !found {
                        let det = ev
                            .steps
                            .iter()
                            .rev()
                            .find(|s| is_detector(s.node_id.as_deref()));
                        return Err(Judgment::fail(
                            if blurred.is_some() {
                                "blur"
                            } else {
                                "not_detected"
                            },
                            format!(
                                "The frame was never detected, so it could not be crossed{}",
                                det.map(|s| format!("; last attempt {}", cite(s)))
                                    .unwrap_or_default()
                            ),
                            det,
                            if searched { "logic" } else { "action" },
                            conf,
                        ));
                    }
                    let after = ev.steps.iter().rev().find(|s| {
                        s.node_id
                            .as_deref()
                            .is_some_and(|i| i.starts_with("Move") || i.starts_with("Fly"))
                    });
                    Err(Judgment::fail("no_crossing", format!("The frame was detected but the drone never passed through its opening; the last motion is {}", after.map(cite).unwrap_or_default()), after, "action", conf))
                }
            }
        }
        Step::FlyOver { class } => {
            let over = ev
                .steps
                .iter()
                .find(|s| s.events.iter().any(|e| e.kind == "passed_over"));
            if let Some(s) = over {
                // At the height the instruction asks for?
                let z = s.pos.map(|p| p.z);
                if let (Some(w), Some(z)) = (intent.altitude, z) {
                    if (z - w).abs() > 0.3 && whole {
                        // The first node that put the drone at that height.
                        let first = ev
                            .steps
                            .iter()
                            .find(|x| x.pos.is_some_and(|p| (p.z - z).abs() < 0.15))
                            .unwrap_or(s);
                        return Err(Judgment::fail(
                            "wrong_altitude",
                            format!(
                                "Wrong altitude: the drone passed over the obstacle at {} m instead of {} m ({}); {} set that height ({}).",
                                f(z),
                                f(w),
                                if z > w { "too high" } else { "too low" },
                                first.node_id.as_deref().unwrap_or("a node"),
                                cite(first)
                            ),
                            Some(first),
                            "action",
                            conf,
                        ));
                    }
                }
                return Ok(Some(s.line));
            }
            let obstacle = k.objects.iter().find(|o| {
                class.as_deref().is_none_or(|c| o.shape.class_name() == c)
                    && matches!(o.shape.class_name(), "cylinder" | "box")
            });
            let Some(o) = obstacle else { return Ok(None) };
            let c = o.shape.center();
            let want = intent.altitude;
            match closest(ev, c) {
                Some((d, s)) if d <= 0.35 => {
                    let z = s.pos.map(|p| p.z).unwrap_or(0.0);
                    if let Some(w) = want {
                        if (z - w).abs() > 0.3 {
                            return Err(Judgment::fail(
                                "wrong_altitude",
                                format!(
                                    "Passed over the {} at {} m instead of {} m ({})",
                                    o.shape.class_name(),
                                    f(z),
                                    f(w),
                                    cite(s)
                                ),
                                Some(s),
                                "action",
                                conf,
                            ));
                        }
                    }
                    Ok(Some(s.line))
                }
                Some((d, s)) if whole => Err(Judgment::fail(
                    "not_over",
                    format!(
                        "The drone never passed over the {} (closest {} m horizontally at {})",
                        o.shape.class_name(),
                        f(d),
                        cite(s)
                    ),
                    Some(s),
                    "action",
                    conf,
                )),
                _ => Ok(None),
            }
        }
        Step::GoAround { class } => {
            if let Some(s) = ev
                .steps
                .iter()
                .find(|s| s.events.iter().any(|e| e.kind == "passed_around"))
            {
                return Ok(Some(s.line));
            }
            let obstacle = k.objects.iter().find(|o| {
                class.as_deref().is_none_or(|c| o.shape.class_name() == c)
                    && matches!(o.shape.class_name(), "cylinder" | "box")
            });
            let Some(o) = obstacle else { return Ok(None) };
            let c = o.shape.center();
            let start = k.start.position;
            let d = Vec3::new(c.x - start.x, c.y - start.y, 0.0);
            let u = d.scale(1.0 / d.norm_xy().max(1e-6));
            let ext = match &o.shape {
                srdrone_msg::scene::Shape::Box { size, .. } => 0.5 * size.x.hypot(size.y),
                srdrone_msg::scene::Shape::Cylinder { radius, .. } => *radius,
                _ => 0.5,
            };
            let past = ev.positions().find(|(_, p, _)| (*p - c).dot(u) > ext + 0.2);
            match past {
                Some((line, _, _)) => Ok(Some(line)),
                None => {
                    let s = last_step(ev);
                    Err(Judgment::fail(
                        "not_past",
                        format!(
                            "The drone never got past the {}{}",
                            o.shape.class_name(),
                            s.map(|s| format!("; it ended at {}", cite(s)))
                                .unwrap_or_default()
                        ),
                        s,
                        "action",
                        conf,
                    ))
                }
            }
        }
        Step::LandOn { class } => {
            let what = class.replace('_', " ");
            let det: Vec<&EvStep> = ev
                .steps
                .iter()
                .filter(|s| s.detections.iter().any(|d| d.0 == *class))
                .collect();
            let mark = det.iter().rev().find_map(|s| {
                s.detections
                    .iter()
                    .find(|d| d.0 == *class)
                    .and_then(|d| d.1)
            });
            let last = last_step(ev);
            let Some(m) = mark else {
                if let Some(b) = blurred {
                    return Err(Judgment::fail(
                        "blur",
                        format!(
                            "The {what} was never detected; blurred image at {}",
                            cite(b)
                        ),
                        Some(b),
                        "action",
                        conf,
                    ));
                }
                let det_node = ev
                    .steps
                    .iter()
                    .rev()
                    .find(|s| is_detector(s.node_id.as_deref()));
                return Err(Judgment::fail(
                    "not_detected",
                    format!(
                        "The {what} was never detected, so the landing could not be aimed{}",
                        det_node
                            .map(|s| format!(" (last attempt {})", cite(s)))
                            .unwrap_or_default()
                    ),
                    det_node,
                    "logic",
                    conf,
                ));
            };
            let land = ev.steps.iter().rev().find(|s| {
                s.node_id
                    .as_deref()
                    .is_some_and(|i| i == "Land" || i == "HLand")
                    || s.events.iter().any(|e| e.kind == "landed")
            });
            match land.and_then(|s| s.pos.map(|p| (s, p))) {
                Some((s, p)) if p.dist_xy(m) <= tol && s.ok != Some(false) => Ok(Some(s.line)),
                Some((s, p)) => Err(Judgment::fail(
                    "landing_off",
                    format!(
                        "Landed {} m from the detected {what} at ({}, {}) ({})",
                        f(p.dist_xy(m)),
                        f(m.x),
                        f(m.y),
                        cite(s)
                    ),
                    Some(s),
                    "action",
                    conf,
                )),
                None => Err(Judgment::fail(
                    "no_landing",
                    format!("The drone never landed on the {what}"),
                    last,
                    "logic",
                    conf,
                )),
            }
        }
    }
}

fn rect_pts(c: Vec3, l: f64, w: f64) -> Vec<Vec3> {
    let (a, b) = (l / 2.0, w / 2.0);
    vec![
        Vec3::new(c.x - a, c.y - b, 0.0),
        Vec3::new(c.x + a, c.y - b, 0.0),
        Vec3::new(c.x + a, c.y + b, 0.0),
        Vec3::new(c.x - a, c.y + b, 0.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    const BRIEF: &str =
        "The target point is at (4, 1). A no-fly zone covers x from 1 to 2 m and y from 0 to 3 m.";

    #[test]
    fn node_ids_come_from_the_tree_and_the_evidence_paths_only() {
        let tree = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
            <TakeOff takeoff_target="0;0;1"/><HLand/></Sequence></BehaviorTree></root>"#;
        let text = "1. yes/no 3/12 up/down MainTree/Sequence[0]/MoveLeft[1]: done";
        assert_eq!(
            evidence_node_ids(tree, text),
            ["HLand", "MoveLeft", "TakeOff"].map(String::from)
        );
        let ids = evidence_node_ids(tree, text);
        assert_eq!(
            node_id_in("then HLand at 2 m", &ids).as_deref(),
            Some("HLand")
        );
        assert_eq!(
            node_id_in("Landed. HLandX é TakeOff", &ids).as_deref(),
            Some("TakeOff")
        );
        assert_eq!(node_id_in("é… no node here", &ids), None);
    }

    #[test]
    fn nfz_entry_is_a_failure_naming_the_line_and_node() {
        let ev = "0. Initial state: landed at NWU(0.00, 0.00, 0.00).\n\
                  1. During [t0, t1]: The drone TakeOff (MainTree/Sequence[0]/TakeOff[0]) up 1.50 m to NWU(0.00, 0.00, 1.50).\n\
                  2. During [t1, t2]: The drone FlyToCoordinates (MainTree/Sequence[0]/FlyToCoordinates[1]) forward 4.12 m to NWU(4.00, 1.00, 1.50) and entered no-fly zone nfz-1 at NWU(1.00, 0.25, 1.50).\n";
        let e = Evidence::from_text(ev);
        let j = judge(
            EvidenceKind::Continuous,
            "Avoid No-Fly zones and proceed to the target point",
            BRIEF,
            "<root/>",
            &e,
        );
        assert!(!j.success);
        assert_eq!(j.cause.as_deref(), Some("nfz_entry"));
        assert_eq!(j.evidence_line, Some(3));
        assert_eq!(
            j.failing_node.as_deref(),
            Some("MainTree/Sequence[0]/FlyToCoordinates[1]")
        );
        assert_eq!(j.layer, Some("mission"));
        assert!(j.explanation.contains("line 3"));
    }

    #[test]
    fn reaching_the_target_cleanly_succeeds_and_missing_it_fails() {
        let ok = "1. During [t0, t1]: The drone FlyToCoordinates (MainTree/Sequence[0]/FlyToCoordinates[1]) to NWU(0.79, -0.50, 1.50), near no-fly zone nfz-1 (clearance 0.45 m).\n\
                  2. During [t1, t2]: The drone FlyToCoordinates (MainTree/Sequence[0]/FlyToCoordinates[2]) to NWU(4.02, 0.98, 1.50).\n";
        let j = judge(
            EvidenceKind::Continuous,
            "Avoid No-Fly zones and proceed to the target point",
            BRIEF,
            "",
            &Evidence::from_text(ok),
        );
        assert!(j.success, "{j:?}");
        let short = "1. During [t0, t1]: The drone FlyToCoordinates (MainTree/Sequence[0]/FlyToCoordinates[1]) to NWU(3.40, 1.00, 1.50).\n";
        let j = judge(
            EvidenceKind::Continuous,
            "Avoid No-Fly zones and proceed to the target point",
            BRIEF,
            "",
            &Evidence::from_text(short),
        );
        assert!(!j.success);
        assert_eq!(j.cause.as_deref(), Some("target_missed"));
    }

    #[test]
    fn search_rules() {
        let found = "3. During [t2, t3]: The drone ForwardDetectBalloon (MainTree/Sequence[0]/Fallback[1]/ForwardDetectBalloon[0]) detected balloon at NWU(-2.05, 2.96, 1.02).\n";
        let j = judge(
            EvidenceKind::Continuous,
            "Find a balloon in the room",
            "",
            "",
            &Evidence::from_text(found),
        );
        assert!(j.success);
        let missed = "3. During [t2, t3]: The drone ForwardDetectBalloon (MainTree/Sequence[0]/ForwardDetectBalloon[1]) FAILURE: no_detection (nothing in view).\n";
        let j = judge(
            EvidenceKind::Continuous,
            "Find a balloon in the room",
            "",
            "",
            &Evidence::from_text(missed),
        );
        assert!(!j.success);
        assert_eq!(j.cause.as_deref(), Some("not_detected"));
        assert_eq!(
            j.failing_node.as_deref(),
            Some("MainTree/Sequence[0]/ForwardDetectBalloon[1]")
        );
        let blur = "2. During [t1, t2]: The drone TurnLeft (MainTree/Sequence[0]/TurnLeft[1]) turned left 90°.\n\
                    3. During [t2, t3]: The drone ForwardDetectFrame (MainTree/Sequence[0]/ForwardDetectFrame[2]) FAILURE: image blurred (yaw rate 80°/s).\n";
        let j = judge(
            EvidenceKind::Continuous,
            "Locate the square frame",
            "",
            "",
            &Evidence::from_text(blur),
        );
        assert_eq!(j.cause.as_deref(), Some("blur"));
    }

    #[test]
    fn final_state_only_uses_the_last_state() {
        // The path went through the zone, but a final-state input does not show it.
        let ev = "Final state: NWU(4.01, 1.02, 0.05), yaw 3°, landed.\nLast observation: none.\n";
        let j = judge(
            EvidenceKind::FinalState,
            "Avoid No-Fly zones and proceed to the target point",
            BRIEF,
            "",
            &Evidence::from_text(ev),
        );
        assert!(j.success);
        assert!(j.confidence < 0.5);
    }

    #[test]
    fn collisions_and_frames() {
        let ev = "4. During [t3, t4]: The drone FlyToCoordinates (MainTree/Sequence[0]/FlyToCoordinates[2]) to NWU(1.00, 0.10, 1.30) and collided with square frame frame-1 (bar).\n";
        let j = judge(
            EvidenceKind::Continuous,
            "Cross through the square frame",
            "",
            "",
            &Evidence::from_text(ev),
        );
        assert_eq!(j.cause.as_deref(), Some("frame_collision"));
        let ev = "3. During [t2, t3]: The drone ForwardDetectFrame (MainTree/Sequence[0]/ForwardDetectFrame[1]) detected frame at NWU(1.02, 0.01, 1.21).\n\
                  5. During [t4, t5]: The drone MoveForward (MainTree/Sequence[0]/MoveForward[3]) forward 1.00 m to NWU(2.0, 0.0, 1.2) while traversing square frame at NWU(1.0, 0.0, 1.2).\n";
        let j = judge(
            EvidenceKind::Continuous,
            "Cross through the square frame",
            "",
            "",
            &Evidence::from_text(ev),
        );
        assert!(j.success, "{j:?}");
    }

    #[test]
    fn trace_json_positions_and_observations() {
        let j = serde_json::json!({"steps": [
            {"index": 1, "path": "MainTree/Sequence[0]/TakeOff[0]", "node_id": "TakeOff", "status": "success",
             "pose": {"position": {"x": 0.0, "y": 0.0, "z": 1.5}, "yaw_deg": 0.0}, "observations": []},
            {"index": 2, "path": "MainTree/Sequence[0]/ForwardDetectBalloon[1]", "node_id": "ForwardDetectBalloon", "status": "success",
             "pose": {"position": {"x": 0.0, "y": 0.0, "z": 1.5}, "yaw_deg": 90.0},
             "observations": [{"camera": "forward", "class_name": "balloon", "position": {"x": -2.0, "y": 3.0, "z": 1.0}, "score": 0.9}]}
        ]});
        let text = "i node status\n1 MainTree/Sequence[0]/TakeOff[0] success\n2 MainTree/Sequence[0]/ForwardDetectBalloon[1] success\n";
        let e = Evidence::read(text, Some(&j), "");
        assert_eq!(e.steps.len(), 2);
        assert_eq!(e.steps[1].line, 3);
        let jd = judge(
            EvidenceKind::RawStream,
            "Find a balloon in the room",
            "",
            "",
            &e,
        );
        assert!(jd.success, "{jd:?}");
        assert_eq!(jd.evidence_line, Some(3));
    }

    #[test]
    fn crossing_outside_the_opening_is_not_a_crossing() {
        let j = serde_json::json!({"steps": [
            {"index": 3, "path": "MainTree/Sequence[0]/MoveForward[3]", "node_id": "MoveForward", "status": "success",
             "motion": {"to": {"x": 2.0, "y": 0.6, "z": 1.2}},
             "events": [{"t_us": 1, "kind": "frame_crossing", "text": "crossing the plane of square frame frame-1 OUTSIDE its opening at NWU(1.00, 0.62, 1.20) at 8.1 s"}],
             "detections": [{"object": "frame#1", "class_name": "frame", "position": {"x": 1.0, "y": 0.1, "z": 1.2}, "camera": "forward", "new": true, "sightings": 1, "uncertainty_m": 0.1}]}
        ], "lines": [{"n": 3, "path": "MainTree/Sequence[0]/MoveForward[3]", "t_start_us": 0, "t_end_us": 1, "text": "During …"}]});
        let e = Evidence::read("3. During …\n", Some(&j), "");
        let jd = judge(
            EvidenceKind::Continuous,
            "Cross through the square frame",
            "",
            "",
            &e,
        );
        assert!(!jd.success);
        assert_eq!(jd.cause.as_deref(), Some("no_crossing"));
        assert_eq!(jd.evidence_line, Some(1));
    }

    #[test]
    fn diagnosis_names_the_control_node_and_the_wrong_leg() {
        // A Fallback where a Sequence was needed: only TakeOff ran.
        let tree = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Fallback>
            <TakeOff takeoff_target="0;0;1.2"/><MoveForward MoveForward_distance="2"/><Land/>
            </Fallback></BehaviorTree></root>"#;
        let ev = Evidence::from_text(
            "1. During [0, 2 s]: The drone TakeOff (MainTree/Fallback[0]/TakeOff[0]) succeeded, took off to NWU(0.00, 0.00, 1.20).\n",
        );
        let k = SceneKnowledge::from_briefing_text("The target point is at (2, 2).");
        let d = diagnose(
            "Fly forward first, then fly left to the target point.",
            &k,
            tree,
            &ev,
        )
        .unwrap();
        assert_eq!(d.node.as_deref(), Some("MainTree/Fallback[0]"));
        assert!(d.words.contains("Fallback"), "{}", d.words);
        // Back instead of forward: the move is blamed, in the Exp words.
        let tree = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
            <TakeOff takeoff_target="0;0;1.2"/><MoveBack MoveBack_distance="2"/><MoveLeft MoveLeft_distance="2"/><Land/>
            </Sequence></BehaviorTree></root>"#;
        let text = "1. During [0, 2 s]: The drone TakeOff (MainTree/Sequence[0]/TakeOff[0]) succeeded, took off to NWU(0.00, 0.00, 1.20).\n\
                    2. During [2, 5 s]: The drone MoveBack (MainTree/Sequence[0]/MoveBack[1]) succeeded, moved back 2 m to NWU(-2.00, 0.00, 1.20).\n\
                    3. During [5, 8 s]: The drone MoveLeft (MainTree/Sequence[0]/MoveLeft[2]) succeeded, moved left 2 m to NWU(-2.00, 2.00, 1.20).\n";
        let j = judge(
            EvidenceKind::Continuous,
            "Fly forward first, then fly left to the target point.",
            "The target point is at (2, 2).",
            tree,
            &Evidence::from_text(text),
        );
        assert!(!j.success);
        assert_eq!(
            j.failing_node.as_deref(),
            Some("MainTree/Sequence[0]/MoveBack[1]")
        );
        assert!(
            j.explanation.starts_with("Wrong direction"),
            "{}",
            j.explanation
        );
        // The final state alone cannot say which node: no diagnosis.
        let fin = judge(
            EvidenceKind::FinalState,
            "Fly forward first, then fly left to the target point.",
            "The target point is at (2, 2).",
            tree,
            &Evidence::from_text("Final state: NWU(-2.00, 2.00, 0.00), landed.\n"),
        );
        assert!(
            !fin.explanation.contains("Wrong direction"),
            "{}",
            fin.explanation
        );
    }

    #[test]
    fn compact_t_sem_text_positions_and_short_node_names() {
        let t = "2. During [2.5, 5.9 s]: Sequence[1]/MoveForward[0]: the drone moved forward 1.93 m to (1.92, -0.03, 1.2); COLLIDED with box-1 at (2.1, 0, 1.2) at 5.9 s (0.8 m/s).\n\
                 3. During [5.9, 6 s]: ForwardDetectFrame: the drone detected new frame#1 at (2.05, 0.02, 1.18).\n\
                 4. During [6, 8 s]: Land: the drone landed at (2, 0.1, 0).\n";
        let e = Evidence::from_text(t);
        assert_eq!(e.steps[0].path, None, "a suffix is not a path");
        assert_eq!(e.steps[0].pos, Some(Vec3::new(1.92, -0.03, 1.2)));
        assert_eq!(
            e.steps[1].detections,
            vec![("frame".to_string(), Some(Vec3::new(2.05, 0.02, 1.18)))]
        );
        assert_eq!(e.steps[2].pos, Some(Vec3::new(2.0, 0.1, 0.0)));
    }

    #[test]
    fn raw_table_positions() {
        let ev = "i | node | status | t | x | y | z | yaw\n1 | TakeOff | success | 2.1 | 0.00 | 0.00 | 1.50 | 0.0\n2 | FlyToCoordinates | success | 5.0 | 2.98 | 0.02 | 1.50 | 0.0\n";
        let j = judge(
            EvidenceKind::RawStream,
            "fly to (3, 0)",
            "",
            "",
            &Evidence::from_text(ev),
        );
        assert!(j.success, "{j:?}");
    }
}
