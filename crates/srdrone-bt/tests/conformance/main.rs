//! Conformance suite: behaviour areas of spec §19, one topic file each.
//! Every case is XML + scripted leaf outcomes in, statuses per tick,
//! counters, transitions and blackboard out (see `harness.rs`).

mod harness;

mod blackboard;
mod decorators;
mod factory;
mod fallback;
mod halting;
mod if_while;
mod loops;
mod parallel;
mod ports;
mod preconditions;
mod quirks;
mod reactive;
mod scripting;
mod sequence;
mod subtree;
mod switch;
mod timing;
mod try_catch;
