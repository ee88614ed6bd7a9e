//! Edit language tests: paths, each operation, action/logic-space rejections.

mod common;

use std::collections::BTreeMap;

use srdrone_bt::diff::diff;
use srdrone_bt::edit::{apply, apply_all, node_paths, resolve, EditErrorCode, EditOp, NodePath};
use srdrone_bt::parse::parse_str;
use srdrone_bt::write::write;

const PLAN: &str = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <!-- take off -->
      <TakeOff takeoff_target="0;0;1.2"/>
      <FlyToCoordinates coordinates="1;1;1.5"/>
      <Inverter><DetectObject object="person" position="{p}"/></Inverter>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>"#;

fn plan() -> srdrone_bt::document::Document {
    parse_str(PLAN).unwrap()
}

fn err(op: EditOp) -> srdrone_bt::edit::EditError {
    apply(&plan(), &op, &common::manifest()).unwrap_err()
}

fn ok(op: EditOp) -> srdrone_bt::document::Document {
    apply(&plan(), &op, &common::manifest()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn paths() {
    let d = plan();
    assert_eq!(
        node_paths(&d),
        vec![
            "Main/Sequence[0]",
            "Main/Sequence[0]/TakeOff[0]",
            "Main/Sequence[0]/FlyToCoordinates[1]",
            "Main/Sequence[0]/Inverter[2]",
            "Main/Sequence[0]/Inverter[2]/DetectObject[0]",
            "Main/Sequence[0]/Land[3]",
        ]
    );
    for p in node_paths(&d) {
        assert_eq!(NodePath::parse(&p).unwrap().to_string(), p);
        resolve(&d, &p).unwrap();
    }
    assert_eq!(
        resolve(&d, "Main/Sequence[0]/Land[2]").unwrap_err().code,
        EditErrorCode::StalePath
    );
    assert_eq!(
        resolve(&d, "Main/Sequence[0]/Land[9]").unwrap_err().code,
        EditErrorCode::NoSuchNode
    );
    assert_eq!(
        resolve(&d, "Other/Sequence[0]").unwrap_err().code,
        EditErrorCode::NoSuchNode
    );
    for bad in ["", "Main", "Main/Sequence", "Main/Sequence[x]", "Main/[0]"] {
        assert_eq!(
            resolve(&d, bad).unwrap_err().code,
            EditErrorCode::BadPath,
            "{bad}"
        );
    }
}

#[test]
fn set_port_checks_action_space() {
    let d = ok(EditOp::SetPort {
        path: "Main/Sequence[0]/FlyToCoordinates[1]".into(),
        port: "coordinates".into(),
        value: "2;-3;4.5".into(),
    });
    assert_eq!(
        resolve(&d, "Main/Sequence[0]/FlyToCoordinates[1]")
            .unwrap()
            .attr("coordinates"),
        Some("2;-3;4.5")
    );
    assert_eq!(diff(&plan(), &d).len(), 1);
    let e = err(EditOp::SetPort {
        path: "Main/Sequence[0]/FlyToCoordinates[1]".into(),
        port: "coordinate".into(),
        value: "1;1;1".into(),
    });
    assert_eq!(e.code, EditErrorCode::UndeclaredPort);
    assert!(
        e.reason.contains("did you mean `coordinates`?"),
        "{}",
        e.reason
    );
    let e = err(EditOp::SetPort {
        path: "Main/Sequence[0]/FlyToCoordinates[1]".into(),
        port: "coordinates".into(),
        value: "1;1;60".into(),
    });
    assert_eq!(e.code, EditErrorCode::OutOfRange);
    assert!(
        e.reason.contains("component `z`") && e.reason.contains("[-50, 50] m"),
        "{}",
        e.reason
    );
    let e = err(EditOp::SetPort {
        path: "Main/Sequence[0]/FlyToCoordinates[1]".into(),
        port: "coordinates".into(),
        value: "1;1".into(),
    });
    assert_eq!(e.code, EditErrorCode::BadValue);
    let e = err(EditOp::SetPort {
        path: "Main/Sequence[0]/Inverter[2]/DetectObject[0]".into(),
        port: "position".into(),
        value: "here".into(),
    });
    assert_eq!(e.code, EditErrorCode::BadValue);
    assert_eq!(
        err(EditOp::SetPort {
            path: "Main/Sequence[0]/Land[3]".into(),
            port: "ID".into(),
            value: "X".into()
        })
        .code,
        EditErrorCode::ReservedAttribute
    );
    // Pre/post conditions and blackboard refs are allowed.
    ok(EditOp::SetPort {
        path: "Main/Sequence[0]/Land[3]".into(),
        port: "_skipIf".into(),
        value: "done".into(),
    });
    ok(EditOp::SetPort {
        path: "Main/Sequence[0]/FlyToCoordinates[1]".into(),
        port: "coordinates".into(),
        value: "{target}".into(),
    });
    // Serde form of an error (sent back to the LLM).
    let j = serde_json::to_value(&e).unwrap();
    assert_eq!(j["code"], "bad_value");
    assert_eq!(j["path"], "Main/Sequence[0]/Inverter[2]/DetectObject[0]");
}

#[test]
fn insert_remove_and_child_counts() {
    let d = ok(EditOp::InsertChild {
        parent: "Main/Sequence[0]".into(),
        index: 3,
        xml: r#"<MoveLeft distance="2"/>"#.into(),
    });
    assert_eq!(
        resolve(&d, "Main/Sequence[0]/MoveLeft[3]")
            .unwrap()
            .attr("distance"),
        Some("2")
    );
    assert_eq!(resolve(&d, "Main/Sequence[0]/Land[4]").unwrap().id, "Land");
    let cases = [
        (
            EditOp::InsertChild {
                parent: "Main/Sequence[0]/Inverter[2]".into(),
                index: 0,
                xml: "<Land/>".into(),
            },
            EditErrorCode::ChildCount,
        ),
        (
            EditOp::InsertChild {
                parent: "Main/Sequence[0]/Land[3]".into(),
                index: 0,
                xml: "<Land/>".into(),
            },
            EditErrorCode::ChildCount,
        ),
        (
            EditOp::InsertChild {
                parent: "Main/Sequence[0]".into(),
                index: 9,
                xml: "<Land/>".into(),
            },
            EditErrorCode::BadIndex,
        ),
        (
            EditOp::InsertChild {
                parent: "Main/Sequence[0]".into(),
                index: 0,
                xml: "<Teleport/>".into(),
            },
            EditErrorCode::UnknownNode,
        ),
        (
            EditOp::InsertChild {
                parent: "Main/Sequence[0]".into(),
                index: 0,
                xml: "<Land".into(),
            },
            EditErrorCode::BadFragment,
        ),
        (
            EditOp::InsertChild {
                parent: "Main/Sequence[0]".into(),
                index: 0,
                xml: r#"<MoveLeft distance="20"/>"#.into(),
            },
            EditErrorCode::OutOfRange,
        ),
        (
            EditOp::InsertChild {
                parent: "Main/Sequence[0]".into(),
                index: 0,
                xml: r#"<Inverter/>"#.into(),
            },
            EditErrorCode::ChildCount,
        ),
        (
            EditOp::InsertChild {
                parent: "Main/Sequence[0]".into(),
                index: 0,
                xml: r#"<Land><Land/></Land>"#.into(),
            },
            EditErrorCode::ChildCount,
        ),
        (
            EditOp::RemoveNode {
                path: "Main/Sequence[0]/Inverter[2]/DetectObject[0]".into(),
            },
            EditErrorCode::ChildCount,
        ),
        (
            EditOp::RemoveNode {
                path: "Main/Sequence[0]".into(),
            },
            EditErrorCode::RootNode,
        ),
    ];
    for (op, code) in cases {
        assert_eq!(
            apply(&plan(), &op, &common::manifest()).unwrap_err().code,
            code,
            "{op:?}"
        );
    }
    let d = ok(EditOp::RemoveNode {
        path: "Main/Sequence[0]/Land[3]".into(),
    });
    assert_eq!(node_paths(&d).len(), 5);
}

#[test]
fn missing_required_port_in_fragment_fails_validation() {
    let e = err(EditOp::InsertChild {
        parent: "Main/Sequence[0]".into(),
        index: 0,
        xml: "<MoveLeft/>".into(),
    });
    assert_eq!(e.code, EditErrorCode::Invalid);
    assert_eq!(
        e.diagnostics[0].code,
        srdrone_bt::validate::Code::MissingPort
    );
}

#[test]
fn wrap_unwrap_change_control() {
    let mut ports = BTreeMap::new();
    ports.insert("num_attempts".to_string(), "3".to_string());
    let d = ok(EditOp::Wrap {
        path: "Main/Sequence[0]/FlyToCoordinates[1]".into(),
        decorator: "RetryUntilSuccessful".into(),
        ports: ports.clone(),
    });
    let w = resolve(&d, "Main/Sequence[0]/RetryUntilSuccessful[1]").unwrap();
    assert_eq!(w.children[0].id, "FlyToCoordinates");
    // Unwrapping restores the original.
    let back = apply(
        &d,
        &EditOp::Unwrap {
            path: "Main/Sequence[0]/RetryUntilSuccessful[1]".into(),
        },
        &common::manifest(),
    )
    .unwrap();
    assert!(diff(&plan(), &back).is_empty());
    assert_eq!(
        err(EditOp::Wrap {
            path: "Main/Sequence[0]/Land[3]".into(),
            decorator: "Sequence".into(),
            ports: BTreeMap::new()
        })
        .code,
        EditErrorCode::WrongKind
    );
    let mut bad = BTreeMap::new();
    bad.insert("attempts".to_string(), "3".to_string());
    assert_eq!(
        err(EditOp::Wrap {
            path: "Main/Sequence[0]/Land[3]".into(),
            decorator: "RetryUntilSuccessful".into(),
            ports: bad
        })
        .code,
        EditErrorCode::UndeclaredPort
    );
    // Missing required decorator port: rejected by validation.
    assert_eq!(
        err(EditOp::Wrap {
            path: "Main/Sequence[0]/Land[3]".into(),
            decorator: "RetryUntilSuccessful".into(),
            ports: BTreeMap::new()
        })
        .code,
        EditErrorCode::Invalid
    );
    assert_eq!(
        err(EditOp::Unwrap {
            path: "Main/Sequence[0]".into()
        })
        .code,
        EditErrorCode::WrongKind
    );
    let d = ok(EditOp::ChangeControl {
        path: "Main/Sequence[0]".into(),
        new_id: "Fallback".into(),
    });
    assert_eq!(d.trees[0].root.id, "Fallback");
    assert_eq!(
        err(EditOp::ChangeControl {
            path: "Main/Sequence[0]".into(),
            new_id: "IfThenElse".into()
        })
        .code,
        EditErrorCode::ChildCount
    );
    assert_eq!(
        err(EditOp::ChangeControl {
            path: "Main/Sequence[0]".into(),
            new_id: "Inverter".into()
        })
        .code,
        EditErrorCode::WrongKind
    );
    assert_eq!(
        err(EditOp::ChangeControl {
            path: "Main/Sequence[0]/Land[3]".into(),
            new_id: "Fallback".into()
        })
        .code,
        EditErrorCode::WrongKind
    );
    assert_eq!(
        err(EditOp::ChangeControl {
            path: "Main/Sequence[0]".into(),
            new_id: "Fallbak".into()
        })
        .code,
        EditErrorCode::UnknownNode
    );
}

#[test]
fn replace_and_move() {
    let d = ok(EditOp::ReplaceNode {
        path: "Main/Sequence[0]/TakeOff[0]".into(),
        xml: r#"<TakeOff takeoff_target="0;0;2"/>"#.into(),
    });
    let n = resolve(&d, "Main/Sequence[0]/TakeOff[0]").unwrap();
    assert_eq!(
        n.comments,
        vec!["take off".to_string()],
        "comments carried over"
    );
    let d = ok(EditOp::ReplaceSubtree {
        path: "Main/Sequence[0]/Inverter[2]".into(),
        xml: r#"<Fallback><DetectObject object="car"/><MoveRight distance="1"/></Fallback>"#.into(),
    });
    assert_eq!(
        resolve(&d, "Main/Sequence[0]/Fallback[2]/MoveRight[1]")
            .unwrap()
            .id,
        "MoveRight"
    );
    // Move Land to the front.
    let d = ok(EditOp::MoveNode {
        path: "Main/Sequence[0]/Land[3]".into(),
        new_parent: "Main/Sequence[0]".into(),
        index: 0,
    });
    assert_eq!(d.trees[0].root.children[0].id, "Land");
    // Move a node into a later sibling's subtree: the destination path shifts.
    let two = apply(
        &plan(),
        &EditOp::InsertChild {
            parent: "Main/Sequence[0]".into(),
            index: 4,
            xml: "<Sequence><Land/></Sequence>".into(),
        },
        &common::manifest(),
    )
    .unwrap();
    let moved = apply(
        &two,
        &EditOp::MoveNode {
            path: "Main/Sequence[0]/TakeOff[0]".into(),
            new_parent: "Main/Sequence[0]/Sequence[4]".into(),
            index: 0,
        },
        &common::manifest(),
    )
    .unwrap();
    assert_eq!(
        resolve(&moved, "Main/Sequence[0]/Sequence[3]/TakeOff[0]")
            .unwrap()
            .id,
        "TakeOff"
    );
    let dd = diff(&two, &moved);
    assert_eq!(dd.len(), 1, "{dd}");
    assert_eq!(
        err(EditOp::MoveNode {
            path: "Main/Sequence[0]/Inverter[2]".into(),
            new_parent: "Main/Sequence[0]/Inverter[2]".into(),
            index: 0
        })
        .code,
        EditErrorCode::MoveIntoSelf
    );
    assert_eq!(
        err(EditOp::MoveNode {
            path: "Main/Sequence[0]/Inverter[2]/DetectObject[0]".into(),
            new_parent: "Main/Sequence[0]".into(),
            index: 0
        })
        .code,
        EditErrorCode::ChildCount
    );
    assert_eq!(
        err(EditOp::MoveNode {
            path: "Main/Sequence[0]/Land[3]".into(),
            new_parent: "Main/Sequence[0]/Inverter[2]".into(),
            index: 0
        })
        .code,
        EditErrorCode::ChildCount
    );
}

#[test]
fn batch_is_atomic_and_reports_index() {
    let m = common::manifest();
    let ops: Vec<EditOp> = serde_json::from_str(
        r#"[
          {"op":"remove_node","path":"Main/Sequence[0]/Land[3]"},
          {"op":"insert_child","parent":"Main/Sequence[0]","index":3,"xml":"<Land/>"},
          {"op":"set_port","path":"Main/Sequence[0]/TakeOff[0]","port":"takeoff_target","value":"0;0;1.5"}
        ]"#,
    )
    .unwrap();
    let d = apply_all(&plan(), &ops, &m).unwrap();
    assert_eq!(diff(&plan(), &d).len(), 1);
    let bad = vec![
        ops[0].clone(),
        EditOp::RemoveNode {
            path: "Main/Sequence[0]/Land[3]".into(),
        },
    ];
    let e = apply_all(&plan(), &bad, &m).unwrap_err();
    assert_eq!(e.op_index, Some(1));
    assert_eq!(e.code, EditErrorCode::NoSuchNode);
    // The result is writable and re-parses to the same document.
    let again = parse_str(&write(&d)).unwrap();
    assert!(diff(&d, &again).is_empty());
}

#[test]
fn edits_may_repair_a_broken_tree() {
    let broken = parse_str(r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence><Lnd/><FlyToCoordinates coordinates="1;1;90"/></Sequence></BehaviorTree></root>"#).unwrap();
    let m = common::manifest();
    // Fixing one problem is accepted although the other remains.
    let fixed = apply(
        &broken,
        &EditOp::ReplaceNode {
            path: "Main/Sequence[0]/Lnd[0]".into(),
            xml: "<Land/>".into(),
        },
        &m,
    )
    .unwrap();
    let fixed = apply(
        &fixed,
        &EditOp::SetPort {
            path: "Main/Sequence[0]/FlyToCoordinates[1]".into(),
            port: "coordinates".into(),
            value: "1;1;9".into(),
        },
        &m,
    )
    .unwrap();
    assert!(srdrone_bt::validate::validate(&fixed, &m).is_empty());
}
