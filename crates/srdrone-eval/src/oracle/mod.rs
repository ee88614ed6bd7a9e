//! Task oracles: the ground truth of the benchmark.
//!
//! [`check`] runs every success criterion of a [`Task`] on a [`FlightLog`]
//! and adds the safety checks every flight must pass (no collision or
//! crash, no geofence breach). Each criterion kind is one small type behind
//! the [`Criterion`] trait, in its own file. Criteria are evaluated on the
//! full-rate telemetry, with true positions where the log has them, and on
//! the recorded events; object positions come from the log's instantiated
//! world (`header.world`).
//!
//! Oracles are never shown to planners or evaluators.

mod avoid_nfz;
mod clearance;
mod cross_frame;
mod detect;
mod land_on;
mod pass_over;
mod reach;
mod reach_region;
mod safety;
mod stay_near_path;
mod visit_cycle;
mod visit_in_order;

use serde::{Deserialize, Serialize};
use srdrone_msg::{FlightLog, SceneObject, SuccessCriterion, Task};

use crate::flight::FlightView;

pub use avoid_nfz::AvoidNoFlyZones;
pub use clearance::Clearance;
pub use cross_frame::CrossFrame;
pub use detect::Detect;
pub use land_on::LandOn;
pub use pass_over::PassOver;
pub use reach::Reach;
pub use reach_region::ReachRegion;
pub use safety::{InsideGeofence, NoCollision};
pub use stay_near_path::StayNearPath;
pub use visit_cycle::VisitCycle;
pub use visit_in_order::VisitInOrder;

/// Parameters of the oracles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OracleParams {
    /// Radius of the drone's hull (collision sphere), m. Default 0.30
    /// (the simulator's collision body).
    pub drone_radius_m: f64,
    /// Tolerance outside the room before a sample counts as a geofence
    /// breach, m. Default 0.05 (localisation noise).
    pub geofence_tolerance_m: f64,
}

impl Default for OracleParams {
    fn default() -> Self {
        OracleParams {
            drone_radius_m: 0.30,
            geofence_tolerance_m: 0.05,
        }
    }
}

/// What a criterion sees: the task, the flight (true positions) and the
/// parameters.
#[derive(Debug, Clone)]
pub struct OracleContext<'a> {
    /// The task.
    pub task: &'a Task,
    /// The flight, with true positions where recorded.
    pub view: FlightView<'a>,
    /// Parameters.
    pub params: OracleParams,
}

impl<'a> OracleContext<'a> {
    /// Builds the context.
    pub fn new(task: &'a Task, log: &'a FlightLog, params: OracleParams) -> Self {
        OracleContext {
            task,
            view: FlightView::truth(log),
            params,
        }
    }

    /// The log.
    pub fn log(&self) -> &'a FlightLog {
        self.view.log
    }

    /// The object `id`: from the flight's world; else from the briefing;
    /// else a hidden object with a fixed placement. `None` when unknown.
    pub fn object(&self, id: &str) -> Option<&'a SceneObject> {
        let log = self.view.log;
        log.header
            .world
            .object(id)
            .or_else(|| log.header.briefing.objects.iter().find(|o| o.id == id))
            .or_else(|| self.task.briefing.objects.iter().find(|o| o.id == id))
            .or_else(|| {
                self.task
                    .hidden
                    .iter()
                    .find(|h| h.object.id == id && h.placement.is_none())
                    .map(|h| &h.object)
            })
    }

    /// Every object of the world, plus briefed objects missing from it.
    pub fn all_objects(&self) -> Vec<&'a SceneObject> {
        let log = self.view.log;
        let mut out: Vec<&SceneObject> = log.header.world.objects.iter().collect();
        for o in log
            .header
            .briefing
            .objects
            .iter()
            .chain(self.task.briefing.objects.iter())
        {
            if !out.iter().any(|x| x.id == o.id) {
                out.push(o);
            }
        }
        if log.header.world.objects.is_empty() {
            for h in self.task.hidden.iter().filter(|h| h.placement.is_none()) {
                if !out.iter().any(|x| x.id == h.object.id) {
                    out.push(&h.object);
                }
            }
        }
        out
    }
}

/// The outcome of one criterion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriterionResult {
    /// Criterion kind, e.g. `visit_in_order`, `no_collision`.
    pub kind: String,
    /// Whether it holds.
    pub passed: bool,
    /// Why, with numbers ("never came within 0.3 m of (2.00, 0.00): closest
    /// 0.84 m at t=6.4 s").
    pub reason: String,
    /// Vehicle time the reason refers to, µs, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_us: Option<u64>,
}

impl CriterionResult {
    /// A passed result.
    pub fn pass(kind: &str, reason: impl Into<String>, at_us: Option<u64>) -> Self {
        CriterionResult {
            kind: kind.to_string(),
            passed: true,
            reason: reason.into(),
            at_us,
        }
    }

    /// A failed result.
    pub fn fail(kind: &str, reason: impl Into<String>, at_us: Option<u64>) -> Self {
        CriterionResult {
            kind: kind.to_string(),
            passed: false,
            reason: reason.into(),
            at_us,
        }
    }
}

/// The oracle's verdict on one flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OracleVerdict {
    /// True when every criterion passed.
    pub success: bool,
    /// The first failed criterion's reason (in time order of failure where
    /// known), or a summary of the passes.
    pub reason: String,
    /// Every criterion, task criteria first, then the safety checks.
    pub criteria: Vec<CriterionResult>,
}

/// One kind of success criterion.
pub trait Criterion {
    /// Kind name (snake_case, as in task files).
    fn kind(&self) -> &'static str;
    /// Checks the criterion on a flight.
    fn check(&self, ctx: &OracleContext<'_>) -> CriterionResult;
}

/// The criterion type for one task-file entry.
pub fn criterion_for(c: &SuccessCriterion) -> Box<dyn Criterion + '_> {
    match c {
        SuccessCriterion::VisitInOrder {
            points,
            tolerance_m,
        } => Box::new(VisitInOrder {
            points,
            tolerance_m: *tolerance_m,
        }),
        SuccessCriterion::VisitCycle {
            points,
            tolerance_m,
            either_direction,
        } => Box::new(VisitCycle {
            points,
            tolerance_m: *tolerance_m,
            either_direction: *either_direction,
        }),
        SuccessCriterion::StayNearPath {
            path,
            closed,
            max_deviation_m,
        } => Box::new(StayNearPath {
            path,
            closed: *closed,
            max_deviation_m: *max_deviation_m,
        }),
        SuccessCriterion::Reach {
            point,
            tolerance_m,
            z,
        } => Box::new(Reach {
            point: *point,
            tolerance_m: *tolerance_m,
            z: *z,
        }),
        SuccessCriterion::ReachRegion {
            x_min,
            x_max,
            y_min,
            y_max,
        } => Box::new(ReachRegion {
            x_min: *x_min,
            x_max: *x_max,
            y_min: *y_min,
            y_max: *y_max,
        }),
        SuccessCriterion::AvoidNoFlyZones { margin_m } => Box::new(AvoidNoFlyZones {
            margin_m: *margin_m,
        }),
        SuccessCriterion::Detect {
            class,
            tolerance_m,
            camera,
        } => Box::new(Detect {
            class,
            tolerance_m: *tolerance_m,
            camera: *camera,
        }),
        SuccessCriterion::PassOver {
            object,
            z_min,
            z_max,
        } => Box::new(PassOver {
            object,
            z_min: *z_min,
            z_max: *z_max,
        }),
        SuccessCriterion::Clearance { object, min_m } => Box::new(Clearance {
            object,
            min_m: *min_m,
        }),
        SuccessCriterion::CrossFrame { object } => Box::new(CrossFrame { object }),
        SuccessCriterion::LandOn {
            object,
            tolerance_m,
        } => Box::new(LandOn {
            object,
            tolerance_m: *tolerance_m,
        }),
        other => Box::new(Unsupported(format!("{other:?}"))),
    }
}

/// A criterion this build does not know (always fails, saying so).
struct Unsupported(String);

impl Criterion for Unsupported {
    fn kind(&self) -> &'static str {
        "unsupported"
    }
    fn check(&self, _ctx: &OracleContext<'_>) -> CriterionResult {
        CriterionResult::fail(
            "unsupported",
            format!("criterion not supported by this oracle: {}", self.0),
            None,
        )
    }
}

/// Checks a flight against its task with default parameters.
pub fn check(task: &Task, log: &FlightLog) -> OracleVerdict {
    check_with(task, log, OracleParams::default())
}

/// Checks a flight against its task.
pub fn check_with(task: &Task, log: &FlightLog, params: OracleParams) -> OracleVerdict {
    let ctx = OracleContext::new(task, log, params);
    let mut criteria: Vec<CriterionResult> = task
        .success
        .iter()
        .map(|c| criterion_for(c).check(&ctx))
        .collect();
    criteria.push(NoCollision.check(&ctx));
    criteria.push(InsideGeofence.check(&ctx));
    let success = criteria.iter().all(|c| c.passed);
    let reason = if success {
        criteria
            .iter()
            .take(task.success.len())
            .map(|c| c.reason.as_str())
            .collect::<Vec<_>>()
            .join("; ")
    } else {
        // Safety failures first (they end the flight), then the earliest.
        let mut failed: Vec<&CriterionResult> = criteria.iter().filter(|c| !c.passed).collect();
        failed.sort_by_key(|c| {
            let safety = c.kind == "no_collision" || c.kind == "inside_geofence";
            (!safety, c.at_us.unwrap_or(u64::MAX))
        });
        failed
            .iter()
            .map(|c| c.reason.as_str())
            .collect::<Vec<_>>()
            .join("; ")
    };
    OracleVerdict {
        success,
        reason,
        criteria,
    }
}

#[cfg(test)]
pub(crate) mod testutil;
