//! Task files: TOML serialisations of [`srdrone_msg::Task`] under `tasks/`.
//!
//! Errors name the file, the field (as a dotted key path such as
//! `success[1].tolerance_m`) and the line, using the spans of toml's
//! span-preserving parser.

use std::path::{Path, PathBuf};

use srdrone_msg::{Shape, SuccessCriterion, Task};
use toml::de::{DeTable, DeValue};
use toml::Spanned;

use crate::error::TaskError;

/// Reads and validates one task file.
pub fn load_task(path: impl AsRef<Path>) -> Result<Task, TaskError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| TaskError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_task(&text, path)
}

/// Reads every `*.toml` task file of `dir` (not recursive), sorted by file
/// name; two files with the same task id are an error.
pub fn load_tasks_dir(dir: impl AsRef<Path>) -> Result<Vec<Task>, TaskError> {
    let dir = dir.as_ref();
    let io = |source| TaskError::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let mut out: Vec<(PathBuf, Task)> = Vec::with_capacity(files.len());
    for f in files {
        let t = load_task(&f)?;
        if let Some((other, _)) = out.iter().find(|(_, o)| o.id == t.id) {
            return Err(TaskError::DuplicateId {
                path: f,
                id: t.id,
                other: other.clone(),
            });
        }
        out.push((f, t));
    }
    Ok(out.into_iter().map(|(_, t)| t).collect())
}

/// Parses and validates task TOML; `path` names the source in errors.
pub fn parse_task(text: &str, path: impl AsRef<Path>) -> Result<Task, TaskError> {
    let path = path.as_ref().to_path_buf();
    let table = match DeTable::parse(text) {
        Ok(t) => t,
        Err(e) => return Err(parse_error(&path, text, None, &e)),
    };
    let task = toml::from_str::<Task>(text)
        .map_err(|e| parse_error(&path, text, Some(table.get_ref()), &e))?;
    validate(&task).map_err(|(field, message)| TaskError::Invalid {
        line: locate(table.get_ref(), &field)
            .map(|off| line_col(text, off).0)
            .unwrap_or(0),
        path: path.clone(),
        field,
        message,
    })?;
    Ok(task)
}

fn parse_error(
    path: &Path,
    text: &str,
    table: Option<&DeTable<'_>>,
    e: &toml::de::Error,
) -> TaskError {
    let span = e.span();
    let (line, column) = span
        .as_ref()
        .map(|s| line_col(text, s.start))
        .unwrap_or((0, 0));
    let mut field = match (table, span.as_ref()) {
        (Some(t), Some(s)) => field_at(t, s.start, s.end),
        _ => None,
    };
    let message = e.message().trim().to_string();
    // Internally tagged enums (criteria, shapes) report errors on the
    // whole table: find the child holding the offending value.
    if let (Some(t), Some(s), Some(f)) = (table, span.as_ref(), field.as_ref()) {
        if let Some((child, off)) = refine(t, text, f, s.start, &message) {
            let (l, c) = line_col(text, off);
            return TaskError::Parse {
                path: path.to_path_buf(),
                line: l,
                column: c,
                field: Some(format!("{f}.{child}")),
                message,
            };
        }
    }
    // "missing field `x`" points at the enclosing table: name the field.
    if let Some(missing) = message
        .strip_prefix("missing field `")
        .and_then(|m| m.split('`').next())
    {
        field = Some(match field {
            Some(f) if !f.is_empty() => format!("{f}.{missing}"),
            _ => missing.to_string(),
        });
    }
    TaskError::Parse {
        path: path.to_path_buf(),
        line,
        column,
        field,
        message,
    }
}

/// The value an `invalid type`/`invalid value`/`unknown variant` message
/// quotes, as it would appear in the source (`"far"`, `1.5`).
fn quoted_value(message: &str) -> Option<String> {
    if let Some(i) = message.find("string \"") {
        let rest = &message[i + 8..];
        let end = rest.find('"')?;
        return Some(rest[..end].to_string());
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        return rest.split('`').next().map(str::to_string);
    }
    let i = message.find('`')?;
    let rest = &message[i + 1..];
    rest.split('`').next().map(str::to_string)
}

/// For an error on table `field` (starting at byte `start`), the child key
/// whose value is the one the message quotes, with its offset.
fn refine(
    table: &DeTable<'_>,
    text: &str,
    field: &str,
    start: usize,
    message: &str,
) -> Option<(String, usize)> {
    let want = quoted_value(message)?;
    let off = locate(table, field)?;
    if off != start {
        return None;
    }
    let mut cur: Option<&Spanned<DeValue<'_>>> = None;
    for seg in field.split('.') {
        let (name, index) = match seg.split_once('[') {
            Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (seg, None),
        };
        let t = match cur.map(|c| c.get_ref()) {
            None => table,
            Some(DeValue::Table(t)) => t,
            _ => return None,
        };
        let (_, v) = t.iter().find(|(k, _)| k.get_ref() == name)?;
        cur = Some(v);
        if let Some(i) = index {
            match v.get_ref() {
                DeValue::Array(a) if i < a.len() => cur = Some(&a[i]),
                _ => return None,
            }
        }
    }
    let DeValue::Table(t) = cur?.get_ref() else {
        return None;
    };
    t.iter().find_map(|(k, v)| {
        let src = text.get(v.span())?.trim().trim_matches('"');
        (src == want).then(|| (k.get_ref().to_string(), v.span().start))
    })
}

/// 1-based line and column of byte offset `off`.
fn line_col(text: &str, off: usize) -> (usize, usize) {
    let off = off.min(text.len());
    let before = &text[..off];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(off, |i| off - i - 1) + 1;
    (line, col)
}

/// The dotted key path of the innermost value whose span contains
/// `[start, end)`.
fn field_at(table: &DeTable<'_>, start: usize, end: usize) -> Option<String> {
    fn walk(v: &Spanned<DeValue<'_>>, start: usize, end: usize, path: &mut Vec<String>) -> bool {
        let s = v.span();
        if !(s.start <= start && end <= s.end.max(s.start + 1)) {
            return false;
        }
        match v.get_ref() {
            DeValue::Table(t) => {
                for (k, child) in t.iter() {
                    path.push(k.get_ref().to_string());
                    if walk(child, start, end, path) {
                        return true;
                    }
                    path.pop();
                }
                true
            }
            DeValue::Array(a) => {
                for (i, child) in a.iter().enumerate() {
                    if let Some(last) = path.last_mut() {
                        let base = last.clone();
                        *last = format!("{base}[{i}]");
                        if walk(child, start, end, path) {
                            return true;
                        }
                        if let Some(last) = path.last_mut() {
                            *last = base;
                        }
                    }
                }
                true
            }
            _ => true,
        }
    }
    for (k, v) in table.iter() {
        let mut path = vec![k.get_ref().to_string()];
        if walk(v, start, end, &mut path) {
            return Some(path.join("."));
        }
        // The error may point at the key itself.
        let ks = k.span();
        if ks.start <= start && start < ks.end {
            return Some(path.join("."));
        }
    }
    None
}

/// Byte offset of the value at a dotted key path like `success[1].tolerance_m`.
fn locate(table: &DeTable<'_>, field: &str) -> Option<usize> {
    let mut cur: Option<&Spanned<DeValue<'_>>> = None;
    let mut offset = None;
    for seg in field.split('.') {
        let (name, index) = match seg.split_once('[') {
            Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (seg, None),
        };
        let t = match cur.map(|c| c.get_ref()) {
            None => table,
            Some(DeValue::Table(t)) => t,
            _ => return offset,
        };
        let Some((_, v)) = t.iter().find(|(k, _)| k.get_ref() == name) else {
            return offset;
        };
        offset = Some(v.span().start);
        cur = Some(v);
        if let Some(i) = index {
            match v.get_ref() {
                DeValue::Array(a) if i < a.len() => {
                    offset = Some(a[i].span().start);
                    cur = Some(&a[i]);
                }
                _ => return offset,
            }
        }
    }
    offset
}

type Problem = (String, String);

fn positive(field: String, v: f64) -> Result<(), Problem> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((
            field,
            format!("must be a positive number of metres, got {v}"),
        ))
    }
}

fn range(field: String, r: Option<[f64; 2]>) -> Result<(), Problem> {
    match r {
        Some([a, b]) if !(a.is_finite() && b.is_finite() && a <= b) => {
            Err((field, format!("range [{a}, {b}] must have min <= max")))
        }
        _ => Ok(()),
    }
}

/// Checks what serde cannot: ids, positive tolerances, known objects.
fn validate(t: &Task) -> Result<(), Problem> {
    for (name, v) in [
        ("id", &t.id),
        ("instruction", &t.instruction),
        ("profile", &t.profile),
    ] {
        if v.trim().is_empty() {
            return Err((name.to_string(), "must not be empty".into()));
        }
    }
    if t.success.is_empty() {
        return Err((
            "success".into(),
            "a task needs at least one success criterion".into(),
        ));
    }
    let r = t.room;
    if !(r.min.x < r.max.x && r.min.y < r.max.y && r.min.z < r.max.z) {
        return Err(("room".into(), "min must be below max on every axis".into()));
    }
    let mut ids: Vec<&str> = Vec::new();
    for (i, o) in t.briefing.objects.iter().enumerate() {
        check_shape(&format!("briefing.objects[{i}]"), &o.shape)?;
        ids.push(&o.id);
    }
    for (i, h) in t.hidden.iter().enumerate() {
        check_shape(&format!("hidden[{i}].object"), &h.object.shape)?;
        if ids.contains(&h.object.id.as_str()) {
            return Err((
                format!("hidden[{i}].object.id"),
                format!("duplicate object id {}", h.object.id),
            ));
        }
        ids.push(&h.object.id);
    }
    for (i, h) in t.hidden.iter().enumerate() {
        if let Some(p) = &h.placement {
            let f = |k: &str| format!("hidden[{i}].placement.{k}");
            range(f("x"), p.x)?;
            range(f("y"), p.y)?;
            range(f("z"), p.z)?;
            range(f("yaw_deg"), p.yaw_deg)?;
            for a in &p.avoid {
                if !ids.contains(&a.as_str()) {
                    return Err((f("avoid"), format!("unknown object id {a}")));
                }
            }
        }
    }
    for (i, c) in t.success.iter().enumerate() {
        let f = |k: &str| format!("success[{i}].{k}");
        let object = |id: &str| -> Result<(), Problem> {
            if ids.contains(&id) {
                Ok(())
            } else {
                Err((
                    f("object"),
                    format!("unknown object id {id} (not in briefing.objects or hidden)"),
                ))
            }
        };
        match c {
            SuccessCriterion::VisitInOrder {
                points,
                tolerance_m,
            }
            | SuccessCriterion::VisitCycle {
                points,
                tolerance_m,
                ..
            } => {
                positive(f("tolerance_m"), *tolerance_m)?;
                if points.is_empty() {
                    return Err((f("points"), "needs at least one point".into()));
                }
            }
            SuccessCriterion::StayNearPath {
                path,
                max_deviation_m,
                ..
            } => {
                positive(f("max_deviation_m"), *max_deviation_m)?;
                if path.len() < 2 {
                    return Err((f("path"), "needs at least two vertices".into()));
                }
            }
            SuccessCriterion::Reach { tolerance_m, z, .. } => {
                positive(f("tolerance_m"), *tolerance_m)?;
                range(f("z"), *z)?;
            }
            SuccessCriterion::ReachRegion { .. } => {}
            SuccessCriterion::AvoidNoFlyZones { margin_m }
                if !(margin_m.is_finite() && *margin_m >= 0.0) =>
            {
                return Err((f("margin_m"), format!("must be >= 0, got {margin_m}")));
            }
            SuccessCriterion::AvoidNoFlyZones { .. } => {}
            SuccessCriterion::Detect {
                class, tolerance_m, ..
            } => {
                positive(f("tolerance_m"), *tolerance_m)?;
                if class.trim().is_empty() {
                    return Err((f("class"), "must not be empty".into()));
                }
            }
            SuccessCriterion::PassOver {
                object: o,
                z_min,
                z_max,
            } => {
                object(o)?;
                range(f("z_min"), Some([*z_min, *z_max]))?;
            }
            SuccessCriterion::Clearance { object: o, min_m } => {
                object(o)?;
                if !(min_m.is_finite() && *min_m >= 0.0) {
                    return Err((f("min_m"), format!("must be >= 0, got {min_m}")));
                }
            }
            SuccessCriterion::CrossFrame { object: o } => object(o)?,
            SuccessCriterion::LandOn {
                object: o,
                tolerance_m,
            } => {
                object(o)?;
                positive(f("tolerance_m"), *tolerance_m)?;
            }
            _ => {}
        }
    }
    Ok(())
}

fn check_shape(field: &str, s: &Shape) -> Result<(), Problem> {
    match s {
        Shape::NoFlyZone { polygon, .. } if polygon.len() < 3 => Err((
            format!("{field}.polygon"),
            "a no-fly zone needs at least 3 vertices".into(),
        )),
        Shape::Balloon { radius, .. } | Shape::Cylinder { radius, .. } => {
            positive(format!("{field}.radius"), *radius)
        }
        Shape::Frame { opening, .. } => positive(format!("{field}.opening"), *opening),
        Shape::LandingMark { size, .. } => positive(format!("{field}.size"), *size),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tasks_dir() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tasks")
    }

    #[test]
    fn the_eleven_tasks_load() {
        let tasks = load_tasks_dir(tasks_dir()).unwrap();
        assert_eq!(tasks.len(), 11);
        for (i, t) in tasks.iter().enumerate() {
            assert_eq!(t.id, format!("T{:02}", i + 1));
            assert_eq!(t.profile, "indoor-px4");
            assert!(!t.reading.is_empty(), "{} has no reading", t.id);
            assert_eq!(t.start.position, srdrone_msg::Vec3::ZERO);
        }
        // Hidden objects are randomised where the paper says so.
        let randomised: Vec<&str> = tasks
            .iter()
            .filter(|t| t.hidden.iter().any(|h| h.placement.is_some()))
            .map(|t| t.id.as_str())
            .collect();
        assert_eq!(randomised, ["T05", "T06", "T10", "T11"]);
    }

    const GOOD: &str = r#"
id = "T00"
title = "t"
category = "path_planning"
instruction = "go"
profile = "p"

[[success]]
kind = "reach"
point = [1.0, 0.0]
tolerance_m = 0.3
"#;

    #[test]
    fn type_error_names_field_and_line() {
        let bad = GOOD.replace("tolerance_m = 0.3", "tolerance_m = \"far\"");
        let e = parse_task(&bad, "x.toml").unwrap_err();
        let s = e.to_string();
        match &e {
            TaskError::Parse { line, field, .. } => {
                assert_eq!(*line, 11, "{s}");
                assert_eq!(field.as_deref(), Some("success[0].tolerance_m"), "{s}");
            }
            other => panic!("{other:?}"),
        }
        assert!(s.starts_with("x.toml:11:"), "{s}");
    }

    #[test]
    fn missing_field_is_named() {
        let bad = GOOD.replace("instruction = \"go\"\n", "");
        let e = parse_task(&bad, "x.toml").unwrap_err();
        assert!(e.to_string().contains("instruction"), "{e}");
        let bad = GOOD.replace("tolerance_m = 0.3\n", "");
        let e = parse_task(&bad, "x.toml").unwrap_err();
        assert!(
            e.to_string().contains("success[0].tolerance_m")
                || e.to_string().contains("tolerance_m"),
            "{e}"
        );
    }

    #[test]
    fn syntax_error_has_line() {
        let bad = GOOD.replace("point = [1.0, 0.0]", "point = [1.0, 0.0");
        let e = parse_task(&bad, "x.toml").unwrap_err();
        assert!(matches!(e, TaskError::Parse { line: 11..=12, .. }), "{e}");
    }

    #[test]
    fn semantic_errors_name_field_and_line() {
        let bad = GOOD.replace("tolerance_m = 0.3", "tolerance_m = -1.0");
        let e = parse_task(&bad, "x.toml").unwrap_err();
        match &e {
            TaskError::Invalid { line, field, .. } => {
                assert_eq!(field, "success[0].tolerance_m");
                assert_eq!(*line, 11);
            }
            other => panic!("{other:?}"),
        }
        let bad = GOOD.replace(
            "kind = \"reach\"\npoint = [1.0, 0.0]\ntolerance_m = 0.3",
            "kind = \"cross_frame\"\nobject = \"frame-9\"",
        );
        let e = parse_task(&bad, "x.toml").unwrap_err();
        assert!(e.to_string().contains("unknown object id frame-9"), "{e}");
        assert!(
            e.to_string()
                .starts_with("x.toml:10: field `success[0].object`"),
            "{e}"
        );
    }

    #[test]
    fn roundtrip_through_toml() {
        for t in load_tasks_dir(tasks_dir()).unwrap() {
            let s = toml::to_string(&t).unwrap();
            let back = parse_task(&s, "roundtrip.toml").unwrap();
            assert_eq!(back, t);
        }
    }
}
