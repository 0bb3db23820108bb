//! `waylay-wasm`: wasm-bindgen bindings of `waylay-core` for the browser playground.
//!
//! Not yet written (issue 7); the crate is a member of the workspace so that its place in the
//! architecture is fixed.
