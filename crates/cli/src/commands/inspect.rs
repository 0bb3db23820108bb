//! `waylay validate FILE` and `waylay example`.

use crate::error::CliResult;
use crate::say;

/// `example`: a commented scenario with every key, its default and its unit; with `all`, every
/// key of every section and kind as Markdown (the text of docs/SCENARIO.md).
pub fn example(all: bool) -> CliResult<()> {
    if all {
        crate::output::say(&waylay_scenario::example::reference_text())
    } else {
        crate::output::say(&waylay_scenario::example::text())
    }
}

/// `validate`: checks the file (its `[sweep]` too) and prints it with every default that applies
/// filled in, comments kept.
pub fn validate(file: &std::path::Path) -> CliResult<()> {
    let loaded = crate::settings::load(file)?;
    let filled = waylay_scenario::fill::filled(&loaded.file, &loaded.source)?;
    say!("# {}: valid; every default filled in", file.display().to_string().replace(['\n', '\r'], "?"));
    crate::output::say(&filled)
}
