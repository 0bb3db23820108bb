//! `waylay reproduce`: the paper's six PSO tunings on its circle, on the dynamic plant (K = 50)
//! and on the ideal kinematic plant, simulated with our gains and with the published ones, and
//! written as a report side by side with the paper's Tables 3-6, with the figures of Figs. 7-14.

use crate::commands::simulate::run_traced;
use crate::commands::tune::{progress_bar, tune_scenario, Start};
use crate::error::{CliError, CliResult};
use crate::output::{write_atomic, write_json, OutDir, RunSummary, TraceTable};
use crate::plots::{controls_figure, cost_figure, errors_figure, xy_figure, Run};
use crate::report;
use crate::say;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use waylay_core::closed_loop::PlantKind;
use waylay_core::paper::{self, TunedRow};
use waylay_core::sim::{relative_difference, time_reduction, Scenario};
use waylay_core::{Controller, ControllerKind, HeadingKind, KinematicController};
use waylay_scenario::{load_str, ScenarioFile};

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

impl From<TunedRow> for PaperRow {
    fn from(r: TunedRow) -> Self {
        Self { gains: r.gains, j_itse: r.j_itse, convergence_s: r.convergence_s }
    }
}

/// The paper's published numbers for a controller and heading (`waylay_core::paper`).
pub fn paper_row(controller: ControllerKind, heading: HeadingKind) -> PaperRow {
    match controller {
        ControllerKind::SlidingMode => paper::SLIDING_MODE_GAINS.get(heading).into(),
        _ => paper::BACKSTEPPING_GAINS.get(heading).into(),
    }
}

/// The paper's Table 4 (time reductions of theta_TVR, %).
pub fn paper_reduction(controller: ControllerKind, versus: HeadingKind) -> f64 {
    let row = match controller {
        ControllerKind::SlidingMode => paper::TIME_REDUCTION_PCT.sliding_mode,
        _ => paper::TIME_REDUCTION_PCT.backstepping,
    };
    if versus == HeadingKind::Reference {
        row[0]
    } else {
        row[1]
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
    /// The conventions used (docs/CONVENTIONS.md).
    pub conventions: Vec<String>,
    /// The twelve configurations.
    pub configs: Vec<ConfigResult>,
    /// Table 4.
    pub reductions: Vec<ReductionRow>,
}

fn base_file(quick: bool) -> CliResult<ScenarioFile> {
    let mut f = load_str("scenarios/paper-circle.toml", PAPER)
        .map_err(|e| CliError::Run(format!("the shipped paper scenario: {e}")))?;
    // Each controller's own defaults: (g1, g2) or (A, B = D), both in [0.1, 100].
    f.tune.params.clear();
    if quick {
        f.scenario.horizon = 4.0;
        f.tune.swarm.swarm_size = Some(8);
        f.tune.swarm.max_iterations = Some(10);
    }
    Ok(f)
}

/// The conventions this reproduction uses, in words (docs/CONVENTIONS.md).
pub fn conventions(f: &ScenarioFile) -> Vec<String> {
    let t = &f.tune;
    vec![
        "Errata of docs/CONVENTIONS.md applied (eq. 1 S(q), eq. 4, eq. 8 with v', eq. 20 B_0sigma and sigma*, sat, eq. 15's second branch, eq. 27 circle of radius 4 m).".into(),
        "Dynamic controller: computed torque on eq. 8 with a first-order velocity loop, K_v = K_w = 50 1/s (convention 1); the kinematic plant is ideal (v = v_c, w = w_c).".into(),
        format!("Integration: RK4, dt = {} s, horizon {} s; commands and torques held over each step (convention 2).", f.scenario.dt, f.scenario.horizon),
        "Eq. 15 uses v_i = max(|v|, 0.1 m/s); asin argument outside [-1, 1] falls back to the line of sight; a target faster along the bearing gives the constant-bearing course (convention 3).".into(),
        "theta_TVR blends to theta_r within 0.05 m of the target; theta_TR has no blend (convention 4).".into(),
        "Controllers are fed the reference's w_d, as the paper.".into(),
        "J = integral of t (x_e^2 + y_e^2 + theta_e^2) dt by the trapezoidal rule; tuned on the control error (each heading's own theta_e), as the paper's J; the tracking error (theta_e = theta_r - theta) is reported beside it (convention 5).".into(),
        "Convergence: the first time after which |x_e|, |y_e| <= 0.05 m and |theta_e| <= 0.05 rad hold to the horizon (convention 6); reported on both errors.".into(),
        "Energy: integral (T_R^2 + T_L^2) dt and integral (|T_R w_R| + |T_L w_L|) dt; oscillation: total variation of v_c and w_c (convention 7). On the ideal plant the torques are those eq. 8 needs for each command step.".into(),
        format!(
            "PSO: MATLAB particleswarm semantics (convention 8), swarm {}, stall window {} at tolerance {:e}, at most {} iterations, bounds [{}, {}], seed {}; the inertia rule runs after every iteration (see the tune module); a run with |v_c| > {} m/s or |w_c| > {} rad/s, or a non-finite state, costs {:e}.",
            t.swarm.swarm_size_for(2),
            t.swarm.max_stall_iterations,
            t.swarm.function_tolerance,
            t.swarm.max_iterations_for(2),
            paper::GAIN_BOUNDS[0],
            paper::GAIN_BOUNDS[1],
            t.seed,
            t.command_bound.v,
            t.command_bound.w,
            t.penalty
        ),
        "FOSMC: Table 2 (phi = 0.5, lambda = (1, 6, 1)) with the singularity guard |lambda_2 x_e + lambda_3| >= 0.05; backstepping: Table 2 (k = (2, 6, 6)), V_x advanced exactly over each step.".into(),
    ]
}

/// One configuration: tuned, then run with our gains and with the paper's.
fn reproduce_one(
    file: &ScenarioFile,
    plant: PlantKind,
    kind: ControllerKind,
    heading: HeadingKind,
) -> CliResult<(ConfigResult, TraceTable)> {
    let paper = paper_row(kind, heading);
    let mut at_paper: Scenario<f64> = file.scenario.clone();
    at_paper.plant_kind = plant;
    at_paper.controller = Controller::paper_tuned(kind, heading);
    at_paper.strategy = file.strategy(heading);
    let obj = file.objective(&at_paper)?;
    let hidden = indicatif::ProgressBar::hidden();
    let cancel = AtomicBool::new(false);
    let tuned = tune_scenario(
        file,
        &at_paper,
        &obj,
        Start::Seed(file.tune.seed),
        &cancel,
        &hidden,
        &mut |_, _, _, _| Ok(()),
    )?;
    let (ours, trace) = run_traced(&tuned.scenario, file.trace_decimation)?;
    let (theirs, _) = run_traced(&at_paper, file.trace_decimation)?;
    let with_our_gains = RunSummary::new(&file.title(), &tuned.scenario, &ours.metrics);
    let with_paper_gains = RunSummary::new(&file.title(), &at_paper, &theirs.metrics);
    let c = &tuned.scenario.controller;
    let result = ConfigResult {
        plant: plant_name(plant).into(),
        controller: kind.name().into(),
        heading: heading.symbol().into(),
        paper,
        tuned: TuneOutcome {
            gains: c
                .default_tuned()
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
    };
    Ok((result, TraceTable::from_trace(&trace)))
}

fn plant_name(p: PlantKind) -> &'static str {
    match p {
        PlantKind::Dynamic => "dynamic",
        PlantKind::Kinematic => "kinematic",
    }
}

fn reductions(configs: &[ConfigResult]) -> Vec<ReductionRow> {
    let find = |p: &str, c: ControllerKind, h: HeadingKind| {
        configs.iter().find(|r| r.plant == p && r.controller == c.name() && r.heading == h.symbol())
    };
    let mut out = Vec::new();
    for plant in ["dynamic", "kinematic"] {
        for c in [ControllerKind::SlidingMode, ControllerKind::Backstepping] {
            for versus in [HeadingKind::Reference, HeadingKind::LineOfSight] {
                let (Some(o), Some(t)) = (find(plant, c, HeadingKind::Intercept), find(plant, c, versus))
                else {
                    continue;
                };
                out.push(ReductionRow {
                    plant: plant.into(),
                    controller: c.name().into(),
                    versus: versus.symbol().into(),
                    paper_pct: paper_reduction(c, versus),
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
    out
}

/// The command.
pub fn run(out: &Path, quick: bool, quiet: bool) -> CliResult<()> {
    let file = base_file(quick)?;
    let dir = OutDir::prepare(out)?;
    std::fs::create_dir_all(dir.path("figures")).map_err(|e| CliError::io(out, e))?;
    let mut configs = Vec::new();
    let mut traces: Traces = BTreeMap::new();
    let bar = progress_bar(12, quiet, "reproducing");
    for plant in [PlantKind::Dynamic, PlantKind::Kinematic] {
        for kind in [ControllerKind::SlidingMode, ControllerKind::Backstepping] {
            for heading in HeadingKind::ALL {
                let (config, table) = reproduce_one(&file, plant, kind, heading)?;
                traces.insert((plant_name(plant).into(), kind.name().into(), heading.symbol().into()), table);
                configs.push(config);
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    let reductions = reductions(&configs);
    let results = Results {
        command: format!("waylay reproduce{} --out {}", if quick { " --quick" } else { "" }, out.display()),
        quick,
        horizon_s: file.scenario.horizon,
        swarm_size: file.tune.swarm.swarm_size_for(2),
        seed: file.tune.seed,
        conventions: conventions(&file),
        configs,
        reductions,
    };
    write_figures(&dir.path(""), &results, &traces)?;
    write_json(&dir.path("results.json"), &results)?;
    write_atomic(&dir.path("REPORT.md"), report::render(&results).as_bytes())?;
    dir.commit()?;
    if !quiet {
        say!("wrote {}", out.join("REPORT.md").display());
        say!("wrote {}", out.join("results.json").display());
        say!("wrote {} figures in {}", 10, out.join("figures").display());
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
    HeadingKind::ALL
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
