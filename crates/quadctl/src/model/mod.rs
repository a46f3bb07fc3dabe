//! The two models of model.md, kept apart: the **design model** the controllers know
//! ([`design`], nominal [`params::VehicleParams`]) and the **plant** the simulator integrates
//! ([`plant`], uncertain [`params::PlantParams`], [`actuator`] limits, [`disturbance`]s).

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
pub use plant::{Measurement, Plant, PlantState};
