//! The LLM reasoner against a local OpenAI-compatible server on 127.0.0.1
//! (real sockets): normal and json_schema replies, 429 with Retry-After,
//! 500, a slow reply past the timeout, truncated and non-JSON replies,
//! markdown-wrapped replies, recording and replay, and the repair loop.
//! Nothing here reaches the internet.

mod fixtures;
mod mock;

use fixtures::*;

use std::time::Duration;

use mock::{MockServer, Reply};
use serde_json::json;
use srdrone_bt::edit::EditOp;
use srdrone_reason::*;

const KEY: &str = "sk-test-SECRET-7d1f";

struct Opts {
    provider: &'static str,
    retries: u32,
    timeout: Duration,
    concurrency: usize,
    record: Option<std::path::PathBuf>,
}

impl Default for Opts {
    fn default() -> Self {
        Opts {
            provider: "openai-compatible",
            retries: 2,
            timeout: Duration::from_secs(10),
            concurrency: 4,
            record: None,
        }
    }
}

fn reasoner(server: &MockServer, o: Opts) -> Box<dyn Reasoner> {
    let spec = format!("{}:{}:mock-model", o.provider, server.base);
    let ctx = SpecContext {
        env: Some(Box::new(|k| {
            (k == "SRDRONE_API_KEY").then(|| KEY.to_string())
        })),
        record: o.record,
        http: HttpOverrides {
            connect_timeout: Some(Duration::from_secs(2)),
            request_timeout: Some(o.timeout),
            max_retries: Some(o.retries),
            backoff_base: Some(Duration::from_millis(1)),
            max_concurrency: Some(o.concurrency),
        },
        ..Default::default()
    };
    match from_spec(&spec, &ctx) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn normal_reply_json_mode_with_schema_in_prompt() {
    let server = MockServer::start(vec![Reply::json(&json!({
        "rationale": "take off, cross, land",
        "xml": tree("<TakeOff takeoff_target=\"0;0;1.5\"/><Land/>")
    }))]);
    let r = reasoner(&server, Opts::default());
    let a = r.plan(&plan_request()).unwrap();
    assert!(a
        .value
        .xml
        .contains("<TakeOff takeoff_target=\"0;0;1.5\"/>"));
    assert_eq!(a.value.rationale, "take off, cross, land");
    assert_eq!(a.record.role, Role::Plan);
    assert_eq!(
        (a.record.prompt_tokens, a.record.completion_tokens),
        (100, 20)
    );
    assert_eq!((a.record.attempts, a.record.retries), (1, 0));
    assert!(!a.record.tokens_estimated);
    let reqs = server.requests();
    assert_eq!(reqs.len(), 1);
    let q = &reqs[0];
    assert_eq!(q.line, "POST /v1/chat/completions HTTP/1.1");
    assert_eq!(
        q.header("authorization"),
        Some(format!("Bearer {KEY}").as_str())
    );
    assert_eq!(q.body["model"], "mock-model");
    assert_eq!(q.body["temperature"], 0.0);
    assert_eq!(q.body["response_format"], json!({"type": "json_object"}));
    let system = q.body["messages"][0]["content"].as_str().unwrap();
    // The paper's plan prompt: syntax, node docs from the manifest, one-shot
    // example, blackboard references; JSON mode adds the schema.
    assert!(system.contains("BTCPP_format=\"4\""));
    assert!(
        system.contains("port `MoveForward_distance` [input, Distance, unit m, range 0 to 10]"),
        "{system}"
    );
    assert!(system.contains("format \"x;y;z\""));
    assert!(system.contains("{frame_position}"));
    assert!(system.contains("<RetryUntilSuccessful num_attempts=\"5\">"));
    assert!(
        system.contains("\"additionalProperties\": false"),
        "schema in prompt"
    );
    let user = q.body["messages"][1]["content"].as_str().unwrap();
    assert!(user.contains("fly through the frame ahead"));
    assert!(user.contains("OPERATION: Read the frame position from the blackboard"));
}

#[test]
fn json_schema_response_format_and_judge() {
    let server = MockServer::start(vec![Reply::json(&verdict_json())]);
    let r = reasoner(
        &server,
        Opts {
            provider: "vllm",
            ..Default::default()
        },
    );
    let a = r.judge(&judge_request()).unwrap();
    assert!(!a.value.success);
    assert_eq!(
        a.value.failing_node.as_deref(),
        Some("MainTree/Sequence[0]/Land[0]")
    );
    assert_eq!(a.value.layer, Some(Layer::Action));
    assert_eq!(a.value.evidence_line, Some(2));
    let q = &server.requests()[0];
    let rf = &q.body["response_format"];
    assert_eq!(rf["type"], "json_schema");
    assert_eq!(rf["json_schema"]["name"], "srdrone_verdict");
    assert_eq!(rf["json_schema"]["strict"], true);
    assert_eq!(
        rf["json_schema"]["schema"]["required"]
            .as_array()
            .unwrap()
            .len(),
        6
    );
    let system = q.body["messages"][0]["content"].as_str().unwrap();
    assert!(system.contains("semantic trajectory"));
    assert!(
        !system.contains("\"additionalProperties\""),
        "schema not repeated in the prompt"
    );
}

#[test]
fn rate_limit_honours_retry_after() {
    let server = MockServer::start(vec![
        Reply::Http(
            429,
            vec![("Retry-After".into(), "1".into())],
            "{\"error\":\"slow down\"}".into(),
        ),
        Reply::json(&verdict_json()),
    ]);
    let r = reasoner(&server, Opts::default());
    let a = r.judge(&judge_request()).unwrap();
    assert_eq!(a.record.retries, 1);
    assert_eq!(server.requests().len(), 2);
    // Backoff alone would be ~1 ms here; the wait came from Retry-After.
    assert!(
        a.record.latency_ms >= 950,
        "latency {}",
        a.record.latency_ms
    );
}

#[test]
fn server_errors_retry_then_fail_clearly() {
    let server = MockServer::start(vec![
        Reply::status(500, "oops"),
        Reply::json(&verdict_json()),
    ]);
    let r = reasoner(&server, Opts::default());
    assert_eq!(r.judge(&judge_request()).unwrap().record.retries, 1);

    let server = MockServer::start(vec![
        Reply::status(503, "down"),
        Reply::status(500, "down"),
        Reply::status(500, "still down"),
    ]);
    let r = reasoner(&server, Opts::default());
    let e = r.judge(&judge_request()).unwrap_err();
    match &e {
        ReasonerError::Provider {
            attempts,
            status,
            message,
            ..
        } => {
            assert_eq!(*attempts, 3);
            assert_eq!(*status, Some(500));
            assert!(message.contains("still down"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let text = e.to_string();
    assert!(
        text.contains("judge call") && text.contains("HTTP 500"),
        "{text}"
    );
    assert!(!text.contains(KEY));
    assert_eq!(server.requests().len(), 3);

    // 401 is not retried and says what to check.
    let server = MockServer::start(vec![Reply::status(401, "{\"error\":\"bad key\"}")]);
    let e = reasoner(&server, Opts::default())
        .judge(&judge_request())
        .unwrap_err();
    assert!(e.to_string().contains("check the API key"), "{e}");
    assert_eq!(server.requests().len(), 1);
}

#[test]
fn slow_reply_past_the_timeout() {
    let server = MockServer::start(vec![Reply::Slow(
        Duration::from_secs(3),
        Box::new(Reply::json(&verdict_json())),
    )]);
    let r = reasoner(
        &server,
        Opts {
            retries: 0,
            timeout: Duration::from_millis(300),
            ..Default::default()
        },
    );
    let e = r.judge(&judge_request()).unwrap_err();
    match &e {
        ReasonerError::Provider {
            status: None,
            message,
            attempts: 1,
            ..
        } => {
            assert!(message.contains("timed out"), "{message}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn truncated_replies_are_repaired() {
    // Content cut off at max_tokens, then a good reply.
    let server = MockServer::start(vec![
        Reply::content_with("{\"success\": false, \"explanation\": \"the dr", "length"),
        Reply::json(&verdict_json()),
    ]);
    let r = reasoner(&server, Opts::default());
    let a = r.judge(&judge_request()).unwrap();
    assert_eq!(a.record.attempts, 2);
    assert_eq!(a.record.prompt_tokens, 200, "both attempts counted");
    let reqs = server.requests();
    let repair = reqs[1].last_message();
    assert!(repair.contains("json_truncated"), "{repair}");
    assert!(repair.contains("cut off"), "{repair}");
    let msgs = reqs[1].body["messages"].as_array().unwrap();
    assert_eq!(msgs[msgs.len() - 2]["role"], "assistant");

    // An HTTP body shorter than its Content-Length: a network error, retried.
    let server = MockServer::start(vec![
        Reply::Raw(b"HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: 500\r\nConnection: close\r\n\r\n{\"choices\":[{\"mess".to_vec()),
        Reply::json(&verdict_json()),
    ]);
    let r = reasoner(&server, Opts::default());
    assert_eq!(r.judge(&judge_request()).unwrap().record.retries, 1);
}

#[test]
fn non_json_replies() {
    // A body that is not JSON at all (a proxy error page).
    let server = MockServer::start(vec![Reply::Http(
        200,
        vec![],
        "<html>Bad gateway</html>".into(),
    )]);
    let e = reasoner(&server, Opts::default())
        .judge(&judge_request())
        .unwrap_err();
    assert!(e.to_string().contains("not JSON"), "{e}");

    // Prose instead of JSON, three times: a typed error after 2 repairs.
    let server = MockServer::start(vec![
        Reply::content("I think the drone did fine."),
        Reply::content("Really, it succeeded."),
        Reply::content("{\"success\": \"yes\"}"),
    ]);
    let e = reasoner(&server, Opts::default())
        .judge(&judge_request())
        .unwrap_err();
    match e {
        ReasonerError::InvalidReply {
            role,
            attempts,
            issues,
            last_reply,
            spent,
        } => {
            assert_eq!((role, attempts), (Role::Judge, 3));
            let spent = spent.expect("the failed call's usage is kept");
            assert_eq!((spent.attempts, spent.prompt_tokens), (3, 300));
            assert!(
                issues.iter().any(|i| i.path.as_deref() == Some("/success")),
                "{issues:?}"
            );
            assert_eq!(last_reply, "{\"success\": \"yes\"}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(server.requests().len(), 3);
    assert!(server.requests()[1].last_message().contains("no_json"));

    // A failing node that is not a node path of the tree is repaired too.
    let mut wrong = verdict_json();
    wrong["failing_node"] = json!("Land");
    let server = MockServer::start(vec![Reply::json(&wrong), Reply::json(&verdict_json())]);
    let a = reasoner(&server, Opts::default())
        .judge(&judge_request())
        .unwrap();
    assert_eq!(a.record.attempts, 2);
    assert!(server.requests()[1]
        .last_message()
        .contains("unknown_node_path"));
}

#[test]
fn markdown_wrapped_replies() {
    let fenced = format!(
        "Here is my verdict:\n```json\n{}\n```\nHope this helps.",
        verdict_json()
    );
    let xml = tree("<Land/>");
    let server = MockServer::start(vec![
        Reply::content(&fenced),
        Reply::content(&format!("The plan lands at once.\n```xml\n{xml}\n```")),
    ]);
    let r = reasoner(&server, Opts::default());
    let v = r.judge(&judge_request()).unwrap();
    assert_eq!(v.value.evidence_line, Some(2));
    assert_eq!(v.record.attempts, 1);
    let p = r.plan(&plan_request()).unwrap();
    assert_eq!(p.value.xml, xml);
    assert_eq!(p.value.rationale, "The plan lands at once.");
}

#[test]
fn modify_reply_into_edits_within_the_strategy_space() {
    let outside = json!({"experiences": [{"layer": "logic", "operation": "Replace Sequence with Fallback",
        "rationale": "try alternatives", "edits": [
            {"op": "change_control", "path": "MainTree/Sequence[0]", "new_id": "Fallback"}]}]});
    let good = json!({"experiences": [{"layer": "logic",
        "operation": "Wrap ForwardDetectFrame in RetryUntilSuccessful with 5 attempts",
        "rationale": "retries the detection until the frame is seen", "edits": [
            {"op": "wrap", "path": "MainTree/Sequence[0]/ForwardDetectFrame[0]", "port": null,
             "value": null, "xml": null, "parent": null, "index": null, "new_parent": null,
             "decorator": "RetryUntilSuccessful", "ports": [{"name": "num_attempts", "value": "5"}],
             "new_id": null}]}]});
    let server = MockServer::start(vec![Reply::json(&outside), Reply::json(&good)]);
    let r = reasoner(
        &server,
        Opts {
            provider: "vllm",
            ..Default::default()
        },
    );
    let a = r.modify(&modify_request()).unwrap();
    assert_eq!(a.record.attempts, 2);
    let e = &a.value.experiences[0];
    assert_eq!(e.layer, Layer::Logic);
    assert!(matches!(&e.edits[0], EditOp::Wrap { decorator, ports, .. }
        if decorator == "RetryUntilSuccessful" && ports["num_attempts"] == "5"));
    let reqs = server.requests();
    let system = reqs[0].body["messages"][0]["content"].as_str().unwrap();
    assert!(
        system.contains("`wrap`") && !system.contains("`change_control`"),
        "only allowed ops"
    );
    let user = reqs[0].body["messages"][1]["content"].as_str().unwrap();
    assert!(
        user.contains("logic layer:")
            && user.contains("at MainTree/Sequence[0]/ForwardDetectFrame[0]"),
        "{user}"
    );
    let repair = reqs[1].last_message();
    assert!(
        repair.contains("operation `change_control` is outside the strategy space"),
        "{repair}"
    );
    let enum_ops = &reqs[0].body["response_format"]["json_schema"]["schema"]["properties"]
        ["experiences"]["items"]["properties"]["edits"]["items"]["properties"]["op"]["enum"];
    assert_eq!(enum_ops, &json!(["set_port", "wrap", "insert_child"]));
}

#[test]
fn analyze_and_complete() {
    let flaws = json!({"items": [
        {"layer": "action", "node_path": "MainTree/Sequence[0]/Land[0]", "description": "lands before crossing"},
        {"layer": "mission", "node_path": null, "description": "the frame is never approached"}]});
    let server = MockServer::start(vec![
        Reply::json(&flaws),
        Reply::content("1. (TakeOff, 0;0;1)"),
        Reply::content("```json\n{\"answer\": \"yes\"}\n```"),
    ]);
    let r = reasoner(&server, Opts::default());
    let a = r
        .analyze(&AnalyzeRequest {
            instruction: "Fly through the frame".into(),
            briefing: String::new(),
            tree_xml: tree("<Land/>"),
            verdict: serde_json::from_value(verdict_json()).unwrap(),
            evidence: "2. collided".into(),
            node_paths: judge_request().node_paths,
        })
        .unwrap();
    assert_eq!(a.value.items.len(), 2);
    assert_eq!(a.value.of(Layer::Mission).count(), 1);
    let c = r
        .complete(&CompleteRequest {
            purpose: "reflect.correction".into(),
            system: "Provide a recovery plan.".into(),
            user: "Task: cross".into(),
            json_schema: None,
            max_tokens: Some(256),
            sampling: Sampling {
                frequency_penalty: Some(0.5),
                presence_penalty: Some(0.3),
                stop: vec![],
            },
        })
        .unwrap();
    assert_eq!(c.value.text, "1. (TakeOff, 0;0;1)");
    let q = &server.requests()[1];
    assert_eq!(q.body["max_tokens"], 256);
    assert_eq!(q.body["frequency_penalty"], 0.5);
    assert!(q.body.get("response_format").is_none());
    let c = r
        .complete(&CompleteRequest {
            purpose: "verifier".into(),
            system: String::new(),
            user: "Is the goal satisfied?".into(),
            json_schema: Some(json!({"type": "object", "properties": {"answer": {"type": "string"}}, "required": ["answer"]})),
            max_tokens: Some(100_000),
            sampling: Sampling::default(),
        })
        .unwrap();
    assert_eq!(c.value.json, Some(json!({"answer": "yes"})));
    let q = &server.requests()[2];
    assert_eq!(q.body["max_tokens"], 2048, "never above the shared cap");
    assert_eq!(
        q.body["messages"].as_array().unwrap().len(),
        1,
        "no empty system message"
    );
}

#[test]
fn concurrency_limit_holds() {
    let slow =
        |v: &serde_json::Value| Reply::Slow(Duration::from_millis(150), Box::new(Reply::json(v)));
    let server = MockServer::start(vec![
        slow(&verdict_json()),
        slow(&verdict_json()),
        slow(&verdict_json()),
    ]);
    let r = reasoner(
        &server,
        Opts {
            concurrency: 1,
            ..Default::default()
        },
    );
    std::thread::scope(|s| {
        for _ in 0..3 {
            s.spawn(|| r.judge(&judge_request()).unwrap());
        }
    });
    assert_eq!(server.requests().len(), 3);
    assert_eq!(server.max_in_flight(), 1);
}

#[test]
fn record_then_replay_bit_exact_without_network() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run").join("llm.jsonl");
    let plan = json!({"rationale": "r", "xml": tree("<Land/>")});
    let server = MockServer::start(vec![
        Reply::json(&plan),
        Reply::content("not json"),
        Reply::json(&verdict_json()),
        Reply::status(500, "down"),
    ]);
    let recorded = {
        let r = reasoner(
            &server,
            Opts {
                retries: 0,
                record: Some(file.clone()),
                ..Default::default()
            },
        );
        let p = r.plan(&plan_request()).unwrap();
        let v = r.judge(&judge_request()).unwrap();
        let mut other = judge_request();
        other.instruction = "Land".into();
        let failed = r.judge(&other).unwrap_err().to_string();
        (p, v, failed)
    };
    drop(server); // no server from here on
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(!text.contains(KEY), "keys are never recorded");
    assert_eq!(text.lines().count(), 1 + 4, "header + 4 exchanges");

    let replay = from_spec(
        &format!("replay:{}", file.display()),
        &SpecContext::default(),
    )
    .unwrap();
    assert_eq!(replay.info().kind, ReasonerKind::Replay);
    let p = replay.plan(&plan_request()).unwrap();
    let v = replay.judge(&judge_request()).unwrap();
    assert_eq!(p, recorded.0, "plan and its record identical");
    assert_eq!(v, recorded.1, "verdict, attempts, latency identical");
    assert_eq!(v.record.attempts, 2);
    let mut other = judge_request();
    other.instruction = "Land".into();
    let failed = replay.judge(&other).unwrap_err().to_string();
    assert!(
        failed.contains("down") && failed.contains("replayed"),
        "{failed}"
    );
    assert!(recorded.2.contains("down"));

    // A request the recording lacks: a clear error naming it.
    let mut new = judge_request();
    new.instruction = "Circle the tower twice".into();
    let e = replay.judge(&new).unwrap_err();
    match &e {
        ReasonerError::ReplayMissing {
            role, key, preview, ..
        } => {
            assert_eq!(*role, Role::Judge);
            assert_eq!(key.len(), 16);
            assert!(preview.contains("Mission"), "{preview}");
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("llm.jsonl"));
}

#[test]
fn replay_file_errors_name_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bad.jsonl");
    std::fs::write(&f, "{\"kind\":\"header\",\"v\":1,\"config\":{\"label\":\"x\",\"model\":\"m\",\"temperature\":0.0,\"max_tokens\":10,\"structured\":\"json_object\",\"price\":null,\"max_repairs\":2}}\n{oops\n").unwrap();
    let e = from_spec(&format!("replay:{}", f.display()), &SpecContext::default())
        .err()
        .unwrap();
    assert!(e.to_string().contains("line 2"), "{e}");
    let e = from_spec("replay:/nonexistent/rec.jsonl", &SpecContext::default())
        .err()
        .unwrap();
    assert!(e.to_string().contains("/nonexistent/rec.jsonl"), "{e}");
}

#[test]
fn repair_loop_turns_an_invalid_tree_into_a_valid_one() {
    let bad = json!({"rationale": "r", "xml": tree("<Hover duration=\"2\"/><Land/>")});
    let good =
        json!({"rationale": "r", "xml": tree("<TakeOff takeoff_target=\"0;0;1.5\"/><Land/>")});
    let server = MockServer::start(vec![Reply::json(&bad), Reply::json(&good)]);
    let r = reasoner(&server, Opts::default());
    let m = manifest();
    // A caller-side validator: every element must be a manifest node.
    let validator = |xml: &str| -> Result<(), Vec<ValidationIssue>> {
        let issues: Vec<ValidationIssue> = schema::fragment_node_ids(xml)
            .into_iter()
            .filter(|id| !["root", "BehaviorTree"].contains(&id.as_str()) && m.node(id).is_none())
            .map(|id| {
                ValidationIssue::new(
                    "unknown_node",
                    format!("node `{id}` is not in the manifest"),
                )
                .on_line(4)
            })
            .collect();
        if issues.is_empty() {
            Ok(())
        } else {
            Err(issues)
        }
    };
    let out = plan_with_repair(r.as_ref(), &plan_request(), &validator, MAX_REPAIRS).unwrap();
    assert!(out.value.xml.contains("<TakeOff"));
    assert_eq!(out.attempts(), 2);
    assert_eq!(out.rejected.len(), 1);
    assert_eq!(
        out.records.iter().map(|r| r.prompt_tokens).sum::<u64>(),
        200
    );
    let reqs = server.requests();
    let repair = reqs[1].last_message();
    assert!(
        repair.contains("[unknown_node] (line 4): node `Hover` is not in the manifest"),
        "{repair}"
    );
    let msgs = reqs[1].body["messages"].as_array().unwrap();
    assert_eq!(msgs.len(), 4);
    assert!(
        msgs[2]["content"].as_str().unwrap().contains("Hover"),
        "the rejected tree is shown"
    );

    // Never valid: the loop stops after 2 repairs, every attempt counted.
    let server = MockServer::start(vec![
        Reply::json(&bad),
        Reply::json(&bad),
        Reply::json(&bad),
        Reply::json(&good),
    ]);
    let r = reasoner(&server, Opts::default());
    let err = plan_with_repair(r.as_ref(), &plan_request(), &validator, MAX_REPAIRS).unwrap_err();
    assert_eq!(err.records.len(), 3);
    assert!(matches!(
        err.error,
        ReasonerError::InvalidPlan { attempts: 3, .. }
    ));
    assert_eq!(server.remaining(), 1);
}

#[test]
fn downgrades_response_format_when_rejected() {
    let server = MockServer::start(vec![
        Reply::status(
            400,
            "{\"error\":{\"message\":\"response_format json_schema is not supported\"}}",
        ),
        Reply::json(&verdict_json()),
    ]);
    let r = reasoner(
        &server,
        Opts {
            provider: "vllm",
            ..Default::default()
        },
    );
    assert!(r.judge(&judge_request()).is_ok());
    let reqs = server.requests();
    assert_eq!(reqs[0].body["response_format"]["type"], "json_schema");
    assert_eq!(
        reqs[1].body["response_format"],
        json!({"type": "json_object"})
    );
}

#[test]
fn switches_to_max_completion_tokens_when_asked() {
    let server = MockServer::start(vec![
        Reply::status(
            400,
            "{\"error\":{\"message\":\"Unsupported parameter: 'max_tokens'. Use 'max_completion_tokens' instead.\"}}",
        ),
        Reply::json(&verdict_json()),
        Reply::json(&verdict_json()),
    ]);
    let r = reasoner(&server, Opts::default());
    r.judge(&judge_request()).unwrap();
    r.judge(&judge_request()).unwrap();
    let reqs = server.requests();
    assert_eq!(reqs[0].body["max_tokens"], 2048);
    assert_eq!(reqs[1].body["max_completion_tokens"], 2048);
    assert!(
        reqs[2].body.get("max_tokens").is_none(),
        "the switch sticks"
    );
}

#[test]
fn https_stack_starts_and_fails_cleanly_on_a_plain_server() {
    // The mock speaks plain HTTP: the TLS handshake fails with a typed
    // error (this also checks the rustls crypto provider is linked).
    let server = MockServer::start(vec![Reply::json(&verdict_json())]);
    let https = server.base.replace("http://", "https://");
    let ctx = SpecContext {
        env: Some(Box::new(|_| None)),
        http: HttpOverrides {
            max_retries: Some(0),
            ..Default::default()
        },
        ..Default::default()
    };
    let r = from_spec(&format!("openai-compatible:{https}:m"), &ctx).unwrap();
    let e = r.judge(&judge_request()).unwrap_err();
    assert!(
        matches!(e, ReasonerError::Provider { status: None, .. }),
        "{e}"
    );
}
