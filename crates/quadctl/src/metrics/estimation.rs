//! The estimation error of a sensed run (docs/sensing.md §5, docs/metrics.md): the RMS over the
//! rows of ‖p̂ − p‖, ‖v̂ − v‖ and the angle of the rotation between the controller's attitude
//! and the true one, where p̂, v̂, q̂ are what the controller was handed (its estimate, delayed by
//! any estimation latency). Runs with exact sensing have none.

use crate::sim::TraceRow;

/// RMS estimation errors of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EstimationError {
    /// √(mean ‖p̂ − p‖²) \[m\].
    pub position_m: f64,
    /// √(mean ‖v̂ − v‖²) \[m/s\].
    pub velocity_m_s: f64,
    /// √(mean ∠(q̂, q)²) \[rad\].
    pub attitude_rad: f64,
}

/// Sums of the squared errors over the sensed rows.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct EstimationSums {
    rows: u64,
    sums: [f64; 3],
}

impl EstimationSums {
    /// Adds `row` if it is of a sensed run.
    #[inline]
    pub(crate) fn push(&mut self, row: &TraceRow) {
        let s = &row.sensing;
        if !s.sensed {
            return;
        }
        self.rows += 1;
        self.sums[0] += (s.position - row.position).norm_squared();
        self.sums[1] += (s.velocity - row.velocity).norm_squared();
        self.sums[2] += s.attitude_error * s.attitude_error;
    }

    /// The RMS errors, or none if no row was sensed.
    pub(crate) fn finish(&self) -> Option<EstimationError> {
        (self.rows > 0).then(|| {
            let rms = |v: f64| (v / self.rows as f64).sqrt();
            EstimationError {
                position_m: rms(self.sums[0]),
                velocity_m_s: rms(self.sums[1]),
                attitude_rad: rms(self.sums[2]),
            }
        })
    }
}
