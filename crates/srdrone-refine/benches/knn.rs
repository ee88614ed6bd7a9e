//! kNN retrieval over 100 000 stored 768-d embeddings (the size of
//! all-mpnet-base-v2 vectors). Target: ≤ 5 ms per query.

use criterion::{criterion_group, criterion_main, Criterion};
use srdrone_refine::experience::VectorIndex;

fn knn_100k(c: &mut Criterion) {
    let dim = 768;
    let mut ix = VectorIndex::new(dim);
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % 2001) as f32 / 1000.0 - 1.0
    };
    for id in 0..100_000 {
        let v: Vec<f32> = (0..dim).map(|_| next()).collect();
        ix.push(id, &v);
    }
    let q: Vec<f32> = (0..dim).map(|_| next()).collect();
    let mut g = c.benchmark_group("experience");
    g.sample_size(20);
    g.measurement_time(std::time::Duration::from_secs(3));
    g.bench_function("knn_k5_100k_768d", |b| b.iter(|| ix.knn(&q, 5)));
    g.finish();
}

criterion_group!(benches, knn_100k);
criterion_main!(benches);
