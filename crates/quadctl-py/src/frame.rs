//! `to_pandas()`: a table of named columns as a `pandas.DataFrame`, pandas imported only when
//! asked for (it is an optional dependency, `pip install quadctl[pandas]`).

use pyo3::exceptions::PyImportError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// `pandas.DataFrame(columns_by_name, columns=order)`; `what` names the method in the
/// message of the `ImportError` raised when pandas is not installed.
///
/// # Errors
/// `ImportError` saying how to install pandas; pandas' own errors otherwise.
pub fn data_frame<'py, S: AsRef<str>>(
    py: Python<'py>,
    what: &str,
    columns_by_name: &Bound<'py, PyDict>,
    order: &[S],
) -> PyResult<Bound<'py, PyAny>> {
    let pandas = py.import("pandas").map_err(|e| {
        PyImportError::new_err(format!(
            "{what} needs pandas, which is not installed: pip install pandas (or pip install \
             quadctl[pandas]); the same columns are there as numpy arrays without it ({e})"
        ))
    })?;
    let kwargs = PyDict::new(py);
    kwargs.set_item(
        "columns",
        PyList::new(py, order.iter().map(|c| c.as_ref()))?,
    )?;
    pandas.call_method("DataFrame", (columns_by_name,), Some(&kwargs))
}
