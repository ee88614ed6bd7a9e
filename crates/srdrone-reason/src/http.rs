//! The OpenAI-compatible HTTP backend: chat completions over reqwest
//! (rustls), with connect/request timeouts, bounded retries with
//! exponential backoff and seeded jitter on 429 / 5xx / network errors
//! (honouring `Retry-After`), and a concurrency limit.

use std::fmt;
use std::sync::{Condvar, Mutex};
use std::time::{Duration, Instant};

use serde_json::{json, Map, Value};

use crate::error::ReasonerError;
use crate::llm::{ChatBackend, ChatReply, ChatRequest, Usage};
use crate::types::Role;

/// An API key. Its `Debug` and `Display` never show it; it is sent only in
/// the `Authorization` header and never recorded.
#[derive(Clone, PartialEq, Eq)]
pub struct ApiKey(String);

impl ApiKey {
    /// Wraps a key.
    pub fn new(key: impl Into<String>) -> Self {
        ApiKey(key.into())
    }
    fn expose(&self) -> &str {
        &self.0
    }
}

impl fmt::Debug for ApiKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("ApiKey(***)")
    }
}

impl fmt::Display for ApiKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("***")
    }
}

/// Retry policy for 429, 5xx and network errors.
#[derive(Debug, Clone, PartialEq)]
pub struct RetryPolicy {
    /// Retries after the first request (default 4, so at most 5 requests).
    pub max_retries: u32,
    /// First backoff (default 500 ms); doubled each retry.
    pub base: Duration,
    /// Backoff cap (default 20 s).
    pub max_backoff: Duration,
    /// Longest `Retry-After` honoured (default 60 s); longer ones are cut.
    pub max_retry_after: Duration,
    /// Seed of the jitter stream (deterministic).
    pub jitter_seed: u64,
}

impl Default for RetryPolicy {
    fn default() -> Self {
        RetryPolicy {
            max_retries: 4,
            base: Duration::from_millis(500),
            max_backoff: Duration::from_secs(20),
            max_retry_after: Duration::from_secs(60),
            jitter_seed: 0x5eed,
        }
    }
}

/// Settings of an [`HttpBackend`].
#[derive(Debug, Clone)]
pub struct HttpConfig {
    /// Base URL ending before `/chat/completions`, e.g.
    /// `https://api.openai.com/v1`.
    pub base_url: String,
    /// Key sent as `Authorization: Bearer …`, if any.
    pub api_key: Option<ApiKey>,
    /// TCP/TLS connect timeout (default 10 s).
    pub connect_timeout: Duration,
    /// Whole-request timeout including reading the reply (default 120 s).
    pub request_timeout: Duration,
    /// Retries.
    pub retry: RetryPolicy,
    /// Requests in flight at once over this backend (default 4).
    pub max_concurrency: usize,
}

impl HttpConfig {
    /// Defaults for `base_url`.
    pub fn new(base_url: impl Into<String>) -> Self {
        HttpConfig {
            base_url: base_url.into(),
            api_key: None,
            connect_timeout: Duration::from_secs(10),
            request_timeout: Duration::from_secs(120),
            retry: RetryPolicy::default(),
            max_concurrency: 4,
        }
    }
}

/// A counting semaphore (std only).
struct Semaphore {
    free: Mutex<usize>,
    cv: Condvar,
}

impl Semaphore {
    fn new(n: usize) -> Self {
        Semaphore {
            free: Mutex::new(n.max(1)),
            cv: Condvar::new(),
        }
    }
    fn acquire(&self) -> SemaphoreGuard<'_> {
        let mut free = self.free.lock().unwrap_or_else(|e| e.into_inner());
        while *free == 0 {
            free = self.cv.wait(free).unwrap_or_else(|e| e.into_inner());
        }
        *free -= 1;
        SemaphoreGuard(self)
    }
}

struct SemaphoreGuard<'a>(&'a Semaphore);

impl Drop for SemaphoreGuard<'_> {
    fn drop(&mut self) {
        let mut free = self.0.free.lock().unwrap_or_else(|e| e.into_inner());
        *free += 1;
        self.0.cv.notify_one();
    }
}

/// SplitMix64: a tiny deterministic generator for backoff jitter.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The OpenAI-compatible chat-completions backend.
pub struct HttpBackend {
    config: HttpConfig,
    endpoint: String,
    client: reqwest::blocking::Client,
    limit: Semaphore,
    jitter: Mutex<u64>,
    /// 0: send `response_format` as asked; 1: json_schema downgraded to
    /// json_object; 2: no `response_format` (after the provider rejected it).
    downgrade: Mutex<u8>,
    /// Send `max_completion_tokens` instead of `max_tokens` (newer OpenAI
    /// models reject the latter); switched on when a provider says so.
    completion_tokens_field: std::sync::atomic::AtomicBool,
}

impl fmt::Debug for HttpBackend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("HttpBackend")
            .field("endpoint", &self.endpoint)
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

/// What one HTTP attempt gave.
enum Attempt {
    Done(ChatReply),
    /// Retryable failure, with the server's `Retry-After` if any.
    Retry {
        status: Option<u16>,
        message: String,
        retry_after: Option<Duration>,
    },
    /// The provider rejected `response_format`: downgrade and resend.
    Downgrade {
        message: String,
    },
    /// The provider wants `max_completion_tokens`: switch and resend.
    TokensField {
        message: String,
    },
    Fatal {
        status: Option<u16>,
        message: String,
    },
}

fn is_loopback(url: &str) -> bool {
    let rest = url.split("://").nth(1).unwrap_or(url);
    let host = rest.split(['/', '?']).next().unwrap_or("");
    let host = host.rsplit_once('@').map(|(_, h)| h).unwrap_or(host);
    let host = if host.starts_with('[') {
        host.split(']').next().unwrap_or("").trim_start_matches('[')
    } else {
        host.split(':').next().unwrap_or("")
    };
    matches!(host, "localhost" | "127.0.0.1" | "::1") || host.starts_with("127.")
}

/// Parses `Retry-After`: seconds (integer or decimal) or an HTTP date
/// (`Wed, 21 Oct 2015 07:28:00 GMT`, measured from now; a date in the past
/// means no wait).
pub fn parse_retry_after(v: &str) -> Option<Duration> {
    let v = v.trim();
    if let Ok(s) = v.parse::<f64>() {
        return (s.is_finite() && s >= 0.0).then(|| Duration::from_secs_f64(s));
    }
    let at = parse_http_date(v)?;
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .ok()?
        .as_secs();
    Some(Duration::from_secs(at.saturating_sub(now)))
}

/// Seconds since the Unix epoch of an IMF-fixdate (`Sun, 06 Nov 1994
/// 08:49:37 GMT`).
fn parse_http_date(v: &str) -> Option<u64> {
    let parts: Vec<&str> = v.split_whitespace().collect();
    let [_, day, month, year, time, "GMT"] = parts.as_slice() else {
        return None;
    };
    let day: u64 = day.parse().ok()?;
    let month = [
        "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
    ]
    .iter()
    .position(|m| m == month)? as u64
        + 1;
    let year: i64 = year.parse().ok()?;
    let hms: Vec<u64> = time
        .split(':')
        .map(|x| x.parse().ok())
        .collect::<Option<_>>()?;
    let [h, m, s] = hms.as_slice() else {
        return None;
    };
    if !(1..=31).contains(&day) || *h > 23 || *m > 59 || *s > 60 {
        return None;
    }
    // Days from civil (proleptic Gregorian), H. Hinnant's algorithm.
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (month as i64 + 9) % 12;
    let doy = (153 * mp + 2) / 5 + day as i64 - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    let secs = days * 86_400 + (*h * 3600 + *m * 60 + *s) as i64;
    u64::try_from(secs).ok()
}

fn snippet(s: &str) -> String {
    let t: String = s.chars().take(300).collect();
    let t = t.replace(['\n', '\r'], " ");
    if s.chars().count() > 300 {
        format!("{t}…")
    } else {
        t
    }
}

impl HttpBackend {
    /// A backend for `config`. Fails only if the TLS stack cannot start.
    pub fn new(config: HttpConfig) -> Result<Self, ReasonerError> {
        let base = config.base_url.trim_end_matches('/').to_string();
        let endpoint = format!("{base}/chat/completions");
        let mut builder = reqwest::blocking::Client::builder()
            .connect_timeout(config.connect_timeout)
            .timeout(config.request_timeout)
            .user_agent(concat!("srdrone-reason/", env!("CARGO_PKG_VERSION")));
        if is_loopback(&endpoint) {
            builder = builder.no_proxy();
        }
        let client = builder.build().map_err(|e| ReasonerError::Provider {
            role: Role::Complete,
            endpoint: endpoint.clone(),
            attempts: 0,
            status: None,
            message: format!("cannot build the HTTP client: {e}"),
            spent: None,
        })?;
        Ok(HttpBackend {
            limit: Semaphore::new(config.max_concurrency),
            jitter: Mutex::new(config.retry.jitter_seed),
            downgrade: Mutex::new(0),
            completion_tokens_field: std::sync::atomic::AtomicBool::new(false),
            config,
            endpoint,
            client,
        })
    }

    /// The chat-completions URL.
    pub fn endpoint(&self) -> &str {
        &self.endpoint
    }

    /// The JSON body sent for `req` (after any downgrade).
    pub fn body(&self, req: &ChatRequest) -> Value {
        let mut body = Map::new();
        body.insert("model".into(), json!(req.model));
        body.insert("messages".into(), json!(req.messages));
        body.insert("temperature".into(), json!(req.temperature));
        let tokens_field = if self
            .completion_tokens_field
            .load(std::sync::atomic::Ordering::Relaxed)
        {
            "max_completion_tokens"
        } else {
            "max_tokens"
        };
        body.insert(tokens_field.into(), json!(req.max_tokens));
        let level = *self.downgrade.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(rf) = &req.response_format {
            let is_schema = rf.get("type").and_then(Value::as_str) == Some("json_schema");
            match (level, is_schema) {
                (0, _) => {
                    body.insert("response_format".into(), rf.clone());
                }
                (1, true) | (1, false) => {
                    body.insert("response_format".into(), json!({"type": "json_object"}));
                }
                _ => {}
            }
        }
        if let Some(x) = req.sampling.frequency_penalty {
            body.insert("frequency_penalty".into(), json!(x));
        }
        if let Some(x) = req.sampling.presence_penalty {
            body.insert("presence_penalty".into(), json!(x));
        }
        if !req.sampling.stop.is_empty() {
            body.insert("stop".into(), json!(req.sampling.stop));
        }
        Value::Object(body)
    }

    fn backoff(&self, retry: u32) -> Duration {
        let p = &self.config.retry;
        let exp = p.base.saturating_mul(1u32 << retry.min(16));
        let cap = exp.min(p.max_backoff);
        // Equal jitter: half fixed, half random.
        let r = {
            let mut s = self.jitter.lock().unwrap_or_else(|e| e.into_inner());
            splitmix(&mut s)
        };
        let frac = (r >> 11) as f64 / (1u64 << 53) as f64;
        cap / 2 + cap.mul_f64(0.5 * frac)
    }

    fn attempt(&self, req: &ChatRequest) -> Attempt {
        let body = self.body(req);
        let mut rb = self.client.post(&self.endpoint).json(&body);
        if let Some(k) = &self.config.api_key {
            rb = rb.bearer_auth(k.expose());
        }
        let resp = match rb.send() {
            Ok(r) => r,
            Err(e) => {
                let what = if e.is_timeout() {
                    "timed out"
                } else if e.is_connect() {
                    "cannot connect"
                } else {
                    "network error"
                };
                // reqwest errors carry the URL, never headers.
                return Attempt::Retry {
                    status: None,
                    message: format!("{what}: {e}"),
                    retry_after: None,
                };
            }
        };
        let status = resp.status().as_u16();
        let retry_after = resp
            .headers()
            .get("retry-after")
            .and_then(|v| v.to_str().ok())
            .and_then(parse_retry_after);
        let text = match resp.text() {
            Ok(t) => t,
            Err(e) => {
                return Attempt::Retry {
                    status: Some(status),
                    message: format!("reading the reply failed: {e}"),
                    retry_after,
                }
            }
        };
        if status == 429 || (500..600).contains(&status) {
            return Attempt::Retry {
                status: Some(status),
                message: format!("provider answered HTTP {status}: {}", snippet(&text)),
                retry_after,
            };
        }
        if status == 400
            && text.contains("max_completion_tokens")
            && !self
                .completion_tokens_field
                .load(std::sync::atomic::Ordering::Relaxed)
        {
            return Attempt::TokensField {
                message: snippet(&text),
            };
        }
        if status == 400 && req.response_format.is_some() && text.contains("response_format") {
            return Attempt::Downgrade {
                message: snippet(&text),
            };
        }
        if !(200..300).contains(&status) {
            let hint = match status {
                401 | 403 => " (check the API key)",
                404 => " (check the base URL and the model name)",
                _ => "",
            };
            return Attempt::Fatal {
                status: Some(status),
                message: format!("provider answered HTTP {status}{hint}: {}", snippet(&text)),
            };
        }
        match parse_completion(&text) {
            Ok(reply) => Attempt::Done(reply),
            Err(message) => Attempt::Fatal {
                status: Some(status),
                message,
            },
        }
    }
}

/// Parses a chat-completions response body.
pub fn parse_completion(body: &str) -> Result<ChatReply, String> {
    let v: Value = serde_json::from_str(body).map_err(|e| {
        format!(
            "provider returned a body that is not JSON ({e}): {}",
            snippet(body)
        )
    })?;
    if let Some(err) = v.get("error") {
        return Err(format!(
            "provider returned an error: {}",
            snippet(&err.to_string())
        ));
    }
    let choice = v
        .get("choices")
        .and_then(|c| c.get(0))
        .ok_or_else(|| format!("reply has no `choices[0]`: {}", snippet(body)))?;
    let content = &choice["message"]["content"];
    let text = match content {
        Value::String(s) => s.clone(),
        // Some servers send content parts.
        Value::Array(parts) => parts
            .iter()
            .filter_map(|p| p.get("text").and_then(Value::as_str))
            .collect::<Vec<_>>()
            .join(""),
        Value::Null => {
            // A refusal in structured-output mode.
            match choice["message"].get("refusal").and_then(Value::as_str) {
                Some(r) => r.to_string(),
                None => String::new(),
            }
        }
        other => other.to_string(),
    };
    let usage = v.get("usage").and_then(|u| {
        Some(Usage {
            prompt_tokens: u.get("prompt_tokens")?.as_u64()?,
            completion_tokens: u
                .get("completion_tokens")
                .and_then(Value::as_u64)
                .unwrap_or(0),
        })
    });
    Ok(ChatReply {
        text,
        finish_reason: choice
            .get("finish_reason")
            .and_then(Value::as_str)
            .map(str::to_string),
        usage,
        latency_ms: 0,
        retries: 0,
    })
}

impl ChatBackend for HttpBackend {
    fn chat(&self, role: Role, req: &ChatRequest) -> Result<ChatReply, ReasonerError> {
        let _permit = self.limit.acquire();
        let start = Instant::now();
        let mut attempts = 0u32;
        let mut retries = 0u32;
        let mut downgrades = 0u32;
        loop {
            attempts += 1;
            match self.attempt(req) {
                Attempt::Done(mut reply) => {
                    reply.latency_ms = start.elapsed().as_millis() as u64;
                    reply.retries = retries;
                    return Ok(reply);
                }
                Attempt::Downgrade { message } => {
                    let mut level = self.downgrade.lock().unwrap_or_else(|e| e.into_inner());
                    if *level >= 2 || downgrades >= 3 {
                        return Err(ReasonerError::Provider {
                            role,
                            endpoint: self.endpoint.clone(),
                            attempts,
                            status: Some(400),
                            message: format!("provider rejects response_format: {message}"),
                            spent: None,
                        });
                    }
                    *level += 1;
                    downgrades += 1;
                }
                Attempt::TokensField { message } => {
                    if downgrades >= 3 {
                        return Err(ReasonerError::Provider {
                            role,
                            endpoint: self.endpoint.clone(),
                            attempts,
                            status: Some(400),
                            message,
                            spent: None,
                        });
                    }
                    downgrades += 1;
                    self.completion_tokens_field
                        .store(true, std::sync::atomic::Ordering::Relaxed);
                }
                Attempt::Fatal { status, message } => {
                    return Err(ReasonerError::Provider {
                        role,
                        endpoint: self.endpoint.clone(),
                        attempts,
                        status,
                        message,
                        spent: None,
                    })
                }
                Attempt::Retry {
                    status,
                    message,
                    retry_after,
                } => {
                    if retries >= self.config.retry.max_retries {
                        return Err(ReasonerError::Provider {
                            role,
                            endpoint: self.endpoint.clone(),
                            attempts,
                            status,
                            message,
                            spent: None,
                        });
                    }
                    let wait = match retry_after {
                        Some(d) => d.min(self.config.retry.max_retry_after),
                        None => self.backoff(retries),
                    };
                    retries += 1;
                    std::thread::sleep(wait);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_detection() {
        assert!(is_loopback("http://127.0.0.1:8080/v1/chat/completions"));
        assert!(is_loopback("http://localhost:11434/v1"));
        assert!(is_loopback("http://[::1]:80/v1"));
        assert!(!is_loopback("https://api.openai.com/v1"));
        assert!(!is_loopback("https://localhost.evil.com/v1"));
    }

    #[test]
    fn retry_after_and_backoff() {
        assert_eq!(parse_retry_after("2"), Some(Duration::from_secs(2)));
        assert_eq!(parse_retry_after(" 0.5 "), Some(Duration::from_millis(500)));
        assert_eq!(
            parse_http_date("Sun, 06 Nov 1994 08:49:37 GMT"),
            Some(784_111_777)
        );
        assert_eq!(parse_http_date("Thu, 01 Jan 1970 00:00:00 GMT"), Some(0));
        assert_eq!(
            parse_retry_after("Wed, 21 Oct 2015 07:28:00 GMT"),
            Some(Duration::ZERO)
        );
        assert_eq!(parse_retry_after("Wed, 21 Foo 2015 07:28:00 GMT"), None);
        assert_eq!(parse_retry_after("soon"), None);
        assert_eq!(parse_retry_after("-1"), None);
        let b = HttpBackend::new(HttpConfig::new("http://127.0.0.1:9/v1")).unwrap();
        let b2 = HttpBackend::new(HttpConfig::new("http://127.0.0.1:9/v1")).unwrap();
        let seq: Vec<Duration> = (0..6).map(|i| b.backoff(i)).collect();
        let seq2: Vec<Duration> = (0..6).map(|i| b2.backoff(i)).collect();
        assert_eq!(seq, seq2, "jitter is seeded");
        for (i, d) in seq.iter().enumerate() {
            let cap = (Duration::from_millis(500) * (1 << i)).min(Duration::from_secs(20));
            assert!(*d >= cap / 2 && *d <= cap, "{i}: {d:?}");
        }
    }

    #[test]
    fn completion_bodies() {
        let ok = r#"{"choices":[{"message":{"role":"assistant","content":"hi"},"finish_reason":"stop"}],
            "usage":{"prompt_tokens":3,"completion_tokens":1}}"#;
        let r = parse_completion(ok).unwrap();
        assert_eq!(r.text, "hi");
        assert_eq!(r.usage.unwrap().prompt_tokens, 3);
        assert!(parse_completion("<html>502</html>")
            .unwrap_err()
            .contains("not JSON"));
        assert!(parse_completion(r#"{"choices":[]}"#)
            .unwrap_err()
            .contains("choices[0]"));
        assert!(parse_completion(r#"{"error":{"message":"bad"}}"#)
            .unwrap_err()
            .contains("bad"));
        let parts =
            r#"{"choices":[{"message":{"content":[{"type":"text","text":"a"},{"text":"b"}]}}]}"#;
        assert_eq!(parse_completion(parts).unwrap().text, "ab");
        assert_eq!(parse_completion(ok).unwrap(), parse_completion(ok).unwrap());
        let debug = format!("{:?}", ApiKey::new("sk-secret"));
        assert!(!debug.contains("secret"));
    }
}
