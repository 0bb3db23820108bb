//! The trace recorder: time series of every sample, decimated on request.

use crate::closed_loop::{Observer, StepRecord};
use crate::Real;
use std::vec::Vec;

/// Records every `decimation`-th step (and always the last one), as time series.
///
/// ```
/// use waylay_core::sim::{Scenario, Simulation, Trace};
/// let mut s = Scenario::<f64>::paper();
/// s.closed_loop.horizon = 1.0;
/// let mut trace = Trace::new(10);
/// Simulation::new(s).unwrap().run(&mut trace).unwrap();
/// assert_eq!(trace.records.len(), 101); // 1000 steps / 10, plus t = 0
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace<T> {
    /// Keep every this many steps (>= 1).
    pub decimation: usize,
    /// The recorded steps.
    pub records: Vec<StepRecord<T>>,
    pending: Option<StepRecord<T>>,
}

impl<T: Real> Trace<T> {
    /// A recorder keeping every `decimation`-th step (0 counts as 1).
    pub fn new(decimation: usize) -> Self {
        Self { decimation: decimation.max(1), records: Vec::new(), pending: None }
    }

    /// Flushes the last step if decimation skipped it (the simulator calls this at the end).
    pub fn finish(&mut self) {
        if let Some(last) = self.pending.take() {
            self.records.push(last);
        }
    }
}

impl<T: Real> Observer<T> for Trace<T> {
    fn observe(&mut self, record: &StepRecord<T>) {
        if record.step.is_multiple_of(self.decimation) {
            self.records.push(*record);
            self.pending = None;
        } else {
            self.pending = Some(*record);
        }
    }
}
