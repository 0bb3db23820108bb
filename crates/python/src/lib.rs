//! waylay in Python: the extension module `waylay._waylay` behind the `waylay` package
//! (`python/waylay/`). It translates, it never computes: scenarios are read and validated by
//! `waylay-scenario`, runs, tunes and campaigns are the core's, and every result that the
//! command line also gives (a run's summary, a tune's report, a campaign's `runs.csv` and
//! summary) is made by the same function of `waylay-cli`, so that the two agree bit for bit.
//!
//! Long computations release the GIL and run on a thread of their own while the caller's thread
//! watches for Ctrl-C (`interrupt.rs`); a panic never reaches Python.
#![deny(unsafe_code)]

mod campaign;
mod errors;
mod interrupt;
mod optimizer;
mod run;
mod scenario;

use pyo3::prelude::*;

/// The module: its functions, classes and exception types.
#[pymodule]
fn _waylay(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(scenario::load, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::loads, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::merge, m)?)?;
    m.add_function(wrap_pyfunction!(interrupt::_after_fork_in_child, m)?)?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<run::Run>()?;
    m.add_class::<optimizer::Optimizer>()?;
    m.add_class::<campaign::Campaign>()?;
    errors::register(m)
}
