//! `srdrone sim serve --mavlink URL [--task FILE] [--seed N] [--duration S]`:
//! the simulator as a PX4-like MAVLink vehicle (for QGroundControl, MAVSDK,
//! pymavlink and `srdrone exec --vehicle mavlink:URL`).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context;
use srdrone_mavlink::{MavlinkServer, ServeOptions};
use srdrone_msg::{Scene, Start};
use srdrone_sim::{SimParams, SimVehicle};

/// Arguments of `srdrone sim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    cmd: SimCmd,
}

#[derive(clap::Subcommand, Debug)]
enum SimCmd {
    /// Serve the simulator as a PX4-like MAVLink vehicle.
    Serve(ServeArgs),
}

#[derive(clap::Args, Debug)]
struct ServeArgs {
    /// Link URL, e.g. udpin:0.0.0.0:14540 (MAVSDK's and PX4 SITL's default).
    #[arg(long)]
    mavlink: String,
    /// Task file (TOML): its room, objects and start; default an empty room.
    #[arg(long)]
    task: Option<PathBuf>,
    /// World seed (hidden placements, noise, wind).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Stop after this many wall-clock seconds (default: run until killed).
    #[arg(long)]
    duration: Option<f64>,
    /// Simulated seconds per wall second.
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// MAVLink system id of the vehicle.
    #[arg(long, default_value_t = 1)]
    system_id: u8,
    /// Print one JSON object with the serve report at the end.
    #[arg(long)]
    json: bool,
    /// No log lines on stderr.
    #[arg(long)]
    quiet: bool,
}

/// Runs `srdrone sim`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match args.cmd {
        SimCmd::Serve(a) => serve(a),
    }
}

fn bad(json: bool, msg: String) -> anyhow::Result<ExitCode> {
    if json {
        println!("{}", serde_json::json!({"success": false, "error": msg}));
    } else {
        eprintln!("error: {msg}");
    }
    Ok(ExitCode::from(2))
}

fn serve(a: ServeArgs) -> anyhow::Result<ExitCode> {
    if let Some(d) = a.duration {
        if !(d.is_finite() && d > 0.0) {
            return bad(a.json, format!("--duration must be positive, got {d}"));
        }
    }
    let task = match &a.task {
        Some(path) => match srdrone_eval::load_task(path) {
            Ok(t) => Some(t),
            Err(e) => return bad(a.json, format!("{}: {e}", path.display())),
        },
        None => None,
    };
    // The same vehicle and world, built again on a reset request
    // (`srdrone run --reset sim`).
    let seed = a.seed;
    let build = move || -> Result<SimVehicle, String> {
        match &task {
            Some(t) => {
                SimVehicle::for_task(t, SimParams::default(), seed).map_err(|e| e.to_string())
            }
            None => SimVehicle::new(
                Scene::default(),
                Start::default(),
                SimParams::default(),
                seed,
            )
            .map_err(|e| format!("building the simulator: {e}")),
        }
    };
    let sim = match build() {
        Ok(s) => s,
        Err(e) => {
            let what = a
                .task
                .as_ref()
                .map_or("the simulator".to_string(), |p| p.display().to_string());
            return bad(a.json, format!("{what}: {e}"));
        }
    };
    let opts = ServeOptions {
        system_id: a.system_id,
        speed: a.speed,
        duration: a.duration.map(Duration::from_secs_f64),
        log: !a.quiet,
        ..Default::default()
    };
    let mut server = match MavlinkServer::new(&a.mavlink, sim, opts) {
        Ok(s) => s.with_reset(Box::new(build)),
        Err(e) => return bad(a.json, e.to_string()),
    };
    if !a.quiet {
        eprintln!(
            "srdrone sim serve: PX4-like vehicle (system {}) on {} — Ctrl-C to stop",
            a.system_id, a.mavlink
        );
    }
    let stop = Arc::new(AtomicBool::new(false));
    let report = server.run(&stop).context("serving")?;
    stop.store(true, Ordering::SeqCst);
    let ok = !report.crashed;
    if a.json {
        println!(
            "{}",
            serde_json::json!({
                "success": ok,
                "end": report.end,
                "steps": report.steps,
                "received": report.received,
                "bad_frames": report.bad_frames,
                "foreign": report.foreign,
                "acks": report.acks,
                "setpoints": report.setpoints,
                "crashed": report.crashed,
            })
        );
    } else if !a.quiet {
        eprintln!("srdrone sim serve: {} ({} steps)", report.end, report.steps);
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
