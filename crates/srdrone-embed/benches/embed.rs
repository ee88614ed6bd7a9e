//! Benchmarks of the real models (skipped when they are not provisioned):
//! model load time and per-sentence latency at 15 and 60 tokens.
//!
//! `cargo bench -p srdrone-embed --bench embed` (2 threads unless
//! `RAYON_NUM_THREADS` says otherwise).

use std::time::Duration;

use criterion::{criterion_group, Criterion};
use srdrone_embed::{check_installed, models_dir, Embedder, ModelKind};

const WORDS: &str = "the drone takes off from the landing pad, climbs to twenty metres, \
    flies north along the river until it sees the red bridge, circles the tower twice \
    while filming the crowd below, then checks its battery level and returns home to \
    land gently beside the blue truck near the old warehouse at the end of the road \
    where the operator waits with a tablet and a spare set of propellers for the next \
    mission planned after lunch today";

/// A sentence of exactly `n` tokens: the longest word prefix of `WORDS`
/// with at most `n` tokens, padded with one-token words `a`.
fn sentence_of(embedder: &Embedder, n: usize) -> String {
    let count = |s: &str| embedder.tokenize(&[s]).unwrap()[0].len();
    let words: Vec<&str> = WORDS.split_whitespace().collect();
    let mut s = (1..=words.len())
        .rev()
        .map(|k| words[..k].join(" "))
        .find(|s| count(s) <= n)
        .expect("first word fits");
    while count(&s) < n {
        s.push_str(" a");
    }
    assert_eq!(count(&s), n, "sentence of {n} tokens");
    s
}

fn bench(c: &mut Criterion) {
    let dir = match models_dir() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("SKIPPED embed benches: {e}");
            return;
        }
    };
    for kind in ModelKind::ALL {
        if let Err(e) = check_installed(kind, &dir) {
            eprintln!("SKIPPED {kind} benches: {e}");
            continue;
        }
        let mut g = c.benchmark_group(kind.cli_name());
        g.sample_size(10)
            .measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_secs(1));
        g.bench_function("load", |b| b.iter(|| Embedder::load(kind, &dir).unwrap()));
        g.finish();

        let embedder = Embedder::load(kind, &dir).unwrap();
        let mut g = c.benchmark_group(kind.cli_name());
        g.sample_size(20)
            .measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_secs(1));
        for n in [15usize, 60] {
            let s = sentence_of(&embedder, n);
            g.bench_function(format!("embed_1x{n}_tokens"), |b| {
                b.iter(|| embedder.embed(&[s.as_str()]).unwrap())
            });
        }
        // Throughput of a batch of 32 sentences of 15 tokens (per-sentence
        // cost = time / 32).
        let s = sentence_of(&embedder, 15);
        let batch: Vec<&str> = vec![s.as_str(); 32];
        g.bench_function("embed_32x15_tokens", |b| {
            b.iter(|| embedder.embed(&batch).unwrap())
        });
        g.finish();
    }
}

criterion_group!(benches, bench);

fn main() {
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        // Before any thread pool exists; single-threaded here.
        std::env::set_var("RAYON_NUM_THREADS", "2");
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
