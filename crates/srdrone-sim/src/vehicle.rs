//! [`SimVehicle`]: the simulated drone behind the [`Vehicle`] trait.

use std::collections::BTreeMap;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use srdrone_msg::{
    wrap_pi, CameraId, CommandState, CommandTicket, Detections, EventKind, FlightEvent, FlightMode,
    LandedState, Scene, Start, TelemetrySample, TrajectorySetpoint, TruthState, Vec3, Vehicle,
    VehicleAttitude, VehicleCommand, VehicleError, VehicleLocalPosition, VehicleStatus,
    VelocityFrame,
};

use crate::camera::{capture, CameraPose, Motion};
use crate::control::{
    yaw_rate_command, PositionControl, Reference, Smoother, SmootherGoal, SmootherLimits,
};
use crate::error::SimError;
use crate::params::{CameraParams, SimParams};
use crate::rng::{stream, Subsystem};
use crate::world::World;

/// The simulator (an alias of [`SimVehicle`]).
pub type Simulator = SimVehicle;

/// Height above the floor a setpoint must ask for before an armed vehicle
/// on the ground lifts off, m.
const LIFTOFF_INTENT_M: f64 = 0.05;

/// A simulated quadrotor in a [`World`], implementing [`Vehicle`].
///
/// Time advances only in [`Vehicle::spin`], in whole physics steps. The
/// controller, estimator and telemetry run at `control_hz`, cameras at their
/// own rate, physics at `physics_hz`. Commands are answered at once
/// ([`CommandState::Accepted`] or [`CommandState::Rejected`]).
///
/// After a crash the motors stop, the vehicle falls to the floor, every
/// command is rejected, and each later `spin` returns
/// [`VehicleError::Crashed`] (time still advances).
#[derive(Debug, Clone)]
pub struct SimVehicle {
    params: SimParams,
    world: World,
    start: Start,
    seed: u64,
    floor: f64,
    t_us: u64,
    steps: u64,
    phys_dt: f64,
    ctrl_div: u64,
    cam_div: [u64; 2],
    // Truth.
    pos: Vec3,
    vel: Vec3,
    acc: Vec3,
    thrust: Vec3,
    yaw: f64,
    yaw_rate: f64,
    on_floor: bool,
    // Commands to the plant.
    thrust_cmd: Vec3,
    yaw_rate_cmd: f64,
    // Vehicle state.
    armed: bool,
    mode: FlightMode,
    landed: LandedState,
    crashed: Option<String>,
    flew_since_arm: bool,
    ground_since_us: u64,
    // Control.
    setpoint: Option<TrajectorySetpoint>,
    sm_xy: Smoother<2>,
    sm_z: Smoother<1>,
    pc: PositionControl,
    hold_target: Vec3,
    hold_yaw: f64,
    // Estimator.
    est_err: Vec3,
    est_bias: Vec3,
    est: VehicleLocalPosition,
    est_yaw: f64,
    est_time_us: u64,
    // Wind.
    gust: Vec3,
    rng_wind: ChaCha8Rng,
    rng_est: ChaCha8Rng,
    rng_cam: [ChaCha8Rng; 2],
    // Cameras.
    latest: [Option<Detections>; 2],
    frame_index: [u64; 2],
    // Events.
    events: Vec<FlightEvent>,
    in_zone: Vec<bool>,
    last_detection_event: BTreeMap<(CameraId, String), u64>,
    // Commands.
    next_ticket: u64,
    commands: BTreeMap<CommandTicket, CommandState>,
}

fn cam_index(c: CameraId) -> usize {
    match c {
        CameraId::Forward => 0,
        CameraId::Down => 1,
    }
}

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(StandardNormal)
}

impl SimVehicle {
    /// A vehicle landed and disarmed at `start` in the world of `scene`.
    pub fn new(scene: Scene, start: Start, params: SimParams, seed: u64) -> Result<Self, SimError> {
        params.validate()?;
        let world = World::new(&scene)?;
        let p = start.position;
        if !p.is_finite() || !start.yaw_deg.is_finite() {
            return Err(SimError::BadStart {
                position: p,
                reason: "start position and yaw must be finite".into(),
            });
        }
        let r = &world.room;
        if p.x - params.radius_m < r.min.x
            || p.x + params.radius_m > r.max.x
            || p.y - params.radius_m < r.min.y
            || p.y + params.radius_m > r.max.y
            || p.z < r.min.z
            || p.z + params.radius_m > r.max.z
        {
            return Err(SimError::BadStart {
                position: p,
                reason: "the drone's sphere must fit inside the room".into(),
            });
        }
        if let Some((d, id)) = world.nearest_obstacle(p) {
            if d < params.radius_m {
                return Err(SimError::BadStart {
                    position: p,
                    reason: format!("inside obstacle `{id}` (clearance {d:.2} m < radius)"),
                });
            }
        }
        let phys_dt_us = params.physics_dt_us();
        let ctrl_div = (params.physics_hz / params.control_hz) as u64;
        let cam_div = [
            (params.physics_hz / params.forward_camera.rate_hz.max(1)) as u64,
            (params.physics_hz / params.down_camera.rate_hz.max(1)) as u64,
        ];
        let yaw = wrap_pi(start.yaw_deg.to_radians());
        let floor = r.min.z.max(p.z.min(r.min.z));
        let nz = world.zones.len();
        let mut v = SimVehicle {
            floor,
            t_us: 0,
            steps: 0,
            phys_dt: phys_dt_us as f64 * 1e-6,
            ctrl_div,
            cam_div,
            pos: p,
            vel: Vec3::ZERO,
            acc: Vec3::ZERO,
            thrust: Vec3::ZERO,
            yaw,
            yaw_rate: 0.0,
            on_floor: true,
            thrust_cmd: Vec3::ZERO,
            yaw_rate_cmd: 0.0,
            armed: false,
            mode: FlightMode::Manual,
            landed: LandedState::OnGround,
            crashed: None,
            flew_since_arm: false,
            ground_since_us: 0,
            setpoint: None,
            sm_xy: Smoother::at([p.x, p.y], [0.0, 0.0]),
            sm_z: Smoother::at([p.z], [0.0]),
            pc: PositionControl::default(),
            hold_target: p,
            hold_yaw: yaw,
            est_err: Vec3::ZERO,
            est_bias: Vec3::ZERO,
            est: VehicleLocalPosition::default(),
            est_yaw: yaw,
            est_time_us: 0,
            gust: Vec3::ZERO,
            rng_wind: stream(seed, Subsystem::Wind),
            rng_est: stream(seed, Subsystem::Estimator),
            rng_cam: [
                stream(seed, Subsystem::ForwardCamera),
                stream(seed, Subsystem::DownCamera),
            ],
            latest: [None, None],
            frame_index: [0, 0],
            events: Vec::new(),
            in_zone: vec![false; nz],
            last_detection_event: BTreeMap::new(),
            next_ticket: 1,
            commands: BTreeMap::new(),
            params,
            world,
            start,
            seed,
        };
        // Initial gust from the stationary distribution.
        let s = v.params.wind.gust_sigma_m_s;
        v.gust = Vec3::new(
            s.x * gauss(&mut v.rng_wind),
            s.y * gauss(&mut v.rng_wind),
            s.z * gauss(&mut v.rng_wind),
        );
        v.update_estimate(0.0);
        for (i, z) in v.world.zones.iter().enumerate() {
            v.in_zone[i] = z.contains_grown(p, v.params.radius_m);
        }
        Ok(v)
    }

    /// The world of `task` for `seed` ([`crate::instantiate`]) with the
    /// vehicle at the task's start.
    pub fn for_task(
        task: &srdrone_msg::Task,
        params: SimParams,
        seed: u64,
    ) -> Result<Self, SimError> {
        let scene = crate::instantiate(task, seed)?;
        Self::new(scene, task.start, params, seed)
    }

    /// The parameters.
    pub fn params(&self) -> &SimParams {
        &self.params
    }
    /// The world (ground truth).
    pub fn world(&self) -> &World {
        &self.world
    }
    /// The episode seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Why the vehicle crashed, if it did.
    pub fn crash_reason(&self) -> Option<&str> {
        self.crashed.as_deref()
    }
    /// True (not estimated) yaw rate, rad/s.
    pub fn true_yaw_rate(&self) -> f64 {
        self.yaw_rate
    }

    /// The current telemetry as a flight-log sample (estimate plus truth).
    pub fn telemetry_sample(&self) -> TelemetrySample {
        let att = self.attitude();
        let st = self.status();
        TelemetrySample {
            t_us: self.est.timestamp_us,
            position: self.est.position,
            velocity: self.est.velocity,
            yaw_deg: att.yaw.to_degrees(),
            roll_deg: att.roll.to_degrees(),
            pitch_deg: att.pitch.to_degrees(),
            armed: st.armed,
            mode: st.mode,
            landed: st.landed,
            truth: Some(self.pos),
        }
    }

    fn event(&mut self, kind: EventKind) {
        self.events.push(FlightEvent {
            t_us: self.t_us,
            kind,
        });
    }

    fn update_estimate(&mut self, dt: f64) {
        let n = &self.params.localisation;
        if dt > 0.0 {
            let a = (-dt / n.pos_tau_s).exp();
            let q = (1.0 - a * a).sqrt();
            let g = Vec3::new(
                gauss(&mut self.rng_est),
                gauss(&mut self.rng_est),
                gauss(&mut self.rng_est),
            );
            self.est_err = Vec3::new(
                a * self.est_err.x + q * n.pos_sigma_xy_m * g.x,
                a * self.est_err.y + q * n.pos_sigma_xy_m * g.y,
                a * self.est_err.z + q * n.pos_sigma_z_m * g.z,
            );
            let w = n.bias_walk_m_sqrt_s * dt.sqrt();
            self.est_bias = self.est_bias
                + Vec3::new(
                    gauss(&mut self.rng_est),
                    gauss(&mut self.rng_est),
                    gauss(&mut self.rng_est),
                ) * w;
        } else {
            let g = Vec3::new(
                gauss(&mut self.rng_est),
                gauss(&mut self.rng_est),
                gauss(&mut self.rng_est),
            );
            self.est_err = Vec3::new(
                n.pos_sigma_xy_m * g.x,
                n.pos_sigma_xy_m * g.y,
                n.pos_sigma_z_m * g.z,
            );
        }
        let vn = Vec3::new(
            gauss(&mut self.rng_est),
            gauss(&mut self.rng_est),
            gauss(&mut self.rng_est),
        ) * n.vel_sigma_m_s;
        let yn = gauss(&mut self.rng_est) * n.yaw_sigma_deg.to_radians();
        self.est = VehicleLocalPosition {
            timestamp_us: self.t_us,
            position: self.pos + self.est_err + self.est_bias,
            velocity: if self.on_floor {
                vn * 0.0
            } else {
                self.vel + vn
            },
        };
        self.est_yaw = wrap_pi(self.yaw + yn);
        self.est_time_us = self.t_us;
    }

    fn update_wind(&mut self, dt: f64) {
        let w = &self.params.wind;
        let a = (-dt / w.gust_tau_s).exp();
        let q = (1.0 - a * a).sqrt();
        let s = w.gust_sigma_m_s;
        let g = Vec3::new(
            gauss(&mut self.rng_wind),
            gauss(&mut self.rng_wind),
            gauss(&mut self.rng_wind),
        );
        self.gust = Vec3::new(
            a * self.gust.x + q * s.x * g.x,
            a * self.gust.y + q * s.y * g.y,
            a * self.gust.z + q * s.z * g.z,
        );
    }

    /// Current wind (mean plus gust), NWU m/s.
    pub fn wind(&self) -> Vec3 {
        self.params.wind.mean_m_s + self.gust
    }

    fn stopping_point(&self) -> Vec3 {
        let p = self.est.position;
        if self.on_floor {
            return Vec3::new(p.x, p.y, self.floor);
        }
        let v = self.est.velocity;
        let sxy = v.norm_xy();
        let kxy = sxy / (2.0 * self.params.acc_hor_m_s2);
        let az = if v.z > 0.0 {
            self.params.acc_down_m_s2
        } else {
            self.params.acc_up_m_s2
        };
        Vec3::new(
            p.x + v.x * kxy,
            p.y + v.y * kxy,
            p.z + v.z * v.z.abs() / (2.0 * az),
        )
    }

    fn enter_hold(&mut self) {
        self.hold_target = self.stopping_point();
        self.hold_yaw = self.est_yaw;
        self.mode = FlightMode::Hold;
    }

    fn enter_land(&mut self) {
        let s = self.stopping_point();
        self.hold_target = Vec3::new(s.x, s.y, self.floor);
        self.hold_yaw = self.est_yaw;
        self.mode = FlightMode::Land;
    }

    fn takeoff(&mut self, altitude_m: f64) -> CommandState {
        if !(altitude_m.is_finite() && altitude_m > 0.0) {
            return rejected(format!(
                "takeoff altitude must be a positive number of metres, got {altitude_m}"
            ));
        }
        let z = self.start.position.z + altitude_m;
        let ceiling = self.world.room.max.z;
        if z + self.params.radius_m >= ceiling {
            return rejected(format!(
                "takeoff altitude {altitude_m} m would put the drone (radius {} m) into the ceiling at {ceiling} m",
                self.params.radius_m
            ));
        }
        if !self.armed {
            return rejected("not armed".into());
        }
        let s = self.stopping_point();
        self.hold_target = Vec3::new(s.x, s.y, z);
        self.hold_yaw = self.est_yaw;
        self.mode = FlightMode::Takeoff;
        CommandState::Accepted
    }

    fn execute(&mut self, cmd: VehicleCommand) -> CommandState {
        if let Some(why) = &self.crashed {
            return rejected(format!("vehicle crashed ({why})"));
        }
        match cmd {
            VehicleCommand::Arm => {
                if !self.armed {
                    if !self.on_floor {
                        return rejected("not on the ground".into());
                    }
                    self.armed = true;
                    self.flew_since_arm = false;
                    self.ground_since_us = self.t_us;
                    self.pc.reset();
                }
                CommandState::Accepted
            }
            VehicleCommand::Disarm => {
                if self.armed && !self.on_floor {
                    return rejected("in the air: land before disarming".into());
                }
                self.armed = false;
                CommandState::Accepted
            }
            VehicleCommand::Takeoff { altitude_m } => self.takeoff(altitude_m),
            VehicleCommand::Land => {
                self.enter_land();
                CommandState::Accepted
            }
            VehicleCommand::Hold => {
                self.enter_hold();
                CommandState::Accepted
            }
            VehicleCommand::SetMode { mode } => match mode {
                FlightMode::Offboard => {
                    if self.setpoint.is_none() {
                        return rejected(
                            "no offboard setpoint stream: send a setpoint before switching to offboard"
                                .into(),
                        );
                    }
                    if self.mode != FlightMode::Offboard {
                        self.hold_yaw = self.est_yaw;
                        self.hold_target = self.stopping_point();
                    }
                    self.mode = FlightMode::Offboard;
                    CommandState::Accepted
                }
                FlightMode::Hold => {
                    self.enter_hold();
                    CommandState::Accepted
                }
                FlightMode::Land => {
                    self.enter_land();
                    CommandState::Accepted
                }
                FlightMode::Takeoff => self.takeoff(self.params.takeoff_alt_default_m),
                FlightMode::ReturnToLaunch => {
                    if !self.armed || self.on_floor {
                        return rejected("return to launch needs a flying vehicle".into());
                    }
                    self.hold_target = Vec3::new(
                        self.start.position.x,
                        self.start.position.y,
                        self.est.position.z,
                    );
                    self.hold_yaw = self.est_yaw;
                    self.mode = FlightMode::ReturnToLaunch;
                    CommandState::Accepted
                }
                FlightMode::Manual => {
                    if !self.on_floor {
                        return rejected(
                            "manual mode needs a pilot; not available in the air".into(),
                        );
                    }
                    self.mode = FlightMode::Manual;
                    CommandState::Accepted
                }
                FlightMode::Other => rejected("mode not supported by the simulator".into()),
            },
        }
    }

    /// The goals of the smoothers for the current mode, and the yaw targets.
    #[allow(clippy::type_complexity)]
    fn goals(
        &mut self,
    ) -> (
        SmootherGoal<[f64; 2]>,
        SmootherGoal<[f64; 1]>,
        Option<f64>,
        Option<f64>,
        bool,
    ) {
        let p = &self.params;
        let h = self.hold_target;
        let est_z = self.est.position.z;
        let hold_xy = SmootherGoal::Position {
            target: [h.x, h.y],
            speed: p.xy_cruise_m_s,
        };
        match self.mode {
            FlightMode::Takeoff => (
                hold_xy,
                SmootherGoal::Position {
                    target: [h.z],
                    speed: p.takeoff_speed_m_s,
                },
                Some(self.hold_yaw),
                None,
                true,
            ),
            FlightMode::Land => {
                let speed = if est_z - self.floor < p.land_crawl_alt_m {
                    p.land_crawl_m_s
                } else {
                    p.land_speed_m_s
                };
                (
                    hold_xy,
                    SmootherGoal::Velocity([-speed]),
                    Some(self.hold_yaw),
                    None,
                    false,
                )
            }
            FlightMode::ReturnToLaunch => (
                hold_xy,
                SmootherGoal::Position {
                    target: [h.z],
                    speed: p.z_cruise_up_m_s,
                },
                Some(self.hold_yaw),
                None,
                false,
            ),
            FlightMode::Offboard => {
                let sp = self.setpoint.unwrap_or_default();
                let vel = sp.velocity.map(|v| match sp.velocity_frame {
                    VelocityFrame::World => v,
                    VelocityFrame::Body => v.body_to_world(self.est_yaw),
                });
                let (gxy, gz, climb) = match (sp.position, vel) {
                    (Some(t), v) => {
                        let v = v.unwrap_or(Vec3::ZERO);
                        let sxy = if v.norm_xy() > 0.05 {
                            v.norm_xy().min(p.xy_vel_max_m_s)
                        } else {
                            p.xy_cruise_m_s
                        };
                        let sz = if v.z.abs() > 0.05 {
                            v.z.abs()
                        } else if t.z > est_z {
                            p.z_cruise_up_m_s
                        } else {
                            p.z_cruise_dn_m_s
                        };
                        let sz = if t.z > est_z {
                            sz.min(p.z_vel_max_up_m_s)
                        } else {
                            sz.min(p.z_vel_max_dn_m_s)
                        };
                        (
                            SmootherGoal::Position {
                                target: [t.x, t.y],
                                speed: sxy,
                            },
                            SmootherGoal::Position {
                                target: [t.z],
                                speed: sz,
                            },
                            t.z > self.floor + LIFTOFF_INTENT_M,
                        )
                    }
                    (None, Some(v)) => {
                        let mut vx = v.x;
                        let mut vy = v.y;
                        let n = v.norm_xy();
                        if n > p.xy_vel_max_m_s {
                            vx *= p.xy_vel_max_m_s / n;
                            vy *= p.xy_vel_max_m_s / n;
                        }
                        (
                            SmootherGoal::Velocity([vx, vy]),
                            SmootherGoal::Velocity([v
                                .z
                                .clamp(-p.z_vel_max_dn_m_s, p.z_vel_max_up_m_s)]),
                            v.z > LIFTOFF_INTENT_M,
                        )
                    }
                    (None, None) => (
                        hold_xy,
                        SmootherGoal::Position {
                            target: [h.z],
                            speed: p.z_cruise_dn_m_s,
                        },
                        false,
                    ),
                };
                let (ys, yr) = match (sp.yaw, sp.yaw_rate) {
                    (Some(y), _) => (Some(y), None),
                    (None, Some(r)) => (None, Some(r)),
                    (None, None) => (Some(self.hold_yaw), None),
                };
                (gxy, gz, ys, yr, climb)
            }
            FlightMode::Hold | FlightMode::Manual | FlightMode::Other => (
                hold_xy,
                SmootherGoal::Position {
                    target: [h.z],
                    speed: p.z_cruise_dn_m_s,
                },
                Some(self.hold_yaw),
                None,
                false,
            ),
        }
    }

    fn control_step(&mut self, dt: f64) {
        if self.crashed.is_some() || !self.armed {
            self.thrust_cmd = Vec3::ZERO;
            self.yaw_rate_cmd = 0.0;
            let e = self.est;
            self.sm_xy = Smoother::at([e.position.x, e.position.y], [0.0, 0.0]);
            self.sm_z = Smoother::at([self.pos.z], [0.0]);
            self.pc.reset();
            return;
        }
        // Mode transitions driven by progress.
        match self.mode {
            FlightMode::Takeoff
                if !self.on_floor
                    && (self.est.position.z - self.hold_target.z).abs()
                        < self.params.takeoff_done_tol_m =>
            {
                self.mode = FlightMode::Hold;
            }
            FlightMode::ReturnToLaunch
                if self.est.position.dist_xy(self.hold_target) < 0.2
                    && self.est.velocity.norm() < 0.3 =>
            {
                self.enter_land();
            }
            _ => {}
        }
        // In offboard, a later setpoint without position or velocity holds
        // where the vehicle is then, not at an older hold point.
        if self.mode == FlightMode::Offboard {
            if let Some(sp) = self.setpoint {
                if let Some(p) = sp.position {
                    self.hold_target = p;
                } else if sp.velocity.is_some() {
                    self.hold_target = self.stopping_point();
                }
            }
        }
        let (gxy, gz, yaw_sp, rate_sp, climb) = self.goals();
        let p = &self.params;
        if self.on_floor && !climb {
            // Idle on the ground.
            let f_idle = p.thrust_to_weight * p.gravity_m_s2 * p.thr_min;
            self.thrust_cmd = Vec3::new(0.0, 0.0, f_idle);
            self.yaw_rate_cmd = 0.0;
            self.sm_xy = Smoother::at([self.est.position.x, self.est.position.y], [0.0, 0.0]);
            self.sm_z = Smoother::at([self.pos.z], [0.0]);
            self.hold_yaw = if self.mode == FlightMode::Offboard {
                self.hold_yaw
            } else {
                self.est_yaw
            };
            self.pc.reset();
            return;
        }
        let lxy = SmootherLimits {
            acc: p.acc_hor_m_s2,
            acc_neg: p.acc_hor_m_s2,
            jerk: p.jerk_m_s3,
        };
        let lz = SmootherLimits {
            acc: p.acc_up_m_s2,
            acc_neg: p.acc_down_m_s2,
            jerk: p.jerk_m_s3 * 2.0,
        };
        self.sm_xy.update(gxy, lxy, dt);
        self.sm_z.update(gz, lz, dt);
        let e = self.est.position;
        self.sm_xy.constrain([e.x, e.y], p.xy_err_max_m);
        self.sm_z.constrain([e.z], p.xy_err_max_m);
        let r = Reference {
            pos: Vec3::new(self.sm_xy.pos[0], self.sm_xy.pos[1], self.sm_z.pos[0]),
            vel: Vec3::new(self.sm_xy.vel[0], self.sm_xy.vel[1], self.sm_z.vel[0]),
            acc: Vec3::new(self.sm_xy.acc[0], self.sm_xy.acc[1], self.sm_z.acc[0]),
        };
        self.thrust_cmd = self.pc.update(p, e, self.est.velocity, self.acc, &r, dt);
        self.yaw_rate_cmd = yaw_rate_command(p, self.est_yaw, yaw_sp, rate_sp);
        if rate_sp.is_some() {
            self.hold_yaw = self.est_yaw;
        }
    }

    fn crash(&mut self, object: String, point: Vec3, room: bool) {
        let speed = self.vel.norm();
        self.event(EventKind::Collision {
            object: object.clone(),
            point,
            speed_m_s: speed,
        });
        if room {
            self.event(EventKind::GeofenceBreach { position: self.pos });
        }
        self.crashed = Some(format!(
            "collision with {object} at {point} ({speed:.2} m/s)"
        ));
        self.armed = false;
        self.thrust = Vec3::ZERO;
        self.thrust_cmd = Vec3::ZERO;
        self.vel = Vec3::ZERO;
        self.yaw_rate = 0.0;
    }

    fn physics_step(&mut self) {
        let dt = self.phys_dt;
        let g = self.params.gravity_m_s2;
        self.t_us += self.params.physics_dt_us();
        if self.crashed.is_some() {
            if !self.on_floor {
                self.vel.z -= g * dt;
                self.pos = self.pos + self.vel * dt;
                if self.pos.z <= self.floor {
                    self.pos.z = self.floor;
                    self.vel = Vec3::ZERO;
                    self.on_floor = true;
                }
            }
            return;
        }
        if self.armed {
            let k = (dt / self.params.thrust_tau_s).min(1.0);
            self.thrust = self.thrust + (self.thrust_cmd - self.thrust) * k;
            let ky = (dt / self.params.yaw_tau_s).min(1.0);
            self.yaw_rate += (self.yaw_rate_cmd - self.yaw_rate) * ky;
        } else {
            self.thrust = Vec3::ZERO;
            self.yaw_rate = 0.0;
        }
        let drag = (self.vel - self.wind()) * (-self.params.drag_n_s_m / self.params.mass_kg);
        let mut a = self.thrust + Vec3::new(0.0, 0.0, -g) + drag;
        if self.on_floor {
            if a.z <= 0.0 {
                self.vel = Vec3::ZERO;
                self.acc = Vec3::ZERO;
                self.yaw_rate = 0.0;
                self.update_landed();
                return;
            }
            // Lift-off.
            self.on_floor = false;
            self.flew_since_arm = true;
            a.x = 0.0;
            a.y = 0.0;
            self.event(EventKind::Takeoff { position: self.pos });
        }
        self.acc = a;
        self.vel = self.vel + a * dt;
        self.yaw = wrap_pi(self.yaw + self.yaw_rate * dt);
        let p0 = self.pos;
        let mut p1 = p0 + self.vel * dt;
        let mut crashed_here = false;
        if let Some(c) = self.world.sweep(p0, p1, self.params.radius_m) {
            p1 = p0 + (p1 - p0) * c.t;
            self.pos = p1;
            self.crash(c.object, c.point, c.room);
            crashed_here = true;
        }
        if !crashed_here && p1.z <= self.floor {
            let speed = self.vel.norm();
            p1.z = self.floor;
            self.pos = p1;
            if speed <= self.params.floor_crash_speed_m_s {
                self.vel = Vec3::ZERO;
                self.acc = Vec3::ZERO;
                self.on_floor = true;
                self.ground_since_us = self.t_us;
                self.event(EventKind::Touchdown { position: p1 });
            } else {
                self.crash("floor".into(), p1, false);
                self.on_floor = true;
            }
        }
        self.pos = p1;
        self.check_gates(p0, p1);
        self.check_zones(p1);
        self.update_landed();
    }

    fn update_landed(&mut self) {
        self.landed = if self.on_floor {
            LandedState::OnGround
        } else {
            match self.mode {
                FlightMode::Takeoff => LandedState::TakingOff,
                FlightMode::Land => LandedState::Landing,
                _ => LandedState::InAir,
            }
        };
        if self.armed && self.on_floor && self.crashed.is_none() {
            let delay = if self.flew_since_arm {
                self.params.disarm_land_s
            } else {
                self.params.disarm_preflight_s
            };
            if delay > 0.0 && (self.t_us - self.ground_since_us) as f64 >= delay * 1e6 {
                self.armed = false;
            }
        }
    }

    fn check_gates(&mut self, p0: Vec3, p1: Vec3) {
        let mut found = Vec::new();
        for g in &self.world.gates {
            let s0 = g.normal.dot(p0 - g.center);
            let s1 = g.normal.dot(p1 - g.center);
            if (s0 < 0.0) == (s1 < 0.0) || s0 == s1 {
                continue;
            }
            let q = p0 + (p1 - p0) * (s0 / (s0 - s1));
            let lat = g.lateral.dot(q - g.center).abs();
            let up = (q.z - g.center.z).abs();
            if lat <= g.half_outer && up <= g.half_outer {
                found.push(EventKind::FrameCrossing {
                    frame: g.id.clone(),
                    inside_opening: lat < g.half_opening && up < g.half_opening,
                    point: q,
                });
            }
        }
        for k in found {
            self.event(k);
        }
    }

    fn check_zones(&mut self, p: Vec3) {
        let r = self.params.radius_m;
        for i in 0..self.world.zones.len() {
            let inside = self.world.zones[i].contains_grown(p, r);
            if inside != self.in_zone[i] {
                self.in_zone[i] = inside;
                let zone = self.world.zones[i].id.clone();
                self.event(if inside {
                    EventKind::NoFlyZoneEnter { zone, position: p }
                } else {
                    EventKind::NoFlyZoneExit { zone, position: p }
                });
            }
        }
    }

    fn camera_frame(&mut self, cam: CameraId) {
        let i = cam_index(cam);
        let params: &CameraParams = match cam {
            CameraId::Forward => &self.params.forward_camera,
            CameraId::Down => &self.params.down_camera,
        };
        let pose = CameraPose::new(params, self.pos, self.yaw);
        let motion = Motion {
            yaw_rate: self.yaw_rate,
            speed: self.vel.norm(),
        };
        let (dets, truth) = capture(
            &self.world,
            params,
            cam,
            &pose,
            motion,
            self.frame_index[i],
            self.t_us,
            &mut self.rng_cam[i],
        );
        self.frame_index[i] += 1;
        let interval_us = (self.params.detection_event_interval_s * 1e6) as u64;
        for td in truth {
            let key = match td.target {
                Some(ti) => self.world.targets[ti].id.clone(),
                None => format!("false-positive:{}", td.detection.class_name),
            };
            let k = (cam, key);
            let due = match self.last_detection_event.get(&k) {
                Some(&t) => self.t_us >= t + interval_us,
                None => true,
            };
            if due {
                self.last_detection_event.insert(k, self.t_us);
                let truth_object = td.target.map(|ti| self.world.targets[ti].id.clone());
                self.event(EventKind::Detection {
                    camera: cam,
                    class_name: td.detection.class_name.clone(),
                    position: td.detection.position,
                    truth_object,
                });
            }
        }
        self.latest[i] = Some(dets);
    }
}

fn rejected(reason: String) -> CommandState {
    CommandState::Rejected { reason }
}

impl Vehicle for SimVehicle {
    fn time_us(&self) -> u64 {
        self.t_us
    }

    fn local_position(&self) -> VehicleLocalPosition {
        self.est
    }

    fn attitude(&self) -> VehicleAttitude {
        let b = self.thrust.world_to_body(self.yaw);
        let n = b.norm();
        let (roll, pitch) = if n > 1e-6 {
            let b = b * (1.0 / n);
            ((-b.y).asin(), b.x.atan2(b.z))
        } else {
            (0.0, 0.0)
        };
        VehicleAttitude {
            timestamp_us: self.est_time_us,
            roll,
            pitch,
            yaw: self.est_yaw,
            yaw_rate: self.yaw_rate,
        }
    }

    fn status(&self) -> VehicleStatus {
        VehicleStatus {
            timestamp_us: self.t_us,
            armed: self.armed,
            mode: self.mode,
            landed: self.landed,
            link_ok: true,
            crashed: self.crashed.is_some(),
        }
    }

    fn send_command(&mut self, cmd: VehicleCommand) -> CommandTicket {
        let t = CommandTicket(self.next_ticket);
        self.next_ticket += 1;
        let st = self.execute(cmd);
        self.update_landed();
        self.commands.insert(t, st);
        t
    }

    fn poll_command(&mut self, ticket: CommandTicket) -> CommandState {
        self.commands
            .get(&ticket)
            .cloned()
            .unwrap_or(CommandState::Unknown)
    }

    fn set_setpoint(&mut self, sp: TrajectorySetpoint) {
        let ok = sp.position.is_none_or(|p| p.is_finite())
            && sp.velocity.is_none_or(|v| v.is_finite())
            && sp.yaw.is_none_or(f64::is_finite)
            && sp.yaw_rate.is_none_or(f64::is_finite);
        if ok {
            self.setpoint = Some(sp);
        } else {
            self.event(EventKind::StatusText {
                severity: 4,
                text: "setpoint ignored: non-finite value".into(),
            });
        }
    }

    fn latest_detections(&self, camera: CameraId) -> Option<Detections> {
        let enabled = match camera {
            CameraId::Forward => self.params.forward_camera.enabled,
            CameraId::Down => self.params.down_camera.enabled,
        };
        if enabled {
            self.latest[cam_index(camera)].clone()
        } else {
            None
        }
    }

    fn spin(&mut self, dt_us: u64) -> Result<(), VehicleError> {
        let step_us = self.params.physics_dt_us();
        if !dt_us.is_multiple_of(step_us) {
            return Err(VehicleError::Unsupported(format!(
                "spin({dt_us} µs): the period must be a multiple of the {step_us} µs physics step"
            )));
        }
        let ctrl_dt = self.params.control_dt_us() as f64 * 1e-6;
        for _ in 0..dt_us / step_us {
            if self.steps.is_multiple_of(self.ctrl_div) {
                self.update_wind(ctrl_dt);
                self.control_step(ctrl_dt);
            }
            self.physics_step();
            self.steps += 1;
            if self.steps.is_multiple_of(self.ctrl_div) {
                self.update_estimate(ctrl_dt);
            }
            if self.params.forward_camera.enabled && self.steps.is_multiple_of(self.cam_div[0]) {
                self.camera_frame(CameraId::Forward);
            }
            if self.params.down_camera.enabled && self.steps.is_multiple_of(self.cam_div[1]) {
                self.camera_frame(CameraId::Down);
            }
        }
        match &self.crashed {
            Some(why) => Err(VehicleError::Crashed(why.clone())),
            None => Ok(()),
        }
    }

    fn drain_events(&mut self) -> Vec<FlightEvent> {
        std::mem::take(&mut self.events)
    }

    fn truth(&self) -> Option<TruthState> {
        Some(TruthState {
            timestamp_us: self.t_us,
            position: self.pos,
            velocity: self.vel,
            yaw: self.yaw,
        })
    }

    fn describe(&self) -> String {
        format!(
            "sim (seed {}, point-mass L0, {} Hz physics / {} Hz control, localisation {})",
            self.seed,
            self.params.physics_hz,
            self.params.control_hz,
            self.params.localisation.profile
        )
    }
}
