//! Benchmark: `fly` of benchmark tasks end to end (validate, build, simulate, record).

use criterion::{criterion_group, criterion_main, Criterion};
use srdrone_drone::{fly, ExecOptions};

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("fly");
    g.sample_size(20);
    g.measurement_time(std::time::Duration::from_secs(3));
    for (task, plan) in [
        ("t01-forward-then-left", "t01-correct.xml"),
        ("t03-avoid-nfz-to-target", "t03-correct.xml"),
        ("t04-find-balloon", "t04-correct.xml"),
        ("t11-avoid-nfz-land-mark", "t11-correct.xml"),
    ] {
        let t = srdrone_eval::load_task(root().join("tasks").join(format!("{task}.toml"))).unwrap();
        let xml = std::fs::read_to_string(root().join("tasks/plans").join(plan)).unwrap();
        let opts = ExecOptions {
            seed: 1,
            ..Default::default()
        };
        g.bench_function(&t.id, |b| {
            b.iter(|| fly(&t, &xml, &opts).unwrap());
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
