//! The results of the reproduction: each configuration's tuning and runs, and Table 4's time
//! reductions computed from them.

use super::paper::{paper_reduction, PaperRow};
use serde::Serialize;
use std::collections::BTreeMap;
use waylay_core::closed_loop::PlantKind;
use waylay_core::sim::{table4, RunSummary};
use waylay_core::{ControllerKind, HeadingKind};

/// A configuration of the reproduction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Config {
    /// The plant.
    pub plant: PlantKind,
    /// The controller.
    pub controller: ControllerKind,
    /// The heading.
    pub heading: HeadingKind,
}

/// The two plants, the paper's two controllers, its three headings.
pub const PLANTS: [PlantKind; 2] = [PlantKind::Dynamic, PlantKind::Kinematic];
/// The controllers the paper tunes.
pub const CONTROLLERS: [ControllerKind; 2] = [ControllerKind::SlidingMode, ControllerKind::Backstepping];

/// What our tuning found for one configuration.
#[derive(Clone, Debug, Serialize)]
pub struct TuneOutcome {
    /// The tuned gains, by name.
    pub gains: BTreeMap<String, f64>,
    /// The best cost (J on the control error).
    pub best_cost: f64,
    /// Iterations.
    pub iterations: usize,
    /// Evaluations.
    pub evaluations: u64,
    /// Why it stopped.
    pub stop_reason: String,
    /// Runs that failed (diverged or left the command bound) and cost the penalty.
    pub failed_runs: u64,
    /// Best cost per iteration.
    pub best_history: Vec<f64>,
}

/// One configuration: plant, controller, heading.
#[derive(Clone, Debug, Serialize)]
pub struct ConfigResult {
    /// The configuration, typed (the strings below are its names in `results.json`).
    #[serde(skip)]
    pub key: Config,
    /// `dynamic` or `kinematic`.
    pub plant: String,
    /// `sliding_mode` or `backstepping`.
    pub controller: String,
    /// `theta_r`, `theta_TR` or `theta_TVR`.
    pub heading: String,
    /// The paper's numbers.
    pub paper: PaperRow,
    /// Our tuning.
    pub tuned: TuneOutcome,
    /// The run with our gains.
    pub with_our_gains: RunSummary,
    /// The run with the paper's gains.
    pub with_paper_gains: RunSummary,
    /// Our J (control error, our gains) against the paper's J (%).
    pub j_difference_pct: Option<f64>,
    /// Our convergence time (control error, our gains) against the paper's (%).
    pub convergence_difference_pct: Option<f64>,
}

/// One row of Table 4.
#[derive(Clone, Debug, Serialize)]
pub struct ReductionRow {
    /// The plant, the controller and the classical heading, typed.
    #[serde(skip)]
    pub key: Config,
    /// Plant.
    pub plant: String,
    /// Controller.
    pub controller: String,
    /// The classical heading.
    pub versus: String,
    /// The paper's reduction (%).
    pub paper_pct: f64,
    /// Ours on the control error, our gains (%).
    pub control_pct: Option<f64>,
    /// Ours on the tracking error, our gains (%).
    pub tracking_pct: Option<f64>,
    /// Ours on the control error with the paper's gains (%).
    pub control_pct_paper_gains: Option<f64>,
}

/// `results.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// The command that produced it.
    pub command: String,
    /// Whether this is the quick variant.
    pub quick: bool,
    /// Horizon (s).
    pub horizon_s: f64,
    /// Swarm size.
    pub swarm_size: usize,
    /// Seed of every tuning.
    pub seed: u64,
    /// The conventions used (docs/CONVENTIONS.md).
    pub conventions: Vec<String>,
    /// The twelve configurations.
    pub configs: Vec<ConfigResult>,
    /// Table 4.
    pub reductions: Vec<ReductionRow>,
    /// Beyond the paper: theta_TVR against pure pursuit and proportional navigation.
    pub anchors: Vec<super::anchors::AnchorRow>,
}

impl Results {
    /// The result of `key`.
    pub fn get(&self, key: Config) -> Option<&ConfigResult> {
        self.configs.iter().find(|c| c.key == key)
    }
}

/// Table 4: theta_TVR's time reduction against each classical heading, for each plant and
/// controller, with our gains and with the paper's.
pub fn reductions(configs: &[ConfigResult]) -> Vec<ReductionRow> {
    let mut out = Vec::new();
    for plant in PLANTS {
        for c in CONTROLLERS {
            let find = |heading| configs.iter().find(|r| r.key == Config { plant, controller: c, heading });
            let ours = table4(|h| find(h).map(|r| &r.with_our_gains));
            let papers = table4(|h| find(h).map(|r| &r.with_paper_gains));
            for (o, p) in ours.into_iter().zip(papers) {
                out.push(ReductionRow {
                    key: Config { plant, controller: c, heading: o.versus },
                    plant: plant.name().into(),
                    controller: c.name().into(),
                    versus: o.versus.symbol().into(),
                    paper_pct: paper_reduction(c, o.versus),
                    control_pct: o.control_pct,
                    tracking_pct: o.tracking_pct,
                    control_pct_paper_gains: p.control_pct,
                });
            }
        }
    }
    out
}

/// The values of the parameters `controller` tunes, in its order.
pub fn gains_of(controller: &waylay_core::Controller<f64>) -> Vec<(String, f64)> {
    use waylay_core::Parameters;
    let c = controller;
    c.default_tuned().iter().filter_map(|n| c.param(n).map(|v| ((*n).to_string(), v))).collect()
}

/// The tuned gains of a configuration, in the order the controller tunes them.
pub fn tuned_gains(c: &ConfigResult) -> Vec<(String, f64)> {
    let names = waylay_core::Controller::<f64>::of_kind(c.key.controller).default_tuned();
    names.iter().filter_map(|n| c.tuned.gains.get(*n).map(|v| ((*n).to_string(), *v))).collect()
}

/// Keeps `BTreeMap` in use for the gains of `results.json` (sorted keys).
pub type Gains = BTreeMap<String, f64>;
