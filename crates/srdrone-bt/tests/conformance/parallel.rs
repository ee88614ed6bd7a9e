use crate::harness::*;

#[test]
fn parallel_nodes() {
    let v = vec![
        case("threshold reached before later children", r#"<Parallel success_count="2"><AlwaysSuccess/><AlwaysSuccess/><Act name="a" out="R"/></Parallel>"#, "S")
            .counts("a", 0, 0, 0),
        case("default needs all; completed child not re-ticked", r#"<Parallel><Act name="a" out="RS"/><Act name="b"/></Parallel>"#, "R S")
            .counts("b", 1, 1, 0),
        case("default failure_count 1", r#"<Parallel><AlwaysFailure/><Act name="b" out="R"/></Parallel>"#, "F")
            .counts("b", 0, 0, 0),
        case("success_count 1 halts the other child", r#"<Parallel success_count="1"><Act name="a" out="RR"/><Act name="b" out="RS"/></Parallel>"#, "R S")
            .counts("a", 2, 1, 1),
        case("success_count -2 of three", r#"<Parallel success_count="-2" failure_count="2"><AlwaysSuccess/><AlwaysFailure/><Act name="a" out="RS"/></Parallel>"#, "R S"),
        case("success impossible fails early", r#"<Parallel success_count="2" failure_count="3"><AlwaysFailure/><AlwaysFailure/><Act name="a" out="R"/></Parallel>"#, "F")
            .counts("a", 0, 0, 0),
        case("success_count above children is an error", r#"<Parallel success_count="3"><AlwaysSuccess/><AlwaysSuccess/></Parallel>"#, "E").err("never succeed"),
        case("failure_count above children is an error", r#"<Parallel failure_count="4"><AlwaysSuccess/><AlwaysSuccess/></Parallel>"#, "E").err("never fail"),
        case("skipped counts toward negative success_count", r#"<Parallel><AlwaysSuccess _skipIf="true"/><AlwaysSuccess/></Parallel>"#, "S"),
        case("skipped does not count toward positive success_count", r#"<Parallel success_count="2"><AlwaysSuccess _skipIf="true"/><AlwaysSuccess/></Parallel>"#, "R R"),
        case("all skipped, positive threshold", r#"<Parallel success_count="2"><AlwaysSuccess _skipIf="true"/><AlwaysSuccess _skipIf="true"/></Parallel>"#, "K"),
        case("all skipped satisfy a negative threshold", r#"<Parallel><AlwaysSuccess _skipIf="true"/><AlwaysSuccess _skipIf="true"/></Parallel>"#, "S"),
        case("failure_count -1 needs all to fail", r#"<Parallel success_count="2" failure_count="-1"><AlwaysFailure/><Act name="a" out="RF"/></Parallel>"#, "F"),
        case("parallel all: one failure fails", "<ParallelAll><AlwaysSuccess/><AlwaysFailure/></ParallelAll>", "F"),
        case("parallel all: all succeed", "<ParallelAll><AlwaysSuccess/><AlwaysSuccess/></ParallelAll>", "S"),
        case("parallel all never stops early", r#"<ParallelAll><AlwaysFailure/><Act name="a" out="RS"/></ParallelAll>"#, "R F")
            .counts("a", 2, 1, 0),
        case("parallel all max_failures 2", r#"<ParallelAll max_failures="2"><Act name="a" out="RS"/><AlwaysFailure/></ParallelAll>"#, "R S"),
        case("parallel all max_failures -1 means all", r#"<ParallelAll max_failures="-1"><AlwaysFailure/><AlwaysSuccess/></ParallelAll>"#, "S"),
        case("parallel all too many max_failures", r#"<ParallelAll max_failures="3"><AlwaysFailure/><AlwaysSuccess/></ParallelAll>"#, "E"),
        case("parallel all all skipped", r#"<ParallelAll><AlwaysSuccess _skipIf="true"/></ParallelAll>"#, "K"),
        case("issue 819: conditions under sleeping sequences ticked once",
            r#"<Parallel><Sequence><Cond name="c"/><Sleep msec="100"/></Sequence><Sequence><Cond name="d"/><Sleep msec="200"/></Sequence></Parallel>"#, "R R S")
            .dt(100).counts("c", 1, 0, 0).counts("d", 1, 0, 0),
        case("issue 819: reactive sequences re-tick their conditions",
            r#"<Parallel><ReactiveSequence><Cond name="c"/><Sleep msec="100"/></ReactiveSequence><ReactiveSequence><Cond name="d"/><Sleep msec="200"/></ReactiveSequence></Parallel>"#, "R R S")
            .dt(100).counts("c", 2, 0, 0).counts("d", 3, 0, 0),
        case("parallel thresholds from blackboard", r#"<Parallel success_count="{n}"><AlwaysSuccess/><Act name="a" out="R"/></Parallel>"#, "S")
            .set("n", "1"),
    ];
    run_all(v);
}
