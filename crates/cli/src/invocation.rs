//! What every command takes from the command line besides its own arguments, validated once:
//! the figures' format, the `--set` values its scenario is read with, the worker threads and
//! the work limit. A command is `run(&Invocation, &Args)`: it reads its scenario through
//! [`Invocation::load`] and checks its output folder through [`Invocation::output`].

use crate::error::{CliError, CliResult};
use crate::export::Format;
use crate::output::OutDir;
use std::path::Path;
use waylay_scenario::ScenarioFile;

/// The most worker threads `--threads` accepts.
pub const MAX_THREADS: usize = 256;

/// The global options of one `waylay` command line, validated.
#[derive(Clone, Debug)]
pub struct Invocation {
    format: Format,
    sets: Vec<String>,
}

/// The global options as clap read them.
#[derive(Clone, Debug, Default)]
pub struct Globals {
    /// `--threads`: worker threads (all cores when `None`).
    pub threads: Option<usize>,
    /// Whether the command runs in parallel, so that `--threads` starts its pool.
    pub parallel: bool,
    /// `--max-work`: the most integration steps a command may simulate.
    pub max_work: Option<f64>,
    /// `--set KEY=VALUE` values, in order.
    pub sets: Vec<String>,
    /// `--png`: figures as PNG instead of SVG.
    pub png: bool,
}

impl Invocation {
    /// Validates `globals` and applies the ones that belong to the process: the worker pool
    /// and the work limit of [`crate::work::check`] (which the Python package shares). Exit
    /// code 2 for a thread count outside 1 to [`MAX_THREADS`].
    pub fn new(globals: Globals) -> CliResult<Self> {
        if let Some(n) = globals.threads {
            if !(1..=MAX_THREADS).contains(&n) {
                return Err(CliError::Input(format!(
                    "--threads {n} is not accepted: expected 1 to {MAX_THREADS}"
                )));
            }
            if globals.parallel {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build_global()
                    .map_err(|e| CliError::Run(format!("cannot start {n} threads: {e}")))?;
            }
        }
        if let Some(steps) = globals.max_work {
            crate::work::set_max(steps);
        }
        let format = if globals.png { Format::Png } else { Format::Svg };
        Ok(Self { format, sets: globals.sets })
    }

    /// The figures' format.
    pub fn format(&self) -> Format {
        self.format
    }

    /// The scenario at `path` with the `--set` values written over its own.
    pub fn load(&self, path: &Path) -> CliResult<ScenarioFile> {
        Ok(waylay_scenario::load_with(path, &self.sets)?)
    }

    /// The output folder `out` (none: the command writes no folder), refused (exit 2) where it
    /// would hold one of `inputs`, the files the command reads or keeps, each with what it is
    /// (`the scenario`, `--checkpoint`): the folder is replaced whole at the end.
    pub fn output<'a, 'p>(
        &self,
        out: Option<&'a Path>,
        inputs: impl IntoIterator<Item = (&'p Path, &'p str)>,
    ) -> CliResult<Output<'a>> {
        out.map(|out| self.folder(out, inputs)).transpose().map(Output)
    }

    /// [`Invocation::output`] for a command that always writes a folder.
    pub fn folder<'a, 'p>(
        &self,
        out: &'a Path,
        inputs: impl IntoIterator<Item = (&'p Path, &'p str)>,
    ) -> CliResult<Folder<'a>> {
        for (file, what) in inputs {
            OutDir::refuse_inside(out, file, what)?;
        }
        Ok(Folder(out))
    }
}

/// An output folder checked against the command's inputs and not yet touched: the command
/// prepares it once its other checks have passed, so that a refused job leaves nothing behind.
#[derive(Debug)]
#[must_use = "an output folder is written only once prepared"]
pub struct Folder<'a>(&'a Path);

impl Folder<'_> {
    /// Checks, locks and starts the folder ([`OutDir::prepare`]).
    pub fn prepare(self) -> CliResult<OutDir> {
        OutDir::prepare(self.0)
    }
}

/// A [`Folder`], if the command writes one.
#[derive(Debug)]
#[must_use = "an output folder is written only once prepared"]
pub struct Output<'a>(Option<Folder<'a>>);

impl Output<'_> {
    /// The folder prepared ([`Folder::prepare`]); `None` without one.
    pub fn prepare(self) -> CliResult<Option<OutDir>> {
        self.0.map(Folder::prepare).transpose()
    }
}
