//! An executable [`Tree`]: ticking, halting, the root blackboard, the clock
//! and observers.

use std::collections::HashMap;
use std::rc::Rc;
use std::time::Duration;

use crate::blackboard::{BlackboardMut, Blackboards};
use crate::clock::{Clock, ManualClock};
use crate::error::{NodeError, TickError};
use crate::manifest::NodeKind;
use crate::node::{Core, Node, NodeInfo, NodeUid, RtOpts};
use crate::observe::Observer;
use crate::status::NodeStatus;
use crate::{BuildOptions, Mode};

/// How [`Tree::run`] ticks the root.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TickMode {
    /// One root tick per step ([`Tree::tick_exactly_once`]); steps are one
    /// tick period apart.
    ExactlyOnce,
    /// [`Tree::tick_once`] per step (re-ticks at once after a wake-up);
    /// steps one period apart.
    Once,
    /// BT.CPP's `tickWhileRunning`: like `Once`, but the wait between steps
    /// ends early at the tree's next deadline.
    #[default]
    WhileRunning,
}

/// Options of [`Tree::run`].
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    /// Tick mode.
    pub mode: TickMode,
    /// Stop after this many root ticks even if still RUNNING.
    pub max_ticks: u64,
    /// Time between steps (on a virtual clock the clock jumps).
    pub period: Duration,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            mode: TickMode::WhileRunning,
            max_ticks: 10_000,
            period: Duration::from_millis(10),
        }
    }
}

/// Result of [`Tree::run`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSummary {
    /// Status of the last root tick.
    pub status: NodeStatus,
    /// Root ticks performed.
    pub ticks: u64,
    /// Clock time at the end.
    pub time: Duration,
    /// False when `max_ticks` stopped a RUNNING tree.
    pub finished: bool,
}

/// A read-only view of one node instance.
#[derive(Debug, Clone, Copy)]
pub struct NodeRef<'a> {
    /// UID.
    pub uid: NodeUid,
    /// Registration ID (`SubTree` for SubTree nodes).
    pub id: &'a str,
    /// Category.
    pub kind: NodeKind,
    /// Instance name.
    pub name: &'a str,
    /// BT.CPP-style full path.
    pub path: &'a str,
    /// Definition path (edit-language format).
    pub def_path: &'a str,
    /// Current stored status.
    pub status: NodeStatus,
}

/// An instantiated behavior tree.
pub struct Tree {
    root: Node,
    core: Core,
    clock: Rc<dyn Clock>,
    next_deadline: Option<Duration>,
    warnings: Vec<String>,
    root_ticks: u64,
}

impl std::fmt::Debug for Tree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tree")
            .field("nodes", &self.core.infos.len())
            .field("status", &self.root.status)
            .finish()
    }
}

impl Tree {
    pub(crate) fn new(
        root: Node,
        bbs: Blackboards,
        infos: Vec<NodeInfo>,
        text: String,
        warnings: Vec<String>,
        enums: Rc<HashMap<String, i64>>,
        opts: &BuildOptions,
    ) -> Tree {
        let clock: Rc<dyn Clock> = Rc::new(ManualClock::new());
        Tree {
            root,
            core: Core {
                bbs,
                infos,
                text,
                now: clock.now(),
                wake: false,
                deadline: None,
                observers: Vec::new(),
                opts: RtOpts {
                    mode: opts.mode,
                    lenient: opts.mode == Mode::Compat,
                    yield_loops: opts.yield_loops,
                    max_loop: opts.max_loop_iterations,
                },
                enums,
                pending: None,
            },
            clock,
            next_deadline: None,
            warnings,
            root_ticks: 0,
        }
    }

    /// Replaces the clock (default: a fresh [`ManualClock`] at 0).
    pub fn set_clock(&mut self, clock: Rc<dyn Clock>) {
        self.core.now = clock.now();
        self.clock = clock;
    }

    /// Uses a [`ManualClock`] handle (clone it first to keep control of time).
    pub fn with_manual_clock(mut self, clock: ManualClock) -> Tree {
        self.set_clock(Rc::new(clock));
        self
    }

    /// The tree's clock.
    pub fn clock(&self) -> &Rc<dyn Clock> {
        &self.clock
    }

    /// Attaches an observer of status transitions.
    pub fn add_observer(&mut self, o: Box<dyn Observer>) {
        self.core.observers.push(o);
    }

    /// Detaches all observers.
    pub fn clear_observers(&mut self) {
        self.core.observers.clear();
    }

    /// Warnings found while building (missing `BTCPP_format`, deprecated
    /// aliases, …).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The execution mode.
    pub fn mode(&self) -> Mode {
        self.core.opts.mode
    }

    /// Status of the root as stored (IDLE after a completed tick).
    pub fn status(&self) -> NodeStatus {
        self.root.status
    }

    /// Root ticks performed so far.
    pub fn root_ticks(&self) -> u64 {
        self.root_ticks
    }

    /// Number of node instances.
    pub fn node_count(&self) -> usize {
        self.core.infos.len()
    }

    /// Every node instance in UID order.
    pub fn nodes(&self) -> Vec<NodeRef<'_>> {
        let mut statuses = vec![NodeStatus::Idle; self.core.infos.len()];
        self.root
            .visit(&mut |n| statuses[n.idx as usize] = n.status);
        self.core
            .infos
            .iter()
            .enumerate()
            .map(|(i, info)| NodeRef {
                uid: NodeUid(i as u32 + 1),
                id: &info.id,
                kind: info.kind,
                name: self.core.str_at(info.name),
                path: self.core.str_at(info.path),
                def_path: self.core.str_at(info.def_path),
                status: statuses[i],
            })
            .collect()
    }

    /// The node with this full path, if any.
    pub fn node_by_path(&self, path: &str) -> Option<NodeRef<'_>> {
        self.nodes().into_iter().find(|n| n.path == path)
    }

    /// Access to the root blackboard.
    pub fn blackboard(&mut self) -> BlackboardMut<'_> {
        BlackboardMut {
            now: self.clock.now(),
            bbs: &mut self.core.bbs,
        }
    }

    /// The root blackboard as one JSON object (sorted keys).
    pub fn blackboard_json(&mut self) -> serde_json::Value {
        self.blackboard().to_json()
    }

    /// The earliest time a running Delay, Timeout or Sleep (or a leaf that
    /// called [`crate::LeafCtx::request_deadline`]) wants to be ticked, as
    /// reported by the last tick.
    pub fn next_deadline(&self) -> Option<Duration> {
        self.next_deadline
    }

    /// Ticks the root exactly once (spec §3). A completed root is reset to
    /// IDLE afterwards.
    pub fn tick_exactly_once(&mut self) -> Result<NodeStatus, TickError> {
        self.core.now = self.clock.now();
        self.core.wake = false;
        self.core.deadline = None;
        self.root_ticks += 1;
        let r = self.root.execute(&mut self.core);
        self.next_deadline = self.core.deadline;
        if let Some(e) = self.core.pending.take() {
            return Err(e);
        }
        let s = r?;
        if s == NodeStatus::Idle {
            return Err(self.core.error(
                self.root.idx,
                NodeError::InvalidStatus {
                    status: s,
                    reason: "the root returned IDLE".into(),
                },
            ));
        }
        if s.is_completed() {
            self.root.reset_status(&mut self.core);
        }
        Ok(s)
    }

    /// Ticks the root; while it is RUNNING and a node asked for a wake-up,
    /// ticks again at once (bounded by the loop limit).
    pub fn tick_once(&mut self) -> Result<NodeStatus, TickError> {
        let mut n = 0u64;
        loop {
            let s = self.tick_exactly_once()?;
            n += 1;
            if s != NodeStatus::Running || !self.core.wake || n >= self.core.opts.max_loop {
                return Ok(s);
            }
        }
    }

    /// Ticks until the root completes, sleeping `period` between ticks on
    /// the tree's clock (ending early at [`Tree::next_deadline`]); stops
    /// after `max_ticks` root ticks.
    pub fn tick_while_running(
        &mut self,
        period: Duration,
        max_ticks: u64,
    ) -> Result<NodeStatus, TickError> {
        let opts = RunOptions {
            mode: TickMode::WhileRunning,
            max_ticks,
            period,
        };
        Ok(self.run(&opts, |_, _| {})?.status)
    }

    /// Runs the tree as `srdrone bt run` does, calling `on_tick(n, status)`
    /// after every root tick.
    pub fn run(
        &mut self,
        opts: &RunOptions,
        mut on_tick: impl FnMut(u64, NodeStatus),
    ) -> Result<RunSummary, TickError> {
        let mut ticks = 0u64;
        let mut status;
        loop {
            status = self.tick_exactly_once()?;
            ticks += 1;
            on_tick(ticks, status);
            if status != NodeStatus::Running || ticks >= opts.max_ticks {
                break;
            }
            if opts.mode != TickMode::ExactlyOnce && self.core.wake {
                continue;
            }
            let now = self.clock.now();
            let mut target = now + opts.period;
            if opts.mode == TickMode::WhileRunning {
                if let Some(d) = self.next_deadline {
                    if d > now && d < target {
                        target = d;
                    }
                }
            }
            self.clock.sleep_until(target);
        }
        Ok(RunSummary {
            status,
            ticks,
            time: self.clock.now(),
            finished: status != NodeStatus::Running,
        })
    }

    /// Halts every RUNNING node and resets the tree to IDLE. In strict mode
    /// it also re-arms `RunOnce` and clears `Precondition` latches.
    pub fn halt(&mut self) {
        self.core.now = self.clock.now();
        self.root.halt(&mut self.core);
        let mode = self.core.opts.mode;
        let core = &mut self.core;
        self.root.visit_mut(&mut |n| {
            n.reset_status(core);
            if mode == Mode::Strict {
                n.behavior.on_tree_reset(mode);
            }
        });
        self.core.pending = None;
    }
}
