//! # waylay-scenario
//!
//! The one owner of the waylay scenario file (TOML): its schema (each section's keys with their
//! types, defaults, units and one line of documentation, the controllers' and headings' taken from
//! `waylay_core`'s parameter specs), the one validation pass that turns a file into core types
//! (every message names the file, line and column of the offending value, the key path, the value
//! and what is accepted), `waylay example`'s text, the file with its defaults filled in, and
//! editing that keeps the user's comments and layout.
//!
//! ```
//! let text = "[robot]\nmass = 5.0\n[controller]\nkind = \"backstepping\"\n";
//! let f = waylay_scenario::load_str("my.toml", text).unwrap();
//! assert_eq!(f.scenario.closed_loop.model.mass, 5.0);
//! assert_eq!(f.scenario.closed_loop.controller.name(), "backstepping");
//! let e = waylay_scenario::load_str("my.toml", "[robot]\nmass = -4.5\n").unwrap_err();
//! assert_eq!(e.to_string(), "my.toml:2:8: robot.mass: -4.5 is not accepted: expected a number in [1e-6, 1e6] (kg)");
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod edit;
mod error;
pub mod example;
pub mod fill;
pub mod key;
mod reader;
pub mod sections;
pub mod specs;

pub use error::{line_col, quoted, InputError};
pub use sections::control::HeadingParams;
pub use sections::sweep::SweepSettings;
pub use sections::tune::TuneSettings;

use reader::{Source, Table};
use sections::{control, estimator, plant, reference, robot, run, sweep, tune};
use std::io::Read;
use std::path::Path;
use waylay_core::closed_loop::{LoopConfig, PlantKind};
use waylay_core::sim::Scenario;
use waylay_core::tune::{default_params, GainObjective, TunedParam};
use waylay_core::{Controller, ControllerKind, DynamicState, HeadingKind, HeadingStrategy};

/// The longest scenario file read (bytes).
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// A scenario file, read and validated.
#[derive(Clone, Debug)]
pub struct ScenarioFile {
    /// The file's name, as given (for messages).
    pub file: String,
    /// Its text.
    pub source: String,
    /// Its `name` (may be empty).
    pub name: String,
    /// The core scenario.
    pub scenario: Scenario<f64>,
    /// The heading parameters, to build any strategy with them.
    pub heading: HeadingParams,
    /// Keep every this many steps in a trace.
    pub trace_decimation: usize,
    /// The `[tune]` section.
    pub tune: TuneSettings,
    /// The `[sweep]` section, if any.
    pub sweep: Option<SweepSettings>,
}

/// The file name of `path` without its extension, as `Path::file_stem` gives it (`a.b` of
/// `dir/a.b.toml`, `.hidden` of `.hidden`): written out, since std's path parsing was a kilobyte
/// of the browser's module for this one call.
fn stem(path: &str) -> Option<&str> {
    let name = path.trim_end_matches('/').rsplit('/').next()?;
    if name.is_empty() || name == "." || name == ".." {
        return None;
    }
    match name.rfind('.') {
        None | Some(0) => Some(name),
        Some(i) => name.get(..i),
    }
}

impl ScenarioFile {
    /// The title: `name`, or the file's stem.
    pub fn title(&self) -> String {
        if !self.name.is_empty() {
            return self.name.clone();
        }
        stem(&self.file).unwrap_or("scenario").to_string()
    }

    /// The strategy of `kind` with the file's heading parameters.
    pub fn strategy(&self, kind: HeadingKind) -> HeadingStrategy<f64> {
        self.heading.strategy(kind)
    }

    /// The controller of `kind`: the file's own for its kind, that kind's defaults otherwise.
    pub fn controller(&self, kind: ControllerKind) -> Controller<f64> {
        if self.scenario.closed_loop.controller.kind() == kind {
            self.scenario.closed_loop.controller
        } else {
            Controller::of_kind(kind)
        }
    }

    /// The parameters a tuning of `controller` tunes: the file's `tune.params` when they are for
    /// that controller's kind, the paper's defaults of that kind otherwise.
    pub fn tuned_params(&self, controller: &Controller<f64>) -> Vec<TunedParam> {
        if controller.kind() == self.scenario.closed_loop.controller.kind() && !self.tune.params.is_empty() {
            self.tune.params.clone()
        } else {
            default_params(controller)
        }
    }

    /// The tuning objective of `scenario` (this file's scenario or a variant of it): the `[tune]`
    /// section over it and the extra starts, with the tuning's command bound unless the
    /// simulation has its own.
    pub fn objective(&self, scenario: &Scenario<f64>) -> Result<GainObjective, InputError> {
        let t = &self.tune;
        let mut base = scenario.clone();
        base.closed_loop.command_bound.get_or_insert(t.command_bound);
        let mut set = vec![base.clone()];
        set.extend(t.starts.iter().map(|p| {
            let mut start = base.clone();
            start.closed_loop.initial.pose = *p;
            start
        }));
        if let Some(spec) = &t.robust {
            // Each start with every perturbed case, drawn once from the seed.
            let cases = spec.cases(1);
            let starts = set.clone();
            for s in &starts {
                set.extend(cases.iter().map(|c| waylay_core::sweep::apply(s, &[], c)));
            }
        }
        let mut o = GainObjective::new(
            set,
            self.tuned_params(&scenario.closed_loop.controller),
            t.cost.clone(),
            t.aggregate,
        )
        .map_err(|e| self.error("tune", e.to_string()))?;
        o.penalty = t.penalty;
        o.cvar_fraction = t.cvar_fraction;
        Ok(o)
    }

    /// An error at the key `path` of this file (located when the file spells it out).
    pub fn error(&self, path: &str, message: impl Into<String>) -> InputError {
        let src = Source { file: &self.file, text: &self.source };
        src.error(edit::locate(&self.source, path), path, message)
    }
}

/// Reads and validates the scenario file at `path` (at most [`MAX_FILE_BYTES`]).
pub fn load(path: &Path) -> Result<ScenarioFile, InputError> {
    let (name, text) = read_text(path)?;
    load_str(&name, &text)
}

/// [`load`] with values set over the file's: each of `sets` is `key=value` with a key path
/// (`simulation.control_every`) and a TOML value (`60`, `"servo"`, `[0, 1]`), written into the
/// text as `waylay` writes a tuned file (comments kept) before it is read. Messages name the
/// source as the file with its settings, since their lines are those of the edited text.
pub fn load_with(path: &Path, sets: &[String]) -> Result<ScenarioFile, InputError> {
    let (name, mut text) = read_text(path)?;
    if sets.is_empty() {
        return load_str(&name, &text);
    }
    for set in sets {
        let fail =
            |m: String| InputError::new(name.clone(), None, String::new(), format!("--set {set}: {m}"));
        let Some((key, value)) = set.split_once('=') else {
            return Err(fail("expected KEY=VALUE, such as simulation.control_every=60".into()));
        };
        text = edit::set_value(&text, key.trim(), value.trim()).map_err(|e| fail(e.to_string()))?;
    }
    load_str(&format!("{name} (with --set {})", sets.join(" --set ")), &text)
}

/// The name and the text of the scenario file at `path`: a regular file of valid UTF-8, at most
/// [`MAX_FILE_BYTES`].
fn read_text(path: &Path) -> Result<(String, String), InputError> {
    let name = path.display().to_string();
    let fail = |m: String| InputError::new(name.clone(), None, String::new(), m);
    // A FIFO or a device would block the read or never end: only a regular file is a scenario.
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => {
            return Err(fail(
                "cannot read the scenario: not a regular file (a folder, a device, a FIFO or a socket)"
                    .into(),
            ))
        }
        _ => {}
    }
    let file = std::fs::File::open(path).map_err(|e| fail(format!("cannot read the scenario: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(format!("cannot read the scenario: {e}")))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(fail(format!("longer than {MAX_FILE_BYTES} bytes: not a scenario file")));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let column = String::from_utf8_lossy(&valid[line_start..]).chars().count() + 1;
        InputError::new(
            name.clone(),
            Some((line, column)),
            String::new(),
            "not UTF-8 text: a scenario is UTF-8".into(),
        )
    })?;
    Ok((name, text))
}

/// Parses and validates scenario text; `file` names it in messages.
pub fn load_str(file: &str, text: &str) -> Result<ScenarioFile, InputError> {
    let src = Source { file, text };
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(src.error(None, "", format!("longer than {MAX_FILE_BYTES} bytes: not a scenario file")));
    }
    let doc = toml_edit::Document::parse(text.to_string()).map_err(|e| parse_error(src, &e))?;
    read_file(&Table::root(src, &doc), src)
}

fn read_file(root: &Table<'_>, src: Source<'_>) -> Result<ScenarioFile, InputError> {
    let name = root.text(&sections::NAME)?;
    let run = RunSections::read(root)?;
    let (controller, plant, heading) = (run.controller, run.plant.kind, run.heading.params);
    let (horizon, dt, trace_decimation) = (run.sim.horizon, run.sim.dt, run.sim.trace_decimation);
    let tune = tune::read(&root.section("tune")?, &controller, plant)?;
    let scenario = run.into_scenario();
    let controller_of =
        |k: ControllerKind| if k == controller.kind() { controller } else { Controller::of_kind(k) };
    let sweep = if root.has("sweep") {
        Some(sweep::read(&root.section("sweep")?, &heading, &controller_of, horizon, dt)?)
    } else {
        None
    };
    refuse_load_dimensions(src, plant, tune.robust.as_ref(), "tune.robust")?;
    refuse_load_dimensions(src, plant, sweep.as_ref().map(|s| &s.spec), "sweep")?;
    let mut top = vec![sections::NAME];
    top.extend(sections::SECTIONS);
    root.finish(&top)?;
    // The core's own check is the last net; its fields map to the file's keys once, here.
    scenario.check().map_err(|e| {
        let key = specs::key(e.field);
        src.error(
            edit::locate(src.text, &key),
            &key,
            format!("{} is not accepted: expected {}", e.value, e.accepted),
        )
    })?;
    Ok(ScenarioFile {
        file: src.file.to_string(),
        source: src.text.to_string(),
        name,
        scenario,
        heading,
        trace_decimation,
        tune,
        sweep,
    })
}

/// The sections that make one run, read in the file's order of sections.
struct RunSections {
    sim: run::Run,
    robot: robot::Robot,
    plant: plant::Plant,
    reference: (waylay_core::sim::Reference<f64>, [f64; 2]),
    estimator: Option<waylay_core::sim::Estimator<f64>>,
    heading: control::Heading,
    controller: Controller<f64>,
    thresholds: waylay_core::closed_loop::Thresholds<f64>,
}

impl RunSections {
    fn read(root: &Table<'_>) -> Result<Self, InputError> {
        let sim = run::read_simulation(&root.section("simulation")?)?;
        let robot = robot::read(&root.section("robot")?)?;
        let plant = plant::read(&root.section("plant")?, &robot.model, sim.dt)?;
        let reference = reference::read(&root.section("reference")?, sim.horizon, sim.dt)?;
        Ok(Self {
            estimator: estimator::read(&root.section("estimator")?)?,
            heading: control::read_heading(&root.section("heading")?)?,
            controller: control::read_controller(&root.section("controller")?)?,
            thresholds: run::read_metrics(&root.section("metrics")?)?,
            sim,
            robot,
            plant,
            reference,
        })
    }

    /// The simulator's scenario of these sections.
    fn into_scenario(self) -> Scenario<f64> {
        let (robot, plant, sim, heading) = (&self.robot, &self.plant, &self.sim, &self.heading);
        let closed_loop = LoopConfig {
            model: robot.model,
            plant: plant.params,
            plant_kind: plant.kind,
            velocity_loop: plant.velocity_loop,
            limits: robot.limits,
            initial: DynamicState { pose: robot.initial_pose, velocity: robot.initial_velocity },
            strategy: heading.params.strategy(heading.kind),
            controller: self.controller,
            rate_source: heading.rate,
            dt: sim.dt,
            horizon: sim.horizon,
            control_every: sim.control_every,
            latency_ticks: plant.latency_ticks,
            command_bound: sim.command_bound,
            thresholds: self.thresholds,
        };
        Scenario {
            closed_loop,
            reference: self.reference.0,
            noise: plant.noise,
            encoder_counts: plant.encoder_counts,
            target_sensing: plant.target_sensing,
            standoff: self.reference.1,
            estimator: self.estimator,
            disturbance: plant.disturbance,
        }
    }
}

/// A servo plant's motion does not depend on its mass or inertia: varying them would vary
/// nothing, so a campaign or a robust tune that asks for it is refused at the key.
fn refuse_load_dimensions(
    src: Source<'_>,
    plant: PlantKind,
    spec: Option<&waylay_core::sweep::SweepSpec>,
    section: &str,
) -> Result<(), InputError> {
    use waylay_core::sweep::Dimension;
    let Some(spec) = spec.filter(|_| plant == PlantKind::Servo) else { return Ok(()) };
    for d in [Dimension::MassScale, Dimension::InertiaScale] {
        if spec.ranges.get(d.index()).copied().flatten().is_some() {
            let path = format!("{section}.{}", d.key());
            let why = format!("has no effect {}; remove it", sections::plant::SERVO_LOAD);
            return Err(src.error(edit::locate(src.text, &path), &path, why));
        }
    }
    Ok(())
}

/// A parse error, at its span, under the key of the line it is on when there is one.
#[cfg(not(feature = "hints"))]
fn parse_error(src: Source<'_>, e: &toml_edit::TomlError) -> InputError {
    let at = e.span().map(|s| s.start);
    let path = at.map(|o| edit::path_of_line(src.text, o)).unwrap_or_default();
    src.error(at, &path, e.message().trim().replace('\n', " "))
}

/// A parse error, at its span, under the key of the line it is on when there is one, saying
/// what is really wrong where toml_edit's words mislead.
#[cfg(feature = "hints")]
fn parse_error(src: Source<'_>, e: &toml_edit::TomlError) -> InputError {
    let span = e.span().unwrap_or(0..0);
    let at = e.span().map(|s| s.start);
    let path = at.map(|o| edit::path_of_line(src.text, o)).unwrap_or_default();
    let written = src.text.get(span.clone()).unwrap_or("");
    let message = e.message().trim().replace('\n', " ");
    if message == "duplicate key" {
        let key = written.trim().trim_matches(['"', '\'']);
        let path = if path.ends_with(key) {
            path
        } else if path.is_empty() {
            key.into()
        } else {
            format!("{path}.{key}")
        };
        return src.error(at, &path, format!("{} is set twice in this table: keep one", error::quoted(key)));
    }
    if !message.starts_with("string values must be quoted") {
        return src.error(at, &path, message);
    }
    // toml_edit reads an unquoted word as a string left unquoted; say what is really wrong.
    let written = written.trim_end();
    if written.is_empty() {
        return src.error(
            at,
            &path,
            "no value after `=`: expected a number, true or false, a quoted string or an array",
        );
    }
    match written.split_once(char::is_whitespace) {
        Some((first, rest)) if first.parse::<f64>().is_ok() || first == "true" || first == "false" => {
            let rest = rest.trim_start();
            let offset = span.start + written.len() - rest.len();
            let shown = error::quoted(rest);
            src.error(
                Some(offset),
                &path,
                format!("{shown} after the value {first}: a value ends its line (start a comment with #)"),
            )
        }
        _ => src.error(at, &path, format!("{} is not a value: quote text (\"...\")", error::quoted(written))),
    }
}

#[cfg(test)]
mod stem_tests {
    #[test]
    fn the_stem_is_what_path_file_stem_gives() {
        for p in ["dir/a.b.toml", "a.toml", ".hidden", "x/", "foo.", "./s.toml", "a/b/c", "..", "", "/"] {
            let std_stem = std::path::Path::new(p).file_stem().map(|s| s.to_string_lossy().into_owned());
            assert_eq!(super::stem(p).map(str::to_string), std_stem, "{p}");
        }
    }
}
