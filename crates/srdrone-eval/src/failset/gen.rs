//! The failure-set generator: flies correct reference plans and their
//! mutations on seeded worlds and labels every flight by construction.
//!
//! The flying itself is injected ([`Flyer`]), so this crate stays a log
//! reader; the binary passes the drone executor.

use std::path::{Path, PathBuf};

use srdrone_msg::{FlightLog, Shape, Task};

use super::mutate::{all_mutations, MutationOp};
use super::{FlightLabel, MutationLabel, LOGS_DIR};
use crate::error::EvalError;
use crate::oracle;

/// Flies a plan on a task with a seed.
pub trait Flyer {
    /// The flight log, or why the plan could not be flown (e.g. it does
    /// not validate against the profile).
    fn fly(&self, task: &Task, plan_xml: &str, seed: u64) -> Result<FlightLog, String>;
}

impl<F> Flyer for F
where
    F: Fn(&Task, &str, u64) -> Result<FlightLog, String>,
{
    fn fly(&self, task: &Task, plan_xml: &str, seed: u64) -> Result<FlightLog, String> {
        self(task, plan_xml, seed)
    }
}

/// A correct reference plan of a task.
#[derive(Debug, Clone, PartialEq)]
pub struct RefPlan {
    /// Task id.
    pub task: String,
    /// Plan name (file stem, e.g. `t03-correct`).
    pub name: String,
    /// The XML.
    pub xml: String,
}

/// Generator options.
#[derive(Debug, Clone, PartialEq)]
pub struct GenOptions {
    /// Seeds per unmodified reference plan (successful negatives).
    pub success_seeds: u64,
    /// Seeds per mutation.
    pub mutation_seeds: u64,
    /// First seed.
    pub base_seed: u64,
    /// At most this many failed flights per task (keeps the set balanced).
    pub max_failures_per_task: usize,
    /// At most this many successful flights per task.
    pub max_successes_per_task: usize,
}

impl Default for GenOptions {
    fn default() -> Self {
        GenOptions {
            success_seeds: 5,
            mutation_seeds: 2,
            base_seed: 1,
            max_failures_per_task: 24,
            max_successes_per_task: 6,
        }
    }
}

/// What the generator did.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GenSummary {
    /// Flights kept as failures.
    pub failures: usize,
    /// Flights kept as successes.
    pub successes: usize,
    /// Mutated flights the oracle passed (not kept: the mutation did not
    /// break the plan on that seed).
    pub mutations_passed: usize,
    /// Reference flights the oracle failed (not kept: no label by
    /// construction).
    pub references_failed: usize,
    /// Plans that could not be flown, with the reason.
    pub errors: Vec<String>,
}

/// Reads the reference plans `tNN-correct*.xml` of `dir`.
pub fn read_ref_plans(dir: &Path) -> Result<Vec<RefPlan>, EvalError> {
    let io = |path: PathBuf| move |source| EvalError::Io { path, source };
    let mut names: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io(dir.to_path_buf()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let n = p
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            n.ends_with(".xml") && n.contains("-correct") && n.starts_with('t')
        })
        .collect();
    names.sort();
    let mut out = Vec::new();
    for p in names {
        let stem = p
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let Some(num) = stem.get(1..3) else { continue };
        let xml = std::fs::read_to_string(&p).map_err(io(p.clone()))?;
        out.push(RefPlan {
            task: format!("T{num}"),
            name: stem,
            xml,
        });
    }
    Ok(out)
}

fn has_nfz(task: &Task) -> bool {
    task.briefing
        .objects
        .iter()
        .any(|o| matches!(o.shape, Shape::NoFlyZone { .. }))
}

/// Generates the labelled flights; `sink` receives each kept flight (label
/// and log) in a deterministic order.
pub fn generate(
    tasks: &[Task],
    plans: &[RefPlan],
    flyer: &dyn Flyer,
    opts: &GenOptions,
    sink: &mut dyn FnMut(&FlightLabel, &FlightLog) -> Result<(), EvalError>,
) -> Result<GenSummary, EvalError> {
    let mut summary = GenSummary::default();
    for task in tasks {
        let mut fails = 0usize;
        let mut succ = 0usize;
        for plan in plans.iter().filter(|p| p.task == task.id) {
            // Successful negatives: the unmodified reference plan.
            for k in 0..opts.success_seeds {
                if succ >= opts.max_successes_per_task {
                    break;
                }
                let seed = opts.base_seed + k;
                let log = match flyer.fly(task, &plan.xml, seed) {
                    Ok(l) => l,
                    Err(e) => {
                        summary
                            .errors
                            .push(format!("{} seed {seed}: {e}", plan.name));
                        continue;
                    }
                };
                let v = oracle::check(task, &log);
                if !v.success {
                    summary.references_failed += 1;
                    continue;
                }
                let id = format!("{}-{}-ok-s{seed}", task.id, plan.name);
                let label = FlightLabel {
                    log: format!("{LOGS_DIR}/{id}.jsonl"),
                    flight_id: id,
                    task: task.id.clone(),
                    seed,
                    plan: plan.name.clone(),
                    plan_xml: plan.xml.clone(),
                    mutation: None,
                    failed_by_oracle: false,
                    oracle_reason: v.reason,
                    first_wrong_node: None,
                    cause: None,
                };
                sink(&label, &log)?;
                succ += 1;
                summary.successes += 1;
            }
            // Flawed flights: every applicable mutation.
            let doc = srdrone_bt::parse::parse_str(&plan.xml)
                .map_err(|e| EvalError::Plan(format!("{}: {e}", plan.name)))?;
            let mut per_op: std::collections::BTreeMap<MutationOp, usize> = Default::default();
            for m in all_mutations(&doc) {
                if m.op == MutationOp::StraightToTarget && !has_nfz(task) {
                    continue;
                }
                let k = per_op.entry(m.op).or_default();
                *k += 1;
                let k = *k;
                for j in 0..opts.mutation_seeds {
                    if fails >= opts.max_failures_per_task {
                        break;
                    }
                    let seed = opts.base_seed + 100 + j;
                    let log = match flyer.fly(task, &m.xml, seed) {
                        Ok(l) => l,
                        Err(e) => {
                            summary.errors.push(format!(
                                "{} {} #{k} seed {seed}: {e}",
                                plan.name,
                                m.op.as_str()
                            ));
                            break;
                        }
                    };
                    let v = oracle::check(task, &log);
                    if v.success {
                        summary.mutations_passed += 1;
                        continue;
                    }
                    let id = format!("{}-{}-{}-{k}-s{seed}", task.id, plan.name, m.op.as_str());
                    let label = FlightLabel {
                        log: format!("{LOGS_DIR}/{id}.jsonl"),
                        flight_id: id,
                        task: task.id.clone(),
                        seed,
                        plan: plan.name.clone(),
                        plan_xml: m.xml.clone(),
                        mutation: Some(MutationLabel {
                            operator: m.op,
                            description: m.description.clone(),
                            edits: m.edits.clone(),
                        }),
                        failed_by_oracle: true,
                        oracle_reason: v.reason,
                        first_wrong_node: Some(m.first_wrong_node.clone()),
                        cause: Some(m.cause),
                    };
                    sink(&label, &log)?;
                    fails += 1;
                    summary.failures += 1;
                }
            }
        }
    }
    Ok(summary)
}

/// Writes a flight log under `dir` at the label's path.
pub fn write_log(dir: &Path, label: &FlightLabel, log: &FlightLog) -> Result<(), EvalError> {
    let path = label.log_path(dir);
    let io = |source| EvalError::Io {
        path: path.clone(),
        source,
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io)?;
    }
    let f = std::fs::File::create(&path).map_err(io)?;
    log.write_jsonl(std::io::BufWriter::new(f)).map_err(io)
}

/// The label's flight log: read from `dir`, or flown again from its seed
/// (and written) when missing. A re-flown log whose oracle verdict differs
/// from the label is an error (the simulator is not deterministic, or the
/// task changed).
pub fn ensure_log(
    dir: &Path,
    label: &FlightLabel,
    task: &Task,
    flyer: &dyn Flyer,
) -> Result<FlightLog, EvalError> {
    let path = label.log_path(dir);
    if path.exists() {
        return super::read_log(dir, label);
    }
    let log = flyer
        .fly(task, &label.plan_xml, label.seed)
        .map_err(|e| EvalError::Plan(format!("{}: {e}", label.flight_id)))?;
    let v = oracle::check(task, &log);
    if v.success == label.failed_by_oracle {
        return Err(EvalError::Plan(format!(
            "{}: re-flown from seed {}, the oracle now says {} ({}) but the label says {}",
            label.flight_id,
            label.seed,
            if v.success { "success" } else { "failure" },
            v.reason,
            if label.failed_by_oracle {
                "failure"
            } else {
                "success"
            }
        )));
    }
    write_log(dir, label, &log)?;
    Ok(log)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::testutil::*;
    use srdrone_msg::{ActionStatus, SuccessCriterion};

    /// A toy flyer: each MoveForward flies 1 m forward (regardless of the
    /// distance), each MoveLeft 1 m left.
    fn toy(task: &Task, xml: &str, _seed: u64) -> Result<FlightLog, String> {
        let mut l = log(vec![]);
        l.header.plan_xml = xml.into();
        l.header.task_id = Some(task.id.clone());
        fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
        let mut p = [0.0, 0.0, 1.0];
        let doc = srdrone_bt::parse::parse_str(xml).map_err(|e| e.to_string())?;
        for path in srdrone_bt::edit::node_paths(&doc) {
            let id = path
                .rsplit('/')
                .next()
                .unwrap()
                .split('[')
                .next()
                .unwrap()
                .to_string();
            let t0 = l.telemetry.last().unwrap().t_us;
            match id.as_str() {
                "MoveForward" => p[0] += 1.0,
                "MoveBack" => p[0] -= 1.0,
                "MoveLeft" => p[1] += 1.0,
                "MoveRight" => p[1] -= 1.0,
                _ => continue,
            }
            fly(&mut l, &[p], 1.0);
            let t1 = l.telemetry.last().unwrap().t_us;
            action(&mut l, t0, t1, &path, &id, ActionStatus::Success);
        }
        end(&mut l);
        Ok(l)
    }

    #[test]
    fn generates_labelled_failures_and_successes() {
        let mut t = task(vec![SuccessCriterion::VisitInOrder {
            points: vec![[1.0, 0.0], [1.0, 1.0]],
            tolerance_m: 0.3,
        }]);
        t.id = "T01".into();
        let plans = vec![RefPlan {
            task: "T01".into(),
            name: "t01-correct".into(),
            xml: r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
                <TakeOff takeoff_target="0;0;1"/><MoveForward MoveForward_distance="1"/><MoveLeft MoveLeft_distance="1"/><Land/>
                </Sequence></BehaviorTree></root>"#
                .into(),
        }];
        let mut kept = Vec::new();
        let opts = GenOptions {
            success_seeds: 2,
            mutation_seeds: 1,
            ..GenOptions::default()
        };
        let s = generate(&[t], &plans, &toy, &opts, &mut |l, _| {
            kept.push(l.clone());
            Ok(())
        })
        .unwrap();
        assert_eq!(s.successes, 2);
        assert!(s.failures >= 3, "{s:?}");
        assert!(
            s.mutations_passed >= 1,
            "halving distances does not matter to the toy flyer: {s:?}"
        );
        let flip = kept
            .iter()
            .find(|l| l.flight_id.contains("flip_direction"))
            .unwrap();
        assert!(flip.failed_by_oracle);
        assert_eq!(
            flip.cause,
            Some(crate::failset::CauseCategory::WrongDirection)
        );
        assert!(crate::paths::node_paths_of_xml(&flip.plan_xml)
            .contains(flip.first_wrong_node.as_ref().unwrap()));
        // Deterministic.
        let mut again = Vec::new();
        let plans2 = plans.clone();
        let mut t2 = task(vec![SuccessCriterion::VisitInOrder {
            points: vec![[1.0, 0.0], [1.0, 1.0]],
            tolerance_m: 0.3,
        }]);
        t2.id = "T01".into();
        generate(&[t2], &plans2, &toy, &opts, &mut |l, _| {
            again.push(l.clone());
            Ok(())
        })
        .unwrap();
        assert_eq!(again, kept);
    }
}
