//! No Rust panic crosses into Python: [`catch`] runs a closure and turns a panic into
//! `RuntimeError` (PyO3 would raise its own `PanicException`, a `BaseException` that
//! `except Exception` does not catch).

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The text of a panic payload (`panic!("...")` carries a `&str` or a `String`).
fn payload_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}

/// Runs `f`; a panic inside becomes `RuntimeError("quadctl: internal error …")`.
///
/// # Errors
/// `RuntimeError` if `f` panicked.
pub fn catch<T>(f: impl FnOnce() -> T) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        PyRuntimeError::new_err(format!(
            "quadctl: internal error (a Rust panic, please report it): {}",
            payload_text(payload.as_ref())
        ))
    })
}

/// Test hook: panics inside Rust with the GIL released, so that a test can check that the
/// panic comes back as `RuntimeError` and the interpreter lives on.
///
/// # Errors
/// Always `RuntimeError`.
#[pyfunction]
#[pyo3(name = "_test_panic")]
pub fn test_panic(py: Python<'_>) -> PyResult<()> {
    py.detach(|| catch(|| -> () { panic!("test panic from quadctl._quadctl._test_panic") }))
}
