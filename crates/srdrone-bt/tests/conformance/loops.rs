use crate::harness::*;

const SUM: &str = r#"<LoopInt queue="1;2;3" value="{v}"><Script code="sum := sum + v"/></LoopInt>"#;

#[test]
fn loops() {
    let mut v = vec![
        case("static int queue (compat: N + 1 ticks)", SUM, "R R R S").set("sum", "0").bb("sum", "6"),
        case("static int queue (strict: N ticks)", SUM, "R R S").strict().set("sum", "0").bb("sum", "6"),
        case("static int queue with tick_once (compat)", SUM, "R R R S").once().set("sum", "0").bb("sum", "6"),
        case("child failure stops the loop", r#"<LoopInt queue="1;2;3" value="{v}"><ScriptCondition code="v != 2"/></LoopInt>"#, "R F").bb("v", "2"),
        case("string queue", r#"<LoopString queue="a;b;c" value="{s}"><Script code="acc := acc .. s"/></LoopString>"#, "R R S")
            .strict().set("acc", "x").bb("acc", "xabc"),
        case("double queue", r#"<LoopDouble queue="0.5;1.25" value="{d}"><Script code="sum := sum + d"/></LoopDouble>"#, "R S")
            .strict().set("sum", "0").bb("sum", "1.75"),
        case("bool queue", r#"<LoopBool queue="true;false;true" value="{b}"><ScriptCondition code="b"/></LoopBool>"#, "R F"),
        case("dynamic queue from a string entry", r#"<LoopInt queue="{q}" value="{v}"><Script code="sum := sum + v"/></LoopInt>"#, "R S")
            .strict().set("q", "4;5").set("sum", "0").bb("sum", "9"),
        case("dynamic queue from a list entry", r#"<Sequence><SetBlackboard value="7;8" output_key="q"/><LoopInt queue="{q}" value="{v}"><Script code="sum := sum + v"/></LoopInt></Sequence>"#, "R S")
            .strict().set("sum", "0").bb("sum", "15"),
        case("restart after completion", r#"<LoopInt queue="1;2" value="{v}"><Script code="sum := sum + v"/></LoopInt>"#, "R S R S")
            .strict().set("sum", "0").bb("sum", "6"),
        case("loop over a running child", r#"<LoopInt queue="1;2" value="{v}"><Act name="a" out="RSRS"/></LoopInt>"#, "R R R S")
            .strict().counts("a", 4, 2, 0),
        case("loop without a value port still ticks its child", r#"<LoopInt queue="1;2"><Act name="a"/></LoopInt>"#, "R S")
            .strict().counts("a", 2, 2, 0),
        case("bad literal queue", r#"<LoopInt queue="1;x" value="{v}"><AlwaysSuccess/></LoopInt>"#, "BUILD:queue"),
        case("missing dynamic entry is an empty queue", r#"<LoopInt queue="{nothing}" value="{v}"><AlwaysSuccess/></LoopInt>"#, "S"),
    ];
    v.extend(
        case(
            "empty queue gives if_empty FAILURE",
            r#"<LoopInt queue="" if_empty="FAILURE" value="{v}"><AlwaysSuccess/></LoopInt>"#,
            "F",
        )
        .both(),
    );
    v.extend(
        case(
            "empty queue gives if_empty SKIPPED",
            r#"<LoopInt queue="" if_empty="SKIPPED" value="{v}"><AlwaysSuccess/></LoopInt>"#,
            "K",
        )
        .both(),
    );
    v.extend(
        case(
            "empty queue gives SUCCESS by default",
            r#"<LoopString queue="" value="{v}"><AlwaysFailure/></LoopString>"#,
            "S",
        )
        .both(),
    );
    run_all(v);
}
