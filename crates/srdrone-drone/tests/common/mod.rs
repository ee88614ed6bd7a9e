//! Shared helpers of the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use srdrone_msg::{FlightLog, Task};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn task(stem: &str) -> Task {
    srdrone_eval::load_task(root().join("tasks").join(format!("{stem}.toml"))).unwrap()
}

pub fn plan(name: &str) -> String {
    std::fs::read_to_string(root().join("tasks/plans").join(name)).unwrap()
}

pub fn tree(body: &str) -> String {
    format!("<root BTCPP_format=\"4\"><BehaviorTree ID=\"MainTree\">{body}</BehaviorTree></root>")
}

pub fn opts(seed: u64) -> srdrone_drone::ExecOptions {
    srdrone_drone::ExecOptions {
        seed,
        ..Default::default()
    }
}

pub fn fly(task: &Task, xml: &str, seed: u64) -> FlightLog {
    srdrone_drone::fly(task, xml, &opts(seed)).unwrap()
}
