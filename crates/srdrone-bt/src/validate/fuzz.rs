//! The property checked by the `load_validate` fuzz target and the stable
//! stress test (`tests/parse_stress.rs`): for any input, loading either
//! fails with a typed error or yields a document that validates without
//! panicking, writes back to XML that re-parses to the same document,
//! formats idempotently, diffs empty against its re-parse, whose node paths
//! all resolve, and on which edit operations return `Ok` or a typed error.

use crate::edit::{self, EditOp};
use crate::manifest::Manifest;
use crate::{diff, parse, write};

/// Runs the property on `data`; panics (the fuzzer's crash signal) when it
/// does not hold.
pub fn check_load_validate(data: &[u8], manifest: &Manifest) {
    let text = String::from_utf8_lossy(data);
    let doc = match parse::parse_str(&text) {
        Ok(d) => d,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let opts = super::Options::trusting_document_models(true);
    let diags = super::validate_with(&doc, manifest, &opts);
    for d in &diags {
        let _ = d.to_string();
    }
    let _ = super::to_json(&diags);

    let written = write::write(&doc);
    let again = match parse::parse_str(&written) {
        Ok(d) => d,
        Err(e) => panic!("written document does not parse: {e}\n{written}"),
    };
    let mut a = doc.without_positions();
    let mut b = again.without_positions();
    a.format = None;
    b.format = None;
    assert_eq!(a, b, "round trip changed the document\n{written}");
    assert!(diff::diff(&doc, &again).is_empty());
    let f1 = write::format(&doc);
    let f2 = write::format(&parse::parse_str(&f1).expect("formatted output parses"));
    assert_eq!(f1, f2, "format is not idempotent");

    let paths = edit::node_paths(&doc);
    for p in &paths {
        edit::resolve(&doc, p).expect("listed path resolves");
    }
    // A few edits chosen by the input bytes.
    let pick = |i: usize| -> &str {
        &paths[(data.get(i).copied().unwrap_or(0) as usize) % paths.len().max(1)]
    };
    if paths.is_empty() {
        return;
    }
    let ops = [
        EditOp::RemoveNode {
            path: pick(0).to_string(),
        },
        EditOp::Unwrap {
            path: pick(1).to_string(),
        },
        EditOp::MoveNode {
            path: pick(2).to_string(),
            new_parent: pick(3).to_string(),
            index: data.get(4).copied().unwrap_or(0) as usize % 4,
        },
        EditOp::Wrap {
            path: pick(5).to_string(),
            decorator: "Inverter".into(),
            ports: Default::default(),
        },
        EditOp::ChangeControl {
            path: pick(6).to_string(),
            new_id: "Fallback".into(),
        },
        EditOp::SetPort {
            path: pick(7).to_string(),
            port: "name".into(),
            value: "x".into(),
        },
        EditOp::InsertChild {
            parent: pick(8).to_string(),
            index: 0,
            xml: "<AlwaysSuccess/>".into(),
        },
    ];
    for op in &ops {
        match edit::apply(&doc, op, manifest) {
            Ok(d) => {
                let w = write::write(&d);
                parse::parse_str(&w)
                    .unwrap_or_else(|e| panic!("edited document does not parse: {e}\n{w}"));
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
}
