//! Shared fixtures: a manifest with the built-ins the tests use and a few
//! drone-like application nodes.

#![allow(dead_code)]

use srdrone_bt::manifest::{Manifest, NodeKind, NodeModel, PortDirection, PortModel};

pub fn port(name: &str, dir: PortDirection, ty: &str) -> PortModel {
    PortModel {
        name: name.into(),
        direction: dir,
        type_name: ty.into(),
        description: String::new(),
        default: None,
        unit: None,
        range: None,
        format: None,
    }
}

pub fn with_default(mut p: PortModel, d: &str) -> PortModel {
    p.default = Some(d.into());
    p
}

pub fn node(id: &str, kind: NodeKind, ports: Vec<PortModel>, builtin: bool) -> NodeModel {
    NodeModel {
        id: id.into(),
        kind,
        description: String::new(),
        ports,
        builtin,
    }
}

/// Built-ins (a subset with their 4.10 ports) plus drone nodes.
pub fn manifest() -> Manifest {
    use NodeKind::*;
    use PortDirection::*;
    let mut nodes = vec![];
    for id in [
        "Sequence",
        "SequenceWithMemory",
        "Fallback",
        "ReactiveSequence",
        "ReactiveFallback",
        "IfThenElse",
        "WhileDoElse",
        "TryCatch",
        "AsyncSequence",
    ] {
        nodes.push(node(id, Control, vec![], true));
    }
    nodes.push(node(
        "Parallel",
        Control,
        vec![
            with_default(port("success_count", Input, "int"), "-1"),
            with_default(port("failure_count", Input, "int"), "1"),
        ],
        true,
    ));
    nodes.push(node(
        "Switch2",
        Control,
        vec![
            port("variable", Input, ""),
            port("case_1", Input, "std::string"),
            port("case_2", Input, "std::string"),
        ],
        true,
    ));
    for id in [
        "Inverter",
        "ForceSuccess",
        "ForceFailure",
        "KeepRunningUntilFailure",
    ] {
        nodes.push(node(id, Decorator, vec![], true));
    }
    nodes.push(node(
        "Repeat",
        Decorator,
        vec![port("num_cycles", Input, "int")],
        true,
    ));
    nodes.push(node(
        "RetryUntilSuccessful",
        Decorator,
        vec![port("num_attempts", Input, "int")],
        true,
    ));
    nodes.push(node(
        "Timeout",
        Decorator,
        vec![port("msec", Input, "unsigned")],
        true,
    ));
    nodes.push(node(
        "Delay",
        Decorator,
        vec![port("delay_msec", Input, "unsigned")],
        true,
    ));
    nodes.push(node(
        "Precondition",
        Decorator,
        vec![
            port("if", Input, "std::string"),
            with_default(port("else", Input, "NodeStatus"), "FAILURE"),
        ],
        true,
    ));
    nodes.push(node("AlwaysSuccess", Action, vec![], true));
    nodes.push(node("AlwaysFailure", Action, vec![], true));
    nodes.push(node(
        "Script",
        Action,
        vec![port("code", Input, "std::string")],
        true,
    ));
    nodes.push(node(
        "ScriptCondition",
        Condition,
        vec![port("code", Input, "std::string")],
        true,
    ));
    nodes.push(node(
        "Sleep",
        Action,
        vec![port("msec", Input, "unsigned")],
        true,
    ));
    nodes.push(node(
        "SetBlackboard",
        Action,
        vec![
            port("value", Input, "std::string"),
            port("output_key", InOut, "std::string"),
        ],
        true,
    ));
    // Drone nodes.
    let mut coords = port("coordinates", Input, "Position3D");
    coords.format = Some("x;y;z".into());
    coords.range = Some((-50.0, 50.0));
    coords.unit = Some("m".into());
    coords.description = "target position".into();
    nodes.push(node(
        "FlyToCoordinates",
        Action,
        vec![coords.clone()],
        false,
    ));
    let mut tgt = coords.clone();
    tgt.name = "takeoff_target".into();
    nodes.push(node("TakeOff", Action, vec![tgt], false));
    nodes.push(node("Land", Action, vec![], false));
    let mut dist = port("distance", Input, "double");
    dist.range = Some((0.0, 10.0));
    nodes.push(node("MoveLeft", Action, vec![dist.clone()], false));
    nodes.push(node("MoveRight", Action, vec![dist], false));
    nodes.push(node(
        "DetectObject",
        Condition,
        vec![
            port("object", Input, "std::string"),
            port("position", Output, "Position3D"),
        ],
        false,
    ));
    nodes.push(node(
        "BatteryAbove",
        Condition,
        vec![
            port("percent", Input, "int"),
            with_default(port("strict", Input, "bool"), "false"),
        ],
        false,
    ));
    nodes.push(node(
        "ReadBattery",
        Action,
        vec![port("level", Output, "int")],
        false,
    ));
    nodes.push(node(
        "SayText",
        Action,
        vec![port("text", Input, "std::string")],
        false,
    ));
    nodes.push(node(
        "ReadName",
        Action,
        vec![port("out", Output, "double")],
        false,
    ));
    Manifest { nodes }
}
