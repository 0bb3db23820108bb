//! `waylay plot TRACE.csv`: redraws the figures from a saved trace.

use crate::error::CliResult;
use crate::export::csv::TraceTable;
use crate::export::figures::{run_figures, Format, Run};
use crate::output::OutDir;
use crate::say;
use std::path::Path;

/// The command: figures next to the trace, or in the folder `out`.
pub fn run(trace: &Path, out: Option<&Path>, format: Format) -> CliResult<()> {
    let table = TraceTable::read(trace)?;
    if let Some(out) = out {
        OutDir::refuse_inside(out, trace, "the trace")?;
    }
    let dir = out.map(OutDir::prepare).transpose()?;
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
    let figures = run_figures(&into, format, "", &title, &[run])?;
    if let Some(d) = dir {
        d.commit()?;
    }
    for f in figures {
        say!("wrote {}", shown.join(f).display());
    }
    Ok(())
}
