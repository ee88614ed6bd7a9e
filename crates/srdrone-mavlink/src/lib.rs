//! srdrone-mavlink (under construction).
