//! The wall clock of a tuning's time limit and its reported seconds.

/// Wall-clock time for `max_time`; the browser's wasm has no clock (`Instant::now` panics there),
/// so there the elapsed time stays 0 and `max_time` never fires.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Clock(#[cfg(not(target_family = "wasm"))] std::time::Instant);

impl Clock {
    pub(crate) fn start() -> Self {
        #[cfg(not(target_family = "wasm"))]
        {
            Self(std::time::Instant::now())
        }
        #[cfg(target_family = "wasm")]
        {
            Self()
        }
    }
    pub(crate) fn seconds(&self) -> f64 {
        #[cfg(not(target_family = "wasm"))]
        {
            self.0.elapsed().as_secs_f64()
        }
        #[cfg(target_family = "wasm")]
        {
            0.0
        }
    }
}
