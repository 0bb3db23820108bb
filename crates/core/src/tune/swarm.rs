//! MATLAB's documented `particleswarm` algorithm, one iteration at a time; differential
//! evolution moves the same population in its own way (`evolution.rs`).

use super::clock::Clock;
use super::report::{IterationInfo, StopReason, SwarmObserver, SwarmResult};
use super::{Bounded, Bounds, InertiaRule, InitialDesign, Objective, Optimizer, SwarmOptions, TuneError};
use core::sync::atomic::{AtomicBool, Ordering};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
#[cfg(not(target_family = "wasm"))]
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use std::format;
use std::vec;
use std::vec::Vec;

mod evolution;
mod verify;

/// The swarm: its whole state serializes, so that a run can be checkpointed and resumed
/// exactly (the time limit aside, which is wall-clock).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Swarm {
    options: SwarmOptions,
    bounds: Bounds,
    x: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    p: Vec<Vec<f64>>,
    pf: Vec<f64>,
    best: Vec<f64>,
    best_cost: f64,
    iteration: usize,
    inertia: f64,
    min_neighborhood: usize,
    neighborhood: usize,
    stall_counter: usize,
    best_history: Vec<f64>,
    mean_history: Vec<f64>,
    evaluations: u64,
    /// Evaluations stopped once they were proven no better than their member's best.
    #[serde(default)]
    stopped_early: u64,
    elapsed: f64,
    rng: ChaCha8Rng,
    stopped: Option<StopReason>,
    /// Whether the population moved ([`Swarm::ask`]) and waits for its costs.
    #[serde(default)]
    asked: bool,
    #[serde(skip)]
    asked_at: Option<Clock>,
}

/// The initial swarm before its costs are known: [`Swarm::initial`]'s positions, to evaluate
/// anywhere, then [`Initial::tell`].
#[derive(Clone, Debug)]
pub struct Initial {
    options: SwarmOptions,
    bounds: Bounds,
    x: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    rng: ChaCha8Rng,
    started: Clock,
}

/// `n` positions uniform in the bounds, each with a velocity uniform in `[-span, span]`.
fn uniform(rng: &mut ChaCha8Rng, n: usize, lo: &[f64], hi: &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut x = Vec::with_capacity(n);
    let mut v = Vec::with_capacity(n);
    for _ in 0..n {
        let xi: Vec<f64> = lo.iter().zip(hi).map(|(l, h)| l + (h - l) * rng.random::<f64>()).collect();
        let vi: Vec<f64> =
            lo.iter().zip(hi).map(|(l, h)| (h - l) * (2.0 * rng.random::<f64>() - 1.0)).collect();
        x.push(xi);
        v.push(vi);
    }
    (x, v)
}

/// `n` positions of a Latin hypercube in the bounds ([`InitialDesign::LatinHypercube`]): for
/// each coordinate, member `i` lies in stratum `perm(i)` of `n`, at a uniform point inside it.
fn latin_hypercube(rng: &mut ChaCha8Rng, n: usize, lo: &[f64], hi: &[f64]) -> Vec<Vec<f64>> {
    use rand::seq::SliceRandom;
    let mut x = vec![Vec::with_capacity(lo.len()); n];
    for (l, h) in lo.iter().zip(hi) {
        let mut strata: Vec<usize> = (0..n).collect();
        strata.shuffle(rng);
        for (xi, stratum) in x.iter_mut().zip(strata) {
            let within = (stratum as f64 + rng.random::<f64>()) / n as f64;
            xi.push(l + (h - l) * within);
        }
    }
    x
}

/// A non-finite cost counts as the worst cost (finite, so that checkpoints stay valid JSON).
pub(crate) const WORST: f64 = f64::MAX;

fn sanitize(c: f64) -> f64 {
    if c.is_finite() {
        c
    } else {
        WORST
    }
}

/// Every position's cost, in parallel where threads exist (in the browser's wasm, in order on the
/// one thread there is); the order of the results is the order of `xs` either way.
fn evaluate(objective: &(impl Objective + ?Sized), xs: &[Vec<f64>]) -> Vec<f64> {
    #[cfg(not(target_family = "wasm"))]
    {
        xs.par_iter().map(|x| sanitize(objective.cost(x))).collect()
    }
    #[cfg(target_family = "wasm")]
    {
        xs.iter().map(|x| sanitize(objective.cost(x))).collect()
    }
}

/// Each position's cost under its member's best cost `bounds[i]`, the only number the
/// selection compares it with: `None` where the objective proved it no lower than that bound,
/// which changes nothing a full evaluation would have (a cost `>=` the member's best replaces
/// neither it nor the swarm's best).
fn evaluate_below(
    objective: &(impl Objective + ?Sized),
    xs: &[Vec<f64>],
    bounds: &[f64],
) -> Vec<Option<f64>> {
    let one = |(x, &bound): (&Vec<f64>, &f64)| match objective.cost_below(x, bound) {
        Bounded::Cost(c) => Some(sanitize(c)),
        Bounded::NotBelow => None,
    };
    #[cfg(not(target_family = "wasm"))]
    {
        xs.par_iter().zip(bounds).map(one).collect()
    }
    #[cfg(target_family = "wasm")]
    {
        xs.iter().zip(bounds).map(one).collect()
    }
}

/// The mean of the costs evaluated to the end (failed runs, at the worst cost, and evaluations
/// stopped at their bound left out).
fn mean_of(costs: &[Option<f64>]) -> f64 {
    let ok: Vec<f64> = costs.iter().flatten().copied().filter(|c| *c < WORST).collect();
    if ok.is_empty() {
        WORST
    } else {
        ok.iter().sum::<f64>() / ok.len() as f64
    }
}

impl Initial {
    /// The positions to evaluate, one per member.
    pub fn positions(&self) -> &[Vec<f64>] {
        &self.x
    }

    /// The swarm at iteration 0, given each position's cost (in the order of
    /// [`Initial::positions`]; a non-finite cost counts as the worst).
    pub fn tell(self, costs: &[f64]) -> Result<Swarm, TuneError> {
        let n = self.x.len();
        if costs.len() != n {
            return Err(TuneError::new(format!("{} costs told for a swarm of {n}", costs.len())));
        }
        let f: Vec<f64> = costs.iter().copied().map(sanitize).collect();
        let (bi, bc) =
            f.iter().enumerate().fold((0, WORST), |acc, (i, &c)| if c < acc.1 { (i, c) } else { acc });
        let options = self.options;
        let min_neighborhood = ((n as f64 * options.min_neighbors_fraction).floor() as usize).max(2);
        // The options hold at least one member, so `bi` is one.
        let best = self.x.get(bi).cloned().unwrap_or_default();
        let mean = mean_of(&f.iter().copied().map(Some).collect::<Vec<_>>());
        Ok(Swarm {
            inertia: options.inertia_range.1,
            options,
            bounds: self.bounds,
            p: self.x.clone(),
            pf: f,
            x: self.x,
            v: self.v,
            best,
            best_cost: bc,
            iteration: 0,
            min_neighborhood,
            neighborhood: min_neighborhood,
            stall_counter: 0,
            best_history: std::vec![bc],
            mean_history: std::vec![mean],
            evaluations: n as u64,
            stopped_early: 0,
            elapsed: self.started.seconds(),
            rng: self.rng,
            stopped: None,
            asked: false,
            asked_at: None,
        })
    }
}

impl Swarm {
    /// Creates and evaluates the initial swarm: positions uniform in the bounds, velocities
    /// uniform in `[-span, span]` (iteration 0); for differential evolution a Latin hypercube
    /// unless its [`crate::tune::InitialDesign`] is uniform.
    pub fn new(
        options: SwarmOptions,
        bounds: Bounds,
        seed: u64,
        objective: &(impl Objective + ?Sized),
    ) -> Result<Self, TuneError> {
        let initial = Self::initial(options, bounds, seed)?;
        // Iteration 0: no bounds yet, and iterations to follow.
        objective.before_bounded(&[], &[]);
        let f = evaluate(objective, initial.positions());
        initial.tell(&f)
    }

    /// The initial swarm of `seed`, its costs to be told ([`Swarm::new`] in two halves, for an
    /// executor outside).
    pub fn initial(options: SwarmOptions, bounds: Bounds, seed: u64) -> Result<Initial, TuneError> {
        options.check()?;
        let started = Clock::start();
        let n = options.swarm_size_for(bounds.len());
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (lo, hi) = (bounds.lower(), bounds.upper());
        let (x, v) = match options.optimizer {
            Optimizer::DifferentialEvolution(e) if e.initial == InitialDesign::LatinHypercube => {
                let x = latin_hypercube(&mut rng, n, lo, hi);
                // Velocities only the swarm moves by, kept for the checkpoint's shape.
                (x, vec![vec![0.0; lo.len()]; n])
            }
            _ => uniform(&mut rng, n, lo, hi),
        };
        Ok(Initial { options, bounds, x, v, rng, started })
    }

    /// The number of particles.
    pub fn size(&self) -> usize {
        self.x.len()
    }

    /// The iteration count (0 after the initial swarm).
    pub fn iteration(&self) -> usize {
        self.iteration
    }

    /// The best cost so far.
    pub fn best_cost(&self) -> f64 {
        self.best_cost
    }

    /// The best position so far.
    pub fn best_position(&self) -> &[f64] {
        &self.best
    }

    /// Every particle's current position.
    pub fn positions(&self) -> &[Vec<f64>] {
        &self.x
    }

    /// The bounds.
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// Why the swarm stopped, if it did.
    pub fn stopped(&self) -> Option<StopReason> {
        self.stopped
    }

    /// What an observer sees now.
    pub fn info(&self) -> IterationInfo<'_> {
        IterationInfo {
            iteration: self.iteration,
            best_cost: self.best_cost,
            best_position: &self.best,
            mean_cost: self.mean_history.last().copied().unwrap_or(WORST),
            inertia: self.inertia,
            neighborhood: self.neighborhood,
            evaluations: self.evaluations,
        }
    }

    /// Marks the swarm as cancelled.
    pub fn cancel(&mut self) {
        self.stopped.get_or_insert(StopReason::Cancelled);
    }

    /// Lifts a cancellation (a swarm resumed from the checkpoint of a cancelled run goes on
    /// exactly where it stopped); other stops stay.
    pub fn resume(&mut self) {
        if self.stopped == Some(StopReason::Cancelled) {
            self.stopped = None;
        }
    }

    /// One iteration: the population moves (MATLAB's particle swarm: velocity with a random
    /// neighbourhood's best, position, bounds; or differential evolution's trial points), is
    /// evaluated, and each member keeps the better of its best and its new point; then the
    /// swarm's inertia and neighbourhood adapt. Returns why it stopped, if it now has.
    pub fn step(&mut self, objective: &(impl Objective + ?Sized)) -> Option<StopReason> {
        if self.stopped.is_some() {
            return self.stopped;
        }
        self.ask();
        objective.before_bounded(&self.p, &self.pf);
        let f = evaluate_below(objective, &self.x, &self.pf);
        self.told(&f)
    }

    /// The next generation's positions, to evaluate anywhere ([`Swarm::step`]'s first half):
    /// the population moves once, drawing its random numbers, and asking again before
    /// [`Swarm::tell`] returns the same positions. Empty once the swarm has stopped.
    pub fn ask(&mut self) -> &[Vec<f64>] {
        if self.stopped.is_some() {
            return &[];
        }
        if !self.asked {
            self.asked_at = Some(Clock::start());
            match self.options.optimizer {
                Optimizer::ParticleSwarm => self.fly(),
                Optimizer::DifferentialEvolution(e) => self.evolve(&e),
            }
            self.asked = true;
        }
        &self.x
    }

    /// The cost each asked position is compared with, its member's best: an evaluation may stop
    /// once it is proven no lower ([`Objective::cost_below`]).
    pub fn asked_bounds(&self) -> &[f64] {
        &self.pf
    }

    /// [`Swarm::step`]'s second half: each asked position's cost, in the order of
    /// [`Swarm::ask`] (`None` for one proven no lower than its [`Swarm::asked_bounds`]; a
    /// non-finite cost counts as the worst). Returns why the swarm stopped, if it now has.
    pub fn tell(&mut self, costs: &[Option<f64>]) -> Result<Option<StopReason>, TuneError> {
        if !self.asked {
            return Err(TuneError::new("costs told before the swarm asked for them (ask first)"));
        }
        if costs.len() != self.x.len() {
            return Err(TuneError::new(format!(
                "{} costs told for a swarm of {}",
                costs.len(),
                self.x.len()
            )));
        }
        let f: Vec<Option<f64>> = costs.iter().map(|c| c.map(sanitize)).collect();
        Ok(self.told(&f))
    }

    /// Keeps each member's better point, adapts, and checks the stop.
    fn told(&mut self, f: &[Option<f64>]) -> Option<StopReason> {
        let n = self.x.len();
        self.asked = false;
        self.evaluations += n as u64;
        self.stopped_early += f.iter().filter(|c| c.is_none()).count() as u64;
        let mut improved = false;
        for (((c, x), p), pf) in f.iter().zip(&self.x).zip(self.p.iter_mut()).zip(self.pf.iter_mut()) {
            let Some(c) = *c else { continue };
            if c < *pf {
                *pf = c;
                p.clone_from(x);
            }
            if c < self.best_cost {
                self.best_cost = c;
                self.best.clone_from(x);
                improved = true;
            }
        }
        self.stall_counter =
            if improved { self.stall_counter.saturating_sub(1) } else { self.stall_counter + 1 };
        if self.options.optimizer == Optimizer::ParticleSwarm {
            self.adapt(improved);
        }
        self.iteration += 1;
        self.best_history.push(self.best_cost);
        self.mean_history.push(mean_of(f));
        self.elapsed += self.asked_at.take().map_or(0.0, |c| c.seconds());
        self.stopped = self.stop_check();
        self.stopped
    }

    /// MATLAB's adaptation after an iteration: the neighbourhood back to its least after an
    /// improvement, wider otherwise; the inertia doubled after fewer than 2 stalls, halved after
    /// more than 5, within its range.
    fn adapt(&mut self, improved: bool) {
        let n = self.x.len();
        let opts = &self.options;
        self.neighborhood = if improved {
            self.min_neighborhood
        } else {
            (self.neighborhood + self.min_neighborhood).min(n.saturating_sub(1).max(1))
        };
        if improved || opts.inertia_rule == InertiaRule::EveryIteration {
            if self.stall_counter < 2 {
                self.inertia *= 2.0;
            } else if self.stall_counter > 5 {
                self.inertia /= 2.0;
            }
            self.inertia = self.inertia.clamp(opts.inertia_range.0, opts.inertia_range.1);
        }
    }

    /// MATLAB's move: each particle's velocity from its inertia, its own best and the best of a
    /// random neighbourhood; the position clamped to the bounds.
    fn fly(&mut self) {
        let n = self.x.len();
        let opts = &self.options;
        let (lo, hi) = (self.bounds.lower(), self.bounds.upper());
        let k = self.neighborhood.min(n.saturating_sub(1)).max(1);
        // Every random number is drawn here, serially and in particle order, so that the result
        // does not depend on how rayon schedules the evaluations.
        for i in 0..n {
            let mut g_best = WORST;
            let mut g = i;
            for j in rand::seq::index::sample(&mut self.rng, n - 1, k).into_iter() {
                let j = if j >= i { j + 1 } else { j };
                let c = self.pf.get(j).copied().unwrap_or(WORST);
                if c < g_best || g == i {
                    g_best = c;
                    g = j;
                }
            }
            let gi = self.p.get(g).cloned().unwrap_or_default();
            let (Some(xi), Some(vi), Some(pi)) = (self.x.get_mut(i), self.v.get_mut(i), self.p.get(i)) else {
                continue;
            };
            let dims = xi.iter_mut().zip(vi.iter_mut()).zip(pi.iter().zip(&gi)).zip(lo.iter().zip(hi));
            for (((x, vel), (p, gd)), (l, h)) in dims {
                let (u1, u2): (f64, f64) = (self.rng.random(), self.rng.random());
                let mut nv = self.inertia * *vel
                    + opts.self_weight * u1 * (p - *x)
                    + opts.social_weight * u2 * (gd - *x);
                let mut nx = *x + nv;
                // Clamp to the bounds; a velocity component pointing outwards is zeroed.
                if nx < *l {
                    nx = *l;
                    nv = nv.max(0.0);
                } else if nx > *h {
                    nx = *h;
                    nv = nv.min(0.0);
                }
                *x = nx;
                *vel = nv;
            }
        }
    }

    fn stop_check(&self) -> Option<StopReason> {
        let o = &self.options;
        if let Some(limit) = o.objective_limit {
            if self.best_cost <= limit {
                return Some(StopReason::ObjectiveLimit);
            }
        }
        let window = o.max_stall_iterations;
        if self.iteration > window && self.best_cost < WORST {
            let worst_recent = self.best_history.iter().rev().take(window).copied().fold(f64::MIN, f64::max);
            let change = (worst_recent - self.best_cost).abs() / self.best_cost.abs().max(1.0);
            if change <= o.function_tolerance {
                return Some(StopReason::Stall);
            }
        }
        if self.iteration >= o.max_iterations_for(self.bounds.len()) {
            return Some(StopReason::MaxIterations);
        }
        if let Some(t) = o.max_time {
            if self.elapsed >= t {
                return Some(StopReason::TimeLimit);
            }
        }
        None
    }

    /// Iterates until a stop; `observer` sees the current state first and every iteration after.
    pub fn run(
        self,
        objective: &(impl Objective + ?Sized),
        observer: &mut impl SwarmObserver,
    ) -> SwarmResult {
        self.run_cancellable(objective, observer, None)
    }

    /// As [`Swarm::run`], also stopping (with [`StopReason::Cancelled`]) once `cancel` is set;
    /// the flag is read between iterations.
    pub fn run_cancellable(
        mut self,
        objective: &(impl Objective + ?Sized),
        observer: &mut impl SwarmObserver,
        cancel: Option<&AtomicBool>,
    ) -> SwarmResult {
        if self.iteration == 0 {
            observer.iteration(&self.info());
        }
        self.run_until(objective, observer, cancel, usize::MAX);
        self.result()
    }

    /// Runs at most `iterations` iterations (or until a stop), for callers that step a swarm in
    /// slices (the browser's worker, checkpointing). Returns the stop reason if it stopped.
    pub fn run_until(
        &mut self,
        objective: &(impl Objective + ?Sized),
        observer: &mut impl SwarmObserver,
        cancel: Option<&AtomicBool>,
        iterations: usize,
    ) -> Option<StopReason> {
        for _ in 0..iterations {
            if self.stopped.is_some() {
                break;
            }
            if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                self.stopped = Some(StopReason::Cancelled);
                break;
            }
            self.step(objective);
            observer.iteration(&self.info());
        }
        self.stopped
    }

    /// The result so far (stop reason `Cancelled` if it has not stopped).
    pub fn result(&self) -> SwarmResult {
        SwarmResult {
            best_position: self.best.clone(),
            best_cost: self.best_cost,
            iterations: self.iteration,
            evaluations: self.evaluations,
            stopped_early: self.stopped_early,
            stop_reason: self.stopped.unwrap_or(StopReason::Cancelled),
            best_history: self.best_history.clone(),
            mean_history: self.mean_history.clone(),
        }
    }

    /// The options.
    pub fn options(&self) -> &SwarmOptions {
        &self.options
    }
}
