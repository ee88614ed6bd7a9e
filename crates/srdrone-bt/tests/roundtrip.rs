//! parse → write → parse gives the same document (modulo positions), and
//! the canonical form is a fixed point.

use srdrone_bt::document::Document;
use srdrone_bt::manifest::{Manifest, NodeKind, NodeModel, PortDirection, PortModel};
use srdrone_bt::parse::parse_str;
use srdrone_bt::write::{format, tree_nodes_model, write, write_node};

const TREES: &[&str] = &[
    r#"<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <!-- mission -->
  <BehaviorTree ID="MainTree">
    <Sequence name="mission" _skipIf="skip == 1">
      <!-- step 1 -->
      <!-- second comment -->
      <TakeOff takeoff_target="0;0;1.2"/>
      <Action ID="FlyToCoordinates" coordinates="1;1;1.5" name="fly"/>
      <Decorator ID="RetryUntilSuccessful" num_attempts="3">
        <Condition ID="Detect" object="a &amp; b &lt;c&gt; &quot;d&quot; 'e'"/>
      </Decorator>
      <Script code="x := 'multi&#10;line&#9;tab'; y = x .. '!'"/>
      <SubTree ID="Land" _autoremap="true" target="{goal}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Land"><Land/></BehaviorTree>
  <TreeNodesModel>
    <Action ID="TakeOff">
      <input_port name="takeoff_target" type="Position3D" default="0;0;1" format="x;y;z" range="-10;10" unit="m">Where &amp; how</input_port>
      <output_port name="done"/>
      <inout_port name="io" type="int"/>
      <MetadataFields><Metadata description="Take off to a point"/></MetadataFields>
    </Action>
    <SubTree ID="Land"/>
  </TreeNodesModel>
</root>"#,
    r#"<root BTCPP_format="4"><BehaviorTree ID="Only"><Fallback><Inverter><AlwaysFailure name="ünïcode 名前"/></Inverter><AlwaysSuccess/></Fallback></BehaviorTree></root>"#,
    r#"<root BTCPP_format="4"><include path="other.xml"/><BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree></root>"#,
];

fn same(a: &Document, b: &Document) {
    assert_eq!(a.without_positions(), b.without_positions());
}

#[test]
fn parse_write_parse_is_identity() {
    for xml in TREES {
        let d1 = parse_str(xml).unwrap();
        let out = write(&d1);
        let d2 = parse_str(&out).unwrap_or_else(|e| panic!("{e}\n{out}"));
        same(&d1, &d2);
        assert_eq!(write(&d2), out);
        // The canonical format is idempotent and keeps the meaning.
        let f1 = format(&d1);
        let d3 = parse_str(&f1).unwrap();
        assert_eq!(format(&d3), f1);
        assert!(srdrone_bt::diff::diff(&d1, &d3).is_empty(), "{f1}");
    }
}

#[test]
fn canonical_layout() {
    let d = parse_str(
        r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Sequence _while="a" x="1" name="n"><!--c--><Foo b="2" a="1"/></Sequence></BehaviorTree></root>"#,
    )
    .unwrap();
    let expected = r#"<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="T">
    <Sequence name="n" x="1" _while="a">
      <!-- c -->
      <Foo b="2" a="1"/>
    </Sequence>
  </BehaviorTree>
</root>
"#;
    assert_eq!(format(&d), expected);
}

#[test]
fn v3_is_written_as_v4() {
    let d = parse_str(r#"<root BTCPP_format="3"><BehaviorTree ID="T"><SequenceStar><SubTreePlus ID="S" __autoremap="1"/></SequenceStar></BehaviorTree><BehaviorTree ID="S"><AlwaysSuccess/></BehaviorTree></root>"#).unwrap();
    let out = write(&d);
    assert!(out.contains(r#"<root BTCPP_format="4">"#));
    assert!(out.contains("<SequenceWithMemory>"));
    assert!(out.contains(r#"<SubTree ID="S" _autoremap="1"/>"#), "{out}");
    let d2 = parse_str(&out).unwrap();
    assert_eq!(
        d2.trees[0].root,
        d.without_positions().trees[0].root.clone().tap_pos(&d2)
    );
}

trait TapPos {
    fn tap_pos(self, d: &Document) -> Self;
}
impl TapPos for srdrone_bt::document::XmlNode {
    fn tap_pos(self, d: &Document) -> Self {
        // Compare modulo positions: take positions from `d`'s first tree.
        let mut me = self;
        copy_pos(&mut me, &d.trees[0].root);
        me
    }
}
fn copy_pos(to: &mut srdrone_bt::document::XmlNode, from: &srdrone_bt::document::XmlNode) {
    to.pos = from.pos;
    for (a, b) in to.attrs.iter_mut().zip(&from.attrs) {
        a.pos = b.pos;
    }
    for (a, b) in to.children.iter_mut().zip(&from.children) {
        copy_pos(a, b);
    }
}

#[test]
fn fragments_and_models() {
    let d = parse_str(TREES[0]).unwrap();
    let frag = write_node(&d.trees[0].root.children[2]);
    assert_eq!(
        frag,
        "<Decorator ID=\"RetryUntilSuccessful\" num_attempts=\"3\">\n  <Condition ID=\"Detect\" object=\"a &amp; b &lt;c&gt; &quot;d&quot; 'e'\"/>\n</Decorator>"
    );
    let m = Manifest {
        nodes: vec![
            NodeModel {
                id: "Fly".into(),
                kind: NodeKind::Action,
                description: "fly".into(),
                ports: vec![PortModel {
                    name: "to".into(),
                    direction: PortDirection::Input,
                    type_name: "Position3D".into(),
                    description: "target <x;y;z>".into(),
                    default: None,
                    unit: Some("m".into()),
                    range: Some((-5.0, 5.5)),
                    format: Some("x;y;z".into()),
                }],
                builtin: false,
            },
            NodeModel {
                id: "Sequence".into(),
                kind: NodeKind::Control,
                description: String::new(),
                ports: vec![],
                builtin: true,
            },
        ],
    };
    let xml = tree_nodes_model(&m, false);
    assert!(!xml.contains("Sequence"));
    let back = parse_str(&xml).unwrap();
    assert_eq!(back.models, vec![m.nodes[0].clone()]);
    assert!(tree_nodes_model(&m, true).contains(r#"<Control ID="Sequence"/>"#));
}
