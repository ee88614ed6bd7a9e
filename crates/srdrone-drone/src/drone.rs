//! [`DroneCtx`]: what every drone node shares — the vehicle, the safety
//! envelope, the recorder and the profile's limits.

use std::cell::RefCell;
use std::rc::Rc;

use srdrone_msg::{wrap_pi, CameraId, Detection, TrajectorySetpoint, Vec3, Vehicle, VelocityFrame};

use crate::envelope::{Envelope, TargetKind};
use crate::profile::Limits;
use crate::recorder::Recorder;

/// Shared state of the drone nodes of one tree.
pub struct DroneCtx {
    /// The vehicle (simulator or MAVLink), the only way to the drone.
    pub vehicle: Rc<RefCell<dyn Vehicle>>,
    /// The safety envelope.
    pub envelope: Rc<RefCell<Envelope>>,
    /// The flight recorder.
    pub recorder: Recorder,
    /// The profile's limits.
    pub limits: Limits,
    /// Last commanded hold target (position, yaw rad) of a motion node;
    /// relative moves and turns chain from it when the drone is there.
    last_target: RefCell<Option<(Vec3, f64)>>,
}

/// A refused command: failure code and reason.
pub type Refusal = (&'static str, String);

impl DroneCtx {
    /// Creates the shared context.
    pub fn new(
        vehicle: Rc<RefCell<dyn Vehicle>>,
        envelope: Rc<RefCell<Envelope>>,
        recorder: Recorder,
        limits: Limits,
    ) -> Rc<Self> {
        Rc::new(DroneCtx {
            vehicle,
            envelope,
            recorder,
            limits,
            last_target: RefCell::new(None),
        })
    }

    /// Vehicle time, µs.
    pub fn time_us(&self) -> u64 {
        self.vehicle.borrow().time_us()
    }
    /// Estimated position.
    pub fn position(&self) -> Vec3 {
        self.vehicle.borrow().local_position().position
    }
    /// Estimated velocity (world).
    pub fn velocity(&self) -> Vec3 {
        self.vehicle.borrow().local_position().velocity
    }
    /// Estimated yaw, rad.
    pub fn yaw(&self) -> f64 {
        self.vehicle.borrow().attitude().yaw
    }
    /// Yaw rate, rad/s.
    pub fn yaw_rate(&self) -> f64 {
        self.vehicle.borrow().attitude().yaw_rate
    }
    /// The pose as the paper's state s_i.
    pub fn pose(&self) -> srdrone_msg::Pose {
        srdrone_msg::Pose {
            position: self.position(),
            yaw_deg: self.yaw().to_degrees(),
        }
    }
    /// True once the vehicle crashed.
    pub fn crashed(&self) -> bool {
        self.vehicle.borrow().status().crashed
    }

    /// The reference pose for relative motions: the last commanded target
    /// when the drone holds there (within 0.3 m and 5°), else the estimate.
    /// Chaining from targets keeps repeated relative moves (a square of
    /// `TurnRight 90` + `MoveForward 2`) from accumulating estimate noise.
    pub fn reference_pose(&self) -> (Vec3, f64) {
        let p = self.position();
        let y = self.yaw();
        match *self.last_target.borrow() {
            Some((tp, ty)) if tp.dist(p) < 0.3 && wrap_pi(ty - y).abs() < 5f64.to_radians() => {
                (tp, ty)
            }
            _ => (p, y),
        }
    }

    /// Forgets the last target (after landing, velocity control …).
    pub fn clear_target(&self) {
        *self.last_target.borrow_mut() = None;
    }

    /// Commands a position + yaw hold target through the envelope, at
    /// `speed` (clamped to the hard limit). The vehicle backend smooths the
    /// motion (the simulator's jerk-limited smoother; the MAVLink backend's
    /// profile); the velocity field carries the cruise velocity along the
    /// segment.
    pub fn command_position(
        &self,
        target: Vec3,
        yaw: f64,
        speed: f64,
        kind: TargetKind,
    ) -> Result<(), Refusal> {
        let t = self.time_us();
        let from = self.position();
        let speed = {
            let mut env = self.envelope.borrow_mut();
            env.admit(t, from, target, kind)
                .map_err(|v| ("envelope", v.reason))?;
            env.clamp_speed(t, speed)
        };
        let d = target - from;
        let n = d.norm();
        let vel = if n > 1e-6 {
            d * (speed / n)
        } else {
            Vec3::ZERO
        };
        self.vehicle.borrow_mut().set_setpoint(TrajectorySetpoint {
            timestamp_us: t,
            position: Some(target),
            velocity: Some(vel),
            velocity_frame: VelocityFrame::World,
            yaw: Some(wrap_pi(yaw)),
            yaw_rate: None,
        });
        *self.last_target.borrow_mut() = Some((target, wrap_pi(yaw)));
        Ok(())
    }

    /// Commands a body-frame velocity (FLU m/s) holding the current yaw,
    /// after checking the 2-second straight extrapolation against the
    /// envelope.
    pub fn command_velocity_body(&self, v_body: Vec3) -> Result<(), Refusal> {
        let t = self.time_us();
        let from = self.position();
        let yaw = self.yaw();
        let speed = v_body.norm();
        let v_body = {
            let mut env = self.envelope.borrow_mut();
            let s = env.clamp_speed(t, speed);
            let v = if speed > s {
                v_body * (s / speed)
            } else {
                v_body
            };
            let ahead = from + v.body_to_world(yaw) * 2.0;
            env.admit(t, from, ahead, TargetKind::Flight)
                .map_err(|v| ("envelope", v.reason))?;
            v
        };
        self.vehicle.borrow_mut().set_setpoint(TrajectorySetpoint {
            timestamp_us: t,
            position: None,
            velocity: Some(v_body),
            velocity_frame: VelocityFrame::Body,
            yaw: Some(yaw),
            yaw_rate: None,
        });
        self.clear_target();
        Ok(())
    }

    /// Detections of class `class` in the newest frame of `camera` newer
    /// than `after_us`, filtered: score ≥ `min_score`, finite, and never the
    /// drone's own position (a detection within 0.25 m of the drone is
    /// discarded — reference bug B6). Returns (frame time, detections,
    /// blurred), or `None` when no new frame exists.
    pub fn detections(
        &self,
        camera: CameraId,
        class: &str,
        min_score: f64,
        after_us: u64,
    ) -> Option<(u64, Vec<Detection>, bool)> {
        let v = self.vehicle.borrow();
        let frame = v.latest_detections(camera)?;
        if frame.timestamp_us <= after_us {
            return None;
        }
        let me = v.local_position().position;
        let objs = frame
            .objects
            .into_iter()
            .filter(|d| {
                d.class_name == class
                    && d.score >= min_score
                    && d.position.is_finite()
                    && d.position.dist(me) > 0.25
            })
            .collect();
        Some((frame.timestamp_us, objs, frame.blurred))
    }
}
