//! Provisions models with the library's Rust implementation
//! (`srdrone_embed::provision::fetch`), like `srdrone models fetch`:
//!
//! `cargo run -p srdrone-embed --example fetch -- [mpnet|minilm|all]`

use srdrone_embed::{models_dir, provision, ModelKind};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let which = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    let kinds: Vec<ModelKind> = if which == "all" {
        ModelKind::ALL.to_vec()
    } else {
        vec![which.parse()?]
    };
    let dir = models_dir()?;
    for kind in kinds {
        let r = provision::fetch(kind, &dir)?;
        println!(
            "{kind}: {} {} ({} bytes, sha256 {}) in {:.1} s",
            if r.downloaded {
                "installed in"
            } else {
                "already in"
            },
            r.dir.display(),
            r.installed_bytes,
            r.sha256,
            r.seconds
        );
    }
    Ok(())
}
