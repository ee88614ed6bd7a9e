use crate::harness::*;

fn s(code: &str) -> String {
    format!(r#"<Script code="{code}"/>"#)
}

fn c(code: &str) -> String {
    format!(r#"<ScriptCondition code="{code}"/>"#)
}

#[test]
fn scripting() {
    let mut v = vec![
        case("precedence", &s("x := 1 + 2 * 3"), "S").bb("x", "7"),
        case("left associativity (#1029)", &s("x := 10 - 4 - 3"), "S").bb("x", "3"),
        case("division", &s("x := 5 / 2"), "S").bb("x", "2.5"),
        case("division by zero is IEEE", &s("x := 1 / 0"), "S").bb("x", "inf"),
        case("parentheses", &s("x := (1 + 2) * 3"), "S").bb("x", "9"),
        case("unary minus binds tighter", &s("x := -2 * 3"), "S").bb("x", "-6"),
        case("negative number comparison (#832)", &c("-3 &lt; -2"), "S"),
        case(
            "string concatenation with ..",
            &s("x := 'a' .. 1 .. 'b'"),
            "S",
        )
        .bb("x", "a1b"),
        case("string plus string", &s("x := 'a' + 'b'"), "S").bb("x", "ab"),
        case("string plus number fails", &s("x := 'a' + 1"), "E"),
        case("chained comparison true", &c("3 > 2 > 1"), "S"),
        case("chained comparison false", &c("1 &lt; 3 &lt; 2"), "F"),
        case("ternary", &s("x := 1 > 2 ? 'a' : 'b'"), "S").bb("x", "b"),
        case(
            "nested ternary groups right",
            &s("x := 0 ? 1 : 0 ? 2 : 3"),
            "S",
        )
        .bb("x", "3"),
        case("ternary on a string", &s("x := 'a' ? 1 : 2"), "S").bb("x", "1"),
        case("not", &c("!0"), "S"),
        case("not on a string fails", &c("!'a'"), "E"),
        case("bitwise and", &s("x := 6 &amp; 3"), "S").bb("x", "2"),
        case("bitwise or", &s("x := 6 | 1"), "S").bb("x", "7"),
        case("bitwise xor", &s("x := 6 ^ 3"), "S").bb("x", "5"),
        case("complement", &s("x := ~0"), "S").bb("x", "-1"),
        case("bitwise on a double fails", &s("x := 1.5 &amp; 1"), "E").err("integer"),
        case("string equals number", &c("'3' == 3"), "S"),
        case("'true' equals 1", &c("'true' == 1"), "S"),
        case(
            "string that is not a number vs number fails",
            &c("'abc' == 3"),
            "E",
        ),
        case("string comparison is lexical", &c("'abc' &lt; 'abd'"), "S"),
        case("float equality tolerance", &c("0.1 + 0.2 == 0.3"), "S"),
        case("enum value", &s("x := GREEN"), "S").bb("x", "2"),
        case("enum comparison", &c("RED == 1"), "S"),
        case("string enum name vs number", &c("'BLUE' == 3"), "S"),
        case("unknown variable", &s("x := y + 1"), "E").err("variable not found: y"),
        case("self-reference on a new key", &s("x := x + 1"), "E").err("not initialized"),
        case("= needs an existing entry", &s("x = 1"), "E").err(":="),
        case("= on an existing entry", &s("x = 2"), "S")
            .set("x", "1")
            .bb("x", "2"),
        case("+= concatenates strings", &s("t += 'b'"), "S")
            .set("t", "a")
            .bb("t", "ab"),
        case("-= on a string fails", &s("t -= 'b'"), "E").set("t", "a"),
        case("compound operators", &s("x -= 3; x *= 2; x /= 7"), "S")
            .set("x", "10")
            .bb("x", "2"),
        case("compound on a missing entry", &s("x += 1"), "E"),
        case("value of the last statement", &c("a := 1; a == 1"), "S"),
        case("newlines are whitespace", &s("a := 1;&#10;b := 2"), "S").bb("b", "2"),
        case("hex literal", &s("x := 0x1F"), "S").bb("x", "31"),
        case("exponent literal", &s("x := 1e3"), "S").bb("x", "1000"),
        case("booleans are numbers", &s("x := true + true"), "S").bb("x", "2"),
        case("logical operators", &c("1 &amp;&amp; (0 || 2)"), "S"),
        case("logical on a string fails", &c("'a' &amp;&amp; 1"), "E"),
        case(
            "precedence of comparison and logic",
            &s("x := 1 + 2 == 3 &amp;&amp; 4 > 3"),
            "S",
        )
        .bb("x", "1"),
        case("empty script", &s(""), "BUILD:empty"),
        case("only separators", &s(" ; ; "), "BUILD:empty"),
        case(
            "real without digits after the dot",
            &s("x := 65."),
            "BUILD:",
        ),
        case(
            "double quotes are not strings",
            r#"<Script code='x := "a"'/>"#,
            "BUILD:single quotes",
        ),
        case("unterminated string", &s("x := 'abc"), "BUILD:unterminated"),
        case("unbalanced parenthesis", &s("x := (1 + 2"), "BUILD:)"),
        case("ScriptCondition string result", &c("'true'"), "S"),
        case(
            "script from a blackboard entry",
            r#"<Script code="{prog}"/>"#,
            "S",
        )
        .set("prog", "y := 4")
        .bb("y", "4"),
        case(
            "ScriptCondition from a blackboard entry",
            r#"<ScriptCondition code="{prog}"/>"#,
            "F",
        )
        .set("prog", "2 > 3"),
        case("root key in scripts", &s("@r := 1; x := @r + 1"), "S").bb("x", "2"),
    ];
    v.extend(
        case("no statement separator (compat)", &s("a := 1 b := 2"), "S")
            .bb("b", "2")
            .both()
            .into_iter()
            .map(|c| {
                if c.mode == srdrone_bt::Mode::Strict {
                    case(
                        "no statement separator (strict, Q16)",
                        &s("a := 1 b := 2"),
                        "BUILD:expected `;`",
                    )
                    .strict()
                } else {
                    c
                }
            }),
    );
    v.push(
        case(
            "no short-circuit (compat, Q16)",
            &s("r := 0 &amp;&amp; (z := 1)"),
            "S",
        )
        .bb("z", "1"),
    );
    v.push(
        case(
            "short-circuit (strict, Q16)",
            &s("r := 0 &amp;&amp; (z := 1)"),
            "S",
        )
        .strict()
        .absent("z"),
    );
    v.push(
        case("or short-circuit (strict)", &s("r := 1 || (z := 1)"), "S")
            .strict()
            .absent("z")
            .bb("r", "1"),
    );
    v.push(case(
        "assignment to a non-key fails at run time (compat)",
        &s("1 := 2"),
        "E",
    ));
    v.push(
        case(
            "assignment to a non-key fails at build (strict)",
            &s("1 := 2"),
            "BUILD:left side",
        )
        .strict(),
    );
    v.push(
        case(
            "enum names cannot be assigned (strict, Q16)",
            &s("RED := 5"),
            "BUILD:enum",
        )
        .strict(),
    );
    v.push(
        case(
            "enum names shadow keys (compat, Q16)",
            &s("RED := 5; x := RED"),
            "S",
        )
        .bb("x", "1"),
    );
    run_all(v);
}
