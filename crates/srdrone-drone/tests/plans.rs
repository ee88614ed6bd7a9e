//! The reference plans under `tasks/plans/`: every correct plan passes its
//! task oracle on at least 9 of 10 seeds; every flawed plan is rejected on
//! at least 8 of 10 seeds, by the criterion its flaw names.

mod common;

use std::collections::BTreeMap;

use srdrone_eval::oracle::check;

/// The criterion kind each flaw must fail (the "right reason").
fn expected_failure(plan: &str) -> &'static [&'static str] {
    match plan {
        "t01-flaw-wrong-direction.xml" => &["visit_in_order"],
        "t01-flaw-wrong-order.xml" => &["visit_in_order", "stay_near_path"],
        "t02-flaw-open-loop.xml" => &["visit_cycle"],
        "t02-flaw-wrong-size.xml" => &["visit_cycle"],
        "t03-flaw-through-nfz.xml" => &["avoid_no_fly_zones"],
        "t03-flaw-over-nfz.xml" => &["avoid_no_fly_zones"],
        "t04-flaw-missing-search-loop.xml" | "t04-flaw-sequence-not-fallback.xml" => &["detect"],
        "t05-flaw-missing-search-loop.xml" | "t05-flaw-detect-while-turning.xml" => &["detect"],
        "t06-flaw-missing-search-loop.xml" | "t06-flaw-wrong-altitude.xml" => &["detect"],
        "t07-flaw-too-low.xml" => &["no_collision", "pass_over"],
        "t07-flaw-too-high.xml" => &["pass_over"],
        "t08-flaw-straight-through.xml" => &["no_collision", "clearance"],
        "t08-flaw-tight-detour.xml" => &["clearance", "no_collision"],
        "t09-flaw-too-low.xml" => &["no_collision", "cross_frame"],
        "t09-flaw-over-frame.xml" => &["cross_frame"],
        "t10-flaw-missing-search-loop.xml" | "t10-flaw-stops-at-frame.xml" => &["cross_frame"],
        "t11-flaw-through-nfz.xml" => &["avoid_no_fly_zones"],
        "t11-flaw-blind-landing.xml" => &["land_on"],
        _ => &[],
    }
}

#[test]
fn reference_plans_pass_and_flawed_plans_fail_for_the_right_reason() {
    let tasks = srdrone_eval::load_tasks_dir(common::root().join("tasks")).unwrap();
    let mut plans: Vec<String> = std::fs::read_dir(common::root().join("tasks/plans"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".xml"))
        .collect();
    plans.sort();
    let mut per_task: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    let mut problems = Vec::new();
    for name in &plans {
        let tid = format!("T{}", &name[1..3]);
        let task = tasks.iter().find(|t| t.id == tid).expect(name);
        let xml = common::plan(name);
        let correct = name.contains("-correct");
        let flaw = name.contains("-flaw-");
        assert!(correct || flaw, "{name}: neither -correct nor -flaw-");
        let want = expected_failure(name);
        assert!(
            correct || !want.is_empty(),
            "{name}: no expected failure listed"
        );
        let mut good = 0;
        let mut details = Vec::new();
        for seed in 0..10 {
            let log = common::fly(task, &xml, seed);
            let v = check(task, &log);
            let ok = if correct {
                v.success
            } else {
                !v.success
                    && v.criteria
                        .iter()
                        .any(|c| !c.passed && want.contains(&c.kind.as_str()))
            };
            if ok {
                good += 1;
            } else {
                details.push(format!("seed {seed}: {}", v.reason));
            }
        }
        // T10's frame has a random yaw: its correct plan lines up on the
        // normal that ForwardDetectFrame estimates (FrameApproach/FrameExit).
        let need = if correct { 9 } else { 8 };
        if good < need {
            problems.push(format!("{name}: {good}/10 ({})", details.join(" | ")));
        }
        let e = per_task.entry(tid).or_default();
        if correct {
            e.0 += 1;
        } else {
            e.1 += 1;
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert_eq!(per_task.len(), 11, "{per_task:?}");
    for (t, (c, f)) in per_task {
        assert!(c >= 1 && f >= 2, "{t}: {c} correct, {f} flawed plans");
    }
}
