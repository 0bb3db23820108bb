//! `waylay reproduce`: the paper's six PSO tunings on its circle, on the dynamic plant (K = 50)
//! and on the ideal kinematic plant, simulated with our gains and with the published ones, and
//! written as a report side by side with the paper's Tables 3-6, with the figures of Figs. 7-14.

use crate::commands::simulate::run_traced;
use crate::commands::tune::{progress_bar, tune_scenario};
use crate::convert::{load_str, objective, Loaded};
use crate::error::{CliError, CliResult};
use crate::output::{ensure_dir, write_atomic, write_json, RunSummary, TraceTable};
use crate::plots::{controls_figure, cost_figure, errors_figure, xy_figure, Run};
use crate::report;
use crate::schema::{ControllerSection, PlantModel, ScenarioFile, StrategyName};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use waylay_core::sim::{relative_difference, time_reduction, Scenario};
use waylay_core::KinematicController;

/// The paper's scenario file, shipped in `scenarios/`.
const PAPER: &str = include_str!("../../../../scenarios/paper-circle.toml");

/// One row of the paper's Tables 3, 5 and 6.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PaperRow {
    /// Tuned gains (g1, g2) or (A, B = D).
    pub gains: [f64; 2],
    /// J_ITSE.
    pub j_itse: f64,
    /// Convergence time (s), Table 5.
    pub convergence_s: f64,
}

/// The paper's published numbers for a controller and heading.
pub fn paper_row(controller: &str, heading: StrategyName) -> PaperRow {
    let r = |g1, g2, j, c| PaperRow { gains: [g1, g2], j_itse: j, convergence_s: c };
    match (controller, heading) {
        ("sliding_mode", StrategyName::Reference) => r(32.5166, 44.9584, 0.1152, 1.0),
        ("sliding_mode", StrategyName::LineOfSight) => r(0.9444, 82.9444, 0.4175, 4.0),
        ("sliding_mode", StrategyName::Intercept) => r(13.1741, 32.7398, 0.0588, 0.7),
        (_, StrategyName::Reference) => r(37.2667, 100.0, 0.1099, 1.2),
        (_, StrategyName::LineOfSight) => r(94.2135, 18.2315, 0.4476, 6.0),
        (_, StrategyName::Intercept) => r(55.1726, 100.0, 0.0418, 1.1),
    }
}

/// The paper's Table 4 (time reductions of theta_TVR, %).
pub fn paper_reduction(controller: &str, versus: StrategyName) -> f64 {
    match (controller, versus) {
        ("sliding_mode", StrategyName::Reference) => 30.0,
        ("sliding_mode", _) => 82.5,
        (_, StrategyName::Reference) => 8.33,
        _ => 81.66,
    }
}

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
    /// The conventions used (NOTES.md).
    pub conventions: Vec<String>,
    /// The twelve configurations.
    pub configs: Vec<ConfigResult>,
    /// Table 4.
    pub reductions: Vec<ReductionRow>,
}

fn base_file(quick: bool) -> CliResult<ScenarioFile> {
    let mut f: ScenarioFile =
        toml::from_str(PAPER).map_err(|e| CliError::Run(format!("the shipped paper scenario: {e}")))?;
    // Each controller's own defaults: (g1, g2) or (A, B = D), both in [0.1, 100].
    f.tune.params.clear();
    if quick {
        f.simulation.horizon = 4.0;
        f.tune.swarm.swarm_size = Some(8);
        f.tune.swarm.max_iterations = Some(10);
    }
    Ok(f)
}

fn loaded_for(f: &ScenarioFile) -> CliResult<Loaded> {
    let text = toml::to_string(f).map_err(CliError::run)?;
    load_str(Path::new("scenarios/paper-circle.toml"), text)
}

/// The conventions this reproduction uses, in words.
pub fn conventions(f: &ScenarioFile) -> Vec<String> {
    vec![
        "Errata of NOTES.md applied (eq. 1 S(q), eq. 4, eq. 8 with v', eq. 20 B_0sigma and sigma*, sat, eq. 15's second branch, eq. 27 circle of radius 4 m).".into(),
        "Dynamic controller: computed torque on eq. 8 with a first-order velocity loop, K_v = K_w = 50 1/s (NOTES.md 1); the kinematic plant is ideal (v = v_c, w = w_c).".into(),
        format!("Integration: RK4, dt = {} s, horizon {} s; commands and torques held over each step (NOTES.md 2).", f.simulation.dt, f.simulation.horizon),
        "Eq. 15 uses v_i = max(|v|, 0.1 m/s); asin argument outside [-1, 1] falls back to the line of sight; a target faster along the bearing gives the constant-bearing course (NOTES.md 3).".into(),
        "theta_TVR blends to theta_r within 0.05 m of the target; theta_TR has no blend (NOTES.md 4).".into(),
        "Controllers are fed the reference's w_d, as the paper.".into(),
        "J = integral of t (x_e^2 + y_e^2 + theta_e^2) dt by the trapezoidal rule; tuned on the control error (each heading's own theta_e), as the paper's J; the tracking error (theta_e = theta_r - theta) is reported beside it (NOTES.md 5).".into(),
        "Convergence: the first time after which |x_e|, |y_e| <= 0.05 m and |theta_e| <= 0.05 rad hold to the horizon (NOTES.md 6); reported on both errors.".into(),
        "Energy: integral (T_R^2 + T_L^2) dt and integral (|T_R w_R| + |T_L w_L|) dt; oscillation: total variation of v_c and w_c (NOTES.md 7). On the ideal plant the torques are those eq. 8 needs for each command step.".into(),
        format!(
            "PSO: MATLAB particleswarm semantics (NOTES.md 8), swarm {}, stall window {} at tolerance {:e}, at most {} iterations, bounds [0.1, 100], seed {}; the inertia rule runs after every iteration (see the tune module); a run with |v_c| > {} m/s or |w_c| > {} rad/s, or a non-finite state, costs {:e}.",
            f.tune.swarm.swarm_size.unwrap_or(20),
            f.tune.swarm.max_stall_iterations,
            f.tune.swarm.function_tolerance,
            f.tune.swarm.max_iterations.unwrap_or(400),
            f.tune.seed,
            f.tune.command_bound_v,
            f.tune.command_bound_w,
            f.tune.penalty
        ),
        "FOSMC: Table 2 (phi = 0.5, lambda = (1, 6, 1)) with the singularity guard |lambda_2 x_e + lambda_3| >= 0.05; backstepping: Table 2 (k = (2, 6, 6)), V_x advanced exactly over each step.".into(),
    ]
}

fn section_with(controller: &str, gains: [f64; 2]) -> ControllerSection {
    let mut s = ControllerSection::defaults_of(controller).unwrap_or_default();
    let names = if controller == "sliding_mode" { ["g1", "g2"] } else { ["a", "bd"] };
    for (n, v) in names.iter().zip(gains) {
        crate::commands::tune::set_section_param(&mut s, n, v);
    }
    s
}

/// The command.
pub fn run(out: &Path, quick: bool, quiet: bool) -> CliResult<()> {
    let mut file = base_file(quick)?;
    ensure_dir(&out.join("figures"))?;
    let mut configs = Vec::new();
    let mut traces: Traces = BTreeMap::new();
    let bar = progress_bar(12, quiet, "reproducing");
    let cancel = AtomicBool::new(false);
    for plant in [PlantModel::Dynamic, PlantModel::Kinematic] {
        file.plant.model = plant;
        let plant_name = if plant == PlantModel::Dynamic { "dynamic" } else { "kinematic" };
        for controller in ["sliding_mode", "backstepping"] {
            for heading in StrategyName::ALL {
                let paper = paper_row(controller, heading);
                file.controller = section_with(controller, paper.gains);
                file.heading.strategy = heading;
                let loaded = loaded_for(&file)?;
                let at_paper: Scenario<f64> = loaded.scenario.clone();
                let obj = objective(&loaded, &at_paper)?;
                let hidden = indicatif::ProgressBar::hidden();
                let tuned = tune_scenario(
                    &loaded,
                    &at_paper,
                    &obj,
                    file.tune.seed,
                    None,
                    None,
                    None,
                    &cancel,
                    &hidden,
                )?;
                let (ours, trace) = run_traced(&tuned.scenario, file.simulation.trace_decimation)?;
                let (theirs, _) = run_traced(&at_paper, file.simulation.trace_decimation)?;
                let with_our_gains = RunSummary::new(&loaded.title(), &tuned.scenario, &ours.metrics);
                let with_paper_gains = RunSummary::new(&loaded.title(), &at_paper, &theirs.metrics);
                traces.insert(
                    (plant_name.into(), controller.into(), heading.symbol().into()),
                    TraceTable::from_trace(&trace),
                );
                let c = &tuned.scenario.controller;
                let names = if controller == "sliding_mode" { ["g1", "g2"] } else { ["a", "bd"] };
                configs.push(ConfigResult {
                    plant: plant_name.into(),
                    controller: controller.into(),
                    heading: heading.symbol().into(),
                    paper,
                    tuned: TuneOutcome {
                        gains: names
                            .iter()
                            .filter_map(|n| c.param(n).map(|v| ((*n).to_string(), v)))
                            .collect(),
                        best_cost: tuned.report.best_cost,
                        iterations: tuned.report.iterations,
                        evaluations: tuned.report.evaluations,
                        stop_reason: tuned.report.stop_reason.describe().into(),
                        failed_runs: tuned.report.failed_runs,
                        best_history: tuned.report.best_history.clone(),
                    },
                    j_difference_pct: relative_difference(with_our_gains.itse_control, paper.j_itse),
                    convergence_difference_pct: with_our_gains
                        .convergence_control_s
                        .and_then(|t| relative_difference(t, paper.convergence_s)),
                    with_our_gains,
                    with_paper_gains,
                });
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    let find = |p: &str, c: &str, h: StrategyName| {
        configs.iter().find(|r| r.plant == p && r.controller == c && r.heading == h.symbol())
    };
    let mut reductions = Vec::new();
    for plant in ["dynamic", "kinematic"] {
        for controller in ["sliding_mode", "backstepping"] {
            for versus in [StrategyName::Reference, StrategyName::LineOfSight] {
                if let (Some(o), Some(t)) =
                    (find(plant, controller, StrategyName::Intercept), find(plant, controller, versus))
                {
                    reductions.push(ReductionRow {
                        plant: plant.into(),
                        controller: controller.into(),
                        versus: versus.symbol().into(),
                        paper_pct: paper_reduction(controller, versus),
                        control_pct: time_reduction(
                            o.with_our_gains.convergence_control_s,
                            t.with_our_gains.convergence_control_s,
                        ),
                        tracking_pct: time_reduction(
                            o.with_our_gains.convergence_tracking_s,
                            t.with_our_gains.convergence_tracking_s,
                        ),
                        control_pct_paper_gains: time_reduction(
                            o.with_paper_gains.convergence_control_s,
                            t.with_paper_gains.convergence_control_s,
                        ),
                    });
                }
            }
        }
    }
    let results = Results {
        command: format!("waylay reproduce{} --out {}", if quick { " --quick" } else { "" }, out.display()),
        quick,
        horizon_s: file.simulation.horizon,
        swarm_size: file.tune.swarm.swarm_size.unwrap_or(20),
        seed: file.tune.seed,
        conventions: conventions(&file),
        configs,
        reductions,
    };
    write_figures(out, &results, &traces)?;
    write_json(&out.join("results.json"), &results)?;
    write_atomic(&out.join("REPORT.md"), report::render(&results).as_bytes())?;
    if !quiet {
        println!("wrote {}", out.join("REPORT.md").display());
        println!("wrote {}", out.join("results.json").display());
        println!("wrote {} figures in {}", 10, out.join("figures").display());
    }
    Ok(())
}

fn write_figures(out: &Path, r: &Results, traces: &Traces) -> CliResult<()> {
    let dir = out.join("figures");
    let zoomed: Traces = traces.iter().map(|(k, t)| (k.clone(), zoom(t, 2.0))).collect();
    for (controller, label, figs) in
        [("sliding_mode", "FOSMC", [7, 9, 11, 13]), ("backstepping", "backstepping", [8, 10, 12, 14])]
    {
        let runs = |set| runs_of(r, controller, set);
        let title = |what: &str| format!("Paper circle, tuned {label} (dynamic plant): {what}");
        xy_figure(
            &dir.join(format!("fig{:02}-{controller}-xy.svg", figs[0])),
            &title("X-Y plane"),
            &runs(traces),
        )?;
        errors_figure(
            &dir.join(format!("fig{:02}-{controller}-errors.svg", figs[1])),
            &title("posture error"),
            &runs(traces),
            false,
        )?;
        errors_figure(
            &dir.join(format!("fig{:02}-{controller}-errors-zoom.svg", figs[2])),
            &title("posture error, first 2 s"),
            &runs(&zoomed),
            false,
        )?;
        controls_figure(
            &dir.join(format!("fig{:02}-{controller}-controls.svg", figs[3])),
            &title("controller output"),
            &runs(traces),
        )?;
    }
    for plant in ["dynamic", "kinematic"] {
        let h: Vec<(String, Vec<f64>)> = r
            .configs
            .iter()
            .filter(|c| c.plant == plant)
            .map(|c| (format!("{} {}", c.controller, c.heading), c.tuned.best_history.clone()))
            .collect();
        cost_figure(
            &dir.join(format!("pso-{plant}.svg")),
            &format!("PSO best J per iteration, {plant} plant"),
            &h,
        )?;
    }
    Ok(())
}

type Traces = BTreeMap<(String, String, String), TraceTable>;

/// The three headings of `controller` on the dynamic plant, for overlaid figures.
fn runs_of<'a>(r: &Results, controller: &str, set: &'a Traces) -> Vec<Run<'a>> {
    StrategyName::ALL
        .iter()
        .filter_map(|h| {
            let key = ("dynamic".to_string(), controller.to_string(), h.symbol().to_string());
            let conv = r
                .configs
                .iter()
                .find(|c| c.plant == "dynamic" && c.controller == controller && c.heading == h.symbol())
                .and_then(|c| c.with_our_gains.convergence_control_s);
            set.get(&key).map(|t| Run { label: h.symbol().into(), table: t, convergence: conv })
        })
        .collect()
}

/// The part of a trace up to `t_max` (s).
fn zoom(t: &TraceTable, t_max: f64) -> TraceTable {
    let keep = t.col("t").iter().take_while(|v| **v <= t_max).count();
    TraceTable {
        columns: t.columns.iter().map(|(k, v)| (k.clone(), v.iter().copied().take(keep).collect())).collect(),
    }
}
