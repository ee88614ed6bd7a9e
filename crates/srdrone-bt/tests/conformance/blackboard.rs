use crate::harness::*;

#[test]
fn blackboard() {
    let v = vec![
        case("script creates entries", r#"<Script code="a := 1; b := 'x'; c := 2.5"/>"#, "S").bb("a", "1").bb("b", "x").bb("c", "2.5"),
        case("sequence id counts writes", r#"<Sequence><Script code="a := 1"/><Script code="a := 2"/><WasEntryUpdated entry="a"/></Sequence>"#, "S"),
        case("setup values visible to scripts", r#"<ScriptCondition code="speed > 1.0"/>"#, "S").set("speed", "1.5"),
        case("unset entry is not found by scripts", r#"<Sequence><Script code="a := 1"/><UnsetBlackboard key="a"/><ScriptCondition code="a == 1"/></Sequence>"#, "E")
            .err("not found"),
        case("unset then recreate", r#"<Sequence><Script code="a := 1"/><UnsetBlackboard key="{a}"/><Script code="a := 'new'"/></Sequence>"#, "S").bb("a", "new"),
        case("root key from the root tree", r#"<Script code="@a := 3"/>"#, "S").bb("a", "3"),
        case("SetBlackboard with key in braces", r#"<SetBlackboard value="v" output_key="{k}"/>"#, "S").bb("k", "v"),
        case("values survive ticks", r#"<Script code="n := n + 1"/>"#, "S S S").set("n", "0").bb("n", "3"),
        case("list literal via SetBlackboard", r#"<SetBlackboard value="1;2;3" output_key="l"/>"#, "S").bb("l", "1;2;3"),
    ];
    run_all(v);
}
