//! srdrone-reason (under construction).
