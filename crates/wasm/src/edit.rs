//! Editing scenario TOML from the page: set or read one value, switch the controller. The text
//! keeps its comments and layout (`toml_edit`); validation happens when a run is built from it.

use wasm_bindgen::prelude::*;
use waylay_cli::convert::load_str;

fn parse(toml: &str) -> Result<toml_edit::DocumentMut, String> {
    toml.parse::<toml_edit::DocumentMut>()
        .map_err(|e| format!("error: scenario.toml: {}", e.to_string().trim()))
}

/// `toml` with the key at `path` (`controller.g1`, `robot.initial_pose`) set to `value`, a TOML
/// value (`13.2`, `"intercept"`, `[1.0, 2.0, 3.0]`). Missing tables are created.
pub fn set_value_str(toml: &str, path: &str, value: &str) -> Result<String, String> {
    let mut doc = parse(toml)?;
    let v: toml_edit::Value =
        value.parse().map_err(|_| format!("error: {path} = {value} is not a TOML value"))?;
    let mut keys: Vec<&str> = path.split('.').collect();
    let last = keys.pop().ok_or_else(|| "error: empty key path".to_string())?;
    let mut table = doc.as_table_mut();
    for k in keys {
        let entry = table.entry(k).or_insert(toml_edit::table());
        table = entry.as_table_mut().ok_or_else(|| format!("error: {k} in {path} is not a table"))?;
    }
    table.insert(last, toml_edit::value(v));
    Ok(doc.to_string())
}

/// `toml` with `path` set to the TOML value `value`; throws with the message on bad input.
#[wasm_bindgen]
pub fn set_value(toml: &str, path: &str, value: &str) -> Result<String, JsError> {
    set_value_str(toml, path, value).map_err(|e| JsError::new(&e))
}

/// The TOML text of the value at `path`, if the file spells it out.
#[wasm_bindgen]
pub fn get_value(toml: &str, path: &str) -> Option<String> {
    let doc = parse(toml).ok()?;
    let mut item = doc.as_item();
    for k in path.split('.') {
        item = item.get(k)?;
    }
    item.as_value().map(|v| v.to_string().trim().to_string())
}

/// `toml` with its `[controller]` section replaced by `kind` and that controller's defaults.
pub fn set_controller_str(toml: &str, kind: &str) -> Result<String, String> {
    if !["sliding_mode", "backstepping", "kanayama"].contains(&kind) {
        return Err(format!("error: controller.kind = \"{kind}\" is not accepted: expected sliding_mode, backstepping or kanayama"));
    }
    let mut doc = parse(toml)?;
    let mut t = toml_edit::Table::new();
    t.insert("kind", toml_edit::value(kind));
    doc.insert("controller", toml_edit::Item::Table(t));
    // Tuned parameters of another controller would no longer exist.
    if let Some(tune) = doc.get_mut("tune").and_then(|t| t.as_table_mut()) {
        tune.remove("params");
    }
    Ok(doc.to_string())
}

/// `toml` with its `[reference]` section replaced by `kind` and that trajectory's defaults.
pub fn set_reference_str(toml: &str, kind: &str) -> Result<String, String> {
    let kinds = ["circle", "line", "lemniscate", "figure_eight", "sinusoid", "stationary"];
    if !kinds.contains(&kind) {
        return Err(format!(
            "error: reference.kind = \"{kind}\" is not accepted: expected one of {}",
            kinds.join(", ")
        ));
    }
    let mut doc = parse(toml)?;
    let mut t = toml_edit::Table::new();
    t.insert("kind", toml_edit::value(kind));
    doc.insert("reference", toml_edit::Item::Table(t));
    Ok(doc.to_string())
}

/// `toml` with the reference switched to `kind` (its defaults).
#[wasm_bindgen]
pub fn set_reference(toml: &str, kind: &str) -> Result<String, JsError> {
    set_reference_str(toml, kind).map_err(|e| JsError::new(&e))
}

/// `toml` without the key at `path` (its default applies again).
#[wasm_bindgen]
pub fn remove_value(toml: &str, path: &str) -> Result<String, JsError> {
    let mut doc = parse(toml).map_err(|e| JsError::new(&e))?;
    let mut keys: Vec<&str> = path.split('.').collect();
    if let Some(last) = keys.pop() {
        let mut table = Some(doc.as_table_mut());
        for k in keys {
            table = table.and_then(|t| t.get_mut(k)).and_then(|i| i.as_table_mut());
        }
        if let Some(t) = table {
            t.remove(last);
        }
    }
    Ok(doc.to_string())
}

/// `toml` with the controller switched to `kind` (its defaults).
#[wasm_bindgen]
pub fn set_controller(toml: &str, kind: &str) -> Result<String, JsError> {
    set_controller_str(toml, kind).map_err(|e| JsError::new(&e))
}

/// The scenario with every default filled in, as JSON (what `waylay validate` prints, as JSON);
/// throws the CLI's message for a bad scenario.
#[wasm_bindgen]
pub fn scenario_json(toml: &str) -> Result<String, JsError> {
    let loaded =
        load_str(std::path::Path::new("scenario.toml"), toml.to_string()).map_err(crate::js_error)?;
    serde_json::to_string(&loaded.file).map_err(|e| JsError::new(&e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_value_keeps_comments_and_creates_tables() {
        let src = "# my scenario\n[controller]\nkind = \"sliding_mode\" # FOSMC\ng1 = 1.0\n";
        let out = set_value_str(src, "controller.g1", "13.5").unwrap();
        assert!(out.contains("# my scenario") && out.contains("# FOSMC") && out.contains("g1 = 13.5"));
        let out = set_value_str(&out, "heading.strategy", "\"reference\"").unwrap();
        assert_eq!(get_value(&out, "heading.strategy").as_deref(), Some("\"reference\""));
        assert!(set_value_str(&out, "controller.g1", "not a value").is_err());
    }

    #[test]
    fn set_controller_resets_to_defaults() {
        let src = "[controller]\nkind = \"sliding_mode\"\ng1 = 3.0\n[tune]\nparams = [{ name = \"g1\", min = 0.1, max = 1.0 }]\n";
        let out = set_controller_str(src, "backstepping").unwrap();
        assert!(out.contains("kind = \"backstepping\"") && !out.contains("g1"));
        assert!(set_controller_str(src, "pid").unwrap_err().contains("pid"));
    }
}
