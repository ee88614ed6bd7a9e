//! Prompt rendering: the templates of the repository's `prompts/` directory,
//! embedded into the binary, rendered with minijinja from the typed
//! requests.

use std::sync::OnceLock;

use minijinja::{AutoEscape, Environment};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use srdrone_bt::manifest::{Manifest, NodeKind, NodeModel};

use crate::error::{ReasonerError, ValidationIssue};
use crate::schema;
use crate::types::{
    AnalyzeRequest, JudgeRequest, ModifyRequest, PlanReply, PlanRequest, StrategySpace,
};

/// The embedded templates, by name (the file names in `prompts/`).
pub const TEMPLATES: [(&str, &str); 14] = [
    (
        "node_docs.j2",
        include_str!("../../../prompts/node_docs.j2"),
    ),
    (
        "plan.system.j2",
        include_str!("../../../prompts/plan.system.j2"),
    ),
    (
        "plan.user.j2",
        include_str!("../../../prompts/plan.user.j2"),
    ),
    (
        "plan.repair.j2",
        include_str!("../../../prompts/plan.repair.j2"),
    ),
    (
        "plan.example.xml",
        include_str!("../../../prompts/plan.example.xml"),
    ),
    (
        "reply.repair.j2",
        include_str!("../../../prompts/reply.repair.j2"),
    ),
    (
        "judge.system.j2",
        include_str!("../../../prompts/judge.system.j2"),
    ),
    (
        "judge.user.j2",
        include_str!("../../../prompts/judge.user.j2"),
    ),
    (
        "analyze.system.j2",
        include_str!("../../../prompts/analyze.system.j2"),
    ),
    (
        "analyze.user.j2",
        include_str!("../../../prompts/analyze.user.j2"),
    ),
    (
        "modify.system.j2",
        include_str!("../../../prompts/modify.system.j2"),
    ),
    (
        "modify.user.j2",
        include_str!("../../../prompts/modify.user.j2"),
    ),
    (
        "modify.repair.j2",
        include_str!("../../../prompts/modify.repair.j2"),
    ),
    (
        "complete.schema.j2",
        include_str!("../../../prompts/complete.schema.j2"),
    ),
];

/// One chat message (OpenAI roles `system`, `user`, `assistant`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChatMessage {
    /// `system`, `user` or `assistant`.
    pub role: String,
    /// Text.
    pub content: String,
}

impl ChatMessage {
    /// A system message.
    pub fn system(content: impl Into<String>) -> Self {
        ChatMessage {
            role: "system".into(),
            content: content.into(),
        }
    }
    /// A user message.
    pub fn user(content: impl Into<String>) -> Self {
        ChatMessage {
            role: "user".into(),
            content: content.into(),
        }
    }
    /// An assistant message.
    pub fn assistant(content: impl Into<String>) -> Self {
        ChatMessage {
            role: "assistant".into(),
            content: content.into(),
        }
    }
}

fn env() -> &'static Environment<'static> {
    static ENV: OnceLock<Environment<'static>> = OnceLock::new();
    ENV.get_or_init(|| {
        let mut env = Environment::new();
        env.set_auto_escape_callback(|_| AutoEscape::None);
        if let Ok(syntax) = minijinja::syntax::SyntaxConfig::builder()
            .trim_blocks(true)
            .lstrip_blocks(true)
            .build()
        {
            env.set_syntax(syntax);
        }
        for (name, src) in TEMPLATES {
            if name.ends_with(".j2") {
                // The embedded templates are checked by the tests; a broken one
                // is reported when rendered.
                let _ = env.add_template(name, src);
            }
        }
        env
    })
}

/// Renders template `name` with `ctx`.
pub fn render(name: &str, ctx: &Value) -> Result<String, ReasonerError> {
    let ctx = minijinja::Value::from(minijinja::value::Serde(ctx));
    let t = env()
        .get_template(name)
        .map_err(|e| ReasonerError::Template {
            name: name.to_string(),
            message: format!("{e:#}"),
        })?;
    t.render(ctx).map_err(|e| ReasonerError::Template {
        name: name.to_string(),
        message: format!("{e:#}"),
    })
}

/// The one-shot example tree of the planning prompt.
pub fn example_tree() -> &'static str {
    TEMPLATES
        .iter()
        .find(|(n, _)| *n == "plan.example.xml")
        .map(|(_, s)| s.trim_end())
        .unwrap_or("")
}

fn kind_name(k: NodeKind) -> &'static str {
    match k {
        NodeKind::Action => "action",
        NodeKind::Condition => "condition",
        NodeKind::Control => "control",
        NodeKind::Decorator => "decorator",
        NodeKind::SubTree => "subtree",
    }
}

/// The node documentation generated from a manifest (ports, units, formats,
/// ranges), limited to `only` when given.
pub fn node_docs(manifest: &Manifest, only: Option<&[String]>) -> Result<String, ReasonerError> {
    let keep = |n: &&NodeModel| only.is_none_or(|ids| ids.contains(&n.id));
    let to_ctx = |n: &NodeModel| {
        json!({
            "id": n.id,
            "kind": kind_name(n.kind),
            "description": n.description,
            "ports": n.ports.iter().map(|p| json!({
                "name": p.name,
                "direction": match p.direction {
                    srdrone_bt::manifest::PortDirection::Input => "input",
                    srdrone_bt::manifest::PortDirection::Output => "output",
                    srdrone_bt::manifest::PortDirection::InOut => "input/output",
                },
                "type_name": p.type_name,
                "unit": p.unit,
                "format": p.format,
                "range": p.range.map(|(a, b)| vec![a.to_string(), b.to_string()]),
                "default": p.default,
                "description": p.description,
            })).collect::<Vec<_>>(),
        })
    };
    let group = |title: &str, pred: &dyn Fn(&NodeModel) -> bool| {
        json!({
            "title": title,
            "nodes": manifest.nodes.iter().filter(keep).filter(|n| pred(n)).map(to_ctx).collect::<Vec<_>>(),
        })
    };
    let groups = vec![
        group("Drone actions and conditions", &|n| {
            !n.builtin && matches!(n.kind, NodeKind::Action | NodeKind::Condition)
        }),
        group("Control nodes", &|n| n.kind == NodeKind::Control),
        group("Decorators", &|n| n.kind == NodeKind::Decorator),
        group("Built-in leaves", &|n| {
            n.builtin && matches!(n.kind, NodeKind::Action | NodeKind::Condition)
        }),
        group("Subtrees", &|n| n.kind == NodeKind::SubTree),
    ];
    render("node_docs.j2", &json!({ "groups": json!(&groups) }))
}

/// Node IDs the one-shot example uses that `manifest` lacks.
pub fn example_missing(manifest: &Manifest) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for id in schema::fragment_node_ids(example_tree()) {
        if ["root", "BehaviorTree"].contains(&id.as_str()) {
            continue;
        }
        if manifest.node(&id).is_none() && !out.contains(&id) {
            out.push(id);
        }
    }
    out
}

fn schema_text(schema: &Value) -> String {
    serde_json::to_string_pretty(schema).unwrap_or_default()
}

/// Messages of a plan request (repairs of earlier attempts included).
pub fn plan_messages(
    req: &PlanRequest,
    schema_in_prompt: bool,
) -> Result<Vec<ChatMessage>, ReasonerError> {
    let system = render(
        "plan.system.j2",
        &json!({
            "profile": req.profile,
            "node_docs": node_docs(&req.manifest, None)?,
            "example": example_tree(),
            "example_missing": example_missing(&req.manifest),
            "schema_in_prompt": schema_in_prompt,
            "schema": schema_text(&schema::plan_schema()),
        }),
    )?;
    let user = render(
        "plan.user.j2",
        &json!({
            "instruction": req.instruction,
            "briefing": req.briefing,
            "experiences": json!(&req.experiences),
            "notes": req.notes,
        }),
    )?;
    let mut msgs = vec![ChatMessage::system(system), ChatMessage::user(user)];
    for (i, prev) in req.previous.iter().enumerate() {
        let reply = PlanReply {
            xml: prev.xml.clone(),
            rationale: String::new(),
        };
        msgs.push(ChatMessage::assistant(
            serde_json::to_string(&json!({"rationale": reply.rationale, "xml": reply.xml}))
                .unwrap_or_default(),
        ));
        msgs.push(ChatMessage::user(render(
            "plan.repair.j2",
            &json!({ "attempt": i + 1, "issues": json!(&prev.issues) }),
        )?));
    }
    Ok(msgs)
}

/// Messages of a judge request.
pub fn judge_messages(
    req: &JudgeRequest,
    schema_in_prompt: bool,
) -> Result<Vec<ChatMessage>, ReasonerError> {
    let system = render(
        "judge.system.j2",
        &json!({
            "evaluator": req.evaluator.as_str(),
            "schema_in_prompt": schema_in_prompt,
            "schema": schema_text(&schema::verdict_schema()),
        }),
    )?;
    let user = render(
        "judge.user.j2",
        &json!({
            "evaluator": req.evaluator.as_str(),
            "instruction": req.instruction,
            "briefing": req.briefing,
            "tree_xml": req.tree_xml,
            "node_paths": req.node_paths,
            "evidence": req.evidence,
        }),
    )?;
    Ok(vec![ChatMessage::system(system), ChatMessage::user(user)])
}

/// Messages of an analyze request.
pub fn analyze_messages(
    req: &AnalyzeRequest,
    schema_in_prompt: bool,
) -> Result<Vec<ChatMessage>, ReasonerError> {
    let system = render(
        "analyze.system.j2",
        &json!({
            "schema_in_prompt": schema_in_prompt,
            "schema": schema_text(&schema::flaws_schema()),
        }),
    )?;
    let user = render(
        "analyze.user.j2",
        &json!({
            "instruction": req.instruction,
            "briefing": req.briefing,
            "tree_xml": req.tree_xml,
            "node_paths": req.node_paths,
            "verdict": json!(&req.verdict),
            "evidence": req.evidence,
        }),
    )?;
    Ok(vec![ChatMessage::system(system), ChatMessage::user(user)])
}

/// What each edit operation does, for the modification prompt.
pub fn operation_doc(op: &str) -> &'static str {
    match op {
        "set_port" => "set (or add) a port on a node: fields `path`, `port`, `value`",
        "replace_node" => "replace a leaf by another node: fields `path`, `xml` (fragment of the new node)",
        "insert_child" => "insert a new child: fields `parent` (a control or decorator), `index` (position among its children; the child count appends), `xml` (fragment)",
        "remove_node" => "remove a node and its subtree: field `path`",
        "move_node" => "move a node with its subtree: fields `path`, `new_parent`, `index` (position after the move)",
        "wrap" => "wrap a node in a decorator: fields `path`, `decorator` (decorator ID), `ports` (list of {name, value})",
        "unwrap" => "remove a decorator, putting its child in its place: field `path`",
        "change_control" => "change a control node's type keeping its children (e.g. Sequence to Fallback): fields `path`, `new_id`",
        "replace_subtree" => "replace a node and its whole subtree: fields `path`, `xml` (fragment of the new subtree)",
        _ => "(unknown operation)",
    }
}

/// Messages of a modify request (repairs of earlier attempts included).
pub fn modify_messages(
    req: &ModifyRequest,
    schema_in_prompt: bool,
) -> Result<Vec<ChatMessage>, ReasonerError> {
    let StrategySpace {
        allowed_nodes,
        allowed_operations,
        manifest,
    } = &req.strategy;
    let operations: Vec<Value> = allowed_operations
        .iter()
        .map(|op| json!({"name": op, "doc": operation_doc(op)}))
        .collect();
    let system = render(
        "modify.system.j2",
        &json!({
            "node_docs": node_docs(manifest, Some(allowed_nodes))?,
            "operations": json!(&operations),
            "schema_in_prompt": schema_in_prompt,
            "schema": schema_text(&schema::modification_schema(allowed_operations)),
        }),
    )?;
    let user = render(
        "modify.user.j2",
        &json!({
            "instruction": req.instruction,
            "tree_xml": req.tree_xml,
            "node_paths": req.node_paths,
            "diagnosis": json!(&req.diagnosis),
            "experiences": json!(&req.experiences),
        }),
    )?;
    let mut msgs = vec![ChatMessage::system(system), ChatMessage::user(user)];
    for (i, prev) in req.previous.iter().enumerate() {
        msgs.push(ChatMessage::assistant(
            serde_json::to_string(&prev.modification).unwrap_or_default(),
        ));
        msgs.push(ChatMessage::user(render(
            "modify.repair.j2",
            &json!({ "attempt": i + 1, "issues": json!(&prev.issues) }),
        )?));
    }
    Ok(msgs)
}

/// The follow-up message after an unusable reply.
pub fn reply_repair(
    attempt: u32,
    issues: &[ValidationIssue],
    truncated: bool,
    schema: &Value,
) -> Result<String, ReasonerError> {
    render(
        "reply.repair.j2",
        &json!({
            "attempt": attempt,
            "issues": json!(issues),
            "truncated": truncated,
            "schema": serde_json::to_string(schema).unwrap_or_default(),
        }),
    )
}

/// The schema hint appended to a free completion's user message when the
/// provider cannot enforce the schema.
pub fn completion_schema_hint(schema: &Value) -> Result<String, ReasonerError> {
    render(
        "complete.schema.j2",
        &json!({ "schema": schema_text(schema) }),
    )
}
