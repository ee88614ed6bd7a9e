//! [`ScriptedReasoner`]: a test double that replays given typed replies and
//! keeps the requests it received.

use std::collections::VecDeque;
use std::sync::Mutex;

use crate::error::ReasonerError;
use crate::reasoner::Reasoner;
use crate::types::{
    AnalyzeRequest, Answered, CallRecord, CompleteRequest, Completion, Flaws, JudgeRequest,
    Modification, ModifyRequest, PlanReply, PlanRequest, ReasonerInfo, ReasonerKind, Role, Verdict,
};

/// One scripted reply.
#[derive(Debug, Clone, PartialEq)]
pub enum Scripted {
    /// Answer a plan call.
    Plan(PlanReply),
    /// Answer a judge call.
    Judge(Verdict),
    /// Answer an analyze call.
    Analyze(Flaws),
    /// Answer a modify call.
    Modify(Modification),
    /// Answer a complete call.
    Complete(Completion),
    /// Fail a call of this role with a provider error carrying this message.
    Fail(Role, String),
    /// Decline a call of this role ("cannot …: reason").
    Decline(Role, String),
}

impl Scripted {
    fn role(&self) -> Role {
        match self {
            Scripted::Plan(_) => Role::Plan,
            Scripted::Judge(_) => Role::Judge,
            Scripted::Analyze(_) => Role::Analyze,
            Scripted::Modify(_) => Role::Modify,
            Scripted::Complete(_) => Role::Complete,
            Scripted::Fail(r, _) | Scripted::Decline(r, _) => *r,
        }
    }
}

/// A request the scripted reasoner received.
#[derive(Debug, Clone, PartialEq)]
pub enum Received {
    /// A plan request.
    Plan(PlanRequest),
    /// A judge request.
    Judge(JudgeRequest),
    /// An analyze request.
    Analyze(AnalyzeRequest),
    /// A modify request.
    Modify(ModifyRequest),
    /// A complete request.
    Complete(CompleteRequest),
}

/// Replays scripted replies in order: each call takes the next reply, which
/// must be for the call's role (else a [`ReasonerError::Script`] error naming
/// both). Every request is kept for assertions.
#[derive(Debug, Default)]
pub struct ScriptedReasoner {
    script: Mutex<VecDeque<Scripted>>,
    received: Mutex<Vec<Received>>,
    tokens_per_call: u64,
}

impl ScriptedReasoner {
    /// A reasoner that answers with `script`, in order.
    pub fn new(script: impl IntoIterator<Item = Scripted>) -> Self {
        ScriptedReasoner {
            script: Mutex::new(script.into_iter().collect()),
            received: Mutex::new(Vec::new()),
            tokens_per_call: 0,
        }
    }

    /// Reports this many prompt and completion tokens per call (to test
    /// callers' accounting).
    pub fn with_tokens_per_call(mut self, tokens: u64) -> Self {
        self.tokens_per_call = tokens;
        self
    }

    /// Appends a reply to the script.
    pub fn push(&self, reply: Scripted) {
        self.script
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push_back(reply);
    }

    /// Replies not yet used.
    pub fn remaining(&self) -> usize {
        self.script.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// The requests received so far, in order.
    pub fn received(&self) -> Vec<Received> {
        self.received
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    fn next(&self, role: Role, got: Received) -> Result<(Scripted, CallRecord), ReasonerError> {
        self.received
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(got);
        let mut script = self.script.lock().unwrap_or_else(|e| e.into_inner());
        let Some(front) = script.front() else {
            return Err(ReasonerError::Script(format!(
                "no scripted reply left for a {role} call"
            )));
        };
        if front.role() != role {
            return Err(ReasonerError::Script(format!(
                "the next scripted reply is for {}, but a {role} call came",
                front.role()
            )));
        }
        let reply = script.pop_front().expect("front checked");
        let mut record = CallRecord::free(role, "scripted");
        record.prompt_tokens = self.tokens_per_call;
        record.completion_tokens = self.tokens_per_call;
        match reply {
            Scripted::Fail(role, message) => Err(ReasonerError::Provider {
                role,
                endpoint: "scripted".into(),
                attempts: 1,
                status: None,
                message,
                spent: None,
            }),
            Scripted::Decline(role, reason) => Err(ReasonerError::Declined { role, reason }),
            other => Ok((other, record)),
        }
    }
}

macro_rules! answer {
    ($self:ident, $role:expr, $received:expr, $variant:path) => {{
        let (reply, record) = $self.next($role, $received)?;
        match reply {
            $variant(value) => Ok(Answered { value, record }),
            _ => Err(ReasonerError::Script("internal: role mismatch".into())),
        }
    }};
}

impl Reasoner for ScriptedReasoner {
    fn info(&self) -> ReasonerInfo {
        ReasonerInfo {
            label: "scripted".into(),
            kind: ReasonerKind::Scripted,
            model: String::new(),
        }
    }

    fn plan(&self, req: &PlanRequest) -> Result<Answered<PlanReply>, ReasonerError> {
        answer!(
            self,
            Role::Plan,
            Received::Plan(req.clone()),
            Scripted::Plan
        )
    }

    fn judge(&self, req: &JudgeRequest) -> Result<Answered<Verdict>, ReasonerError> {
        answer!(
            self,
            Role::Judge,
            Received::Judge(req.clone()),
            Scripted::Judge
        )
    }

    fn analyze(&self, req: &AnalyzeRequest) -> Result<Answered<Flaws>, ReasonerError> {
        answer!(
            self,
            Role::Analyze,
            Received::Analyze(req.clone()),
            Scripted::Analyze
        )
    }

    fn modify(&self, req: &ModifyRequest) -> Result<Answered<Modification>, ReasonerError> {
        answer!(
            self,
            Role::Modify,
            Received::Modify(req.clone()),
            Scripted::Modify
        )
    }

    fn complete(&self, req: &CompleteRequest) -> Result<Answered<Completion>, ReasonerError> {
        answer!(
            self,
            Role::Complete,
            Received::Complete(req.clone()),
            Scripted::Complete
        )
    }
}
