//! Token accounting: how many LLM tokens each evaluator's evidence costs.
//!
//! # The approximation
//!
//! [`count`] imitates a byte-pair tokenizer's pre-tokenisation (the regex
//! split of OpenAI's cl100k/o200k encodings) without a vocabulary:
//!
//! * a run of letters (with one optional leading space) is one token per
//!   started 4 characters (common English words are one token);
//! * a run of digits is one token per started 3 digits (cl100k splits
//!   numbers into groups of at most three digits);
//! * every other non-space character (`.`, `,`, `-`, `(`, `;`, …) is one
//!   token;
//! * whitespace is free except newlines, which are one token each.
//!
//! So `NWU(1.25, -0.40, 1.50)` is 15 tokens, close to what cl100k gives,
//! whereas the popular "4 characters per token" rule ([`count_chars4`])
//! undercounts number-heavy text by about half. Both are reported.

use serde::{Deserialize, Serialize};
use srdrone_msg::FlightLog;

use crate::cmsr::SemanticTrajectory;
use crate::trace::Trace;

/// Approximate token count of `text` (see the module docs).
pub fn count(text: &str) -> usize {
    let mut n = 0usize;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c.is_alphabetic() {
            let mut len = 1usize;
            while chars.peek().is_some_and(|c| c.is_alphabetic()) {
                chars.next();
                len += 1;
            }
            n += len.div_ceil(4);
        } else if c.is_ascii_digit() {
            let mut len = 1usize;
            while chars.peek().is_some_and(|c| c.is_ascii_digit()) {
                chars.next();
                len += 1;
            }
            n += len.div_ceil(3);
        } else if c == '\n' || !c.is_whitespace() {
            n += 1;
        }
    }
    n
}

/// The "≈ 4 characters per token" rule of thumb.
pub fn count_chars4(text: &str) -> usize {
    text.chars().count().div_ceil(4)
}

/// The raw 50 Hz stream as an LLM would be given it: one CSV row per
/// telemetry sample with every field the drone streams (ground truth
/// excluded): `t_s,x,y,z,yaw_deg,roll_deg,pitch_deg,vx,vy,vz,armed,mode,landed`,
/// two decimals (angles one), the most compact faithful rendering.
pub fn raw_stream_csv(log: &FlightLog) -> String {
    let mut s = String::with_capacity(log.telemetry.len() * 64 + 64);
    s.push_str("t_s,x,y,z,yaw_deg,roll_deg,pitch_deg,vx,vy,vz,armed,mode,landed\n");
    for t in &log.telemetry {
        use std::fmt::Write;
        let _ = writeln!(
            s,
            "{:.2},{:.2},{:.2},{:.2},{:.1},{:.1},{:.1},{:.2},{:.2},{:.2},{},{},{}",
            t.t_us as f64 / 1e6,
            t.position.x,
            t.position.y,
            t.position.z,
            t.yaw_deg,
            t.roll_deg,
            t.pitch_deg,
            t.velocity.x,
            t.velocity.y,
            t.velocity.z,
            u8::from(t.armed),
            serde_json::to_value(t.mode)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default(),
            serde_json::to_value(t.landed)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default(),
        );
    }
    s
}

/// Token counts of one flight's three representations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TokenReport {
    /// Telemetry samples in the log.
    pub samples: usize,
    /// Action records (|Π|).
    pub actions: usize,
    /// Tokens of T_sem (numbered lines).
    pub t_sem: usize,
    /// Tokens of the filtered states table (Π, the w/o-CMSR evidence).
    pub filtered: usize,
    /// Tokens of the raw 50 Hz stream as CSV.
    pub raw: usize,
    /// Same three with the 4-characters rule.
    pub t_sem_chars4: usize,
    /// Filtered states, 4-characters rule.
    pub filtered_chars4: usize,
    /// Raw stream, 4-characters rule.
    pub raw_chars4: usize,
}

impl TokenReport {
    /// T_sem tokens as a percentage of the raw stream's.
    pub fn t_sem_percent_of_raw(&self) -> f64 {
        if self.raw == 0 {
            0.0
        } else {
            100.0 * self.t_sem as f64 / self.raw as f64
        }
    }

    /// Filtered-state tokens as a percentage of the raw stream's.
    pub fn filtered_percent_of_raw(&self) -> f64 {
        if self.raw == 0 {
            0.0
        } else {
            100.0 * self.filtered as f64 / self.raw as f64
        }
    }
}

/// Counts the tokens of T_sem, the filtered states and the raw stream of
/// one flight (the function the benchmark report calls).
pub fn token_report(log: &FlightLog, trace: &Trace, sem: &SemanticTrajectory) -> TokenReport {
    let t_sem = sem.text();
    let filtered = trace.to_table();
    let raw = raw_stream_csv(log);
    TokenReport {
        samples: log.telemetry.len(),
        actions: trace.steps.len(),
        t_sem: count(&t_sem),
        filtered: count(&filtered),
        raw: count(&raw),
        t_sem_chars4: count_chars4(&t_sem),
        filtered_chars4: count_chars4(&filtered),
        raw_chars4: count_chars4(&raw),
    }
}

/// [`token_report`] computing Π and T_sem itself.
pub fn token_report_for(log: &FlightLog) -> TokenReport {
    let trace = Trace::from_log(log);
    let sem = crate::cmsr::narrate(&trace, log);
    token_report(log, &trace, &sem)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counting_rules() {
        assert_eq!(count("NWU(1.25, -0.40, 1.50)"), 15);
        assert_eq!(count("The drone moved forward"), 1 + 2 + 2 + 2);
        assert_eq!(count("123456"), 2);
        assert_eq!(count("a\nb\n"), 4);
        assert_eq!(count_chars4("abcdefgh"), 2);
        assert_eq!(count(""), 0);
    }
}
