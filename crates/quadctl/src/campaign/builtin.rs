//! The built-in campaigns: the TOML files of the repository's `campaigns/`, embedded at build
//! time (as the built-in scenarios are).

/// (name, file text) of every built-in campaign.
pub const BUILTIN: &[(&str, &str)] = &[(
    "paper-mc",
    include_str!("../../../../campaigns/paper-mc.toml"),
)];

/// The text of the built-in campaign `name`.
pub fn find(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names of the built-in campaigns, for messages.
pub fn names() -> String {
    BUILTIN
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}
