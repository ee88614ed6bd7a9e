//! Heap bytes per node, measured with a counting global allocator: the
//! live heap held by a built tree (Sequence of N leaves) divided by its
//! node count. Run with `cargo bench -p srdrone-bt --bench heap`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

use srdrone_bt::{Factory, NodeDecl, NodeStatus, PortDecl};

struct Counting;

static LIVE: AtomicIsize = AtomicIsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        LIVE.fetch_add(l.size() as isize, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        LIVE.fetch_add(new as isize - l.size() as isize, Ordering::Relaxed);
        unsafe { System.realloc(p, l, new) }
    }
}

#[global_allocator]
static A: Counting = Counting;

fn main() {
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
    const N: usize = 1000;
    for (name, leaf) in [
        ("AlwaysSuccess", "<AlwaysSuccess/>"),
        ("two remapped ports", r#"<ReadWrite in="{x}" out="{y}"/>"#),
        ("Script x := x + 1", r#"<Script code="x := x + 1"/>"#),
    ] {
        let leaves: String = (0..N).map(|_| leaf).collect();
        let xml = format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="B"><Sequence>{leaves}</Sequence></BehaviorTree></root>"#
        );
        let doc = srdrone_bt::parse::parse_str(&xml).unwrap();
        let before = LIVE.load(Ordering::Relaxed);
        let tree = f.build(&doc, None).unwrap();
        let after = LIVE.load(Ordering::Relaxed);
        let nodes = tree.node_count();
        println!(
            "heap/{name}: {} bytes live for {nodes} nodes = {:.0} B/node",
            after - before,
            (after - before) as f64 / nodes as f64
        );
        drop(tree);
    }
}
