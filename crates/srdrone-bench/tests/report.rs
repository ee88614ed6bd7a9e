//! The plan-level failure table: flights regenerated from their seeds
//! (the set's logs are not committed) and scored with srdrone-eval's
//! metrics, beside the paper's rows in the report.

use std::path::{Path, PathBuf};

use srdrone_bench::{failset_table, load_tasks, write_report, Method, ReportMeta};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn failset_flights_are_regenerated_from_seeds_and_scored() {
    let r = root();
    let tasks = load_tasks(&r.join("tasks"), None, Some(&r.join("profiles"))).unwrap();
    // A slice of the shipped labels (5 successes, 7 failures of T01), no logs.
    let dir = tempfile::tempdir().unwrap();
    let labels = std::fs::read_to_string(r.join("data/failset/labels.jsonl")).unwrap();
    let slice: Vec<&str> = labels.lines().take(12).collect();
    std::fs::write(dir.path().join("labels.jsonl"), slice.join("\n") + "\n").unwrap();
    let reasoner = srdrone_offline::OfflineReasoner::new();
    let rows = failset_table(dir.path(), &reasoner, &tasks)
        .unwrap()
        .unwrap();
    assert_eq!(rows.len(), 3);
    for row in &rows {
        assert_eq!(row.labels, 12);
        assert_eq!(row.regenerated + row.mismatched, 12, "{row:?}");
        assert_eq!(row.flights, row.regenerated);
        assert!(
            (0.0..=100.0).contains(&row.det) && (0.0..=100.0).contains(&row.false_alarm),
            "{row:?}"
        );
    }
    // Read-only: nothing written into the set.
    assert!(!dir.path().join("logs").exists());
    // The continuous judge detects at least what the final-state one does.
    let det = |k: &str| rows.iter().find(|r| r.evaluator == k).unwrap().det;
    assert!(det("continuous") >= det("final_state"), "{rows:?}");

    let out = tempfile::tempdir().unwrap();
    let meta = ReportMeta {
        model: "offline (rule-based)".into(),
        offline: true,
        seeds: vec![0],
        methods: vec![Method::Srdrone],
        tasks: vec!["T01".into()],
        max_refinements: 5,
        commit: None,
        recording: None,
        experience: None,
        command: "test".into(),
        wall_s: 0.0,
        jobs: 1,
    };
    let files = write_report(out.path(), &[], &tasks, &meta, Some(&rows), false).unwrap();
    let md = std::fs::read_to_string(files.markdown).unwrap();
    assert!(md.contains("90.38") && md.contains("the paper's"), "{md}");
    assert!(md.contains("ours (offline (rule-based))"), "{md}");
    assert!(md.contains("12 labelled flights"), "{md}");
}
