//! The PSO of a scenario's `[tune]` section, one iteration per call, for a Web Worker.

use wasm_bindgen::prelude::*;
use waylay_core::tune::{GainObjective, Swarm};
use waylay_scenario::load_str;

/// A tuning the worker steps; it posts progress between calls and stops calling to cancel.
#[wasm_bindgen]
pub struct Tuner {
    objective: GainObjective,
    swarm: Swarm,
}

#[wasm_bindgen]
impl Tuner {
    /// Builds the objective and the initial swarm (its first evaluations); throws the CLI's
    /// message for a bad scenario.
    #[wasm_bindgen(constructor)]
    pub fn new(toml: &str) -> Result<Tuner, JsError> {
        let loaded = load_str("scenario.toml", toml).map_err(crate::js_error)?;
        let objective = loaded.objective(&loaded.scenario).map_err(crate::js_error)?;
        let swarm = Swarm::new(loaded.tune.swarm.clone(), objective.bounds(), loaded.tune.seed, &objective)
            .map_err(|e| JsError::new(&format!("error: scenario.toml: tune.swarm: {e}")))?;
        Ok(Tuner { objective, swarm })
    }

    /// Runs `n` iterations (or until the swarm stops); returns whether it goes on.
    pub fn step(&mut self, n: u32) -> bool {
        self.swarm.run_until(&self.objective, &mut (), None, n as usize);
        self.swarm.stopped().is_none()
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

    /// Best cost so far.
    pub fn best_cost(&self) -> f64 {
        self.swarm.best_cost()
    }

    /// Best position so far, one value per tuned parameter.
    pub fn best_position(&self) -> Vec<f64> {
        self.swarm.best_position().to_vec()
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

    /// The scenario text with the best gains written into its `[controller]` section.
    pub fn tuned_toml(&self, toml: &str) -> Result<String, JsError> {
        let params: Vec<(String, f64)> = self.param_names().into_iter().zip(self.best_position()).collect();
        waylay_scenario::edit::set_params(toml, &params).map_err(|e| JsError::new(&format!("error: {e}")))
    }
}
