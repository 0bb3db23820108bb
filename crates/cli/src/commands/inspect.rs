//! `waylay validate FILE` and `waylay example`.

use crate::error::CliResult;
use crate::invocation::Invocation;
use crate::say;
use std::path::PathBuf;

/// `waylay validate`'s own arguments.
#[derive(clap::Args, Debug)]
pub struct ValidateArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
}

/// `waylay example`'s own arguments.
#[derive(clap::Args, Debug)]
pub struct ExampleArgs {
    /// Every key of every section and kind (each controller, reference, `[tune.constraints]`,
    /// `[tune.robust]`, `[sweep]`) as Markdown: the text of docs/SCENARIO.md.
    #[arg(long)]
    pub all: bool,
}

/// `example`: a commented scenario with every key, its default and its unit; with `--all`,
/// every key of every section and kind as Markdown (the text of docs/SCENARIO.md).
pub fn example(_: &Invocation, args: &ExampleArgs) -> CliResult<()> {
    if args.all {
        crate::output::say(&waylay_scenario::example::reference_text())
    } else {
        crate::output::say(&waylay_scenario::example::text())
    }
}

/// `validate`: checks the file (its `[sweep]` too) and prints it with every default that applies
/// filled in, comments kept.
pub fn validate(inv: &Invocation, args: &ValidateArgs) -> CliResult<()> {
    let file = &args.file;
    let loaded = inv.load(file)?;
    let filled = waylay_scenario::fill::filled(&loaded.file, &loaded.source)?;
    say!("# {}: valid; every default filled in", file.display().to_string().replace(['\n', '\r'], "?"));
    crate::output::say(&filled)
}
