//! Align(T_ego, R): the numbered T_sem lines.
//!
//! Line format (one line per step, `n` = step index t):
//!
//! ```text
//! 0. At t0 (0.0 s): the drone is landed at NWU(0.00, 0.00, 0.00), facing +x. Briefed: <objects>.
//! n. During [t{n-1}, t{n}] (a-b s) <node path>: <NodeID> <status>; the drone <displacement>[, <orientation>][ while <relation>; <relation>][; <event>; …][; <detection>; …].
//! n+1. Flight ended at <t>: <reason> (tree <status>).      | Log ends at <t> without an end record (cut short).
//! n+2. Environment memory: <observed objects>.
//! ```
//!
//! Relations with salience ≥ 2 are printed, plus the single most salient
//! one below that; every perceived event (collision, no-fly-zone
//! entry/exit, frame crossing, camera sighting, geofence, envelope) and
//! every detection of the node is printed.

use srdrone_msg::{ActionStatus, FlightLog, Shape};

use super::memory::{EnvironmentMemory, Origin};
use super::motion::facing;
use super::{CmsrParams, SemLine, SemStep};
use crate::geom::{fmt_nwu, fmt_t};
use crate::trace::Trace;

fn secs(t: u64) -> String {
    format!("{:.1}", t as f64 / 1e6)
}

fn briefed(memory: &EnvironmentMemory) -> String {
    let items: Vec<String> = memory
        .objects
        .iter()
        .filter(|o| o.origin == Origin::Briefing)
        .map(|o| match &o.shape {
            Some(Shape::NoFlyZone { polygon, .. }) => {
                let (mut x0, mut x1, mut y0, mut y1) = (
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                );
                for p in polygon {
                    x0 = x0.min(p[0]);
                    x1 = x1.max(p[0]);
                    y0 = y0.min(p[1]);
                    y1 = y1.max(p[1]);
                }
                format!(
                    "no-fly zone {} (x {x0:.2}..{x1:.2}, y {y0:.2}..{y1:.2})",
                    o.id
                )
            }
            Some(s) => format!("{} {} at {}", s.class_name(), o.id, fmt_nwu(o.position)),
            None => o.label(),
        })
        .collect();
    if items.is_empty() {
        String::new()
    } else {
        format!(" Briefed: {}.", items.join("; "))
    }
}

fn status_words(s: &SemStep) -> String {
    match (s.status, &s.failure) {
        (Some(ActionStatus::Success), _) => "succeeded".into(),
        (Some(ActionStatus::Failure), Some(f)) => format!("FAILED ({f})"),
        (Some(ActionStatus::Failure), None) => "FAILED".into(),
        (Some(ActionStatus::Halted), Some(f)) => format!("was halted ({f})"),
        (Some(ActionStatus::Halted), None) => "was halted".into(),
        (None, _) => "was still running when the log ends".into(),
    }
}

/// Builds the numbered lines.
pub(super) fn align(
    trace: &Trace,
    log: &FlightLog,
    steps: &[SemStep],
    memory: &EnvironmentMemory,
    _params: &CmsrParams,
) -> Vec<SemLine> {
    let mut lines = Vec::with_capacity(steps.len() + 3);
    let p0 = trace.initial.position;
    let state0 = if p0.z <= 0.10 { "landed" } else { "hovering" };
    let initial_memory = EnvironmentMemory::from_briefing(&log.header.briefing);
    lines.push(SemLine {
        n: 0,
        path: None,
        t_start_us: trace.t0_us,
        t_end_us: trace.t0_us,
        text: format!(
            "At t0 ({} s): the drone is {state0} at {}, {}.{}",
            secs(trace.t0_us),
            fmt_nwu(p0),
            facing(trace.initial.yaw_deg),
            briefed(&initial_memory)
        ),
    });
    for s in steps {
        let m = &s.motion;
        let mut text = format!(
            "During [t{}, t{}] ({}-{} s) {}: {} {}; the drone {}",
            s.index - 1,
            s.index,
            secs(m.t_start_us),
            secs(m.t_end_us),
            s.path.as_deref().unwrap_or("(no node)"),
            s.node_id,
            status_words(s),
            m.displacement_text
        );
        if !m.orientation_text.is_empty() {
            text.push_str(", ");
            text.push_str(&m.orientation_text);
        }
        let mut rels: Vec<&super::Relation> = s
            .relations
            .iter()
            .filter(|r| r.salience >= 2 && !r.text.is_empty())
            .collect();
        if let Some(best) = s
            .relations
            .iter()
            .filter(|r| r.salience == 1 && !r.text.is_empty())
            .min_by(|a, b| a.min_distance_m.total_cmp(&b.min_distance_m))
        {
            rels.push(best);
        }
        if !rels.is_empty() {
            text.push_str(" while ");
            text.push_str(
                &rels
                    .iter()
                    .map(|r| r.text.as_str())
                    .collect::<Vec<_>>()
                    .join("; "),
            );
        }
        for e in &s.events {
            text.push_str("; ");
            text.push_str(&e.text);
        }
        for d in &s.detections {
            text.push_str("; ");
            text.push_str(&d.text());
        }
        text.push('.');
        lines.push(SemLine {
            n: s.index,
            path: s.path.clone(),
            t_start_us: m.t_start_us,
            t_end_us: m.t_end_us,
            text,
        });
    }
    let n = steps.last().map_or(1, |s| s.index + 1);
    let t_last = log.telemetry.last().map_or(trace.t0_us, |s| s.t_us);
    let end_text = match &log.end {
        Some(e) => format!(
            "Flight ended at {}: {} (tree {}){}.",
            fmt_t(e.t_us),
            e.reason,
            e.tree_status,
            if e.crashed { ", CRASHED" } else { "" }
        ),
        None => format!(
            "Log ends at {} without an end record (cut short).",
            fmt_t(t_last)
        ),
    };
    let last_pose = log.telemetry.last().map(|s| (s.position, s.yaw_deg));
    let end_text = match last_pose {
        Some((p, y)) => format!(
            "{end_text} Final state: {} at {}, {}.",
            if p.z <= 0.10 {
                "on the ground"
            } else {
                "airborne"
            },
            fmt_nwu(p),
            facing(y)
        ),
        None => end_text,
    };
    lines.push(SemLine {
        n,
        path: None,
        t_start_us: t_last,
        t_end_us: t_last,
        text: end_text,
    });
    let observed: Vec<String> = memory
        .objects
        .iter()
        .filter(|o| o.sightings > 0)
        .map(|o| {
            format!(
                "{} at {} ±{:.2} m, {} sighting{} {}-{} s",
                o.id,
                fmt_nwu(o.position),
                o.uncertainty_m,
                o.sightings,
                if o.sightings == 1 { "" } else { "s" },
                secs(o.first_seen_us.unwrap_or(0)),
                secs(o.last_seen_us.unwrap_or(0))
            )
        })
        .collect();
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
