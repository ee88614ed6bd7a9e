//! Failure set (wip).
