//! The `waylay` command line as a library: scenario files in (read and validated by
//! `waylay-scenario`), tables, traces and figures out. It translates between files and
//! `waylay-core`; it computes nothing of its own.

pub mod commands;
pub mod error;
pub mod output;
pub mod plots;
pub mod report;
pub mod table;
