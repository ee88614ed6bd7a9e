//! srdrone-viz: pictures of a flight over its scene.
//!
//! [`render_top_view`] (x-y) and [`render_side_view`] (x-z) draw a
//! [`FlightLog`](srdrone_msg::FlightLog) as SVG; [`render_top_view_png`] and
//! [`render_side_view_png`] as PNG; [`write_pictures`] writes all four files.
//! Each picture shows the room, the scene's objects (balloons, frame bars
//! and opening, landing marks, cylinders, boxes, shaded no-fly zones), the
//! path coloured by the action node that was running (from the log's
//! [`ActionRecord`](srdrone_msg::ActionRecord) time spans, with a legend of
//! node IDs), and the events: collisions (×), no-fly-zone entries (▲) and
//! exits, frame crossings (◆, green inside the opening, red outside),
//! detections (●, hollow for false positives), detector observations (+),
//! takeoff and touchdown. The path is the true position where the log has
//! it, else the estimate ([`RenderOptions::use_truth`]).
//!
//! Text uses an embedded DejaVu Sans Mono font (no system fonts), so output
//! is the same on every machine and byte-identical for the same log.
//!
//! # Example
//!
//! ```
//! use srdrone_msg::{FlightHeader, FlightLog, Scene, FLIGHT_LOG_SCHEMA_VERSION};
//! use srdrone_viz::{render_top_view, RenderOptions};
//!
//! let log = FlightLog::new(FlightHeader {
//!     schema_version: FLIGHT_LOG_SCHEMA_VERSION,
//!     task_id: Some("T00".into()),
//!     instruction: None,
//!     seed: 1,
//!     plan_xml: String::new(),
//!     profile: "indoor".into(),
//!     vehicle: "sim".into(),
//!     envelope: "monitor".into(),
//!     start: Default::default(),
//!     briefing: Default::default(),
//!     world: Scene::default(),
//!     telemetry_period_us: 20_000,
//! });
//! let svg = render_top_view(&log, &RenderOptions::default()).unwrap();
//! assert!(svg.starts_with("<svg"));
//! ```

#![deny(missing_docs)]

mod render;
mod shapes;

pub use render::{
    render_png, render_side_view, render_side_view_png, render_svg, render_top_view,
    render_top_view_png, write_pictures, write_pictures_with, Pictures, RenderOptions, VizError,
};
pub use shapes::View;
