//! `quadctl.run`: one scenario, run with the GIL released; its termination, metrics (the same
//! as the CLI's `metrics.json`) and trace (numpy arrays by `trace.csv` column).

use crate::error::scenario_error;
use crate::guard::catch;
use crate::output::{self, TRACE_COLUMNS};
use crate::scenario::{assignment, PyScenario};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyImportError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PySlice};
use quadctl::scenario::Scenario;
use quadctl::sim::TraceRow;

/// The result of [`run`].
#[pyclass(name = "Run", module = "quadctl", frozen)]
pub struct PyRun {
    /// `{"kind": "completed"}` or `{"kind": "diverged", "reason": …, "t_s": …, "detail": …}`.
    #[pyo3(get)]
    termination: Py<PyAny>,
    /// The contents of `metrics.json` as a nested dict.
    #[pyo3(get)]
    metrics: Py<PyAny>,
    /// Column name → 1-D float64 numpy array, the rows `trace.csv` holds.
    #[pyo3(get)]
    trace: Py<PyDict>,
    /// The scenario as run (with the `controller` override, if one was given).
    #[pyo3(get)]
    scenario: Py<PyScenario>,
}

#[pymethods]
impl PyRun {
    /// The trace as a `pandas.DataFrame`, columns in `trace.csv` order.
    ///
    /// # Errors
    /// `ImportError` if pandas is not installed.
    fn trace_frame<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            PyImportError::new_err(format!(
                "Run.trace_frame() needs pandas (pip install pandas); Run.trace has the same \
                 columns as numpy arrays ({e})"
            ))
        })?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("columns", PyList::new(py, TRACE_COLUMNS)?)?;
        pandas.call_method("DataFrame", (self.trace.bind(py),), Some(&kwargs))
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let kind = self
            .termination
            .bind(py)
            .get_item("kind")
            .and_then(|k| k.extract::<String>())
            .unwrap_or_default();
        format!("Run({kind}, {} trace rows)", self.rows(py))
    }
}

impl PyRun {
    fn rows(&self, py: Python<'_>) -> usize {
        self.trace
            .bind(py)
            .get_item(TRACE_COLUMNS[0])
            .ok()
            .flatten()
            .and_then(|a| a.len().ok())
            .unwrap_or(0)
    }
}

/// What the simulation hands back to Python: no Python objects, so it is made with the GIL
/// released.
struct RunData {
    metrics_json: String,
    /// The trace rows `trace.csv` holds, row-major: `rows` × `TRACE_COLUMNS.len()`.
    table: Vec<f64>,
    rows: usize,
}

/// Why [`simulate`] failed.
enum SimulateError {
    Config(quadctl::error::ConfigError),
    Output(String),
}

/// The rows `trace.csv` holds (every `log_every`-th and the last), row-major in
/// [`TRACE_COLUMNS`] order: one allocation, written in sequence.
///
/// SWITCH(cli): the row selection is `output::write_trace`'s; take it from the library (with
/// `TRACE_COLUMNS`) once it lives there.
fn table(rows: &[TraceRow], log_every: u64) -> (Vec<f64>, usize) {
    let every = log_every.max(1) as usize;
    let last = rows.len().saturating_sub(1);
    let selected = |i: usize| i.is_multiple_of(every) || i == last;
    let n = (0..rows.len()).filter(|&i| selected(i)).count();
    let mut table = Vec::with_capacity(n * TRACE_COLUMNS.len());
    for (i, r) in rows.iter().enumerate() {
        if selected(i) {
            table.extend_from_slice(&output::row_values(r));
        }
    }
    (table, n)
}

fn simulate(s: &Scenario) -> Result<RunData, SimulateError> {
    let mut sim = s.build().map_err(SimulateError::Config)?;
    let run = sim.run();
    let m = quadctl::metrics::compute(&run.trace, &run.control_times);
    let metrics_json = output::metrics_json(s, &run.termination, &m)
        .map_err(|e| SimulateError::Output(format!("{e:#}")))?;
    let (table, rows) = table(&run.trace.rows, s.simulation.log_every);
    Ok(RunData {
        metrics_json,
        table,
        rows,
    })
}

/// Runs `scenario` (with `controller.kind` set to `controller` if given) with the GIL released.
/// A run that diverges is a result (see `termination`), not an exception.
///
/// # Errors
/// `ScenarioError` for an unknown controller; `RuntimeError` if Rust panicked (a bug).
#[pyfunction]
#[pyo3(signature = (scenario, controller = None))]
pub fn run(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
    controller: Option<&str>,
) -> PyResult<PyRun> {
    let scenario: Bound<'_, PyScenario> = match controller {
        Some(c) => {
            let key = "controller.kind";
            let set = assignment(py, key, &toml::Value::String(c.to_string()))?;
            Bound::new(
                py,
                scenario
                    .get()
                    .with_assignments(py, [(set, key.to_string())])?,
            )?
        }
        None => scenario.clone(),
    };
    let s = scenario.get().scenario.clone();
    let data = py.detach(move || catch(move || simulate(&s)))?;
    let data = match data {
        Ok(d) => d,
        Err(SimulateError::Config(e)) => {
            return Err(scenario_error(
                py,
                e.to_string(),
                Some(e.key.clone()),
                e.rule.to_string(),
            ))
        }
        Err(SimulateError::Output(e)) => return Err(PyRuntimeError::new_err(e)),
    };
    let metrics = py
        .import("json")?
        .call_method1("loads", (data.metrics_json,))?;
    let termination = metrics.get_item("termination")?.call_method0("copy")?;
    // One (rows, columns) array; the trace's columns are views of it (strided by one row).
    let table = PyArray1::from_vec(py, data.table).reshape([data.rows, TRACE_COLUMNS.len()])?;
    let trace = PyDict::new(py);
    let all = PySlice::full(py);
    for (c, name) in TRACE_COLUMNS.iter().enumerate() {
        trace.set_item(name, table.get_item((&all, c))?)?;
    }
    Ok(PyRun {
        termination: termination.unbind(),
        metrics: metrics.unbind(),
        trace: trace.unbind(),
        scenario: scenario.unbind(),
    })
}
