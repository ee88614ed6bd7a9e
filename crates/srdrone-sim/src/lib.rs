//! srdrone-sim (under construction).
