//! The executable node: tick pipeline (pre-conditions, tick, post-conditions,
//! status storage), the halt contract, and [`LeafCtx`], the context every
//! node (built-in or application leaf) ticks with.

use std::collections::HashMap;
use std::rc::Rc;
use std::time::Duration;

use crate::blackboard::{BbError, Blackboards, Slot, Writer};
use crate::error::{NodeError, PortError, TickError};
use crate::manifest::NodeKind;
use crate::observe::{Observer, Transition};
use crate::script::{self, Program};
use crate::status::NodeStatus;
use crate::value::{PortValue, TypeTag, Value};
use crate::Mode;

/// Stable identifier of a node instance: 1, 2, … in creation order
/// (depth-first, parent before children, a SubTree node before its content).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct NodeUid(pub u32);

/// Static description of a node instance.
#[derive(Debug, Clone)]
pub(crate) struct NodeInfo {
    pub id: Rc<str>,
    pub kind: NodeKind,
    pub name: (u32, u32),
    pub path: (u32, u32),
    pub def_path: (u32, u32),
}

/// Options fixed when the tree is built.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RtOpts {
    pub mode: Mode,
    /// compat number parsing (trailing garbage accepted)
    pub lenient: bool,
    /// yield (wake-up + RUNNING) between synchronous loop iterations
    pub yield_loops: bool,
    /// iterations one node may loop within one tick
    pub max_loop: u64,
}

/// Everything a tick needs besides the node hierarchy itself.
pub(crate) struct Core {
    pub bbs: Blackboards,
    pub infos: Vec<NodeInfo>,
    pub text: String,
    pub now: Duration,
    pub wake: bool,
    pub deadline: Option<Duration>,
    pub observers: Vec<Box<dyn Observer>>,
    pub opts: RtOpts,
    pub enums: Rc<HashMap<String, i64>>,
    /// An error raised where it cannot be returned (an `_onHalted` script
    /// during a halt); reported by the next tick call.
    pub pending: Option<TickError>,
}

impl Core {
    #[inline]
    pub(crate) fn str_at(&self, r: (u32, u32)) -> &str {
        &self.text[r.0 as usize..(r.0 + r.1) as usize]
    }

    pub(crate) fn path(&self, idx: u32) -> &str {
        self.str_at(self.infos[idx as usize].path)
    }

    #[cold]
    pub(crate) fn error(&self, idx: u32, error: NodeError) -> TickError {
        TickError(Box::new(crate::error::TickErrorInfo {
            node: self.path(idx).to_string(),
            id: self.infos[idx as usize].id.to_string(),
            uid: idx + 1,
            error,
        }))
    }

    #[cold]
    fn emit(&mut self, idx: u32, from: NodeStatus, to: NodeStatus) {
        let info = &self.infos[idx as usize];
        let t = Transition {
            time: self.now,
            uid: idx + 1,
            path: &self.text[info.path.0 as usize..(info.path.0 + info.path.1) as usize],
            id: &info.id,
            from,
            to,
        };
        for o in self.observers.iter_mut() {
            o.on_transition(&t);
        }
    }

    pub(crate) fn script_env(&mut self) -> script::Env<'_> {
        script::Env {
            bbs: &mut self.bbs,
            now: self.now,
            enums: &self.enums,
            lenient: self.opts.lenient,
            strict: self.opts.mode == Mode::Strict,
        }
    }
}

/// The behaviour of one node type (built-in or adapted application leaf).
pub(crate) trait Behavior: 'static {
    /// One tick. `cx.status()` is the status stored before this tick.
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError>;

    /// Called only when the node is RUNNING and is being aborted. The
    /// default halts and resets every child; nodes with state override it
    /// and clear their state too.
    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        cx.reset_children();
    }

    /// Called for every node by [`crate::Tree::halt`] in strict mode.
    fn on_tree_reset(&mut self, _mode: Mode) {}
}

/// Pre- and post-condition scripts of a node (spec §11).
#[derive(Default)]
pub(crate) struct Conds {
    /// `_failureIf`, `_successIf`, `_skipIf`, `_while`.
    pub pre: [Option<Program>; 4],
    pub on_success: Option<Program>,
    pub on_failure: Option<Program>,
    pub post: Option<Program>,
    pub on_halted: Option<Program>,
}

impl Conds {
    pub(crate) fn has_pre(&self) -> bool {
        self.pre.iter().any(Option::is_some)
    }

    pub(crate) fn has_post(&self) -> bool {
        self.on_success.is_some() || self.on_failure.is_some() || self.post.is_some()
    }
}

/// A port as bound in the XML.
#[derive(Debug, Clone)]
pub(crate) enum Bind {
    /// Declared, not set, no default.
    Absent,
    /// A literal string, converted at read time.
    Literal(Box<str>),
    /// A blackboard entry.
    Entry(Slot),
}

#[derive(Debug, Clone)]
pub(crate) struct PortBinding {
    pub name: Rc<str>,
    pub bind: Bind,
}

/// One node instance with its children.
pub(crate) struct Node {
    pub status: NodeStatus,
    pub decorator: bool,
    pub idx: u32,
    pub board: u32,
    pub ports: Box<[PortBinding]>,
    pub conds: Option<Box<Conds>>,
    pub behavior: Box<dyn Behavior>,
    pub children: Vec<Node>,
}

impl Node {
    #[inline]
    fn set_status(&mut self, core: &mut Core, to: NodeStatus) {
        let from = self.status;
        if from != to {
            self.status = to;
            if !core.observers.is_empty() {
                core.emit(self.idx, from, to);
            }
        }
    }

    fn run_script(&self, core: &mut Core, p: &Program) -> Result<Value, TickError> {
        let idx = self.idx;
        p.eval(&mut core.script_env())
            .map_err(|e| core.error(idx, NodeError::Script(e.to_string())))
    }

    fn script_bool(&self, core: &mut Core, p: &Program) -> Result<bool, TickError> {
        let v = self.run_script(core, p)?;
        script::truthy(&v).map_err(|e| core.error(self.idx, NodeError::Script(e)))
    }

    fn check_pre(&mut self, core: &mut Core) -> Result<Option<NodeStatus>, TickError> {
        let Some(conds) = self.conds.take() else {
            return Ok(None);
        };
        let r = self.check_pre_with(core, &conds);
        self.conds = Some(conds);
        r
    }

    fn check_pre_with(
        &mut self,
        core: &mut Core,
        c: &Conds,
    ) -> Result<Option<NodeStatus>, TickError> {
        match self.status {
            NodeStatus::Idle | NodeStatus::Skipped => {
                for (i, p) in c.pre.iter().enumerate() {
                    let Some(p) = p else { continue };
                    let v = self.script_bool(core, p)?;
                    match (i, v) {
                        (0, true) => return Ok(Some(NodeStatus::Failure)),
                        (1, true) => return Ok(Some(NodeStatus::Success)),
                        (2, true) => return Ok(Some(NodeStatus::Skipped)),
                        (3, false) => return Ok(Some(NodeStatus::Skipped)),
                        _ => {}
                    }
                }
            }
            NodeStatus::Running => {
                if let Some(p) = &c.pre[3] {
                    if !self.script_bool(core, p)? {
                        self.halt_with(core, Some(c));
                        return Ok(Some(NodeStatus::Skipped));
                    }
                }
            }
            NodeStatus::Success | NodeStatus::Failure => {}
        }
        Ok(None)
    }

    fn run_post(&mut self, core: &mut Core, status: NodeStatus) -> Result<(), TickError> {
        let Some(c) = self.conds.take() else {
            return Ok(());
        };
        let mut r = Ok(());
        let first = match status {
            NodeStatus::Success => c.on_success.as_ref(),
            NodeStatus::Failure => c.on_failure.as_ref(),
            _ => None,
        };
        if let Some(p) = first {
            r = self.run_script(core, p).map(|_| ());
        }
        if r.is_ok() {
            if let Some(p) = &c.post {
                r = self.run_script(core, p).map(|_| ());
            }
        }
        self.conds = Some(c);
        r
    }

    /// The tick pipeline of spec §2.
    #[inline]
    pub(crate) fn execute(&mut self, core: &mut Core) -> Result<NodeStatus, TickError> {
        let forced = if self.conds.as_ref().is_some_and(|c| c.has_pre()) {
            self.check_pre(core)?
        } else {
            None
        };
        let new = match forced {
            Some(s) => s,
            None => {
                let mut cx = LeafCtx {
                    status: &mut self.status,
                    idx: self.idx,
                    board: self.board,
                    ports: &self.ports,
                    children: &mut self.children,
                    core,
                };
                self.behavior.tick(&mut cx)?
            }
        };
        if new.is_completed() && self.conds.as_ref().is_some_and(|c| c.has_post()) {
            self.run_post(core, new)?;
        }
        if new == NodeStatus::Skipped {
            // SKIPPED is returned but not stored: the node stays IDLE
            if self.status != NodeStatus::Idle {
                self.set_status(core, NodeStatus::Idle);
            }
        } else {
            self.set_status(core, new);
        }
        if self.decorator {
            if let Some(child) = self.children.first_mut() {
                if child.status.is_completed() {
                    child.set_status(core, NodeStatus::Idle);
                }
            }
        }
        Ok(new)
    }

    /// Halts the node if it is RUNNING (its `halt`, then `_onHalted`), then
    /// resets it to IDLE.
    pub(crate) fn halt(&mut self, core: &mut Core) {
        if self.status == NodeStatus::Running {
            let conds = self.conds.take();
            self.halt_with(core, conds.as_deref());
            self.conds = conds;
        } else {
            self.set_status(core, NodeStatus::Idle);
        }
    }

    fn halt_with(&mut self, core: &mut Core, conds: Option<&Conds>) {
        if self.status == NodeStatus::Running {
            let mut cx = LeafCtx {
                status: &mut self.status,
                idx: self.idx,
                board: self.board,
                ports: &self.ports,
                children: &mut self.children,
                core,
            };
            self.behavior.halt(&mut cx);
            if let Some(p) = conds.and_then(|c| c.on_halted.as_ref()) {
                if let Err(e) = self.run_script(core, p) {
                    core.pending.get_or_insert(e);
                }
            }
        }
        self.set_status(core, NodeStatus::Idle);
    }

    pub(crate) fn reset_status(&mut self, core: &mut Core) {
        self.set_status(core, NodeStatus::Idle);
    }

    pub(crate) fn visit(&self, f: &mut dyn FnMut(&Node)) {
        f(self);
        for c in &self.children {
            c.visit(f);
        }
    }

    pub(crate) fn visit_mut(&mut self, f: &mut dyn FnMut(&mut Node)) {
        f(self);
        for c in &mut self.children {
            c.visit_mut(f);
        }
    }
}

/// The context a node ticks with: its ports, the clock, its identity, and
/// (for built-in controls) its children.
pub struct LeafCtx<'a> {
    pub(crate) status: &'a mut NodeStatus,
    pub(crate) idx: u32,
    pub(crate) board: u32,
    pub(crate) ports: &'a [PortBinding],
    pub(crate) children: &'a mut [Node],
    pub(crate) core: &'a mut Core,
}

impl LeafCtx<'_> {
    // ---------------------------------------------------------------- ports

    #[inline]
    fn binding(&self, port: &str) -> Option<&Bind> {
        self.ports
            .iter()
            .find(|p| &*p.name == port)
            .map(|p| &p.bind)
    }

    #[cold]
    fn port_err(&self, port: &str, make: impl FnOnce(String, String) -> PortError) -> PortError {
        make(self.path().to_string(), port.to_string())
    }

    #[cold]
    fn bb_err(&self, port: &str, slot: Slot, e: BbError, type_name: &str) -> PortError {
        let node = self.path().to_string();
        let port = port.to_string();
        let key = self.core.bbs.entry(slot).key.to_string();
        match e {
            BbError::NotFound => PortError::EntryNotFound { node, port, key },
            BbError::Empty => PortError::EntryEmpty { node, port, key },
            BbError::Convert(reason) => PortError::Conversion {
                node,
                port,
                value: self
                    .core
                    .bbs
                    .entry(slot)
                    .value
                    .as_ref()
                    .map(Value::to_text)
                    .unwrap_or_default(),
                type_name: type_name.to_string(),
                reason,
            },
            BbError::TypeLocked { entry, value } => PortError::TypeLocked {
                node,
                port,
                key,
                entry_type: entry.to_string(),
                value_type: value,
            },
        }
    }

    /// Reads input port `port` as `T`: a literal is converted with `T`'s
    /// string conversion, a `{key}` reads the blackboard entry.
    #[inline]
    pub fn get_input<T: PortValue>(&self, port: &str) -> Result<T, PortError> {
        match self.binding(port) {
            Some(Bind::Entry(slot)) => {
                let slot = *slot;
                self.core
                    .bbs
                    .read::<T>(slot, self.core.opts.lenient)
                    .map_err(|e| self.bb_err(port, slot, e, T::TYPE_NAME))
            }
            Some(Bind::Literal(text)) => {
                crate::value::parse_with::<T>(text, self.core.opts.lenient).map_err(|reason| {
                    PortError::Conversion {
                        node: self.path().to_string(),
                        port: port.to_string(),
                        value: text.to_string(),
                        type_name: T::TYPE_NAME.to_string(),
                        reason,
                    }
                })
            }
            Some(Bind::Absent) => {
                Err(self.port_err(port, |node, port| PortError::Missing { node, port }))
            }
            None => Err(self.port_err(port, |node, port| PortError::Undeclared { node, port })),
        }
    }

    /// Like [`LeafCtx::get_input`], but an unset port gives `None`.
    pub fn get_input_opt<T: PortValue>(&self, port: &str) -> Result<Option<T>, PortError> {
        match self.binding(port) {
            Some(Bind::Absent) => Ok(None),
            _ => self.get_input(port).map(Some),
        }
    }

    /// True if the port is set in the XML or has a default.
    pub fn has_input(&self, port: &str) -> bool {
        matches!(self.binding(port), Some(Bind::Entry(_) | Bind::Literal(_)))
    }

    /// The port's literal text (None if unset or bound to an entry).
    pub fn port_literal(&self, port: &str) -> Option<&str> {
        match self.binding(port) {
            Some(Bind::Literal(t)) => Some(t),
            _ => None,
        }
    }

    /// Writes output port `port`, which must be bound to a `{key}`.
    pub fn set_output<T: PortValue>(&mut self, port: &str, value: T) -> Result<(), PortError> {
        match self.binding(port) {
            Some(Bind::Entry(slot)) => {
                let slot = *slot;
                let now = self.core.now;
                let lenient = self.core.opts.lenient;
                self.core
                    .bbs
                    .write(
                        slot,
                        value.into_value(),
                        Writer::Typed(TypeTag::of::<T>()),
                        lenient,
                        now,
                    )
                    .map_err(|e| self.bb_err(port, slot, e, T::TYPE_NAME))
            }
            Some(Bind::Literal(text)) => {
                let value = text.to_string();
                Err(
                    self.port_err(port, |node, port| PortError::OutputToLiteral {
                        node,
                        port,
                        value,
                    }),
                )
            }
            Some(Bind::Absent) => {
                Err(self.port_err(port, |node, port| PortError::Missing { node, port }))
            }
            None => Err(self.port_err(port, |node, port| PortError::Undeclared { node, port })),
        }
    }

    // ------------------------------------------------------------- identity

    /// BT.CPP-style full path (`Sequence::1`, `sub/FlyToCoordinates::5`).
    pub fn path(&self) -> &str {
        self.core.path(self.idx)
    }

    /// Definition path in the edit-language format
    /// (`MainTree/Sequence[0]/FlyToCoordinates[2]`).
    pub fn def_path(&self) -> &str {
        self.core
            .str_at(self.core.infos[self.idx as usize].def_path)
    }

    /// Instance name (the `name` attribute, else the ID).
    pub fn name(&self) -> &str {
        self.core.str_at(self.core.infos[self.idx as usize].name)
    }

    /// Registration ID.
    pub fn id(&self) -> &str {
        &self.core.infos[self.idx as usize].id
    }

    /// The node's UID.
    pub fn uid(&self) -> NodeUid {
        NodeUid(self.idx + 1)
    }

    /// The status stored before this tick (IDLE on a first tick).
    pub fn status(&self) -> NodeStatus {
        *self.status
    }

    /// The tree's execution mode.
    pub fn mode(&self) -> Mode {
        self.core.opts.mode
    }

    // ----------------------------------------------------------------- time

    /// The tree clock's time at the start of this tick.
    #[inline]
    pub fn now(&self) -> Duration {
        self.core.now
    }

    /// Tells the tree that this node wants to be ticked again at `at`
    /// (reported by [`crate::Tree::next_deadline`]).
    pub fn request_deadline(&mut self, at: Duration) {
        self.core.deadline = Some(match self.core.deadline {
            Some(d) => d.min(at),
            None => at,
        });
    }

    /// Asks `tick_once` to tick the tree again immediately (BT.CPP's
    /// `emitWakeUpSignal`).
    pub fn emit_wake_up(&mut self) {
        self.core.wake = true;
    }

    // ------------------------------------------------- crate-internal helpers

    pub(crate) fn err(&self, e: NodeError) -> TickError {
        self.core.error(self.idx, e)
    }

    pub(crate) fn logic(&self, msg: impl Into<String>) -> TickError {
        self.err(NodeError::Logic(msg.into()))
    }

    pub(crate) fn opts(&self) -> RtOpts {
        self.core.opts
    }

    pub(crate) fn set_running(&mut self) {
        if *self.status != NodeStatus::Running {
            let from = *self.status;
            *self.status = NodeStatus::Running;
            if !self.core.observers.is_empty() {
                self.core.emit(self.idx, from, NodeStatus::Running);
            }
        }
    }

    #[inline]
    pub(crate) fn child_count(&self) -> usize {
        self.children.len()
    }

    #[inline]
    pub(crate) fn child_status(&self, i: usize) -> NodeStatus {
        self.children[i].status
    }

    /// Ticks child `i`; a child returning IDLE is a logic error.
    #[inline]
    pub(crate) fn tick_child(&mut self, i: usize) -> Result<NodeStatus, TickError> {
        let s = self.children[i].execute(self.core)?;
        if s == NodeStatus::Idle {
            return Err(self.err(NodeError::InvalidStatus {
                status: s,
                reason: format!("child {i} returned IDLE (a child must never return IDLE)"),
            }));
        }
        Ok(s)
    }

    /// Halts child `i` if RUNNING, then resets it to IDLE.
    pub(crate) fn halt_child(&mut self, i: usize) {
        self.children[i].halt(self.core);
    }

    /// Halts every RUNNING child and resets all children to IDLE.
    pub(crate) fn reset_children(&mut self) {
        for c in self.children.iter_mut() {
            c.halt(self.core);
        }
    }

    /// Resets the (completed) child `i` to IDLE without halting it.
    pub(crate) fn reset_child(&mut self, i: usize) {
        let c = &mut self.children[i];
        if c.status == NodeStatus::Running {
            c.halt(self.core);
        } else {
            c.reset_status(self.core);
        }
    }

    pub(crate) fn eval(&mut self, p: &Program) -> Result<Value, TickError> {
        let idx = self.idx;
        p.eval(&mut self.core.script_env())
            .map_err(|e| self.core.error(idx, NodeError::Script(e.to_string())))
    }

    pub(crate) fn exec(&mut self, p: &Program) -> Result<(), TickError> {
        let idx = self.idx;
        p.exec(&mut self.core.script_env())
            .map_err(|e| self.core.error(idx, NodeError::Script(e)))
    }

    pub(crate) fn compile_runtime(&mut self, code: &str) -> Result<Program, TickError> {
        let strict = self.core.opts.mode == Mode::Strict;
        let board = self.board;
        let enums = self.core.enums.clone();
        script::compile(code, strict, &mut self.core.bbs, board, &enums)
            .map_err(|e| self.err(NodeError::Script(e.to_string())))
    }

    pub(crate) fn bbs(&mut self) -> &mut Blackboards {
        &mut self.core.bbs
    }

    pub(crate) fn enums(&self) -> &HashMap<String, i64> {
        &self.core.enums
    }
}
