//! `waylay plot TRACE.csv`: redraws the figures from a saved trace.

use crate::error::{CliError, CliResult};
use crate::export::csv::TraceTable;
use crate::export::figures::{run_figure_names, run_figures, Format, Run};
use crate::invocation::Invocation;
use crate::output::OutDir;
use crate::say;
use std::path::{Path, PathBuf};

/// `waylay plot`'s own arguments.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// A trace.csv written by `simulate --out`.
    pub trace: PathBuf,
    /// Where to write the figures (default: beside the trace).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The command: figures next to the trace, or in the folder `--out`.
pub fn run(inv: &Invocation, args: &PlotArgs) -> CliResult<()> {
    let (trace, format) = (args.trace.as_path(), inv.format());
    let table = TraceTable::read(trace)?;
    let dir = inv.output(args.out.as_deref(), [(trace, "the trace")])?.prepare()?;
    let title = trace.file_stem().map_or_else(|| "trace".into(), |s| s.to_string_lossy().into_owned());
    let run = Run { label: title.clone(), table: &table, convergence: None };
    let (into, shown) = match &dir {
        Some(d) => (d.root(), d.target().to_path_buf()),
        None => {
            let beside = match trace.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => Path::new(".").to_path_buf(),
            };
            (beside.clone(), beside)
        }
    };
    // Into the trace's own waylay output: built beside it, locked, then added in place.
    let adding = match dir {
        None => OutDir::into_intact(&into, "the trace's folder")?,
        Some(_) => None,
    };
    if dir.is_none() && adding.is_none() {
        refuse_to_replace(&into, format)?;
    }
    let root = adding.as_ref().map_or_else(|| into.clone(), OutDir::root);
    let figures = run_figures(&root, format, "", &title, &[run])?;
    if let Some(d) = dir {
        d.commit()?;
    }
    if let Some(a) = adding {
        a.add_to_target()?;
    }
    for f in figures {
        say!("wrote {}", shown.join(f).display());
    }
    Ok(())
}

/// Beside a trace that is not in an intact waylay output folder, the figures may only be new
/// files: one of their names taken there is refused before any work.
fn refuse_to_replace(beside: &Path, format: Format) -> CliResult<()> {
    for name in run_figure_names("").map(|n| format.file(&n)) {
        let at = beside.join(&name);
        if std::fs::symlink_metadata(&at).is_ok() {
            return Err(CliError::Input(format!(
                "{} exists, and {} is not a waylay output folder that holds only waylay's files: it is not \
                 replaced; plot with --out DIR",
                at.display(),
                beside.display()
            )));
        }
    }
    Ok(())
}
