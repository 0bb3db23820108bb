//! The executor of a gain tuning (issue 23): the optimizer then the polish, cancellation that
//! keeps the last whole iteration, checkpoints that resume to the uninterrupted outcome, and the
//! checkpoints it refuses.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use waylay_core::closed_loop::LoopConfig;
use waylay_core::sim::{CommandBound, Scenario};
use waylay_core::tune::{
    Aggregate, Checkpoint, GainObjective, Metric, Outcome, Phase, PolishOptions, StartError, StopReason,
    SwarmOptions, TunedParam, Tuning,
};

fn objective(aggregate: Aggregate) -> GainObjective {
    let p = |n: &str| TunedParam { name: n.into(), min: 0.1, max: 100.0 };
    let mut s = Scenario::<f64>::paper();
    s.closed_loop = LoopConfig { horizon: 1.0, ..LoopConfig::paper() };
    s.closed_loop.command_bound = Some(CommandBound { v: 50.0, w: 200.0 });
    let mut far = s.clone();
    far.closed_loop.initial.pose.x = 8.0;
    GainObjective::new(vec![s, far], vec![p("g1"), p("g2")], Metric::ItseControl, aggregate).unwrap()
}

fn options() -> SwarmOptions {
    SwarmOptions { swarm_size: Some(8), max_iterations: Some(6), ..SwarmOptions::default() }
}

const POLISH: Option<PolishOptions> =
    Some(PolishOptions { max_evaluations: 24, tolerance: 1e-9, initial_step: 0.05, smallest_step: 1e-3 });

/// The mean objective with a cancel flag, unset.
fn cancellable() -> (GainObjective, Arc<AtomicBool>) {
    let mut o = objective(Aggregate::Mean);
    let flag = Arc::new(AtomicBool::new(false));
    o.set_cancel(Arc::clone(&flag));
    (o, flag)
}

fn whole() -> Outcome {
    let o = objective(Aggregate::Mean);
    let mut t = Tuning::start(&o, options(), POLISH, 3).unwrap();
    let Ok(()) = t.run(&o, &mut ());
    t.outcome(&o)
}

/// The outcome as a resumed tuning must reproduce it: everything but the wall clock.
fn same(a: &Outcome, b: &Outcome) {
    assert_eq!((&a.result, &a.polished, &a.position), (&b.result, &b.polished, &b.position));
    assert_eq!((a.cost.to_bits(), a.counters, a.seed), (b.cost.to_bits(), b.counters, b.seed));
}

/// A fresh objective, as a new process has, resuming the checkpoint's JSON.
fn resumed(json: &str) -> Outcome {
    let o = objective(Aggregate::Mean);
    let c = Checkpoint::read(json, &o, &options()).unwrap();
    let mut t = Tuning::resume(&o, &options(), POLISH, c).unwrap();
    let Ok(()) = t.run(&o, &mut ());
    t.outcome(&o)
}

#[test]
fn the_optimizer_stops_then_the_polish_runs_and_never_ends_above_it() {
    let o = objective(Aggregate::Mean);
    let mut t = Tuning::start(&o, options(), POLISH, 3).unwrap();
    let mut seen = Vec::new();
    let Ok(phase) = t.advance(&o, usize::MAX, &mut |t: &Tuning, _: &GainObjective| {
        seen.push(t.swarm().iteration());
        Ok::<(), ()>(())
    }) else {
        panic!("the observer never fails")
    };
    assert_eq!((phase, seen), (Phase::Polishing, vec![1, 2, 3, 4, 5, 6]));
    assert_eq!(t.advance(&o, 1, &mut ()), Ok(Phase::Done));
    let out = t.outcome(&o);
    let p = out.polished.clone().unwrap();
    assert!(p.evaluations > 0 && p.evaluations <= 24);
    assert!(out.cost <= out.result.best_cost && out.cost == p.cost);
    assert_eq!(out.result.stop_reason, StopReason::MaxIterations);
    same(&out, &whole());
}

#[test]
fn a_tuning_cancelled_between_iterations_resumes_from_its_checkpoint_to_the_whole_outcome() {
    let (o, flag) = cancellable();
    let mut t = Tuning::start(&o, options(), POLISH, 3).unwrap();
    let Ok(()) = t.run(&o, &mut |t: &Tuning, _: &GainObjective| {
        flag.store(t.swarm().iteration() == 2, Ordering::Relaxed);
        Ok::<(), core::convert::Infallible>(())
    });
    assert_eq!(t.phase(), Phase::Done);
    let cut = t.outcome(&o);
    assert_eq!(
        (cut.result.iterations, cut.result.stop_reason, cut.polished),
        (2, StopReason::Cancelled, None)
    );
    let json = t.checkpoint(&o).to_sealed_json().unwrap();
    same(&resumed(&json), &whole());
}

#[test]
fn an_interrupted_polish_leaves_the_optimizer_s_result_and_its_checkpoint_polishes_again() {
    let (o, flag) = cancellable();
    let mut t = Tuning::start(&o, options(), POLISH, 3).unwrap();
    assert_eq!(t.advance(&o, usize::MAX, &mut ()), Ok(Phase::Polishing));
    flag.store(true, Ordering::Relaxed);
    assert_eq!(t.advance(&o, 1, &mut ()), Ok(Phase::Done));
    let cut = t.outcome(&o);
    assert_eq!(
        (cut.result.stop_reason, cut.polished, cut.cost),
        (StopReason::Cancelled, None, cut.result.best_cost)
    );
    let json = t.checkpoint(&o).to_sealed_json().unwrap();
    same(&resumed(&json), &whole());
}

#[test]
fn a_cancel_during_the_initial_population_leaves_nothing_to_resume() {
    let mut o = objective(Aggregate::Mean);
    o.set_cancel(Arc::new(AtomicBool::new(true)));
    assert_eq!(Tuning::start(&o, options(), POLISH, 3).err(), Some(StartError::Cancelled));
}

#[test]
fn a_checkpoint_of_another_problem_of_another_format_or_edited_is_refused_with_why() {
    let o = objective(Aggregate::Mean);
    let mut t = Tuning::start(&o, options(), POLISH, 3).unwrap();
    let _ = t.advance(&o, 2, &mut ());
    let json = t.checkpoint(&o).to_sealed_json().unwrap();
    let refused =
        |o: &GainObjective, text: &str| Checkpoint::read(text, o, &options()).err().unwrap().to_string();
    let mut penalised = objective(Aggregate::Mean);
    penalised.penalty = 2e6;
    assert!(refused(&penalised, &json).contains("another tuning problem"));
    let other = SwarmOptions { max_iterations: Some(7), ..options() };
    assert!(Checkpoint::read(&json, &o, &other)
        .err()
        .unwrap()
        .to_string()
        .contains("another tuning problem"));
    let edited = json.replacen("\"seconds\":", "\"seconds\":1e3,\"was\":", 1);
    assert!(refused(&o, &edited).contains("not a waylay tune checkpoint"), "{}", refused(&o, &edited));
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["seconds"] = 12345.0.into();
    assert!(refused(&o, &v.to_string()).contains("edited after waylay wrote it"));
    v["format"] = 3.into();
    assert!(refused(&o, &v.to_string()).contains("checkpoint format Some(3) is not accepted"));
    assert!(Checkpoint::is_checkpoint(&json) && !Checkpoint::is_checkpoint("{\"format\": 4}"));
}

#[test]
fn a_cvar_tuning_s_checkpoint_is_tied_to_its_fraction() {
    let o = objective(Aggregate::Cvar);
    let t = Tuning::start(&o, options(), None, 3).unwrap();
    let json = t.checkpoint(&o).to_sealed_json().unwrap();
    assert!(Checkpoint::read(&json, &o, &options()).is_ok());
    let mut other = objective(Aggregate::Cvar);
    other.cvar_fraction = 0.5;
    assert!(Checkpoint::read(&json, &other, &options()).is_err());
}
