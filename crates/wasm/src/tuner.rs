//! The optimizer of a scenario's `[tune]` section (the swarm or differential evolution), one
//! iteration per call, then its polish (`[tune] polish`, as the command line runs it), for a
//! Web Worker.

use wasm_bindgen::prelude::*;
use waylay_core::tune::{GainObjective, Phase, Tuning};
use waylay_scenario::load_str;

/// A tuning the worker steps; it posts progress between calls and stops calling to cancel.
#[wasm_bindgen]
pub struct Tuner {
    objective: GainObjective,
    tuning: Tuning,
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
        let t = &loaded.tune;
        let tuning = Tuning::start(&objective, t.swarm.clone(), t.polish, t.seed)
            .map_err(|e| JsError::new(&format!("error: {file}: tune.swarm: {e}")))?;
        Ok(Tuner { objective, tuning, optimizer: t.swarm.optimizer.name() })
    }

    /// Runs `n` iterations of the optimizer, or, once it has stopped, the polish (in one call);
    /// returns whether there is more to do.
    pub fn step(&mut self, n: u32) -> bool {
        let Ok(phase) = self.tuning.advance(&self.objective, n as usize, &mut ());
        phase != Phase::Done
    }

    /// What runs next: the optimizer's name (`particleswarm`, `differential_evolution`),
    /// `polish`, or `done`.
    pub fn phase(&self) -> String {
        let phase = match self.tuning.phase() {
            Phase::Optimizing => self.optimizer,
            Phase::Polishing => "polish",
            Phase::Done => "done",
        };
        phase.to_string()
    }

    /// Objective evaluations the polish spent (0 before it ran, or without one).
    pub fn polish_evaluations(&self) -> usize {
        self.tuning.polished().map_or(0, |p| p.evaluations)
    }

    /// Stops the optimizer (the worker's cancel); no polish runs after it, as on the command line.
    pub fn cancel(&mut self) {
        self.tuning.cancel();
    }

    /// Iterations so far.
    pub fn iteration(&self) -> usize {
        self.tuning.swarm().iteration()
    }

    /// The iteration limit.
    pub fn max_iterations(&self) -> usize {
        self.tuning.swarm().options().max_iterations_for(self.objective.params().len())
    }

    /// Best cost so far (the polish's once it ran: never above the optimizer's).
    pub fn best_cost(&self) -> f64 {
        self.tuning.best().1
    }

    /// Best position so far, one value per tuned parameter.
    pub fn best_position(&self) -> Vec<f64> {
        self.tuning.best().0.to_vec()
    }

    /// The tuned parameters' names.
    pub fn param_names(&self) -> Vec<String> {
        self.objective.params().iter().map(|p| p.name.clone()).collect()
    }

    /// Best cost after each iteration.
    pub fn history(&self) -> Vec<f64> {
        self.tuning.swarm().result().best_history
    }

    /// Why it stopped, if it did.
    pub fn stop_reason(&self) -> Option<String> {
        self.tuning.swarm().stopped().map(|s| s.describe().to_string())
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
        let swarm = t.tuning.swarm().best_cost();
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
        assert_eq!(t.best_cost(), t.tuning.swarm().best_cost());
        let mut c = tuner(&short(""));
        c.step(1);
        c.cancel();
        assert!(!c.step(1));
        assert_eq!((c.phase().as_str(), c.polish_evaluations()), ("done", 0));
    }
}
