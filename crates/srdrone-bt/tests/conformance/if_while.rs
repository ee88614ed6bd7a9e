use crate::harness::*;

#[test]
fn if_then_else_and_while_do_else() {
    let mut v = vec![
        case("then branch", r#"<IfThenElse><AlwaysSuccess/><Act name="a"/><Act name="b"/></IfThenElse>"#, "S")
            .counts("a", 1, 1, 0).counts("b", 0, 0, 0),
        case("else branch", r#"<IfThenElse><AlwaysFailure/><Act name="a"/><Act name="b" out="F"/></IfThenElse>"#, "F")
            .counts("a", 0, 0, 0).counts("b", 1, 1, 0),
        case("two children, failing condition", r#"<IfThenElse><AlwaysFailure/><Act name="a"/></IfThenElse>"#, "F")
            .counts("a", 0, 0, 0),
        case("condition not re-evaluated while branch runs", r#"<IfThenElse><Cond name="c" out="SF"/><Act name="a" out="RRS"/><Act name="b"/></IfThenElse>"#, "R R S")
            .counts("c", 1, 0, 0).counts("b", 0, 0, 0),
        case("condition running", r#"<IfThenElse><Act name="c" out="RS"/><AlwaysSuccess/><AlwaysFailure/></IfThenElse>"#, "R S"),
        case("branch failure is returned", "<IfThenElse><AlwaysSuccess/><AlwaysFailure/><AlwaysSuccess/></IfThenElse>", "F"),
        case("halt resets the branch", r#"<IfThenElse><AlwaysSuccess/><Act name="a" out="R"/></IfThenElse>"#, "R H R")
            .counts("a", 2, 2, 1),
        case("re-evaluated after completion", r#"<IfThenElse><Cond name="c" out="SF"/><Act name="a"/><Act name="b"/></IfThenElse>"#, "S S")
            .counts("a", 1, 1, 0).counts("b", 1, 1, 0),
        case("while: do branch", r#"<WhileDoElse><AlwaysSuccess/><Act name="a"/><Act name="b"/></WhileDoElse>"#, "S").counts("b", 0, 0, 0),
        case("while: else branch", r#"<WhileDoElse><AlwaysFailure/><Act name="a"/><Act name="b"/></WhileDoElse>"#, "S").counts("a", 0, 0, 0),
        case("while: two children failing condition", r#"<WhileDoElse><AlwaysFailure/><Act name="a"/></WhileDoElse>"#, "F"),
        case("while: condition re-ticked every tick", r#"<WhileDoElse><Cond name="c"/><Act name="a" out="RRS"/><Act name="b"/></WhileDoElse>"#, "R R S")
            .counts("c", 3, 0, 0),
        case("while: condition flip halts the other branch", r#"<WhileDoElse><Cond name="c" out="SF"/><Act name="a" out="R"/><Act name="b" out="RS"/></WhileDoElse>"#, "R R S")
            .counts("a", 1, 1, 1).counts("b", 2, 1, 0),
        case("while: condition running", r#"<WhileDoElse><Act name="c" out="RF"/><AlwaysSuccess/><AlwaysFailure/></WhileDoElse>"#, "R F"),
    ];
    v.push(
        case(
            "if: one child",
            "<IfThenElse><AlwaysSuccess/></IfThenElse>",
            "E",
        )
        .err("2 or 3"),
    );
    v.push(
        case(
            "if: one child (strict, build time)",
            "<IfThenElse><AlwaysSuccess/></IfThenElse>",
            "BUILD:2 or 3",
        )
        .strict(),
    );
    v.push(case(
        "if: four children",
        "<IfThenElse><AlwaysSuccess/><AlwaysSuccess/><AlwaysSuccess/><AlwaysSuccess/></IfThenElse>",
        "E",
    ));
    v.push(case("while: four children (strict)", "<WhileDoElse><AlwaysSuccess/><AlwaysSuccess/><AlwaysSuccess/><AlwaysSuccess/></WhileDoElse>", "BUILD:2 or 3").strict());
    v.push(case(
        "while: one child",
        "<WhileDoElse><AlwaysSuccess/></WhileDoElse>",
        "E",
    ));
    run_all(v);
}
