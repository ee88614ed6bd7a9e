//! The [`Reasoner`] trait and the validation-driven repair loops.

use crate::error::{ReasonerError, ValidationIssue};
use crate::types::{
    AnalyzeRequest, Answered, CallRecord, CompleteRequest, Completion, Flaws, JudgeRequest,
    Modification, ModifyAttempt, ModifyRequest, PlanAttempt, PlanReply, PlanRequest, ReasonerInfo,
    Role, Verdict,
};

/// One interface for every reasoner: LLMs, replays, the offline rule-based
/// reasoner and test doubles. Calls are synchronous and may be made from
/// several threads at once.
///
/// Every method returns the typed reply with a [`CallRecord`] of what it
/// cost. Prompt text is a detail of the LLM reasoner; other reasoners answer
/// the typed requests directly.
pub trait Reasoner: Send + Sync {
    /// Who answers (for reports).
    fn info(&self) -> ReasonerInfo;

    /// Plan a mission as a tree. An LLM reasoner repairs replies that are
    /// not usable (no XML) itself; validation of the tree is the caller's,
    /// through [`plan_with_repair`].
    fn plan(&self, req: &PlanRequest) -> Result<Answered<PlanReply>, ReasonerError>;

    /// Judge a flight from an evaluator's evidence.
    fn judge(&self, req: &JudgeRequest) -> Result<Answered<Verdict>, ReasonerError>;

    /// Hierarchical plan analysis: flaws per layer.
    fn analyze(&self, req: &AnalyzeRequest) -> Result<Answered<Flaws>, ReasonerError>;

    /// Node-level modification: experiences with concrete edits.
    fn modify(&self, req: &ModifyRequest) -> Result<Answered<Modification>, ReasonerError>;

    /// A free completion for baselines with their own prompts. Reasoners
    /// without a language model do not support it (the default).
    fn complete(&self, req: &CompleteRequest) -> Result<Answered<Completion>, ReasonerError> {
        let _ = req;
        Err(ReasonerError::Unsupported {
            role: Role::Complete,
            reasoner: self.info().label,
        })
    }
}

macro_rules! forward_reasoner {
    ($($ptr:ty),*) => {$(
        impl<R: Reasoner + ?Sized> Reasoner for $ptr {
            fn info(&self) -> ReasonerInfo {
                (**self).info()
            }
            fn plan(&self, req: &PlanRequest) -> Result<Answered<PlanReply>, ReasonerError> {
                (**self).plan(req)
            }
            fn judge(&self, req: &JudgeRequest) -> Result<Answered<Verdict>, ReasonerError> {
                (**self).judge(req)
            }
            fn analyze(&self, req: &AnalyzeRequest) -> Result<Answered<Flaws>, ReasonerError> {
                (**self).analyze(req)
            }
            fn modify(&self, req: &ModifyRequest) -> Result<Answered<Modification>, ReasonerError> {
                (**self).modify(req)
            }
            fn complete(&self, req: &CompleteRequest) -> Result<Answered<Completion>, ReasonerError> {
                (**self).complete(req)
            }
        }
    )*};
}

forward_reasoner!(Box<R>, std::sync::Arc<R>);

/// Sums of [`CallRecord`]s (per episode, method or run).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct UsageTotals {
    /// Reasoner calls.
    pub calls: u64,
    /// Replies requested (repairs included).
    pub attempts: u64,
    /// HTTP retries.
    pub retries: u64,
    /// Prompt tokens.
    pub prompt_tokens: u64,
    /// Completion tokens.
    pub completion_tokens: u64,
    /// Summed latency, ms.
    pub latency_ms: u64,
    /// Summed cost estimate; `None` once any call had no price.
    pub cost_estimate_usd: Option<f64>,
    /// True when any call's tokens were estimated.
    pub tokens_estimated: bool,
}

impl UsageTotals {
    /// Adds one call.
    pub fn add(&mut self, r: &CallRecord) {
        let first = self.calls == 0;
        self.calls += 1;
        self.attempts += u64::from(r.attempts);
        self.retries += u64::from(r.retries);
        self.prompt_tokens += r.prompt_tokens;
        self.completion_tokens += r.completion_tokens;
        self.latency_ms += r.latency_ms;
        self.tokens_estimated |= r.tokens_estimated;
        self.cost_estimate_usd = match (first, self.cost_estimate_usd, r.cost_estimate_usd) {
            (true, _, c) => c,
            (false, Some(a), Some(b)) => Some(a + b),
            _ => None,
        };
    }

    /// Totals of `records`.
    pub fn of<'a>(records: impl IntoIterator<Item = &'a CallRecord>) -> Self {
        let mut t = UsageTotals::default();
        for r in records {
            t.add(r);
        }
        t
    }
}

/// The default number of repairs after a rejected plan or edit set (so at
/// most 3 attempts in all), as the reasoners issue asks.
pub const MAX_REPAIRS: u32 = 2;

/// Checks a planned tree. The caller injects it (the tree crate parses and
/// validates); any `Fn(&str) -> Result<(), Vec<ValidationIssue>>` is one.
pub trait PlanValidator {
    /// `Ok` when `xml` is a valid tree for the profile, else its issues.
    fn validate_plan(&self, xml: &str) -> Result<(), Vec<ValidationIssue>>;
}

impl<F> PlanValidator for F
where
    F: Fn(&str) -> Result<(), Vec<ValidationIssue>>,
{
    fn validate_plan(&self, xml: &str) -> Result<(), Vec<ValidationIssue>> {
        self(xml)
    }
}

/// Checks a modification (typically: applies its edits to a copy of the
/// tree and validates the result). Any
/// `Fn(&Modification) -> Result<(), Vec<ValidationIssue>>` is one.
pub trait ModificationValidator {
    /// `Ok` when every edit applies and the edited tree validates.
    fn validate_modification(&self, m: &Modification) -> Result<(), Vec<ValidationIssue>>;
}

impl<F> ModificationValidator for F
where
    F: Fn(&Modification) -> Result<(), Vec<ValidationIssue>>,
{
    fn validate_modification(&self, m: &Modification) -> Result<(), Vec<ValidationIssue>> {
        self(m)
    }
}

/// A reply that passed the caller's validator, with every call it took.
#[derive(Debug, Clone, PartialEq)]
pub struct Repaired<T> {
    /// The accepted reply.
    pub value: T,
    /// One record per reasoner call (1 + repairs), in order.
    pub records: Vec<CallRecord>,
    /// The rejected attempts and their issues, oldest first.
    pub rejected: Vec<Vec<ValidationIssue>>,
}

impl<T> Repaired<T> {
    /// Reasoner calls made (accepted attempt included).
    pub fn attempts(&self) -> u32 {
        self.records.len() as u32
    }
}

/// A repair loop that ended without a valid reply: the error, and every
/// call it made, the failed last one included when it had spent tokens
/// (so tokens of failed attempts are still counted).
#[derive(Debug, thiserror::Error)]
#[error("{error}")]
pub struct RepairError {
    /// Why it ended.
    #[source]
    pub error: ReasonerError,
    /// One record per reasoner call that returned, in order.
    pub records: Vec<CallRecord>,
}

/// Plan, validate with `validator`, and re-ask with the machine-readable
/// issues of each rejected tree (in [`PlanRequest::previous`]) at most
/// `max_repairs` times. Every attempt is counted in the records.
pub fn plan_with_repair(
    reasoner: &dyn Reasoner,
    req: &PlanRequest,
    validator: &dyn PlanValidator,
    max_repairs: u32,
) -> Result<Repaired<PlanReply>, RepairError> {
    repair_loop(
        req,
        max_repairs,
        |r| reasoner.plan(r),
        |reply| validator.validate_plan(&reply.xml),
        |r, reply, issues| {
            r.previous.push(PlanAttempt {
                xml: reply.xml,
                issues,
            })
        },
        |attempts, issues, reply| ReasonerError::InvalidPlan {
            attempts,
            issues,
            last_xml: reply.xml,
        },
    )
}

/// Modify, validate with `validator`, and re-ask with the issues of each
/// rejected modification (in [`ModifyRequest::previous`]) at most
/// `max_repairs` times.
pub fn modify_with_repair(
    reasoner: &dyn Reasoner,
    req: &ModifyRequest,
    validator: &dyn ModificationValidator,
    max_repairs: u32,
) -> Result<Repaired<Modification>, RepairError> {
    repair_loop(
        req,
        max_repairs,
        |r| reasoner.modify(r),
        |m| validator.validate_modification(m),
        |r, modification, issues| {
            r.previous.push(ModifyAttempt {
                modification,
                issues,
            })
        },
        |attempts, issues, _| ReasonerError::InvalidModification { attempts, issues },
    )
}

/// The bounded ask → validate → re-ask-with-issues loop behind
/// [`plan_with_repair`] and [`modify_with_repair`].
fn repair_loop<Req: Clone, V>(
    req: &Req,
    max_repairs: u32,
    ask: impl Fn(&Req) -> Result<Answered<V>, ReasonerError>,
    check: impl Fn(&V) -> Result<(), Vec<ValidationIssue>>,
    remember: impl Fn(&mut Req, V, Vec<ValidationIssue>),
    give_up: impl FnOnce(u32, Vec<ValidationIssue>, V) -> ReasonerError,
) -> Result<Repaired<V>, RepairError> {
    let mut req = req.clone();
    let mut records = Vec::new();
    let mut rejected = Vec::new();
    loop {
        let answered = match ask(&req) {
            Ok(a) => a,
            Err(error) => {
                records.extend(error.spent().cloned());
                return Err(RepairError { error, records });
            }
        };
        records.push(answered.record);
        let issues = match check(&answered.value) {
            Ok(()) => {
                return Ok(Repaired {
                    value: answered.value,
                    records,
                    rejected,
                })
            }
            Err(issues) => non_empty(issues),
        };
        rejected.push(issues.clone());
        if rejected.len() as u32 > max_repairs {
            let error = give_up(records.len() as u32, issues, answered.value);
            return Err(RepairError { error, records });
        }
        remember(&mut req, answered.value, issues);
    }
}

/// A validator that rejects without saying why still gives the reasoner
/// something to act on.
fn non_empty(issues: Vec<ValidationIssue>) -> Vec<ValidationIssue> {
    if issues.is_empty() {
        vec![ValidationIssue::new(
            "rejected",
            "the validator rejected this without details",
        )]
    } else {
        issues
    }
}
