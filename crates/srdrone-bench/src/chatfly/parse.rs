//! A strict MiniSpec parser: tokens with positions, recursive descent over
//! the grammar in [`super::grammar`], errors that say where (line, column)
//! and what was expected.

use super::grammar::{BinOp, Expr, Pos, Program, Stmt};

/// A syntax error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("MiniSpec syntax error at {pos}: expected {expected}, found {found}")]
pub struct ParseError {
    /// Where.
    pub pos: Pos,
    /// What the parser expected.
    pub expected: String,
    /// What it found.
    pub found: String,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Name(String),
    Var(u32),
    Param(u32),
    Num(f64),
    Str(String),
    Punct(&'static str),
    End,
}

impl Tok {
    fn describe(&self) -> String {
        match self {
            Tok::Name(n) => format!("name `{n}`"),
            Tok::Var(k) => format!("variable `_{k}`"),
            Tok::Param(k) => format!("parameter `${k}`"),
            Tok::Num(x) => format!("number `{x}`"),
            Tok::Str(s) => format!("string '{s}'"),
            Tok::Punct(p) => format!("`{p}`"),
            Tok::End => "the end of the program".into(),
        }
    }
}

const PUNCT: [&str; 19] = [
    "->", "==", "!=", "<=", ">=", ";", ",", "(", ")", "{", "}", "?", "=", "<", ">", "&", "|", "!",
    ":",
];

fn lex(src: &str) -> Result<Vec<(Tok, Pos)>, ParseError> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line, mut col) = (0usize, 1u32, 1u32);
    let err = |pos: Pos, expected: &str, found: String| ParseError {
        pos,
        expected: expected.into(),
        found,
    };
    while i < chars.len() {
        let c = chars[i];
        let pos = Pos { line, col };
        let adv = |n: usize, i: &mut usize, col: &mut u32| {
            *i += n;
            *col += n as u32;
        };
        if c == '\n' {
            i += 1;
            line += 1;
            col = 1;
            continue;
        }
        if c.is_whitespace() {
            adv(1, &mut i, &mut col);
            continue;
        }
        if c.is_ascii_alphabetic() {
            let s = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            col += (i - s) as u32;
            out.push((Tok::Name(chars[s..i].iter().collect()), pos));
            continue;
        }
        if c == '_' || c == '$' {
            let s = i + 1;
            let mut j = s;
            while j < chars.len() && chars[j].is_ascii_digit() {
                j += 1;
            }
            if j == s {
                return Err(err(
                    pos,
                    if c == '_' {
                        "a variable such as `_1`"
                    } else {
                        "a parameter such as `$1`"
                    },
                    format!("`{c}` without a number"),
                ));
            }
            let n: String = chars[s..j].iter().collect();
            let k: u32 = n
                .parse()
                .map_err(|_| err(pos, "a small variable number", format!("`{c}{n}`")))?;
            out.push((if c == '_' { Tok::Var(k) } else { Tok::Param(k) }, pos));
            col += (j - i) as u32;
            i = j;
            continue;
        }
        let neg_num = c == '-'
            && chars
                .get(i + 1)
                .is_some_and(|d| d.is_ascii_digit() || *d == '.')
            && !matches!(
                out.last(),
                Some((
                    Tok::Num(_) | Tok::Var(_) | Tok::Name(_) | Tok::Punct(")"),
                    _
                ))
            );
        if c.is_ascii_digit()
            || neg_num
            || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let s = i;
            if chars[i] == '-' {
                i += 1;
            }
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            let text: String = chars[s..i].iter().collect();
            col += (i - s) as u32;
            let x: f64 = text
                .parse()
                .map_err(|_| err(pos, "a number", format!("`{text}`")))?;
            out.push((Tok::Num(x), pos));
            continue;
        }
        if c == '\'' || c == '"' {
            let s = i + 1;
            let mut j = s;
            while j < chars.len() && chars[j] != c && chars[j] != '\n' {
                j += 1;
            }
            if j >= chars.len() || chars[j] != c {
                return Err(err(
                    pos,
                    &format!("a closing {c}"),
                    "the end of the line".into(),
                ));
            }
            out.push((Tok::Str(chars[s..j].iter().collect()), pos));
            col += (j + 1 - i) as u32;
            i = j + 1;
            continue;
        }
        let rest: String = chars[i..chars.len().min(i + 2)].iter().collect();
        match PUNCT.iter().find(|p| rest.starts_with(**p)) {
            Some(p) => {
                out.push((Tok::Punct(p), pos));
                adv(p.len(), &mut i, &mut col);
            }
            None => {
                return Err(err(
                    pos,
                    "a statement, expression or separator",
                    format!("character `{c}`"),
                ))
            }
        }
    }
    out.push((Tok::End, Pos { line, col }));
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, Pos)>,
    i: usize,
}

/// Loop counts above this are syntax errors (a plan, not a busy loop).
pub const MAX_LOOP: u32 = 100;

impl Parser {
    fn peek(&self) -> &Tok {
        &self.toks[self.i].0
    }
    fn pos(&self) -> Pos {
        self.toks[self.i].1
    }
    fn bump(&mut self) -> (Tok, Pos) {
        let t = self.toks[self.i].clone();
        if self.i + 1 < self.toks.len() {
            self.i += 1;
        }
        t
    }
    fn is(&self, p: &str) -> bool {
        matches!(self.peek(), Tok::Punct(q) if *q == p)
    }
    fn fail<T>(&self, expected: &str) -> Result<T, ParseError> {
        Err(ParseError {
            pos: self.pos(),
            expected: expected.into(),
            found: self.peek().describe(),
        })
    }
    fn expect(&mut self, p: &str, expected: &str) -> Result<(), ParseError> {
        if self.is(p) {
            self.bump();
            Ok(())
        } else {
            self.fail(expected)
        }
    }

    /// block ::= [statement (';' statement)* [';']], up to `end`.
    fn block(&mut self, in_braces: bool) -> Result<Vec<Stmt>, ParseError> {
        let mut out = Vec::new();
        loop {
            if matches!(self.peek(), Tok::End) || (in_braces && self.is("}")) {
                return Ok(out);
            }
            if self.is(";") {
                // Empty statement: tolerate `;;` and a leading `;`.
                self.bump();
                continue;
            }
            let st = self.statement()?;
            let braced = matches!(st, Stmt::If(..) | Stmt::Loop(..));
            out.push(st);
            if self.is(";") {
                self.bump();
                continue;
            }
            if matches!(self.peek(), Tok::End) || (in_braces && self.is("}")) {
                return Ok(out);
            }
            if !braced {
                return self.fail(if in_braces {
                    "`;` between statements or `}` to close the block"
                } else {
                    "`;` between statements or the end of the program"
                });
            }
        }
    }

    fn statement(&mut self) -> Result<Stmt, ParseError> {
        let pos = self.pos();
        match self.peek().clone() {
            Tok::Punct("?") => {
                self.bump();
                let c = self.expr()?;
                self.expect("{", "`{` to open the conditional's block")?;
                let b = self.block(true)?;
                self.expect("}", "`}` to close the conditional's block")?;
                Ok(Stmt::If(c, b, pos))
            }
            Tok::Punct("->") => {
                self.bump();
                Ok(Stmt::Return(self.expr()?, pos))
            }
            Tok::Num(n) if matches!(self.toks.get(self.i + 1), Some((Tok::Punct("{"), _))) => {
                if n.fract() != 0.0 || n < 0.0 {
                    return self.fail("a whole, non-negative loop count before `{`");
                }
                if n > MAX_LOOP as f64 {
                    return Err(ParseError {
                        pos,
                        expected: format!("a loop count of at most {MAX_LOOP}"),
                        found: format!("{n}"),
                    });
                }
                self.bump();
                self.bump();
                let b = self.block(true)?;
                self.expect("}", "`}` to close the loop's block")?;
                Ok(Stmt::Loop(n as u32, b, pos))
            }
            Tok::Var(k) if matches!(self.toks.get(self.i + 1), Some((Tok::Punct("="), _))) => {
                self.bump();
                self.bump();
                Ok(Stmt::Assign(k, self.expr()?, pos))
            }
            Tok::Punct(p) if p == "}" || p == ")" || p == "," => {
                self.fail("a statement (skill call, `_k=…`, `?cond{…}`, `n{…}` or `->value`)")
            }
            Tok::End => self.fail("a statement"),
            _ => {
                let e = self.expr()?;
                Ok(Stmt::Expr(e, pos))
            }
        }
    }

    fn expr(&mut self) -> Result<Expr, ParseError> {
        let mut a = self.and()?;
        while self.is("|") {
            self.bump();
            let b = self.and()?;
            a = Expr::Bin(BinOp::Or, Box::new(a), Box::new(b));
        }
        Ok(a)
    }

    fn and(&mut self) -> Result<Expr, ParseError> {
        let mut a = self.unary()?;
        while self.is("&") {
            self.bump();
            let b = self.unary()?;
            a = Expr::Bin(BinOp::And, Box::new(a), Box::new(b));
        }
        Ok(a)
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        if self.is("!") {
            self.bump();
            return Ok(Expr::Not(Box::new(self.unary()?)));
        }
        let a = self.value(false)?;
        let op = match self.peek() {
            Tok::Punct("==") => BinOp::Eq,
            Tok::Punct("!=") => BinOp::Ne,
            Tok::Punct("<") => BinOp::Lt,
            Tok::Punct("<=") => BinOp::Le,
            Tok::Punct(">") => BinOp::Gt,
            Tok::Punct(">=") => BinOp::Ge,
            _ => return Ok(a),
        };
        self.bump();
        let b = self.value(false)?;
        Ok(Expr::Bin(op, Box::new(a), Box::new(b)))
    }

    /// A value; `arg` when it is a call's argument (a bare name is then a
    /// string).
    fn value(&mut self, arg: bool) -> Result<Expr, ParseError> {
        let (t, pos) = self.bump();
        match t {
            Tok::Num(x) => Ok(Expr::Num(x)),
            Tok::Str(s) => Ok(Expr::Str(s)),
            Tok::Var(k) => Ok(Expr::Var(k, pos)),
            Tok::Param(k) => Ok(Expr::Param(k, pos)),
            Tok::Name(n) if n == "True" || n == "true" => Ok(Expr::Bool(true)),
            Tok::Name(n) if n == "False" || n == "false" => Ok(Expr::Bool(false)),
            Tok::Name(n) => {
                if self.is("(") {
                    self.bump();
                    let mut args = Vec::new();
                    if !self.is(")") {
                        loop {
                            args.push(self.arg()?);
                            if self.is(",") {
                                self.bump();
                                continue;
                            }
                            break;
                        }
                    }
                    self.expect(")", "`,` or `)` in the argument list")?;
                    Ok(Expr::Call { name: n, args, pos })
                } else if arg {
                    Ok(Expr::Str(n))
                } else {
                    // TypeFly `main` form: `name,arg,arg`.
                    let mut args = Vec::new();
                    while self.is(",") {
                        self.bump();
                        args.push(self.value(true)?);
                    }
                    Ok(Expr::Call { name: n, args, pos })
                }
            }
            Tok::Punct("(") => {
                let e = self.expr()?;
                self.expect(")", "`)` to close the parenthesis")?;
                Ok(e)
            }
            other => {
                self.i -= usize::from(!matches!(other, Tok::End));
                self.fail("a value (number, string, True/False, `_k`, or a skill call)")
            }
        }
    }

    fn arg(&mut self) -> Result<Expr, ParseError> {
        // An argument may be a comparison or logic expression, but a bare
        // name in it is a string.
        let save = self.i;
        let a = self.value(true)?;
        if matches!(
            self.peek(),
            Tok::Punct("==" | "!=" | "<" | "<=" | ">" | ">=" | "&" | "|")
        ) {
            self.i = save;
            return self.expr();
        }
        Ok(a)
    }
}

/// Parses a MiniSpec program.
pub fn parse(src: &str) -> Result<Program, ParseError> {
    let toks = lex(src)?;
    let mut p = Parser { toks, i: 0 };
    let body = p.block(false)?;
    if !matches!(p.peek(), Tok::End) {
        return p.fail("the end of the program");
    }
    if body.is_empty() {
        return Err(ParseError {
            pos: Pos { line: 1, col: 1 },
            expected: "at least one statement".into(),
            found: "an empty program".into(),
        });
    }
    Ok(Program { body })
}

/// The program text in an LLM reply: the contents of the first fenced code
/// block if there is one, else the reply; a leading `response:` header
/// (TypeFly's prompt ends with `'response':`) and surrounding quotes are
/// removed.
pub fn extract_program(reply: &str) -> String {
    let mut t = reply.trim();
    if let Some(start) = t.find("```") {
        let after = &t[start + 3..];
        let after = after
            .find('\n')
            .filter(|&nl| !after[..nl].contains(';'))
            .map(|nl| &after[nl + 1..])
            .unwrap_or(after);
        t = match after.find("```") {
            Some(end) => &after[..end],
            None => after,
        };
    }
    let mut t = t.trim();
    for h in ["'response':", "\"response\":", "response:", "Response:"] {
        if let Some(r) = t.strip_prefix(h) {
            t = r.trim();
        }
    }
    let t = t.trim_matches('`').trim();
    let t = if t.len() >= 2
        && ((t.starts_with('"') && t.ends_with('"')) || (t.starts_with('\'') && t.ends_with('\'')))
    {
        &t[1..t.len() - 1]
    } else {
        t
    };
    t.trim().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chatfly::grammar::write_program;

    #[test]
    fn parses_typefly_forms_and_round_trips() {
        let p = parse("to(1.0);_1=fd(frame);?_1!=False{fc(_1)};3{tl(90);mf,1.5};la").unwrap();
        assert_eq!(p.body.len(), 5);
        assert!(matches!(p.body[1], Stmt::Assign(1, Expr::Call { .. }, _)));
        match &p.body[2] {
            Stmt::If(Expr::Bin(BinOp::Ne, a, b), body, _) => {
                assert_eq!(**a, Expr::Var(1, Pos { line: 1, col: 23 }));
                assert_eq!(**b, Expr::Bool(false));
                assert_eq!(body.len(), 1);
            }
            other => panic!("{other:?}"),
        }
        match &p.body[3] {
            Stmt::Loop(3, body, _) => match &body[1] {
                Stmt::Expr(Expr::Call { name, args, .. }, _) => {
                    assert_eq!(name, "mf");
                    assert_eq!(args, &vec![Expr::Num(1.5)]);
                }
                o => panic!("{o:?}"),
            },
            o => panic!("{o:?}"),
        }
        let text = write_program(&p);
        assert_eq!(
            text,
            "to(1);_1=fd('frame');?_1!=False{fc(_1)};3{tl(90);mf(1.5)};la"
        );
        let again = parse(&text).unwrap();
        assert_eq!(write_program(&again), text);
        // The main form's comma arguments, negative numbers, `->`.
        let p = parse("_2 = iv,balloon ; ?_2==True & 1<2 { fc(-1.5, 0, 1) } ; ->_2").unwrap();
        assert_eq!(p.body.len(), 3);
        assert!(matches!(p.body[2], Stmt::Return(Expr::Var(2, _), _)));
    }

    #[test]
    fn errors_say_where_and_what() {
        let e = parse("to(1);mf(1)\nla)").unwrap_err();
        assert_eq!(e.pos, Pos { line: 2, col: 1 });
        assert!(e.found.contains("`la`"), "{e}");
        let e = parse("to(1);la)").unwrap_err();
        assert_eq!(e.pos, Pos { line: 1, col: 9 });
        assert!(e.expected.contains("`;`"), "{e}");
        let e = parse("to(1);\n?_1==True{mf(1)").unwrap_err();
        assert_eq!(e.pos.line, 2);
        assert!(e.expected.contains("`}`"), "{e}");
        assert!(e.to_string().contains("line 2"), "{e}");
        let e = parse("mf(1,;la").unwrap_err();
        assert_eq!(e.pos, Pos { line: 1, col: 6 });
        assert!(e.found.contains("`;`"), "{e}");
        let e = parse("1000{tl(1)}").unwrap_err();
        assert!(e.expected.contains("at most 100"), "{e}");
        let e = parse("to(1);#").unwrap_err();
        assert!(e.found.contains('#'), "{e}");
        assert!(parse("   ").is_err());
        let e = parse("fd('frame)").unwrap_err();
        assert!(e.expected.contains("closing"), "{e}");
    }

    #[test]
    fn extracts_the_program_from_a_reply() {
        assert_eq!(
            extract_program("Here you go:\n```minispec\nto(1);la\n```\nbye"),
            "to(1);la"
        );
        assert_eq!(extract_program("'response': to(1);la"), "to(1);la");
        assert_eq!(extract_program("```to(1);la```"), "to(1);la");
    }
}
