//! [`OfflineReasoner`]: the planner, judge and reflector behind the
//! reasoners crate's [`Reasoner`] trait, labelled [`MODEL_NAME`].

use srdrone_bt::parse::parse_str;
use srdrone_reason::{
    AnalyzeRequest, Answered, CallRecord, Diagnosis, EvaluatorKind, Experience, Flaw, Flaws,
    JudgeRequest, Layer, Modification, ModifyRequest, OfflineFactory, PlanReply, PlanRequest,
    Reasoner, ReasonerError, ReasonerInfo, ReasonerKind, RetrievedExperience, Role, Verdict,
};

use crate::judge::{judge, Evidence, EvidenceKind, Judgment};
use crate::knowledge::SceneKnowledge;
use crate::planner::{plan, PlanOptions};
use crate::reflect::{analyze, classify, modify, Finding};
use crate::MODEL_NAME;

/// The offline rule-based reasoner.
#[derive(Debug, Clone, Default)]
pub struct OfflineReasoner {
    /// Planning parameters (before experiences adjust them).
    pub options: PlanOptions,
}

impl OfflineReasoner {
    /// A reasoner with default options.
    pub fn new() -> Self {
        OfflineReasoner::default()
    }

    /// The constructor the reasoners crate's `SpecContext::offline` takes.
    pub fn factory() -> OfflineFactory {
        Box::new(|| Ok(Box::new(OfflineReasoner::new()) as Box<dyn Reasoner>))
    }

    fn record(role: Role) -> CallRecord {
        CallRecord::free(role, MODEL_NAME)
    }
}

/// Plan options adjusted by retrieved experiences: what was learned on a
/// similar task (a settle before detection, finer scan steps, more margin
/// around zones) is applied from the first plan on.
pub fn options_from_experiences(base: &PlanOptions, exps: &[RetrievedExperience]) -> PlanOptions {
    let mut o = base.clone();
    for e in exps {
        let t = format!("{} {}", e.operation, e.rationale).to_lowercase();
        if t.contains("settle") || t.contains("sleep") || t.contains("pause before") {
            o.settle_ms = Some(o.settle_ms.unwrap_or(0).max(600));
        }
        if t.contains("30° steps") || t.contains("finer") {
            o.sweep_step_deg = o.sweep_step_deg.min(30.0);
        }
        if t.contains("no-fly") && (t.contains("too tightly") || t.contains("safety margin")) {
            o.nfz_margin = o.nfz_margin.max(0.6);
        }
    }
    o
}

fn kind(k: EvaluatorKind) -> EvidenceKind {
    match k {
        EvaluatorKind::Continuous => EvidenceKind::Continuous,
        EvaluatorKind::FinalState => EvidenceKind::FinalState,
        EvaluatorKind::RawStream => EvidenceKind::RawStream,
    }
}

fn layer_of(s: &str) -> Layer {
    Layer::parse(s).unwrap_or(Layer::Action)
}

fn layer_str(l: Layer) -> &'static str {
    match l {
        Layer::Action => "action",
        Layer::Logic => "logic",
        Layer::Mission => "mission",
    }
}

/// Keeps a failing-node path only if it names one of `paths` (when given);
/// otherwise the path of the same node ID, if unique enough.
fn conform_path(p: Option<String>, paths: &[String]) -> Option<String> {
    let p = p?;
    if paths.is_empty() || paths.contains(&p) {
        return Some(p);
    }
    let id = p.rsplit('/').next()?.split('[').next()?.to_string();
    paths
        .iter()
        .find(|q| {
            q.rsplit('/')
                .next()
                .is_some_and(|s| s.starts_with(&format!("{id}[")))
        })
        .cloned()
}

impl Reasoner for OfflineReasoner {
    fn info(&self) -> ReasonerInfo {
        ReasonerInfo {
            label: MODEL_NAME.into(),
            kind: ReasonerKind::Offline,
            model: MODEL_NAME.into(),
        }
    }

    fn plan(&self, req: &PlanRequest) -> Result<Answered<PlanReply>, ReasonerError> {
        let k = SceneKnowledge::from_briefing_text(&format!("{}\n\n{}", req.briefing, req.notes));
        let o = options_from_experiences(&self.options, &req.experiences);
        let p =
            plan(&req.instruction, &k, &req.manifest, &o).map_err(|e| ReasonerError::Declined {
                role: Role::Plan,
                reason: e.to_string(),
            })?;
        if let Some(prev) = req.previous.last() {
            if prev.xml == p.xml {
                return Err(ReasonerError::Declined {
                    role: Role::Plan,
                    reason: format!(
                        "cannot plan: the offline planner's only tree was rejected ({})",
                        prev.issues
                            .iter()
                            .map(|i| i.message.as_str())
                            .collect::<Vec<_>>()
                            .join("; ")
                    ),
                });
            }
        }
        Ok(Answered {
            value: PlanReply {
                xml: p.xml,
                rationale: p.rationale,
            },
            record: Self::record(Role::Plan),
        })
    }

    fn judge(&self, req: &JudgeRequest) -> Result<Answered<Verdict>, ReasonerError> {
        let ev = Evidence::read(&req.evidence, req.evidence_json.as_ref(), &req.tree_xml);
        let j = judge(
            kind(req.evaluator),
            &req.instruction,
            &req.briefing,
            &req.tree_xml,
            &ev,
        );
        Ok(Answered {
            value: Verdict {
                success: j.success,
                explanation: j.explanation,
                failing_node: conform_path(j.failing_node, &req.node_paths),
                layer: j.layer.map(layer_of),
                confidence: j.confidence,
                evidence_line: j.evidence_line,
            },
            record: Self::record(Role::Judge),
        })
    }

    fn analyze(&self, req: &AnalyzeRequest) -> Result<Answered<Flaws>, ReasonerError> {
        let v = &req.verdict;
        let j = Judgment {
            success: v.success,
            explanation: v.explanation.clone(),
            failing_node: v.failing_node.clone(),
            layer: v.layer.map(layer_str),
            confidence: v.confidence,
            evidence_line: v.evidence_line,
            cause: None,
        };
        let findings = analyze(
            &req.instruction,
            &req.briefing,
            &req.tree_xml,
            &j,
            &req.evidence,
        )
        .map_err(|e| ReasonerError::Declined {
            role: Role::Analyze,
            reason: e.to_string(),
        })?;
        let items = findings
            .into_iter()
            .map(|f| Flaw {
                layer: layer_of(f.layer),
                node_path: conform_path(f.node_path, &req.node_paths),
                description: f.description,
            })
            .collect();
        Ok(Answered {
            value: Flaws { items },
            record: Self::record(Role::Analyze),
        })
    }

    fn modify(&self, req: &ModifyRequest) -> Result<Answered<Modification>, ReasonerError> {
        let findings: Vec<Finding> = match &req.diagnosis {
            Diagnosis::Hierarchical { flaws, verdict } => {
                let mut v: Vec<Finding> = flaws
                    .items
                    .iter()
                    .map(|f| Finding {
                        cause: classify(&f.description)
                            .unwrap_or("node_failed")
                            .to_string(),
                        layer: layer_str(f.layer),
                        node_path: f.node_path.clone(),
                        description: f.description.clone(),
                    })
                    .collect();
                if v.is_empty() && !verdict.success {
                    v.push(Finding {
                        cause: classify(&verdict.explanation)
                            .unwrap_or("node_failed")
                            .to_string(),
                        layer: verdict.layer.map(layer_str).unwrap_or("action"),
                        node_path: verdict.failing_node.clone(),
                        description: verdict.explanation.clone(),
                    });
                }
                v
            }
            Diagnosis::ExplanationOnly { explanation } => {
                // The ablation: only the words, no located node, no data.
                let cause = classify(explanation).unwrap_or("node_failed");
                let guess = guess_node(cause, &req.tree_xml);
                vec![Finding {
                    cause: cause.to_string(),
                    layer: "action",
                    node_path: guess,
                    description: explanation.clone(),
                }]
            }
        };
        let mut fixes = modify(
            &req.tree_xml,
            &findings,
            &req.strategy.manifest,
            &req.strategy.allowed_nodes,
        )
        .map_err(|e| ReasonerError::Declined {
            role: Role::Modify,
            reason: e.to_string(),
        })?;
        // Drop operations the strategy space does not allow.
        let allowed_ops = &req.strategy.allowed_operations;
        if !allowed_ops.is_empty() {
            fixes.retain(|f| {
                f.edits.iter().all(|e| {
                    let tag = serde_json::to_value(e)
                        .ok()
                        .and_then(|v| v.get("op").and_then(|o| o.as_str()).map(str::to_string))
                        .unwrap_or_default();
                    allowed_ops.contains(&tag)
                })
            });
        }
        // After a rejection, drop the experiences whose edits touched what was rejected.
        for prev in &req.previous {
            let bad: Vec<&str> = prev
                .issues
                .iter()
                .filter_map(|i| i.path.as_deref())
                .collect();
            fixes.retain(|f| {
                !f.edits.iter().any(|e| {
                    let s = serde_json::to_string(e).unwrap_or_default();
                    bad.iter().any(|b| s.contains(b))
                })
            });
            if bad.is_empty() {
                fixes.clear();
            }
        }
        if fixes.is_empty() {
            return Err(ReasonerError::Declined {
                role: Role::Modify,
                reason: "no rule of the offline reflector applies to this failure".into(),
            });
        }
        Ok(Answered {
            value: Modification {
                experiences: fixes
                    .into_iter()
                    .map(|f| Experience {
                        layer: layer_of(f.layer),
                        operation: f.operation,
                        rationale: f.rationale,
                        edits: f.edits,
                    })
                    .collect(),
            },
            record: Self::record(Role::Modify),
        })
    }
}

/// For the explanation-only ablation: the first node the cause concerns.
fn guess_node(cause: &str, tree_xml: &str) -> Option<String> {
    let doc = parse_str(tree_xml).ok()?;
    let paths = srdrone_bt::edit::node_paths_with_nodes(&doc);
    let pick = |pred: &dyn Fn(&str) -> bool| {
        paths
            .iter()
            .find(|(_, n)| pred(&n.id))
            .map(|(p, _)| p.clone())
    };
    match cause {
        "not_detected" | "blur" => pick(&|id| id.contains("Detect")),
        "nfz_entry" | "collision" | "target_missed" => {
            pick(&|id| id == "FlyToCoordinates" || id.starts_with("Move"))
        }
        "frame_collision" => pick(&|id| id == "FlyToCoordinates"),
        "no_crossing" => pick(&|id| id == "MoveForward"),
        "landing_off" => pick(&|id| id == "Land"),
        _ => None,
    }
}
