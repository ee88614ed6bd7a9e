//! The validators the loop injects into the reasoner's repair loops: a
//! planned tree must parse and validate against the profile's manifest; a
//! modification's edits must apply (action space 𝒜 and logic space ℒ checks
//! inside [`srdrone_bt::edit::apply_all`]) and leave a valid tree.

use srdrone_bt::document::Document;
use srdrone_bt::manifest::Manifest;
use srdrone_bt::{edit, parse, validate};
use srdrone_reason::{Modification, ValidationIssue};

/// Parses and validates `xml`; on failure, machine-readable issues.
pub fn check_plan(xml: &str, manifest: &Manifest) -> Result<Document, Vec<ValidationIssue>> {
    let doc = parse::parse_str(xml).map_err(|e| {
        vec![ValidationIssue {
            code: "xml_syntax".into(),
            message: e.to_string(),
            path: None,
            line: None,
        }]
    })?;
    let diags = validate::validate(&doc, manifest);
    let errors: Vec<ValidationIssue> = diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| {
            let mut msg = d.message.clone();
            if let Some(s) = &d.suggestion {
                msg.push_str(&format!(" ({s})"));
            }
            ValidationIssue {
                code: d.code.as_str().to_string(),
                message: msg,
                path: d.path.clone(),
                line: (d.pos.line > 0).then_some(d.pos.line),
            }
        })
        .collect();
    if errors.is_empty() {
        Ok(doc)
    } else {
        Err(errors)
    }
}

/// Applies every edit of `m` to `doc` atomically and checks the result.
pub fn apply_modification(
    doc: &Document,
    m: &Modification,
    manifest: &Manifest,
    allowed_ops: &[String],
) -> Result<Document, Vec<ValidationIssue>> {
    let ops: Vec<_> = m.edits().cloned().collect();
    if ops.is_empty() {
        return Err(vec![ValidationIssue::new(
            "no_edits",
            "the modification contains no edit operation; give at least one concrete edit",
        )]);
    }
    for (i, op) in ops.iter().enumerate() {
        let tag = op_tag(op);
        if !allowed_ops.iter().any(|a| a == tag) {
            return Err(vec![ValidationIssue::new(
                "not_allowed",
                format!(
                    "edit {i}: operation `{tag}` is outside the strategy space; allowed: {}",
                    allowed_ops.join(", ")
                ),
            )]);
        }
    }
    edit::apply_all(doc, &ops, manifest).map_err(|e| {
        let mut issues = vec![ValidationIssue {
            code: e.code.as_str().to_string(),
            message: match e.op_index {
                Some(i) => format!("edit {i}: {}", e.reason),
                None => e.reason.clone(),
            },
            path: e.path.clone(),
            line: None,
        }];
        for d in &e.diagnostics {
            issues.push(ValidationIssue {
                code: d.code.as_str().to_string(),
                message: d.message.clone(),
                path: d.path.clone(),
                line: (d.pos.line > 0).then_some(d.pos.line),
            });
        }
        issues
    })
}

/// The serde `op` tag of an edit.
pub fn op_tag(op: &edit::EditOp) -> &'static str {
    use edit::EditOp::*;
    match op {
        SetPort { .. } => "set_port",
        ReplaceNode { .. } => "replace_node",
        InsertChild { .. } => "insert_child",
        RemoveNode { .. } => "remove_node",
        MoveNode { .. } => "move_node",
        Wrap { .. } => "wrap",
        Unwrap { .. } => "unwrap",
        ChangeControl { .. } => "change_control",
        ReplaceSubtree { .. } => "replace_subtree",
    }
}
