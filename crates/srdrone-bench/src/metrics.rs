//! Metrics over episode results.
//!
//! **SR** (the paper's formula): `SR = Σ_{i=1}^{B} N_success^(i) / N_total`,
//! where an episode (one task with one seed) counts once, at the first
//! flight `i` whose flight log passes the task oracle, and `N_total` is the
//! number of episodes of the category. The budget `B` is the first flight
//! plus at most 5 refinements (the paper: "we allow up to 5 refinement
//! steps"); static methods fly once. The oracle is ground truth the method
//! never sees, so an episode that the method's own judge wrongly called a
//! success stops there and counts as a failure.
//!
//! **SR after iteration k** (the refinement curves): the same with budget
//! `k` flights.
//!
//! **Confidence intervals**: Wilson score intervals at 95 % over the
//! episodes (seeds × tasks) of a cell — deterministic, no resampling.
//!
//! **Invalid-plan rate**: plans or edit sets rejected by validation, over
//! all proposals (rejected + flown).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::episode::EpisodeResult;
use crate::method::Method;

/// z for a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval for `k` successes in `n` trials (`(0, 1)` for
/// `n = 0`).
pub fn wilson(k: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let n_f = n as f64;
    let p = k as f64 / n_f;
    let z2 = z * z;
    let den = 1.0 + z2 / n_f;
    let centre = (p + z2 / (2.0 * n_f)) / den;
    let half = z * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt() / den;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// A success rate with its interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rate {
    /// Successes.
    pub k: usize,
    /// Episodes.
    pub n: usize,
    /// k / n (0 for n = 0).
    pub rate: f64,
    /// Wilson 95 % lower bound.
    pub lo: f64,
    /// Wilson 95 % upper bound.
    pub hi: f64,
}

impl Rate {
    /// Rate of `k` in `n`.
    pub fn of(k: usize, n: usize) -> Rate {
        let (lo, hi) = wilson(k, n, Z95);
        Rate {
            k,
            n,
            rate: if n == 0 { 0.0 } else { k as f64 / n as f64 },
            lo,
            hi,
        }
    }
    /// `84.9% [76.2, 90.7]` style.
    pub fn display(&self) -> String {
        if self.n == 0 {
            return "–".into();
        }
        format!(
            "{:.1}% [{:.1}, {:.1}]",
            self.rate * 100.0,
            self.lo * 100.0,
            self.hi * 100.0
        )
    }
}

/// Everything reported for one method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodSummary {
    /// The method.
    pub method: Method,
    /// SR within the budget, per category (paper's order), then overall.
    pub sr: BTreeMap<String, Rate>,
    /// Overall SR.
    pub overall: Rate,
    /// SR after each flight k = 1..=max (curve), per category and `all`.
    pub curves: BTreeMap<String, Vec<f64>>,
    /// Rate of the delivered (last) flight passing.
    pub delivered: Rate,
    /// Invalid-plan rate.
    pub invalid_plan_rate: f64,
    /// Episodes with no valid plan at all.
    pub no_valid_plan: usize,
    /// Mean reasoner calls per episode.
    pub calls_per_episode: f64,
    /// Mean tokens (prompt + completion) per episode.
    pub tokens_per_episode: f64,
    /// Mean flights per episode.
    pub flights_per_episode: f64,
    /// Summed episode wall time, s.
    pub wall_s: f64,
    /// Episodes.
    pub episodes: usize,
}

/// Summarises the results of `method` with a budget of `budget` flights.
pub fn summarise(
    method: Method,
    results: &[&EpisodeResult],
    categories: &[&str],
    budget: u32,
) -> MethodSummary {
    let mine: Vec<&EpisodeResult> = results
        .iter()
        .copied()
        .filter(|r| r.method == method)
        .collect();
    let rate_for = |rs: &[&EpisodeResult], b: u32| {
        Rate::of(rs.iter().filter(|r| r.success_within(b)).count(), rs.len())
    };
    let mut sr = BTreeMap::new();
    let mut curves = BTreeMap::new();
    let curve = |rs: &[&EpisodeResult]| -> Vec<f64> {
        (1..=budget)
            .map(|k| rate_for(rs, k).rate)
            .collect::<Vec<f64>>()
    };
    for c in categories {
        let rs: Vec<&EpisodeResult> = mine.iter().copied().filter(|r| r.category == *c).collect();
        sr.insert(c.to_string(), rate_for(&rs, budget));
        curves.insert(c.to_string(), curve(&rs));
    }
    curves.insert("all".into(), curve(&mine));
    let n = mine.len().max(1) as f64;
    let flights: usize = mine.iter().map(|r| r.flights.len()).sum();
    let invalid: u32 = mine.iter().map(|r| r.invalid_plans).sum();
    let proposals = flights as f64 + invalid as f64;
    MethodSummary {
        method,
        sr,
        overall: rate_for(&mine, budget),
        curves,
        delivered: Rate::of(
            mine.iter().filter(|r| r.delivered_success()).count(),
            mine.len(),
        ),
        invalid_plan_rate: if proposals > 0.0 {
            invalid as f64 / proposals
        } else {
            0.0
        },
        no_valid_plan: mine.iter().filter(|r| r.no_valid_plan).count(),
        calls_per_episode: mine.iter().map(|r| r.usage.calls as f64).sum::<f64>() / n,
        tokens_per_episode: mine
            .iter()
            .map(|r| (r.usage.prompt_tokens + r.usage.completion_tokens) as f64)
            .sum::<f64>()
            / n,
        flights_per_episode: flights as f64 / n,
        wall_s: mine.iter().map(|r| r.wall_ms).sum::<f64>() / 1e3,
        episodes: mine.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_known_values() {
        // 8/10: Wilson 95 % ≈ [0.490, 0.943].
        let (lo, hi) = wilson(8, 10, Z95);
        assert!((lo - 0.4902).abs() < 1e-3, "{lo}");
        assert!((hi - 0.9433).abs() < 1e-3, "{hi}");
        let (lo, hi) = wilson(0, 10, Z95);
        assert_eq!(lo, 0.0);
        assert!((hi - 0.2775).abs() < 1e-3, "{hi}");
        assert_eq!(wilson(0, 0, Z95), (0.0, 1.0));
    }
}
