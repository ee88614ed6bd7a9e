//! Loads one model, embeds the three reference sentences and prints the
//! cosines and timings. Used to measure peak RSS:
//!
//! `/usr/bin/time -v target/release/examples/embed_once mpnet`

use std::time::Instant;

use srdrone_embed::{cosine, models_dir, Embedder, ModelKind};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let kind: ModelKind = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "mpnet".into())
        .parse()?;
    let t0 = Instant::now();
    let e = Embedder::load(kind, &models_dir()?)?;
    let load = t0.elapsed();
    let s = [
        "The weather is lovely today.",
        "It's so sunny outside!",
        "He drove to the stadium.",
    ];
    let t1 = Instant::now();
    let v = e.embed(&s)?;
    let run = t1.elapsed();
    println!(
        "{kind}: dim {} load {:.0} ms embed(3) {:.1} ms cosines {:.4} {:.4} {:.4}",
        e.dim(),
        load.as_secs_f64() * 1e3,
        run.as_secs_f64() * 1e3,
        cosine(&v[0], &v[1])?,
        cosine(&v[0], &v[2])?,
        cosine(&v[1], &v[2])?
    );
    Ok(())
}
