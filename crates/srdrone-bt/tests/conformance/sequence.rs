use crate::harness::*;

#[test]
fn sequences() {
    let mut v = vec![
        case("three successes", "<Sequence><AlwaysSuccess/><AlwaysSuccess/><AlwaysSuccess/></Sequence>", "S"),
        case("failure stops", r#"<Sequence><Act name="a"/><Act name="b" out="F"/><Act name="c"/></Sequence>"#, "F")
            .counts("a", 1, 1, 0).counts("b", 1, 1, 0).counts("c", 0, 0, 0),
        case("running keeps index", r#"<Sequence><Act name="a"/><Act name="b" out="RRS"/></Sequence>"#, "R R S")
            .counts("a", 1, 1, 0).counts("b", 3, 1, 0),
        case("failure restarts from first", r#"<Sequence><Act name="a"/><Act name="b" out="F"/></Sequence>"#, "F F")
            .counts("a", 2, 2, 0),
        case("condition not re-checked while action runs", r#"<Sequence><Cond name="c"/><Act name="a" out="RS"/></Sequence>"#, "R S")
            .counts("c", 1, 0, 0),
        case("condition turning false is not seen", r#"<Sequence><Cond name="c" out="SF"/><Act name="a" out="RRS"/></Sequence>"#, "R R S")
            .counts("c", 1, 0, 0),
        case("all skipped", r#"<Sequence><AlwaysSuccess _skipIf="true"/><AlwaysFailure _skipIf="true"/></Sequence>"#, "K"),
        case("skipped then failure", r#"<Sequence><AlwaysSuccess _skipIf="true"/><AlwaysFailure/></Sequence>"#, "F"),
        case("skipped then success", r#"<Sequence><AlwaysFailure _skipIf="true"/><AlwaysSuccess/></Sequence>"#, "S"),
        case("async sequence yields", "<AsyncSequence><AlwaysSuccess/><AlwaysSuccess/></AsyncSequence>", "R S"),
        case("async sequence once", "<AsyncSequence><AlwaysSuccess/><AlwaysSuccess/></AsyncSequence>", "S").once(),
        case("async sequence of three", "<AsyncSequence><AlwaysSuccess/><AlwaysSuccess/><AlwaysSuccess/></AsyncSequence>", "R R S"),
        case("async sequence no yield after running child", r#"<AsyncSequence><Act name="a" out="RS"/><Act name="b"/></AsyncSequence>"#, "R S")
            .counts("b", 1, 1, 0),
        case("async sequence failure", "<AsyncSequence><AlwaysSuccess/><AlwaysFailure/></AsyncSequence>", "R F"),
        case("memory sequence yields", "<SequenceWithMemory><AlwaysSuccess/><AlwaysSuccess/><AlwaysSuccess/></SequenceWithMemory>", "R R S"),
        case("memory sequence once", "<SequenceWithMemory><AlwaysSuccess/><AlwaysSuccess/><AlwaysSuccess/></SequenceWithMemory>", "S").once(),
        case("memory sequence retries the failed child only",
            r#"<SequenceWithMemory><Act name="a"/><Act name="b" out="FS"/><Act name="c"/></SequenceWithMemory>"#, "R F R S")
            .counts("a", 1, 1, 0).counts("b", 2, 2, 0).counts("c", 1, 1, 0),
        case("issue 636: counter condition in memory sequence",
            r#"<SequenceWithMemory><Act name="a"/><ScriptCondition code="var += 1; var >= 5"/></SequenceWithMemory>"#, "R F F F F S")
            .set("var", "0").bb("var", "5").counts("a", 1, 1, 0),
        case("nested sequences", r#"<Sequence><Sequence><AlwaysSuccess/><AlwaysSuccess/></Sequence><Sequence><AlwaysSuccess/><Act name="a" out="RS"/></Sequence></Sequence>"#, "R S"),
        case("transitions of a sequence", r#"<Sequence name="seq"><Act name="a"/></Sequence>"#, "S")
            .trans("seq:IR a:IS a:SI seq:RS seq:SI"),
        case("error in a leaf aborts the tick", r#"<Sequence><Act name="a" out="E"/></Sequence>"#, "E").err("a"),
        case("sync action returning RUNNING is an error", r#"<Sequence><SyncAct name="s" out="R"/></Sequence>"#, "E").err("RUNNING"),
        case("leaf returning SKIPPED is an error", r#"<Sequence><Act name="a" out="K"/></Sequence>"#, "E"),
        case("sequence restarts after success", r#"<Sequence><Act name="a"/><Act name="b"/></Sequence>"#, "S S")
            .counts("a", 2, 2, 0).counts("b", 2, 2, 0),
    ];
    v.extend(case("explicit form", r#"<Control ID="Sequence"><Action ID="Act" name="a"/><Condition ID="Cond" name="c"/></Control>"#, "S").both());
    run_all(v);
}
