//! Validator tests: one or more cases per diagnostic code.

mod common;

use srdrone_bt::document::Pos;
use srdrone_bt::parse::parse_str;
use srdrone_bt::validate::{
    is_valid, to_json, validate, validate_with, Code, Diagnostic, Options, Severity,
};

fn check(xml: &str) -> Vec<Diagnostic> {
    let doc = parse_str(xml).unwrap_or_else(|e| panic!("{e}"));
    validate(&doc, &common::manifest())
}

fn tree(body: &str) -> String {
    format!(
        r#"<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main">{body}</BehaviorTree></root>"#
    )
}

fn codes(d: &[Diagnostic]) -> Vec<Code> {
    d.iter().map(|d| d.code).collect()
}

fn only(d: &[Diagnostic], code: Code) -> &Diagnostic {
    let found: Vec<_> = d.iter().filter(|x| x.code == code).collect();
    assert_eq!(found.len(), 1, "expected one {code}: {d:#?}");
    found[0]
}

#[test]
fn valid_drone_tree_has_no_diagnostics() {
    let d = check(&tree(
        r#"<Sequence>
            <TakeOff takeoff_target="0;0;1.2"/>
            <FlyToCoordinates coordinates="1;1;1.5"/>
            <RetryUntilSuccessful num_attempts="3"><DetectObject object="person" position="{pos}"/></RetryUntilSuccessful>
            <FlyToCoordinates coordinates="{pos}"/>
            <Script code="done := true"/>
            <Land _onSuccess="landed := 1"/>
        </Sequence>"#,
    ));
    assert!(d.is_empty(), "{d:#?}");
    assert!(is_valid(&d));
}

#[test]
fn unknown_node_with_suggestion_and_position() {
    let xml = "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"Main\">\n  <Sequence>\n    <FlyToCoordinate coordinates=\"1;1;1\"/>\n    <SequenceStar><Land/></SequenceStar>\n  </Sequence>\n</BehaviorTree></root>";
    let d = check(xml);
    let u: Vec<_> = d.iter().filter(|x| x.code == Code::UnknownNode).collect();
    assert_eq!(u.len(), 2, "{d:#?}");
    assert_eq!(u[0].pos, Pos { line: 4, col: 5 });
    assert_eq!(
        u[0].path.as_deref(),
        Some("Main/Sequence[0]/FlyToCoordinate[0]")
    );
    assert_eq!(
        u[0].suggestion.as_deref(),
        Some("did you mean `FlyToCoordinates`?")
    );
    assert!(u[1]
        .suggestion
        .as_deref()
        .unwrap()
        .contains("SequenceWithMemory"));
    assert!(!is_valid(&d));
    let line = u[0].to_string();
    assert!(
        line.starts_with("4:5: error[unknown_node]: node `FlyToCoordinate` is not registered"),
        "{line}"
    );
}

#[test]
fn child_counts() {
    let d = check(&tree(
        r#"<Sequence>
            <Inverter/>
            <Inverter><Land/><Land/></Inverter>
            <Land><Land/></Land>
            <IfThenElse><Land/></IfThenElse>
            <TryCatch><Land/></TryCatch>
            <Switch2 variable="{v}" case_1="a" case_2="b"><Land/><Land/></Switch2>
            <Fallback><Land/></Fallback>
        </Sequence>"#,
    ));
    assert_eq!(codes(&d), vec![Code::ChildCount; 6], "{d:#?}");
    assert!(d[0].message.contains("exactly 1"));
    assert!(d[3].message.contains("2 to 3"));
    assert!(d[5].message.contains("exactly 3"));
    let d = check(&tree("<Sequence/>"));
    assert_eq!(codes(&d), vec![Code::ChildCount]);
}

#[test]
fn unknown_and_missing_ports() {
    let d = check(&tree(
        r#"<Sequence><FlyToCoordinates coordinate="1;1;1"/><Land _description="x" x.y="1" speed="2"/></Sequence>"#,
    ));
    let u = d
        .iter()
        .filter(|x| x.code == Code::UnknownPort)
        .collect::<Vec<_>>();
    assert_eq!(u.len(), 2, "{d:#?}");
    assert_eq!(u[0].attribute.as_deref(), Some("coordinate"));
    assert_eq!(
        u[0].message,
        "port `coordinate` is not declared by `FlyToCoordinates`"
    );
    assert_eq!(
        u[0].suggestion.as_deref(),
        Some("did you mean `coordinates`? declared: `coordinates`")
    );
    assert_eq!(u[1].suggestion.as_deref(), Some("declared: none"));
    let m = only(&d, Code::MissingPort);
    assert_eq!(m.attribute.as_deref(), Some("coordinates"));
    assert_eq!(
        m.suggestion.as_deref(),
        Some("rename `coordinate` to `coordinates`")
    );
    let ign = only(&d, Code::IgnoredAttribute);
    assert_eq!(ign.severity, Severity::Warning);
    // Ports with defaults are not required; outputs never are.
    let d = check(&tree(
        r#"<Sequence><BatteryAbove percent="20"/><DetectObject object="x"/></Sequence>"#,
    ));
    assert!(d.is_empty(), "{d:#?}");
}

#[test]
fn literals_types_formats_and_ranges() {
    let d = check(&tree(
        r#"<Sequence>
            <FlyToCoordinates coordinates="1;1"/>
            <FlyToCoordinates coordinates="1;x;1"/>
            <FlyToCoordinates coordinates="1;1;99"/>
            <BatteryAbove percent="12abc"/>
            <BatteryAbove percent="20" strict="yes"/>
            <MoveLeft distance="11"/>
            <MoveLeft distance="2.5"/>
            <Repeat num_cycles="3000000000"><Land/></Repeat>
            <Precondition if="a" else="MAYBE"><Land/></Precondition>
            <Sleep msec="-1"/>
            <DetectObject object="x" position="here"/>
            <FlyToCoordinates coordinates="{}"/>
        </Sequence>"#,
    ));
    let c = codes(&d);
    assert_eq!(
        c,
        vec![
            Code::BadLiteral,
            Code::BadLiteral,
            Code::OutOfRange,
            Code::BadLiteral,
            Code::BadLiteral,
            Code::OutOfRange,
            Code::BadLiteral,
            Code::BadLiteral,
            Code::BadLiteral,
            Code::OutputLiteral,
            Code::BadPortReference,
        ],
        "{d:#?}"
    );
    assert!(
        d[0].message.contains("format `x;y;z` needs 3"),
        "{}",
        d[0].message
    );
    assert!(d[1].message.contains("component `y`"), "{}", d[1].message);
    assert!(
        d[2].message
            .contains("component `z` = 99 is outside the allowed range [-50, 50] m"),
        "{}",
        d[2].message
    );
    assert_eq!(
        d[9].suggestion.as_deref(),
        Some("write position=\"{here}\"")
    );
}

#[test]
fn blackboard_type_conflicts_across_subtrees() {
    let xml = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
      <BehaviorTree ID="Main">
        <Sequence>
          <ReadBattery level="{battery}"/>
          <ReadName out="{battery}"/>
          <SubTree ID="Sub" lvl="{battery2}"/>
          <ReadBattery level="{battery2}"/>
          <SubTree ID="Auto" _autoremap="true"/>
          <DetectObject object="x" position="{@where}"/>
        </Sequence>
      </BehaviorTree>
      <BehaviorTree ID="Sub"><MoveLeft distance="{lvl}"/></BehaviorTree>
      <BehaviorTree ID="Auto"><Sequence><SayText text="{battery}"/><ReadBattery level="{_private}"/><BatteryAbove percent="{where}"/></Sequence></BehaviorTree>
    </root>"#;
    let d = check(xml);
    let bb: Vec<_> = d
        .iter()
        .filter(|x| x.code == Code::BlackboardTypeConflict)
        .collect();
    // battery: int vs double (numeric: warning); battery2 -> Sub.lvl: int vs double (warning);
    // battery via autoremap: string vs int (warning). `@where` is the root key, not `where`.
    assert_eq!(bb.len(), 3, "{d:#?}");
    assert!(bb.iter().all(|x| x.severity == Severity::Warning));
    let strong = r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>
        <DetectObject object="x" position="{p}"/><BatteryAbove percent="{p}"/></Sequence></BehaviorTree></root>"#;
    let d = check(strong);
    let c = only(&d, Code::BlackboardTypeConflict);
    assert_eq!(c.severity, Severity::Error);
    assert!(c.message.contains("Position3D"), "{}", c.message);
    assert!(c.message.contains("int"), "{}", c.message);
}

#[test]
fn subtrees() {
    let xml = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
      <BehaviorTree ID="Main">
        <Sequence>
          <SubTree ID="Lnd"/>
          <SubTree ID="Go" goal="{g}" extra="{e}"/>
          <SubTree ID="Go" name="same" goal="1;2;3"/>
          <SubTree ID="Go" name="same" _autoremap="maybe"/>
        </Sequence>
      </BehaviorTree>
      <BehaviorTree ID="Go"><Sequence><FlyToCoordinates coordinates="{goal}"/><SayText text="{speed}"/></Sequence></BehaviorTree>
      <BehaviorTree ID="Land"><Land/></BehaviorTree>
      <TreeNodesModel>
        <SubTree ID="Go"><input_port name="goal" type="Position3D"/><input_port name="speed" type="double"/></SubTree>
      </TreeNodesModel>
    </root>"#;
    let d = check(xml);
    let u = only(&d, Code::UnknownSubtree);
    assert_eq!(u.suggestion.as_deref(), Some("did you mean `Land`?"));
    let und = only(&d, Code::SubtreePortUndeclared);
    assert_eq!(und.attribute.as_deref(), Some("extra"));
    assert_eq!(
        only(&d, Code::SubtreePortUnused).attribute.as_deref(),
        Some("extra")
    );
    let missing: Vec<_> = d
        .iter()
        .filter(|x| x.code == Code::SubtreePortMissing)
        .collect();
    // speed on all three; goal on the `_autoremap="maybe"` one (not true).
    assert_eq!(missing.len(), 4, "{d:#?}");
    only(&d, Code::BadLiteral);
    only(&d, Code::DuplicateSubtreePath);
}

#[test]
fn recursion() {
    let xml = r#"<root BTCPP_format="4" main_tree_to_execute="A">
      <BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>
      <BehaviorTree ID="B"><Sequence><SubTree ID="A"/><SubTree ID="AB"/></Sequence></BehaviorTree>
      <BehaviorTree ID="AB"><Land/></BehaviorTree>
      <BehaviorTree ID="Self"><SubTree ID="Self"/></BehaviorTree>
    </root>"#;
    let d = check(xml);
    let r: Vec<_> = d
        .iter()
        .filter(|x| x.code == Code::RecursiveSubtree)
        .collect();
    assert_eq!(r.len(), 3, "{d:#?}");
    assert_eq!(r[0].message, "recursive SubTree: A -> B -> A");
    // Substring IDs are not recursion.
    assert!(!r.iter().any(|x| x.message.contains("AB")));
    // A long acyclic chain beyond 256.
    let mut s = String::from(r#"<root BTCPP_format="4" main_tree_to_execute="T0">"#);
    for i in 0..300 {
        s.push_str(&format!(
            r#"<BehaviorTree ID="T{i}"><SubTree ID="T{}"/></BehaviorTree>"#,
            i + 1
        ));
    }
    s.push_str(r#"<BehaviorTree ID="T300"><Land/></BehaviorTree></root>"#);
    let d = check(&s);
    only(&d, Code::SubtreeTooDeep);
}

#[test]
fn names_and_document_rules() {
    let xml = r#"<root><BehaviorTree ID="Land"><Sequence><Action ID="Bad.Name"/><SubTree ID="Root"/></Sequence></BehaviorTree><BehaviorTree ID="Root"><Land/></BehaviorTree></root>"#;
    let d = check(xml);
    only(&d, Code::MissingFormat);
    only(&d, Code::AmbiguousMainTree);
    only(&d, Code::TreeShadowsNode);
    assert!(d
        .iter()
        .any(|x| x.code == Code::BadName && x.message.contains("Bad.Name")));
    assert!(d.iter().any(|x| x.code == Code::ReservedName));
    let d = check(
        r#"<root BTCPP_format="4" main_tree_to_execute="Mian"><BehaviorTree ID="Main"><Land/></BehaviorTree></root>"#,
    );
    assert_eq!(
        only(&d, Code::UnknownMainTree).suggestion.as_deref(),
        Some("did you mean `Main`?")
    );
}

#[test]
fn form_mismatch_and_empty_scripts() {
    let d = check(&tree(
        r#"<Sequence><Action ID="Sequence"><Land/></Action><Script code=" ; "/><Land _skipIf=""/></Sequence>"#,
    ));
    only(&d, Code::FormMismatch);
    let e: Vec<_> = d.iter().filter(|x| x.code == Code::EmptyScript).collect();
    assert_eq!(e.len(), 2, "{d:#?}");
}

#[test]
fn document_models_are_trusted_only_on_request() {
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Spin turns="x"/></BehaviorTree>
      <TreeNodesModel><Action ID="Spin"><input_port name="turns" type="int"/></Action></TreeNodesModel></root>"#;
    let doc = parse_str(xml).unwrap();
    let m = common::manifest();
    assert_eq!(codes(&validate(&doc, &m)), vec![Code::UnknownNode]);
    let d = validate_with(&doc, &m, &Options::trusting_document_models(true));
    assert_eq!(codes(&d), vec![Code::BadLiteral]);
}

#[test]
fn json_form() {
    let d = check(&tree(r#"<Sequence><Lnd/></Sequence>"#));
    let j = to_json(&d);
    assert_eq!(j["success"], false);
    assert_eq!(j["errors"], 1);
    assert_eq!(j["diagnostics"][0]["code"], "unknown_node");
    assert_eq!(j["diagnostics"][0]["pos"]["line"], 1);
    assert_eq!(j["diagnostics"][0]["path"], "Main/Sequence[0]/Lnd[0]");
    assert_eq!(j["diagnostics"][0]["suggestion"], "did you mean `Land`?");
    let back: Vec<Diagnostic> = serde_json::from_value(j["diagnostics"].clone()).unwrap();
    assert_eq!(back, d);
}

#[test]
fn script_syntax() {
    let d = check(&tree(
        r#"<Sequence><Script code="x := "/><ScriptCondition code="a == 'open"/><Land _skipIf="done ==="/><Script code="a := 1 b := 2"/><Script code="{from_blackboard}"/><Script code="a := 1; b := a * 2"/></Sequence>"#,
    ));
    let errs: Vec<_> = d
        .iter()
        .filter(|x| x.code == Code::ScriptSyntax && x.is_error())
        .collect();
    assert_eq!(errs.len(), 3, "{d:#?}");
    assert_eq!(errs[0].attribute.as_deref(), Some("code"));
    assert!(errs[0].pos.col > 1);
    let warns: Vec<_> = d
        .iter()
        .filter(|x| x.code == Code::ScriptSyntax && !x.is_error())
        .collect();
    assert_eq!(warns.len(), 1, "{d:#?}");
    assert_eq!(d.len(), 4, "{d:#?}");
}

#[test]
fn real_builtin_manifest() {
    let m = srdrone_bt::Factory::new().manifest();
    let xml = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
      <BehaviorTree ID="Main">
        <Sequence>
          <Script code="count := 0"/>
          <Repeat num_cycles="3"><Script code="count += 1"/></Repeat>
          <Parallel success_count="1" failure_count="1"><Sleep msec="5"/><AlwaysSuccess/></Parallel>
          <Timeout msec="100"><Delay delay_msec="10"><AlwaysSuccess/></Delay></Timeout>
          <IfThenElse><ScriptCondition code="count == 3"/><AlwaysSuccess/><AlwaysFailure/></IfThenElse>
          <Switch2 variable="{count}" case_1="1" case_2="3"><AlwaysFailure/><AlwaysSuccess/><AlwaysFailure/></Switch2>
          <Precondition if="count > 1" else="FAILURE"><SetBlackboard value="42" output_key="answer"/></Precondition>
          <SubTree ID="Sub" _autoremap="true"/>
        </Sequence>
      </BehaviorTree>
      <BehaviorTree ID="Sub"><ForceSuccess><RetryUntilSuccessful num_attempts="2"><AlwaysFailure/></RetryUntilSuccessful></ForceSuccess></BehaviorTree>
    </root>"#;
    let doc = parse_str(xml).unwrap();
    let d = validate(&doc, &m);
    assert!(d.is_empty(), "{d:#?}");
    // The tree the validator accepts also builds.
    srdrone_bt::Factory::new().build(&doc, None).unwrap();
    let bad = parse_str(&tree(r#"<Sequence><Sleep msec="-5"/><Repeat num_cycles="x"><AlwaysSuccess/></Repeat><Parallel success_count="1.5"><AlwaysSuccess/></Parallel></Sequence>"#)).unwrap();
    let d = validate(&bad, &m);
    assert_eq!(codes(&d), vec![Code::BadLiteral; 3], "{d:#?}");
}
