//! srdrone-bt: a BehaviorTree.CPP-v4-compatible behavior tree engine
//! (under construction).

pub mod document;
pub mod edit;
pub mod manifest;
pub mod diff;
pub mod parse;
pub mod validate;
pub mod write;
