//! `Script` (`code`): runs the script (compiled when the tree is built) and
//! returns SUCCESS. A run-time script error aborts the tick with an error
//! naming the node.
//!
//! ```xml
//! <Script code="altitude := 1.5; attempts := 0"/>
//! ```

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::script::Program;
use crate::status::NodeStatus;

pub(crate) const CODE: &str = "code";

pub(crate) fn decl() -> NodeDecl {
    super::super::action(
        "Script",
        "Runs a script (assignments to blackboard keys); returns SUCCESS.",
    )
    .port(PortDecl::input::<String>(CODE).description("The script"))
}

/// A script from a literal (compiled now) or a blackboard entry (compiled
/// at tick time, again whenever its text changes).
pub(crate) enum Code {
    Static(Program),
    Dynamic(Option<(String, Program)>),
}

pub(crate) fn code(site: &mut NodeSite<'_>) -> Result<Code, BuildErrorKind> {
    match site.literal(CODE).map(str::to_string) {
        Some(c) => Ok(Code::Static(site.compile(CODE, &c)?)),
        None if site.slot(CODE).is_some() => Ok(Code::Dynamic(None)),
        None => Err(super::super::invalid(format!(
            "`{}` needs the port `code`",
            site.xml.id
        ))),
    }
}

impl Code {
    pub(crate) fn run(&mut self, cx: &mut LeafCtx<'_>) -> Result<crate::value::Value, TickError> {
        match self {
            Code::Static(p) => cx.eval(p),
            Code::Dynamic(cache) => {
                let text: String = cx.get_input(CODE).map_err(|e| cx.err(e.into()))?;
                if cache.as_ref().is_none_or(|(t, _)| *t != text) {
                    let p = cx.compile_runtime(&text)?;
                    *cache = Some((text, p));
                }
                let p = cache.as_ref().map(|(_, p)| p.clone()).expect("just set");
                cx.eval(&p)
            }
        }
    }
}

pub(crate) fn build(site: &mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    Ok(Box::new(Script(code(site)?)))
}

struct Script(Code);

impl Behavior for Script {
    #[inline]
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        match &self.0 {
            Code::Static(p) => cx.exec(p)?,
            Code::Dynamic(_) => drop(self.0.run(cx)?),
        }
        Ok(NodeStatus::Success)
    }
}
