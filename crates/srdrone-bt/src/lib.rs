//! srdrone-bt (under construction).
