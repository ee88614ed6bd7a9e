//! The refinement loop with a scripted reasoner and a fake executor: the
//! control flow of retrieve → plan → fly → judge → analyze → modify → fly.

use srdrone_bt::edit::EditOp;
use srdrone_bt::manifest::{NodeKind, NodeModel, PortDirection, PortModel};
use srdrone_bt::Factory;
use srdrone_eval::OracleVerdict;
use srdrone_msg::{
    ActionRecord, ActionStatus, FlightHeader, FlightLog, Pose, FLIGHT_LOG_SCHEMA_VERSION,
};
use srdrone_reason::{
    Experience, Flaw, Flaws, Layer, Modification, PlanReply, Role, Scripted, ScriptedReasoner,
    Verdict,
};
use srdrone_refine::experience::ExperienceBase;
use srdrone_refine::{run_loop, FlightExecutor, LoopConfig, LoopContext, Mission, StopReason};

fn manifest() -> srdrone_bt::manifest::Manifest {
    let mut m = Factory::new().manifest();
    m.nodes.push(NodeModel {
        id: "FlyTo".into(),
        kind: NodeKind::Action,
        description: "fly to a point".into(),
        ports: vec![PortModel {
            name: "x".into(),
            direction: PortDirection::Input,
            type_name: "double".into(),
            description: "x, m".into(),
            default: None,
            unit: Some("m".into()),
            range: Some((-5.0, 6.0)),
            format: None,
        }],
        builtin: false,
    });
    m
}

fn mission() -> Mission {
    Mission {
        task_id: Some("T99".into()),
        instruction: "Fly to x = 2".into(),
        briefing: "target at x = 2".into(),
        scene_kind: "none".into(),
        profile: "test".into(),
        manifest: manifest(),
    }
}

const PLAN: &str = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence><FlyTo x="1"/></Sequence></BehaviorTree></root>"#;

/// "Flies" by reading the plan's x and reporting an action that ends there.
struct FakeExec {
    flown: Vec<String>,
}

impl FlightExecutor for FakeExec {
    fn fly(&mut self, plan_xml: &str, _iteration: u32) -> Result<FlightLog, String> {
        self.flown.push(plan_xml.to_string());
        let x: f64 = plan_xml
            .split("x=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .and_then(|s| s.parse().ok())
            .ok_or("no x")?;
        let mut log = FlightLog::new(FlightHeader {
            schema_version: FLIGHT_LOG_SCHEMA_VERSION,
            task_id: Some("T99".into()),
            instruction: Some("Fly to x = 2".into()),
            seed: 0,
            plan_xml: plan_xml.to_string(),
            profile: "test".into(),
            vehicle: "fake".into(),
            envelope: "monitor".into(),
            start: Default::default(),
            briefing: Default::default(),
            world: Default::default(),
            telemetry_period_us: 20_000,
        });
        log.actions.push(ActionRecord {
            t_start_us: 0,
            t_end_us: 1_000_000,
            uid: 2,
            path: "MainTree/Sequence[0]/FlyTo[0]".into(),
            node_id: "FlyTo".into(),
            ports: [("x".to_string(), x.to_string())].into(),
            status: ActionStatus::Success,
            pose: Pose {
                position: srdrone_msg::Vec3::new(x, 0.0, 1.0),
                yaw_deg: 0.0,
            },
            start_pose: Pose::default(),
            failure: None,
            observations: vec![],
        });
        Ok(log)
    }
}

fn verdict(success: bool) -> Verdict {
    Verdict {
        success,
        explanation: if success {
            "reached".into()
        } else {
            "stopped short at x = 1".into()
        },
        failing_node: (!success).then(|| "MainTree/Sequence[0]/FlyTo[0]".to_string()),
        layer: (!success).then_some(Layer::Action),
        confidence: 0.9,
        evidence_line: None,
    }
}

fn set_x(v: &str) -> Modification {
    Modification {
        experiences: vec![Experience {
            layer: Layer::Action,
            operation: format!("Set FlyTo x to {v}"),
            rationale: "the target is at x = 2".into(),
            edits: vec![EditOp::SetPort {
                path: "MainTree/Sequence[0]/FlyTo[0]".into(),
                port: "x".into(),
                value: v.into(),
            }],
        }],
    }
}

fn oracle(log: &FlightLog) -> OracleVerdict {
    let x = log.actions.last().map(|a| a.pose.position.x).unwrap_or(0.0);
    OracleVerdict {
        success: (x - 2.0).abs() < 0.1,
        reason: format!("x = {x}"),
        criteria: vec![],
    }
}

#[test]
fn failed_flight_is_repaired_and_the_experience_is_kept() {
    let reasoner = ScriptedReasoner::new([
        Scripted::Plan(PlanReply {
            xml: PLAN.into(),
            rationale: String::new(),
        }),
        Scripted::Judge(verdict(false)),
        Scripted::Analyze(Flaws {
            items: vec![Flaw {
                layer: Layer::Action,
                node_path: Some("MainTree/Sequence[0]/FlyTo[0]".into()),
                description: "wrong target".into(),
            }],
        }),
        // First modification leaves the action space (x out of range): repaired.
        Scripted::Modify(set_x("60")),
        Scripted::Modify(set_x("2")),
        Scripted::Judge(verdict(true)),
    ]);
    let mut exec = FakeExec { flown: vec![] };
    let mut db = ExperienceBase::open_in_memory().unwrap();
    let report = run_loop(
        "run-a",
        1,
        &mission(),
        &LoopConfig::default(),
        LoopContext {
            reasoner: &reasoner,
            executor: &mut exec,
            oracle: Some(&oracle),
            experience: Some(&mut db),
            embedder: None,
            on_iteration: None,
        },
    )
    .unwrap();
    assert_eq!(report.stop, StopReason::JudgedSuccess);
    assert_eq!(report.iterations.len(), 2);
    assert!(report.success());
    assert_eq!(report.first_oracle_success(), Some(1));
    assert_eq!(exec.flown.len(), 2);
    assert!(exec.flown[1].contains("x=\"2\""), "{}", exec.flown[1]);
    let it0 = &report.iterations[0];
    assert_eq!(it0.rejected.len(), 0);
    assert_eq!(
        report.iterations[1].rejected.len(),
        1,
        "the out-of-range edit was rejected"
    );
    assert!(!report.iterations[1].diff.is_empty());
    // One experience stored and validated by the improved next flight.
    let exps = db.list(Some("run-a")).unwrap();
    assert_eq!(exps.len(), 1);
    assert_eq!(exps[0].improved, Some(true));
    assert_eq!(exps[0].data.layer, "action");
    assert_eq!(db.iterations("run-a").unwrap().len(), 2);
    assert_eq!(db.runs().unwrap()[0].status, "success");
    // Plan, judge, analyze, modify ×2, judge.
    assert_eq!(report.calls.len(), 6);
}

#[test]
fn budget_and_no_hier_ablation() {
    let mut script = vec![Scripted::Plan(PlanReply {
        xml: PLAN.into(),
        rationale: String::new(),
    })];
    for _ in 0..2 {
        script.push(Scripted::Judge(verdict(false)));
        script.push(Scripted::Modify(set_x("1.5")));
    }
    script.push(Scripted::Judge(verdict(false)));
    let reasoner = ScriptedReasoner::new(script);
    let mut exec = FakeExec { flown: vec![] };
    let cfg = LoopConfig {
        max_refinements: 2,
        hierarchical: false,
        ..LoopConfig::default()
    };
    let report = run_loop(
        "run-b",
        1,
        &mission(),
        &cfg,
        LoopContext {
            reasoner: &reasoner,
            executor: &mut exec,
            oracle: Some(&oracle),
            experience: None,
            embedder: None,
            on_iteration: None,
        },
    )
    .unwrap();
    assert_eq!(report.stop, StopReason::Budget);
    assert_eq!(report.iterations.len(), 3);
    assert!(!report.success());
    // No analyze call was made in the ablation.
    assert!(reasoner
        .received()
        .iter()
        .all(|r| !matches!(r, srdrone_reason::Received::Analyze(_))));
}

#[test]
fn reasoner_failure_ends_the_run_with_a_report() {
    let reasoner = ScriptedReasoner::new([
        Scripted::Plan(PlanReply {
            xml: PLAN.into(),
            rationale: String::new(),
        }),
        Scripted::Judge(verdict(false)),
        Scripted::Fail(Role::Analyze, "provider down".into()),
    ]);
    let mut exec = FakeExec { flown: vec![] };
    let mut db = ExperienceBase::open_in_memory().unwrap();
    let report = run_loop(
        "run-c",
        1,
        &mission(),
        &LoopConfig::default(),
        LoopContext {
            reasoner: &reasoner,
            executor: &mut exec,
            oracle: None,
            experience: Some(&mut db),
            embedder: None,
            on_iteration: None,
        },
    )
    .unwrap();
    assert_eq!(report.stop, StopReason::ReasonerError);
    assert!(
        report.stop_detail.contains("provider down"),
        "{}",
        report.stop_detail
    );
    assert_eq!(report.iterations.len(), 1);
    assert_eq!(db.runs().unwrap()[0].status, "error");
    assert_eq!(db.iterations("run-c").unwrap().len(), 1);
}

#[test]
fn invalid_plans_are_repaired_then_given_up() {
    let bad =
        r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Fly x="1"/></BehaviorTree></root>"#;
    let reasoner = ScriptedReasoner::new([
        Scripted::Plan(PlanReply {
            xml: bad.into(),
            rationale: String::new(),
        }),
        Scripted::Plan(PlanReply {
            xml: "not xml".into(),
            rationale: String::new(),
        }),
        Scripted::Plan(PlanReply {
            xml: bad.into(),
            rationale: String::new(),
        }),
    ]);
    let mut exec = FakeExec { flown: vec![] };
    let report = run_loop(
        "run-d",
        1,
        &mission(),
        &LoopConfig::default(),
        LoopContext {
            reasoner: &reasoner,
            executor: &mut exec,
            oracle: None,
            experience: None,
            embedder: None,
            on_iteration: None,
        },
    )
    .unwrap();
    assert_eq!(report.stop, StopReason::NoValidPlan);
    assert_eq!(report.invalid_plans, 3);
    assert!(exec.flown.is_empty(), "an invalid plan never flies");
    // The repair request carried the validator's issues.
    let rec = reasoner.received();
    assert_eq!(rec.len(), 3);
    match &rec[1] {
        srdrone_reason::Received::Plan(p) => assert_eq!(p.previous.len(), 1),
        other => panic!("expected a plan request, got {other:?}"),
    }
}

#[test]
fn a_given_plan_is_flown_first_and_refined() {
    // No Plan step: the reasoner is never asked to plan.
    let reasoner = ScriptedReasoner::new([
        Scripted::Judge(verdict(false)),
        Scripted::Analyze(Flaws {
            items: vec![Flaw {
                layer: Layer::Action,
                node_path: Some("MainTree/Sequence[0]/FlyTo[0]".into()),
                description: "wrong target".into(),
            }],
        }),
        Scripted::Modify(set_x("2")),
        Scripted::Judge(verdict(true)),
    ]);
    let mut exec = FakeExec { flown: vec![] };
    let cfg = LoopConfig {
        initial_plan: Some(PLAN.replace("x=\"1\"", "x=\"-3\"")),
        ..LoopConfig::default()
    };
    let report = run_loop(
        "run-e",
        1,
        &mission(),
        &cfg,
        LoopContext {
            reasoner: &reasoner,
            executor: &mut exec,
            oracle: Some(&oracle),
            experience: None,
            embedder: None,
            on_iteration: None,
        },
    )
    .unwrap();
    assert!(report.from_given_plan);
    assert_eq!(report.stop, StopReason::JudgedSuccess);
    assert!(exec.flown[0].contains("x=\"-3\""), "{}", exec.flown[0]);
    assert!(exec.flown[1].contains("x=\"2\""), "{}", exec.flown[1]);
    assert!(reasoner
        .received()
        .iter()
        .all(|r| !matches!(r, srdrone_reason::Received::Plan(_))));
    assert_eq!(report.first_oracle_success(), Some(1));
}

#[test]
fn an_invalid_given_plan_ends_the_run_with_the_issues() {
    let reasoner = ScriptedReasoner::new([]);
    let mut exec = FakeExec { flown: vec![] };
    let cfg = LoopConfig {
        // Out of the port's range (-5, 6).
        initial_plan: Some(PLAN.replace("x=\"1\"", "x=\"60\"")),
        ..LoopConfig::default()
    };
    let report = run_loop(
        "run-f",
        1,
        &mission(),
        &cfg,
        LoopContext {
            reasoner: &reasoner,
            executor: &mut exec,
            oracle: None,
            experience: None,
            embedder: None,
            on_iteration: None,
        },
    )
    .unwrap();
    assert_eq!(report.stop, StopReason::NoValidPlan);
    assert!(
        report.stop_detail.contains("given initial plan is invalid"),
        "{}",
        report.stop_detail
    );
    assert!(exec.flown.is_empty());
    assert!(report.iterations.is_empty());
}

#[test]
fn a_reasoner_that_always_fails_ends_every_stage_with_a_report() {
    // Fails at planning, judging and modifying: each ends with a report.
    for (script, stop) in [
        (
            vec![Scripted::Fail(Role::Plan, "quota exceeded".into())],
            StopReason::ReasonerError,
        ),
        (
            vec![
                Scripted::Plan(PlanReply {
                    xml: PLAN.into(),
                    rationale: String::new(),
                }),
                Scripted::Fail(Role::Judge, "timeout".into()),
            ],
            StopReason::ReasonerError,
        ),
        (
            vec![
                Scripted::Plan(PlanReply {
                    xml: PLAN.into(),
                    rationale: String::new(),
                }),
                Scripted::Judge(verdict(false)),
                Scripted::Analyze(Flaws { items: vec![] }),
                Scripted::Fail(Role::Modify, "garbled reply".into()),
            ],
            StopReason::NoValidModification,
        ),
    ] {
        let reasoner = ScriptedReasoner::new(script);
        let mut exec = FakeExec { flown: vec![] };
        let mut db = ExperienceBase::open_in_memory().unwrap();
        let report = run_loop(
            "run-g",
            1,
            &mission(),
            &LoopConfig::default(),
            LoopContext {
                reasoner: &reasoner,
                executor: &mut exec,
                oracle: None,
                experience: Some(&mut db),
                embedder: None,
                on_iteration: None,
            },
        )
        .unwrap();
        assert_eq!(report.stop, stop, "{}", report.stop_detail);
        assert!(!report.stop_detail.is_empty());
        assert_ne!(db.runs().unwrap()[0].status, "running");
    }
}
