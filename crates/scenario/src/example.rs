//! `waylay example`: a commented scenario with every key, its default, its unit and what it is,
//! generated from the sections' keys (so it cannot fall behind them).

use crate::fill::{candidates, default_text};
use crate::key::Key;
use crate::sections::{control, estimator, optimizer, plant, reference, robot, run, sweep, tune};
use crate::sections::{NAME, SECTIONS};
use waylay_core::ControllerKind;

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

/// Every key of every section and kind, as Markdown (`waylay example --all`, and
/// `docs/SCENARIO.md`): where [`text`] shows the keys of one file, this shows every controller's,
/// every reference's, the constraints', the robust tuning's and the campaign's too.
pub fn reference_text() -> String {
    let mut out = String::from(
        "# Every key of a waylay scenario\n\n\
         Written by `waylay example --all` from the keys `waylay-scenario` reads, so it is what the \
         reader accepts (a test checks this file against the command). A key left out takes its \
         default; a key that has no effect with the kind or mode chosen is refused. \
         `waylay example` prints a commented file to start from.\n",
    );
    let mut table = |title: &str, doc: &str, keys: &[Key]| {
        out.push_str(&format!(
            "\n## {title}\n\n{doc}\n\n| key | default | accepted | meaning |\n| --- | --- | --- | --- |\n"
        ));
        for key in keys {
            out.push_str(&row(key));
        }
    };
    table("Top level", "The file's own keys.", &[NAME]);
    let doc = |name: &str| SECTIONS.iter().find(|s| s.name == name).map_or("", |s| s.doc);
    table("[robot]", doc("robot"), robot::KEYS);
    table("[plant]", doc("plant"), plant::KEYS);
    for kind in reference::KINDS {
        table(&format!("[reference] with kind = \"{kind}\""), doc("reference"), reference::keys(kind));
    }
    table("[estimator]", doc("estimator"), estimator::KEYS);
    table("[heading]", doc("heading"), &control::heading_keys());
    for kind in ControllerKind::ALL {
        let title = format!("[controller] with kind = \"{}\"", kind.name());
        table(&title, doc("controller"), &control::controller_keys(kind));
    }
    table("[simulation]", doc("simulation"), run::SIMULATION_KEYS);
    table("[metrics]", doc("metrics"), run::METRICS_KEYS);
    table("[tune]", doc("tune"), tune::TUNE_KEYS);
    table(
        "[tune.swarm]",
        "The particle swarm (`optimizer = \"particleswarm\"`), MATLAB's options.",
        optimizer::SWARM_KEYS,
    );
    table(
        "[tune.evolution]",
        "Differential evolution (`optimizer = \"differential_evolution\"`), SciPy's defaults.",
        optimizer::EVOLUTION_KEYS,
    );
    table(
        "cost = { ... }",
        "A weighted cost: a weight per metric (`cost = { itse_tracking = 1.0 }`).",
        &tune::metric_keys(false),
    );
    table(
        "[tune.constraints]",
        "Upper bounds on metrics, each a graded penalty beyond it.",
        &tune::metric_keys(true),
    );
    table("[tune.robust]", "Tuning over perturbed copies of the scenario.", &tune::robust_keys());
    table("[sweep]", doc("sweep"), &sweep::keys());
    out
}

/// One key's row of [`reference_text`].
fn row(key: &Key) -> String {
    let default = default_text(key).map_or_else(|| "none".to_string(), |v| format!("`{v}`"));
    let cell = |s: &str| s.replace('|', "\\|");
    format!("| `{}` | {} | {} | {} |\n", key.name, cell(&default), cell(&key.accepted()), cell(key.doc))
}
