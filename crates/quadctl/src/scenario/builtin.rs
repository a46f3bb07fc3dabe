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
        "saturation",
        include_str!("../../../../scenarios/saturation.toml"),
    ),
    (
        "circle-rotors",
        include_str!("../../../../scenarios/circle-rotors.toml"),
    ),
    (
        "hover-gusty",
        include_str!("../../../../scenarios/hover-gusty.toml"),
    ),
];

/// The text of the built-in scenario `name`.
pub fn find(name: &str) -> Option<&'static str> {
    find_in(BUILTIN, name)
}

/// The names of the built-in scenarios, for messages.
pub fn names() -> String {
    names_of(BUILTIN)
}

/// The text of `name` in a table of embedded files (scenarios here, campaigns in
/// `campaign::builtin`).
pub fn find_in(table: &[(&str, &'static str)], name: &str) -> Option<&'static str> {
    table.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names of a table of embedded files, comma-separated, for messages.
pub fn names_of(table: &[(&str, &str)]) -> String {
    table.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}
