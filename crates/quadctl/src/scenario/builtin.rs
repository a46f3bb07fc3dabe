//! The built-in scenarios: the TOML files of the repository's `scenarios/`, embedded at build
//! time (the `toml` feature).

/// (name, file text) of every built-in scenario.
pub const BUILTIN: &[(&str, &str)] = &[
    ("circle", include_str!("../../../../scenarios/circle.toml")),
    (
        "stretches",
        include_str!("../../../../scenarios/stretches.toml"),
    ),
    (
        "circle-rotors",
        include_str!("../../../../scenarios/circle-rotors.toml"),
    ),
    (
        "hover-gusty",
        include_str!("../../../../scenarios/hover-gusty.toml"),
    ),
    (
        "saturation",
        include_str!("../../../../scenarios/saturation.toml"),
    ),
];

/// The text of the built-in scenario `name`.
pub fn find(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names of the built-in scenarios, for messages.
pub fn names() -> String {
    BUILTIN
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}
