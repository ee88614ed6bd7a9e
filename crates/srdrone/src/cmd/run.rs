//! `srdrone run`: the self-refinement loop on one task (or an instruction
//! in a scene), with the offline reasoner or any LLM.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use srdrone_drone::EnvelopeMode;
use srdrone_reason::EvaluatorKind;
use srdrone_refine::experience::ExperienceBase;
use srdrone_refine::{run_loop, IterationReport, LoopConfig, LoopContext};

use super::common;

/// Arguments of `srdrone run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Task file (tasks/*.toml).
    #[arg(long, conflicts_with = "instruction")]
    pub task: Option<PathBuf>,
    /// A free instruction (needs --scene); flown without an oracle.
    #[arg(long, requires = "scene")]
    pub instruction: Option<String>,
    /// Scene for --instruction: a task file whose room, briefing and hidden
    /// objects are used (its own instruction and success spec are ignored).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Start from this plan (BehaviorTree.CPP v4 XML) instead of asking the
    /// reasoner to plan: the loop flies it, judges it and refines it.
    #[arg(long)]
    pub plan: Option<PathBuf>,
    /// Vehicle: `sim` (the built-in simulator, default) or `mavlink:URL`
    /// (e.g. `mavlink:udpin:0.0.0.0:14540` for PX4 SITL or `srdrone sim
    /// serve`); every iteration connects and flies over MAVLink, after the
    /// vehicle is brought back to the task's start (`--reset`).
    #[arg(long, default_value = "sim")]
    pub vehicle: String,
    /// With `--vehicle mavlink:URL`, how the vehicle gets back to the start
    /// before every flight after the first: `fly` (retrace the last
    /// flight's path backwards and land facing the start heading), `sim`
    /// (ask `srdrone sim serve` to reset its world), `manual` (wait for
    /// Enter while a person carries it back) or `none`.
    #[arg(long, value_enum, default_value_t = common::ResetMode::Fly)]
    pub reset: common::ResetMode,
    /// Reasoner spec (`offline`, `openai:MODEL`, `replay:FILE`, …); default
    /// `SRDRONE_LLM` or `offline`.
    #[arg(long)]
    pub llm: Option<String>,
    /// Append every LLM exchange to this JSON-lines recording.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Refinements after the first flight.
    #[arg(long, default_value_t = 5)]
    pub iterations: u32,
    /// World seed (placements, noise, wind).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Experience base (SQLite); default in the user's data dir.
    #[arg(long)]
    pub experience: Option<PathBuf>,
    /// Do not use or update an experience base.
    #[arg(long)]
    pub no_experience: bool,
    /// Evaluator: continuous (default), final-state, raw-stream.
    #[arg(long, default_value = "continuous")]
    pub evaluator: String,
    /// Ablation: modify from the verdict's explanation only.
    #[arg(long)]
    pub no_hier: bool,
    /// Safety envelope for soft limits: monitor (default) or enforce.
    #[arg(long, default_value = "monitor")]
    pub envelope: String,
    /// Output directory (flight logs, pictures, report.html).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// One JSON object on stdout instead of the narrative.
    #[arg(long)]
    pub json: bool,
}

/// Parses the envelope flag.
pub fn envelope(s: &str) -> anyhow::Result<EnvelopeMode> {
    match s {
        "monitor" => Ok(EnvelopeMode::Monitor),
        "enforce" => Ok(EnvelopeMode::Enforce),
        other => anyhow::bail!("unknown --envelope `{other}`; valid: monitor, enforce"),
    }
}

/// Runs `srdrone run`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let evaluator: EvaluatorKind = srdrone_eval::evaluator::parse_kind(&args.evaluator)
        .with_context(|| {
            format!(
                "unknown --evaluator `{}`; valid: continuous, final-state, raw-stream",
                args.evaluator
            )
        })?;
    let env = envelope(&args.envelope)?;
    let (task, with_oracle) = match (&args.task, &args.instruction, &args.scene) {
        (Some(t), _, _) => (
            srdrone_eval::load_task(t).with_context(|| format!("loading task {}", t.display()))?,
            true,
        ),
        (None, Some(instr), Some(scene)) => {
            let mut t = srdrone_eval::load_task(scene)
                .with_context(|| format!("loading scene {}", scene.display()))?;
            t.instruction = instr.clone();
            t.id = "custom".into();
            (t, false)
        }
        _ => anyhow::bail!("give --task FILE, or --instruction TEXT with --scene FILE"),
    };
    let initial_plan = match &args.plan {
        Some(p) => Some(
            std::fs::read_to_string(p)
                .with_context(|| format!("reading --plan {}", p.display()))?,
        ),
        None => None,
    };
    let reasoner = common::reasoner(args.llm.as_deref(), args.record.as_deref())?;
    let mission = common::mission_of(&task)?;
    let mut exec = common::executor(&args.vehicle, &task, args.seed, env, args.reset)?;
    let task_for_oracle = task.clone();
    let oracle =
        move |log: &srdrone_msg::FlightLog| srdrone_eval::oracle::check(&task_for_oracle, log);
    let mut db = if args.no_experience {
        None
    } else {
        let path = args
            .experience
            .clone()
            .unwrap_or_else(ExperienceBase::default_path);
        Some(
            ExperienceBase::open(&path)
                .with_context(|| format!("opening experience base {}", path.display()))?,
        )
    };
    let embedder = if db.is_some() {
        common::embedder(args.json)
    } else {
        None
    };
    let cfg = LoopConfig {
        max_refinements: args.iterations,
        evaluator,
        hierarchical: !args.no_hier,
        initial_plan,
        ..LoopConfig::default()
    };
    let json = args.json;
    let mut print_it = |it: &IterationReport| {
        if json {
            return;
        }
        println!("== iteration {}", it.iteration);
        if !it.rejected.is_empty() {
            println!(
                "-- rejected by validation before this plan ({})",
                it.rejected.len()
            );
            for issues in &it.rejected {
                for i in issues {
                    println!("  {}: {}", i.code, i.message);
                }
            }
        }
        if !it.diff.is_empty() {
            println!("-- tree diff");
            for d in &it.diff {
                println!("  {d}");
            }
        }
        println!("-- evidence ({} tokens)", it.evidence_tokens);
        for l in it.evidence.lines() {
            println!("  {l}");
        }
        println!(
            "-- verdict: {} — {}{}",
            if it.verdict.success {
                "SUCCESS"
            } else {
                "FAILURE"
            },
            it.verdict.explanation,
            it.verdict
                .failing_node
                .as_ref()
                .map(|n| format!(" [failing node {n}]"))
                .unwrap_or_default()
        );
        if let Some(o) = &it.oracle {
            println!(
                "-- oracle (ground truth): {} — {}",
                if o.success { "success" } else { "failure" },
                o.reason
            );
        }
        if let Some(m) = &it.modification {
            println!("-- experiences and edits");
            for e in &m.experiences {
                println!("  [{}] {} — {}", e.layer.as_str(), e.operation, e.rationale);
                for op in &e.edits {
                    println!("     {}", serde_json::to_string(op).unwrap_or_default());
                }
            }
        }
    };
    let run_id = format!(
        "{}-s{}-{}",
        task.id,
        args.seed,
        reasoner
            .info()
            .label
            .split_whitespace()
            .next()
            .unwrap_or("r")
    );
    let report = run_loop(
        &run_id,
        args.seed,
        &mission,
        &cfg,
        LoopContext {
            reasoner: reasoner.as_ref(),
            executor: exec.as_mut(),
            oracle: if with_oracle { Some(&oracle) } else { None },
            experience: db.as_mut(),
            embedder: embedder
                .as_ref()
                .map(|e| e as &dyn srdrone_refine::TextEmbedder),
            on_iteration: Some(&mut print_it),
        },
    )
    .context("running the refinement loop")?;
    let html = match &args.out {
        Some(out) => Some(common::write_run(out, &report)?),
        None => None,
    };
    let success = if with_oracle {
        report.success()
    } else {
        report.stop == srdrone_refine::StopReason::JudgedSuccess
    };
    let usage = report.usage();
    if args.json {
        let v = serde_json::json!({
            "success": success,
            "run_id": report.run_id,
            "task": report.task_id,
            "reasoner": report.reasoner,
            "stop": report.stop,
            "stop_detail": report.stop_detail,
            "iterations": report.iterations.len(),
            "from_given_plan": report.from_given_plan,
            "vehicle": args.vehicle,
            "first_oracle_success": report.first_oracle_success(),
            "judged": report.iterations.iter().map(|i| i.verdict.success).collect::<Vec<_>>(),
            "oracle": report.iterations.iter().map(|i| i.oracle.as_ref().map(|o| o.success)).collect::<Vec<_>>(),
            "llm_calls": usage.calls,
            "prompt_tokens": usage.prompt_tokens,
            "completion_tokens": usage.completion_tokens,
            "report": html.as_ref().map(|p| p.display().to_string()),
        });
        println!("{v}");
    } else {
        println!(
            "== result: {} after {} flight(s) (stop: {:?}{}); reasoner {}; {} calls",
            if success { "SUCCESS" } else { "FAILURE" },
            report.iterations.len(),
            report.stop,
            if report.stop_detail.is_empty() {
                String::new()
            } else {
                format!(": {}", report.stop_detail)
            },
            report.reasoner,
            usage.calls
        );
        if let Some(h) = &html {
            println!("report: {}", h.display());
        }
    }
    Ok(ExitCode::from(if success { 0 } else { 1 }))
}
