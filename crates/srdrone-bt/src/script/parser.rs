//! Parser of the scripting language (spec §12.2–12.3): recursive descent
//! over the precedence levels, with positions and nesting limits.

use super::lexer::{tokenize, Tok, Token};
use super::ScriptError;

/// Maximum nesting (parentheses, unary operators, ternaries, assignments).
pub const MAX_NESTING: usize = 100;
/// Maximum height of an expression tree (long operator chains).
pub const MAX_HEIGHT: u32 = 256;

/// A unary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-`
    Neg,
    /// `!`
    Not,
    /// `~`
    Complement,
}

/// A binary (non-comparison) operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `..` (string concatenation)
    Concat,
    /// `&`
    BitAnd,
    /// `|`
    BitOr,
    /// `^`
    BitXor,
    /// `&&`
    And,
    /// `||`
    Or,
}

/// A comparison operator (chainable).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CmpOp {
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `>`
    Gt,
    /// `<=`
    Le,
    /// `>=`
    Ge,
}

/// An assignment operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AssignOp {
    /// `:=` (creates the entry)
    Define,
    /// `=` (entry must exist)
    Set,
    /// `+=`
    Add,
    /// `-=`
    Sub,
    /// `*=`
    Mul,
    /// `/=`
    Div,
}

/// An expression with its byte offset in the script.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Byte offset of its first token.
    pub offset: usize,
    pub(crate) height: u32,
}

/// Expression kinds.
#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// Integer literal.
    Int(i64),
    /// Real literal.
    Real(f64),
    /// String literal.
    Str(String),
    /// `true` / `false`.
    Bool(bool),
    /// Blackboard key or enum name.
    Ident(String),
    /// Prefix operator.
    Unary(UnaryOp, Box<Expr>),
    /// Infix operator.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// A comparison chain `a < b <= c`.
    Compare(Box<Expr>, Vec<(CmpOp, Expr)>),
    /// `c ? a : b`
    Ternary(Box<Expr>, Box<Expr>, Box<Expr>),
    /// `target op value`
    Assign(AssignOp, Box<Expr>, Box<Expr>),
}

/// A parsed script: one or more statements.
#[derive(Debug, Clone, PartialEq)]
pub struct Ast {
    /// Statements in order; the script's value is the last one's.
    pub statements: Vec<Expr>,
}

impl Ast {
    /// Every identifier the script mentions, with `true` if it is assigned
    /// (the target of an assignment), in order of appearance.
    pub fn variables(&self) -> Vec<(&str, bool)> {
        fn walk<'a>(e: &'a Expr, out: &mut Vec<(&'a str, bool)>) {
            match &e.kind {
                ExprKind::Ident(n) => out.push((n, false)),
                ExprKind::Unary(_, a) => walk(a, out),
                ExprKind::Binary(_, a, b) => {
                    walk(a, out);
                    walk(b, out)
                }
                ExprKind::Compare(a, rest) => {
                    walk(a, out);
                    for (_, r) in rest {
                        walk(r, out);
                    }
                }
                ExprKind::Ternary(a, b, c) => {
                    walk(a, out);
                    walk(b, out);
                    walk(c, out)
                }
                ExprKind::Assign(_, t, v) => {
                    if let ExprKind::Ident(n) = &t.kind {
                        out.push((n, true));
                    } else {
                        walk(t, out);
                    }
                    walk(v, out)
                }
                _ => {}
            }
        }
        let mut out = Vec::new();
        for s in &self.statements {
            walk(s, &mut out);
        }
        out
    }
}

struct Parser<'a> {
    code: &'a str,
    toks: Vec<Token>,
    pos: usize,
    depth: usize,
    strict: bool,
}

/// Parses a script. `strict` requires `;` between statements and rejects an
/// assignment whose target is not a plain identifier.
pub fn parse_script(code: &str, strict: bool) -> Result<Ast, ScriptError> {
    let toks = tokenize(code)?;
    let mut p = Parser {
        code,
        toks,
        pos: 0,
        depth: 0,
        strict,
    };
    let mut statements = Vec::new();
    loop {
        while p.eat(";") {}
        if p.at_end() {
            break;
        }
        let e = p.expression()?;
        statements.push(e);
        if p.at_end() {
            break;
        }
        if p.peek_op(";") {
            continue;
        }
        if p.strict || !p.can_start_expression() {
            return Err(p.err_here(if p.strict {
                "expected `;` or end of script"
            } else {
                "unexpected token"
            }));
        }
    }
    if statements.is_empty() {
        return Err(ScriptError::at(code, 0, "empty script"));
    }
    Ok(Ast { statements })
}

fn mk(kind: ExprKind, offset: usize, height: u32, code: &str) -> Result<Expr, ScriptError> {
    if height > MAX_HEIGHT {
        return Err(ScriptError::at(
            code,
            offset,
            format!("expression too complex (more than {MAX_HEIGHT} levels)"),
        ));
    }
    Ok(Expr {
        kind,
        offset,
        height,
    })
}

impl Parser<'_> {
    fn at_end(&self) -> bool {
        self.pos >= self.toks.len()
    }

    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.tok)
    }

    fn peek_op(&self, op: &str) -> bool {
        matches!(self.peek(), Some(Tok::Op(o)) if *o == op)
    }

    fn eat(&mut self, op: &str) -> bool {
        if self.peek_op(op) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn offset(&self) -> usize {
        self.toks
            .get(self.pos)
            .map(|t| t.offset)
            .unwrap_or(self.code.len())
    }

    fn err_here(&self, msg: impl Into<String>) -> ScriptError {
        let msg = msg.into();
        match self.toks.get(self.pos) {
            Some(t) => ScriptError::at(
                self.code,
                t.offset,
                format!("{msg} (found {})", describe(&t.tok)),
            ),
            None => ScriptError::at(
                self.code,
                self.code.len(),
                format!("{msg} (found end of script)"),
            ),
        }
    }

    fn can_start_expression(&self) -> bool {
        match self.peek() {
            Some(Tok::Op(o)) => matches!(*o, "(" | "-" | "!" | "~"),
            Some(_) => true,
            None => false,
        }
    }

    fn enter(&mut self) -> Result<(), ScriptError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(ScriptError::at(
                self.code,
                self.offset(),
                format!("expression nested deeper than {MAX_NESTING} levels"),
            ));
        }
        Ok(())
    }

    fn expression(&mut self) -> Result<Expr, ScriptError> {
        self.enter()?;
        let r = self.expression_inner();
        self.depth -= 1;
        r
    }

    fn expression_inner(&mut self) -> Result<Expr, ScriptError> {
        let lhs = self.ternary()?;
        let op = match self.peek() {
            Some(Tok::Op(":=")) => AssignOp::Define,
            Some(Tok::Op("=")) => AssignOp::Set,
            Some(Tok::Op("+=")) => AssignOp::Add,
            Some(Tok::Op("-=")) => AssignOp::Sub,
            Some(Tok::Op("*=")) => AssignOp::Mul,
            Some(Tok::Op("/=")) => AssignOp::Div,
            _ => return Ok(lhs),
        };
        if self.strict && !matches!(lhs.kind, ExprKind::Ident(_)) {
            return Err(ScriptError::at(
                self.code,
                lhs.offset,
                "the left side of an assignment must be a blackboard key",
            ));
        }
        self.pos += 1;
        let rhs = self.expression()?;
        let off = lhs.offset;
        let h = 1 + lhs.height.max(rhs.height);
        mk(
            ExprKind::Assign(op, Box::new(lhs), Box::new(rhs)),
            off,
            h,
            self.code,
        )
    }

    fn ternary(&mut self) -> Result<Expr, ScriptError> {
        let cond = self.logical_or()?;
        if !self.eat("?") {
            return Ok(cond);
        }
        self.enter()?;
        let a = self.expression()?;
        if !self.eat(":") {
            self.depth -= 1;
            return Err(self.err_here("expected `:` in ternary expression"));
        }
        let b = self.ternary();
        self.depth -= 1;
        let b = b?;
        let off = cond.offset;
        let h = 1 + cond.height.max(a.height).max(b.height);
        mk(
            ExprKind::Ternary(Box::new(cond), Box::new(a), Box::new(b)),
            off,
            h,
            self.code,
        )
    }

    fn binary_level(
        &mut self,
        ops: &[(&str, BinOp)],
        next: fn(&mut Self) -> Result<Expr, ScriptError>,
    ) -> Result<Expr, ScriptError> {
        let mut lhs = next(self)?;
        'outer: loop {
            for (s, op) in ops {
                if self.peek_op(s) {
                    self.pos += 1;
                    let rhs = next(self)?;
                    let off = lhs.offset;
                    let h = 1 + lhs.height.max(rhs.height);
                    lhs = mk(
                        ExprKind::Binary(*op, Box::new(lhs), Box::new(rhs)),
                        off,
                        h,
                        self.code,
                    )?;
                    continue 'outer;
                }
            }
            return Ok(lhs);
        }
    }

    fn logical_or(&mut self) -> Result<Expr, ScriptError> {
        self.binary_level(&[("||", BinOp::Or)], Self::logical_and)
    }

    fn logical_and(&mut self) -> Result<Expr, ScriptError> {
        self.binary_level(&[("&&", BinOp::And)], Self::comparison)
    }

    fn comparison(&mut self) -> Result<Expr, ScriptError> {
        let first = self.bit_or()?;
        let mut rest = Vec::new();
        let mut h = first.height;
        loop {
            let op = match self.peek() {
                Some(Tok::Op("==")) => CmpOp::Eq,
                Some(Tok::Op("!=")) => CmpOp::Ne,
                Some(Tok::Op("<")) => CmpOp::Lt,
                Some(Tok::Op(">")) => CmpOp::Gt,
                Some(Tok::Op("<=")) => CmpOp::Le,
                Some(Tok::Op(">=")) => CmpOp::Ge,
                _ => break,
            };
            self.pos += 1;
            let e = self.bit_or()?;
            h = h.max(e.height);
            rest.push((op, e));
        }
        if rest.is_empty() {
            return Ok(first);
        }
        let off = first.offset;
        mk(
            ExprKind::Compare(Box::new(first), rest),
            off,
            h + 1,
            self.code,
        )
    }

    fn bit_or(&mut self) -> Result<Expr, ScriptError> {
        self.binary_level(&[("|", BinOp::BitOr), ("^", BinOp::BitXor)], Self::bit_and)
    }

    fn bit_and(&mut self) -> Result<Expr, ScriptError> {
        self.binary_level(&[("&", BinOp::BitAnd)], Self::additive)
    }

    fn additive(&mut self) -> Result<Expr, ScriptError> {
        self.binary_level(
            &[("+", BinOp::Add), ("-", BinOp::Sub), ("..", BinOp::Concat)],
            Self::multiplicative,
        )
    }

    fn multiplicative(&mut self) -> Result<Expr, ScriptError> {
        self.binary_level(&[("*", BinOp::Mul), ("/", BinOp::Div)], Self::unary)
    }

    fn unary(&mut self) -> Result<Expr, ScriptError> {
        let op = match self.peek() {
            Some(Tok::Op("-")) => UnaryOp::Neg,
            Some(Tok::Op("!")) => UnaryOp::Not,
            Some(Tok::Op("~")) => UnaryOp::Complement,
            _ => return self.primary(),
        };
        let off = self.offset();
        self.pos += 1;
        self.enter()?;
        let e = self.unary();
        self.depth -= 1;
        let e = e?;
        let h = e.height + 1;
        mk(ExprKind::Unary(op, Box::new(e)), off, h, self.code)
    }

    fn primary(&mut self) -> Result<Expr, ScriptError> {
        let off = self.offset();
        let kind = match self.peek().cloned() {
            Some(Tok::Int(i)) => ExprKind::Int(i),
            Some(Tok::Real(r)) => ExprKind::Real(r),
            Some(Tok::Str(s)) => ExprKind::Str(s),
            Some(Tok::Bool(b)) => ExprKind::Bool(b),
            Some(Tok::Ident(n)) => ExprKind::Ident(n),
            Some(Tok::Op("(")) => {
                self.pos += 1;
                let e = self.expression()?;
                if !self.eat(")") {
                    return Err(self.err_here("expected `)`"));
                }
                return Ok(e);
            }
            _ => return Err(self.err_here("expected a value")),
        };
        self.pos += 1;
        mk(kind, off, 1, self.code)
    }
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Int(i) => format!("integer {i}"),
        Tok::Real(r) => format!("number {r}"),
        Tok::Str(s) => format!("string '{s}'"),
        Tok::Bool(b) => format!("{b}"),
        Tok::Ident(n) => format!("identifier `{n}`"),
        Tok::Op(o) => format!("`{o}`"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_assoc() {
        let a = parse_script("x := 1 + 2 * 3", true).unwrap();
        match &a.statements[0].kind {
            ExprKind::Assign(AssignOp::Define, _, v) => match &v.kind {
                ExprKind::Binary(BinOp::Add, _, r) => {
                    assert!(matches!(r.kind, ExprKind::Binary(BinOp::Mul, _, _)))
                }
                k => panic!("{k:?}"),
            },
            k => panic!("{k:?}"),
        }
        let b = parse_script("10 - 4 - 3", true).unwrap();
        match &b.statements[0].kind {
            ExprKind::Binary(BinOp::Sub, l, _) => {
                assert!(matches!(l.kind, ExprKind::Binary(BinOp::Sub, _, _)))
            }
            k => panic!("{k:?}"),
        }
    }

    #[test]
    fn statements_and_errors() {
        assert_eq!(
            parse_script("a:=1; b:=2;;", true).unwrap().statements.len(),
            2
        );
        assert!(parse_script("a:=1 b:=2", true).is_err());
        assert_eq!(
            parse_script("a:=1 b:=2", false).unwrap().statements.len(),
            2
        );
        assert!(parse_script("", true).is_err());
        assert!(parse_script(" ; ; ", true).is_err());
        assert!(parse_script("(1 + 2", true).is_err());
        assert!(parse_script("1 +", true).is_err());
        let deep = format!("{}1{}", "(".repeat(500), ")".repeat(500));
        assert!(parse_script(&deep, true).is_err());
        let long = vec!["1"; 10_000].join("+");
        assert!(parse_script(&long, true).is_err());
        let e = parse_script("x := 'abc", true).unwrap_err();
        assert_eq!(e.offset, 5);
        assert_eq!(e.col, 6);
    }
}
