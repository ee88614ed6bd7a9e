//! Table-driven conformance harness: XML + scripted leaf outcomes in,
//! expected status per tick, transitions, counters and blackboard out.
//!
//! Test doubles (registered in every factory):
//! - `Act out="RRS"`: a stateful action; its k-th tick (over the whole run)
//!   returns the k-th letter (`R` RUNNING, `S` SUCCESS, `F` FAILURE, `E` an
//!   error), the last letter repeating. Counts ticks, starts and halts.
//! - `SyncAct out="SF"`: the same as a synchronous action.
//! - `Cond out="SSF"`: a condition (`S` true, `F` false), counted.
//! - `Out value="{x}"` writes the int 42 to `value`; `In value="{x}"` reads
//!   an int port and succeeds (FAILURE if it cannot be read).

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::time::Duration;

use srdrone_bt::*;

#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    pub ticks: u32,
    pub starts: u32,
    pub halts: u32,
}

pub type Log = Rc<RefCell<HashMap<String, Counts>>>;

fn outcome(out: &str, k: u32) -> Result<NodeStatus, NodeError> {
    let letters: Vec<char> = out.chars().filter(|c| !c.is_whitespace()).collect();
    let c = letters
        .get((k as usize).min(letters.len().saturating_sub(1)))
        .copied()
        .unwrap_or('S');
    match c {
        'R' => Ok(NodeStatus::Running),
        'S' => Ok(NodeStatus::Success),
        'F' => Ok(NodeStatus::Failure),
        'K' => Ok(NodeStatus::Skipped),
        _ => Err(NodeError::custom("scripted error")),
    }
}

struct Act {
    name: String,
    log: Log,
    k: u32,
}

impl Act {
    fn next(&mut self, ctx: &mut LeafCtx<'_>, start: bool) -> Result<NodeStatus, NodeError> {
        let out: String = ctx.get_input("out")?;
        let mut log = self.log.borrow_mut();
        let c = log.entry(self.name.clone()).or_default();
        c.ticks += 1;
        if start {
            c.starts += 1;
        }
        let r = outcome(&out, self.k);
        self.k += 1;
        r
    }
}

impl StatefulAction for Act {
    fn on_start(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        self.next(ctx, true)
    }
    fn on_running(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        self.next(ctx, false)
    }
    fn on_halted(&mut self, _ctx: &mut LeafCtx<'_>) {
        self.log
            .borrow_mut()
            .entry(self.name.clone())
            .or_default()
            .halts += 1;
    }
}

impl SyncAction for Act {
    fn tick(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        self.next(ctx, true)
    }
}

struct Cond {
    name: String,
    log: Log,
    k: u32,
}

impl Condition for Cond {
    fn check(&mut self, ctx: &mut LeafCtx<'_>) -> Result<bool, NodeError> {
        let out: String = ctx.get_input("out")?;
        self.log
            .borrow_mut()
            .entry(self.name.clone())
            .or_default()
            .ticks += 1;
        let r = outcome(&out, self.k)?;
        self.k += 1;
        Ok(r == NodeStatus::Success)
    }
}

pub fn factory(log: &Log) -> Factory {
    let mut f = Factory::new();
    let out = || {
        PortDecl::input::<String>("out")
            .default_value("S")
            .description("scripted outcomes")
    };
    let l = log.clone();
    f.register_stateful_action(NodeDecl::action("Act").port(out()), move |i| Act {
        name: i.name.to_string(),
        log: l.clone(),
        k: 0,
    });
    let l = log.clone();
    f.register_sync_action(NodeDecl::action("SyncAct").port(out()), move |i| Act {
        name: i.name.to_string(),
        log: l.clone(),
        k: 0,
    });
    let l = log.clone();
    f.register_condition(NodeDecl::condition("Cond").port(out()), move |i| Cond {
        name: i.name.to_string(),
        log: l.clone(),
        k: 0,
    });
    f.register_simple_action(
        NodeDecl::action("Out").port(PortDecl::output::<i32>("value")),
        |ctx| {
            ctx.set_output("value", 42i32)?;
            Ok(NodeStatus::Success)
        },
    );
    f.register_simple_action(
        NodeDecl::action("In").port(PortDecl::input::<i32>("value")),
        |ctx| {
            Ok(match ctx.get_input::<i32>("value") {
                Ok(_) => NodeStatus::Success,
                Err(_) => NodeStatus::Failure,
            })
        },
    );
    f.register_simple_action(
        NodeDecl::action("InStr").port(PortDecl::input::<String>("value")),
        |ctx| {
            ctx.get_input::<String>("value")?;
            Ok(NodeStatus::Success)
        },
    );
    f
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Tick {
    Exactly,
    Once,
}

/// One conformance case.
#[derive(Clone)]
pub struct Case {
    pub name: String,
    pub xml: String,
    pub mode: Mode,
    pub tick: Tick,
    pub dt_ms: u64,
    /// Space-separated per-tick statuses: `R S F K` (SKIPPED), `E` (error),
    /// or `BUILD` / `BUILD:substring` for an expected build error, `H` =
    /// call `Tree::halt()` instead of ticking.
    pub expect: String,
    pub bb: Vec<(String, String)>,
    pub bb_absent: Vec<String>,
    pub counts: Vec<(String, Counts)>,
    pub trans: Option<String>,
    pub setup: Vec<(String, String)>,
    pub error_contains: Option<String>,
}

pub fn case(name: &str, xml: &str, expect: &str) -> Case {
    Case {
        name: name.to_string(),
        xml: xml.to_string(),
        mode: Mode::Compat,
        tick: Tick::Exactly,
        dt_ms: 0,
        expect: expect.to_string(),
        bb: vec![],
        bb_absent: vec![],
        counts: vec![],
        trans: None,
        setup: vec![],
        error_contains: None,
    }
}

impl Case {
    pub fn strict(mut self) -> Self {
        self.mode = Mode::Strict;
        self
    }
    pub fn once(mut self) -> Self {
        self.tick = Tick::Once;
        self
    }
    pub fn dt(mut self, ms: u64) -> Self {
        self.dt_ms = ms;
        self
    }
    pub fn bb(mut self, key: &str, value: &str) -> Self {
        self.bb.push((key.into(), value.into()));
        self
    }
    pub fn absent(mut self, key: &str) -> Self {
        self.bb_absent.push(key.into());
        self
    }
    /// Expected (ticks, starts, halts) of the double named `name`.
    pub fn counts(mut self, name: &str, ticks: u32, starts: u32, halts: u32) -> Self {
        self.counts.push((
            name.into(),
            Counts {
                ticks,
                starts,
                halts,
            },
        ));
        self
    }
    /// Expected transitions of the nodes with an explicit `name` (paths
    /// without `::`), as `name:FT` letters, e.g. `a:IR a:RS a:SI`.
    pub fn trans(mut self, t: &str) -> Self {
        self.trans = Some(t.into());
        self
    }
    pub fn set(mut self, key: &str, value: &str) -> Self {
        self.setup.push((key.into(), value.into()));
        self
    }
    pub fn err(mut self, contains: &str) -> Self {
        self.error_contains = Some(contains.into());
        self
    }
    /// Same case in both modes.
    pub fn both(self) -> Vec<Case> {
        let mut a = self.clone();
        a.mode = Mode::Compat;
        a.name = format!("{} [compat]", self.name);
        let mut b = self;
        b.mode = Mode::Strict;
        b.name = format!("{} [strict]", b.name);
        vec![a, b]
    }
}

fn letter(s: NodeStatus) -> char {
    match s {
        NodeStatus::Idle => 'I',
        NodeStatus::Running => 'R',
        NodeStatus::Success => 'S',
        NodeStatus::Failure => 'F',
        NodeStatus::Skipped => 'K',
    }
}

fn full_xml(xml: &str) -> String {
    if xml.trim_start().starts_with("<root") {
        xml.to_string()
    } else {
        format!(
            "<root BTCPP_format=\"4\" main_tree_to_execute=\"MainTree\">\n<BehaviorTree ID=\"MainTree\">\n{xml}\n</BehaviorTree>\n</root>"
        )
    }
}

/// Runs one case; `Err` describes the first mismatch.
pub fn run_case(c: &Case) -> Result<(), String> {
    let log: Log = Rc::default();
    let mut f = factory(&log);
    f.set_mode(c.mode);
    f.register_scripting_enum("RED", 1)
        .register_scripting_enum("GREEN", 2)
        .register_scripting_enum("BLUE", 3);
    let doc = match srdrone_bt::parse::parse_str(&full_xml(&c.xml)) {
        Ok(d) => d,
        Err(e) if c.expect.starts_with("BUILD") => {
            let sub = c.expect["BUILD".len()..].trim_start_matches(':');
            return if e.to_string().contains(sub) {
                Ok(())
            } else {
                Err(format!("parse error `{e}` does not contain `{sub}`"))
            };
        }
        Err(e) => return Err(format!("parse: {e}")),
    };
    let built = f.build(&doc, None);
    if let Some(want) = c.expect.strip_prefix("BUILD") {
        return match built {
            Err(e) => {
                let sub = want.trim_start_matches(':');
                if e.to_string().contains(sub) {
                    Ok(())
                } else {
                    Err(format!("build error `{e}` does not contain `{sub}`"))
                }
            }
            Ok(_) => Err("expected a build error, the tree was built".into()),
        };
    }
    let clock = ManualClock::new();
    let mut tree = built
        .map_err(|e| format!("build: {e}"))?
        .with_manual_clock(clock.clone());
    for (k, v) in &c.setup {
        let mut bb = tree.blackboard();
        let r = if let Ok(i) = v.parse::<i64>() {
            bb.set_value(k, Value::Int(i))
        } else if let Ok(d) = v.parse::<f64>() {
            bb.set_value(k, Value::Double(d))
        } else {
            bb.set_value(k, Value::Str(v.to_string()))
        };
        r.map_err(|e| format!("setup: {e}"))?;
    }
    let collector = VecCollector::new();
    tree.add_observer(Box::new(collector.clone()));
    let mut got = Vec::new();
    for (i, want) in c.expect.split_whitespace().enumerate() {
        if i > 0 {
            clock.advance(Duration::from_millis(c.dt_ms));
        }
        if want == "H" {
            tree.halt();
            got.push("H".to_string());
            continue;
        }
        let r = match c.tick {
            Tick::Exactly => tree.tick_exactly_once(),
            Tick::Once => tree.tick_once(),
        };
        match r {
            Ok(s) => got.push(letter(s).to_string()),
            Err(e) => {
                if let Some(sub) = &c.error_contains {
                    if !e.to_string().contains(sub.as_str()) {
                        return Err(format!("error `{e}` does not contain `{sub}`"));
                    }
                }
                got.push("E".into());
                if want != "E" {
                    return Err(format!(
                        "tick {}: error {e}; statuses so far {:?}",
                        i + 1,
                        got
                    ));
                }
                break;
            }
        }
    }
    let got_s = got.join(" ");
    let want_s = c.expect.split_whitespace().collect::<Vec<_>>().join(" ");
    if got_s != want_s {
        return Err(format!("statuses: expected `{want_s}`, got `{got_s}`"));
    }
    for (k, v) in &c.bb {
        match tree.blackboard().value(k) {
            Some(val) => {
                if val.to_text() != *v {
                    return Err(format!(
                        "blackboard `{k}`: expected `{v}`, got `{}` ({val:?})",
                        val.to_text()
                    ));
                }
            }
            None => return Err(format!("blackboard `{k}`: expected `{v}`, entry absent")),
        }
    }
    for k in &c.bb_absent {
        if let Some(v) = tree.blackboard().value(k) {
            return Err(format!("blackboard `{k}` should be absent, holds {v:?}"));
        }
    }
    let log = log.borrow();
    for (name, want) in &c.counts {
        let got = log.get(name).copied().unwrap_or_default();
        if got != *want {
            return Err(format!(
                "counts of `{name}`: expected {want:?}, got {got:?}"
            ));
        }
    }
    if let Some(t) = &c.trans {
        let recs = collector.records();
        let got: Vec<String> = recs
            .iter()
            .filter(|r| !r.path.contains("::"))
            .map(|r| format!("{}:{}{}", r.path, letter(r.from), letter(r.to)))
            .collect();
        let got = got.join(" ");
        let want = t.split_whitespace().collect::<Vec<_>>().join(" ");
        if got != want {
            return Err(format!("transitions: expected `{want}`, got `{got}`"));
        }
    }
    Ok(())
}

/// Runs a table; panics listing every failing case.
pub fn run_all(cases: Vec<Case>) -> usize {
    let mut failures = Vec::new();
    let n = cases.len();
    for c in &cases {
        if let Err(e) = run_case(c) {
            failures.push(format!("  {} ({:?}): {e}", c.name, c.mode));
        }
    }
    eprintln!("conformance: {n} cases");
    if !failures.is_empty() {
        panic!(
            "{} of {n} cases failed:\n{}",
            failures.len(),
            failures.join("\n")
        );
    }
    n
}
