//! Unit tests of the layers on tiny random-weight models built here, checked
//! against a naive f64 re-implementation of the same maths.

use std::collections::HashMap;
use std::path::Path;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;

use crate::encoder::{
    mean_pool_normalize, mpnet_position_ids, relative_position_bucket, Bert, Config, Mpnet,
    MPNET_MAX_DISTANCE,
};
use crate::{cosine, cosine_matrix, EmbedError, Embedder, ModelKind};

const H: usize = 8;
const HEADS: usize = 2;
const INTER: usize = 16;
const LAYERS: usize = 2;
const VOCAB: usize = 24;
const MAX_POS: usize = 40;
const BUCKETS: usize = 32;

/// Tiny weights: name -> (values, shape).
type Weights = HashMap<String, (Vec<f32>, Vec<usize>)>;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40;
        v as f32 / (1u64 << 24) as f32 - 0.5
    }
}

fn config(kind: ModelKind) -> Config {
    let (model_type, pad, eps) = match kind {
        ModelKind::Mpnet => ("mpnet", 1, 1e-5),
        ModelKind::MiniLm => ("bert", 0, 1e-12),
    };
    serde_json::from_value(serde_json::json!({
        "vocab_size": VOCAB, "hidden_size": H, "num_hidden_layers": LAYERS,
        "num_attention_heads": HEADS, "intermediate_size": INTER,
        "max_position_embeddings": MAX_POS, "layer_norm_eps": eps,
        "pad_token_id": pad, "hidden_act": "gelu", "model_type": model_type,
        "relative_attention_num_buckets": BUCKETS, "type_vocab_size": 2
    }))
    .unwrap()
}

fn weights(kind: ModelKind, seed: u64) -> Weights {
    let mut rng = Rng(seed);
    let mut w = Weights::new();
    let mut put = |name: String, shape: Vec<usize>, scale: f32, offset: f32| {
        let n = shape.iter().product();
        let vals = (0..n).map(|_| offset + scale * rng.next()).collect();
        w.insert(name, (vals, shape));
    };
    put(
        "embeddings.word_embeddings.weight".into(),
        vec![VOCAB, H],
        2.0,
        0.0,
    );
    put(
        "embeddings.position_embeddings.weight".into(),
        vec![MAX_POS, H],
        2.0,
        0.0,
    );
    put("embeddings.LayerNorm.weight".into(), vec![H], 0.4, 1.0);
    put("embeddings.LayerNorm.bias".into(), vec![H], 0.4, 0.0);
    let names: [&str; 5] = match kind {
        ModelKind::Mpnet => [
            "attention.attn.q",
            "attention.attn.k",
            "attention.attn.v",
            "attention.attn.o",
            "attention.LayerNorm",
        ],
        ModelKind::MiniLm => [
            "attention.self.query",
            "attention.self.key",
            "attention.self.value",
            "attention.output.dense",
            "attention.output.LayerNorm",
        ],
    };
    if kind == ModelKind::Mpnet {
        put(
            "encoder.relative_attention_bias.weight".into(),
            vec![BUCKETS, HEADS],
            4.0,
            0.0,
        );
    } else {
        put(
            "embeddings.token_type_embeddings.weight".into(),
            vec![2, H],
            2.0,
            0.0,
        );
    }
    for l in 0..LAYERS {
        let p = format!("encoder.layer.{l}");
        for lin in &names[..4] {
            put(format!("{p}.{lin}.weight"), vec![H, H], 1.2, 0.0);
            put(format!("{p}.{lin}.bias"), vec![H], 0.4, 0.0);
        }
        put(format!("{p}.{}.weight", names[4]), vec![H], 0.4, 1.0);
        put(format!("{p}.{}.bias", names[4]), vec![H], 0.4, 0.0);
        put(
            format!("{p}.intermediate.dense.weight"),
            vec![INTER, H],
            1.2,
            0.0,
        );
        put(
            format!("{p}.intermediate.dense.bias"),
            vec![INTER],
            0.4,
            0.0,
        );
        put(format!("{p}.output.dense.weight"), vec![H, INTER], 0.8, 0.0);
        put(format!("{p}.output.dense.bias"), vec![H], 0.4, 0.0);
        put(format!("{p}.output.LayerNorm.weight"), vec![H], 0.4, 1.0);
        put(format!("{p}.output.LayerNorm.bias"), vec![H], 0.4, 0.0);
    }
    w
}

fn tensors(w: &Weights) -> HashMap<String, Tensor> {
    w.iter()
        .map(|(k, (v, s))| {
            let t = Tensor::from_vec(v.clone(), s.as_slice(), &Device::Cpu).unwrap();
            (k.clone(), t)
        })
        .collect()
}

fn var_builder(w: &Weights) -> VarBuilder<'static> {
    VarBuilder::from_tensors(tensors(w), DType::F32, &Device::Cpu)
}

// ---------- naive f64 reference ----------

fn get<'a>(w: &'a Weights, name: &str) -> &'a [f32] {
    &w.get(name).unwrap_or_else(|| panic!("no {name}")).0
}

fn layer_norm(x: &[f64], g: &[f32], b: &[f32], eps: f64) -> Vec<f64> {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    x.iter()
        .enumerate()
        .map(|(i, v)| (v - mean) / (var + eps).sqrt() * f64::from(g[i]) + f64::from(b[i]))
        .collect()
}

/// y = W x + b with W `[out, in]` row-major.
fn linear(x: &[f64], w: &[f32], b: &[f32]) -> Vec<f64> {
    let inp = x.len();
    (0..b.len())
        .map(|o| {
            f64::from(b[o])
                + (0..inp)
                    .map(|i| f64::from(w[o * inp + i]) * x[i])
                    .sum::<f64>()
        })
        .collect()
}

fn gelu(x: f64) -> f64 {
    0.5 * x * (1.0 + libm::erf(x / std::f64::consts::SQRT_2))
}

fn naive_embed(kind: ModelKind, w: &Weights, ids: &[u32]) -> Vec<f64> {
    let cfg = config(kind);
    let s = ids.len();
    let eps = cfg.layer_norm_eps;
    let word = get(w, "embeddings.word_embeddings.weight");
    let pos = get(w, "embeddings.position_embeddings.weight");
    let mut x: Vec<Vec<f64>> = (0..s)
        .map(|t| {
            let p = match kind {
                ModelKind::Mpnet => 2 + t,
                ModelKind::MiniLm => t,
            };
            (0..H)
                .map(|j| {
                    let mut v =
                        f64::from(word[ids[t] as usize * H + j]) + f64::from(pos[p * H + j]);
                    if kind == ModelKind::MiniLm {
                        v += f64::from(get(w, "embeddings.token_type_embeddings.weight")[j]);
                    }
                    v
                })
                .collect()
        })
        .collect();
    let (g, b) = (
        get(w, "embeddings.LayerNorm.weight"),
        get(w, "embeddings.LayerNorm.bias"),
    );
    x = x.iter().map(|r| layer_norm(r, g, b, eps)).collect();
    // Relative bucket per (q, k), written independently of the crate.
    let bucket = |q: usize, k: usize| -> usize {
        let n = q as i64 - k as i64; // query - key
        let mut ret = if n < 0 { 16 } else { 0 };
        let n = n.unsigned_abs() as f64;
        ret += if n < 8.0 {
            n as usize
        } else {
            (8 + ((n / 8.0).ln() / 16f64.ln() * 8.0) as usize).min(15)
        };
        ret
    };
    let rel = w
        .get("encoder.relative_attention_bias.weight")
        .map(|t| &t.0);
    let (qn, kn, vn, on, ln) = match kind {
        ModelKind::Mpnet => ("attn.q", "attn.k", "attn.v", "attn.o", "LayerNorm"),
        ModelKind::MiniLm => (
            "self.query",
            "self.key",
            "self.value",
            "output.dense",
            "output.LayerNorm",
        ),
    };
    let d = H / HEADS;
    for l in 0..LAYERS {
        let p = |n: &str| format!("encoder.layer.{l}.{n}");
        let lin = |x: &[f64], n: &str| {
            linear(
                x,
                get(w, &p(&format!("{n}.weight"))),
                get(w, &p(&format!("{n}.bias"))),
            )
        };
        let q: Vec<Vec<f64>> = x
            .iter()
            .map(|r| lin(r, &format!("attention.{qn}")))
            .collect();
        let k: Vec<Vec<f64>> = x
            .iter()
            .map(|r| lin(r, &format!("attention.{kn}")))
            .collect();
        let v: Vec<Vec<f64>> = x
            .iter()
            .map(|r| lin(r, &format!("attention.{vn}")))
            .collect();
        let mut ctx = vec![vec![0f64; H]; s];
        for hd in 0..HEADS {
            for qi in 0..s {
                let mut sc: Vec<f64> = (0..s)
                    .map(|ki| {
                        let dot: f64 = (0..d).map(|j| q[qi][hd * d + j] * k[ki][hd * d + j]).sum();
                        let bias = rel.map_or(0.0, |r| f64::from(r[bucket(qi, ki) * HEADS + hd]));
                        dot / (d as f64).sqrt() + bias
                    })
                    .collect();
                let m = sc.iter().cloned().fold(f64::MIN, f64::max);
                sc.iter_mut().for_each(|v| *v = (*v - m).exp());
                let z: f64 = sc.iter().sum();
                for ki in 0..s {
                    for j in 0..d {
                        ctx[qi][hd * d + j] += sc[ki] / z * v[ki][hd * d + j];
                    }
                }
            }
        }
        let gname = |n: &str| get(w, &p(&format!("attention.{ln}.{n}")));
        let attn: Vec<Vec<f64>> = (0..s)
            .map(|t| {
                let o = lin(&ctx[t], &format!("attention.{on}"));
                let sum: Vec<f64> = o.iter().zip(&x[t]).map(|(a, b)| a + b).collect();
                layer_norm(&sum, gname("weight"), gname("bias"), eps)
            })
            .collect();
        x = attn
            .iter()
            .map(|a| {
                let i: Vec<f64> = lin(a, "intermediate.dense").into_iter().map(gelu).collect();
                let o = lin(&i, "output.dense");
                let sum: Vec<f64> = o.iter().zip(a).map(|(p, q)| p + q).collect();
                layer_norm(
                    &sum,
                    get(w, &p("output.LayerNorm.weight")),
                    get(w, &p("output.LayerNorm.bias")),
                    eps,
                )
            })
            .collect();
    }
    let mean: Vec<f64> = (0..H)
        .map(|j| x.iter().map(|r| r[j]).sum::<f64>() / s as f64)
        .collect();
    let norm = mean.iter().map(|v| v * v).sum::<f64>().sqrt();
    mean.iter().map(|v| v / norm).collect()
}

/// Runs the candle encoder on a padded batch and pools.
fn candle_embed(kind: ModelKind, w: &Weights, batch: &[&[u32]]) -> Vec<Vec<f32>> {
    let cfg = config(kind);
    let vb = var_builder(w);
    let pad = cfg.pad_token_id.unwrap();
    let seq = batch.iter().map(|r| r.len()).max().unwrap();
    let padded: Vec<Vec<u32>> = batch
        .iter()
        .map(|r| {
            let mut v = r.to_vec();
            v.resize(seq, pad);
            v
        })
        .collect();
    let mask: Vec<f32> = batch
        .iter()
        .flat_map(|r| (0..seq).map(move |j| if j < r.len() { 1.0 } else { 0.0 }))
        .collect();
    let mask = Tensor::from_vec(mask, (batch.len(), seq), &Device::Cpu).unwrap();
    let hidden = match kind {
        ModelKind::Mpnet => Mpnet::load(vb, &cfg).unwrap().forward(&padded, &mask),
        ModelKind::MiniLm => Bert::load(vb, &cfg).unwrap().forward(&padded, &mask),
    }
    .unwrap();
    mean_pool_normalize(&hidden, &mask)
        .unwrap()
        .to_vec2()
        .unwrap()
}

fn assert_close(a: &[f32], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (f64::from(*x) - y).abs() < tol,
            "{what}[{i}]: candle {x} vs reference {y}"
        );
    }
}

const SEQS: [&[u32]; 3] = [
    &[0, 5, 9, 13, 2],
    &[0, 7, 2],
    &[0, 4, 4, 11, 20, 6, 8, 17, 19, 3, 22, 2],
];

#[test]
fn mpnet_matches_naive_reference_and_ignores_padding() {
    let w = weights(ModelKind::Mpnet, 7);
    let got = candle_embed(ModelKind::Mpnet, &w, &SEQS);
    for (i, ids) in SEQS.iter().enumerate() {
        assert_close(
            &got[i],
            &naive_embed(ModelKind::Mpnet, &w, ids),
            2e-5,
            &format!("mpnet seq {i}"),
        );
    }
}

#[test]
fn bert_matches_naive_reference_and_ignores_padding() {
    let w = weights(ModelKind::MiniLm, 11);
    let got = candle_embed(ModelKind::MiniLm, &w, &SEQS);
    for (i, ids) in SEQS.iter().enumerate() {
        assert_close(
            &got[i],
            &naive_embed(ModelKind::MiniLm, &w, ids),
            2e-5,
            &format!("bert seq {i}"),
        );
    }
}

#[test]
fn relative_bias_changes_the_output() {
    // Guards against the bias silently not being applied: zeroing it must
    // change the embedding of a multi-token sequence.
    let mut w = weights(ModelKind::Mpnet, 3);
    let with = candle_embed(ModelKind::Mpnet, &w, &[SEQS[0]]);
    let rel = w.get_mut("encoder.relative_attention_bias.weight").unwrap();
    rel.0.iter_mut().for_each(|v| *v = 0.0);
    let without = candle_embed(ModelKind::Mpnet, &w, &[SEQS[0]]);
    let diff: f32 = with[0]
        .iter()
        .zip(&without[0])
        .map(|(a, b)| (a - b).abs())
        .sum();
    assert!(diff > 1e-3, "relative bias had no effect ({diff})");
}

#[test]
fn relative_position_buckets_follow_the_reference_formula() {
    let b = |rel: i64| relative_position_bucket(rel, BUCKETS, MPNET_MAX_DISTANCE);
    // key == query, keys before the query (negative), keys after (+16).
    let cases = [
        (0, 0),
        (-1, 1),
        (-7, 7),
        (-8, 8),
        (-9, 8),
        (-16, 10),
        (-32, 12),
        (-64, 14),
        (-127, 15),
        (-128, 15),
        (-1000, 15),
        (1, 17),
        (7, 23),
        (8, 24),
        (9, 24),
        (16, 26),
        (200, 31),
    ];
    for (rel, want) in cases {
        assert_eq!(b(rel), want, "relative position {rel}");
    }
    for rel in -600..600 {
        assert!(b(rel) < BUCKETS);
    }
}

#[test]
fn mpnet_position_ids_start_after_padding_idx() {
    assert_eq!(
        mpnet_position_ids(&[0, 5, 6, 2, 1, 1], 1),
        vec![2, 3, 4, 5, 1, 1]
    );
    assert_eq!(mpnet_position_ids(&[0, 2], 1), vec![2, 3]);
}

#[test]
fn pooling_ignores_masked_tokens_and_normalises() {
    let hidden = Tensor::from_vec(
        vec![3f32, 4.0, 100.0, -100.0, 1.0, 0.0, 1.0, 2.0],
        (2, 2, 2),
        &Device::Cpu,
    )
    .unwrap();
    let mask = Tensor::from_vec(vec![1f32, 0.0, 1.0, 1.0], (2, 2), &Device::Cpu).unwrap();
    let out: Vec<Vec<f32>> = mean_pool_normalize(&hidden, &mask)
        .unwrap()
        .to_vec2()
        .unwrap();
    assert!(
        (out[0][0] - 0.6).abs() < 1e-6 && (out[0][1] - 0.8).abs() < 1e-6,
        "{out:?}"
    );
    // mean of (1,0) and (1,2) = (1,1) -> (0.7071, 0.7071)
    assert!((out[1][0] - out[1][1]).abs() < 1e-6 && (out[1][0] - 0.70710677).abs() < 1e-6);
}

#[test]
fn cosine_is_checked() {
    assert!((cosine(&[1.0, 0.0], &[1.0, 1.0]).unwrap() - 0.70710677).abs() < 1e-6);
    assert_eq!(cosine(&[0.0, 0.0], &[1.0, 1.0]).unwrap(), 0.0);
    assert!(matches!(
        cosine(&[1.0], &[1.0, 2.0]),
        Err(EmbedError::DimensionMismatch { left: 1, right: 2 })
    ));
    let m = cosine_matrix(&[vec![1.0, 0.0], vec![0.0, 2.0]]).unwrap();
    assert_eq!(m, vec![vec![1.0, 0.0], vec![0.0, 1.0]]);
}

// ---------- a whole model directory on disk ----------

const WORDS: [&str; 14] = [
    "the", "weather", "is", "lovely", "today", ".", "it", "so", "sunny", "!", "he", "drove", "to",
    "stadium",
];

fn tokenizer_json(kind: ModelKind, forced: usize) -> serde_json::Value {
    let (specials, post): (Vec<&str>, serde_json::Value) = match kind {
        ModelKind::Mpnet => (
            vec!["<s>", "<pad>", "</s>", "[UNK]"],
            serde_json::json!({"type": "RobertaProcessing", "sep": ["</s>", 2], "cls": ["<s>", 0],
                "trim_offsets": true, "add_prefix_space": false}),
        ),
        ModelKind::MiniLm => (
            vec!["[PAD]", "[UNK]", "[CLS]", "[SEP]"],
            serde_json::json!({"type": "TemplateProcessing",
                "single": [{"SpecialToken": {"id": "[CLS]", "type_id": 0}},
                           {"Sequence": {"id": "A", "type_id": 0}},
                           {"SpecialToken": {"id": "[SEP]", "type_id": 0}}],
                "pair": [{"Sequence": {"id": "A", "type_id": 0}}],
                "special_tokens": {"[CLS]": {"id": "[CLS]", "ids": [2], "tokens": ["[CLS]"]},
                                   "[SEP]": {"id": "[SEP]", "ids": [3], "tokens": ["[SEP]"]}}}),
        ),
    };
    let mut vocab = serde_json::Map::new();
    for (i, t) in specials.iter().chain(WORDS.iter()).enumerate() {
        vocab.insert(t.to_string(), i.into());
    }
    let added: Vec<serde_json::Value> = specials
        .iter()
        .enumerate()
        .map(|(i, t)| {
            serde_json::json!({"id": i, "content": t, "single_word": false,
            "lstrip": false, "rstrip": false, "normalized": false, "special": true})
        })
        .collect();
    let pad_id = if kind == ModelKind::Mpnet { 1 } else { 0 };
    serde_json::json!({
        "version": "1.0",
        "truncation": {"direction": "Right", "max_length": forced, "strategy": "LongestFirst", "stride": 0},
        "padding": {"strategy": {"Fixed": forced}, "direction": "Right", "pad_to_multiple_of": null,
                    "pad_id": pad_id, "pad_type_id": 0, "pad_token": specials[pad_id]},
        "added_tokens": added,
        "normalizer": {"type": "BertNormalizer", "clean_text": true, "handle_chinese_chars": true,
                       "strip_accents": null, "lowercase": true},
        "pre_tokenizer": {"type": "BertPreTokenizer"},
        "post_processor": post,
        "decoder": null,
        "model": {"type": "WordPiece", "unk_token": "[UNK]", "continuing_subword_prefix": "##",
                  "max_input_chars_per_word": 100, "vocab": vocab}
    })
}

fn write_model_dir(kind: ModelKind, dir: &Path, forced: usize) -> Weights {
    let w = weights(kind, 5);
    let cfg = serde_json::to_string(&serde_json::json!({
        "vocab_size": VOCAB, "hidden_size": H, "num_hidden_layers": LAYERS,
        "num_attention_heads": HEADS, "intermediate_size": INTER,
        "max_position_embeddings": MAX_POS,
        "layer_norm_eps": if kind == ModelKind::Mpnet { 1e-5 } else { 1e-12 },
        "pad_token_id": if kind == ModelKind::Mpnet { 1 } else { 0 }, "hidden_act": "gelu",
        "model_type": if kind == ModelKind::Mpnet { "mpnet" } else { "bert" },
        "relative_attention_num_buckets": BUCKETS, "type_vocab_size": 2
    }))
    .unwrap();
    std::fs::write(dir.join("config.json"), cfg).unwrap();
    std::fs::write(
        dir.join("tokenizer.json"),
        serde_json::to_string(&tokenizer_json(kind, forced)).unwrap(),
    )
    .unwrap();
    candle_core::safetensors::save(&tensors(&w), dir.join("model.safetensors")).unwrap();
    w
}

#[test]
fn embedder_loads_a_directory_and_overrides_forced_truncation() {
    for kind in ModelKind::ALL {
        let tmp = tempfile::tempdir().unwrap();
        // The shipped tokenizer forces truncation/padding at 4 tokens here.
        let w = write_model_dir(kind, tmp.path(), 4);
        let e = Embedder::load_dir(kind, tmp.path()).unwrap();
        assert_eq!(e.dim(), H);
        let sentences = [
            "The weather is lovely today.",
            "It's so sunny outside!",
            "He drove to the stadium.",
        ];
        let ids = e.tokenize(&sentences).unwrap();
        // 6 words + 2 specials: neither truncated to 4 nor padded.
        assert_eq!(ids[0].len(), 8, "{kind}: {:?}", ids[0]);
        assert_eq!(ids[1].len(), 9, "it ' s so sunny [UNK] ! + 2 specials");
        let e = e.with_batch_size(2);
        let out = e.embed(&sentences).unwrap();
        for (i, ids) in ids.iter().enumerate() {
            assert_close(
                &out[i],
                &naive_embed(kind, &w, ids),
                2e-5,
                &format!("{kind} sentence {i}"),
            );
        }
        assert!(e.embed(&[]).unwrap().is_empty());
    }
}

#[test]
fn long_input_is_truncated_to_the_position_table() {
    let tmp = tempfile::tempdir().unwrap();
    write_model_dir(ModelKind::Mpnet, tmp.path(), 128);
    let e = Embedder::load_dir(ModelKind::Mpnet, tmp.path()).unwrap();
    // MAX_POS 40 with padding_idx 1 leaves 38 positions.
    assert_eq!(e.max_seq_len(), 38);
    let long = "the weather ".repeat(100);
    let ids = e.tokenize(&[&long]).unwrap();
    assert_eq!(ids[0].len(), 38);
    assert_eq!(*ids[0].last().unwrap(), 2, "ends with </s>");
    assert_eq!(e.embed(&[&long]).unwrap()[0].len(), H);
}

#[test]
fn bad_model_directories_give_typed_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let err = Embedder::load(ModelKind::Mpnet, tmp.path()).unwrap_err();
    assert!(matches!(err, EmbedError::ModelMissing { .. }), "{err}");
    assert!(err.to_string().contains("provision-models.sh"), "{err}");

    let dir = tmp.path();
    write_model_dir(ModelKind::Mpnet, dir, 128);
    // Wrong architecture for the weights.
    let err = Embedder::load_dir(ModelKind::MiniLm, dir).unwrap_err();
    assert!(matches!(err, EmbedError::Config { .. }), "{err}");
    // A tensor with the wrong shape.
    let cfg_path = dir.join("config.json");
    let text = std::fs::read_to_string(&cfg_path).unwrap();
    std::fs::write(
        &cfg_path,
        text.replace("\"intermediate_size\":16", "\"intermediate_size\":12"),
    )
    .unwrap();
    let err = Embedder::load_dir(ModelKind::Mpnet, dir).unwrap_err();
    assert!(matches!(err, EmbedError::Weights { .. }), "{err}");
    // Not JSON.
    std::fs::write(&cfg_path, "{").unwrap();
    assert!(matches!(
        Embedder::load_dir(ModelKind::Mpnet, dir),
        Err(EmbedError::Config { .. })
    ));
    // Unsupported activation.
    std::fs::write(&cfg_path, text.replace("\"gelu\"", "\"relu\"")).unwrap();
    assert!(matches!(
        Embedder::load_dir(ModelKind::Mpnet, dir),
        Err(EmbedError::Config { .. })
    ));
    // Corrupt weights.
    std::fs::write(&cfg_path, &text).unwrap();
    std::fs::write(dir.join("model.safetensors"), b"not safetensors").unwrap();
    assert!(matches!(
        Embedder::load_dir(ModelKind::Mpnet, dir),
        Err(EmbedError::Weights { .. })
    ));
    // Broken tokenizer.
    write_model_dir(ModelKind::Mpnet, dir, 128);
    std::fs::write(dir.join("tokenizer.json"), "{}").unwrap();
    assert!(matches!(
        Embedder::load_dir(ModelKind::Mpnet, dir),
        Err(EmbedError::Tokenizer { .. })
    ));
}

#[test]
fn model_kind_names_round_trip() {
    for k in ModelKind::ALL {
        assert_eq!(k.cli_name().parse::<ModelKind>().unwrap(), k);
        assert_eq!(k.dir_name().parse::<ModelKind>().unwrap(), k);
    }
    assert!("bert".parse::<ModelKind>().is_err());
}
