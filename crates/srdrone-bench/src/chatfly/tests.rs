use std::path::Path;

use srdrone_reason::{PlanRequest, Reasoner};

use super::*;
use crate::episode::{fly_plan, load_tasks, BenchTask};

fn tasks() -> Vec<BenchTask> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    load_tasks(&root.join("tasks"), None, Some(&root.join("profiles"))).unwrap()
}

#[test]
fn catalogue_covers_the_manifest_with_typefly_abbreviations() {
    let t = &tasks()[0];
    let cat = Catalogue::from_manifest(&t.mission.manifest);
    for (abbr, name) in [
        ("mf", "move_forward"),
        ("to", "take_off"),
        ("la", "land"),
        ("ft", "fly_to_coordinates"),
        ("fd", "forward_detect_2d"),
        ("fdf", "forward_detect_frame"),
        ("fa", "frame_approach"),
        ("fe", "frame_exit"),
        ("sw", "sweep"),
    ] {
        let s = cat
            .get(abbr)
            .unwrap_or_else(|| panic!("{abbr}: {:?}", cat.names()));
        assert_eq!(s.name, name);
        assert_eq!(cat.get(name).unwrap().abbr, abbr);
    }
    // Abbreviations are unique.
    let mut a: Vec<&str> = cat.skills.iter().map(|s| s.abbr.as_str()).collect();
    a.sort();
    let n = a.len();
    a.dedup();
    assert_eq!(a.len(), n);
    // Every hand-written example is valid under this catalogue.
    assert_eq!(prompt::examples(&cat).len(), 5);
    let p = prompt::planning_prompt(&cat, &t.mission.briefing, &t.mission.instruction);
    assert!(
        p.contains("abbr:mf,name:move_forward,args:[MoveForward_distance:float m in [0, 8]]"),
        "{p}"
    );
    assert!(p.trim_end().ends_with("'response':"));
    assert!(p.contains(&t.mission.instruction));
}

#[test]
fn a_program_flies_on_the_shared_nodes_and_is_recorded() {
    let ts = tasks();
    let t01 = ts.iter().find(|t| t.task.id == "T01").unwrap();
    let cat = Catalogue::from_manifest(&t01.mission.manifest);
    let f = fly_program("to('0;0;1.0');mf,2;_1=ml(2);?_1==True{la}", t01, 0, &cat).unwrap();
    assert!(f.outcome.aborted.is_none(), "{:?}", f.outcome);
    let ids: Vec<&str> = f.log.actions.iter().map(|a| a.node_id.as_str()).collect();
    assert_eq!(ids, ["TakeOff", "MoveForward", "MoveLeft", "Land"]);
    let last = f.log.actions.last().unwrap();
    assert!((last.pose.position.x - 2.0).abs() < 0.25 && (last.pose.position.y - 2.0).abs() < 0.25);
    assert_eq!(f.log.end.as_ref().unwrap().tree_status, "SUCCESS");
    assert_eq!(
        f.log.header.plan_xml,
        "to('0;0;1.0');mf,2;_1=ml(2);?_1==True{la}"
    );

    // A failing statement call aborts the program: moving before takeoff.
    let f = fly_program("mf(1);la", t01, 0, &cat).unwrap();
    let why = f.outcome.aborted.clone().unwrap();
    assert!(
        why.contains("line 1, column 1") && why.contains("mf"),
        "{why}"
    );
    assert_eq!(f.log.actions.len(), 1);
    assert_eq!(f.log.end.as_ref().unwrap().tree_status, "FAILURE");
    // An out-of-range argument is a failed call (False), not a crash.
    let f = fly_program("to('0;0;1');_1=mf(50);?_1==False{la}", t01, 0, &cat).unwrap();
    assert!(f.outcome.aborted.is_none(), "{:?}", f.outcome);
    assert!(
        f.outcome.trace.iter().any(|l| l.contains("invalid")),
        "{:?}",
        f.outcome.trace
    );

    // Static errors never fly.
    let e = fly_program("to('0;0;1');zz(3)", t01, 0, &cat).unwrap_err();
    assert!(matches!(e, ProgramError::Check(_)), "{e}");
    assert!(
        e.to_string().contains("unknown skill `zz`") && e.to_string().contains("mf (move_forward)"),
        "{e}"
    );
    let e = fly_program("to('0;0;1');mf(1,2)", t01, 0, &cat).unwrap_err();
    assert!(e.to_string().contains("takes 1 argument"), "{e}");
    let e = fly_program("to('0;0;1') mf(1)", t01, 0, &cat).unwrap_err();
    assert!(matches!(e, ProgramError::Parse(_)), "{e}");
}

#[test]
fn offline_trees_translate_and_fly_like_the_trees() {
    let reasoner = srdrone_offline::OfflineReasoner::new();
    for t in tasks() {
        let req = PlanRequest {
            instruction: t.mission.instruction.clone(),
            briefing: t.mission.briefing.clone(),
            manifest: t.mission.manifest.clone(),
            experiences: vec![],
            profile: t.mission.profile.clone(),
            notes: String::new(),
            previous: vec![],
        };
        let xml = reasoner.plan(&req).unwrap().value.xml;
        let doc = srdrone_bt::parse::parse_str(&xml).unwrap();
        let cat = Catalogue::from_manifest(&t.mission.manifest);
        let src = translate(&doc, &cat).unwrap_or_else(|e| panic!("{}: {e}\n{xml}", t.task.id));
        let seed = 3;
        let f = fly_program(&src, &t, seed, &cat)
            .unwrap_or_else(|e| panic!("{}: {e}\n{src}", t.task.id));
        let bt = fly_plan(&t, seed, &xml).unwrap();
        let a = srdrone_eval::oracle::check(&t.task, &f.log);
        let b = srdrone_eval::oracle::check(&t.task, &bt);
        assert_eq!(
            a.success, b.success,
            "{}: {} vs {}\n{src}",
            t.task.id, a.reason, b.reason
        );
        let ids = |l: &srdrone_msg::FlightLog| {
            l.actions
                .iter()
                .map(|a| a.node_id.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(ids(&f.log), ids(&bt), "{}\n{src}", t.task.id);
    }
}
