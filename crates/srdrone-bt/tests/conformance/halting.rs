use crate::harness::*;

#[test]
fn halting() {
    let v = vec![
        case("tree halt halts the running leaf", r#"<Sequence><Act name="a" out="R"/></Sequence>"#, "R H").counts("a", 1, 1, 1),
        case("completed children are reset, not halted", r#"<Sequence><Act name="b"/><Act name="a" out="R"/></Sequence>"#, "R H")
            .counts("b", 1, 1, 0).counts("a", 1, 1, 1),
        case("halt then tick restarts", r#"<Sequence><Act name="b"/><Act name="a" out="R"/></Sequence>"#, "R H R")
            .counts("b", 2, 2, 0).counts("a", 2, 2, 1),
        case("nested halt", r#"<Sequence><Fallback><Sequence><Act name="a" out="R"/></Sequence></Fallback></Sequence>"#, "R H").counts("a", 1, 1, 1),
        case("parallel halts every running child", r#"<Parallel><Act name="a" out="R"/><Act name="b" out="R"/></Parallel>"#, "R H")
            .counts("a", 1, 1, 1).counts("b", 1, 1, 1),
        case("parallel success halts remaining children", r#"<Parallel success_count="1"><Act name="a" out="RS"/><Act name="b" out="R"/></Parallel>"#, "R S")
            .counts("b", 1, 1, 1),
        case("conditions are reset, never halted", r#"<ReactiveSequence><Cond name="c" out="SF"/><Act name="a" out="R"/></ReactiveSequence>"#, "R F")
            .counts("c", 2, 0, 0).counts("a", 1, 1, 1),
        case("halt of an idle tree does nothing", r#"<Act name="a"/>"#, "H S").counts("a", 1, 1, 0),
        case("halted node becomes idle (transitions)", r#"<Sequence name="s"><Act name="a" out="R"/></Sequence>"#, "R H")
            .trans("s:IR a:IR a:RI s:RI"),
        case("fallback halting", r#"<Fallback><AlwaysFailure/><Act name="a" out="R"/></Fallback>"#, "R H R").counts("a", 2, 2, 1),
        case("decorator halting", r#"<Inverter><Act name="a" out="R"/></Inverter>"#, "R H").counts("a", 1, 1, 1),
        case("repeat halt resets counter", r#"<Repeat num_cycles="2"><Act name="a" out="SRRS"/></Repeat>"#, "R R H R S")
            .counts("a", 5, 4, 1),
        case("halted stateful action restarts with on_start", r#"<Act name="a" out="RRRS"/>"#, "R H R R").counts("a", 3, 2, 1),
    ];
    run_all(v);
}
