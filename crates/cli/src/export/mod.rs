//! One exporter per format: Markdown tables (`table`), JSON (`json`), CSV through the `csv` crate
//! (`csv`), and SVG or PNG figures (`figures`). Each takes typed results and a destination.

pub mod csv;
pub mod figures;
pub mod json;
pub mod mcap;
pub mod runs;
pub mod table;

pub use figures::Format;
