//! Tolerant extraction of JSON and tree XML from model replies: code fences,
//! prose before and after, truncated replies. Never panics on any input.

use serde_json::Value;

use crate::error::ValidationIssue;

/// Extracts one JSON value (object or array) from a reply: the whole text,
/// else the first fenced block that parses, else the first balanced
/// `{…}`/`[…]` that parses. Errors say why (truncated, no JSON, syntax).
pub fn extract_json(text: &str) -> Result<Value, ValidationIssue> {
    let trimmed = text.trim().trim_start_matches('\u{feff}');
    if trimmed.is_empty() {
        return Err(ValidationIssue::new("empty_reply", "the reply is empty"));
    }
    if let Ok(v) = serde_json::from_str::<Value>(trimmed) {
        if v.is_object() || v.is_array() {
            return Ok(v);
        }
    }
    for block in fenced_blocks(trimmed) {
        if let Ok(v) = serde_json::from_str::<Value>(block.trim()) {
            if v.is_object() || v.is_array() {
                return Ok(v);
            }
        }
    }
    // Balanced scan from each opening brace (bounded number of starts).
    let bytes = trimmed.as_bytes();
    let mut first_error: Option<ValidationIssue> = None;
    let mut starts = 0;
    for (i, &b) in bytes.iter().enumerate() {
        if b != b'{' && b != b'[' {
            continue;
        }
        starts += 1;
        if starts > 64 {
            break;
        }
        match balanced_end(bytes, i) {
            Some(end) => {
                let candidate = &trimmed[i..=end];
                match serde_json::from_str::<Value>(candidate) {
                    Ok(v) => return Ok(v),
                    Err(e) => {
                        if first_error.is_none() {
                            first_error = Some(ValidationIssue::new(
                                "json_syntax",
                                format!("the JSON in the reply does not parse: {e}"),
                            ));
                        }
                    }
                }
            }
            None => {
                if first_error.is_none() {
                    first_error = Some(ValidationIssue::new(
                        "json_truncated",
                        format!(
                            "the JSON in the reply is truncated (it opens at character {} and never closes)",
                            trimmed[..i].chars().count() + 1
                        ),
                    ));
                }
            }
        }
    }
    Err(first_error.unwrap_or_else(|| {
        ValidationIssue::new(
            "no_json",
            "the reply contains no JSON object; answer with one JSON object only",
        )
    }))
}

/// Extracts a BehaviorTree.CPP XML document (`<root …>…</root>`) from text:
/// a fenced block or the span from the first `<root` to the last `</root>`.
pub fn extract_xml(text: &str) -> Option<String> {
    for block in fenced_blocks(text) {
        if let Some(x) = root_span(block) {
            return Some(x);
        }
    }
    root_span(text)
}

fn root_span(text: &str) -> Option<String> {
    let start = find_root_start(text)?;
    let rest = &text[start..];
    let end = rest.rfind("</root>")? + "</root>".len();
    // Keep an XML declaration right before <root> if present.
    let decl_start = text[..start].rfind("<?xml").filter(|&d| {
        text[d..start]
            .find("?>")
            .map(|q| text[d + q + 2..start].trim().is_empty())
            .unwrap_or(false)
    });
    let from = decl_start.unwrap_or(start);
    Some(text[from..start + end].trim().to_string())
}

fn find_root_start(text: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(off) = text[from..].find("<root") {
        let at = from + off;
        let next = text[at + 5..].chars().next();
        if matches!(next, Some(c) if c == '>' || c.is_whitespace()) {
            return Some(at);
        }
        from = at + 5;
    }
    None
}

/// Contents of ``` fenced blocks, in order (the info string is dropped).
fn fenced_blocks(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(open) = rest.find("```") {
        let after = &rest[open + 3..];
        let body_start = after.find('\n').map(|n| n + 1).unwrap_or(after.len());
        let body = &after[body_start..];
        match body.find("```") {
            Some(close) => {
                out.push(&body[..close]);
                rest = &body[close + 3..];
            }
            None => {
                out.push(body);
                break;
            }
        }
    }
    out
}

/// Index of the bracket closing the one at `start`, skipping strings.
fn balanced_end(bytes: &[u8], start: usize) -> Option<usize> {
    let mut depth = 0usize;
    let mut in_str = false;
    let mut escape = false;
    for (i, &b) in bytes.iter().enumerate().skip(start) {
        if in_str {
            if escape {
                escape = false;
            } else if b == b'\\' {
                escape = true;
            } else if b == b'"' {
                in_str = false;
            }
            continue;
        }
        match b {
            b'"' => in_str = true,
            b'{' | b'[' => depth += 1,
            b'}' | b']' => {
                depth = depth.checked_sub(1)?;
                if depth == 0 {
                    return Some(i);
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_fenced_and_prose() {
        assert_eq!(extract_json(r#"{"a":1}"#).unwrap()["a"], 1);
        let fenced = "Here you go:\n```json\n{\"a\": 2}\n```\nThanks";
        assert_eq!(extract_json(fenced).unwrap()["a"], 2);
        let prose = "Sure! The answer is {\"a\": {\"b\": \"}\"}} as requested.";
        assert_eq!(extract_json(prose).unwrap()["a"]["b"], "}");
    }

    #[test]
    fn truncated_and_missing() {
        let e = extract_json("{\"a\": [1, 2").unwrap_err();
        assert_eq!(e.code, "json_truncated");
        let e = extract_json("no json here").unwrap_err();
        assert_eq!(e.code, "no_json");
        assert_eq!(extract_json("   ").unwrap_err().code, "empty_reply");
        // Garbage never panics.
        for s in ["{", "}", "[}", "\"", "{\"a\":\"\\", "```", "```json\n{"] {
            let _ = extract_json(s);
        }
    }

    #[test]
    fn xml_from_prose_and_fence() {
        let t = "Plan:\n```xml\n<root BTCPP_format=\"4\"><BehaviorTree ID=\"M\"><Land/></BehaviorTree></root>\n```";
        assert!(extract_xml(t).unwrap().starts_with("<root BTCPP_format"));
        let t = "text <?xml version=\"1.0\"?>\n<root>\n<BehaviorTree/></root> trailing";
        let x = extract_xml(t).unwrap();
        assert!(x.starts_with("<?xml") && x.ends_with("</root>"));
        assert!(extract_xml("<rootless/>").is_none());
        assert!(extract_xml("<root>never closed").is_none());
    }
}
