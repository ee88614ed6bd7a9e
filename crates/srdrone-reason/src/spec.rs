//! Spec strings: which reasoner to build (`--llm SPEC`, `SRDRONE_LLM`).
//!
//! | Spec | Reasoner |
//! |---|---|
//! | `offline` | the offline rule-based reasoner (through [`SpecContext::offline`]) |
//! | `openai:MODEL` | `https://api.openai.com/v1`, key `OPENAI_API_KEY` |
//! | `deepseek:MODEL` | `https://api.deepseek.com/v1`, key `DEEPSEEK_API_KEY` |
//! | `qwen:MODEL` | DashScope compatible mode `https://dashscope.aliyuncs.com/compatible-mode/v1`, key `DASHSCOPE_API_KEY` |
//! | `gemini:MODEL` | `https://generativelanguage.googleapis.com/v1beta/openai`, key `GEMINI_API_KEY` |
//! | `ollama:MODEL` | `$OLLAMA_HOST` or `http://localhost:11434`, + `/v1`, no key |
//! | `vllm:URL:MODEL` | a vLLM server at URL (`/v1` added when URL has no path) |
//! | `llamacpp:URL` | a llama.cpp server at URL |
//! | `openai-compatible:URL:MODEL` | any OpenAI-compatible server |
//! | `replay:FILE` | answers from a recording, no network |
//!
//! `SRDRONE_API_KEY` overrides the preset's key variable (and is the only
//! key for `vllm`, `llamacpp` and `openai-compatible`, where it is
//! optional). In `…:URL:MODEL` the model is the text after the last `:`.

use std::path::PathBuf;
use std::time::Duration;

use crate::error::ReasonerError;
use crate::http::{ApiKey, HttpBackend, HttpConfig};
use crate::llm::{ChatBackend, LlmConfig, LlmReasoner, Price, StructuredMode};
use crate::reasoner::Reasoner;
use crate::record::{Recorder, Replay};

/// The spec used when neither a flag nor `SRDRONE_LLM` gives one.
pub const DEFAULT_SPEC: &str = "offline";

/// The environment variable holding the default spec.
pub const SPEC_ENV: &str = "SRDRONE_LLM";

/// The environment variable naming a recording file to append to.
pub const RECORD_ENV: &str = "SRDRONE_LLM_RECORD";

/// The valid spec forms, for error messages.
pub const SPEC_FORMS: &str = "offline, openai:MODEL, deepseek:MODEL, qwen:MODEL, gemini:MODEL, ollama:MODEL, vllm:URL:MODEL, llamacpp:URL, openai-compatible:URL:MODEL, replay:FILE";

/// Builds the offline reasoner (wired by the binary).
pub type OfflineFactory = Box<dyn Fn() -> Result<Box<dyn Reasoner>, ReasonerError> + Send + Sync>;

/// Reads an environment variable.
pub type EnvLookup = Box<dyn Fn(&str) -> Option<String> + Send + Sync>;

/// What [`from_spec`] needs besides the spec.
#[derive(Default)]
pub struct SpecContext {
    /// Constructor of the offline reasoner; `None` makes `offline` an
    /// [`ReasonerError::OfflineNotLinked`] error.
    pub offline: Option<OfflineFactory>,
    /// Append every LLM exchange to this JSON-lines file. (The offline and
    /// replay reasoners make no exchanges and ignore it.)
    pub record: Option<PathBuf>,
    /// Environment lookup; `None` reads the process environment.
    pub env: Option<EnvLookup>,
    /// Overrides of the HTTP settings.
    pub http: HttpOverrides,
    /// Max completion tokens (default 2048).
    pub max_tokens: Option<u32>,
}

impl std::fmt::Debug for SpecContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpecContext")
            .field("offline", &self.offline.is_some())
            .field("record", &self.record)
            .field("http", &self.http)
            .field("max_tokens", &self.max_tokens)
            .finish_non_exhaustive()
    }
}

/// Optional overrides of [`HttpConfig`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HttpOverrides {
    /// Connect timeout.
    pub connect_timeout: Option<Duration>,
    /// Whole-request timeout.
    pub request_timeout: Option<Duration>,
    /// Retries on 429/5xx/network errors.
    pub max_retries: Option<u32>,
    /// First backoff.
    pub backoff_base: Option<Duration>,
    /// Concurrent requests.
    pub max_concurrency: Option<usize>,
}

impl SpecContext {
    fn var(&self, name: &str) -> Option<String> {
        let v = match &self.env {
            Some(f) => f(name),
            None => std::env::var(name).ok(),
        };
        v.filter(|s| !s.trim().is_empty())
    }
}

/// A parsed spec string.
#[derive(Debug, Clone, PartialEq)]
pub enum Spec {
    /// The offline rule-based reasoner.
    Offline,
    /// Replay a recording.
    Replay(PathBuf),
    /// An OpenAI-compatible provider.
    Provider(ProviderSpec),
}

/// A provider preset resolved from a spec.
#[derive(Debug, Clone, PartialEq)]
pub struct ProviderSpec {
    /// The spec as given (the label in reports).
    pub spec: String,
    /// Preset name (`openai`, `vllm`, …).
    pub provider: String,
    /// Base URL (before `/chat/completions`).
    pub base_url: String,
    /// Model name.
    pub model: String,
    /// Key variable, `None` when the provider needs no key.
    pub key_env: Option<&'static str>,
    /// Whether a key is required.
    pub key_required: bool,
    /// Structured-output mode of the provider.
    pub structured: StructuredMode,
    /// Price estimate, if known.
    pub price: Option<Price>,
}

/// Approximate list prices (USD per million tokens) of common models, for
/// the cost estimate only; local servers cost 0; others are unknown.
pub fn known_price(provider: &str, model: &str) -> Option<Price> {
    let p = |i: f64, o: f64| {
        Some(Price {
            input_per_mtok: i,
            output_per_mtok: o,
        })
    };
    match (provider, model) {
        ("ollama" | "vllm" | "llamacpp", _) => p(0.0, 0.0),
        ("openai", "gpt-4o-mini") => p(0.15, 0.60),
        ("openai", "gpt-4o") => p(2.50, 10.00),
        ("openai", "gpt-4.1") => p(2.00, 8.00),
        ("openai", "gpt-4.1-mini") => p(0.40, 1.60),
        ("openai", "gpt-4.1-nano") => p(0.10, 0.40),
        ("deepseek", "deepseek-chat") => p(0.27, 1.10),
        ("deepseek", "deepseek-reasoner") => p(0.55, 2.19),
        ("qwen", "qwen-turbo") => p(0.05, 0.20),
        ("qwen", "qwen-plus") => p(0.40, 1.20),
        ("qwen", "qwen-max") => p(1.60, 6.40),
        ("gemini", "gemini-2.0-flash") => p(0.10, 0.40),
        ("gemini", "gemini-2.5-flash") => p(0.30, 2.50),
        _ => None,
    }
}

fn bad(spec: &str, reason: impl Into<String>) -> ReasonerError {
    ReasonerError::Spec {
        spec: spec.to_string(),
        reason: reason.into(),
    }
}

/// Adds `/v1` to a URL without a path.
fn normalise_url(spec: &str, url: &str) -> Result<String, ReasonerError> {
    let url = url.trim().trim_end_matches('/');
    let Some((scheme, rest)) = url.split_once("://") else {
        return Err(bad(
            spec,
            format!("`{url}` is not a URL (expected http://HOST:PORT[/PATH])"),
        ));
    };
    if !matches!(scheme, "http" | "https") || rest.is_empty() {
        return Err(bad(spec, format!("`{url}` is not an http(s) URL")));
    }
    if rest.contains('/') {
        Ok(url.to_string())
    } else {
        Ok(format!("{url}/v1"))
    }
}

/// Splits `URL:MODEL` at the last `:`; refuses a "model" that is a port.
fn url_and_model<'a>(spec: &str, rest: &'a str) -> Result<(&'a str, &'a str), ReasonerError> {
    let (url, model) = rest
        .rsplit_once(':')
        .ok_or_else(|| bad(spec, "expected URL:MODEL"))?;
    let after_scheme = url.split_once("://").map(|(_, r)| r).unwrap_or(url);
    let port_like = (!model.is_empty()
        && model.chars().all(|c| c.is_ascii_digit())
        && !after_scheme.contains('/'))
        || model.starts_with("//")
        || url.is_empty();
    if model.is_empty() || port_like {
        return Err(bad(
            spec,
            "expected URL:MODEL (the model name after the URL is missing)",
        ));
    }
    Ok((url, model))
}

/// Parses a spec string (see the module docs for the forms).
pub fn parse_spec(spec: &str, ctx: &SpecContext) -> Result<Spec, ReasonerError> {
    let s = spec.trim();
    if s == "offline" {
        return Ok(Spec::Offline);
    }
    let Some((provider, rest)) = s.split_once(':') else {
        return Err(bad(s, format!("unknown spec; valid forms: {SPEC_FORMS}")));
    };
    if rest.trim().is_empty() {
        return Err(bad(
            s,
            format!("`{provider}:` needs a value; valid forms: {SPEC_FORMS}"),
        ));
    }
    let mk = |base_url: String,
              model: &str,
              key_env: Option<&'static str>,
              key_required: bool,
              structured: StructuredMode| {
        Spec::Provider(ProviderSpec {
            spec: s.to_string(),
            provider: provider.to_string(),
            base_url,
            model: model.to_string(),
            key_env,
            key_required,
            structured,
            price: known_price(provider, model),
        })
    };
    use StructuredMode::*;
    Ok(match provider {
        "replay" => Spec::Replay(PathBuf::from(rest)),
        "openai" => mk(
            "https://api.openai.com/v1".into(),
            rest,
            Some("OPENAI_API_KEY"),
            true,
            JsonSchema,
        ),
        "deepseek" => mk(
            "https://api.deepseek.com/v1".into(),
            rest,
            Some("DEEPSEEK_API_KEY"),
            true,
            JsonObject,
        ),
        "qwen" => mk(
            "https://dashscope.aliyuncs.com/compatible-mode/v1".into(),
            rest,
            Some("DASHSCOPE_API_KEY"),
            true,
            JsonObject,
        ),
        "gemini" => mk(
            "https://generativelanguage.googleapis.com/v1beta/openai".into(),
            rest,
            Some("GEMINI_API_KEY"),
            true,
            JsonSchema,
        ),
        "ollama" => {
            let host = ctx
                .var("OLLAMA_HOST")
                .unwrap_or_else(|| "http://localhost:11434".into());
            let host = if host.contains("://") {
                host
            } else {
                format!("http://{host}")
            };
            let base = format!("{}/v1", host.trim_end_matches('/').trim_end_matches("/v1"));
            mk(base, rest, None, false, JsonSchema)
        }
        "vllm" => {
            let (url, model) = url_and_model(s, rest)?;
            mk(normalise_url(s, url)?, model, None, false, JsonSchema)
        }
        "llamacpp" => mk(normalise_url(s, rest)?, "default", None, false, JsonSchema),
        "openai-compatible" => {
            let (url, model) = url_and_model(s, rest)?;
            mk(normalise_url(s, url)?, model, None, false, JsonObject)
        }
        other => {
            return Err(bad(
                s,
                format!("unknown provider `{other}`; valid forms: {SPEC_FORMS}"),
            ))
        }
    })
}

/// The spec to use: the flag's, else `SRDRONE_LLM`, else `offline`.
pub fn resolve_spec(flag: Option<&str>, ctx: &SpecContext) -> String {
    flag.map(str::to_string)
        .filter(|s| !s.trim().is_empty())
        .or_else(|| ctx.var(SPEC_ENV))
        .unwrap_or_else(|| DEFAULT_SPEC.to_string())
}

/// Builds the reasoner a spec names. Recording (when
/// [`SpecContext::record`] or `SRDRONE_LLM_RECORD` is set) wraps provider
/// reasoners. Nothing is contacted here; the first call connects.
pub fn from_spec(spec: &str, ctx: &SpecContext) -> Result<Box<dyn Reasoner>, ReasonerError> {
    match parse_spec(spec, ctx)? {
        Spec::Offline => match &ctx.offline {
            Some(f) => f(),
            None => Err(ReasonerError::OfflineNotLinked),
        },
        Spec::Replay(path) => {
            let replay = Replay::load(path)?;
            let config = replay.config().clone();
            Ok(Box::new(
                LlmReasoner::new(config, Box::new(replay)).replayed(),
            ))
        }
        Spec::Provider(p) => Ok(Box::new(provider_reasoner(&p, ctx)?)),
    }
}

/// Builds the LLM reasoner of a provider spec.
pub fn provider_reasoner(
    p: &ProviderSpec,
    ctx: &SpecContext,
) -> Result<LlmReasoner, ReasonerError> {
    let key = ctx
        .var("SRDRONE_API_KEY")
        .or_else(|| p.key_env.and_then(|k| ctx.var(k)))
        .map(ApiKey::new);
    if key.is_none() && p.key_required {
        return Err(ReasonerError::MissingKey {
            spec: p.spec.clone(),
            env: p.key_env.unwrap_or("SRDRONE_API_KEY").to_string(),
        });
    }
    let mut http = HttpConfig::new(&p.base_url);
    http.api_key = key;
    let o = &ctx.http;
    if let Some(d) = o.connect_timeout {
        http.connect_timeout = d;
    }
    if let Some(d) = o.request_timeout {
        http.request_timeout = d;
    }
    if let Some(n) = o.max_retries {
        http.retry.max_retries = n;
    }
    if let Some(d) = o.backoff_base {
        http.retry.base = d;
    }
    if let Some(n) = o.max_concurrency {
        http.max_concurrency = n;
    }
    let mut config = LlmConfig::new(&p.spec, &p.model);
    config.structured = p.structured;
    config.price = p.price;
    if let Some(m) = ctx.max_tokens {
        config.max_tokens = m;
    }
    let backend: Box<dyn ChatBackend> = Box::new(HttpBackend::new(http)?);
    let record = ctx
        .record
        .clone()
        .or_else(|| ctx.var(RECORD_ENV).map(PathBuf::from));
    let backend = match record {
        Some(path) => Box::new(Recorder::open(path, &config, backend)?) as Box<dyn ChatBackend>,
        None => backend,
    };
    Ok(LlmReasoner::new(config, backend))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx_with(vars: &'static [(&'static str, &'static str)]) -> SpecContext {
        SpecContext {
            env: Some(Box::new(move |k| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            })),
            ..Default::default()
        }
    }

    fn provider(spec: &str, ctx: &SpecContext) -> ProviderSpec {
        match parse_spec(spec, ctx).unwrap() {
            Spec::Provider(p) => p,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn presets() {
        let ctx = ctx_with(&[]);
        let p = provider("openai:gpt-4o-mini", &ctx);
        assert_eq!(p.base_url, "https://api.openai.com/v1");
        assert_eq!(p.model, "gpt-4o-mini");
        assert!(p.price.is_some());
        assert_eq!(
            provider("qwen:qwen-plus", &ctx).key_env,
            Some("DASHSCOPE_API_KEY")
        );
        assert!(provider("gemini:gemini-2.0-flash", &ctx)
            .base_url
            .ends_with("/v1beta/openai"));
        assert_eq!(provider("ollama:llama3:8b", &ctx).model, "llama3:8b");
        assert_eq!(
            provider("ollama:llama3:8b", &ctx).base_url,
            "http://localhost:11434/v1"
        );
        let v = provider("vllm:http://gpu:8000:Qwen/Qwen2.5-7B-Instruct", &ctx);
        assert_eq!(v.base_url, "http://gpu:8000/v1");
        assert_eq!(v.model, "Qwen/Qwen2.5-7B-Instruct");
        let v = provider("openai-compatible:http://h:1/api/v1:m", &ctx);
        assert_eq!(
            (v.base_url.as_str(), v.model.as_str()),
            ("http://h:1/api/v1", "m")
        );
        assert_eq!(
            provider("llamacpp:http://127.0.0.1:8080", &ctx).base_url,
            "http://127.0.0.1:8080/v1"
        );
        assert_eq!(parse_spec("offline", &ctx).unwrap(), Spec::Offline);
        assert_eq!(
            parse_spec("replay:a/b.jsonl", &ctx).unwrap(),
            Spec::Replay("a/b.jsonl".into())
        );
        let o = provider("ollama:m", &ctx_with(&[("OLLAMA_HOST", "10.0.0.2:11434")]));
        assert_eq!(o.base_url, "http://10.0.0.2:11434/v1");
    }

    #[test]
    fn bad_specs_name_valid_forms() {
        let ctx = ctx_with(&[]);
        for s in [
            "gpt4",
            "foo:bar",
            "openai:",
            "vllm:http://h:8000",
            "vllm:nourl:m",
            "llamacpp:ftp://x",
        ] {
            let e = parse_spec(s, &ctx).unwrap_err().to_string();
            assert!(e.contains(s.trim()), "{e}");
        }
        let e = parse_spec("foo:bar", &ctx).unwrap_err().to_string();
        assert!(
            e.contains("openai:MODEL") && e.contains("replay:FILE"),
            "{e}"
        );
    }

    #[test]
    fn keys_and_defaults() {
        let ctx = ctx_with(&[]);
        let e = from_spec("openai:gpt-4o-mini", &ctx).err().unwrap();
        assert!(matches!(e, ReasonerError::MissingKey { .. }));
        assert!(e.to_string().contains("OPENAI_API_KEY"));
        let ctx = ctx_with(&[("DEEPSEEK_API_KEY", "sk-test")]);
        let r = from_spec("deepseek:deepseek-chat", &ctx).unwrap();
        assert_eq!(r.info().label, "deepseek:deepseek-chat");
        assert!(matches!(
            from_spec("offline", &ctx).err().unwrap(),
            ReasonerError::OfflineNotLinked
        ));
        assert_eq!(resolve_spec(None, &ctx), "offline");
        let ctx = ctx_with(&[("SRDRONE_LLM", "ollama:qwen2.5")]);
        assert_eq!(resolve_spec(None, &ctx), "ollama:qwen2.5");
        assert_eq!(resolve_spec(Some("offline"), &ctx), "offline");
        // No key needed for local servers.
        assert!(from_spec("ollama:qwen2.5", &ctx).is_ok());
    }
}
