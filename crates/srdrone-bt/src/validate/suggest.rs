//! "Did you mean …?" suggestions by edit distance.

/// Levenshtein distance between `a` and `b` (by characters), case-insensitive
/// substitutions cost half so that `flytocoordinates` is close to
/// `FlyToCoordinates`. Returned in half-steps (×2).
pub fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).map(|j| 2 * j).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = 2 * i;
        for j in 1..=b.len() {
            let sub = if a[i - 1] == b[j - 1] {
                0
            } else if a[i - 1].to_lowercase().eq(b[j - 1].to_lowercase()) {
                1
            } else {
                2
            };
            cur[j] = (prev[j - 1] + sub).min(prev[j] + 2).min(cur[j - 1] + 2);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The candidate closest to `name`, if it is close enough (at most a third
/// of the length, minimum 2 edits) — or one that contains `name`
/// case-insensitively or is contained in it.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    // Long names get no suggestion (and cannot make this quadratic).
    const MAX_LEN: usize = 100;
    if name.len() > MAX_LEN {
        return None;
    }
    let limit = 2 * (name.chars().count() / 3).max(2);
    let lower = name.to_lowercase();
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == name || c.len() > MAX_LEN {
            continue;
        }
        let mut d = distance(name, c);
        let cl = c.to_lowercase();
        if lower.len() >= 4 && (cl.contains(&lower) || lower.contains(&cl)) && cl.len() >= 4 {
            d = d.min(limit);
        }
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `` `a`, `b`, `c` `` (or `none`).
pub fn list<'a>(items: impl IntoIterator<Item = &'a str>) -> String {
    let v: Vec<String> = items.into_iter().map(|s| format!("`{s}`")).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(distance("kitten", "sitting"), 6);
        assert_eq!(distance("", "ab"), 4);
        assert_eq!(distance("Fly", "fly"), 1);
        assert_eq!(
            closest("FlyToCoordinate", ["Land", "FlyToCoordinates", "TakeOff"]),
            Some("FlyToCoordinates")
        );
        assert_eq!(
            closest("coordinate", ["coordinates", "speed"]),
            Some("coordinates")
        );
        assert_eq!(closest("Xyzzy", ["Land", "TakeOff"]), None);
    }
}
