//! ChatFly (TypeFly): static LLM planning in **MiniSpec**, interpreted
//! natively with every skill call running one node of the shared node
//! library on the same simulated vehicle.
//!
//! * [`grammar`]: the MiniSpec grammar and syntax tree;
//! * [`parse`](mod@parse): the strict parser (errors with line, column and what was
//!   expected) and [`extract_program`] for LLM replies;
//! * [`skills`]: the skill catalogue made from the task profile's manifest
//!   (TypeFly's abbreviation rule and catalogue line format);
//! * [`interp`]: the interpreter over a [`SkillSession`];
//! * [`prompt`]: the ChatFly planning prompt written for drone tasks;
//! * [`translate`](mod@translate): behaviour tree → MiniSpec (the offline adaptation).
//!
//! # Adaptation and departures (ChatFly / TypeFly `main`)
//!
//! * **One LLM call, one attempt** (`main` branch: no re-planning, no use of
//!   failure feedback; the error slot of the prompt stays empty).
//! * **Skills = the shared action set**: one low-level skill per node of
//!   the task profile's manifest, with the manifest's descriptions, plus
//!   position accessors and one high-level macro (`sweep`) written in terms
//!   of those primitives (`baselines.md` §2 rule 2). TypeFly's `query`,
//!   `picture`, `delay` and object-box accessors (`object_x/y/w/h`) have no
//!   counterpart in the shared node set and are left out.
//! * **Scene description**: TypeFly sends the live detector object list.
//!   At planning time the drone is landed and sees nothing useful, so the
//!   scene description is the briefing text every method gets (§2 rule 3);
//!   objects not in the briefing must be found by perception skills in the
//!   program.
//! * **Call syntax**: `abbr(args)` (TypeFly `incremental`) is what the
//!   prompt teaches; the `main` form `abbr,arg` is accepted too.
//! * **Checked before flight**: TypeFly `main` has a syntax checker that it
//!   does not call; here a program that does not parse, names an unknown
//!   skill or passes the wrong number of arguments never flies and counts
//!   as an **invalid plan** (§2 rule 5).
//! * **Execution**: a native AST interpreter; each low-level skill call is
//!   a one-node tree run by [`SkillSession::run_tree`] on the episode's
//!   vehicle, so the flight log has one action record per node activation
//!   as for a behaviour tree (action paths are those of the one-node trees,
//!   `MainTree/…`; the log header's `plan_xml` holds the MiniSpec program).
//! * **Offline adaptation**: the offline reasoner has no free completion;
//!   its behaviour tree is translated into MiniSpec by [`translate`](mod@translate) and
//!   run through the same parser, checker and interpreter. Reports label
//!   this "offline adaptation".

pub mod grammar;
pub mod interp;
pub mod parse;
pub mod prompt;
pub mod skills;
pub mod translate;

use srdrone_bt::NodeStatus;
use srdrone_drone::SkillSession;
use srdrone_msg::FlightLog;

pub use interp::{check, CheckError, Interpreter, RunOutcome, Val};
pub use parse::{extract_program, parse, ParseError};
pub use skills::Catalogue;
pub use translate::{translate, TranslateError};

use crate::episode::{exec_options, BenchTask};

/// Why a program did not fly.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProgramError {
    /// It does not parse.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// It names an unknown skill or passes wrong arguments.
    #[error(transparent)]
    Check(#[from] CheckError),
    /// The simulator could not be set up.
    #[error("flight setup: {0}")]
    Session(String),
}

/// A flown program.
#[derive(Debug, Clone)]
pub struct ProgramFlight {
    /// The flight log (one record per node activation).
    pub log: FlightLog,
    /// How the program ended.
    pub outcome: RunOutcome,
}

/// Parses and checks `src` against `cat`.
pub fn compile(src: &str, cat: &Catalogue) -> Result<grammar::Program, ProgramError> {
    let p = parse(src)?;
    check(&p, cat)?;
    Ok(p)
}

/// Parses, checks and flies the MiniSpec program `src` for `task` with
/// world `seed` (the same world as the behaviour-tree executor).
pub fn fly_program(
    src: &str,
    task: &BenchTask,
    seed: u64,
    cat: &Catalogue,
) -> Result<ProgramFlight, ProgramError> {
    let program = compile(src, cat)?;
    let mut session = SkillSession::sim(&task.task, &exec_options(task, seed), src)
        .map_err(|e| ProgramError::Session(e.to_string()))?;
    let outcome = Interpreter::new(cat, &mut session).run(&program);
    let log = match (&outcome.aborted, &outcome.returned) {
        (Some(why), _) => session.finish_with(NodeStatus::Failure, &format!("aborted: {why}")),
        (None, Some(Val::Bool(false) | Val::None)) => {
            session.finish_with(NodeStatus::Failure, "the program returned False")
        }
        _ => session.finish(),
    };
    Ok(ProgramFlight { log, outcome })
}

#[cfg(test)]
mod tests;
