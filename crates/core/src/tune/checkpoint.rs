//! A tuning's checkpoint: the whole optimizer, the counts of its runs and the wall-clock time,
//! tied to the tuning problem it was made from by a fingerprint and sealed against edits, so
//! that a resumed tuning ends exactly as the uninterrupted one.

use super::digest::{sha256_hex, Hasher};
use super::{Aggregate, GainObjective, Swarm, SwarmOptions, TuneError};
use serde::{Deserialize, Serialize};
use std::format;
use std::string::String;

/// The checkpoint format this version writes and reads (4: with the counts of the runs stopped
/// early).
pub const CHECKPOINT_FORMAT: u32 = 4;
/// The largest checkpoint read (bytes).
pub const MAX_CHECKPOINT_BYTES: u64 = 256 << 20;

/// A saved tuning: the optimizer and the counters, tied to the tuning problem it was made from.
#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// Format version ([`CHECKPOINT_FORMAT`]).
    pub format: u32,
    /// [`fingerprint`] of the validated tuning problem.
    pub problem_fingerprint: String,
    /// The optimizer's seed.
    pub seed: u64,
    /// What the runs so far came to.
    pub counters: Counters,
    /// Wall-clock seconds so far.
    pub seconds: f64,
    /// The whole optimizer.
    pub swarm: Swarm,
    /// SHA-256 of the checkpoint written with this field empty: a hand edit that keeps every
    /// invariant (a generator position, a stop reason, a velocity) still breaks it.
    pub seal: String,
}

/// What a tuning's runs came to, carried across a checkpoint.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Counters {
    /// Simulations run (those stopped early among them).
    pub runs: u64,
    /// Simulations that failed (of those run to the end).
    pub failures: u64,
    /// Simulations stopped once their evaluation was proven no better than its bound.
    pub stopped_runs: u64,
    /// Simulated time run (ns).
    pub simulated_ns: u64,
    /// Simulated time the stopped runs skipped (ns).
    pub skipped_ns: u64,
}

impl Counters {
    /// These counts plus what `objective` counted.
    pub fn plus(self, objective: &GainObjective) -> Self {
        let (simulated, skipped) = objective.simulated_nanoseconds();
        Self {
            runs: self.runs.saturating_add(objective.runs()),
            failures: self.failures.saturating_add(objective.failures()),
            stopped_runs: self.stopped_runs.saturating_add(objective.stopped_runs()),
            simulated_ns: self.simulated_ns.saturating_add(simulated),
            skipped_ns: self.skipped_ns.saturating_add(skipped),
        }
    }

    /// Whether the counts can be a tuning's (a hand edit may break them).
    pub fn consistent(&self) -> bool {
        self.failures.checked_add(self.stopped_runs).is_some_and(|n| n <= self.runs)
    }

    /// The share of the simulated time that stopping early skipped (0 to 1; 0 before any run).
    pub fn skipped_share(&self) -> f64 {
        let all = self.simulated_ns as f64 + self.skipped_ns as f64;
        if all > 0.0 {
            self.skipped_ns as f64 / all
        } else {
            0.0
        }
    }
}

/// The fingerprint of what a tuning computes: its scenarios, tuned parameters, cost, aggregate
/// (with its fraction for CVaR), penalty and optimizer options, as validated (so a comment or a
/// reordered key in a scenario file does not change it).
pub fn fingerprint(objective: &GainObjective, options: &SwarmOptions) -> String {
    fingerprint_with(objective, options, objective.aggregate() == Aggregate::Cvar)
}

/// [`fingerprint`], with the CVaR's fraction or without it: earlier versions left it out, and a
/// checkpoint of theirs is refused with a message that says so.
fn fingerprint_with(objective: &GainObjective, options: &SwarmOptions, fraction: bool) -> String {
    use core::fmt::Write;
    let mut h = Hasher::default();
    let _ = write!(
        h,
        "{:?}{:?}{:?}{:?}{:?}{:?}",
        objective.scenarios(),
        objective.params(),
        objective.run_cost(),
        objective.aggregate(),
        objective.penalty,
        options
    );
    if fraction {
        let _ = write!(h, "{:?}", objective.cvar_fraction);
    }
    h.finish()
}

impl Checkpoint {
    /// The seal of everything but the seal.
    fn computed_seal(&self) -> Result<String, serde_json::Error> {
        let unsealed = Self { seal: String::new(), ..self.clone() };
        Ok(sha256_hex(serde_json::to_string(&unsealed)?.as_bytes()))
    }

    /// The checkpoint as JSON, sealed.
    pub fn to_sealed_json(mut self) -> Result<String, TuneError> {
        let json = |e: serde_json::Error| TuneError::new(format!("the checkpoint does not serialize: {e}"));
        self.seal = self.computed_seal().map_err(json)?;
        serde_json::to_string(&self).map_err(json)
    }

    /// Whether the seal is the one this content has.
    pub fn seal_holds(&self) -> bool {
        self.computed_seal().is_ok_and(|s| s == self.seal)
    }

    /// Reads a checkpoint of the tuning of `objective` with `options`, refusing, with why, one
    /// of another format or another tuning problem, an inconsistent one, and one edited after
    /// it was written.
    pub fn read(text: &str, objective: &GainObjective, options: &SwarmOptions) -> Result<Self, TuneError> {
        let bad = |e: serde_json::Error| TuneError::new(format!("not a waylay tune checkpoint: {e}"));
        let format = serde_json::from_str::<serde_json::Value>(text)
            .map_err(bad)?
            .get("format")
            .and_then(serde_json::Value::as_u64);
        if format != Some(u64::from(CHECKPOINT_FORMAT)) {
            return Err(TuneError::new(format!(
                "checkpoint format {format:?} is not accepted: expected {CHECKPOINT_FORMAT} (a checkpoint of \
                 another version of waylay cannot be resumed: start the tune again)"
            )));
        }
        let c: Self = serde_json::from_str(text).map_err(bad)?;
        c.check_problem(objective, options)?;
        c.swarm.verify(options, &objective.bounds())?;
        if !(c.seconds.is_finite() && c.seconds >= 0.0 && c.counters.consistent()) {
            return Err(TuneError::new("the checkpoint's counters are not consistent"));
        }
        if !c.seal_holds() {
            return Err(TuneError::new(
                "the checkpoint was edited after waylay wrote it (its seal does not match its content); \
                 resume from the file as written, or start the tune again",
            ));
        }
        Ok(c)
    }

    /// The fingerprint of the tuning problem of `objective` with `options`, which must be the
    /// one this checkpoint was made for: another is refused, with why.
    pub fn check_problem(
        &self,
        objective: &GainObjective,
        options: &SwarmOptions,
    ) -> Result<String, TuneError> {
        let own = fingerprint(objective, options);
        if self.problem_fingerprint == own {
            return Ok(own);
        }
        Err(TuneError::new(if self.problem_fingerprint == fingerprint_with(objective, options, false) {
            "the checkpoint was written by an earlier waylay, which did not record a CVaR tuning's \
             cvar_fraction: whether it was made with this one cannot be told; start the tune again"
        } else {
            "the checkpoint was made for another tuning problem than this scenario describes (its \
             scenario, tune.params, cost, aggregate, cvar_fraction or tune.swarm differ); resume with the \
             scenario it was made from"
        }))
    }

    /// Whether `text` is a checkpoint waylay wrote, of any tuning problem (what a checkpoint
    /// may replace).
    pub fn is_checkpoint(text: &str) -> bool {
        serde_json::from_str::<serde_json::Value>(text).is_ok_and(|v| {
            v.get("format").is_some_and(serde_json::Value::is_u64)
                && v.get("problem_fingerprint").is_some_and(serde_json::Value::is_string)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::LoopConfig;
    use crate::sim::Scenario;
    use crate::tune::{Metric, TunedParam, Tuning};
    use std::string::ToString;

    fn cvar(fraction: f64) -> GainObjective {
        let mut s = Scenario::<f64>::paper();
        s.closed_loop = LoopConfig { horizon: 0.5, ..LoopConfig::paper() };
        let p = TunedParam { name: "g1".into(), min: 0.1, max: 100.0 };
        let mut o =
            GainObjective::new(std::vec![s], std::vec![p], Metric::ItseControl, Aggregate::Cvar).unwrap();
        o.cvar_fraction = fraction;
        o
    }

    /// A CVaR checkpoint fingerprinted without its fraction, as earlier versions wrote them, is
    /// refused as theirs; one of another fraction as another problem; its own resumes.
    #[test]
    fn a_cvar_checkpoint_without_its_fraction_is_refused_as_an_earlier_version_s() {
        let o = cvar(0.5);
        let options =
            SwarmOptions { swarm_size: Some(4), max_iterations: Some(2), ..SwarmOptions::default() };
        let mut t = Tuning::start(&o, options.clone(), None, 1).unwrap();
        let _ = t.advance(&o, 1, &mut ());
        let own = t.checkpoint(&o);
        let earlier =
            Checkpoint { problem_fingerprint: fingerprint_with(&o, &options, false), ..own.clone() };
        let read = |c: Checkpoint, o: &GainObjective| {
            Checkpoint::read(&c.to_sealed_json().unwrap(), o, &options).err().map(|e| e.to_string())
        };
        let why = read(earlier, &o).unwrap();
        assert!(why.contains("written by an earlier waylay") && why.contains("cvar_fraction"), "{why}");
        let why = read(own.clone(), &cvar(0.25)).unwrap();
        assert!(why.contains("another tuning problem"), "{why}");
        assert_eq!(read(own, &o), None);
    }
}
