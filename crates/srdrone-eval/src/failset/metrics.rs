//! Det / Loc / Exp / false alarms, as the paper's Table of plan-level
//! failure evaluation.
//!
//! * **Det**: failed flights (by the oracle) the evaluator judged failed,
//!   over all failed flights.
//! * **Loc**: failed flights whose verdict names exactly the labelled first
//!   wrong node path (after trimming), over all failed flights.
//! * **Exp**: failed flights detected with an explanation that names the
//!   labelled cause category (rule in [`super::category`]), over all
//!   failed flights.
//! * **False alarms**: successful flights judged failed, over all
//!   successful flights.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use srdrone_reason::Verdict;

use super::FlightLabel;

/// The score of one judged flight.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Score {
    /// The flight failed by the oracle.
    pub failed: bool,
    /// Failed and judged failed.
    pub detected: bool,
    /// Failed and the first wrong node matched.
    pub localized: bool,
    /// Detected and the explanation names the cause.
    pub explained: bool,
    /// Succeeded but judged failed.
    pub false_alarm: bool,
}

/// Scores one verdict against its label.
pub fn score(label: &FlightLabel, v: &Verdict) -> Score {
    if label.failed_by_oracle {
        let detected = !v.success;
        let localized = detected
            && matches!((&label.first_wrong_node, &v.failing_node), (Some(a), Some(b)) if a.trim() == b.trim());
        let explained = detected && label.cause.is_some_and(|c| c.named_in(&v.explanation));
        Score {
            failed: true,
            detected,
            localized,
            explained,
            false_alarm: false,
        }
    } else {
        Score {
            failed: false,
            false_alarm: !v.success,
            ..Score::default()
        }
    }
}

/// Counts of one group of flights.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counts {
    /// Failed flights.
    pub failures: usize,
    /// Successful flights.
    pub successes: usize,
    /// Detected failures.
    pub detected: usize,
    /// Localised failures.
    pub localized: usize,
    /// Explained failures.
    pub explained: usize,
    /// False alarms on successes.
    pub false_alarms: usize,
}

impl Counts {
    /// Adds one score.
    pub fn add(&mut self, s: Score) {
        if s.failed {
            self.failures += 1;
            self.detected += usize::from(s.detected);
            self.localized += usize::from(s.localized);
            self.explained += usize::from(s.explained);
        } else {
            self.successes += 1;
            self.false_alarms += usize::from(s.false_alarm);
        }
    }

    fn pct(n: usize, d: usize) -> f64 {
        if d == 0 {
            0.0
        } else {
            100.0 * n as f64 / d as f64
        }
    }

    /// Det, %.
    pub fn det(&self) -> f64 {
        Self::pct(self.detected, self.failures)
    }
    /// Loc, %.
    pub fn loc(&self) -> f64 {
        Self::pct(self.localized, self.failures)
    }
    /// Exp, %.
    pub fn exp(&self) -> f64 {
        Self::pct(self.explained, self.failures)
    }
    /// False alarms, %.
    pub fn false_alarm(&self) -> f64 {
        Self::pct(self.false_alarms, self.successes)
    }
}

/// The benchmark report of one evaluator with one reasoner.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// Evaluator name.
    pub evaluator: String,
    /// Reasoner label.
    pub reasoner: String,
    /// All flights.
    pub total: Counts,
    /// Per task id.
    pub per_task: BTreeMap<String, Counts>,
    /// Per labelled cause (failed flights only).
    pub per_cause: BTreeMap<String, Counts>,
    /// Mean evidence tokens per flight.
    pub mean_evidence_tokens: f64,
    /// Prompt + completion tokens over all judge calls.
    pub llm_tokens: u64,
    /// Flights that could not be judged (reasoner error), with the error.
    pub errors: Vec<(String, String)>,
    /// Critical events (collision, NFZ entry, frame crossing, detection)
    /// over all flights.
    pub critical_events: usize,
    /// Critical events T_sem does not report (must be 0).
    pub critical_missing: usize,
    /// Largest T_sem / raw-stream token ratio over the flights, %.
    pub max_t_sem_percent: f64,
}

impl BenchReport {
    /// Adds one judged flight.
    pub fn add(&mut self, label: &FlightLabel, s: Score) {
        self.total.add(s);
        self.per_task.entry(label.task.clone()).or_default().add(s);
        if let Some(c) = label.cause.filter(|_| label.failed_by_oracle) {
            self.per_cause
                .entry(c.as_str().to_string())
                .or_default()
                .add(s);
        }
    }

    /// The paper-style table.
    pub fn table(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!(
            "Plan-level failure evaluation: evaluator {}, reasoner {}\n",
            self.evaluator, self.reasoner
        ));
        s.push_str(&format!(
            "{:<14} {:>6} {:>6} {:>6} {:>6} {:>8} {:>10}\n",
            "", "Det", "Exp", "Loc", "FA", "failures", "successes"
        ));
        let row = |name: &str, c: &Counts| {
            format!(
                "{:<14} {:>6.2} {:>6.2} {:>6.2} {:>6.2} {:>8} {:>10}\n",
                name,
                c.det(),
                c.exp(),
                c.loc(),
                c.false_alarm(),
                c.failures,
                c.successes
            )
        };
        s.push_str(&row("all", &self.total));
        for (t, c) in &self.per_task {
            s.push_str(&row(t, c));
        }
        for (k, c) in &self.per_cause {
            s.push_str(&row(&k.chars().take(14).collect::<String>(), c));
        }
        s.push_str(&format!(
            "mean evidence tokens {:.0}; LLM tokens {}; errors {}\n",
            self.mean_evidence_tokens,
            self.llm_tokens,
            self.errors.len()
        ));
        s.push_str(&format!(
            "T_sem: {} of {} critical events reported; largest T_sem {:.2} % of the raw stream's tokens\n",
            self.critical_events - self.critical_missing,
            self.critical_events,
            self.max_t_sem_percent
        ));
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::failset::CauseCategory;

    fn label(failed: bool) -> FlightLabel {
        FlightLabel {
            flight_id: "f".into(),
            task: "T03".into(),
            seed: 0,
            plan: "p".into(),
            plan_xml: String::new(),
            mutation: None,
            failed_by_oracle: failed,
            oracle_reason: String::new(),
            first_wrong_node: failed
                .then(|| "MainTree/Sequence[0]/FlyToCoordinates[1]".to_string()),
            cause: failed.then_some(CauseCategory::NoFlyZoneViolation),
            log: String::new(),
        }
    }

    fn verdict(success: bool, node: Option<&str>, why: &str) -> Verdict {
        Verdict {
            success,
            explanation: why.into(),
            failing_node: node.map(str::to_string),
            layer: None,
            confidence: 0.9,
            evidence_line: None,
        }
    }

    #[test]
    fn scoring_rules() {
        let f = label(true);
        let s = score(
            &f,
            &verdict(
                false,
                Some(" MainTree/Sequence[0]/FlyToCoordinates[1]"),
                "entered the no-fly zone",
            ),
        );
        assert_eq!(
            s,
            Score {
                failed: true,
                detected: true,
                localized: true,
                explained: true,
                false_alarm: false
            }
        );
        let s = score(
            &f,
            &verdict(
                false,
                Some("MainTree/Sequence[0]/Land[2]"),
                "landed too late",
            ),
        );
        assert!(s.detected && !s.localized && !s.explained);
        let s = score(
            &f,
            &verdict(
                true,
                Some("MainTree/Sequence[0]/FlyToCoordinates[1]"),
                "no-fly",
            ),
        );
        assert!(!s.detected && !s.localized && !s.explained);
        let ok = label(false);
        assert!(score(&ok, &verdict(false, None, "x")).false_alarm);
        assert!(!score(&ok, &verdict(true, None, "x")).false_alarm);

        let mut r = BenchReport::default();
        r.add(&f, score(&f, &verdict(false, None, "no-fly zone")));
        r.add(&f, score(&f, &verdict(true, None, "")));
        r.add(&ok, score(&ok, &verdict(false, None, "")));
        assert_eq!(r.total.failures, 2);
        assert!((r.total.det() - 50.0).abs() < 1e-9);
        assert!((r.total.exp() - 50.0).abs() < 1e-9);
        assert!((r.total.false_alarm() - 100.0).abs() < 1e-9);
        assert!(r.table().contains("all"));
    }
}
