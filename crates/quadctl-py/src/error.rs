//! `quadctl.ScenarioError`: a `ValueError` with the CLI's `key` (the dotted path, or `None` for
//! a problem with the file as a whole) and `rule` (what is wrong, with the offending value), as
//! the library's loader reports them ([`LoadError`]).

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quadctl::scenario::load::LoadError;

create_exception!(
    quadctl,
    ScenarioError,
    PyValueError,
    "A bad scenario key or value (a `ValueError`). `key` is the dotted key path as in the \
     scenario file and `--set` (`plant.mass_scale`, `disturbance[2].value`), or None when the \
     problem is with the file as a whole; `rule` says what is wrong, with the offending value."
);

/// A `ScenarioError` with its message and the `key` and `rule` attributes set.
pub fn scenario_error(py: Python<'_>, message: String, key: Option<String>, rule: String) -> PyErr {
    let err = ScenarioError::new_err(message);
    let value = err.value(py);
    // Setting an attribute on a fresh exception instance cannot fail; if it ever did, the
    // exception would still be raised with its message.
    let _ = value.setattr("key", key);
    let _ = value.setattr("rule", rule);
    err
}

/// The `ScenarioError` of a loader failure: the CLI's message, key and rule.
pub fn from_load(py: Python<'_>, e: LoadError) -> PyErr {
    scenario_error(
        py,
        e.to_string(),
        e.key().map(str::to_string),
        e.rule().to_string(),
    )
}
