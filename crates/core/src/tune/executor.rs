//! The executor of a gain tuning, in argmin's shape (a solver, its state, and an executor that
//! owns the loop): the optimizer's iterations over one population ([`Swarm`]: the particle
//! swarm or differential evolution), then the polish of its best point (`[tune] polish`), with
//! cancellation that discards an interrupted iteration (so that the state kept resumes
//! exactly), an observer after every iteration, and checkpoints of the state kept.

use super::checkpoint::{fingerprint, Checkpoint, Counters, CHECKPOINT_FORMAT};
use super::clock::Clock;
use super::{polish, GainObjective, PolishOptions, PolishResult, StopReason, Swarm, SwarmOptions};
use super::{SwarmResult, TuneError};
use core::fmt;
use std::string::String;
use std::sync::OnceLock;
use std::vec::Vec;

/// Where a [`Tuning`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The optimizer iterates.
    Optimizing,
    /// The optimizer has stopped; the polish of its best point runs next.
    Polishing,
    /// Stopped, polished, or cancelled.
    Done,
}

/// Sees a tuning after each of the optimizer's whole iterations: its progress
/// ([`Tuning::swarm`]'s `info`) and, when it wants one, a checkpoint ([`Tuning::checkpoint`]).
/// An error stops the tuning and is returned. `()` sees nothing; closures work too.
pub trait TuneObserver {
    /// What stops the tuning.
    type Error;
    /// Called after each whole iteration (not after one a cancellation cut).
    fn iteration(&mut self, tuning: &Tuning, objective: &GainObjective) -> Result<(), Self::Error>;
}

impl TuneObserver for () {
    type Error = core::convert::Infallible;
    fn iteration(&mut self, _: &Tuning, _: &GainObjective) -> Result<(), Self::Error> {
        Ok(())
    }
}

impl<E, F: FnMut(&Tuning, &GainObjective) -> Result<(), E>> TuneObserver for F {
    type Error = E;
    fn iteration(&mut self, tuning: &Tuning, objective: &GainObjective) -> Result<(), E> {
        self(tuning, objective)
    }
}

/// Why a tuning did not start.
#[derive(Clone, Debug, PartialEq)]
pub enum StartError {
    /// The optimizer's options refused.
    Options(TuneError),
    /// Cancelled while the initial population was evaluated: nothing to resume.
    Cancelled,
}

impl fmt::Display for StartError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Options(e) => write!(f, "{e}"),
            Self::Cancelled => f.write_str(
                "interrupted while the initial swarm was evaluated: nothing to resume, start again",
            ),
        }
    }
}

/// A tuning of a [`GainObjective`]'s gains. Its cancellation is the objective's
/// ([`GainObjective::set_cancel`]), or [`Tuning::cancel`] between calls.
#[derive(Clone, Debug)]
pub struct Tuning {
    swarm: Swarm,
    polish: Option<PolishOptions>,
    polished: Option<PolishResult>,
    /// The polish was interrupted: the optimizer's result stands, reported as cancelled.
    polish_cut: bool,
    seed: u64,
    /// The counts of the runs before this process (a checkpoint's) and their seconds.
    before: (Counters, f64),
    /// Every run's counts when the swarm kept was last whole (what its checkpoint carries).
    kept: Counters,
    clock: Clock,
    /// Computed on the first checkpoint: a browser's tuning never needs it.
    fingerprint: OnceLock<String>,
}

/// What a tuning came to.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The optimizer's result; its stop reason is `Cancelled` when the polish was interrupted.
    pub result: SwarmResult,
    /// The polish, when it ran to its end.
    pub polished: Option<PolishResult>,
    /// The best point: the polish's, or the optimizer's.
    pub position: Vec<f64>,
    /// Its cost (never above the optimizer's).
    pub cost: f64,
    /// Every run's counts, the earlier processes' included.
    pub counters: Counters,
    /// Wall-clock seconds, the earlier processes' included.
    pub seconds: f64,
    /// The optimizer's seed.
    pub seed: u64,
}

impl Tuning {
    /// A new tuning of `objective` from `seed`: the initial population evaluated.
    pub fn start(
        objective: &GainObjective,
        options: SwarmOptions,
        polish: Option<PolishOptions>,
        seed: u64,
    ) -> Result<Self, StartError> {
        let clock = Clock::start();
        let swarm = Swarm::new(options, objective.bounds(), seed, objective).map_err(StartError::Options)?;
        if objective.cancelled() {
            return Err(StartError::Cancelled);
        }
        Ok(Self::kept_at(swarm, polish, seed, (Counters::default(), 0.0), clock, objective))
    }

    /// The tuning a checkpoint saved ([`Checkpoint::read`]), going on exactly where it stopped;
    /// refused for another tuning problem than `objective` with `options`.
    pub fn resume(
        objective: &GainObjective,
        options: &SwarmOptions,
        polish: Option<PolishOptions>,
        checkpoint: Checkpoint,
    ) -> Result<Self, TuneError> {
        let fingerprint = checkpoint.check_problem(objective, options)?;
        let mut swarm = checkpoint.swarm;
        swarm.resume();
        let before = (checkpoint.counters, checkpoint.seconds);
        let t = Self::kept_at(swarm, polish, checkpoint.seed, before, Clock::start(), objective);
        let _ = t.fingerprint.set(fingerprint);
        Ok(t)
    }

    /// The tuning of a population driven from outside (ask and tell), to polish and conclude
    /// here; `seconds` it took so far.
    pub fn of_swarm(
        objective: &GainObjective,
        swarm: Swarm,
        polish: Option<PolishOptions>,
        seed: u64,
        seconds: f64,
    ) -> Self {
        Self::kept_at(swarm, polish, seed, (Counters::default(), seconds), Clock::start(), objective)
    }

    fn kept_at(
        swarm: Swarm,
        polish: Option<PolishOptions>,
        seed: u64,
        before: (Counters, f64),
        clock: Clock,
        objective: &GainObjective,
    ) -> Self {
        let kept = before.0.plus(objective);
        let fingerprint = OnceLock::new();
        Self { swarm, polish, polished: None, polish_cut: false, seed, before, kept, clock, fingerprint }
    }

    /// Where it is.
    pub fn phase(&self) -> Phase {
        match self.swarm.stopped() {
            None => Phase::Optimizing,
            Some(StopReason::Cancelled) => Phase::Done,
            Some(_) if self.polish.is_some() && self.polished.is_none() && !self.polish_cut => {
                Phase::Polishing
            }
            Some(_) => Phase::Done,
        }
    }

    /// The optimizer, as of its last whole iteration.
    pub fn swarm(&self) -> &Swarm {
        &self.swarm
    }

    /// The polish, once it ran to its end.
    pub fn polished(&self) -> Option<&PolishResult> {
        self.polished.as_ref()
    }

    /// The best point so far and its cost: the polish's once it ran (never above the
    /// optimizer's), else the optimizer's.
    pub fn best(&self) -> (&[f64], f64) {
        match &self.polished {
            Some(p) => (&p.position, p.cost),
            None => (self.swarm.best_position(), self.swarm.best_cost()),
        }
    }

    /// The optimizer's seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Cancels the optimizer between calls (the browser's worker); no polish runs after it.
    pub fn cancel(&mut self) {
        self.swarm.cancel();
    }

    /// Runs at most `iterations` of the optimizer, or, once it has stopped, the polish; returns
    /// where the tuning is then.
    pub fn advance<O: TuneObserver>(
        &mut self,
        objective: &GainObjective,
        iterations: usize,
        observer: &mut O,
    ) -> Result<Phase, O::Error> {
        match self.phase() {
            Phase::Optimizing => self.iterate(objective, iterations, observer)?,
            Phase::Polishing => self.polish_best(objective),
            Phase::Done => {}
        }
        Ok(self.phase())
    }

    /// Runs to the end: the optimizer, then the polish.
    pub fn run<O: TuneObserver>(
        &mut self,
        objective: &GainObjective,
        observer: &mut O,
    ) -> Result<(), O::Error> {
        while self.advance(objective, usize::MAX, observer)? != Phase::Done {}
        Ok(())
    }

    fn iterate<O: TuneObserver>(
        &mut self,
        objective: &GainObjective,
        iterations: usize,
        observer: &mut O,
    ) -> Result<(), O::Error> {
        for _ in 0..iterations {
            if self.swarm.stopped().is_some() {
                break;
            }
            if objective.cancelled() {
                self.swarm.cancel();
                break;
            }
            // Only a cancellation cuts an iteration short, and only then is the state before it
            // needed.
            let before = objective.cancellable().then(|| self.swarm.clone());
            self.swarm.step(objective);
            if objective.cancelled() {
                // The cut iteration's costs are not the objective's: keep the state before it.
                if let Some(before) = before {
                    self.swarm = before;
                }
                self.swarm.cancel();
                break;
            }
            self.kept = self.before.0.plus(objective);
            observer.iteration(self, objective)?;
        }
        Ok(())
    }

    /// The polish of the optimizer's best point; an interrupted one is discarded, and the
    /// checkpoint of the stopped optimizer polishes again when resumed.
    fn polish_best(&mut self, objective: &GainObjective) {
        let Some(opts) = self.polish else { return };
        if !objective.cancelled() {
            let (best, cost) = (self.swarm.best_position(), self.swarm.best_cost());
            // The polish finds its simplex's holders among the evaluations recorded from here on,
            // but its start was evaluated before them: its order is kept here.
            super::Objective::before_bounded(objective, &[best.to_vec()], &[cost]);
            let p = polish(objective, &objective.bounds(), best, cost, opts);
            if !objective.cancelled() {
                self.polished = Some(p);
                return;
            }
        }
        self.polish_cut = true;
    }

    /// Wall-clock seconds, the earlier processes' included.
    pub fn seconds(&self) -> f64 {
        self.before.1 + self.clock.seconds()
    }

    /// The checkpoint of the state kept (the last whole iteration), which resumes exactly.
    pub fn checkpoint(&self, objective: &GainObjective) -> Checkpoint {
        let options = self.swarm.options();
        let problem_fingerprint = self.fingerprint.get_or_init(|| fingerprint(objective, options)).clone();
        Checkpoint {
            format: CHECKPOINT_FORMAT,
            problem_fingerprint,
            seed: self.seed,
            counters: self.kept,
            seconds: self.seconds(),
            swarm: self.swarm.clone(),
            seal: String::new(),
        }
    }

    /// What it came to so far.
    pub fn outcome(&self, objective: &GainObjective) -> Outcome {
        let mut result = self.swarm.result();
        if self.polish_cut {
            result.stop_reason = StopReason::Cancelled;
        }
        let (position, cost) = self.best();
        Outcome {
            result,
            polished: self.polished.clone(),
            position: position.to_vec(),
            cost,
            counters: self.before.0.plus(objective),
            seconds: self.seconds(),
            seed: self.seed,
        }
    }
}
