//! The flight-controller trait the simulator flies (docs/extending.md §2): any law that turns a
//! [`Measurement`] and a [`Reference`] into an [`Actuation`] on its own period.

use crate::error::ControlError;
use crate::signals::{Actuation, ActuationLevel, Diagnostics, Measurement, Reference};
use nalgebra::Vector3;

/// What an update leaves for the trace: the controller's columns of the trace layout
/// (docs/simulation.md §3), the same for every controller so that runs compare column by
/// column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlRecord {
    /// The attitude the attitude loop tracks, η_r \[rad\] (the cascade: the filter's output).
    pub attitude_ref: Vector3<f64>,
    /// The attitude the outer loop commands, η_c \[rad\] (before any filter).
    pub attitude_cmd: Vector3<f64>,
    /// Commanded thrust U1 \[N\].
    pub thrust_cmd: f64,
    /// Commanded torque \[N·m\] in the controller's own coordinates (the paper's laws: the
    /// generalised torque τ_ηa; others: the body torque). The IADU indexes are on these.
    pub torque_cmd: Vector3<f64>,
    /// The update ran the outer (position) loop.
    pub outer_update: bool,
    /// At that outer update the controller clamped U1 to its limits.
    pub thrust_limited: bool,
    /// At that outer update the controller limited the tilt.
    pub tilt_limited: bool,
}

impl ControlRecord {
    /// Nothing commanded yet, the attitude references at `eta` \[rad\].
    pub fn at_rest(eta: Vector3<f64>) -> Self {
        Self {
            attitude_ref: eta,
            attitude_cmd: eta,
            thrust_cmd: 0.0,
            torque_cmd: Vector3::zeros(),
            outer_update: false,
            thrust_limited: false,
            tilt_limited: false,
        }
    }
}

/// The values of a controller's own trace columns ([`ControlColumns`]) on one row: the
/// reference's flat outputs beyond position and velocity, the commanded wrench, and what the
/// controller adds ([`Controller::fill_row`]); zero where a controller has no such columns.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlRow {
    /// p̈_r [m/s²].
    pub acceleration_ref: Vector3<f64>,
    /// p_r⁽³⁾ [m/s³].
    pub jerk_ref: Vector3<f64>,
    /// p_r⁽⁴⁾ [m/s⁴].
    pub snap_ref: Vector3<f64>,
    /// ψ̇_r \[rad/s\].
    pub yaw_rate_ref: f64,
    /// ψ̈_r [rad/s²].
    pub yaw_acceleration_ref: f64,
    /// Commanded collective thrust U1 \[N\].
    pub thrust_cmd: f64,
    /// Commanded body torque τ \[N·m\].
    pub torque_cmd: Vector3<f64>,
    /// INDI's filtered angular acceleration ω̇_f [rad/s²] (S39).
    pub alpha_filtered: Vector3<f64>,
}

/// A controller's own trace columns: their names and how a [`ControlRow`] fills them.
#[derive(Clone, Copy)]
pub struct ControlColumns {
    /// Column names, in order.
    pub names: &'static [&'static str],
    /// Writes the values of `row` into `out` (`names.len()` entries).
    pub fill: fn(&ControlRow, &mut [f64]),
}

impl std::fmt::Debug for ControlColumns {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ControlColumns")
            .field("names", &self.names)
            .finish_non_exhaustive()
    }
}

/// The flat outputs and the commanded body wrench (docs/simulation.md §3): what a run of the
/// SE(3) or PX4 law needs to be replayed against another implementation; then INDI's ω̇_f.
const FLAT_WRENCH_INDI_NAMES: [&str; 18] = [
    "ax_ref_m_s2",
    "ay_ref_m_s2",
    "az_ref_m_s2",
    "jx_ref_m_s3",
    "jy_ref_m_s3",
    "jz_ref_m_s3",
    "sx_ref_m_s4",
    "sy_ref_m_s4",
    "sz_ref_m_s4",
    "psi_dot_ref_rad_s",
    "psi_ddot_ref_rad_s2",
    "u1_cmd_n",
    "tau_x_cmd_n_m",
    "tau_y_cmd_n_m",
    "tau_z_cmd_n_m",
    "alpha_f_x_rad_s2",
    "alpha_f_y_rad_s2",
    "alpha_f_z_rad_s2",
];

/// The first 15 of [`FLAT_WRENCH_INDI_NAMES`]: without ω̇_f.
const FLAT_WRENCH_NAMES: &[&str] = FLAT_WRENCH_INDI_NAMES.split_at(15).0;

fn fill_flat_wrench(r: &ControlRow, out: &mut [f64]) {
    let v = [
        r.acceleration_ref.x,
        r.acceleration_ref.y,
        r.acceleration_ref.z,
        r.jerk_ref.x,
        r.jerk_ref.y,
        r.jerk_ref.z,
        r.snap_ref.x,
        r.snap_ref.y,
        r.snap_ref.z,
        r.yaw_rate_ref,
        r.yaw_acceleration_ref,
        r.thrust_cmd,
        r.torque_cmd.x,
        r.torque_cmd.y,
        r.torque_cmd.z,
        r.alpha_filtered.x,
        r.alpha_filtered.y,
        r.alpha_filtered.z,
    ];
    let n = out.len().min(v.len());
    out[..n].copy_from_slice(&v[..n]);
}

impl ControlColumns {
    /// The flat outputs to the snap, ψ̇_r, ψ̈_r and the commanded body wrench.
    pub const FLAT_WRENCH: Self = Self {
        names: FLAT_WRENCH_NAMES,
        fill: fill_flat_wrench,
    };

    /// [`ControlColumns::FLAT_WRENCH`] and INDI's filtered angular acceleration ω̇_f.
    pub const FLAT_WRENCH_INDI: Self = Self {
        names: &FLAT_WRENCH_INDI_NAMES,
        fill: fill_flat_wrench,
    };
}

/// The input check every built-in law makes first: a measurement or reference that is not
/// finite is refused, naming `controller`.
///
/// # Errors
/// [`ControlError::NonFiniteInput`] naming `measurement` or `reference`.
pub fn check_inputs(
    controller: &'static str,
    measurement: &Measurement,
    reference: &Reference,
) -> Result<(), ControlError> {
    if !measurement.is_finite() {
        return Err(ControlError::NonFiniteInput {
            controller,
            what: "measurement",
        });
    }
    if !reference.is_finite() {
        return Err(ControlError::NonFiniteInput {
            controller,
            what: "reference",
        });
    }
    Ok(())
}

/// A whole flight controller as the simulator drives it.
///
/// The simulator calls [`Controller::update`] every [`Controller::period`] (a multiple of the
/// plant step, checked when the simulation is built) with the latest measurement and the
/// reference at that instant, and holds the [`Actuation`] until the next update. A controller
/// that runs several loops (the cascade: position every Δt, attitude every h_att) counts them
/// inside.
pub trait Controller: Send + std::fmt::Debug {
    /// The `controller.kind` word of this controller (named in errors and outputs).
    fn name(&self) -> &str;

    /// The time between updates \[s\].
    fn period(&self) -> f64;

    /// Which kind of actuation it commands (the plant must accept it).
    fn level(&self) -> ActuationLevel {
        ActuationLevel::Wrench
    }

    /// Zeroes its state before a run, from the first measurement.
    fn reset(&mut self, measurement: &Measurement);

    /// One update at `t` \[s\]: the command for this instant, then the controller's state
    /// advanced by one period.
    ///
    /// # Errors
    /// A [`ControlError`] when an input or a computed value is not finite, or a matrix cannot
    /// be factorised; the simulator then ends the run `controller_error`.
    fn update(
        &mut self,
        t: f64,
        measurement: &Measurement,
        reference: &Reference,
    ) -> Result<Actuation, ControlError>;

    /// The trace values of the last update (the values in force until the next one).
    fn record(&self) -> ControlRecord;

    /// The trace values on a row where the controller did not run although its state moved on
    /// since its last update (the last row of a run): the cascade shows its filter's next
    /// reference. By default, [`Controller::record`].
    fn record_between(&self) -> ControlRecord {
        self.record()
    }

    /// Its own statistics of the run so far (the E-SSPC's QP statistics, S30–S32), read back
    /// by type ([`Diagnostics::get`]); none by default.
    fn diagnostics(&self) -> Diagnostics {
        Diagnostics::none()
    }

    /// Its own trace columns after the plant's (none by default: the paper's laws keep the
    /// columns every run has).
    fn columns(&self) -> Option<ControlColumns> {
        None
    }

    /// Writes its own values of the row (beyond the reference and the commanded wrench, which
    /// the simulator fills) into `row`; called only for a controller with
    /// [`Controller::columns`]. Nothing by default.
    fn fill_row(&self, _row: &mut ControlRow) {}
}
