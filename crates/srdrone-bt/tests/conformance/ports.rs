use crate::harness::*;

#[test]
fn ports_and_type_rules() {
    let mut v = vec![
        case("output then input through a key", r#"<Sequence><Out value="{x}"/><In value="{x}"/></Sequence>"#, "S").bb("x", "42"),
        case("input literal", r#"<In value="5"/>"#, "S"),
        case("input literal that does not convert", r#"<In value="abc"/>"#, "BUILD:cannot be converted"),
        case("input from an empty entry", r#"<In value="{nothing}"/>"#, "F"),
        case("undeclared port", r#"<In value="1" foo="2"/>"#, "BUILD:port `foo` is not declared"),
        case("undeclared port lists the declared ones", r#"<In valu="1"/>"#, "BUILD:declared: value"),
        case("attributes starting with _ are ignored", r#"<In value="1" _description="hello" _uid="3"/>"#, "S"),
        case("whitespace inside braces (#605)", r#"<Sequence><Out value="{ x }"/><In value="{x}"/></Sequence>"#, "S").bb("x", "42"),
        case("equals shorthand", r#"<Sequence><Out value="{=}"/><In value="{=}"/></Sequence>"#, "S").bb("value", "42"),
        case("root key in a port", r#"<Out value="{@r}"/>"#, "S").bb("r", "42"),
        case("type conflict between ports (rule 7)", r#"<Sequence><Out value="{x}"/><Delay delay_msec="{x}"><AlwaysSuccess/></Delay></Sequence>"#, "BUILD:first used with type"),
        case("string port may share a typed key", r#"<Sequence><Out value="{x}"/><InStr value="{x}"/></Sequence>"#, "S"),
        case("string entry is a universal donor (rule 3)", r#"<Sequence><SetBlackboard value="42" output_key="x"/><In value="{x}"/></Sequence>"#, "S"),
        case("text into an entry typed by a port fails", r#"<Sequence><SetBlackboard value="forty" output_key="x"/><In value="{x}"/></Sequence>"#, "E"),
        case("SetBlackboard copies the entry with its type", r#"<Sequence><Out value="{a}"/><SetBlackboard value="{a}" output_key="b"/><In value="{b}"/></Sequence>"#, "S")
            .bb("b", "42"),
        case("SetBlackboard converts into a typed entry", r#"<Sequence><Out value="{x}"/><SetBlackboard value="7" output_key="x"/><In value="{x}"/></Sequence>"#, "S")
            .bb("x", "7"),
        case("SetBlackboard bad text for a typed entry", r#"<Sequence><Out value="{x}"/><SetBlackboard value="seven" output_key="x"/></Sequence>"#, "E"),
        case("SetBlackboard empty value fails", r#"<SetBlackboard value="" output_key="x"/>"#, "F"),
        case("SetBlackboard from a missing entry", r#"<SetBlackboard value="{nothing}" output_key="x"/>"#, "E"),
        case("UnsetBlackboard removes the entry", r#"<Sequence><Out value="{x}"/><UnsetBlackboard key="x"/></Sequence>"#, "S").absent("x"),
        case("UnsetBlackboard then input fails", r#"<Sequence><Out value="{x}"/><UnsetBlackboard key="x"/><In value="{x}"/></Sequence>"#, "F"),
        case("default port values apply", "<Parallel><AlwaysSuccess/><AlwaysSuccess/></Parallel>", "S"),
        case("script writes convert into a typed entry", r#"<Sequence><Out value="{x}"/><Script code="x := x + 1"/><In value="{x}"/></Sequence>"#, "S")
            .bb("x", "43"),
        case("script string into an int entry fails", r#"<Sequence><Out value="{x}"/><Script code="x := 'abc'"/></Sequence>"#, "E"),
        case("script fractional into an int entry fails", r#"<Sequence><Out value="{x}"/><Script code="x := 3.5"/></Sequence>"#, "E"),
        case("script numeric string into an int entry", r#"<Sequence><Out value="{x}"/><Script code="x := '12'"/><In value="{x}"/></Sequence>"#, "S").bb("x", "12"),
        case("generic entry may change type", r#"<Script code="x := 1; x := 'a'"/>"#, "S").bb("x", "a"),
        case("negative literal into unsigned port", r#"<Delay delay_msec="-5"><AlwaysSuccess/></Delay>"#, "BUILD:delay_msec"),
    ];
    v.extend(
        case("output bound to a literal", r#"<Out value="x"/>"#, "E")
            .err("literal")
            .both()
            .into_iter()
            .map(|c| {
                if c.mode == srdrone_bt::Mode::Strict {
                    case(
                        "output bound to a literal (strict, Q12)",
                        r#"<Out value="x"/>"#,
                        "BUILD:literal",
                    )
                    .strict()
                } else {
                    c
                }
            }),
    );
    v.push(case(
        "trailing garbage literal accepted (compat, Q9)",
        r#"<In value="12abc"/>"#,
        "S",
    ));
    v.push(
        case(
            "trailing garbage literal rejected (strict, Q9)",
            r#"<In value="12abc"/>"#,
            "BUILD:12abc",
        )
        .strict(),
    );
    run_all(v);
}
