//! T_sem on the benchmark flights, flown again from their seeds with the
//! simulator: the 11 tasks' reference plans and the whole labelled failure
//! set (`data/failset/labels.jsonl`; its logs are not committed).
//!
//! * every reference flight's T_sem is at most 2 % of its raw 50 Hz
//!   stream's tokens;
//! * every critical event (collision, no-fly-zone entry, frame crossing,
//!   detection) of every failure-set flight is on its T_sem line, and each
//!   re-flown flight still gets its label's oracle verdict.

use std::path::{Path, PathBuf};

use srdrone_eval::failset::{self, gen};
use srdrone_eval::{cmsr, critical, oracle, tokens, Trace};
use srdrone_msg::{FlightLog, Task};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fly(task: &Task, xml: &str, seed: u64) -> FlightLog {
    let opts = srdrone_drone::ExecOptions {
        seed,
        profiles_dir: Some(root().join("profiles")),
        ..srdrone_drone::ExecOptions::default()
    };
    srdrone_drone::fly(task, xml, &opts).unwrap_or_else(|e| panic!("{}: {e}", task.id))
}

fn tasks() -> Vec<Task> {
    srdrone_eval::load_tasks_dir(root().join("tasks")).unwrap()
}

/// Runs `f` over `items` on a few threads, keeping the order.
fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let workers = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .clamp(1, 4);
    let chunk = items.len().div_ceil(workers).max(1);
    std::thread::scope(|s| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|c| {
                let f = &f;
                s.spawn(move || c.iter().map(f).collect::<Vec<R>>())
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    })
}

#[test]
fn reference_flights_t_sem_is_at_most_2_percent_of_the_raw_stream() {
    let tasks = tasks();
    let plans = gen::read_ref_plans(&root().join("tasks/plans")).unwrap();
    let covered: std::collections::BTreeSet<&str> = plans.iter().map(|p| p.task.as_str()).collect();
    assert_eq!(covered.len(), 11, "a reference plan per task: {covered:?}");
    let rows = par_map(&plans, |p| {
        let task = tasks.iter().find(|t| t.id == p.task).unwrap();
        let log = fly(task, &p.xml, 1);
        let trace = Trace::from_log(&log);
        let sem = cmsr::narrate(&trace, &log);
        let r = tokens::token_report(&log, &trace, &sem);
        let missing = critical::missing_events(&log, &sem);
        (
            p.name.clone(),
            r,
            missing,
            oracle::check(task, &log).success,
        )
    });
    for (name, r, missing, ok) in &rows {
        assert!(ok, "{name}: the reference plan fails its oracle on seed 1");
        assert!(
            r.t_sem_percent_of_raw() <= 2.0,
            "{name}: T_sem is {} tokens, {:.2} % of the raw stream's {}",
            r.t_sem,
            r.t_sem_percent_of_raw(),
            r.raw
        );
        assert!(missing.is_empty(), "{name}: {missing:?}");
        assert!(r.t_sem > 50 && r.raw > 20 * r.t_sem, "{name}: {r:?}");
    }
}

#[test]
fn every_critical_event_of_the_failure_set_is_in_t_sem() {
    let dir = root().join("data/failset");
    let labels = failset::read_labels(&dir).unwrap();
    assert!(labels.len() >= 200, "{} labels", labels.len());
    let tasks = tasks();
    let results = par_map(&labels, |l| {
        let task = tasks.iter().find(|t| t.id == l.task).unwrap();
        let log = fly(task, &l.plan_xml, l.seed);
        let verdict = oracle::check(task, &log);
        let trace = Trace::from_log(&log);
        let sem = cmsr::narrate(&trace, &log);
        let pct = tokens::token_report(&log, &trace, &sem).t_sem_percent_of_raw();
        let events = critical::critical_events(&log);
        let missing = critical::missing_events(&log, &sem);
        let kinds: Vec<String> = events.iter().map(|e| e.kind.clone()).collect();
        (
            l.flight_id.clone(),
            verdict.success != l.failed_by_oracle,
            kinds,
            missing,
            pct,
        )
    });
    // The size of T_sem on these flights is reported, not asserted: the
    // shortest ones (a crash 4 s after take-off) exceed 2 %.
    let over = results.iter().filter(|r| r.4 > 2.0).count();
    let max = results.iter().map(|r| r.4).fold(0.0, f64::max);
    eprintln!(
        "failure set: largest T_sem {max:.2} % of the raw stream; {} of {} flights above 2 %",
        over,
        results.len()
    );
    let mut total = 0;
    let mut by_kind: std::collections::BTreeMap<String, usize> = Default::default();
    let mut problems = Vec::new();
    for (id, label_holds, kinds, missing, _) in &results {
        if !label_holds {
            problems.push(format!("{id}: re-flown verdict differs from the label"));
        }
        total += kinds.len();
        for k in kinds {
            *by_kind.entry(k.clone()).or_default() += 1;
        }
        for m in missing {
            problems.push(format!("{id}: {m:?} missing from T_sem"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // The set exercises every kind of critical event.
    for k in ["collision", "nfz_enter", "frame_crossing", "detection"] {
        assert!(
            by_kind.get(k).copied().unwrap_or(0) > 0,
            "no {k}: {by_kind:?}"
        );
    }
    assert!(total > 1000, "{total} critical events: {by_kind:?}");
}

#[test]
fn a_crash_log_cut_short_narrates_up_to_the_crash_and_a_corrupt_line_is_named() {
    let dir = root().join("data/failset");
    let labels = failset::read_labels(&dir).unwrap();
    let tasks = tasks();
    let (label, log) = labels
        .iter()
        .filter(|l| l.oracle_reason.contains("collid") || l.task == "T08")
        .find_map(|l| {
            let task = tasks.iter().find(|t| t.id == l.task).unwrap();
            let log = fly(task, &l.plan_xml, l.seed);
            log.end
                .as_ref()
                .is_some_and(|e| e.crashed)
                .then_some((l.clone(), log))
        })
        .expect("a crash flight in the failure set");
    let text = log.to_jsonl_string();
    // Cut right after the collision record, in the middle of the next line:
    // no end record, a truncated last line.
    let lines: Vec<&str> = text.lines().collect();
    let hit = lines
        .iter()
        .position(|l| l.contains("\"collision\""))
        .expect("a collision record");
    let mut cut: String = lines[..=hit].iter().map(|l| format!("{l}\n")).collect();
    if let Some(next) = lines.get(hit + 1) {
        cut.push_str(&next[..next.len() / 2]);
    }
    let partial = FlightLog::read_jsonl(cut.as_bytes(), true).unwrap();
    assert!(partial.end.is_none());
    let sem = cmsr::narrate(&Trace::from_log(&partial), &partial);
    let t = sem.text();
    assert!(sem.truncated, "{}", label.flight_id);
    assert!(t.contains("COLLIDED with"), "{t}");
    assert!(t.contains("without an end record (cut short)"), "{t}");
    assert!(critical::missing_events(&partial, &sem).is_empty(), "{t}");
    // A corrupt line in the middle is an error naming it.
    let mut bad: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    bad[3] = "{\"type\": \"telemetry\", \"t_us\": \"soon\"}".into();
    let err = FlightLog::read_jsonl(bad.join("\n").as_bytes(), true).unwrap_err();
    assert!(err.to_string().contains("line 4"), "{err}");
}
