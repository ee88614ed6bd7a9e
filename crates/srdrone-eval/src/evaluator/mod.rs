//! Evaluators (wip).
