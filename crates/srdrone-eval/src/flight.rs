//! A read-only view of a flight log for the oracles and CMSR: positions
//! (ground truth when recorded), airborne flags and time lookups.

use srdrone_msg::{FlightLog, LandedState, TelemetrySample, Vec3};

/// Height above the floor above which a sample counts as airborne even
/// when the landed state is unknown, m.
pub const AIRBORNE_MIN_Z_M: f64 = 0.2;

/// One sample as the oracles and CMSR see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Vehicle time, µs.
    pub t_us: u64,
    /// Position, NWU m: ground truth when recorded, else the estimate.
    pub p: Vec3,
    /// Yaw, degrees.
    pub yaw_deg: f64,
    /// Velocity estimate, NWU m/s.
    pub v: Vec3,
    /// Airborne (taking off, in air, landing, or above
    /// [`AIRBORNE_MIN_Z_M`] with an unknown landed state).
    pub airborne: bool,
    /// Landed state as reported.
    pub landed: LandedState,
    /// `p` is ground truth (the simulator), not an estimate.
    pub truth: bool,
}

impl Sample {
    /// Converts a telemetry sample; `use_truth` picks the true position
    /// when the sample has one.
    pub fn from_telemetry(t: &TelemetrySample, use_truth: bool) -> Self {
        let truth = use_truth && t.truth.is_some();
        let p = if use_truth {
            t.truth.unwrap_or(t.position)
        } else {
            t.position
        };
        let airborne = match t.landed {
            LandedState::InAir | LandedState::TakingOff | LandedState::Landing => true,
            LandedState::OnGround => false,
            LandedState::Unknown => p.z > AIRBORNE_MIN_Z_M,
        };
        Sample {
            t_us: t.t_us,
            p,
            yaw_deg: t.yaw_deg,
            v: t.velocity,
            airborne,
            landed: t.landed,
            truth,
        }
    }
}

/// The samples of a flight, ground truth where recorded (the oracles'
/// view) or estimates only (what the drone itself knows, CMSR's view).
#[derive(Debug, Clone)]
pub struct FlightView<'a> {
    /// The log.
    pub log: &'a FlightLog,
    /// Samples in time order.
    pub samples: Vec<Sample>,
}

impl<'a> FlightView<'a> {
    /// The oracle's view: true positions where recorded.
    pub fn truth(log: &'a FlightLog) -> Self {
        Self::new(log, true)
    }

    /// The drone's own view: estimated positions only.
    pub fn estimate(log: &'a FlightLog) -> Self {
        Self::new(log, false)
    }

    fn new(log: &'a FlightLog, use_truth: bool) -> Self {
        FlightView {
            log,
            samples: log
                .telemetry
                .iter()
                .map(|t| Sample::from_telemetry(t, use_truth))
                .collect(),
        }
    }

    /// The airborne samples.
    pub fn airborne(&self) -> impl Iterator<Item = &Sample> {
        self.samples.iter().filter(|s| s.airborne)
    }

    /// Index of the first sample at or after `t_us` (`len` if none).
    pub fn index_at(&self, t_us: u64) -> usize {
        self.samples.partition_point(|s| s.t_us < t_us)
    }

    /// The samples in `[t0, t1]`.
    pub fn window(&self, t0_us: u64, t1_us: u64) -> &[Sample] {
        let a = self.index_at(t0_us);
        let b = self.samples.partition_point(|s| s.t_us <= t1_us);
        &self.samples[a.min(b)..b]
    }

    /// The last sample, if any.
    pub fn last(&self) -> Option<&Sample> {
        self.samples.last()
    }
}
