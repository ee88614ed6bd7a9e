//! Det / Loc / Exp / false alarms of the three evaluators with the offline
//! judge on the failure set, per cause (the library side of `srdrone eval
//! bench`, for quick iteration): `cargo run -p srdrone-eval --example
//! failset_judge [EVALUATOR]`. `DUMP=CAUSE` prints each failure of that
//! cause with the verdict.

use srdrone_eval::evaluator::{evaluator, kind_name};
use srdrone_eval::failset::{self, metrics::BenchReport};
use srdrone_reason::EvaluatorKind;

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = root.join("data/failset");
    let labels = failset::read_labels(&dir).expect("labels");
    let tasks = srdrone_eval::load_tasks_dir(root.join("tasks")).expect("tasks");
    let only = std::env::args().nth(1);
    let dump = std::env::var("DUMP").ok();
    let reasoner = srdrone_offline::OfflineReasoner::new();
    for kind in [
        EvaluatorKind::Continuous,
        EvaluatorKind::FinalState,
        EvaluatorKind::RawStream,
    ] {
        if only.as_deref().is_some_and(|o| o != kind_name(kind)) {
            continue;
        }
        let ev = evaluator(kind);
        let mut report = BenchReport {
            evaluator: kind_name(kind).into(),
            reasoner: "offline".into(),
            ..BenchReport::default()
        };
        for l in &labels {
            let log = match failset::read_log(&dir, l) {
                Ok(x) => x,
                Err(_) => {
                    let task = tasks.iter().find(|t| t.id == l.task).unwrap();
                    let opts = srdrone_drone::ExecOptions {
                        seed: l.seed,
                        profiles_dir: Some(root.join("profiles")),
                        ..Default::default()
                    };
                    srdrone_drone::fly(task, &l.plan_xml, &opts).unwrap()
                }
            };
            let e = ev.evaluate(&log, &reasoner).unwrap();
            let s = failset::score(l, &e.verdict);
            report.add(l, s);
            let cause = l.cause.map(|c| c.as_str()).unwrap_or("ok");
            if dump
                .as_deref()
                .is_some_and(|d| d == cause || d == "all" || d == l.flight_id)
            {
                println!(
                    "--- {} [{}] det={} loc={} exp={} fa={}\n  label node {:?}\n  judged node {:?}\n  why: {}\n  oracle: {}",
                    l.flight_id,
                    l.mutation.as_ref().map(|m| m.description.as_str()).unwrap_or(""),
                    s.detected,
                    s.localized,
                    s.explained,
                    s.false_alarm,
                    l.first_wrong_node,
                    e.verdict.failing_node,
                    e.verdict.explanation,
                    l.oracle_reason
                );
            }
        }
        print!("{}", report.table());
    }
}
