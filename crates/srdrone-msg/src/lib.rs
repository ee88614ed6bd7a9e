//! srdrone-msg (under construction).
