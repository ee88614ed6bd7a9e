//! `srdrone embed`: embed sentences and print the dimension and the cosine
//! similarity matrix, so the published values can be checked by hand.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use srdrone_embed::{cosine_matrix, EmbedError, Embedder, ModelKind};

/// Arguments of `srdrone embed`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Model: `mpnet` (all-mpnet-base-v2, 768 dims) or `minilm`
    /// (all-MiniLM-L6-v2, 384 dims).
    #[arg(long, default_value = "mpnet", value_parser = parse_kind)]
    model: ModelKind,
    /// Models directory (default: $SRDRONE_MODELS, else
    /// $XDG_DATA_HOME/srdrone/models, else ~/.local/share/srdrone/models).
    #[arg(long)]
    models_dir: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// With --json: include the embedding vectors.
    #[arg(long, requires = "json")]
    vectors: bool,
    /// The sentences to embed.
    #[arg(required = true, value_name = "SENTENCE")]
    sentences: Vec<String>,
}

fn parse_kind(s: &str) -> Result<ModelKind, String> {
    s.parse()
}

/// Runs `srdrone embed`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match embed(&args) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(err) => {
            if args.json {
                let obj = serde_json::json!({
                    "success": false,
                    "model": args.model.dir_name(),
                    "error": err.to_string(),
                });
                println!("{obj}");
            } else {
                eprintln!("error: {err}");
            }
            Ok(ExitCode::from(2))
        }
    }
}

fn embed(args: &Args) -> Result<(), EmbedError> {
    let dir = match &args.models_dir {
        Some(d) => d.clone(),
        None => srdrone_embed::models_dir()?,
    };
    let t0 = Instant::now();
    let embedder = Embedder::load(args.model, &dir)?;
    let load_ms = t0.elapsed().as_secs_f64() * 1e3;
    let sentences: Vec<&str> = args.sentences.iter().map(String::as_str).collect();
    let tokens: Vec<usize> = embedder
        .tokenize(&sentences)?
        .iter()
        .map(Vec::len)
        .collect();
    let t1 = Instant::now();
    let vectors = embedder.embed(&sentences)?;
    let embed_ms = t1.elapsed().as_secs_f64() * 1e3;
    let matrix = cosine_matrix(&vectors)?;

    if args.json {
        let rounded: Vec<Vec<f64>> = matrix
            .iter()
            .map(|r| {
                r.iter()
                    .map(|&c| (f64::from(c) * 1e6).round() / 1e6)
                    .collect()
            })
            .collect();
        let mut obj = serde_json::json!({
            "success": true,
            "model": args.model.dir_name(),
            "hub_name": args.model.hub_name(),
            "dimension": embedder.dim(),
            "sentences": sentences,
            "tokens": tokens,
            "cosine": rounded,
            "load_ms": (load_ms * 10.0).round() / 10.0,
            "embed_ms": (embed_ms * 10.0).round() / 10.0,
        });
        if args.vectors {
            obj["vectors"] = serde_json::json!(vectors);
        }
        println!("{obj}");
        return Ok(());
    }

    println!(
        "model: {} ({})",
        args.model.dir_name(),
        args.model.hub_name()
    );
    println!("dimension: {}", embedder.dim());
    println!(
        "loaded in {load_ms:.0} ms; embedded {} sentence(s) in {embed_ms:.0} ms",
        sentences.len()
    );
    println!();
    for (i, (s, n)) in sentences.iter().zip(&tokens).enumerate() {
        println!("[{i}] ({n} tokens) {s}");
    }
    println!();
    println!("cosine similarity:");
    let mut header = String::from("     ");
    for j in 0..matrix.len() {
        header.push_str(&format!("{:>8}", format!("[{j}]")));
    }
    println!("{header}");
    for (i, row) in matrix.iter().enumerate() {
        let mut line = format!("{:<5}", format!("[{i}]"));
        for c in row {
            line.push_str(&format!("{c:>8.4}"));
        }
        println!("{line}");
    }
    Ok(())
}
