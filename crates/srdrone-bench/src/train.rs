//! The training pool: building the frozen experience base by
//! self-refinement on training tasks (never test tasks) and keeping each
//! task's gold plan (the first plan that passed the task oracle).

use std::io::BufWriter;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use srdrone_reason::Reasoner;
use srdrone_refine::{run_loop, ExperienceBase, LoopConfig, LoopContext};

use crate::episode::{BenchTask, SimExecutor};
use crate::error::BenchError;

/// File name of the training pool (gold flat plans), beside the
/// experience export.
pub const POOL_FILE: &str = "train_pool.jsonl";

/// What building the base did.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrainOutcome {
    /// Training tasks run.
    pub tasks: usize,
    /// Tasks with a gold plan written (a flight passed the oracle).
    pub gold: usize,
    /// Gold plan files.
    pub gold_files: Vec<PathBuf>,
    /// Experiences in the exported base.
    pub experiences: usize,
    /// The export (JSON lines).
    pub export: PathBuf,
}

/// Runs the full SRDrone loop (learning on) once per training task with
/// `seed`, into one experience base; writes each task's gold plan to
/// `plans_dir/<id>.xml`, the base to `export` (JSON lines) and the pool of
/// gold flat plans ([`build_pool`]) to [`POOL_FILE`] beside it. Test tasks
/// must not be passed here: the caller keeps the split.
pub fn build_experience(
    train: &[BenchTask],
    reasoner: &dyn Reasoner,
    seed: u64,
    plans_dir: &Path,
    export: &Path,
) -> Result<TrainOutcome, BenchError> {
    std::fs::create_dir_all(plans_dir).map_err(|e| BenchError::io(plans_dir, e))?;
    if let Some(p) = export.parent() {
        std::fs::create_dir_all(p).map_err(|e| BenchError::io(p, e))?;
    }
    let mut db = ExperienceBase::open_in_memory()?;
    let cfg = LoopConfig {
        learn: true,
        retrieve: true,
        ..LoopConfig::default()
    };
    let mut gold_files = Vec::new();
    for t in train {
        let oracle = |log: &srdrone_msg::FlightLog| srdrone_eval::oracle::check(&t.task, log);
        let mut exec = SimExecutor::new(t, seed);
        let report = run_loop(
            &format!("train/{}/{seed}", t.task.id),
            seed,
            &t.mission,
            &cfg,
            LoopContext {
                reasoner,
                executor: &mut exec,
                oracle: Some(&oracle),
                experience: Some(&mut db),
                embedder: None,
                on_iteration: None,
            },
        )?;
        if let Some(it) = report
            .iterations
            .iter()
            .find(|i| i.oracle.as_ref().is_some_and(|o| o.success))
        {
            let file = plans_dir.join(format!("{}.xml", t.task.id.to_ascii_lowercase()));
            std::fs::write(&file, &it.plan_xml).map_err(|e| BenchError::io(&file, e))?;
            gold_files.push(file);
        }
    }
    let f = std::fs::File::create(export).map_err(|e| BenchError::io(export, e))?;
    let experiences = db.export_jsonl(BufWriter::new(f))?;
    build_pool(train, seed, plans_dir, &export.with_file_name(POOL_FILE))?;
    Ok(TrainOutcome {
        tasks: train.len(),
        gold: gold_files.len(),
        gold_files,
        experiences,
        export: export.to_path_buf(),
    })
}

/// Writes the training pool with gold **flat** plans (LLM-Planner's kNN
/// examples) to `out` (JSON lines): for every training task with a gold
/// plan in `plans_dir/<id>.xml`, the subgoals its flight with `seed`
/// completed (successful action records in order, ports as resolved) and
/// the object classes seen. Returns the entries written.
pub fn build_pool(
    train: &[BenchTask],
    seed: u64,
    plans_dir: &Path,
    out: &Path,
) -> Result<Vec<crate::flat::PoolEntry>, BenchError> {
    let mut entries = Vec::new();
    for t in train {
        let file = plans_dir.join(format!("{}.xml", t.task.id.to_ascii_lowercase()));
        let Ok(xml) = std::fs::read_to_string(&file) else {
            continue;
        };
        let Ok(log) = crate::episode::fly_plan(t, seed, &xml) else {
            continue;
        };
        if !srdrone_eval::oracle::check(&t.task, &log).success {
            continue;
        }
        entries.push(crate::flat::PoolEntry {
            id: t.task.id.clone(),
            instruction: t.mission.instruction.clone(),
            briefing: t.mission.briefing.clone(),
            plan: crate::flat::completed_subgoals(&t.mission.manifest, &log),
            seen: crate::flat::seen_objects(&log),
        });
    }
    if let Some(p) = out.parent() {
        std::fs::create_dir_all(p).map_err(|e| BenchError::io(p, e))?;
    }
    let mut text = String::new();
    for e in &entries {
        text.push_str(&serde_json::to_string(e).unwrap_or_default());
        text.push('\n');
    }
    std::fs::write(out, text).map_err(|e| BenchError::io(out, e))?;
    Ok(entries)
}
