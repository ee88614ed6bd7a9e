//! The flight recorder: the paper's action-centric state capture.
//!
//! Drone nodes report each completed activation (success, failure or halt)
//! as an [`ActionRecord`]; the executor adds full-rate telemetry, vehicle
//! and envelope events and node transitions, and assembles the
//! [`FlightLog`](srdrone_msg::FlightLog).

use std::cell::RefCell;
use std::rc::Rc;

use srdrone_msg::{
    ActionRecord, FlightEvent, TelemetrySample, TransitionRecord, Vehicle,
    FLIGHT_LOG_SCHEMA_VERSION,
};

/// A shared handle to the records of one flight (cheap to clone).
#[derive(Debug, Clone, Default)]
pub struct Recorder {
    inner: Rc<RefCell<Records>>,
}

/// What a [`Recorder`] holds.
#[derive(Debug, Clone, Default)]
pub struct Records {
    /// Completed actions, in completion order.
    pub actions: Vec<ActionRecord>,
    /// Events (vehicle and envelope), in arrival order.
    pub events: Vec<FlightEvent>,
    /// Telemetry, one sample per control cycle.
    pub telemetry: Vec<TelemetrySample>,
    /// Node transitions.
    pub transitions: Vec<TransitionRecord>,
}

impl Recorder {
    /// An empty recorder.
    pub fn new() -> Self {
        Self::default()
    }
    /// Appends an action record.
    pub fn action(&self, rec: ActionRecord) {
        self.inner.borrow_mut().actions.push(rec);
    }
    /// Appends events.
    pub fn events(&self, ev: impl IntoIterator<Item = FlightEvent>) {
        self.inner.borrow_mut().events.extend(ev);
    }
    /// Appends a telemetry sample.
    pub fn telemetry(&self, s: TelemetrySample) {
        self.inner.borrow_mut().telemetry.push(s);
    }
    /// Appends transitions.
    pub fn transitions(&self, t: impl IntoIterator<Item = TransitionRecord>) {
        self.inner.borrow_mut().transitions.extend(t);
    }
    /// Number of action records so far.
    pub fn action_count(&self) -> usize {
        self.inner.borrow().actions.len()
    }
    /// A copy of the action records.
    pub fn actions(&self) -> Vec<ActionRecord> {
        self.inner.borrow().actions.clone()
    }
    /// Takes everything recorded.
    pub fn take(&self) -> Records {
        std::mem::take(&mut self.inner.borrow_mut())
    }
}

/// The schema version of the logs this recorder produces.
pub const SCHEMA_VERSION: u32 = FLIGHT_LOG_SCHEMA_VERSION;

/// A telemetry sample from any vehicle (estimate, plus truth where known).
pub fn sample(v: &dyn Vehicle) -> TelemetrySample {
    let lp = v.local_position();
    let att = v.attitude();
    let st = v.status();
    TelemetrySample {
        t_us: v.time_us(),
        position: lp.position,
        velocity: lp.velocity,
        yaw_deg: att.yaw.to_degrees(),
        roll_deg: att.roll.to_degrees(),
        pitch_deg: att.pitch.to_degrees(),
        armed: st.armed,
        mode: st.mode,
        landed: st.landed,
        truth: v.truth().map(|t| t.position),
    }
}
