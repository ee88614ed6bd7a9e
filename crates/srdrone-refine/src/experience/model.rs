//! Rows of the experience base.

use serde::{Deserialize, Serialize};
use srdrone_bt::edit::EditOp;

/// The unit experiences are grouped by: what the task asked, what kind of
/// scene, on which hardware profile.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct TaskUnit {
    /// The natural-language instruction.
    pub instruction: String,
    /// A short scene description (e.g. `no_fly_zone,landing_mark`).
    pub scene_kind: String,
    /// Hardware profile name.
    pub profile: String,
}

impl TaskUnit {
    /// The text a retriever embeds for this unit.
    pub fn retrieval_text(&self) -> String {
        format!(
            "{} [scene: {}] [profile: {}]",
            self.instruction, self.scene_kind, self.profile
        )
    }
}

/// An experience to store: e = ⟨τ, ω⟩ with ω = OPERATION + RATIONALE, its
/// concrete edits, and the context it was learned in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NewExperience {
    /// Run that produced it.
    pub run_id: String,
    /// Task id, if the run was a benchmark task.
    pub task_id: Option<String>,
    /// Task unit.
    pub unit: TaskUnit,
    /// Refinement iteration (0 = the first plan's flight).
    pub iteration: u32,
    /// Layer τ: `action`, `logic` or `mission`.
    pub layer: String,
    /// OPERATION (imperative).
    pub operation: String,
    /// RATIONALE.
    pub rationale: String,
    /// The concrete edit operations.
    pub edits: Vec<EditOp>,
    /// The plan the experience was derived from (XML).
    pub plan_snapshot: String,
    /// The verdict that triggered it (JSON).
    pub verdict: serde_json::Value,
}

/// A stored experience.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experience {
    /// Row id.
    pub id: i64,
    /// The experience as inserted.
    #[serde(flatten)]
    pub data: NewExperience,
    /// Whether the next flight improved (validated experience); `None` until known.
    pub improved: Option<bool>,
    /// Embedding model of the stored vector, if any.
    pub embed_model: Option<String>,
}

/// One stored refinement run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    /// Run id.
    pub run_id: String,
    /// Task id.
    pub task_id: Option<String>,
    /// Instruction.
    pub instruction: String,
    /// Reasoner description.
    pub reasoner: String,
    /// Seed.
    pub seed: u64,
    /// `running`, `success`, `failure`, `error`.
    pub status: String,
    /// Summary (JSON), when finished.
    pub summary: Option<serde_json::Value>,
}

/// One stored iteration of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterationRow {
    /// Run id.
    pub run_id: String,
    /// Iteration number.
    pub iteration: u32,
    /// Plan flown.
    pub plan_xml: String,
    /// Evaluator verdict (JSON).
    pub verdict: serde_json::Value,
    /// Oracle verdict (JSON), when known.
    pub oracle: Option<serde_json::Value>,
}

/// A retrieval hit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hit {
    /// Similarity score (cosine for vectors, BM25 for text).
    pub score: f64,
    /// The experience.
    pub experience: Experience,
}

/// How a retrieval was scored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RetrievalMode {
    /// kNN by cosine over sentence embeddings.
    Embedding,
    /// BM25 over the experience text (no embedding model available).
    Bm25,
}
