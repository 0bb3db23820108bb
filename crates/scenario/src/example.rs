//! `waylay example`: a commented scenario with every key, its default, its unit and what it is,
//! generated from the sections' keys (so it cannot fall behind them).

use crate::fill::{candidates, default_text};
use crate::key::Key;
use crate::sections::{NAME, SECTIONS};

/// The example scenario's text: it validates, and every default is the one a file that leaves
/// the key out gets.
pub fn text() -> String {
    let mut out = String::from(
        "# A waylay scenario: every key with its default, unit and meaning. Delete what you do not\n\
         # change. Angles in rad. Run it with `waylay simulate FILE`, tune it with `waylay tune FILE`,\n\
         # compare the headings with `waylay compare FILE`.\n",
    );
    out.push_str(&format!("name = \"my-scenario\"            # {}\n", NAME.doc));
    let keys = candidates("");
    for section in SECTIONS.iter().filter(|s| s.name != "sweep") {
        out.push_str(&format!("\n[{}]  # {}\n", section.name, section.doc));
        for (path, key) in
            keys.iter().filter(|(p, _)| p.rsplit_once('.').is_some_and(|(s, _)| s == section.name))
        {
            out.push_str(&line(&out, path, key));
        }
        if section.name == "tune" {
            out.push_str("\n[tune.swarm]  # MATLAB particleswarm's options and defaults\n");
            for (path, key) in keys.iter().filter(|(p, _)| p.starts_with("tune.swarm.")) {
                out.push_str(&line(&out, path, key));
            }
            out.push_str(
                "\n# [tune.evolution]  # with optimizer = \"differential_evolution\", instead of [tune.swarm] (SciPy's defaults)\n",
            );
            // Commented out: with the default optimizer they have no effect.
            for key in crate::sections::optimizer::EVOLUTION_KEYS {
                out.push_str(&line(&out, &format!("tune.evolution.{}", key.name), key));
            }
        }
    }
    out.push_str("\n# [sweep]  # a robustness campaign: see scenarios/sweep-paper-circle.toml\n");
    out
}

/// One key's line: set when its default applies to the file so far, commented out otherwise.
fn line(so_far: &str, path: &str, key: &Key) -> String {
    let value = default_text(key);
    let unit = if key.unit.is_empty() { String::new() } else { format!("{}; ", key.unit) };
    let comment = format!("# {unit}{}", key.doc);
    let set = value.as_ref().is_some_and(|v| {
        let attempt = format!("{so_far}{} = {v}\n", key.name);
        crate::load_str("example.toml", &attempt).is_ok() && !path.is_empty()
    });
    match (value, set) {
        (Some(v), true) => format!("{:<32} {comment}\n", format!("{} = {v}", key.name)),
        (Some(v), false) => format!("{:<32} {comment}\n", format!("# {} = {v}", key.name)),
        (None, _) => format!("{:<32} {comment}\n", format!("# {} =", key.name)),
    }
}
