use crate::harness::*;

#[test]
fn factory_and_loading() {
    let deep_subtrees = {
        let mut s = String::from(r#"<root BTCPP_format="4" main_tree_to_execute="T0">"#);
        for i in 0..300 {
            s.push_str(&format!(
                r#"<BehaviorTree ID="T{i}"><SubTree ID="T{}"/></BehaviorTree>"#,
                i + 1
            ));
        }
        s.push_str(r#"<BehaviorTree ID="T300"><AlwaysSuccess/></BehaviorTree></root>"#);
        s
    };
    let exponential = {
        let mut s = String::from(r#"<root BTCPP_format="4" main_tree_to_execute="T0">"#);
        for i in 0..24 {
            s.push_str(&format!(
                r#"<BehaviorTree ID="T{i}"><Sequence><SubTree ID="T{n}"/><SubTree ID="T{n}"/></Sequence></BehaviorTree>"#,
                n = i + 1
            ));
        }
        s.push_str(r#"<BehaviorTree ID="T24"><AlwaysSuccess/></BehaviorTree></root>"#);
        s
    };
    let mut v = vec![
        case("unknown node", "<Sequence><Fly/></Sequence>", "BUILD:`Fly` is not registered"),
        case("unknown node with a suggestion", "<Sequense><AlwaysSuccess/></Sequense>", "BUILD:did you mean `Sequence`"),
        case("unknown node reports its path", "<Sequence><AlwaysSuccess/><Nope/></Sequence>", "BUILD:MainTree/Sequence[0]/Nope[1]"),
        case("decorator with two children", "<Inverter><AlwaysSuccess/><AlwaysSuccess/></Inverter>", "BUILD:exactly 1"),
        case("decorator without child", "<Inverter/>", "BUILD:exactly 1"),
        case("control without children", "<Sequence/>", "BUILD:at least 1"),
        case("leaf with a child", "<AlwaysSuccess><AlwaysSuccess/></AlwaysSuccess>", "BUILD:no child"),
        case("main_tree_to_execute picks the tree", r#"<root BTCPP_format="4" main_tree_to_execute="B"><BehaviorTree ID="A"><AlwaysFailure/></BehaviorTree><BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree></root>"#, "S"),
        case("main tree missing", r#"<root BTCPP_format="4" main_tree_to_execute="C"><BehaviorTree ID="A"><AlwaysFailure/></BehaviorTree></root>"#, "BUILD:no tree with ID `C`"),
        case("two trees and no main", r#"<root BTCPP_format="4"><BehaviorTree ID="A"><AlwaysFailure/></BehaviorTree><BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree></root>"#, "BUILD:cannot choose"),
        case("single tree without main", r#"<root BTCPP_format="4"><BehaviorTree ID="Only"><AlwaysSuccess/></BehaviorTree></root>"#, "S"),
        case("explicit action form", r#"<Sequence><Action ID="Act" name="a"/><Condition ID="Cond" name="c"/><Decorator ID="Inverter"><AlwaysFailure/></Decorator></Sequence>"#, "S")
            .counts("a", 1, 1, 0).counts("c", 1, 0, 0),
        case("unicode instance names", r#"<Sequence name="飞行"><Act name="起飞"/></Sequence>"#, "S").counts("起飞", 1, 1, 0),
        case("subtree nesting limit", &deep_subtrees, "BUILD:deeper than"),
        case("node count limit stops exponential expansion", &exponential, "BUILD:more than"),
        case("v3 document maps SequenceStar", r#"<root BTCPP_format="3" main_tree_to_execute="T"><BehaviorTree ID="T"><SequenceStar><AlwaysSuccess/><AlwaysSuccess/></SequenceStar></BehaviorTree></root>"#, "R S"),
    ];
    v.extend(
        case(
            "builds are pure: same document twice",
            "<Sequence><Script code=\"x := 1\"/></Sequence>",
            "S",
        )
        .bb("x", "1")
        .both(),
    );
    run_all(v);
}

#[test]
fn loading_many_trees_does_not_grow_the_factory() {
    let f = srdrone_bt::Factory::new();
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="A"><Sequence><AlwaysSuccess/></Sequence></BehaviorTree></root>"#;
    let before = f.manifest().nodes.len();
    for _ in 0..2000 {
        let mut t = f.build_from_text(xml).unwrap();
        assert_eq!(t.tick_once().unwrap(), srdrone_bt::NodeStatus::Success);
    }
    assert_eq!(f.manifest().nodes.len(), before);
}
