//! `quadctl.run`: one scenario, run with the GIL released; its termination, metrics (the same
//! as the CLI's `metrics.json`) and trace (numpy arrays by `trace.csv` column).

use crate::error::scenario_error;
use crate::guard::catch;
use crate::scenario::{assignment, PyScenario};
use numpy::{PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyImportError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quadctl::error::ConfigError;
use quadctl::metrics::{self, Metrics, MetricsFile, TimingFile};
use quadctl::scenario::Scenario;
use quadctl::sim::{RunOutput, Trace, TraceColumns};
use std::mem::MaybeUninit;

/// The result of [`run`].
#[pyclass(name = "Run", module = "quadctl", frozen)]
pub struct PyRun {
    /// `{"kind": "completed"}` or `{"kind": "diverged", "reason": …, "t_s": …, "detail": …}`.
    #[pyo3(get)]
    termination: Py<PyAny>,
    /// The contents of `metrics.json` as a nested dict.
    #[pyo3(get)]
    metrics: Py<PyAny>,
    /// The contents of `timing.json` (measured control times, not reproducible) as a dict.
    #[pyo3(get)]
    timing: Py<PyAny>,
    /// Column name → 1-D float64 numpy array, the rows `trace.csv` holds.
    #[pyo3(get)]
    trace: Py<PyDict>,
    /// The trace's column names, in `trace.csv` order.
    columns: Vec<&'static str>,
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
        kwargs.set_item("columns", PyList::new(py, &self.columns)?)?;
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
            .get_item(self.columns[0])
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
    timing_json: String,
    /// The run itself: its trace is copied into numpy afterwards.
    run: RunOutput,
}

/// Why [`simulate`] failed.
enum SimulateError {
    Config(quadctl::error::ConfigError),
    Output(String),
}

/// What `quadctl run` computes before it writes its files
/// ([`quadctl::sim::Simulation::run_logged`]).
fn run_thinned(s: &Scenario) -> Result<(RunOutput, Metrics), ConfigError> {
    Ok(s.build()?.run_logged(s.simulation.log_every))
}

fn simulate(s: &Scenario) -> Result<RunData, SimulateError> {
    let (run, m) = run_thinned(s).map_err(SimulateError::Config)?;
    let times = metrics::control_time(&run.control_times);
    let output = |e: serde_json::Error| SimulateError::Output(e.to_string());
    let metrics_json = MetricsFile::new(s, &run.termination, &m)
        .to_json()
        .map_err(output)?;
    let timing_json = TimingFile::new(s, &run, &times).to_json().map_err(output)?;
    Ok(RunData {
        metrics_json,
        timing_json,
        run,
    })
}

/// Rows transposed at a time by [`fill_columns`]: 256 rows of ~50 values (~100 kB) stay in
/// the cache while each column's 2 kB run is written.
const BLOCK_ROWS: usize = 256;

/// Writes the rows `trace.csv` holds (every `log_every`-th and the last) into `table`, column
/// after column (`columns.len()` columns of `n` values each; `n` is the logged row count), a
/// block of rows at a time so that the writes run along the columns.
fn fill_columns(
    trace: &Trace,
    columns: &TraceColumns,
    log_every: u64,
    n: usize,
    table: &mut [MaybeUninit<f64>],
) {
    let width = columns.len();
    let mut block: Vec<f64> = Vec::with_capacity(BLOCK_ROWS * width);
    let mut rows = trace.logged_rows(log_every);
    let mut start = 0;
    loop {
        block.clear();
        for r in rows.by_ref().take(BLOCK_ROWS) {
            columns.extend_row(r, &mut block);
        }
        let count = block.len() / width.max(1);
        if count == 0 {
            break;
        }
        for (c, column) in table.chunks_exact_mut(n).enumerate() {
            for (slot, row) in column[start..start + count]
                .iter_mut()
                .zip(block.chunks_exact(width))
            {
                slot.write(row[c]);
            }
        }
        start += count;
    }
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
    let log_every = s.simulation.log_every;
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
    let json = py.import("json")?;
    let metrics = json.call_method1("loads", (data.metrics_json,))?;
    let timing = json.call_method1("loads", (data.timing_json,))?;
    let termination = metrics.get_item("termination")?.call_method0("copy")?;

    // The trace: one (columns, rows) array that numpy allocates (for a large array numpy asks
    // the kernel for huge pages, so filling it costs a few page faults, not thousands), filled
    // with the GIL released; each column is a contiguous view of one of its rows.
    let trace_columns = data.run.trace_columns();
    let names: Vec<&'static str> = trace_columns.names().collect();
    let rows = data.run.trace.logged_rows(log_every).count();
    // SAFETY: `new` leaves the data uninitialised; it is only written, through `MaybeUninit`
    // slots, and `fill_columns` writes every element (each of the `names.len()` columns gets
    // all `rows` logged rows) before Python can see the array (if it panicked, the array is
    // dropped unseen).
    let table = unsafe { PyArray2::<f64>::new(py, [names.len(), rows], false) };
    {
        // SAFETY: the array was created just above, C-contiguous with `names.len() * rows`
        // elements, and no Python code has seen it yet, so this is the only reference to its
        // data while it is filled.
        let slice = unsafe {
            std::slice::from_raw_parts_mut(
                table.data().cast::<MaybeUninit<f64>>(),
                names.len() * rows,
            )
        };
        let run = data.run;
        py.detach(move || {
            catch(move || fill_columns(&run.trace, &trace_columns, log_every, rows, slice))
        })?;
    }
    let trace = PyDict::new(py);
    for (c, name) in names.iter().enumerate() {
        trace.set_item(name, table.get_item(c)?)?;
    }
    Ok(PyRun {
        termination: termination.unbind(),
        metrics: metrics.unbind(),
        timing: timing.unbind(),
        trace: trace.unbind(),
        columns: names,
        scenario: scenario.unbind(),
    })
}

/// Measurement hook (`crates/quadctl-py/bench/speed.py`): the wall time [s] of what
/// `quadctl run` does before it writes its files (build, the run with its thinned rows and
/// online metrics, control-time statistics), with the GIL released, so that `run` can be
/// compared with it in one process.
///
/// # Errors
/// `ScenarioError` if the scenario does not build; `RuntimeError` if Rust panicked.
#[pyfunction]
#[pyo3(name = "_time_simulation")]
pub fn time_simulation(py: Python<'_>, scenario: &Bound<'_, PyScenario>) -> PyResult<f64> {
    let s = scenario.get().scenario.clone();
    let timed = py.detach(move || {
        catch(move || {
            let start = std::time::Instant::now();
            let (run, m) = run_thinned(&s)?;
            let times = metrics::control_time(&run.control_times);
            std::hint::black_box((&m, &times));
            drop(run);
            Ok::<f64, ConfigError>(start.elapsed().as_secs_f64())
        })
    })?;
    timed.map_err(|e| scenario_error(py, e.to_string(), Some(e.key.clone()), e.rule.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadctl::sim::{ColumnGroup, BASE_COLUMNS};

    /// A trace of `n` rows whose values differ from row to row.
    fn trace(n: u64) -> Trace {
        let mut scenario: Scenario =
            toml::from_str(quadctl::scenario::builtin::find("circle").unwrap()).unwrap();
        scenario.duration_s = n as f64 * 0.001;
        let trace = scenario.build().unwrap().run().trace;
        assert_eq!(trace.rows.len() as u64, n + 1);
        trace
    }

    /// Column `c` of every logged row, read through `extend_row` one row at a time.
    fn expected(trace: &Trace, columns: &TraceColumns, log_every: u64) -> Vec<Vec<f64>> {
        let rows: Vec<Vec<f64>> = trace
            .logged_rows(log_every)
            .map(|r| {
                let mut v = Vec::new();
                columns.extend_row(r, &mut v);
                v
            })
            .collect();
        (0..columns.len())
            .map(|c| rows.iter().map(|r| r[c]).collect())
            .collect()
    }

    #[test]
    fn columns_hold_the_logged_rows_across_blocks() {
        const EXTRA: ColumnGroup = ColumnGroup {
            names: &["t_twice"],
            fill: |row, out| out[0] = 2.0 * row.t,
        };
        // 600 steps: more than two blocks of rows, with a partial last block.
        let trace = trace(600);
        for columns in [
            TraceColumns::default(),
            TraceColumns::new(&[BASE_COLUMNS, EXTRA]),
        ] {
            for log_every in [1, 7, 1000] {
                let n = trace.logged_rows(log_every).count();
                let mut table = vec![MaybeUninit::new(f64::NAN); n * columns.len()];
                fill_columns(&trace, &columns, log_every, n, &mut table);
                // SAFETY: every slot was initialised (to NaN, then to its value).
                let table: Vec<f64> = table.iter().map(|v| unsafe { v.assume_init() }).collect();
                let got: Vec<Vec<f64>> = table.chunks_exact(n).map(<[f64]>::to_vec).collect();
                let want = expected(&trace, &columns, log_every);
                // Bit for bit (the values include no NaN, so == is exact here).
                assert_eq!(
                    got,
                    want,
                    "log_every {log_every}, {} columns",
                    columns.len()
                );
            }
        }
    }
}
