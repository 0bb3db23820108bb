//! Evaluations that stop when they cannot win. An evaluation under a bound runs its cases one
//! after the other (the swarm's members run in parallel); the finished cases' costs, the
//! running case's partial cost and, for the cases still to run, what their start alone proves
//! (0, or what the robot's [`Approach`] to its target proves) make a lower bound on the
//! evaluation's cost, and once it reaches the bound the evaluation stops. The answer is exact,
//! not a guess: each number is at most the cost its case will end with
//! ([`Cost::lower_bound`](super::Cost::lower_bound), or the failure penalty), and the
//! aggregates only grow with each case's cost, in floating point too (a mean in a fixed order,
//! a maximum, the sum of the sorted worst). The cases run in the order the bound's holder
//! found costliest, as kept before the iteration began
//! ([`CaseOrders`]), else the hardest first, and each decision
//! reads only them, so which evaluations stop does not depend on the threads either.

use super::case_order::{costliest_first, CaseOrders};
use super::gains::{map_cases, Case, GainObjective};
use super::{Approach, Bounded, Objective, RunSoFar};
use crate::sim::{Metrics, Reference, Scenario, Simulation};
use crate::Parameters;
use std::vec::Vec;

impl GainObjective {
    /// Whether a lower bound on an evaluation can be proven as its runs go: the cost grows with
    /// its metrics (each at least 0) and the penalty is at least 0, so 0 bounds a case not run.
    fn can_bound(&self) -> bool {
        self.run_cost().grows_with_its_metrics() && self.penalty >= 0.0
    }

    /// The cases in the order a bounded evaluation runs them when its bound's holder's order is
    /// not known (an objective no iterations keep orders for: ask and tell from outside, the
    /// browser's module): the costliest first at the
    /// scenarios' own parameters (ties in their order), so that the cases most likely to prove
    /// an evaluation above its bound come first. A function of the scenarios alone, computed
    /// once: every evaluation, thread and resumed tune has the same (those few runs are not
    /// counted among the evaluations' runs, so that a resumed tune counts what an
    /// uninterrupted one does).
    fn hardest_first(&self) -> &[usize] {
        self.case_order.get_or_init(|| {
            if self.scenarios().len() < 2 {
                return std::vec![0];
            }
            let own: Vec<f64> = self
                .scenarios()
                .iter()
                .map(|s| {
                    let x: Vec<f64> = self
                        .params()
                        .iter()
                        .map(|p| s.closed_loop.controller.param(&p.name).unwrap_or(p.min))
                        .collect();
                    self.scenario_cost(s, &x).unwrap_or(self.penalty)
                })
                .collect();
            costliest_first(&own)
        })
    }

    /// [`Objective::cost_below`] (one case at a time: the swarm's members keep the threads
    /// busy) and, `alone`, [`Objective::cost_below_alone`] (batches of [`ALONE`] cases): the
    /// cost, or `NotBelow` once the cases' costs so far prove it at least `bound`. The cases run
    /// in parallel within a batch; a running case's decision reads the batches before its own
    /// and its own partial cost, never a sibling's, so which evaluations stop is the same
    /// whatever the threads. A point evaluated alone (the polish's) also finds its bound's
    /// holder among the evaluations since the last iteration, which ran one after the other.
    pub(super) fn cost_within(&self, x: &[f64], bound: f64, alone: bool) -> Bounded {
        if !(bound.is_finite() && self.can_bound()) {
            return Bounded::Cost(self.cost(x));
        }
        let cases = self.scenarios();
        let mut lower: Vec<f64> = cases.iter().map(|s| self.before_it_runs(s)).collect();
        // Their starts alone may prove it: then no case runs.
        if self.aggregate_of(&mut lower.clone()) >= bound {
            self.skip(cases.iter());
            return Bounded::NotBelow;
        }
        let kept = self.case_orders.for_bound(bound, alone);
        let order = kept.as_deref().unwrap_or_else(|| self.hardest_first());
        let batches: Vec<&[usize]> = order.chunks(if alone { ALONE } else { 1 }).collect();
        for (k, batch) in batches.iter().enumerate() {
            let before = lower.clone();
            let outcomes = map_indices(batch, |i| {
                let s = cases.get(i)?;
                let case =
                    self.run_case(s, x, |sim| self.proven_by(&before, i, sim, s.closed_loop.horizon, bound));
                Some((i, case, self.count(case)))
            });
            let mut stopped = false;
            for (i, case, cost) in outcomes.into_iter().flatten() {
                if case == Case::Stopped {
                    stopped = true;
                } else if let Some(slot) = lower.get_mut(i) {
                    let horizon = cases.get(i).map_or(0.0, |s| s.closed_loop.horizon);
                    self.account(horizon, horizon);
                    *slot = cost;
                }
            }
            let rest: Vec<usize> =
                batches.get(k + 1..).unwrap_or_default().iter().flat_map(|b| b.iter().copied()).collect();
            if stopped || (!rest.is_empty() && self.aggregate_of(&mut lower.clone()) >= bound) {
                self.skip(rest.iter().filter_map(|&r| cases.get(r)));
                return Bounded::NotBelow;
            }
        }
        // Every case ran to its end: `lower` holds their costs, as `cost` would have them.
        Bounded::Cost(self.record_cases(lower))
    }

    /// The cost of an evaluation whose cases all ran, `costs` in their order, recorded for the
    /// order its cases run in should it become a member's best
    /// ([`CaseOrders`]).
    pub(super) fn record_cases(&self, mut costs: Vec<f64>) -> f64 {
        if !(CaseOrders::KEPT && self.can_bound() && costs.len() > 1) {
            return self.aggregate_of(&mut costs);
        }
        let cost = self.aggregate_of(&mut costs.clone());
        self.case_orders.record(cost, &costs);
        cost
    }

    /// Keeps the case orders of the members' bests for the next iteration
    /// ([`Objective::before_bounded`]). A best whose order is not known (a resumed tuning's, or
    /// one whose evaluation was not recorded) is evaluated again, its runs not counted, as
    /// `hardest_first`'s are not, and its order kept under its bound: a resumed tuning then
    /// stops what an uninterrupted one does.
    pub(super) fn keep_case_orders(&self, holders: &[Vec<f64>], bounds: &[f64]) {
        if !(CaseOrders::KEPT && self.can_bound() && self.scenarios().len() > 1) {
            return;
        }
        let unknown = self.case_orders.keep(bounds);
        if unknown.is_empty() {
            return;
        }
        for i in unknown {
            let (Some(x), Some(&bound)) = (holders.get(i), bounds.get(i)) else { continue };
            let costs = map_cases(self.scenarios(), |_, s| self.scenario_cost(s, x).unwrap_or(self.penalty));
            self.case_orders.record(bound, &costs);
        }
        let _ = self.case_orders.keep(bounds);
    }

    /// Counts `cases` as runs stopped before they started, their whole horizons skipped.
    fn skip<'a>(&self, cases: impl Iterator<Item = &'a Scenario<f64>>) {
        for c in cases {
            self.account(c.closed_loop.horizon, 0.0);
            self.count(Case::Stopped);
        }
    }

    /// Whether case `i`'s run is to stop: the cases finished before its batch (`before`) and
    /// its own partial cost (or the penalty, should it fail) prove the evaluation at least
    /// `bound`.
    fn proven_by(&self, before: &[f64], i: usize, sim: &Simulation<f64>, horizon: f64, bound: f64) -> bool {
        let now = sim.time_now();
        let m = sim.metrics();
        let approach = sim
            .last_record()
            .and_then(|r| approach(sim.scenario(), r.time, r.tracking_error.x.hypot(r.tracking_error.y)));
        let run = RunSoFar { approach, ..RunSoFar::at(&m, now, horizon) };
        let at_least = self.run_cost().lower_bound(&run).min(self.penalty);
        if !at_least.is_finite() {
            return false;
        }
        let mut all = before.to_vec();
        if let Some(slot) = all.get_mut(i) {
            *slot = at_least;
        }
        let stop = self.aggregate_of(&mut all) >= bound;
        if stop {
            self.account(horizon, now);
        }
        stop
    }
}

impl GainObjective {
    /// What a case's start alone proves of its cost: its metrics all 0 but what its
    /// [`Approach`] proves, a convergence no sooner than the robot can reach its target and an
    /// ITSE or ISE of at least the distance it must close.
    fn before_it_runs(&self, s: &Scenario<f64>) -> f64 {
        use crate::trajectory::Trajectory;
        let c = &s.closed_loop;
        let start = Metrics { has_torques: c.plant_kind.has_torques(), ..Metrics::default() };
        let target = s.standoff_path().sample(0.0).pose;
        let distance = (target.x - c.initial.pose.x).hypot(target.y - c.initial.pose.y);
        let run = RunSoFar { approach: approach(s, 0.0, distance), ..RunSoFar::at(&start, 0.0, c.horizon) };
        let at_least = self.run_cost().lower_bound(&run).min(self.penalty);
        if at_least.is_finite() {
            at_least
        } else {
            0.0
        }
    }
}

/// The approach of `s`'s robot, `distance` (m) from its target at the sample of time `at` (s):
/// how fast the two can close ([`closing_speed`]), the run's step and the thresholds' reach
/// (`|x_e|, |y_e| <= p`: within `sqrt(2) p` of the target); `None` where the speed is unbounded.
fn approach(s: &Scenario<f64>, at: f64, distance: f64) -> Option<Approach> {
    let c = &s.closed_loop;
    let within = core::f64::consts::SQRT_2 * c.thresholds.position;
    Some(Approach { at, distance, closing_speed: closing_speed(s)?, step: c.dt, within })
}

/// A bound (m/s) on how fast the robot and its target close ([`robot_speed`], and the target's
/// speed: a circle's or a line's constant one, a circle's stand-off to the side on a circle up
/// to `|lateral|` wider, a stationary target's 0; `None` for the others), with 0.1 % for
/// rounding.
fn closing_speed(s: &Scenario<f64>) -> Option<f64> {
    use crate::trajectory::AnalyticTrajectory as A;
    let target = match &s.reference {
        Reference::Analytic(A::Circle(k)) => k.speed.abs() * (k.radius + s.standoff[1].abs()) / k.radius,
        Reference::Analytic(A::Line(l)) => l.speed.abs(),
        Reference::Analytic(A::Stationary(_)) => 0.0,
        _ => return None,
    };
    let disturbed = !matches!(s.disturbance, crate::sim::Disturbance::None);
    if disturbed && s.closed_loop.plant_kind.has_torques() {
        return None;
    }
    let speed = (robot_speed(&s.closed_loop)? + target) * 1.001;
    speed.is_finite().then_some(speed)
}

/// A bound (m/s) on the robot's speed over any integration step: its speed limit or its
/// wheels' (`R w_max`), or its start's speed if that is higher, which the plant's state keeps
/// after each step (a velocity servo's and the ideal kinematics' within them; the torque-driven
/// plant's held within them). A step's RK4 stages lie between two such states for the servo
/// (`K dt <= 1`) and the ideal kinematics. The torque-driven plant's stages run ahead of its
/// state by up to `dt a_max`, `a_max = 2 T_max / (R m_eff)` (eq. 8 with the centre of mass on
/// the axle), so that its position moves by at most `dt (|v| + dt a_max / 2)` in a step; without
/// a torque limit or with `m_c d != 0`, `None` (and [`closing_speed`] is `None` under a
/// disturbance, which the plant adds to the limited torques).
fn robot_speed(c: &crate::closed_loop::LoopConfig<f64>) -> Option<f64> {
    let radius = c.plant.wheel_radius.max(c.model.wheel_radius);
    let cap = match (c.limits.motion.v, c.limits.wheel_speed.map(|w| w * radius)) {
        (Some(v), Some(w)) => v.min(w),
        (v, w) => v.or(w)?,
    };
    let held = cap.abs().max(c.initial.velocity.v.abs());
    if !c.plant_kind.has_torques() {
        return Some(held);
    }
    let p = &c.plant;
    if p.platform_mass * p.com_offset != 0.0 {
        return None;
    }
    let a_max = 2.0 * c.limits.torque?.abs() / (p.wheel_radius * p.effective_mass());
    Some(held + c.dt * a_max * 0.5)
}

/// The width of an evaluation's batches when it is evaluated alone (the polish's one point at a
/// time): enough to keep a few threads busy, fixed so that what stops does not depend on them.
pub(super) const ALONE: usize = 4;

/// `f` of each index, in parallel where there are threads, in order.
#[cfg(not(target_arch = "wasm32"))]
fn map_indices<R: Send>(indices: &[usize], f: impl Fn(usize) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    indices.par_iter().map(|&i| f(i)).collect()
}

/// The browser's module has one thread.
#[cfg(target_arch = "wasm32")]
fn map_indices<R>(indices: &[usize], f: impl Fn(usize) -> R) -> Vec<R> {
    indices.iter().map(|&i| f(i)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::{PlantKind, StepRecord};
    use crate::trajectory::{AnalyticTrajectory, Circle, Stationary};
    use crate::tune::{Aggregate, Metric, TunedParam};
    use crate::{Pose, VelocityLoop};

    /// A velocity-servo robot at 0.5 m/s at most (1 m/s by its wheels), from `start`.
    fn servo(start: Pose<f64>, reference: Reference<f64>) -> Scenario<f64> {
        let mut s = Scenario::<f64>::paper();
        let c = &mut s.closed_loop;
        c.plant_kind = PlantKind::Servo;
        c.velocity_loop = VelocityLoop { k_v: 20.0, k_w: 20.0 };
        c.limits.motion.v = Some(0.5);
        c.limits.wheel_speed = Some(1.0 / c.plant.wheel_radius);
        c.initial.pose = start;
        c.horizon = 30.0;
        s.reference = reference;
        s
    }

    /// `s` on the torque-driven plant, its wheels' torques within 5 N m.
    fn torque_limited(mut s: Scenario<f64>) -> Scenario<f64> {
        s.closed_loop.plant_kind = PlantKind::Dynamic;
        s.closed_loop.limits.torque = Some(5.0);
        s
    }

    fn still(x: f64, y: f64) -> Reference<f64> {
        Reference::Analytic(AnalyticTrajectory::Stationary(Stationary { pose: Pose::new(x, y, 0.0) }))
    }

    /// An evaluation under a member's best's cost runs first the case that best found
    /// costliest, whatever the scenarios' own order: the point itself, evaluated again under
    /// its own cost, is proven no lower within that case and skips the other whole.
    #[test]
    fn a_bounded_evaluation_runs_first_the_case_its_bounds_holder_found_costliest() {
        let mut cases = std::vec![
            servo(Pose::new(0.0, 0.0, 0.0), still(1.0, 1.0)),
            servo(Pose::new(0.0, 0.0, 0.0), still(4.0, 3.0)),
        ];
        // Converged once within the position threshold, whatever the heading.
        cases.iter_mut().for_each(|s| s.closed_loop.thresholds.heading = 4.0);
        let horizon = cases[0].closed_loop.horizon;
        let objective = || {
            let p = std::vec![TunedParam { name: "g1".into(), min: 1.0, max: 50.0 }];
            GainObjective::new(cases.clone(), p, Metric::ConvergenceTracking, Aggregate::Worst).unwrap()
        };
        let x = [13.0];
        let per_case: Vec<f64> = cases.iter().map(|s| objective().scenario_cost(s, &x).unwrap()).collect();
        let costliest = costliest_first(&per_case);
        // The scenarios' own order, made the other way round.
        let reversed: Vec<usize> = costliest.iter().rev().copied().collect();
        let skipped = |keep: bool| {
            let o = objective();
            let _ = o.case_order.set(reversed.clone());
            let cost = o.cost(&x);
            assert_eq!(cost, per_case[costliest[0]]);
            if keep {
                o.before_bounded(&[x.to_vec()], &[cost]);
                assert_eq!(o.case_orders.for_bound(cost, false), Some(costliest.clone()));
            }
            let before = o.simulated_seconds().1;
            assert_eq!(o.cost_below(&x, cost), Bounded::NotBelow);
            o.simulated_seconds().1 - before
        };
        assert!(
            per_case[costliest[0]] > per_case[costliest[1]] && per_case[costliest[0]] < horizon,
            "{per_case:?}"
        );
        assert!(skipped(true) >= horizon, "{}", skipped(true));
        assert!(skipped(false) < horizon, "{}", skipped(false));
    }

    /// A tuning resumed from its checkpoint stops the evaluations an uninterrupted one does:
    /// it evaluates its members' bests again for their orders, which here differ from the
    /// scenarios' own (set the other way round).
    #[test]
    fn a_resumed_tuning_stops_what_an_uninterrupted_one_does() {
        use crate::tune::{Checkpoint, SwarmOptions, Tuning};
        use core::sync::atomic::{AtomicBool, Ordering};
        use std::sync::Arc;
        let mut cases = std::vec![
            servo(Pose::new(0.0, 0.0, 0.0), still(0.5, 0.5)),
            servo(Pose::new(0.0, 0.0, 0.0), still(2.0, 1.5)),
        ];
        for s in &mut cases {
            s.closed_loop.thresholds.heading = 4.0;
            s.closed_loop.horizon = 8.0;
        }
        let flag = Arc::new(AtomicBool::new(false));
        let objective = || {
            let p = |n: &str| TunedParam { name: n.into(), min: 1.0, max: 50.0 };
            let mut o = GainObjective::new(
                cases.clone(),
                std::vec![p("g1"), p("g2")],
                Metric::ConvergenceTracking,
                Aggregate::Worst,
            )
            .unwrap();
            let _ = o.case_order.set(std::vec![0, 1]);
            o.set_cancel(Arc::clone(&flag));
            o
        };
        let options =
            SwarmOptions { swarm_size: Some(8), max_iterations: Some(5), ..SwarmOptions::default() };
        let (whole, cut) = (objective(), objective());
        let mut t = Tuning::start(&whole, options.clone(), None, 4).unwrap();
        let Ok(()) = t.run(&whole, &mut ());
        let whole = t.outcome(&whole);
        assert!(whole.counters.stopped_runs > 0);
        let mut t = Tuning::start(&cut, options.clone(), None, 4).unwrap();
        let Ok(()) = t.run(&cut, &mut |t: &Tuning, _: &GainObjective| {
            flag.store(t.swarm().iteration() == 2, Ordering::Relaxed);
            Ok::<(), core::convert::Infallible>(())
        });
        let json = t.checkpoint(&cut).to_sealed_json().unwrap();
        flag.store(false, Ordering::Relaxed);
        let fresh = objective();
        let checkpoint = Checkpoint::read(&json, &fresh, &options).unwrap();
        let mut t = Tuning::resume(&fresh, &options, None, checkpoint).unwrap();
        let Ok(()) = t.run(&fresh, &mut ());
        let resumed = t.outcome(&fresh);
        assert_eq!((resumed.cost.to_bits(), &resumed.position), (whole.cost.to_bits(), &whole.position));
        assert_eq!(resumed.counters, whole.counters);
    }

    #[test]
    fn a_start_far_from_its_target_proves_a_late_convergence_before_it_runs() {
        let s = servo(Pose::new(0.0, 0.0, 0.0), still(6.0, 8.0));
        let o = GainObjective::new(
            std::vec![s.clone()],
            std::vec![TunedParam { name: "g1".into(), min: 1.0, max: 50.0 }],
            Metric::ConvergenceTracking,
            Aggregate::Mean,
        )
        .unwrap();
        let p = s.closed_loop.thresholds.position;
        let gap = 10.0 * (1.0 - 1e-6) - core::f64::consts::SQRT_2 * p * (1.0 + 1e-6);
        let by_hand = gap / (0.5 * 1.001);
        assert_eq!(o.before_it_runs(&s), by_hand);
        // The torque-driven plant's stages may pass its limits by what its torques allow: with
        // no torque limit nothing is proven, with one its `dt a_max / 2` more.
        let mut dynamic = s.clone();
        dynamic.closed_loop.plant_kind = PlantKind::Dynamic;
        assert_eq!(o.before_it_runs(&dynamic), 0.0);
        dynamic.closed_loop.limits.torque = Some(1.0);
        let r = &dynamic.closed_loop.plant;
        let a_max = 2.0 * 1.0 / (r.wheel_radius * r.effective_mass());
        let speed = (0.5 + 1e-3 * a_max * 0.5) * 1.001;
        let by_hand = gap / speed;
        assert_eq!(o.before_it_runs(&dynamic), by_hand);
        // Not with its centre of mass off the axle, nor under a disturbance.
        let mut offset = dynamic.clone();
        offset.closed_loop.plant.com_offset = 0.05;
        assert_eq!(closing_speed(&offset), None);
        let mut disturbed = dynamic;
        disturbed.disturbance = crate::sim::Disturbance::Constant { right: 0.1, left: 0.1 };
        assert_eq!(closing_speed(&disturbed), None);
        // Neither for a reference whose speed is not bounded.
        let mut eight = s;
        let lemniscate =
            crate::trajectory::Lemniscate { center_x: 0.0, center_y: 0.0, a: 4.0, rate: 0.5, phase: 0.0 };
        eight.reference = Reference::Analytic(AnalyticTrajectory::Lemniscate(lemniscate));
        assert_eq!(closing_speed(&eight), None);
    }

    /// The bounds hold on the runs themselves: from every sample, the error is first within its
    /// thresholds no sooner than the approach's earliest time, and the ITSE and ISE the samples
    /// after it add are at least what the approach proves, for robots and targets that
    /// approach, chase and circle.
    #[test]
    fn no_run_is_within_its_thresholds_sooner_than_the_earliest_time() {
        let circle =
            |speed: f64| Reference::Analytic(AnalyticTrajectory::Circle(Circle { speed, ..Circle::paper() }));
        let cases = [
            (servo(Pose::new(6.0, 2.0, 3.1), circle(0.4)), [0.0, 0.0]),
            (servo(Pose::new(-3.0, 1.0, 0.0), circle(-0.3)), [0.0, 0.5]),
            (servo(Pose::new(2.0, -2.0, 1.0), still(0.0, 0.0)), [0.0, 0.0]),
            (torque_limited(servo(Pose::new(-2.0, 3.0, 0.5), still(0.0, 0.0))), [0.0, 0.0]),
            // Straight at it at its top speed: the bounds are nearly reached.
            (servo(Pose::new(-3.0, 0.0, 0.0), still(0.0, 0.0)), [0.0, 0.0]),
        ];
        for (mut s, standoff) in cases {
            s.standoff = standoff;
            // The bound is on the position alone: no heading threshold.
            s.closed_loop.thresholds.heading = 4.0;
            let mut samples: std::vec::Vec<(f64, f64, f64, bool)> = std::vec::Vec::new();
            let p = s.closed_loop.thresholds;
            let mut watch = |r: &StepRecord<f64>| {
                let e = &r.tracking_error;
                let within = e.x.abs() <= p.position && e.y.abs() <= p.position && e.theta.abs() <= p.heading;
                samples.push((r.time, e.x.hypot(e.y), e.norm_sq(), within));
            };
            let sim = Simulation::new(s.clone()).unwrap();
            let _ = sim.run(&mut watch).unwrap();
            let (mut first_within, mut reached) = (f64::INFINITY, false);
            let (mut itse_after, mut ise_after) = (0.0, 0.0);
            let mut next: Option<(f64, f64)> = None;
            for &(t, d, n, within) in samples.iter().rev() {
                if within {
                    (first_within, reached) = (t, true);
                }
                // What the metrics add after sample t: the intervals from it on.
                if let Some((t1, n1)) = next {
                    itse_after += (t * n + t1 * n1) * 0.5 * (t1 - t);
                    ise_after += (n + n1) * 0.5 * (t1 - t);
                }
                next = Some((t, n));
                let a = approach(&s, t, d).unwrap();
                assert!(a.earliest_within() <= first_within, "at {t} s, {d} m away");
                let horizon = s.closed_loop.horizon;
                assert!(a.squared_error_ahead(horizon, true) <= itse_after, "ITSE at {t} s, {d} m away");
                assert!(a.squared_error_ahead(horizon, false) <= ise_after, "ISE at {t} s, {d} m away");
            }
            assert!(reached, "the robot reaches its target within the horizon: {:?}", samples.last());
        }
    }
}
