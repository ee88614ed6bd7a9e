//! The LLM reasoner: renders the prompts, sends them through a
//! [`ChatBackend`] (HTTP, recording, replay), extracts and validates the
//! structured replies and repairs unusable ones.

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::error::{ReasonerError, ValidationIssue};
use crate::extract::{extract_json, extract_xml};
use crate::prompt::{self, ChatMessage};
use crate::reasoner::{Reasoner, MAX_REPAIRS};
use crate::schema;
use crate::types::{
    AnalyzeRequest, Answered, CallRecord, CompleteRequest, Completion, Flaws, JudgeRequest,
    Modification, ModifyRequest, PlanReply, PlanRequest, ReasonerInfo, ReasonerKind, Role,
    Sampling, Verdict,
};

/// How a provider takes structured output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StructuredMode {
    /// `response_format: {type: json_schema, json_schema: {…, strict: true}}`.
    JsonSchema,
    /// `response_format: {type: json_object}` plus the schema in the prompt.
    JsonObject,
    /// No `response_format`; the schema in the prompt only.
    PromptOnly,
}

/// The logical chat request: what the reasoner asks, independent of the
/// transport. It is what recordings store and what replay matches on
/// (no key, no URL).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChatRequest {
    /// Model name.
    pub model: String,
    /// Messages in order.
    pub messages: Vec<ChatMessage>,
    /// Sampling temperature (0 for every method, fairness rule 1).
    pub temperature: f64,
    /// Max completion tokens (the same cap for every method).
    pub max_tokens: u32,
    /// The OpenAI `response_format` object, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub response_format: Option<Value>,
    /// Extra sampling parameters.
    #[serde(default)]
    pub sampling: Sampling,
}

/// Token usage reported by the provider.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Usage {
    /// Prompt tokens.
    pub prompt_tokens: u64,
    /// Completion tokens.
    pub completion_tokens: u64,
}

/// One reply of a backend.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChatReply {
    /// The assistant message text.
    pub text: String,
    /// `stop`, `length`, … when given.
    #[serde(default)]
    pub finish_reason: Option<String>,
    /// Usage when the provider reported it.
    #[serde(default)]
    pub usage: Option<Usage>,
    /// Wall time of the exchange, retries included, in ms.
    pub latency_ms: u64,
    /// HTTP retries made.
    #[serde(default)]
    pub retries: u32,
}

/// A transport for chat requests: the HTTP client, a recorder around one,
/// or a replay of a recording.
pub trait ChatBackend: Send + Sync {
    /// Sends one request and returns the reply (after the backend's own
    /// bounded retries).
    fn chat(&self, role: Role, req: &ChatRequest) -> Result<ChatReply, ReasonerError>;
}

/// Price of a model in USD per million tokens.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Price {
    /// Input (prompt) tokens.
    pub input_per_mtok: f64,
    /// Output (completion) tokens.
    pub output_per_mtok: f64,
}

/// Settings of an [`LlmReasoner`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LlmConfig {
    /// Label for reports (the spec string, e.g. `openai:gpt-4o-mini`).
    pub label: String,
    /// Model name sent to the provider.
    pub model: String,
    /// Temperature (default 0).
    pub temperature: f64,
    /// Max completion tokens per reply (default 2048), the same cap for
    /// every role and every method.
    pub max_tokens: u32,
    /// Structured output mode of the provider.
    pub structured: StructuredMode,
    /// Price, when known (for the cost estimate).
    pub price: Option<Price>,
    /// Repairs of unusable replies within one call (default 2).
    pub max_repairs: u32,
}

impl LlmConfig {
    /// Defaults for `model`: temperature 0, 2048 tokens, JSON schema mode,
    /// 2 repairs, no price.
    pub fn new(label: impl Into<String>, model: impl Into<String>) -> Self {
        LlmConfig {
            label: label.into(),
            model: model.into(),
            temperature: 0.0,
            max_tokens: 2048,
            structured: StructuredMode::JsonSchema,
            price: None,
            max_repairs: MAX_REPAIRS,
        }
    }
}

/// A reasoner backed by a language model through a [`ChatBackend`].
pub struct LlmReasoner {
    config: LlmConfig,
    backend: Box<dyn ChatBackend>,
    kind: ReasonerKind,
}

impl std::fmt::Debug for LlmReasoner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LlmReasoner")
            .field("config", &self.config)
            .field("kind", &self.kind)
            .finish_non_exhaustive()
    }
}

/// Rough token count of a text (≈ 4 characters per token), used only when a
/// provider reports no usage.
pub fn estimate_tokens(text: &str) -> u64 {
    (text.chars().count() as u64).div_ceil(4)
}

impl LlmReasoner {
    /// A reasoner with `config` over `backend`.
    pub fn new(config: LlmConfig, backend: Box<dyn ChatBackend>) -> Self {
        LlmReasoner {
            config,
            backend,
            kind: ReasonerKind::Llm,
        }
    }

    /// Marks the reasoner as answering from a replay (for reports).
    pub fn replayed(mut self) -> Self {
        self.kind = ReasonerKind::Replay;
        self
    }

    /// The settings.
    pub fn config(&self) -> &LlmConfig {
        &self.config
    }

    fn schema_in_prompt(&self) -> bool {
        self.config.structured != StructuredMode::JsonSchema
    }

    fn response_format(&self, role: Role, schema: &Value) -> Option<Value> {
        match self.config.structured {
            StructuredMode::JsonSchema => Some(json!({
                "type": "json_schema",
                "json_schema": {
                    "name": schema::schema_name(role),
                    // Our schemas are written for strict mode; a caller's
                    // free-completion schema may not be.
                    "strict": role != Role::Complete,
                    "schema": schema
                }
            })),
            StructuredMode::JsonObject => Some(json!({"type": "json_object"})),
            StructuredMode::PromptOnly => None,
        }
    }

    /// Runs one call: send, extract with `convert`, and re-ask with the
    /// issues up to `max_repairs` times.
    #[allow(clippy::too_many_arguments)]
    fn exchange<T>(
        &self,
        role: Role,
        mut messages: Vec<ChatMessage>,
        schema: Option<&Value>,
        response_format: Option<Value>,
        max_tokens: u32,
        sampling: &Sampling,
        convert: &dyn Fn(&str) -> Result<T, Vec<ValidationIssue>>,
    ) -> Result<Answered<T>, ReasonerError> {
        let mut record = CallRecord {
            role,
            model: self.config.model.clone(),
            prompt_tokens: 0,
            completion_tokens: 0,
            latency_ms: 0,
            cost_estimate_usd: None,
            attempts: 0,
            retries: 0,
            tokens_estimated: false,
        };
        loop {
            record.attempts += 1;
            let req = ChatRequest {
                model: self.config.model.clone(),
                messages: messages.clone(),
                temperature: self.config.temperature,
                max_tokens,
                response_format: response_format.clone(),
                sampling: sampling.clone(),
            };
            let reply = match self.backend.chat(role, &req) {
                Ok(r) => r,
                Err(mut e) => {
                    // Earlier attempts of this call spent tokens: keep them.
                    if record.attempts > 1 {
                        if let ReasonerError::Provider { spent, .. } = &mut e {
                            *spent = Some(Box::new(record));
                        }
                    }
                    return Err(e);
                }
            };
            match reply.usage {
                Some(u) => {
                    record.prompt_tokens += u.prompt_tokens;
                    record.completion_tokens += u.completion_tokens;
                }
                None => {
                    record.tokens_estimated = true;
                    record.prompt_tokens += req
                        .messages
                        .iter()
                        .map(|m| estimate_tokens(&m.content))
                        .sum::<u64>();
                    record.completion_tokens += estimate_tokens(&reply.text);
                }
            }
            record.latency_ms += reply.latency_ms;
            record.retries += reply.retries;
            record.cost_estimate_usd = self.config.price.map(|p| {
                (record.prompt_tokens as f64 * p.input_per_mtok
                    + record.completion_tokens as f64 * p.output_per_mtok)
                    / 1e6
            });
            match convert(&reply.text) {
                Ok(value) => return Ok(Answered { value, record }),
                Err(issues) => {
                    if record.attempts > self.config.max_repairs {
                        return Err(ReasonerError::InvalidReply {
                            role,
                            attempts: record.attempts,
                            issues,
                            last_reply: reply.text,
                            spent: Some(Box::new(record)),
                        });
                    }
                    let truncated = reply.finish_reason.as_deref() == Some("length");
                    let shown = schema.cloned().unwrap_or_else(|| json!({"type": "object"}));
                    let repair = prompt::reply_repair(record.attempts, &issues, truncated, &shown)?;
                    messages.push(ChatMessage::assistant(reply.text));
                    messages.push(ChatMessage::user(repair));
                }
            }
        }
    }

    fn structured<T>(
        &self,
        role: Role,
        messages: Vec<ChatMessage>,
        schema: Value,
        convert: &dyn Fn(&Value) -> Result<T, Vec<ValidationIssue>>,
        fallback: Option<Fallback<'_, T>>,
    ) -> Result<Answered<T>, ReasonerError> {
        let rf = self.response_format(role, &schema);
        let schema_ref = &schema;
        let conv = |text: &str| -> Result<T, Vec<ValidationIssue>> {
            match extract_json(text) {
                Ok(v) => {
                    // The modification converter checks edits itself, and
                    // more leniently (it also takes the native EditOp form).
                    let issues = if role == Role::Modify {
                        Vec::new()
                    } else {
                        schema::validate(schema_ref, &v)
                    };
                    if issues.is_empty() {
                        convert(&v)
                    } else {
                        Err(issues)
                    }
                }
                Err(issue) => match fallback.and_then(|f| f(text)) {
                    Some(t) => Ok(t),
                    None => Err(vec![issue]),
                },
            }
        };
        self.exchange(
            role,
            messages,
            Some(&schema),
            rf,
            self.config.max_tokens,
            &Sampling::default(),
            &conv,
        )
    }
}

/// Turns a reply that is not JSON into a value, when the role allows it.
type Fallback<'a, T> = &'a dyn Fn(&str) -> Option<T>;

fn plan_fallback(text: &str) -> Option<PlanReply> {
    let xml = extract_xml(text)?;
    let rationale = text.replace(&xml, " ");
    let rationale = rationale
        .replace("```xml", " ")
        .replace("```", " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    Some(PlanReply { xml, rationale })
}

impl Reasoner for LlmReasoner {
    fn info(&self) -> ReasonerInfo {
        ReasonerInfo {
            label: self.config.label.clone(),
            kind: self.kind,
            model: self.config.model.clone(),
        }
    }

    fn plan(&self, req: &PlanRequest) -> Result<Answered<PlanReply>, ReasonerError> {
        let msgs = prompt::plan_messages(req, self.schema_in_prompt())?;
        self.structured(
            Role::Plan,
            msgs,
            schema::plan_schema(),
            &schema::plan_from_json,
            Some(&plan_fallback),
        )
    }

    fn judge(&self, req: &JudgeRequest) -> Result<Answered<Verdict>, ReasonerError> {
        let msgs = prompt::judge_messages(req, self.schema_in_prompt())?;
        let paths = &req.node_paths;
        self.structured(
            Role::Judge,
            msgs,
            schema::verdict_schema(),
            &|v| schema::verdict_from_json(v, paths),
            None,
        )
    }

    fn analyze(&self, req: &AnalyzeRequest) -> Result<Answered<Flaws>, ReasonerError> {
        let msgs = prompt::analyze_messages(req, self.schema_in_prompt())?;
        let paths = &req.node_paths;
        self.structured(
            Role::Analyze,
            msgs,
            schema::flaws_schema(),
            &|v| schema::flaws_from_json(v, paths),
            None,
        )
    }

    fn modify(&self, req: &ModifyRequest) -> Result<Answered<Modification>, ReasonerError> {
        let msgs = prompt::modify_messages(req, self.schema_in_prompt())?;
        let s = &req.strategy;
        self.structured(
            Role::Modify,
            msgs,
            schema::modification_schema(&s.allowed_operations),
            &|v| schema::modification_from_json(v, &s.allowed_operations, &s.allowed_nodes),
            None,
        )
    }

    fn complete(&self, req: &CompleteRequest) -> Result<Answered<Completion>, ReasonerError> {
        let mut user = req.user.clone();
        let rf = match &req.json_schema {
            Some(schema) => {
                if self.schema_in_prompt() {
                    user.push_str(&prompt::completion_schema_hint(schema)?);
                }
                self.response_format(Role::Complete, schema)
            }
            None => None,
        };
        let mut messages = Vec::new();
        if !req.system.is_empty() {
            messages.push(ChatMessage::system(req.system.clone()));
        }
        messages.push(ChatMessage::user(user));
        let max_tokens = req
            .max_tokens
            .map_or(self.config.max_tokens, |m| m.min(self.config.max_tokens));
        let schema = req.json_schema.clone();
        let conv = |text: &str| -> Result<Completion, Vec<ValidationIssue>> {
            match &schema {
                None => Ok(Completion {
                    text: text.to_string(),
                    json: None,
                }),
                Some(s) => {
                    let v = extract_json(text).map_err(|e| vec![e])?;
                    let issues = schema::validate(s, &v);
                    if issues.is_empty() {
                        Ok(Completion {
                            text: text.to_string(),
                            json: Some(v),
                        })
                    } else {
                        Err(issues)
                    }
                }
            }
        };
        self.exchange(
            Role::Complete,
            messages,
            req.json_schema.as_ref(),
            rf,
            max_tokens,
            &req.sampling,
            &conv,
        )
    }
}
