//! `waylay-wasm`: wasm-bindgen bindings of `waylay-core` for the browser playground.
//!
//! Thin newtypes that only forward: a [`Playground`] is a `sim::Simulation` built from scenario
//! TOML (the same files and error messages as the CLI), stepped N steps at a time, whose state and
//! trace JavaScript reads as `Float64Array` views into wasm memory (pointer and length, no JSON
//! per frame); a [`Tuner`] is a PSO `Swarm` stepped one iteration at a time from a Web Worker.
//! The scenario-editing helpers edit the TOML text with `toml_edit`, keeping its comments.

mod edit;
mod playground;
mod tuner;

pub use edit::{
    get_value, remove_value, scenario_json, set_controller, set_reference, set_value, specs_json,
    translate_reference,
};
pub use playground::{Playground, FIELDS};
pub use tuner::Tuner;

use wasm_bindgen::JsError;
use waylay_scenario::InputError;

/// The scenario's error as a JavaScript exception, with the message the command line prints.
pub(crate) fn js_error(e: InputError) -> JsError {
    JsError::new(&message(&e))
}

/// The message the command line prints for `e` (`error: ...`).
pub fn message(e: &InputError) -> String {
    format!("error: {e}")
}
