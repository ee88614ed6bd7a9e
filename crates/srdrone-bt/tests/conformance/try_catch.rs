use crate::harness::*;

#[test]
fn try_catch() {
    let mut v = vec![
        case("all try children succeed", r#"<TryCatch><AlwaysSuccess/><AlwaysSuccess/><Act name="c"/></TryCatch>"#, "S")
            .counts("c", 0, 0, 0),
        case("second fails, catch runs", r#"<TryCatch><AlwaysSuccess/><AlwaysFailure/><Act name="c"/></TryCatch>"#, "F")
            .counts("c", 1, 1, 0),
        case("first fails, later try children skipped", r#"<TryCatch><AlwaysFailure/><Act name="b"/><Act name="c"/></TryCatch>"#, "F")
            .counts("b", 0, 0, 0).counts("c", 1, 1, 0),
        case("catch failure still FAILURE", r#"<TryCatch><AlwaysFailure/><Act name="c" out="F"/></TryCatch>"#, "F"),
        case("try running", r#"<TryCatch><Act name="a" out="RS"/><AlwaysSuccess/><Act name="c"/></TryCatch>"#, "R S"),
        case("catch running", r#"<TryCatch><AlwaysFailure/><Act name="c" out="RS"/></TryCatch>"#, "R F")
            .counts("c", 2, 1, 0),
        case("re-executed after failure", r#"<TryCatch><AlwaysFailure/><Act name="c"/></TryCatch>"#, "F F")
            .counts("c", 2, 2, 0),
        case("re-executed after success", r#"<TryCatch><Act name="a"/><Act name="c"/></TryCatch>"#, "S S")
            .counts("a", 2, 2, 0).counts("c", 0, 0, 0),
        case("catch_on_halt runs the catch once", r#"<TryCatch catch_on_halt="true"><Act name="a" out="R"/><Act name="c"/></TryCatch>"#, "R H")
            .counts("a", 1, 1, 1).counts("c", 1, 1, 0),
        case("no catch on halt by default", r#"<TryCatch><Act name="a" out="R"/><Act name="c"/></TryCatch>"#, "R H")
            .counts("a", 1, 1, 1).counts("c", 0, 0, 0),
        case("catch not re-run when halted in catch mode", r#"<TryCatch catch_on_halt="true"><AlwaysFailure/><Act name="c" out="R"/></TryCatch>"#, "R H")
            .counts("c", 1, 1, 1),
        case("all try children skipped", r#"<TryCatch><AlwaysSuccess _skipIf="true"/><Act name="c"/></TryCatch>"#, "K"),
        case("async catch in a sequence", r#"<Sequence><TryCatch><AlwaysFailure/><Act name="c" out="RS"/></TryCatch><Act name="after"/></Sequence>"#, "R F")
            .counts("after", 0, 0, 0),
    ];
    v.extend(
        case(
            "fewer than two children",
            "<TryCatch><AlwaysSuccess/></TryCatch>",
            "BUILD:at least 2",
        )
        .both(),
    );
    run_all(v);
}
