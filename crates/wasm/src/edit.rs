//! Editing scenario TOML from the page: forwards to `waylay_scenario::edit` (comments and layout
//! kept); validation happens when a run is built from the text.

use wasm_bindgen::prelude::*;
use waylay_scenario::edit;

fn js(e: edit::EditError) -> JsError {
    JsError::new(&format!("error: {e}"))
}

/// `toml` with the key at `path` (`controller.g1`, `robot.initial_pose`) set to `value`, a TOML
/// value (`13.2`, `"intercept"`, `[1.0, 2.0, 3.0]`). Missing tables are created.
#[wasm_bindgen]
pub fn set_value(toml: &str, path: &str, value: &str) -> Result<String, JsError> {
    edit::set_value(toml, path, value).map_err(js)
}

/// The TOML text of the value at `path`, if the file spells it out.
#[wasm_bindgen]
pub fn get_value(toml: &str, path: &str) -> Option<String> {
    edit::get_value(toml, path)
}

/// `toml` with the reference switched to `kind` (its defaults).
#[wasm_bindgen]
pub fn set_reference(toml: &str, kind: &str) -> Result<String, JsError> {
    edit::set_reference(toml, kind).map_err(js)
}

/// `toml` without the key at `path` (its default applies again).
#[wasm_bindgen]
pub fn remove_value(toml: &str, path: &str) -> Result<String, JsError> {
    edit::remove_value(toml, path).map_err(js)
}

/// `toml` with the reference's whole path moved by `(dx, dy)` (m), rounded to the millimetre.
#[wasm_bindgen]
pub fn translate_reference(toml: &str, dx: f64, dy: f64) -> Result<String, JsError> {
    edit::translate_reference(toml, dx, dy).map_err(js)
}

/// `toml` with the controller switched to `kind` (its defaults).
#[wasm_bindgen]
pub fn set_controller(toml: &str, kind: &str) -> Result<String, JsError> {
    edit::set_controller(toml, kind).map_err(js)
}

/// `toml` with the tuned gains written into its `[controller]` section: `names[i]` set to
/// `values[i]` (a tuned `bd` as `b`, `d` removed), as `waylay tune` writes `tuned.toml`. The
/// worker's `Tuner` reports the names and values; the page, which edits, writes them.
#[wasm_bindgen]
pub fn set_params(toml: &str, names: Vec<String>, values: Vec<f64>) -> Result<String, JsError> {
    if names.len() != values.len() {
        return Err(JsError::new(&format!(
            "error: set_params: {} names for {} values",
            names.len(),
            values.len()
        )));
    }
    let params: Vec<(String, f64)> = names.into_iter().zip(values).collect();
    edit::set_params(toml, &params).map_err(js)
}

/// The scenario with every default that applies filled in, as JSON (what `waylay validate`
/// prints); throws the command line's message for a bad scenario, located in `file`.
#[wasm_bindgen]
pub fn scenario_json(toml: &str, file: &str) -> Result<String, JsError> {
    let filled = waylay_scenario::fill::filled(file, toml).map_err(crate::js_error)?;
    Ok(waylay_scenario::fill::to_json(&filled).unwrap_or_else(|| "null".into()))
}
