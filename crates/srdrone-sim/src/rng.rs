//! Seeded random streams, one per subsystem.
//!
//! Every subsystem draws from its own [`ChaCha8Rng`] stream derived from the
//! episode seed and a fixed subsystem id (ChaCha's 64-bit stream number), so
//! adding a sensor never perturbs the wind. Cameras draw per (frame, slot)
//! at a fixed word position, so results never depend on iteration order.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Subsystems with their own random stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u64)]
pub enum Subsystem {
    /// Wind gusts.
    Wind = 1,
    /// Localisation (estimator) errors.
    Estimator = 2,
    /// Forward camera.
    ForwardCamera = 3,
    /// Down camera.
    DownCamera = 4,
    /// Hidden-object placement (`instantiate`).
    Placement = 5,
}

/// The stream of `subsystem` for `seed`.
pub fn stream(seed: u64, subsystem: Subsystem) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(subsystem as u64);
    rng
}

/// Words reserved per (frame, slot) draw.
const WORDS_PER_SLOT: u128 = 64;
/// Slots per frame (objects plus one for false positives).
pub(crate) const SLOTS_PER_FRAME: u128 = 1 << 16;

/// Positions `rng` at the block of words reserved for (`frame`, `slot`).
pub(crate) fn seek(rng: &mut ChaCha8Rng, frame: u64, slot: u64) {
    let slot = (slot as u128) % SLOTS_PER_FRAME;
    rng.set_word_pos((frame as u128 * SLOTS_PER_FRAME + slot) * WORDS_PER_SLOT);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_differ_and_repeat() {
        let a: u64 = stream(1, Subsystem::Wind).random();
        let b: u64 = stream(1, Subsystem::Estimator).random();
        let c: u64 = stream(1, Subsystem::Wind).random();
        let d: u64 = stream(2, Subsystem::Wind).random();
        assert_ne!(a, b);
        assert_eq!(a, c);
        assert_ne!(a, d);
    }

    #[test]
    fn seek_is_order_independent() {
        let mut r = stream(3, Subsystem::ForwardCamera);
        seek(&mut r, 10, 2);
        let x: f64 = r.random();
        seek(&mut r, 11, 0);
        let _: f64 = r.random();
        seek(&mut r, 10, 2);
        let y: f64 = r.random();
        assert_eq!(x, y);
    }
}
