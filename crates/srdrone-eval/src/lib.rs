//! srdrone-eval (under construction).
