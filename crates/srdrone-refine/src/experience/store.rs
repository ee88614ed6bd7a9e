//! [`ExperienceBase`]: experiences, runs and iterations in embedded SQLite.

use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

use rusqlite::{params, Connection, OptionalExtension};

use super::bm25::bm25_scores;
use super::index::VectorIndex;
use super::model::{Experience, Hit, IterationRow, NewExperience, RetrievalMode, RunRow, TaskUnit};
use super::schema::{MIGRATIONS, SCHEMA_VERSION};

/// Errors of the experience base.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperienceError {
    /// SQLite failed.
    #[error("experience base {path}: {source}")]
    Sqlite {
        /// Database path.
        path: String,
        /// Cause.
        #[source]
        source: rusqlite::Error,
    },
    /// The database was written by a newer srdrone.
    #[error(
        "experience base {path} has schema version {found}, newer than this srdrone supports \
         ({supported}); upgrade srdrone or use another --experience file"
    )]
    NewerSchema {
        /// Database path.
        path: String,
        /// Version found.
        found: i64,
        /// Version supported.
        supported: i64,
    },
    /// A stored or imported row is malformed.
    #[error("experience base {path}: {what}")]
    BadRow {
        /// Database path or import source.
        path: String,
        /// What is wrong.
        what: String,
    },
    /// I/O during import/export.
    #[error("experience base I/O: {0}")]
    Io(#[from] std::io::Error),
}

/// What to delete in [`ExperienceBase::prune`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PrunePolicy {
    /// Delete experiences whose next flight did not improve (`improved = 0`).
    pub drop_unimproved: bool,
    /// Keep at most this many experiences per task unit (newest kept).
    pub max_per_unit: Option<usize>,
}

/// The experience base.
///
/// Opened in WAL mode; every insert is its own transaction, so a process
/// killed at any moment loses nothing that was committed and leaves a
/// database that opens.
pub struct ExperienceBase {
    conn: Connection,
    path: String,
    index: Option<(String, VectorIndex)>,
}

impl std::fmt::Debug for ExperienceBase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExperienceBase")
            .field("path", &self.path)
            .finish()
    }
}

fn sql(path: &str) -> impl Fn(rusqlite::Error) -> ExperienceError + '_ {
    move |source| ExperienceError::Sqlite {
        path: path.to_string(),
        source,
    }
}

impl ExperienceBase {
    /// Opens (creating and migrating if needed) the database at `path`.
    pub fn open(path: &Path) -> Result<Self, ExperienceError> {
        let p = path.display().to_string();
        if let Some(dir) = path.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir)?;
            }
        }
        let conn = Connection::open(path).map_err(sql(&p))?;
        Self::init(conn, p)
    }

    /// An in-memory database (tests, frozen copies).
    pub fn open_in_memory() -> Result<Self, ExperienceError> {
        let p = ":memory:".to_string();
        let conn = Connection::open_in_memory().map_err(sql(&p))?;
        Self::init(conn, p)
    }

    /// The default location: `$SRDRONE_HOME/experience.sqlite` or the user's
    /// data dir (`$XDG_DATA_HOME/srdrone` or `~/.local/share/srdrone`).
    pub fn default_path() -> PathBuf {
        if let Some(h) = std::env::var_os("SRDRONE_HOME") {
            return PathBuf::from(h).join("experience.sqlite");
        }
        let base = std::env::var_os("XDG_DATA_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))
            .unwrap_or_else(|| PathBuf::from("."));
        base.join("srdrone").join("experience.sqlite")
    }

    fn init(mut conn: Connection, path: String) -> Result<Self, ExperienceError> {
        conn.busy_timeout(std::time::Duration::from_secs(5))
            .map_err(sql(&path))?;
        if path != ":memory:" {
            conn.pragma_update(None, "journal_mode", "WAL")
                .map_err(sql(&path))?;
        }
        conn.pragma_update(None, "synchronous", "NORMAL")
            .map_err(sql(&path))?;
        let version: i64 = conn
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .map_err(sql(&path))?;
        if version > SCHEMA_VERSION {
            return Err(ExperienceError::NewerSchema {
                path,
                found: version,
                supported: SCHEMA_VERSION,
            });
        }
        for (i, m) in MIGRATIONS.iter().enumerate().skip(version as usize) {
            let tx = conn.transaction().map_err(sql(&path))?;
            tx.execute_batch(m).map_err(sql(&path))?;
            tx.pragma_update(None, "user_version", (i + 1) as i64)
                .map_err(sql(&path))?;
            tx.commit().map_err(sql(&path))?;
        }
        Ok(ExperienceBase {
            conn,
            path,
            index: None,
        })
    }

    /// The database path.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// Number of stored experiences.
    pub fn len(&self) -> Result<usize, ExperienceError> {
        let n: i64 = self
            .conn
            .query_row("SELECT COUNT(*) FROM experiences", [], |r| r.get(0))
            .map_err(sql(&self.path))?;
        Ok(n as usize)
    }

    /// True when no experience is stored.
    pub fn is_empty(&self) -> Result<bool, ExperienceError> {
        Ok(self.len()? == 0)
    }

    /// Stores one experience with an optional embedding of its task unit
    /// (`model` names the embedding model). Returns the row id.
    pub fn insert(
        &mut self,
        e: &NewExperience,
        embedding: Option<(&str, &[f32])>,
    ) -> Result<i64, ExperienceError> {
        let edits = serde_json::to_string(&e.edits).map_err(|err| ExperienceError::BadRow {
            path: self.path.clone(),
            what: format!("edits do not serialise: {err}"),
        })?;
        let blob = embedding.map(|(_, v)| vec_to_blob(v));
        let model = embedding.map(|(m, _)| m.to_string());
        self.conn
            .execute(
                "INSERT INTO experiences (run_id, task_id, instruction, scene_kind, profile, \
                 iteration, layer, operation, rationale, edits_json, plan_snapshot, verdict_json, \
                 improved, embed_model, embedding) \
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, NULL, ?13, ?14)",
                params![
                    e.run_id,
                    e.task_id,
                    e.unit.instruction,
                    e.unit.scene_kind,
                    e.unit.profile,
                    e.iteration,
                    e.layer,
                    e.operation,
                    e.rationale,
                    edits,
                    e.plan_snapshot,
                    e.verdict.to_string(),
                    model,
                    blob,
                ],
            )
            .map_err(sql(&self.path))?;
        let id = self.conn.last_insert_rowid();
        if let (Some((m, v)), Some((im, ix))) = (embedding, self.index.as_mut()) {
            if m == im {
                ix.push(id, v);
            }
        }
        Ok(id)
    }

    /// Records whether the flight after these experiences improved.
    pub fn mark_improved(&mut self, ids: &[i64], improved: bool) -> Result<(), ExperienceError> {
        let tx = self.conn.transaction().map_err(sql(&self.path))?;
        for id in ids {
            tx.execute(
                "UPDATE experiences SET improved = ?1 WHERE id = ?2",
                params![improved as i64, id],
            )
            .map_err(sql(&self.path))?;
        }
        tx.commit().map_err(sql(&self.path))
    }

    /// One experience by id.
    pub fn get(&self, id: i64) -> Result<Option<Experience>, ExperienceError> {
        let mut st = self
            .conn
            .prepare(&format!("{SELECT_EXPERIENCE} WHERE id = ?1"))
            .map_err(sql(&self.path))?;
        let row = st
            .query_row([id], row_to_raw)
            .optional()
            .map_err(sql(&self.path))?;
        row.map(|r| r.into_experience(&self.path)).transpose()
    }

    /// All experiences in id order (optionally only those of `run_id`).
    pub fn list(&self, run_id: Option<&str>) -> Result<Vec<Experience>, ExperienceError> {
        let (q, args): (String, Vec<String>) = match run_id {
            Some(r) => (
                format!("{SELECT_EXPERIENCE} WHERE run_id = ?1 ORDER BY id"),
                vec![r.to_string()],
            ),
            None => (format!("{SELECT_EXPERIENCE} ORDER BY id"), vec![]),
        };
        let mut st = self.conn.prepare(&q).map_err(sql(&self.path))?;
        let rows = st
            .query_map(rusqlite::params_from_iter(args.iter()), row_to_raw)
            .map_err(sql(&self.path))?;
        let mut out = Vec::new();
        for r in rows {
            out.push(r.map_err(sql(&self.path))?.into_experience(&self.path)?);
        }
        Ok(out)
    }

    /// Loads (or reloads) the vector index of embeddings made by `model`.
    pub fn load_index(&mut self, model: &str) -> Result<usize, ExperienceError> {
        let mut st = self
            .conn
            .prepare("SELECT id, embedding FROM experiences WHERE embed_model = ?1 AND embedding IS NOT NULL ORDER BY id")
            .map_err(sql(&self.path))?;
        let rows = st
            .query_map([model], |r| {
                Ok((r.get::<_, i64>(0)?, r.get::<_, Vec<u8>>(1)?))
            })
            .map_err(sql(&self.path))?;
        let mut ix: Option<VectorIndex> = None;
        for r in rows {
            let (id, blob) = r.map_err(sql(&self.path))?;
            let v = blob_to_vec(&blob).ok_or_else(|| ExperienceError::BadRow {
                path: self.path.clone(),
                what: format!("experience {id}: embedding blob of {} bytes", blob.len()),
            })?;
            let ix = ix.get_or_insert_with(|| VectorIndex::new(v.len()));
            ix.push(id, &v);
        }
        let ix = ix.unwrap_or_default();
        let n = ix.len();
        drop(st);
        self.index = Some((model.to_string(), ix));
        Ok(n)
    }

    /// Retrieves the `k` most relevant experiences for `unit`.
    ///
    /// With `query_vec` from `model` (and stored vectors of that model), this
    /// is kNN by cosine; otherwise BM25 over the stored text. The mode used is
    /// returned alongside the hits.
    pub fn retrieve(
        &mut self,
        unit: &TaskUnit,
        query: Option<(&str, &[f32])>,
        k: usize,
    ) -> Result<(RetrievalMode, Vec<Hit>), ExperienceError> {
        if let Some((model, v)) = query {
            let need_load = !matches!(&self.index, Some((m, _)) if m == model);
            if need_load {
                self.load_index(model)?;
            }
            let hits = match &self.index {
                Some((_, ix)) if !ix.is_empty() => ix.knn(v, k),
                _ => Vec::new(),
            };
            if !hits.is_empty() {
                let mut out = Vec::with_capacity(hits.len());
                for (score, id) in hits {
                    if let Some(e) = self.get(id)? {
                        out.push(Hit {
                            score: score as f64,
                            experience: e,
                        });
                    }
                }
                return Ok((RetrievalMode::Embedding, out));
            }
        }
        let all = self.list(None)?;
        let docs: Vec<String> = all
            .iter()
            .map(|e| {
                format!(
                    "{} {} {} {}",
                    e.data.unit.retrieval_text(),
                    e.data.layer,
                    e.data.operation,
                    e.data.rationale
                )
            })
            .collect();
        let scores = bm25_scores(&unit.retrieval_text(), &docs);
        let mut scored: Vec<(f64, Experience)> = scores.into_iter().zip(all).collect();
        scored.retain(|(s, _)| *s > 0.0);
        scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.id.cmp(&b.1.id)));
        scored.truncate(k);
        Ok((
            RetrievalMode::Bm25,
            scored
                .into_iter()
                .map(|(score, experience)| Hit { score, experience })
                .collect(),
        ))
    }

    /// Deletes experiences per `policy`; returns how many were deleted.
    pub fn prune(&mut self, policy: &PrunePolicy) -> Result<usize, ExperienceError> {
        let tx = self.conn.transaction().map_err(sql(&self.path))?;
        let mut n = 0;
        if policy.drop_unimproved {
            n += tx
                .execute("DELETE FROM experiences WHERE improved = 0", [])
                .map_err(sql(&self.path))?;
        }
        if let Some(max) = policy.max_per_unit {
            n += tx
                .execute(
                    "DELETE FROM experiences WHERE id IN (SELECT id FROM (SELECT id, ROW_NUMBER() \
                     OVER (PARTITION BY instruction, scene_kind, profile ORDER BY id DESC) AS rn \
                     FROM experiences) WHERE rn > ?1)",
                    [max as i64],
                )
                .map_err(sql(&self.path))?;
        }
        tx.commit().map_err(sql(&self.path))?;
        self.index = None;
        Ok(n)
    }

    /// Writes every experience as JSON lines (embeddings included as arrays).
    pub fn export_jsonl<W: Write>(&self, mut w: W) -> Result<usize, ExperienceError> {
        let all = self.list(None)?;
        for e in &all {
            let emb = self.embedding_of(e.id)?;
            let line = serde_json::json!({ "experience": e, "embedding": emb });
            serde_json::to_writer(&mut w, &line).map_err(std::io::Error::other)?;
            w.write_all(b"\n")?;
        }
        w.flush()?;
        Ok(all.len())
    }

    /// Imports JSON lines written by [`ExperienceBase::export_jsonl`], all in
    /// one transaction (a bad line imports nothing and names the line).
    pub fn import_jsonl<R: BufRead>(&mut self, r: R) -> Result<usize, ExperienceError> {
        let mut parsed = Vec::new();
        for (i, line) in r.lines().enumerate() {
            let line = line?;
            if line.trim().is_empty() {
                continue;
            }
            #[derive(serde::Deserialize)]
            struct Line {
                experience: Experience,
                embedding: Option<Vec<f32>>,
            }
            let l: Line = serde_json::from_str(&line).map_err(|e| ExperienceError::BadRow {
                path: format!("import line {}", i + 1),
                what: e.to_string(),
            })?;
            parsed.push(l);
        }
        let tx = self.conn.transaction().map_err(sql(&self.path))?;
        for l in &parsed {
            let e = &l.experience;
            let edits = serde_json::to_string(&e.data.edits).unwrap_or_else(|_| "[]".into());
            tx.execute(
                "INSERT INTO experiences (run_id, task_id, instruction, scene_kind, profile, \
                 iteration, layer, operation, rationale, edits_json, plan_snapshot, verdict_json, \
                 improved, embed_model, embedding) \
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)",
                params![
                    e.data.run_id,
                    e.data.task_id,
                    e.data.unit.instruction,
                    e.data.unit.scene_kind,
                    e.data.unit.profile,
                    e.data.iteration,
                    e.data.layer,
                    e.data.operation,
                    e.data.rationale,
                    edits,
                    e.data.plan_snapshot,
                    e.data.verdict.to_string(),
                    e.improved.map(|b| b as i64),
                    e.embed_model,
                    l.embedding.as_deref().map(vec_to_blob),
                ],
            )
            .map_err(sql(&self.path))?;
        }
        tx.commit().map_err(sql(&self.path))?;
        self.index = None;
        Ok(parsed.len())
    }

    fn embedding_of(&self, id: i64) -> Result<Option<Vec<f32>>, ExperienceError> {
        let blob: Option<Vec<u8>> = self
            .conn
            .query_row(
                "SELECT embedding FROM experiences WHERE id = ?1",
                [id],
                |r| r.get(0),
            )
            .map_err(sql(&self.path))?;
        Ok(blob.as_deref().and_then(blob_to_vec))
    }

    /// Starts (or restarts) a run record.
    pub fn begin_run(&mut self, run: &RunRow) -> Result<(), ExperienceError> {
        self.conn
            .execute(
                "INSERT OR REPLACE INTO runs (run_id, task_id, instruction, reasoner, seed, status, summary_json) \
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                params![
                    run.run_id,
                    run.task_id,
                    run.instruction,
                    run.reasoner,
                    run.seed as i64,
                    run.status,
                    run.summary.as_ref().map(|s| s.to_string()),
                ],
            )
            .map_err(sql(&self.path))?;
        Ok(())
    }

    /// Finishes a run record with its status and summary.
    pub fn finish_run(
        &mut self,
        run_id: &str,
        status: &str,
        summary: &serde_json::Value,
    ) -> Result<(), ExperienceError> {
        self.conn
            .execute(
                "UPDATE runs SET status = ?1, summary_json = ?2 WHERE run_id = ?3",
                params![status, summary.to_string(), run_id],
            )
            .map_err(sql(&self.path))?;
        Ok(())
    }

    /// Stores one iteration of a run.
    pub fn record_iteration(&mut self, it: &IterationRow) -> Result<(), ExperienceError> {
        self.conn
            .execute(
                "INSERT OR REPLACE INTO iterations (run_id, iteration, plan_xml, verdict_json, oracle_json) \
                 VALUES (?1, ?2, ?3, ?4, ?5)",
                params![
                    it.run_id,
                    it.iteration,
                    it.plan_xml,
                    it.verdict.to_string(),
                    it.oracle.as_ref().map(|o| o.to_string()),
                ],
            )
            .map_err(sql(&self.path))?;
        Ok(())
    }

    /// The stored iterations of a run, in order.
    pub fn iterations(&self, run_id: &str) -> Result<Vec<IterationRow>, ExperienceError> {
        let mut st = self
            .conn
            .prepare("SELECT run_id, iteration, plan_xml, verdict_json, oracle_json FROM iterations WHERE run_id = ?1 ORDER BY iteration")
            .map_err(sql(&self.path))?;
        let rows = st
            .query_map([run_id], |r| {
                Ok((
                    r.get::<_, String>(0)?,
                    r.get::<_, i64>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, String>(3)?,
                    r.get::<_, Option<String>>(4)?,
                ))
            })
            .map_err(sql(&self.path))?;
        let mut out = Vec::new();
        for r in rows {
            let (run_id, iteration, plan_xml, verdict, oracle) = r.map_err(sql(&self.path))?;
            out.push(IterationRow {
                run_id,
                iteration: iteration as u32,
                plan_xml,
                verdict: parse_json(&self.path, &verdict)?,
                oracle: oracle.map(|o| parse_json(&self.path, &o)).transpose()?,
            });
        }
        Ok(out)
    }

    /// All runs, in insertion order.
    pub fn runs(&self) -> Result<Vec<RunRow>, ExperienceError> {
        let mut st = self
            .conn
            .prepare("SELECT run_id, task_id, instruction, reasoner, seed, status, summary_json FROM runs ORDER BY rowid")
            .map_err(sql(&self.path))?;
        let rows = st
            .query_map([], |r| {
                Ok((
                    r.get::<_, String>(0)?,
                    r.get::<_, Option<String>>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, String>(3)?,
                    r.get::<_, i64>(4)?,
                    r.get::<_, String>(5)?,
                    r.get::<_, Option<String>>(6)?,
                ))
            })
            .map_err(sql(&self.path))?;
        let mut out = Vec::new();
        for r in rows {
            let (run_id, task_id, instruction, reasoner, seed, status, summary) =
                r.map_err(sql(&self.path))?;
            out.push(RunRow {
                run_id,
                task_id,
                instruction,
                reasoner,
                seed: seed as u64,
                status,
                summary: summary.map(|s| parse_json(&self.path, &s)).transpose()?,
            });
        }
        Ok(out)
    }
}

const SELECT_EXPERIENCE: &str = "SELECT id, run_id, task_id, instruction, scene_kind, profile, \
    iteration, layer, operation, rationale, edits_json, plan_snapshot, verdict_json, improved, \
    embed_model FROM experiences";

struct RawRow {
    id: i64,
    run_id: String,
    task_id: Option<String>,
    unit: TaskUnit,
    iteration: i64,
    layer: String,
    operation: String,
    rationale: String,
    edits: String,
    plan: String,
    verdict: String,
    improved: Option<i64>,
    embed_model: Option<String>,
}

fn row_to_raw(r: &rusqlite::Row<'_>) -> rusqlite::Result<RawRow> {
    Ok(RawRow {
        id: r.get(0)?,
        run_id: r.get(1)?,
        task_id: r.get(2)?,
        unit: TaskUnit {
            instruction: r.get(3)?,
            scene_kind: r.get(4)?,
            profile: r.get(5)?,
        },
        iteration: r.get(6)?,
        layer: r.get(7)?,
        operation: r.get(8)?,
        rationale: r.get(9)?,
        edits: r.get(10)?,
        plan: r.get(11)?,
        verdict: r.get(12)?,
        improved: r.get(13)?,
        embed_model: r.get(14)?,
    })
}

impl RawRow {
    fn into_experience(self, path: &str) -> Result<Experience, ExperienceError> {
        let edits = serde_json::from_str(&self.edits).map_err(|e| ExperienceError::BadRow {
            path: path.to_string(),
            what: format!("experience {}: edits_json: {e}", self.id),
        })?;
        Ok(Experience {
            id: self.id,
            data: NewExperience {
                run_id: self.run_id,
                task_id: self.task_id,
                unit: self.unit,
                iteration: self.iteration as u32,
                layer: self.layer,
                operation: self.operation,
                rationale: self.rationale,
                edits,
                plan_snapshot: self.plan,
                verdict: parse_json(path, &self.verdict)?,
            },
            improved: self.improved.map(|v| v != 0),
            embed_model: self.embed_model,
        })
    }
}

fn parse_json(path: &str, s: &str) -> Result<serde_json::Value, ExperienceError> {
    serde_json::from_str(s).map_err(|e| ExperienceError::BadRow {
        path: path.to_string(),
        what: format!("stored JSON does not parse: {e}"),
    })
}

fn vec_to_blob(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn blob_to_vec(b: &[u8]) -> Option<Vec<f32>> {
    if !b.len().is_multiple_of(4) || b.is_empty() {
        return None;
    }
    Some(
        b.chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
    )
}
