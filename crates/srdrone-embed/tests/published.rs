//! The real models against sentence-transformers' documented output.
//!
//! These need the models provisioned (`bash scripts/provision-models.sh`).
//! Without them each test prints a notice and passes, unless
//! `SRDRONE_REQUIRE_MODELS=1` (CI sets it), in which case it fails.

use srdrone_embed::{check_installed, cosine, models_dir, Embedder, ModelKind};

const SENTENCES: [&str; 3] = [
    "The weather is lovely today.",
    "It's so sunny outside!",
    "He drove to the stadium.",
];
const TOLERANCE: f32 = 0.0005;

/// Loads `kind`, or returns `None` (after a notice) when it is not
/// installed and not required.
fn load(kind: ModelKind) -> Option<Embedder> {
    let required = std::env::var("SRDRONE_REQUIRE_MODELS").is_ok_and(|v| v == "1");
    let dir = match models_dir() {
        Ok(d) => d,
        Err(e) if required => panic!("SRDRONE_REQUIRE_MODELS=1 but {e}"),
        Err(e) => {
            eprintln!("SKIPPED published-value test for {kind}: {e}");
            return None;
        }
    };
    if let Err(e) = check_installed(kind, &dir) {
        if required {
            panic!("SRDRONE_REQUIRE_MODELS=1 but {e}");
        }
        eprintln!("SKIPPED published-value test for {kind}: {e}");
        return None;
    }
    Some(Embedder::load(kind, &dir).unwrap_or_else(|e| panic!("loading {kind}: {e}")))
}

fn check(kind: ModelKind, expected: [f32; 3]) {
    let Some(embedder) = load(kind) else { return };
    assert_eq!(embedder.dim(), kind.dim());
    let v = embedder.embed(&SENTENCES).unwrap();
    for e in &v {
        assert_eq!(e.len(), kind.dim());
        let norm: f32 = e.iter().map(|x| x * x).sum::<f32>().sqrt();
        assert!((norm - 1.0).abs() < 1e-4, "{kind}: norm {norm}");
    }
    let got = [
        cosine(&v[0], &v[1]).unwrap(),
        cosine(&v[0], &v[2]).unwrap(),
        cosine(&v[1], &v[2]).unwrap(),
    ];
    eprintln!("{kind}: cosines (0,1) (0,2) (1,2) = {got:?}");
    for (i, (g, e)) in got.iter().zip(expected).enumerate() {
        assert!(
            (g - e).abs() <= TOLERANCE,
            "{kind}: cosine pair {i} is {g:.5}, published {e:.4} (±{TOLERANCE})"
        );
    }
    // One sentence alone gives the same vector as inside the batch (padding
    // and batching do not leak into the result).
    let alone = embedder.embed_one(SENTENCES[1]).unwrap();
    let same = cosine(&alone, &v[1]).unwrap();
    assert!(same > 0.99999, "{kind}: batched vs alone cosine {same}");
}

#[test]
fn all_mpnet_base_v2_matches_published_similarities() {
    check(ModelKind::Mpnet, [0.6817, 0.0492, 0.0421]);
}

#[test]
fn all_minilm_l6_v2_matches_published_similarities() {
    check(ModelKind::MiniLm, [0.6660, 0.1046, 0.1411]);
}
