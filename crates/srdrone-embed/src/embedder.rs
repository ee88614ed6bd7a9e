//! [`Embedder`]: tokenizer + encoder + pooling, the crate's main type.

use std::cmp::Reverse;
use std::path::{Path, PathBuf};

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use tokenizers::{Tokenizer, TruncationParams};

use crate::encoder::{self, Bert, Config, Mpnet};
use crate::kind::check_installed;
use crate::{EmbedError, ModelKind};

/// Sentences encoded per forward pass (after sorting by length, like
/// sentence-transformers).
pub const DEFAULT_BATCH_SIZE: usize = 32;

#[derive(Debug, Clone)]
enum Encoder {
    Mpnet(Mpnet),
    Bert(Bert),
}

/// A loaded sentence-embedding model: encodes sentences into L2-normalised
/// `f32` vectors of [`Embedder::dim`] dimensions.
///
/// Loading takes well under a second (the weights are memory-mapped and
/// copied once); encoding is batched on the CPU with candle's thread pool
/// (`RAYON_NUM_THREADS` sets its size). `Embedder` is `Send + Sync`.
#[derive(Debug, Clone)]
pub struct Embedder {
    kind: ModelKind,
    dir: PathBuf,
    tokenizer: Tokenizer,
    encoder: Encoder,
    dim: usize,
    vocab_size: usize,
    max_len: usize,
    pad_id: u32,
    batch_size: usize,
    device: Device,
}

impl Embedder {
    /// Loads `kind` from its directory under `models_dir` (see
    /// [`crate::models_dir`]). Fails with [`EmbedError::ModelMissing`] when it
    /// is not installed.
    pub fn load(kind: ModelKind, models_dir: &Path) -> Result<Embedder, EmbedError> {
        let dir = check_installed(kind, models_dir)?;
        Embedder::load_dir(kind, &dir)
    }

    /// Loads `kind` from the default models directory.
    pub fn load_default(kind: ModelKind) -> Result<Embedder, EmbedError> {
        Embedder::load(kind, &crate::models_dir()?)
    }

    /// Loads a model of `kind`'s architecture from a directory holding
    /// `config.json`, `tokenizer.json` and `model.safetensors` directly
    /// (no size check: useful for other checkpoints of the same
    /// architecture and for tests).
    pub fn load_dir(kind: ModelKind, dir: &Path) -> Result<Embedder, EmbedError> {
        let config_path = dir.join("config.json");
        let text =
            std::fs::read_to_string(&config_path).map_err(|e| EmbedError::io(&config_path, e))?;
        let cfg: Config = serde_json::from_str(&text).map_err(|e| EmbedError::Config {
            path: config_path.clone(),
            message: e.to_string(),
        })?;
        let config_err = |message: String| EmbedError::Config {
            path: config_path.clone(),
            message,
        };
        cfg.validate().map_err(config_err)?;
        let expected_type = match kind {
            ModelKind::Mpnet => "mpnet",
            ModelKind::MiniLm => "bert",
        };
        if let Some(t) = cfg.model_type.as_deref() {
            if t != expected_type {
                return Err(config_err(format!(
                    "model_type is `{t}`, but {kind} needs `{expected_type}`"
                )));
            }
        }

        let weights = dir.join("model.safetensors");
        if !weights.is_file() {
            return Err(EmbedError::io(
                &weights,
                std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            ));
        }
        let device = Device::Cpu;
        let weights_err = |e: candle_core::Error| EmbedError::Weights {
            path: weights.clone(),
            message: e.to_string(),
        };
        // SAFETY: the file is memory-mapped only while the encoder is built;
        // every tensor is copied into its own buffer before the map is
        // dropped. Concurrent modification of the file during these
        // milliseconds is the only hazard, as with any mmap.
        let vb = unsafe { VarBuilder::from_mmaped_safetensors(&[&weights], DType::F32, &device) }
            .map_err(weights_err)?;
        let encoder = match kind {
            ModelKind::Mpnet => Encoder::Mpnet(Mpnet::load(vb, &cfg).map_err(weights_err)?),
            ModelKind::MiniLm => Encoder::Bert(Bert::load(vb, &cfg).map_err(weights_err)?),
        };
        let (model_max, pad_id) = match &encoder {
            Encoder::Mpnet(m) => (m.max_len(), m.padding_idx()),
            Encoder::Bert(b) => (b.max_len(), b.padding_idx()),
        };
        let max_len = kind.max_seq_len().min(model_max);

        let tok_path = dir.join("tokenizer.json");
        let tok_err = |message: String| EmbedError::Tokenizer {
            path: tok_path.clone(),
            message,
        };
        if !tok_path.is_file() {
            return Err(EmbedError::io(
                &tok_path,
                std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            ));
        }
        let mut tokenizer = Tokenizer::from_file(&tok_path).map_err(|e| tok_err(e.to_string()))?;
        // The shipped tokenizer.json forces truncation and padding to 128;
        // sentence-transformers truncates at max_seq_length and pads per
        // batch. We pad ourselves.
        tokenizer
            .with_truncation(Some(TruncationParams {
                max_length: max_len,
                ..TruncationParams::default()
            }))
            .map_err(|e| tok_err(e.to_string()))?;
        tokenizer.with_padding(None);

        Ok(Embedder {
            kind,
            dir: dir.to_path_buf(),
            tokenizer,
            encoder,
            dim: cfg.hidden_size,
            vocab_size: cfg.vocab_size,
            max_len,
            pad_id,
            batch_size: DEFAULT_BATCH_SIZE,
            device,
        })
    }

    /// Which model this is.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// The directory the model was loaded from.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Embedding dimension (768 for MPNet, 384 for MiniLM).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Maximum tokens per sentence, special tokens included; longer
    /// sentences are truncated.
    pub fn max_seq_len(&self) -> usize {
        self.max_len
    }

    /// Sets how many sentences go through the encoder at once (at least 1).
    pub fn with_batch_size(mut self, batch_size: usize) -> Embedder {
        self.batch_size = batch_size.max(1);
        self
    }

    /// Token ids of each sentence as the encoder sees them (special tokens
    /// included, truncated to [`Embedder::max_seq_len`]).
    pub fn tokenize(&self, sentences: &[&str]) -> Result<Vec<Vec<u32>>, EmbedError> {
        sentences
            .iter()
            .enumerate()
            .map(|(index, s)| {
                let enc = self
                    .tokenizer
                    .encode(*s, true)
                    .map_err(|e| EmbedError::Tokenize {
                        index,
                        message: e.to_string(),
                    })?;
                let ids = enc.get_ids().to_vec();
                if let Some(&bad) = ids.iter().find(|&&id| id as usize >= self.vocab_size) {
                    return Err(EmbedError::Tokenize {
                        index,
                        message: format!(
                            "token id {bad} is outside the model's vocabulary of {}",
                            self.vocab_size
                        ),
                    });
                }
                Ok(ids)
            })
            .collect()
    }

    /// Embeds each sentence into an L2-normalised vector of
    /// [`Embedder::dim`] values. The output order is the input order.
    pub fn embed(&self, sentences: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        let ids = self.tokenize(sentences)?;
        self.embed_token_ids(&ids)
    }

    /// Embeds one sentence.
    pub fn embed_one(&self, sentence: &str) -> Result<Vec<f32>, EmbedError> {
        let mut v = self.embed(&[sentence])?;
        Ok(v.pop().unwrap_or_default())
    }

    /// Embeds already-tokenized sentences (as from [`Embedder::tokenize`]).
    pub fn embed_token_ids(&self, ids: &[Vec<u32>]) -> Result<Vec<Vec<f32>>, EmbedError> {
        for (index, row) in ids.iter().enumerate() {
            if row.is_empty() || row.len() > self.max_len {
                return Err(EmbedError::Tokenize {
                    index,
                    message: format!("{} tokens, expected 1..={}", row.len(), self.max_len),
                });
            }
            if let Some(&bad) = row.iter().find(|&&id| id as usize >= self.vocab_size) {
                return Err(EmbedError::Tokenize {
                    index,
                    message: format!("token id {bad} >= vocabulary size {}", self.vocab_size),
                });
            }
        }
        let mut order: Vec<usize> = (0..ids.len()).collect();
        order.sort_by_key(|&i| Reverse(ids[i].len()));
        let mut out = vec![Vec::new(); ids.len()];
        for chunk in order.chunks(self.batch_size) {
            let batch: Vec<&[u32]> = chunk.iter().map(|&i| ids[i].as_slice()).collect();
            let vectors = self
                .forward_batch(&batch)
                .map_err(|e| EmbedError::Compute {
                    kind: self.kind,
                    message: e.to_string(),
                })?;
            for (&i, v) in chunk.iter().zip(vectors) {
                out[i] = v;
            }
        }
        Ok(out)
    }

    fn forward_batch(&self, batch: &[&[u32]]) -> encoder::CResult<Vec<Vec<f32>>> {
        let seq = batch.iter().map(|r| r.len()).max().unwrap_or(0);
        let mut padded = Vec::with_capacity(batch.len());
        let mut mask = Vec::with_capacity(batch.len() * seq);
        for row in batch {
            let mut r = row.to_vec();
            r.resize(seq, self.pad_id);
            padded.push(r);
            mask.extend((0..seq).map(|j| if j < row.len() { 1f32 } else { 0f32 }));
        }
        let mask = Tensor::from_vec(mask, (batch.len(), seq), &self.device)?;
        let hidden = match &self.encoder {
            Encoder::Mpnet(m) => m.forward(&padded, &mask)?,
            Encoder::Bert(b) => b.forward(&padded, &mask)?,
        };
        encoder::mean_pool_normalize(&hidden, &mask)?.to_vec2::<f32>()
    }
}

/// Cosine similarity of two vectors (for the normalised output of
/// [`Embedder::embed`] this is their dot product). Zero vectors give 0.
pub fn cosine(a: &[f32], b: &[f32]) -> Result<f32, EmbedError> {
    if a.len() != b.len() {
        return Err(EmbedError::DimensionMismatch {
            left: a.len(),
            right: b.len(),
        });
    }
    let (mut dot, mut na, mut nb) = (0f64, 0f64, 0f64);
    for (&x, &y) in a.iter().zip(b) {
        dot += f64::from(x) * f64::from(y);
        na += f64::from(x) * f64::from(x);
        nb += f64::from(y) * f64::from(y);
    }
    if na == 0.0 || nb == 0.0 {
        return Ok(0.0);
    }
    Ok((dot / (na.sqrt() * nb.sqrt())) as f32)
}

/// The matrix of pairwise cosine similarities of `vectors`.
pub fn cosine_matrix(vectors: &[Vec<f32>]) -> Result<Vec<Vec<f32>>, EmbedError> {
    vectors
        .iter()
        .map(|a| vectors.iter().map(|b| cosine(a, b)).collect())
        .collect()
}
