//! The control loop shared by [`fly_vehicle`](crate::exec::fly_vehicle) and
//! [`SkillSession`](crate::skill::SkillSession): tick a tree on the vehicle
//! at the control period until it finishes, the vehicle crashes or fails,
//! or the time limit passes; let a landing settle; assemble the flight log.

use std::cell::RefCell;
use std::rc::Rc;
use std::time::Duration;

use std::collections::HashMap;

use srdrone_bt::{ManualClock, NodeStatus, Tree, VecCollector};
use srdrone_msg::{
    FlightEnd, FlightHeader, FlightLog, FlightMode, LandedState, TransitionRecord, Vehicle,
    VehicleError,
};

use crate::drone::DroneCtx;
use crate::envelope::Envelope;
use crate::exec::CONTROL_PERIOD_US;
use crate::recorder::{sample, Recorder};

/// What one flight is made of: the vehicle, the envelope watching it and
/// the recorder writing it down.
pub(crate) struct Rig<'a> {
    pub vehicle: &'a Rc<RefCell<dyn Vehicle>>,
    pub envelope: &'a Rc<RefCell<Envelope>>,
    pub recorder: &'a Recorder,
}

impl Rig<'_> {
    /// Advances the vehicle one control period and records the sample and
    /// the events of the vehicle and the envelope.
    pub fn spin(&self) -> Result<(), VehicleError> {
        let r = self.vehicle.borrow_mut().spin(CONTROL_PERIOD_US);
        let s = sample(&*self.vehicle.borrow());
        self.recorder.telemetry(s);
        let ev = self.vehicle.borrow_mut().drain_events();
        self.recorder
            .events(self.envelope.borrow_mut().drain_events());
        self.recorder.events(ev);
        r
    }

    fn now(&self) -> u64 {
        self.vehicle.borrow().time_us()
    }
}

/// How a tree's run ended.
pub(crate) struct LoopEnd {
    /// SUCCESS/FAILURE of the tree, IDLE when halted at the time limit.
    pub status: NodeStatus,
    pub reason: String,
    pub crashed: bool,
    pub timed_out: bool,
    /// The vehicle reported an error other than a crash.
    pub vehicle_error: bool,
}

impl LoopEnd {
    fn new(status: NodeStatus, reason: String) -> Self {
        LoopEnd {
            status,
            reason,
            crashed: false,
            timed_out: false,
            vehicle_error: false,
        }
    }
}

/// The node transitions of one tree on their way to the recorder: named by
/// definition path (with `prefix`), timed from `t0`, the vehicle time at
/// which the tree's clock reads zero.
pub(crate) struct Transitions {
    def_paths: HashMap<u32, String>,
    collector: VecCollector,
    t0: u64,
    prefix: String,
}

impl Transitions {
    /// Observes `tree` when `record` (else [`Transitions::drain`] finds
    /// nothing).
    pub fn observe(tree: &mut Tree, record: bool, t0: u64, prefix: &str) -> Self {
        let def_paths = tree
            .nodes()
            .iter()
            .map(|n| (n.uid.0, n.def_path.to_string()))
            .collect();
        let collector = VecCollector::without_idle();
        if record {
            tree.add_observer(Box::new(collector.clone()));
        }
        Transitions {
            def_paths,
            collector,
            t0,
            prefix: prefix.to_string(),
        }
    }

    /// Moves what was observed so far to `recorder`.
    pub fn drain(&self, recorder: &Recorder) {
        let recs = self.collector.take();
        if !recs.is_empty() {
            recorder.transitions(recs.into_iter().map(|r| TransitionRecord {
                t_us: r.time_us + self.t0,
                uid: r.uid,
                path: format!(
                    "{}{}",
                    self.prefix,
                    self.def_paths.get(&r.uid).cloned().unwrap_or(r.path)
                ),
                node_id: r.id,
                from: r.from.as_str().to_string(),
                to: r.to.as_str().to_string(),
            }));
        }
    }
}

/// Ticks `tree` until it ends. `t0` is the vehicle time at which the tree's
/// clock reads zero; `drain` moves the tree's transitions to the recorder.
#[allow(clippy::too_many_arguments)]
pub(crate) fn tick_until_done(
    tree: &mut Tree,
    clock: &ManualClock,
    t0: u64,
    limit_us: u64,
    time_limit_s: f64,
    rig: &Rig<'_>,
    drone: &DroneCtx,
    drain: impl Fn(&Recorder),
) -> LoopEnd {
    let set_clock = || clock.set(Duration::from_micros(rig.now() - t0));
    let stop = |tree: &mut Tree| {
        tree.halt();
        drain(rig.recorder);
    };
    loop {
        let now = rig.now();
        set_clock();
        let r = tree.tick_once();
        drain(rig.recorder);
        rig.recorder
            .events(rig.envelope.borrow_mut().drain_events());
        match r {
            Ok(NodeStatus::Running) => {}
            Ok(s) => return LoopEnd::new(s, "tree finished".into()),
            Err(e) => {
                stop(tree);
                return LoopEnd::new(NodeStatus::Failure, format!("tick error: {e}"));
            }
        }
        if now >= limit_us {
            stop(tree);
            return LoopEnd {
                timed_out: true,
                ..LoopEnd::new(
                    NodeStatus::Idle,
                    format!("time limit of {time_limit_s} s reached"),
                )
            };
        }
        match rig.spin() {
            Ok(()) => {}
            Err(VehicleError::Crashed(why)) => {
                // Let the nodes see the crash and fail with the reason.
                set_clock();
                let _ = tree.tick_once();
                stop(tree);
                return LoopEnd {
                    crashed: true,
                    ..LoopEnd::new(NodeStatus::Failure, format!("crash: {why}"))
                };
            }
            Err(e) => {
                stop(tree);
                return LoopEnd {
                    vehicle_error: true,
                    ..LoopEnd::new(NodeStatus::Failure, format!("vehicle error: {e}"))
                };
            }
        }
        if drone.crashed() {
            let _ = tree.tick_once();
            stop(tree);
            return LoopEnd {
                crashed: true,
                ..LoopEnd::new(NodeStatus::Failure, "crash".into())
            };
        }
    }
}

/// Lets a landing finish (up to `settle_s`) and records a 0.5 s telemetry
/// tail. Returns whether the vehicle crashed meanwhile.
pub(crate) fn settle(rig: &Rig<'_>, settle_s: f64) -> bool {
    let settle_until = rig.now() + (settle_s * 1e6) as u64;
    let mut tail = 25u32; // 0.5 s of tail after any landing
    loop {
        let st = rig.vehicle.borrow().status();
        let landing = st.mode == FlightMode::Land && st.landed != LandedState::OnGround;
        if !landing {
            if tail == 0 {
                return false;
            }
            tail -= 1;
        }
        if rig.now() >= settle_until {
            return false;
        }
        if let Err(VehicleError::Crashed(_)) = rig.spin() {
            return true;
        }
    }
}

/// The flight log from the recorder's records (events in time order).
pub(crate) fn assemble(
    header: FlightHeader,
    rec: crate::recorder::Records,
    end: FlightEnd,
) -> FlightLog {
    let mut log = FlightLog::new(header);
    log.telemetry = rec.telemetry;
    log.actions = rec.actions;
    let mut events = rec.events;
    events.sort_by_key(|e| e.t_us);
    log.events = events;
    log.transitions = rec.transitions;
    log.end = Some(end);
    log
}

/// The end record of a flight.
pub(crate) fn end_record(
    t_us: u64,
    status: NodeStatus,
    reason: String,
    crashed: bool,
) -> FlightEnd {
    FlightEnd {
        t_us,
        tree_status: match status {
            NodeStatus::Success => "SUCCESS".into(),
            NodeStatus::Failure => "FAILURE".into(),
            _ => "HALTED".into(),
        },
        reason,
        crashed,
    }
}
