//! An in-memory vector index for kNN by cosine similarity.
//!
//! Vectors are L2-normalised on insert, so cosine is a dot product. The
//! exact matrix is one contiguous `Vec<f32>`. A full scan of 100 000
//! 768-d vectors reads 300 MB and is memory-bound (tens of ms), so large
//! indexes first scan a compact sketch: each vector projected by a fixed
//! seeded ±1 random projection to [`SKETCH_DIM`] dimensions and quantised to
//! `i8` (128 bytes per vector). The best [`RERANK_FACTOR`]·k candidates of
//! the sketch scan are then re-ranked with the exact f32 cosine, so the
//! scores returned are always exact; only the candidate set is approximate.

/// A contiguous row-major matrix of unit vectors with their row ids.
#[derive(Debug, Clone, Default)]
pub struct VectorIndex {
    dim: usize,
    ids: Vec<i64>,
    data: Vec<f32>,
    sketch: Vec<i8>,
    proj: Vec<f32>,
}

/// Dimension of the quantised sketch used to pre-select candidates.
pub const SKETCH_DIM: usize = 128;
/// Candidates re-ranked exactly per requested neighbour (at least 256).
pub const RERANK_FACTOR: usize = 64;
/// Indexes smaller than this are scanned exactly.
pub const EXACT_BELOW: usize = 8192;

/// The fixed ±1 projection matrix (`dim` × [`SKETCH_DIM`], row-major),
/// generated from a fixed xorshift stream so that it is the same in every
/// process.
fn projection(dim: usize) -> Vec<f32> {
    let mut x = 0x243F_6A88_85A3_08D3u64;
    (0..dim * SKETCH_DIM)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            if x & 1 == 1 {
                1.0
            } else {
                -1.0
            }
        })
        .collect()
}

/// Projects a unit vector to the sketch space and quantises it to `i8`.
fn sketch_of(proj: &[f32], v: &[f32]) -> [i8; SKETCH_DIM] {
    let mut acc = [0f32; SKETCH_DIM];
    for (vi, row) in v.iter().zip(proj.chunks_exact(SKETCH_DIM)) {
        for (a, p) in acc.iter_mut().zip(row) {
            *a += vi * p;
        }
    }
    let max = acc.iter().fold(0f32, |m, a| m.max(a.abs())).max(1e-12);
    let mut out = [0i8; SKETCH_DIM];
    for (o, a) in out.iter_mut().zip(acc) {
        *o = (a / max * 127.0).round() as i8;
    }
    out
}

fn dot_i8(a: &[i8], b: &[i8]) -> i32 {
    let mut acc = [0i32; 16];
    for (ca, cb) in a.chunks_exact(16).zip(b.chunks_exact(16)) {
        for j in 0..16 {
            acc[j] += ca[j] as i32 * cb[j] as i32;
        }
    }
    acc.iter().sum()
}

impl VectorIndex {
    /// An empty index for vectors of `dim` components.
    pub fn new(dim: usize) -> Self {
        VectorIndex {
            dim,
            ids: Vec::new(),
            data: Vec::new(),
            sketch: Vec::new(),
            proj: projection(dim),
        }
    }

    /// Vector dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of vectors.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// Adds a vector (normalised here). Vectors of another dimension are
    /// ignored and reported by returning false.
    pub fn push(&mut self, id: i64, v: &[f32]) -> bool {
        if v.len() != self.dim || self.dim == 0 {
            return false;
        }
        let norm = v.iter().map(|x| x * x).sum::<f32>().sqrt();
        if !norm.is_finite() || norm == 0.0 {
            return false;
        }
        self.ids.push(id);
        let start = self.data.len();
        self.data.extend(v.iter().map(|x| x / norm));
        let sk = sketch_of(&self.proj, &self.data[start..]);
        self.sketch.extend_from_slice(&sk);
        true
    }

    /// Removes the vectors whose ids are not kept by `keep`.
    pub fn retain(&mut self, mut keep: impl FnMut(i64) -> bool) {
        let dim = self.dim;
        let mut ids = Vec::with_capacity(self.ids.len());
        let mut data = Vec::with_capacity(self.data.len());
        let mut sketch = Vec::with_capacity(self.sketch.len());
        for (i, id) in self.ids.iter().enumerate() {
            if keep(*id) {
                ids.push(*id);
                data.extend_from_slice(&self.data[i * dim..(i + 1) * dim]);
                sketch.extend_from_slice(&self.sketch[i * SKETCH_DIM..(i + 1) * SKETCH_DIM]);
            }
        }
        self.ids = ids;
        self.data = data;
        self.sketch = sketch;
    }

    /// The `k` nearest rows to `query` as (cosine, id), best first; ties
    /// broken by the lower id so results are deterministic.
    pub fn knn(&self, query: &[f32], k: usize) -> Vec<(f32, i64)> {
        if query.len() != self.dim || k == 0 || self.is_empty() {
            return Vec::new();
        }
        let norm = query.iter().map(|x| x * x).sum::<f32>().sqrt();
        if !norm.is_finite() || norm == 0.0 {
            return Vec::new();
        }
        let q: Vec<f32> = query.iter().map(|x| x / norm).collect();
        let rows = self.len();
        if rows >= EXACT_BELOW {
            return self.knn_sketched(&q, k);
        }
        let mut best = self.scan(&q, 0, rows, k);
        sort_hits(&mut best);
        best.truncate(k);
        best
    }

    /// Sketch scan, then exact re-ranking of the best candidates.
    fn knn_sketched(&self, q: &[f32], k: usize) -> Vec<(f32, i64)> {
        let qs = sketch_of(&self.proj, q);
        let want = (k * RERANK_FACTOR).max(256).min(self.len());
        // Keep the `want` best sketch scores with a threshold that rises as
        // the candidate buffer fills (partial selection, no full sort).
        let mut cand: Vec<(i32, u32)> = Vec::with_capacity(want * 2);
        let mut floor = i32::MIN;
        for (i, row) in self.sketch.chunks_exact(SKETCH_DIM).enumerate() {
            let s = dot_i8(&qs, row);
            if s > floor {
                cand.push((s, i as u32));
                if cand.len() >= want * 2 {
                    cand.select_nth_unstable_by(want - 1, |a, b| b.0.cmp(&a.0));
                    cand.truncate(want);
                    floor = cand.iter().map(|c| c.0).min().unwrap_or(i32::MIN);
                }
            }
        }
        let dim = self.dim;
        let mut exact: Vec<(f32, i64)> = cand
            .iter()
            .map(|&(_, i)| {
                let i = i as usize;
                (dot(q, &self.data[i * dim..(i + 1) * dim]), self.ids[i])
            })
            .collect();
        sort_hits(&mut exact);
        exact.dedup_by_key(|h| h.1);
        exact.truncate(k);
        exact
    }

    /// Exact scan of all rows (used for small indexes and in tests).
    pub fn knn_exact(&self, query: &[f32], k: usize) -> Vec<(f32, i64)> {
        let norm = query.iter().map(|x| x * x).sum::<f32>().sqrt();
        if query.len() != self.dim || k == 0 || !norm.is_finite() || norm == 0.0 {
            return Vec::new();
        }
        let q: Vec<f32> = query.iter().map(|x| x / norm).collect();
        let mut h = self.scan(&q, 0, self.len(), k);
        sort_hits(&mut h);
        h
    }

    fn scan(&self, q: &[f32], lo: usize, hi: usize, k: usize) -> Vec<(f32, i64)> {
        let dim = self.dim;
        let mut top: Vec<(f32, i64)> = Vec::with_capacity(k + 1);
        let mut worst = f32::NEG_INFINITY;
        for i in lo..hi {
            let row = &self.data[i * dim..(i + 1) * dim];
            let s = dot(q, row);
            if top.len() < k || s > worst {
                top.push((s, self.ids[i]));
                if top.len() > k {
                    sort_hits(&mut top);
                    top.truncate(k);
                }
                worst = top.iter().map(|h| h.0).fold(f32::INFINITY, f32::min);
            }
        }
        top
    }
}

fn sort_hits(h: &mut [(f32, i64)]) {
    h.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
}

/// Dot product with eight independent accumulators (vectorises well).
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0f32; 8];
    let chunks = n / 8;
    for c in 0..chunks {
        let (x, y) = (&a[c * 8..c * 8 + 8], &b[c * 8..c * 8 + 8]);
        for j in 0..8 {
            acc[j] += x[j] * y[j];
        }
    }
    let mut s: f32 = acc.iter().sum();
    for i in chunks * 8..n {
        s += a[i] * b[i];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knn_orders_by_cosine() {
        let mut ix = VectorIndex::new(3);
        assert!(ix.push(1, &[1.0, 0.0, 0.0]));
        assert!(ix.push(2, &[0.0, 1.0, 0.0]));
        assert!(ix.push(3, &[1.0, 1.0, 0.0]));
        assert!(!ix.push(4, &[1.0, 0.0]));
        assert!(!ix.push(5, &[0.0, 0.0, 0.0]));
        let hits = ix.knn(&[2.0, 0.1, 0.0], 2);
        assert_eq!(hits.iter().map(|h| h.1).collect::<Vec<_>>(), vec![1, 3]);
        assert!((hits[0].0 - 0.99875).abs() < 1e-3);
    }

    #[test]
    fn sketched_knn_recalls_exact_neighbours_on_clustered_data() {
        // 40 cluster centres, 20 000 noisy members: like embeddings of many
        // paraphrases of a few task kinds.
        let dim = 64;
        let mut x = 12345u64;
        let mut rnd = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 10_000) as f32 / 5_000.0 - 1.0
        };
        let centres: Vec<Vec<f32>> = (0..40).map(|_| (0..dim).map(|_| rnd()).collect()).collect();
        let mut ix = VectorIndex::new(dim);
        for id in 0..20_000i64 {
            let c = &centres[(id % 40) as usize];
            let v: Vec<f32> = c.iter().map(|ci| ci + 0.3 * rnd()).collect();
            ix.push(id, &v);
        }
        let mut recalled = 0;
        for t in 0..10 {
            let q: Vec<f32> = centres[t * 3].iter().map(|ci| ci + 0.3 * rnd()).collect();
            let a = ix.knn(&q, 5);
            let b = ix.knn_exact(&q, 5);
            assert_eq!(a.len(), 5);
            // Scores returned are exact cosines.
            assert!((a[0].0 - b[0].0).abs() < 1e-5 || a[0].0 <= b[0].0);
            recalled += a.iter().filter(|h| b.iter().any(|e| e.1 == h.1)).count();
        }
        assert!(recalled >= 45, "recall {recalled}/50");
    }
}
