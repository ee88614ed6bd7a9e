//! CMSR over one hour of 50 Hz telemetry with 500 actions (target ≤ 50 ms),
//! the oracle on the same flight, and token accounting.
//!
//! `cargo bench -p srdrone-eval --bench cmsr`

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use srdrone_eval::{cmsr, synthetic, tokens, Trace};

fn bench(c: &mut Criterion) {
    let hour = synthetic::patrol(3600.0, 500);
    let short = synthetic::patrol(30.0, 10);
    let mut g = c.benchmark_group("cmsr");
    g.measurement_time(Duration::from_secs(3)).sample_size(20);
    g.bench_function("narrate_1h_50hz_500_actions", |b| {
        b.iter(|| {
            let trace = Trace::from_log(&hour);
            cmsr::narrate(&trace, &hour)
        })
    });
    g.bench_function("narrate_30s_10_actions", |b| {
        b.iter(|| cmsr::narrate(&Trace::from_log(&short), &short))
    });
    g.bench_function("token_report_1h", |b| {
        b.iter(|| tokens::token_report_for(&hour))
    });
    g.finish();
    let r = tokens::token_report_for(&hour);
    eprintln!(
        "1 h flight: T_sem {} tokens, filtered {} tokens, raw {} tokens ({:.3} % / {:.3} % of raw)",
        r.t_sem,
        r.filtered,
        r.raw,
        r.t_sem_percent_of_raw(),
        r.filtered_percent_of_raw()
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
