//! srdrone-refine (under construction).
