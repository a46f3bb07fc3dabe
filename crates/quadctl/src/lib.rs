//! # quadctl
//!
//! The integral predictive / nonlinear H∞ control structure for a quadrotor of Raffo, Ortega &
//! Rubio, *Automatica* 46 (2010) 29–39, with its simulated plant, the integral backstepping
//! baseline it is compared with, and the indexes of its tables.
//!
//! Equation numbers (S1)…(S32) refer to the project's documentation, `docs/` in the repository
//! and the [`docs`] module here (index: `docs/README.md`), which restates the paper with its typos
//! fixed; "paper (n)" is the paper's own numbering.
//!
//! ## Frames and units
//! SI units everywhere (m, s, kg, N, N·m, rad). Inertial frame: x, y horizontal, **z up**,
//! gravity −g e3. Body frame: x forward, y left, z along the thrust. Euler angles
//! η = [φ θ ψ] (roll, pitch, yaw) with R(η) = Rz(ψ) Ry(θ) Rx(φ). Errors are always
//! *actual − reference*, except in backstepping, which follows its own paper (e1 = qd − q).
//!
//! ## Layout
//! - [`model`]: kinematics, design model, plant, actuator, disturbances, parameters;
//! - [`wind`]: mean wind, wind gusts and Dryden turbulence (S28–S29);
//! - [`integrate`]: one RK4 step;
//! - [`control`]: the controllers (attitude-reference filter, nonlinear H∞);
//! - [`docs`]: the documentation pages (models, control laws, simulation, metrics, file formats);
//! - [`qp`]: dense convex QP solvers for the constrained E-SSPC (S32): Goldfarb–Idnani active
//!   set and the clarabel reference;
//!
//! Errors: configuration problems are [`error::ConfigError`] (with the scenario key), controller
//! failures are [`error::ControlError`]; the library does not panic on bad input.

#![deny(missing_docs)]

pub mod analysis;
pub mod campaign;
pub mod control;
pub mod docs;
// Not yet `missing_docs`-clean: the fields of the `Rule` and `ControlError` variants (being
// reworked into typed parameter errors) and of `model::Profile`'s variants.
#[allow(missing_docs)]
pub mod error;
pub mod grid;
pub mod integrate;
pub mod metrics;
#[allow(missing_docs)]
pub mod model;
pub mod path;
pub mod qp;
pub mod scenario;
pub mod sim;
pub mod wind;

pub use error::{ConfigError, ControlError, Rule};
