//! Every prompt template rendered for fixed requests and compared with the
//! golden files in `tests/golden/` (so reviewers can read and diff the
//! exact prompts). Regenerate with `SRDRONE_UPDATE_GOLDEN=1 cargo test -p
//! srdrone-reason --test prompts`.

mod fixtures;

use std::path::PathBuf;

use fixtures::*;
use srdrone_reason::prompt::{self, ChatMessage};
use srdrone_reason::*;

fn show(msgs: &[ChatMessage]) -> String {
    msgs.iter()
        .map(|m| format!("===== {} =====\n{}\n", m.role, m.content))
        .collect()
}

fn golden(name: &str, text: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    if std::env::var_os("SRDRONE_UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, text).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (run with SRDRONE_UPDATE_GOLDEN=1)", path.display()));
    if want != text {
        let line = want
            .lines()
            .zip(text.lines())
            .position(|(a, b)| a != b)
            .map(|i| i + 1)
            .unwrap_or(want.lines().count().min(text.lines().count()) + 1);
        panic!(
            "{} differs from the rendered prompt at line {line}; rerun with SRDRONE_UPDATE_GOLDEN=1 and review the diff",
            path.display()
        );
    }
}

#[test]
fn plan_prompts() {
    let mut req = plan_request();
    golden(
        "plan.txt",
        &show(&prompt::plan_messages(&req, false).unwrap()),
    );
    req.previous.push(PlanAttempt {
        xml: tree("<Hover/>"),
        issues: vec![
            ValidationIssue::new("unknown_node", "node `Hover` is not in the manifest")
                .at("MainTree/Sequence[0]/Hover[0]")
                .on_line(3),
        ],
    });
    let msgs = prompt::plan_messages(&req, true).unwrap();
    assert_eq!(msgs.len(), 4);
    golden("plan_repair_json_mode.txt", &show(&msgs));
}

#[test]
fn example_nodes_missing_from_a_profile_are_flagged() {
    let mut req = plan_request();
    req.manifest
        .nodes
        .retain(|n| n.id != "ForwardDetectFrame" && n.id != "RetryUntilSuccessful");
    let system = &prompt::plan_messages(&req, false).unwrap()[0].content;
    assert!(
        system.contains("This drone lacks RetryUntilSuccessful, ForwardDetectFrame"),
        "{system}"
    );
    assert!(!system.contains("- ForwardDetectFrame (action)"));
    assert!(prompt::example_missing(&manifest()).is_empty());
}

#[test]
fn judge_prompts_per_evaluator() {
    let mut texts = Vec::new();
    for ev in [
        EvaluatorKind::Continuous,
        EvaluatorKind::FinalState,
        EvaluatorKind::RawStream,
    ] {
        let mut req = judge_request();
        req.evaluator = ev;
        let text = show(&prompt::judge_messages(&req, false).unwrap());
        golden(&format!("judge_{}.txt", ev.as_str()), &text);
        texts.push(text);
    }
    assert!(texts[0].contains("## Semantic trajectory"));
    assert!(texts[1].contains("final state and last observation only"));
    assert!(texts[2].contains("as a table"));
}

#[test]
fn analyze_prompt() {
    let req = AnalyzeRequest {
        instruction: "Fly through the frame".into(),
        briefing: "A frame stands 3 m ahead.".into(),
        tree_xml: tree("<Land/>"),
        verdict: serde_json::from_value(verdict_json()).unwrap(),
        evidence: judge_request().evidence,
        node_paths: judge_request().node_paths,
    };
    let text = show(&prompt::analyze_messages(&req, false).unwrap());
    assert!(
        text.contains("Action layer (`action`, α)")
            && text.contains("Mission layer (`mission`, Π)")
    );
    golden("analyze.txt", &text);
}

#[test]
fn modify_prompts_hierarchical_and_ablation() {
    let req = modify_request();
    let text = show(&prompt::modify_messages(&req, false).unwrap());
    assert!(text.contains("⟨layer, OPERATION, RATIONALE⟩"));
    assert!(text.contains("- `wrap`:") && !text.contains("- `remove_node`:"));
    golden("modify_hierarchical.txt", &text);

    let mut ablation = modify_request();
    ablation.diagnosis = Diagnosis::ExplanationOnly {
        explanation: "The drone collided with the frame.".into(),
    };
    ablation.strategy.allowed_nodes = vec!["RetryUntilSuccessful".into(), "MoveForward".into()];
    ablation.previous.push(ModifyAttempt {
        modification: Modification::default(),
        issues: vec![ValidationIssue::new(
            "no_edits",
            "the modification has no edits",
        )],
    });
    let msgs = prompt::modify_messages(&ablation, true).unwrap();
    let text = show(&msgs);
    assert!(text.contains("## Why the flight failed") && !text.contains("Flaws found by layer"));
    assert!(
        !text.contains("- Land (action)"),
        "only allowed nodes are documented"
    );
    assert_eq!(msgs.len(), 4);
    golden("modify_explanation_only_repair.txt", &text);
}

#[test]
fn experience_snapshots_are_shown_indented() {
    let mut req = plan_request();
    req.experiences[0].snapshot = Some(tree("<Land/>"));
    let user = &prompt::plan_messages(&req, false).unwrap()[1].content;
    assert!(
        user.contains(
            "   The plan it was learned on:\n   <root BTCPP_format=\"4\">\n     <BehaviorTree"
        ),
        "{user}"
    );
}
