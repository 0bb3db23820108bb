//! `waylay landscape FILE --grid NxM`: the cost over a grid of the two tuned parameters, with
//! the swarm's path over it, so that the levels and cliffs the swarm meets can be seen.

use crate::error::{CliError, CliResult};
use crate::export::figures::{landscape_figure, Format, LandscapeMarks};
use crate::export::json;
use crate::invocation::Invocation;
use crate::output::{write_atomic, OutDir};
use crate::runner::progress_bar;
use crate::say;
use serde::Serialize;
use std::path::PathBuf;
use waylay_core::tune::{landscape, GainObjective, IterationInfo, Landscape, Swarm};
use waylay_scenario::ScenarioFile;

/// The most grid points a landscape may ask for.
pub const MAX_POINTS: usize = 1_000_000;

/// `NxM` (each 2 to 1000, at most [`MAX_POINTS`] in all).
/// It is `--grid`'s value parser: a bad grid is refused with the arguments, before anything runs.
pub fn parse_grid(grid: &str) -> Result<(usize, usize), String> {
    let bad =
        || format!("--grid {grid:?} is not accepted: expected NxM with N, M in [2, 1000], e.g. 200x200");
    let (a, b) = grid.split_once(['x', 'X']).ok_or_else(bad)?;
    let (nx, ny): (usize, usize) =
        (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    if !(2..=1000).contains(&nx) || !(2..=1000).contains(&ny) || nx * ny > MAX_POINTS {
        return Err(bad());
    }
    Ok((nx, ny))
}

/// `landscape.json`.
#[derive(Serialize)]
struct Summary {
    scenario: String,
    params: [String; 2],
    grid: [usize; 2],
    /// The grid's least cost and where.
    grid_best: Option<[f64; 3]>,
    /// The swarm's best point after each iteration, and its final cost.
    swarm_path: Vec<[f64; 2]>,
    swarm_best_cost: f64,
}

/// The swarm's best point after each iteration of the scenario's tuning.
fn swarm_path(file: &ScenarioFile, objective: &GainObjective) -> CliResult<(Vec<(f64, f64)>, f64)> {
    let mut swarm = Swarm::new(file.tune.swarm.clone(), objective.bounds(), file.tune.seed, objective)
        .map_err(|e| file.error("tune.swarm", e.to_string()))?;
    let point = |p: &[f64]| (p.first().copied().unwrap_or(0.0), p.get(1).copied().unwrap_or(0.0));
    let mut path = vec![point(swarm.best_position())];
    let mut record = |i: &IterationInfo<'_>| path.push(point(i.best_position));
    swarm.run_until(objective, &mut record, None, usize::MAX);
    Ok((path, swarm.best_cost()))
}

/// `waylay landscape`'s own arguments.
#[derive(clap::Args, Debug)]
pub struct LandscapeArgs {
    /// The scenario file (TOML); its `[tune]` section names the two parameters.
    pub file: PathBuf,
    /// Grid points along each parameter, NxM (each 2 to 1000).
    #[arg(long, default_value = "100x100", value_parser = parse_grid)]
    pub grid: (usize, usize),
    /// Where to write landscape.svg, landscape.csv and landscape.json.
    #[arg(long, default_value = "landscape")]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// The command.
pub fn run(inv: &Invocation, args: &LandscapeArgs) -> CliResult<()> {
    let (path, (nx, ny), out, quiet, format) =
        (args.file.as_path(), args.grid, args.out.as_path(), args.quiet, inv.format());
    let file = inv.load(path)?;
    let objective = file.objective(&file.scenario)?;
    let names: Vec<String> = objective.params().iter().map(|p| p.name.clone()).collect();
    let [a, b] = names.as_slice() else {
        return Err(file
            .error(
                "tune.params",
                format!(
                    "a landscape maps two tuned parameters; this scenario tunes {}: {}",
                    names.len(),
                    names.join(", ")
                ),
            )
            .into());
    };
    let (evaluations, per_evaluation) = crate::work::tuning(&file, &objective);
    crate::work::check("this landscape", evaluations + (nx * ny) as f64, "evaluations", per_evaluation)?;
    let dir = inv.folder(out, [(path, "the scenario")])?.prepare()?;
    let bar = progress_bar(1, quiet, "landscape");
    let (path_points, swarm_best_cost) = swarm_path(&file, &objective)?;
    let l = landscape(&objective, &objective.bounds(), &[0.0, 0.0], nx, ny);
    bar.finish_and_clear();
    write(&dir, format, &file, &l, [a, b], &path_points, swarm_best_cost)?;
    let target = dir.target().to_path_buf();
    dir.commit()?;
    for f in ["landscape.csv".to_string(), "landscape.json".to_string(), format.file("landscape.svg")] {
        say!("wrote {}", target.join(f).display());
    }
    Ok(())
}

fn write(
    dir: &OutDir,
    format: Format,
    file: &ScenarioFile,
    l: &Landscape,
    [a, b]: [&String; 2],
    path: &[(f64, f64)],
    swarm_best_cost: f64,
) -> CliResult<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([a.as_str(), b.as_str(), "cost"]).map_err(CliError::run)?;
    for (j, y) in l.ys.iter().enumerate() {
        for (i, x) in l.xs.iter().enumerate() {
            let c = l.at(i, j).map_or(String::new(), |c| format!("{c}"));
            w.write_record([format!("{x}"), format!("{y}"), c]).map_err(CliError::run)?;
        }
    }
    write_atomic(&dir.path("landscape.csv"), &w.into_inner().map_err(CliError::run)?)?;
    let summary = Summary {
        scenario: file.title(),
        params: [a.clone(), b.clone()],
        grid: [l.xs.len(), l.ys.len()],
        grid_best: l.best().map(|(x, y, c)| [x, y, c]),
        swarm_path: path.iter().map(|(x, y)| [*x, *y]).collect(),
        swarm_best_cost,
    };
    json::write(&dir.path("landscape.json"), &summary)?;
    let title = format!("{}: cost over {a} and {b}", file.title());
    let marks = LandscapeMarks { labels: [a, b], path, penalty: file.tune.penalty };
    landscape_figure(&dir.path("landscape.svg"), format, &title, l, &marks)
}
