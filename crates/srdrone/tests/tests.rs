//! Integration tests of the `srdrone` binary. One module per topic.

mod util;
