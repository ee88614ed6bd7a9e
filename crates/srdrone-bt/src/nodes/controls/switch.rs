//! `Switch2` … `Switch6` (ports `variable`, `case_1` … `case_N`; N + 1
//! children, the last is the default). `variable` is compared with each
//! case in order: equal strings; else both parse fully as integers (or are
//! scripting-enum names) and are equal; else both parse fully as doubles
//! within `f32::EPSILON`. No `variable` → default. If the selection changes
//! while another child is RUNNING, that child is halted.
//!
//! ```xml
//! <Switch2 variable="{mode}" case_1="search" case_2="land">
//!   <Search/><Land/><Hover/>
//! </Switch2>
//! ```

use std::collections::HashMap;

use crate::build::NodeSite;
use crate::error::{BuildErrorKind, TickError};
use crate::node::{Behavior, LeafCtx};
use crate::port::{NodeDecl, PortDecl};
use crate::status::NodeStatus;

const VARIABLE: &str = "variable";
const CASES: [&str; 6] = ["case_1", "case_2", "case_3", "case_4", "case_5", "case_6"];

pub(crate) fn decl<const N: usize>() -> NodeDecl {
    let mut d = super::super::control(
        &format!("Switch{N}"),
        &format!(
            "Ticks the child whose case_i equals `variable` ({N} cases, then a default child)."
        ),
    )
    .port(PortDecl::input::<String>(VARIABLE).description("Value compared with the cases"));
    for c in CASES.iter().take(N) {
        d = d.port(
            PortDecl::input::<String>(c)
                .description("Value selecting the child with the same index"),
        );
    }
    d
}

pub(crate) fn build<const N: usize>(
    site: &mut NodeSite<'_>,
) -> Result<Box<dyn Behavior>, BuildErrorKind> {
    if site.strict() && site.child_count() != N + 1 {
        return Err(site.child_count_error(&format!("{} ({N} cases + default)", N + 1)));
    }
    Ok(Box::new(Switch::<N> { running: None }))
}

struct Switch<const N: usize> {
    running: Option<usize>,
}

fn as_int(s: &str, enums: &HashMap<String, i64>) -> Option<i64> {
    s.trim()
        .parse::<i64>()
        .ok()
        .or_else(|| enums.get(s).copied())
}

/// The case-matching rule of spec §7.12.
pub(crate) fn matches(a: &str, b: &str, enums: &HashMap<String, i64>) -> bool {
    if a == b {
        return true;
    }
    if let (Some(x), Some(y)) = (as_int(a, enums), as_int(b, enums)) {
        return x == y;
    }
    if let (Ok(x), Ok(y)) = (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
        return (x - y).abs() <= f32::EPSILON as f64;
    }
    false
}

impl<const N: usize> Behavior for Switch<N> {
    fn tick(&mut self, cx: &mut LeafCtx<'_>) -> Result<NodeStatus, TickError> {
        if cx.child_count() != N + 1 {
            return Err(cx.logic(format!(
                "wrong number of children in Switch{N}: must be {} (cases + default)",
                N + 1
            )));
        }
        let mut selected = N;
        if let Ok(var) = cx.get_input::<String>(VARIABLE) {
            for (i, c) in CASES.iter().take(N).enumerate() {
                if let Ok(v) = cx.get_input::<String>(c) {
                    if matches(&var, &v, cx.enums()) {
                        selected = i;
                        break;
                    }
                }
            }
        }
        if let Some(r) = self.running {
            if r != selected {
                cx.halt_child(r);
            }
        }
        let s = cx.tick_child(selected)?;
        match s {
            NodeStatus::Skipped => self.running = None,
            NodeStatus::Running => self.running = Some(selected),
            _ => {
                cx.reset_children();
                self.running = None;
            }
        }
        Ok(s)
    }

    fn halt(&mut self, cx: &mut LeafCtx<'_>) {
        self.running = None;
        cx.reset_children();
    }
}
