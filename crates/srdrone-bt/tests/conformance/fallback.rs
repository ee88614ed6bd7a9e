use crate::harness::*;

#[test]
fn fallbacks() {
    let v = vec![
        case(
            "second succeeds",
            "<Fallback><AlwaysFailure/><AlwaysSuccess/></Fallback>",
            "S",
        ),
        case(
            "all fail",
            r#"<Fallback><Act name="a" out="F"/><Act name="b" out="F"/></Fallback>"#,
            "F",
        )
        .counts("a", 1, 1, 0)
        .counts("b", 1, 1, 0),
        case(
            "first success stops",
            r#"<Fallback><Act name="a"/><Act name="b"/></Fallback>"#,
            "S",
        )
        .counts("b", 0, 0, 0),
        case(
            "running keeps index",
            r#"<Fallback><Act name="a" out="RRS"/><Act name="b"/></Fallback>"#,
            "R R S",
        )
        .counts("b", 0, 0, 0),
        case(
            "failed child not re-ticked",
            r#"<Fallback><Act name="a" out="F"/><Act name="b" out="RS"/></Fallback>"#,
            "R S",
        )
        .counts("a", 1, 1, 0),
        case(
            "all skipped",
            r#"<Fallback><AlwaysFailure _skipIf="true"/><AlwaysFailure _skipIf="true"/></Fallback>"#,
            "K",
        ),
        case(
            "skipped then failure",
            r#"<Fallback><AlwaysSuccess _skipIf="true"/><AlwaysFailure/></Fallback>"#,
            "F",
        ),
        case(
            "async fallback yields",
            "<AsyncFallback><AlwaysFailure/><AlwaysSuccess/></AsyncFallback>",
            "R S",
        ),
        case(
            "async fallback once",
            "<AsyncFallback><AlwaysFailure/><AlwaysSuccess/></AsyncFallback>",
            "S",
        )
        .once(),
        case(
            "async fallback of three",
            "<AsyncFallback><AlwaysFailure/><AlwaysFailure/><AlwaysSuccess/></AsyncFallback>",
            "R R S",
        ),
        case(
            "async fallback all fail",
            "<AsyncFallback><AlwaysFailure/><AlwaysFailure/></AsyncFallback>",
            "R F",
        ),
        case(
            "condition changing while running is not seen",
            r#"<Fallback><Cond name="c" out="FS"/><Act name="a" out="RRS"/></Fallback>"#,
            "R R S",
        )
        .counts("c", 1, 0, 0),
        case(
            "fallback restarts after failure",
            r#"<Fallback><Act name="a" out="F"/><Act name="b" out="F"/></Fallback>"#,
            "F F",
        )
        .counts("a", 2, 2, 0),
        case(
            "transitions of a fallback",
            r#"<Fallback name="fb"><Act name="a" out="F"/><Act name="b"/></Fallback>"#,
            "S",
        )
        .trans("fb:IR a:IF b:IS a:FI b:SI fb:RS fb:SI"),
        case(
            "fallback with memory variant via SequenceWithMemory inside",
            r#"<Fallback><SequenceWithMemory><AlwaysSuccess/><AlwaysFailure/></SequenceWithMemory><AlwaysSuccess/></Fallback>"#,
            "R S",
        ),
    ];
    run_all(v);
}
