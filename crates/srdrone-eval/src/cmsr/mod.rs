//! CMSR, the paper's Algorithm 1: Continuous Motion and Spatial Reasoning.
//!
//! ```text
//! T_ego ← ∅; R ← ∅; O ← O_0 (the briefing)
//! for t in 1..=n:
//!     M_t ← DeriveMotion(π_{t−1}, π_t)            // motion.rs
//!     O   ← UpdateEnvironmentState(O, π_t)        // memory.rs (E_t and camera sightings)
//!     R_t ← {(o, InferSpatialRelation(M_t, o)) : o ∈ O}   // relation.rs
//! T_sem ← Align(T_ego, R)                          // align.rs
//! ```
//!
//! Differences from the paper, all deliberate: InferSpatialRelation is
//! computed geometrically on the full-rate segment between the two states
//! (so nothing between action boundaries is missed) instead of asked of an
//! LLM; O starts from the briefing (never the hidden world) and hidden
//! objects enter only through observations; collisions, no-fly-zone
//! entries/exits and frame crossings come from the log's events, which the
//! drone itself perceives. Positions are the drone's estimates, never
//! ground truth. The output is deterministic.

mod align;
pub(crate) use align::camera_word;
pub mod memory;
pub mod motion;
pub mod relation;

use serde::{Deserialize, Serialize};
use srdrone_msg::{ActionStatus, EventKind, FlightLog, Pose};

use crate::flight::FlightView;
use crate::trace::{NodeClass, Trace, TraceStep};

pub use memory::{EnvironmentMemory, MemoryObject, Origin, Sighting};
pub use motion::{BehaviorType, Motion};
pub use relation::{Intent, Relation, SafetyFact};

/// Parameters of CMSR.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CmsrParams {
    /// Drone hull radius for clearances, m. Default 0.30.
    pub drone_radius_m: f64,
    /// Hull clearance below which an obstacle or zone is "close", m.
    /// Default 0.30.
    pub near_m: f64,
    /// Distance below which a waypoint counts as reached, m. Default 0.30.
    pub reached_m: f64,
    /// Distance within which proximity is worth a mention, m. Default 2.0.
    pub proximity_m: f64,
    /// A tail of telemetry after the last action longer than this becomes
    /// its own (unfinished) step when a node was still running or the
    /// drone moved, µs. Default 1 000 000.
    pub min_tail_us: u64,
}

impl Default for CmsrParams {
    fn default() -> Self {
        CmsrParams {
            drone_radius_m: 0.30,
            near_m: 0.30,
            reached_m: 0.30,
            proximity_m: 2.0,
            min_tail_us: 1_000_000,
        }
    }
}

/// A perceived event inside a step's segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepEvent {
    /// Time, µs.
    pub t_us: u64,
    /// `collision`, `nfz_enter`, `nfz_exit`, `frame_crossing`, `sighting`,
    /// `geofence`, `envelope`, `failsafe`.
    pub kind: String,
    /// The object, zone or frame the event names, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subject: Option<String>,
    /// The event in words.
    pub text: String,
    /// For a camera sighting: what was seen and the memory entry it
    /// merged into.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sighting: Option<SightingNote>,
}

/// A camera sighting as merged into O.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SightingNote {
    /// Camera.
    pub camera: srdrone_msg::CameraId,
    /// Class label.
    pub class_name: String,
    /// The memory entry it merged into (`frame#1`, or a briefed id).
    pub object: String,
    /// True when it created the entry.
    pub new: bool,
    /// The reported position, NWU m.
    pub position: srdrone_msg::Vec3,
}

/// One step of the semantic trajectory: M_t and R_t for one action (or the
/// unfinished tail of a log cut short).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SemStep {
    /// t: 1-based index into Π (n + 1 for an unfinished tail).
    pub index: usize,
    /// Node path (`None` for a tail whose running node is unknown).
    pub path: Option<String>,
    /// Node ID.
    pub node_id: String,
    /// Completion status (`None` for an unfinished tail).
    pub status: Option<ActionStatus>,
    /// Failure tag code and reason.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// M_t.
    pub motion: Motion,
    /// R_t: the relation to every object of O.
    pub relations: Vec<Relation>,
    /// Perceived events in the segment.
    pub events: Vec<StepEvent>,
    /// Detections reported by this node (E_t).
    pub detections: Vec<DetectionNote>,
}

/// One observation of an information-capture node, as merged into O.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DetectionNote {
    /// The memory entry it merged into (`frame#1`, or a briefed id).
    pub object: String,
    /// Class label.
    pub class_name: String,
    /// The reported position, NWU m.
    pub position: srdrone_msg::Vec3,
    /// Camera.
    pub camera: srdrone_msg::CameraId,
    /// True when it created a new memory entry.
    pub new: bool,
    /// Sightings of the entry so far.
    pub sightings: u32,
    /// The entry's uncertainty, m.
    pub uncertainty_m: f64,
}

impl DetectionNote {
    /// In words: "detected new frame#1 at (…)" / "re-detected frame#1 at
    /// (…)" (sightings and uncertainty are in the memory line).
    pub fn text(&self) -> String {
        format!(
            "{} {} at {}",
            if self.new {
                "detected new"
            } else {
                "re-detected"
            },
            self.object,
            crate::geom::fmt_p(self.position),
        )
    }
}

/// One numbered line of T_sem, tied to its node path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SemLine {
    /// Line number (0 is the initial state).
    pub n: usize,
    /// Node path of the step, if the line belongs to one.
    pub path: Option<String>,
    /// Interval start, µs.
    pub t_start_us: u64,
    /// Interval end, µs.
    pub t_end_us: u64,
    /// The text, without the number.
    pub text: String,
}

/// T_sem: the narrative lines, the structured steps and the final
/// environment memory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SemanticTrajectory {
    /// Task id from the log header.
    pub task_id: Option<String>,
    /// Instruction from the log header.
    pub instruction: Option<String>,
    /// Steps (M_t, R_t).
    pub steps: Vec<SemStep>,
    /// The numbered lines.
    pub lines: Vec<SemLine>,
    /// O after the last step.
    pub memory: EnvironmentMemory,
    /// True when the log has no end record (cut short).
    pub truncated: bool,
    /// Camera sightings after the last step while the drone sat still
    /// (told on the end line).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub end_events: Vec<StepEvent>,
}

impl SemanticTrajectory {
    /// T_sem as text, one numbered line each: `"{n}. {text}"`.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for l in &self.lines {
            s.push_str(&format!("{}. {}\n", l.n, l.text));
        }
        s
    }

    /// The JSON form.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

/// Runs CMSR with default parameters.
pub fn narrate(trace: &Trace, log: &FlightLog) -> SemanticTrajectory {
    narrate_with(trace, log, &CmsrParams::default())
}

/// Runs CMSR: Algorithm 1 over Π with the full-rate segments from `log`.
pub fn narrate_with(trace: &Trace, log: &FlightLog, params: &CmsrParams) -> SemanticTrajectory {
    let view = FlightView::estimate(log);
    let mut memory = EnvironmentMemory::from_briefing(&log.header.briefing);
    let mut steps = Vec::with_capacity(trace.steps.len() + 1);
    let mut prev = trace.initial;
    let mut t_prev = trace.t0_us;
    let mut ev_i = 0usize;
    let mut events: Vec<&srdrone_msg::FlightEvent> = log.events.iter().collect();
    events.sort_by_key(|e| e.t_us);
    for step in &trace.steps {
        let s = run_step(
            step,
            prev,
            t_prev,
            &view,
            &events,
            &mut ev_i,
            &mut memory,
            params,
        );
        steps.push(s);
        prev = step.pose;
        t_prev = step.t_end_us.max(t_prev);
    }
    // The unfinished tail of a flight that ended inside an action (crash,
    // cut-short log) or had events after the last action.
    let t_last = view.last().map(|s| s.t_us).unwrap_or(t_prev);
    // A tail of only camera sightings while the drone sits still after its
    // last node is told on the end line instead.
    let tail_events = events[ev_i..].iter().any(|e| {
        e.t_us > t_prev && is_reported(&e.kind) && !matches!(e.kind, EventKind::Detection { .. })
    });
    let (path, node_id) = running_node(log, t_prev);
    let moved = view
        .last()
        .is_some_and(|s| s.p.dist(prev.position) >= motion::MIN_MOVE_M);
    let mut end_events = Vec::new();
    if (t_last > t_prev + params.min_tail_us && (path.is_some() || moved)) || tail_events {
        let last = view.last().copied();
        let pseudo = TraceStep {
            index: trace.steps.len() + 1,
            t_start_us: t_prev,
            t_end_us: t_last.max(t_prev),
            path: path.clone().unwrap_or_default(),
            node_id: node_id.clone().unwrap_or_else(|| "(none)".into()),
            ports: Default::default(),
            status: ActionStatus::Halted,
            class: node_id
                .as_deref()
                .map(NodeClass::of)
                .unwrap_or(NodeClass::Other),
            pose: last
                .map(|s| Pose {
                    position: s.p,
                    yaw_deg: s.yaw_deg,
                })
                .unwrap_or(prev),
            start_pose: prev,
            observations: vec![],
            failure: None,
        };
        let mut s = run_step(
            &pseudo,
            prev,
            t_prev,
            &view,
            &events,
            &mut ev_i,
            &mut memory,
            params,
        );
        s.status = None;
        s.path = path;
        steps.push(s);
    } else {
        for e in &events[ev_i..] {
            if let Some(se) = describe_event(e, &mut memory) {
                end_events.push(se);
            }
        }
    }
    let truncated = log.end.is_none();
    let lines = align::align(trace, log, &steps, &end_events, &memory, params);
    SemanticTrajectory {
        task_id: log.header.task_id.clone(),
        instruction: log.header.instruction.clone(),
        steps,
        lines,
        memory,
        truncated,
        end_events,
    }
}

/// The last non-control node that went RUNNING after `t_us` (from the
/// transition records), as (path, id): the node running when the log ends.
fn running_node(log: &FlightLog, t_us: u64) -> (Option<String>, Option<String>) {
    let mut found = (None, None);
    for tr in log.transitions.iter().filter(|t| t.t_us >= t_us) {
        if tr.to == "RUNNING" && NodeClass::of(&tr.node_id) != NodeClass::Other {
            found = (Some(tr.path.clone()), Some(tr.node_id.clone()));
        }
    }
    found
}

fn is_reported(k: &EventKind) -> bool {
    !matches!(
        k,
        EventKind::Takeoff { .. } | EventKind::Touchdown { .. } | EventKind::StatusText { .. }
    )
}

#[allow(clippy::too_many_arguments)]
fn run_step(
    step: &TraceStep,
    prev: Pose,
    t_prev: u64,
    view: &FlightView<'_>,
    events: &[&srdrone_msg::FlightEvent],
    ev_i: &mut usize,
    memory: &mut EnvironmentMemory,
    params: &CmsrParams,
) -> SemStep {
    let t_end = step.t_end_us.max(t_prev);
    let seg = view.window(t_prev, t_end);
    let path_len: f64 = seg.windows(2).map(|w| w[0].p.dist(w[1].p)).sum();
    let motion = motion::derive_motion(prev, t_prev, step, path_len);
    // Events of the segment (t_prev, t_end]; the first step also takes t_prev.
    // Camera sightings merge into O as they happen (UpdateEnvironmentState).
    let mut step_events = Vec::new();
    while *ev_i < events.len() && events[*ev_i].t_us <= t_end {
        let e = events[*ev_i];
        *ev_i += 1;
        if let Some(se) = describe_event(e, memory) {
            step_events.push(se);
        }
    }
    // Then the node's own E_t.
    let mut detections = Vec::new();
    for o in &step.observations {
        let s = Sighting {
            t_us: step.t_end_us,
            class: o.class_name.clone(),
            position: o.position,
            camera: o.camera,
        };
        let (i, new) = memory.observe(&s);
        let m = &memory.objects[i];
        detections.push(DetectionNote {
            object: m.id.clone(),
            class_name: o.class_name.clone(),
            position: o.position,
            camera: o.camera,
            new,
            sightings: m.sightings,
            uncertainty_m: m.uncertainty_m,
        });
    }
    let bbox = relation::seg_bbox(seg);
    // R_t over the confirmed entries of O: briefed ones, and observed ones
    // seen at least twice (a single sighting may be a false detection).
    let mut relations: Vec<Relation> = memory
        .objects
        .iter()
        .filter(|o| o.origin == Origin::Briefing || o.sightings >= 2)
        .map(|o| relation::infer(&motion, o, seg, bbox, params))
        .collect();
    // A zone entry the drone perceived as an event is told once, by the
    // event; the geometric fact stays in the JSON form.
    for r in relations.iter_mut() {
        let perceived = step_events
            .iter()
            .any(|e| e.kind.starts_with("nfz_") && e.subject.as_deref() == Some(r.object.as_str()));
        if perceived
            && r.safety
                .iter()
                .any(|f| matches!(f, SafetyFact::InsideZone { .. }))
        {
            r.text.clear();
        }
    }
    SemStep {
        index: step.index,
        path: Some(step.path.clone()),
        node_id: step.node_id.clone(),
        status: Some(step.status),
        failure: step
            .failure
            .as_ref()
            .map(|f| format!("{}: {}", f.code, f.reason)),
        motion,
        relations,
        events: step_events,
        detections,
    }
}

fn describe_event(
    e: &srdrone_msg::FlightEvent,
    memory: &mut EnvironmentMemory,
) -> Option<StepEvent> {
    use crate::geom::{fmt_p as fmt_nwu, fmt_t};
    let mut sighting = None;
    let mut subject: Option<String> = None;
    let (kind, text) = match &e.kind {
        EventKind::Collision {
            object,
            point,
            speed_m_s,
        } => (
            {
                subject = Some(object.clone());
                "collision"
            },
            format!(
                "COLLIDED with {object} at {} at {} ({:.1} m/s)",
                fmt_nwu(*point),
                fmt_t(e.t_us),
                speed_m_s
            ),
        ),
        EventKind::NoFlyZoneEnter { zone, position } => (
            {
                subject = Some(zone.clone());
                "nfz_enter"
            },
            format!(
                "ENTERED no-fly zone {zone} at {} at {}",
                fmt_nwu(*position),
                fmt_t(e.t_us)
            ),
        ),
        EventKind::NoFlyZoneExit { zone, position } => (
            {
                subject = Some(zone.clone());
                "nfz_exit"
            },
            format!(
                "left no-fly zone {zone} at {} at {}",
                fmt_nwu(*position),
                fmt_t(e.t_us)
            ),
        ),
        EventKind::FrameCrossing {
            frame,
            inside_opening,
            point,
        } => {
            subject = Some(frame.clone());
            let name = memory
                .nearest("frame", *point, 1.5)
                .map(|m| format!("square frame {}", m.id))
                .unwrap_or_else(|| format!("square frame {frame}"));
            (
                "frame_crossing",
                if *inside_opening {
                    format!(
                        "traversed {name} through its opening at {} at {}",
                        fmt_nwu(*point),
                        fmt_t(e.t_us)
                    )
                } else {
                    format!(
                        "crossed the plane of {name} OUTSIDE its opening at {} at {}",
                        fmt_nwu(*point),
                        fmt_t(e.t_us)
                    )
                },
            )
        }
        EventKind::Detection {
            camera,
            class_name,
            position,
            ..
        } => {
            let (i, new) = memory.observe(&Sighting {
                t_us: e.t_us,
                class: class_name.clone(),
                position: *position,
                camera: *camera,
            });
            let object = memory.objects[i].id.clone();
            subject = Some(object.clone());
            sighting = Some(SightingNote {
                camera: *camera,
                class_name: class_name.clone(),
                object,
                new,
                position: *position,
            });
            (
                "sighting",
                format!(
                    "{} camera saw a {class_name} at {} at {}",
                    align::camera_word(*camera),
                    fmt_nwu(*position),
                    fmt_t(e.t_us)
                ),
            )
        }
        EventKind::GeofenceBreach { position } => (
            "geofence",
            format!(
                "LEFT THE GEOFENCE at {} at {}",
                fmt_nwu(*position),
                fmt_t(e.t_us)
            ),
        ),
        EventKind::Envelope { mode, code, reason } => (
            "envelope",
            format!("safety envelope ({mode}) {code}: {reason}"),
        ),
        EventKind::Failsafe { reason } => ("failsafe", format!("failsafe: {reason}")),
        _ => return None,
    };
    Some(StepEvent {
        t_us: e.t_us,
        kind: kind.to_string(),
        subject,
        text,
        sighting,
    })
}

#[cfg(test)]
mod tests;
