//! The columns of a run's trace as `trace.csv` writes them (docs/cli.md §2, docs/simulation.md
//! §3) and as Python's `Run.trace` holds them: their names and a row's values, in one place for
//! every front end.
//!
//! A run's columns come in groups: every run has [`BASE_COLUMNS`] ([`TRACE_COLUMNS`], the
//! normative columns then ours); a plant with more state appends its own group after it
//! ([`RunOutput::trace_columns`] says which groups a run has). The rows written are every
//! `log_every`-th and always the last ([`Trace::logged_rows`]).

use super::runner::{RunOutput, Simulation};
use super::trace::{Trace, TraceRow};
use crate::control::ControlColumns;
use crate::plant::PlantColumns;
use std::fmt;

/// The columns of every trace: the normative ones (docs/simulation.md §3), in order, then ours.
pub const TRACE_COLUMNS: [&str; 36] = [
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "x_ref_m",
    "y_ref_m",
    "z_ref_m",
    "phi_ref_rad",
    "theta_ref_rad",
    "psi_ref_rad",
    "thrust_cmd_n",
    "tau_phi_cmd_n_m",
    "tau_theta_cmd_n_m",
    "tau_psi_cmd_n_m",
    "thrust_n",
    "tau_x_n_m",
    "tau_y_n_m",
    "tau_z_n_m",
    "phi_cmd_rad",
    "theta_cmd_rad",
    "psi_cmd_rad",
    // Beyond the normative columns:
    "vx_ref_m_s",
    "vy_ref_m_s",
    "vz_ref_m_s",
    "actuator_saturated",
    "thrust_limited",
    "tilt_limited",
];

impl TraceRow {
    /// The numbers of the row in [`TRACE_COLUMNS`] order (SI units as the column names say;
    /// the three flags as 0 or 1).
    pub fn values(&self) -> [f64; 36] {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        [
            self.t,
            self.position.x,
            self.position.y,
            self.position.z,
            self.velocity.x,
            self.velocity.y,
            self.velocity.z,
            self.eta.x,
            self.eta.y,
            self.eta.z,
            self.body_rate.x,
            self.body_rate.y,
            self.body_rate.z,
            self.position_ref.x,
            self.position_ref.y,
            self.position_ref.z,
            self.eta_ref.x,
            self.eta_ref.y,
            self.eta_ref.z,
            self.thrust_cmd,
            self.torque_cmd.x,
            self.torque_cmd.y,
            self.torque_cmd.z,
            self.thrust,
            self.torque_body.x,
            self.torque_body.y,
            self.torque_body.z,
            self.eta_cmd.x,
            self.eta_cmd.y,
            self.eta_cmd.z,
            self.velocity_ref.x,
            self.velocity_ref.y,
            self.velocity_ref.z,
            flag(self.actuator_saturated),
            flag(self.thrust_limited),
            flag(self.tilt_limited),
        ]
    }
}

/// How a group's values come out of a row.
#[derive(Clone, Copy)]
enum Fill {
    /// From the whole row.
    Row(fn(&TraceRow, &mut [f64])),
    /// From the row's plant part ([`PlantColumns`]).
    Plant(fn(&crate::plant::PlantRow, &mut [f64])),
    /// From the row's controller part ([`ControlColumns`]).
    Control(fn(&crate::control::ControlRow, &mut [f64])),
}

/// A group of trace columns: their names and how a row fills them.
#[derive(Clone, Copy)]
pub struct ColumnGroup {
    names: &'static [&'static str],
    fill: Fill,
}

impl ColumnGroup {
    /// Columns `names` filled from the whole row by `fill` (which gets `names.len()` entries).
    pub const fn of_row(names: &'static [&'static str], fill: fn(&TraceRow, &mut [f64])) -> Self {
        Self {
            names,
            fill: Fill::Row(fill),
        }
    }

    /// A plant's own columns, filled from the row's plant part.
    pub const fn of_plant(columns: PlantColumns) -> Self {
        Self {
            names: columns.names,
            fill: Fill::Plant(columns.fill),
        }
    }

    /// A controller's own columns, filled from the row's controller part.
    pub const fn of_controller(columns: ControlColumns) -> Self {
        Self {
            names: columns.names,
            fill: Fill::Control(columns.fill),
        }
    }

    /// The column names, in order.
    pub fn names(&self) -> &'static [&'static str] {
        self.names
    }

    /// Writes the row's values of this group into `out` (`names().len()` entries).
    #[inline]
    pub fn fill(&self, row: &TraceRow, out: &mut [f64]) {
        match self.fill {
            Fill::Row(f) => f(row, out),
            Fill::Plant(f) => f(&row.rotors, out),
            Fill::Control(f) => f(&row.control, out),
        }
    }
}

impl fmt::Debug for ColumnGroup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ColumnGroup")
            .field("names", &self.names)
            .finish_non_exhaustive()
    }
}

impl PartialEq for ColumnGroup {
    /// Groups are equal when their columns are (the names say what a group holds).
    fn eq(&self, other: &Self) -> bool {
        self.names == other.names
    }
}

/// The group every trace has: [`TRACE_COLUMNS`], filled by [`TraceRow::values`].
pub const BASE_COLUMNS: ColumnGroup = ColumnGroup::of_row(&TRACE_COLUMNS, |row, out| {
    out.copy_from_slice(&row.values())
});

/// The columns of one run's trace: its groups, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceColumns {
    groups: Vec<ColumnGroup>,
}

impl Default for TraceColumns {
    /// [`BASE_COLUMNS`] alone.
    fn default() -> Self {
        Self::new(&[BASE_COLUMNS])
    }
}

impl TraceColumns {
    /// The columns of `groups`, in order.
    pub fn new(groups: &[ColumnGroup]) -> Self {
        Self {
            groups: groups.to_vec(),
        }
    }

    /// The groups, in order.
    pub fn groups(&self) -> &[ColumnGroup] {
        &self.groups
    }

    /// Every column name, in order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.groups.iter().flat_map(|g| g.names.iter().copied())
    }

    /// The number of columns.
    pub fn len(&self) -> usize {
        self.groups.iter().map(|g| g.names.len()).sum()
    }

    /// True if there are no columns.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Appends the [`TraceColumns::len`] values of `row`, in column order, to `out`.
    pub fn extend_row(&self, row: &TraceRow, out: &mut Vec<f64>) {
        let start = out.len();
        out.resize(start + self.len(), 0.0);
        self.fill_row(row, &mut out[start..]);
    }

    /// Writes the values of `row`, in column order, into `out`, which has
    /// [`TraceColumns::len`] entries (a shorter `out` gets the first columns only).
    #[inline]
    pub fn fill_row(&self, row: &TraceRow, out: &mut [f64]) {
        let mut rest = out;
        for g in &self.groups {
            let n = g.names.len().min(rest.len());
            let (head, tail) = rest.split_at_mut(n);
            if n == g.names.len() {
                g.fill(row, head);
            }
            rest = tail;
        }
    }
}

impl Trace {
    /// The rows a trace file holds: those whose step is a multiple of `log_every` (0 counts as
    /// 1) and always the last. Rows already thinned that way (`sim::ThinnedRows`) are all kept.
    pub fn logged_rows(&self, log_every: u64) -> impl Iterator<Item = &TraceRow> + '_ {
        let every = log_every.max(1);
        let last = self.rows.len().saturating_sub(1);
        self.rows
            .iter()
            .enumerate()
            .filter(move |(i, r)| r.step.is_multiple_of(every) || *i == last)
            .map(|(_, r)| r)
    }
}

impl RunOutput {
    /// The columns of this run's trace: [`BASE_COLUMNS`], then the plant's own.
    pub fn trace_columns(&self) -> TraceColumns {
        self.columns.clone()
    }
}

/// The sensing group (docs/sensing.md §5): the controller's view and the IMU's latest sample,
/// on runs whose controller does not see the exact state.
pub const SENSING_COLUMNS: ColumnGroup =
    ColumnGroup::of_row(&crate::sensors::SENSING_COLUMN_NAMES, |row, out| {
        row.sensing.fill(out)
    });

impl Simulation {
    /// The columns its trace will have ([`RunOutput::trace_columns`] of its run), known before
    /// it runs: [`BASE_COLUMNS`], then the plant's own ([`crate::plant::Plant::columns`]),
    /// then the controller's ([`crate::control::Controller::columns`]), then
    /// [`SENSING_COLUMNS`] when the sensing stage is not exact.
    pub fn trace_columns(&self) -> TraceColumns {
        // One allocation, as for the base columns alone.
        let mut groups = Vec::with_capacity(4);
        groups.push(BASE_COLUMNS);
        groups.extend(self.plant.columns().map(ColumnGroup::of_plant));
        groups.extend(self.controller.columns().map(ColumnGroup::of_controller));
        if !self.exact_sensing {
            groups.push(SENSING_COLUMNS);
        }
        TraceColumns { groups }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    /// A row whose every number is distinct, so a value in the wrong column shows.
    fn numbered_row() -> TraceRow {
        let v = |a: f64| Vector3::new(a, a + 1.0, a + 2.0);
        TraceRow {
            step: 7,
            t: 0.5,
            position: v(1.0),
            velocity: v(4.0),
            eta: v(7.0),
            body_rate: v(10.0),
            position_ref: v(13.0),
            velocity_ref: v(30.0),
            eta_ref: v(16.0),
            thrust_cmd: 19.0,
            torque_cmd: v(20.0),
            thrust: 23.0,
            torque_body: v(24.0),
            eta_cmd: v(27.0),
            actuator_saturated: true,
            position_update: true,
            thrust_limited: false,
            tilt_limited: true,
            rotors: Default::default(),
            control: Default::default(),
            sensing: Default::default(),
        }
    }

    #[test]
    fn values_follow_the_column_names() {
        let r = numbered_row();
        let values = r.values();
        let at = |name: &str| values[TRACE_COLUMNS.iter().position(|c| *c == name).unwrap()];
        assert_eq!(at("t_s"), 0.5);
        for (i, c) in ["x_m", "y_m", "z_m"].iter().enumerate() {
            assert_eq!(at(c), r.position[i]);
        }
        assert_eq!(at("vz_m_s"), r.velocity.z);
        assert_eq!(at("psi_rad"), r.eta.z);
        assert_eq!(at("r_rad_s"), r.body_rate.z);
        assert_eq!(at("z_ref_m"), r.position_ref.z);
        assert_eq!(at("theta_ref_rad"), r.eta_ref.y);
        assert_eq!(at("thrust_cmd_n"), 19.0);
        assert_eq!(at("tau_psi_cmd_n_m"), r.torque_cmd.z);
        assert_eq!(at("thrust_n"), 23.0);
        assert_eq!(at("tau_x_n_m"), r.torque_body.x);
        assert_eq!(at("phi_cmd_rad"), r.eta_cmd.x);
        assert_eq!(at("vy_ref_m_s"), r.velocity_ref.y);
        assert_eq!(at("actuator_saturated"), 1.0);
        assert_eq!(at("thrust_limited"), 0.0);
        assert_eq!(at("tilt_limited"), 1.0);
        // Every number of the row appears once (the flags aside): no column is filled twice.
        let mut numbers: Vec<f64> = values[..33].to_vec();
        numbers.sort_by(f64::total_cmp);
        numbers.dedup();
        assert_eq!(numbers.len(), 33);
    }

    #[test]
    fn groups_append_in_order() {
        const EXTRA: ColumnGroup = ColumnGroup::of_row(&["a", "b"], |row, out| {
            out.copy_from_slice(&[row.t * 2.0, row.thrust])
        });
        let columns = TraceColumns::new(&[BASE_COLUMNS, EXTRA]);
        assert_eq!(columns.len(), 38);
        let names: Vec<_> = columns.names().collect();
        assert_eq!(&names[..36], &TRACE_COLUMNS);
        assert_eq!(&names[36..], &["a", "b"]);
        let mut out = vec![-1.0];
        columns.extend_row(&numbered_row(), &mut out);
        assert_eq!(out.len(), 39);
        assert_eq!(&out[1..37], &numbered_row().values());
        assert_eq!(&out[37..], &[1.0, 23.0]);
        assert_eq!(TraceColumns::default().names().count(), 36);
    }

    #[test]
    fn logged_rows_are_every_nth_and_the_last() {
        let trace = Trace {
            rows: (0..10)
                .map(|k| TraceRow {
                    step: k,
                    ..numbered_row()
                })
                .collect(),
            plant_step: 0.001,
        };
        let steps = |every| trace.logged_rows(every).map(|r| r.step).collect::<Vec<_>>();
        assert_eq!(steps(4), [0, 4, 8, 9]);
        assert_eq!(steps(3), [0, 3, 6, 9]);
        assert_eq!(steps(1), (0..10).collect::<Vec<_>>());
        assert_eq!(steps(0), steps(1));
        assert_eq!(steps(100), [0, 9]);
        // Rows thinned already (steps 0, 4, 8 and the last, 9) are kept as they are.
        let thinned = Trace {
            rows: trace.logged_rows(4).copied().collect(),
            plant_step: 0.001,
        };
        let kept: Vec<u64> = thinned.logged_rows(4).map(|r| r.step).collect();
        assert_eq!(kept, [0, 4, 8, 9]);
        assert_eq!(Trace::default().logged_rows(5).count(), 0);
    }
}
