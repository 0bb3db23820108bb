//! Cross-crate, property and end-to-end tests of the waylay workspace, one module per area.

mod anchors;
mod core_properties;
mod estimation;
mod evolution;
mod executor;
mod firmware;
mod heading_rates;
mod mpc;
mod simulator;
mod sweep;
mod tuner;
mod velocity_robots;
