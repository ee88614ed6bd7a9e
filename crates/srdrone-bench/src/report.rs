//! Reports: Markdown and HTML built from one list of blocks, SVG
//! refinement curves, per-task flight paths, failure examples and the
//! plan-level failure table.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use srdrone_reason::{EvaluatorKind, Reasoner};

use crate::episode::{fly_plan, refly, BenchTask, EpisodeResult};
use crate::error::BenchError;
use crate::method::Method;
use crate::metrics::{summarise, MethodSummary};
use crate::paper::{paper_sr, CATEGORIES, PAPER_FAILSET};

/// What the report says about the run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ReportMeta {
    /// Reasoner label (model).
    pub model: String,
    /// True for the offline reasoner.
    pub offline: bool,
    /// Seeds used.
    pub seeds: Vec<u64>,
    /// Methods in order.
    pub methods: Vec<Method>,
    /// Task ids.
    pub tasks: Vec<String>,
    /// Refinements after the first flight.
    pub max_refinements: u32,
    /// `git rev-parse HEAD`, when known.
    pub commit: Option<String>,
    /// The recording of every LLM exchange, when one was made.
    pub recording: Option<PathBuf>,
    /// The frozen experience base used, if any.
    pub experience: Option<PathBuf>,
    /// The command line.
    pub command: String,
    /// Wall time of the invocation that finished the suite, s.
    pub wall_s: f64,
    /// Worker threads.
    pub jobs: usize,
}

/// A report block.
#[derive(Debug, Clone)]
enum Block {
    H(u8, String),
    P(String),
    Table(Vec<String>, Vec<Vec<String>>),
    Img(String, String),
    Pre(String),
}

/// The plan-level failure table measured here (one row per evaluator).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FailsetRow {
    /// Evaluator.
    pub evaluator: String,
    /// Det, %.
    pub det: f64,
    /// Exp, %.
    pub exp: f64,
    /// Loc, %.
    pub loc: f64,
    /// False alarms, %.
    pub false_alarm: f64,
    /// Labelled flights scored.
    pub flights: usize,
    /// Labels in the set.
    #[serde(default)]
    pub labels: usize,
    /// Flights flown again from their seeds (logs not on disk).
    #[serde(default)]
    pub regenerated: usize,
    /// Re-flown flights whose oracle verdict no longer matches the label
    /// (left out).
    #[serde(default)]
    pub mismatched: usize,
}

/// Scores the three evaluators on the labelled plan-level failure set in
/// `dir` (`srdrone-eval`'s layout, `data/failset/`) with `reasoner`, using
/// `srdrone_eval::failset::metrics` (Det, Loc, Exp, false alarms). A
/// label's flight log is read from `dir/logs/` when present, else flown
/// again from its seed and plan on the benchmark's executor (`tasks` must
/// hold the label's task; the logs are not committed) — read-only: nothing
/// is written to `dir`. A re-flown flight whose oracle verdict differs from
/// its label is left out and counted in `FailsetRow::mismatched`. `None`
/// when the directory has no labels.
pub fn failset_table(
    dir: &Path,
    reasoner: &dyn Reasoner,
    tasks: &[BenchTask],
) -> Result<Option<Vec<FailsetRow>>, BenchError> {
    let labels = match srdrone_eval::failset::read_labels(dir) {
        Ok(l) if !l.is_empty() => l,
        _ => return Ok(None),
    };
    // The flights, once for the three evaluators.
    let mut flights = Vec::new();
    let mut mismatched = 0;
    let mut regenerated = 0;
    for l in &labels {
        if let Ok(log) = srdrone_eval::failset::read_log(dir, l) {
            flights.push((l, log));
            continue;
        }
        let Some(t) = tasks.iter().find(|t| t.task.id == l.task) else {
            continue;
        };
        let Ok(log) = fly_plan(t, l.seed, &l.plan_xml) else {
            continue;
        };
        let v = srdrone_eval::oracle::check(&t.task, &log);
        if v.success == l.failed_by_oracle {
            mismatched += 1;
            continue;
        }
        regenerated += 1;
        flights.push((l, log));
    }
    let mut rows = Vec::new();
    for kind in [
        EvaluatorKind::RawStream,
        EvaluatorKind::FinalState,
        EvaluatorKind::Continuous,
    ] {
        let ev = srdrone_eval::evaluator::evaluator(kind);
        let mut c = srdrone_eval::failset::metrics::Counts::default();
        let mut n = 0;
        for (l, log) in &flights {
            let Ok(e) = ev.evaluate(log, reasoner) else {
                continue;
            };
            c.add(srdrone_eval::failset::metrics::score(l, &e.verdict));
            n += 1;
        }
        rows.push(FailsetRow {
            evaluator: kind.as_str().to_string(),
            // `Counts` already gives percentages.
            det: c.det(),
            exp: c.exp(),
            loc: c.loc(),
            false_alarm: c.false_alarm(),
            flights: n,
            labels: labels.len(),
            regenerated,
            mismatched,
        });
    }
    Ok(Some(rows))
}

/// Budget (flights) of a method.
pub fn budget_of(method: Method, max_refinements: u32) -> u32 {
    match method {
        Method::Chatfly | Method::LlmPlannerHlp => 1,
        _ => max_refinements + 1,
    }
}

/// Summaries of every method over `results` (only the episodes of
/// `meta`'s methods, tasks and seeds).
pub fn summaries(results: &[EpisodeResult], meta: &ReportMeta) -> Vec<MethodSummary> {
    let picked: Vec<&EpisodeResult> = results
        .iter()
        .filter(|r| {
            meta.methods.contains(&r.method)
                && meta.tasks.contains(&r.task)
                && meta.seeds.contains(&r.seed)
        })
        .collect();
    meta.methods
        .iter()
        .map(|&m| summarise(m, &picked, &CATEGORIES, budget_of(m, meta.max_refinements)))
        .collect()
}

fn pct(x: f64) -> String {
    format!("{:.1}%", x * 100.0)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#ff7f0e", "#17becf",
];

/// An SVG line chart of SR after each flight, one line per method.
pub fn curve_svg(title: &str, series: &[(String, Vec<f64>)]) -> String {
    let (w, h, l, r, t, b) = (520.0, 320.0, 50.0, 190.0, 30.0, 40.0);
    let pw = w - l - r;
    let ph = h - t - b;
    let kmax = series.iter().map(|s| s.1.len()).max().unwrap_or(1).max(2);
    let x = |i: usize| l + pw * i as f64 / (kmax - 1) as f64;
    let y = |v: f64| t + ph * (1.0 - v);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="11">"#
    );
    let _ = write!(
        s,
        r#"<rect width="{w}" height="{h}" fill="white"/><text x="{l}" y="18" font-size="13">{}</text>"#,
        esc(title)
    );
    for g in 0..=4 {
        let v = g as f64 / 4.0;
        let _ = write!(
            s,
            r##"<line x1="{l}" x2="{}" y1="{yy}" y2="{yy}" stroke="#ddd"/><text x="{}" y="{}" text-anchor="end">{}%</text>"##,
            l + pw,
            l - 4.0,
            y(v) + 4.0,
            (v * 100.0) as u32,
            yy = y(v)
        );
    }
    for i in 0..kmax {
        let _ = write!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            x(i),
            t + ph + 15.0,
            i + 1
        );
    }
    let _ = write!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">flights (1 = first plan, then refinements)</text>"#,
        l + pw / 2.0,
        h - 6.0
    );
    for (si, (name, vals)) in series.iter().enumerate() {
        let c = COLORS[si % COLORS.len()];
        let pts: Vec<String> = vals
            .iter()
            .enumerate()
            .map(|(i, v)| format!("{:.1},{:.1}", x(i), y(*v)))
            .collect();
        let _ = write!(
            s,
            r#"<polyline fill="none" stroke="{c}" stroke-width="2" points="{}"/>"#,
            pts.join(" ")
        );
        for p in &pts {
            let (px, py) = p.split_once(',').unwrap_or(("0", "0"));
            let _ = write!(s, r#"<circle cx="{px}" cy="{py}" r="2.5" fill="{c}"/>"#);
        }
        let ly = t + 14.0 * si as f64 + 6.0;
        let _ = write!(
            s,
            r#"<line x1="{}" x2="{}" y1="{ly}" y2="{ly}" stroke="{c}" stroke-width="2"/><text x="{}" y="{}">{}</text>"#,
            l + pw + 10.0,
            l + pw + 26.0,
            l + pw + 30.0,
            ly + 4.0,
            esc(name)
        );
    }
    s.push_str("</svg>");
    s
}

/// Files a report wrote.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ReportFiles {
    /// `report.md`.
    pub markdown: PathBuf,
    /// `report.html`.
    pub html: PathBuf,
    /// `summary.json`.
    pub summary: PathBuf,
    /// Curve SVGs.
    pub curves: Vec<PathBuf>,
    /// Flight-path pictures.
    pub paths: Vec<PathBuf>,
}

/// Writes `report.md`, `report.html`, `summary.json`, `curves/*.svg` and
/// (when `paths`) `paths/*.svg` into `out`.
pub fn write_report(
    out: &Path,
    results: &[EpisodeResult],
    tasks: &[BenchTask],
    meta: &ReportMeta,
    failset: Option<&[FailsetRow]>,
    paths: bool,
) -> Result<ReportFiles, BenchError> {
    let sums = summaries(results, meta);
    let mut blocks = Vec::new();
    blocks.push(Block::H(1, "srdrone benchmark report".into()));
    let mut head = format!(
        "Model: **{}**. Seeds: {} ({} per task). Tasks: {}. Budget: first flight + at most {} refinements (static methods: one flight). Commit: {}. ",
        meta.model,
        seed_range(&meta.seeds),
        meta.seeds.len(),
        meta.tasks.join(", "),
        meta.max_refinements,
        meta.commit.as_deref().unwrap_or("unknown")
    );
    match &meta.recording {
        Some(r) => {
            let _ = write!(head, "Recording of every exchange: `{}`. ", r.display());
        }
        None => head.push_str("Recording: none (the offline reasoner makes no exchanges). "),
    }
    match &meta.experience {
        Some(e) => {
            let _ = write!(head, "Frozen experience base: `{}`. ", e.display());
        }
        None => head.push_str("Frozen experience base: none (empty). "),
    }
    let _ = write!(
        head,
        "Command: `{}` ({} threads, {:.1} s wall for this invocation).",
        meta.command, meta.jobs, meta.wall_s
    );
    blocks.push(Block::P(head));
    if meta.offline {
        blocks.push(Block::P(
            "The reasoner is the offline rule-based one: the baselines ChatFly, LLM-Planner-HLP, \
             LLM-Planner and REFLECT run as their **offline adaptations** (typed plan/judge/modify \
             requests standing in for their own prompts; see `srdrone-bench/src/method.rs`). \
             Their numbers measure the protocol (attempt budget, feedback signal), not an LLM."
                .into(),
        ));
    }
    blocks.push(Block::P(
        "SR (the paper's formula): an episode (task × seed) counts once, at the first flight that \
         passes the task oracle (ground truth the method never sees), within the budget; SR = \
         successes / episodes of the category. Brackets: Wilson 95 % interval over episodes."
            .into(),
    ));

    // Main table, ours beside the paper's.
    blocks.push(Block::H(
        2,
        "Success rate per category (ours vs the paper's)".into(),
    ));
    let mut hdr = vec!["Method".to_string()];
    for c in CATEGORIES {
        hdr.push(format!("{c} (ours)"));
        hdr.push(format!("{c} (paper)"));
    }
    hdr.push("All (ours)".into());
    let mut rows = Vec::new();
    for s in &sums {
        let mut row = vec![label(s.method, meta.offline)];
        let paper = paper_sr(s.method);
        for (ci, c) in CATEGORIES.iter().enumerate() {
            row.push(s.sr.get(*c).map(|r| r.display()).unwrap_or_default());
            row.push(
                paper
                    .map(|p| format!("{:.2}% (paper)", p[ci]))
                    .unwrap_or_else(|| "–".into()),
            );
        }
        row.push(s.overall.display());
        rows.push(row);
    }
    blocks.push(Block::Table(hdr, rows));

    // Costs.
    blocks.push(Block::H(2, "Cost and validity per method".into()));
    let hdr = [
        "Method",
        "Episodes",
        "Delivered-flight SR",
        "Invalid-plan rate",
        "No valid plan",
        "Flights / episode",
        "LLM calls / episode",
        "Tokens / episode",
        "Wall (summed episodes)",
    ]
    .map(String::from)
    .to_vec();
    let rows = sums
        .iter()
        .map(|s| {
            vec![
                label(s.method, meta.offline),
                s.episodes.to_string(),
                s.delivered.display(),
                pct(s.invalid_plan_rate),
                s.no_valid_plan.to_string(),
                format!("{:.2}", s.flights_per_episode),
                format!("{:.2}", s.calls_per_episode),
                format!("{:.0}", s.tokens_per_episode),
                format!("{:.2} s", s.wall_s),
            ]
        })
        .collect();
    blocks.push(Block::Table(hdr, rows));

    // Curves.
    blocks.push(Block::H(
        2,
        "SR after each flight (refinement curves)".into(),
    ));
    let curve_dir = out.join("curves");
    std::fs::create_dir_all(&curve_dir).map_err(|e| BenchError::io(&curve_dir, e))?;
    let mut curve_files = Vec::new();
    for c in CATEGORIES.iter().copied().chain(["all"]) {
        let series: Vec<(String, Vec<f64>)> = sums
            .iter()
            .filter(|s| budget_of(s.method, meta.max_refinements) > 1)
            .filter_map(|s| {
                s.curves
                    .get(c)
                    .map(|v| (s.method.title().to_string(), v.clone()))
            })
            .collect();
        if series.is_empty() {
            continue;
        }
        let file = curve_dir.join(format!("{}.svg", slug(c)));
        std::fs::write(&file, curve_svg(c, &series)).map_err(|e| BenchError::io(&file, e))?;
        blocks.push(Block::Img(c.to_string(), format!("curves/{}.svg", slug(c))));
        curve_files.push(file);
    }
    let mut hdr = vec!["Method".to_string(), "Category".to_string()];
    let kmax = meta.max_refinements + 1;
    for k in 1..=kmax {
        hdr.push(format!("SR@{k}"));
    }
    let mut rows = Vec::new();
    for s in &sums {
        if let Some(v) = s.curves.get("all") {
            let mut row = vec![label(s.method, meta.offline), "all".into()];
            for k in 0..kmax as usize {
                row.push(v.get(k).or(v.last()).map(|x| pct(*x)).unwrap_or_default());
            }
            rows.push(row);
        }
    }
    blocks.push(Block::Table(hdr, rows));

    // Plan-level failure table.
    blocks.push(Block::H(
        2,
        "Plan-level failure evaluation (Det / Exp / Loc)".into(),
    ));
    let hdr = [
        "Evaluator",
        "Det",
        "Exp",
        "Loc",
        "False alarms",
        "Flights",
        "Source",
    ]
    .map(String::from)
    .to_vec();
    let mut rows: Vec<Vec<String>> = PAPER_FAILSET
        .iter()
        .map(|(m, d, e, l)| {
            vec![
                m.to_string(),
                format!("{d:.2}"),
                format!("{e:.2}"),
                format!("{l:.2}"),
                "–".into(),
                "176".into(),
                "the paper's (its Table, GPT-class model)".into(),
            ]
        })
        .collect();
    match failset {
        Some(fs) => {
            if let Some(r) = fs.first() {
                blocks.push(Block::P(format!(
                    "Ours: the plan-level failure set `data/failset/` ({} labelled flights; {} flown \
                     again from their seeds for this report, {} left out because the re-flown \
                     verdict no longer matches the label), scored with \
                     `srdrone_eval::failset::metrics` — Det = failures judged failed, Loc = \
                     failures whose verdict names the first wrong node, Exp = detected failures \
                     whose explanation names the cause; judged by {}. The paper's rows are the \
                     paper's numbers, not reproduced here.",
                    r.labels, r.regenerated, r.mismatched, meta.model
                )));
            }
            for r in fs {
                rows.push(vec![
                    r.evaluator.clone(),
                    format!("{:.2}", r.det),
                    format!("{:.2}", r.exp),
                    format!("{:.2}", r.loc),
                    format!("{:.2}", r.false_alarm),
                    r.flights.to_string(),
                    format!("ours ({})", meta.model),
                ]);
            }
        }
        None => blocks.push(Block::P(
            "No labelled failure set was found (data/failset/): only the paper's row is shown."
                .into(),
        )),
    }
    blocks.push(Block::Table(hdr, rows));

    // Failure examples.
    blocks.push(Block::H(2, "Failure examples".into()));
    let mut shown = 0;
    for m in [Method::Srdrone, Method::Reflect, Method::LlmPlanner] {
        if !meta.methods.contains(&m) {
            continue;
        }
        for r in results
            .iter()
            .filter(|r| r.method == m && r.first_success().is_none() && !r.flights.is_empty())
            .filter(|r| meta.tasks.contains(&r.task) && meta.seeds.contains(&r.seed))
            .take(2)
        {
            let last = r.flights.last();
            blocks.push(Block::H(
                3,
                format!("{} on {} (seed {})", label(m, meta.offline), r.task, r.seed),
            ));
            blocks.push(Block::P(format!(
                "Oracle: {}. Method's judgement: {}. Explanation: {}. Stop: {} {}",
                last.map(|f| f.oracle_reason.as_str()).unwrap_or(""),
                match last.and_then(|f| f.judged_success) {
                    Some(true) => "success (wrong)",
                    Some(false) => "failure",
                    None => "none (static)",
                },
                last.map(|f| f.explanation.as_str()).unwrap_or(""),
                r.stop,
                r.stop_detail
            )));
            if !r.last_evidence.is_empty() {
                blocks.push(Block::Pre(r.last_evidence.clone()));
            }
            shown += 1;
        }
    }
    if shown == 0 {
        blocks.push(Block::P("No failed episodes.".into()));
    }

    // Flight paths.
    let mut path_files = Vec::new();
    if paths {
        blocks.push(Block::H(
            2,
            "Flight paths (first seed, last flight of each method)".into(),
        ));
        let dir = out.join("paths");
        std::fs::create_dir_all(&dir).map_err(|e| BenchError::io(&dir, e))?;
        let seed = meta.seeds.first().copied().unwrap_or(0);
        for t in tasks.iter().filter(|t| meta.tasks.contains(&t.task.id)) {
            blocks.push(Block::H(
                3,
                format!("{}: {}", t.task.id, t.task.instruction),
            ));
            for &m in &meta.methods {
                let Some(r) = results
                    .iter()
                    .find(|r| r.method == m && r.task == t.task.id && r.seed == seed)
                else {
                    continue;
                };
                if r.last_plan.is_empty() && r.program.is_empty() {
                    blocks.push(Block::P(format!("{}: no plan flew.", m.title())));
                    continue;
                }
                let Ok(log) = refly(t, r) else {
                    continue;
                };
                let opts = srdrone_viz::RenderOptions {
                    title: Some(format!(
                        "{} · {} · {}",
                        t.task.id,
                        m.title(),
                        if r.delivered_success() {
                            "success"
                        } else {
                            "failure"
                        }
                    )),
                    ..srdrone_viz::RenderOptions::default()
                };
                let Ok(svg) = srdrone_viz::render_top_view(&log, &opts) else {
                    continue;
                };
                let name = format!("{}-{}.svg", t.task.id, m.name());
                let file = dir.join(&name);
                std::fs::write(&file, svg).map_err(|e| BenchError::io(&file, e))?;
                blocks.push(Block::Img(
                    format!("{} {}", t.task.id, m.title()),
                    format!("paths/{name}"),
                ));
                path_files.push(file);
            }
        }
    }

    let md = render_md(&blocks);
    let html = render_html(&blocks);
    let markdown = out.join("report.md");
    let html_p = out.join("report.html");
    let summary = out.join("summary.json");
    std::fs::write(&markdown, md).map_err(|e| BenchError::io(&markdown, e))?;
    std::fs::write(&html_p, html).map_err(|e| BenchError::io(&html_p, e))?;
    let js = serde_json::json!({ "meta": meta, "methods": sums, "failset": failset });
    std::fs::write(
        &summary,
        serde_json::to_string_pretty(&js).unwrap_or_default(),
    )
    .map_err(|e| BenchError::io(&summary, e))?;
    Ok(ReportFiles {
        markdown,
        html: html_p,
        summary,
        curves: curve_files,
        paths: path_files,
    })
}

/// A method's report label (baselines marked as offline adaptations).
pub fn label(m: Method, offline: bool) -> String {
    if offline && m.is_baseline() {
        format!("{} (offline adaptation)", m.title())
    } else {
        m.title().to_string()
    }
}

fn seed_range(seeds: &[u64]) -> String {
    match (seeds.first(), seeds.last()) {
        (Some(a), Some(b)) if seeds.len() as u64 == b - a + 1 => format!("{a}..={b}"),
        _ => format!("{seeds:?}"),
    }
}

fn slug(s: &str) -> String {
    s.to_ascii_lowercase().replace(' ', "-")
}

fn render_md(blocks: &[Block]) -> String {
    let mut s = String::new();
    for b in blocks {
        match b {
            Block::H(n, t) => {
                let _ = writeln!(s, "{} {t}\n", "#".repeat(*n as usize));
            }
            Block::P(t) => {
                let _ = writeln!(s, "{t}\n");
            }
            Block::Table(h, rows) => {
                let _ = writeln!(s, "| {} |", h.join(" | "));
                let _ = writeln!(s, "|{}", "---|".repeat(h.len()));
                for r in rows {
                    let cells: Vec<String> = r.iter().map(|c| c.replace('|', "\\|")).collect();
                    let _ = writeln!(s, "| {} |", cells.join(" | "));
                }
                s.push('\n');
            }
            Block::Img(alt, src) => {
                let _ = writeln!(s, "![{alt}]({src})\n");
            }
            Block::Pre(t) => {
                let _ = writeln!(s, "```text\n{}\n```\n", t.replace("```", "'''"));
            }
        }
    }
    s
}

fn inline_md_to_html(t: &str) -> String {
    // Only what the report uses: **bold** and `code`.
    let e = esc(t);
    let mut out = String::new();
    let mut bold = false;
    let mut code = false;
    let mut chars = e.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '*' && chars.peek() == Some(&'*') {
            chars.next();
            out.push_str(if bold { "</b>" } else { "<b>" });
            bold = !bold;
        } else if c == '`' {
            out.push_str(if code { "</code>" } else { "<code>" });
            code = !code;
        } else {
            out.push(c);
        }
    }
    if bold {
        out.push_str("</b>");
    }
    if code {
        out.push_str("</code>");
    }
    out
}

fn render_html(blocks: &[Block]) -> String {
    let mut s = String::from(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>srdrone benchmark</title>\
         <style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;}\
         table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 6px}\
         th{background:#f3f3f3}pre{background:#f8f8f8;padding:8px;overflow-x:auto;font-size:12px}\
         img{max-width:520px;margin:4px}</style></head><body>\n",
    );
    for b in blocks {
        match b {
            Block::H(n, t) => {
                let _ = writeln!(s, "<h{n}>{}</h{n}>", esc(t));
            }
            Block::P(t) => {
                let _ = writeln!(s, "<p>{}</p>", inline_md_to_html(t));
            }
            Block::Table(h, rows) => {
                s.push_str("<table><tr>");
                for c in h {
                    let _ = write!(s, "<th>{}</th>", esc(c));
                }
                s.push_str("</tr>\n");
                for r in rows {
                    s.push_str("<tr>");
                    for c in r {
                        let _ = write!(s, "<td>{}</td>", esc(c));
                    }
                    s.push_str("</tr>\n");
                }
                s.push_str("</table>\n");
            }
            Block::Img(alt, src) => {
                let _ = writeln!(s, "<img alt=\"{}\" src=\"{}\">", esc(alt), esc(src));
            }
            Block::Pre(t) => {
                let _ = writeln!(s, "<pre>{}</pre>", esc(t));
            }
        }
    }
    s.push_str("</body></html>\n");
    s
}
