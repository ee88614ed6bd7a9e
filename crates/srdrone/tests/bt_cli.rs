//! `srdrone bt …` end to end on the fixture trees in `tests/trees/bt/`.

use std::path::PathBuf;

use crate::util::{bin, srdrone};

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/trees/bt")
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = srdrone(&fixtures(), args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s.trim()).unwrap_or_else(|e| panic!("not JSON ({e}): {s}"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("srdrone-bt-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn validate_valid_and_invalid() {
    let (code, out, _) = run(&["bt", "validate", "counter.xml"]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("counter.xml: valid"), "{out}");

    let (code, out, _) = run(&["bt", "validate", "invalid.xml", "--json"]);
    assert_eq!(code, 1, "{out}");
    let v = json(&out);
    assert_eq!(v["success"], false);
    let diags = v["diagnostics"].as_array().unwrap();
    let find = |code: &str| {
        diags
            .iter()
            .find(|d| d["code"] == code)
            .unwrap_or_else(|| panic!("no {code} in {out}"))
    };
    let u = find("unknown_node");
    assert_eq!(u["suggestion"], "did you mean `AlwaysSuccess`?");
    assert_eq!(u["pos"]["line"], 5);
    assert_eq!(u["path"], "Main/Sequence[0]/AlwaysSucess[0]");
    find("child_count");
    let p = find("unknown_port");
    assert_eq!(p["attribute"], "num_cycle");
    assert!(p["suggestion"].as_str().unwrap().contains("num_cycles"));
    find("missing_port");
    find("bad_literal");
    assert_eq!(
        find("unknown_subtree")["suggestion"],
        "did you mean `Main`?"
    );

    let (code, out, _) = run(&["bt", "validate", "invalid.xml"]);
    assert_eq!(code, 1);
    assert!(
        out.contains("invalid.xml:5:7: error[unknown_node]"),
        "{out}"
    );
}

#[test]
fn validate_io_errors_and_manifests() {
    let (code, _, err) = run(&["bt", "validate", "no-such-file.xml"]);
    assert_eq!(code, 2, "{err}");
    let (code, out, _) = run(&["bt", "validate", "no-such-file.xml", "--json"]);
    assert_eq!(code, 2);
    assert_eq!(json(&out)["success"], false);
    let (code, _, _) = run(&["bt", "validate", "drone.xml", "--nodes", "missing.json"]);
    assert_eq!(code, 2);
    // Application nodes: unknown without a manifest, valid with it.
    let (code, out, _) = run(&["bt", "validate", "drone.xml", "--json"]);
    assert_eq!(code, 1, "{out}");
    assert_eq!(json(&out)["errors"], 3);
    let (code, out, _) = run(&[
        "bt",
        "validate",
        "drone.xml",
        "--nodes",
        "drone_nodes.json",
        "--json",
    ]);
    assert_eq!(code, 0, "{out}");
    // Malformed XML is "invalid" (1) with a positioned diagnostic.
    let dir = scratch("malformed");
    std::fs::write(
        dir.join("bad.xml"),
        "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"A\">\n<Sequence>\n</BehaviorTree></root>",
    )
    .unwrap();
    let out = srdrone(&dir, &["bt", "validate", "bad.xml", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v = json(&String::from_utf8_lossy(&out.stdout));
    assert_eq!(v["diagnostics"][0]["code"], "parse_xml");
    assert!(v["diagnostics"][0]["pos"]["line"].as_u64().unwrap() >= 3);
}

#[test]
fn fmt_check_and_write() {
    let dir = scratch("fmt");
    std::fs::copy(fixtures().join("unformatted.xml"), dir.join("t.xml")).unwrap();
    let out = srdrone(&dir, &["bt", "fmt", "t.xml", "--check"]);
    assert_eq!(out.status.code(), Some(1));
    let out = srdrone(&dir, &["bt", "fmt", "t.xml"]);
    assert_eq!(out.status.code(), Some(0));
    let printed = String::from_utf8(out.stdout).unwrap();
    assert!(
        printed.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<root BTCPP_format=\"4\"")
    );
    assert!(
        printed.contains("\n      <RetryUntilSuccessful num_attempts=\"3\">\n"),
        "{printed}"
    );
    let out = srdrone(&dir, &["bt", "fmt", "t.xml", "--write"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(dir.join("t.xml")).unwrap(), printed);
    let out = srdrone(&dir, &["bt", "fmt", "t.xml", "--check", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&String::from_utf8_lossy(&out.stdout));
    assert_eq!(v["success"], true);
    assert_eq!(v["changed"], false);
    // The committed fixtures are canonical.
    for f in ["counter.xml", "failing.xml", "invalid.xml", "drone.xml"] {
        let (code, out, _) = run(&["bt", "fmt", f, "--check"]);
        assert_eq!(code, 0, "{f}: {out}");
    }
}

#[test]
fn diff_text_and_json() {
    let (code, out, _) = run(&["bt", "diff", "drone.xml", "drone.xml"]);
    assert_eq!(code, 0);
    assert!(out.contains("no structural differences"));
    let (code, out, _) = run(&["bt", "diff", "drone.xml", "drone_moved.xml"]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains(
            "+ Mission/Sequence[0]/RetryUntilSuccessful[1] (RetryUntilSuccessful, 2 nodes)"
        ),
        "{out}"
    );
    assert!(
        out.contains("- Mission/Sequence[0]/FlyToCoordinates[1] (FlyToCoordinates)"),
        "{out}"
    );
    let (code, out, _) = run(&["bt", "diff", "drone.xml", "drone_moved.xml", "--json"]);
    assert_eq!(code, 1);
    let v = json(&out);
    assert_eq!(v["success"], false);
    assert_eq!(v["changes"].as_array().unwrap().len(), 2);
    let (code, _, _) = run(&["bt", "diff", "drone.xml", "nope.xml"]);
    assert_eq!(code, 2);
}

#[test]
fn nodes_json_and_xml() {
    let (code, out, _) = run(&[
        "bt",
        "nodes",
        "--format",
        "json",
        "--nodes",
        "drone_nodes.json",
    ]);
    assert_eq!(code, 0);
    let m: srdrone_bt::Manifest = serde_json::from_str(&out).unwrap();
    assert!(m.node("Sequence").is_some_and(|n| n.builtin));
    assert!(m.node("FlyToCoordinates").is_some());
    let (code, out, _) = run(&[
        "bt",
        "nodes",
        "--format",
        "xml",
        "--nodes",
        "drone_nodes.json",
    ]);
    assert_eq!(code, 0);
    let doc = srdrone_bt::parse::parse_str(&out).unwrap();
    let fly = doc
        .models
        .iter()
        .find(|n| n.id == "FlyToCoordinates")
        .unwrap();
    assert_eq!(fly.ports[0].range, Some((-20.0, 20.0)));
    assert!(doc.models.iter().any(|n| n.id == "RetryUntilSuccessful"));
}

#[test]
fn run_prints_ticks_blackboard_and_trace() {
    let dir = scratch("run");
    let trace = dir.join("trace.jsonl");
    let trace_s = trace.to_str().unwrap();
    let (code, out, err) = run(&[
        "bt",
        "run",
        "counter.xml",
        "--tick-ms",
        "10",
        "--print-blackboard",
        "--trace",
        trace_s,
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines.len() >= 3, "{out}");
    assert_eq!(lines[0], "tick 1: RUNNING");
    assert_eq!(
        lines[lines.len() - 2],
        format!("tick {}: SUCCESS", lines.len() - 1)
    );
    let bb = json(lines[lines.len() - 1]);
    assert_eq!(bb["count"], 3.0, "arithmetic is in double (spec §12.4)");
    assert_eq!(bb["label"], "done");
    let t = std::fs::read_to_string(&trace).unwrap();
    assert!(t.lines().count() > 5, "{t}");
    for l in t.lines() {
        json(l);
    }
    let (code, out, _) = run(&["bt", "run", "failing.xml", "--json"]);
    assert_eq!(code, 1);
    let v = json(&out);
    assert_eq!(v["status"], "FAILURE");
    assert_eq!(v["success"], false);
    // Stopped by --max-ticks while RUNNING.
    let (code, out, _) = run(&[
        "bt",
        "run",
        "counter.xml",
        "--max-ticks",
        "1",
        "--tick",
        "exactly-once",
    ]);
    assert_eq!(code, 1);
    assert_eq!(out.trim(), "tick 1: RUNNING");
    let (code, _, _) = run(&["bt", "run", "invalid.xml"]);
    assert_eq!(code, 2);
}

/// `srdrone … | head`: the reader closes the pipe early; the binary ends
/// quietly with 0 instead of panicking on the failed print.
#[test]
fn closed_stdout_is_not_a_panic() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(bin())
        .args(["bt", "nodes", "--profile", "indoor-px4"])
        .current_dir(crate::util::repo_root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn srdrone");
    drop(child.stdout.take()); // the reader goes away before anything is read
    let out = child.wait_with_output().expect("wait for srdrone");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
}
