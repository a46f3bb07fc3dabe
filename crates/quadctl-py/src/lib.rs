//! The Python package `quadctl` (its native part, `quadctl._quadctl`): scenarios with the same
//! keys and errors as the CLI's `--set`, one run with its termination, metrics and trace as numpy
//! arrays. The Python side lives in `python/quadctl/`; maturin builds the two into one package.
//!
//! Every call into Rust that can take long releases the GIL (`Python::detach`); no Rust panic
//! crosses into Python ([`guard::catch`] turns it into `RuntimeError`).

mod error;
mod guard;
mod run;
mod scenario;
mod values;

// The CLI's scenario loading and output code, compiled into this crate as well: the CLI is a
// binary without a library target, and the files are shared, not copied. They sit at the crate
// root because `load.rs` names `crate::builtin`.
//
// SWITCH(core): when `quadctl::scenario::load` (the TOML + `--set` logic of
// `quadctl-cli/src/load.rs` moved into the library, with a typed error carrying `key` and `rule`)
// lands, use it instead of `load` and `builtin`, and drop `error::split_key_rule`.
// SWITCH(cli): `TRACE_COLUMNS` and `row_values` belong in the library beside `TraceRow`
// (`quadctl::sim::trace`), with the `log_every` row selection of `write_trace`, and
// `metrics_json` beside `Metrics` (behind the `serde` feature); then use those and drop `output`.
#[allow(dead_code)]
#[path = "../../quadctl-cli/src/builtin.rs"]
mod builtin;
#[allow(dead_code)]
#[path = "../../quadctl-cli/src/load.rs"]
mod load;
#[allow(dead_code)]
#[path = "../../quadctl-cli/src/output.rs"]
mod output;

use pyo3::prelude::*;

/// The native module `quadctl._quadctl`; `quadctl/__init__.py` re-exports its names.
#[pymodule]
fn _quadctl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<error::ScenarioError>())?;
    m.add("TRACE_COLUMNS", output::TRACE_COLUMNS.to_vec())?;
    m.add(
        "BUILTIN_SCENARIOS",
        builtin::BUILTIN.iter().map(|(n, _)| *n).collect::<Vec<_>>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<run::PyRun>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::scenario_from_parts, m)?)?;
    m.add_function(wrap_pyfunction!(guard::test_panic, m)?)?;
    Ok(())
}
