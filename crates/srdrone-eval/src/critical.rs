//! The critical events of a flight (collision, no-fly-zone entry, frame
//! crossing, detection) and the check that T_sem reports each of them.
//!
//! # The check
//!
//! Every critical event belongs to the T_sem line whose interval covers
//! it (the first such line, as CMSR assigns events to the step whose
//! segment `(t_{i-1}, t_i]` holds them). That line must contain the
//! event's needle **once per event**: a line with three collisions with
//! `box-1` must say `COLLIDED with box-1` three times; camera sightings,
//! which T_sem groups ("forward camera saw a frame 3× (frame#1, 0.9-2.9
//! s)"), count with their `N×` multiplier; a detector node's observations
//! count as `detected ` phrases. Events after the last line's interval
//! may be on any line.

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
    /// What T_sem must contain on the line covering `t_us` (once per
    /// event).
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
            EventKind::Detection {
                camera, class_name, ..
            } => (
                "detection",
                format!(
                    "{} camera saw a {class_name}",
                    crate::cmsr::camera_word(*camera)
                ),
            ),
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

/// How many events a line reports for `needle`: its occurrences, a
/// grouped camera sighting counting `N×`.
fn reported(text: &str, needle: &str) -> usize {
    let mut n = 0;
    let mut rest = text;
    while let Some(i) = rest.find(needle) {
        rest = &rest[i + needle.len()..];
        let mult = rest
            .strip_prefix(' ')
            .and_then(|r| r.split_once('×'))
            .and_then(|(d, _)| d.parse::<usize>().ok())
            .unwrap_or(1);
        n += mult;
    }
    n
}

/// The critical events T_sem does not report (see the module docs).
pub fn missing_events(log: &FlightLog, sem: &SemanticTrajectory) -> Vec<CriticalEvent> {
    let events = critical_events(log);
    let steps: Vec<&crate::cmsr::SemLine> = sem
        .lines
        .iter()
        .filter(|l| l.path.is_some() || l.n > 0)
        .collect();
    // The line each event belongs to (None: after every line).
    let owner = |t: u64| {
        steps
            .iter()
            .position(|l| l.t_start_us <= t && t <= l.t_end_us)
    };
    let mut groups: std::collections::BTreeMap<(Option<usize>, String), Vec<CriticalEvent>> =
        Default::default();
    for ev in events {
        groups
            .entry((owner(ev.t_us), ev.needle.clone()))
            .or_default()
            .push(ev);
    }
    let mut missing = Vec::new();
    for ((line, needle), evs) in groups {
        let found = match line {
            Some(i) => reported(&steps[i].text, &needle),
            None => sem.lines.iter().map(|l| reported(&l.text, &needle)).sum(),
        };
        if found < evs.len() {
            let k = evs.len() - found;
            missing.extend(evs.into_iter().rev().take(k));
        }
    }
    missing.sort_by_key(|e| e.t_us);
    missing
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_grouped_sightings() {
        let t = "During …; forward camera saw a frame 3× (frame#1, 0.9-2.9 s); down camera saw a frame (new frame#2 at (1, 2, 0), 3 s); COLLIDED with box-1 at (1, 0, 1)";
        assert_eq!(reported(t, "forward camera saw a frame"), 3);
        assert_eq!(reported(t, "down camera saw a frame"), 1);
        assert_eq!(reported(t, "COLLIDED with box-1"), 1);
        assert_eq!(reported(t, "COLLIDED with box-2"), 0);
    }
}
