//! Compiled scripts and their evaluation (spec §12.4–12.5).

use std::collections::HashMap;
use std::time::Duration;

use super::parser::{AssignOp, Ast, BinOp, CmpOp, Expr, ExprKind, UnaryOp};
use super::ScriptError;
use crate::blackboard::{BbError, Blackboards, Slot, Writer};
use crate::value::{format_double, Value};

/// What a compiled script needs at run time.
pub(crate) struct Env<'a> {
    pub bbs: &'a mut Blackboards,
    pub now: Duration,
    pub enums: &'a HashMap<String, i64>,
    pub lenient: bool,
    pub strict: bool,
}

#[derive(Debug, Clone)]
enum C {
    Const(Value),
    Var(Slot),
    Unary(UnaryOp, Box<C>),
    Binary(BinOp, Box<C>, Box<C>),
    Compare(Box<C>, Vec<(CmpOp, C)>),
    Ternary(Box<C>, Box<C>, Box<C>),
    Assign(AssignOp, Slot, Box<C>),
    BadAssign,
    /// `key op number` (arithmetic), evaluated without cloning the entry.
    ArithVarConst(BinOp, Slot, Value),
    /// `key cmp number`, evaluated without cloning the entry.
    CmpVarConst(CmpOp, Slot, Value),
}

/// A compiled script.
#[derive(Debug, Clone)]
pub(crate) struct Program {
    stmts: Vec<C>,
}

pub(crate) fn compile_ast(
    code: &str,
    ast: &Ast,
    strict: bool,
    bbs: &mut Blackboards,
    board: u32,
    enums: &HashMap<String, i64>,
) -> Result<Program, ScriptError> {
    fn go(
        code: &str,
        e: &Expr,
        strict: bool,
        bbs: &mut Blackboards,
        board: u32,
        enums: &HashMap<String, i64>,
    ) -> Result<C, ScriptError> {
        let mut sub = |x: &Expr| go(code, x, strict, bbs, board, enums).map(Box::new);
        Ok(match &e.kind {
            ExprKind::Int(i) => C::Const(Value::Int(*i)),
            ExprKind::Real(r) => C::Const(Value::Double(*r)),
            ExprKind::Str(s) => C::Const(Value::Str(s.clone())),
            ExprKind::Bool(b) => C::Const(Value::Double(if *b { 1.0 } else { 0.0 })),
            ExprKind::Ident(n) => match enums.get(n.as_str()) {
                Some(v) => C::Const(Value::Int(*v)),
                None => C::Var(bbs.resolve(board, n)),
            },
            ExprKind::Unary(op, a) => C::Unary(*op, sub(a)?),
            ExprKind::Binary(op, a, b) => {
                let a = sub(a)?;
                let b = sub(b)?;
                match (op, &*a, &*b) {
                    (
                        BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div,
                        C::Var(slot),
                        C::Const(k @ (Value::Int(_) | Value::Double(_))),
                    ) => C::ArithVarConst(*op, *slot, k.clone()),
                    _ => C::Binary(*op, a, b),
                }
            }
            ExprKind::Compare(a, rest) => {
                let a = sub(a)?;
                let mut r = Vec::with_capacity(rest.len());
                for (op, x) in rest {
                    r.push((*op, *sub(x)?));
                }
                match (&*a, &r[..]) {
                    (C::Var(slot), [(op, C::Const(k @ (Value::Int(_) | Value::Double(_))))]) => {
                        C::CmpVarConst(*op, *slot, k.clone())
                    }
                    _ => C::Compare(a, r),
                }
            }
            ExprKind::Ternary(a, b, c) => {
                let a = sub(a)?;
                let b = sub(b)?;
                let c = sub(c)?;
                C::Ternary(a, b, c)
            }
            ExprKind::Assign(op, target, value) => {
                let v = sub(value)?;
                match &target.kind {
                    ExprKind::Ident(n) => {
                        if strict && enums.contains_key(n.as_str()) {
                            return Err(ScriptError::at(
                                code,
                                target.offset,
                                format!("`{n}` is an enum name and cannot be assigned"),
                            ));
                        }
                        C::Assign(*op, bbs.resolve(board, n), v)
                    }
                    _ => {
                        drop(v);
                        C::BadAssign
                    }
                }
            }
        })
    }
    let mut stmts = Vec::with_capacity(ast.statements.len());
    for s in &ast.statements {
        stmts.push(go(code, s, strict, bbs, board, enums)?);
    }
    Ok(Program { stmts })
}

/// Truth value of a script result (pre/post conditions, ScriptCondition).
pub(crate) fn truthy(v: &Value) -> Result<bool, String> {
    match v {
        Value::Int(i) => Ok(*i != 0),
        Value::Double(d) => Ok(*d != 0.0),
        Value::Bool(b) => Ok(*b),
        Value::Str(s) => match s.as_str() {
            "true" | "TRUE" | "True" | "1" => Ok(true),
            "false" | "FALSE" | "False" | "0" => Ok(false),
            _ => Err(format!("the string '{s}' is not a boolean")),
        },
        Value::Custom(c) => Err(format!("a {} is not a boolean", c.type_name())),
    }
}

fn num(v: &Value) -> Option<f64> {
    v.as_f64()
}

fn op_name(op: BinOp) -> &'static str {
    match op {
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::Concat => "..",
        BinOp::BitAnd => "&",
        BinOp::BitOr => "|",
        BinOp::BitXor => "^",
        BinOp::And => "&&",
        BinOp::Or => "||",
    }
}

fn cmp_name(op: CmpOp) -> &'static str {
    match op {
        CmpOp::Eq => "==",
        CmpOp::Ne => "!=",
        CmpOp::Lt => "<",
        CmpOp::Gt => ">",
        CmpOp::Le => "<=",
        CmpOp::Ge => ">=",
    }
}

fn b2d(b: bool) -> Value {
    Value::Double(if b { 1.0 } else { 0.0 })
}

impl Program {
    /// Runs every statement for its effects (the `Script` node).
    pub(crate) fn exec(&self, env: &mut Env<'_>) -> Result<(), String> {
        for s in &self.stmts {
            match s {
                C::Assign(op, slot, value) => assign(*op, *slot, value, env)?,
                other => drop(other.eval(env)?),
            }
        }
        Ok(())
    }

    /// Runs every statement; the value of the last one.
    pub(crate) fn eval(&self, env: &mut Env<'_>) -> Result<Value, String> {
        if let [only] = &self.stmts[..] {
            return only.eval(env);
        }
        let mut last = Value::Double(0.0);
        for s in &self.stmts {
            last = s.eval(env)?;
        }
        Ok(last)
    }
}

#[inline]
fn read_var(env: &Env<'_>, slot: Slot) -> Result<Value, String> {
    let e = env.bbs.entry(slot);
    match (&e.value, e.exists) {
        (Some(v), true) => Ok(v.clone()),
        _ => Err(var_error(env, slot)),
    }
}

#[cold]
#[inline(never)]
fn var_error(env: &Env<'_>, slot: Slot) -> String {
    let e = env.bbs.entry(slot);
    if !e.exists {
        format!("variable not found: {}", e.key)
    } else {
        format!("the variable [{}] is not initialized", e.key)
    }
}

fn str_to_num(s: &str, enums: &HashMap<String, i64>) -> Option<f64> {
    match s {
        "true" => Some(1.0),
        "false" => Some(0.0),
        _ => enums
            .get(s)
            .map(|v| *v as f64)
            .or_else(|| s.trim().parse::<f64>().ok()),
    }
}

fn compare(op: CmpOp, a: &Value, b: &Value, enums: &HashMap<String, i64>) -> Result<bool, String> {
    use std::cmp::Ordering;
    let ord: Ordering;
    match (a, b) {
        (Value::Str(x), Value::Str(y)) => ord = x.cmp(y),
        (Value::Str(s), n) | (n, Value::Str(s)) if num(n).is_some() => {
            let sv = str_to_num(s, enums).ok_or_else(|| {
                format!(
                    "cannot compare the string '{s}' with a number ({})",
                    cmp_name(op)
                )
            })?;
            let nv = num(n).unwrap_or(0.0);
            let (x, y) = if matches!(a, Value::Str(_)) {
                (sv, nv)
            } else {
                (nv, sv)
            };
            return Ok(cmp_num(op, x, y));
        }
        _ => match (num(a), num(b)) {
            (Some(x), Some(y)) => return Ok(cmp_num(op, x, y)),
            _ => {
                if let (Value::Custom(x), Value::Custom(y)) = (a, b) {
                    if x.type_name() == y.type_name() && matches!(op, CmpOp::Eq | CmpOp::Ne) {
                        let eq = x.to_text() == y.to_text();
                        return Ok(if op == CmpOp::Eq { eq } else { !eq });
                    }
                }
                return Err(format!(
                    "can't mix different types in comparison: {} {} {}",
                    a.type_name(),
                    cmp_name(op),
                    b.type_name()
                ));
            }
        },
    }
    Ok(match op {
        CmpOp::Eq => ord == Ordering::Equal,
        CmpOp::Ne => ord != Ordering::Equal,
        CmpOp::Lt => ord == Ordering::Less,
        CmpOp::Gt => ord == Ordering::Greater,
        CmpOp::Le => ord != Ordering::Greater,
        CmpOp::Ge => ord != Ordering::Less,
    })
}

fn cmp_num(op: CmpOp, x: f64, y: f64) -> bool {
    let eps = f32::EPSILON as f64;
    match op {
        CmpOp::Eq => (x - y).abs() <= eps,
        CmpOp::Ne => (x - y).abs() > eps,
        CmpOp::Lt => x < y,
        CmpOp::Gt => x > y,
        CmpOp::Le => x <= y,
        CmpOp::Ge => x >= y,
    }
}

fn to_bool_operand(v: &Value, op: BinOp) -> Result<bool, String> {
    match v {
        Value::Str(_) | Value::Custom(_) => Err(format!(
            "operation not permitted: operator [{}] on a {}",
            op_name(op),
            v.type_name()
        )),
        other => Ok(num(other).unwrap_or(0.0) != 0.0),
    }
}

fn int_operand(v: &Value) -> Option<i64> {
    match v {
        Value::Int(i) => Some(*i),
        Value::Bool(b) => Some(*b as i64),
        _ => None,
    }
}

fn arith(op: BinOp, a: &Value, b: &Value) -> Result<Value, String> {
    match op {
        BinOp::Concat => Ok(Value::Str(format!("{}{}", text_of(a), text_of(b)))),
        BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div => {
            if let (Some(x), Some(y)) = (num(a), num(b)) {
                return Ok(Value::Double(match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    BinOp::Mul => x * y,
                    _ => x / y,
                }));
            }
            if let (BinOp::Add, Value::Str(x), Value::Str(y)) = (op, a, b) {
                return Ok(Value::Str(format!("{x}{y}")));
            }
            Err(format!(
                "operation not permitted: {} {} {}",
                a.type_name(),
                op_name(op),
                b.type_name()
            ))
        }
        BinOp::BitAnd | BinOp::BitOr | BinOp::BitXor => match (int_operand(a), int_operand(b)) {
            (Some(x), Some(y)) => Ok(Value::Double(match op {
                BinOp::BitAnd => x & y,
                BinOp::BitOr => x | y,
                _ => x ^ y,
            } as f64)),
            _ => Err(
                "binary operators are not allowed if one of the operands is not an integer"
                    .to_string(),
            ),
        },
        BinOp::And | BinOp::Or => unreachable_logic(),
    }
}

#[cold]
fn unreachable_logic() -> Result<Value, String> {
    Err("internal: logical operator evaluated as arithmetic".to_string())
}

fn text_of(v: &Value) -> String {
    match v {
        Value::Double(d) => format_double(*d),
        other => other.to_text(),
    }
}

impl C {
    #[inline]
    fn eval(&self, env: &mut Env<'_>) -> Result<Value, String> {
        match self {
            C::Const(v) => Ok(v.clone()),
            C::Var(slot) => read_var(env, *slot),
            C::Unary(op, a) => {
                let v = a.eval(env)?;
                eval_unary(*op, v)
            }
            C::Binary(op @ (BinOp::And | BinOp::Or), a, b) => eval_logic(*op, a, b, env),
            C::Binary(op, a, b) => {
                let av = a.eval(env)?;
                let bv = b.eval(env)?;
                match (op, &av, &bv) {
                    (BinOp::Add, Value::Double(x), Value::Double(y)) => Ok(Value::Double(x + y)),
                    (BinOp::Add, Value::Int(x), Value::Int(y)) => {
                        Ok(Value::Double(*x as f64 + *y as f64))
                    }
                    (BinOp::Add, Value::Double(x), Value::Int(y))
                    | (BinOp::Add, Value::Int(y), Value::Double(x)) => {
                        Ok(Value::Double(x + *y as f64))
                    }
                    _ => arith(*op, &av, &bv),
                }
            }
            C::Compare(first, rest) => eval_compare(first, rest, env),
            C::Ternary(c, a, b) => {
                let cv = c.eval(env)?;
                let t = match &cv {
                    Value::Str(s) => !s.is_empty(),
                    other => num(other).map(|x| x != 0.0).unwrap_or(true),
                };
                if t {
                    a.eval(env)
                } else {
                    b.eval(env)
                }
            }
            C::BadAssign => Err(bad_assign()),
            C::Assign(op, slot, value) => eval_assign(*op, *slot, value, env),
            C::ArithVarConst(op, slot, k) => {
                let e = env.bbs.entry(*slot);
                if let (true, Some(x), Some(y)) =
                    (e.exists, e.value.as_ref().and_then(num_fast), num_fast(k))
                {
                    return Ok(Value::Double(match op {
                        BinOp::Add => x + y,
                        BinOp::Sub => x - y,
                        BinOp::Mul => x * y,
                        _ => x / y,
                    }));
                }
                let v = read_var(env, *slot)?;
                arith(*op, &v, k)
            }
            C::CmpVarConst(op, slot, k) => {
                let e = env.bbs.entry(*slot);
                if let (true, Some(x), Some(y)) =
                    (e.exists, e.value.as_ref().and_then(num_fast), num_fast(k))
                {
                    return Ok(b2d(cmp_num(*op, x, y)));
                }
                let v = read_var(env, *slot)?;
                Ok(b2d(compare(*op, &v, k, env.enums)?))
            }
        }
    }
}

#[cold]
fn bad_assign() -> String {
    "assignment left operand not a blackboard entry".to_string()
}

#[inline(never)]
fn eval_unary(op: UnaryOp, v: Value) -> Result<Value, String> {
    let Some(x) = num(&v) else {
        return Err(format!("invalid unary operator for a {}", v.type_name()));
    };
    Ok(match op {
        UnaryOp::Neg => Value::Double(-x),
        UnaryOp::Not => b2d(x == 0.0),
        UnaryOp::Complement => {
            if !(i64::MIN as f64..=i64::MAX as f64).contains(&x) {
                return Err("number out of range for bitwise complement".to_string());
            }
            Value::Double(!(x as i64) as f64)
        }
    })
}

#[inline(never)]
fn eval_logic(op: BinOp, a: &C, b: &C, env: &mut Env<'_>) -> Result<Value, String> {
    let av = to_bool_operand(&a.eval(env)?, op)?;
    if env.strict {
        // short-circuit (strict fix of quirk Q16)
        if (op == BinOp::And && !av) || (op == BinOp::Or && av) {
            return Ok(b2d(av));
        }
        let bv = to_bool_operand(&b.eval(env)?, op)?;
        return Ok(b2d(bv));
    }
    let bv = to_bool_operand(&b.eval(env)?, op)?;
    Ok(b2d(if op == BinOp::And { av && bv } else { av || bv }))
}

#[inline(never)]
fn eval_compare(first: &C, rest: &[(CmpOp, C)], env: &mut Env<'_>) -> Result<Value, String> {
    let mut lhs = first.eval(env)?;
    for (op, e) in rest {
        let rhs = e.eval(env)?;
        let ok = match (num_fast(&lhs), num_fast(&rhs)) {
            (Some(x), Some(y)) => cmp_num(*op, x, y),
            _ => compare(*op, &lhs, &rhs, env.enums)?,
        };
        if !ok {
            return Ok(b2d(false));
        }
        lhs = rhs;
    }
    Ok(b2d(true))
}

#[inline]
fn num_fast(v: &Value) -> Option<f64> {
    match v {
        Value::Int(i) => Some(*i as f64),
        Value::Double(d) => Some(*d),
        _ => None,
    }
}

#[cold]
fn entry_key(env: &Env<'_>, slot: Slot) -> String {
    env.bbs.entry(slot).key.to_string()
}

#[inline(never)]
fn eval_assign(op: AssignOp, slot: Slot, value: &C, env: &mut Env<'_>) -> Result<Value, String> {
    assign(op, slot, value, env)?;
    Ok(env
        .bbs
        .entry(slot)
        .value
        .clone()
        .unwrap_or(Value::Double(0.0)))
}

/// An assignment without producing its value.
#[inline(never)]
fn assign(op: AssignOp, slot: Slot, value: &C, env: &mut Env<'_>) -> Result<(), String> {
    match op {
        AssignOp::Define => {
            env.bbs.entries[slot as usize].exists = true;
        }
        AssignOp::Set => {
            if !env.bbs.entry(slot).exists {
                return Err(format!(
                    "the blackboard entry [{}] does not exist; use [:=] instead of [=] to create it",
                    entry_key(env, slot)
                ));
            }
        }
        _ => {
            let e = env.bbs.entry(slot);
            if !e.exists || e.value.is_none() {
                return Err(format!(
                    "the left operand of the compound assignment, [{}], is not initialized",
                    entry_key(env, slot)
                ));
            }
        }
    }
    let rhs = value.eval(env)?;
    let newv = match op {
        AssignOp::Define | AssignOp::Set => rhs,
        _ => {
            let cur = env
                .bbs
                .entry(slot)
                .value
                .clone()
                .unwrap_or(Value::Double(0.0));
            compound(op, &cur, &rhs, &entry_key(env, slot))?
        }
    };
    let (now, lenient) = (env.now, env.lenient);
    if let Err(e) = env.bbs.write(slot, newv, Writer::Untyped, lenient, now) {
        let key = entry_key(env, slot);
        return Err(match e {
            BbError::Convert(r) => format!("cannot assign to [{key}]: {r}"),
            BbError::TypeLocked { entry, value } => {
                format!("cannot assign a {value} to [{key}] of type {entry}")
            }
            BbError::NotFound | BbError::Empty => format!("cannot assign to [{key}]"),
        });
    }
    Ok(())
}

fn compound(op: AssignOp, cur: &Value, rhs: &Value, key: &str) -> Result<Value, String> {
    if let Value::Str(s) = cur {
        if op == AssignOp::Add {
            return Ok(Value::Str(format!("{s}{}", text_of(rhs))));
        }
        return Err(format!(
            "operator not permitted on the string entry [{key}]"
        ));
    }
    let (Some(x), Some(y)) = (num(cur), num(rhs)) else {
        return Err(format!(
            "compound assignment on [{key}] needs numbers ({} and {})",
            cur.type_name(),
            rhs.type_name()
        ));
    };
    Ok(Value::Double(match op {
        AssignOp::Add => x + y,
        AssignOp::Sub => x - y,
        AssignOp::Mul => x * y,
        _ => x / y,
    }))
}
