//! What the constrained E-SSPC optimises under (S30–S32): `controller.esspc.constraints`,
//! `qp_solver`, `tilt_faces`, the optional rate limits and the iteration cap.

use crate::error::{check, ConfigError};
use crate::qp::{ActiveSetSolver, ClarabelSolver, QpError, QpSolver};

/// Default number of faces of the tilt polygon (S31).
pub const DEFAULT_TILT_FACES: usize = 8;
/// Fewest faces accepted (a square).
pub const MIN_TILT_FACES: usize = 4;
/// Most faces accepted.
pub const MAX_TILT_FACES: usize = 64;
/// Default iteration cap of the QP solver (S32).
pub const DEFAULT_QP_MAX_ITERATIONS: usize = 50;
/// Largest iteration cap accepted (bounds the statistics' histogram).
pub const MAX_QP_ITERATIONS: usize = 10_000;

/// `controller.esspc.constraints`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Constraints {
    /// The unconstrained minimiser (S17) and the clamp (S19) (the paper).
    #[default]
    None,
    /// The condensed QP (S30–S31).
    Qp,
}

crate::error::word_enum!(Constraints {
    None = "none",
    Qp = "qp",
});

/// `controller.esspc.qp_solver` (S32).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpSolverKind {
    /// The dense dual active-set method (Goldfarb–Idnani), warm-started.
    #[default]
    ActiveSet,
    /// The `clarabel` interior-point solver (the reference; allocates per solve).
    Clarabel,
}

crate::error::word_enum!(QpSolverKind {
    ActiveSet = "active-set",
    Clarabel = "clarabel",
});

impl QpSolverKind {
    /// A solver of this kind for up to `n_max` variables and `m_max` rows, stopping after
    /// `max_iterations` (≥ 1) iterations (built once; its workspace is reused by every solve).
    ///
    /// # Errors
    /// [`QpError::Empty`] for `n_max` = 0 or `max_iterations` = 0.
    pub fn solver(
        self,
        n_max: usize,
        m_max: usize,
        max_iterations: usize,
    ) -> Result<Box<dyn QpSolver>, QpError> {
        Ok(match self {
            Self::ActiveSet => Box::new(ActiveSetSolver::new(n_max, m_max, max_iterations)?),
            Self::Clarabel => Box::new(ClarabelSolver::new(n_max, m_max, max_iterations)?),
        })
    }
}

/// The constraint settings of the E-SSPC (S30–S32), validated by [`Self::validate`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ConstraintSettings {
    /// `none` (S17 + clamp) or `qp` (S30).
    pub constraints: Constraints,
    /// Which solver (S32).
    pub qp_solver: QpSolverKind,
    /// Faces of the tilt polygon, 4–64 (S31).
    pub tilt_faces: usize,
    /// Largest thrust rate |ΔU1|/Δt [N/s]; `None`: no rate rows.
    pub thrust_rate_max_n_s: Option<f64>,
    /// Largest rate of each component of ū, |Δū_i|/Δt [1/s]; `None`: no rate rows.
    pub tilt_rate_max_s: Option<f64>,
    /// Iteration cap of the solver, ≥ 1 (S32).
    pub qp_max_iterations: usize,
}

impl Default for ConstraintSettings {
    /// `none`, active-set, 8 faces, no rate limits, 50 iterations.
    fn default() -> Self {
        Self {
            constraints: Constraints::None,
            qp_solver: QpSolverKind::ActiveSet,
            tilt_faces: DEFAULT_TILT_FACES,
            thrust_rate_max_n_s: None,
            tilt_rate_max_s: None,
            qp_max_iterations: DEFAULT_QP_MAX_ITERATIONS,
        }
    }
}

impl ConstraintSettings {
    /// Checks every setting (keys `controller.esspc.*`).
    ///
    /// # Errors
    /// `tilt_faces` outside 4–64, a negative or non-finite rate limit, `qp_max_iterations`
    /// outside 1–10 000.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check::count_in(
            "controller.esspc.tilt_faces",
            self.tilt_faces,
            MIN_TILT_FACES,
            MAX_TILT_FACES,
            "the most faces supported",
        )?;
        if let Some(v) = self.thrust_rate_max_n_s {
            check::non_negative("controller.esspc.thrust_rate_max_n_s", v)?;
        }
        if let Some(v) = self.tilt_rate_max_s {
            check::non_negative("controller.esspc.tilt_rate_max_s", v)?;
        }
        check::count_in(
            "controller.esspc.qp_max_iterations",
            self.qp_max_iterations,
            1,
            MAX_QP_ITERATIONS,
            "the largest cap supported",
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_validated_with_their_keys() {
        let ok = ConstraintSettings::default();
        assert!(ok.validate().is_ok());
        let key = |s: ConstraintSettings| s.validate().unwrap_err().key;
        for faces in [3, 65] {
            let s = ConstraintSettings {
                tilt_faces: faces,
                ..ok.clone()
            };
            assert_eq!(key(s), "controller.esspc.tilt_faces");
        }
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let s = ConstraintSettings {
                thrust_rate_max_n_s: Some(bad),
                ..ok.clone()
            };
            assert_eq!(key(s), "controller.esspc.thrust_rate_max_n_s");
            let s = ConstraintSettings {
                tilt_rate_max_s: Some(bad),
                ..ok.clone()
            };
            assert_eq!(key(s), "controller.esspc.tilt_rate_max_s");
        }
        let s = ConstraintSettings {
            qp_max_iterations: 0,
            ..ok.clone()
        };
        assert_eq!(key(s), "controller.esspc.qp_max_iterations");
        for faces in [4, 64] {
            let s = ConstraintSettings {
                tilt_faces: faces,
                ..ok.clone()
            };
            assert!(s.validate().is_ok());
        }
    }

    #[test]
    fn solver_kinds_build_their_solvers() {
        for kind in [QpSolverKind::ActiveSet, QpSolverKind::Clarabel] {
            assert!(kind.solver(3, 6, 10).is_ok());
            assert_eq!(kind.solver(0, 6, 10).unwrap_err(), QpError::Empty);
            assert_eq!(kind.solver(3, 6, 0).unwrap_err(), QpError::Empty);
        }
    }
}
