use crate::harness::*;

#[test]
fn timing_on_the_tree_clock() {
    let v = vec![
        case("sleep", r#"<Sleep msec="100"/>"#, "R R S").dt(50),
        case("sleep zero", r#"<Sleep msec="0"/>"#, "S"),
        case("sleep does not advance on its own", r#"<Sleep msec="100"/>"#, "R R R R"),
        case("sleep restarts after completion", r#"<Sleep msec="100"/>"#, "R S R S").dt(100),
        case("sleep halted and restarted", r#"<Sleep msec="100"/>"#, "R H R R S").dt(60),
        case("delay", r#"<Delay delay_msec="100"><Act name="a"/></Delay>"#, "R R S").dt(50).counts("a", 1, 1, 0),
        case("delay then running child", r#"<Delay delay_msec="100"><Act name="a" out="RS"/></Delay>"#, "R R S").dt(100),
        case("delay re-arms after completion", r#"<Delay delay_msec="100"><Act name="a"/></Delay>"#, "R S R S").dt(100)
            .counts("a", 2, 2, 0),
        case("delay zero still yields once", r#"<Delay delay_msec="0"><AlwaysSuccess/></Delay>"#, "R S"),
        case("delay halted resets the timer", r#"<Delay delay_msec="100"><Act name="a"/></Delay>"#, "R H R R S").dt(60),
        case("timeout triggered", r#"<Timeout msec="100"><Act name="a" out="R"/></Timeout>"#, "R R F").dt(50)
            .counts("a", 2, 1, 1),
        case("timeout not triggered", r#"<Timeout msec="100"><Act name="a" out="RS"/></Timeout>"#, "R S").dt(50)
            .counts("a", 2, 1, 0),
        case("timeout zero means none", r#"<Timeout msec="0"><Act name="a" out="RRRS"/></Timeout>"#, "R R R S").dt(1000),
        case("timeout with synchronous child", r#"<Timeout msec="10"><AlwaysSuccess/></Timeout>"#, "S S").dt(100),
        case("timeout inside retry (issue 57)", r#"<RetryUntilSuccessful num_attempts="2"><Timeout msec="100"><Act name="a" out="R"/></Timeout></RetryUntilSuccessful>"#, "R R R R F")
            .dt(60).counts("a", 4, 2, 2),
        case("timeout restarts after triggering", r#"<Timeout msec="100"><Act name="a" out="R"/></Timeout>"#, "R F R F").dt(100)
            .counts("a", 2, 2, 2),
        case("sleep in a sequence", r#"<Sequence><Sleep msec="30"/><Act name="a"/></Sequence>"#, "R R S").dt(20),
    ];
    run_all(v);
}

#[test]
fn next_deadline_and_tick_while_running() {
    use srdrone_bt::*;
    use std::time::Duration;
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="T"><Sequence><Sleep msec="250"/><Delay delay_msec="100"><AlwaysSuccess/></Delay></Sequence></BehaviorTree></root>"#;
    let clock = ManualClock::new();
    let mut tree = Factory::new()
        .build_from_text(xml)
        .unwrap()
        .with_manual_clock(clock.clone());
    assert_eq!(tree.tick_exactly_once().unwrap(), NodeStatus::Running);
    assert_eq!(tree.next_deadline(), Some(Duration::from_millis(250)));
    // a long period: the wait ends at each deadline
    let s = tree
        .tick_while_running(Duration::from_secs(10), 100)
        .unwrap();
    assert_eq!(s, NodeStatus::Success);
    assert_eq!(clock.now(), Duration::from_millis(350));
    assert_eq!(tree.next_deadline(), None);
}
