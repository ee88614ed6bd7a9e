//! Observing a running tree: a stream of status transitions behind the
//! [`Observer`] trait. With no observer attached the tick path only tests
//! one empty `Vec`.

use std::cell::RefCell;
use std::io::Write;
use std::rc::Rc;
use std::sync::mpsc::Sender;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::status::NodeStatus;

/// One status change of one node.
#[derive(Debug, Clone, Copy)]
pub struct Transition<'a> {
    /// Tree clock time of the tick.
    pub time: Duration,
    /// Node UID (from 1, creation order).
    pub uid: u32,
    /// BT.CPP-style full path.
    pub path: &'a str,
    /// Registration ID.
    pub id: &'a str,
    /// Status before.
    pub from: NodeStatus,
    /// Status after.
    pub to: NodeStatus,
}

impl Transition<'_> {
    /// An owned copy.
    pub fn to_record(&self) -> TransitionRecord {
        TransitionRecord {
            time_us: self.time.as_micros() as u64,
            uid: self.uid,
            path: self.path.to_string(),
            id: self.id.to_string(),
            from: self.from,
            to: self.to,
        }
    }
}

/// An owned [`Transition`], serialisable (one JSON-lines record).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TransitionRecord {
    /// Tree clock time in microseconds.
    pub time_us: u64,
    /// Node UID.
    pub uid: u32,
    /// Full path.
    pub path: String,
    /// Registration ID.
    pub id: String,
    /// Status before.
    pub from: NodeStatus,
    /// Status after.
    pub to: NodeStatus,
}

/// Receives every status change of a tree.
pub trait Observer {
    /// Called on each transition (including transitions to IDLE).
    fn on_transition(&mut self, t: &Transition<'_>);
}

/// Collects transitions into a shared vector; clone the handle to read it.
#[derive(Debug, Clone, Default)]
pub struct VecCollector {
    records: Rc<RefCell<Vec<TransitionRecord>>>,
    with_idle: bool,
}

impl VecCollector {
    /// A collector that keeps every transition, including those to IDLE.
    pub fn new() -> Self {
        VecCollector {
            records: Rc::default(),
            with_idle: true,
        }
    }

    /// A collector that drops transitions to IDLE (BT.CPP loggers' default).
    pub fn without_idle() -> Self {
        VecCollector {
            records: Rc::default(),
            with_idle: false,
        }
    }

    /// A copy of what was collected.
    pub fn records(&self) -> Vec<TransitionRecord> {
        self.records.borrow().clone()
    }

    /// Takes what was collected.
    pub fn take(&self) -> Vec<TransitionRecord> {
        std::mem::take(&mut self.records.borrow_mut())
    }
}

impl Observer for VecCollector {
    fn on_transition(&mut self, t: &Transition<'_>) {
        if self.with_idle || t.to != NodeStatus::Idle {
            self.records.borrow_mut().push(t.to_record());
        }
    }
}

/// Sends transitions to a channel (dropped silently once the receiver is gone).
#[derive(Debug, Clone)]
pub struct ChannelCollector {
    tx: Sender<TransitionRecord>,
}

impl ChannelCollector {
    /// Sends to `tx`.
    pub fn new(tx: Sender<TransitionRecord>) -> Self {
        ChannelCollector { tx }
    }
}

impl Observer for ChannelCollector {
    fn on_transition(&mut self, t: &Transition<'_>) {
        let _ = self.tx.send(t.to_record());
    }
}

/// Writes one JSON object per transition:
/// `{"time_us":0,"uid":1,"path":"Sequence::1","id":"Sequence","from":"IDLE","to":"RUNNING"}`.
/// The first write error is kept (see [`JsonLinesWriter::error`]) and later
/// records are dropped.
pub struct JsonLinesWriter<W: Write> {
    out: W,
    with_idle: bool,
    error: Option<std::io::Error>,
}

impl<W: Write> JsonLinesWriter<W> {
    /// Writes every transition, including those to IDLE.
    pub fn new(out: W) -> Self {
        JsonLinesWriter {
            out,
            with_idle: true,
            error: None,
        }
    }

    /// Drops transitions to IDLE.
    pub fn without_idle(mut self) -> Self {
        self.with_idle = false;
        self
    }

    /// The first write error, if any.
    pub fn error(&self) -> Option<&std::io::Error> {
        self.error.as_ref()
    }

    /// Flushes and returns the writer.
    pub fn into_inner(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> Observer for JsonLinesWriter<W> {
    fn on_transition(&mut self, t: &Transition<'_>) {
        if self.error.is_some() || (!self.with_idle && t.to == NodeStatus::Idle) {
            return;
        }
        let rec = t.to_record();
        let res = serde_json::to_writer(&mut self.out, &rec)
            .map_err(std::io::Error::other)
            .and_then(|_| self.out.write_all(b"\n"));
        if let Err(e) = res {
            self.error = Some(e);
        }
    }
}

/// Lets a shared observer (`Rc<RefCell<O>>`) be attached while the caller
/// keeps a handle.
impl<O: Observer> Observer for Rc<RefCell<O>> {
    fn on_transition(&mut self, t: &Transition<'_>) {
        self.borrow_mut().on_transition(t);
    }
}
