//! What the constrained E-SSPC optimises under (S30–S32): `controller.esspc.constraints`,
//! `qp_solver`, `tilt_faces`, the optional rate limits and the iteration cap, checked once when
//! a [`ConstraintSettings`] is made.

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

/// The constraint settings of the E-SSPC (S30–S32), valid by construction: made by
/// [`Self::new`] (or [`Default`]), read through its methods.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "ConstraintSettingsRaw", into = "ConstraintSettingsRaw")
)]
pub struct ConstraintSettings {
    constraints: Constraints,
    qp_solver: QpSolverKind,
    tilt_faces: usize,
    thrust_rate_max_n_s: Option<f64>,
    tilt_rate_max_s: Option<f64>,
    qp_max_iterations: usize,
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
    /// Checked settings (keys `controller.esspc.*`):
    ///
    /// - `constraints`: `none` (S17 + clamp) or `qp` (S30);
    /// - `qp_solver`: which solver (S32);
    /// - `tilt_faces`: faces of the tilt polygon, 4–64 (S31);
    /// - `thrust_rate_max_n_s`: largest thrust rate |ΔU1|/Δt \[N/s\], ≥ 0; `None`: no rate rows;
    /// - `tilt_rate_max_s`: largest rate of each component of ū, |Δū_i|/Δt \[1/s\], ≥ 0;
    ///   `None`: no rate rows;
    /// - `qp_max_iterations`: iteration cap of the solver, 1–10 000 (S32).
    ///
    /// # Errors
    /// A [`ConfigError`] naming the first bad key in full (`controller.esspc.tilt_faces`):
    /// `tilt_faces` outside 4–64, a rate limit that is negative, NaN or infinite,
    /// `qp_max_iterations` outside 1–10 000.
    pub fn new(
        constraints: Constraints,
        qp_solver: QpSolverKind,
        tilt_faces: usize,
        thrust_rate_max_n_s: Option<f64>,
        tilt_rate_max_s: Option<f64>,
        qp_max_iterations: usize,
    ) -> Result<Self, ConfigError> {
        check::count_in(
            "controller.esspc.tilt_faces",
            tilt_faces,
            MIN_TILT_FACES,
            MAX_TILT_FACES,
            "the most faces supported",
        )?;
        if let Some(v) = thrust_rate_max_n_s {
            check::non_negative("controller.esspc.thrust_rate_max_n_s", v)?;
        }
        if let Some(v) = tilt_rate_max_s {
            check::non_negative("controller.esspc.tilt_rate_max_s", v)?;
        }
        check::count_in(
            "controller.esspc.qp_max_iterations",
            qp_max_iterations,
            1,
            MAX_QP_ITERATIONS,
            "the largest cap supported",
        )?;
        Ok(Self {
            constraints,
            qp_solver,
            tilt_faces,
            thrust_rate_max_n_s,
            tilt_rate_max_s,
            qp_max_iterations,
        })
    }

    /// The defaults with `constraints = "qp"` solved by `qp_solver` (S30–S32).
    pub fn qp(qp_solver: QpSolverKind) -> Self {
        Self {
            constraints: Constraints::Qp,
            qp_solver,
            ..Self::default()
        }
    }

    /// `none` (S17 + clamp) or `qp` (S30).
    pub fn constraints(&self) -> Constraints {
        self.constraints
    }

    /// Which solver (S32).
    pub fn qp_solver(&self) -> QpSolverKind {
        self.qp_solver
    }

    /// Faces of the tilt polygon, 4–64 (S31).
    pub fn tilt_faces(&self) -> usize {
        self.tilt_faces
    }

    /// Largest thrust rate |ΔU1|/Δt \[N/s\]; `None`: no rate rows.
    pub fn thrust_rate_max_n_s(&self) -> Option<f64> {
        self.thrust_rate_max_n_s
    }

    /// Largest rate of each component of ū, |Δū_i|/Δt \[1/s\]; `None`: no rate rows.
    pub fn tilt_rate_max_s(&self) -> Option<f64> {
        self.tilt_rate_max_s
    }

    /// Iteration cap of the solver, 1–10 000 (S32).
    pub fn qp_max_iterations(&self) -> usize {
        self.qp_max_iterations
    }
}

/// [`ConstraintSettings`] as serde reads and writes it: the same keys, every one optional
/// (the defaults fill the others), none unknown; checked by [`ConstraintSettings::new`].
#[cfg(feature = "serde")]
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
struct ConstraintSettingsRaw {
    constraints: Constraints,
    qp_solver: QpSolverKind,
    tilt_faces: usize,
    thrust_rate_max_n_s: Option<f64>,
    tilt_rate_max_s: Option<f64>,
    qp_max_iterations: usize,
}

#[cfg(feature = "serde")]
impl Default for ConstraintSettingsRaw {
    fn default() -> Self {
        ConstraintSettings::default().into()
    }
}

#[cfg(feature = "serde")]
impl From<ConstraintSettings> for ConstraintSettingsRaw {
    fn from(s: ConstraintSettings) -> Self {
        Self {
            constraints: s.constraints,
            qp_solver: s.qp_solver,
            tilt_faces: s.tilt_faces,
            thrust_rate_max_n_s: s.thrust_rate_max_n_s,
            tilt_rate_max_s: s.tilt_rate_max_s,
            qp_max_iterations: s.qp_max_iterations,
        }
    }
}

#[cfg(feature = "serde")]
impl TryFrom<ConstraintSettingsRaw> for ConstraintSettings {
    type Error = ConfigError;

    fn try_from(r: ConstraintSettingsRaw) -> Result<Self, ConfigError> {
        ConstraintSettings::new(
            r.constraints,
            r.qp_solver,
            r.tilt_faces,
            r.thrust_rate_max_n_s,
            r.tilt_rate_max_s,
            r.qp_max_iterations,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ConstraintSettings::new` with the defaults but one key.
    fn with(
        tilt_faces: usize,
        thrust_rate: Option<f64>,
        tilt_rate: Option<f64>,
        cap: usize,
    ) -> Result<ConstraintSettings, ConfigError> {
        ConstraintSettings::new(
            Constraints::Qp,
            QpSolverKind::ActiveSet,
            tilt_faces,
            thrust_rate,
            tilt_rate,
            cap,
        )
    }

    #[test]
    fn settings_are_validated_with_their_keys() {
        let (faces, cap) = (DEFAULT_TILT_FACES, DEFAULT_QP_MAX_ITERATIONS);
        assert_eq!(
            with(faces, None, None, cap).unwrap(),
            ConstraintSettings::qp(QpSolverKind::ActiveSet)
        );
        let key = |r: Result<ConstraintSettings, ConfigError>| r.unwrap_err().key;
        for bad in [3, 65, 0, usize::MAX] {
            assert_eq!(
                key(with(bad, None, None, cap)),
                "controller.esspc.tilt_faces"
            );
        }
        for bad in [-1.0, -1e-300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(
                key(with(faces, Some(bad), None, cap)),
                "controller.esspc.thrust_rate_max_n_s"
            );
            assert_eq!(
                key(with(faces, None, Some(bad), cap)),
                "controller.esspc.tilt_rate_max_s"
            );
        }
        for bad in [0, MAX_QP_ITERATIONS + 1] {
            assert_eq!(
                key(with(faces, None, None, bad)),
                "controller.esspc.qp_max_iterations"
            );
        }
        for faces in [MIN_TILT_FACES, MAX_TILT_FACES] {
            assert_eq!(with(faces, None, None, cap).unwrap().tilt_faces(), faces);
        }
        let s = with(12, Some(0.0), Some(1e300), MAX_QP_ITERATIONS).unwrap();
        assert_eq!(
            (
                s.constraints(),
                s.qp_solver(),
                s.tilt_faces(),
                s.thrust_rate_max_n_s(),
                s.tilt_rate_max_s(),
                s.qp_max_iterations()
            ),
            (
                Constraints::Qp,
                QpSolverKind::ActiveSet,
                12,
                Some(0.0),
                Some(1e300),
                MAX_QP_ITERATIONS
            )
        );
        // The messages are the crate's usual ones.
        assert_eq!(
            with(faces, Some(f64::NAN), None, cap)
                .unwrap_err()
                .to_string(),
            "controller.esspc.thrust_rate_max_n_s: must be a finite number, got NaN"
        );
    }

    #[test]
    fn solver_kinds_build_their_solvers() {
        for kind in [QpSolverKind::ActiveSet, QpSolverKind::Clarabel] {
            assert!(kind.solver(3, 6, 10).is_ok());
            assert_eq!(kind.solver(0, 6, 10).unwrap_err(), QpError::Empty);
            assert_eq!(kind.solver(3, 6, 0).unwrap_err(), QpError::Empty);
        }
    }

    #[cfg(feature = "toml")]
    #[test]
    fn serde_checks_the_keys_and_writes_what_it_reads() {
        let read = |text: &str| toml::from_str::<ConstraintSettings>(text);
        assert_eq!(read("").unwrap(), ConstraintSettings::default());
        let s =
            read("constraints = \"qp\"\ntilt_faces = 12\nthrust_rate_max_n_s = 20.0\n").unwrap();
        assert_eq!((s.tilt_faces(), s.thrust_rate_max_n_s()), (12, Some(20.0)));
        assert_eq!(
            toml::to_string(&s).unwrap(),
            "constraints = \"qp\"\nqp_solver = \"active-set\"\ntilt_faces = 12\n\
             thrust_rate_max_n_s = 20.0\nqp_max_iterations = 50\n"
        );
        assert_eq!(read(&toml::to_string(&s).unwrap()).unwrap(), s);
        let e = read("tilt_faces = 3\n").unwrap_err().to_string();
        assert!(
            e.contains("controller.esspc.tilt_faces: must be >= 4, got 3"),
            "{e}"
        );
        let e = read("tilt_rate_max_s = nan\n").unwrap_err().to_string();
        assert!(
            e.contains("controller.esspc.tilt_rate_max_s: must be a finite number"),
            "{e}"
        );
        let e = read("faces = 8\n").unwrap_err().to_string();
        assert!(e.contains("unknown field `faces`"), "{e}");
    }
}
