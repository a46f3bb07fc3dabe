//! The two models of docs/model.md, kept apart: the **design model** the controllers know
//! ([`design`], nominal [`params::VehicleParams`]) and the **plant** the simulator integrates
//! ([`plant`], uncertain [`params::PlantParams`], [`actuator`] limits, [`disturbance`]s).
//!
//! The second plant kind, a rotor-level vehicle (S24–S27): [`rotor_geometry`] (layouts),
//! [`rotors`] (motors, aerodynamics, rigid body), [`allocation`] (from (U1, τ_b) to rotor-speed
//! commands), [`presets`] (`paper`, `hummingbird`, `crazyflie`). The plants as the simulator
//! flies them, behind one trait, are in [`crate::plant`].

pub mod actuator;
pub mod allocation;
pub mod design;
pub mod disturbance;
pub mod kinematics;
pub mod params;
pub mod plant;
pub mod presets;
pub mod rotor_geometry;
pub mod rotors;

pub use actuator::{ActuatorLimits, AppliedInput, Saturation};
pub use design::{RotationalModel, RotationalTerms};
pub use disturbance::{Channel, Disturbance, Disturbances, Profile, Wrench};
pub use kinematics::EulerTrig;
pub use params::{PlantParams, VehicleParams};
pub use plant::{PlantState, RigidBody};
