//! Load + validate (+ write/re-parse, fmt, diff, paths, edits) on arbitrary
//! bytes. The property lives in `srdrone_bt::validate::fuzz` so that the
//! stable stress test checks exactly the same thing.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use srdrone_bt::manifest::Manifest;

fn manifest() -> &'static Manifest {
    static M: OnceLock<Manifest> = OnceLock::new();
    M.get_or_init(|| srdrone_bt::Factory::new().manifest())
}

fuzz_target!(|data: &[u8]| {
    if data.len() > 64 * 1024 {
        return;
    }
    srdrone_bt::validate::fuzz::check_load_validate(data, manifest());
});
