//! `waylay-wasm`: wasm-bindgen bindings of `waylay-core` for the browser playground.
//!
//! Thin newtypes that only forward: a [`Playground`] is a `sim::Simulation` built from scenario
//! TOML (the same files and error messages as the CLI), stepped N steps at a time, whose state and
//! trace JavaScript reads as `Float64Array` views into wasm memory (pointer and length, no JSON
//! per frame); a [`Tuner`] is a PSO `Swarm` stepped one iteration at a time from a Web Worker.
//! The scenario-editing helpers edit the TOML text with `toml_edit`, keeping its comments.
//!
//! Two modules come from this crate (`web/build.sh`): the page's, with feature `page` (the
//! playground and the editing), and the worker's, with feature `tuner`, which the page fetches
//! only when a tuning starts. Native builds have both.
//!
//! What the page's controls offer (every key's name, unit, default, range and documentation) is
//! static: `web/build.sh` writes it once to `web/pkg/specs.json` with the `specs` example, from
//! the same scenario crate and features as this module, instead of shipping the code that builds
//! it (a twentieth of the module).

#[cfg(feature = "page")]
mod edit;
#[cfg(feature = "page")]
mod playground;
#[cfg(feature = "tuner")]
mod tuner;

#[cfg(feature = "page")]
pub use edit::{
    get_value, remove_value, scenario_json, set_controller, set_params, set_reference, set_value,
    translate_reference,
};
#[cfg(feature = "page")]
pub use playground::{Playground, FIELDS};
#[cfg(feature = "tuner")]
pub use tuner::Tuner;

/// The allocator of the browser's modules (the standard library's dlmalloc elsewhere).
#[cfg(all(target_family = "wasm", not(target_feature = "atomics")))]
#[global_allocator]
static ALLOCATOR: talc::wasm::WasmDynamicTalc = talc::wasm::new_wasm_dynamic_allocator();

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
