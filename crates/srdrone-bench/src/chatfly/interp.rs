//! The MiniSpec interpreter: walks the syntax tree; every low-level skill
//! call runs **one node** of the shared node library as a one-node tree on
//! the session's vehicle ([`SkillSession::run_tree`]), so the flight is
//! recorded in the same [`FlightLog`](srdrone_msg::FlightLog) with the same
//! action records, telemetry and events as a behaviour tree's.
//!
//! Semantics (TypeFly's, made precise):
//! * a skill call's value is its node's first position output, or `True`,
//!   on SUCCESS and `False` on FAILURE;
//! * a call **used as a statement** whose node fails aborts the program
//!   (TypeFly: a failing skill raises and ends the plan); a call whose value
//!   is used (assigned, compared, tested by `?`) does not;
//! * `->v` ends the program (or returns from a high-level skill);
//! * the flight ending (crash, time limit) aborts the program;
//! * at most [`MAX_CALLS`] skill calls run per program.

use std::collections::HashMap;

use srdrone_drone::{ExecError, SkillSession};

use super::grammar::{BinOp, Expr, Pos, Program, Stmt};
use super::parse::parse;
use super::skills::{Catalogue, Skill, SkillKind};

/// Skill calls allowed in one program run.
pub const MAX_CALLS: u32 = 300;

/// A MiniSpec value.
#[derive(Debug, Clone, PartialEq)]
pub enum Val {
    /// No value.
    None,
    /// Boolean.
    Bool(bool),
    /// Number.
    Num(f64),
    /// String.
    Str(String),
    /// A point `x;y;z` (a position output).
    Point([f64; 3]),
}

impl Val {
    fn truthy(&self) -> bool {
        match self {
            Val::None => false,
            Val::Bool(b) => *b,
            Val::Num(x) => *x != 0.0,
            Val::Str(s) => !s.is_empty(),
            Val::Point(_) => true,
        }
    }
    fn falsy_eq(&self) -> bool {
        matches!(self, Val::None | Val::Bool(false))
    }
    /// The value as MiniSpec shows it.
    pub fn show(&self) -> String {
        match self {
            Val::None => "None".into(),
            Val::Bool(b) => if *b { "True" } else { "False" }.into(),
            Val::Num(x) => format!("{x}"),
            Val::Str(s) => format!("'{s}'"),
            Val::Point(p) => format!("{:.2};{:.2};{:.2}", p[0], p[1], p[2]),
        }
    }
    fn from_text(t: &str) -> Val {
        let parts: Vec<&str> = t.split(';').map(str::trim).collect();
        if parts.len() == 3 {
            let xs: Vec<f64> = parts.iter().filter_map(|p| p.parse().ok()).collect();
            if xs.len() == 3 {
                return Val::Point([xs[0], xs[1], xs[2]]);
            }
        }
        match t.trim().parse::<f64>() {
            Ok(x) => Val::Num(x),
            Err(_) => Val::Str(t.to_string()),
        }
    }
}

/// A static error (before flight): an unknown skill or a wrong argument
/// count. Like a syntax error it makes the plan invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("MiniSpec error at {pos}: {message}")]
pub struct CheckError {
    /// Where.
    pub pos: Pos,
    /// What.
    pub message: String,
}

/// Checks every call of `program` against the catalogue: the skill exists
/// and gets between its required and total number of arguments; `$k` only
/// inside high-level skills.
pub fn check(program: &Program, cat: &Catalogue) -> Result<(), CheckError> {
    fn expr(e: &Expr, cat: &Catalogue) -> Result<(), CheckError> {
        match e {
            Expr::Call { name, args, pos } => {
                let Some(s) = cat.get(name) else {
                    return Err(CheckError {
                        pos: *pos,
                        message: format!(
                            "unknown skill `{name}`; the skills are: {}",
                            cat.names().join(", ")
                        ),
                    });
                };
                if args.len() < s.required_args() || args.len() > s.args.len() {
                    return Err(CheckError {
                        pos: *pos,
                        message: format!(
                            "skill `{name}` ({}) takes {} argument(s) ({}), got {}",
                            s.name,
                            if s.required_args() == s.args.len() {
                                s.args.len().to_string()
                            } else {
                                format!("{} to {}", s.required_args(), s.args.len())
                            },
                            s.args
                                .iter()
                                .map(|a| a.port.as_str())
                                .collect::<Vec<_>>()
                                .join(", "),
                            args.len()
                        ),
                    });
                }
                args.iter().try_for_each(|a| expr(a, cat))
            }
            Expr::Param(k, pos) => Err(CheckError {
                pos: *pos,
                message: format!("`${k}` is only allowed inside a high-level skill"),
            }),
            Expr::Not(a) => expr(a, cat),
            Expr::Bin(_, a, b) => {
                expr(a, cat)?;
                expr(b, cat)
            }
            _ => Ok(()),
        }
    }
    fn block(b: &[Stmt], cat: &Catalogue) -> Result<(), CheckError> {
        for s in b {
            match s {
                Stmt::Expr(e, _) | Stmt::Assign(_, e, _) | Stmt::Return(e, _) => expr(e, cat)?,
                Stmt::If(c, b, _) => {
                    expr(c, cat)?;
                    block(b, cat)?;
                }
                Stmt::Loop(_, b, _) => block(b, cat)?,
            }
        }
        Ok(())
    }
    block(&program.body, cat)
}

/// How a program run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// The value of `->` at top level, if the program returned.
    pub returned: Option<Val>,
    /// Why the program was aborted (failed statement call, flight ended,
    /// type error), with the position.
    pub aborted: Option<String>,
    /// Skill calls that ran a node.
    pub node_calls: u32,
    /// One line per skill call: position, skill, arguments, result.
    pub trace: Vec<String>,
    /// `log` notes.
    pub notes: Vec<String>,
}

enum Flow {
    Return(Val),
    Abort(String),
}

struct Frame {
    vars: HashMap<u32, Val>,
    params: Vec<Val>,
}

/// Runs MiniSpec programs on a session.
pub struct Interpreter<'a> {
    cat: &'a Catalogue,
    session: &'a mut SkillSession,
    last_out: HashMap<(String, String), Val>,
    calls: u32,
    node_calls: u32,
    trace: Vec<String>,
    notes: Vec<String>,
    macros: HashMap<String, Program>,
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn out_key(port: &str) -> String {
    format!("__ms_{port}")
}

impl<'a> Interpreter<'a> {
    /// An interpreter over `session` with the skills of `cat`.
    pub fn new(cat: &'a Catalogue, session: &'a mut SkillSession) -> Self {
        let mut macros = HashMap::new();
        for s in &cat.skills {
            if let SkillKind::Macro(src) = &s.kind {
                if let Ok(p) = parse(src) {
                    macros.insert(s.name.clone(), p);
                }
            }
        }
        Interpreter {
            cat,
            session,
            last_out: HashMap::new(),
            calls: 0,
            node_calls: 0,
            trace: Vec::new(),
            notes: Vec::new(),
            macros,
        }
    }

    /// Runs `program` (checked with [`check`] first by the caller).
    pub fn run(mut self, program: &Program) -> RunOutcome {
        let mut frame = Frame {
            vars: HashMap::new(),
            params: Vec::new(),
        };
        let (returned, aborted) = match self.block(&program.body, &mut frame) {
            Ok(()) => (None, None),
            Err(Flow::Return(v)) => (Some(v), None),
            Err(Flow::Abort(why)) => (None, Some(why)),
        };
        RunOutcome {
            returned,
            aborted,
            node_calls: self.node_calls,
            trace: self.trace,
            notes: self.notes,
        }
    }

    fn block(&mut self, b: &[Stmt], f: &mut Frame) -> Result<(), Flow> {
        for s in b {
            match s {
                Stmt::Expr(Expr::Call { name, args, pos }, _) => {
                    let v = self.call(name, args, *pos, f)?;
                    if v.falsy_eq() {
                        let why = self
                            .session
                            .actions()
                            .last()
                            .and_then(|a| a.failure.as_ref().map(|t| t.reason.clone()))
                            .unwrap_or_else(|| "it returned False".into());
                        return Err(Flow::Abort(format!("{pos}: skill `{name}` failed: {why}")));
                    }
                }
                Stmt::Expr(e, _) => {
                    self.eval(e, f)?;
                }
                Stmt::Assign(k, e, _) => {
                    let v = self.eval(e, f)?;
                    f.vars.insert(*k, v);
                }
                Stmt::If(c, body, _) => {
                    if self.eval(c, f)?.truthy() {
                        self.block(body, f)?;
                    }
                }
                Stmt::Loop(n, body, _) => {
                    for _ in 0..*n {
                        self.block(body, f)?;
                    }
                }
                Stmt::Return(e, _) => {
                    let v = self.eval(e, f)?;
                    return Err(Flow::Return(v));
                }
            }
        }
        Ok(())
    }

    fn eval(&mut self, e: &Expr, f: &mut Frame) -> Result<Val, Flow> {
        Ok(match e {
            Expr::Num(x) => Val::Num(*x),
            Expr::Str(s) => Val::Str(s.clone()),
            Expr::Bool(b) => Val::Bool(*b),
            Expr::Var(k, pos) => match f.vars.get(k) {
                Some(v) => v.clone(),
                None => {
                    return Err(Flow::Abort(format!(
                        "{pos}: variable `_{k}` is read before it is assigned"
                    )))
                }
            },
            Expr::Param(k, pos) => match f.params.get((*k as usize).wrapping_sub(1)) {
                Some(v) => v.clone(),
                None => return Err(Flow::Abort(format!("{pos}: `${k}` has no argument"))),
            },
            Expr::Call { name, args, pos } => self.call(name, args, *pos, f)?,
            Expr::Not(a) => Val::Bool(!self.eval(a, f)?.truthy()),
            Expr::Bin(BinOp::And, a, b) => {
                let a = self.eval(a, f)?;
                Val::Bool(a.truthy() && self.eval(b, f)?.truthy())
            }
            Expr::Bin(BinOp::Or, a, b) => {
                let a = self.eval(a, f)?;
                Val::Bool(a.truthy() || self.eval(b, f)?.truthy())
            }
            Expr::Bin(op, a, b) => {
                let a = self.eval(a, f)?;
                let b = self.eval(b, f)?;
                Val::Bool(compare(*op, &a, &b).map_err(Flow::Abort)?)
            }
        })
    }

    fn call(&mut self, name: &str, args: &[Expr], pos: Pos, f: &mut Frame) -> Result<Val, Flow> {
        let Some(skill) = self.cat.get(name) else {
            return Err(Flow::Abort(format!("{pos}: unknown skill `{name}`")));
        };
        let skill: Skill = skill.clone();
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.eval(a, f)?);
        }
        self.calls += 1;
        if self.calls > MAX_CALLS {
            return Err(Flow::Abort(format!(
                "{pos}: more than {MAX_CALLS} skill calls; the program was stopped"
            )));
        }
        match &skill.kind {
            SkillKind::Log => {
                let text = vals.first().map(Val::show).unwrap_or_default();
                self.notes.push(text);
                Ok(Val::Bool(true))
            }
            SkillKind::Accessor { node, port } => Ok(self
                .last_out
                .get(&(node.clone(), port.clone()))
                .cloned()
                .unwrap_or(Val::Bool(false))),
            SkillKind::Macro(_) => {
                let Some(body) = self.macros.get(&skill.name).cloned() else {
                    return Err(Flow::Abort(format!(
                        "{pos}: high-level skill `{}` has no valid body",
                        skill.name
                    )));
                };
                let mut frame = Frame {
                    vars: HashMap::new(),
                    params: vals,
                };
                match self.block(&body.body, &mut frame) {
                    Ok(()) => Ok(Val::Bool(true)),
                    Err(Flow::Return(v)) => Ok(v),
                    Err(abort) => Err(abort),
                }
            }
            SkillKind::Node {
                node,
                returns,
                outputs,
            } => {
                let mut attrs = String::new();
                for (a, v) in skill.args.iter().zip(&vals) {
                    let text = port_text(&skill, a, v, pos)?;
                    attrs.push_str(&format!(" {}=\"{}\"", a.port, xml_escape(&text)));
                }
                for o in outputs {
                    attrs.push_str(&format!(" {o}=\"{{{}}}\"", out_key(o)));
                }
                let xml = format!(
                    "<root BTCPP_format=\"4\" main_tree_to_execute=\"MainTree\"><BehaviorTree ID=\"MainTree\"><{node}{attrs}/></BehaviorTree></root>"
                );
                let shown = format!(
                    "{pos}: {}({})",
                    skill.abbr,
                    vals.iter().map(Val::show).collect::<Vec<_>>().join(",")
                );
                let res = self.session.run_tree(&xml);
                self.node_calls += 1;
                match res {
                    Ok(o) => {
                        if o.crashed || o.timed_out {
                            self.trace
                                .push(format!("{shown} -> flight ended: {}", o.reason));
                            return Err(Flow::Abort(format!(
                                "{pos}: the flight ended during `{}`: {}",
                                skill.name, o.reason
                            )));
                        }
                        let v = if o.success() {
                            for out in outputs {
                                if let Some(val) = self.session.vars().get(&out_key(out)) {
                                    self.last_out.insert(
                                        (node.clone(), out.clone()),
                                        Val::from_text(&val.to_text()),
                                    );
                                }
                            }
                            match returns {
                                Some(p) => self
                                    .last_out
                                    .get(&(node.clone(), p.clone()))
                                    .cloned()
                                    .unwrap_or(Val::Bool(true)),
                                None => Val::Bool(true),
                            }
                        } else {
                            Val::Bool(false)
                        };
                        self.trace.push(format!("{shown} -> {}", v.show()));
                        Ok(v)
                    }
                    Err(ExecError::Invalid { diagnostics, .. }) => {
                        // A bad argument (out of range …): the skill fails.
                        let why = diagnostics
                            .iter()
                            .filter(|d| d.severity == srdrone_bt::validate::Severity::Error)
                            .map(|d| d.message.clone())
                            .collect::<Vec<_>>()
                            .join("; ");
                        self.trace
                            .push(format!("{shown} -> False (invalid: {why})"));
                        Ok(Val::Bool(false))
                    }
                    Err(e) => Err(Flow::Abort(format!("{pos}: `{}`: {e}", skill.name))),
                }
            }
        }
    }
}

fn port_text(
    skill: &Skill,
    a: &super::skills::SkillArg,
    v: &Val,
    pos: Pos,
) -> Result<String, Flow> {
    let bad = |what: &str| {
        Flow::Abort(format!(
            "{pos}: argument `{}` of `{}` must be {what}, got {}",
            a.port,
            skill.name,
            v.show()
        ))
    };
    let num = |x: f64| {
        let s = format!("{x:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    match a.type_name.as_str() {
        "Position3D" => match v {
            Val::Point(p) => Ok(format!("{};{};{}", num(p[0]), num(p[1]), num(p[2]))),
            Val::Str(s) if matches!(Val::from_text(s), Val::Point(_)) => Ok(s.clone()),
            _ => Err(bad(
                "a point x;y;z (a position output, or a string such as '1;0;1.2')",
            )),
        },
        "double" | "Distance" | "float" | "int" => match v {
            Val::Num(x) => Ok(num(*x)),
            Val::Str(s) if s.trim().parse::<f64>().is_ok() => Ok(s.trim().to_string()),
            _ => Err(bad("a number")),
        },
        "bool" => Ok(v.truthy().to_string()),
        _ => match v {
            Val::Str(s) => Ok(s.clone()),
            Val::Num(x) => Ok(num(*x)),
            Val::Bool(b) => Ok(b.to_string()),
            Val::Point(_) => Ok(v.show()),
            Val::None => Err(bad("a value")),
        },
    }
}

fn compare(op: BinOp, a: &Val, b: &Val) -> Result<bool, String> {
    let eq = match (a, b) {
        (Val::Num(x), Val::Num(y)) => (x - y).abs() < 1e-9,
        (Val::Str(x), Val::Str(y)) => x == y,
        (Val::Bool(x), Val::Bool(y)) => x == y,
        (Val::Point(x), Val::Point(y)) => x == y,
        (x, y) if x.falsy_eq() && y.falsy_eq() => true,
        _ => false,
    };
    Ok(match op {
        BinOp::Eq => eq,
        BinOp::Ne => !eq,
        _ => {
            let (Val::Num(x), Val::Num(y)) = (a, b) else {
                return Err(format!(
                    "`{}` compares numbers, got {} and {}",
                    op.as_str(),
                    a.show(),
                    b.show()
                ));
            };
            match op {
                BinOp::Lt => x < y,
                BinOp::Le => x <= y,
                BinOp::Gt => x > y,
                _ => x >= y,
            }
        }
    })
}
