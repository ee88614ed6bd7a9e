//! The offline reasoner through the `Reasoner` trait: a failing flight is
//! judged, analysed and repaired with edits that apply to the tree.

use srdrone_bt::edit::{apply_all, node_paths};
use srdrone_bt::parse::parse_str;
use srdrone_offline::fixtures::reference_manifest;
use srdrone_offline::{OfflineReasoner, MODEL_NAME};
use srdrone_reason::{
    AnalyzeRequest, Diagnosis, EvaluatorKind, JudgeRequest, ModifyRequest, PlanRequest, Reasoner,
    ReasonerError, ReasonerKind, StrategySpace,
};

const BRIEF: &str = "The drone starts landed at (0, 0, 0) facing +x.\nThe target point is at (4, 1). A no-fly zone covers x from 1 to 2 m and y from 0 to 3 m.";

fn plan_req(instruction: &str, briefing: &str) -> PlanRequest {
    PlanRequest {
        instruction: instruction.into(),
        briefing: briefing.into(),
        manifest: reference_manifest(),
        experiences: vec![],
        profile: "indoor-px4".into(),
        notes: String::new(),
        previous: vec![],
    }
}

#[test]
fn labelled_offline_and_declines_unreadable_missions() {
    let r = OfflineReasoner::new();
    assert_eq!(r.info().label, MODEL_NAME);
    assert_eq!(r.info().kind, ReasonerKind::Offline);
    match r.plan(&plan_req("Bake a cake", "")) {
        Err(ReasonerError::Declined { reason, .. }) => {
            assert!(reason.starts_with("cannot plan:"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    let p = r
        .plan(&plan_req(
            "Avoid No-Fly zones and proceed to the target point",
            BRIEF,
        ))
        .unwrap();
    assert_eq!(p.record.model, MODEL_NAME);
    assert!(p.value.xml.contains("Detour corner"));
}

#[test]
fn judge_analyze_modify_round_trip() {
    let r = OfflineReasoner::new();
    // A tree that flies straight through the zone (as a flawed LLM plan would).
    let tree = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
        <TakeOff takeoff_target="0;0;1.5"/><FlyToCoordinates coordinates="4;1;1.5"/><Land/></Sequence></BehaviorTree></root>"#;
    let doc = parse_str(tree).unwrap();
    let paths = node_paths(&doc);
    let evidence = "0. Initial state: landed at NWU(0.00, 0.00, 0.00).\n\
        1. During [0.0 s, 3.0 s]: The drone TakeOff (MainTree/Sequence[0]/TakeOff[0]) up 1.50 m to NWU(0.00, 0.00, 1.50).\n\
        2. During [3.0 s, 9.0 s]: The drone FlyToCoordinates (MainTree/Sequence[0]/FlyToCoordinates[1]) forward 4.12 m to NWU(4.00, 1.00, 1.50) and entered no-fly zone nfz-1 at NWU(1.00, 0.25, 1.50).\n";
    let instruction = "Avoid No-Fly zones and proceed to the target point";
    let v = r
        .judge(&JudgeRequest {
            evaluator: EvaluatorKind::Continuous,
            instruction: instruction.into(),
            briefing: BRIEF.into(),
            tree_xml: tree.into(),
            evidence: evidence.into(),
            evidence_json: None,
            node_paths: paths.clone(),
        })
        .unwrap()
        .value;
    assert!(!v.success);
    assert_eq!(
        v.failing_node.as_deref(),
        Some("MainTree/Sequence[0]/FlyToCoordinates[1]")
    );
    assert_eq!(v.evidence_line, Some(3));
    let flaws = r
        .analyze(&AnalyzeRequest {
            instruction: instruction.into(),
            briefing: BRIEF.into(),
            tree_xml: tree.into(),
            verdict: v.clone(),
            evidence: evidence.into(),
            node_paths: paths.clone(),
        })
        .unwrap()
        .value;
    assert!(!flaws.items.is_empty());
    let m = r
        .modify(&ModifyRequest {
            instruction: instruction.into(),
            tree_xml: tree.into(),
            diagnosis: Diagnosis::Hierarchical { flaws, verdict: v },
            strategy: StrategySpace::full(reference_manifest()),
            experiences: vec![],
            node_paths: paths,
            previous: vec![],
        })
        .unwrap()
        .value;
    let edits: Vec<_> = m.edits().cloned().collect();
    let fixed = apply_all(&doc, &edits, &reference_manifest()).unwrap();
    assert_eq!(fixed.trees[0].root.children.len(), 5);
    // The explanation-only ablation has no data to compute a detour from.
    let r2 = r.modify(&ModifyRequest {
        instruction: instruction.into(),
        tree_xml: tree.into(),
        diagnosis: Diagnosis::ExplanationOnly {
            explanation: "The drone entered a no-fly zone".into(),
        },
        strategy: StrategySpace::full(reference_manifest()),
        experiences: vec![],
        node_paths: vec![],
        previous: vec![],
    });
    assert!(matches!(r2, Err(ReasonerError::Declined { .. })));
}
