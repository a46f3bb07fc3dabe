//! `quadctl.run`: one scenario, run with the GIL released; its termination, metrics (the same
//! as the CLI's `metrics.json`) and trace (numpy arrays by `trace.csv` column).

use crate::controller::{is_controller, PyController};
use crate::error::scenario_error;
use crate::frame::data_frame;
use crate::guard::catch;
use crate::scenario::{assignment, PyScenario};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyMemoryError, PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadctl::error::ConfigError;
use quadctl::metrics::{self, Metrics};
use quadctl::output::{MetricsFile, TimingFile};
use quadctl::scenario::Scenario;
use quadctl::sim::{ColumnWriter, RunOutput, Simulation, Trace};
use std::mem::MaybeUninit;

/// The result of [`run`].
#[pyclass(name = "Run", module = "quadctl", frozen)]
pub struct PyRun {
    /// How the run ended: a `quadctl.Termination` (`kind` `completed`, `diverged` or
    /// `controller_error`, with `t_s`, `reason`, `detail`), which also reads as the dict
    /// `metrics.json` holds (`{"kind": "completed"}`).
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
    /// The trace as a `pandas.DataFrame`, one column per `trace.csv` column, in its order
    /// (pandas is imported here, not before).
    ///
    /// # Errors
    /// `ImportError` saying how to install pandas if it is not installed.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        data_frame(py, "Run.to_pandas()", self.trace.bind(py), &self.columns)
    }

    /// The same as `to_pandas` (its first name).
    ///
    /// # Errors
    /// As `to_pandas`.
    fn trace_frame<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        data_frame(py, "Run.trace_frame()", self.trace.bind(py), &self.columns)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let kind = self
            .termination
            .bind(py)
            .getattr("kind")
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
    /// Trace rows written into the table.
    rows: usize,
}

/// What `quadctl run` computes before it writes its files ([`metrics::run_scored`]).
fn run_thinned(s: &Scenario) -> Result<(RunOutput, Metrics), ConfigError> {
    Ok(metrics::run_scored(
        &mut s.build()?,
        metrics::Keep::Logged(s.simulation.log_every),
    ))
}

/// Runs `sim` (built from `s`) with the metrics accumulated online and the rows `trace.csv`
/// holds written straight into `table` ([`ColumnWriter`]: `rows` slots per column, in
/// `sim.trace_columns()` order), the same rows and metrics as [`run_thinned`]. Slots past
/// the rows of a run cut short are set to NaN, so no slot is left unwritten.
fn simulate(
    s: &Scenario,
    mut sim: Simulation,
    rows: usize,
    table: &mut [MaybeUninit<f64>],
) -> Result<RunData, String> {
    let h = sim.timing().plant_step();
    let mut writer = ColumnWriter::new(sim.trace_columns(), s.simulation.log_every, rows, table)
        .map_err(|e| e.to_string())?;
    let (end, m) = metrics::run_scored_into(&mut sim, &mut writer);
    // The controller flown (a Python controller is not the scenario's kind).
    let flown = sim.controller().name().to_string();
    let (written, _) = writer.finish();
    if written < rows {
        // `rows` ≥ 1 here (written < rows).
        for column in table.chunks_exact_mut(rows) {
            for slot in &mut column[written..] {
                slot.write(f64::NAN);
            }
        }
    }
    let run = RunOutput::new(
        Trace {
            rows: Vec::new(),
            plant_step: h,
        },
        end,
    );
    let times = metrics::control_time(&run.control_times);
    let json = |e: serde_json::Error| e.to_string();
    let mut metrics_file =
        MetricsFile::new(s, &run.termination, &m).with_controller(&run.controller);
    metrics_file.controller = &flown;
    let metrics_json = metrics_file.to_json().map_err(json)?;
    let mut timing_file = TimingFile::new(s, &run, &times);
    timing_file.controller = &flown;
    let timing_json = timing_file.to_json().map_err(json)?;
    Ok(RunData {
        metrics_json,
        timing_json,
        rows: written,
    })
}

/// Runs `scenario` with the GIL released: with `controller.kind` set to `controller` if it is a
/// kind word, or flying `controller` itself if it is an object with `update(t, measurement,
/// reference)` (a Python controller, [`PyController`]; the GIL is taken only around its calls).
/// A run that diverges is a result (see `termination`), not an exception; so is an exception in
/// a Python controller (`controller_error`, with its message).
///
/// # Errors
/// `ScenarioError` for an unknown controller kind or a Python controller the plant cannot take
/// or whose period is off the grid; `RuntimeError` if Rust panicked (a bug).
#[pyfunction]
#[pyo3(signature = (scenario, controller = None))]
pub fn run(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
    controller: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyRun> {
    let flown = match controller {
        Some(c) if is_controller(c) => Some(c),
        _ => None,
    };
    let word = match controller {
        Some(c) if flown.is_none() => Some(c.extract::<String>().map_err(|_| {
            PyTypeError::new_err(
                "controller must be a kind word (str) or an object with update(t, measurement, reference)",
            )
        })?),
        _ => None,
    };
    let scenario: Bound<'_, PyScenario> = match word.as_deref() {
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
    let config_error =
        |e: ConfigError| scenario_error(py, e.to_string(), Some(e.key.clone()), e.rule.to_string());
    let mut sim = s.build().map_err(config_error)?;
    if let Some(object) = flown {
        let controller = PyController::new(object, s.timing.attitude_step_s)?;
        sim = sim
            .with_controller(Box::new(controller))
            .map_err(config_error)?;
    }
    let trace_columns = sim.trace_columns();
    let names: Vec<&'static str> = trace_columns.names().collect();
    let capacity = ColumnWriter::rows_for(sim.timing().steps(), s.simulation.log_every);

    // The trace: one (columns, rows) table in a Rust vector, written row block by row block
    // while the run goes, with the GIL released, then handed to numpy without a copy; each
    // column is a contiguous view of one of its rows. (A vector from Rust's allocator reuses
    // the memory of the previous run's table; an array numpy allocates is fresh pages, whose
    // faults every run paid: 1.10× the CLI's simulation time, against 1.06× this way.)
    let len = names.len() * capacity;
    let mut storage: Vec<f64> = Vec::new();
    storage.try_reserve_exact(len).map_err(|_| {
        PyMemoryError::new_err(format!(
            "no memory for a trace of {} columns × {capacity} rows",
            names.len()
        ))
    })?;
    let (mut storage, data) = py.detach(move || {
        catch(move || {
            let data = simulate(&s, sim, capacity, &mut storage.spare_capacity_mut()[..len]);
            (storage, data)
        })
    })?;
    // An error here is one of writing the output (it cannot happen for a built scenario).
    let data = data.map_err(PyRuntimeError::new_err)?;
    // SAFETY: the capacity is at least `len`, and `simulate` returned Ok, so it wrote every one
    // of the first `len` slots (the rows of the run, then NaN after a run cut short).
    unsafe { storage.set_len(len) };
    let table = PyArray1::from_vec(py, storage).reshape([names.len(), capacity])?;
    let json = py.import("json")?;
    let metrics = json.call_method1("loads", (data.metrics_json,))?;
    let timing = json.call_method1("loads", (data.timing_json,))?;
    let termination = py
        .import("quadctl._results")?
        .getattr("Termination")?
        .call_method1("_from_record", (metrics.get_item("termination")?,))?;
    let trace = PyDict::new(py);
    for (c, name) in names.iter().enumerate() {
        let column = table.get_item(c)?;
        let column = if data.rows < capacity {
            column.get_item(pyo3::types::PySlice::new(py, 0, data.rows as isize, 1))?
        } else {
            column
        };
        trace.set_item(name, column)?;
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
