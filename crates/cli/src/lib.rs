//! The `waylay` command line as a library: TOML scenarios in, tables, traces, figures out.
//! It translates between files and `waylay-core`; it computes nothing of its own.

pub mod commands;
pub mod convert;
pub mod error;
pub mod locate;
pub mod output;
pub mod plots;
pub mod report;
pub mod schema;
pub mod table;
