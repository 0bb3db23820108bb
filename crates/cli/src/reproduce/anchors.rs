//! "Beyond the paper: theta_TVR against the classical anchors": the interception heading, pure
//! pursuit and proportional navigation, each with each of the four controllers, tuned with the
//! same budget on the same cost (the tracking ITSE, the one error all headings share), on the
//! paper's circle and dynamic plant.

use crate::error::{CliError, CliResult};
use crate::export::table::{applicable, markdown};
use crate::runner::{run_traced, tune_once};
use serde::Serialize;
use waylay_core::sim::RunSummary;
use waylay_core::tune::{Cost, Metric};
use waylay_core::{Controller, ControllerKind, HeadingKind};
use waylay_scenario::ScenarioFile;

/// The headings compared: the paper's interception heading and the two anchors.
pub const HEADINGS: [HeadingKind; 3] =
    [HeadingKind::Intercept, HeadingKind::PurePursuit, HeadingKind::ProportionalNavigation];

/// One pair, tuned.
#[derive(Clone, Debug, Serialize)]
pub struct AnchorRow {
    /// Controller.
    pub controller: String,
    /// Heading (its symbol).
    pub heading: String,
    /// The tuned parameters.
    pub gains: Vec<(String, f64)>,
    /// Objective evaluations of the tuning.
    pub evaluations: u64,
    /// The run with the tuned gains.
    pub run: RunSummary,
}

/// The file the pairs are tuned from: the same budget for every pair (a swarm of 10 for 15
/// iterations, 4 for 3 when quick, no polish) on the tracking ITSE.
fn budget(file: &ScenarioFile, quick: bool) -> ScenarioFile {
    let mut f = file.clone();
    f.tune.cost = Cost::from(Metric::ItseTracking);
    let (size, iterations) = if quick { (4, 3) } else { (10, 15) };
    f.tune.swarm.swarm_size = Some(size);
    f.tune.swarm.max_iterations = Some(iterations);
    f.tune.polish = None;
    f
}

/// Tunes and runs every pair.
pub fn run(file: &ScenarioFile, quick: bool, mut done: impl FnMut()) -> CliResult<Vec<AnchorRow>> {
    let f = budget(file, quick);
    let hidden = indicatif::ProgressBar::hidden();
    let mut rows = Vec::new();
    for kind in ControllerKind::ALL {
        for heading in HEADINGS {
            let mut s = f.scenario.clone();
            s.closed_loop.controller = Controller::of_kind(kind);
            s.closed_loop.strategy = f.strategy(heading);
            let obj = f.objective(&s).map_err(|e| CliError::Run(e.to_string()))?;
            let tuned = tune_once(&f, &s, &obj, &hidden)?;
            let (run, _) = run_traced(&tuned.scenario, f.trace_decimation)?;
            rows.push(AnchorRow {
                controller: kind.name().into(),
                heading: heading.symbol().into(),
                gains: super::results::gains_of(&tuned.scenario.closed_loop.controller),
                evaluations: tuned.report.evaluations,
                run: RunSummary::new(&f.title(), &tuned.scenario, &run.metrics),
            });
            done();
        }
    }
    Ok(rows)
}

/// The report's section: the table, and per controller the heading with the lowest ITSE.
pub fn section(rows: &[AnchorRow]) -> String {
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |t| format!("{t:.3}"));
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let gains: Vec<String> = r.gains.iter().map(|(n, v)| format!("{n} = {v:.4}")).collect();
            vec![
                r.controller.clone(),
                r.heading.clone(),
                gains.join(", "),
                format!("{:.4}", r.run.itse_tracking),
                opt(r.run.convergence_tracking_s),
                applicable(r.run.torque_energy, 1),
                applicable(r.run.peak_torque_nm, 1),
            ]
        })
        .collect();
    let headers =
        ["controller", "heading", "tuned", "ITSE (tracking)", "conv. (s)", "int T^2 dt", "peak T (N m)"];
    let mut s = markdown(&headers, &table);
    s.push_str("\nLowest tracking ITSE for each controller:\n\n");
    for kind in ControllerKind::ALL {
        let best = rows
            .iter()
            .filter(|r| r.controller == kind.name())
            .min_by(|a, b| a.run.itse_tracking.total_cmp(&b.run.itse_tracking));
        if let Some(b) = best {
            s.push_str(&format!("- {}: {} ({:.4})\n", kind.name(), b.heading, b.run.itse_tracking));
        }
    }
    s
}
