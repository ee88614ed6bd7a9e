use crate::harness::*;

fn doc(main: &str, others: &str) -> String {
    format!(
        r#"<root BTCPP_format="4" main_tree_to_execute="MainTree"><BehaviorTree ID="MainTree">{main}</BehaviorTree>{others}</root>"#
    )
}

fn sub(id: &str, body: &str) -> String {
    format!(r#"<BehaviorTree ID="{id}">{body}</BehaviorTree>"#)
}

#[test]
fn subtrees() {
    let v = vec![
        case("basic subtree", &doc(r#"<SubTree ID="Sub"/>"#, &sub("Sub", "<AlwaysSuccess/>")), "S"),
        case("remapped input and output", &doc(r#"<SubTree ID="Sub" in="{a}" out="{b}"/>"#, &sub("Sub", r#"<Script code="out := in + 1"/>"#)), "S")
            .set("a", "1").bb("b", "2"),
        case("isolated without remapping", &doc(r#"<SubTree ID="Sub"/>"#, &sub("Sub", r#"<Script code="x := 5"/>"#)), "S").absent("x"),
        case("parent keys invisible without remapping", &doc(r#"<SubTree ID="Sub"/>"#, &sub("Sub", r#"<ScriptCondition code="a == 1"/>"#)), "E")
            .set("a", "1"),
        case("autoremap shares keys", &doc(r#"<SubTree ID="Sub" _autoremap="true"/>"#, &sub("Sub", r#"<Script code="x := a + 4"/>"#)), "S")
            .set("a", "1").bb("x", "5"),
        case("private keys stay private with autoremap", &doc(r#"<SubTree ID="Sub" _autoremap="true"/>"#, &sub("Sub", r#"<Script code="_p := 1; q := 2"/>"#)), "S")
            .bb("q", "2").absent("_p"),
        case("explicit remap wins over autoremap", &doc(r#"<SubTree ID="Sub" _autoremap="true" x="{y}"/>"#, &sub("Sub", r#"<Script code="x := 3"/>"#)), "S")
            .bb("y", "3").absent("x"),
        case("literal port keeps its numeric type (#1121)", &doc(r#"<SubTree ID="Sub" n="3" m="{m}"/>"#, &sub("Sub", r#"<Script code="m := n + 1"/>"#)), "S")
            .bb("m", "4"),
        case("literal list stays a string", &doc(r#"<SubTree ID="Sub" v="1;2;3" t="{t}"/>"#, &sub("Sub", r#"<Script code="t := v .. '!'"/>"#)), "S")
            .bb("t", "1;2;3!"),
        case("equals remap", &doc(r#"<SubTree ID="Sub" x="{=}"/>"#, &sub("Sub", r#"<Script code="x := 8"/>"#)), "S").bb("x", "8"),
        case("root key from a subtree", &doc(r#"<SubTree ID="Sub"/>"#, &sub("Sub", r#"<Script code="@g := 9"/>"#)), "S").bb("g", "9"),
        case("root key in a nested subtree port", &doc(r#"<SubTree ID="A"/>"#, &(sub("A", r#"<SubTree ID="B"/>"#) + &sub("B", r#"<Out value="{@deep}"/>"#))), "S")
            .bb("deep", "42"),
        case("SetBlackboard in a subtree (#653)", &doc(r#"<SubTree ID="Sub" k="{pk}"/>"#, &sub("Sub", r#"<SetBlackboard value="hi" output_key="k"/>"#)), "S")
            .bb("pk", "hi"),
        case("typed port through remapping", &doc(r#"<Sequence><SubTree ID="Sub" value="{x}"/><In value="{x}"/></Sequence>"#, &sub("Sub", r#"<Out value="{value}"/>"#)), "S")
            .bb("x", "42"),
        case("nested remapping chain", &doc(r#"<SubTree ID="A" a="{top}"/>"#, &(sub("A", r#"<SubTree ID="B" b="{a}"/>"#) + &sub("B", r#"<Script code="b := 11"/>"#))), "S")
            .bb("top", "11"),
        case("unknown subtree", &doc(r#"<SubTree ID="Nope"/>"#, ""), "BUILD:Nope"),
        case("recursive subtree", &doc(r#"<SubTree ID="Sub"/>"#, &sub("Sub", r#"<SubTree ID="Sub"/>"#)), "BUILD:recursive"),
        case("indirect recursion", &doc(r#"<SubTree ID="A"/>"#, &(sub("A", r#"<SubTree ID="B"/>"#) + &sub("B", r#"<SubTree ID="A"/>"#))), "BUILD:A -> B -> A"),
        case("main tree recursion", &doc(r#"<SubTree ID="MainTree"/>"#, ""), "BUILD:recursive"),
        case("substring IDs are not recursion", &doc(r#"<SubTree ID="Sub"/>"#, &(sub("Sub", r#"<SubTree ID="SubA"/>"#) + &sub("SubA", "<AlwaysSuccess/>"))), "S"),
        case("duplicate instance names", &doc(r#"<Sequence><SubTree ID="Sub" name="x"/><SubTree ID="Sub" name="x"/></Sequence>"#, &sub("Sub", "<AlwaysSuccess/>")), "BUILD:duplicate"),
        case("unnamed instances get unique paths", &doc(r#"<Sequence><SubTree ID="Sub"/><SubTree ID="Sub"/></Sequence>"#, &sub("Sub", "<AlwaysSuccess/>")), "S"),
        case("model defaults for subtree ports",
            &doc(r#"<SubTree ID="Sub" out="{o}"/>"#, &(sub("Sub", r#"<Script code="out := n * 2"/>"#) + r#"<TreeNodesModel><SubTree ID="Sub"><input_port name="n" default="7"/><output_port name="out"/></SubTree></TreeNodesModel>"#)), "S")
            .bb("o", "14"),
        case("model port without default must be remapped",
            &doc(r#"<SubTree ID="Sub"/>"#, &(sub("Sub", "<AlwaysSuccess/>") + r#"<TreeNodesModel><SubTree ID="Sub"><input_port name="n"/></SubTree></TreeNodesModel>"#)), "BUILD:not remapped"),
        case("model port without default is fine with autoremap",
            &doc(r#"<SubTree ID="Sub" _autoremap="true"/>"#, &(sub("Sub", "<AlwaysSuccess/>") + r#"<TreeNodesModel><SubTree ID="Sub"><input_port name="n"/></SubTree></TreeNodesModel>"#)), "S"),
        case("skipIf on a subtree skips it whole", &doc(r#"<SubTree ID="Sub" _skipIf="true"/>"#, &sub("Sub", r#"<Act name="a"/>"#)), "K")
            .counts("a", 0, 0, 0),
        case("skipIf through remapped keys", &doc(r#"<SubTree ID="Sub" f="{flag}"/>"#, &sub("Sub", r#"<Act name="a" _skipIf="f == 1"/>"#)), "K")
            .set("flag", "1").counts("a", 0, 0, 0),
        case("running subtree", &doc(r#"<SubTree ID="Sub"/>"#, &sub("Sub", r#"<Act name="a" out="RS"/>"#)), "R S"),
        case("halting a running subtree", &doc(r#"<SubTree ID="Sub"/>"#, &sub("Sub", r#"<Act name="a" out="R"/>"#)), "R H")
            .counts("a", 1, 1, 1),
        case("subtree without ID", &doc("<SubTree/>", ""), "BUILD:"),
        case("subtree with children", &doc(r#"<SubTree ID="Sub"><AlwaysSuccess/></SubTree>"#, &sub("Sub", "<AlwaysSuccess/>")), "BUILD:"),
        case("string to typed port across a subtree (#530)", &doc(r#"<SubTree ID="Sub" v="12"/>"#, &sub("Sub", r#"<In value="{v}"/>"#)), "S"),
    ];
    run_all(v);
}
