//! The baselines' episode drivers: ChatFly (MiniSpec), LLM-Planner-HLP and
//! LLM-Planner (flat plans, kNN examples, in-episode re-planning that
//! continues the same flight).
//!
//! With a reasoner that answers free completions (`complete`: an LLM, or
//! its replay) each method uses **its own prompt**; with one that does not
//! (the offline reasoner) it runs as its typed-request counterpart, the
//! "offline adaptation" (see `method.rs`).

use srdrone_bt::manifest::Manifest;
use srdrone_drone::SkillSession;
use srdrone_eval::OracleVerdict;
use srdrone_msg::{ActionStatus, FlightLog};
use srdrone_reason::{
    modify_with_repair, plan_with_repair, CallRecord, CompleteRequest, Diagnosis, ModifyRequest,
    PlanRequest, ReasonerError, RetrievedExperience, StrategySpace, UsageTotals,
};
use srdrone_refine::validators::{apply_modification, check_plan};

use crate::chatfly::{self, Catalogue, ProgramError};
use crate::episode::{exec_options, BenchTask, EpisodeEnv, EpisodeResult, FlightSummary};
use crate::error::BenchError;
use crate::flat::{self, PoolEntry, Subgoal};

/// k of LLM-Planner's kNN (its paper's value).
pub const LLM_PLANNER_K: usize = 9;

fn flight_s(log: &FlightLog) -> f64 {
    log.telemetry
        .last()
        .map(|s| s.t_us as f64 / 1e6)
        .unwrap_or(0.0)
}

fn is_unsupported(e: &ReasonerError) -> bool {
    matches!(e, ReasonerError::Unsupported { .. })
}

fn plan_request(task: &BenchTask, experiences: Vec<RetrievedExperience>) -> PlanRequest {
    PlanRequest {
        instruction: task.mission.instruction.clone(),
        briefing: task.mission.briefing.clone(),
        manifest: task.mission.manifest.clone(),
        experiences,
        profile: task.mission.profile.clone(),
        notes: String::new(),
        previous: vec![],
    }
}

/// The typed initial plan (offline adaptation): one plan request, checked.
pub(crate) fn typed_plan(
    result: &mut EpisodeResult,
    task: &BenchTask,
    env: &EpisodeEnv<'_>,
    experiences: Vec<RetrievedExperience>,
    repairs: u32,
    calls: &mut Vec<CallRecord>,
) -> Option<String> {
    let manifest = &task.mission.manifest;
    let validator = |xml: &str| check_plan(xml, manifest).map(|_| ());
    match plan_with_repair(
        env.reasoner,
        &plan_request(task, experiences),
        &validator,
        repairs,
    ) {
        Ok(p) => {
            calls.extend(p.records);
            result.invalid_plans += p.rejected.len() as u32;
            match check_plan(&p.value.xml, manifest) {
                Ok(d) => Some(srdrone_bt::write::format(&d)),
                Err(issues) => {
                    result.invalid_plans += 1;
                    result.no_valid_plan = true;
                    result.stop = "no_valid_plan".into();
                    result.stop_detail = format!("{issues:?}");
                    None
                }
            }
        }
        Err(e) => {
            let invalid = matches!(e.error, ReasonerError::InvalidPlan { .. });
            if invalid {
                result.invalid_plans += e.records.len().max(1) as u32;
                result.stop = "no_valid_plan".into();
            } else {
                result.stop = "reasoner_error".into();
            }
            result.no_valid_plan = true;
            result.stop_detail = e.error.to_string();
            calls.extend(e.records);
            None
        }
    }
}

fn complete(
    env: &EpisodeEnv<'_>,
    purpose: &str,
    system: &str,
    user: String,
    calls: &mut Vec<CallRecord>,
) -> Result<String, ReasonerError> {
    let req = CompleteRequest {
        purpose: purpose.into(),
        system: system.into(),
        user,
        json_schema: None,
        max_tokens: None,
        sampling: Default::default(),
    };
    let a = env.reasoner.complete(&req)?;
    calls.push(a.record);
    Ok(a.value.text)
}

// ---------------------------------------------------------------- ChatFly

/// ChatFly: one MiniSpec program (from the ChatFly prompt, or the offline
/// planner's tree translated), flown once by the interpreter.
pub fn chatfly_episode(
    result: &mut EpisodeResult,
    task: &BenchTask,
    seed: u64,
    env: &EpisodeEnv<'_>,
    oracle: &dyn Fn(&FlightLog) -> OracleVerdict,
) -> Result<(), BenchError> {
    let cat = Catalogue::from_manifest(&task.mission.manifest);
    let mut calls = Vec::new();
    let prompt =
        chatfly::prompt::planning_prompt(&cat, &task.mission.briefing, &task.mission.instruction);
    let src = match complete(env, "chatfly.plan", "", prompt, &mut calls) {
        Ok(text) => chatfly::extract_program(&text),
        Err(e) if is_unsupported(&e) => {
            // Offline adaptation: the offline planner's tree, in MiniSpec.
            let Some(xml) = typed_plan(result, task, env, vec![], 0, &mut calls) else {
                result.usage = UsageTotals::of(calls.iter());
                return Ok(());
            };
            let doc = match srdrone_bt::parse::parse_str(&xml) {
                Ok(d) => d,
                Err(e) => {
                    invalid(result, e.to_string());
                    result.usage = UsageTotals::of(calls.iter());
                    return Ok(());
                }
            };
            match chatfly::translate(&doc, &cat) {
                Ok(s) => s,
                Err(e) => {
                    invalid(result, e.to_string());
                    result.usage = UsageTotals::of(calls.iter());
                    return Ok(());
                }
            }
        }
        Err(e) => {
            result.stop = "reasoner_error".into();
            result.no_valid_plan = true;
            result.stop_detail = e.to_string();
            result.usage = UsageTotals::of(calls.iter());
            return Ok(());
        }
    };
    result.usage = UsageTotals::of(calls.iter());
    result.program = src.clone();
    match chatfly::fly_program(&src, task, seed, &cat) {
        Ok(f) => {
            let o = oracle(&f.log);
            result.flights.push(FlightSummary {
                iteration: 0,
                oracle_success: o.success,
                oracle_reason: o.reason,
                judged_success: None,
                explanation: f.outcome.aborted.clone().unwrap_or_default(),
                flight_s: flight_s(&f.log),
            });
            result.stop = "static".into();
            result.last_evidence = f.outcome.trace.join("\n");
        }
        Err(ProgramError::Session(e)) => {
            result.stop = "flight_error".into();
            result.stop_detail = e;
        }
        Err(e) => invalid(result, e.to_string()),
    }
    Ok(())
}

fn invalid(result: &mut EpisodeResult, why: String) {
    result.invalid_plans += 1;
    result.no_valid_plan = true;
    result.stop = "no_valid_plan".into();
    result.stop_detail = why;
}

// ------------------------------------------------------------ LLM-Planner

/// The LLM-Planner prompt (header, allowed actions and objects, example
/// blocks, query block ending with `Next Plans:`).
pub fn llm_planner_prompt(
    manifest: &Manifest,
    examples: &[&PoolEntry],
    task: &BenchTask,
    completed: &[Subgoal],
    visible: Option<&[String]>,
    state: Option<&str>,
) -> String {
    let mut s = String::from(
        "Create a high-level plan for completing a drone task using the allowed actions and, \
         where given, the visible objects. Follow the format of the examples exactly and output \
         only the next plans, as a comma-separated list. Take off before any motion and finish \
         with Land or HLand.\n\n",
    );
    s.push_str("Allowed actions: ");
    let actions: Vec<String> = manifest
        .application_nodes()
        .filter(|n| {
            matches!(
                n.kind,
                srdrone_bt::manifest::NodeKind::Action | srdrone_bt::manifest::NodeKind::Condition
            )
        })
        .map(|n| {
            let ports = flat::arg_ports(manifest, &n.id);
            if ports.is_empty() {
                n.id.clone()
            } else {
                format!("{} <{}>", n.id, ports.join("> <"))
            }
        })
        .collect();
    s.push_str(&actions.join(", "));
    s.push_str(
        "\nArguments: points are x;y;z in metres (NWU: x forward at the start, y left, z up), \
         distances in metres, angles in degrees. A detection's position outputs can be used by \
         later steps as {forward_obj_position}, {down_obj_position}, {frame_position}, \
         {frame_approach}, {frame_exit}, {balloon_position}.\n",
    );
    s.push_str("Objects: balloon, frame, landing_mark, cylinder, box\n\n");
    let block = |s: &mut String,
                 instruction: &str,
                 scene: &str,
                 done: &[Subgoal],
                 vis: Option<&[String]>,
                 next: Option<&[Subgoal]>| {
        s.push_str(&format!("Task description: {}\n", instruction.trim()));
        s.push_str(&format!("Scene: {}\n", scene.trim().replace('\n', " ")));
        s.push_str(&format!(
            "Completed plans: {}\n",
            done.iter()
                .map(Subgoal::text)
                .collect::<Vec<_>>()
                .join(", ")
        ));
        if let Some(v) = vis {
            s.push_str(&format!("Visible objects are {}\n", v.join(", ")));
        }
        match next {
            Some(n) => s.push_str(&format!(
                "Next Plans: {}\n\n",
                n.iter().map(Subgoal::text).collect::<Vec<_>>().join(", ")
            )),
            None => s.push_str("Next Plans:"),
        }
    };
    for ex in examples {
        // Split the gold plan at a deterministic index so the model learns
        // to continue a partly executed plan (LLM-Planner splits at random).
        let split = if visible.is_some() && ex.plan.len() > 1 {
            (ex.id.bytes().map(u32::from).sum::<u32>() as usize) % ex.plan.len()
        } else {
            0
        };
        let vis = visible.map(|_| ex.seen.as_slice());
        block(
            &mut s,
            &ex.instruction,
            &ex.briefing,
            &ex.plan[..split],
            vis,
            Some(&ex.plan[split..]),
        );
    }
    if let Some(st) = state {
        s.push_str(&format!("{st}\n"));
    }
    block(
        &mut s,
        &task.mission.instruction,
        &task.mission.briefing,
        completed,
        visible,
        None,
    );
    s
}

/// The failure signal of the part of a continued flight that one plan
/// flew (actions from `first`): the plan's tree did not return SUCCESS
/// (its first failed or halted action as the reason), the drone crashed,
/// or the time limit passed. `None`: the plan ran to SUCCESS.
pub fn segment_failure(
    log: &FlightLog,
    first: usize,
    outcome: &srdrone_drone::TreeOutcome,
) -> Option<String> {
    if outcome.success() {
        return None;
    }
    if outcome.crashed {
        return Some(format!("the drone crashed: {}", outcome.reason));
    }
    if outcome.timed_out {
        return Some(outcome.reason.clone());
    }
    let failed = log
        .actions
        .iter()
        .skip(first)
        .rev()
        .find(|a| a.status != ActionStatus::Success);
    Some(match failed {
        Some(a) => format!(
            "action {} ({}) {} at t={:.1}s: {}",
            a.node_id,
            a.ports
                .iter()
                .filter(|(k, _)| k.as_str() != "timeout_s")
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(" "),
            if a.status == ActionStatus::Failure {
                "failed"
            } else {
                "was halted"
            },
            a.t_end_us as f64 / 1e6,
            a.failure
                .as_ref()
                .map(|f| f.reason.clone())
                .unwrap_or_else(|| "no reason given".into())
        ),
        None => format!("the plan ended with {}", outcome.reason),
    })
}

enum Mode {
    Llm,
    Typed(Vec<RetrievedExperience>),
}

/// LLM-Planner-HLP (`max_replans = 0`) and LLM-Planner: a flat plan from
/// kNN examples, flown; on an explicit failure signal a new plan for the
/// rest of the task from the **current state** (completed subgoals, seen
/// objects, pose), flown **continuing the same flight** on the same
/// vehicle; at most `max_replans` re-plans in one episode.
pub fn planner_episode(
    result: &mut EpisodeResult,
    task: &BenchTask,
    seed: u64,
    env: &EpisodeEnv<'_>,
    oracle: &dyn Fn(&FlightLog) -> OracleVerdict,
    typed_examples: Vec<RetrievedExperience>,
    max_replans: u32,
) -> Result<(), BenchError> {
    let manifest = &task.mission.manifest;
    let mut calls: Vec<CallRecord> = Vec::new();
    let examples = flat::knn(env.pool, &task.mission.instruction, LLM_PLANNER_K);
    let static_mode = max_replans == 0;
    // Initial plan: the method's own prompt if the reasoner completes.
    let prompt = llm_planner_prompt(
        manifest,
        &examples,
        task,
        &[],
        (!static_mode).then_some(&[][..]),
        None,
    );
    let (mode, mut xml) = match complete(env, "llm-planner.plan", "", prompt, &mut calls) {
        Ok(text) => {
            let p = flat::parse_flat(manifest, &text);
            match flat::compile(manifest, &p.subgoals).and_then(|x| {
                check_plan(&x, manifest)
                    .map(|_| x)
                    .map_err(|i| format!("{i:?}"))
            }) {
                Ok(x) => (Mode::Llm, x),
                Err(e) => {
                    invalid(result, e);
                    result.usage = UsageTotals::of(calls.iter());
                    return Ok(());
                }
            }
        }
        Err(e) if is_unsupported(&e) => {
            let repairs = if static_mode { 0 } else { 2 };
            match typed_plan(
                result,
                task,
                env,
                typed_examples.clone(),
                repairs,
                &mut calls,
            ) {
                Some(x) => (Mode::Typed(typed_examples), x),
                None => {
                    result.usage = UsageTotals::of(calls.iter());
                    return Ok(());
                }
            }
        }
        Err(e) => {
            result.stop = "reasoner_error".into();
            result.no_valid_plan = true;
            result.stop_detail = e.to_string();
            result.usage = UsageTotals::of(calls.iter());
            return Ok(());
        }
    };
    let mut session = match SkillSession::sim(&task.task, &exec_options(task, seed), &xml) {
        Ok(s) => s,
        Err(e) => {
            result.stop = "flight_error".into();
            result.stop_detail = e.to_string();
            return Ok(());
        }
    };
    result.stop = "budget".into();
    for iteration in 0..=max_replans {
        let first = session.action_count();
        let outcome = match session.run_tree(&xml) {
            Ok(o) => o,
            Err(e) => {
                result.invalid_plans += 1;
                result.stop = "no_valid_modification".into();
                result.stop_detail = e.to_string();
                break;
            }
        };
        result.segments.push(xml.clone());
        let log = session.snapshot(Some(&outcome));
        let o = oracle(&log);
        let signal = segment_failure(&log, first, &outcome);
        result.flights.push(FlightSummary {
            iteration,
            oracle_success: o.success,
            oracle_reason: o.reason.clone(),
            judged_success: (!static_mode).then_some(signal.is_none()),
            explanation: signal.clone().unwrap_or_default(),
            flight_s: flight_s(&log),
        });
        result.last_plan = xml.clone();
        result.last_evidence = signal.clone().unwrap_or_default();
        if static_mode {
            result.stop = "static".into();
            break;
        }
        let Some(signal) = signal else {
            result.stop = "no_failure_signal".into();
            break;
        };
        if let Some(why) = session.stopped() {
            result.stop = "flight_ended".into();
            result.stop_detail = why.to_string();
            break;
        }
        if iteration == max_replans {
            break;
        }
        // Re-plan from the current state.
        let completed = flat::completed_subgoals(manifest, &log);
        let seen = flat::seen_objects(&log);
        let p = session.pose();
        let state = format!(
            "Current state: the drone is {} at ({:.2}, {:.2}, {:.2}), heading {:.0} deg; the last step failed: {signal}",
            if session.airborne() { "flying" } else { "on the ground" },
            p.position.x,
            p.position.y,
            p.position.z,
            p.yaw_deg
        );
        let next = match &mode {
            Mode::Llm => {
                let prompt = llm_planner_prompt(
                    manifest,
                    &examples,
                    task,
                    &completed,
                    Some(&seen),
                    Some(&state),
                );
                match complete(env, "llm-planner.replan", "", prompt, &mut calls) {
                    Ok(text) => {
                        let p = flat::parse_flat(manifest, &text);
                        flat::compile(manifest, &p.subgoals).and_then(|x| {
                            check_plan(&x, manifest)
                                .map(|_| x)
                                .map_err(|i| format!("{i:?}"))
                        })
                    }
                    Err(e) => {
                        result.stop = "reasoner_error".into();
                        result.stop_detail = e.to_string();
                        break;
                    }
                }
            }
            Mode::Typed(exps) => typed_replan(
                result,
                manifest,
                task,
                env,
                &xml,
                &format!(
                    "{state}. Completed subgoals: {}. The corrected plan continues this flight from the current state.",
                    completed.iter().map(Subgoal::text).collect::<Vec<_>>().join(", ")
                ),
                exps,
                &mut calls,
            ),
        };
        match next {
            Ok(x) => xml = x,
            Err(e) => {
                result.invalid_plans += 1;
                result.stop = "no_valid_modification".into();
                result.stop_detail = e;
                break;
            }
        }
    }
    // The episode's flight ends here (landing settles); the last summary is
    // the oracle's verdict on the whole flight.
    let log = session.finish_with(srdrone_bt::NodeStatus::Success, "episode finished");
    if let Some(last) = result.flights.last_mut() {
        let o = oracle(&log);
        last.oracle_success = o.success;
        last.oracle_reason = o.reason;
        last.flight_s = flight_s(&log);
    }
    result.usage = UsageTotals::of(calls.iter());
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn typed_replan(
    result: &mut EpisodeResult,
    manifest: &Manifest,
    task: &BenchTask,
    env: &EpisodeEnv<'_>,
    xml: &str,
    explanation: &str,
    experiences: &[RetrievedExperience],
    calls: &mut Vec<CallRecord>,
) -> Result<String, String> {
    let doc = check_plan(xml, manifest).map_err(|i| format!("{i:?}"))?;
    let strategy = StrategySpace::full(manifest.clone());
    let mreq = ModifyRequest {
        instruction: task.mission.instruction.clone(),
        tree_xml: xml.to_string(),
        diagnosis: Diagnosis::ExplanationOnly {
            explanation: explanation.to_string(),
        },
        strategy: strategy.clone(),
        experiences: experiences.to_vec(),
        node_paths: srdrone_bt::edit::node_paths(&doc),
        previous: vec![],
    };
    let allowed = strategy.allowed_operations.clone();
    let mval = |m: &srdrone_reason::Modification| {
        apply_modification(&doc, m, manifest, &allowed).map(|_| ())
    };
    match modify_with_repair(env.reasoner, &mreq, &mval, 2) {
        Ok(m) => {
            calls.extend(m.records);
            result.invalid_plans += m.rejected.len() as u32;
            apply_modification(&doc, &m.value, manifest, &allowed)
                .map(|d| srdrone_bt::write::format(&d))
                .map_err(|i| format!("{i:?}"))
        }
        Err(e) => {
            calls.extend(e.records);
            Err(e.error.to_string())
        }
    }
}
