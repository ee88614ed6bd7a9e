//! srdrone-embed (under construction).
