//! Tick-overhead benchmarks on the workloads of spec §20 (BT.CPP anchors in
//! the crate README). Each benchmark ticks one tree once per iteration;
//! divide by the number of leaves for the per-child cost.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use srdrone_bt::{Factory, NodeDecl, NodeStatus, PortDecl, Tree, VecCollector};

const N: usize = 1000;

fn tree_of(f: &Factory, body: &str, n: usize, leaf: &str) -> Tree {
    let leaves: String = (0..n).map(|_| leaf).collect();
    let xml = format!(
        r#"<root BTCPP_format="4"><BehaviorTree ID="B"><{body}>{leaves}</{body}></BehaviorTree></root>"#
    );
    f.build_from_text(&xml).expect("bench tree builds")
}

fn factory() -> Factory {
    let mut f = Factory::new();
    f.register_simple_action(
        NodeDecl::action("ReadWrite")
            .port(PortDecl::input::<i32>("in"))
            .port(PortDecl::output::<i32>("out")),
        |ctx| {
            let v: i32 = ctx.get_input("in")?;
            ctx.set_output("out", v + 1)?;
            Ok(NodeStatus::Success)
        },
    );
    f
}

fn bench_ticks(c: &mut Criterion) {
    let f = factory();
    let mut g = c.benchmark_group("tick");
    g.throughput(Throughput::Elements(N as u64));
    let cases: Vec<(&str, Tree, NodeStatus)> = vec![
        (
            "sequence_1000_always_success",
            tree_of(&f, "Sequence", N, "<AlwaysSuccess/>"),
            NodeStatus::Success,
        ),
        (
            "fallback_1000_always_failure",
            tree_of(&f, "Fallback", N, "<AlwaysFailure/>"),
            NodeStatus::Failure,
        ),
        (
            "sequence_1000_port_read_write",
            {
                let mut t = tree_of(&f, "Sequence", N, r#"<ReadWrite in="{x}" out="{y}"/>"#);
                t.blackboard().set("x", 1i32).unwrap();
                t
            },
            NodeStatus::Success,
        ),
        (
            "sequence_1000_script",
            {
                let mut t = tree_of(&f, "Sequence", N, r#"<Script code="x := x + 1"/>"#);
                t.blackboard()
                    .set_value("x", srdrone_bt::Value::Int(0))
                    .unwrap();
                t
            },
            NodeStatus::Success,
        ),
        (
            "sequence_1000_false_skip_if",
            {
                let mut t = tree_of(&f, "Sequence", N, r#"<AlwaysSuccess _skipIf="x > 5"/>"#);
                t.blackboard()
                    .set_value("x", srdrone_bt::Value::Int(0))
                    .unwrap();
                t
            },
            NodeStatus::Success,
        ),
        (
            "sequence_1000_with_observer",
            {
                let mut t = tree_of(&f, "Sequence", N, "<AlwaysSuccess/>");
                t.add_observer(Box::new(Counter(0)));
                t
            },
            NodeStatus::Success,
        ),
    ];
    for (name, mut tree, want) in cases {
        assert_eq!(tree.tick_exactly_once().unwrap(), want, "{name}");
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| tree.tick_exactly_once().unwrap())
        });
    }
    g.finish();
    let _ = VecCollector::new();
}

struct Counter(u64);

impl srdrone_bt::Observer for Counter {
    fn on_transition(&mut self, _t: &srdrone_bt::Transition<'_>) {
        self.0 += 1;
    }
}

fn bench_build(c: &mut Criterion) {
    let f = factory();
    let mut g = c.benchmark_group("build");
    g.throughput(Throughput::Elements(N as u64 + 1));
    let plain: String = (0..N).map(|_| "<AlwaysSuccess/>").collect();
    let plain = format!(
        r#"<root BTCPP_format="4"><BehaviorTree ID="B"><Sequence>{plain}</Sequence></BehaviorTree></root>"#
    );
    let ported: String = (0..N)
        .map(|_| r#"<ReadWrite in="{x}" out="{y}"/>"#)
        .collect();
    let ported = format!(
        r#"<root BTCPP_format="4"><BehaviorTree ID="B"><Sequence>{ported}</Sequence></BehaviorTree></root>"#
    );
    for (name, xml) in [
        ("xml_1000_always_success", &plain),
        ("xml_1000_two_ports", &ported),
    ] {
        g.bench_function(BenchmarkId::new("parse_and_build", name), |b| {
            b.iter(|| f.build_from_text(xml).unwrap())
        });
        let doc = srdrone_bt::parse::parse_str(xml).unwrap();
        g.bench_function(BenchmarkId::new("build_only", name), |b| {
            b.iter(|| f.build(&doc, None).unwrap())
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = bench_ticks, bench_build
}
criterion_main!(benches);
