//! Structural diff tests.

use srdrone_bt::diff::{diff, Change};
use srdrone_bt::parse::parse_str;

fn doc(body: &str) -> srdrone_bt::document::Document {
    parse_str(&format!(
        r#"<root BTCPP_format="4"><BehaviorTree ID="T">{body}</BehaviorTree></root>"#
    ))
    .unwrap()
}

#[test]
fn identical_modulo_layout_form_and_order() {
    let a = doc(r#"<Sequence><Action ID="A" x="1" y="2"/><!--c--><B/></Sequence>"#);
    let b = parse_str(
        "<root BTCPP_format=\"4\">\n\n<BehaviorTree ID=\"T\">\n  <Sequence>\n    <A y=\"2\" x=\"1\"/>\n    <B/>\n  </Sequence>\n</BehaviorTree></root>",
    )
    .unwrap();
    assert!(diff(&a, &b).is_empty(), "{}", diff(&a, &b));
}

#[test]
fn ports_added_removed_changed() {
    let a = doc(r#"<Sequence><A x="1" y="2"/></Sequence>"#);
    let b = doc(r#"<Sequence><A x="3" z="4"/></Sequence>"#);
    let d = diff(&a, &b);
    assert_eq!(
        d.to_string(),
        "~ T/Sequence[0]/A[0]: x: \"1\" -> \"3\"\n~ T/Sequence[0]/A[0]: -y (was \"2\")\n~ T/Sequence[0]/A[0]: +z=\"4\"\n"
    );
}

#[test]
fn added_removed_and_moved() {
    let a = doc(r#"<Sequence><A/><B/><C/></Sequence>"#);
    let b = doc(r#"<Sequence><C/><A/><D/></Sequence>"#);
    let d = diff(&a, &b);
    assert!(
        d.changes.contains(&Change::NodeRemoved {
            path: "T/Sequence[0]/B[1]".into(),
            id: "B".into(),
            size: 1
        }),
        "{d}"
    );
    assert!(
        d.changes.contains(&Change::NodeAdded {
            path: "T/Sequence[0]/D[2]".into(),
            id: "D".into(),
            size: 1
        }),
        "{d}"
    );
    assert!(
        d.changes
            .iter()
            .any(|c| matches!(c, Change::NodeMoved { id, .. } if id == "C" || id == "A")),
        "{d}"
    );
    assert_eq!(d.len(), 3, "{d}");
}

#[test]
fn move_across_parents() {
    let a = doc(r#"<Sequence><Fallback><A p="1"/><B/></Fallback><C/></Sequence>"#);
    let b = doc(r#"<Sequence><Fallback><B/></Fallback><C/><A p="1"/></Sequence>"#);
    let d = diff(&a, &b);
    assert_eq!(
        d.changes,
        vec![Change::NodeMoved {
            from: "T/Sequence[0]/Fallback[0]/A[0]".into(),
            to: "T/Sequence[0]/A[2]".into(),
            id: "A".into()
        }],
        "{d}"
    );
}

#[test]
fn wrap_and_unwrap_read_as_add_plus_move() {
    let a = doc(r#"<Sequence><A/><Land/></Sequence>"#);
    let b = doc(
        r#"<Sequence><A/><RetryUntilSuccessful num_attempts="3"><Land/></RetryUntilSuccessful></Sequence>"#,
    );
    let d = diff(&a, &b);
    assert_eq!(
        d.to_string(),
        "+ T/Sequence[0]/RetryUntilSuccessful[1] (RetryUntilSuccessful, 2 nodes)\n> T/Sequence[0]/Land[1] -> T/Sequence[0]/RetryUntilSuccessful[1]/Land[0]\n"
    );
    let back = diff(&b, &a);
    assert_eq!(
        back.to_string(),
        "- T/Sequence[0]/RetryUntilSuccessful[1] (RetryUntilSuccessful, 2 nodes)\n> T/Sequence[0]/RetryUntilSuccessful[1]/Land[0] -> T/Sequence[0]/Land[1]\n"
    );
}

#[test]
fn control_change_is_an_id_change() {
    let a = doc(r#"<Sequence><Sequence name="inner"><A/><B/></Sequence></Sequence>"#);
    let b = doc(r#"<Sequence><Fallback name="inner"><A/><B/></Fallback></Sequence>"#);
    let d = diff(&a, &b);
    assert_eq!(
        d.to_string(),
        "~ T/Sequence[0]/Fallback[0]: Sequence -> Fallback\n"
    );
    let root = diff(
        &doc("<Sequence><A/></Sequence>"),
        &doc("<Fallback><A/></Fallback>"),
    );
    assert_eq!(root.len(), 1);
}

#[test]
fn trees_main_and_models() {
    let a = parse_str(r#"<root BTCPP_format="4" main_tree_to_execute="A"><BehaviorTree ID="A"><X/></BehaviorTree><BehaviorTree ID="B"><X/></BehaviorTree></root>"#).unwrap();
    let b = parse_str(r#"<root BTCPP_format="4" main_tree_to_execute="C"><BehaviorTree ID="A"><X/></BehaviorTree><BehaviorTree ID="C"><X/></BehaviorTree><TreeNodesModel><Action ID="X"/></TreeNodesModel></root>"#).unwrap();
    let d = diff(&a, &b);
    assert_eq!(
        d.to_string(),
        "~ main_tree_to_execute: A -> C\n- tree B\n+ tree C\n~ model X added\n"
    );
    let j = serde_json::to_value(&d).unwrap();
    assert_eq!(j["changes"][0]["change"], "main_tree_changed");
    assert_eq!(j["changes"][1]["tree"], "B");
    let back: srdrone_bt::diff::Diff = serde_json::from_value(j).unwrap();
    assert_eq!(back, d);
}
