//! The scripting language of `Script`, `ScriptCondition`, `Precondition`
//! and the `_pre/_post` attributes (spec §12).
//!
//! [`parse`] turns source text into an [`Ast`] (or a [`ScriptError`] with
//! its position); the runtime compiles the AST once, when the tree is
//! built, resolving every identifier to a blackboard slot or an enum value.

mod eval;
mod lexer;
mod parser;

use std::collections::HashMap;
use std::fmt;

pub use lexer::{tokenize, Tok, Token};
pub use parser::{AssignOp, Ast, BinOp, CmpOp, Expr, ExprKind, UnaryOp, MAX_HEIGHT, MAX_NESTING};

pub(crate) use eval::{truthy, Env, Program};

use crate::blackboard::Blackboards;

/// A script that does not parse: where and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptError {
    /// Byte offset in the script.
    pub offset: usize,
    /// 1-based line within the script.
    pub line: u32,
    /// 1-based column (in characters) within the line.
    pub col: u32,
    /// What is wrong.
    pub message: String,
}

impl ScriptError {
    pub(crate) fn at(code: &str, offset: usize, message: impl Into<String>) -> ScriptError {
        let offset = offset.min(code.len());
        let before = &code[..offset];
        let line = before.matches('\n').count() as u32 + 1;
        let col = before
            .rsplit('\n')
            .next()
            .map(|l| l.chars().count())
            .unwrap_or(0) as u32
            + 1;
        ScriptError {
            offset,
            line,
            col,
            message: message.into(),
        }
    }
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.col, self.message)
    }
}

impl std::error::Error for ScriptError {}

/// Which grammar to accept.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Dialect {
    /// BT.CPP 4.10: statements may follow each other without `;`.
    Compat,
    /// `;` required between statements; assignment targets must be keys.
    #[default]
    Strict,
}

/// Parses a script with the strict grammar (the engine's default mode).
pub fn parse(code: &str) -> Result<Ast, ScriptError> {
    parser::parse_script(code, true)
}

/// Parses a script with the given grammar.
pub fn parse_with(code: &str, dialect: Dialect) -> Result<Ast, ScriptError> {
    parser::parse_script(code, dialect == Dialect::Strict)
}

/// Parses and compiles `code` against `board`.
pub(crate) fn compile(
    code: &str,
    strict: bool,
    bbs: &mut Blackboards,
    board: u32,
    enums: &HashMap<String, i64>,
) -> Result<Program, ScriptError> {
    let ast = parser::parse_script(code, strict)?;
    eval::compile_ast(code, &ast, strict, bbs, board, enums)
}
