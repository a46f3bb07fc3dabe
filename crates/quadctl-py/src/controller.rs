//! A controller written in Python (docs/python.md §3): any object with
//! `update(t, measurement, reference)` returning `{"thrust": f, "torque": (x, y, z)}` or
//! `{"rotor_speeds": (w1, w2, w3, w4)}`, and optionally `reset(measurement)`, `period_s` and
//! `commands = "rotor_speeds"`. The plant, wind, sensing and metrics stay in Rust; the GIL is
//! taken only around each call. An exception (or a return value that is not a command) ends the
//! run `controller_error` with the Python message.

use nalgebra::{Vector3, Vector4};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadctl::control::{ControlRecord, Controller};
use quadctl::error::ControlError;
use quadctl::signals::{Actuation, ActuationLevel, Measurement, Reference};

/// What a Python controller receives as its measurement: read-only numpy arrays, made when
/// read.
#[pyclass(name = "Measurement", module = "quadctl", frozen)]
pub struct PyMeasurement(Measurement);

fn vec3<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

#[pymethods]
impl PyMeasurement {
    /// When the state was sampled [s].
    #[getter]
    fn t(&self) -> f64 {
        self.0.t
    }
    /// Position [m], inertial frame (z up).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.position)
    }
    /// Velocity [m/s], inertial frame.
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.velocity)
    }
    /// Attitude quaternion (w, x, y, z), body → inertial.
    #[getter]
    fn attitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let q = self.0.attitude.quaternion();
        PyArray1::from_slice(py, &[q.w, q.i, q.j, q.k])
    }
    /// Body rate ω [rad/s], body frame.
    #[getter]
    fn body_rate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.body_rate)
    }
    /// Euler angles (φ, θ, ψ) [rad].
    #[getter]
    fn eta<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.eta)
    }
    /// Euler rates [rad/s].
    #[getter]
    fn eta_dot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.eta_dot)
    }
    /// Measured rotor speeds [rad/s] on a plant with rotors, else None.
    #[getter]
    fn rotor_speeds<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.0
            .rotor_speeds
            .map(|w| PyArray1::from_slice(py, w.as_slice()))
    }
    /// The thrust [N] the plant applied after the last command.
    #[getter]
    fn applied_thrust(&self) -> f64 {
        self.0.feedback.thrust
    }
    /// The body torque [N·m] the plant applied after the last command.
    #[getter]
    fn applied_torque<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.feedback.torque_body)
    }
    fn __repr__(&self) -> String {
        format!(
            "Measurement(t={}, position={:?}, eta={:?})",
            self.0.t,
            self.0.position.as_slice(),
            self.0.eta.as_slice()
        )
    }
}

/// What a Python controller receives as its reference: the flat outputs, read-only numpy
/// arrays made when read.
#[pyclass(name = "Reference", module = "quadctl", frozen)]
pub struct PyReference(Reference);

#[pymethods]
impl PyReference {
    /// Position [m].
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.position)
    }
    /// Velocity [m/s].
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.velocity)
    }
    /// Acceleration [m/s²].
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.acceleration)
    }
    /// Jerk [m/s³].
    #[getter]
    fn jerk<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.jerk)
    }
    /// Snap [m/s⁴].
    #[getter]
    fn snap<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3(py, &self.0.snap)
    }
    /// Yaw ψ [rad].
    #[getter]
    fn yaw(&self) -> f64 {
        self.0.yaw
    }
    /// Yaw rate [rad/s].
    #[getter]
    fn yaw_rate(&self) -> f64 {
        self.0.yaw_rate
    }
    /// Yaw acceleration [rad/s²].
    #[getter]
    fn yaw_acceleration(&self) -> f64 {
        self.0.yaw_acceleration
    }
    fn __repr__(&self) -> String {
        format!(
            "Reference(position={:?}, yaw={})",
            self.0.position.as_slice(),
            self.0.yaw
        )
    }
}

/// A Python object flown as a [`Controller`].
pub struct PyController {
    object: Py<PyAny>,
    period: f64,
    level: ActuationLevel,
    has_reset: bool,
    record: ControlRecord,
    /// An exception `reset` raised, reported by the first update.
    pending: Option<String>,
}

impl std::fmt::Debug for PyController {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PyController")
            .field("period", &self.period)
            .finish_non_exhaustive()
    }
}

/// `true` if `object` has a callable `update`.
pub fn is_controller(object: &Bound<'_, PyAny>) -> bool {
    object
        .getattr("update")
        .map(|u| u.is_callable())
        .unwrap_or(false)
}

impl PyController {
    /// Wraps `object`; its period is `period_s` if it has one, else `default_period` [s].
    ///
    /// # Errors
    /// `ValueError` for a `period_s` that is not a number or a `commands` that is neither
    /// `"wrench"` nor `"rotor_speeds"`.
    pub fn new(object: &Bound<'_, PyAny>, default_period: f64) -> PyResult<Self> {
        let period = match object.getattr_opt("period_s")? {
            Some(p) => p
                .extract::<f64>()
                .map_err(|_| PyValueError::new_err("controller.period_s must be a number [s]"))?,
            None => default_period,
        };
        let level = match object.getattr_opt("commands")? {
            None => ActuationLevel::Wrench,
            Some(c) => match c.extract::<String>()?.as_str() {
                "wrench" => ActuationLevel::Wrench,
                "rotor_speeds" => ActuationLevel::RotorSpeeds,
                other => {
                    return Err(PyValueError::new_err(format!(
                        "controller.commands must be \"wrench\" or \"rotor_speeds\", got {other:?}"
                    )))
                }
            },
        };
        let has_reset = object
            .getattr_opt("reset")?
            .is_some_and(|r| r.is_callable());
        Ok(Self {
            object: object.clone().unbind(),
            period,
            level,
            has_reset,
            record: ControlRecord::at_rest(Vector3::zeros()),
            pending: None,
        })
    }

    /// The command in a returned dict, and the record of it for the trace.
    fn command(
        &self,
        out: &Bound<'_, PyAny>,
        m: &Measurement,
    ) -> PyResult<(Actuation, ControlRecord)> {
        let dict = out.cast::<PyDict>().map_err(|_| {
            PyValueError::new_err(
                "update must return a dict: {\"thrust\": f, \"torque\": (x, y, z)} or \
                 {\"rotor_speeds\": (w1, w2, w3, w4)}",
            )
        })?;
        let get = |key: &str| dict.get_item(key);
        let attitude_ref = match get("attitude_ref")? {
            Some(a) => Vector3::from(a.extract::<[f64; 3]>()?),
            None => m.eta,
        };
        let record = |thrust: f64, torque: Vector3<f64>| ControlRecord {
            attitude_ref,
            attitude_cmd: attitude_ref,
            thrust_cmd: thrust,
            torque_cmd: torque,
            outer_update: true,
            thrust_limited: false,
            tilt_limited: false,
        };
        if let Some(w) = get("rotor_speeds")? {
            // No wrench was commanded: the command columns (and their IADU) stay at zero.
            let w = Vector4::from(w.extract::<[f64; 4]>()?);
            return Ok((Actuation::RotorSpeeds(w), record(0.0, Vector3::zeros())));
        }
        let (Some(thrust), Some(torque)) = (get("thrust")?, get("torque")?) else {
            return Err(PyValueError::new_err(
                "update returned a dict without \"thrust\" and \"torque\" (or \"rotor_speeds\")",
            ));
        };
        let thrust: f64 = thrust.extract()?;
        let torque = Vector3::from(torque.extract::<[f64; 3]>()?);
        Ok((Actuation::Wrench { thrust, torque }, record(thrust, torque)))
    }
}

/// A Python exception as the controller's error: `"ValueError: the message"`.
fn external(e: PyErr, py: Python<'_>) -> ControlError {
    let kind = e
        .get_type(py)
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "Exception".into());
    ControlError::External {
        controller: "python".into(),
        message: format!("{kind}: {}", e.value(py)),
    }
}

impl Controller for PyController {
    fn name(&self) -> &str {
        "python"
    }

    fn period(&self) -> f64 {
        self.period
    }

    fn level(&self) -> ActuationLevel {
        self.level
    }

    fn reset(&mut self, m: &Measurement) {
        self.record = ControlRecord::at_rest(m.eta);
        self.pending = None;
        if self.has_reset {
            Python::attach(|py| {
                let result = Bound::new(py, PyMeasurement(*m))
                    .and_then(|pm| self.object.call_method1(py, "reset", (pm,)));
                if let Err(e) = result {
                    self.pending = Some(match external(e, py) {
                        ControlError::External { message, .. } => message,
                        other => other.to_string(),
                    });
                }
            });
        }
    }

    fn update(
        &mut self,
        t: f64,
        m: &Measurement,
        r: &Reference,
    ) -> Result<Actuation, ControlError> {
        if let Some(message) = self.pending.take() {
            return Err(ControlError::External {
                controller: "python".into(),
                message,
            });
        }
        let result = Python::attach(|py| {
            let call = || -> PyResult<(Actuation, ControlRecord)> {
                let pm = Bound::new(py, PyMeasurement(*m))?;
                let pr = Bound::new(py, PyReference(*r))?;
                let out = self.object.bind(py).call_method1("update", (t, pm, pr))?;
                self.command(&out, m)
            };
            call().map_err(|e| external(e, py))
        });
        match result {
            Ok((actuation, record)) => {
                self.record = record;
                Ok(actuation)
            }
            Err(e) => {
                self.record.thrust_cmd = f64::NAN;
                Err(e)
            }
        }
    }

    fn record(&self) -> ControlRecord {
        self.record
    }
}
