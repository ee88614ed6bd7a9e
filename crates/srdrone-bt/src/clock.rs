//! The tree's clock. Delay, Timeout and Sleep read time only through a
//! [`Clock`], so trees run deterministically on a [`ManualClock`] (tests,
//! simulation) or in real time on a [`SystemClock`].

use std::cell::Cell;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// A monotonic time source.
pub trait Clock {
    /// Time since the clock's epoch.
    fn now(&self) -> Duration;
    /// Waits until `t` (a virtual clock jumps there).
    fn sleep_until(&self, t: Duration);
}

/// A virtual clock advanced by hand (or by [`crate::Tree::tick_while_running`]).
/// Cloning gives another handle to the same time.
#[derive(Debug, Clone, Default)]
pub struct ManualClock {
    t: Rc<Cell<Duration>>,
}

impl ManualClock {
    /// A clock at time zero.
    pub fn new() -> Self {
        Self::default()
    }

    /// Moves time forward by `d`.
    pub fn advance(&self, d: Duration) {
        self.t.set(self.t.get() + d);
    }

    /// Sets the time (never backwards).
    pub fn set(&self, t: Duration) {
        if t > self.t.get() {
            self.t.set(t);
        }
    }
}

impl Clock for ManualClock {
    fn now(&self) -> Duration {
        self.t.get()
    }
    fn sleep_until(&self, t: Duration) {
        self.set(t);
    }
}

/// Wall-clock steady time (for real vehicles only; never in tests).
#[derive(Debug, Clone)]
pub struct SystemClock {
    start: Instant,
}

impl Default for SystemClock {
    fn default() -> Self {
        SystemClock {
            start: Instant::now(),
        }
    }
}

impl SystemClock {
    /// A clock whose epoch is now.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Clock for SystemClock {
    fn now(&self) -> Duration {
        self.start.elapsed()
    }
    fn sleep_until(&self, t: Duration) {
        let now = self.now();
        if t > now {
            std::thread::sleep(t - now);
        }
    }
}
