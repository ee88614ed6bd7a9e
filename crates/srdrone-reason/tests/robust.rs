//! Any reply bytes give a typed error or a value, never a panic: seeded
//! random and mutated replies through every role of the LLM reasoner over an
//! in-memory backend, and through the body parser.

mod fixtures;

use std::sync::Mutex;

use fixtures::*;
use serde_json::json;
use srdrone_reason::*;

/// Answers every request with the next text from a list.
struct Canned(Mutex<Vec<String>>);

impl ChatBackend for Canned {
    fn chat(&self, _role: Role, _req: &ChatRequest) -> Result<ChatReply, ReasonerError> {
        let text = self.0.lock().unwrap().pop().unwrap_or_default();
        Ok(ChatReply {
            text,
            finish_reason: None,
            usage: None,
            latency_ms: 1,
            retries: 0,
        })
    }
}

fn splitmix(s: &mut u64) -> u64 {
    *s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *s;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn seeds() -> Vec<String> {
    let edit = json!({"op": "insert_child", "parent": "MainTree/Sequence[0]", "index": 1,
        "xml": "<MoveForward MoveForward_distance=\"1\"/>"});
    vec![
        verdict_json().to_string(),
        json!({"rationale": "r", "xml": tree("<Land/>")}).to_string(),
        json!({"items": [{"layer": "logic", "node_path": null, "description": "d"}]}).to_string(),
        json!({"experiences": [{"layer": "action", "operation": "o", "rationale": "r", "edits": [edit]}]}).to_string(),
        format!("```json\n{}\n```", verdict_json()),
        "<root><BehaviorTree ID=\"MainTree\"><Land/></BehaviorTree></root>".into(),
    ]
}

fn mutate(text: &str, rng: &mut u64) -> String {
    let mut bytes = text.as_bytes().to_vec();
    let n = 1 + (splitmix(rng) % 6) as usize;
    for _ in 0..n {
        if bytes.is_empty() {
            break;
        }
        let i = (splitmix(rng) as usize) % bytes.len();
        match splitmix(rng) % 4 {
            0 => bytes[i] = (splitmix(rng) % 256) as u8,
            1 => bytes.truncate(i),
            2 => {
                bytes.remove(i);
            }
            _ => bytes.insert(i, b"{}[]\",:\\<>`"[(splitmix(rng) % 11) as usize]),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

#[test]
fn random_replies_never_panic() {
    let mut rng = 42u64;
    let mut texts = Vec::new();
    for s in seeds() {
        for _ in 0..150 {
            texts.push(mutate(&s, &mut rng));
        }
    }
    for _ in 0..100 {
        let len = (splitmix(&mut rng) % 200) as usize;
        let raw: Vec<u8> = (0..len).map(|_| (splitmix(&mut rng) % 256) as u8).collect();
        texts.push(String::from_utf8_lossy(&raw).into_owned());
    }
    let mut ok = 0;
    for t in &texts {
        let _ = extract_json(t);
        let _ = extract_xml(t);
        let _ = parse_completion(t);
        let mut config = LlmConfig::new("canned", "m");
        config.max_repairs = 0;
        let r = LlmReasoner::new(config, Box::new(Canned(Mutex::new(vec![t.clone(); 5]))));
        let results = [
            r.plan(&plan_request()).is_ok(),
            r.judge(&judge_request()).is_ok(),
            r.modify(&modify_request()).is_ok(),
            r.complete(&CompleteRequest {
                purpose: "x".into(),
                system: String::new(),
                user: "u".into(),
                json_schema: Some(json!({"type": "object"})),
                max_tokens: None,
                sampling: Sampling::default(),
            })
            .is_ok(),
        ];
        ok += results.iter().filter(|b| **b).count();
    }
    // Some mutated replies are still usable: the tolerant paths are exercised.
    assert!(ok > 50, "{ok}");
}

#[test]
fn usage_is_estimated_when_missing() {
    let r = LlmReasoner::new(
        LlmConfig::new("canned", "m"),
        Box::new(Canned(Mutex::new(vec![verdict_json().to_string()]))),
    );
    let a = r.judge(&judge_request()).unwrap();
    assert!(a.record.tokens_estimated);
    assert!(a.record.prompt_tokens > 100 && a.record.completion_tokens > 10);
    assert_eq!(a.record.cost_estimate_usd, None, "no price known");
}
