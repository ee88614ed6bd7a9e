//! The transformer encoders: MPNet (all-mpnet-base-v2) and BERT
//! (all-MiniLM-L6-v2), written on candle-nn primitives.
//!
//! Both are post-LayerNorm encoders with identical layers; they differ in
//! their embeddings and attention bias:
//!
//! * **MPNet**: word + position embeddings, where position ids start at
//!   `padding_idx + 1` and padding tokens get `padding_idx`; no token types.
//!   Every layer adds a shared relative-position bias (T5-style buckets,
//!   bidirectional, `max_distance` 128) to the attention scores.
//! * **BERT**: word + absolute position (0, 1, …) + token-type-0 embeddings.

use candle_core::{DType, Device, Module, Tensor, D};
use candle_nn::{Embedding, LayerNorm, Linear, VarBuilder};
use serde::Deserialize;

/// `candle_core::Result`, the error type of everything in this module.
pub(crate) type CResult<T> = candle_core::Result<T>;

/// Additive attention bias for padded keys (exp of it is exactly 0).
const MASKED: f32 = -1.0e30;

/// MPNet's relative attention `max_distance` (fixed in the reference code).
pub(crate) const MPNET_MAX_DISTANCE: usize = 128;

/// The subset of a Hugging Face `config.json` both encoders need.
#[derive(Debug, Clone, Deserialize)]
pub(crate) struct Config {
    pub vocab_size: usize,
    pub hidden_size: usize,
    pub num_hidden_layers: usize,
    pub num_attention_heads: usize,
    pub intermediate_size: usize,
    pub max_position_embeddings: usize,
    pub layer_norm_eps: f64,
    #[serde(default)]
    pub pad_token_id: Option<u32>,
    #[serde(default)]
    pub hidden_act: Option<String>,
    #[serde(default)]
    pub relative_attention_num_buckets: Option<usize>,
    #[serde(default)]
    pub type_vocab_size: Option<usize>,
    #[serde(default)]
    pub model_type: Option<String>,
}

impl Config {
    /// Checks what the encoders assume; returns a message on failure.
    pub(crate) fn validate(&self) -> Result<(), String> {
        if self.num_attention_heads == 0
            || !self.hidden_size.is_multiple_of(self.num_attention_heads)
        {
            return Err(format!(
                "hidden_size {} is not a multiple of num_attention_heads {}",
                self.hidden_size, self.num_attention_heads
            ));
        }
        match self.hidden_act.as_deref() {
            None | Some("gelu") => {}
            Some(other) => {
                return Err(format!(
                    "hidden_act `{other}` is not supported (only `gelu`)"
                ))
            }
        }
        if self.num_hidden_layers == 0 || self.vocab_size == 0 {
            return Err("num_hidden_layers and vocab_size must be positive".into());
        }
        Ok(())
    }
}

/// One post-LayerNorm transformer layer (identical in MPNet and BERT up to
/// tensor names).
#[derive(Debug, Clone)]
pub(crate) struct Layer {
    q: Linear,
    k: Linear,
    v: Linear,
    o: Linear,
    attn_ln: LayerNorm,
    inter: Linear,
    out: Linear,
    out_ln: LayerNorm,
    heads: usize,
    head_dim: usize,
}

/// Tensor names of one layer, relative to `encoder.layer.<i>`.
struct LayerNames {
    q: &'static str,
    k: &'static str,
    v: &'static str,
    o: &'static str,
    attn_ln: &'static str,
}

const MPNET_NAMES: LayerNames = LayerNames {
    q: "attention.attn.q",
    k: "attention.attn.k",
    v: "attention.attn.v",
    o: "attention.attn.o",
    attn_ln: "attention.LayerNorm",
};

const BERT_NAMES: LayerNames = LayerNames {
    q: "attention.self.query",
    k: "attention.self.key",
    v: "attention.self.value",
    o: "attention.output.dense",
    attn_ln: "attention.output.LayerNorm",
};

impl Layer {
    fn load(vb: VarBuilder, cfg: &Config, names: &LayerNames) -> CResult<Self> {
        let h = cfg.hidden_size;
        let ln = |name: &str| candle_nn::layer_norm(h, cfg.layer_norm_eps, vb.pp(name));
        Ok(Layer {
            q: candle_nn::linear(h, h, vb.pp(names.q))?,
            k: candle_nn::linear(h, h, vb.pp(names.k))?,
            v: candle_nn::linear(h, h, vb.pp(names.v))?,
            o: candle_nn::linear(h, h, vb.pp(names.o))?,
            attn_ln: ln(names.attn_ln)?,
            inter: candle_nn::linear(h, cfg.intermediate_size, vb.pp("intermediate.dense"))?,
            out: candle_nn::linear(cfg.intermediate_size, h, vb.pp("output.dense"))?,
            out_ln: ln("output.LayerNorm")?,
            heads: cfg.num_attention_heads,
            head_dim: h / cfg.num_attention_heads,
        })
    }

    /// `x`: `[batch, seq, hidden]`; `bias`: additive attention bias
    /// broadcastable to `[batch, heads, seq, seq]`.
    fn forward(&self, x: &Tensor, bias: &Tensor) -> CResult<Tensor> {
        let (b, s, h) = x.dims3()?;
        let split = |t: Tensor| -> CResult<Tensor> {
            t.reshape((b, s, self.heads, self.head_dim))?
                .transpose(1, 2)?
                .contiguous()
        };
        let q = split(self.q.forward(x)?)?;
        let k = split(self.k.forward(x)?)?;
        let v = split(self.v.forward(x)?)?;
        let scale = 1.0 / (self.head_dim as f64).sqrt();
        let scores = (q.matmul(&k.t()?)? * scale)?.broadcast_add(bias)?;
        let probs = candle_nn::ops::softmax_last_dim(&scores)?;
        let ctx = probs
            .matmul(&v)?
            .transpose(1, 2)?
            .contiguous()?
            .reshape((b, s, h))?;
        let attn = self.attn_ln.forward(&(self.o.forward(&ctx)? + x)?)?;
        let inter = self.inter.forward(&attn)?.gelu_erf()?;
        self.out_ln.forward(&(self.out.forward(&inter)? + &attn)?)
    }
}

/// Additive key mask `[batch, 1, 1, seq]` from a `[batch, seq]` 0/1 mask.
fn key_mask_bias(mask: &Tensor) -> CResult<Tensor> {
    let (b, s) = mask.dims2()?;
    // (1 - mask) * MASKED
    let bias = ((mask.ones_like()? - mask)? * f64::from(MASKED))?;
    bias.reshape((b, 1, 1, s))
}

/// MPNet's relative position bucket, as in the reference implementation:
/// half the buckets for keys after the query, exact buckets for distances
/// under `num_buckets / 4`, logarithmic up to `max_distance`.
/// `relative_position` is `key_position - query_position`.
pub(crate) fn relative_position_bucket(
    relative_position: i64,
    num_buckets: usize,
    max_distance: usize,
) -> usize {
    let half = (num_buckets / 2) as i64;
    let n = -relative_position;
    let mut ret = if n < 0 { half } else { 0 };
    let n = n.abs();
    let max_exact = half / 2;
    if n < max_exact {
        ret += n;
    } else {
        // Computed in f32 like the reference (torch float32 tensor ops).
        let ratio = (n as f32 / max_exact as f32).ln()
            / ((max_distance as f64 / max_exact as f64).ln() as f32);
        let large = max_exact + (ratio * (half - max_exact) as f32) as i64;
        ret += large.min(half - 1);
    }
    ret as usize
}

/// MPNet position ids for one padded sequence: `padding_idx + 1, + 2, …` for
/// real tokens, `padding_idx` for padding tokens.
pub(crate) fn mpnet_position_ids(ids: &[u32], padding_idx: u32) -> Vec<u32> {
    let mut count = 0u32;
    ids.iter()
        .map(|&id| {
            if id == padding_idx {
                padding_idx
            } else {
                count += 1;
                padding_idx + count
            }
        })
        .collect()
}

/// The MPNet encoder.
#[derive(Debug, Clone)]
pub(crate) struct Mpnet {
    word: Embedding,
    position: Embedding,
    ln: LayerNorm,
    layers: Vec<Layer>,
    /// `[num_buckets, heads]`.
    relative_bias: Tensor,
    num_buckets: usize,
    padding_idx: u32,
    max_positions: usize,
}

impl Mpnet {
    pub(crate) fn load(vb: VarBuilder, cfg: &Config) -> CResult<Self> {
        let vb = if vb.contains_tensor("mpnet.embeddings.word_embeddings.weight") {
            vb.pp("mpnet")
        } else {
            vb
        };
        let h = cfg.hidden_size;
        let emb = vb.pp("embeddings");
        let num_buckets = cfg.relative_attention_num_buckets.unwrap_or(32);
        let encoder = vb.pp("encoder");
        let layers = (0..cfg.num_hidden_layers)
            .map(|i| Layer::load(encoder.pp(format!("layer.{i}")), cfg, &MPNET_NAMES))
            .collect::<CResult<Vec<_>>>()?;
        Ok(Mpnet {
            word: candle_nn::embedding(cfg.vocab_size, h, emb.pp("word_embeddings"))?,
            position: candle_nn::embedding(
                cfg.max_position_embeddings,
                h,
                emb.pp("position_embeddings"),
            )?,
            ln: candle_nn::layer_norm(h, cfg.layer_norm_eps, emb.pp("LayerNorm"))?,
            layers,
            relative_bias: encoder.get(
                (num_buckets, cfg.num_attention_heads),
                "relative_attention_bias.weight",
            )?,
            num_buckets,
            padding_idx: cfg.pad_token_id.unwrap_or(1),
            max_positions: cfg.max_position_embeddings,
        })
    }

    /// Longest input (tokens) the position table allows.
    pub(crate) fn max_len(&self) -> usize {
        self.max_positions
            .saturating_sub(self.padding_idx as usize + 1)
    }

    pub(crate) fn padding_idx(&self) -> u32 {
        self.padding_idx
    }

    /// `[1, heads, seq, seq]` relative position bias.
    fn position_bias(&self, seq: usize, device: &Device) -> CResult<Tensor> {
        let mut buckets = Vec::with_capacity(seq * seq);
        for q in 0..seq as i64 {
            for k in 0..seq as i64 {
                buckets.push(
                    relative_position_bucket(k - q, self.num_buckets, MPNET_MAX_DISTANCE) as u32,
                );
            }
        }
        let buckets = Tensor::from_vec(buckets, seq * seq, device)?;
        let heads = self.relative_bias.dim(1)?;
        self.relative_bias
            .index_select(&buckets, 0)? // [seq*seq, heads]
            .reshape((seq, seq, heads))?
            .permute((2, 0, 1))?
            .contiguous()?
            .unsqueeze(0)
    }

    /// `ids`: padded token ids, row-major `[batch][seq]`; `mask`: `[batch,
    /// seq]` f32 0/1. Returns the last hidden state `[batch, seq, hidden]`.
    pub(crate) fn forward(&self, ids: &[Vec<u32>], mask: &Tensor) -> CResult<Tensor> {
        let device = mask.device();
        let (b, s) = mask.dims2()?;
        let flat: Vec<u32> = ids.iter().flatten().copied().collect();
        let pos: Vec<u32> = ids
            .iter()
            .flat_map(|row| mpnet_position_ids(row, self.padding_idx))
            .collect();
        let ids_t = Tensor::from_vec(flat, (b, s), device)?;
        let pos_t = Tensor::from_vec(pos, (b, s), device)?;
        let x = (self.word.forward(&ids_t)? + self.position.forward(&pos_t)?)?;
        let mut x = self.ln.forward(&x)?;
        let bias = self
            .position_bias(s, device)?
            .broadcast_add(&key_mask_bias(mask)?)?;
        for layer in &self.layers {
            x = layer.forward(&x, &bias)?;
        }
        Ok(x)
    }
}

/// The BERT encoder.
#[derive(Debug, Clone)]
pub(crate) struct Bert {
    word: Embedding,
    position: Embedding,
    /// Row 0 of the token-type table, `[hidden]`.
    token_type0: Tensor,
    ln: LayerNorm,
    layers: Vec<Layer>,
    padding_idx: u32,
    max_positions: usize,
}

impl Bert {
    pub(crate) fn load(vb: VarBuilder, cfg: &Config) -> CResult<Self> {
        let vb = if vb.contains_tensor("bert.embeddings.word_embeddings.weight") {
            vb.pp("bert")
        } else {
            vb
        };
        let h = cfg.hidden_size;
        let emb = vb.pp("embeddings");
        let types = emb.get(
            (cfg.type_vocab_size.unwrap_or(2), h),
            "token_type_embeddings.weight",
        )?;
        let encoder = vb.pp("encoder");
        let layers = (0..cfg.num_hidden_layers)
            .map(|i| Layer::load(encoder.pp(format!("layer.{i}")), cfg, &BERT_NAMES))
            .collect::<CResult<Vec<_>>>()?;
        Ok(Bert {
            word: candle_nn::embedding(cfg.vocab_size, h, emb.pp("word_embeddings"))?,
            position: candle_nn::embedding(
                cfg.max_position_embeddings,
                h,
                emb.pp("position_embeddings"),
            )?,
            token_type0: types.get(0)?,
            ln: candle_nn::layer_norm(h, cfg.layer_norm_eps, emb.pp("LayerNorm"))?,
            layers,
            padding_idx: cfg.pad_token_id.unwrap_or(0),
            max_positions: cfg.max_position_embeddings,
        })
    }

    pub(crate) fn max_len(&self) -> usize {
        self.max_positions
    }

    pub(crate) fn padding_idx(&self) -> u32 {
        self.padding_idx
    }

    /// Same contract as [`Mpnet::forward`].
    pub(crate) fn forward(&self, ids: &[Vec<u32>], mask: &Tensor) -> CResult<Tensor> {
        let device = mask.device();
        let (b, s) = mask.dims2()?;
        let flat: Vec<u32> = ids.iter().flatten().copied().collect();
        let ids_t = Tensor::from_vec(flat, (b, s), device)?;
        let pos_t = Tensor::arange(0u32, s as u32, device)?;
        let x = self
            .word
            .forward(&ids_t)?
            .broadcast_add(&self.position.forward(&pos_t)?)?
            .broadcast_add(&self.token_type0)?;
        let mut x = self.ln.forward(&x)?;
        let bias = key_mask_bias(mask)?;
        for layer in &self.layers {
            x = layer.forward(&x, &bias)?;
        }
        Ok(x)
    }
}

/// Mean of the token vectors over the mask, then L2 normalisation
/// (sentence-transformers' Pooling(mean) + Normalize). `hidden`:
/// `[batch, seq, dim]`, `mask`: `[batch, seq]` f32. Returns `[batch, dim]`.
pub(crate) fn mean_pool_normalize(hidden: &Tensor, mask: &Tensor) -> CResult<Tensor> {
    let m = mask.to_dtype(DType::F32)?.unsqueeze(2)?; // [b, s, 1]
    let summed = hidden.broadcast_mul(&m)?.sum(1)?; // [b, dim]
    let counts = m.sum(1)?.clamp(1e-9f32, f32::MAX)?; // [b, 1]
    let mean = summed.broadcast_div(&counts)?;
    let norm = mean
        .sqr()?
        .sum_keepdim(D::Minus1)?
        .sqrt()?
        .clamp(1e-12f32, f32::MAX)?;
    mean.broadcast_div(&norm)
}
