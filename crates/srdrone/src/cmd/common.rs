//! Pieces shared by the commands that run the refinement loop: the
//! reasoner from a spec string, the simulator as a `FlightExecutor`, the
//! mission of a task, the embedder for retrieval, and the run report.

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use anyhow::Context;
use srdrone_drone::{EnvelopeMode, ExecError, ExecOptions, Profile};
use srdrone_msg::{FlightLog, Task};
use srdrone_reason::{from_spec, resolve_spec, Reasoner, SpecContext};
use srdrone_refine::{FlightExecutor, Mission, RunReport, TextEmbedder};

/// The repository's `profiles/` directory, when run from a checkout.
pub fn profiles_dir() -> Option<PathBuf> {
    let cands = [
        PathBuf::from("profiles"),
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../profiles"),
    ];
    cands.into_iter().find(|p| p.is_dir())
}

/// The repository's `tasks/` directory, when run from a checkout.
pub fn tasks_dir() -> Option<PathBuf> {
    let cands = [
        PathBuf::from("tasks"),
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tasks"),
    ];
    cands.into_iter().find(|p| p.is_dir())
}

/// A default data path such as `tasks` or `data/bench/experience.jsonl`:
/// as given when it exists (relative to the working directory), else the
/// same path in the checkout this binary was built from, else as given (so
/// the error names what was asked for).
pub fn in_checkout(rel: &Path) -> PathBuf {
    if rel.is_absolute() || rel.exists() {
        return rel.to_path_buf();
    }
    let built = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel);
    if built.exists() {
        built
    } else {
        rel.to_path_buf()
    }
}

/// Builds the reasoner named by `--llm` (or `SRDRONE_LLM`, else `offline`).
pub fn reasoner(flag: Option<&str>, record: Option<&Path>) -> anyhow::Result<Box<dyn Reasoner>> {
    let ctx = SpecContext {
        offline: Some(srdrone_offline::OfflineReasoner::factory()),
        record: record.map(Path::to_path_buf),
        ..SpecContext::default()
    };
    let spec = resolve_spec(flag, &ctx);
    from_spec(&spec, &ctx).with_context(|| format!("building the reasoner for --llm {spec}"))
}

/// The profile of a task.
pub fn profile_of(task: &Task) -> anyhow::Result<Profile> {
    Profile::resolve(&task.profile, profiles_dir().as_deref())
        .with_context(|| format!("loading hardware profile `{}`", task.profile))
}

/// The loop's mission for a task: the same mission the benchmark builds
/// (briefing text, scene kind from the briefed objects only, the profile's
/// manifest), so `srdrone run` and `srdrone bench` share experience units.
pub fn mission_of(task: &Task) -> anyhow::Result<Mission> {
    let bt = srdrone_bench::BenchTask::new(task.clone(), profiles_dir().as_deref())
        .with_context(|| format!("building the mission of task {}", task.id))?;
    Ok(bt.mission)
}

/// The simulator as the loop's executor: every iteration flies the same
/// task and seed, so refinements face the same world.
pub struct SimExecutor {
    /// The task.
    pub task: Task,
    /// Executor options (seed, envelope, profile).
    pub opts: ExecOptions,
}

impl SimExecutor {
    /// An executor for `task` with `seed` (monitor envelope, as the benchmark).
    pub fn new(task: Task, seed: u64, envelope: EnvelopeMode) -> anyhow::Result<Self> {
        let profile = profile_of(&task)?;
        Ok(SimExecutor {
            task,
            opts: ExecOptions {
                seed,
                envelope,
                profile: Some(profile),
                profiles_dir: profiles_dir(),
                ..ExecOptions::default()
            },
        })
    }
}

impl FlightExecutor for SimExecutor {
    fn fly(&mut self, plan_xml: &str, _iteration: u32) -> Result<FlightLog, String> {
        srdrone_drone::fly(&self.task, plan_xml, &self.opts).map_err(|e| e.to_string())
    }
}

/// Flies `plan` for `task` on a MAVLink vehicle at `url`, with the same
/// validation, envelope and recorder as the simulator path.
pub fn fly_mavlink(
    task: &srdrone_msg::Task,
    plan: &str,
    url: &str,
    opts: &ExecOptions,
    profile: &Profile,
) -> Result<FlightLog, ExecError> {
    srdrone_drone::validate_plan(plan, profile)?;
    let v = srdrone_mavlink::connect(url, srdrone_mavlink::ConnectOptions::default())
        .map_err(|e| ExecError::Options(format!("connecting to mavlink:{url}: {e}")))?;
    fly_connected(Rc::new(RefCell::new(v)), task, plan, opts, profile)
}

/// Flies `plan` for `task` on an already connected vehicle (the task's
/// world for the seed is only recorded for the oracle).
fn fly_connected(
    vehicle: Rc<RefCell<dyn srdrone_msg::Vehicle>>,
    task: &srdrone_msg::Task,
    plan: &str,
    opts: &ExecOptions,
    profile: &Profile,
) -> Result<FlightLog, ExecError> {
    let mut world = srdrone_sim::instantiate(task, opts.seed)
        .map_err(|e| ExecError::Options(format!("task world for seed {}: {e}", opts.seed)))?;
    world.room = task.room;
    let radius = profile.sim_params().radius_m;
    srdrone_drone::fly_vehicle(
        vehicle,
        plan,
        srdrone_drone::VehicleFlight::for_task(task, profile.clone(), opts, world, radius),
    )
}

/// Waits up to 5 s for the answer to the command `t` (`what` names it in
/// errors), then for `done` to hold.
fn await_command(
    v: &mut dyn srdrone_msg::Vehicle,
    t: srdrone_msg::CommandTicket,
    what: &str,
    done: impl Fn(&dyn srdrone_msg::Vehicle) -> bool,
) -> Result<(), String> {
    use srdrone_msg::CommandState;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(5);
    loop {
        match v.poll_command(t) {
            CommandState::Accepted if done(v) => return Ok(()),
            CommandState::Rejected { reason } => {
                return Err(format!("the vehicle refused {what} ({reason})"))
            }
            CommandState::TimedOut => {
                return Err(format!(
                    "{what} got no acknowledgement (timed out after its retries)"
                ))
            }
            _ if std::time::Instant::now() > deadline => {
                return Err(format!("no answer to {what} within 5 s"))
            }
            _ => v.spin(20_000).map_err(|e| e.to_string())?,
        }
    }
}

/// How the loop brings a MAVLink vehicle back to the task's start before
/// every flight after the first (`srdrone run --reset`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ResetMode {
    /// Fly back along the path the last flight flew, reversed (SmartRTL
    /// style; `srdrone_drone::homing`), then land facing the start heading.
    #[default]
    Fly,
    /// Ask the simulator behind `srdrone sim serve` to rebuild the vehicle
    /// and its world at the start (works after a crash too).
    Sim,
    /// Wait for a person to put the vehicle back and press Enter.
    Manual,
    /// Nothing: the next flight starts where the last one ended.
    None,
}

/// A MAVLink vehicle as the loop's executor: every iteration connects to
/// `url` and flies the plan with the same validation, envelope and
/// recorder as the simulator path (the task's world for the seed is only
/// recorded for the oracle). Before every flight after the first the
/// vehicle is brought back to the task's start as [`ResetMode`] says.
pub struct MavlinkExecutor {
    /// The task.
    pub task: Task,
    /// The MAVLink URL (`udpin:…`, `udpout:…`, `tcpout:…`).
    pub url: String,
    /// Executor options (seed, envelope, profile).
    pub opts: ExecOptions,
    /// The resolved profile.
    pub profile: Profile,
    /// How to get back to the start between flights.
    pub reset: ResetMode,
    /// The positions of the last flight (what `ResetMode::Fly` retraces).
    last_path: Option<Vec<srdrone_msg::Vec3>>,
}

impl MavlinkExecutor {
    /// An executor for `task` on the vehicle at `url`.
    pub fn new(
        task: Task,
        url: &str,
        seed: u64,
        envelope: EnvelopeMode,
        reset: ResetMode,
    ) -> anyhow::Result<Self> {
        let profile = profile_of(&task)?;
        Ok(MavlinkExecutor {
            task,
            url: url.to_string(),
            opts: ExecOptions {
                seed,
                envelope,
                profile: Some(profile.clone()),
                profiles_dir: profiles_dir(),
                ..ExecOptions::default()
            },
            profile,
            reset,
            last_path: None,
        })
    }

    /// Connects and listens for a second, so that attitude and landed state
    /// (EXTENDED_SYS_STATE comes at 2 Hz) are known before they are read.
    fn connect(&self) -> Result<srdrone_mavlink::MavlinkVehicle, String> {
        use srdrone_msg::Vehicle;
        let mut v = srdrone_mavlink::connect(&self.url, srdrone_mavlink::ConnectOptions::default())
            .map_err(|e| format!("connecting to mavlink:{}: {e}", self.url))?;
        for _ in 0..50 {
            v.spin(20_000)
                .map_err(|e| format!("mavlink:{}: {e}", self.url))?;
        }
        Ok(v)
    }

    /// Brings the vehicle back to the start before the next flight.
    fn back_to_start(&mut self, iteration: u32) -> Result<(), String> {
        use srdrone_msg::Vehicle;
        let start = self.task.start;
        match self.reset {
            ResetMode::None => Ok(()),
            ResetMode::Manual => {
                // Nobody touches an armed drone.
                let mut v = self.connect()?;
                disarm_on_the_ground(&mut v).map_err(|e| format!("--reset manual: {e}"))?;
                drop(v);
                eprintln!(
                    "srdrone run: iteration {iteration}: put the vehicle back at the start \
                     (NWU {:.2}, {:.2}, facing {:.0}°), disarmed, then press Enter",
                    start.position.x, start.position.y, start.yaw_deg
                );
                let mut line = String::new();
                match std::io::stdin().read_line(&mut line) {
                    Ok(0) | Err(_) => Err("--reset manual: no answer on stdin (closed); \
                                           use --reset fly or --reset sim when nobody is there"
                        .into()),
                    Ok(_) => Ok(()),
                }
            }
            ResetMode::Sim => {
                let mut v = self.connect()?;
                if !v.status().crashed {
                    disarm_on_the_ground(&mut v).map_err(|e| format!("--reset sim: {e}"))?;
                }
                let t = v.request_sim_reset();
                await_command(&mut v, t, "the reset", |_| true).map_err(|e| {
                    format!(
                        "--reset sim: {e}; only `srdrone sim serve` resets, and only while \
                         disarmed"
                    )
                })
            }
            ResetMode::Fly => {
                let v = self.connect()?;
                let st = v.status();
                if st.crashed {
                    return Err(
                        "--reset fly: the vehicle reports a crash; put it back by hand \
                                (--reset manual) or reset the simulator (--reset sim)"
                            .into(),
                    );
                }
                let here = v.local_position().position;
                let yaw = v.attitude().yaw.to_degrees();
                let flown = self.last_path.clone().unwrap_or_default();
                let Some(plan) = srdrone_drone::homing::return_plan(
                    &flown,
                    here,
                    yaw,
                    &start,
                    self.profile.limits.min_altitude_m,
                ) else {
                    return Ok(());
                };
                // The way back is not judged, only flown: no-fly zones are
                // hard limits on it, whatever --envelope says.
                let homing_opts = ExecOptions {
                    envelope: EnvelopeMode::Enforce,
                    ..self.opts.clone()
                };
                eprintln!(
                    "srdrone run: iteration {iteration}: flying back to the start along the last \
                     flight's path ({} waypoints; --reset manual to do it by hand)",
                    plan.matches("<FlyToCoordinates").count()
                );
                let vehicle: Rc<RefCell<dyn srdrone_msg::Vehicle>> = Rc::new(RefCell::new(v));
                let log = fly_connected(
                    vehicle.clone(),
                    &self.task,
                    &plan,
                    &homing_opts,
                    &self.profile,
                );
                let log = match log {
                    Ok(l) => l,
                    Err(e) => {
                        land_if_flying(&mut *vehicle.borrow_mut());
                        return Err(format!("--reset fly: flying back to the start: {e}"));
                    }
                };
                let end = log.end.as_ref();
                let mut v = vehicle.borrow_mut();
                let (p, yaw) = (v.local_position().position, v.attitude().yaw.to_degrees());
                if end.is_none_or(|e| e.tree_status != "SUCCESS")
                    || !srdrone_drone::homing::at_start(p, yaw, &start)
                {
                    let why = log
                        .actions
                        .iter()
                        .find_map(|a| {
                            a.failure
                                .as_ref()
                                .map(|f| format!("{} failed: {}", a.node_id, f.reason))
                        })
                        .or_else(|| end.map(|e| e.reason.clone()))
                        .unwrap_or_else(|| "flight cut short".into());
                    land_if_flying(&mut *v);
                    return Err(format!(
                        "--reset fly: the way back to the start did not get there \
                         ({why}; now at NWU {:.2}, {:.2} facing {:.0}°)",
                        p.x, p.y, yaw
                    ));
                }
                eprintln!(
                    "srdrone run: iteration {iteration}: back at the start (NWU {:.2}, {:.2}, \
                     facing {:.0}°)",
                    p.x, p.y, yaw
                );
                Ok(())
            }
        }
    }
}

/// Lands a vehicle a failed way back left in the air (rather than leaving
/// it to the link-loss failsafe when the connection closes), waiting up to
/// 30 s for the touchdown.
fn land_if_flying(v: &mut dyn srdrone_msg::Vehicle) {
    use srdrone_msg::{LandedState, VehicleCommand};
    if v.status().landed == LandedState::OnGround {
        return;
    }
    eprintln!("srdrone run: landing where the vehicle is");
    let _ = v.send_command(VehicleCommand::Land);
    for _ in 0..1500 {
        if v.status().landed == LandedState::OnGround || v.spin(20_000).is_err() {
            return;
        }
    }
}

/// Disarms a vehicle that has landed (it may still be armed: autopilots
/// disarm by themselves only after a while); an error if it is flying or
/// refuses.
fn disarm_on_the_ground(v: &mut srdrone_mavlink::MavlinkVehicle) -> Result<(), String> {
    use srdrone_msg::{LandedState, Vehicle, VehicleCommand};
    let st = v.status();
    if !st.armed {
        return Ok(());
    }
    let low = v.local_position().position.z < 0.2;
    if !(st.landed == LandedState::OnGround || (st.landed == LandedState::Unknown && low)) {
        return Err(format!(
            "the vehicle is not on the ground (landed state {:?}); land it first",
            st.landed
        ));
    }
    let t = v.send_command(VehicleCommand::Disarm);
    await_command(v, t, "disarming", |v| !v.status().armed)
}

impl FlightExecutor for MavlinkExecutor {
    fn fly(&mut self, plan_xml: &str, iteration: u32) -> Result<FlightLog, String> {
        if self.last_path.is_some() {
            self.back_to_start(iteration)?;
        }
        let log = fly_mavlink(&self.task, plan_xml, &self.url, &self.opts, &self.profile)
            .map_err(|e| e.to_string())?;
        self.last_path = Some(srdrone_drone::homing::flown_path(&log));
        Ok(log)
    }
}

/// The loop's executor named by `--vehicle`: `sim` or `mavlink:URL`
/// (brought back to the start between flights as `reset` says).
pub fn executor(
    vehicle: &str,
    task: &Task,
    seed: u64,
    envelope: EnvelopeMode,
    reset: ResetMode,
) -> anyhow::Result<Box<dyn FlightExecutor>> {
    match vehicle {
        "sim" => Ok(Box::new(SimExecutor::new(task.clone(), seed, envelope)?)),
        v => match v.strip_prefix("mavlink:") {
            Some(url) if !url.is_empty() => Ok(Box::new(MavlinkExecutor::new(
                task.clone(),
                url,
                seed,
                envelope,
                reset,
            )?)),
            _ => anyhow::bail!("unknown --vehicle `{v}`; valid: sim, mavlink:URL"),
        },
    }
}

/// all-mpnet-base-v2 for experience retrieval, when provisioned.
pub struct MpnetEmbedder(pub srdrone_embed::Embedder);

impl TextEmbedder for MpnetEmbedder {
    fn model_id(&self) -> String {
        "all-mpnet-base-v2".into()
    }
    fn embed(&self, text: &str) -> Result<Vec<f32>, String> {
        self.0.embed_one(text).map_err(|e| e.to_string())
    }
}

/// Loads the retrieval embedder, or explains how to provision it.
pub fn embedder(quiet: bool) -> Option<MpnetEmbedder> {
    use srdrone_embed::ModelKind;
    match srdrone_embed::Embedder::load_default(ModelKind::Mpnet) {
        Ok(e) => Some(MpnetEmbedder(e)),
        Err(e) => {
            if !quiet {
                eprintln!(
                    "warning: all-mpnet-base-v2 is not available ({e}); retrieving experiences with BM25. \
                     Provision it with `srdrone models fetch mpnet` (or scripts/provision-models.sh)."
                );
            }
            None
        }
    }
}

/// Writes the flight logs and pictures of every iteration under `out`, and
/// the run report as JSON and HTML. Returns the HTML report's path.
pub fn write_run(out: &Path, report: &RunReport) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    for it in &report.iterations {
        let dir = out.join(format!("iter-{}", it.iteration));
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join("plan.xml"), &it.plan_xml)?;
        std::fs::write(dir.join("evidence.txt"), &it.evidence)?;
        if let Some(log) = &it.log {
            let f = std::fs::File::create(dir.join("flight.jsonl"))?;
            log.write_jsonl(std::io::BufWriter::new(f))?;
            if let Err(e) = srdrone_viz::write_pictures(log, &dir, "flight") {
                eprintln!("warning: pictures of iteration {}: {e}", it.iteration);
            }
        }
    }
    std::fs::write(
        out.join("report.json"),
        serde_json::to_string_pretty(report)?,
    )?;
    let html = out.join("report.html");
    std::fs::write(&html, render_html(report))?;
    Ok(html)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A self-contained HTML report of one run.
pub fn render_html(r: &RunReport) -> String {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>srdrone run ");
    h.push_str(&esc(&r.run_id));
    h.push_str("</title><style>body{font-family:sans-serif;max-width:1100px;margin:auto}pre{background:#f4f4f4;padding:8px;overflow-x:auto;font-size:12px}.ok{color:#087f23}.bad{color:#b00020}img{max-width:49%}</style></head><body>");
    h.push_str(&format!(
        "<h1>srdrone run <code>{}</code></h1><p><b>Instruction:</b> {}</p><p><b>Reasoner:</b> {} &middot; <b>Task:</b> {} &middot; <b>Stop:</b> {:?} {}</p>",
        esc(&r.run_id),
        esc(&r.instruction),
        esc(&r.reasoner),
        esc(r.task_id.as_deref().unwrap_or("-")),
        r.stop,
        esc(&r.stop_detail)
    ));
    let ok = r.success();
    h.push_str(&format!(
        "<p><b>Oracle on the delivered flight:</b> <span class=\"{}\">{}</span> &middot; iterations: {} &middot; loop overhead {:.1} ms</p>",
        if ok { "ok" } else { "bad" },
        match r.final_oracle() {
            Some(o) => esc(&format!("{} — {}", if o.success { "success" } else { "failure" }, o.reason)),
            None => "not checked".into(),
        },
        r.iterations.len(),
        r.overhead_ms
    ));
    if !r.retrieved.is_empty() {
        h.push_str("<h2>Retrieved experiences</h2><ul>");
        for e in &r.retrieved {
            h.push_str(&format!(
                "<li>[{}] {} — {} <i>({}, similarity {:.3})</i></li>",
                e.layer.as_str(),
                esc(&e.operation),
                esc(&e.rationale),
                esc(&e.task),
                e.similarity.unwrap_or(0.0)
            ));
        }
        h.push_str("</ul>");
    }
    for it in &r.iterations {
        h.push_str(&format!("<h2>Iteration {}</h2>", it.iteration));
        h.push_str(&format!(
            "<img src=\"iter-{0}/flight-top.svg\" alt=\"top view\"><img src=\"iter-{0}/flight-side.svg\" alt=\"side view\">",
            it.iteration
        ));
        if !it.diff.is_empty() {
            h.push_str("<h3>Tree diff from the previous plan</h3><pre>");
            h.push_str(&esc(&it.diff.join("\n")));
            h.push_str("</pre>");
        }
        h.push_str("<h3>Plan</h3><pre>");
        h.push_str(&esc(&it.plan_xml));
        h.push_str("</pre><h3>Evaluator evidence (T<sub>sem</sub>)</h3><pre>");
        h.push_str(&esc(&it.evidence));
        h.push_str("</pre>");
        h.push_str(&format!(
            "<p><b>Verdict:</b> <span class=\"{}\">{}</span> — {} (failing node: {}, layer: {}, confidence {:.2})</p>",
            if it.verdict.success { "ok" } else { "bad" },
            if it.verdict.success { "success" } else { "failure" },
            esc(&it.verdict.explanation),
            esc(it.verdict.failing_node.as_deref().unwrap_or("none")),
            it.verdict.layer.map(|l| l.as_str()).unwrap_or("-"),
            it.verdict.confidence
        ));
        if let Some(o) = &it.oracle {
            h.push_str(&format!(
                "<p><b>Oracle (ground truth, not shown to the reasoner):</b> {} — {}</p>",
                if o.success { "success" } else { "failure" },
                esc(&o.reason)
            ));
        }
        if let Some(f) = &it.flaws {
            h.push_str("<h3>Hierarchical analysis</h3><ul>");
            for x in &f.items {
                h.push_str(&format!(
                    "<li>[{}] {} <code>{}</code></li>",
                    x.layer.as_str(),
                    esc(&x.description),
                    esc(x.node_path.as_deref().unwrap_or(""))
                ));
            }
            h.push_str("</ul>");
        }
        if let Some(m) = &it.modification {
            h.push_str("<h3>Experiences added ⟨layer, OPERATION, RATIONALE⟩ and edits</h3><ul>");
            for e in &m.experiences {
                h.push_str(&format!(
                    "<li>[{}] <b>{}</b> — {}<pre>{}</pre></li>",
                    e.layer.as_str(),
                    esc(&e.operation),
                    esc(&e.rationale),
                    esc(&serde_json::to_string_pretty(&e.edits).unwrap_or_default())
                ));
            }
            h.push_str("</ul>");
        }
    }
    h.push_str("</body></html>\n");
    h
}
