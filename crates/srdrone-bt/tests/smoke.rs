use std::cell::RefCell;
use std::rc::Rc;
use std::time::Duration;

use srdrone_bt::*;

#[derive(Debug, Clone, PartialEq)]
struct Pos3 {
    x: f64,
    y: f64,
    z: f64,
}

impl PortValue for Pos3 {
    const TYPE_NAME: &'static str = "Position3D";
    fn parse_port(text: &str) -> Result<Self, String> {
        let v: Vec<f64> = text
            .split(';')
            .map(|p| p.trim().parse::<f64>().map_err(|e| e.to_string()))
            .collect::<Result<_, _>>()?;
        match v[..] {
            [x, y, z] => Ok(Pos3 { x, y, z }),
            _ => Err("expected x;y;z".into()),
        }
    }
    fn to_port_string(&self) -> String {
        format!("{};{};{}", self.x, self.y, self.z)
    }
}

struct Fly {
    log: Rc<RefCell<Vec<String>>>,
    until: Duration,
}

impl StatefulAction for Fly {
    fn on_start(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        let p: Pos3 = ctx.get_input("coordinates")?;
        self.until = ctx.now() + Duration::from_millis(30);
        self.log
            .borrow_mut()
            .push(format!("start {}", p.to_port_string()));
        Ok(NodeStatus::Running)
    }
    fn on_running(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        if ctx.now() >= self.until {
            ctx.set_output("reached", ctx.get_input::<Pos3>("coordinates")?)?;
            Ok(NodeStatus::Success)
        } else {
            ctx.request_deadline(self.until);
            Ok(NodeStatus::Running)
        }
    }
    fn on_halted(&mut self, _ctx: &mut LeafCtx<'_>) {
        self.log.borrow_mut().push("halted".into());
    }
}

#[test]
fn stateful_action_with_ports() {
    let log = Rc::new(RefCell::new(Vec::new()));
    let mut f = Factory::new();
    let l2 = log.clone();
    f.register_stateful_action(
        NodeDecl::action("FlyTo")
            .description("fly")
            .port(
                PortDecl::input::<Pos3>("coordinates")
                    .unit("m")
                    .format("x;y;z"),
            )
            .port(PortDecl::output::<Pos3>("reached")),
        move |_| Fly {
            log: l2.clone(),
            until: Duration::ZERO,
        },
    );
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree">
      <Sequence><FlyTo coordinates="1;2;1.5" reached="{r}"/><Script code="done := 1"/></Sequence>
    </BehaviorTree></root>"#;
    let mut tree = f.build_from_text(xml).unwrap();
    let c = VecCollector::new();
    tree.add_observer(Box::new(c.clone()));
    let s = tree
        .tick_while_running(Duration::from_millis(10), 100)
        .unwrap();
    assert_eq!(s, NodeStatus::Success);
    assert_eq!(tree.blackboard().get::<Pos3>("r").unwrap().z, 1.5);
    assert_eq!(tree.blackboard().get::<i64>("done").unwrap(), 1);
    assert_eq!(log.borrow()[0], "start 1;2;1.5");
    assert!(!c.records().is_empty());
    let bad = f
        .build_from_text(&xml.replace("1;2;1.5", "1;2"))
        .unwrap_err();
    assert!(bad.to_string().contains("coordinates"), "{bad}");
    let nodes = tree.nodes();
    assert_eq!(nodes[1].def_path, "MainTree/Sequence[0]/FlyTo[0]");
    assert_eq!(nodes[1].path, "FlyTo::2");
}
