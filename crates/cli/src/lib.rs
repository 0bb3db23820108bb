//! The `waylay` command line as a library: scenario files in (read and validated by
//! `waylay-scenario`), tables, traces and figures out. It translates between files and
//! `waylay-core`; it computes nothing of its own.
//!
//! Each command (`commands/`) is `run(&Invocation, &Args)`: the command line's global options
//! validated once ([`invocation`]) and its own arguments, then three steps: its settings, a
//! computation through the shared [`runner`] (a traced run, a tuning, progress), and the
//! exporters of [`export`], one per format.
//! `reproduce/` is the paper's side, the results, the report and the figures. No command imports
//! another.

pub mod commands;
pub mod error;
pub mod export;
pub mod interrupt;
pub mod invocation;
pub mod output;
pub mod reproduce;
pub mod runner;
pub mod work;
