//! `waylay sweep FILE`: a robustness campaign from the scenario's `[sweep]` section.

use crate::commands::tune::progress_bar;
use crate::convert::{controller, load, reference, strategy, Check};
use crate::error::{CliError, CliResult};
use crate::output::{ensure_dir, write_atomic, write_json};
use crate::plots::{box_figure, start_map_figure};
use crate::schema::{ControllerSection, SweepModeName, SweepSection};
use crate::table::{markdown, num};
use serde::Serialize;
use std::path::Path;
use waylay_core::sweep::{
    run_campaign_with_progress, summarize, Distribution, Range, RunRow, SweepMode, SweepSpec, DIMENSIONS,
};

/// The most runs a campaign may ask for.
pub const MAX_RUNS: usize = 1_000_000;

fn range(c: &Check<'_>, key: &str, r: Option<[f64; 2]>, positive: bool) -> CliResult<Option<Range>> {
    let Some([lo, hi]) = r else { return Ok(None) };
    let path = format!("sweep.{key}");
    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
        return Err(c.fail(&path, format!("[{lo}, {hi}]"), "[min, max] with finite min <= max").into());
    }
    if positive && lo <= 0.0 {
        return Err(c.fail(&path, format!("[{lo}, {hi}]"), "values > 0").into());
    }
    if !positive && key.starts_with("noise") && lo < 0.0 {
        return Err(c.fail(&path, format!("[{lo}, {hi}]"), "standard deviations >= 0").into());
    }
    Ok(Some(Range::new(lo, hi)))
}

fn spec_of(c: &Check<'_>, s: &SweepSection) -> CliResult<SweepSpec> {
    Ok(SweepSpec {
        mode: match s.mode {
            SweepModeName::MonteCarlo => SweepMode::MonteCarlo,
            SweepModeName::Grid => SweepMode::Grid,
        },
        cases: s.cases,
        grid_points: s.grid_points,
        seed: s.seed,
        start_x: range(c, "start_x", s.start_x, false)?,
        start_y: range(c, "start_y", s.start_y, false)?,
        start_heading: range(c, "start_heading", s.start_heading, false)?,
        speed_ratio: range(c, "speed_ratio", s.speed_ratio, true)?,
        mass_scale: range(c, "mass_scale", s.mass_scale, true)?,
        inertia_scale: range(c, "inertia_scale", s.inertia_scale, true)?,
        wheel_radius_scale: range(c, "wheel_radius_scale", s.wheel_radius_scale, true)?,
        noise_position: range(c, "noise_position_std", s.noise_position_std, false)?,
        noise_heading: range(c, "noise_heading_std", s.noise_heading_std, false)?,
        torque_limit: range(c, "torque_limit", s.torque_limit, true)?,
    })
}

#[derive(Serialize)]
struct DistributionJson {
    median: Option<f64>,
    p90: Option<f64>,
    worst: Option<f64>,
    count: usize,
}

impl From<&Distribution> for DistributionJson {
    fn from(d: &Distribution) -> Self {
        Self { median: d.median, p90: d.p90, worst: d.worst, count: d.count }
    }
}

#[derive(Serialize)]
struct GroupJson {
    controller: String,
    strategy: String,
    runs: usize,
    failed: usize,
    converged_share: f64,
    convergence_s: DistributionJson,
    itse_tracking: DistributionJson,
    energy_j: DistributionJson,
}

#[derive(Serialize)]
struct LossJson {
    case: usize,
    controller: String,
    versus: String,
    itse_intercept: Option<f64>,
    itse_versus: f64,
}

#[derive(Serialize)]
struct SummaryJson {
    scenario: String,
    cases: usize,
    runs: usize,
    groups: Vec<GroupJson>,
    interception_losses: usize,
    losses: Vec<LossJson>,
}

fn csv(rows: &[RunRow]) -> String {
    let mut s = format!(
        "case,reference,controller,strategy,{},itse_tracking,convergence_s,energy_j,failure\n",
        DIMENSIONS.join(",")
    );
    for r in rows {
        let f = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
        let dims: Vec<String> = r.case.values.iter().map(|v| f(*v)).collect();
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            r.case.index,
            r.case.reference,
            r.controller,
            r.strategy,
            dims.join(","),
            f(r.itse),
            f(r.convergence),
            f(r.energy),
            r.failure.as_deref().unwrap_or("").replace(',', ";")
        ));
    }
    s
}

/// The command.
pub fn run(file: &Path, out: Option<&Path>, json: bool, quiet: bool) -> CliResult<()> {
    let loaded = load(file)?;
    let c = Check { path: &loaded.path, src: &loaded.source };
    let Some(section) = loaded.file.sweep.clone() else {
        return Err(loaded
            .error("sweep", "the scenario has no [sweep] section; see scenarios/sweep-paper-circle.toml"));
    };
    let spec = spec_of(&c, &section)?;
    let mut refs = Vec::new();
    for (i, r) in section.references.iter().enumerate() {
        let path = format!("sweep.references[{i}]");
        let built = reference(&c, r, loaded.scenario.horizon, loaded.scenario.dt)
            .map_err(|e| loaded.error(&path, e.message))?;
        refs.push(built);
    }
    if section.strategies.is_empty() {
        return Err(loaded.error("sweep.strategies", "[] is not accepted: expected at least one strategy"));
    }
    let mut configs = Vec::new();
    for (i, kind) in section.controllers.iter().enumerate() {
        let sec = if loaded.file.controller.kind() == kind {
            loaded.file.controller.clone()
        } else {
            ControllerSection::defaults_of(kind).ok_or_else(|| {
                loaded.error(
                    &format!("sweep.controllers[{i}]"),
                    format!("\"{kind}\" is not accepted: expected sliding_mode, backstepping or kanayama"),
                )
            })?
        };
        let ctrl = controller(&loaded.path, &loaded.source, &sec)?;
        for s in &section.strategies {
            configs.push((strategy(&loaded.file.heading, *s), ctrl));
        }
    }
    if configs.is_empty() {
        return Err(loaded.error("sweep.controllers", "[] is not accepted: expected at least one controller"));
    }
    let cases = match spec.mode {
        SweepMode::MonteCarlo => spec.cases,
        SweepMode::Grid => {
            let varied = [
                spec.start_x,
                spec.start_y,
                spec.start_heading,
                spec.speed_ratio,
                spec.mass_scale,
                spec.inertia_scale,
                spec.wheel_radius_scale,
                spec.noise_position,
                spec.noise_heading,
                spec.torque_limit,
            ]
            .iter()
            .filter(|r| r.is_some())
            .count();
            spec.grid_points.max(1).saturating_pow(varied as u32).saturating_mul(refs.len().max(1))
        }
    };
    let runs = cases.saturating_mul(configs.len());
    if cases == 0 || runs > MAX_RUNS {
        let key = if spec.mode == SweepMode::Grid { "sweep.grid_points" } else { "sweep.cases" };
        return Err(loaded.error(key, format!("{cases} cases x {} configurations = {runs} runs is not accepted: expected 1 to {MAX_RUNS} runs", configs.len())));
    }
    let bar = progress_bar(cases as u64, quiet, "sweep");
    let rows = run_campaign_with_progress(&spec, &loaded.scenario, &refs, &configs, &|| bar.inc(1));
    bar.finish_and_clear();
    let (groups, losses) = summarize(&rows);
    let summary = SummaryJson {
        scenario: loaded.title(),
        cases,
        runs: rows.len(),
        groups: groups
            .iter()
            .map(|g| GroupJson {
                controller: g.controller.clone(),
                strategy: g.strategy.clone(),
                runs: g.runs,
                failed: g.failed,
                converged_share: g.converged_share,
                convergence_s: (&g.convergence).into(),
                itse_tracking: (&g.itse).into(),
                energy_j: (&g.energy).into(),
            })
            .collect(),
        interception_losses: losses.len(),
        losses: losses
            .iter()
            .map(|l| LossJson {
                case: l.case,
                controller: l.controller.clone(),
                versus: l.versus.clone(),
                itse_intercept: l.itse_intercept,
                itse_versus: l.itse_versus,
            })
            .collect(),
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&summary).map_err(CliError::run)?);
    } else {
        println!("{}: {} cases, {} runs (tracking error)\n", summary.scenario, cases, rows.len());
        let body: Vec<Vec<String>> = groups
            .iter()
            .map(|g| {
                vec![
                    g.controller.clone(),
                    g.strategy.clone(),
                    format!("{:.1} %", 100.0 * g.converged_share),
                    g.failed.to_string(),
                    num(g.convergence.median, 3),
                    num(g.convergence.p90, 3),
                    num(g.convergence.worst, 3),
                    num(g.itse.median, 4),
                    num(g.itse.p90, 4),
                    num(g.itse.worst, 4),
                    num(g.energy.median, 0),
                    num(g.energy.p90, 0),
                    num(g.energy.worst, 0),
                ]
            })
            .collect();
        print!(
            "{}",
            markdown(
                &[
                    "controller",
                    "heading",
                    "converged",
                    "failed",
                    "conv. median (s)",
                    "conv. p90",
                    "conv. worst",
                    "ITSE median",
                    "ITSE p90",
                    "ITSE worst",
                    "energy median (J)",
                    "energy p90",
                    "energy worst"
                ],
                &body
            )
        );
        println!(
            "\ncases where the interception heading has a higher ITSE than a classical one: {}",
            losses.len()
        );
        for c in &section.controllers {
            for v in ["reference", "line_of_sight"] {
                let n = losses.iter().filter(|l| &l.controller == c && l.versus == v).count();
                println!("  {c}: worse than {v} in {n} of {cases} cases");
            }
        }
    }
    if let Some(dir) = out {
        ensure_dir(dir)?;
        write_atomic(&dir.join("runs.csv"), csv(&rows).as_bytes())?;
        write_json(&dir.join("summary.json"), &summary)?;
        let label = |r: &RunRow| format!("{} {}", r.controller, r.strategy);
        let mut labels: Vec<String> = Vec::new();
        for r in &rows {
            if !labels.contains(&label(r)) {
                labels.push(label(r));
            }
        }
        let series = |f: &dyn Fn(&RunRow) -> Option<f64>| -> Vec<(String, Vec<f64>)> {
            labels
                .iter()
                .map(|l| (l.clone(), rows.iter().filter(|r| &label(r) == l).filter_map(f).collect()))
                .collect()
        };
        box_figure(
            &dir.join("convergence-box.svg"),
            &format!("{}: convergence time (s), converged runs", summary.scenario),
            &series(&|r| r.convergence),
        )?;
        box_figure(
            &dir.join("itse-box.svg"),
            &format!("{}: ITSE (tracking)", summary.scenario),
            &series(&|r| r.itse),
        )?;
        box_figure(
            &dir.join("energy-box.svg"),
            &format!("{}: mechanical energy (J)", summary.scenario),
            &series(&|r| r.energy),
        )?;
        let mut written =
            vec!["runs.csv", "summary.json", "convergence-box.svg", "itse-box.svg", "energy-box.svg"]
                .into_iter()
                .map(String::from)
                .collect::<Vec<_>>();
        if spec.start_x.is_some() || spec.start_y.is_some() {
            for ctrl in &section.controllers {
                for s in &section.strategies {
                    let pts: Vec<(f64, f64, Option<f64>)> = rows
                        .iter()
                        .filter(|r| r.controller == ctrl && r.strategy == s.name())
                        .map(|r| (r.start.x, r.start.y, r.convergence))
                        .collect();
                    let name = format!("map-{ctrl}-{}.svg", s.name());
                    let title = format!(
                        "{}: convergence time over the start, {ctrl}, {}",
                        summary.scenario,
                        s.symbol()
                    );
                    start_map_figure(&dir.join(&name), &title, &pts, loaded.scenario.horizon)?;
                    written.push(crate::plots::figure_file(&name));
                }
            }
        }
        if !json {
            for w in written {
                println!("wrote {}", dir.join(w).display());
            }
        }
    }
    Ok(())
}
