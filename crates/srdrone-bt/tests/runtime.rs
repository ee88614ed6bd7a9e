//! Runtime API tests outside the conformance tables: registry contents,
//! manifest, paths, observers, JSON output, run options, errors.

use std::time::Duration;

use srdrone_bt::*;

const BUILTINS: [&str; 42] = [
    "Sequence",
    "AsyncSequence",
    "SequenceWithMemory",
    "Fallback",
    "AsyncFallback",
    "ReactiveSequence",
    "ReactiveFallback",
    "Parallel",
    "ParallelAll",
    "IfThenElse",
    "WhileDoElse",
    "TryCatch",
    "Switch2",
    "Switch3",
    "Switch4",
    "Switch5",
    "Switch6",
    "Inverter",
    "ForceSuccess",
    "ForceFailure",
    "Repeat",
    "RetryUntilSuccessful",
    "KeepRunningUntilFailure",
    "Delay",
    "Timeout",
    "RunOnce",
    "Precondition",
    "SubTree",
    "LoopInt",
    "LoopBool",
    "LoopDouble",
    "LoopString",
    "SkipUnlessUpdated",
    "WaitValueUpdate",
    "AlwaysSuccess",
    "AlwaysFailure",
    "Script",
    "SetBlackboard",
    "UnsetBlackboard",
    "Sleep",
    "WasEntryUpdated",
    "ScriptCondition",
];

#[test]
fn registry_matches_the_spec_list() {
    let m = Factory::new().manifest();
    let ids: Vec<&str> = m.nodes.iter().map(|n| n.id.as_str()).collect();
    assert_eq!(ids, BUILTINS);
    assert!(m
        .nodes
        .iter()
        .all(|n| n.builtin && !n.description.is_empty()));
    let kind = |id: &str| m.node(id).unwrap().kind;
    assert_eq!(kind("Sequence"), NodeKind::Control);
    assert_eq!(kind("Repeat"), NodeKind::Decorator);
    assert_eq!(kind("SubTree"), NodeKind::SubTree);
    assert_eq!(kind("Script"), NodeKind::Action);
    assert_eq!(kind("ScriptCondition"), NodeKind::Condition);
    assert_eq!(kind("WasEntryUpdated"), NodeKind::Condition);
    let delay = m.node("Delay").unwrap().port("delay_msec").unwrap();
    assert_eq!(delay.unit.as_deref(), Some("ms"));
    assert_eq!(delay.type_name, "unsigned int");
    assert_eq!(
        m.node("Parallel")
            .unwrap()
            .port("success_count")
            .unwrap()
            .default
            .as_deref(),
        Some("-1")
    );
    for n in &m.nodes {
        for p in &n.ports {
            assert!(
                !p.description.is_empty(),
                "{}.{} has no description",
                n.id,
                p.name
            );
        }
    }
}

#[test]
fn application_models_in_the_manifest() {
    let mut f = Factory::new();
    f.register_simple_action(
        NodeDecl::action("TakeOff").description("Take off").port(
            PortDecl::input::<f64>("height")
                .unit("m")
                .range(0.2, 3.0)
                .default_value("1.0")
                .description("Target height"),
        ),
        |_| Ok(NodeStatus::Success),
    );
    let m = f.manifest();
    let t = m.node("TakeOff").unwrap();
    assert!(!t.builtin);
    assert_eq!(t.kind, NodeKind::Action);
    assert_eq!(t.ports[0].type_name, "double");
    assert_eq!(t.ports[0].range, Some((0.2, 3.0)));
    assert_eq!(m.application_nodes().count(), 1);
    // a plain NodeModel (e.g. from JSON) also registers, with built-in type checks
    let model: NodeModel = serde_json::from_value(serde_json::json!({
        "id": "Hover", "kind": "action",
        "ports": [{"name": "seconds", "direction": "input", "type_name": "double"}]
    }))
    .unwrap();
    f.register_simple_action(model, |_| Ok(NodeStatus::Success));
    let bad = f
        .build_from_text(r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Hover seconds="abc"/></BehaviorTree></root>"#)
        .unwrap_err();
    assert!(bad.to_string().contains("seconds"), "{bad}");
}

#[test]
fn paths_uids_and_definition_paths() {
    let xml = r#"<root BTCPP_format="4" main_tree_to_execute="MainTree">
      <BehaviorTree ID="MainTree">
        <Sequence>
          <AlwaysSuccess name="first"/>
          <SubTree ID="Search" name="search"/>
          <SubTree ID="Search"/>
        </Sequence>
      </BehaviorTree>
      <BehaviorTree ID="Search"><Fallback><AlwaysFailure/><AlwaysSuccess/></Fallback></BehaviorTree>
    </root>"#;
    let tree = Factory::new().build_from_text(xml).unwrap();
    let nodes = tree.nodes();
    let got: Vec<(u32, &str, &str)> = nodes
        .iter()
        .map(|n| (n.uid.0, n.path, n.def_path))
        .collect();
    assert_eq!(
        got,
        vec![
            (1, "Sequence::1", "MainTree/Sequence[0]"),
            (2, "first", "MainTree/Sequence[0]/AlwaysSuccess[0]"),
            (3, "search", "MainTree/Sequence[0]/SubTree[1]"),
            (4, "search/Fallback::4", "Search/Fallback[0]"),
            (
                5,
                "search/AlwaysFailure::5",
                "Search/Fallback[0]/AlwaysFailure[0]"
            ),
            (
                6,
                "search/AlwaysSuccess::6",
                "Search/Fallback[0]/AlwaysSuccess[1]"
            ),
            (7, "Search::7", "MainTree/Sequence[0]/SubTree[2]"),
            (8, "Search::7/Fallback::8", "Search/Fallback[0]"),
            (
                9,
                "Search::7/AlwaysFailure::9",
                "Search/Fallback[0]/AlwaysFailure[0]"
            ),
            (
                10,
                "Search::7/AlwaysSuccess::10",
                "Search/Fallback[0]/AlwaysSuccess[1]"
            ),
        ]
    );
    assert_eq!(nodes[1].name, "first");
    assert_eq!(nodes[3].name, "Fallback");
    assert_eq!(nodes[6].name, "Search");
    assert_eq!(nodes[2].id, "SubTree");
}

#[test]
fn json_lines_trace_and_blackboard_dump() {
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="T">
      <Sequence name="main"><Script code="a := 1; b := 'x'; c := 2.5"/><Sleep name="wait" msec="20"/></Sequence>
    </BehaviorTree></root>"#;
    let mut tree = Factory::new().build_from_text(xml).unwrap();
    let buf = std::rc::Rc::new(std::cell::RefCell::new(JsonLinesWriter::new(Vec::new())));
    tree.add_observer(Box::new(buf.clone()));
    let mut lines = Vec::new();
    let summary = tree
        .run(
            &RunOptions {
                mode: TickMode::ExactlyOnce,
                max_ticks: 10,
                period: Duration::from_millis(10),
            },
            |n, s| lines.push(format!("tick {n}: {s}")),
        )
        .unwrap();
    assert_eq!(
        lines,
        vec!["tick 1: RUNNING", "tick 2: RUNNING", "tick 3: SUCCESS"]
    );
    assert_eq!(summary.status, NodeStatus::Success);
    assert_eq!(summary.ticks, 3);
    assert_eq!(summary.time, Duration::from_millis(20));
    assert!(summary.finished);
    let dump = tree.blackboard_json();
    assert_eq!(dump, serde_json::json!({"a": 1, "b": "x", "c": 2.5}));
    drop(tree);
    let w = std::rc::Rc::try_unwrap(buf).ok().unwrap().into_inner();
    let out = String::from_utf8(w.into_inner().unwrap()).unwrap();
    let recs: Vec<TransitionRecord> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(recs[0].path, "main");
    assert_eq!(
        (recs[0].from, recs[0].to),
        (NodeStatus::Idle, NodeStatus::Running)
    );
    let last = recs.last().unwrap();
    assert_eq!(
        (last.path.as_str(), last.to, last.time_us),
        ("main", NodeStatus::Idle, 20_000)
    );
    assert!(recs
        .iter()
        .any(|r| r.path == "wait" && r.to == NodeStatus::Success));
}

#[test]
fn run_modes_and_max_ticks() {
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Repeat num_cycles="3"><AlwaysSuccess/></Repeat></BehaviorTree></root>"#;
    let f = Factory::new();
    let count = |mode| {
        let mut t = f.build_from_text(xml).unwrap();
        let mut n = 0;
        let s = t
            .run(
                &RunOptions {
                    mode,
                    max_ticks: 100,
                    period: Duration::from_millis(5),
                },
                |_, _| n += 1,
            )
            .unwrap();
        (n, s.time)
    };
    // every root tick is reported; once/while-running re-tick at once after a wake-up
    assert_eq!(count(TickMode::ExactlyOnce), (3, Duration::from_millis(10)));
    assert_eq!(count(TickMode::Once), (3, Duration::ZERO));
    assert_eq!(count(TickMode::WhileRunning), (3, Duration::ZERO));
    let mut t = f
        .build_from_text(r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Sleep msec="1000"/></BehaviorTree></root>"#)
        .unwrap();
    let s = t
        .run(
            &RunOptions {
                mode: TickMode::ExactlyOnce,
                max_ticks: 4,
                period: Duration::from_millis(1),
            },
            |_, _| {},
        )
        .unwrap();
    assert_eq!(
        (s.ticks, s.finished, s.status),
        (4, false, NodeStatus::Running)
    );
}

#[test]
fn tick_errors_name_the_innermost_node() {
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Sequence><Inverter><Script name="bad" code="x := missing + 1"/></Inverter></Sequence></BehaviorTree></root>"#;
    let mut tree = Factory::new().build_from_text(xml).unwrap();
    let e = tree.tick_once().unwrap_err();
    assert_eq!(e.node, "bad");
    assert_eq!(e.id, "Script");
    assert_eq!(e.uid, 3);
    assert!(e.to_string().contains("missing"));
}

#[test]
fn port_errors_name_node_and_port() {
    let mut f = Factory::new();
    f.register_simple_action(
        NodeDecl::action("Need").port(PortDecl::input::<i32>("n")),
        |ctx| {
            ctx.get_input::<i32>("n")?;
            Ok(NodeStatus::Success)
        },
    );
    let mut t = f
        .build_from_text(r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Need name="need"/></BehaviorTree></root>"#)
        .unwrap();
    let e = t.tick_once().unwrap_err();
    match &e.error {
        NodeError::Port(p) => assert_eq!(
            **p,
            PortError::Missing {
                node: "need".into(),
                port: "n".into()
            }
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn build_errors_carry_position_and_path() {
    let xml = "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"T\">\n  <Sequence>\n    <Fly/>\n  </Sequence>\n</BehaviorTree>\n</root>";
    let doc = parse::parse_str(xml).unwrap();
    let e = Factory::new().build(&doc, None).unwrap_err();
    assert_eq!(e.path, "T/Sequence[0]/Fly[0]");
    assert_eq!(e.pos.line, 4);
    assert!(matches!(*e.kind, BuildErrorKind::UnknownNode { .. }));
}

#[test]
fn warnings_and_modes() {
    let f = Factory::new();
    let t = f
        .build_from_text(r#"<root><BehaviorTree ID="T"><AlwaysSuccess/></BehaviorTree></root>"#)
        .unwrap();
    assert!(t.warnings().iter().any(|w| w.contains("BTCPP_format")));
    assert_eq!(t.mode(), Mode::Strict);
    assert_eq!("compat".parse::<Mode>().unwrap(), Mode::Compat);
    assert!("fast".parse::<Mode>().is_err());
}

#[test]
fn script_parse_api_reports_positions() {
    let e = script::parse("a := 1;\nb := (2 + ").unwrap_err();
    assert_eq!((e.line, e.col), (2, 11));
    let ast = script::parse("x := y + 1").unwrap();
    assert_eq!(ast.variables(), vec![("x", true), ("y", false)]);
    assert!(script::parse_with("a := 1 b := 2", script::Dialect::Compat).is_ok());
    assert!(script::parse_with("a := 1 b := 2", script::Dialect::Strict).is_err());
}

#[test]
fn script_parser_never_panics_on_garbage() {
    // a small deterministic fuzz: every byte string of a mixed alphabet
    let alphabet: &[u8] = b"ab1 .+-*/=:;?()'&|!~<>@_x0e";
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    for _ in 0..20_000 {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let len = (seed % 24) as usize;
        let s: String = (0..len)
            .map(|i| alphabet[((seed >> (i % 8 * 8)) as usize + i * 7) % alphabet.len()] as char)
            .collect();
        let _ = script::parse(&s);
        let _ = script::parse_with(&s, script::Dialect::Compat);
    }
}

#[test]
fn deep_xml_within_limits_builds_and_ticks() {
    let depth = 200;
    let mut xml = String::from(r#"<root BTCPP_format="4"><BehaviorTree ID="T">"#);
    for _ in 0..depth {
        xml.push_str("<Inverter>");
    }
    xml.push_str("<AlwaysSuccess/>");
    for _ in 0..depth {
        xml.push_str("</Inverter>");
    }
    xml.push_str("</BehaviorTree></root>");
    let mut t = Factory::new().build_from_text(&xml).unwrap();
    assert_eq!(t.tick_once().unwrap(), NodeStatus::Success);
}

#[test]
fn substituting_a_builtin_with_a_test_double() {
    let mut f = Factory::new();
    f.register_simple_action(NodeDecl::action("AlwaysSuccess"), |_| {
        Ok(NodeStatus::Failure)
    });
    let mut t = f
        .build_from_text(
            r#"<root BTCPP_format="4"><BehaviorTree ID="T"><AlwaysSuccess/></BehaviorTree></root>"#,
        )
        .unwrap();
    assert_eq!(t.tick_once().unwrap(), NodeStatus::Failure);
}

#[test]
fn channel_collector_receives_transitions() {
    let (tx, rx) = std::sync::mpsc::channel();
    let mut t = Factory::new()
        .build_from_text(r#"<root BTCPP_format="4"><BehaviorTree ID="T"><AlwaysSuccess name="ok"/></BehaviorTree></root>"#)
        .unwrap();
    t.add_observer(Box::new(ChannelCollector::new(tx)));
    t.tick_once().unwrap();
    let recs: Vec<TransitionRecord> = rx.try_iter().collect();
    assert_eq!(recs.len(), 2);
    assert_eq!(
        (recs[0].to, recs[1].to),
        (NodeStatus::Success, NodeStatus::Idle)
    );
}
