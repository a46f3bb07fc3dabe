//! The built-in campaigns: the TOML files of the repository's `campaigns/`, embedded at build
//! time (as the built-in scenarios are).

use crate::source::Builtins;

/// (name, file text) of every built-in campaign.
pub const BUILTIN: &[(&str, &str)] = &[(
    "paper-mc",
    include_str!("../../../../campaigns/paper-mc.toml"),
)];

/// The built-in campaigns, read through the one reader of built-in names and files
/// ([`crate::source`]).
pub const CAMPAIGNS: Builtins = Builtins {
    what: "campaign",
    files: BUILTIN,
};

/// The text of the built-in campaign `name`.
pub fn find(name: &str) -> Option<&'static str> {
    CAMPAIGNS.find(name)
}

/// The names of the built-in campaigns, for messages.
pub fn names() -> String {
    CAMPAIGNS.names()
}
