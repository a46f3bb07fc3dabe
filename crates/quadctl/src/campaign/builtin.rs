//! The built-in campaigns: the TOML files of the repository's `campaigns/`, embedded at build
//! time (as the built-in scenarios are).

/// (name, file text) of every built-in campaign.
pub const BUILTIN: &[(&str, &str)] = &[(
    "paper-mc",
    include_str!("../../../../campaigns/paper-mc.toml"),
)];

/// The text of the built-in campaign `name`.
pub fn find(name: &str) -> Option<&'static str> {
    crate::scenario::builtin::find_in(BUILTIN, name)
}

/// The names of the built-in campaigns, for messages.
pub fn names() -> String {
    crate::scenario::builtin::names_of(BUILTIN)
}
