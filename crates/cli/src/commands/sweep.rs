//! `waylay sweep FILE`: a robustness campaign from the scenario's `[sweep]` section (read and
//! validated with the rest of the file by `waylay-scenario`).

use crate::error::{CliError, CliResult};
use crate::export::figures::{box_figure, start_map_figure, Format};
use crate::export::table::{applicable, markdown, num, robot_matters, significant};
use crate::export::{json, runs};
use crate::invocation::Invocation;
use crate::output::OutDir;
use crate::runner::progress_bar;
use crate::say;
use serde::Serialize;
use std::path::{Path, PathBuf};
use waylay_core::sweep::{
    head_to_head, run_cases, summarize, Dimension, Distribution, GroupSummary, HeadToHead, Loss, RunRow,
    Shard,
};
use waylay_scenario::{ScenarioFile, SweepSettings};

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
    worst_robot: WorstJson,
}

/// The largest of the robot's true peaks over a group's finished runs.
#[derive(Serialize)]
struct WorstJson {
    torque_nm: Option<f64>,
    wheel_speed_radps: f64,
    speed_mps: f64,
    turn_rate_radps: f64,
    accel_mps2: f64,
    angular_accel_radps2: f64,
}

impl From<&GroupSummary> for WorstJson {
    fn from(g: &GroupSummary) -> Self {
        let p = &g.worst_peaks;
        Self {
            torque_nm: g.worst_torque,
            wheel_speed_radps: p.wheel_speed,
            speed_mps: p.v,
            turn_rate_radps: p.w,
            accel_mps2: p.accel,
            angular_accel_radps2: p.alpha,
        }
    }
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
struct HeadToHeadJson {
    controller: String,
    versus: String,
    cases: usize,
    higher_itse: usize,
    later_convergence: usize,
}

#[derive(Serialize)]
struct SummaryJson {
    scenario: String,
    cases: usize,
    runs: usize,
    groups: Vec<GroupJson>,
    interception_losses: usize,
    losses: Vec<LossJson>,
    head_to_head: Vec<HeadToHeadJson>,
}

fn summary_of(
    file: &ScenarioFile,
    cases: usize,
    rows: &[RunRow],
    groups: &[GroupSummary],
    losses: &[Loss],
    pairs: &[HeadToHead],
) -> SummaryJson {
    SummaryJson {
        scenario: file.title(),
        cases,
        runs: rows.len(),
        groups: groups
            .iter()
            .map(|g| GroupJson {
                controller: g.controller.name().into(),
                strategy: g.strategy.name().into(),
                runs: g.runs,
                failed: g.failed,
                converged_share: g.converged_share,
                convergence_s: (&g.convergence).into(),
                itse_tracking: (&g.itse).into(),
                energy_j: (&g.energy).into(),
                worst_robot: g.into(),
            })
            .collect(),
        interception_losses: losses.len(),
        losses: losses
            .iter()
            .map(|l| LossJson {
                case: l.case,
                controller: l.controller.name().into(),
                versus: l.versus.name().into(),
                itse_intercept: l.itse_intercept,
                itse_versus: l.itse_versus,
            })
            .collect(),
        head_to_head: pairs
            .iter()
            .map(|h| HeadToHeadJson {
                controller: h.controller.name().into(),
                versus: h.versus.name().into(),
                cases: h.cases,
                higher_itse: h.higher_itse,
                later_convergence: h.later_convergence,
            })
            .collect(),
    }
}

fn print_table(
    s: &SummaryJson,
    groups: &[GroupSummary],
    losses: &[Loss],
    pairs: &[HeadToHead],
    robot: bool,
) -> CliResult<()> {
    say!("{}: {} cases, {} runs (tracking error)\n", s.scenario, s.cases, s.runs);
    let body: Vec<Vec<String>> = groups
        .iter()
        .map(|g| {
            vec![
                g.controller.name().into(),
                g.strategy.name().into(),
                format!("{:.1} %", 100.0 * g.converged_share),
                g.failed.to_string(),
                num(g.convergence.median, 3),
                num(g.convergence.p90, 3),
                num(g.convergence.worst, 3),
                num(g.itse.median, 4),
                num(g.itse.p90, 4),
                num(g.itse.worst, 4),
                energy(g, g.energy.median),
                energy(g, g.energy.p90),
                energy(g, g.energy.worst),
            ]
        })
        .collect();
    let headers = [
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
        "energy worst",
    ];
    crate::output::say(&markdown(&headers, &body))?;
    if robot {
        print_worst(groups)?;
    }
    print_head_to_head(pairs, losses.len())
}

/// An energy of a group: `n/a` when its finished runs have no torques, `-` when none finished.
fn energy(g: &GroupSummary, v: Option<f64>) -> String {
    if g.energy.count == 0 && g.runs > g.failed {
        "n/a".into()
    } else {
        significant(v)
    }
}

/// The largest of the robot's true peaks over each group's finished runs.
fn print_worst(groups: &[GroupSummary]) -> CliResult<()> {
    say!("\nthe robot's own state, the worst case of each pair:\n");
    let body: Vec<Vec<String>> = groups
        .iter()
        .map(|g| {
            let p = &g.worst_peaks;
            vec![
                g.controller.name().into(),
                g.strategy.name().into(),
                applicable(g.worst_torque, 2),
                num(Some(p.wheel_speed), 2),
                num(Some(p.v), 3),
                num(Some(p.w), 3),
                num(Some(p.accel), 2),
                num(Some(p.alpha), 2),
            ]
        })
        .collect();
    let headers = [
        "controller",
        "heading",
        "peak T (N m)",
        "peak wheel (rad/s)",
        "peak v (m/s)",
        "peak w (rad/s)",
        "peak v' (m/s^2)",
        "peak w' (rad/s^2)",
    ];
    crate::output::say(&markdown(&headers, &body))
}

/// The interception heading against each classical heading swept with it, ITSE and convergence
/// counted apart; the ITSE column adds up to the total printed under it.
fn print_head_to_head(pairs: &[HeadToHead], losses: usize) -> CliResult<()> {
    if pairs.is_empty() {
        say!("\nno classical heading was swept beside the interception heading: nothing to compare");
        return Ok(());
    }
    say!("\nthe interception heading against each classical heading swept, case by case:\n");
    let body: Vec<Vec<String>> = pairs
        .iter()
        .map(|h| {
            vec![
                h.controller.name().into(),
                h.versus.name().into(),
                format!("{} of {}", h.higher_itse, h.cases),
                format!("{} of {}", h.later_convergence, h.cases),
            ]
        })
        .collect();
    let headers = ["controller", "versus", "higher ITSE", "converged later or not at all"];
    crate::output::say(&markdown(&headers, &body))?;
    say!("comparisons where the interception heading has the higher ITSE: {losses} (the column's sum)");
    Ok(())
}

fn write_all(
    dir: &OutDir,
    format: Format,
    file: &ScenarioFile,
    sweep: &SweepSettings,
    rows: &[RunRow],
    s: &SummaryJson,
) -> CliResult<Vec<String>> {
    runs::write_runs(&dir.path("runs.csv"), rows)?;
    json::write(&dir.path("summary.json"), s)?;
    let label = |r: &RunRow| format!("{} {}", r.controller.name(), r.strategy.name());
    let mut labels: Vec<String> = Vec::new();
    for r in rows {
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
        &dir.path("convergence-box.svg"),
        format,
        &format!("{}: convergence time (s), converged runs", s.scenario),
        &series(&|r| r.convergence),
    )?;
    box_figure(
        &dir.path("itse-box.svg"),
        format,
        &format!("{}: ITSE (tracking)", s.scenario),
        &series(&|r| r.itse),
    )?;
    box_figure(
        &dir.path("energy-box.svg"),
        format,
        &format!("{}: mechanical energy (J)", s.scenario),
        &series(&|r| r.energy),
    )?;
    let mut written: Vec<String> =
        ["runs.csv", "summary.json", "convergence-box.svg", "itse-box.svg", "energy-box.svg"]
            .into_iter()
            .map(|n| format.file(n))
            .collect();
    let varied = |d: Dimension| sweep.spec.ranges.get(d.index()).copied().flatten().is_some();
    if varied(Dimension::StartX) || varied(Dimension::StartY) {
        written.extend(write_start_maps(dir, format, file, sweep, rows, &s.scenario)?);
    }
    Ok(written)
}

/// A map of the convergence time over the start, one per configuration of the campaign.
fn write_start_maps(
    dir: &OutDir,
    format: Format,
    file: &ScenarioFile,
    sweep: &SweepSettings,
    rows: &[RunRow],
    scenario: &str,
) -> CliResult<Vec<String>> {
    let mut written = Vec::new();
    for (strategy, controller) in &sweep.configs {
        let pts: Vec<(f64, f64, Option<f64>)> = rows
            .iter()
            .filter(|r| r.controller == controller.kind() && r.strategy == strategy.kind())
            .map(|r| (r.start.x, r.start.y, r.convergence))
            .collect();
        let name = format!("map-{}-{}.svg", controller.name(), strategy.name());
        let title = format!(
            "{scenario}: convergence time over the start, {}, {}",
            controller.name(),
            strategy.symbol()
        );
        start_map_figure(&dir.path(&name), format, &title, &pts, file.scenario.closed_loop.horizon)?;
        written.push(format.file(&name));
    }
    Ok(written)
}

/// A part `K/N` of a campaign (`--shard`): 0 <= K < N.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let parse = |t: &str| t.trim().parse::<usize>().ok();
    text.split_once('/')
        .and_then(|(k, n)| Shard::new(parse(k)?, parse(n)?))
        .filter(|s| s.count() <= MAX_SHARDS)
        .ok_or_else(|| {
            format!("{text:?} is not accepted: expected K/N with 0 <= K < N <= {MAX_SHARDS}, as 0/4")
        })
}

/// The most parts a campaign is split into.
pub const MAX_SHARDS: usize = 100_000;

/// The file a part's folder holds beside its runs.csv: which part of which campaign it is.
const SHARD_FILE: &str = "shard.json";

/// What `shard.json` says.
#[derive(Serialize, serde::Deserialize, PartialEq, Debug)]
#[serde(deny_unknown_fields)]
struct ShardJson {
    /// The campaign's fingerprint: its scenario, cases and pairs, as validated.
    campaign: String,
    /// `K/N`.
    shard: String,
    /// The first case and one past the last.
    cases: [usize; 2],
}

/// The fingerprint of what a campaign computes (a comment or a reordered key does not change it).
fn campaign_fingerprint(file: &ScenarioFile, sweep: &SweepSettings) -> String {
    use std::fmt::Write;
    let mut h = waylay_core::tune::digest::Hasher::default();
    let _ = write!(h, "{:?}{:?}{:?}{:?}", file.scenario, sweep.spec, sweep.references, sweep.configs);
    h.finish()
}

/// The file's `[sweep]`, or the error that it has none.
pub fn sweep_of(file: &ScenarioFile) -> CliResult<SweepSettings> {
    file.sweep.clone().ok_or_else(|| {
        file.error("sweep", "the scenario has no [sweep] section; see scenarios/sweep-paper-circle.toml")
            .into()
    })
}

/// `waylay sweep`'s own arguments.
#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// The scenario file with a `[sweep]` section.
    pub file: PathBuf,
    /// Write runs.csv, summary.json, box plots and start maps here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Run only part K of N (0 <= K < N) of the campaign's cases and write its runs.csv and
    /// shard.json to --out, for `waylay merge` to join (a Slurm array, a Kubernetes indexed job).
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
}

/// `waylay merge`'s own arguments.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// The scenario file the parts were run from.
    pub file: PathBuf,
    /// The parts' folders.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Write runs.csv, summary.json, box plots and start maps here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// The command: the whole campaign, or with `--shard` one part of it, written to `--out` for
/// `merge` (which then writes what the whole campaign would have).
pub fn run(inv: &Invocation, args: &SweepArgs) -> CliResult<()> {
    let (path, json_out, quiet, format, shard) =
        (args.file.as_path(), args.json, args.quiet, inv.format(), args.shard);
    let file = inv.load(path)?;
    let sweep = sweep_of(&file)?;
    if shard.is_some() && args.out.is_none() {
        return Err(CliError::Input(
            "--shard needs --out: the part's runs.csv is what `waylay merge` joins".into(),
        ));
    }
    let dir = inv.output(args.out.as_deref(), [(path, "the scenario")])?.prepare()?;
    let all = sweep.spec.cases(sweep.references.len());
    let range = shard.map_or(0..all.len(), |s| s.range(all.len()));
    let cases = all.get(range.clone()).unwrap_or_default();
    check_work(&file, &sweep, cases.len())?;
    let bar = progress_bar(cases.len() as u64, quiet, "sweep");
    let rows = run_cases(cases, &file.scenario, &sweep.references, &sweep.configs, &|| bar.inc(1), None);
    bar.finish_and_clear();
    match (shard, dir) {
        (Some(s), Some(dir)) => write_shard(dir, &file, &sweep, s, range, &rows, json_out),
        (_, dir) => report(&file, &sweep, all.len(), &rows, dir, json_out, format),
    }
}

/// Refuses a campaign beyond the work limit.
fn check_work(file: &ScenarioFile, sweep: &SweepSettings, cases: usize) -> CliResult<()> {
    let per_case: f64 = sweep
        .configs
        .iter()
        .map(|(strategy, controller)| {
            let mut s = file.scenario.clone();
            (s.closed_loop.strategy, s.closed_loop.controller) = (*strategy, *controller);
            waylay_core::sim::run_work(&s)
        })
        .sum();
    crate::work::check("this campaign", cases as f64, "cases", per_case)
}

/// A part's folder: its runs.csv and shard.json.
fn write_shard(
    dir: OutDir,
    file: &ScenarioFile,
    sweep: &SweepSettings,
    shard: Shard,
    range: core::ops::Range<usize>,
    rows: &[RunRow],
    json_out: bool,
) -> CliResult<()> {
    runs::write_runs(&dir.path("runs.csv"), rows)?;
    let manifest = ShardJson {
        campaign: campaign_fingerprint(file, sweep),
        shard: format!("{}/{}", shard.index(), shard.count()),
        cases: [range.start, range.end],
    };
    json::write(&dir.path(SHARD_FILE), &manifest)?;
    let target = dir.target().to_path_buf();
    dir.commit()?;
    if json_out {
        say!("{}", json::to_text(&manifest)?);
    } else {
        say!(
            "part {} of {}: cases {} to {} of {}, {} runs",
            shard.index(),
            shard.count(),
            range.start,
            range.end.saturating_sub(1),
            sweep.spec.case_count(sweep.references.len()),
            rows.len()
        );
        say!("wrote {}", target.join("runs.csv").display());
        say!("wrote {}", target.join(SHARD_FILE).display());
    }
    Ok(())
}

/// The campaign's `summary.json` (as `sweep --json` prints it) from its rows.
pub fn summary_json(file: &ScenarioFile, cases: usize, rows: &[RunRow]) -> CliResult<String> {
    let (groups, losses) = summarize(rows);
    let pairs = head_to_head(rows);
    json::to_text(&summary_of(file, cases, rows, &groups, &losses, &pairs))
}

/// What the whole campaign prints and writes, from its rows.
fn report(
    file: &ScenarioFile,
    sweep: &SweepSettings,
    cases: usize,
    rows: &[RunRow],
    dir: Option<OutDir>,
    json_out: bool,
    format: Format,
) -> CliResult<()> {
    let (groups, losses) = summarize(rows);
    let pairs = head_to_head(rows);
    let summary = summary_of(file, cases, rows, &groups, &losses, &pairs);
    if json_out {
        say!("{}", json::to_text(&summary)?);
    } else {
        print_table(&summary, &groups, &losses, &pairs, robot_matters(&file.scenario))?;
    }
    if let Some(dir) = dir {
        let written = write_all(&dir, format, file, sweep, rows, &summary)?;
        let target = dir.target().to_path_buf();
        dir.commit()?;
        if !json_out {
            for w in written {
                say!("wrote {}", target.join(w).display());
            }
        }
    }
    Ok(())
}

/// The largest part file read (bytes): runs.csv of a part, or its shard.json.
const MAX_PART_BYTES: u64 = 1 << 30;

/// `waylay merge FILE PART...`: the parts that `sweep FILE --shard K/N --out PART` wrote, all N
/// of one campaign, joined into what `sweep FILE` prints and writes.
pub fn merge(inv: &Invocation, args: &MergeArgs) -> CliResult<()> {
    let (path, parts, json_out, format) =
        (args.file.as_path(), args.parts.as_slice(), args.json, inv.format());
    let file = inv.load(path)?;
    let sweep = sweep_of(&file)?;
    let inputs = [(path, "the scenario")].into_iter().chain(parts.iter().map(|p| (p.as_path(), "a part")));
    let output = inv.output(args.out.as_deref(), inputs)?;
    let fingerprint = campaign_fingerprint(&file, &sweep);
    let mut read: Vec<(Shard, [usize; 2], &Path)> = Vec::new();
    for p in parts {
        let (shard, cases) = read_manifest(p, &fingerprint, &file)?;
        read.push((shard, cases, p));
    }
    let count = read.first().map_or(0, |(s, _, _)| s.count());
    read.sort_by_key(|(s, _, _)| s.index());
    let indices: Vec<usize> = read.iter().map(|(s, _, _)| s.index()).collect();
    if read.iter().any(|(s, _, _)| s.count() != count) || indices != (0..count).collect::<Vec<_>>() {
        return Err(CliError::Input(format!(
            "the parts are {}: merge needs each part 0/N to {}/N of one split exactly once",
            read.iter()
                .map(|(s, _, p)| format!("{}/{} ({})", s.index(), s.count(), p.display()))
                .collect::<Vec<_>>()
                .join(", "),
            count.saturating_sub(1)
        )));
    }
    let all = sweep.spec.case_count(sweep.references.len());
    let mut rows = Vec::new();
    for (shard, cases, p) in &read {
        let range = shard.range(all);
        if *cases != [range.start, range.end] {
            return Err(CliError::Input(format!(
                "{}: its shard.json's cases are not part {}/{}'s",
                p.display(),
                shard.index(),
                count
            )));
        }
        let csv_path = p.join("runs.csv");
        let text = crate::output::read_bounded(&csv_path, MAX_PART_BYTES, "part's runs")?;
        rows.extend(part_rows(&file, &sweep, *shard, &csv_path.display().to_string(), &text)?);
    }
    let dir = output.prepare()?;
    report(&file, &sweep, all, &rows, dir, json_out, format)
}

/// The rows of part `shard` of the campaign from its runs.csv `text` (`name` in messages):
/// each of the part's cases once per pair, in order, as `sweep --shard` wrote them.
pub fn part_rows(
    file: &ScenarioFile,
    sweep: &SweepSettings,
    shard: Shard,
    name: &str,
    text: &str,
) -> CliResult<Vec<RunRow>> {
    let part = runs::read_runs(name, text, file, sweep)?;
    let range = shard.range(sweep.spec.case_count(sweep.references.len()));
    let expected: Vec<usize> = range.flat_map(|c| std::iter::repeat_n(c, sweep.configs.len())).collect();
    if part.iter().map(|r| r.case.index).collect::<Vec<_>>() != expected {
        return Err(CliError::Input(format!(
            "{name}: not the runs of part {}/{} (each of its cases once per pair, in order)",
            shard.index(),
            shard.count()
        )));
    }
    Ok(part)
}

/// A part's shard.json: which part it is, checked to be of this campaign.
fn read_manifest(part: &Path, fingerprint: &str, file: &ScenarioFile) -> CliResult<(Shard, [usize; 2])> {
    let at = part.join(SHARD_FILE);
    let bad = |m: String| CliError::Input(format!("{}: {m}", at.display()));
    let text = crate::output::read_bounded(&at, MAX_PART_BYTES, "part's shard.json")?;
    let m: ShardJson = serde_json::from_str(&text)
        .map_err(|e| bad(format!("not the shard.json `waylay sweep --shard` writes: {e}")))?;
    if m.campaign != fingerprint {
        return Err(bad(format!(
            "a part of another campaign than {}'s (its scenario, cases or pairs differ); merge the parts of one campaign with the file they were run from",
            file.file
        )));
    }
    let shard = parse_shard(&m.shard).map_err(|e| bad(format!("shard {e}")))?;
    Ok((shard, m.cases))
}
