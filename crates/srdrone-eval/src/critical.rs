//! The critical events of a flight (collision, no-fly-zone entry, frame
//! crossing, detection) and the check that T_sem reports each of them.

use serde::{Deserialize, Serialize};
use srdrone_msg::{ActionStatus, EventKind, FlightLog};

use crate::cmsr::SemanticTrajectory;

/// One critical event and the line of T_sem that should report it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriticalEvent {
    /// `collision`, `nfz_enter`, `frame_crossing` or `detection`.
    pub kind: String,
    /// Time, µs.
    pub t_us: u64,
    /// What T_sem must contain on the line covering `t_us`.
    pub needle: String,
}

/// The critical events of `log`: collision, no-fly-zone entry and frame
/// crossing events, camera-detection events, and the observations of
/// successful detector nodes.
pub fn critical_events(log: &FlightLog) -> Vec<CriticalEvent> {
    let mut out = Vec::new();
    for e in &log.events {
        let (kind, needle) = match &e.kind {
            EventKind::Collision { object, .. } => ("collision", format!("COLLIDED with {object}")),
            EventKind::NoFlyZoneEnter { zone, .. } => {
                ("nfz_enter", format!("ENTERED no-fly zone {zone}"))
            }
            EventKind::FrameCrossing { inside_opening, .. } => (
                "frame_crossing",
                if *inside_opening {
                    "through its opening".to_string()
                } else {
                    "OUTSIDE its opening".to_string()
                },
            ),
            EventKind::Detection { class_name, .. } => ("detection", format!("saw a {class_name}")),
            _ => continue,
        };
        out.push(CriticalEvent {
            kind: kind.into(),
            t_us: e.t_us,
            needle,
        });
    }
    for a in log
        .actions
        .iter()
        .filter(|a| a.status == ActionStatus::Success)
    {
        for _ in &a.observations {
            out.push(CriticalEvent {
                kind: "detection".into(),
                t_us: a.t_end_us,
                needle: "detected ".into(),
            });
        }
    }
    out
}

/// The critical events T_sem does not report on the line whose interval
/// covers them (or, for events after the last step, on any line).
pub fn missing_events(log: &FlightLog, sem: &SemanticTrajectory) -> Vec<CriticalEvent> {
    critical_events(log)
        .into_iter()
        .filter(|ev| {
            let covering: Vec<&crate::cmsr::SemLine> = sem
                .lines
                .iter()
                .filter(|l| l.path.is_some() || l.n > 0)
                .filter(|l| l.t_start_us <= ev.t_us && ev.t_us <= l.t_end_us)
                .collect();
            let found = if covering.is_empty() {
                sem.lines.iter().any(|l| l.text.contains(&ev.needle))
            } else {
                covering.iter().any(|l| l.text.contains(&ev.needle))
            };
            !found
        })
        .collect()
}
