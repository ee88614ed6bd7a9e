//! Literal port values that do not convert to the port's type (§10.4, with
//! the strict number parsing of quirk Q9), numeric ranges (each component
//! of `"x;y;z"`-format values), output ports bound to a literal (quirk Q12)
//! and malformed `{key}` references.

use super::{port_value, Code, Cx, Diagnostic, PortValue, Severity};
use crate::manifest::{PortDirection, PortModel};

/// Why a literal does not fit a port.
#[derive(Debug, Clone, PartialEq)]
pub enum ValueProblem {
    /// Does not convert to the type (message says how it should look).
    BadLiteral(String),
    /// A number (or component) outside the range.
    OutOfRange(String),
}

impl ValueProblem {
    /// The message.
    pub fn message(&self) -> &str {
        match self {
            ValueProblem::BadLiteral(m) | ValueProblem::OutOfRange(m) => m,
        }
    }
}

/// Integer types: (signed, bits).
fn int_type(t: &str) -> Option<(bool, u32)> {
    let t = t.trim().trim_start_matches("std::");
    Some(match t {
        "int" | "int32_t" | "i32" | "signed" | "signed int" => (true, 32),
        "unsigned" | "unsigned int" | "uint32_t" | "u32" => (false, 32),
        "short" | "int16_t" | "i16" => (true, 16),
        "unsigned short" | "uint16_t" | "u16" => (false, 16),
        "int8_t" | "i8" | "signed char" => (true, 8),
        "uint8_t" | "u8" | "unsigned char" => (false, 8),
        "long" | "long long" | "int64_t" | "i64" | "long int" => (true, 64),
        "unsigned long" | "unsigned long long" | "uint64_t" | "u64" | "size_t" => (false, 64),
        _ => return None,
    })
}

fn is_float_type(t: &str) -> bool {
    matches!(t.trim(), "double" | "float" | "f64" | "f32" | "long double")
}

fn is_bool_type(t: &str) -> bool {
    matches!(t.trim(), "bool" | "boolean")
}

fn is_status_type(t: &str) -> bool {
    matches!(t.trim(), "NodeStatus" | "BT::NodeStatus")
}

fn vector_elem(t: &str) -> Option<&str> {
    let t = t.trim();
    t.strip_prefix("std::vector<")
        .or_else(|| t.strip_prefix("vector<"))
        .and_then(|r| r.strip_suffix('>'))
        .map(str::trim)
}

/// Strict number parsing: the whole text (trimmed) must be a number.
pub fn parse_number(s: &str) -> Option<f64> {
    let s = s.trim();
    if s.is_empty() {
        return None;
    }
    if let Some(h) = s.strip_prefix("0x").or_else(|| s.strip_prefix("0X")) {
        return i64::from_str_radix(h, 16).ok().map(|v| v as f64);
    }
    let v: f64 = s.parse().ok()?;
    // Reject "inf"/"nan" spelled out; they are not BT.CPP numbers.
    v.is_finite().then_some(v)
}

fn check_int(s: &str, signed: bool, bits: u32) -> Result<f64, String> {
    let t = s.trim();
    let v: i128 = if let Some(h) = t.strip_prefix("0x").or_else(|| t.strip_prefix("0X")) {
        i128::from_str_radix(h, 16).map_err(|_| format!("`{s}` is not an integer"))?
    } else {
        t.parse::<i128>()
            .map_err(|_| format!("`{s}` is not an integer"))?
    };
    let (lo, hi): (i128, i128) = if signed {
        (-(1i128 << (bits - 1)), (1i128 << (bits - 1)) - 1)
    } else {
        (0, (1i128 << bits) - 1)
    };
    if v < lo || v > hi {
        return Err(format!(
            "`{s}` does not fit a {}{bits}-bit integer ({lo}..={hi})",
            if signed { "signed " } else { "unsigned " }
        ));
    }
    Ok(v as f64)
}

fn check_range(p: &PortModel, v: f64, what: &str) -> Result<(), ValueProblem> {
    if let Some((lo, hi)) = p.range {
        if v < lo || v > hi {
            let unit = p
                .unit
                .as_deref()
                .map(|u| format!(" {u}"))
                .unwrap_or_default();
            return Err(ValueProblem::OutOfRange(format!(
                "{what}{v} is outside the allowed range [{lo}, {hi}]{unit}"
            )));
        }
    }
    Ok(())
}

/// Checks a literal `value` against port `p`'s type, format and range.
/// Values of types the validator does not know (custom types without a
/// `format`) are accepted.
pub fn check_literal(p: &PortModel, value: &str) -> Result<(), ValueProblem> {
    let t = p.type_name.as_str();
    if let Some(json) = value.strip_prefix("json:") {
        return serde_json::from_str::<serde_json::Value>(json)
            .map(|_| ())
            .map_err(|e| ValueProblem::BadLiteral(format!("`{value}` is not valid JSON: {e}")));
    }
    if let Some(fmt) = p.format.as_deref().filter(|f| f.contains(';')) {
        let names: Vec<&str> = fmt.split(';').map(str::trim).collect();
        let parts: Vec<&str> = value.split(';').collect();
        if parts.len() != names.len() {
            return Err(ValueProblem::BadLiteral(format!(
                "`{value}` has {} component(s); format `{fmt}` needs {} numbers separated by `;`",
                parts.len(),
                names.len()
            )));
        }
        for (part, name) in parts.iter().zip(&names) {
            let v = parse_number(part).ok_or_else(|| {
                ValueProblem::BadLiteral(format!(
                    "component `{name}` of `{value}` is `{}`, not a number (format `{fmt}`)",
                    part.trim()
                ))
            })?;
            check_range(p, v, &format!("component `{name}` = "))?;
        }
        return Ok(());
    }
    if let Some((signed, bits)) = int_type(t) {
        let v = check_int(value, signed, bits).map_err(ValueProblem::BadLiteral)?;
        return check_range(p, v, "");
    }
    if is_float_type(t) {
        let v = parse_number(value)
            .ok_or_else(|| ValueProblem::BadLiteral(format!("`{value}` is not a number")))?;
        return check_range(p, v, "");
    }
    if is_bool_type(t) {
        return match value.trim() {
            "true" | "false" | "TRUE" | "FALSE" | "True" | "False" | "1" | "0" => Ok(()),
            _ => Err(ValueProblem::BadLiteral(format!(
                "`{value}` is not a bool (true, false, 1, 0)"
            ))),
        };
    }
    if is_status_type(t) {
        return match value.trim() {
            "IDLE" | "RUNNING" | "SUCCESS" | "FAILURE" | "SKIPPED" => Ok(()),
            _ => Err(ValueProblem::BadLiteral(format!(
                "`{value}` is not a NodeStatus (SUCCESS, FAILURE, RUNNING, SKIPPED, IDLE)"
            ))),
        };
    }
    if let Some(elem) = vector_elem(t) {
        let sub = PortModel {
            type_name: elem.to_string(),
            format: None,
            ..p.clone()
        };
        for part in value.split(';') {
            check_literal(&sub, part).map_err(|e| match e {
                ValueProblem::BadLiteral(m) => {
                    ValueProblem::BadLiteral(format!("{m} (in the `;`-separated list `{value}`)"))
                }
                other => other,
            })?;
        }
        return Ok(());
    }
    // Untyped/string/custom: a range still applies to a number.
    if p.range.is_some() {
        if let Some(v) = parse_number(value) {
            return check_range(p, v, "");
        }
    }
    Ok(())
}

pub(crate) fn check(cx: &Cx<'_>, out: &mut Vec<Diagnostic>) {
    for (v, model) in cx.modelled_nodes() {
        let n = v.node;
        for a in &n.attrs {
            let Some(p) = model.port(&a.name) else {
                continue;
            };
            match port_value(&a.name, &a.value) {
                PortValue::BadRef => {
                    let mut d = cx.diag(
                        v,
                        Code::BadPortReference,
                        Severity::Error,
                        Some(&a.name),
                        format!("`{}` is not a valid blackboard reference", a.value),
                    );
                    d.suggestion = Some("write `{key}` with a non-empty key".into());
                    out.push(d);
                }
                PortValue::Key(_) => {}
                PortValue::Literal(lit) => {
                    if p.direction == PortDirection::Output {
                        let mut d = cx.diag(
                            v,
                            Code::OutputLiteral,
                            Severity::Error,
                            Some(&a.name),
                            format!(
                                "output port `{}` is bound to the literal `{lit}`; outputs need a blackboard key",
                                a.name
                            ),
                        );
                        d.suggestion = Some(format!("write {}=\"{{{}}}\"", a.name, lit.trim()));
                        out.push(d);
                        continue;
                    }
                    if let Err(e) = check_literal(p, lit) {
                        let code = match e {
                            ValueProblem::BadLiteral(_) => Code::BadLiteral,
                            ValueProblem::OutOfRange(_) => Code::OutOfRange,
                        };
                        let ty = if p.type_name.is_empty() {
                            String::new()
                        } else {
                            format!(" ({})", p.type_name)
                        };
                        let mut d = cx.diag(
                            v,
                            code,
                            Severity::Error,
                            Some(&a.name),
                            format!("port `{}`{ty}: {}", a.name, e.message()),
                        );
                        if let Some(f) = &p.format {
                            d.suggestion = Some(format!("write it as `{f}`"));
                        } else if let Some((lo, hi)) = p.range {
                            d.suggestion = Some(format!("use a value in [{lo}, {hi}]"));
                        }
                        out.push(d);
                    }
                }
            }
        }
    }
}
