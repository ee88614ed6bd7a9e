//! `srdrone bench`: bad input, a small offline run, resume from the store.

use crate::util::{repo_root, srdrone};

fn json_of(out: &std::process::Output) -> serde_json::Value {
    let text = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{e}: {text}"))
}

#[test]
fn unknown_method_task_and_spec_list_the_valid_ones() {
    let dir = tempfile::tempdir().unwrap();
    let root = repo_root();
    let tasks = root.join("tasks");
    let t = tasks.to_str().unwrap();
    let out = srdrone(
        dir.path(),
        &[
            "bench",
            "--methods",
            "srdrone,nope",
            "--tasks-dir",
            t,
            "--json",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let v = json_of(&out);
    assert_eq!(v["success"], false);
    let msg = v["error"].as_str().unwrap();
    assert!(
        msg.contains("nope") && msg.contains("llm-planner-hlp") && msg.contains("reflect"),
        "{msg}"
    );

    let out = srdrone(
        dir.path(),
        &["bench", "--tasks", "T99", "--tasks-dir", t, "--json"],
    );
    assert_eq!(out.status.code(), Some(2));
    let msg = json_of(&out)["error"].as_str().unwrap().to_string();
    assert!(
        msg.contains("T99") && msg.contains("T01") && msg.contains("T11"),
        "{msg}"
    );

    let out = srdrone(
        dir.path(),
        &["bench", "--llm", "nosuch:model", "--tasks-dir", t, "--json"],
    );
    assert_eq!(out.status.code(), Some(2));
    let msg = json_of(&out)["error"].as_str().unwrap().to_string();
    assert!(
        msg.contains("nosuch") && msg.contains("openai:MODEL"),
        "{msg}"
    );
}

#[test]
fn offline_run_writes_results_and_report_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let root = repo_root();
    let tasks = root.join("tasks");
    let profiles = root.join("profiles");
    let args = [
        "bench",
        "--llm",
        "offline",
        "--methods",
        "srdrone,chatfly,llm-planner",
        "--tasks",
        "T01,T03",
        "--trials",
        "2",
        "--tasks-dir",
        tasks.to_str().unwrap(),
        "--profiles-dir",
        profiles.to_str().unwrap(),
        "--experience",
        "none",
        "--out",
        "out",
        "--no-paths",
        "--json",
    ];
    let out = srdrone(dir.path(), &args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // No progress bars with --json (and stderr is not a terminal here).
    assert!(
        !String::from_utf8_lossy(&out.stderr).contains("all episodes"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out);
    assert_eq!(v["success"], true);
    assert_eq!(v["reasoner_failed"], 0);
    assert_eq!(v["ran"], 12);
    assert_eq!(v["resumed"], 0);
    let store = std::fs::read_to_string(dir.path().join("out/results.jsonl")).unwrap();
    assert_eq!(store.lines().count(), 12);
    // Static ChatFly flies exactly once per episode, a MiniSpec program
    // (the offline planner's tree translated).
    for line in store.lines() {
        let r: serde_json::Value = serde_json::from_str(line).unwrap();
        if r["method"] == "chatfly" {
            assert_eq!(r["flights"].as_array().unwrap().len(), 1, "{line}");
            let p = r["program"].as_str().unwrap();
            assert!(p.contains("=to(") && p.contains("->_"), "{p}");
        }
    }
    let md = std::fs::read_to_string(dir.path().join("out/report.md")).unwrap();
    assert!(md.contains("offline adaptation"), "{md}");
    assert!(
        md.contains("84.91% (paper)"),
        "the paper's SRDrone number beside ours"
    );
    assert!(dir.path().join("out/report.html").exists());
    assert!(dir.path().join("out/curves/all.svg").exists());

    // A torn last line (interrupted write) is dropped and that episode rerun;
    // the others resume from the store.
    let mut lines: Vec<&str> = store.lines().collect();
    let last = lines.pop().unwrap();
    let torn = format!("{}\n{}", lines.join("\n"), &last[..last.len() / 2]);
    std::fs::write(dir.path().join("out/results.jsonl"), torn).unwrap();
    let out = srdrone(dir.path(), &args);
    assert_eq!(out.status.code(), Some(0));
    let v2 = json_of(&out);
    assert_eq!(v2["ran"], 1);
    assert_eq!(v2["resumed"], 11);
    // Deterministic: the same SR table.
    let sr = |v: &serde_json::Value| -> Vec<serde_json::Value> {
        v["methods"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["sr"].clone())
            .collect()
    };
    assert_eq!(sr(&v), sr(&v2));
}

/// Run from outside the checkout with every default: the tasks, profiles,
/// frozen base, pool and failure set are found in the checkout, and the
/// report names the commit.
#[test]
fn defaults_are_found_from_any_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out = srdrone(
        dir.path(),
        &[
            "bench",
            "--methods",
            "chatfly",
            "--tasks",
            "T01",
            "--trials",
            "1",
            "--failset",
            "none",
            "--out",
            "out",
            "--json",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(json_of(&out)["success"], true);
    let report = std::fs::read_to_string(dir.path().join("out/report.md")).unwrap();
    let git_checkout = std::process::Command::new("git")
        .arg("-C")
        .arg(crate::util::repo_root())
        .args(["rev-parse", "HEAD"])
        .output()
        .is_ok_and(|o| o.status.success());
    if git_checkout {
        assert!(!report.contains("Commit: unknown"), "{report}");
    }
}
