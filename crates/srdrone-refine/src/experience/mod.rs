//! The experience base: structured reflective experiences
//! e = ⟨τ, ω = OPERATION + RATIONALE⟩ with their edits, grouped by task unit,
//! stored in embedded SQLite and retrieved by kNN over sentence embeddings
//! (BM25 when no embedding model is provisioned).

mod bm25;
mod index;
mod model;
mod schema;
mod store;

pub use bm25::{bm25_scores, tokenize};
pub use index::{dot, VectorIndex};
pub use model::{Experience, Hit, IterationRow, NewExperience, RetrievalMode, RunRow, TaskUnit};
pub use schema::SCHEMA_VERSION;
pub use store::{ExperienceBase, ExperienceError, PrunePolicy};
