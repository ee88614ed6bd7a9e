//! The offline suite under criterion.
//!
//! One whole suite run (11 tasks × 8 methods × 10 seeds, ≤ 6 flights an
//! episode) takes seconds, so criterion's minimum of 10 samples would take
//! a minute or more on the shared 2-core box. The bench times a
//! representative slice — **every task × every method × 1 seed** (88
//! episodes, all code paths: the loop, MiniSpec, continued flights) — with
//! 2 worker threads; the whole suite is 10 such slices (other seeds), so
//! its time is ≈ 10 × the slice's median (the README also gives one timed
//! full run).
//!
//! ```text
//! cargo bench -p srdrone-bench --bench suite
//! ```

use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use srdrone_bench::{load_tasks, read_pool, run_suite, Method, SuiteSpec};

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let tasks = load_tasks(&root.join("tasks"), None, Some(&root.join("profiles"))).unwrap();
    let exp = std::fs::read(root.join("data/bench/experience.jsonl")).ok();
    let pool = read_pool(&root.join("data/bench/train_pool.jsonl")).unwrap();
    let reasoner = srdrone_offline::OfflineReasoner::new();
    let spec = SuiteSpec {
        methods: Method::ALL.to_vec(),
        trials: 1,
        jobs: 2,
        pool,
        ..SuiteSpec::default()
    };
    let mut g = c.benchmark_group("suite");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(8))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("all_tasks_x_all_methods_x_1_seed", |b| {
        b.iter(|| {
            let dir = tempfile::tempdir().unwrap();
            let o = run_suite(
                &spec,
                &tasks,
                &reasoner,
                exp.as_deref(),
                dir.path(),
                &|_, _, _| {},
            )
            .unwrap();
            assert_eq!(o.ran, tasks.len() * Method::ALL.len());
            o.ran
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
