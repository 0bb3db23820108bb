//! The file with every default filled in (`waylay validate`), and as JSON (the browser).
//!
//! A default is written only where it applies: each candidate key is tried, and kept only if the
//! file still validates with it, so that the conditions (a key that has no effect with the chosen
//! kind or mode) are known in one place, the readers.

use crate::edit;
use crate::key::{Dv, Key, Ty};
use crate::sections::{control, optimizer, plant, reference, robot, run, sweep, tune};
use crate::InputError;
use toml_edit::{DocumentMut, Item, Value};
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
        let params: Vec<String> = default_params(&loaded.scenario.controller)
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

/// A TOML document as JSON (numbers, strings, booleans, arrays, tables).
pub fn to_json(text: &str) -> Option<serde_json::Value> {
    let doc = text.parse::<DocumentMut>().ok()?;
    Some(item_json(doc.as_item()))
}

fn item_json(item: &Item) -> serde_json::Value {
    match item {
        Item::Value(v) => value_json(v),
        Item::Table(t) => object(t.iter().map(|(k, v)| (k, item_json(v)))),
        Item::ArrayOfTables(a) => a.iter().map(|t| item_json(&Item::Table(t.clone()))).collect(),
        Item::None => serde_json::Value::Null,
    }
}

fn value_json(v: &Value) -> serde_json::Value {
    match v {
        Value::String(s) => s.value().clone().into(),
        Value::Integer(i) => (*i.value()).into(),
        Value::Float(f) => {
            serde_json::Number::from_f64(*f.value()).map_or(serde_json::Value::Null, Into::into)
        }
        Value::Boolean(b) => (*b.value()).into(),
        Value::Datetime(d) => d.value().to_string().into(),
        Value::Array(a) => a.iter().map(value_json).collect(),
        Value::InlineTable(t) => object(t.iter().map(|(k, v)| (k, value_json(v)))),
    }
}

/// A JSON object of `pairs`, inserted one by one (collecting sorts them first: more code in the
/// browser's module for the same map).
fn object<'a>(pairs: impl Iterator<Item = (&'a str, serde_json::Value)>) -> serde_json::Value {
    let mut map = serde_json::Map::new();
    for (k, v) in pairs {
        map.insert(k.to_string(), v);
    }
    serde_json::Value::Object(map)
}
