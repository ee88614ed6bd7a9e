//! `srdrone exec`: validate a plan against the task's hardware profile, fly
//! it in the simulator, print the action-centric trace, the envelope events
//! and the task oracle's verdict; write the flight log into `--out`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use serde_json::json;

use super::common::fly_mavlink;
use srdrone_drone::{fly, EnvelopeMode, ExecError, ExecOptions, Profile};
use srdrone_msg::{ActionStatus, EventKind, FlightLog};

/// Arguments of `srdrone exec`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Task file (TOML, e.g. tasks/t01-forward-then-left.toml).
    #[arg(long)]
    pub task: PathBuf,
    /// The plan: a BehaviorTree.CPP v4 XML file.
    pub plan: PathBuf,
    /// World seed (hidden placements, noise, wind).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Safety envelope mode for soft limits (no-fly zones, altitude limits);
    /// physical limits are always enforced.
    #[arg(long, default_value = "monitor", value_parser = parse_mode)]
    pub envelope: EnvelopeMode,
    /// Hardware profile (name or file); default: the task's.
    #[arg(long)]
    pub profile: Option<String>,
    /// Directory of profile files (default: `profiles/` if present).
    #[arg(long)]
    pub profiles_dir: Option<PathBuf>,
    /// Simulated-time limit, s.
    #[arg(long, default_value_t = 180.0)]
    pub time_limit: f64,
    /// Write `flight.jsonl` and the top/side pictures (`flight-top.svg|png`,
    /// `flight-side.svg|png`) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Vehicle: `sim` (the built-in simulator, default) or `mavlink:URL`
    /// (e.g. `mavlink:udpin:0.0.0.0:14540` for PX4 SITL or `srdrone sim
    /// serve`); over MAVLink the task's world for `--seed` is only recorded
    /// for the oracle.
    #[arg(long, default_value = "sim")]
    pub vehicle: String,
    /// One JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

fn parse_mode(s: &str) -> Result<EnvelopeMode, String> {
    s.parse()
}

/// Runs `srdrone exec`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let bad = |msg: String, json: bool| {
        if json {
            println!(
                "{}",
                json!({"success": false, "error": msg, "kind": "bad_input"})
            );
        } else {
            eprintln!("error: {msg}");
        }
        Ok(ExitCode::from(2))
    };
    let task = match srdrone_eval::load_task(&args.task) {
        Ok(t) => t,
        Err(e) => return bad(e.to_string(), args.json),
    };
    let plan = match std::fs::read_to_string(&args.plan) {
        Ok(p) => p,
        Err(e) => return bad(format!("{}: {e}", args.plan.display()), args.json),
    };
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        return bad(
            format!("--time-limit must be positive, got {}", args.time_limit),
            args.json,
        );
    }
    let dir = args
        .profiles_dir
        .clone()
        .or_else(|| Some(PathBuf::from("profiles")).filter(|p| p.is_dir()));
    let spec = args.profile.clone().unwrap_or_else(|| task.profile.clone());
    let profile = match Profile::resolve(&spec, dir.as_deref()) {
        Ok(p) => p,
        Err(e) => return bad(e.to_string(), args.json),
    };
    let opts = ExecOptions {
        seed: args.seed,
        envelope: args.envelope,
        time_limit_s: args.time_limit,
        profile: Some(profile.clone()),
        ..Default::default()
    };
    let flown = match args.vehicle.as_str() {
        "sim" => fly(&task, &plan, &opts),
        v => match v.strip_prefix("mavlink:") {
            Some(url) => fly_mavlink(&task, &plan, url, &opts, &profile),
            None => {
                return bad(
                    format!("unknown --vehicle `{v}`; valid: sim, mavlink:URL"),
                    args.json,
                )
            }
        },
    };
    let log = match flown {
        Ok(log) => log,
        Err(ExecError::Invalid { diagnostics, .. }) => {
            if args.json {
                println!(
                    "{}",
                    json!({
                        "success": false,
                        "valid": false,
                        "task": task.id,
                        "profile": profile.name,
                        "diagnostics": srdrone_bt::validate::to_json(&diagnostics),
                    })
                );
            } else {
                eprintln!(
                    "plan {} is invalid for profile `{}` (no flight):",
                    args.plan.display(),
                    profile.name
                );
                for d in diagnostics.iter().filter(|d| d.is_error()) {
                    eprintln!("  {}: {d}", args.plan.display());
                }
            }
            return Ok(ExitCode::from(1));
        }
        Err(e @ (ExecError::Parse(_) | ExecError::Build(_))) => {
            if args.json {
                println!(
                    "{}",
                    json!({"success": false, "valid": false, "task": task.id, "error": e.to_string()})
                );
            } else {
                eprintln!("{}: {e}", args.plan.display());
            }
            return Ok(ExitCode::from(1));
        }
        Err(e) => return bad(e.to_string(), args.json),
    };
    let verdict = srdrone_eval::oracle::check(&task, &log);
    let mut files = Vec::new();
    if let Some(out) = &args.out {
        files =
            write_outputs(out, &log).with_context(|| format!("writing into {}", out.display()))?;
    }
    if args.json {
        let envelope: Vec<_> = envelope_events(&log)
            .into_iter()
            .map(|(t, mode, code, reason)| {
                json!({"t_s": t, "mode": mode, "code": code, "reason": reason})
            })
            .collect();
        println!(
            "{}",
            json!({
                "success": verdict.success,
                "valid": true,
                "task": task.id,
                "seed": args.seed,
                "profile": profile.name,
                "envelope_mode": args.envelope.as_str(),
                "verdict": verdict,
                "actions": log.actions,
                "envelope_events": envelope,
                "end": log.end,
                "files": files,
            })
        );
    } else {
        print_trace(&log);
        let env = envelope_events(&log);
        if !env.is_empty() {
            println!("envelope events:");
            for (t, mode, code, reason) in env {
                println!("  [{t:7.2} s] {mode} {code}: {reason}");
            }
        }
        if let Some(end) = &log.end {
            println!(
                "flight ended at {:.2} s: tree {} ({}){}",
                end.t_us as f64 * 1e-6,
                end.tree_status,
                end.reason,
                if end.crashed { ", CRASHED" } else { "" }
            );
        }
        println!(
            "oracle: {} — {}",
            if verdict.success {
                "SUCCESS"
            } else {
                "FAILURE"
            },
            verdict.reason
        );
        for f in &files {
            println!("wrote {f}");
        }
    }
    Ok(if verdict.success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn envelope_events(log: &FlightLog) -> Vec<(f64, String, String, String)> {
    log.events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Envelope { mode, code, reason } => Some((
                e.t_us as f64 * 1e-6,
                mode.clone(),
                code.clone(),
                reason.clone(),
            )),
            EventKind::NoFlyZoneEnter { zone, position } => Some((
                e.t_us as f64 * 1e-6,
                "flight".into(),
                "no_fly_zone_enter".into(),
                format!("entered {zone} at NWU{position}"),
            )),
            EventKind::Collision { object, point, .. } => Some((
                e.t_us as f64 * 1e-6,
                "flight".into(),
                "collision".into(),
                format!("collision with {object} at NWU{point}"),
            )),
            _ => None,
        })
        .collect()
}

fn print_trace(log: &FlightLog) {
    println!(
        "task {} seed {} profile {} ({} actions, {} telemetry samples)",
        log.header.task_id.as_deref().unwrap_or("-"),
        log.header.seed,
        log.header.profile,
        log.actions.len(),
        log.telemetry.len()
    );
    for a in &log.actions {
        let status = match a.status {
            ActionStatus::Success => "SUCCESS",
            ActionStatus::Failure => "FAILURE",
            ActionStatus::Halted => "HALTED",
        };
        let ports: Vec<String> = a.ports.iter().map(|(k, v)| format!("{k}={v}")).collect();
        let p = a.pose.position;
        println!(
            "[{:7.2}–{:7.2} s] {:<20} {:<8} pose ({:.2}, {:.2}, {:.2}, {:.0}°)  {}  @ {}",
            a.t_start_us as f64 * 1e-6,
            a.t_end_us as f64 * 1e-6,
            a.node_id,
            status,
            p.x,
            p.y,
            p.z,
            a.pose.yaw_deg,
            ports.join(" "),
            a.path
        );
        if let Some(f) = &a.failure {
            println!("{:>22} {}: {}", "failure", f.code, f.reason);
        }
        for o in &a.observations {
            println!(
                "{:>22} {} at NWU{} (score {:.2}, {:?} camera)",
                "observed", o.class_name, o.position, o.score, o.camera
            );
        }
    }
}

fn write_outputs(out: &Path, log: &FlightLog) -> anyhow::Result<Vec<String>> {
    std::fs::create_dir_all(out)?;
    let f = out.join("flight.jsonl");
    let file = std::fs::File::create(&f)?;
    log.write_jsonl(std::io::BufWriter::new(file))?;
    let pics = srdrone_viz::write_pictures(log, out, "flight")?;
    Ok([
        &f,
        &pics.top_svg,
        &pics.top_png,
        &pics.side_svg,
        &pics.side_png,
    ]
    .iter()
    .map(|p| p.display().to_string())
    .collect())
}
