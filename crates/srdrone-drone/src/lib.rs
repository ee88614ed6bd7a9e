//! srdrone-drone (under construction).
