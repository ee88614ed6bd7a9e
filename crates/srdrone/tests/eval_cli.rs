//! `srdrone eval`: narrate, oracle, tokens and bad input.

use crate::util::{repo_root, srdrone};

fn write_patrol(dir: &std::path::Path) -> std::path::PathBuf {
    let log = srdrone_eval::synthetic::patrol(120.0, 12);
    let p = dir.join("flight.jsonl");
    std::fs::write(&p, log.to_jsonl_string()).unwrap();
    p
}

#[test]
fn narrate_text_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_patrol(dir.path());
    let out = srdrone(dir.path(), &["eval", "narrate", p.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("0. At 0 s: the drone is landed at its start"),
        "{text}"
    );
    assert!(
        text.contains("\n1. During [0, 10 s]: TakeOff: the drone took off"),
        "{text}"
    );
    assert!(text.contains("ENTERED no-fly zone nfz-1"), "{text}");
    let out = srdrone(
        dir.path(),
        &["eval", "narrate", "--json", p.to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["success"], true);
    assert_eq!(v["lines"][1]["path"], "MainTree/Sequence[0]/TakeOff[0]");
    assert!(v["tokens"]["raw"].as_u64().unwrap() > v["tokens"]["t_sem"].as_u64().unwrap() * 20);
}

#[test]
fn corrupt_log_names_the_line_and_truncated_log_narrates() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_patrol(dir.path());
    let text = std::fs::read_to_string(&p).unwrap();
    let corrupt: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 4 {
                "{\"type\": \"telemetry\", \"t_us\": \"x\"}\n".to_string()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let bad = dir.path().join("bad.jsonl");
    std::fs::write(&bad, corrupt).unwrap();
    let out = srdrone(dir.path(), &["eval", "narrate", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 5"), "{err}");
    // Cut mid-flight (mid-line): narrates up to the cut.
    let cut = dir.path().join("cut.jsonl");
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    let out = srdrone(dir.path(), &["eval", "narrate", cut.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let t = String::from_utf8_lossy(&out.stdout);
    assert!(t.contains("without an end record (cut short)"), "{t}");
}

#[test]
fn oracle_and_tokens() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_patrol(dir.path());
    let task = repo_root().join("tasks/t01-forward-then-left.toml");
    let out = srdrone(
        dir.path(),
        &[
            "eval",
            "oracle",
            "--json",
            "--task",
            task.to_str().unwrap(),
            p.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["success"], false);
    assert!(
        v["reason"]
            .as_str()
            .unwrap()
            .contains("never came within 0.3 m of (2.00, 0.00)"),
        "{v}"
    );
    let out = srdrone(
        dir.path(),
        &["eval", "tokens", "--json", p.to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["flights"][0]["t_sem_percent_of_raw"].as_f64().unwrap() < 2.0,
        "{v}"
    );
}

#[test]
fn bad_evaluator_flag_is_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = srdrone(dir.path(), &["eval", "bench", "--evaluator", "nope"]);
    assert_eq!(out.status.code(), Some(2));
}
