//! srdrone-bench (under construction).
