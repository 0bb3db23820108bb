//! `waylay validate FILE` and `waylay example`.

use crate::convert::{load, tuned_params};
use crate::error::{CliError, CliResult};
use crate::schema::{ParamSpec, StrategyName};

/// A commented scenario to start from.
pub const EXAMPLE: &str = include_str!("../example.toml");

/// `example`.
pub fn example() -> CliResult<()> {
    print!("{EXAMPLE}");
    Ok(())
}

/// `validate`: checks the file and prints it with every default filled in.
pub fn validate(file: &std::path::Path) -> CliResult<()> {
    let loaded = load(file)?;
    let mut f = loaded.file.clone();
    f.robot.platform_mass.get_or_insert(f.robot.mass);
    if f.heading.blend_radius.is_none() && f.heading.strategy == StrategyName::Intercept {
        f.heading.blend_radius = Some(0.05);
    }
    if f.tune.params.is_empty() {
        f.tune.params = tuned_params(&f.tune, &loaded.scenario.controller)
            .into_iter()
            .map(|p| ParamSpec { name: p.name, min: p.min, max: p.max })
            .collect();
    }
    let text = toml::to_string(&f).map_err(CliError::run)?;
    println!("# {}: valid; every default filled in", file.display());
    print!("{text}");
    Ok(())
}
