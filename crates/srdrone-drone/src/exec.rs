//! The executor: validate a plan against the profile, build it with the
//! drone nodes, and fly it in control cycles — tick the tree, spin the
//! vehicle one control period (20 ms), record — until the tree finishes,
//! the vehicle crashes or the time limit passes.

use std::cell::RefCell;
use std::path::PathBuf;
use std::rc::Rc;

use srdrone_bt::validate::Diagnostic;
use srdrone_bt::{Factory, ManualClock};
use srdrone_msg::{FlightHeader, FlightLog, Task, Vehicle};
use srdrone_sim::{SimParams, SimVehicle};

use crate::drone::DroneCtx;
use crate::envelope::{Envelope, EnvelopeMode};
use crate::error::ExecError;
use crate::profile::{drone_models, profile_manifest, Profile};
use crate::recorder::{sample, Recorder, SCHEMA_VERSION};

/// Control period of the executor, µs (50 Hz).
pub const CONTROL_PERIOD_US: u64 = 20_000;

/// Options of [`fly`].
#[derive(Debug, Clone)]
pub struct ExecOptions {
    /// World seed (placements, noise, wind).
    pub seed: u64,
    /// Envelope mode for soft limits (default `monitor`, the benchmark's).
    pub envelope: EnvelopeMode,
    /// Simulated-time limit, s (default 180).
    pub time_limit_s: f64,
    /// Hardware profile; `None`: the task's profile, resolved with
    /// [`Profile::resolve`] in `profiles_dir`, else compiled in.
    pub profile: Option<Profile>,
    /// Where profile files live (e.g. the repository's `profiles/`).
    pub profiles_dir: Option<PathBuf>,
    /// Simulator parameters; `None`: the profile's.
    pub sim_params: Option<SimParams>,
    /// Record node transitions (default true).
    pub record_transitions: bool,
    /// After the tree finishes: keep simulating up to this long while the
    /// vehicle is still landing, s (default 10).
    pub settle_s: f64,
}

impl Default for ExecOptions {
    fn default() -> Self {
        ExecOptions {
            seed: 0,
            envelope: EnvelopeMode::Monitor,
            time_limit_s: 180.0,
            profile: None,
            profiles_dir: None,
            sim_params: None,
            record_transitions: true,
            settle_s: 10.0,
        }
    }
}

/// Everything [`fly_vehicle`] needs besides the vehicle and the plan.
#[derive(Debug, Clone)]
pub struct VehicleFlight {
    /// The header to write (plan, seed, world, briefing …); `plan_xml`,
    /// `profile`, `vehicle`, `envelope` and the schema are filled in.
    pub header: FlightHeader,
    /// Hardware profile.
    pub profile: Profile,
    /// The envelope (room, zones, mode).
    pub envelope: Envelope,
    /// Time limit, s.
    pub time_limit_s: f64,
    /// Record transitions.
    pub record_transitions: bool,
    /// Settling time after the tree finished, s.
    pub settle_s: f64,
}

/// Registers every drone node the profile provides on `factory`, with the
/// profile's port ranges, sharing `vehicle`, `envelope` and `recorder`.
/// Returns the shared context.
pub fn register_nodes(
    factory: &mut Factory,
    vehicle: Rc<RefCell<dyn Vehicle>>,
    profile: &Profile,
    envelope: Rc<RefCell<Envelope>>,
    recorder: Recorder,
) -> Rc<DroneCtx> {
    let d = DroneCtx::new(vehicle, envelope, recorder, profile.limits);
    crate::nodes::register_models(factory, drone_models(profile), &d);
    d
}

/// Parses `plan_xml` and validates it against the profile's manifest;
/// returns the document or every diagnostic (errors and warnings).
pub fn validate_plan(
    plan_xml: &str,
    profile: &Profile,
) -> Result<(srdrone_bt::Document, Vec<Diagnostic>), ExecError> {
    let doc = srdrone_bt::parse::parse_str(plan_xml)?;
    let diags = srdrone_bt::validate::validate(&doc, &profile_manifest(profile));
    if !srdrone_bt::validate::is_valid(&diags) {
        return Err(ExecError::Invalid {
            profile: profile.name.clone(),
            diagnostics: diags,
        });
    }
    Ok((doc, diags))
}

/// Flies `plan_xml` for `task` in the simulator with `opts`. The plan is
/// validated against the profile first (an invalid plan never flies).
pub fn fly(task: &Task, plan_xml: &str, opts: &ExecOptions) -> Result<FlightLog, ExecError> {
    let profile = task_profile(task, opts)?;
    // Validate before building the world: no flight for an invalid plan.
    validate_plan(plan_xml, &profile)?;
    let (sim, flight) = sim_flight(task, opts, profile)?;
    let vehicle: Rc<RefCell<dyn Vehicle>> = Rc::new(RefCell::new(sim));
    fly_vehicle(vehicle, plan_xml, flight)
}

/// The profile a simulated flight of `task` uses (`opts.profile`, else the
/// task's, resolved in `opts.profiles_dir`), after checking the options.
pub(crate) fn task_profile(task: &Task, opts: &ExecOptions) -> Result<Profile, ExecError> {
    if !(opts.time_limit_s.is_finite() && opts.time_limit_s > 0.0) {
        return Err(ExecError::Options(format!(
            "time limit must be positive, got {}",
            opts.time_limit_s
        )));
    }
    Ok(match &opts.profile {
        Some(p) => p.clone(),
        None => Profile::resolve(&task.profile, opts.profiles_dir.as_deref())?,
    })
}

/// The simulator for `task`'s world at `opts.seed` and the flight around
/// it ([`VehicleFlight::for_task`]).
pub(crate) fn sim_flight(
    task: &Task,
    opts: &ExecOptions,
    profile: Profile,
) -> Result<(SimVehicle, VehicleFlight), ExecError> {
    let mut world = srdrone_sim::instantiate(task, opts.seed)?;
    world.room = task.room;
    let params = opts
        .sim_params
        .clone()
        .unwrap_or_else(|| profile.sim_params());
    let radius = params.radius_m;
    let sim = SimVehicle::new(world.clone(), task.start, params, opts.seed)?;
    let flight = VehicleFlight::for_task(task, profile, opts, world, radius);
    Ok((sim, flight))
}

impl VehicleFlight {
    /// The flight of `task` in `world` (the task's ground truth for
    /// `opts.seed`, recorded for the oracle) with `opts`: the envelope holds
    /// the room, `radius_m` of the vehicle and the no-fly zones of the
    /// briefing and the world; the header names the task and the seed.
    pub fn for_task(
        task: &Task,
        profile: Profile,
        opts: &ExecOptions,
        world: srdrone_msg::Scene,
        radius_m: f64,
    ) -> VehicleFlight {
        let mut envelope = Envelope::new(opts.envelope, task.room, radius_m, &profile.limits);
        envelope.add_zones_from(&srdrone_msg::Scene {
            room: task.room,
            objects: task.briefing.objects.clone(),
        });
        envelope.add_zones_from(&world);
        let header = FlightHeader {
            schema_version: SCHEMA_VERSION,
            task_id: Some(task.id.clone()),
            instruction: Some(task.instruction.clone()),
            seed: opts.seed,
            plan_xml: String::new(),
            profile: String::new(),
            vehicle: String::new(),
            envelope: String::new(),
            start: task.start,
            briefing: task.briefing.clone(),
            world,
            telemetry_period_us: CONTROL_PERIOD_US,
        };
        VehicleFlight {
            header,
            profile,
            envelope,
            time_limit_s: opts.time_limit_s,
            record_transitions: opts.record_transitions,
            settle_s: opts.settle_s,
        }
    }
}

/// Flies `plan_xml` on any vehicle (simulator or MAVLink). Validates the
/// plan against the profile, builds it, then runs the control loop.
pub fn fly_vehicle(
    vehicle: Rc<RefCell<dyn Vehicle>>,
    plan_xml: &str,
    cfg: VehicleFlight,
) -> Result<FlightLog, ExecError> {
    let (doc, _warnings) = validate_plan(plan_xml, &cfg.profile)?;
    let recorder = Recorder::new();
    let envelope_mode = cfg.envelope.mode;
    let envelope = Rc::new(RefCell::new(cfg.envelope));
    let mut factory = Factory::new();
    let d = register_nodes(
        &mut factory,
        vehicle.clone(),
        &cfg.profile,
        envelope.clone(),
        recorder.clone(),
    );
    let clock = ManualClock::new();
    let mut tree = factory.build(&doc, None)?.with_manual_clock(clock.clone());
    let mut header = cfg.header;
    header.schema_version = SCHEMA_VERSION;
    header.plan_xml = plan_xml.to_string();
    header.profile = cfg.profile.name.clone();
    header.vehicle = vehicle.borrow().describe();
    header.envelope = envelope_mode.as_str().to_string();
    header.telemetry_period_us = CONTROL_PERIOD_US;

    let t0 = vehicle.borrow().time_us();
    let limit_us = t0 + (cfg.time_limit_s * 1e6) as u64;
    recorder.telemetry(sample(&*vehicle.borrow()));
    let transitions =
        crate::control::Transitions::observe(&mut tree, cfg.record_transitions, t0, "");
    let rig = crate::control::Rig {
        vehicle: &vehicle,
        envelope: &envelope,
        recorder: &recorder,
    };
    let end = crate::control::tick_until_done(
        &mut tree,
        &clock,
        t0,
        limit_us,
        cfg.time_limit_s,
        &rig,
        &d,
        |r: &Recorder| transitions.drain(r),
    );
    let mut crashed = end.crashed;
    if !crashed {
        crashed = crate::control::settle(&rig, cfg.settle_s);
    }
    let t_end = vehicle.borrow().time_us();
    let log = crate::control::assemble(
        header,
        recorder.take(),
        crate::control::end_record(t_end, end.status, end.reason, crashed),
    );
    Ok(log)
}
