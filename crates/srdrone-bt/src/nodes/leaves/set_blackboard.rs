//! `SetBlackboard` (`value`, `output_key`): writes `value` to the entry
//! named by `output_key`. A `{src}` value copies the source entry with its
//! type; a literal is stored as a string, or converted when the destination
//! already has a non-string type. An empty value fails.
//!
//! ```xml
//! <SetBlackboard value="1;2;1.5" output_key="target"/>
//! ```

use crate::blackboard::{BbError, Writer};
use crate::build::{blackboard_key, NodeSite};
use crate::error::{BuildErrorKind, NodeError, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;
use crate::value::Value;

const VALUE: &str = "value";
const OUTPUT_KEY: &str = "output_key";

pub(crate) fn decl() -> NodeDecl {
    super::super::action(
        "SetBlackboard",
        "Writes a value (or copies an entry) into a blackboard key.",
    )
    .port(PortDecl::input::<Value>(VALUE).description("Value to write (literal or {key})"))
    .port(PortDecl::inout::<Value>(OUTPUT_KEY).description("Key to write (name or {key})"))
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    let dst = site
        .key_slot(OUTPUT_KEY)
        .ok_or_else(|| super::super::invalid("SetBlackboard needs the port `output_key`"))?;
    let raw = site
        .xml
        .attr(VALUE)
        .ok_or_else(|| super::super::invalid("SetBlackboard needs the port `value`"))?
        .to_string();
    let src = match blackboard_key(&raw, VALUE) {
        Some(k) => Source::Entry(site.bbs.resolve(site.board, k)),
        None => Source::Literal(raw),
    };
    Ok(Box::new(SetBlackboard { dst, src }))
}

enum Source {
    Literal(String),
    Entry(u32),
}

struct SetBlackboard {
    dst: u32,
    src: Source,
}

impl Behavior for SetBlackboard {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        let now = cx.now();
        let lenient = cx.opts().lenient;
        let dst = self.dst;
        let r = match &self.src {
            Source::Literal(s) if s.is_empty() => return Ok(NodeStatus::Failure),
            Source::Literal(s) => {
                cx.bbs()
                    .write(dst, Value::Str(s.clone()), Writer::Untyped, lenient, now)
            }
            Source::Entry(src) => {
                let src = *src;
                cx.bbs().copy_entry(src, dst, now)
            }
        };
        match r {
            Ok(()) => Ok(NodeStatus::Success),
            Err(e) => {
                let key = cx.bbs().entry(dst).key.to_string();
                let msg = match e {
                    BbError::NotFound => "the source entry does not exist".to_string(),
                    BbError::Empty => "the source entry has no value".to_string(),
                    BbError::Convert(r) => r,
                    BbError::TypeLocked { entry, value } => {
                        format!("entry has type {entry}, cannot store a {value}")
                    }
                };
                Err(cx.err(NodeError::Custom(format!("SetBlackboard `{key}`: {msg}"))))
            }
        }
    }
}
