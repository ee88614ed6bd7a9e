use crate::harness::*;

fn sw(var: &str) -> String {
    format!(
        r#"<Switch2 {var} case_1="1" case_2="two"><Act name="a"/><Act name="b"/><Act name="d"/></Switch2>"#
    )
}

#[test]
fn switch_nodes() {
    let mut v = vec![
        case("case 1", &sw(r#"variable="1""#), "S").counts("a", 1, 1, 0).counts("d", 0, 0, 0),
        case("case 2", &sw(r#"variable="two""#), "S").counts("b", 1, 1, 0),
        case("no match goes to default", &sw(r#"variable="3""#), "S").counts("d", 1, 1, 0),
        case("no variable goes to default", &sw(""), "S").counts("d", 1, 1, 0),
        case("variable from blackboard", &sw(r#"variable="{v}""#), "S").set("v", "two").counts("b", 1, 1, 0),
        case("integer entry matches", &sw(r#"variable="{v}""#), "S").set("v", "1").counts("a", 1, 1, 0),
        case("double text matches integer case", &sw(r#"variable="1.0""#), "S").counts("a", 1, 1, 0),
        case("enum name matches its value", &sw(r#"variable="RED""#), "S").counts("a", 1, 1, 0),
        case("action failure", r#"<Switch2 variable="1" case_1="1" case_2="2"><AlwaysFailure/><AlwaysSuccess/><AlwaysSuccess/></Switch2>"#, "F"),
        case("selection change halts running child",
            r#"<ReactiveSequence><Script code="v := v + 1"/><Switch2 variable="{v}" case_1="2" case_2="3"><Act name="a" out="R"/><Act name="b" out="R"/><Act name="d" out="R"/></Switch2></ReactiveSequence>"#,
            "R R R").set("v", "1").counts("a", 1, 1, 1).counts("b", 1, 1, 1).counts("d", 1, 1, 0),
        case("switch3 third case", r#"<Switch3 variable="c" case_1="a" case_2="b" case_3="c"><AlwaysFailure/><AlwaysFailure/><AlwaysSuccess/><AlwaysFailure/></Switch3>"#, "S"),
        case("switch6 default", r#"<Switch6 variable="z" case_1="a" case_2="b" case_3="c" case_4="d" case_5="e" case_6="f"><AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><AlwaysSuccess/></Switch6>"#, "S"),
        case("skipped selected child", r#"<Switch2 variable="1" case_1="1" case_2="2"><AlwaysSuccess _skipIf="true"/><AlwaysFailure/><AlwaysFailure/></Switch2>"#, "K"),
        case("wrong child count at tick time", r#"<Switch2 variable="1" case_1="1" case_2="2"><AlwaysSuccess/></Switch2>"#, "E"),
        case("wrong child count at build time (strict)", r#"<Switch2 variable="1" case_1="1" case_2="2"><AlwaysSuccess/></Switch2>"#, "BUILD:3").strict(),
    ];
    v.extend(
        case(
            "trailing characters do not match (#1178)",
            &sw(r#"variable="1abc""#),
            "S",
        )
        .counts("d", 1, 1, 0)
        .both(),
    );
    run_all(v);
}
