//! `waylay plot TRACE.csv`: redraws the figures from a saved trace.

use crate::error::{CliError, CliResult};
use crate::output::{ensure_dir, TraceTable};
use crate::plots::{run_figures, Run};
use std::path::Path;

/// The command: figures next to the trace, or in `out`.
pub fn run(trace: &Path, out: Option<&Path>) -> CliResult<()> {
    let text = std::fs::read_to_string(trace)
        .map_err(|e| CliError::Input(format!("{}: cannot read the trace: {e}", trace.display())))?;
    let table = TraceTable::parse(&text, trace)?;
    let dir = match (out, trace.parent()) {
        (Some(d), _) => d.to_path_buf(),
        (None, Some(p)) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => Path::new(".").to_path_buf(),
    };
    ensure_dir(&dir)?;
    let title = trace.file_stem().map_or_else(|| "trace".into(), |s| s.to_string_lossy().into_owned());
    let run = Run { label: title.clone(), table: &table, convergence: None };
    for f in run_figures(&dir, "", &title, &[run])? {
        println!("wrote {}", dir.join(f).display());
    }
    Ok(())
}
