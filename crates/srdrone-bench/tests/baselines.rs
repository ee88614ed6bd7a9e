//! The baselines with a reasoner that answers free completions (their own
//! prompts), with scripted replies; resuming after a provider failure.

use std::path::{Path, PathBuf};

use srdrone_bench::{
    load_tasks, read_pool, run_episode, run_suite, BenchTask, EpisodeEnv, Method, SuiteSpec,
    REASONER_ERROR,
};
use srdrone_reason::{Completion, Received, Role, Scripted, ScriptedReasoner};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn task(id: &str) -> BenchTask {
    let r = root();
    let ids = vec![id.to_string()];
    load_tasks(&r.join("tasks"), Some(&ids), Some(&r.join("profiles")))
        .unwrap()
        .remove(0)
}

fn text(t: &str) -> Scripted {
    Scripted::Complete(Completion {
        text: t.into(),
        json: None,
    })
}

fn prompts(r: &ScriptedReasoner) -> Vec<String> {
    r.received()
        .into_iter()
        .filter_map(|x| match x {
            Received::Complete(c) => Some(c.user),
            _ => None,
        })
        .collect()
}

#[test]
fn chatfly_flies_the_llm_program_once_and_rejects_an_invalid_one() {
    let t01 = task("T01");
    let pool = vec![];
    let r = ScriptedReasoner::new([text("```minispec\nto('0;0;1.0');mf(2);ml(2);la\n```")]);
    let env = EpisodeEnv {
        reasoner: &r,
        experience_jsonl: None,
        max_refinements: 5,
        k: 3,
        pool: &pool,
    };
    let res = run_episode(Method::Chatfly, &t01, 0, &env).unwrap();
    assert_eq!(res.flights.len(), 1, "{res:?}");
    assert!(res.flights[0].oracle_success, "{:?}", res.flights[0]);
    assert_eq!(res.program, "to('0;0;1.0');mf(2);ml(2);la");
    assert_eq!(res.usage.calls, 1);
    let p = &prompts(&r)[0];
    assert!(
        p.contains("MiniSpec syntax") && p.contains("abbr:mf,name:move_forward"),
        "{p}"
    );
    assert!(p.contains(&t01.mission.instruction));

    // An unknown skill: an invalid plan, nothing flies, no second attempt.
    let r = ScriptedReasoner::new([text("to('0;0;1.0');fly_home;la")]);
    let env = EpisodeEnv {
        reasoner: &r,
        ..env
    };
    let res = run_episode(Method::Chatfly, &t01, 0, &env).unwrap();
    assert!(res.flights.is_empty());
    assert!(res.no_valid_plan && res.invalid_plans == 1, "{res:?}");
    assert!(
        res.stop_detail.contains("unknown skill `fly_home`"),
        "{}",
        res.stop_detail
    );
}

#[test]
fn llm_planner_replans_from_the_current_state_and_continues_the_flight() {
    let t04 = task("T04");
    let pool = read_pool(&root().join("data/bench/train_pool.jsonl")).unwrap();
    assert!(pool.len() >= 20, "the shipped training pool");
    let r = ScriptedReasoner::new([
        // No box in this room: the detection fails, the plan fails.
        text("TakeOff 0;0;1.0, ForwardDetect2D box, Land"),
        text("Next Plans: TurnLeft 90, Land"),
    ]);
    let env = EpisodeEnv {
        reasoner: &r,
        experience_jsonl: None,
        max_refinements: 5,
        k: 3,
        pool: &pool,
    };
    let res = run_episode(Method::LlmPlanner, &t04, 0, &env).unwrap();
    assert_eq!(res.segments.len(), 2, "{res:?}");
    assert_eq!(res.flights.len(), 2);
    assert_eq!(res.flights[0].judged_success, Some(false));
    assert!(
        res.flights[0].explanation.contains("ForwardDetect2D"),
        "{:?}",
        res.flights[0]
    );
    assert_eq!(res.stop, "no_failure_signal");
    let ps = prompts(&r);
    assert_eq!(ps.len(), 2);
    // kNN examples from the training pool, LLM-Planner's fields.
    assert!(ps[0].contains("Task description:") && ps[0].contains("Next Plans:"));
    assert_eq!(
        ps[0].matches("Task description:").count(),
        10,
        "9 examples + the query"
    );
    // The re-plan starts from the current state.
    let q = ps[1].rsplit("Task description:").next().unwrap();
    assert!(q.contains("Completed plans: TakeOff 0;0;1"), "{q}");
    assert!(
        ps[1].contains("Current state: the drone is flying at"),
        "{}",
        ps[1]
    );
    // One continued flight: re-flying it takes off once.
    let log = srdrone_bench::refly(&t04, &res).unwrap();
    let ids: Vec<&str> = log.actions.iter().map(|a| a.node_id.as_str()).collect();
    assert_eq!(ids, ["TakeOff", "ForwardDetect2D", "TurnLeft", "Land"]);

    // HLP: static prompt (no visible objects, empty completed plans), one flight.
    let r = ScriptedReasoner::new([text("TakeOff 0;0;1.0, ForwardDetect2D box, Land")]);
    let env = EpisodeEnv {
        reasoner: &r,
        ..env
    };
    let res = run_episode(Method::LlmPlannerHlp, &t04, 0, &env).unwrap();
    assert_eq!(res.flights.len(), 1);
    assert_eq!(res.stop, "static");
    assert!(!prompts(&r)[0].contains("Visible objects are"));
}

#[test]
fn a_provider_failing_mid_run_keeps_finished_episodes_and_the_rerun_continues() {
    let dir = tempfile::tempdir().unwrap();
    let tasks = vec![task("T01")];
    let spec = SuiteSpec {
        methods: vec![Method::Chatfly],
        trials: 3,
        jobs: 1,
        ..SuiteSpec::default()
    };
    let good = "to('0;0;1.0');mf(2);ml(2);la";
    // Seed 0 is answered, then the provider fails.
    let r = ScriptedReasoner::new([
        text(good),
        Scripted::Fail(Role::Complete, "503 service unavailable".into()),
        Scripted::Fail(Role::Complete, "503 service unavailable".into()),
    ]);
    let o = run_suite(&spec, &tasks, &r, None, dir.path(), &|_, _, _| {}).unwrap();
    assert_eq!(o.ran, 3);
    assert_eq!(o.reasoner_failed, 2);
    let failed: Vec<_> = o
        .results
        .iter()
        .filter(|x| x.stop == REASONER_ERROR)
        .collect();
    assert_eq!(failed.len(), 2);
    assert!(
        failed[0].stop_detail.contains("503"),
        "{}",
        failed[0].stop_detail
    );
    // The rerun keeps seed 0 and runs the two failed episodes again.
    let r = ScriptedReasoner::new([text(good), text(good)]);
    let o = run_suite(&spec, &tasks, &r, None, dir.path(), &|_, _, _| {}).unwrap();
    assert_eq!((o.ran, o.resumed, o.reasoner_failed), (2, 1, 0));
    assert_eq!(o.results.len(), 3);
    assert!(
        o.results.iter().all(|x| x.first_success() == Some(0)),
        "{:?}",
        o.results
    );
    let store = std::fs::read_to_string(dir.path().join("results.jsonl")).unwrap();
    assert_eq!(store.lines().count(), 3);
}

#[test]
fn reflect_checks_subgoals_explains_and_flies_its_correction() {
    let t01 = task("T01");
    let pool = read_pool(&root().join("data/bench/train_pool.jsonl")).unwrap();
    let tree = |body: &str| {
        format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>{body}</Sequence></BehaviorTree></root>"#
        )
    };
    let r = ScriptedReasoner::new([
        Scripted::Plan(srdrone_reason::PlanReply {
            xml: tree(
                r#"<TakeOff takeoff_target="0;0;1.0"/><MoveForward MoveForward_distance="2"/><Land/>"#,
            ),
            rationale: String::new(),
        }),
        text("Yes"), // TakeOff
        text("Yes"), // Land
        text("No"),  // the task's success condition
        text("The plan never flies left to the target point."),
        text("1. (TakeOff, 0;0;1.0)\n2. (MoveForward, 2)\n3. (MoveLeft, 2)\n4. (Land)"),
        text("Yes"),
        text("Yes"),
        text("Yes"),
    ]);
    let env = EpisodeEnv {
        reasoner: &r,
        experience_jsonl: None,
        max_refinements: 5,
        k: 3,
        pool: &pool,
    };
    let res = run_episode(Method::Reflect, &t01, 0, &env).unwrap();
    assert_eq!(res.flights.len(), 2, "{res:?}");
    assert!(!res.flights[0].oracle_success && res.flights[1].oracle_success);
    assert_eq!(res.flights[0].judged_success, Some(false));
    assert!(res.flights[0].explanation.contains("never flies left"));
    assert_eq!(res.stop, "judged_success");
    assert_eq!(res.usage.calls, 9);
    assert_eq!(r.remaining(), 0);
    let ps = prompts(&r);
    assert!(
        ps[0].contains("Action: TakeOff 0;0;1") && ps[0].contains("Q: Is the goal satisfied?"),
        "{}",
        ps[0]
    );
    assert!(
        ps[3].contains("All actions were executed successfully"),
        "{}",
        ps[3]
    );
    assert!(
        ps[4].contains("Failure reason: The plan never flies left")
            && ps[4].ends_with("Correction plan:")
    );
    let sys = r
        .received()
        .into_iter()
        .filter_map(|x| match x {
            Received::Complete(c) if c.purpose == "reflect.correction" => Some(c),
            _ => None,
        })
        .next()
        .unwrap();
    assert!(sys.system.contains("Available actions:") && sys.system.contains("Example:"));
    assert_eq!(sys.sampling.frequency_penalty, Some(0.5));
}
