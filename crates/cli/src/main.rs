//! `waylay`: simulate, tune and compare interception and tracking controllers of a
//! differential-drive robot, from TOML scenarios.

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;
use waylay_cli::commands::{compare, inspect, landscape, plot, simulate, sweep, tune};
use waylay_cli::error::{CliError, CliResult};
use waylay_cli::invocation::{Globals, Invocation};
use waylay_cli::reproduce;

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
    Simulate(simulate::SimulateArgs),
    /// Tunes the controller's gains with the particle swarm of the scenario's `[tune]` section.
    ///
    /// Example: waylay tune scenarios/paper-circle.toml --out runs/tuned --checkpoint tune.json
    Tune(tune::TuneArgs),
    /// Every heading strategy against every controller, as the paper's Tables 3-6.
    ///
    /// Example: waylay compare scenarios/paper-circle.toml --tune --out runs/compare
    Compare(compare::CompareArgs),
    /// Checks a scenario and prints it with every default filled in.
    ///
    /// Example: waylay validate scenarios/lemniscate.toml
    Validate(inspect::ValidateArgs),
    /// Prints a commented scenario to start from.
    ///
    /// Example: waylay example > my-scenario.toml
    Example(inspect::ExampleArgs),
    /// The paper's six tunings on both plants, side by side with its Tables 3-6, and Figs. 7-14.
    ///
    /// Example: waylay reproduce --out reproduction/
    Reproduce(reproduce::ReproduceArgs),
    /// A robustness campaign from the scenario's `[sweep]` section: every strategy and controller
    /// named, over sampled starts, references, speed ratios, plant mismatch, noise and torque limits.
    ///
    /// Example: waylay sweep scenarios/sweep-paper-circle.toml --out runs/sweep
    Sweep(sweep::SweepArgs),
    /// Joins the parts that `sweep FILE --shard K/N --out PART` wrote (all N of them) into what
    /// `sweep FILE` prints and writes, byte for byte.
    ///
    /// Example: waylay merge scenarios/sweep-paper-circle.toml runs/part-0 runs/part-1 --out runs/sweep
    Merge(sweep::MergeArgs),
    /// The cost over a grid of the two tuned parameters, with the swarm's path over it.
    ///
    /// Example: waylay landscape scenarios/paper-circle.toml --grid 200x200 --out runs/landscape
    Landscape(landscape::LandscapeArgs),
    /// Redraws the figures of a saved trace.
    ///
    /// Example: waylay plot runs/circle/trace.csv --out runs/circle/figures
    Plot(plot::PlotArgs),
}

/// A positive, finite number of steps (`--max-work`).
fn max_work(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("{text:?} is not accepted: expected a finite number of steps > 0, as 1e12")),
    }
}

impl Command {
    /// Whether the command runs in parallel, so that `--threads` starts its worker pool.
    fn parallel(&self) -> bool {
        matches!(
            self,
            Command::Tune(_)
                | Command::Compare(compare::CompareArgs { tune: true, .. })
                | Command::Reproduce(_)
                | Command::Sweep(_)
                | Command::Landscape(_)
        )
    }
}

fn run(cli: Cli) -> CliResult<()> {
    let globals = Globals {
        threads: cli.threads,
        parallel: cli.command.parallel(),
        max_work: cli.max_work,
        sets: cli.sets,
        png: cli.png,
    };
    let inv = Invocation::new(globals)?;
    match &cli.command {
        Command::Simulate(args) => simulate::run(&inv, args),
        Command::Tune(args) => tune::run(&inv, args),
        Command::Compare(args) => compare::run(&inv, args),
        Command::Validate(args) => inspect::validate(&inv, args),
        Command::Example(args) => inspect::example(&inv, args),
        Command::Reproduce(args) => reproduce::run(&inv, args),
        Command::Sweep(args) => sweep::run(&inv, args),
        Command::Merge(args) => sweep::merge(&inv, args),
        Command::Plot(args) => plot::run(&inv, args),
        Command::Landscape(args) => landscape::run(&inv, args),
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
