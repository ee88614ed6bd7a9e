//! Plans every benchmark task and variant file from its text (instruction +
//! briefing text only) and checks that each tree parses and validates.

use std::path::{Path, PathBuf};

use srdrone_bt::{parse::parse_str, validate};
use srdrone_msg::task::Task;
use srdrone_offline::{fixtures, plan, render_briefing, PlanOptions, SceneKnowledge};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn task_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect())
        .unwrap_or_default();
    v.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    v.sort();
    v
}

fn load(p: &Path) -> Task {
    let text = std::fs::read_to_string(p).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn check(task: &Task, briefing: &str, label: &str) -> String {
    let m = fixtures::reference_manifest();
    let k = SceneKnowledge::from_briefing_text(briefing);
    // The text must tell the planner every zone and obstacle the structured briefing has.
    let kinds = |objs: &[srdrone_msg::scene::SceneObject]| {
        let mut v: Vec<&str> = objs.iter().map(|o| o.shape.class_name()).collect();
        v.sort();
        v
    };
    assert_eq!(
        kinds(
            &k.objects
                .iter()
                .filter(|o| o.shape.class_name() != "frame")
                .cloned()
                .collect::<Vec<_>>()
        ),
        kinds(&task.briefing.objects),
        "{label}: objects read from the text"
    );
    let p = plan(&task.instruction, &k, &m, &PlanOptions::default())
        .unwrap_or_else(|e| panic!("{label}: {e}\n{briefing}"));
    let doc = parse_str(&p.xml).unwrap_or_else(|e| panic!("{label}: {e}\n{}", p.xml));
    let diags = validate::validate(&doc, &m);
    assert!(
        validate::is_valid(&diags),
        "{label}: {:?}\n{}",
        diags.iter().map(|d| d.to_string()).collect::<Vec<_>>(),
        p.xml
    );
    p.xml
}

#[test]
fn benchmark_tasks_plan_from_text_and_validate() {
    let files = task_files(&repo().join("tasks"));
    for f in &files {
        let t = load(f);
        let label = f.display().to_string();
        // From the prose alone …
        let xml = check(&t, &t.briefing.text, &label);
        // … and from the canonical rendering of the structured briefing.
        let rendered = render_briefing(&t.briefing, t.start, t.room);
        let xml2 = check(&t, &rendered, &label);
        if std::env::var_os("SHOW_PLANS").is_some() {
            println!("==== {label}\n{}\n{xml}", t.instruction);
            if xml != xml2 {
                println!("---- (rendered briefing)\n{xml2}");
            }
        }
    }
}

#[test]
fn variants_plan_from_text_and_validate() {
    let files = task_files(&repo().join("tasks/variants"));
    for f in &files {
        let t = load(f);
        let label = f.display().to_string();
        let xml = check(&t, &t.briefing.text, &label);
        if std::env::var_os("SHOW_PLANS").is_some() {
            println!("==== {label}\n{}\n{xml}", t.instruction);
        }
    }
}
