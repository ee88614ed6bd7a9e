//! The example of LEAF_API.md, compiled and run.

use std::cell::RefCell;
use std::rc::Rc;
use std::time::Duration;

use srdrone_bt::{
    Factory, LeafCtx, ManualClock, NodeDecl, NodeError, NodeStatus, PortDecl, PortValue,
    StatefulAction,
};

// 1. A port type with its string form "x;y;z".
#[derive(Debug, Clone, PartialEq)]
pub struct Position3D {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl PortValue for Position3D {
    const TYPE_NAME: &'static str = "Position3D";
    fn parse_port(text: &str) -> Result<Self, String> {
        let v: Vec<f64> = text
            .split(';')
            .map(|p| p.trim().parse::<f64>().map_err(|e| format!("`{p}`: {e}")))
            .collect::<Result<_, _>>()?;
        match v[..] {
            [x, y, z] => Ok(Position3D { x, y, z }),
            _ => Err(format!("expected x;y;z, got {} values", v.len())),
        }
    }
    fn to_port_string(&self) -> String {
        format!("{};{};{}", self.x, self.y, self.z)
    }
}

// 2. Port names as constants shared by the declaration and the reads.
const COORDINATES: &str = "coordinates";
const TIMEOUT_MS: &str = "timeout_ms";
const REACHED: &str = "reached";

// A stand-in for the vehicle the nodes talk to.
pub struct Vehicle {
    pub target: Option<Position3D>,
    pub at_target_after: Duration,
}

// 3. The stateful action.
pub struct FlyToCoordinates {
    vehicle: Rc<RefCell<Vehicle>>,
    started: Duration,
    arrive: Duration,
    deadline: Duration,
}

impl StatefulAction for FlyToCoordinates {
    fn on_start(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        let target: Position3D = ctx.get_input(COORDINATES)?; // typed, errors name node + port
        let timeout: u32 = ctx.get_input(TIMEOUT_MS)?; // default from the declaration
        let mut v = self.vehicle.borrow_mut();
        v.target = Some(target);
        self.started = ctx.now();
        self.arrive = self.started + v.at_target_after;
        self.deadline = self.started + Duration::from_millis(timeout as u64);
        ctx.request_deadline(self.arrive.min(self.deadline));
        Ok(NodeStatus::Running)
    }

    fn on_running(&mut self, ctx: &mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> {
        if ctx.now() >= self.arrive {
            let reached = self
                .vehicle
                .borrow()
                .target
                .clone()
                .expect("set in on_start");
            ctx.set_output(REACHED, reached)?;
            return Ok(NodeStatus::Success);
        }
        if ctx.now() >= self.deadline {
            return Ok(NodeStatus::Failure); // record the reason in your flight log
        }
        ctx.request_deadline(self.arrive.min(self.deadline));
        Ok(NodeStatus::Running)
    }

    fn on_halted(&mut self, _ctx: &mut LeafCtx<'_>) {
        self.vehicle.borrow_mut().target = None; // stop the vehicle
    }
}

#[test]
fn leaf_api_example() {
    let vehicle = Rc::new(RefCell::new(Vehicle {
        target: None,
        at_target_after: Duration::from_millis(300),
    }));

    // 4. Declaration (manifest) + constructor closure capturing the vehicle.
    let decl = NodeDecl::action("FlyToCoordinates")
        .description("Fly to a point in the NWU frame and hold there.")
        .port(
            PortDecl::input::<Position3D>(COORDINATES)
                .description("Target position")
                .unit("m")
                .format("x;y;z")
                .range(-5.0, 6.0),
        )
        .port(
            PortDecl::input::<u32>(TIMEOUT_MS)
                .description("Give up after this long")
                .unit("ms")
                .default_value("20000"),
        )
        .port(PortDecl::output::<Position3D>(REACHED).description("Where the flight ended"));
    let mut factory = Factory::new();
    let v = vehicle.clone();
    factory.register_stateful_action(decl, move |_init| FlyToCoordinates {
        vehicle: v.clone(),
        started: Duration::ZERO,
        arrive: Duration::ZERO,
        deadline: Duration::ZERO,
    });
    assert!(factory.manifest().node("FlyToCoordinates").is_some());

    // 5. Build from XML and run on a virtual clock.
    let xml = r#"<root BTCPP_format="4" main_tree_to_execute="MainTree">
      <BehaviorTree ID="MainTree">
        <Sequence>
          <FlyToCoordinates coordinates="1;1;1.5" reached="{pos}"/>
        </Sequence>
      </BehaviorTree>
    </root>"#;
    let doc = srdrone_bt::parse::parse_str(xml).unwrap();
    let clock = ManualClock::new();
    let mut tree = factory
        .build(&doc, None)
        .unwrap()
        .with_manual_clock(clock.clone());
    let status = tree
        .tick_while_running(Duration::from_millis(20), 1000)
        .unwrap();
    assert_eq!(status, NodeStatus::Success);
    assert_eq!(tree.blackboard().get::<Position3D>("pos").unwrap().z, 1.5);
    assert!(srdrone_bt::Clock::now(&clock) >= Duration::from_millis(300));
}
