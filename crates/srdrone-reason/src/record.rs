//! Recording and replay of LLM exchanges (JSON lines).
//!
//! A recording starts with a header line per session (the reasoner's
//! [`LlmConfig`]) followed by one line per exchange:
//!
//! ```text
//! {"kind":"header","v":1,"config":{"label":"openai:gpt-4o-mini","model":"gpt-4o-mini",…}}
//! {"kind":"exchange","v":1,"key":"9f0c…","role":"plan","request":{…},"reply":{"text":…,"usage":…,"latency_ms":812,…}}
//! {"kind":"exchange","v":1,"key":"…","role":"judge","request":{…},"error":{"status":503,"attempts":5,"message":"…"}}
//! ```
//!
//! Requests are the logical [`ChatRequest`]s (model, messages, sampling,
//! response format): no URL, no headers, no key. Replay matches each request
//! by its key (FNV-1a 64 of role and request JSON) and full text, in the
//! recorded order for identical requests, and returns the recorded reply
//! (latency and usage included), so a replayed run is bit-exact.

use std::collections::{HashMap, VecDeque};
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::error::ReasonerError;
use crate::llm::{ChatBackend, ChatReply, ChatRequest, LlmConfig};
use crate::types::Role;

const VERSION: u32 = 1;

/// A recorded failure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordedError {
    /// Last HTTP status, if any.
    pub status: Option<u16>,
    /// HTTP requests made.
    pub attempts: u32,
    /// The message.
    pub message: String,
    /// The endpoint.
    pub endpoint: String,
}

/// One line of a recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[allow(clippy::large_enum_variant)] // one line at a time; boxing buys nothing
pub enum RecordLine {
    /// Session header: the reasoner settings.
    Header {
        /// Format version.
        v: u32,
        /// Settings of the recorded reasoner.
        config: Box<LlmConfig>,
    },
    /// One exchange.
    Exchange {
        /// Format version.
        v: u32,
        /// Request key.
        key: String,
        /// Role.
        role: Role,
        /// The logical request.
        request: ChatRequest,
        /// The reply, when it succeeded.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reply: Option<ChatReply>,
        /// The failure, when it failed.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        error: Option<RecordedError>,
    },
}

/// The key of a request: FNV-1a 64 of `role` and its JSON, as 16 hex digits.
pub fn request_key(role: Role, req: &ChatRequest) -> String {
    let text = request_text(role, req);
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn request_text(role: Role, req: &ChatRequest) -> String {
    format!("{role}\n{}", serde_json::to_string(req).unwrap_or_default())
}

fn preview(req: &ChatRequest) -> String {
    let last = req
        .messages
        .iter()
        .rev()
        .find(|m| m.role == "user")
        .map(|m| m.content.as_str())
        .unwrap_or("");
    let words: Vec<&str> = last.split_whitespace().take(16).collect();
    words.join(" ")
}

/// Wraps a backend and appends every exchange to a JSON-lines file (each
/// line flushed as written, so a killed run keeps what it had).
pub struct Recorder {
    inner: Box<dyn ChatBackend>,
    path: PathBuf,
    file: Mutex<File>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

fn rec_err(path: &Path, e: impl std::fmt::Display) -> ReasonerError {
    ReasonerError::Recording {
        file: path.display().to_string(),
        message: e.to_string(),
    }
}

impl Recorder {
    /// Opens `path` for appending and writes a header for `config`.
    pub fn open(
        path: impl Into<PathBuf>,
        config: &LlmConfig,
        inner: Box<dyn ChatBackend>,
    ) -> Result<Self, ReasonerError> {
        let path = path.into();
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| rec_err(&path, e))?;
        }
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(|e| rec_err(&path, e))?;
        let rec = Recorder {
            inner,
            path,
            file: Mutex::new(file),
        };
        rec.write(&RecordLine::Header {
            v: VERSION,
            config: Box::new(config.clone()),
        })?;
        Ok(rec)
    }

    /// The recording file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn write(&self, line: &RecordLine) -> Result<(), ReasonerError> {
        let mut text = serde_json::to_string(line).map_err(|e| rec_err(&self.path, e))?;
        text.push('\n');
        let mut f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(text.as_bytes())
            .map_err(|e| rec_err(&self.path, e))?;
        f.flush().map_err(|e| rec_err(&self.path, e))
    }
}

impl ChatBackend for Recorder {
    fn chat(&self, role: Role, req: &ChatRequest) -> Result<ChatReply, ReasonerError> {
        let result = self.inner.chat(role, req);
        let (reply, error) = match &result {
            Ok(r) => (Some(r.clone()), None),
            Err(ReasonerError::Provider {
                endpoint,
                attempts,
                status,
                message,
                ..
            }) => (
                None,
                Some(RecordedError {
                    status: *status,
                    attempts: *attempts,
                    message: message.clone(),
                    endpoint: endpoint.clone(),
                }),
            ),
            // Other errors (e.g. a replay miss underneath) are not exchanges.
            Err(_) => return result,
        };
        self.write(&RecordLine::Exchange {
            v: VERSION,
            key: request_key(role, req),
            role,
            request: req.clone(),
            reply,
            error,
        })?;
        result
    }
}

struct Entry {
    text: String,
    reply: Option<ChatReply>,
    error: Option<RecordedError>,
}

/// Answers requests from a recording, with no network.
pub struct Replay {
    path: PathBuf,
    config: LlmConfig,
    entries: Mutex<HashMap<String, VecDeque<Entry>>>,
}

impl std::fmt::Debug for Replay {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Replay")
            .field("path", &self.path)
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

impl Replay {
    /// Loads a recording. Errors name the file and line.
    pub fn load(path: impl Into<PathBuf>) -> Result<Self, ReasonerError> {
        let path = path.into();
        let file = File::open(&path).map_err(|e| rec_err(&path, e))?;
        let mut config: Option<LlmConfig> = None;
        let mut entries: HashMap<String, VecDeque<Entry>> = HashMap::new();
        for (i, line) in BufReader::new(file).lines().enumerate() {
            let n = i + 1;
            let line = line.map_err(|e| rec_err(&path, format!("line {n}: {e}")))?;
            if line.trim().is_empty() {
                continue;
            }
            let rec: RecordLine = serde_json::from_str(&line)
                .map_err(|e| rec_err(&path, format!("line {n}: not a recording line: {e}")))?;
            match rec {
                RecordLine::Header { v, config: c } => {
                    if v > VERSION {
                        return Err(rec_err(
                            &path,
                            format!("line {n}: recording format v{v} is newer than this build (v{VERSION})"),
                        ));
                    }
                    match &config {
                        None => config = Some(*c),
                        Some(first) if *first == *c => {}
                        Some(first) => {
                            return Err(rec_err(
                                &path,
                                format!(
                                    "line {n}: the recording mixes reasoners (`{}` and `{}`); replay one at a time",
                                    first.label, c.label
                                ),
                            ))
                        }
                    }
                }
                RecordLine::Exchange {
                    key,
                    role,
                    request,
                    reply,
                    error,
                    ..
                } => {
                    if reply.is_none() && error.is_none() {
                        return Err(rec_err(
                            &path,
                            format!("line {n}: exchange without reply or error"),
                        ));
                    }
                    entries.entry(key).or_default().push_back(Entry {
                        text: request_text(role, &request),
                        reply,
                        error,
                    });
                }
            }
        }
        let config =
            config.ok_or_else(|| rec_err(&path, "no header line: not a srdrone recording"))?;
        Ok(Replay {
            path,
            config,
            entries: Mutex::new(entries),
        })
    }

    /// The recorded reasoner's settings (to rebuild identical requests).
    pub fn config(&self) -> &LlmConfig {
        &self.config
    }

    /// Exchanges not yet replayed.
    pub fn remaining(&self) -> usize {
        self.entries
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .values()
            .map(VecDeque::len)
            .sum()
    }
}

impl ChatBackend for Replay {
    fn chat(&self, role: Role, req: &ChatRequest) -> Result<ChatReply, ReasonerError> {
        let key = request_key(role, req);
        let text = request_text(role, req);
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        let queue = entries.get_mut(&key);
        let pos = queue
            .as_ref()
            .and_then(|q| q.iter().position(|e| e.text == text));
        let entry = match (queue, pos) {
            (Some(q), Some(p)) => q.remove(p),
            _ => None,
        };
        let Some(entry) = entry else {
            return Err(ReasonerError::ReplayMissing {
                file: self.path.display().to_string(),
                role,
                key,
                preview: preview(req),
            });
        };
        match (entry.reply, entry.error) {
            (Some(reply), _) => Ok(reply),
            (None, Some(e)) => Err(ReasonerError::Provider {
                role,
                endpoint: e.endpoint,
                attempts: e.attempts,
                status: e.status,
                message: format!("{} (replayed)", e.message),
                spent: None,
            }),
            (None, None) => Err(rec_err(&self.path, format!("exchange {key} has no reply"))),
        }
    }
}
