//! The paper's own numbers (SRDrone paper, simulation), quoted from its
//! tables so that reports can show them beside ours. They are the paper's,
//! not reproduced here.

use crate::method::Method;

/// Category names in the paper's column order.
pub const CATEGORIES: [&str; 4] = [
    "Path Planning",
    "Object Searching",
    "Obstacle Navigation",
    "Composite Task",
];

/// SR per category (percent) from the paper's Table "Quantitative comparison
/// of SRDrone and baseline methods", for the methods it reports.
pub fn paper_sr(method: Method) -> Option<[f64; 4]> {
    match method {
        Method::Chatfly => Some([11.03, 18.46, 21.74, 3.57]),
        Method::LlmPlannerHlp => Some([48.28, 30.43, 26.09, 7.69]),
        Method::LlmPlanner => Some([48.28, 43.48, 26.09, 15.79]),
        Method::Reflect => Some([31.03, 52.17, 39.13, 26.32]),
        Method::Srdrone => Some([84.91, 88.46, 91.67, 80.35]),
        _ => None,
    }
}

/// The paper's Table "Plan-level failure evaluation comparison" (percent):
/// (method, Det, Exp, Loc).
pub const PAPER_FAILSET: [(&str, f64, f64, f64); 3] = [
    ("Ours w/o CMSR (raw stream)", 31.41, 20.83, 18.59),
    ("Final State-based", 23.08, 14.72, 12.18),
    ("SRDrone (continuous, CMSR)", 90.38, 85.26, 80.07),
];

/// The paper's human-in-the-loop table (percent), for reference.
pub const PAPER_HUMAN: [(&str, [f64; 4]); 2] = [
    ("General-Guide", [86.82, 80.21, 84.19, 68.44]),
    ("Expert-Guide", [90.33, 92.14, 93.87, 82.50]),
];
