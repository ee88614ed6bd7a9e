//! The scripted test double and the edit repair loop.

mod fixtures;

use fixtures::*;
use srdrone_bt::edit::EditOp;
use srdrone_reason::*;

fn verdict() -> Verdict {
    serde_json::from_value(verdict_json()).unwrap()
}

#[test]
fn scripted_replays_in_order_and_keeps_requests() {
    let r = ScriptedReasoner::new([
        Scripted::Judge(verdict()),
        Scripted::Analyze(Flaws::default()),
        Scripted::Decline(Role::Plan, "instruction not understood".into()),
    ])
    .with_tokens_per_call(7);
    let v = r.judge(&judge_request()).unwrap();
    assert_eq!(v.value, verdict());
    assert_eq!(v.record.prompt_tokens, 7);
    // Wrong role: a clear error, the reply stays queued.
    let e = r.judge(&judge_request()).unwrap_err();
    assert!(
        e.to_string().contains("next scripted reply is for analyze"),
        "{e}"
    );
    assert_eq!(r.remaining(), 2);
    let req = AnalyzeRequest {
        instruction: "x".into(),
        briefing: String::new(),
        tree_xml: tree("<Land/>"),
        verdict: verdict(),
        evidence: String::new(),
        node_paths: vec![],
    };
    assert!(r.analyze(&req).unwrap().value.items.is_empty());
    let e = r.plan(&plan_request()).unwrap_err();
    assert_eq!(e.to_string(), "cannot plan: instruction not understood");
    let e = r.plan(&plan_request()).unwrap_err();
    assert!(e
        .to_string()
        .contains("no scripted reply left for a plan call"));
    assert_eq!(r.received().len(), 5);
    assert!(
        matches!(&r.received()[0], Received::Judge(j) if j.evaluator == EvaluatorKind::Continuous)
    );
    // No free completion from a double that has none scripted.
    assert!(matches!(r.info().kind, ReasonerKind::Scripted));
}

fn modification(decorator: &str) -> Modification {
    Modification {
        experiences: vec![Experience {
            layer: Layer::Logic,
            operation: format!("Wrap ForwardDetectFrame in {decorator}"),
            rationale: "retry the detection".into(),
            edits: vec![EditOp::Wrap {
                path: "MainTree/Sequence[0]/ForwardDetectFrame[0]".into(),
                decorator: decorator.into(),
                ports: [("num_attempts".to_string(), "5".to_string())].into(),
            }],
        }],
    }
}

#[test]
fn modify_with_repair_feeds_rejections_back() {
    let r = ScriptedReasoner::new([
        Scripted::Modify(modification("Retry")),
        Scripted::Modify(modification("RetryUntilSuccessful")),
    ]);
    let validator = |m: &Modification| -> Result<(), Vec<ValidationIssue>> {
        match m.edits().next() {
            Some(EditOp::Wrap {
                decorator, path, ..
            }) if decorator != "RetryUntilSuccessful" => Err(vec![ValidationIssue::new(
                "unknown_node",
                format!("no decorator `{decorator}`"),
            )
            .at(path.clone())]),
            _ => Ok(()),
        }
    };
    let out = modify_with_repair(&r, &modify_request(), &validator, MAX_REPAIRS).unwrap();
    assert_eq!(out.attempts(), 2);
    assert_eq!(out.rejected[0][0].code, "unknown_node");
    let got = r.received();
    let Received::Modify(second) = &got[1] else {
        panic!()
    };
    assert_eq!(second.previous.len(), 1);
    assert_eq!(second.previous[0].modification, modification("Retry"));

    // A validator that rejects without details still tells the reasoner.
    let r = ScriptedReasoner::new((0..3).map(|_| Scripted::Modify(modification("X"))));
    let err =
        modify_with_repair(&r, &modify_request(), &|_: &Modification| Err(vec![]), 2).unwrap_err();
    assert_eq!(err.records.len(), 3);
    assert!(err.to_string().contains("rejected"), "{err}");
    // Zero repairs allowed: one attempt only.
    let r = ScriptedReasoner::new([Scripted::Modify(modification("X"))]);
    let err =
        modify_with_repair(&r, &modify_request(), &|_: &Modification| Err(vec![]), 0).unwrap_err();
    assert_eq!(err.records.len(), 1);
}

#[test]
fn provider_failure_mid_repair_keeps_the_records() {
    let r = ScriptedReasoner::new([
        Scripted::Plan(PlanReply {
            xml: tree("<Hover/>"),
            rationale: String::new(),
        }),
        Scripted::Fail(Role::Plan, "provider down".into()),
    ]);
    let err = plan_with_repair(
        &r,
        &plan_request(),
        &|_: &str| Err(vec![ValidationIssue::new("bad", "bad")]),
        2,
    )
    .unwrap_err();
    assert_eq!(err.records.len(), 1, "the first attempt is still counted");
    assert!(matches!(err.error, ReasonerError::Provider { .. }));
}

#[test]
fn boxed_and_shared_reasoners_and_totals() {
    let r: std::sync::Arc<dyn Reasoner> = std::sync::Arc::new(
        ScriptedReasoner::new([Scripted::Judge(verdict()), Scripted::Judge(verdict())])
            .with_tokens_per_call(10),
    );
    let boxed: Box<dyn Reasoner> = Box::new(r.clone());
    let a = r.judge(&judge_request()).unwrap();
    let b = boxed.judge(&judge_request()).unwrap();
    let t = UsageTotals::of([&a.record, &b.record]);
    assert_eq!((t.calls, t.prompt_tokens, t.completion_tokens), (2, 20, 20));
    assert_eq!(t.cost_estimate_usd, Some(0.0));
    let mut unpriced = a.record.clone();
    unpriced.cost_estimate_usd = None;
    assert_eq!(
        UsageTotals::of([&a.record, &unpriced]).cost_estimate_usd,
        None
    );
}

#[test]
fn failed_llm_calls_keep_their_usage_in_the_repair_records() {
    use std::sync::Mutex;
    // Two unusable replies, then the provider fails: the 2 spent attempts
    // still reach the repair loop's records.
    struct Flaky(Mutex<u32>);
    impl ChatBackend for Flaky {
        fn chat(&self, role: Role, _: &ChatRequest) -> Result<ChatReply, ReasonerError> {
            let mut n = self.0.lock().unwrap();
            *n += 1;
            if *n <= 2 {
                Ok(ChatReply {
                    text: "no idea".into(),
                    finish_reason: None,
                    usage: Some(Usage {
                        prompt_tokens: 50,
                        completion_tokens: 5,
                    }),
                    latency_ms: 3,
                    retries: 0,
                })
            } else {
                Err(ReasonerError::Provider {
                    role,
                    endpoint: "test".into(),
                    attempts: 5,
                    status: Some(503),
                    message: "down".into(),
                    spent: None,
                })
            }
        }
    }
    let r = LlmReasoner::new(LlmConfig::new("t", "m"), Box::new(Flaky(Mutex::new(0))));
    let err = plan_with_repair(&r, &plan_request(), &|_: &str| Ok(()), 2).unwrap_err();
    assert!(matches!(
        err.error,
        ReasonerError::Provider {
            status: Some(503),
            ..
        }
    ));
    assert_eq!(err.records.len(), 1);
    assert_eq!(err.records[0].prompt_tokens, 100);
    assert_eq!(err.records[0].attempts, 3);
}
