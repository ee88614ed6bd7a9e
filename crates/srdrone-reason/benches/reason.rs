//! Overhead of the LLM reasoner itself (no network): prompt rendering,
//! reply extraction and validation. `cargo bench -p srdrone-reason`.

use std::sync::Mutex;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use serde_json::json;
use srdrone_bt::manifest::{Manifest, NodeKind, NodeModel, PortDirection, PortModel};
use srdrone_reason::*;

fn manifest(n: usize) -> Manifest {
    Manifest {
        nodes: (0..n)
            .map(|i| NodeModel {
                id: format!("Node{i}"),
                kind: if i % 5 == 0 {
                    NodeKind::Control
                } else {
                    NodeKind::Action
                },
                description: "moves the drone by a distance in the body frame".into(),
                ports: (0..3)
                    .map(|p| PortModel {
                        name: format!("port{p}"),
                        direction: PortDirection::Input,
                        type_name: "Position3D".into(),
                        description: "target position".into(),
                        default: None,
                        unit: Some("m".into()),
                        range: Some((-50.0, 50.0)),
                        format: Some("x;y;z".into()),
                    })
                    .collect(),
                builtin: i % 5 == 0,
            })
            .collect(),
    }
}

fn plan_request() -> PlanRequest {
    PlanRequest {
        instruction: "Take off, find the red balloon, fly through the frame and land on the H"
            .into(),
        briefing: "A frame stands 3 m ahead; a no-fly zone covers x 1..2, y 0..3.".into(),
        manifest: manifest(40),
        experiences: vec![],
        profile: "sim".into(),
        notes: String::new(),
        previous: vec![],
    }
}

struct Canned(Mutex<String>);

impl ChatBackend for Canned {
    fn chat(&self, _: Role, _: &ChatRequest) -> Result<ChatReply, ReasonerError> {
        Ok(ChatReply {
            text: self.0.lock().unwrap().clone(),
            finish_reason: Some("stop".into()),
            usage: Some(Usage {
                prompt_tokens: 1000,
                completion_tokens: 100,
            }),
            latency_ms: 0,
            retries: 0,
        })
    }
}

fn benches(c: &mut Criterion) {
    let req = plan_request();
    c.bench_function("render plan prompt (40 nodes)", |b| {
        b.iter(|| prompt::plan_messages(&req, false).unwrap())
    });
    let verdict = json!({"success": false, "explanation": "collided with the frame on line 7",
        "failing_node": null, "layer": "action", "confidence": 0.8, "evidence_line": 7});
    let reply = format!(
        "Here is my verdict.\n```json\n{verdict}\n```\n{}",
        "Some prose. ".repeat(300)
    );
    c.bench_function("extract JSON from a 4 KB reply", |b| {
        b.iter(|| extract_json(&reply).unwrap())
    });
    let judge = JudgeRequest {
        evaluator: EvaluatorKind::Continuous,
        instruction: "Fly through the frame".into(),
        briefing: String::new(),
        tree_xml:
            "<root BTCPP_format=\"4\"><BehaviorTree ID=\"MainTree\"><Land/></BehaviorTree></root>"
                .into(),
        evidence: (1..=40)
            .map(|i| format!("{i}. During [t{i}, t{}]: MoveForward 1 m\n", i + 1))
            .collect(),
        evidence_json: None,
        node_paths: vec![],
    };
    let r = LlmReasoner::new(
        LlmConfig::new("bench", "m"),
        Box::new(Canned(Mutex::new(reply))),
    );
    c.bench_function("judge call overhead (render + extract + validate)", |b| {
        b.iter(|| r.judge(&judge).unwrap())
    });
}

criterion_group! {
    name = reason;
    config = Criterion::default().measurement_time(Duration::from_secs(2)).sample_size(20);
    targets = benches
}
criterion_main!(reason);
