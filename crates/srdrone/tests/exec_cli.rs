//! `srdrone exec`: fly a plan from the command line.

use crate::util::{repo_root, srdrone};

fn args<'a>(task: &'a str, plan: &'a str, extra: &[&'a str]) -> Vec<String> {
    let mut v = vec![
        "exec".to_string(),
        "--task".into(),
        format!("tasks/{task}.toml"),
        format!("tasks/plans/{plan}"),
    ];
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

fn run(a: &[String]) -> std::process::Output {
    let refs: Vec<&str> = a.iter().map(String::as_str).collect();
    srdrone(&repo_root(), &refs)
}

#[test]
fn exec_correct_plan_succeeds_and_writes_log_and_pictures() {
    let out = tempfile::tempdir().unwrap();
    let o = run(&args(
        "t01-forward-then-left",
        "t01-correct.xml",
        &["--seed", "3", "--out", out.path().to_str().unwrap()],
    ));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout.contains("MoveForward") && stdout.contains("MoveLeft"),
        "{stdout}"
    );
    assert!(stdout.contains("oracle: SUCCESS"), "{stdout}");
    let log = srdrone_msg::FlightLog::read_file(&out.path().join("flight.jsonl")).unwrap();
    assert_eq!(log.header.seed, 3);
    for f in [
        "flight-top.svg",
        "flight-top.png",
        "flight-side.svg",
        "flight-side.png",
    ] {
        assert!(out.path().join(f).is_file(), "{f} missing");
    }
}

#[test]
fn exec_flawed_plan_fails_with_the_oracle_reason_json() {
    let o = run(&args(
        "t03-avoid-nfz-to-target",
        "t03-flaw-through-nfz.xml",
        &["--json"],
    ));
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["success"], false);
    assert_eq!(v["valid"], true);
    assert!(
        v["verdict"]["reason"].as_str().unwrap().contains("nfz-1"),
        "{v}"
    );
    assert!(v["envelope_events"]
        .as_array()
        .unwrap()
        .iter()
        .any(|e| e["code"] == "no_fly_zone"));
    assert!(v["actions"].as_array().unwrap().len() >= 3);
}

#[test]
fn exec_enforce_mode_refuses_the_nfz_path() {
    let o = run(&args(
        "t03-avoid-nfz-to-target",
        "t03-flaw-through-nfz.xml",
        &["--envelope", "enforce"],
    ));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stdout.contains("would enter no-fly zone nfz-1 at NWU("),
        "{stdout}"
    );
}

#[test]
fn exec_invalid_plan_is_exit_1_without_flight_and_bad_input_is_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("bad.xml");
    std::fs::write(
        &plan,
        r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence><TakeOff takeoff_target="0;0;1"/><FlyToCoordinates coordinate="1;1;1"/></Sequence></BehaviorTree></root>"#,
    )
    .unwrap();
    let task = repo_root().join("tasks/t01-forward-then-left.toml");
    let o = srdrone(
        dir.path(),
        &[
            "exec",
            "--task",
            task.to_str().unwrap(),
            "bad.xml",
            "--json",
        ],
    );
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["valid"], false);
    assert!(v.to_string().contains("coordinates"), "{v}");
    // Missing plan file, unknown envelope mode, missing task file.
    let o = srdrone(
        dir.path(),
        &["exec", "--task", task.to_str().unwrap(), "nope.xml"],
    );
    assert_eq!(o.status.code(), Some(2));
    let o = srdrone(
        dir.path(),
        &[
            "exec",
            "--task",
            task.to_str().unwrap(),
            "bad.xml",
            "--envelope",
            "loose",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let o = srdrone(
        dir.path(),
        &["exec", "--task", "missing.toml", "bad.xml", "--json"],
    );
    assert_eq!(o.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["success"], false);
}
