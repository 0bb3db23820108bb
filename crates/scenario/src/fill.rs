//! The file with every default filled in (`waylay validate`), and as JSON (the browser).
//!
//! A default is written only where it applies: each candidate key is tried, and kept only if the
//! file still validates with it, so that the conditions (a key that has no effect with the chosen
//! kind or mode) are known in one place, the readers.

use crate::edit;
use crate::key::{Dv, Key, Ty};
use crate::sections::{control, optimizer, plant, reference, robot, run, sweep, tune};
use crate::InputError;
use serde::{Serialize, Serializer};
use toml_edit::{DocumentMut, Item, Table, Value};
use waylay_core::tune::default_params;

/// Every `(path, key)` a file could spell out, for the kinds the file chooses.
pub fn candidates(text: &str) -> Vec<(String, Key)> {
    let kind = |path: &str, default: &str| {
        edit::get_value(text, path)
            .map(|v| v.trim_matches('"').to_string())
            .unwrap_or_else(|| default.to_string())
    };
    let controller = waylay_core::ControllerKind::from_name(&kind("controller.kind", "sliding_mode"))
        .unwrap_or(waylay_core::ControllerKind::SlidingMode);
    let mut out = Vec::new();
    let mut add = |section: &str, keys: &[Key]| {
        out.extend(keys.iter().map(|k| (format!("{section}.{}", k.name), *k)));
    };
    add("robot", robot::KEYS);
    add("plant", plant::KEYS);
    add("reference", reference::keys(&kind("reference.kind", "circle")));
    add("estimator", crate::sections::estimator::KEYS);
    add("heading", &control::heading_keys());
    add("controller", &control::controller_keys(controller));
    add("simulation", run::SIMULATION_KEYS);
    add("metrics", run::METRICS_KEYS);
    add("tune", tune::TUNE_KEYS);
    if kind("tune.optimizer", "particleswarm") == "differential_evolution" {
        add("tune.evolution", optimizer::EVOLUTION_KEYS);
    } else {
        add("tune.swarm", optimizer::SWARM_KEYS);
    }
    if edit::has(text, "sweep") {
        add("sweep", &sweep::keys());
    }
    out
}

/// The TOML text of a key's default, if it has one.
pub fn default_text(key: &Key) -> Option<String> {
    Some(match key.default {
        Dv::None | Dv::Empty => return None,
        Dv::Num(x) => Value::from(x).to_string(),
        Dv::Int(i) => i.to_string(),
        Dv::Bool(b) => b.to_string(),
        Dv::Str(s) if matches!(key.ty, Ty::Text { .. }) && s.is_empty() => return None,
        Dv::Str(s) => format!("\"{s}\""),
        Dv::Nums(xs) => Value::Array(xs.iter().copied().collect()).to_string(),
    })
}

/// `text` with every default that applies written out (comments and layout kept), and the
/// tuned parameters listed when the file leaves them to the defaults.
pub fn filled(file: &str, text: &str) -> Result<String, InputError> {
    let loaded = crate::load_str(file, text)?;
    let mut out = text.to_string();
    for (path, key) in candidates(text) {
        if edit::has(&out, &path) {
            continue;
        }
        let Some(value) = default_text(&key) else { continue };
        if let Ok(next) = edit::set_value(&out, &path, &value) {
            if crate::load_str(file, &next).is_ok() {
                out = next;
            }
        }
    }
    if loaded.tune.params.is_empty() {
        let params: Vec<String> = default_params(&loaded.scenario.closed_loop.controller)
            .iter()
            .map(|p| {
                format!(
                    "{{ name = \"{}\", min = {}, max = {} }}",
                    p.name,
                    Value::from(p.min),
                    Value::from(p.max)
                )
            })
            .collect();
        if let Ok(next) = edit::set_value(&out, "tune.params", &format!("[{}]", params.join(", "))) {
            out = next;
        }
    }
    Ok(out)
}

/// A TOML document as JSON text (numbers, strings, booleans, arrays, tables, in the file's
/// order; a float JSON cannot hold, `nan` or `inf`, as `null`); `None` if `text` is not TOML.
pub fn to_json(text: &str) -> Option<String> {
    let doc = text.parse::<DocumentMut>().ok()?;
    serde_json::to_string(&Json::Item(doc.as_item())).ok()
}

/// A part of a TOML document, written as JSON while it is walked: no JSON tree is built (its
/// tree and its maps were 9 KB of the browser's module).
enum Json<'a> {
    Item(&'a Item),
    Table(&'a Table),
    Value(&'a Value),
}

impl Serialize for Json<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Json::Item(Item::Value(v)) => Json::Value(v).serialize(s),
            Json::Item(Item::Table(t)) | Json::Table(t) => {
                s.collect_map(t.iter().map(|(k, v)| (k, Json::Item(v))))
            }
            Json::Item(Item::ArrayOfTables(a)) => s.collect_seq(a.iter().map(Json::Table)),
            Json::Item(Item::None) => s.serialize_unit(),
            Json::Value(Value::String(v)) => s.serialize_str(v.value()),
            Json::Value(Value::Integer(v)) => s.serialize_i64(*v.value()),
            Json::Value(Value::Float(v)) => s.serialize_f64(*v.value()),
            Json::Value(Value::Boolean(v)) => s.serialize_bool(*v.value()),
            Json::Value(Value::Datetime(v)) => s.collect_str(v.value()),
            Json::Value(Value::Array(a)) => s.collect_seq(a.iter().map(Json::Value)),
            Json::Value(Value::InlineTable(t)) => s.collect_map(t.iter().map(|(k, v)| (k, Json::Value(v)))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::to_json;

    #[test]
    fn json_keeps_every_kind_of_toml_value_in_the_file_s_order() {
        let text = r#"
name = "a \"b\""
[robot]
mass = 4.5
initial_pose = [0.0, -1.5, 3]
[[tune.params]]
name = "g1"
bounds = { min = 0, max = 100.5 }
[[tune.params]]
name = "g2"
[when]
at = 1979-05-27T07:32:00Z
ok = true
odd = nan
"#;
        assert_eq!(
            to_json(text).as_deref(),
            Some(
                r#"{"name":"a \"b\"","robot":{"mass":4.5,"initial_pose":[0.0,-1.5,3]},"tune":{"params":[{"name":"g1","bounds":{"min":0,"max":100.5}},{"name":"g2"}]},"when":{"at":"1979-05-27T07:32:00Z","ok":true,"odd":null}}"#
            )
        );
        assert_eq!(to_json("[robot"), None);
    }
}
