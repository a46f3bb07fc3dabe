//! # quadctl
//!
//! The integral predictive / nonlinear H∞ control structure for a quadrotor of Raffo, Ortega &
//! Rubio, *Automatica* 46 (2010) 29–39, with its simulated plant, the integral backstepping
//! baseline it is compared with, and the indexes of its tables.
//!
//! Equation numbers (S1)…(S23) refer to the project specification (`shared/spec/`), which
//! restates the paper with its typos fixed; "paper (n)" is the paper's own numbering.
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
//!
//! Errors: configuration problems are [`error::ConfigError`] (with the scenario key), controller
//! failures are [`error::ControlError`]; the library does not panic on bad input.

pub mod control;
pub mod error;
pub mod grid;
pub mod integrate;
pub mod metrics;
pub mod model;
pub mod path;
pub mod scenario;
pub mod sim;
pub mod wind;

pub use error::{ConfigError, ControlError, Rule};
