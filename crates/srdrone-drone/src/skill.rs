//! [`SkillSession`]: one continuous flight in which several trees run one
//! after another on the same vehicle, envelope, recorder and clock.
//!
//! [`fly`](crate::fly) builds one tree and flies it from takeoff to the
//! end. Some planners do not hand over one tree: a MiniSpec interpreter runs
//! one skill (one node) at a time and decides what to run next from the
//! result; a re-planner continues the flight with a new plan from where the
//! drone is. A session keeps the world running between such trees:
//!
//! * [`SkillSession::sim`] sets up the simulator exactly as `fly` does
//!   (world from the task and seed, envelope with the briefed and world
//!   zones, the profile's limits);
//! * [`SkillSession::run_tree`] validates a tree against the profile,
//!   builds it with the drone nodes (sharing the vehicle, envelope and
//!   recorder), copies the session's blackboard values into it, ticks it in
//!   control cycles until it finishes (or the vehicle crashes, or the
//!   session's time limit passes) and copies the blackboard back;
//! * [`SkillSession::snapshot`] is the flight log so far,
//!   [`SkillSession::finish`] lets a landing settle and returns the log.
//!
//! Every node activation is recorded exactly as in `fly` (one
//! [`ActionRecord`](srdrone_msg::ActionRecord) per activation, telemetry
//! every control cycle, vehicle and envelope events), so logs of a session
//! are read by the same oracles and evaluators.
//!
//! ```
//! use srdrone_drone::{ExecOptions, SkillSession};
//! use srdrone_msg::{Category, SuccessCriterion, Task};
//!
//! let task = Task {
//!     id: "demo".into(), title: "hop".into(), category: Category::PathPlanning,
//!     instruction: "take off and land".into(), profile: "indoor-px4".into(),
//!     reading: String::new(), start: Default::default(), room: Default::default(),
//!     briefing: Default::default(), hidden: vec![],
//!     success: vec![SuccessCriterion::ReachRegion { x_min: Some(0.5), x_max: None, y_min: None, y_max: None }],
//! };
//! let one = |body: &str| format!(r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree">{body}</BehaviorTree></root>"#);
//! let mut s = SkillSession::sim(&task, &ExecOptions::default(), "program").unwrap();
//! assert!(s.run_tree(&one(r#"<TakeOff takeoff_target="0;0;1.0"/>"#)).unwrap().success());
//! assert!(s.run_tree(&one(r#"<MoveForward MoveForward_distance="1"/>"#)).unwrap().success());
//! assert!(s.run_tree(&one("<Land/>")).unwrap().success());
//! let log = s.finish();
//! assert_eq!(log.actions.len(), 3);
//! assert!((log.actions[2].pose.position.x - 1.0).abs() < 0.2);
//! ```

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use srdrone_bt::{Factory, ManualClock, NodeStatus, Value};
use srdrone_msg::{FlightHeader, FlightLog, LandedState, Pose, Task, Vehicle};

use crate::control::end_record;
use crate::drone::DroneCtx;
use crate::envelope::Envelope;
use crate::error::ExecError;
use crate::exec::{
    register_nodes, sim_flight, task_profile, validate_plan, ExecOptions, VehicleFlight,
};
use crate::profile::Profile;
use crate::recorder::{sample, Recorder};

/// How one tree of a session ended.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeOutcome {
    /// `SUCCESS`, `FAILURE` or `HALTED` (time limit).
    pub status: NodeStatus,
    /// Why it ended (`tree finished`, `crash: …`, `time limit …`).
    pub reason: String,
    /// The vehicle crashed during the tree.
    pub crashed: bool,
    /// The session's time limit passed during the tree.
    pub timed_out: bool,
    /// Index of the first action record of this tree in the session log.
    pub first_action: usize,
    /// Action records this tree added.
    pub actions: usize,
}

impl TreeOutcome {
    /// True when the tree returned SUCCESS.
    pub fn success(&self) -> bool {
        self.status == NodeStatus::Success
    }
}

/// One continuous flight running trees one after another (see the module
/// documentation).
pub struct SkillSession {
    vehicle: Rc<RefCell<dyn Vehicle>>,
    envelope: Rc<RefCell<Envelope>>,
    recorder: Recorder,
    factory: Factory,
    ctx: Rc<DroneCtx>,
    profile: Profile,
    header: FlightHeader,
    t0: u64,
    limit_us: u64,
    time_limit_s: f64,
    settle_s: f64,
    record_transitions: bool,
    vars: BTreeMap<String, Value>,
    trees: u32,
    end: Option<(NodeStatus, String, bool)>,
}

impl SkillSession {
    /// A session in the simulator for `task` with `opts` (world seed,
    /// profile, envelope mode, time limit for the whole session). `plan`
    /// is written to the log header's `plan_xml` (the program or first
    /// plan the session flies, for the record).
    pub fn sim(task: &Task, opts: &ExecOptions, plan: &str) -> Result<SkillSession, ExecError> {
        let profile = task_profile(task, opts)?;
        let (sim, flight) = sim_flight(task, opts, profile)?;
        let VehicleFlight {
            mut header,
            profile,
            envelope,
            ..
        } = flight;
        let vehicle: Rc<RefCell<dyn Vehicle>> = Rc::new(RefCell::new(sim));
        header.plan_xml = plan.to_string();
        header.profile = profile.name.clone();
        header.vehicle = vehicle.borrow().describe();
        header.envelope = envelope.mode.as_str().to_string();
        let recorder = Recorder::new();
        let envelope = Rc::new(RefCell::new(envelope));
        let mut factory = Factory::new();
        let ctx = register_nodes(
            &mut factory,
            vehicle.clone(),
            &profile,
            envelope.clone(),
            recorder.clone(),
        );
        let t0 = vehicle.borrow().time_us();
        recorder.telemetry(sample(&*vehicle.borrow()));
        Ok(SkillSession {
            limit_us: t0 + (opts.time_limit_s * 1e6) as u64,
            vehicle,
            envelope,
            recorder,
            factory,
            ctx,
            profile,
            header,
            t0,
            time_limit_s: opts.time_limit_s,
            settle_s: opts.settle_s,
            record_transitions: opts.record_transitions,
            vars: BTreeMap::new(),
            trees: 0,
            end: None,
        })
    }

    /// The hardware profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// The drone's estimated pose.
    pub fn pose(&self) -> Pose {
        self.ctx.pose()
    }

    /// True while the drone is armed and off the ground.
    pub fn airborne(&self) -> bool {
        let st = self.vehicle.borrow().status();
        st.armed && st.landed != LandedState::OnGround
    }

    /// Session time, s (from the session start).
    pub fn elapsed_s(&self) -> f64 {
        (self.vehicle.borrow().time_us() - self.t0) as f64 / 1e6
    }

    /// Why the session can run no more trees (crash or time limit), if so.
    pub fn stopped(&self) -> Option<&str> {
        self.end.as_ref().map(|(_, r, _)| r.as_str())
    }

    /// The session's blackboard values (outputs of earlier trees), by key.
    pub fn vars(&self) -> &BTreeMap<String, Value> {
        &self.vars
    }

    /// Sets a blackboard value visible to later trees.
    pub fn set_var(&mut self, key: &str, value: Value) {
        self.vars.insert(key.to_string(), value);
    }

    /// Action records so far.
    pub fn action_count(&self) -> usize {
        self.recorder.action_count()
    }

    /// A copy of the action records so far.
    pub fn actions(&self) -> Vec<srdrone_msg::ActionRecord> {
        self.recorder.actions()
    }

    /// Runs one tree (BT XML) on the session's vehicle until it finishes,
    /// the vehicle crashes or the session's time limit passes. An invalid
    /// tree is an error and nothing flies. After a crash or the time limit
    /// the session refuses further trees ([`ExecError::Options`]).
    pub fn run_tree(&mut self, plan_xml: &str) -> Result<TreeOutcome, ExecError> {
        if let Some((_, why, _)) = &self.end {
            return Err(ExecError::Options(format!(
                "the flight has ended ({why}); no further plan can run"
            )));
        }
        let (doc, _warnings) = validate_plan(plan_xml, &self.profile)?;
        let clock = ManualClock::new();
        let mut tree = self
            .factory
            .build(&doc, None)?
            .with_manual_clock(clock.clone());
        {
            let mut bb = tree.blackboard();
            for (k, v) in &self.vars {
                let _ = bb.set_value(k, v.clone());
            }
        }
        self.trees += 1;
        let prefix = format!("#{}", self.trees);
        let first_action = self.recorder.action_count();
        let t_tree = self.vehicle.borrow().time_us();
        let transitions = crate::control::Transitions::observe(
            &mut tree,
            self.record_transitions,
            t_tree,
            &prefix,
        );
        let rec = self.recorder.clone();
        let rig = crate::control::Rig {
            vehicle: &self.vehicle,
            envelope: &self.envelope,
            recorder: &rec,
        };
        let end = crate::control::tick_until_done(
            &mut tree,
            &clock,
            t_tree,
            self.limit_us,
            self.time_limit_s,
            &rig,
            &self.ctx,
            |r: &Recorder| transitions.drain(r),
        );
        // a vehicle error ends the session like a crash
        let (status, reason, crashed, timed_out) = (
            end.status,
            end.reason,
            end.crashed || end.vehicle_error,
            end.timed_out,
        );
        for (k, v) in tree.blackboard().entries() {
            self.vars.insert(k, v);
        }
        if crashed || timed_out {
            self.end = Some((status, reason.clone(), crashed));
        }
        Ok(TreeOutcome {
            status: if timed_out { NodeStatus::Idle } else { status },
            reason,
            crashed,
            timed_out,
            first_action,
            actions: self.recorder.action_count() - first_action,
        })
    }

    /// The flight log so far (the session goes on); its end record says
    /// how the last tree ended.
    pub fn snapshot(&self, last: Option<&TreeOutcome>) -> FlightLog {
        let all = self.recorder.take();
        let copy = all.clone();
        restore(&self.recorder, all);
        let (status, reason, crashed) = match (&self.end, last) {
            (Some(e), _) => e.clone(),
            (None, Some(o)) => (o.status, o.reason.clone(), o.crashed),
            (None, None) => (NodeStatus::Success, "no plan ran".into(), false),
        };
        crate::control::assemble(
            self.header.clone(),
            copy,
            end_record(self.vehicle.borrow().time_us(), status, reason, crashed),
        )
    }

    /// Ends the flight: lets a landing finish (up to the settle time), adds
    /// a short telemetry tail and returns the log. `last` is how the last
    /// tree (or program) ended, for the end record; `None` when the caller
    /// ended the program itself (`reason`).
    pub fn finish_with(self, status: NodeStatus, reason: &str) -> FlightLog {
        let SkillSession {
            vehicle,
            envelope,
            recorder,
            header,
            settle_s,
            end,
            ..
        } = self;
        let (status, reason, mut crashed) = end.unwrap_or((status, reason.to_string(), false));
        if !crashed {
            let rig = crate::control::Rig {
                vehicle: &vehicle,
                envelope: &envelope,
                recorder: &recorder,
            };
            crashed = crate::control::settle(&rig, settle_s);
        }
        let t_end = vehicle.borrow().time_us();
        crate::control::assemble(
            header,
            recorder.take(),
            end_record(t_end, status, reason, crashed),
        )
    }

    /// [`finish_with`](Self::finish_with) for a program that ran to its
    /// end (`SUCCESS`, "program finished").
    pub fn finish(self) -> FlightLog {
        self.finish_with(NodeStatus::Success, "program finished")
    }
}

/// Puts taken records back (the recorder has no borrowing accessor).
fn restore(rec: &Recorder, all: crate::recorder::Records) {
    for a in all.actions {
        rec.action(a);
    }
    rec.events(all.events);
    for t in all.telemetry {
        rec.telemetry(t);
    }
    rec.transitions(all.transitions);
}
