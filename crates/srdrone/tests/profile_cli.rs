//! `srdrone bt nodes|validate --profile`: the hardware profile's action space.

use crate::util::{repo_root, srdrone};

#[test]
fn nodes_profile_exports_the_action_space() {
    let root = repo_root();
    let out = srdrone(&root, &["bt", "nodes", "--profile", "indoor-px4"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ids: Vec<&str> = m["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["id"].as_str().unwrap())
        .collect();
    assert!(
        ids.contains(&"FlyToCoordinates") && ids.contains(&"Sequence"),
        "{ids:?}"
    );
    let no_down = srdrone(&root, &["bt", "nodes", "--profile", "no-down-camera"]);
    let m: serde_json::Value = serde_json::from_slice(&no_down.stdout).unwrap();
    assert!(!m["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n["id"] == "DownDetect2D"));
    let bad = srdrone(&root, &["bt", "nodes", "--profile", "no-such-profile"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("known:"));
}

#[test]
fn validate_against_a_profile() {
    let root = repo_root();
    let ok = srdrone(
        &root,
        &[
            "bt",
            "validate",
            "tasks/plans/t01-correct.xml",
            "--profile",
            "indoor-px4",
            "--json",
        ],
    );
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stdout)
    );
    let v: serde_json::Value = serde_json::from_slice(&ok.stdout).unwrap();
    assert_eq!(v["success"], true);
}
