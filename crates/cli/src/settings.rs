//! Values set over a scenario file's from the command line (`--set KEY=VALUE`, repeatable): the
//! same robot at another control rate, a campaign with another seed, without a second file. Every
//! command that reads a scenario reads it through [`load`].

use std::path::Path;
use std::sync::OnceLock;
use waylay_scenario::{InputError, ScenarioFile};

static SETS: OnceLock<Vec<String>> = OnceLock::new();

/// Sets this process's `--set` values; the first call wins.
pub fn set(sets: Vec<String>) {
    let _ = SETS.set(sets);
}

/// The scenario at `path` with this process's `--set` values written over its own.
pub fn load(path: &Path) -> Result<ScenarioFile, InputError> {
    waylay_scenario::load_with(path, SETS.get().map_or(&[], Vec::as_slice))
}
