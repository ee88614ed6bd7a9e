//! Parser tests: forms, formats, includes, models, limits and errors.

use std::path::Path;

use srdrone_bt::document::{ElementForm, ExplicitKind, Pos};
use srdrone_bt::manifest::{NodeKind, PortDirection};
use srdrone_bt::parse::{parse_file, parse_fragment, parse_str, ParseErrorKind, MAX_DEPTH};

const DRONE: &str = r#"<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <!-- the mission -->
  <BehaviorTree ID="MainTree">
    <Sequence name="mission">
      <!-- step 1: take off -->
      <TakeOff takeoff_target="0;0;1.2"/>
      <Action ID="FlyToCoordinates" coordinates="1;1;1.5" name="fly"/>
      <RetryUntilSuccessful num_attempts="3">
        <Condition ID="Detect" object="person &amp; car"/>
      </RetryUntilSuccessful>
      <SubTree ID="Land" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Land">
    <Land/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="TakeOff">
      <input_port name="takeoff_target" type="Position3D" format="x;y;z" range="-10;10" unit="m">Where to go</input_port>
    </Action>
    <Condition ID="Detect"><input_port name="object" type="std::string"/><output_port name="where"/></Condition>
  </TreeNodesModel>
</root>"#;

#[test]
fn parses_forms_comments_and_models() {
    let doc = parse_str(DRONE).unwrap();
    assert_eq!(doc.format.as_deref(), Some("4"));
    assert_eq!(doc.main_tree.as_deref(), Some("MainTree"));
    assert_eq!(doc.main_tree_id(), Some("MainTree"));
    assert_eq!(doc.trees.len(), 2);
    let main = &doc.trees[0];
    assert_eq!(main.comments, vec!["the mission".to_string()]);
    assert_eq!(main.pos, Pos { line: 4, col: 3 });
    let seq = &main.root;
    assert_eq!(seq.id, "Sequence");
    assert_eq!(seq.form, ElementForm::Compact);
    assert_eq!(seq.attr("name"), Some("mission"));
    assert_eq!(seq.children.len(), 4);
    let take_off = &seq.children[0];
    assert_eq!(take_off.comments, vec!["step 1: take off".to_string()]);
    assert_eq!(take_off.attr("takeoff_target"), Some("0;0;1.2"));
    assert_eq!(take_off.pos, Pos { line: 7, col: 7 });
    assert_eq!(take_off.attrs[0].pos, Pos { line: 7, col: 32 });
    let fly = &seq.children[1];
    assert_eq!(fly.id, "FlyToCoordinates");
    assert_eq!(fly.form, ElementForm::Explicit(ExplicitKind::Action));
    assert!(fly.attr("ID").is_none(), "explicit ID is not an attribute");
    let det = &seq.children[2].children[0];
    assert_eq!(det.form, ElementForm::Explicit(ExplicitKind::Condition));
    assert_eq!(det.attr("object"), Some("person & car"));
    let sub = &seq.children[3];
    assert_eq!(sub.id, "SubTree");
    assert_eq!(sub.subtree_target(), Some("Land"));
    assert_eq!(doc.models.len(), 2);
    let m = &doc.models[0];
    assert_eq!((m.id.as_str(), m.kind), ("TakeOff", NodeKind::Action));
    let p = &m.ports[0];
    assert_eq!(p.type_name, "Position3D");
    assert_eq!(p.description, "Where to go");
    assert_eq!(p.range, Some((-10.0, 10.0)));
    assert_eq!(p.format.as_deref(), Some("x;y;z"));
    assert_eq!(p.unit.as_deref(), Some("m"));
    assert_eq!(doc.models[1].ports[1].direction, PortDirection::Output);
}

#[test]
fn v3_names_are_mapped() {
    let xml = r#"<root BTCPP_format="3">
      <BehaviorTree ID="A">
        <SequenceStar>
          <Parallel success_threshold="2" failure_threshold="1"><AlwaysSuccess/><AlwaysSuccess/></Parallel>
          <SubTreePlus ID="B" __autoremap="1" x="{y}"/>
          <SubTree ID="B" goal="move_goal" __shared_blackboard="true"/>
          <RetryUntilSuccesful num_attempts="2"><AlwaysFailure/></RetryUntilSuccesful>
        </SequenceStar>
      </BehaviorTree>
      <BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree>
    </root>"#;
    let doc = parse_str(xml).unwrap();
    let r = &doc.trees[0].root;
    assert_eq!(r.id, "SequenceWithMemory");
    let par = &r.children[0];
    assert_eq!(par.attr("success_count"), Some("2"));
    assert_eq!(par.attr("failure_count"), Some("1"));
    assert!(par.attr("success_threshold").is_none());
    let plus = &r.children[1];
    assert_eq!(plus.id, "SubTree");
    assert_eq!(plus.attr("_autoremap"), Some("1"));
    assert_eq!(plus.attr("x"), Some("{y}"));
    let old = &r.children[2];
    assert_eq!(old.attr("goal"), Some("{move_goal}"));
    assert_eq!(old.attr("_autoremap"), Some("true"));
    assert_eq!(old.attr("ID"), Some("B"));
    assert_eq!(r.children[3].id, "RetryUntilSuccessful");
    // v4 documents are not mapped.
    let v4 = parse_str(&xml.replace("\"3\"", "\"4\"")).unwrap();
    assert_eq!(v4.trees[0].root.id, "SequenceStar");
}

#[test]
fn lone_tree_without_id_gets_default() {
    let doc =
        parse_str(r#"<root BTCPP_format="4"><BehaviorTree><AlwaysSuccess/></BehaviorTree></root>"#)
            .unwrap();
    assert_eq!(doc.trees[0].id, "MainTree");
    assert_eq!(doc.main_tree_id(), Some("MainTree"));
    let err = parse_str(r#"<root><BehaviorTree><AlwaysSuccess/></BehaviorTree><BehaviorTree ID="X"><AlwaysSuccess/></BehaviorTree></root>"#).unwrap_err();
    assert_eq!(err.kind, ParseErrorKind::MissingAttribute);
}

fn err(xml: &str) -> srdrone_bt::parse::ParseError {
    parse_str(xml).unwrap_err()
}

#[test]
fn structural_errors_have_kinds_and_positions() {
    let e = err("<tree/>");
    assert_eq!(e.kind, ParseErrorKind::NotRoot);
    assert_eq!(e.pos, Pos { line: 1, col: 1 });
    let e = err("<root>\n  <BehaviorTree ID=\"A\">\n    <Sequence>\n  </BehaviorTree></root>");
    assert_eq!(e.kind, ParseErrorKind::Xml);
    assert!(e.pos.line >= 3, "{e}");
    let e = err(r#"<root><BehaviorTree ID="A"/></root>"#);
    assert_eq!(e.kind, ParseErrorKind::TreeChildCount);
    let e = err(r#"<root><BehaviorTree ID="A"><A/><B/></BehaviorTree></root>"#);
    assert_eq!(e.kind, ParseErrorKind::TreeChildCount);
    let e = err(r#"<root BTCPP_format="5"><BehaviorTree ID="A"><A/></BehaviorTree></root>"#);
    assert_eq!(e.kind, ParseErrorKind::UnsupportedFormat);
    assert_eq!(e.pos, Pos { line: 1, col: 21 });
    let e = err("<root>\n<BehaviorTree ID=\"A\">\n<Action name=\"x\"/></BehaviorTree></root>");
    assert_eq!(e.kind, ParseErrorKind::MissingAttribute);
    assert_eq!(e.pos, Pos { line: 3, col: 1 });
    assert!(e.to_string().starts_with("3:1: "), "{e}");
    let e = err(
        r#"<root><BehaviorTree ID="A"><X/></BehaviorTree><BehaviorTree ID="A"><X/></BehaviorTree></root>"#,
    );
    assert_eq!(e.kind, ParseErrorKind::DuplicateTree);
    let e = err(r#"<root><TreeNodesModel/><TreeNodesModel/></root>"#);
    assert_eq!(e.kind, ParseErrorKind::DuplicateModels);
    let e = err(r#"<root><TreeNodesModel><Action/></TreeNodesModel></root>"#);
    assert_eq!(e.kind, ParseErrorKind::BadModel);
    let e = err(r#"<root><TreeNodeModel/></root>"#);
    assert_eq!(e.kind, ParseErrorKind::UnexpectedElement);
    let e = err(r#"<root><include/></root>"#);
    assert_eq!(e.kind, ParseErrorKind::MissingAttribute);
    assert_eq!(err("").kind, ParseErrorKind::Xml);
    assert_eq!(err("<!DOCTYPE root><root/>").kind, ParseErrorKind::Xml);
}

#[test]
fn depth_limit() {
    let mk = |n: usize| {
        let mut s = String::from(r#"<root><BehaviorTree ID="A">"#);
        for _ in 0..n {
            s.push_str("<Inverter>");
        }
        s.push_str("<AlwaysSuccess/>");
        for _ in 0..n {
            s.push_str("</Inverter>");
        }
        s.push_str("</BehaviorTree></root>");
        s
    };
    assert!(parse_str(&mk(MAX_DEPTH - 1)).is_ok());
    assert_eq!(
        parse_str(&mk(MAX_DEPTH)).unwrap_err().kind,
        ParseErrorKind::TooDeep
    );
    // Far deeper than any stack could recurse: still a typed error.
    assert_eq!(
        parse_str(&mk(200_000)).unwrap_err().kind,
        ParseErrorKind::TooDeep
    );
}

#[test]
fn fragments() {
    let n =
        parse_fragment(r#"<RetryUntilSuccessful num_attempts="5"><Land/></RetryUntilSuccessful>"#)
            .unwrap();
    assert_eq!(n.id, "RetryUntilSuccessful");
    assert_eq!(n.children[0].id, "Land");
    assert!(parse_fragment("<a>").is_err());
}

#[test]
fn includes_resolve_relative_and_detect_cycles() {
    let dir = tempdir();
    let sub = dir.join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(
        dir.join("main.xml"),
        r#"<root BTCPP_format="4" main_tree_to_execute="Main"><include path="sub/a.xml"/>
        <BehaviorTree ID="Main"><SubTree ID="A"/></BehaviorTree></root>"#,
    )
    .unwrap();
    std::fs::write(
        sub.join("a.xml"),
        r#"<root BTCPP_format="4"><include path="b.xml"/><BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree></root>"#,
    )
    .unwrap();
    std::fs::write(
        sub.join("b.xml"),
        r#"<root BTCPP_format="4"><BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree></root>"#,
    )
    .unwrap();
    let doc = parse_file(&dir.join("main.xml")).unwrap();
    let ids: Vec<_> = doc.trees.iter().map(|t| t.id.as_str()).collect();
    assert_eq!(ids, ["B", "A", "Main"]);
    assert_eq!(doc.includes, vec!["sub/a.xml".to_string()]);
    assert!(doc.trees[0].source.as_deref().unwrap().ends_with("b.xml"));
    assert!(doc.trees[2].source.is_none());
    // parse_str does not touch the file system.
    let text = std::fs::read_to_string(dir.join("main.xml")).unwrap();
    assert_eq!(parse_str(&text).unwrap().trees.len(), 1);
    // A cycle.
    std::fs::write(
        sub.join("b.xml"),
        r#"<root BTCPP_format="4"><include path="a.xml"/><BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree></root>"#,
    )
    .unwrap();
    let e = parse_file(&dir.join("main.xml")).unwrap_err();
    assert_eq!(e.kind, ParseErrorKind::IncludeCycle);
    assert!(e.file.as_deref().unwrap().ends_with("b.xml"), "{e}");
    // Missing include file.
    std::fs::remove_file(sub.join("a.xml")).unwrap();
    assert_eq!(
        parse_file(&dir.join("main.xml")).unwrap_err().kind,
        ParseErrorKind::Io
    );
    assert_eq!(
        parse_file(Path::new("/nonexistent/x.xml"))
            .unwrap_err()
            .kind,
        ParseErrorKind::Io
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

fn tempdir() -> std::path::PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "srdrone-bt-parse-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
