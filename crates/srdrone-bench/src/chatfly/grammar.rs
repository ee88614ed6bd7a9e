//! The MiniSpec grammar (TypeFly's plan language) as srdrone reads it, and
//! its syntax tree.
//!
//! ```text
//! program     ::= block
//! block       ::= [statement (';' statement)* [';']]
//! statement   ::= assignment | conditional | loop | return | expression
//! assignment  ::= variable '=' expression
//! conditional ::= '?' expression '{' block '}'
//! loop        ::= integer '{' block '}'
//! return      ::= '->' expression
//! expression  ::= and ('|' and)*
//! and         ::= unary ('&' unary)*
//! unary       ::= '!' unary | comparison
//! comparison  ::= value [('==' | '!=' | '<' | '<=' | '>' | '>=') value]
//! value       ::= number | string | 'True' | 'False' | variable | parameter
//!               | call | '(' expression ')'
//! call        ::= name '(' [expression (',' expression)*] ')'   (TypeFly `incremental`)
//!               | name (',' value)*                             (TypeFly `main`: `mf,1.5`)
//! variable    ::= '_' digits                                    (`_1`, `_2`, …)
//! parameter   ::= '$' digits                                    (inside high-level skills)
//! name        ::= letter (letter | digit | '_')*               (a skill's abbreviation or name)
//! string      ::= "'" … "'" | '"' … '"'
//! number      ::= ['-'] digits ['.' digits]
//! ```
//!
//! Notes (where srdrone is stricter or wider than TypeFly's BNF):
//! * statements are separated by `;`; after a statement that ends with
//!   `}` the `;` may be left out (TypeFly's examples do both); line breaks
//!   and spaces are insignificant;
//! * a bare name in statement or expression position is a call without
//!   arguments (`la` lands); a bare name as an *argument* is a string
//!   (`iv,frame` / `od(frame)` look for a frame), as in TypeFly's examples;
//! * an assignment takes any expression (TypeFly's takes a skill call), so
//!   a translated behaviour tree can keep success flags (`_3=_2!=False`);
//! * there is no `else` and no `while` (as in TypeFly `main`).

/// A position in the program text (1-based).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct Pos {
    /// Line, 1-based.
    pub line: u32,
    /// Column (characters), 1-based.
    pub col: u32,
}

impl std::fmt::Display for Pos {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}, column {}", self.line, self.col)
    }
}

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `&`
    And,
    /// `|`
    Or,
}

impl BinOp {
    /// The operator as written.
    pub fn as_str(self) -> &'static str {
        match self {
            BinOp::Eq => "==",
            BinOp::Ne => "!=",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Gt => ">",
            BinOp::Ge => ">=",
            BinOp::And => "&",
            BinOp::Or => "|",
        }
    }
}

/// An expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A number.
    Num(f64),
    /// A string (quoted, or a bare name used as an argument).
    Str(String),
    /// `True` / `False`.
    Bool(bool),
    /// `_k`.
    Var(u32, Pos),
    /// `$k` (a high-level skill's k-th argument).
    Param(u32, Pos),
    /// A skill call.
    Call {
        /// The name or abbreviation as written.
        name: String,
        /// Arguments.
        args: Vec<Expr>,
        /// Where the name starts.
        pos: Pos,
    },
    /// `!e`.
    Not(Box<Expr>),
    /// `a op b`.
    Bin(BinOp, Box<Expr>, Box<Expr>),
}

/// A statement.
#[derive(Debug, Clone, PartialEq)]
pub enum Stmt {
    /// An expression evaluated for its effect (usually a skill call).
    Expr(Expr, Pos),
    /// `_k = e`.
    Assign(u32, Expr, Pos),
    /// `?cond{block}`.
    If(Expr, Vec<Stmt>, Pos),
    /// `n{block}`.
    Loop(u32, Vec<Stmt>, Pos),
    /// `->e`.
    Return(Expr, Pos),
}

impl Stmt {
    /// Where the statement starts.
    pub fn pos(&self) -> Pos {
        match self {
            Stmt::Expr(_, p)
            | Stmt::Assign(_, _, p)
            | Stmt::If(_, _, p)
            | Stmt::Loop(_, _, p)
            | Stmt::Return(_, p) => *p,
        }
    }
}

/// A parsed program.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// Top-level statements.
    pub body: Vec<Stmt>,
}

fn fmt_num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        let s = format!("{x:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Writes an expression back as MiniSpec (canonical spacing).
pub fn write_expr(e: &Expr) -> String {
    match e {
        Expr::Num(x) => fmt_num(*x),
        Expr::Str(s) => format!("'{}'", s.replace(['\'', '"'], "")),
        Expr::Bool(b) => if *b { "True" } else { "False" }.into(),
        Expr::Var(k, _) => format!("_{k}"),
        Expr::Param(k, _) => format!("${k}"),
        Expr::Call { name, args, .. } => {
            if args.is_empty() {
                name.clone()
            } else {
                format!(
                    "{name}({})",
                    args.iter().map(write_expr).collect::<Vec<_>>().join(",")
                )
            }
        }
        Expr::Not(a) => format!("!{}", write_atom(a)),
        Expr::Bin(op, a, b) => format!("{}{}{}", write_atom(a), op.as_str(), write_atom(b)),
    }
}

fn write_atom(e: &Expr) -> String {
    match e {
        Expr::Bin(..) => format!("({})", write_expr(e)),
        _ => write_expr(e),
    }
}

/// Writes statements back as one MiniSpec line.
pub fn write_block(b: &[Stmt]) -> String {
    b.iter().map(write_stmt).collect::<Vec<_>>().join(";")
}

fn write_stmt(s: &Stmt) -> String {
    match s {
        Stmt::Expr(e, _) => write_expr(e),
        Stmt::Assign(k, e, _) => format!("_{k}={}", write_expr(e)),
        Stmt::If(c, b, _) => format!("?{}{{{}}}", write_expr(c), write_block(b)),
        Stmt::Loop(n, b, _) => format!("{n}{{{}}}", write_block(b)),
        Stmt::Return(e, _) => format!("->{}", write_expr(e)),
    }
}

/// Writes a program back as one MiniSpec line.
pub fn write_program(p: &Program) -> String {
    write_block(&p.body)
}
