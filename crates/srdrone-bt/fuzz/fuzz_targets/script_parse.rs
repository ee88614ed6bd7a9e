//! The scripting language's parser on arbitrary text, in both dialects;
//! a parse error must carry a position inside the script.
#![no_main]

use libfuzzer_sys::fuzz_target;
use srdrone_bt::script::{parse_with, Dialect};

fuzz_target!(|data: &[u8]| {
    if data.len() > 16 * 1024 {
        return;
    }
    let code = String::from_utf8_lossy(data);
    for dialect in [Dialect::Compat, Dialect::Strict] {
        if let Err(e) = parse_with(&code, dialect) {
            assert!(e.offset <= code.len(), "error offset outside the script");
            let _ = e.to_string();
        }
    }
});
