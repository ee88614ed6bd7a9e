//! Tokenizer of the scripting language (spec §12.1).

use super::ScriptError;

/// A token kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Tok {
    /// Integer literal (decimal or hex).
    Int(i64),
    /// Real literal.
    Real(f64),
    /// Single-quoted string.
    Str(String),
    /// `true` / `false`.
    Bool(bool),
    /// Identifier (may start with `@`).
    Ident(String),
    /// Operator or punctuation, e.g. `:=`, `(`, `;`.
    Op(&'static str),
}

/// A token with its byte offset in the script.
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    /// Kind and payload.
    pub tok: Tok,
    /// Byte offset of the token's first character.
    pub offset: usize,
}

const OPS: [&str; 31] = [
    ":=", "+=", "-=", "*=", "/=", "==", "!=", "<=", ">=", "&&", "||", "..", "=", "?", ":", "<",
    ">", "|", "^", "&", "+", "-", "*", "/", "!", "~", "(", ")", ";", "", "",
];

fn is_ident_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_' || c == b'@'
}

fn is_ident_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// Splits `code` into tokens.
pub fn tokenize(code: &str) -> Result<Vec<Token>, ScriptError> {
    let b = code.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i];
        if matches!(c, b' ' | b'\t' | b'\n' | b'\r') {
            i += 1;
            continue;
        }
        let start = i;
        if c == b'\'' {
            let Some(end) = code[i + 1..].find('\'') else {
                return Err(ScriptError::at(code, start, "unterminated string literal"));
            };
            out.push(Token {
                tok: Tok::Str(code[i + 1..i + 1 + end].to_string()),
                offset: start,
            });
            i += end + 2;
            continue;
        }
        if c.is_ascii_digit() {
            let (tok, len) = lex_number(code, i)?;
            out.push(Token { tok, offset: start });
            i += len;
            continue;
        }
        if is_ident_start(c) {
            i += 1;
            while i < b.len() && is_ident_char(b[i]) {
                i += 1;
            }
            let word = &code[start..i];
            if word == "@" {
                return Err(ScriptError::at(
                    code,
                    start,
                    "`@` must be followed by a key name",
                ));
            }
            let tok = match word {
                "true" => Tok::Bool(true),
                "false" => Tok::Bool(false),
                _ => Tok::Ident(word.to_string()),
            };
            out.push(Token { tok, offset: start });
            continue;
        }
        let mut matched = None;
        for op in OPS.iter().filter(|o| !o.is_empty()) {
            if code[i..].starts_with(op) {
                matched = Some(*op);
                break;
            }
        }
        match matched {
            Some(op) => {
                out.push(Token {
                    tok: Tok::Op(op),
                    offset: start,
                });
                i += op.len();
            }
            None => {
                let ch = code[i..].chars().next().unwrap_or('?');
                let hint = if ch == '"' {
                    " (strings use single quotes)"
                } else if ch == '.' {
                    " (a real needs digits before the dot, e.g. 0.5)"
                } else {
                    ""
                };
                return Err(ScriptError::at(
                    code,
                    start,
                    format!("unexpected character `{ch}`{hint}"),
                ));
            }
        }
    }
    Ok(out)
}

fn lex_number(code: &str, start: usize) -> Result<(Tok, usize), ScriptError> {
    let b = code.as_bytes();
    let mut i = start;
    // hex
    if b[i] == b'0' && i + 1 < b.len() && (b[i + 1] == b'x' || b[i + 1] == b'X') {
        i += 2;
        let ds = i;
        while i < b.len() && b[i].is_ascii_hexdigit() {
            i += 1;
        }
        if i == ds {
            return Err(ScriptError::at(
                code,
                start,
                "hex literal needs digits after 0x",
            ));
        }
        if i < b.len() && (is_ident_char(b[i]) || b[i] == b'.') && !code[i..].starts_with("..") {
            return Err(ScriptError::at(code, start, "invalid hex literal"));
        }
        let v = i64::from_str_radix(&code[ds..i], 16)
            .map_err(|_| ScriptError::at(code, start, "hex literal out of range"))?;
        return Ok((Tok::Int(v), i - start));
    }
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut real = false;
    if i < b.len() && b[i] == b'.' && !code[i..].starts_with("..") {
        if i + 1 < b.len() && b[i + 1].is_ascii_digit() {
            real = true;
            i += 1;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
        } else {
            return Err(ScriptError::at(
                code,
                start,
                "invalid number: a `.` must be followed by digits",
            ));
        }
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            real = true;
            i = j;
        } else {
            return Err(ScriptError::at(code, start, "invalid number: bad exponent"));
        }
    }
    if i < b.len() && (is_ident_char(b[i]) || b[i] == b'@') {
        return Err(ScriptError::at(
            code,
            start,
            format!("invalid number `{}`", &code[start..=i]),
        ));
    }
    if i < b.len() && b[i] == b'.' && !code[i..].starts_with("..") {
        return Err(ScriptError::at(code, start, "invalid number"));
    }
    let text = &code[start..i];
    let tok = if real {
        Tok::Real(
            text.parse()
                .map_err(|_| ScriptError::at(code, start, "invalid real literal"))?,
        )
    } else {
        Tok::Int(
            text.parse()
                .map_err(|_| ScriptError::at(code, start, "integer literal out of range"))?,
        )
    };
    Ok((tok, i - start))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(s: &str) -> Vec<Tok> {
        tokenize(s).unwrap().into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn numbers() {
        assert_eq!(toks("65"), vec![Tok::Int(65)]);
        assert_eq!(toks("0x1F"), vec![Tok::Int(31)]);
        assert_eq!(toks("1.5e3"), vec![Tok::Real(1500.0)]);
        assert_eq!(toks("1e3"), vec![Tok::Real(1000.0)]);
        assert_eq!(
            toks("65..'a'"),
            vec![Tok::Int(65), Tok::Op(".."), Tok::Str("a".into())]
        );
        for bad in [
            "65.", "65.x", ".5", "3foo", "65.43foo", "0x", "0x1.5", "'abc", "\"a\"",
        ] {
            assert!(tokenize(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn operators_and_idents() {
        assert_eq!(
            toks("@x:=a_1>=2"),
            vec![
                Tok::Ident("@x".into()),
                Tok::Op(":="),
                Tok::Ident("a_1".into()),
                Tok::Op(">="),
                Tok::Int(2)
            ]
        );
        assert_eq!(toks("true false"), vec![Tok::Bool(true), Tok::Bool(false)]);
    }
}
