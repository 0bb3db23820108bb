//! The `waylay` command line as a library: TOML scenarios in, tables, traces, figures out.
//! It translates between files and `waylay-core`; it computes nothing of its own.
//!
//! Without the `app` feature only the scenario-file layer is built (`schema`, `convert`,
//! `locate`, `error`, `summary`): the browser bindings use it to read the same files with the
//! same messages.

#[cfg(feature = "app")]
pub mod commands;
pub mod convert;
pub mod error;
pub mod locate;
#[cfg(feature = "app")]
pub mod output;
#[cfg(feature = "app")]
pub mod plots;
#[cfg(feature = "app")]
pub mod report;
pub mod schema;
pub mod summary;
#[cfg(feature = "app")]
pub mod table;
