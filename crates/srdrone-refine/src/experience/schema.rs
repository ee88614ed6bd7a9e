//! The experience base's SQLite schema and its migrations.
//!
//! The schema version is SQLite's `PRAGMA user_version`. Each migration
//! moves the database from version `i` to `i + 1` inside one transaction.
//! A database written by a newer srdrone (a version above
//! [`SCHEMA_VERSION`]) is refused with a clear error instead of being
//! silently misread.

/// The schema version this build writes and reads.
pub const SCHEMA_VERSION: i64 = 1;

/// Migration `i` brings the database from version `i` to `i + 1`.
pub(crate) const MIGRATIONS: &[&str] = &[
    // 0 -> 1: experiences, runs and iterations.
    r#"
    CREATE TABLE experiences (
        id            INTEGER PRIMARY KEY,
        run_id        TEXT    NOT NULL,
        task_id       TEXT,
        instruction   TEXT    NOT NULL,
        scene_kind    TEXT    NOT NULL,
        profile       TEXT    NOT NULL,
        iteration     INTEGER NOT NULL,
        layer         TEXT    NOT NULL,
        operation     TEXT    NOT NULL,
        rationale     TEXT    NOT NULL,
        edits_json    TEXT    NOT NULL,
        plan_snapshot TEXT    NOT NULL,
        verdict_json  TEXT    NOT NULL,
        improved      INTEGER,
        embed_model   TEXT,
        embedding     BLOB
    );
    CREATE INDEX experiences_unit ON experiences (instruction, scene_kind, profile);
    CREATE INDEX experiences_run ON experiences (run_id, iteration);
    CREATE TABLE runs (
        run_id       TEXT PRIMARY KEY,
        task_id      TEXT,
        instruction  TEXT NOT NULL,
        reasoner     TEXT NOT NULL,
        seed         INTEGER NOT NULL,
        status       TEXT NOT NULL,
        summary_json TEXT
    );
    CREATE TABLE iterations (
        run_id       TEXT    NOT NULL,
        iteration    INTEGER NOT NULL,
        plan_xml     TEXT    NOT NULL,
        verdict_json TEXT    NOT NULL,
        oracle_json  TEXT,
        PRIMARY KEY (run_id, iteration)
    );
    "#,
];
