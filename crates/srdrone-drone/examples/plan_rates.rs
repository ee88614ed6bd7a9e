//! Flies every reference plan under `tasks/plans/` on seeds 0..N and prints
//! the oracle's success rate and the first failure reasons.
//!
//! `cargo run --release -p srdrone-drone --example plan_rates [-- FILTER [N]]`

use srdrone_drone::{fly, ExecOptions};

fn main() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let args: Vec<String> = std::env::args().collect();
    let filter = args.get(1).cloned().unwrap_or_default();
    let n: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10);
    let tasks = srdrone_eval::load_tasks_dir(root.join("tasks")).expect("tasks");
    let mut plans: Vec<_> = std::fs::read_dir(root.join("tasks/plans"))
        .expect("plans dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    plans.sort();
    for p in plans {
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if !name.contains(&filter) {
            continue;
        }
        let tid = format!("T{}", &name[1..3]);
        let Some(task) = tasks.iter().find(|t| t.id == tid) else {
            println!("{name}: no task {tid}");
            continue;
        };
        let xml = std::fs::read_to_string(&p).unwrap();
        let mut ok = 0;
        let mut reasons = Vec::new();
        let t0 = std::time::Instant::now();
        for seed in 0..n {
            let opts = ExecOptions {
                seed,
                ..Default::default()
            };
            match fly(task, &xml, &opts) {
                Ok(log) => {
                    let v = srdrone_eval::oracle::check(task, &log);
                    if v.success {
                        ok += 1;
                    } else {
                        let end = log
                            .end
                            .as_ref()
                            .map(|e| e.reason.clone())
                            .unwrap_or_default();
                        reasons.push(format!("seed {seed}: {} [end: {end}]", v.reason));
                    }
                }
                Err(e) => reasons.push(format!("seed {seed}: error {e}")),
            }
        }
        let ms = t0.elapsed().as_secs_f64() * 1000.0 / n as f64;
        println!("{name}: {ok}/{n} ({ms:.1} ms/flight)");
        for r in reasons.iter().take(3) {
            println!("    {r}");
        }
    }
}
