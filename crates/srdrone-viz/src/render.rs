//! Drawing with plotters on the SVG and bitmap backends.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use srdrone_msg::{EventKind, FlightLog, Vec3};

use crate::shapes::{project, scene_patches, View};

/// Errors while rendering or writing pictures.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VizError {
    /// The plotting library failed.
    #[error("drawing the {view} view: {message}")]
    Draw {
        /// `top` or `side`.
        view: &'static str,
        /// The library's message.
        message: String,
    },
    /// The embedded font could not be loaded.
    #[error("loading the embedded font: {0}")]
    Font(String),
    /// Options out of range.
    #[error("bad render option `{name}`: {reason}")]
    BadOption {
        /// Option name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// Writing a file failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// How to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOptions {
    /// Picture width, px (default 1100; 400–8000). The height follows from
    /// the scene's aspect ratio (equal scale on both axes).
    pub width_px: u32,
    /// Draw the legend panel (default true).
    pub legend: bool,
    /// Draw the true path where the log has it (default true), else the estimate.
    pub use_truth: bool,
    /// Title; default: task id and instruction.
    pub title: Option<String>,
    /// Label objects with their ids (default true).
    pub labels: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width_px: 1100,
            legend: true,
            use_truth: true,
            title: None,
            labels: true,
        }
    }
}

/// The four files [`write_pictures`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pictures {
    /// `stem-top.svg`.
    pub top_svg: PathBuf,
    /// `stem-top.png`.
    pub top_png: PathBuf,
    /// `stem-side.svg`.
    pub side_svg: PathBuf,
    /// `stem-side.png`.
    pub side_png: PathBuf,
}

const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSansMono.ttf");

fn ensure_font() -> Result<(), VizError> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
            .map_err(|_| "DejaVuSansMono.ttf is not a valid font".to_string())
    })
    .clone()
    .map_err(VizError::Font)
}

/// Colours of the actions, in order of first appearance.
const PALETTE: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(0, 0, 128),
    RGBColor(128, 0, 0),
    RGBColor(0, 128, 128),
];
const NO_ACTION: RGBColor = RGBColor(160, 160, 160);
const MAX_LEGEND_ACTIONS: usize = 18;

/// One coloured run of the path.
struct Run {
    color: RGBColor,
    pts: Vec<(f64, f64)>,
}

/// Distinct actions (by uid) in order of first start, with labels.
fn action_keys(log: &FlightLog) -> Vec<(u32, String)> {
    let mut acts: Vec<_> = log.actions.iter().collect();
    acts.sort_by_key(|a| (a.t_start_us, a.uid));
    let mut keys: Vec<(u32, String)> = Vec::new();
    for a in acts {
        if !keys.iter().any(|(u, _)| *u == a.uid) {
            keys.push((a.uid, format!("{} [{}]", a.node_id, a.uid)));
        }
    }
    keys
}

fn color_of(keys: &[(u32, String)], uid: u32) -> RGBColor {
    let i = keys.iter().position(|(u, _)| *u == uid).unwrap_or(0);
    PALETTE[i % PALETTE.len()]
}

/// The uid of the action running at `t` (latest start wins).
fn action_at(log: &FlightLog, t: u64) -> Option<u32> {
    log.actions
        .iter()
        .filter(|a| a.t_start_us <= t && t <= a.t_end_us)
        .max_by_key(|a| (a.t_start_us, a.uid))
        .map(|a| a.uid)
}

fn path_runs(
    log: &FlightLog,
    opts: &RenderOptions,
    view: View,
    keys: &[(u32, String)],
) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    let mut current: Option<Option<u32>> = None;
    for s in &log.telemetry {
        let p = if opts.use_truth {
            s.truth.unwrap_or(s.position)
        } else {
            s.position
        };
        if !p.is_finite() {
            continue;
        }
        let xy = project(p, view);
        let a = action_at(log, s.t_us);
        if current != Some(a) {
            let color = a.map_or(NO_ACTION, |u| color_of(keys, u));
            let mut pts = Vec::new();
            if let Some(last) = runs.last().and_then(|r| r.pts.last()) {
                pts.push(*last);
            }
            pts.push(xy);
            runs.push(Run { color, pts });
            current = Some(a);
        } else if let Some(r) = runs.last_mut() {
            r.pts.push(xy);
        }
    }
    runs
}

fn bounds(log: &FlightLog, view: View) -> ((f64, f64), (f64, f64)) {
    let room = &log.header.world.room;
    let (mut x0, mut y0) = project(room.min, view);
    let (mut x1, mut y1) = project(room.max, view);
    for s in &log.telemetry {
        let p = s.truth.unwrap_or(s.position);
        if p.is_finite() {
            let (x, y) = project(p, view);
            // Grow a little for paths outside the room, but not without bound.
            x0 = x0.min(x.max(x0 - 5.0));
            x1 = x1.max(x.min(x1 + 5.0));
            y0 = y0.min(y.max(y0 - 5.0));
            y1 = y1.max(y.min(y1 + 5.0));
        }
    }
    let m = 0.3;
    ((x0 - m, x1 + m), (y0 - m, y1 + m))
}

fn title(log: &FlightLog, opts: &RenderOptions, view: View) -> String {
    let v = match view {
        View::Top => "top view (x-y)",
        View::Side => "side view (x-z)",
    };
    let base = opts.title.clone().unwrap_or_else(|| {
        let id = log
            .header
            .task_id
            .clone()
            .unwrap_or_else(|| "flight".into());
        match &log.header.instruction {
            Some(i) => format!("{id}: {i}"),
            None => id,
        }
    });
    let mut t = format!("{base} — {v}");
    if t.chars().count() > 110 {
        t = t.chars().take(107).collect::<String>() + "...";
    }
    t
}

struct Layout {
    width: u32,
    height: u32,
    legend_w: u32,
    extra_bottom: u32,
}

const MARGIN: u32 = 12;
const Y_LABEL: u32 = 55;
const X_LABEL: u32 = 40;
const CAPTION: u32 = 32;
const LEGEND_LINE: u32 = 18;

fn layout(
    log: &FlightLog,
    opts: &RenderOptions,
    view: View,
    legend_lines: usize,
) -> Result<Layout, VizError> {
    if !(400..=8000).contains(&opts.width_px) {
        return Err(VizError::BadOption {
            name: "width_px",
            reason: format!("must be in 400..=8000, got {}", opts.width_px),
        });
    }
    let legend_w = if opts.legend {
        300.min(opts.width_px / 3)
    } else {
        0
    };
    let ((x0, x1), (y0, y1)) = bounds(log, view);
    let inner_w = (opts.width_px - legend_w)
        .saturating_sub(2 * MARGIN + Y_LABEL)
        .max(100) as f64;
    let inner_h = (inner_w * (y1 - y0) / (x1 - x0)).clamp(60.0, 6000.0);
    let plot_h = inner_h as u32 + 2 * MARGIN + X_LABEL + CAPTION;
    let legend_h = if opts.legend {
        40 + LEGEND_LINE * legend_lines as u32
    } else {
        0
    };
    let height = plot_h.max(legend_h);
    Ok(Layout {
        width: opts.width_px,
        height,
        legend_w,
        extra_bottom: height - plot_h,
    })
}

fn err(view: View) -> impl Fn(String) -> VizError {
    move |message| VizError::Draw {
        view: match view {
            View::Top => "top",
            View::Side => "side",
        },
        message,
    }
}

/// Event markers that occur in the log, for the legend.
#[derive(Default)]
struct Seen {
    collision: bool,
    nfz_enter: bool,
    nfz_exit: bool,
    crossing_in: bool,
    crossing_out: bool,
    detection: bool,
    false_positive: bool,
    observation: bool,
    takeoff: bool,
    touchdown: bool,
    breach: bool,
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    log: &FlightLog,
    opts: &RenderOptions,
    view: View,
    lay: &Layout,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| format!("{x:?}");
    root.fill(&WHITE).map_err(e)?;
    let (plot, legend) = root.split_horizontally(lay.width - lay.legend_w);
    let ((x0, x1), (y0, y1)) = bounds(log, view);
    let mut chart = ChartBuilder::on(&plot)
        .caption(title(log, opts, view), (FONT, 16))
        .margin(MARGIN)
        .margin_bottom(MARGIN + lay.extra_bottom)
        .x_label_area_size(X_LABEL)
        .y_label_area_size(Y_LABEL)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let (xd, yd) = match view {
        View::Top => ("x (m, north)", "y (m, west)"),
        View::Side => ("x (m, north)", "z (m, up)"),
    };
    chart
        .configure_mesh()
        .x_desc(xd)
        .y_desc(yd)
        .x_labels(14)
        .y_labels(12)
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .label_style((FONT, 12))
        .draw()
        .map_err(e)?;
    // Room.
    let room = &log.header.world.room;
    let (rx0, ry0) = project(room.min, view);
    let (rx1, ry1) = project(room.max, view);
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(rx0, ry0), (rx1, ry1)],
            BLACK.stroke_width(2),
        )))
        .map_err(e)?;
    // Objects.
    let patches = scene_patches(&log.header.world, view);
    for p in &patches {
        chart
            .draw_series(std::iter::once(Polygon::new(
                p.pts.clone(),
                p.fill.filled(),
            )))
            .map_err(e)?;
        let mut outline = p.pts.clone();
        outline.push(p.pts[0]);
        chart
            .draw_series(std::iter::once(PathElement::new(
                outline,
                p.stroke.stroke_width(1),
            )))
            .map_err(e)?;
    }
    if opts.labels {
        for p in &patches {
            if let Some(l) = &p.label {
                let xm = p.pts.iter().map(|q| q.0).fold(f64::NEG_INFINITY, f64::max);
                let ym = p.pts.iter().map(|q| q.1).fold(f64::NEG_INFINITY, f64::max);
                chart
                    .draw_series(std::iter::once(Text::new(
                        l.clone(),
                        (xm, ym),
                        (FONT, 12).into_font().color(&RGBColor(60, 60, 60)),
                    )))
                    .map_err(e)?;
            }
        }
    }
    // Path by action.
    let keys = action_keys(log);
    for run in path_runs(log, opts, view, &keys) {
        chart
            .draw_series(LineSeries::new(run.pts, run.color.stroke_width(2)))
            .map_err(e)?;
    }
    // Start.
    let s = project(log.header.start.position, view);
    chart
        .draw_series(std::iter::once(
            EmptyElement::at(s) + Rectangle::new([(-5, -5), (5, 5)], BLACK.stroke_width(2)),
        ))
        .map_err(e)?;
    // Events.
    let mut seen = Seen::default();
    let pt = |p: Vec3| project(p, view);
    for ev in &log.events {
        match &ev.kind {
            EventKind::Collision { point, .. } => {
                seen.collision = true;
                chart
                    .draw_series(std::iter::once(Cross::new(
                        pt(*point),
                        8,
                        RED.stroke_width(3),
                    )))
                    .map_err(e)?;
            }
            EventKind::NoFlyZoneEnter { position, .. } => {
                seen.nfz_enter = true;
                chart
                    .draw_series(std::iter::once(TriangleMarker::new(
                        pt(*position),
                        7,
                        RGBColor(255, 140, 0).filled(),
                    )))
                    .map_err(e)?;
            }
            EventKind::NoFlyZoneExit { position, .. } => {
                seen.nfz_exit = true;
                chart
                    .draw_series(std::iter::once(Circle::new(
                        pt(*position),
                        5,
                        RGBColor(255, 140, 0).stroke_width(2),
                    )))
                    .map_err(e)?;
            }
            EventKind::FrameCrossing {
                inside_opening,
                point,
                ..
            } => {
                let c = if *inside_opening {
                    seen.crossing_in = true;
                    RGBColor(0, 160, 0)
                } else {
                    seen.crossing_out = true;
                    RED
                };
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(pt(*point))
                            + Polygon::new(vec![(0, -7), (7, 0), (0, 7), (-7, 0)], c.filled()),
                    ))
                    .map_err(e)?;
            }
            EventKind::Detection {
                position,
                truth_object,
                ..
            } => {
                let style = if truth_object.is_some() {
                    seen.detection = true;
                    MAGENTA.filled()
                } else {
                    seen.false_positive = true;
                    MAGENTA.stroke_width(1)
                };
                chart
                    .draw_series(std::iter::once(Circle::new(pt(*position), 3, style)))
                    .map_err(e)?;
            }
            EventKind::Takeoff { position } => {
                seen.takeoff = true;
                chart
                    .draw_series(std::iter::once(TriangleMarker::new(
                        pt(*position),
                        6,
                        RGBColor(0, 150, 0).stroke_width(2),
                    )))
                    .map_err(e)?;
            }
            EventKind::Touchdown { position } => {
                seen.touchdown = true;
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(pt(*position))
                            + Rectangle::new([(-4, -4), (4, 4)], BLUE.filled()),
                    ))
                    .map_err(e)?;
            }
            EventKind::GeofenceBreach { position } => {
                seen.breach = true;
                chart
                    .draw_series(std::iter::once(Circle::new(
                        pt(*position),
                        9,
                        RED.stroke_width(2),
                    )))
                    .map_err(e)?;
            }
            _ => {}
        }
    }
    for a in &log.actions {
        for o in &a.observations {
            seen.observation = true;
            let c = pt(o.position);
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(c)
                        + PathElement::new(
                            vec![(-6, 0), (6, 0)],
                            RGBColor(90, 0, 140).stroke_width(2),
                        )
                        + PathElement::new(
                            vec![(0, -6), (0, 6)],
                            RGBColor(90, 0, 140).stroke_width(2),
                        ),
                ))
                .map_err(e)?;
        }
    }
    if lay.legend_w > 0 {
        draw_legend(&legend, log, &keys, &seen).map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

enum Mark {
    Line(RGBColor),
    Cross,
    Triangle(RGBColor, bool),
    Ring(RGBColor),
    Diamond(RGBColor),
    Dot(bool),
    Plus,
    Square(bool),
}

fn legend_entries(log: &FlightLog, keys: &[(u32, String)], seen: &Seen) -> Vec<(Mark, String)> {
    let mut v = Vec::new();
    for (i, (uid, label)) in keys.iter().enumerate() {
        if i == MAX_LEGEND_ACTIONS {
            v.push((
                Mark::Line(NO_ACTION),
                format!("… {} more actions", keys.len() - i),
            ));
            break;
        }
        v.push((Mark::Line(color_of(keys, *uid)), label.clone()));
    }
    let any_idle = log
        .telemetry
        .iter()
        .any(|s| action_at(log, s.t_us).is_none());
    if any_idle {
        v.push((Mark::Line(NO_ACTION), "no action".into()));
    }
    v.push((Mark::Square(false), "start".into()));
    let list = [
        (
            seen.takeoff,
            Mark::Triangle(RGBColor(0, 150, 0), false),
            "takeoff",
        ),
        (seen.touchdown, Mark::Square(true), "touchdown"),
        (seen.collision, Mark::Cross, "collision"),
        (seen.breach, Mark::Ring(RED), "geofence breach"),
        (
            seen.nfz_enter,
            Mark::Triangle(RGBColor(255, 140, 0), true),
            "no-fly zone entry",
        ),
        (
            seen.nfz_exit,
            Mark::Ring(RGBColor(255, 140, 0)),
            "no-fly zone exit",
        ),
        (
            seen.crossing_in,
            Mark::Diamond(RGBColor(0, 160, 0)),
            "frame crossed inside",
        ),
        (
            seen.crossing_out,
            Mark::Diamond(RED),
            "frame crossed outside",
        ),
        (seen.detection, Mark::Dot(true), "detection"),
        (seen.false_positive, Mark::Dot(false), "false positive"),
        (seen.observation, Mark::Plus, "node observation"),
    ];
    for (on, m, l) in list {
        if on {
            v.push((m, l.to_string()));
        }
    }
    v
}

fn legend_line_count(log: &FlightLog) -> usize {
    // Upper bound for the layout: actions + idle + start + all markers + end.
    action_keys(log).len().min(MAX_LEGEND_ACTIONS + 1) + 2 + 11 + 3
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    log: &FlightLog,
    keys: &[(u32, String)],
    seen: &Seen,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = (FONT, 13).into_font();
    area.draw(&Text::new(
        "Actions and events",
        (10, 14),
        (FONT, 14).into_font(),
    ))?;
    let mut y = 40;
    for (m, label) in legend_entries(log, keys, seen) {
        let c = (22, y);
        match m {
            Mark::Line(col) => area.draw(&PathElement::new(
                vec![(8, y), (36, y)],
                col.stroke_width(3),
            ))?,
            Mark::Cross => area.draw(&Cross::new(c, 6, RED.stroke_width(3)))?,
            Mark::Triangle(col, true) => area.draw(&TriangleMarker::new(c, 7, col.filled()))?,
            Mark::Triangle(col, false) => {
                area.draw(&TriangleMarker::new(c, 6, col.stroke_width(2)))?
            }
            Mark::Ring(col) => area.draw(&Circle::new(c, 5, col.stroke_width(2)))?,
            Mark::Diamond(col) => area.draw(&Polygon::new(
                vec![(22, y - 7), (29, y), (22, y + 7), (15, y)],
                col.filled(),
            ))?,
            Mark::Dot(true) => area.draw(&Circle::new(c, 3, MAGENTA.filled()))?,
            Mark::Dot(false) => area.draw(&Circle::new(c, 3, MAGENTA.stroke_width(1)))?,
            Mark::Plus => {
                area.draw(&PathElement::new(
                    vec![(16, y), (28, y)],
                    RGBColor(90, 0, 140).stroke_width(2),
                ))?;
                area.draw(&PathElement::new(
                    vec![(22, y - 6), (22, y + 6)],
                    RGBColor(90, 0, 140).stroke_width(2),
                ))?
            }
            Mark::Square(true) => {
                area.draw(&Rectangle::new([(18, y - 4), (26, y + 4)], BLUE.filled()))?
            }
            Mark::Square(false) => area.draw(&Rectangle::new(
                [(17, y - 5), (27, y + 5)],
                BLACK.stroke_width(2),
            ))?,
        }
        let mut text = label;
        if text.chars().count() > 32 {
            text = text.chars().take(31).collect::<String>() + "…";
        }
        area.draw(&Text::new(text, (44, y - 7), font.clone()))?;
        y += LEGEND_LINE as i32;
    }
    if let Some(end) = &log.end {
        y += 6;
        let mut s = format!("end: {} ({})", end.tree_status, end.reason);
        if s.chars().count() > 36 {
            s = s.chars().take(35).collect::<String>() + "…";
        }
        area.draw(&Text::new(s, (8, y - 7), font.clone()))?;
    }
    Ok(())
}

/// Renders `view` as an SVG document.
pub fn render_svg(log: &FlightLog, opts: &RenderOptions, view: View) -> Result<String, VizError> {
    ensure_font()?;
    let lay = layout(log, opts, view, legend_line_count(log))?;
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, (lay.width, lay.height)).into_drawing_area();
        draw(root, log, opts, view, &lay).map_err(err(view))?;
    }
    Ok(s)
}

/// Renders `view` as a PNG image (bytes).
pub fn render_png(log: &FlightLog, opts: &RenderOptions, view: View) -> Result<Vec<u8>, VizError> {
    ensure_font()?;
    let lay = layout(log, opts, view, legend_line_count(log))?;
    let mut buf = vec![255u8; lay.width as usize * lay.height as usize * 3];
    {
        let root =
            BitMapBackend::with_buffer(&mut buf, (lay.width, lay.height)).into_drawing_area();
        draw(root, log, opts, view, &lay).map_err(err(view))?;
    }
    let mut out = Vec::new();
    use image::ImageEncoder;
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&buf, lay.width, lay.height, image::ColorType::Rgb8)
        .map_err(|x| err(view)(format!("PNG encoding: {x}")))?;
    Ok(out)
}

/// The top view (x-y) as SVG.
pub fn render_top_view(log: &FlightLog, opts: &RenderOptions) -> Result<String, VizError> {
    render_svg(log, opts, View::Top)
}

/// The side view (x-z) as SVG.
pub fn render_side_view(log: &FlightLog, opts: &RenderOptions) -> Result<String, VizError> {
    render_svg(log, opts, View::Side)
}

/// The top view (x-y) as PNG bytes.
pub fn render_top_view_png(log: &FlightLog, opts: &RenderOptions) -> Result<Vec<u8>, VizError> {
    render_png(log, opts, View::Top)
}

/// The side view (x-z) as PNG bytes.
pub fn render_side_view_png(log: &FlightLog, opts: &RenderOptions) -> Result<Vec<u8>, VizError> {
    render_png(log, opts, View::Side)
}

/// Writes `stem-top.svg`, `stem-top.png`, `stem-side.svg` and
/// `stem-side.png` into `dir` (created if missing) with default options.
pub fn write_pictures(log: &FlightLog, dir: &Path, stem: &str) -> Result<Pictures, VizError> {
    write_pictures_with(log, dir, stem, &RenderOptions::default())
}

/// [`write_pictures`] with options.
pub fn write_pictures_with(
    log: &FlightLog,
    dir: &Path,
    stem: &str,
    opts: &RenderOptions,
) -> Result<Pictures, VizError> {
    if stem.is_empty() || stem.contains(['/', '\\']) {
        return Err(VizError::BadOption {
            name: "stem",
            reason: format!("must be a plain non-empty file name, got {stem:?}"),
        });
    }
    std::fs::create_dir_all(dir).map_err(|source| VizError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let write = |name: String, bytes: &[u8]| -> Result<PathBuf, VizError> {
        let path = dir.join(name);
        std::fs::write(&path, bytes).map_err(|source| VizError::Io {
            path: path.clone(),
            source,
        })?;
        Ok(path)
    };
    Ok(Pictures {
        top_svg: write(
            format!("{stem}-top.svg"),
            render_top_view(log, opts)?.as_bytes(),
        )?,
        top_png: write(format!("{stem}-top.png"), &render_top_view_png(log, opts)?)?,
        side_svg: write(
            format!("{stem}-side.svg"),
            render_side_view(log, opts)?.as_bytes(),
        )?,
        side_png: write(
            format!("{stem}-side.png"),
            &render_side_view_png(log, opts)?,
        )?,
    })
}
