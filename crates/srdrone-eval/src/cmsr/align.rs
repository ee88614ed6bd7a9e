//! Align(T_ego, R): the numbered T_sem lines.
//!
//! Line format (one line per step, `n` = step index t):
//!
//! ```text
//! 0. At 0 s: the drone is landed at (0, 0, 0), facing +x (positions NWU, m).
//! n. During [t_{n-1}, t_n s]: <node>[ <status>]: the drone <motion>[, <turn>][; <detection>]…[; <event>]…[; <relation>]….
//! n+1. Flight ended at <t> s: <reason or CRASHED> (tree <status>); the drone is <on the ground/airborne>[ at <p>], facing <dir>.
//! n+2. Environment memory: <observed objects>.
//! ```
//!
//! The interval `[t_{n-1}, t_n]` is written with its values in seconds
//! (`During [2.6, 4.4 s]`); a line without a status word succeeded.
//!
//! Compactness (T_sem must stay under 2 % of the raw stream's tokens):
//!
//! * `<node>` is the node ID when no other node of the flown tree has it
//!   (`TakeOff`), else the shortest unique suffix of its path
//!   (`ForwardDetectBalloon[1]`, `Sequence[0]/TurnLeft[0]`); the full path
//!   is the line's [`SemLine::path`] and the judge is given the tree's
//!   path list;
//! * a node that only sensed in place is told by its detections, without
//!   "held position";
//! * numbers carry at most two decimals and no trailing zeros;
//! * a relation is printed when it is a safety fact (salience 3) or when
//!   it changed since the object was last mentioned (a different phrase,
//!   or a distance that moved by at least [`REPEAT_DISTANCE_M`]);
//! * camera sightings of one camera, class and memory entry inside a line
//!   are one phrase with their count and time span ("forward camera saw a
//!   frame 3× (frame#1)"), with their time span on lines longer than
//!   [`LONG_LINE_US`]; positions of observed objects are in the memory
//!   line and in the detections of nodes;
//! * the briefing is not repeated (the judge is given it), and the final
//!   state's position only when it differs from the last step's end.
//!
//! Every collision, no-fly-zone entry/exit, frame crossing, geofence or
//! envelope event and every detection of a node is printed on the line
//! of its step.

use std::collections::HashMap;

use srdrone_msg::{ActionStatus, CameraId, FlightLog};

use super::memory::EnvironmentMemory;
use super::motion::{facing, BehaviorType};
use super::{CmsrParams, SemLine, SemStep};
use crate::geom::{fmt_p, num};
use crate::trace::Trace;

/// A relation already told is told again only when its distance moved by
/// at least this much, m.
pub const REPEAT_DISTANCE_M: f64 = 0.5;

/// Lines longer than this give the times of their camera sightings, µs.
pub const LONG_LINE_US: u64 = 5_000_000;

/// Seconds with one decimal, no trailing `.0` (`2.5`, `4`).
pub(crate) fn secs(t: u64) -> String {
    let s = format!("{:.1}", t as f64 / 1e6);
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

/// The camera's name in T_sem.
pub(crate) fn camera_word(c: CameraId) -> &'static str {
    match c {
        CameraId::Forward => "forward",
        CameraId::Down => "down",
    }
}

/// Shortest unique suffixes (whole segments) of node paths.
pub(crate) struct NodeRefs {
    /// How many paths end with each suffix (`X[1]`, `Seq[0]/X[1]`, …) and
    /// how many end with each bare node ID.
    suffixes: HashMap<String, usize>,
    ids: HashMap<String, usize>,
    cache: HashMap<String, String>,
}

impl NodeRefs {
    pub(crate) fn new(plan_xml: &str, steps: &[SemStep]) -> Self {
        let mut all = crate::paths::node_paths_of_xml(plan_xml);
        let mut seen: std::collections::HashSet<String> = all.iter().cloned().collect();
        for s in steps {
            if let Some(p) = &s.path {
                if seen.insert(p.clone()) {
                    all.push(p.clone());
                }
            }
        }
        let mut suffixes: HashMap<String, usize> = HashMap::new();
        let mut ids: HashMap<String, usize> = HashMap::new();
        for p in &all {
            let mut start = p.len();
            // Every suffix made of whole segments, the whole path included.
            loop {
                let head = &p[..start];
                let cut = head.rfind('/');
                let from = cut.map_or(0, |c| c + 1);
                *suffixes.entry(p[from..].to_string()).or_default() += 1;
                match cut {
                    Some(c) => start = c,
                    None => break,
                }
            }
            let last = p.rsplit('/').next().unwrap_or(p);
            let id = last.split('[').next().unwrap_or(last);
            *ids.entry(id.to_string()).or_default() += 1;
        }
        NodeRefs {
            suffixes,
            ids,
            cache: HashMap::new(),
        }
    }

    /// The node ID when no other node has it, else the shortest suffix of
    /// `path` no other path ends with.
    pub(crate) fn short(&mut self, path: &str) -> String {
        if let Some(s) = self.cache.get(path) {
            return s.clone();
        }
        let last = path.rsplit('/').next().unwrap_or(path);
        let id = last.split('[').next().unwrap_or(last);
        let out = if path.contains('/') && self.ids.get(id).copied().unwrap_or(0) <= 1 {
            id.to_string()
        } else {
            let mut out = path.to_string();
            let mut start = path.len();
            while let Some(c) = path[..start].rfind('/') {
                let suffix = &path[c + 1..];
                if self.suffixes.get(suffix).copied().unwrap_or(0) <= 1 {
                    out = suffix.to_string();
                    break;
                }
                start = c;
            }
            out
        };
        self.cache.insert(path.to_string(), out.clone());
        out
    }
}

/// The events in words, camera sightings grouped by camera, class and
/// memory entry (with their times when `long`).
fn event_parts(events: &[super::StepEvent], long: bool, parts: &mut Vec<String>) {
    use std::fmt::Write;
    for (k, e) in events.iter().enumerate() {
        let Some(first) = &e.sighting else {
            parts.push(e.text.clone());
            continue;
        };
        let same = |x: &&super::StepEvent| {
            x.sighting.as_ref().is_some_and(|y| {
                y.camera == first.camera
                    && y.class_name == first.class_name
                    && y.object == first.object
            })
        };
        // A group is told once, where it starts.
        if events[..k].iter().any(|x| same(&x)) {
            continue;
        }
        let group: Vec<&super::StepEvent> = events[k..].iter().filter(same).collect();
        let n = group.len();
        let mut w = format!(
            "{} camera saw a {}{} ({}{}",
            camera_word(first.camera),
            first.class_name,
            if n > 1 {
                format!(" {n}×")
            } else {
                String::new()
            },
            if first.new { "new " } else { "" },
            first.object
        );
        if long {
            if n > 1 {
                let _ = write!(w, ", {}-{} s", secs(group[0].t_us), secs(group[n - 1].t_us));
            } else {
                let _ = write!(w, ", {} s", secs(e.t_us));
            }
        }
        w.push(')');
        parts.push(w);
    }
}

/// `None` for success (a line without a status word succeeded).
fn status_words(s: &SemStep) -> Option<String> {
    Some(match (s.status, &s.failure) {
        (Some(ActionStatus::Success), _) => return None,
        (Some(ActionStatus::Failure), Some(f)) => format!("FAILED ({})", short_failure(f)),
        (Some(ActionStatus::Failure), None) => "FAILED".into(),
        (Some(ActionStatus::Halted), Some(f)) => format!("was halted ({})", short_failure(f)),
        (Some(ActionStatus::Halted), None) => "was halted".into(),
        (None, _) => "was still running when the log ends".into(),
    })
}

/// A failure tag `code: reason` without what the node id already says:
/// `crashed: the vehicle crashed during the action` is `crashed`;
/// `no_detection: no balloon detected by the forward camera within 1.0 s
/// (51 frames)` is `no_detection within 1.0 s`. Other reasons are kept.
fn short_failure(f: &str) -> String {
    let (code, reason) = f.split_once(": ").unwrap_or((f, ""));
    match code {
        "crashed" => code.to_string(),
        "no_detection" => match reason.find("within ") {
            Some(i) => {
                let w = &reason[i + "within ".len()..];
                let w = w.split(" (").next().unwrap_or(w);
                let w = w.strip_suffix(" s").unwrap_or(w);
                match w.parse::<f64>() {
                    Ok(v) => format!("{code} in {} s", num(v)),
                    Err(_) => f.to_string(),
                }
            }
            None => f.to_string(),
        },
        _ => f.to_string(),
    }
}

/// The phrase of a relation text before the object's name, without its
/// numbers: the key under which repetitions are suppressed.
fn rel_key(text: &str, object: &str) -> String {
    let head = text.find(object).map(|i| &text[..i]).unwrap_or(text);
    head.chars()
        .filter(|c| !c.is_ascii_digit() && *c != '.')
        .collect()
}

/// Builds the numbered lines.
pub(super) fn align(
    trace: &Trace,
    log: &FlightLog,
    steps: &[SemStep],
    end_events: &[super::StepEvent],
    memory: &EnvironmentMemory,
    _params: &CmsrParams,
) -> Vec<SemLine> {
    use std::fmt::Write;
    let mut lines = Vec::with_capacity(steps.len() + 3);
    let p0 = trace.initial.position;
    let state0 = if p0.z <= 0.10 { "landed" } else { "hovering" };
    // The start pose is in the briefing; told again only when it differs.
    let start = log.header.start.position;
    let at = if start.dist(p0) < 0.1 {
        "its start".to_string()
    } else {
        fmt_p(p0)
    };
    lines.push(SemLine {
        n: 0,
        path: None,
        t_start_us: trace.t0_us,
        t_end_us: trace.t0_us,
        text: format!(
            "At {} s: the drone is {state0} at {at}, {}.",
            secs(trace.t0_us),
            facing(trace.initial.yaw_deg),
        ),
    });
    let mut refs = NodeRefs::new(&log.header.plan_xml, steps);
    // Last told relation per object: (phrase, distance).
    let mut told: HashMap<&str, (String, f64)> = HashMap::new();
    let mut text = String::new();
    for s in steps {
        let m = &s.motion;
        text.clear();
        let has_node = s.path.as_deref().is_some_and(|p| !p.is_empty());
        let _ = write!(
            text,
            "During [{}, {} s]: ",
            secs(m.t_start_us),
            secs(m.t_end_us)
        );
        if has_node {
            text.push_str(&refs.short(s.path.as_deref().unwrap_or_default()));
            if let Some(w) = status_words(s) {
                text.push(' ');
                text.push_str(&w);
            }
        } else {
            text.push_str("after the last node");
        }
        text.push_str(": the drone ");
        // The node's own result first: motion (unless it only sensed in
        // place), its detections; then the events in time order, then the
        // relations.
        let mut parts: Vec<String> = Vec::new();
        let sensed_in_place = matches!(m.behavior_type, BehaviorType::Sense | BehaviorType::Hold)
            && m.orientation_text.is_empty();
        if !sensed_in_place {
            let mut p = m.displacement_text.clone();
            if !m.orientation_text.is_empty() {
                if m.behavior_type == BehaviorType::Turn {
                    p = m.orientation_text.clone();
                } else {
                    p.push_str(", ");
                    p.push_str(&m.orientation_text);
                }
            }
            parts.push(p);
        }
        for d in &s.detections {
            parts.push(d.text());
        }
        let long = m.t_end_us.saturating_sub(m.t_start_us) > LONG_LINE_US;
        event_parts(&s.events, long, &mut parts);
        // Relations: safety facts always; others when new or when the
        // distance moved since the object was last told.
        let best_low = s
            .relations
            .iter()
            .filter(|r| r.salience == 1 && !r.text.is_empty())
            .min_by(|a, b| a.min_distance_m.total_cmp(&b.min_distance_m));
        for r in s.relations.iter().filter(|r| {
            !r.text.is_empty() && (r.salience >= 2 || best_low.is_some_and(|b| std::ptr::eq(*r, b)))
        }) {
            let key = rel_key(&r.text, &r.object);
            let d = r.distance_end_m;
            let repeat = told.get(r.object.as_str()).is_some_and(|(k0, d0)| {
                (d - d0).abs() < REPEAT_DISTANCE_M && (r.salience <= 1 || *k0 == key)
            });
            if r.salience >= 3 || !repeat {
                parts.push(r.text.clone());
                told.insert(r.object.as_str(), (key, d));
            }
        }
        if parts.is_empty() {
            parts.push("held position".into());
        }
        text.push_str(&parts.join("; "));
        text.push('.');
        lines.push(SemLine {
            n: s.index,
            path: s.path.clone(),
            t_start_us: m.t_start_us,
            t_end_us: m.t_end_us,
            text: text.clone(),
        });
    }
    let n = steps.last().map_or(1, |s| s.index + 1);
    let t_last = log.telemetry.last().map_or(trace.t0_us, |s| s.t_us);
    let end_text = match &log.end {
        Some(e) if e.reason == "tree finished" && !e.crashed => {
            format!("Flight ended at {} s: tree {}", secs(e.t_us), e.tree_status)
        }
        Some(e) => format!(
            "Flight ended at {} s: {} (tree {})",
            secs(e.t_us),
            if e.crashed && e.reason.starts_with("crash") {
                "CRASHED"
            } else {
                &e.reason
            },
            e.tree_status,
        ),
        None => format!(
            "Log ends at {} s without an end record (cut short)",
            secs(t_last)
        ),
    };
    let last_pose = log.telemetry.last().map(|s| (s.position, s.yaw_deg));
    let last_step_end = steps.last().map(|s| s.motion.to);
    let mut tail = Vec::new();
    event_parts(end_events, false, &mut tail);
    let end_text = if tail.is_empty() {
        end_text
    } else {
        format!("{end_text}; after the last node {}", tail.join("; "))
    };
    let end_text = match last_pose {
        Some((p, y)) => format!(
            "{end_text}; the drone is {}{}, {}.",
            if p.z <= 0.10 {
                "on the ground"
            } else {
                "airborne"
            },
            if last_step_end.is_some_and(|q| q.dist(p) < 0.1) {
                String::new()
            } else {
                format!(" at {}", fmt_p(p))
            },
            facing(y)
        ),
        None => format!("{end_text}."),
    };
    // The end line covers the time after the last step.
    let t_after = steps
        .last()
        .map_or(t_last, |s| s.motion.t_end_us.min(t_last));
    lines.push(SemLine {
        n,
        path: None,
        t_start_us: t_after,
        t_end_us: t_last,
        text: end_text,
    });
    // Confirmed entries in full; single unconfirmed sightings by id.
    let mut observed: Vec<String> = Vec::new();
    let mut single: Vec<&str> = Vec::new();
    for o in memory.objects.iter().filter(|o| o.sightings > 0) {
        let a = o.first_seen_us.unwrap_or(0);
        if o.origin == super::memory::Origin::Briefing {
            observed.push(format!("{} (briefed), seen {}×", o.id, o.sightings));
        } else if o.sightings == 1
            && !steps
                .iter()
                .any(|s| s.detections.iter().any(|d| d.object == o.id))
        {
            single.push(&o.id);
        } else if o.sightings == 1 {
            observed.push(format!(
                "{} at {}, seen at {} s",
                o.id,
                fmt_p(o.position),
                secs(a)
            ));
        } else {
            observed.push(format!(
                "{} at {} ±{} m, seen {}× from {} s",
                o.id,
                fmt_p(o.position),
                num(o.uncertainty_m),
                o.sightings,
                secs(a),
            ));
        }
    }
    if !single.is_empty() {
        observed.push(format!("seen once, unconfirmed: {}", single.join(", ")));
    }
    lines.push(SemLine {
        n: n + 1,
        path: None,
        t_start_us: t_last,
        t_end_us: t_last,
        text: if observed.is_empty() {
            "Environment memory: nothing was observed.".into()
        } else {
            format!("Environment memory: {}.", observed.join("; "))
        },
    });
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failure_words_and_times() {
        assert_eq!(
            short_failure(
                "no_detection: no balloon detected by the forward camera within 1.0 s (51 frames)"
            ),
            "no_detection in 1 s"
        );
        assert_eq!(
            short_failure("crashed: the vehicle crashed during the action"),
            "crashed"
        );
        assert_eq!(
            short_failure("blurred: image blurred (yaw rate 80°/s)"),
            "blurred: image blurred (yaw rate 80°/s)"
        );
        assert_eq!(secs(2_500_000), "2.5");
        let mut r = NodeRefs {
            suffixes: HashMap::new(),
            ids: HashMap::new(),
            cache: HashMap::new(),
        };
        let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
            <TakeOff/><Fallback><ForwardDetectBalloon/><Sequence><TurnLeft/><ForwardDetectBalloon/></Sequence></Fallback>
            <Sequence><TurnLeft/></Sequence></Sequence></BehaviorTree></root>"#;
        r = NodeRefs {
            cache: r.cache,
            ..NodeRefs::new(xml, &[])
        };
        assert_eq!(r.short("MainTree/Sequence[0]/TakeOff[0]"), "TakeOff");
        assert_eq!(
            r.short("MainTree/Sequence[0]/Fallback[1]/ForwardDetectBalloon[0]"),
            "ForwardDetectBalloon[0]"
        );
        assert_eq!(
            r.short("MainTree/Sequence[0]/Fallback[1]/Sequence[1]/TurnLeft[0]"),
            "Sequence[1]/TurnLeft[0]"
        );
        assert_eq!(
            r.short("MainTree/Sequence[0]/Sequence[2]/TurnLeft[0]"),
            "Sequence[2]/TurnLeft[0]"
        );
        assert_eq!(secs(4_000_000), "4");
    }
}
