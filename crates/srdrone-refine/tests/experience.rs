//! Experience base: storage, migrations, retrieval, import/export, pruning
//! and crash safety.

use std::io::Write;

use srdrone_bt::edit::EditOp;
use srdrone_refine::experience::{
    ExperienceBase, ExperienceError, IterationRow, NewExperience, PrunePolicy, RetrievalMode,
    RunRow, TaskUnit, SCHEMA_VERSION,
};

fn unit(instr: &str, scene: &str) -> TaskUnit {
    TaskUnit {
        instruction: instr.into(),
        scene_kind: scene.into(),
        profile: "indoor-px4".into(),
    }
}

fn exp(u: TaskUnit, op: &str, it: u32) -> NewExperience {
    NewExperience {
        run_id: "run-1".into(),
        task_id: Some("T04".into()),
        unit: u,
        iteration: it,
        layer: "logic".into(),
        operation: op.into(),
        rationale: "so the drone keeps searching".into(),
        edits: vec![EditOp::Wrap {
            path: "MainTree/Sequence[0]/ForwardDetectBalloon[1]".into(),
            decorator: "RetryUntilSuccessful".into(),
            ports: [("num_attempts".to_string(), "8".to_string())].into(),
        }],
        plan_snapshot: "<root BTCPP_format=\"4\"/>".into(),
        verdict: serde_json::json!({"success": false}),
    }
}

#[test]
fn insert_get_list_roundtrip() {
    let mut db = ExperienceBase::open_in_memory().unwrap();
    assert!(db.is_empty().unwrap());
    let e = exp(
        unit("Find a balloon in the room", "balloon"),
        "Wrap detector in retry",
        0,
    );
    let id = db.insert(&e, None).unwrap();
    let got = db.get(id).unwrap().unwrap();
    assert_eq!(got.data, e);
    assert_eq!(got.improved, None);
    db.mark_improved(&[id], true).unwrap();
    assert_eq!(db.get(id).unwrap().unwrap().improved, Some(true));
    assert_eq!(db.list(Some("run-1")).unwrap().len(), 1);
    assert_eq!(db.list(Some("other")).unwrap().len(), 0);
    assert!(db.get(id + 100).unwrap().is_none());
}

#[test]
fn knn_retrieval_uses_embeddings_of_the_same_model() {
    let mut db = ExperienceBase::open_in_memory().unwrap();
    let a = db
        .insert(
            &exp(unit("find the balloon", "balloon"), "A", 0),
            Some(("m", &[1.0, 0.0, 0.0])),
        )
        .unwrap();
    let b = db
        .insert(
            &exp(unit("fly a square", "none"), "B", 0),
            Some(("m", &[0.0, 1.0, 0.0])),
        )
        .unwrap();
    let _other = db
        .insert(
            &exp(unit("x", "y"), "C", 0),
            Some(("other-model", &[1.0, 0.0])),
        )
        .unwrap();
    let (mode, hits) = db
        .retrieve(&unit("q", "q"), Some(("m", &[0.9, 0.2, 0.0])), 2)
        .unwrap();
    assert_eq!(mode, RetrievalMode::Embedding);
    assert_eq!(
        hits.iter().map(|h| h.experience.id).collect::<Vec<_>>(),
        vec![a, b]
    );
    // Inserting after the index is loaded keeps it current.
    let c = db
        .insert(&exp(unit("z", "z"), "D", 0), Some(("m", &[0.9, 0.2, 0.0])))
        .unwrap();
    let (_, hits) = db
        .retrieve(&unit("q", "q"), Some(("m", &[0.9, 0.2, 0.0])), 1)
        .unwrap();
    assert_eq!(hits[0].experience.id, c);
}

#[test]
fn bm25_fallback_without_vectors() {
    let mut db = ExperienceBase::open_in_memory().unwrap();
    db.insert(
        &exp(
            unit("Fly a 2x2 square path around the center point", "none"),
            "Reorder",
            0,
        ),
        None,
    )
    .unwrap();
    let bal = db
        .insert(
            &exp(unit("Find a balloon in the room", "balloon"), "Wrap", 0),
            None,
        )
        .unwrap();
    let (mode, hits) = db
        .retrieve(
            &unit("Search the room for a red balloon", "balloon"),
            None,
            1,
        )
        .unwrap();
    assert_eq!(mode, RetrievalMode::Bm25);
    assert_eq!(hits[0].experience.id, bal);
}

#[test]
fn runs_and_iterations_are_stored() {
    let mut db = ExperienceBase::open_in_memory().unwrap();
    db.begin_run(&RunRow {
        run_id: "r".into(),
        task_id: None,
        instruction: "i".into(),
        reasoner: "offline (rule-based)".into(),
        seed: 3,
        status: "running".into(),
        summary: None,
    })
    .unwrap();
    for i in 0..3 {
        db.record_iteration(&IterationRow {
            run_id: "r".into(),
            iteration: i,
            plan_xml: format!("<p{i}/>"),
            verdict: serde_json::json!({"success": i == 2}),
            oracle: None,
        })
        .unwrap();
    }
    db.finish_run("r", "success", &serde_json::json!({"iterations": 3}))
        .unwrap();
    let its = db.iterations("r").unwrap();
    assert_eq!(its.len(), 3);
    assert_eq!(its[2].plan_xml, "<p2/>");
    let runs = db.runs().unwrap();
    assert_eq!(runs[0].status, "success");
    assert_eq!(runs[0].seed, 3);
}

#[test]
fn export_import_and_prune() {
    let mut db = ExperienceBase::open_in_memory().unwrap();
    let u = unit("find the frame", "frame");
    for i in 0..4 {
        db.insert(
            &exp(u.clone(), &format!("op{i}"), i),
            Some(("m", &[1.0, i as f32])),
        )
        .unwrap();
    }
    db.mark_improved(&[1], false).unwrap();
    let mut buf = Vec::new();
    assert_eq!(db.export_jsonl(&mut buf).unwrap(), 4);

    let mut db2 = ExperienceBase::open_in_memory().unwrap();
    assert_eq!(db2.import_jsonl(buf.as_slice()).unwrap(), 4);
    let (mode, hits) = db2.retrieve(&u, Some(("m", &[1.0, 3.0])), 1).unwrap();
    assert_eq!(mode, RetrievalMode::Embedding);
    assert_eq!(hits[0].experience.data.operation, "op3");

    // A bad line imports nothing and names the line.
    let mut bad = buf.clone();
    bad.extend_from_slice(b"{not json}\n");
    let mut db3 = ExperienceBase::open_in_memory().unwrap();
    let err = db3.import_jsonl(bad.as_slice()).unwrap_err();
    assert!(err.to_string().contains("import line 5"), "{err}");
    assert_eq!(db3.len().unwrap(), 0);

    let n = db2
        .prune(&PrunePolicy {
            drop_unimproved: true,
            max_per_unit: Some(2),
        })
        .unwrap();
    assert_eq!(n, 2);
    let left: Vec<String> = db2
        .list(None)
        .unwrap()
        .into_iter()
        .map(|e| e.data.operation)
        .collect();
    assert_eq!(left, vec!["op2", "op3"]);
}

#[test]
fn newer_schema_is_refused_with_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("exp.sqlite");
    drop(ExperienceBase::open(&path).unwrap());
    {
        let conn = rusqlite_conn(&path);
        conn.pragma_update(None, "user_version", SCHEMA_VERSION + 1)
            .unwrap();
    }
    let err = ExperienceBase::open(&path).unwrap_err();
    assert!(matches!(err, ExperienceError::NewerSchema { .. }));
    assert!(
        err.to_string().contains("newer than this srdrone supports"),
        "{err}"
    );
}

fn rusqlite_conn(p: &std::path::Path) -> rusqlite::Connection {
    rusqlite::Connection::open(p).unwrap()
}

/// A child process inserts experiences in a loop; we kill -9 it mid-run and
/// check that the database opens and every experience it reported as
/// committed is there.
#[test]
fn kill_9_loses_no_committed_experience() {
    if let Ok(path) = std::env::var("SRDRONE_EXPERIENCE_CHILD") {
        let mut db = ExperienceBase::open(std::path::Path::new(&path)).unwrap();
        let mut out = std::io::stdout();
        for i in 0.. {
            let id = db
                .insert(
                    &exp(unit("child", "none"), &format!("op{i}"), i),
                    Some(("m", &[1.0, 2.0])),
                )
                .unwrap();
            writeln!(out, "{id}").unwrap();
            out.flush().unwrap();
        }
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("exp.sqlite");
    let exe = std::env::current_exe().unwrap();
    let mut child = std::process::Command::new(exe)
        .args([
            "--exact",
            "kill_9_loses_no_committed_experience",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("SRDRONE_EXPERIENCE_CHILD", &path)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut reader = std::io::BufReader::new(stdout);
    let mut committed = Vec::new();
    let mut line = String::new();
    use std::io::BufRead;
    while committed.len() < 200 {
        line.clear();
        if reader.read_line(&mut line).unwrap() == 0 {
            break;
        }
        if let Ok(id) = line.trim().parse::<i64>() {
            committed.push(id);
        }
    }
    // SIGKILL: no destructors, no flush.
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(committed.len() >= 200, "child stopped early");
    let db = ExperienceBase::open(&path).unwrap();
    for id in &committed {
        assert!(db.get(*id).unwrap().is_some(), "experience {id} lost");
    }
}
