//! JSON schemas of the structured replies (one per role), a small validator
//! for the schema subset they use, and the conversion of replies into the
//! typed values.
//!
//! The schemas are written for OpenAI strict structured output: every
//! object lists all its properties in `required`, optional values are
//! nullable, `additionalProperties` is false. Edits use a flat wire form
//! (every field present, unused ones null; `ports` as a list of
//! `{name, value}`) that [`edit_from_json`] turns into an
//! [`EditOp`]; the native tagged form of [`EditOp`] is accepted too.

use std::collections::BTreeMap;

use serde_json::{json, Map, Value};
use srdrone_bt::edit::EditOp;

use crate::error::ValidationIssue;
use crate::types::{Experience, Flaw, Flaws, Layer, Modification, PlanReply, Role, Verdict};

fn nullable(ty: &str) -> Value {
    json!({ "type": [ty, "null"] })
}

fn layer_schema(nullable_layer: bool) -> Value {
    if nullable_layer {
        json!({ "type": ["string", "null"], "enum": ["action", "logic", "mission", null] })
    } else {
        json!({ "type": "string", "enum": ["action", "logic", "mission"] })
    }
}

fn object(props: Vec<(&str, Value)>) -> Value {
    let required: Vec<Value> = props.iter().map(|(k, _)| json!(k)).collect();
    let mut properties = Map::new();
    for (k, v) in props {
        properties.insert(k.to_string(), v);
    }
    json!({
        "type": "object",
        "properties": properties,
        "required": required,
        "additionalProperties": false
    })
}

/// Schema of the plan reply: `{rationale, xml}`.
pub fn plan_schema() -> Value {
    object(vec![
        ("rationale", json!({"type": "string"})),
        ("xml", json!({"type": "string"})),
    ])
}

/// Schema of a verdict.
pub fn verdict_schema() -> Value {
    object(vec![
        ("success", json!({"type": "boolean"})),
        ("explanation", json!({"type": "string"})),
        ("failing_node", nullable("string")),
        ("layer", layer_schema(true)),
        ("confidence", json!({"type": "number"})),
        ("evidence_line", nullable("integer")),
    ])
}

/// Schema of the analysis reply: `{items: [{layer, node_path, description}]}`.
pub fn flaws_schema() -> Value {
    object(vec![(
        "items",
        json!({
            "type": "array",
            "items": object(vec![
                ("layer", layer_schema(false)),
                ("node_path", nullable("string")),
                ("description", json!({"type": "string"})),
            ])
        }),
    )])
}

/// Schema of one edit in the flat wire form, with `op` limited to `ops`.
pub fn edit_schema(ops: &[String]) -> Value {
    object(vec![
        ("op", json!({"type": "string", "enum": ops})),
        ("path", nullable("string")),
        ("port", nullable("string")),
        ("value", nullable("string")),
        ("xml", nullable("string")),
        ("parent", nullable("string")),
        ("index", nullable("integer")),
        ("new_parent", nullable("string")),
        ("decorator", nullable("string")),
        (
            "ports",
            json!({
                "type": ["array", "null"],
                "items": object(vec![
                    ("name", json!({"type": "string"})),
                    ("value", json!({"type": "string"})),
                ])
            }),
        ),
        ("new_id", nullable("string")),
    ])
}

/// Schema of the modification reply, with edits limited to `ops`.
pub fn modification_schema(ops: &[String]) -> Value {
    object(vec![(
        "experiences",
        json!({
            "type": "array",
            "items": object(vec![
                ("layer", layer_schema(false)),
                ("operation", json!({"type": "string"})),
                ("rationale", json!({"type": "string"})),
                ("edits", json!({"type": "array", "items": edit_schema(ops)})),
            ])
        }),
    )])
}

/// The schema name sent in `response_format` for a role.
pub fn schema_name(role: Role) -> &'static str {
    match role {
        Role::Plan => "srdrone_plan",
        Role::Judge => "srdrone_verdict",
        Role::Analyze => "srdrone_flaws",
        Role::Modify => "srdrone_modification",
        Role::Complete => "srdrone_completion",
    }
}

/// Validates `value` against the schema subset used here (`type`,
/// `properties`, `required`, `items`, `enum`, `anyOf`, `minimum`,
/// `maximum`). Extra properties are tolerated (the typed conversion ignores
/// them). Returns every problem with a JSON pointer.
pub fn validate(schema: &Value, value: &Value) -> Vec<ValidationIssue> {
    let mut out = Vec::new();
    check(schema, value, "", &mut out, 0);
    out
}

fn type_matches(ty: &str, v: &Value) -> bool {
    match ty {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "number" => v.is_number(),
        "integer" => v.is_i64() || v.is_u64() || v.as_f64().is_some_and(|f| f.fract() == 0.0),
        _ => true,
    }
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "boolean",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}

fn check(schema: &Value, v: &Value, ptr: &str, out: &mut Vec<ValidationIssue>, depth: usize) {
    if depth > 64 || out.len() > 50 {
        return;
    }
    let Some(s) = schema.as_object() else { return };
    let at = if ptr.is_empty() { "/" } else { ptr };
    if let Some(ty) = s.get("type") {
        let types: Vec<&str> = match ty {
            Value::String(t) => vec![t.as_str()],
            Value::Array(ts) => ts.iter().filter_map(|t| t.as_str()).collect(),
            _ => vec![],
        };
        if !types.is_empty() && !types.iter().any(|t| type_matches(t, v)) {
            out.push(
                ValidationIssue::new(
                    "schema",
                    format!("expected {}, found {}", types.join(" or "), kind_of(v)),
                )
                .at(at),
            );
            return;
        }
    }
    if let Some(Value::Array(allowed)) = s.get("enum") {
        if !allowed.contains(v) {
            let list: Vec<String> = allowed.iter().map(|a| a.to_string()).collect();
            out.push(
                ValidationIssue::new("schema", format!("{v} is not one of [{}]", list.join(", ")))
                    .at(at),
            );
        }
    }
    if let Some(Value::Array(alts)) = s.get("anyOf") {
        if !alts.iter().any(|alt| validate(alt, v).is_empty()) {
            out.push(ValidationIssue::new("schema", "matches none of the allowed forms").at(at));
        }
    }
    if let Some(x) = v.as_f64() {
        if let Some(min) = s.get("minimum").and_then(Value::as_f64) {
            if x < min {
                out.push(ValidationIssue::new("schema", format!("{x} is below {min}")).at(at));
            }
        }
        if let Some(max) = s.get("maximum").and_then(Value::as_f64) {
            if x > max {
                out.push(ValidationIssue::new("schema", format!("{x} is above {max}")).at(at));
            }
        }
    }
    if let Value::Object(obj) = v {
        if let Some(Value::Array(req)) = s.get("required") {
            for r in req.iter().filter_map(Value::as_str) {
                // A missing nullable property is as good as null.
                let nullable = s
                    .get("properties")
                    .and_then(|p| p.get(r))
                    .map(type_matches_schema_null)
                    .unwrap_or(false);
                if !obj.contains_key(r) && !nullable {
                    out.push(
                        ValidationIssue::new("schema", format!("missing property `{r}`")).at(at),
                    );
                }
            }
        }
        if let Some(Value::Object(props)) = s.get("properties") {
            for (k, sub) in props {
                if let Some(child) = obj.get(k) {
                    check(sub, child, &format!("{ptr}/{k}"), out, depth + 1);
                }
            }
        }
    }
    if let (Value::Array(items), Some(item_schema)) = (v, s.get("items")) {
        for (i, item) in items.iter().enumerate() {
            check(item_schema, item, &format!("{ptr}/{i}"), out, depth + 1);
        }
    }
}

fn type_matches_schema_null(s: &Value) -> bool {
    match s.get("type") {
        Some(Value::Array(ts)) => ts.iter().any(|t| t == "null"),
        Some(Value::String(t)) => t == "null",
        _ => false,
    }
}

fn str_field(o: &Map<String, Value>, k: &str) -> Option<String> {
    o.get(k).and_then(Value::as_str).map(str::to_string)
}

/// Converts a plan reply (already schema-checked) into a [`PlanReply`].
pub fn plan_from_json(v: &Value) -> Result<PlanReply, Vec<ValidationIssue>> {
    let o = v
        .as_object()
        .ok_or_else(|| vec![ValidationIssue::new("schema", "expected a JSON object").at("/")])?;
    let xml = str_field(o, "xml").unwrap_or_default();
    let xml = crate::extract::extract_xml(&xml).unwrap_or(xml);
    if crate::extract::extract_xml(&xml).is_none() {
        return Err(vec![ValidationIssue::new(
            "no_tree",
            "`xml` must hold a complete document <root BTCPP_format=\"4\">…</root>",
        )
        .at("/xml")]);
    }
    Ok(PlanReply {
        xml,
        rationale: str_field(o, "rationale").unwrap_or_default(),
    })
}

/// Converts a verdict reply into a [`Verdict`], checking `failing_node`
/// against `node_paths` when that list is non-empty.
pub fn verdict_from_json(
    v: &Value,
    node_paths: &[String],
) -> Result<Verdict, Vec<ValidationIssue>> {
    let mut issues = validate(&verdict_schema(), v);
    if !issues.is_empty() {
        return Err(issues);
    }
    let o = v.as_object().expect("schema checked object");
    let failing_node = str_field(o, "failing_node").filter(|s| !s.trim().is_empty());
    if let Some(node) = &failing_node {
        check_path(node, node_paths, "/failing_node", &mut issues);
    }
    let layer = str_field(o, "layer").and_then(|s| Layer::parse(&s));
    let confidence = o.get("confidence").and_then(Value::as_f64).unwrap_or(0.0);
    if !(0.0..=1.0).contains(&confidence) {
        issues.push(
            ValidationIssue::new(
                "out_of_range",
                format!("confidence {confidence} must be in [0, 1]"),
            )
            .at("/confidence"),
        );
    }
    let verdict = Verdict {
        success: o.get("success").and_then(Value::as_bool).unwrap_or(false),
        explanation: str_field(o, "explanation").unwrap_or_default(),
        failing_node,
        layer,
        confidence,
        evidence_line: o
            .get("evidence_line")
            .and_then(Value::as_f64)
            .filter(|x| *x >= 0.0)
            .map(|x| x as usize),
    };
    if issues.is_empty() {
        Ok(verdict)
    } else {
        Err(issues)
    }
}

fn check_path(node: &str, node_paths: &[String], at: &str, issues: &mut Vec<ValidationIssue>) {
    if !node_paths.is_empty() && !node_paths.iter().any(|p| p == node) {
        issues.push(
            ValidationIssue::new(
                "unknown_node_path",
                format!("`{node}` is not a node path of the tree; use one of the listed node paths exactly"),
            )
            .at(at),
        );
    }
}

/// Converts an analysis reply into [`Flaws`].
pub fn flaws_from_json(v: &Value, node_paths: &[String]) -> Result<Flaws, Vec<ValidationIssue>> {
    let mut issues = validate(&flaws_schema(), v);
    if !issues.is_empty() {
        return Err(issues);
    }
    let mut items = Vec::new();
    for (i, f) in v["items"].as_array().into_iter().flatten().enumerate() {
        let o = f.as_object().expect("schema checked");
        let node_path = str_field(o, "node_path").filter(|s| !s.trim().is_empty());
        if let Some(p) = &node_path {
            check_path(p, node_paths, &format!("/items/{i}/node_path"), &mut issues);
        }
        items.push(Flaw {
            layer: str_field(o, "layer")
                .and_then(|s| Layer::parse(&s))
                .unwrap_or(Layer::Mission),
            node_path,
            description: str_field(o, "description").unwrap_or_default(),
        });
    }
    if issues.is_empty() {
        Ok(Flaws { items })
    } else {
        Err(issues)
    }
}

/// Converts one edit (flat wire form or native tagged form) into an
/// [`EditOp`]. `at` is the JSON pointer used in issues.
pub fn edit_from_json(v: &Value, at: &str) -> Result<EditOp, ValidationIssue> {
    let o = v
        .as_object()
        .ok_or_else(|| ValidationIssue::new("schema", "an edit must be an object").at(at))?;
    let op = str_field(o, "op")
        .ok_or_else(|| ValidationIssue::new("schema", "edit without `op`").at(at))?;
    let need = |k: &str| -> Result<String, ValidationIssue> {
        str_field(o, k).filter(|s| !s.is_empty()).ok_or_else(|| {
            ValidationIssue::new("missing_field", format!("`{op}` needs a string `{k}`")).at(at)
        })
    };
    let need_index = |k: &str| -> Result<usize, ValidationIssue> {
        o.get(k)
            .and_then(|x| {
                x.as_u64()
                    .or_else(|| x.as_str().and_then(|s| s.trim().parse().ok()))
            })
            .map(|x| x as usize)
            .ok_or_else(|| {
                ValidationIssue::new(
                    "missing_field",
                    format!("`{op}` needs a non-negative integer `{k}`"),
                )
                .at(at)
            })
    };
    Ok(match op.as_str() {
        "set_port" => EditOp::SetPort {
            path: need("path")?,
            port: need("port")?,
            value: str_field(o, "value").ok_or_else(|| {
                ValidationIssue::new("missing_field", "`set_port` needs a string `value`").at(at)
            })?,
        },
        "replace_node" => EditOp::ReplaceNode {
            path: need("path")?,
            xml: need("xml")?,
        },
        "insert_child" => EditOp::InsertChild {
            parent: need("parent")?,
            index: need_index("index")?,
            xml: need("xml")?,
        },
        "remove_node" => EditOp::RemoveNode {
            path: need("path")?,
        },
        "move_node" => EditOp::MoveNode {
            path: need("path")?,
            new_parent: need("new_parent")?,
            index: need_index("index")?,
        },
        "wrap" => {
            let mut ports = BTreeMap::new();
            match o.get("ports") {
                Some(Value::Array(list)) => {
                    for p in list {
                        let name = p.get("name").and_then(Value::as_str);
                        let value = p.get("value").map(|x| match x {
                            Value::String(s) => s.clone(),
                            other => other.to_string(),
                        });
                        match (name, value) {
                            (Some(n), Some(val)) => {
                                ports.insert(n.to_string(), val);
                            }
                            _ => {
                                return Err(ValidationIssue::new(
                                    "schema",
                                    "each entry of `ports` needs `name` and `value`",
                                )
                                .at(at))
                            }
                        }
                    }
                }
                Some(Value::Object(map)) => {
                    for (k, x) in map {
                        let val = match x {
                            Value::String(s) => s.clone(),
                            other => other.to_string(),
                        };
                        ports.insert(k.clone(), val);
                    }
                }
                Some(Value::Null) | None => {}
                Some(_) => {
                    return Err(ValidationIssue::new(
                        "schema",
                        "`ports` must be a list of {name, value}",
                    )
                    .at(at))
                }
            }
            EditOp::Wrap {
                path: need("path")?,
                decorator: need("decorator")?,
                ports,
            }
        }
        "unwrap" => EditOp::Unwrap {
            path: need("path")?,
        },
        "change_control" => EditOp::ChangeControl {
            path: need("path")?,
            new_id: need("new_id")?,
        },
        "replace_subtree" => EditOp::ReplaceSubtree {
            path: need("path")?,
            xml: need("xml")?,
        },
        other => {
            return Err(ValidationIssue::new(
                "unknown_operation",
                format!(
                    "unknown edit operation `{other}`; use one of: {}",
                    crate::types::StrategySpace::ALL_OPERATIONS.join(", ")
                ),
            )
            .at(at))
        }
    })
}

/// The op tag of an edit.
pub fn op_name(e: &EditOp) -> &'static str {
    match e {
        EditOp::SetPort { .. } => "set_port",
        EditOp::ReplaceNode { .. } => "replace_node",
        EditOp::InsertChild { .. } => "insert_child",
        EditOp::RemoveNode { .. } => "remove_node",
        EditOp::MoveNode { .. } => "move_node",
        EditOp::Wrap { .. } => "wrap",
        EditOp::Unwrap { .. } => "unwrap",
        EditOp::ChangeControl { .. } => "change_control",
        EditOp::ReplaceSubtree { .. } => "replace_subtree",
    }
}

/// Element names used in an XML fragment (`<Name …>`), in order.
pub fn fragment_node_ids(xml: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let first = rest.chars().next();
        if matches!(first, Some('/') | Some('!') | Some('?') | None) {
            continue;
        }
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '-' || *c == '.' || *c == ':')
            .collect();
        if !name.is_empty() {
            out.push(name);
        }
    }
    out
}

/// Converts a modification reply into a [`Modification`], checking each
/// edit against the strategy space (allowed operations and node IDs).
pub fn modification_from_json(
    v: &Value,
    allowed_ops: &[String],
    allowed_nodes: &[String],
) -> Result<Modification, Vec<ValidationIssue>> {
    let schema = json!({
        "type": "object",
        "properties": {"experiences": {"type": "array", "items": {
            "type": "object",
            "properties": {
                "layer": layer_schema(false),
                "operation": {"type": "string"},
                "rationale": {"type": "string"},
                "edits": {"type": "array"}
            },
            "required": ["layer", "operation", "rationale", "edits"]
        }}},
        "required": ["experiences"]
    });
    let mut issues = validate(&schema, v);
    if !issues.is_empty() {
        return Err(issues);
    }
    // Explicit/structural element names that are not node IDs.
    const WRAPPERS: [&str; 5] = ["Action", "Condition", "Control", "Decorator", "SubTree"];
    let mut experiences = Vec::new();
    for (i, e) in v["experiences"]
        .as_array()
        .into_iter()
        .flatten()
        .enumerate()
    {
        let o = e.as_object().expect("schema checked");
        let mut edits = Vec::new();
        for (j, raw) in o["edits"].as_array().into_iter().flatten().enumerate() {
            let at = format!("/experiences/{i}/edits/{j}");
            match edit_from_json(raw, &at) {
                Ok(edit) => {
                    let op = op_name(&edit);
                    if !allowed_ops.iter().any(|a| a == op) {
                        issues.push(
                            ValidationIssue::new(
                                "not_allowed",
                                format!(
                                    "operation `{op}` is outside the strategy space (allowed: {})",
                                    allowed_ops.join(", ")
                                ),
                            )
                            .at(&at),
                        );
                    }
                    let mut ids: Vec<String> = Vec::new();
                    match &edit {
                        EditOp::ReplaceNode { xml, .. }
                        | EditOp::InsertChild { xml, .. }
                        | EditOp::ReplaceSubtree { xml, .. } => {
                            ids.extend(
                                fragment_node_ids(xml)
                                    .into_iter()
                                    .filter(|n| !WRAPPERS.contains(&n.as_str())),
                            );
                            // Explicit form: <Action ID="X"/>.
                            ids.extend(explicit_ids(xml));
                        }
                        EditOp::Wrap { decorator, .. } => ids.push(decorator.clone()),
                        EditOp::ChangeControl { new_id, .. } => ids.push(new_id.clone()),
                        _ => {}
                    }
                    if !allowed_nodes.is_empty() {
                        for id in ids {
                            if !allowed_nodes.contains(&id) {
                                issues.push(
                                    ValidationIssue::new(
                                        "not_allowed",
                                        format!("node `{id}` is outside the action/logic space of this profile"),
                                    )
                                    .at(&at),
                                );
                            }
                        }
                    }
                    edits.push(edit);
                }
                Err(issue) => issues.push(issue),
            }
        }
        experiences.push(Experience {
            layer: str_field(o, "layer")
                .and_then(|s| Layer::parse(&s))
                .unwrap_or(Layer::Action),
            operation: str_field(o, "operation").unwrap_or_default(),
            rationale: str_field(o, "rationale").unwrap_or_default(),
            edits,
        });
    }
    if experiences.iter().all(|e| e.edits.is_empty()) {
        issues.push(ValidationIssue::new(
            "no_edits",
            "the modification has no edits; give at least one concrete edit operation",
        ));
    }
    if issues.is_empty() {
        Ok(Modification { experiences })
    } else {
        Err(issues)
    }
}

fn explicit_ids(xml: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find("ID=\"") {
        let before = &rest[..i];
        rest = &rest[i + 4..];
        // Only the explicit wrappers carry a node ID in `ID`.
        let tag_start = before.rfind('<').map(|s| &before[s + 1..]).unwrap_or("");
        let tag: String = tag_start
            .chars()
            .take_while(|c| c.is_alphanumeric())
            .collect();
        if ["Action", "Condition", "Control", "Decorator"].contains(&tag.as_str()) {
            if let Some(end) = rest.find('"') {
                out.push(rest[..end].to_string());
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdict_schema_checks() {
        let ok = json!({"success": false, "explanation": "hit the frame", "failing_node": "M/S[0]",
            "layer": "action", "confidence": 0.8, "evidence_line": 3});
        let v = verdict_from_json(&ok, &["M/S[0]".into()]).unwrap();
        assert_eq!(v.layer, Some(Layer::Action));
        assert_eq!(v.evidence_line, Some(3));
        let bad = json!({"success": "no", "explanation": 1, "confidence": 3.0});
        let issues = verdict_from_json(&bad, &[]).unwrap_err();
        assert!(issues.iter().any(|i| i.path.as_deref() == Some("/success")));
        let wrong_path = json!({"success": false, "explanation": "x", "failing_node": "Nope",
            "layer": null, "confidence": 0.5, "evidence_line": null});
        let issues = verdict_from_json(&wrong_path, &["M/S[0]".into()]).unwrap_err();
        assert_eq!(issues[0].code, "unknown_node_path");
    }

    #[test]
    fn flat_and_native_edits() {
        let flat = json!({"op": "wrap", "path": "M/S[0]/D[1]", "port": null, "value": null,
            "xml": null, "parent": null, "index": null, "new_parent": null,
            "decorator": "RetryUntilSuccessful", "ports": [{"name": "num_attempts", "value": "5"}],
            "new_id": null});
        let e = edit_from_json(&flat, "/").unwrap();
        let native: EditOp = serde_json::from_value(json!({"op": "wrap", "path": "M/S[0]/D[1]",
            "decorator": "RetryUntilSuccessful", "ports": {"num_attempts": "5"}}))
        .unwrap();
        assert_eq!(e, native);
        let native_json = serde_json::to_value(&native).unwrap();
        assert_eq!(edit_from_json(&native_json, "/").unwrap(), native);
        let err =
            edit_from_json(&json!({"op": "insert_child", "parent": "M/S[0]"}), "/x").unwrap_err();
        assert_eq!(err.code, "missing_field");
        assert_eq!(err.path.as_deref(), Some("/x"));
    }

    #[test]
    fn modification_respects_strategy_space() {
        let ops = vec!["set_port".to_string(), "insert_child".to_string()];
        let nodes = vec!["Land".to_string(), "MoveForward".to_string()];
        let reply = json!({"experiences": [{"layer": "action", "operation": "Insert a hover",
        "rationale": "settle", "edits": [
            {"op": "insert_child", "parent": "M/Sequence[0]", "index": 1, "xml": "<Hover/>"},
            {"op": "wrap", "path": "M/Sequence[0]/Land[2]", "decorator": "Inverter"},
            {"op": "set_port", "path": "M/Sequence[0]/MoveForward[1]", "port": "MoveForward_distance", "value": "2"}
        ]}]});
        let issues = modification_from_json(&reply, &ops, &nodes).unwrap_err();
        let msgs: Vec<String> = issues.iter().map(|i| i.message.clone()).collect();
        assert!(msgs.iter().any(|m| m.contains("`Hover`")), "{msgs:?}");
        assert!(
            msgs.iter().any(|m| m.contains("operation `wrap`")),
            "{msgs:?}"
        );
        let good = json!({"experiences": [{"layer": "logic", "operation": "x", "rationale": "y",
            "edits": [{"op": "insert_child", "parent": "M/Sequence[0]", "index": "1",
                        "xml": "<Action ID=\"MoveForward\" MoveForward_distance=\"1\"/>"}]}]});
        let m = modification_from_json(&good, &ops, &nodes).unwrap();
        assert_eq!(m.edits().count(), 1);
        let explicit_bad = json!({"experiences": [{"layer": "logic", "operation": "x", "rationale": "y",
            "edits": [{"op": "insert_child", "parent": "M", "index": 0, "xml": "<Action ID=\"Zap\"/>"}]}]});
        assert!(modification_from_json(&explicit_bad, &ops, &nodes).is_err());
    }

    #[test]
    fn schemas_are_strict_shaped() {
        fn walk(s: &Value) {
            if s.get("type") == Some(&json!("object")) {
                let props = s["properties"].as_object().unwrap();
                let req: Vec<&str> = s["required"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_str().unwrap())
                    .collect();
                assert_eq!(props.len(), req.len());
                assert_eq!(s["additionalProperties"], json!(false));
                for p in props.values() {
                    walk(p);
                }
            }
            if let Some(i) = s.get("items") {
                walk(i);
            }
        }
        for s in [
            plan_schema(),
            verdict_schema(),
            flaws_schema(),
            modification_schema(&["set_port".into()]),
        ] {
            walk(&s);
        }
    }
}
