//! srdrone-viz (under construction).
