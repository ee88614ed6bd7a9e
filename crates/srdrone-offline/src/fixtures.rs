//! A stand-in manifest for tests, benches and examples: the reference node
//! library's IDs and ports (`srdrone-reference-implementation.md` §5), the
//! paper's `ForwardDetectBalloon`, position outputs on the detectors, an
//! `HLand` (precision landing on the mark below), and the engine
//! built-ins the planner uses. Real runs use the profile's manifest
//! (`srdrone bt nodes --profile P`); the planner only relies on IDs and
//! port types, so it adapts to what a profile declares.

use srdrone_bt::manifest::{Manifest, NodeKind, NodeModel, PortDirection, PortModel};

fn port(name: &str, dir: PortDirection, ty: &str, default: Option<&str>) -> PortModel {
    PortModel {
        name: name.into(),
        direction: dir,
        type_name: ty.into(),
        description: String::new(),
        default: default.map(str::to_string),
        unit: None,
        range: None,
        format: ty.eq("Position3D").then(|| "x;y;z".to_string()),
    }
}

fn model(id: &str, kind: NodeKind, builtin: bool, ports: Vec<PortModel>) -> NodeModel {
    NodeModel {
        id: id.into(),
        kind,
        description: String::new(),
        ports,
        builtin,
    }
}

use PortDirection::{Input as In, Output as Out};

/// The engine built-ins the offline planner and reflector may use.
pub fn builtin_models() -> Vec<NodeModel> {
    vec![
        model("Sequence", NodeKind::Control, true, vec![]),
        model("Fallback", NodeKind::Control, true, vec![]),
        model("ReactiveSequence", NodeKind::Control, true, vec![]),
        model("ReactiveFallback", NodeKind::Control, true, vec![]),
        model("SequenceWithMemory", NodeKind::Control, true, vec![]),
        model(
            "RetryUntilSuccessful",
            NodeKind::Decorator,
            true,
            vec![port("num_attempts", In, "int", None)],
        ),
        model(
            "Repeat",
            NodeKind::Decorator,
            true,
            vec![port("num_cycles", In, "int", None)],
        ),
        model("ForceFailure", NodeKind::Decorator, true, vec![]),
        model("ForceSuccess", NodeKind::Decorator, true, vec![]),
        model("Inverter", NodeKind::Decorator, true, vec![]),
        model(
            "Delay",
            NodeKind::Decorator,
            true,
            vec![port("delay_msec", In, "unsigned", None)],
        ),
        model(
            "Timeout",
            NodeKind::Decorator,
            true,
            vec![port("msec", In, "unsigned", None)],
        ),
        model("AlwaysSuccess", NodeKind::Action, true, vec![]),
        model("AlwaysFailure", NodeKind::Action, true, vec![]),
        model(
            "Sleep",
            NodeKind::Action,
            true,
            vec![port("msec", In, "unsigned", None)],
        ),
    ]
}

/// The drone nodes with a forward and a down camera.
pub fn drone_models() -> Vec<NodeModel> {
    let mv = |id: &str| {
        model(
            id,
            NodeKind::Action,
            false,
            vec![port(&format!("{id}_distance"), In, "Distance", None)],
        )
    };
    vec![
        model(
            "TakeOff",
            NodeKind::Action,
            false,
            vec![port("takeoff_target", In, "Position3D", None)],
        ),
        model("Land", NodeKind::Action, false, vec![]),
        model(
            "FlyToCoordinates",
            NodeKind::Action,
            false,
            vec![
                port("coordinates", In, "Position3D", None),
                port("timeout_s", In, "double", Some("30")),
            ],
        ),
        mv("MoveForward"),
        mv("MoveBack"),
        mv("MoveLeft"),
        mv("MoveRight"),
        mv("MoveUp"),
        mv("MoveDown"),
        model(
            "TurnLeft",
            NodeKind::Action,
            false,
            vec![port("turn_attitude", In, "double", None)],
        ),
        model(
            "TurnRight",
            NodeKind::Action,
            false,
            vec![port("turn_attitude", In, "double", None)],
        ),
        model(
            "SetYawAngle",
            NodeKind::Action,
            false,
            vec![port("yaw", In, "Distance", None)],
        ),
        model(
            "SendVelocity",
            NodeKind::Action,
            false,
            vec![port("SendVelocity", In, "Position3D", None)],
        ),
        model(
            "ForwardDetectFrame",
            NodeKind::Action,
            false,
            vec![
                port("ForwardDetectFrameData", Out, "ObjsData3D", None),
                port("FramePosition", Out, "Position3D", None),
            ],
        ),
        model(
            "ForwardDetectBalloon",
            NodeKind::Action,
            false,
            vec![port("BalloonPosition", Out, "Position3D", None)],
        ),
        model(
            "ForwardDetect2D",
            NodeKind::Action,
            false,
            vec![
                port("classtype", In, "std::string", None),
                port("ForwardObjData", Out, "ObjData", None),
                port("ForwardObjPosition", Out, "Position3D", None),
            ],
        ),
        model(
            "DownDetect2D",
            NodeKind::Action,
            false,
            vec![
                port("classtype", In, "std::string", None),
                port("DownObjData", Out, "ObjData", None),
                port("DownObjPosition", Out, "Position3D", None),
            ],
        ),
        model(
            "HLand",
            NodeKind::Action,
            false,
            vec![port("classtype", In, "std::string", Some("landing_mark"))],
        ),
    ]
}

/// Built-ins plus every drone node.
pub fn reference_manifest() -> Manifest {
    let mut nodes = builtin_models();
    nodes.extend(drone_models());
    Manifest { nodes }
}

/// [`reference_manifest`] without the down camera (no `DownDetect2D`).
pub fn forward_only_manifest() -> Manifest {
    let mut m = reference_manifest();
    m.nodes.retain(|n| n.id != "DownDetect2D");
    m
}
