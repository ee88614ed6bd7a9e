//! BM25 over short texts: the retrieval fallback when no embedding model is
//! provisioned.

use std::collections::HashMap;

/// Lower-cased alphanumeric tokens.
pub fn tokenize(text: &str) -> Vec<String> {
    text.split(|c: char| !c.is_alphanumeric())
        .filter(|t| !t.is_empty())
        .map(|t| t.to_lowercase())
        .collect()
}

/// Scores each document against `query` with BM25 (k1 = 1.2, b = 0.75).
pub fn bm25_scores(query: &str, docs: &[String]) -> Vec<f64> {
    const K1: f64 = 1.2;
    const B: f64 = 0.75;
    let toks: Vec<Vec<String>> = docs.iter().map(|d| tokenize(d)).collect();
    let n = toks.len() as f64;
    if toks.is_empty() {
        return Vec::new();
    }
    let avgdl = toks.iter().map(|t| t.len() as f64).sum::<f64>() / n;
    let mut df: HashMap<&str, f64> = HashMap::new();
    for t in &toks {
        let mut seen: Vec<&str> = t.iter().map(|s| s.as_str()).collect();
        seen.sort_unstable();
        seen.dedup();
        for s in seen {
            *df.entry(s).or_insert(0.0) += 1.0;
        }
    }
    let q = tokenize(query);
    toks.iter()
        .map(|doc| {
            let dl = doc.len() as f64;
            let mut score = 0.0;
            for term in &q {
                let f = doc.iter().filter(|t| *t == term).count() as f64;
                if f == 0.0 {
                    continue;
                }
                let d = df.get(term.as_str()).copied().unwrap_or(0.0);
                let idf = ((n - d + 0.5) / (d + 0.5) + 1.0).ln();
                score += idf * f * (K1 + 1.0) / (f + K1 * (1.0 - B + B * dl / avgdl.max(1e-9)));
            }
            score
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_relevant_doc_first() {
        let docs = vec![
            "fly a square path around the center".to_string(),
            "find the balloon in the room".to_string(),
            "land on the landing mark avoiding no fly zones".to_string(),
        ];
        let s = bm25_scores("search for a balloon", &docs);
        assert!(s[1] > s[0] && s[1] > s[2], "{s:?}");
        let s = bm25_scores("avoid no-fly zones and land", &docs);
        assert!(s[2] > s[0] && s[2] > s[1], "{s:?}");
    }
}
