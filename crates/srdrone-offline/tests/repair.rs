//! Repair coverage of the offline reasoner inside the refinement loop: every
//! flawed plan of the failure set (`data/failset/labels.jsonl`, made by the
//! mutation generator from the reference plans; the same plan and seed the
//! generator flew) is given to the loop as its initial plan; the loop judges,
//! analyses, modifies and flies again, at most 5 refinements. A plan counts
//! as repaired when the task oracle (ground truth, never shown to the
//! reasoner) passes the delivered flight.
//!
//! `cargo test --release -p srdrone-offline --test repair -- --ignored --nocapture`
//! prints the table per mutation operator and asserts the floor; the fast
//! test below checks one flawed plan per common operator.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use srdrone_eval::failset::{read_labels, FlightLabel};
use srdrone_msg::{FlightLog, Task};
use srdrone_offline::OfflineReasoner;
use srdrone_refine::{run_loop, FlightExecutor, LoopConfig, LoopContext, Mission, RunReport};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

struct Sim {
    task: Task,
    opts: srdrone_drone::ExecOptions,
}

impl FlightExecutor for Sim {
    fn fly(&mut self, plan_xml: &str, _iteration: u32) -> Result<FlightLog, String> {
        srdrone_drone::fly(&self.task, plan_xml, &self.opts).map_err(|e| e.to_string())
    }
}

/// The mission the loop sees: instruction, briefing text, the profile's
/// manifest (as `srdrone run` builds it).
fn mission(task: &Task) -> Mission {
    let profile = srdrone_drone::Profile::resolve(&task.profile, Some(&root().join("profiles")))
        .expect("profile");
    let mut kinds: Vec<&str> = task
        .briefing
        .objects
        .iter()
        .map(|o| o.shape.class_name())
        .collect();
    kinds.sort();
    kinds.dedup();
    Mission {
        task_id: Some(task.id.clone()),
        instruction: task.instruction.clone(),
        briefing: task.briefing.text.trim().to_string(),
        scene_kind: kinds.join(","),
        profile: task.profile.clone(),
        manifest: srdrone_drone::profile_manifest(&profile),
    }
}

fn repair(task: &Task, label: &FlightLabel) -> RunReport {
    let mut sim = Sim {
        task: task.clone(),
        opts: srdrone_drone::ExecOptions {
            seed: label.seed,
            profiles_dir: Some(root().join("profiles")),
            ..Default::default()
        },
    };
    let oracle = |log: &FlightLog| srdrone_eval::oracle::check(task, log);
    let cfg = LoopConfig {
        max_refinements: 5,
        initial_plan: Some(label.plan_xml.clone()),
        learn: false,
        retrieve: false,
        ..LoopConfig::default()
    };
    let reasoner = OfflineReasoner::new();
    run_loop(
        &label.flight_id,
        label.seed,
        &mission(task),
        &cfg,
        LoopContext {
            reasoner: &reasoner,
            executor: &mut sim,
            oracle: Some(&oracle),
            experience: None,
            embedder: None,
            on_iteration: None,
        },
    )
    .expect("loop")
}

fn flawed() -> (Vec<Task>, Vec<FlightLabel>) {
    let tasks = srdrone_eval::load_tasks_dir(root().join("tasks")).unwrap();
    let labels = read_labels(&root().join("data/failset")).unwrap();
    let labels = labels
        .into_iter()
        .filter(|l| l.failed_by_oracle && l.mutation.is_some())
        .collect();
    (tasks, labels)
}

/// Per operator: (repaired, total, first flight passed unexpectedly).
type Table = BTreeMap<String, (usize, usize, usize)>;

fn measure(labels: &[FlightLabel], tasks: &[Task], verbose: bool) -> Table {
    let mut table = Table::new();
    for l in labels {
        let task = tasks.iter().find(|t| t.id == l.task).expect("task");
        let op = l.mutation.as_ref().unwrap().operator.as_str().to_string();
        let r = repair(task, l);
        let first_ok = r
            .iterations
            .first()
            .and_then(|i| i.oracle.as_ref())
            .is_some_and(|o| o.success);
        let e = table.entry(op.clone()).or_default();
        e.1 += 1;
        if first_ok {
            e.2 += 1;
        }
        let ok = !first_ok && r.success();
        if ok {
            e.0 += 1;
        }
        if std::env::var("SRDRONE_REPAIR_VERBOSE").is_ok() {
            for it in &r.iterations {
                println!(
                    "  it{} judged {} oracle {:?}: {}",
                    it.iteration,
                    it.verdict.success,
                    it.oracle.as_ref().map(|o| o.success),
                    it.verdict.explanation
                );
                for d in &it.diff {
                    println!("    diff {d}");
                }
                if let Some(f) = &it.flaws {
                    for x in &f.items {
                        println!("    flaw {:?} {:?} {}", x.layer, x.node_path, x.description);
                    }
                }
                if it.iteration == 0 {
                    for l in it.evidence.lines() {
                        println!("    | {l}");
                    }
                }
            }
            println!("  stop {:?} {}", r.stop, r.stop_detail);
        }
        if verbose {
            println!(
                "{} {:<28} {} after {} flight(s), stop {:?} {}",
                if ok { "REPAIRED" } else { "failed  " },
                op,
                l.flight_id,
                r.iterations.len(),
                r.stop,
                if ok {
                    String::new()
                } else {
                    r.final_oracle()
                        .map(|o| o.reason.chars().take(120).collect::<String>())
                        .unwrap_or_else(|| r.stop_detail.chars().take(160).collect())
                }
            );
        }
    }
    table
}

/// The whole failure set: prints the table, asserts the floor.
#[test]
#[ignore]
fn repair_coverage_of_the_failure_set() {
    let (tasks, labels) = flawed();
    let filter = std::env::var("SRDRONE_REPAIR_FILTER").ok();
    let labels: Vec<_> = labels
        .into_iter()
        .filter(|l| filter.as_deref().is_none_or(|f| l.flight_id.contains(f)))
        .collect();
    let table = measure(&labels, &tasks, true);
    let (mut k, mut n) = (0, 0);
    println!("| operator | repaired within 5 refinements |");
    println!("|---|---|");
    for (op, (r, t, unexpected)) in &table {
        println!("| {op} | {r}/{t} |");
        assert_eq!(
            *unexpected, 0,
            "{op}: a labelled failure passed on its first flight"
        );
        k += r;
        n += t;
    }
    let frac = k as f64 / n.max(1) as f64;
    println!("| **all** | **{k}/{n} = {:.1} %** |", 100.0 * frac);
    if filter.is_none() {
        assert!(
            frac >= FLOOR,
            "repair coverage {frac:.3} below the floor {FLOOR}"
        );
    }
}

/// One flawed plan per common flaw, repaired by the loop (fast).
#[test]
fn common_flaws_are_repaired_by_the_loop() {
    let (tasks, labels) = flawed();
    for id in [
        // MoveLeft flipped to MoveRight.
        "T01-t01-correct-flip_direction-2-s101",
        // The first move halved.
        "T01-t01-correct-scale_distance-1-s101",
        // The root Sequence made a Fallback.
        "T01-t01-correct-swap_control-1-s101",
        // A detour waypoint dropped: through the no-fly zone.
        "T03-t03-correct-remove_action-1-s101",
        // The search loop's detect-or-turn made a Sequence.
        "T04-t04-correct-swap_control-2-s101",
        // The search loop unwrapped.
        "T04-t04-correct-remove_search-1-s101",
    ] {
        let l = labels
            .iter()
            .find(|l| l.flight_id == id)
            .unwrap_or_else(|| panic!("{id} not in data/failset/labels.jsonl"));
        let task = tasks.iter().find(|t| t.id == l.task).unwrap();
        let r = repair(task, l);
        assert_eq!(
            r.iterations[0].oracle.as_ref().map(|o| o.success),
            Some(false),
            "{id}: the flawed plan fails first"
        );
        assert!(
            r.success(),
            "{id}: not repaired ({:?} {}): {:?}",
            r.stop,
            r.stop_detail,
            r.final_oracle().map(|o| &o.reason)
        );
        assert!(r.iterations.len() >= 2);
        // Every refinement is a small edit set, not a new plan.
        for it in &r.iterations {
            if let Some(m) = &it.modification {
                let n: usize = m.experiences.iter().map(|e| e.edits.len()).sum();
                assert!((1..=6).contains(&n), "{id}: {n} edits");
            }
        }
    }
}

/// The floor the full measurement must reach.
const FLOOR: f64 = 0.65;
