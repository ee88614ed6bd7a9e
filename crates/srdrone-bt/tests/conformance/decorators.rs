use crate::harness::*;

#[test]
fn decorators() {
    let v = vec![
        case("inverter success", "<Inverter><AlwaysSuccess/></Inverter>", "F"),
        case("inverter failure", "<Inverter><AlwaysFailure/></Inverter>", "S"),
        case("inverter passes running", r#"<Inverter><Act name="a" out="RS"/></Inverter>"#, "R F"),
        case("inverter passes skipped", r#"<Inverter><AlwaysSuccess _skipIf="true"/></Inverter>"#, "K"),
        case("inverter in a sequence", "<Sequence><Inverter><AlwaysFailure/></Inverter><AlwaysSuccess/></Sequence>", "S"),
        case("force success over failure", "<ForceSuccess><AlwaysFailure/></ForceSuccess>", "S"),
        case("force success over success", "<ForceSuccess><AlwaysSuccess/></ForceSuccess>", "S"),
        case("force success passes running", r#"<ForceSuccess><Act name="a" out="RF"/></ForceSuccess>"#, "R S"),
        case("force failure over success", "<ForceFailure><AlwaysSuccess/></ForceFailure>", "F"),
        case("force failure over failure", "<ForceFailure><AlwaysFailure/></ForceFailure>", "F"),
        case("completed child reset after decorator tick", r#"<Inverter name="inv"><Act name="a"/></Inverter>"#, "F")
            .trans("inv:IR a:IS inv:RF a:SI inv:FI"),
        case("repeat yields between sync successes", r#"<Repeat num_cycles="3"><Act name="a"/></Repeat>"#, "R R S")
            .counts("a", 3, 3, 0),
        case("repeat once completes in one call", r#"<Repeat num_cycles="3"><Act name="a"/></Repeat>"#, "S").once()
            .counts("a", 3, 3, 0),
        case("repeat zero cycles", r#"<Repeat num_cycles="0"><Act name="a"/></Repeat>"#, "S").counts("a", 0, 0, 0),
        case("repeat stops at failure", r#"<Repeat num_cycles="3"><Act name="a" out="SF"/></Repeat>"#, "R F"),
        case("repeat async child loops in the same tick", r#"<Repeat num_cycles="2"><Act name="a" out="RSRS"/></Repeat>"#, "R R S")
            .counts("a", 4, 2, 0),
        case("repeat forever", r#"<Repeat num_cycles="-1"><AlwaysSuccess/></Repeat>"#, "R R R R R"),
        case("repeat skipped child", r#"<Repeat num_cycles="2"><AlwaysSuccess _skipIf="true"/></Repeat>"#, "K"),
        case("repeat missing num_cycles", "<Repeat><AlwaysSuccess/></Repeat>", "E").err("num_cycles"),
        case("repeat from blackboard", r#"<Repeat num_cycles="{n}"><Act name="a"/></Repeat>"#, "S").once().set("n", "4")
            .counts("a", 4, 4, 0),
        case("retry yields between sync failures", r#"<RetryUntilSuccessful num_attempts="3"><AlwaysFailure/></RetryUntilSuccessful>"#, "R R F"),
        case("retry once", r#"<RetryUntilSuccessful num_attempts="3"><AlwaysFailure/></RetryUntilSuccessful>"#, "F").once(),
        case("retry until success", r#"<RetryUntilSuccessful num_attempts="5"><Act name="a" out="FFS"/></RetryUntilSuccessful>"#, "R R S")
            .counts("a", 3, 3, 0),
        case("retry zero attempts", r#"<RetryUntilSuccessful num_attempts="0"><Act name="a"/></RetryUntilSuccessful>"#, "F")
            .counts("a", 0, 0, 0),
        case("retry with post conditions", r#"<RetryUntilSuccessful num_attempts="5"><AlwaysFailure _onFailure="x += 1" _post="y += 1"/></RetryUntilSuccessful>"#, "F")
            .once().set("x", "0").set("y", "0").bb("x", "5").bb("y", "5"),
        case("retry re-reads num_attempts", r#"<RetryUntilSuccessful num_attempts="{n}"><Sequence><Script code="n := 4"/><Act name="a" out="F"/></Sequence></RetryUntilSuccessful>"#, "F")
            .once().set("n", "2").counts("a", 4, 4, 0),
        case("retry skipped child", r#"<RetryUntilSuccessful num_attempts="2"><AlwaysFailure _skipIf="true"/></RetryUntilSuccessful>"#, "K"),
        case("keep running until failure", r#"<KeepRunningUntilFailure><Act name="a" out="SSF"/></KeepRunningUntilFailure>"#, "R R F")
            .counts("a", 3, 3, 0),
        case("keep running passes running", r#"<KeepRunningUntilFailure><Act name="a" out="RF"/></KeepRunningUntilFailure>"#, "R F"),
        case("run once", r#"<RunOnce><Act name="a"/></RunOnce>"#, "S K K").counts("a", 1, 1, 0),
        case("run once then_skip false", r#"<RunOnce then_skip="false"><Act name="a" out="F"/></RunOnce>"#, "F F F").counts("a", 1, 1, 0),
        case("run once over a running child", r#"<RunOnce><Act name="a" out="RS"/></RunOnce>"#, "R S K"),
        case("run once in a sequence", r#"<Sequence><RunOnce><Act name="a"/></RunOnce><Act name="b"/></Sequence>"#, "S S")
            .counts("a", 1, 1, 0).counts("b", 2, 2, 0),
        case("precondition true", r#"<Precondition if="x == 1"><AlwaysSuccess/></Precondition>"#, "S").set("x", "1"),
        case("precondition false default else", r#"<Precondition if="x == 1"><Act name="a"/></Precondition>"#, "F").set("x", "2")
            .counts("a", 0, 0, 0),
        case("precondition else SUCCESS", r#"<Precondition if="x == 1" else="SUCCESS"><AlwaysFailure/></Precondition>"#, "S").set("x", "2"),
        case("precondition else RUNNING waits", r#"<ReactiveSequence><Script code="x := x + 1"/><Precondition if="x >= 3" else="RUNNING"><AlwaysSuccess/></Precondition></ReactiveSequence>"#, "R R S")
            .set("x", "0"),
        case("precondition else SKIPPED", r#"<Precondition if="false" else="SKIPPED"><AlwaysFailure/></Precondition>"#, "K"),
        case("precondition double equality", r#"<Precondition if="d == 1.5"><AlwaysSuccess/></Precondition>"#, "S").set("d", "1.5"),
        case("precondition string equality", r#"<Precondition if="s == 'hello'"><AlwaysSuccess/></Precondition>"#, "S").set("s", "hello"),
        case("precondition checked once while running", r#"<Precondition if="x == 1"><Sequence><Script code="x := 2"/><Act name="a" out="RRS"/></Sequence></Precondition>"#, "R R S")
            .set("x", "1"),
        case("precondition child runs several times under repeat", r#"<Repeat num_cycles="3"><Precondition if="true"><Act name="a"/></Precondition></Repeat>"#, "S")
            .once().counts("a", 3, 3, 0),
        case("precondition bad script", r#"<Precondition if="x =="><AlwaysSuccess/></Precondition>"#, "BUILD:if"),
        case("skip unless updated", r#"<SkipUnlessUpdated entry="x"><Act name="a"/></SkipUnlessUpdated>"#, "S K K")
            .set("x", "1").counts("a", 1, 1, 0),
        case("skip unless updated sees writes", r#"<Sequence><Script code="x := 1"/><SkipUnlessUpdated entry="{x}"><Act name="a"/></SkipUnlessUpdated></Sequence>"#, "S S")
            .counts("a", 2, 2, 0),
        case("skip unless updated keeps ticking running child", r#"<SkipUnlessUpdated entry="x"><Act name="a" out="RRS"/></SkipUnlessUpdated>"#, "R R S K")
            .set("x", "1"),
        case("wait value update", r#"<WaitValueUpdate entry="x"><Act name="a"/></WaitValueUpdate>"#, "S R R").set("x", "1"),
        case("was entry updated", r#"<WasEntryUpdated entry="x"/>"#, "S F F").set("x", "1"),
        case("was entry updated twice", r#"<Sequence><Script code="x := 1"/><WasEntryUpdated entry="x"/></Sequence>"#, "S S"),
        case("was entry updated, no entry", r#"<WasEntryUpdated entry="nothing"/>"#, "F"),
    ];
    run_all(v);
}
