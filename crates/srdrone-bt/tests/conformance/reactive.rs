use crate::harness::*;

#[test]
fn reactive_nodes() {
    let v = vec![
        case("condition re-checked every tick", r#"<ReactiveSequence><Cond name="c"/><Act name="a" out="RRS"/></ReactiveSequence>"#, "R R S")
            .counts("c", 3, 0, 0).counts("a", 3, 1, 0),
        case("condition turning false halts the action", r#"<ReactiveSequence><Cond name="c" out="SSF"/><Act name="a" out="R"/></ReactiveSequence>"#, "R R F")
            .counts("a", 2, 1, 1),
        case("succeeded siblings are re-ticked", r#"<ReactiveSequence><Cond name="c"/><Act name="a"/><Act name="b" out="RS"/></ReactiveSequence>"#, "R S")
            .counts("a", 2, 2, 0).counts("b", 2, 1, 0),
        case("first child failing", r#"<ReactiveSequence><Cond name="c" out="F"/><Act name="a"/></ReactiveSequence>"#, "F")
            .counts("a", 0, 0, 0),
        case("all skipped", r#"<ReactiveSequence><AlwaysSuccess _skipIf="true"/><AlwaysSuccess _skipIf="true"/></ReactiveSequence>"#, "K"),
        case("skipped child is skipped again", r#"<ReactiveSequence><AlwaysSuccess _skipIf="true"/><Act name="a" out="RS"/></ReactiveSequence>"#, "R S"),
        case("two async children", r#"<ReactiveSequence><Act name="a" out="RS"/><Act name="b" out="RS"/></ReactiveSequence>"#, "R R S")
            .counts("a", 3, 2, 0).counts("b", 2, 1, 0),
        case("new child started before old one halted (Q6)", r#"<ReactiveSequence><Act name="a" out="SR"/><Act name="b" out="R"/></ReactiveSequence>"#, "R R")
            .trans("a:IS b:IR a:SI a:IR b:RI").counts("b", 1, 1, 1),
        case("reactive fallback: second condition turning true halts action", r#"<ReactiveFallback><Cond name="c" out="FFS"/><Act name="a" out="R"/></ReactiveFallback>"#, "R R S")
            .counts("a", 2, 1, 1),
        case("reactive fallback re-ticks failed condition", r#"<ReactiveFallback><Cond name="c" out="F"/><Act name="a" out="RS"/></ReactiveFallback>"#, "R S")
            .counts("c", 2, 0, 0),
        case("reactive fallback all fail", "<ReactiveFallback><AlwaysFailure/><AlwaysFailure/></ReactiveFallback>", "F"),
        case("reactive fallback first success", r#"<ReactiveFallback><Cond name="c"/><Act name="a"/></ReactiveFallback>"#, "S")
            .counts("a", 0, 0, 0),
        case("reactive fallback all skipped", r#"<ReactiveFallback><AlwaysFailure _skipIf="true"/></ReactiveFallback>"#, "K"),
        case("back-chaining: ensure warm", r#"<ReactiveFallback><ScriptCondition code="warm"/><ReactiveSequence><ScriptCondition code="!warm"/><Script code="warm := true"/></ReactiveSequence></ReactiveFallback>"#, "S S")
            .set("warm", "0").bb("warm", "1"),
        case("nested reactive sequences halt inner action", r#"<ReactiveSequence><Cond name="c" out="SF"/><ReactiveSequence><Cond name="d"/><Act name="a" out="R"/></ReactiveSequence></ReactiveSequence>"#, "R F")
            .counts("a", 1, 1, 1).counts("d", 1, 0, 0),
    ];
    run_all(v);
}
