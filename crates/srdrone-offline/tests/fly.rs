//! First-plan success rates on the simulator (no refinement): plans every
//! task and variant from its text with the profile's real manifest, flies
//! 10 seeds and checks the task oracle. Slow-ish, so `#[ignore]`:
//! `cargo test -p srdrone-offline --test fly -- --ignored --nocapture`.

use std::path::Path;

use srdrone_offline::{plan, PlanOptions, SceneKnowledge};

fn run_dir(dir: &Path) -> Vec<(String, String, usize, usize, String)> {
    let mut out = Vec::new();
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for f in files {
        let task = srdrone_eval::load_task(&f).unwrap();
        let profile = srdrone_drone::Profile::resolve(
            &task.profile,
            Some(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../profiles")),
        )
        .unwrap();
        let m = srdrone_drone::profile_manifest(&profile);
        let k = SceneKnowledge::from_briefing_text(&task.briefing.text);
        let p = match plan(&task.instruction, &k, &m, &PlanOptions::default()) {
            Ok(p) => p,
            Err(e) => {
                out.push((
                    task.id.clone(),
                    format!("{:?}", task.category),
                    0,
                    10,
                    format!("plan error: {e}"),
                ));
                continue;
            }
        };
        let mut ok = 0;
        let mut why = String::new();
        for seed in 0..10 {
            let opts = srdrone_drone::ExecOptions {
                seed,
                ..Default::default()
            };
            match srdrone_drone::fly(&task, &p.xml, &opts) {
                Ok(log) => {
                    let v = srdrone_eval::oracle::check(&task, &log);
                    if v.success {
                        ok += 1;
                    } else if why.is_empty() {
                        why = format!("seed {seed}: {}", v.reason);
                    }
                }
                Err(e) => {
                    if why.is_empty() {
                        why = format!("seed {seed}: exec error {e}");
                    }
                }
            }
        }
        out.push((task.id.clone(), format!("{:?}", task.category), ok, 10, why));
    }
    out
}

#[test]
#[ignore]
fn first_plan_success_rates() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for dir in ["tasks", "tasks/variants"] {
        println!("== {dir}");
        for (id, cat, ok, n, why) in run_dir(&root.join(dir)) {
            println!("{id} {cat} {ok}/{n} {why}");
        }
    }
}
