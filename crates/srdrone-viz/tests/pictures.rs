//! The pictures are produced, contain the expected elements and are deterministic.

mod support;
use support as demo_log;

use srdrone_msg::EventKind;
use srdrone_viz::{
    render_side_view, render_side_view_png, render_top_view, render_top_view_png, write_pictures,
    RenderOptions, VizError,
};

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

#[test]
fn writes_four_files_with_the_expected_content() {
    let log = demo_log::demo_log(false);
    assert!(log
        .events
        .iter()
        .any(|e| matches!(e.kind, EventKind::NoFlyZoneEnter { .. })));
    let dir = tempfile::tempdir().unwrap();
    let p = write_pictures(&log, dir.path(), "t99").unwrap();
    for f in [&p.top_svg, &p.top_png, &p.side_svg, &p.side_png] {
        assert!(f.exists(), "{}", f.display());
        assert!(std::fs::metadata(f).unwrap().len() > 1000);
    }
    assert!(p.top_svg.ends_with("t99-top.svg") && p.side_png.ends_with("t99-side.png"));
    let top = std::fs::read_to_string(&p.top_svg).unwrap();
    // Legend with node ids, event kinds, object labels.
    for needle in [
        "TakeOff [1]",
        "FlyToCoordinates [2]",
        "ForwardDetect2D [4]",
        "Land [6]",
        "no-fly zone entry",
        "touchdown",
        "nfz-1",
        "balloon-1",
        "frame-1",
        "mark-1",
        "cyl-1",
        "box-1",
        "top view",
        "end: SUCCESS",
    ] {
        assert!(top.contains(needle), "top view lacks {needle:?}");
    }
    // Shaded zone (translucent red) and the path colours of two actions.
    assert!(
        top.contains("#E62828") || top.to_lowercase().contains("#e62828"),
        "no NFZ fill"
    );
    assert!(top.to_uppercase().contains("#1F77B4") && top.to_uppercase().contains("#FF7F0E"));
    let side = std::fs::read_to_string(&p.side_svg).unwrap();
    assert!(side.contains("side view") && side.contains("z (m, up)"));
    let (w, h) = png_size(&std::fs::read(&p.top_png).unwrap());
    assert_eq!(w, 1100);
    // Room 11.6 × 10.6 m at equal scale: taller than the side view.
    let (_, hs) = png_size(&std::fs::read(&p.side_png).unwrap());
    assert!(h > hs && h > 600, "{h} {hs}");
}

#[test]
fn crash_is_marked() {
    let log = demo_log::demo_log(true);
    assert!(
        log.events
            .iter()
            .any(|e| matches!(&e.kind, EventKind::Collision { object, .. } if object == "frame-1")),
        "the demo crashes into the frame"
    );
    let top = render_top_view(&log, &RenderOptions::default()).unwrap();
    assert!(top.contains("collision"));
    assert!(top.contains("end: FAILURE"));
}

#[test]
fn output_is_deterministic() {
    let log = demo_log::demo_log(false);
    let o = RenderOptions::default();
    assert_eq!(
        render_top_view(&log, &o).unwrap(),
        render_top_view(&log, &o).unwrap()
    );
    assert_eq!(
        render_side_view(&log, &o).unwrap(),
        render_side_view(&log, &o).unwrap()
    );
    assert_eq!(
        render_side_view_png(&log, &o).unwrap(),
        render_side_view_png(&log, &o).unwrap()
    );
    assert_eq!(
        render_top_view_png(&log, &o).unwrap(),
        render_top_view_png(&log, &o).unwrap()
    );
}

#[test]
fn bad_options_are_errors() {
    let log = demo_log::demo_log(false);
    let o = RenderOptions {
        width_px: 10,
        ..Default::default()
    };
    assert!(matches!(
        render_top_view(&log, &o),
        Err(VizError::BadOption {
            name: "width_px",
            ..
        })
    ));
    let dir = tempfile::tempdir().unwrap();
    assert!(matches!(
        write_pictures(&log, dir.path(), "a/b"),
        Err(VizError::BadOption { .. })
    ));
    // Without legend and truth the picture still renders.
    let o = RenderOptions {
        legend: false,
        use_truth: false,
        labels: false,
        ..Default::default()
    };
    assert!(render_top_view(&log, &o).unwrap().starts_with("<svg"));
}
