//! The machinery every drone node shares: the [`Tracked`] adaptor that
//! turns a [`DroneAction`] into a BT stateful action with a timeout, crash
//! detection, typed failure reasons and one [`ActionRecord`] per
//! activation; motion goals with completion tolerances; port helpers.

use std::collections::BTreeMap;
use std::rc::Rc;

use srdrone_bt::{LeafCtx, NodeError, NodeStatus, PortDecl, PortValue, StatefulAction};
use srdrone_msg::{
    wrap_pi, ActionRecord, ActionStatus, FailureTag, Observation, Pose, TrajectorySetpoint, Vec3,
    VelocityFrame,
};

use crate::drone::DroneCtx;

/// Name of the timeout port every flight node declares.
pub const TIMEOUT_PORT: &str = "timeout_s";

/// The timeout port declaration with `default_s`.
pub fn timeout_port(default_s: f64) -> PortDecl {
    PortDecl::input::<f64>(TIMEOUT_PORT)
        .description("Give up and FAIL (failure code `timeout`) when the node has not completed after this long")
        .unit("s")
        .range(0.0, 600.0)
        .default_value(format!("{default_s}"))
}

/// Outcome of one step of a drone action.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Still working.
    Running,
    /// Done.
    Success,
    /// Failed with a code (`timeout`, `envelope`, `no_detection`, …) and a reason.
    Fail(&'static str, String),
}

/// Per-activation record-keeping a node may add to.
pub struct Act<'a> {
    /// The shared drone context.
    pub d: &'a DroneCtx,
    /// Port values as resolved (recorded with the action).
    pub ports: &'a mut BTreeMap<String, String>,
    /// Observations (information-capture nodes).
    pub observations: &'a mut Vec<Observation>,
}

impl Act<'_> {
    /// Reads an input port and records its value.
    pub fn input<T: PortValue>(&mut self, ctx: &LeafCtx<'_>, port: &str) -> Result<T, NodeError> {
        let v: T = ctx.get_input(port)?;
        self.ports.insert(port.to_string(), v.to_port_string());
        Ok(v)
    }
    /// Records a derived value (e.g. the world target of a relative move).
    pub fn note(&mut self, key: &str, value: impl Into<String>) {
        self.ports.insert(key.to_string(), value.into());
    }
}

/// A drone action: started once per activation, stepped while RUNNING.
/// Implementations keep all per-activation state in fields that `start`
/// resets (bug B2/B3 of the reference: re-ticking inside Repeat/Retry
/// works, ports are read on every start).
pub trait DroneAction: 'static {
    /// Whether the node has the `timeout_s` port.
    const HAS_TIMEOUT: bool = true;
    /// First tick of an activation.
    fn start(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError>;
    /// Later ticks.
    fn running(&mut self, ctx: &mut LeafCtx<'_>, act: &mut Act<'_>) -> Result<Step, NodeError>;
    /// Called when the activation ends in failure, timeout or halt: leave
    /// the vehicle in a safe state. Default: hold the current position.
    fn stop(&mut self, d: &DroneCtx) {
        hold_here(d);
    }
}

/// Commands a hold at the current position and yaw (no envelope check: it
/// is where the drone already is).
pub fn hold_here(d: &DroneCtx) {
    let st = d.vehicle.borrow().status();
    if st.crashed || st.landed == srdrone_msg::LandedState::OnGround {
        return;
    }
    let p = d.position();
    let y = d.yaw();
    let t = d.time_us();
    d.vehicle.borrow_mut().set_setpoint(TrajectorySetpoint {
        timestamp_us: t,
        position: Some(p),
        velocity: Some(Vec3::ZERO),
        velocity_frame: VelocityFrame::World,
        yaw: Some(y),
        yaw_rate: None,
    });
    d.clear_target();
}

/// Wraps a [`DroneAction`] as a [`StatefulAction`].
pub struct Tracked<A> {
    action: A,
    d: Rc<DroneCtx>,
    t_start: u64,
    start_pose: Pose,
    deadline_us: Option<u64>,
    timeout_s: f64,
    ports: BTreeMap<String, String>,
    observations: Vec<Observation>,
}

impl<A: DroneAction> Tracked<A> {
    /// Wraps `action` sharing `d`.
    pub fn new(action: A, d: Rc<DroneCtx>) -> Self {
        Tracked {
            action,
            d,
            t_start: 0,
            start_pose: Pose::default(),
            deadline_us: None,
            timeout_s: 0.0,
            ports: BTreeMap::new(),
            observations: Vec::new(),
        }
    }

    fn finish(
        &mut self,
        ctx: &LeafCtx<'_>,
        status: ActionStatus,
        failure: Option<FailureTag>,
    ) -> NodeStatus {
        if status != ActionStatus::Success {
            self.action.stop(&self.d);
        }
        let rec = ActionRecord {
            t_start_us: self.t_start,
            t_end_us: self.d.time_us(),
            uid: ctx.uid().0,
            path: ctx.def_path().to_string(),
            node_id: ctx.id().to_string(),
            ports: std::mem::take(&mut self.ports),
            status,
            pose: self.d.pose(),
            start_pose: self.start_pose,
            failure,
            observations: std::mem::take(&mut self.observations),
        };
        self.d.recorder.action(rec);
        match status {
            ActionStatus::Success => NodeStatus::Success,
            _ => NodeStatus::Failure,
        }
    }

    fn settle(
        &mut self,
        ctx: &LeafCtx<'_>,
        r: Result<Step, NodeError>,
    ) -> Result<NodeStatus, NodeError> {
        let step = match r {
            Ok(s) => s,
            // Port problems (an unset blackboard key, a value that does not
            // convert) are plan-level failures: the node fails with the
            // reason instead of aborting the whole flight.
            Err(NodeError::Port(e)) => Step::Fail("bad_input", e.to_string()),
            Err(e) => return Err(e),
        };
        Ok(match step {
            Step::Running => NodeStatus::Running,
            Step::Success => self.finish(ctx, ActionStatus::Success, None),
            Step::Fail(code, reason) => self.finish(
                ctx,
                ActionStatus::Failure,
                Some(FailureTag {
                    code: code.to_string(),
                    reason,
                }),
            ),
        })
    }

    fn act(&mut self) -> (Act<'_>, &mut A) {
        (
            Act {
                d: &self.d,
                ports: &mut self.ports,
                observations: &mut self.observations,
            },
            &mut self.action,
        )
    }
}

impl<A: DroneAction> StatefulAction for Tracked<A> {
    fn on_start(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        self.ports.clear();
        self.observations.clear();
        self.t_start = self.d.time_us();
        self.start_pose = self.d.pose();
        self.deadline_us = None;
        if self.d.crashed() {
            return self.settle(
                ctx,
                Ok(Step::Fail("crashed", "the vehicle has crashed".into())),
            );
        }
        if A::HAS_TIMEOUT {
            match ctx.get_input::<f64>(TIMEOUT_PORT) {
                Ok(t) if t.is_finite() && t >= 0.0 => {
                    self.timeout_s = t;
                    self.deadline_us = Some(self.t_start + (t * 1e6) as u64);
                }
                Ok(t) => {
                    return self.settle(
                        ctx,
                        Ok(Step::Fail(
                            "bad_input",
                            format!("timeout_s must be ≥ 0, got {t}"),
                        )),
                    )
                }
                Err(e) => return self.settle(ctx, Err(e.into())),
            }
        }
        let (mut act, a) = self.act();
        let r = a.start(ctx, &mut act);
        self.settle(ctx, r)
    }

    fn on_running(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        if self.d.crashed() {
            let why = "the vehicle crashed during the action".to_string();
            return self.settle(ctx, Ok(Step::Fail("crashed", why)));
        }
        let (mut act, a) = self.act();
        let r = a.running(ctx, &mut act);
        if matches!(r, Ok(Step::Running)) {
            if let Some(dl) = self.deadline_us {
                if self.d.time_us() >= dl {
                    let why = format!(
                        "{} did not complete within its timeout of {} s",
                        ctx.id(),
                        self.timeout_s
                    );
                    return self.settle(ctx, Ok(Step::Fail("timeout", why)));
                }
            }
        }
        self.settle(ctx, r)
    }

    fn on_halted(&mut self, ctx: &mut LeafCtx<'_>) {
        self.finish(
            ctx,
            ActionStatus::Halted,
            Some(FailureTag {
                code: "halted".into(),
                reason: "halted by its parent while running".into(),
            }),
        );
    }
}

/// A hold target and its completion rule.
#[derive(Debug, Clone, Copy)]
pub struct MotionGoal {
    /// Target position, NWU m.
    pub target: Vec3,
    /// Target yaw, rad.
    pub yaw: f64,
    /// Horizontal tolerance per axis, m.
    pub tol_xy: f64,
    /// Vertical tolerance, m.
    pub tol_z: f64,
    /// Yaw tolerance, rad.
    pub tol_yaw: f64,
    /// Maximum speed at completion, m/s.
    pub settle_speed: f64,
}

impl MotionGoal {
    /// A goal with the default tolerances (0.1 m per horizontal axis,
    /// 0.1 m vertical, 3°, settled below 0.3 m/s).
    pub fn new(target: Vec3, yaw: f64) -> Self {
        MotionGoal {
            target,
            yaw,
            tol_xy: 0.10,
            tol_z: 0.10,
            tol_yaw: 3f64.to_radians(),
            settle_speed: 0.3,
        }
    }

    /// True when the drone is at the goal.
    pub fn reached(&self, d: &DroneCtx) -> bool {
        let p = d.position();
        let v = d.velocity();
        (p.x - self.target.x).abs() < self.tol_xy
            && (p.y - self.target.y).abs() < self.tol_xy
            && (p.z - self.target.z).abs() < self.tol_z
            && wrap_pi(d.yaw() - self.yaw).abs() < self.tol_yaw
            && v.norm() < self.settle_speed
    }

    /// Sends the goal through the envelope at cruise speed.
    pub fn command(&self, d: &DroneCtx, kind: crate::envelope::TargetKind) -> Step {
        match d.command_position(self.target, self.yaw, d.limits.cruise_speed_m_s, kind) {
            Ok(()) => Step::Running,
            Err((code, reason)) => Step::Fail(code, reason),
        }
    }
}

/// Fails unless the vehicle is airborne.
pub fn require_airborne(d: &DroneCtx, what: &str) -> Option<Step> {
    let st = d.vehicle.borrow().status();
    if !st.armed || st.landed == srdrone_msg::LandedState::OnGround {
        Some(Step::Fail(
            "not_flying",
            format!("{what} needs a flying drone; it is on the ground (use TakeOff first)"),
        ))
    } else {
        None
    }
}
