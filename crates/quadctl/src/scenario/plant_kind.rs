//! `plant.kind`: the plants built in (the registry, [`crate::scenario::registry`], may hold
//! more).

/// `plant.kind` of a built-in plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PlantKind {
    /// Thrust and body torque applied inside a box (S7–S9).
    #[default]
    Ideal,
    /// Four rotors with motors and aerodynamics (S24–S27).
    Rotors,
}

impl PlantKind {
    /// The word of this kind in a scenario file.
    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Ideal => "ideal",
            PlantKind::Rotors => "rotors",
        }
    }
}
