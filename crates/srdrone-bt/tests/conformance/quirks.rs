//! Each quirk of spec §16 as a named pair: compat reproduces BT.CPP 4.10,
//! strict applies the fix documented in the crate README.
use crate::harness::*;

#[test]
fn quirks() {
    let v = vec![
        // Q1: yields visible with tickExactlyOnce, invisible with tickOnce (both modes)
        case("Q1 memory sequence yields", "<SequenceWithMemory><AlwaysSuccess/><AlwaysSuccess/></SequenceWithMemory>", "R S"),
        case("Q1 memory sequence yields (strict)", "<SequenceWithMemory><AlwaysSuccess/><AlwaysSuccess/></SequenceWithMemory>", "R S").strict(),
        case("Q1 retry yields with tick_once is invisible", r#"<RetryUntilSuccessful num_attempts="3"><AlwaysFailure/></RetryUntilSuccessful>"#, "F").once().strict(),
        // Q2
        case("Q2 IfThenElse skipped condition (compat: error)", r#"<IfThenElse><AlwaysSuccess _skipIf="true"/><AlwaysSuccess/><AlwaysSuccess/></IfThenElse>"#, "E").err("unexpected"),
        case("Q2 IfThenElse skipped condition (strict: SKIPPED)", r#"<IfThenElse><AlwaysSuccess _skipIf="true"/><AlwaysSuccess/><AlwaysSuccess/></IfThenElse>"#, "K").strict(),
        // Q3
        case("Q3 WhileDoElse skipped condition (compat: IDLE error)", r#"<Sequence><WhileDoElse><AlwaysSuccess _skipIf="true"/><AlwaysSuccess/></WhileDoElse></Sequence>"#, "E").err("IDLE"),
        case("Q3 WhileDoElse skipped condition (strict: SKIPPED)", r#"<Sequence><WhileDoElse><AlwaysSuccess _skipIf="true"/><AlwaysSuccess/></WhileDoElse><AlwaysSuccess/></Sequence>"#, "S").strict(),
        // Q4
        case("Q4 KeepRunningUntilFailure skipped child (compat: RUNNING)", r#"<KeepRunningUntilFailure><AlwaysSuccess _skipIf="true"/></KeepRunningUntilFailure>"#, "R"),
        case("Q4 KeepRunningUntilFailure skipped child (strict: SKIPPED)", r#"<KeepRunningUntilFailure><AlwaysSuccess _skipIf="true"/></KeepRunningUntilFailure>"#, "K").strict(),
        // Q5: deterministic timeout on the tree clock (both modes)
        case("Q5 timeout on the injected clock", r#"<Timeout msec="30"><Sleep msec="1000"/></Timeout>"#, "R R R F").dt(10),
        case("Q5 timeout on the injected clock (strict)", r#"<Timeout msec="30"><Sleep msec="1000"/></Timeout>"#, "R R R F").dt(10).strict(),
        // Q6: kept in both modes (new child started before the old one is halted)
        case("Q6 start before halt (strict too)", r#"<ReactiveSequence><Act name="a" out="SR"/><Act name="b" out="R"/></ReactiveSequence>"#, "R R")
            .strict().trans("a:IS b:IR a:SI a:IR b:RI"),
        // Q7: both XML forms accepted as direct children of a reactive node
        case("Q7 explicit-form children of ReactiveSequence", r#"<ReactiveSequence><Condition ID="Cond"/><Action ID="Act" out="RS"/></ReactiveSequence>"#, "R S"),
        // Q8: _post not run on halt (both modes)
        case("Q8 _post not run on halt", r#"<Act name="a" out="R" _post="p := 1"/>"#, "R H").absent("p"),
        case("Q8 _post not run on halt (strict)", r#"<Act name="a" out="R" _post="p := 1"/>"#, "R H").strict().absent("p"),
        // Q9
        case("Q9 trailing garbage from a string entry (compat)", r#"<Sequence><SetBlackboard value="12abc" output_key="x"/><In value="{x}"/></Sequence>"#, "S"),
        case("Q9 trailing garbage from a string entry (strict)", r#"<Sequence><SetBlackboard value="12abc" output_key="x"/><In value="{x}"/></Sequence>"#, "E").strict(),
        // Q11
        case("Q11 missing BTCPP_format is accepted (compat)", r#"<root><BehaviorTree ID="T"><AlwaysSuccess/></BehaviorTree></root>"#, "S"),
        case("Q11 missing BTCPP_format is accepted with a warning (strict)", r#"<root><BehaviorTree ID="T"><AlwaysSuccess/></BehaviorTree></root>"#, "S").strict(),
        case("Q11 unsupported BTCPP_format is rejected", r#"<root BTCPP_format="5"><BehaviorTree ID="T"><AlwaysSuccess/></BehaviorTree></root>"#, "BUILD:BTCPP_format").strict(),
        // Q12 (ports.rs has the pair too)
        case("Q12 inout bound to a literal can still be read", r#"<SetBlackboard value="1" output_key="k"/>"#, "S").strict().bb("k", "1"),
        // Q13
        case("Q13 precondition latch survives halt (compat)",
            r#"<Sequence><Script code="x := x + 1"/><Precondition if="x == 1"><Act name="a" out="R"/></Precondition></Sequence>"#, "R H R")
            .set("x", "0").counts("a", 2, 2, 1),
        case("Q13 precondition latch cleared on halt (strict)",
            r#"<Sequence><Script code="x := x + 1"/><Precondition if="x == 1"><Act name="a" out="R"/></Precondition></Sequence>"#, "R H F")
            .strict().set("x", "0").counts("a", 1, 1, 1),
        // Q14
        case("Q14 RunOnce never re-arms (compat)", r#"<RunOnce><Act name="a"/></RunOnce>"#, "S K H K").counts("a", 1, 1, 0),
        case("Q14 RunOnce re-armed by tree halt (strict)", r#"<RunOnce><Act name="a"/></RunOnce>"#, "S K H S").strict().counts("a", 2, 2, 0),
        // Q15
        case("Q15 completed loop returns if_empty (compat)", r#"<LoopInt queue="1;2" if_empty="FAILURE" value="{v}"><AlwaysSuccess/></LoopInt>"#, "R R F"),
        case("Q15 completed loop succeeds (strict)", r#"<LoopInt queue="1;2" if_empty="FAILURE" value="{v}"><AlwaysSuccess/></LoopInt>"#, "R S").strict(),
        // Q16 (scripting.rs has separator, short-circuit and enum cases)
        case("Q16 booleans stay numbers in both modes", r#"<Script code="b := true"/>"#, "S").strict().bb("b", "1"),
        // Q17
        case("Q17 two-child IfThenElse keeps the failed condition (compat)",
            r#"<IfThenElse><Cond name="c" _failureIf="true"/><AlwaysSuccess/></IfThenElse>"#, "F S").counts("c", 1, 0, 0),
        case("Q17 two-child IfThenElse resets the condition (strict)",
            r#"<IfThenElse><Cond name="c" _failureIf="true"/><AlwaysSuccess/></IfThenElse>"#, "F F").strict().counts("c", 0, 0, 0),
        // Q18: skipped children of Parallel re-evaluated every tick (both modes)
        case("Q18 parallel re-evaluates skipped children",
            r#"<Parallel success_count="1"><ReactiveSequence><Script code="n := n + 1"/><Act name="b" out="R"/></ReactiveSequence><Act name="a" _skipIf="n &lt; 3"/></Parallel>"#, "R R S")
            .set("n", "0").strict().counts("a", 1, 1, 0).counts("b", 3, 1, 1),
        // Q19
        case("Q19 SequenceStar rejected (compat)", "<SequenceStar><AlwaysSuccess/></SequenceStar>", "BUILD:SequenceStar"),
        case("Q19 SequenceStar accepted as an alias (strict)", "<SequenceStar><AlwaysSuccess/></SequenceStar>", "S").strict(),
        case("Q19 RetryUntilSuccesful accepted as an alias (strict)", r#"<RetryUntilSuccesful num_attempts="2"><AlwaysSuccess/></RetryUntilSuccesful>"#, "S").strict(),
    ];
    run_all(v);
}
