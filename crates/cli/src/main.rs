//! `waylay`: simulate, tune and compare interception and tracking controllers of a
//! differential-drive robot, from TOML scenarios.

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use waylay_cli::error::{CliError, CliResult};
use waylay_cli::export::Format;
use waylay_cli::{commands, reproduce};
use waylay_core::{ControllerKind, HeadingKind};

#[derive(Parser)]
#[command(name = "waylay", version, about = "Interception and trajectory tracking of differential-drive robots", long_about = None)]
struct Cli {
    /// Worker threads for tuning (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    /// Write figures as PNG instead of SVG (not for `reproduce`, whose report links SVGs).
    #[arg(long, global = true)]
    png: bool,
    /// The most a command may simulate, in integration steps (an MPC solve counts as 400):
    /// a job estimated above it is refused before it starts [default: 3e10].
    #[arg(long, global = true, value_parser = max_work)]
    max_work: Option<f64>,
    /// A scenario value over the file's, `KEY=VALUE` with a TOML value (repeatable):
    /// `--set simulation.control_every=100` runs the same robot at 10 Hz.
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    sets: Vec<String>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Runs one scenario and prints its metrics.
    ///
    /// Example: waylay simulate scenarios/paper-circle.toml --out runs/circle
    Simulate {
        /// The scenario file (TOML).
        file: PathBuf,
        /// Write trace.csv, summary.json and the figures (SVG) here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Record the run here as an MCAP file of ROS 2 messages (/odom, /cmd_vel, /target/odom,
        /// /tf, /reference, /interception) for Foxglove or ros2 bag.
        #[arg(long, value_name = "FILE")]
        mcap: Option<PathBuf>,
        /// Print the summary as JSON (stable keys) instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Tunes the controller's gains with the particle swarm of the scenario's `[tune]` section.
    ///
    /// Example: waylay tune scenarios/paper-circle.toml --out runs/tuned --checkpoint tune.json
    Tune {
        /// The scenario file (TOML).
        file: PathBuf,
        /// Write result.json, convergence.svg and tuned.toml (the scenario with the tuned gains) here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Seed of the swarm (overrides tune.seed).
        #[arg(long)]
        seed: Option<u64>,
        /// Save the swarm here after every iteration (and on Ctrl-C).
        #[arg(long)]
        checkpoint: Option<PathBuf>,
        /// Resume a tuning from its checkpoint; it ends exactly as the uninterrupted run.
        #[arg(long)]
        resume: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Every heading strategy against every controller, as the paper's Tables 3-6.
    ///
    /// Example: waylay compare scenarios/paper-circle.toml --tune --out runs/compare
    Compare {
        /// The scenario file (TOML).
        file: PathBuf,
        /// Tune each configuration first (with the `[tune]` section).
        #[arg(long)]
        tune: bool,
        /// Write compare.json and overlaid figures here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the comparison as JSON.
        #[arg(long)]
        json: bool,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
        /// Only these controllers, comma-separated (default: all).
        #[arg(long, value_delimiter = ',', value_parser = controller_kind)]
        controllers: Vec<ControllerKind>,
        /// Only these headings, comma-separated (default: all).
        #[arg(long, value_delimiter = ',', value_parser = heading_kind)]
        headings: Vec<HeadingKind>,
    },
    /// Checks a scenario and prints it with every default filled in.
    ///
    /// Example: waylay validate scenarios/lemniscate.toml
    Validate {
        /// The scenario file (TOML).
        file: PathBuf,
    },
    /// Prints a commented scenario to start from.
    ///
    /// Example: waylay example > my-scenario.toml
    Example {
        /// Every key of every section and kind (each controller, reference, `[tune.constraints]`,
        /// `[tune.robust]`, `[sweep]`) as Markdown: the text of docs/SCENARIO.md.
        #[arg(long)]
        all: bool,
    },
    /// The paper's six tunings on both plants, side by side with its Tables 3-6, and Figs. 7-14.
    ///
    /// Example: waylay reproduce --out reproduction/
    Reproduce {
        /// Where to write REPORT.md, results.json and figures/ (a new folder, or an earlier output).
        #[arg(long, default_value = "reproduction")]
        out: PathBuf,
        /// A smaller swarm and a 4 s horizon (for tests).
        #[arg(long)]
        quick: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// A robustness campaign from the scenario's `[sweep]` section: every strategy and controller
    /// named, over sampled starts, references, speed ratios, plant mismatch, noise and torque limits.
    ///
    /// Example: waylay sweep scenarios/sweep-paper-circle.toml --out runs/sweep
    Sweep {
        /// The scenario file with a `[sweep]` section.
        file: PathBuf,
        /// Write runs.csv, summary.json, box plots and start maps here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Run only part K of N (0 <= K < N) of the campaign's cases and write its runs.csv and
        /// shard.json to --out, for `waylay merge` to join (a Slurm array, a Kubernetes indexed job).
        #[arg(long, value_name = "K/N", value_parser = commands::sweep::parse_shard)]
        shard: Option<waylay_core::sweep::Shard>,
    },
    /// Joins the parts that `sweep FILE --shard K/N --out PART` wrote (all N of them) into what
    /// `sweep FILE` prints and writes, byte for byte.
    ///
    /// Example: waylay merge scenarios/sweep-paper-circle.toml runs/part-0 runs/part-1 --out runs/sweep
    Merge {
        /// The scenario file the parts were run from.
        file: PathBuf,
        /// The parts' folders.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Write runs.csv, summary.json, box plots and start maps here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// The cost over a grid of the two tuned parameters, with the swarm's path over it.
    ///
    /// Example: waylay landscape scenarios/paper-circle.toml --grid 200x200 --out runs/landscape
    Landscape {
        /// The scenario file (TOML); its `[tune]` section names the two parameters.
        file: PathBuf,
        /// Grid points along each parameter, NxM (each 2 to 1000).
        #[arg(long, default_value = "100x100", value_parser = commands::landscape::parse_grid)]
        grid: (usize, usize),
        /// Where to write landscape.svg, landscape.csv and landscape.json.
        #[arg(long, default_value = "landscape")]
        out: PathBuf,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Redraws the figures of a saved trace.
    ///
    /// Example: waylay plot runs/circle/trace.csv --out runs/circle/figures
    Plot {
        /// A trace.csv written by `simulate --out`.
        trace: PathBuf,
        /// Where to write the figures (default: beside the trace).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// A controller's name as in scenario files (`--controllers`).
fn controller_kind(name: &str) -> Result<ControllerKind, String> {
    ControllerKind::from_name(name)
        .ok_or_else(|| format!("{name:?} is not accepted: expected {}", ControllerKind::NAMES.join(", ")))
}

/// A heading's name as in scenario files (`--headings`).
fn heading_kind(name: &str) -> Result<HeadingKind, String> {
    HeadingKind::from_name(name)
        .ok_or_else(|| format!("{name:?} is not accepted: expected {}", HeadingKind::NAMES.join(", ")))
}

/// A positive, finite number of steps (`--max-work`).
fn max_work(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("{text:?} is not accepted: expected a finite number of steps > 0, as 1e12")),
    }
}

/// The most worker threads `--threads` accepts.
const MAX_THREADS: usize = 256;

/// Starts the worker pool of the commands that run in parallel, with `--threads` when given.
fn start_pool(threads: Option<usize>, command: &Command) -> CliResult<()> {
    let parallel = matches!(
        command,
        Command::Tune { .. }
            | Command::Compare { tune: true, .. }
            | Command::Reproduce { .. }
            | Command::Sweep { .. }
            | Command::Landscape { .. }
    );
    let Some(n) = threads.filter(|_| parallel) else { return Ok(()) };
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global()
        .map_err(|e| CliError::Run(format!("cannot start {n} threads: {e}")))
}

fn run(cli: Cli) -> CliResult<()> {
    if let Some(n) = cli.threads {
        if !(1..=MAX_THREADS).contains(&n) {
            return Err(CliError::Input(format!(
                "--threads {n} is not accepted: expected 1 to {MAX_THREADS}"
            )));
        }
    }
    start_pool(cli.threads, &cli.command)?;
    if let Some(steps) = cli.max_work {
        waylay_cli::work::set_max(steps);
    }
    waylay_cli::settings::set(cli.sets);
    let format = if cli.png { Format::Png } else { Format::Svg };
    match cli.command {
        Command::Simulate { file, out, mcap, json } => {
            commands::simulate::run(&file, out.as_deref(), mcap.as_deref(), json, format)
        }
        Command::Tune { file, out, seed, checkpoint, resume, quiet, json } => commands::tune::run(
            &file,
            &commands::tune::TuneArgs { out, seed, checkpoint, resume, quiet, json, format },
        ),
        Command::Compare { file, tune, out, json, quiet, controllers, headings } => commands::compare::run(
            &file,
            out.as_deref(),
            commands::compare::CompareArgs { tune, controllers, headings, json, quiet, format },
        ),
        Command::Validate { file } => commands::inspect::validate(&file),
        Command::Example { all } => commands::inspect::example(all),
        // The report links SVG figures: --png does not apply.
        Command::Reproduce { out, quick, quiet } => reproduce::run(&out, quick, quiet),
        Command::Sweep { file, out, json, quiet, shard } => {
            commands::sweep::run(&file, out.as_deref(), json, quiet, format, shard)
        }
        Command::Merge { file, parts, out, json } => {
            commands::sweep::merge(&file, &parts, out.as_deref(), json, format)
        }
        Command::Plot { trace, out } => commands::plot::run(&trace, out.as_deref(), format),
        Command::Landscape { file, grid, out, quiet } => {
            commands::landscape::run(&file, grid, &out, quiet, format)
        }
    }
}

/// Parses the arguments; help and version go to standard output through `waylay_cli::output::say`, so that a
/// closed pipe ends quietly and a full disk is an error, and a usage error exits with 2.
fn parse() -> Result<Cli, ExitCode> {
    use clap::error::ErrorKind;
    match Cli::try_parse() {
        Ok(cli) => Ok(cli),
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            match waylay_cli::output::say(&e.render().to_string()) {
                Ok(()) | Err(CliError::BrokenPipe) => Err(ExitCode::SUCCESS),
                Err(w) => {
                    let _ = writeln!(std::io::stderr(), "error: {w}");
                    Err(ExitCode::from(1))
                }
            }
        }
        Err(e) => {
            let _ = e.print();
            Err(ExitCode::from(2))
        }
    }
}

fn main() -> ExitCode {
    let cli = match parse() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    waylay_cli::interrupt::install();
    match run(cli) {
        Ok(()) | Err(CliError::BrokenPipe) => ExitCode::SUCCESS,
        Err(e) => {
            // A closed standard error must not turn the error into a panic.
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
