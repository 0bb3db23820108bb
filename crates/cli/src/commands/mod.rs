//! The subcommands.

pub mod compare;
pub mod inspect;
pub mod landscape;
pub mod plot;
pub mod simulate;
pub mod sweep;
pub mod tune;
