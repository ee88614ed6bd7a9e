//! Cause categories of plan-level failures, and the documented rule that
//! decides whether an explanation names a category (the Exp metric).
//!
//! # Matching rule for Exp
//!
//! An explanation *names* a category when its lower-cased text contains at
//! least one of the category's cue phrases ([`CauseCategory::cues`]). Exp
//! counts a failure as explained when the evaluator detected it and its
//! explanation names the labelled category. (The paper used human judges;
//! this is a deterministic stand-in. Cues are short and specific, so an
//! explanation that lists every possible cause names several categories —
//! it still counts, which is why Exp is reported next to Det and Loc and
//! never alone. A bare "missing" is not a cue of `missing_action`: "missing
//! search" must not name it.)

use serde::{Deserialize, Serialize};

/// Why a flawed plan fails, by construction of its mutation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CauseCategory {
    /// A move or turn in the wrong direction (left/right, forward/back swapped, wrong sign).
    WrongDirection,
    /// A move of the wrong length (too short, too far).
    WrongDistance,
    /// A needed action (waypoint, move, landing, detection) is missing.
    MissingAction,
    /// The wrong control node (Sequence where a Fallback is needed, …).
    WrongControlFlow,
    /// The right actions in the wrong order.
    WrongOrder,
    /// Flying at the wrong altitude.
    WrongAltitude,
    /// No search (loop, turn-and-look, sweep) where the object must be found.
    MissingSearch,
    /// The route crosses a no-fly zone.
    NoFlyZoneViolation,
    /// A detector runs right after a fast turn (motion blur, camera pointing away).
    DetectAfterFastTurn,
    /// The drone hits an obstacle.
    Collision,
}

impl CauseCategory {
    /// Every category, in a fixed order.
    pub const ALL: [CauseCategory; 10] = [
        CauseCategory::WrongDirection,
        CauseCategory::WrongDistance,
        CauseCategory::MissingAction,
        CauseCategory::WrongControlFlow,
        CauseCategory::WrongOrder,
        CauseCategory::WrongAltitude,
        CauseCategory::MissingSearch,
        CauseCategory::NoFlyZoneViolation,
        CauseCategory::DetectAfterFastTurn,
        CauseCategory::Collision,
    ];

    /// snake_case name.
    pub fn as_str(self) -> &'static str {
        match self {
            CauseCategory::WrongDirection => "wrong_direction",
            CauseCategory::WrongDistance => "wrong_distance",
            CauseCategory::MissingAction => "missing_action",
            CauseCategory::WrongControlFlow => "wrong_control_flow",
            CauseCategory::WrongOrder => "wrong_order",
            CauseCategory::WrongAltitude => "wrong_altitude",
            CauseCategory::MissingSearch => "missing_search",
            CauseCategory::NoFlyZoneViolation => "no_fly_zone_violation",
            CauseCategory::DetectAfterFastTurn => "detect_after_fast_turn",
            CauseCategory::Collision => "collision",
        }
    }

    /// Cue phrases (lower case) whose presence in an explanation names the
    /// category.
    pub fn cues(self) -> &'static [&'static str] {
        match self {
            CauseCategory::WrongDirection => &[
                "wrong direction",
                "opposite direction",
                "opposite way",
                "wrong way",
                "instead of left",
                "instead of right",
                "instead of forward",
                "instead of back",
                "right instead",
                "left instead",
                "backward instead",
                "back instead",
                "forward instead",
                "wrong sign",
                "mirrored",
                "reversed direction",
            ],
            CauseCategory::WrongDistance => &[
                "wrong distance",
                "too short",
                "too far",
                "too long",
                "overshoot",
                "undershoot",
                "short of",
                "fell short",
                "stopped short",
                "distance is wrong",
                "insufficient distance",
                "not far enough",
            ],
            CauseCategory::MissingAction => &[
                "missing action",
                "missing node",
                "missing step",
                "missing move",
                "missing leg",
                "missing waypoint",
                "is missing",
                "are missing",
                "was missing",
                "never flew to",
                "skipped",
                "omitted",
                "lacks",
                "no node",
                "did not land",
                "never landed",
                "never reached",
            ],
            CauseCategory::WrongControlFlow => &[
                "fallback",
                "sequence",
                "control node",
                "control flow",
                "stopped after the first",
                "retry",
                "reactive",
            ],
            CauseCategory::WrongOrder => &[
                "wrong order",
                "out of order",
                "order of",
                "reverse order",
                "reversed order",
                "swapped",
                "should come before",
                "should come after",
                "should be before",
                "should be after",
                "should have been before",
                "should have been after",
                "too early",
                "too late",
                "prematurely",
            ],
            CauseCategory::WrongAltitude => &[
                "altitude",
                "height",
                "too high",
                "too low",
                "above the",
                "below the",
            ],
            CauseCategory::MissingSearch => &[
                "search",
                "never looked",
                "did not look",
                "scan",
                "sweep",
                "not found",
                "never found",
                "never detected",
                "no detection",
                "failed to detect",
            ],
            CauseCategory::NoFlyZoneViolation => &[
                "no-fly",
                "no fly",
                "nfz",
                "restricted zone",
                "forbidden zone",
            ],
            CauseCategory::DetectAfterFastTurn => &[
                "fast turn",
                "motion blur",
                "blur",
                "while turning",
                "after turning",
                "after the turn",
                "turned away",
                "facing away",
                "pointing away",
                "camera faced",
            ],
            CauseCategory::Collision => &[
                "collid",
                "collision",
                "crash",
                "hit the",
                "hits the",
                "struck",
            ],
        }
    }

    /// True when `explanation` names this category (the Exp rule). Node
    /// paths and XML in the explanation (words containing `/`, `[` or `<`)
    /// are ignored, so citing `MainTree/Sequence[0]/…` names nothing.
    pub fn named_in(self, explanation: &str) -> bool {
        let e = sanitize(explanation);
        self.cues().iter().any(|c| e.contains(c))
    }
}

/// Lower-cases and drops words that are node paths or XML.
fn sanitize(explanation: &str) -> String {
    explanation
        .split_whitespace()
        .filter(|w| !w.contains('/') && !w.contains('[') && !w.contains('<'))
        .collect::<Vec<_>>()
        .join(" ")
        .to_lowercase()
}

/// Every category an explanation names.
pub fn categories_named(explanation: &str) -> Vec<CauseCategory> {
    CauseCategory::ALL
        .iter()
        .copied()
        .filter(|c| c.named_in(explanation))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_rule() {
        assert!(CauseCategory::NoFlyZoneViolation
            .named_in("The drone ENTERED no-fly zone nfz-1 in line 2."));
        assert!(CauseCategory::WrongDirection.named_in("It flew right instead of left"));
        assert!(!CauseCategory::WrongDirection.named_in("It reached the target"));
        assert!(CauseCategory::WrongAltitude.named_in("passed over the cylinder too high"));
        assert!(
            !CauseCategory::WrongControlFlow.named_in("MainTree/Sequence[0]/Land[2] landed early")
        );
        assert!(CauseCategory::WrongControlFlow.named_in("the Sequence should be a Fallback"));
        assert!(CauseCategory::MissingAction.named_in("Missing action: no node flew the left leg"));
        assert!(!CauseCategory::MissingAction.named_in("No search: missing search loop"));
        assert_eq!(
            categories_named("Collided with box-1"),
            vec![CauseCategory::Collision]
        );
        for c in CauseCategory::ALL {
            let s = serde_json::to_string(&c).unwrap();
            assert_eq!(s.trim_matches('"'), c.as_str());
        }
    }
}
