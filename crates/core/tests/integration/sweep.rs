//! Robustness campaigns (issue 9): the summary is the per-run results aggregated, and the rows do
//! not depend on the number of threads.

use waylay_core::closed_loop::LoopConfig;
use waylay_core::sim::{Reference, Scenario};
use waylay_core::sweep::{quantile, run_campaign, summarize, Dimension, Range, RunRow, SweepMode, SweepSpec};
use waylay_core::trajectory::{AnalyticTrajectory, Line};
use waylay_core::{Controller, HeadingStrategy};

/// A campaign: what varies, the base scenario, the references and the configurations.
type Campaign = (SweepSpec, Scenario<f64>, Vec<Reference<f64>>, Vec<(HeadingStrategy<f64>, Controller<f64>)>);

fn small() -> Campaign {
    let base = Scenario {
        closed_loop: LoopConfig { horizon: 3.0, ..LoopConfig::paper() },
        ..Scenario::<f64>::paper()
    };
    let spec = SweepSpec { cases: 12, seed: 5, ..SweepSpec::default() }
        .with(Dimension::StartX, Range::new(-6.0, 6.0))
        .with(Dimension::StartY, Range::new(-6.0, 6.0))
        .with(Dimension::MassScale, Range::new(0.9, 1.2))
        .with(Dimension::NoisePosition, Range::new(0.0, 0.01));
    let line = Line { x0: -3.0, y0: -3.0, heading: 0.5, speed: 2.0 };
    let refs = vec![base.reference.clone(), Reference::Analytic(AnalyticTrajectory::Line(line))];
    let mut configs = Vec::new();
    for c in [Controller::sliding_mode(), Controller::backstepping()] {
        for s in [HeadingStrategy::Reference, HeadingStrategy::line_of_sight(), HeadingStrategy::intercept()]
        {
            configs.push((s, c));
        }
    }
    (spec, base, refs, configs)
}

#[test]
fn rows_do_not_depend_on_the_thread_count() {
    let (spec, base, refs, configs) = small();
    let run = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| run_campaign(&spec, &base, &refs, &configs))
    };
    let one = run(1);
    assert_eq!(one.len(), 12 * 6);
    assert_eq!(one, run(2));
    assert_eq!(one, run(8));
    // Cases are drawn independently: the first cases of a larger campaign are the same cases.
    let more = SweepSpec { cases: 20, ..spec.clone() }.cases(2);
    assert_eq!(&more[..12], &spec.cases(2)[..]);
}

#[test]
fn summary_is_the_rows_aggregated_by_hand() {
    let (spec, base, refs, configs) = small();
    let rows = run_campaign(&spec, &base, &refs, &configs);
    let (groups, losses) = summarize(&rows);
    assert_eq!(groups.len(), 6);
    for g in &groups {
        let mine: Vec<&RunRow> =
            rows.iter().filter(|r| r.controller == g.controller && r.strategy == g.strategy).collect();
        assert_eq!(g.runs, 12);
        let mut conv: Vec<f64> = mine.iter().filter_map(|r| r.convergence).collect();
        assert_eq!(g.converged_share, conv.len() as f64 / 12.0);
        conv.sort_by(f64::total_cmp);
        if !conv.is_empty() {
            // The median by hand: the middle value, or the mean of the two middle ones.
            let n = conv.len();
            let median = if n % 2 == 1 { conv[n / 2] } else { 0.5 * (conv[n / 2 - 1] + conv[n / 2]) };
            assert!((g.convergence.median.unwrap() - median).abs() < 1e-12);
            assert_eq!(g.convergence.worst, conv.last().copied());
        }
        let mut itse: Vec<f64> = mine.iter().filter_map(|r| r.itse).collect();
        itse.sort_by(f64::total_cmp);
        let pos = 0.9 * (itse.len() - 1) as f64;
        let (lo, hi) = (itse[pos.floor() as usize], itse[pos.ceil() as usize]);
        assert!((g.itse.p90.unwrap() - (lo + (hi - lo) * (pos - pos.floor()))).abs() < 1e-12);
    }
    // A loss is a case where the interception heading's ITSE is above a classical one's.
    let by_hand = rows
        .iter()
        .filter(|r| r.strategy == waylay_core::HeadingKind::Intercept)
        .flat_map(|r| {
            rows.iter().filter(move |o| {
                o.case.index == r.case.index
                    && o.controller == r.controller
                    && o.strategy != waylay_core::HeadingKind::Intercept
                    && match (o.itse, r.itse) {
                        (Some(theirs), Some(ours)) => theirs < ours,
                        (Some(_), None) => true,
                        _ => false,
                    }
            })
        })
        .count();
    assert_eq!(losses.len(), by_hand);
    assert_eq!(quantile(&[1.0, f64::NAN, 3.0], 0.5), Some(2.0));
}

#[test]
fn grid_covers_every_combination() {
    let spec = SweepSpec { mode: SweepMode::Grid, grid_points: 3, ..SweepSpec::default() }
        .with(Dimension::StartX, Range::new(0.0, 2.0))
        .with(Dimension::TorqueLimit, Range::new(1.0, 5.0));
    let cases = spec.cases(2);
    assert_eq!(cases.len(), 2 * 9);
    let mut pairs: Vec<(Option<f64>, Option<f64>, usize)> =
        cases.iter().map(|c| (c.values[0], c.values[9], c.reference)).collect();
    pairs.dedup();
    assert_eq!(pairs.len(), 18);
    assert!(cases.iter().all(|c| [0.0, 1.0, 2.0].map(Some).contains(&c.values[0])
        && [1.0, 3.0, 5.0].map(Some).contains(&c.values[9])));
}
