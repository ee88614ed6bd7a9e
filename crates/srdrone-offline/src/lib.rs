//! srdrone-offline (under construction).
