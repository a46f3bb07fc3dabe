//! The dotted key a campaign error names ([`CampaignError::key`]): a key of the campaign file
//! (`campaign.runs`, `campaign.controllers[1]`, `vary[0].dsit`) or a scenario key (the varied
//! `plant.mass_scale`, the key a base scenario refuses), as its message names it. Python's
//! `CampaignFileError.key` is this.

use super::draws::VaryError;
use super::runner::CampaignError;
use super::spec::{CampaignFile, SpecError};

impl CampaignError {
    /// The dotted key the error names, or `None` for a problem with the file as a whole (it
    /// cannot be read, it is not TOML) or with the machine (threads).
    pub fn key(&self) -> Option<String> {
        match self {
            Self::Read { .. } | Self::Threads(_) => None,
            Self::Spec { error, .. } => error.key(),
            Self::Scenario { error, .. } => error.key().map(str::to_string),
            Self::Support { key, .. } => Some(key.clone()),
        }
    }
}

impl SpecError {
    /// The dotted key the error names: a key of the campaign file, or the varied scenario key
    /// of a `[[vary]]` table; `None` for text that is not TOML.
    pub fn key(&self) -> Option<String> {
        let file_key = |k: &str| Some(k.to_string());
        match self {
            Self::Parse { key, .. } => key.clone(),
            Self::EmptyName => file_key("campaign.name"),
            Self::NoRuns => file_key("campaign.runs"),
            Self::NoBase | Self::DuplicateBase(_) => file_key("campaign.base"),
            Self::NoControllers => file_key("campaign.controllers"),
            Self::UnknownController { index, .. } | Self::DuplicateController { index, .. } => {
                Some(format!("campaign.controllers[{index}]"))
            }
            Self::SetAndVaried { key }
            | Self::UnknownDist { key, .. }
            | Self::NoSource { key }
            | Self::BothSources { key }
            | Self::MissingParameter { key, .. }
            | Self::UnusedParameter { key, .. } => Some(key.clone()),
            Self::Vary(e) => Some(e.key().to_string()),
        }
    }
}

impl VaryError {
    /// The varied key the error names.
    pub fn key(&self) -> &str {
        match self {
            Self::Distribution { key, .. }
            | Self::Duplicate { key }
            | Self::UnknownSameAs { key, .. }
            | Self::SameAsCycle { key, .. } => key,
        }
    }
}

/// The dotted key at which `text` (TOML) does not have the campaign file's shape, `None` if it
/// is not TOML or has that shape.
pub(super) fn shape_error_key(text: &str) -> Option<String> {
    let doc: toml::Table = text.parse().ok()?;
    let e = serde_path_to_error::deserialize::<_, CampaignFile>(toml::Value::Table(doc)).err()?;
    let key = crate::scenario::load::key_of(e.path());
    (!key.is_empty() && key != "?").then_some(key)
}

#[cfg(test)]
mod tests {
    use crate::campaign::{Campaign, CampaignError};

    const FILE: &str = r#"
[campaign]
name = "k"
base = "circle"
runs = 4
seed = 1
controllers = ["mpc-hinf", "backstepping"]

[[vary]]
key = "plant.mass_scale"
dist = "uniform"
low = 0.7
high = 1.3
"#;

    fn refused(loaded: Result<Campaign, CampaignError>) -> CampaignError {
        match loaded {
            Ok(_) => panic!("the campaign was accepted"),
            Err(e) => e,
        }
    }

    fn key_of(from: &str, to: &str) -> Option<String> {
        assert!(FILE.contains(from), "{from}");
        refused(Campaign::from_text("k.toml", &FILE.replacen(from, to, 1))).key()
    }

    #[test]
    fn each_refusal_names_its_key() {
        let k = |s: &str| Some(s.to_string());
        assert_eq!(key_of("runs = 4", "runs = 0"), k("campaign.runs"));
        assert_eq!(key_of("name = \"k\"", "name = \"\""), k("campaign.name"));
        assert_eq!(
            key_of("\"backstepping\"]", "\"backsteping\"]"),
            k("campaign.controllers[1]")
        );
        assert_eq!(
            key_of("dist = \"uniform\"", "dist = \"beta\""),
            k("plant.mass_scale")
        );
        // The support reaches an invalid scenario; a key the base refuses.
        assert_eq!(key_of("low = 0.7", "low = -0.2"), k("plant.mass_scale"));
        assert_eq!(
            key_of("key = \"plant.mass_scale\"", "key = \"plant.mass_scael\""),
            k("plant.mass_scael")
        );
        // A key of the wrong shape, and one unknown to the file.
        assert_eq!(key_of("runs = 4", "runs = \"four\""), k("campaign.runs"));
        assert_eq!(key_of("low = 0.7", "lwo = 0.7"), k("vary[0].lwo"));
        // Not TOML, an unreadable file: no key.
        assert_eq!(key_of("runs = 4", "runs = = 4"), None);
        assert_eq!(refused(Campaign::load("/nonexistent/c.toml")).key(), None);
    }
}
