use crate::harness::*;

#[test]
fn pre_and_post_conditions() {
    let v = vec![
        case("skipIf true", r#"<Act name="a" _skipIf="true"/>"#, "K").counts("a", 0, 0, 0),
        case("skipIf false", r#"<Act name="a" _skipIf="false"/>"#, "S").counts("a", 1, 1, 0),
        case("failureIf", r#"<Act name="a" _failureIf="x > 1"/>"#, "F").set("x", "2").counts("a", 0, 0, 0),
        case("successIf", r#"<Act name="a" out="F" _successIf="x > 1"/>"#, "S").set("x", "2").counts("a", 0, 0, 0),
        case("failureIf checked before successIf", r#"<AlwaysSuccess _successIf="true" _failureIf="true"/>"#, "F"),
        case("successIf checked before skipIf", r#"<AlwaysFailure _skipIf="true" _successIf="true"/>"#, "S"),
        case("while false when idle skips", r#"<Act name="a" _while="false"/>"#, "K").counts("a", 0, 0, 0),
        case("while true runs", r#"<Act name="a" out="RS" _while="true"/>"#, "R S"),
        case("while turning false halts and runs onHalted",
            r#"<ReactiveSequence><Script code="x := x + 1"/><Act name="a" out="R" _while="x &lt; 2" _onHalted="h := 1"/></ReactiveSequence>"#, "R S")
            .set("x", "0").bb("h", "1").counts("a", 1, 1, 1),
        case("onSuccess", r#"<AlwaysSuccess _onSuccess="x := 1"/>"#, "S").bb("x", "1"),
        case("onSuccess not run on failure", r#"<AlwaysFailure _onSuccess="x := 1"/>"#, "F").absent("x"),
        case("onFailure", r#"<AlwaysFailure _onFailure="x := 2"/>"#, "F").bb("x", "2"),
        case("forced failure runs onFailure", r#"<AlwaysSuccess _failureIf="true" _onFailure="f := 1"/>"#, "F").bb("f", "1"),
        case("forced success runs onSuccess", r#"<AlwaysFailure _successIf="true" _onSuccess="f := 1"/>"#, "S").bb("f", "1"),
        case("post runs after success and failure", r#"<Sequence><AlwaysSuccess _post="p := 1"/><AlwaysFailure _post="q := 1"/></Sequence>"#, "F")
            .bb("p", "1").bb("q", "1"),
        case("onSuccess runs before post", r#"<AlwaysSuccess _onSuccess="x := 1" _post="x := x * 10"/>"#, "S").bb("x", "10"),
        case("post not run while running", r#"<Act name="a" out="RS" _post="p := p + 1"/>"#, "R S").set("p", "0").bb("p", "1"),
        case("skipped node runs no post condition", r#"<AlwaysSuccess _skipIf="true" _post="p := 1"/>"#, "K").absent("p"),
        case("skipIf not re-checked while running (#615)",
            r#"<ReactiveSequence><Script code="x := x + 1"/><Act name="a" out="RRS" _skipIf="x > 1"/></ReactiveSequence>"#, "R R S")
            .set("x", "0").counts("a", 3, 1, 0),
        case("skipIf re-evaluated on the next activation",
            r#"<Sequence><Script code="x := x + 1"/><Act name="a" _skipIf="x > 1"/></Sequence>"#, "S S")
            .set("x", "0").counts("a", 1, 1, 0),
        case("fully skipped sequence is skipped", r#"<Sequence><AlwaysSuccess _skipIf="true"/><AlwaysSuccess _skipIf="true"/></Sequence>"#, "K"),
        case("skip chain with onSuccess writes (#533)",
            r#"<Sequence><AlwaysSuccess _onSuccess="b := 1"/><AlwaysSuccess _skipIf="b != 1" _onSuccess="c := 1"/><Act name="a" _skipIf="c != 1"/></Sequence>"#, "S")
            .set("b", "0").set("c", "0").counts("a", 1, 1, 0).bb("c", "1"),
        case("skip chain all skipped",
            r#"<Sequence><AlwaysSuccess _skipIf="b == 0" _onSuccess="c := 1"/><AlwaysSuccess _skipIf="c != 1"/></Sequence>"#, "K")
            .set("b", "0").set("c", "0"),
        case("pre-condition on a control", r#"<Sequence _skipIf="true"><Act name="a"/></Sequence>"#, "K").counts("a", 0, 0, 0),
        case("pre-condition script error", r#"<AlwaysSuccess _skipIf="missing > 1"/>"#, "E").err("missing"),
        case("pre-condition parse error at build", r#"<AlwaysSuccess _skipIf="x >"/>"#, "BUILD:_skipIf"),
        case("skipped node stays idle", r#"<Sequence name="s"><AlwaysSuccess name="k" _skipIf="true"/><AlwaysSuccess name="b"/></Sequence>"#, "S")
            .trans("s:IR b:IS b:SI s:RS s:SI"),
        case("onHalted on tree halt", r#"<Act name="a" out="R" _onHalted="h := 7"/>"#, "R H").bb("h", "7"),
        case("onHalted not run for a completed node", r#"<Sequence><Act name="b" _onHalted="h := 1"/><Act name="a" out="R"/></Sequence>"#, "R H")
            .absent("h").counts("b", 1, 1, 0),
    ];
    run_all(v);
}
