//! The typed requests and replies of every role: the contract between the
//! reasoners and their callers (planner, evaluators, refinement loop,
//! baselines).

use std::fmt;

use serde::{Deserialize, Serialize};
use srdrone_bt::edit::EditOp;
use srdrone_bt::manifest::Manifest;

use crate::error::ValidationIssue;

/// The role of a reasoner call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Mission + manifest + experiences → tree XML.
    Plan,
    /// Evaluator input → verdict.
    Judge,
    /// Verdict + tree + trace → flaws per layer.
    Analyze,
    /// Flaws + tree + strategy space → structured edits.
    Modify,
    /// Free completion (baselines with their own formats).
    Complete,
}

impl Role {
    /// The snake_case name (`plan`, `judge`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Plan => "plan",
            Role::Judge => "judge",
            Role::Analyze => "analyze",
            Role::Modify => "modify",
            Role::Complete => "complete",
        }
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The layer of a flaw or experience (paper: α action, λ logic, Π mission).
/// Parsing also accepts `alpha`/`α`, `lambda`/`λ`, `pi`/`Π`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Layer {
    /// α: individual leaf nodes (wrong or missing atomic actions, wrong ports).
    #[serde(alias = "alpha", alias = "α", alias = "Action")]
    Action,
    /// λ: control logic between nodes (controls, decorators, order).
    #[serde(alias = "lambda", alias = "λ", alias = "Logic")]
    Logic,
    /// Π: the plan as a whole against the task (misunderstood mission).
    #[serde(alias = "pi", alias = "Π", alias = "Mission")]
    Mission,
}

impl Layer {
    /// All layers in the paper's order.
    pub const ALL: [Layer; 3] = [Layer::Action, Layer::Logic, Layer::Mission];

    /// `action`, `logic` or `mission`.
    pub fn as_str(self) -> &'static str {
        match self {
            Layer::Action => "action",
            Layer::Logic => "logic",
            Layer::Mission => "mission",
        }
    }

    /// Parses a layer name or symbol (case-insensitive).
    pub fn parse(s: &str) -> Option<Layer> {
        match s.trim().to_lowercase().as_str() {
            "action" | "alpha" | "α" | "a" => Some(Layer::Action),
            "logic" | "lambda" | "λ" | "l" => Some(Layer::Logic),
            "mission" | "pi" | "π" | "m" => Some(Layer::Mission),
            _ => None,
        }
    }
}

impl fmt::Display for Layer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which evaluator built a judge request (what its evidence is).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EvaluatorKind {
    /// Ours: numbered T_sem lines of the whole flight (CMSR).
    Continuous,
    /// The paper's baseline: the last state and last observation only.
    #[serde(alias = "final-state")]
    FinalState,
    /// w/o CMSR: the filtered numeric states as a table.
    #[serde(alias = "raw-stream")]
    RawStream,
}

impl EvaluatorKind {
    /// `continuous`, `final_state` or `raw_stream`.
    pub fn as_str(self) -> &'static str {
        match self {
            EvaluatorKind::Continuous => "continuous",
            EvaluatorKind::FinalState => "final_state",
            EvaluatorKind::RawStream => "raw_stream",
        }
    }
}

/// One experience retrieved from the experience base, as shown to the
/// planner and the modifier.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RetrievedExperience {
    /// Instruction of the task the experience was learned on.
    pub task: String,
    /// Target layer τ.
    pub layer: Layer,
    /// The OPERATION text (imperative, e.g. "Replace Sequence with Fallback").
    pub operation: String,
    /// The RATIONALE text.
    pub rationale: String,
    /// The plan snapshot the experience was generated on (tree XML), if kept.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snapshot: Option<String>,
    /// Retrieval similarity (cosine or BM25 score), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub similarity: Option<f64>,
}

/// A previous plan attempt and why it was rejected (for the repair loop).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanAttempt {
    /// The rejected tree XML.
    pub xml: String,
    /// The validator's machine-readable issues.
    pub issues: Vec<ValidationIssue>,
}

/// Plan a mission as a behavior tree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanRequest {
    /// The natural-language mission instruction.
    pub instruction: String,
    /// Free-text scene description the planner may know (objects, zones,
    /// start pose). Never the simulator's hidden truth.
    #[serde(default)]
    pub briefing: String,
    /// The profile's node manifest: the only nodes the plan may use.
    pub manifest: Manifest,
    /// Experiences retrieved for this task (may be empty).
    #[serde(default)]
    pub experiences: Vec<RetrievedExperience>,
    /// Hardware profile name (shown to the planner).
    #[serde(default)]
    pub profile: String,
    /// Extra notes for the planner (free text, may be empty).
    #[serde(default)]
    pub notes: String,
    /// Earlier rejected attempts of this same request, oldest first (filled
    /// by [`crate::plan_with_repair`]; empty for a first attempt).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub previous: Vec<PlanAttempt>,
}

/// A planned tree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanReply {
    /// The complete BehaviorTree.CPP v4 XML document (`<root BTCPP_format="4">`).
    pub xml: String,
    /// The planner's short explanation of the plan.
    #[serde(default)]
    pub rationale: String,
}

/// Judge one flight from an evaluator's evidence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JudgeRequest {
    /// Which evaluator built this request.
    pub evaluator: EvaluatorKind,
    /// The mission instruction.
    pub instruction: String,
    /// The briefing the planner had.
    #[serde(default)]
    pub briefing: String,
    /// The tree that was flown.
    #[serde(default)]
    pub tree_xml: String,
    /// The evidence as text: numbered T_sem lines (continuous), the last
    /// state and observation (final_state) or a numeric table (raw_stream).
    pub evidence: String,
    /// The same evidence as JSON, if the evaluator has it (not shown to LLMs;
    /// rule-based reasoners read it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence_json: Option<serde_json::Value>,
    /// Node paths of the tree; when non-empty a verdict's `failing_node`
    /// must be one of them.
    #[serde(default)]
    pub node_paths: Vec<String>,
}

/// The judgment of one flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Whether the mission succeeded.
    pub success: bool,
    /// Why, citing the evidence.
    pub explanation: String,
    /// Path of the first node that went wrong, if any.
    #[serde(default)]
    pub failing_node: Option<String>,
    /// Layer guess of the cause, if failed.
    #[serde(default)]
    pub layer: Option<Layer>,
    /// Confidence in [0, 1].
    pub confidence: f64,
    /// 1-based evidence line the explanation rests on, if any.
    #[serde(default)]
    pub evidence_line: Option<usize>,
}

/// Analyze a failed plan per layer (paper: hierarchical plan analysis).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalyzeRequest {
    /// The mission instruction.
    pub instruction: String,
    /// The briefing.
    #[serde(default)]
    pub briefing: String,
    /// The tree that was flown.
    pub tree_xml: String,
    /// The judge's verdict.
    pub verdict: Verdict,
    /// The evidence the verdict rests on (T_sem lines, …).
    #[serde(default)]
    pub evidence: String,
    /// Node paths of the tree; flaws must name one of them (or none).
    #[serde(default)]
    pub node_paths: Vec<String>,
}

/// One flaw of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Flaw {
    /// Layer τ.
    pub layer: Layer,
    /// Node the flaw is located at, if any.
    #[serde(default)]
    pub node_path: Option<String>,
    /// What is wrong.
    pub description: String,
}

/// Flaws per layer.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Flaws {
    /// All flaws, any layer, most important first.
    pub items: Vec<Flaw>,
}

impl Flaws {
    /// The flaws of one layer (F_α, F_λ or F_Π).
    pub fn of(&self, layer: Layer) -> impl Iterator<Item = &Flaw> {
        self.items.iter().filter(move |f| f.layer == layer)
    }
}

/// What the modifier is told about the failure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Diagnosis {
    /// Full method: the hierarchical analysis' flaws (and the verdict).
    Hierarchical {
        /// Flaws per layer.
        flaws: Flaws,
        /// The verdict they came from.
        verdict: Verdict,
    },
    /// Ablation "w/o hierarchical modification": only the verdict's explanation.
    ExplanationOnly {
        /// The verdict's explanation.
        explanation: String,
    },
}

/// The constrained strategy space: action space 𝒜 (allowed node IDs from the
/// manifest) and logic space ℒ (allowed operations, controls, decorators).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrategySpace {
    /// Node IDs an edit may introduce (leaves, controls and decorators).
    pub allowed_nodes: Vec<String>,
    /// Edit operations allowed (the `op` tags: `set_port`, `wrap`, …).
    pub allowed_operations: Vec<String>,
    /// The manifest (ports, units, ranges) for the node documentation.
    pub manifest: Manifest,
}

impl StrategySpace {
    /// Every operation of the edit language.
    pub const ALL_OPERATIONS: [&'static str; 9] = [
        "set_port",
        "replace_node",
        "insert_child",
        "remove_node",
        "move_node",
        "wrap",
        "unwrap",
        "change_control",
        "replace_subtree",
    ];

    /// Every node of `manifest` and every operation allowed.
    pub fn full(manifest: Manifest) -> Self {
        StrategySpace {
            allowed_nodes: manifest.nodes.iter().map(|n| n.id.clone()).collect(),
            allowed_operations: Self::ALL_OPERATIONS.iter().map(|s| s.to_string()).collect(),
            manifest,
        }
    }
}

/// A previous modification and why it was rejected (for the repair loop).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModifyAttempt {
    /// The rejected modification.
    pub modification: Modification,
    /// The validator's issues.
    pub issues: Vec<ValidationIssue>,
}

/// Turn a diagnosis into node-level edits (paper: node-level precise
/// modification).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModifyRequest {
    /// The mission instruction.
    pub instruction: String,
    /// The tree to modify.
    pub tree_xml: String,
    /// What went wrong.
    pub diagnosis: Diagnosis,
    /// The constrained strategy space.
    pub strategy: StrategySpace,
    /// Retrieved experiences of similar tasks.
    #[serde(default)]
    pub experiences: Vec<RetrievedExperience>,
    /// Node paths of the tree (edits address nodes by these paths).
    #[serde(default)]
    pub node_paths: Vec<String>,
    /// Earlier rejected attempts, oldest first (filled by
    /// [`crate::modify_with_repair`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub previous: Vec<ModifyAttempt>,
}

/// One structured reflective experience e = ⟨τ, ω⟩, ω = OPERATION + RATIONALE,
/// with the concrete edits that carry it out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experience {
    /// Target layer τ.
    pub layer: Layer,
    /// OPERATION: imperative core command.
    pub operation: String,
    /// RATIONALE: functional justification.
    pub rationale: String,
    /// The edits, applied in order.
    pub edits: Vec<EditOp>,
}

/// The modifier's answer.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Modification {
    /// Experiences, each with its edits; all edits of all experiences are
    /// applied in order.
    pub experiences: Vec<Experience>,
}

impl Modification {
    /// All edits of all experiences, in order.
    pub fn edits(&self) -> impl Iterator<Item = &EditOp> {
        self.experiences.iter().flat_map(|e| e.edits.iter())
    }
}

/// Extra sampling parameters some baselines use (kept only where the backend
/// supports them; always recorded).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Sampling {
    /// OpenAI `frequency_penalty`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency_penalty: Option<f64>,
    /// OpenAI `presence_penalty`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub presence_penalty: Option<f64>,
    /// Stop sequences.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stop: Vec<String>,
}

/// A free completion, for baselines with their own prompt formats.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompleteRequest {
    /// A label for accounting and recordings (e.g. `chatfly.plan`).
    #[serde(default)]
    pub purpose: String,
    /// System message (may be empty: then only a user message is sent).
    #[serde(default)]
    pub system: String,
    /// User message.
    pub user: String,
    /// When set, the reply must be JSON matching this schema (sent as
    /// `response_format` where supported); [`Completion::json`] holds it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub json_schema: Option<serde_json::Value>,
    /// A lower max-token cap than the reasoner's (never higher).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tokens: Option<u32>,
    /// Extra sampling parameters.
    #[serde(default)]
    pub sampling: Sampling,
}

/// A free completion's answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Completion {
    /// The reply text as received.
    pub text: String,
    /// The extracted JSON value when the request had a schema.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub json: Option<serde_json::Value>,
}

/// Accounting of one reasoner call (one role invocation, all its attempts).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CallRecord {
    /// Role.
    pub role: Role,
    /// Model name (`offline (rule-based)` for the offline reasoner).
    pub model: String,
    /// Prompt tokens over all attempts.
    pub prompt_tokens: u64,
    /// Completion tokens over all attempts.
    pub completion_tokens: u64,
    /// Wall time of all attempts, milliseconds (from the recording when
    /// replayed, so replays are bit-exact).
    pub latency_ms: u64,
    /// Estimated cost in USD, when the model's price is known.
    pub cost_estimate_usd: Option<f64>,
    /// Replies requested: 1 + reply repairs.
    pub attempts: u32,
    /// HTTP retries (429/5xx/network) over all attempts.
    pub retries: u32,
    /// True when the provider gave no usage and tokens were estimated
    /// (≈ 4 characters per token).
    pub tokens_estimated: bool,
}

impl CallRecord {
    /// A record with zero usage (for reasoners without a model).
    pub fn free(role: Role, model: impl Into<String>) -> Self {
        CallRecord {
            role,
            model: model.into(),
            prompt_tokens: 0,
            completion_tokens: 0,
            latency_ms: 0,
            cost_estimate_usd: Some(0.0),
            attempts: 1,
            retries: 0,
            tokens_estimated: false,
        }
    }
}

/// A reply with the accounting of the call that produced it.
#[derive(Debug, Clone, PartialEq)]
pub struct Answered<T> {
    /// The typed reply.
    pub value: T,
    /// What the call cost.
    pub record: CallRecord,
}

/// What kind of reasoner answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReasonerKind {
    /// A language model over HTTP.
    Llm,
    /// A language model's recorded answers, replayed.
    Replay,
    /// The offline rule-based reasoner.
    Offline,
    /// A test double.
    Scripted,
}

/// Description of a reasoner for reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReasonerInfo {
    /// Label for reports, e.g. `openai:gpt-4o-mini` or `offline (rule-based)`.
    pub label: String,
    /// Kind.
    pub kind: ReasonerKind,
    /// Model name (empty when none).
    pub model: String,
}
