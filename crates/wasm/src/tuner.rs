//! The optimizer of a scenario's `[tune]` section (the swarm or differential evolution), one
//! iteration per call, then its polish (`[tune] polish`, as the command line runs it), for a
//! Web Worker.

use wasm_bindgen::prelude::*;
use waylay_core::tune::{polish, GainObjective, PolishOptions, PolishResult, StopReason, Swarm};
use waylay_scenario::load_str;

/// A tuning the worker steps; it posts progress between calls and stops calling to cancel.
#[wasm_bindgen]
pub struct Tuner {
    objective: GainObjective,
    swarm: Swarm,
    /// The polish still to run once the optimizer stops.
    polish: Option<PolishOptions>,
    polished: Option<PolishResult>,
    optimizer: &'static str,
}

#[wasm_bindgen]
impl Tuner {
    /// Builds the objective and the initial swarm (its first evaluations) from the text of the
    /// file named `file`; throws the CLI's message for a bad scenario.
    #[wasm_bindgen(constructor)]
    pub fn new(toml: &str, file: &str) -> Result<Tuner, JsError> {
        let loaded = load_str(file, toml).map_err(crate::js_error)?;
        let objective = loaded.objective(&loaded.scenario).map_err(crate::js_error)?;
        let swarm = Swarm::new(loaded.tune.swarm.clone(), objective.bounds(), loaded.tune.seed, &objective)
            .map_err(|e| JsError::new(&format!("error: {file}: tune.swarm: {e}")))?;
        let optimizer = loaded.tune.swarm.optimizer.name();
        Ok(Tuner { objective, swarm, polish: loaded.tune.polish, polished: None, optimizer })
    }

    /// Runs `n` iterations of the optimizer, or, once it has stopped, the polish (in one call);
    /// returns whether there is more to do.
    pub fn step(&mut self, n: u32) -> bool {
        if self.swarm.stopped().is_none() {
            self.swarm.run_until(&self.objective, &mut (), None, n as usize);
            return self.swarm.stopped().is_none() || self.polish_pending();
        }
        if let Some(opts) = self.polish.take().filter(|_| !self.cancelled()) {
            let start = self.swarm.best_position().to_vec();
            self.polished =
                Some(polish(&self.objective, &self.objective.bounds(), &start, self.swarm.best_cost(), opts));
        }
        false
    }

    /// Whether the optimizer was cancelled (then no polish runs, as on the command line).
    fn cancelled(&self) -> bool {
        self.swarm.stopped() == Some(StopReason::Cancelled)
    }

    fn polish_pending(&self) -> bool {
        self.polish.is_some() && !self.cancelled()
    }

    /// What runs next: the optimizer's name (`particleswarm`, `differential_evolution`),
    /// `polish`, or `done`.
    pub fn phase(&self) -> String {
        let phase = if self.swarm.stopped().is_none() {
            self.optimizer
        } else if self.polish_pending() {
            "polish"
        } else {
            "done"
        };
        phase.to_string()
    }

    /// Objective evaluations the polish spent (0 before it ran, or without one).
    pub fn polish_evaluations(&self) -> usize {
        self.polished.as_ref().map_or(0, |p| p.evaluations)
    }

    /// Stops the swarm (the worker's cancel).
    pub fn cancel(&mut self) {
        self.swarm.cancel();
    }

    /// Iterations so far.
    pub fn iteration(&self) -> usize {
        self.swarm.iteration()
    }

    /// The iteration limit.
    pub fn max_iterations(&self) -> usize {
        self.swarm.options().max_iterations_for(self.objective.params().len())
    }

    /// Best cost so far (the polish's once it ran: never above the optimizer's).
    pub fn best_cost(&self) -> f64 {
        self.polished.as_ref().map_or(self.swarm.best_cost(), |p| p.cost)
    }

    /// Best position so far, one value per tuned parameter.
    pub fn best_position(&self) -> Vec<f64> {
        self.polished.as_ref().map_or_else(|| self.swarm.best_position().to_vec(), |p| p.position.clone())
    }

    /// The tuned parameters' names.
    pub fn param_names(&self) -> Vec<String> {
        self.objective.params().iter().map(|p| p.name.clone()).collect()
    }

    /// Best cost after each iteration.
    pub fn history(&self) -> Vec<f64> {
        self.swarm.result().best_history
    }

    /// Why it stopped, if it did.
    pub fn stop_reason(&self) -> Option<String> {
        self.swarm.stopped().map(|s| s.describe().to_string())
    }

    /// Failed runs so far (costed at the penalty).
    pub fn failed_runs(&self) -> u64 {
        self.objective.failures()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: &str = include_str!("../../../scenarios/paper-circle.toml");

    fn short(polish: &str) -> String {
        let text = PAPER.replace("horizon = 10.0", "horizon = 2.0");
        format!("{text}\n[tune.swarm]\nswarm_size = 6\nmax_iterations = 3\n")
            .replace("[tune]\n", &format!("[tune]\n{polish}"))
    }

    fn tuner(text: &str) -> Tuner {
        Tuner::new(text, "short.toml").unwrap_or_else(|_| panic!("the scenario loads"))
    }

    #[test]
    fn the_polish_follows_the_swarm_and_never_ends_above_it() {
        let mut t = tuner(&short("polish_evaluations = 40\n"));
        let mut phases = vec![t.phase()];
        while t.step(1) {
            phases.push(t.phase());
        }
        phases.push(t.phase());
        phases.dedup();
        assert_eq!(phases, ["particleswarm", "polish", "done"]);
        let swarm = t.swarm.best_cost();
        assert!(t.best_cost() <= swarm, "{} > {swarm}", t.best_cost());
        assert!(t.polish_evaluations() > 0 && t.polish_evaluations() <= 40);
        let b = t.objective.bounds();
        for ((x, lo), hi) in t.best_position().iter().zip(b.lower()).zip(b.upper()) {
            assert!(lo <= x && x <= hi);
        }
    }

    #[test]
    fn without_a_polish_or_after_a_cancel_the_swarm_s_best_stands() {
        let mut t = tuner(&short("polish = \"none\"\n"));
        while t.step(1) {}
        assert_eq!((t.phase().as_str(), t.polish_evaluations()), ("done", 0));
        assert_eq!(t.best_cost(), t.swarm.best_cost());
        let mut c = tuner(&short(""));
        c.step(1);
        c.cancel();
        assert!(!c.step(1));
        assert_eq!((c.phase().as_str(), c.polish_evaluations()), ("done", 0));
    }
}
