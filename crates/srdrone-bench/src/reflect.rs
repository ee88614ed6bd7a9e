//! REFLECT with its own prompts (when the reasoner answers `complete`):
//! key-frame (L1) captions from the flight log, L2 subgoal checks by a
//! Yes/No verifier, progressive failure explanation (execution analysis at
//! the first failed subgoal, else a success check and planning analysis)
//! and a correction plan of numbered action tuples, translated to the
//! shared nodes ([`crate::flat::parse_tuples`]) and compiled to one
//! `Sequence`.
//!
//! Adaptation (`baselines.md` §6.5):
//! * key frames = action-node completions (the boundary SRDrone logs);
//!   each L1 caption has the simulated time `mm:ss`, the action as node
//!   name plus arguments, the drone's state (airborne or landed, position,
//!   heading), the objects its perception nodes reported and the
//!   simulator's events since the previous key frame (REFLECT's audio
//!   channel → the event channel);
//! * L2 subgoals = the completions of a fixed whitelist of mission-level
//!   nodes ([`L2_NODES`]), the same for all tasks;
//! * success condition = the task's instruction (the text every method
//!   gets; the hidden oracle is never shown);
//! * **REFLECT-iter**: REFLECT corrects once from the failed run's final
//!   state; the benchmark compares at the shared attempt budget, so the
//!   correction plan (a full mission plan) is flown as the next attempt
//!   from a reset world, each iteration seeing only the latest failure (no
//!   memory); the loop stops when REFLECT's own checks find no failure.
//! * The initial plan comes from the same planner request as SRDrone's
//!   first plan (no experiences).

use srdrone_msg::{ActionStatus, FlightLog};
use srdrone_reason::{CallRecord, CompleteRequest, Sampling, UsageTotals};
use srdrone_refine::validators::check_plan;
use srdrone_refine::FlightExecutor;

use crate::episode::{BenchTask, EpisodeEnv, EpisodeResult, FlightSummary, SimExecutor};
use crate::error::BenchError;
use crate::flat;

/// The mission-level nodes whose completions are REFLECT's L2 subgoals.
pub const L2_NODES: [&str; 10] = [
    "TakeOff",
    "Land",
    "HLand",
    "FlyToCoordinates",
    "ForwardDetectFrame",
    "ForwardDetect2D",
    "ForwardDetectBalloon",
    "DownDetect2D",
    "FindFrame",
    "DetectArUco",
];

fn mmss(t_us: u64) -> String {
    let s = t_us / 1_000_000;
    format!("{:02}:{:02}", s / 60, s % 60)
}

/// One L1 caption per action completion.
pub fn l1_captions(log: &FlightLog) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut prev_t = 0u64;
    for (i, a) in log.actions.iter().enumerate() {
        let args: Vec<String> = a
            .ports
            .iter()
            .filter(|(k, _)| k.as_str() != "timeout_s")
            .map(|(_, v)| v.clone())
            .collect();
        let mut c = format!(
            "{}. Action: {}{}{}. Visual observation: drone at ({:.2}, {:.2}, {:.2}), heading {:.0} deg, {}",
            mmss(a.t_end_us),
            a.node_id,
            if args.is_empty() { "" } else { " " },
            args.join(" "),
            a.pose.position.x,
            a.pose.position.y,
            a.pose.position.z,
            a.pose.yaw_deg,
            if a.pose.position.z > 0.15 {
                "airborne"
            } else {
                "near the ground"
            }
        );
        for o in &a.observations {
            c.push_str(&format!(
                "; {} seen at ({:.2}, {:.2}, {:.2})",
                o.class_name, o.position.x, o.position.y, o.position.z
            ));
        }
        if a.status != ActionStatus::Success {
            c.push_str(&format!(
                "; the action {}",
                a.failure
                    .as_ref()
                    .map(|f| format!("failed ({})", f.reason))
                    .unwrap_or_else(|| "did not succeed".into())
            ));
        }
        c.push('.');
        let events: Vec<String> = log
            .events
            .iter()
            .filter(|e| e.t_us > prev_t && e.t_us <= a.t_end_us)
            .filter_map(|e| serde_json::to_string(&e.kind).ok())
            .collect();
        if !events.is_empty() {
            c.push_str(&format!(" Event observation: {}.", events.join("; ")));
        }
        prev_t = a.t_end_us;
        out.push((i, c));
    }
    if let Some(end) = &log.end {
        if end.crashed {
            out.push((
                log.actions.len(),
                format!(
                    "{}. Event observation: the drone crashed ({}).",
                    mmss(end.t_us),
                    end.reason
                ),
            ));
        }
    }
    out
}

fn ask(
    env: &EpisodeEnv<'_>,
    purpose: &str,
    system: &str,
    user: String,
    sampling: Sampling,
    calls: &mut Vec<CallRecord>,
) -> Result<String, srdrone_reason::ReasonerError> {
    let a = env.reasoner.complete(&CompleteRequest {
        purpose: purpose.into(),
        system: system.into(),
        user,
        json_schema: None,
        max_tokens: Some(256),
        sampling,
    })?;
    calls.push(a.record);
    Ok(a.value.text)
}

fn yes(answer: &str) -> bool {
    answer.trim_start().to_ascii_lowercase().starts_with("yes")
}

const VERIFIER: &str = "You are a success verifier that outputs only Yes or No.";
const EXPLAINER: &str =
    "You explain drone failures briefly, in 1-2 sentences, mentioning the relevant time steps.";

/// What REFLECT's checks concluded about one flight.
struct Judgement {
    failed: bool,
    explanation: String,
}

fn judge_flight(
    env: &EpisodeEnv<'_>,
    task: &BenchTask,
    log: &FlightLog,
    calls: &mut Vec<CallRecord>,
) -> Result<Judgement, srdrone_reason::ReasonerError> {
    let caps = l1_captions(log);
    let goal = task.mission.instruction.trim();
    // Progressive explanation: L2 subgoals in order.
    for (i, cap) in &caps {
        let Some(a) = log.actions.get(*i) else {
            continue;
        };
        if !L2_NODES.contains(&a.node_id.as_str()) {
            continue;
        }
        let sub = cap
            .split(". Action: ")
            .nth(1)
            .and_then(|r| r.split(". Visual observation").next())
            .unwrap_or(&a.node_id)
            .to_string();
        let q = format!(
            "The drone goal is to {sub}. Here are the observations after the action: {cap}\nQ: Is the goal satisfied?\nA:"
        );
        let ans = ask(
            env,
            "reflect.verify",
            VERIFIER,
            q,
            Sampling::default(),
            calls,
        )?;
        if !yes(&ans) {
            let history: Vec<&str> = caps
                .iter()
                .filter(|(j, _)| j < i)
                .map(|(_, c)| c.as_str())
                .collect();
            let q = format!(
                "The drone task is to {goal}. A failure was identified at {}. Actions and observations before that step:\n{}\nObservation at the end of the step: {cap}\nQ: What happened, and what caused the failure?\nA:",
                mmss(a.t_end_us),
                history.join("\n")
            );
            let why = ask(
                env,
                "reflect.execution_analysis",
                EXPLAINER,
                q,
                Sampling::default(),
                calls,
            )?;
            return Ok(Judgement {
                failed: true,
                explanation: why.trim().to_string(),
            });
        }
    }
    // Every subgoal passed: is the success condition met by the final state?
    let final_state = caps
        .last()
        .map(|(_, c)| c.clone())
        .unwrap_or_else(|| "no action completed".into());
    let q = format!(
        "The drone goal is to {goal}. Here are the observations at the end of the flight: {final_state}\nQ: Is the goal satisfied?\nA:"
    );
    let ans = ask(
        env,
        "reflect.verify_task",
        VERIFIER,
        q,
        Sampling::default(),
        calls,
    )?;
    if yes(&ans) {
        return Ok(Judgement {
            failed: false,
            explanation: String::new(),
        });
    }
    let plan: Vec<String> = caps
        .iter()
        .filter_map(|(_, c)| c.split(". Visual observation").next())
        .map(|s| s.replace("Action: ", "Goal: "))
        .collect();
    let q = format!(
        "Success condition: {goal}\nCurrent state (final drone observation): {final_state}\nDrone plan:\n{}\nQ: All actions were executed successfully. What is wrong with the plan that it does not satisfy the success condition?\nA:",
        plan.join("\n")
    );
    let why = ask(
        env,
        "reflect.planning_analysis",
        EXPLAINER,
        q,
        Sampling::default(),
        calls,
    )?;
    Ok(Judgement {
        failed: true,
        explanation: why.trim().to_string(),
    })
}

/// The correction prompt's system prefix: available actions, drone
/// constraints, one worked example from the training pool, the rules.
pub fn correction_system(task: &BenchTask, example: Option<&flat::PoolEntry>) -> String {
    let m = &task.mission.manifest;
    let mut s = String::from(
        "Provide a recovery plan for the drone using the available actions.\nAvailable actions: ",
    );
    let acts: Vec<String> = m
        .application_nodes()
        .filter(|n| {
            matches!(
                n.kind,
                srdrone_bt::manifest::NodeKind::Action | srdrone_bt::manifest::NodeKind::Condition
            )
        })
        .map(|n| {
            let p = flat::arg_ports(m, &n.id);
            if p.is_empty() {
                format!("({})", n.id)
            } else {
                format!("({}, {})", n.id, p.join(", "))
            }
        })
        .collect();
    s.push_str(&acts.join(", "));
    s.push_str(
        "\nConstraints: the drone starts landed at its start point and must take off before any \
         motion; points are x;y;z in metres (NWU: x forward at the start, y left, z up); the plan \
         must end with (Land) or (HLand); detected positions can be passed on as {frame_exit}, \
         {frame_approach}, {frame_position}, {forward_obj_position}, {down_obj_position}, \
         {balloon_position}.\n",
    );
    if let Some(ex) = example {
        let plan: Vec<String> = ex
            .plan
            .iter()
            .enumerate()
            .map(|(i, sg)| {
                if sg.args.is_empty() {
                    format!("{}. ({})", i + 1, sg.node)
                } else {
                    format!("{}. ({}, {})", i + 1, sg.node, sg.args.join(", "))
                }
            })
            .collect();
        let cut = plan.len().saturating_sub(1).max(1).min(plan.len());
        s.push_str(&format!(
            "Example:\nTask: {}\nInitial plan:\n{}\nFailure reason: the plan stopped before completing the task.\nCorrection plan:\n{}\n",
            ex.instruction,
            plan[..cut].join("\n"),
            plan.join("\n")
        ));
    }
    s.push_str(
        "Rules: 1. Do not use if-statements or loops. 2. Only use the available actions. 3. Use \
         the same format as the example: one numbered action tuple per line.",
    );
    s
}

/// REFLECT (iterated over the attempt budget) with its own prompts.
pub fn reflect_episode(
    result: &mut EpisodeResult,
    task: &BenchTask,
    seed: u64,
    env: &EpisodeEnv<'_>,
    oracle: &dyn Fn(&FlightLog) -> srdrone_eval::OracleVerdict,
    mut xml: String,
    mut calls: Vec<CallRecord>,
) -> Result<(), BenchError> {
    let manifest = &task.mission.manifest;
    let example = flat::knn(env.pool, &task.mission.instruction, 1)
        .into_iter()
        .next();
    let mut exec = SimExecutor::new(task, seed);
    result.stop = "budget".into();
    for iteration in 0..=env.max_refinements {
        let log = match exec.fly(&xml, iteration) {
            Ok(l) => l,
            Err(e) => {
                result.stop = "flight_error".into();
                result.stop_detail = e;
                break;
            }
        };
        let o = oracle(&log);
        let j = match judge_flight(env, task, &log, &mut calls) {
            Ok(j) => j,
            Err(e) => {
                result.stop = "reasoner_error".into();
                result.stop_detail = e.to_string();
                break;
            }
        };
        result.flights.push(FlightSummary {
            iteration,
            oracle_success: o.success,
            oracle_reason: o.reason,
            judged_success: Some(!j.failed),
            explanation: j.explanation.clone(),
            flight_s: log
                .telemetry
                .last()
                .map(|s| s.t_us as f64 / 1e6)
                .unwrap_or(0.0),
        });
        result.last_plan = xml.clone();
        result.last_evidence = l1_captions(&log)
            .into_iter()
            .map(|(_, c)| c)
            .collect::<Vec<_>>()
            .join("\n");
        if !j.failed {
            result.stop = "judged_success".into();
            break;
        }
        if iteration == env.max_refinements {
            break;
        }
        let initial: Vec<String> = flat::completed_subgoals(manifest, &log)
            .iter()
            .enumerate()
            .map(|(i, s)| {
                if s.args.is_empty() {
                    format!("{}. ({})", i + 1, s.node)
                } else {
                    format!("{}. ({}, {})", i + 1, s.node, s.args.join(", "))
                }
            })
            .collect();
        let final_state = l1_captions(&log)
            .last()
            .map(|(_, c)| c.clone())
            .unwrap_or_default();
        let user = format!(
            "Task: {}\nScene: {}\nInitial plan:\n{}\nFailure reason: {}\nCurrent state: {final_state}\nSuccess state: {}\nCorrection plan:",
            task.mission.instruction.trim(),
            task.mission.briefing.trim().replace('\n', " "),
            initial.join("\n"),
            j.explanation,
            task.mission.instruction.trim()
        );
        let sampling = Sampling {
            frequency_penalty: Some(0.5),
            presence_penalty: Some(0.3),
            ..Sampling::default()
        };
        let text = match ask(
            env,
            "reflect.correction",
            &correction_system(task, example),
            user,
            sampling,
            &mut calls,
        ) {
            Ok(t) => t,
            Err(e) => {
                result.stop = "reasoner_error".into();
                result.stop_detail = e.to_string();
                break;
            }
        };
        let p = flat::parse_tuples(manifest, &text);
        match flat::compile(manifest, &p.subgoals).and_then(|x| {
            check_plan(&x, manifest)
                .map(|_| x)
                .map_err(|i| format!("{i:?}"))
        }) {
            Ok(x) => xml = x,
            Err(e) => {
                result.invalid_plans += 1;
                result.stop = "no_valid_modification".into();
                result.stop_detail = e;
                break;
            }
        }
    }
    result.usage = UsageTotals::of(calls.iter());
    Ok(())
}
