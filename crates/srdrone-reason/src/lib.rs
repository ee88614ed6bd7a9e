//! srdrone-reason: one interface for planning, judging and reflecting.
//!
//! Every use of a reasoner in srdrone, and in every baseline, goes through
//! the [`Reasoner`] trait, so models can be swapped and every run replayed
//! without a network. The crate knows nothing of trees beyond the node
//! [`Manifest`](srdrone_bt::manifest::Manifest) (for the planning prompt)
//! and the edit language [`EditOp`](srdrone_bt::edit::EditOp); validation
//! of trees and edits is injected by the caller.
//!
//! # Roles and their typed contract
//!
//! | Method | Request | Reply |
//! |---|---|---|
//! | [`Reasoner::plan`] | [`PlanRequest`] (instruction, briefing, manifest, retrieved experiences, profile, notes, earlier rejected attempts) | [`PlanReply`] (`xml`, `rationale`) |
//! | [`Reasoner::judge`] | [`JudgeRequest`] ([`EvaluatorKind`], instruction, briefing, tree, evidence text/JSON, node paths) | [`Verdict`] (success, explanation, failing node path, [`Layer`], confidence, evidence line) |
//! | [`Reasoner::analyze`] | [`AnalyzeRequest`] (instruction, briefing, tree, verdict, evidence, node paths) | [`Flaws`] (items of [`Flaw`]: layer, node path, description) |
//! | [`Reasoner::modify`] | [`ModifyRequest`] (instruction, tree, [`Diagnosis`] (flaws, or only the explanation for the w/o-hierarchical ablation), [`StrategySpace`], experiences, node paths, earlier rejected attempts) | [`Modification`] (⟨layer, OPERATION, RATIONALE⟩ [`Experience`]s with concrete edits) |
//! | [`Reasoner::complete`] | [`CompleteRequest`] (system, user, optional JSON schema, token cap, sampling) | [`Completion`] (text, JSON) |
//!
//! Every reply comes as [`Answered`] with a [`CallRecord`] (role, model,
//! tokens, latency, cost estimate, attempts, retries). Validation-driven
//! repair: [`plan_with_repair`] and [`modify_with_repair`] take a
//! [`PlanValidator`] / [`ModificationValidator`] (any closure returning
//! `Result<(), Vec<ValidationIssue>>`) and re-ask with the machine-readable
//! issues at most [`MAX_REPAIRS`] times; every attempt is counted.
//!
//! # Reasoners
//!
//! - [`LlmReasoner`]: renders the templates of `prompts/` (embedded into the
//!   binary), asks for JSON per role schema (`response_format: json_schema`
//!   where the provider takes it, JSON mode or prompt-only otherwise),
//!   extracts tolerantly ([`extract_json`], [`extract_xml`]) and repairs
//!   unusable replies. Its [`ChatBackend`] is the OpenAI-compatible
//!   [`HttpBackend`] (timeouts, retries with seeded jitter honouring
//!   `Retry-After`, a concurrency limit), optionally wrapped in a
//!   [`Recorder`] (JSON lines, no keys), or a [`Replay`] of a recording.
//! - [`ScriptedReasoner`]: a test double replaying given typed replies.
//! - The offline rule-based reasoner lives in its own crate; the binary
//!   wires it through [`SpecContext::offline`].
//!
//! [`from_spec`] builds any of them from a spec string (`offline`,
//! `openai:MODEL`, `deepseek:MODEL`, `qwen:MODEL`, `gemini:MODEL`,
//! `ollama:MODEL`, `vllm:URL:MODEL`, `llamacpp:URL`,
//! `openai-compatible:URL:MODEL`, `replay:FILE`); [`resolve_spec`] falls
//! back to `SRDRONE_LLM`, then `offline`.
//!
//! # Example
//!
//! ```
//! use srdrone_reason::{
//!     plan_with_repair, PlanReply, PlanRequest, Reasoner, Scripted, ScriptedReasoner,
//!     ValidationIssue,
//! };
//! use srdrone_bt::manifest::Manifest;
//!
//! let tree = |body: &str| format!(
//!     "<root BTCPP_format=\"4\"><BehaviorTree ID=\"MainTree\">{body}</BehaviorTree></root>");
//! let reasoner = ScriptedReasoner::new([
//!     Scripted::Plan(PlanReply { xml: tree("<Fly/>"), rationale: String::new() }),
//!     Scripted::Plan(PlanReply { xml: tree("<Land/>"), rationale: "land".into() }),
//! ]);
//! // The caller's validator: here, only `Land` exists.
//! let validator = |xml: &str| {
//!     if xml.contains("<Fly/>") {
//!         Err(vec![ValidationIssue::new("unknown_node", "no node `Fly`")])
//!     } else {
//!         Ok(())
//!     }
//! };
//! let req = PlanRequest {
//!     instruction: "Land now".into(),
//!     briefing: String::new(),
//!     manifest: Manifest::default(),
//!     experiences: vec![],
//!     profile: "sim".into(),
//!     notes: String::new(),
//!     previous: vec![],
//! };
//! let plan = plan_with_repair(&reasoner, &req, &validator, 2).unwrap();
//! assert!(plan.value.xml.contains("<Land/>"));
//! assert_eq!(plan.attempts(), 2);
//! ```

#![deny(missing_docs)]

mod error;
mod extract;
mod http;
mod llm;
pub mod prompt;
mod reasoner;
mod record;
pub mod schema;
mod scripted;
pub mod spec;
mod types;

pub use error::{ReasonerError, ValidationIssue};
pub use extract::{extract_json, extract_xml};
pub use http::{parse_completion, parse_retry_after, ApiKey, HttpBackend, HttpConfig, RetryPolicy};
pub use llm::{
    estimate_tokens, ChatBackend, ChatReply, ChatRequest, LlmConfig, LlmReasoner, Price,
    StructuredMode, Usage,
};
pub use prompt::ChatMessage;
pub use reasoner::{
    modify_with_repair, plan_with_repair, ModificationValidator, PlanValidator, Reasoner,
    RepairError, Repaired, UsageTotals, MAX_REPAIRS,
};
pub use record::{request_key, RecordLine, RecordedError, Recorder, Replay};
pub use scripted::{Received, Scripted, ScriptedReasoner};
pub use spec::{
    from_spec, parse_spec, resolve_spec, HttpOverrides, OfflineFactory, ProviderSpec, Spec,
    SpecContext, DEFAULT_SPEC, SPEC_ENV,
};
pub use types::{
    AnalyzeRequest, Answered, CallRecord, CompleteRequest, Completion, Diagnosis, EvaluatorKind,
    Experience, Flaw, Flaws, JudgeRequest, Layer, Modification, ModifyAttempt, ModifyRequest,
    PlanAttempt, PlanReply, PlanRequest, ReasonerInfo, ReasonerKind, RetrievedExperience, Role,
    Sampling, StrategySpace, Verdict,
};
